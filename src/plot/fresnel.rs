//! The specular-reflection coefficient `w(θ)` against the angle of incidence `θ`: the
//! Fresnel reflectance of dielectrics (from `η`) and of conductors (from `η + iκ`), as
//! computed by [`crate::lighting::fresnel`].

use super::{Figure, Legend, Panel, PlotError, Series};
use crate::lighting::fresnel::{conductor, dielectric, schlick, MetalIndex, METALS};

/// The plot's dielectrics: name and index of refraction `η` (seen from air).
pub const DEFAULT_DIELECTRICS: [(&str, f32); 3] =
    [("glass", 1.5), ("water", 1.33), ("diamond", 2.42)];

/// Which of a metal's three tabulated wavelengths to use (≈ red, green, blue).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Band {
    /// ≈ 650 nm.
    R,
    /// ≈ 550 nm.
    #[default]
    G,
    /// ≈ 450 nm.
    B,
}

/// The metal of [`METALS`] called `name` (case-insensitive).
pub fn metal(name: &str) -> Result<MetalIndex, PlotError> {
    METALS.iter().find(|m| m.name.eq_ignore_ascii_case(name)).copied().ok_or_else(|| {
        let known: Vec<&str> = METALS.iter().map(|m| m.name).collect();
        PlotError(format!("unknown metal `{name}` (known: {})", known.join(", ")))
    })
}

/// `w(θ)` for `θ` from 0° to 90° in `steps` steps: each dielectric `(name, η)` from air,
/// with Schlick's approximation dashed beside it if `with_schlick`, then each metal at `band`.
pub fn fresnel_series(
    dielectrics: &[(String, f32)],
    metals: &[MetalIndex],
    band: Band,
    with_schlick: bool,
    steps: usize,
) -> Result<Vec<Series>, PlotError> {
    if let Some((name, eta)) = dielectrics.iter().find(|(_, e)| !(e.is_finite() && *e > 0.0)) {
        return Err(PlotError(format!("{name}: η must be a positive index, got {eta}")));
    }
    let steps = steps.max(2);
    let mut series = Vec::new();
    for (d, (name, eta)) in dielectrics.iter().enumerate() {
        let exact = curve(steps, |c| dielectric(c, 1.0, *eta));
        series.push(Series::new(format!("{name}, η = {eta}"), exact).coloured(d));
        if with_schlick {
            let approx = curve(steps, |c| schlick(c, 1.0, *eta));
            series.push(Series::new(format!("{name}, Schlick"), approx).dashed().coloured(d));
        }
    }
    let c = band as usize;
    for (i, m) in metals.iter().enumerate() {
        let (eta, k, nm) = (m.eta[c], m.k[c], m.wavelength_nm[c]);
        let label = format!("{}, {eta} + {k}i ({nm:.0} nm)", m.name);
        let w = curve(steps, |cos| conductor(cos, eta, k));
        series.push(Series::new(label, w).coloured(dielectrics.len() + i));
    }
    Ok(series)
}

/// `(θ, w(cos θ))` for `θ` from 0° to 90° in `steps` steps.
fn curve(steps: usize, w: impl Fn(f32) -> f32) -> Vec<(f64, f64)> {
    (0..=steps)
        .map(|k| {
            let theta = 90.0 * k as f64 / steps as f64;
            (theta, w(theta.to_radians().cos() as f32) as f64)
        })
        .collect()
}

/// The figure of [`fresnel_series`].
pub fn fresnel_figure(
    dielectrics: &[(String, f32)],
    metals: &[MetalIndex],
    band: Band,
    with_schlick: bool,
) -> Result<Figure, PlotError> {
    super::check_series_count("--dielectrics", dielectrics.len())?;
    let panel = Panel {
        x_label: "θ (degrees), angle of incidence".into(),
        y_label: "w(θ), Fresnel reflectance".into(),
        series: fresnel_series(dielectrics, metals, band, with_schlick, 360)?,
        x_range: Some((0.0, 90.0)),
        y_range: Some((0.0, 1.02)),
        // Between the metals (w ≥ 0.6) and the dielectrics (w ≤ 0.2 below 50°).
        legend: Legend::At(3.0, 0.585),
        ..Panel::default()
    };
    let title = match metals.is_empty() {
        true => "Specular-reflection coefficient w(θ) of dielectrics (η)",
        false => "Specular-reflection coefficient w(θ): dielectrics (η) and metals (η + iκ)",
    };
    Ok(Figure { title: title.into(), panels: vec![panel] })
}
