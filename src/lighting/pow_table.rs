//! `x^n` on `[0, 1]` for the inner loops' specular and spot powers: by repeated squaring
//! for a whole exponent, else by table.

use super::real::Real;
use crate::simd::F32s;

/// `x^n` for `x` in `[0, 1]`, prepared once per exponent, read the same way in one value
/// and in lanes:
///
/// - a whole `n` in `1..=`[`MAX_SQUARED`] (the usual `n_s = 10, 32, 100`, a spot's
///   `p = 8`) by repeated squaring, at most `2 log₂ n` multiplications and no memory read.
///   Each product rounds once, so the relative error is at most about `(n − 1)·2⁻²⁴`
///   (`6·10⁻⁶` at `n = 100`); below `2^(−126/n)`, where `x^n` would leave the normal
///   range, it gives 0 (an error under `1.2·10⁻³⁸`).
/// - any other `n ≥ 2` from samples of `x^n` at `x = k/SIZE`, read with linear
///   interpolation. The error is at most `n(n−1)/(8·SIZE²)` (the interpolation bound with
///   `|f''| ≤ n(n−1)` on `[0, 1]`): `7.4·10⁻⁵` at `n = 100`, below 1/255 up to `n ≈ 750`.
/// - `n < 2`, where `f''` is unbounded near 0: `powf`.
pub struct PowTable {
    n: f32,
    form: Form,
}

/// How a [`PowTable`] raises to its power.
enum Form {
    /// `powf` at every read.
    Powf,
    /// Samples at `k/SIZE`, `SIZE + 2` of them.
    Table(Vec<f32>),
    /// Repeated squaring by the whole exponent; `x < cut` gives 0.
    Squares { n: u32, cut: f32 },
}

/// Intervals in a table (it has `SIZE + 2` entries, 16 KiB).
pub const SIZE: usize = 4096;

/// The largest whole exponent raised by repeated squaring (at most 32 multiplications).
pub const MAX_SQUARED: u32 = 1 << 16;

impl PowTable {
    /// No table: `x^n` by `powf` at every read, the exact reference of the tabled model.
    pub fn exact(n: f32) -> Self {
        PowTable { n, form: Form::Powf }
    }

    /// The exponent `n`.
    pub fn exponent(&self) -> f32 {
        self.n
    }

    /// `x^n` for exponent `n ≥ 0`, in the cheapest of the three forms that holds its bound.
    pub fn new(n: f32) -> Self {
        let form = if n.fract() == 0.0 && (1.0..=MAX_SQUARED as f32).contains(&n) {
            // 2^(−126/n): the least x whose n-th power is a normal f32.
            Form::Squares { n: n as u32, cut: (-126.0 / n as f64).exp2() as f32 }
        } else if n < 2.0 {
            Form::Powf
        } else {
            Form::Table(
                (0..=SIZE + 1).map(|k| (k.min(SIZE) as f32 / SIZE as f32).powf(n)).collect(),
            )
        };
        PowTable { n, form }
    }

    /// `x^n`, with `x` clamped to `[0, 1]` (0 for `x ≤ 0`, as the model cuts off).
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        if x <= 0.0 {
            return 0.0;
        }
        let x = x.min(1.0);
        match &self.form {
            Form::Powf => x.powf(self.n),
            Form::Table(table) => {
                let t = x * SIZE as f32;
                let k = t as usize;
                let frac = t - k as f32;
                let (a, b) = (table[k], table[k + 1]);
                a + (b - a) * frac
            }
            Form::Squares { n, cut } if x < *cut => 0.0,
            Form::Squares { n, .. } => power_by_squaring(x, *n),
        }
    }

    /// `x^n` ([`PowTable::eval`]) in all lanes, lane for lane the same arithmetic.
    #[inline(always)]
    pub fn eval_wide(&self, x: F32s) -> F32s {
        let zero = F32s::splat(0.0);
        // As the scalar test `x <= 0`: a NaN lane counts as positive and reads x^n at 1.
        let positive = !x.le(zero);
        if !positive.any() {
            return zero;
        }
        let x = x.min(F32s::splat(1.0)); // NaN lanes become 1 here
        let power = match &self.form {
            Form::Powf => F32s::from_array(x.to_array().map(|x| x.powf(self.n))),
            Form::Table(table) => F32s::lerp_table(table, x.max(zero) * F32s::splat(SIZE as f32)),
            Form::Squares { n, cut } => {
                x.lt(F32s::splat(*cut)).select(zero, power_by_squaring(x, *n))
            }
        };
        positive.select(power, zero)
    }
}

/// `x^n` by repeated squaring (`n ≥ 1`): `x^(2^j)` for each bit `j` of `n`, the set ones
/// multiplied together from the lowest up — the same products in the same order in every
/// number type.
#[inline(always)]
fn power_by_squaring<T: Real>(x: T, n: u32) -> T {
    let (mut square, mut rest) = (x, n);
    while rest & 1 == 0 {
        square = square * square;
        rest >>= 1;
    }
    let mut power = square;
    rest >>= 1;
    while rest != 0 {
        square = square * square;
        if rest & 1 == 1 {
            power = power * square;
        }
        rest >>= 1;
    }
    power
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
