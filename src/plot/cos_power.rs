//! The lecture's figure of `cos^n_s φ`: how the specular highlight narrows as `n_s` grows.

use super::{Figure, Legend, Panel, PlotError, Series};
use crate::lighting::specular::cos_power;

/// The lecture's exponents: from a dull surface (1) to a near mirror (200).
pub const DEFAULT_N_S: [f64; 6] = [1.0, 5.0, 10.0, 27.0, 100.0, 200.0];

/// `cos^n_s φ` for each `n_s`, `φ` from −90° to 90° in `steps` equal steps (degrees on x),
/// computed by the renderer's own [`cos_power`].
pub fn cos_power_series(n_s: &[f64], steps: usize) -> Vec<Series> {
    let steps = steps.max(2);
    n_s.iter()
        .map(|&n| {
            let points = (0..=steps)
                .map(|k| {
                    let phi = -90.0 + 180.0 * k as f64 / steps as f64;
                    (phi, cos_power(phi.to_radians().cos() as f32, n as f32) as f64)
                })
                .collect();
            Series::new(format!("nₛ = {n}"), points)
        })
        .collect()
}

/// The figure: one panel of [`cos_power_series`]; each `n_s` must be a number ≥ 0, as
/// the material key `ns` (a negative, infinite or NaN exponent has no curve to show).
pub fn cos_power_figure(n_s: &[f64]) -> Result<Figure, PlotError> {
    super::check_series_count("--ns", n_s.len())?;
    if let Some(n) = n_s.iter().find(|n| !(n.is_finite() && **n >= 0.0)) {
        return Err(PlotError(format!("--ns: each n_s must be a number ≥ 0, got {n}")));
    }
    let panel = Panel {
        x_label: "φ (degrees), angle between V and R".into(),
        y_label: "cosⁿˢ φ".into(),
        series: cos_power_series(n_s, 720),
        x_range: Some((-90.0, 90.0)),
        y_range: Some((0.0, 1.05)),
        legend: Legend::UpperRight,
        ..Panel::default()
    };
    Ok(Figure {
        title: "Specular reflection: cosⁿˢ φ for several nₛ".into(), panels: vec![panel]
    })
}
