//! Plots of the lecture's curves, as PNG or SVG, with plotters.
//!
//! Each plot is a function returning its data ([`Series`] in [`Panel`]s of a [`Figure`]),
//! so tests check the numbers behind the picture; [`render`] draws any figure. Text uses
//! the bundled DejaVu Sans ([`font`]), so no system font library is needed.
//!
//! | module | curve |
//! |---|---|
//! | [`cos_power`] | `cos^n_s φ` for several `n_s` |
//! | [`fresnel`] | the specular coefficient `w(θ)` of dielectrics and conductors |
//! | [`attenuation`] | `f(d)` with and without the clamp, against `1/d²` |
//! | [`spot`] | Warn's `cos^p γ` with the cone `δ` |
//! | [`levels`] | the intensity ladder `I_k = I_0^((n−k)/n)` |
//! | [`scanline`] | intensity along one image row and its derivative (Mach bands) |

pub mod attenuation;
pub mod cos_power;
pub(crate) mod draw;
pub mod font;
pub mod fresnel;
pub mod levels;
pub mod scanline;
pub mod spot;

pub use draw::clip_runs;

use anyhow::bail;
use std::path::Path;

/// Bad plot parameters or an unreadable input image, with a message naming what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct PlotError(pub String);

/// The most curves (or input images) one plot draws: each flag that lists them
/// (`--ns`, `--exponents`, `--dielectrics`, the images of `scanline`) takes at most this many.
pub const MAX_SERIES: usize = 32;

/// An error unless `count` values given to `flag` are at most [`MAX_SERIES`].
pub fn check_series_count(flag: &str, count: usize) -> Result<(), PlotError> {
    if count > MAX_SERIES {
        return Err(PlotError(format!("{flag}: at most {MAX_SERIES} values, got {count}")));
    }
    Ok(())
}

/// The smallest and the largest plot, in pixels.
pub const SIZES: ((u32, u32), (u32, u32)) = ((200, 150), (8000, 8000));

/// An error unless `size` lies within [`SIZES`].
pub fn check_size(size: (u32, u32)) -> Result<(), PlotError> {
    let ((w0, h0), (w1, h1)) = SIZES;
    if (w0..=w1).contains(&size.0) && (h0..=h1).contains(&size.1) {
        return Ok(());
    }
    let (w, h) = size;
    Err(PlotError(format!("--size {w}x{h}: out of range, a plot is {w0}x{h0} to {w1}x{h1}")))
}

/// The default image size in pixels: small enough for a README.
pub const DEFAULT_SIZE: (u32, u32) = (640, 400);

/// How a curve is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Stroke {
    /// A solid line.
    #[default]
    Solid,
    /// A dashed line (reference curves).
    Dashed,
}

/// One curve: `(x, y)` points joined by lines, with its legend label.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The points, in order of `x`.
    pub points: Vec<(f64, f64)>,
    /// Solid or dashed.
    pub stroke: Stroke,
    /// Whether each point is also drawn as a dot (for a few discrete values).
    pub dots: bool,
    /// A palette index to share a colour with a related curve (default: the series' index).
    pub colour: Option<usize>,
}

impl Series {
    /// A solid curve.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), points, stroke: Stroke::Solid, dots: false, colour: None }
    }

    /// The same curve, dashed.
    pub fn dashed(self) -> Self {
        Series { stroke: Stroke::Dashed, ..self }
    }

    /// The same curve in palette colour `index`.
    pub fn coloured(self, index: usize) -> Self {
        Series { colour: Some(index), ..self }
    }

    /// The same curve with a dot at each point.
    pub fn with_dots(self) -> Self {
        Series { dots: true, ..self }
    }

    /// `y` at the point whose `x` is nearest to `x` (for tests and checks).
    pub fn y_near(&self, x: f64) -> Option<f64> {
        let nearest = self.points.iter().min_by(|a, b| (a.0 - x).abs().total_cmp(&(b.0 - x).abs()));
        nearest.map(|p| p.1)
    }
}

/// A vertical line at `x` (a cone angle, a threshold), drawn dashed grey.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Where.
    pub x: f64,
    /// The legend entry (markers with the same label share one).
    pub label: String,
}

/// Where a panel's legend box sits.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Legend {
    /// Upper right.
    #[default]
    UpperRight,
    /// Upper left.
    UpperLeft,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
    /// Halfway up the left side.
    MiddleLeft,
    /// The box's upper-left corner at this data point `(x, y)`.
    At(f64, f64),
}

/// One set of axes.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Panel {
    /// The x axis label, in the lecture's symbols.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Vertical marker lines.
    pub markers: Vec<Marker>,
    /// The x range shown (default: the data's).
    pub x_range: Option<(f64, f64)>,
    /// The y range shown (default: the data's, padded); curves are clipped to it.
    pub y_range: Option<(f64, f64)>,
    /// The legend's corner.
    pub legend: Legend,
}

/// A titled figure of one or more panels stacked vertically.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The title.
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PNG, rasterised with the bundled font.
    Png,
    /// SVG; text is left as text in `sans-serif`.
    Svg,
}

impl Format {
    /// The format named by a file's extension (`.png` or `.svg`).
    pub fn from_path(path: &Path) -> anyhow::Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => bail!("{}: plot output must end in .png or .svg", path.display()),
        }
    }
}

/// Draws `fig` to `path` (format from the extension) at `size` pixels, written through
/// a temporary file renamed into place ([`crate::output::write_atomic`]).
pub fn render(fig: &Figure, path: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let bytes = render_bytes(fig, Format::from_path(path)?, size)?;
    crate::output::write_atomic(path, |w| Ok(w.write_all(&bytes)?))
}

/// The encoded image of `fig` in `format`.
pub fn render_bytes(fig: &Figure, format: Format, size: (u32, u32)) -> anyhow::Result<Vec<u8>> {
    check_size(size)?;
    font::register()?;
    match format {
        Format::Png => draw::png(fig, size),
        Format::Svg => draw::svg(fig, size),
    }
}
