//! Warn's spotlight: the intensity `I_l cos^p γ` against the angle `γ` from the spot axis,
//! cut to zero outside the cone `γ > δ`.

use super::{Figure, Legend, Marker, Panel, PlotError, Series};
use crate::lighting::spot::{LightFrame, WarnSpot};
use glam::Vec3;

/// Exponents from a broad flood (1) to a tight beam (50).
pub const DEFAULT_EXPONENTS: [f64; 5] = [1.0, 2.0, 5.0, 10.0, 50.0];
/// The default cone half-angle `δ`, degrees.
pub const DEFAULT_CONE: f64 = 30.0;

/// `cos^p γ` (relative to `I_l`) for each exponent `p`, `γ` from −90° to 90° in `steps` steps,
/// with the cone `δ` degrees if given; computed by the renderer's [`WarnSpot::eval`].
pub fn spot_series(
    exponents: &[f64],
    cone: Option<f64>,
    steps: usize,
) -> Result<Vec<Series>, PlotError> {
    check(exponents, cone)?;
    let steps = steps.max(2);
    let series = exponents.iter().map(|&p| {
        let spot = WarnSpot {
            frame: LightFrame::new(Vec3::Z),
            exponent: p as f32,
            cos_cone: cone.map(|d| (d as f32).to_radians().cos()),
            flaps: None,
        };
        let points = (0..=steps)
            .map(|k| {
                let gamma = -90.0 + 180.0 * k as f64 / steps as f64;
                let (s, c) = (gamma as f32).to_radians().sin_cos();
                (gamma, spot.eval(Vec3::new(s, 0.0, c)) as f64)
            })
            .collect();
        Series::new(format!("p = {p}"), points)
    });
    Ok(series.collect())
}

fn check(exponents: &[f64], cone: Option<f64>) -> Result<(), PlotError> {
    if let Some(p) = exponents.iter().find(|p| !(p.is_finite() && **p >= 0.0)) {
        return Err(PlotError(format!("--exponents: each p must be ≥ 0, got {p}")));
    }
    if let Some(d) = cone.filter(|d| !(*d > 0.0 && *d <= 90.0)) {
        return Err(PlotError(format!("--cone must be in (0, 90] degrees, got {d}")));
    }
    Ok(())
}

/// The figure, with the cone's edges `γ = ±δ` marked.
pub fn spot_figure(exponents: &[f64], cone: Option<f64>) -> Result<Figure, PlotError> {
    super::check_series_count("--exponents", exponents.len())?;
    let series = spot_series(exponents, cone, 720)?;
    let markers = cone
        .map(|d| [-d, d].map(|x| Marker { x, label: format!("cone ±δ, δ = {d}°") }))
        .map(Vec::from)
        .unwrap_or_default();
    let panel = Panel {
        x_label: "γ (degrees), angle from the spot axis".into(),
        y_label: "I / Iₗ = cosᵖ γ".into(),
        series,
        markers,
        x_range: Some((-90.0, 90.0)),
        y_range: Some((0.0, 1.05)),
        legend: Legend::UpperRight,
    };
    let title = "Warn spotlight: intensity cosᵖ γ inside the cone γ ≤ δ".to_string();
    Ok(Figure { title, panels: vec![panel] })
}
