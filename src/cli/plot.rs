//! `illum plot KIND ... [-o FILE]`: the lecture's curves as PNG or SVG.

use super::BadInput;
use clap::{Args, Subcommand};
use illum::lighting::attenuation::Attenuation;
use illum::lighting::fresnel::METALS;
use illum::plot::{
    self, attenuation, cos_power, fresnel, levels, scanline, spot, Figure, PlotError,
};
use std::path::PathBuf;

/// Arguments of `illum plot`.
#[derive(Args, Clone, Debug)]
pub struct PlotArgs {
    /// What to plot.
    #[command(subcommand)]
    pub kind: PlotKind,
    /// Output file, `.png` or `.svg` [default: KIND.png].
    #[arg(short, long, global = true)]
    pub output: Option<PathBuf>,
    /// Image size in pixels, WxH.
    #[arg(long, global = true, default_value = "640x400", value_parser = super::parse_size)]
    pub size: (u32, u32),
}

/// The plots.
#[derive(Subcommand, Clone, Debug)]
pub enum PlotKind {
    /// cos^n_s φ for several n_s, φ from −90° to 90° (the lecture's figure).
    CosPower {
        /// The exponents n_s, comma-separated.
        #[arg(allow_negative_numbers = true, long = "ns", value_delimiter = ',', default_values_t = cos_power::DEFAULT_N_S)]
        n_s: Vec<f64>,
    },
    /// The specular coefficient w(θ) (Fresnel reflectance) against the angle of incidence.
    Fresnel {
        /// Dielectrics as NAME=η (or just η), comma-separated
        /// [default: glass=1.5,water=1.33,diamond=2.42].
        #[arg(long, value_delimiter = ',', value_parser = parse_dielectric)]
        dielectrics: Vec<(String, f32)>,
        /// Metals from gold, silver, copper, aluminium, comma-separated, or `none` [default: all].
        #[arg(long, value_delimiter = ',')]
        metals: Vec<String>,
        /// Which of the metals' tabulated wavelengths (≈ 650, 550, 450 nm).
        #[arg(long, value_enum, default_value_t)]
        band: fresnel::Band,
        /// Also Schlick's approximation for each dielectric (dashed).
        #[arg(long)]
        schlick: bool,
    },
    /// f(d) = min(1, 1/(a0 + a1 d + a2 d²)), unclamped, and 1/d².
    Attenuation {
        /// a0, the constant term.
        #[arg(allow_negative_numbers = true, long, default_value_t = attenuation::DEFAULT.a0)]
        a0: f32,
        /// a1, the linear term.
        #[arg(allow_negative_numbers = true, long, default_value_t = attenuation::DEFAULT.a1)]
        a1: f32,
        /// a2, the quadratic term.
        #[arg(allow_negative_numbers = true, long, default_value_t = attenuation::DEFAULT.a2)]
        a2: f32,
        /// The largest distance d shown.
        #[arg(allow_negative_numbers = true, long, default_value_t = 10.0)]
        d_max: f64,
    },
    /// Warn spotlight intensity cos^p γ against γ, with the cone δ.
    Spot {
        /// The exponents p, comma-separated.
        #[arg(allow_negative_numbers = true, long, value_delimiter = ',', default_values_t = spot::DEFAULT_EXPONENTS)]
        exponents: Vec<f64>,
        /// The cone half-angle δ, degrees.
        #[arg(allow_negative_numbers = true, long, default_value_t = spot::DEFAULT_CONE, conflicts_with = "no_cone")]
        cone: f64,
        /// No cone: cos^p γ everywhere in front of the light.
        #[arg(long)]
        no_cone: bool,
    },
    /// The intensity levels I_k = I_0^((n−k)/n), k = 0..n.
    Levels {
        /// I_0, the monitor's black level, in (0, 1).
        #[arg(allow_negative_numbers = true, long, default_value_t = levels::DEFAULT.0)]
        i0: f32,
        /// n: the ladder has n + 1 levels.
        #[arg(short, default_value_t = levels::DEFAULT.1)]
        n: u32,
    },
    /// Intensity along one row of PNG images and its derivative (Mach bands).
    Scanline {
        /// The PNG images; each is one curve, labelled with its file name.
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// The row, 0 at the top.
        #[arg(long)]
        row: u32,
        /// Which intensity to follow.
        #[arg(long, value_enum, default_value_t)]
        channel: scanline::Channel,
        /// The first pixel column shown [default: 0].
        #[arg(long, requires = "to")]
        from: Option<u32>,
        /// The last pixel column shown [default: the last].
        #[arg(long, requires = "from")]
        to: Option<u32>,
        /// The derivative's central difference spans ±SPAN pixels (smooths 8-bit steps).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
        span: u32,
    },
}

impl PlotKind {
    /// The subcommand's name, for the default file name.
    pub fn name(&self) -> &'static str {
        match self {
            PlotKind::CosPower { .. } => "cos-power",
            PlotKind::Fresnel { .. } => "fresnel",
            PlotKind::Attenuation { .. } => "attenuation",
            PlotKind::Spot { .. } => "spot",
            PlotKind::Levels { .. } => "levels",
            PlotKind::Scanline { .. } => "scanline",
        }
    }

    /// The figure this plot draws.
    pub fn figure(&self) -> Result<Figure, PlotError> {
        match self {
            PlotKind::CosPower { n_s } => cos_power::cos_power_figure(n_s),
            PlotKind::Fresnel { dielectrics, metals, band, schlick } => {
                let dielectrics = if dielectrics.is_empty() {
                    fresnel::DEFAULT_DIELECTRICS.map(|(n, e)| (n.to_string(), e)).to_vec()
                } else {
                    dielectrics.clone()
                };
                let metals = match metals.as_slice() {
                    [] => METALS.to_vec(),
                    [none] if none == "none" => Vec::new(),
                    names => names.iter().map(|n| fresnel::metal(n)).collect::<Result<_, _>>()?,
                };
                fresnel::fresnel_figure(&dielectrics, &metals, *band, *schlick)
            }
            &PlotKind::Attenuation { a0, a1, a2, d_max } => {
                attenuation::attenuation_figure(Attenuation { a0, a1, a2, clamp: true }, d_max)
            }
            PlotKind::Spot { exponents, cone, no_cone } => {
                spot::spot_figure(exponents, (!no_cone).then_some(*cone))
            }
            &PlotKind::Levels { i0, n } => levels::levels_figure(i0, n),
            PlotKind::Scanline { images, row, channel, from, to, span } => {
                plot::check_series_count("the images", images.len())?;
                let profiles = images
                    .iter()
                    .map(|p| Ok((label(p), scanline::read_row(p, *row, *channel)?)))
                    .collect::<Result<Vec<_>, PlotError>>()?;
                let view = scanline::ScanlineView {
                    row: *row,
                    channel: *channel,
                    columns: from.zip(*to),
                    span: *span as usize,
                };
                scanline::scanline_figure(&profiles, view)
            }
        }
    }
}

/// `NAME=η` or `η`.
fn parse_dielectric(s: &str) -> Result<(String, f32), String> {
    let (name, eta) = s.split_once('=').unwrap_or(("dielectric", s));
    let eta = eta.trim().parse::<f32>().map_err(|_| format!("expected NAME=η or η, got {s:?}"))?;
    Ok((name.trim().to_string(), eta))
}

fn label(path: &std::path::Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into())
}

/// Runs `illum plot`: draws the figure and writes it.
pub fn run(args: &PlotArgs) -> anyhow::Result<()> {
    let output = args.output.clone().unwrap_or_else(|| format!("{}.png", args.kind.name()).into());
    plot::Format::from_path(&output).map_err(|e| BadInput(e.to_string()))?;
    plot::check_size(args.size).map_err(|e| BadInput(e.0))?;
    let figure = args.kind.figure().map_err(|e| BadInput(e.0))?;
    plot::render(&figure, &output, args.size)?;
    println!("wrote {}", output.display());
    Ok(())
}
