//! `x^n` on `[0, 1]` by table, for the inner loops' specular and spot powers.

use super::real::Real;
use crate::simd::F32s;

/// Samples of `x^n` at `x = k/SIZE`, read with linear interpolation. For `n ≥ 2` the error
/// is at most `n(n−1)/(8·SIZE²)` (the interpolation bound with `|f''| ≤ n(n−1)` on
/// `[0, 1]`): `7.4·10⁻⁵` at `n = 100`, below 1/255 up to `n ≈ 750`. For `n < 2`, where
/// `f''` is unbounded near 0, `powf` is used instead.
pub struct PowTable {
    n: f32,
    table: Vec<f32>,
}

/// Intervals in the table (the table has `SIZE + 2` entries, 16 KiB).
pub const SIZE: usize = 4096;

impl PowTable {
    /// No table: `x^n` by `powf` at every read, the exact reference of the tabled model.
    pub fn exact(n: f32) -> Self {
        PowTable { n, table: Vec::new() }
    }

    /// The exponent `n`.
    pub fn exponent(&self) -> f32 {
        self.n
    }

    /// The table for exponent `n ≥ 0`.
    pub fn new(n: f32) -> Self {
        let table = if n < 2.0 {
            Vec::new()
        } else {
            (0..=SIZE + 1).map(|k| (k.min(SIZE) as f32 / SIZE as f32).powf(n)).collect()
        };
        PowTable { n, table }
    }

    /// `x^n`, with `x` clamped to `[0, 1]` (0 for `x ≤ 0`, as the model cuts off).
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        if x <= 0.0 {
            return 0.0;
        }
        if self.table.is_empty() {
            return x.min(1.0).powf(self.n);
        }
        let t = x.min(1.0) * SIZE as f32;
        let k = t as usize;
        let frac = t - k as f32;
        let (a, b) = (self.table[k], self.table[k + 1]);
        a + (b - a) * frac
    }

    /// `x^n` by table ([`PowTable::eval`]) in all lanes, lane for lane the same arithmetic.
    #[inline(always)]
    pub fn eval_wide(&self, x: F32s) -> F32s {
        let zero = F32s::splat(0.0);
        // As the scalar test `x <= 0`: a NaN lane counts as positive and reads x^n at 1.
        let positive = !x.le(zero);
        if !positive.any() {
            return zero;
        }
        let x = x.min(F32s::splat(1.0)); // NaN lanes become 1 here
        if self.table.is_empty() {
            return positive.select(F32s::from_array(x.to_array().map(|x| x.powf(self.n))), zero);
        }
        let t = x.max(zero) * F32s::splat(SIZE as f32);
        positive.select(F32s::lerp_table(&self.table, t), zero)
    }
}

/// A number type a [`PowTable`] is read in: one value ([`PowTable::eval`]) or lanes
/// ([`PowTable::eval_wide`]).
pub trait TableRead: Real {
    /// `x^n` from `table`.
    fn read(table: &PowTable, x: Self) -> Self;
}

impl TableRead for f32 {
    #[inline(always)]
    fn read(table: &PowTable, x: f32) -> f32 {
        table.eval(x)
    }
}

impl TableRead for F32s {
    #[inline(always)]
    fn read(table: &PowTable, x: F32s) -> F32s {
        table.eval_wide(x)
    }
}
