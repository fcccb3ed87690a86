//! The lecture's intensity levels: `n + 1` levels with a constant ratio `r` between
//! neighbours, `I_k = r^k I_0`, `r = (1/I_0)^(1/n)`, i.e. `I_k = I_0^((n−k)/n)`.

use super::{Figure, Legend, Panel, PlotError, Series};
use crate::display::levels::levels_ladder;

/// The monitor black level `I_0` and the number of steps `n` of the default plot.
pub const DEFAULT: (f32, u32) = (0.01, 16);

/// The largest `n` plotted (and printed by `illum levels`): 10,001 levels.
pub const MAX_N: u32 = 10_000;

/// `I_k = I_0^((n−k)/n)` for `k = 0..=n`, from [`crate::display::levels::levels_ladder`]
/// (the ladder the display stage quantises to).
pub fn ladder(i0: f32, n: u32) -> Result<Vec<f64>, PlotError> {
    // Checked here too so that the message names the command-line flags.
    if !(i0 > 0.0 && i0 < 1.0) {
        return Err(PlotError(format!("--i0 must lie strictly between 0 and 1, got {i0}")));
    }
    if !(1..=MAX_N).contains(&n) {
        return Err(PlotError(format!("-n must be in 1..={MAX_N}, got {n}")));
    }
    let ladder = levels_ladder(i0, n).map_err(|e| PlotError(e.to_string()))?;
    Ok(ladder.into_iter().map(f64::from).collect())
}

/// The ladder against `k`, and evenly spaced levels from `I_0` to 1 (dashed) for contrast.
pub fn levels_series(i0: f32, n: u32) -> Result<Vec<Series>, PlotError> {
    let ladder = ladder(i0, n)?;
    let geometric = ladder.iter().enumerate().map(|(k, &i)| (k as f64, i)).collect();
    let i0_f64 = f64::from(i0);
    let linear =
        (0..=n).map(|k| (k as f64, i0_f64 + (1.0 - i0_f64) * k as f64 / n as f64)).collect();
    let ladder = Series::new("Iₖ = I₀^((n−k)/n)", geometric);
    // Dots mark the levels while there are few enough to tell apart.
    let ladder = if n <= 64 { ladder.with_dots() } else { ladder };
    Ok(vec![ladder, Series::new("equal steps (not the lecture's)", linear).dashed()])
}

/// Two panels: `I_k` on a linear axis, and `log₁₀ I_k`, where the constant ratio is a line.
pub fn levels_figure(i0: f32, n: u32) -> Result<Figure, PlotError> {
    let series = levels_series(i0, n)?;
    let log = series
        .iter()
        .map(|s| Series {
            points: s.points.iter().map(|&(k, i)| (k, i.log10())).collect(),
            ..s.clone()
        })
        .collect();
    let x_range = Some((0.0, n as f64));
    let top = Panel {
        x_label: "level k".into(),
        y_label: "Iₖ".into(),
        series,
        x_range,
        y_range: Some((0.0, 1.05)),
        legend: Legend::UpperLeft,
        ..Panel::default()
    };
    let bottom = Panel {
        x_label: "level k".into(),
        y_label: "log₁₀ Iₖ".into(),
        series: log,
        x_range,
        legend: Legend::LowerRight,
        ..Panel::default()
    };
    let r = (1.0 / f64::from(i0)).powf(1.0 / n as f64);
    let title = format!("Intensity levels: I₀ = {i0}, n = {n}, ratio r = {r:.4}");
    Ok(Figure { title, panels: vec![top, bottom] })
}
