//! The lecture's intensity levels: n + 1 levels whose successive ratios are constant,
//!
//! I_1/I_0 = I_2/I_1 = … = I_n/I_(n−1) = r,  I_k = r^k I_0,  I_n = 1 ⇒ r = (1/I_0)^(1/n),
//! so I_k = I_0^((n−k)/n).
//!
//! I_0 is the monitor's black level (0.005 to about 0.025): the lowest level still shows
//! some light. Equal ratios look like equal steps to the eye, which is why the lecture
//! asks that 0.20 → 0.22 look like 0.40 → 0.44 (the
//! slides print 0.88; the constant-ratio rule gives 0.44).

use super::DisplayError;
use std::io::{self, Write};

/// Checks a black level: 0 < I_0 < 1.
pub fn check_i0(i0: f32) -> Result<(), DisplayError> {
    if i0 > 0.0 && i0 < 1.0 {
        Ok(())
    } else {
        Err(DisplayError::BlackLevel { value: i0 })
    }
}

/// Checks a level count: n ≥ 1.
pub fn check_n(n: u32) -> Result<(), DisplayError> {
    if n >= 1 {
        Ok(())
    } else {
        Err(DisplayError::TooFewLevels { n })
    }
}

/// The ratio between successive levels, r = (1/I_0)^(1/n).
pub fn ratio(i0: f32, n: u32) -> f64 {
    (1.0 / i0 as f64).powf(1.0 / n as f64)
}

/// The ladder I_0, I_1, …, I_n with I_k = I_0^((n−k)/n); I_n is exactly 1 and the first
/// entry exactly I_0.
pub fn levels_ladder(i0: f32, n: u32) -> Result<Vec<f32>, DisplayError> {
    Ok(ladder_f64(i0, n)?.into_iter().map(|i| i as f32).collect())
}

fn ladder_f64(i0: f32, n: u32) -> Result<Vec<f64>, DisplayError> {
    check_i0(i0)?;
    check_n(n)?;
    let i0 = i0 as f64;
    Ok((0..=n).map(|k| i0.powf((n - k) as f64 / n as f64)).collect())
}

/// The level k whose I_k is nearest to `i` in the ratio sense (nearest in log I):
/// k = round(n (1 − ln I / ln I_0)), clamped to 0..=n. The boundary between k and k + 1
/// is the geometric mean √(I_k I_(k+1)); a value exactly on it goes up. Every I ≤ I_0
/// (and NaN) maps to level 0, every I ≥ 1 to level n. Assumes a valid `i0` and `n`.
pub fn nearest_level(i: f32, i0: f32, n: u32) -> u32 {
    if i.is_nan() || i <= i0 {
        return 0;
    }
    let t = n as f64 * (1.0 - (i as f64).ln() / (i0 as f64).ln());
    t.round().clamp(0.0, n as f64) as u32
}

/// Prints the ladder as a table: k, I_k and the ratio I_k / I_(k−1).
pub fn write_ladder(w: &mut impl Write, i0: f32, n: u32) -> io::Result<()> {
    let ladder = ladder_f64(i0, n).map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))?;
    writeln!(w, "# I_k = r^k I_0 = I_0^((n-k)/n), r = (1/I_0)^(1/n)")?;
    writeln!(w, "# I_0 = {i0}, n = {n}, r = {:.8}", ratio(i0, n))?;
    writeln!(w, "# {:>5} {:>14} {:>14}", "k", "I_k", "I_k/I_(k-1)")?;
    for (k, i_k) in ladder.iter().enumerate() {
        let r = if k == 0 { "-".to_string() } else { format!("{:.8}", i_k / ladder[k - 1]) };
        writeln!(w, "  {k:>5} {i_k:>14.8} {r:>14}")?;
    }
    Ok(())
}
