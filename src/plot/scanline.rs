//! The intensity along one row of an image and its derivative: Gouraud shading's linear
//! interpolation gives a piecewise-linear profile whose slope jumps at polygon edges, which
//! the eye exaggerates into Mach bands; Phong shading's profile has no such jumps.

use super::{Figure, Legend, Panel, PlotError, Series};
use crate::input::{self, Kind};
use std::path::Path;

/// Which intensity of a pixel to follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Channel {
    /// `0.2126 R + 0.7152 G + 0.0722 B` of the stored values.
    #[default]
    Luma,
    /// Red.
    R,
    /// Green.
    G,
    /// Blue.
    B,
}

impl Channel {
    /// This intensity of a pixel's stored values `rgb` (each 0–1).
    pub fn of(self, rgb: [f64; 3]) -> f64 {
        match self {
            Channel::Luma => 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2],
            Channel::R => rgb[0],
            Channel::G => rgb[1],
            Channel::B => rgb[2],
        }
    }
}

/// The most bytes a PNG read by [`read_row`] may decode to (a 16384 × 16384 RGBA image).
pub const MAX_DECODED_BYTES: u64 = 16384 * 16384 * 4;

/// The stored values (0–1) of row `row` (0 = top) of the PNG at `path`, in `channel`.
pub fn read_row(path: &Path, row: u32, channel: Channel) -> Result<Vec<f64>, PlotError> {
    let fail = |e: &dyn std::fmt::Display| PlotError(format!("{}: {e}", path.display()));
    let bytes = input::read(path, Kind::Image).map_err(|e| PlotError(e.to_string()))?;
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(|e| fail(&e))?;
    let size = reader.output_buffer_size().ok_or_else(|| fail(&"too large to decode"))?;
    if size as u64 > MAX_DECODED_BYTES {
        return Err(fail(&format!("decodes to {size} bytes, more than {MAX_DECODED_BYTES}")));
    }
    let mut buf = vec![0; size];
    let frame = reader.next_frame(&mut buf).map_err(|e| fail(&e))?;
    if row >= frame.height {
        let h = frame.height;
        return Err(fail(&format!("row {row} is outside the image (rows 0..{h})")));
    }
    let samples = reader.output_color_type().0.samples();
    let line = &buf[row as usize * frame.line_size..][..frame.width as usize * samples];
    let pixel = |p: &[u8]| match samples {
        1 | 2 => [p[0]; 3],
        _ => [p[0], p[1], p[2]],
    };
    Ok(line.chunks(samples).map(|p| channel.of(pixel(p).map(|v| v as f64 / 255.0))).collect())
}

/// `dI/dx ≈ (I[x+h] − I[x−h]) / 2h`, the central difference over `h` pixels each side
/// (cut short at the ends of the row). A larger `h` averages out 8-bit quantisation steps.
pub fn derivative(intensity: &[f64], h: usize) -> Vec<f64> {
    let n = intensity.len();
    let h = h.max(1);
    (0..n)
        .map(|x| {
            let (a, b) = (x.saturating_sub(h), (x + h).min(n - 1));
            if b > a {
                (intensity[b] - intensity[a]) / (b - a) as f64
            } else {
                0.0
            }
        })
        .collect()
}

/// The intensity and derivative series of one profile, labelled `label`, kept to the pixel
/// columns `x0..=x1` (the derivative uses the neighbours outside them).
pub fn profile_series(
    label: &str,
    intensity: &[f64],
    (x0, x1): (u32, u32),
    h: usize,
) -> (Series, Series) {
    let points = |v: &[f64]| {
        let within = |x: &usize| (x0 as usize..=x1 as usize).contains(x);
        v.iter().enumerate().filter(|(x, _)| within(x)).map(|(x, &y)| (x as f64, y)).collect()
    };
    (Series::new(label, points(intensity)), Series::new(label, points(&derivative(intensity, h))))
}

/// How a scanline is plotted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ScanlineView {
    /// The row, 0 at the top (for the title).
    pub row: u32,
    /// Which intensity.
    pub channel: Channel,
    /// The pixel columns `x0..=x1` shown (default: the whole row).
    pub columns: Option<(u32, u32)>,
    /// The half-width `h` of the derivative's central difference (at least 1).
    pub span: usize,
}

/// Two panels: the profiles of every `(label, intensity)` and their derivatives. The
/// columns must lie within every row.
pub fn scanline_figure(
    profiles: &[(String, Vec<f64>)],
    view: ScanlineView,
) -> Result<Figure, PlotError> {
    let ScanlineView { row, channel, columns, span } = view;
    let width = profiles.iter().map(|(_, i)| i.len()).min().unwrap_or(0) as u32;
    if width == 0 {
        return Err(PlotError("scanline: no image row to plot".into()));
    }
    let (x0, x1) = columns.unwrap_or((0, width - 1));
    if x0 >= x1 || x1 >= width {
        let last = width - 1;
        return Err(PlotError(format!("columns {x0}..{x1} must satisfy 0 ≤ from < to ≤ {last}")));
    }
    let (values, mut slopes): (Vec<_>, Vec<Series>) =
        profiles.iter().map(|(l, i)| profile_series(l, i, (x0, x1), span)).unzip();
    // The top panel's legend names the curves for both panels.
    slopes.iter_mut().for_each(|s| s.label.clear());
    let x_range = Some((x0 as f64, x1 as f64));
    let top = Panel {
        x_label: "x (pixel)".into(),
        y_label: "I (stored value)".into(),
        series: values,
        x_range,
        legend: Legend::UpperRight,
        ..Panel::default()
    };
    let bottom = Panel {
        x_label: "x (pixel)".into(),
        y_label: if span > 1 { format!("dI/dx (over ±{span} px)") } else { "dI/dx".into() },
        series: slopes,
        x_range,
        legend: Legend::UpperRight,
        ..Panel::default()
    };
    let name = format!("{channel:?}").to_lowercase();
    let title = format!("Scanline {row} ({name}): intensity and its derivative (Mach bands)");
    Ok(Figure { title, panels: vec![top, bottom] })
}
