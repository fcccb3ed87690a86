//! `shade/jet.rs` on its own, through the scalar API only: second-order jets against
//! Bishop & Weimer's closed-form Taylor coefficients of `N·L/|N|`, against central
//! differences of the same functions evaluated in f64, and [`Forward`] differencing
//! against the polynomial it steps along a scanline.
//!
//! Tolerances are stated with `ε = f32::EPSILON = 2⁻²³`; each test says what bounds its
//! error and why the bound is well below what a wrong formula would give.

use illum::shade::jet::{Forward, Jet};
use illum::simd::{F32s, LANES};
use proptest::prelude::*;
use std::ops::{Add, Mul, Sub};

const EPS: f64 = f32::EPSILON as f64;

/// The six numbers of a jet, in the order `v, x, y, xx, xy, yy`.
fn parts(j: &Jet) -> [f64; 6] {
    [j.v, j.x, j.y, j.xx, j.xy, j.yy].map(f64::from)
}

const PART_NAMES: [&str; 6] = ["v", "x", "y", "xx", "xy", "yy"];

// ---- Bishop & Weimer's closed form ----

fn dot(u: [f64; 3], w: [f64; 3]) -> f64 {
    u[0] * w[0] + u[1] * w[1] + u[2] * w[2]
}

/// Bishop & Weimer's `T₀ … T₅` of `N·L/|N|` about (0, 0) for `N(x, y) = A x + B y + C`:
/// the expansion is `T₅x² + T₄xy + T₃y² + T₂x + T₁y + T₀`. Checked by expanding
/// `(c + ax + by)·(i + fx + hy + dx² + exy + gy²)^(−½)` with
/// `(1 + u)^(−½) ≈ 1 − u/2 + 3u²/8` to second order; the formulas are right as given.
///
/// With `sign = −1` and the absolute values of the dot products it gives each
/// coefficient's magnitude instead (every term counted positive), the scale that rounding
/// errors are relative to when terms cancel.
fn t_coefficients([a, b, c]: [f64; 3], [d, e, f, g, h, i]: [f64; 6], sign: f64) -> [f64; 6] {
    let s = sign;
    let r = i.sqrt();
    [
        c / r,
        (2.0 * b * i - s * c * h) / (2.0 * i * r),
        (2.0 * a * i - s * c * f) / (2.0 * i * r),
        (3.0 * c * h * h - s * 4.0 * c * g * i - s * 4.0 * b * h * i) / (8.0 * i * i * r),
        (3.0 * c * f * h - s * 2.0 * c * e * i - s * 2.0 * b * f * i - s * 2.0 * a * h * i)
            / (4.0 * i * i * r),
        (3.0 * c * f * f - s * 4.0 * c * d * i - s * 4.0 * a * f * i) / (8.0 * i * i * r),
    ]
}

/// The jet's `v, x, y, xx, xy, yy` as Bishop & Weimer's coefficients give them
/// (`f_xx = 2T₅`, `f_xy = T₄`, `f_yy = 2T₃`), with their magnitudes.
fn bishop_weimer(a: [f32; 3], b: [f32; 3], c: [f32; 3], l: [f32; 3]) -> ([f64; 6], [f64; 6]) {
    let [a, b, c, l] = [a, b, c, l].map(|v| v.map(f64::from));
    let abs = |v: [f64; 3]| v.map(f64::abs);
    let products = |dot: &dyn Fn([f64; 3], [f64; 3]) -> f64| {
        (
            [dot(l, a), dot(l, b), dot(l, c)],
            [dot(a, a), 2.0 * dot(a, b), 2.0 * dot(a, c), dot(b, b), 2.0 * dot(b, c), dot(c, c)],
        )
    };
    let (lin, quad) = products(&dot);
    let (lin_abs, quad_abs) = products(&|u, w| dot(abs(u), abs(w)));
    let to_jet = |t: [f64; 6]| [t[0], t[2], t[1], 2.0 * t[5], t[4], 2.0 * t[3]];
    (to_jet(t_coefficients(lin, quad, 1.0)), to_jet(t_coefficients(lin_abs, quad_abs, -1.0)))
}

/// `N·L/|N|` as fast Phong builds it: a linear jet per component of `N`, the dot products
/// by `*` and `+`, then `rsqrt` of `|N|²`.
fn n_dot_l_over_length(a: [f32; 3], b: [f32; 3], c: [f32; 3], l: [f32; 3]) -> Jet {
    let n = [0, 1, 2].map(|k| Jet::linear(c[k], a[k], b[k]));
    let n_dot_l = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    let n_dot_n = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    n_dot_l * n_dot_n.rsqrt()
}

#[test]
fn a_hand_expanded_case_fixes_the_closed_form_and_the_jet() {
    // N = (x + y, 0, 1), L = +Z: N·L/|N| = (1 + (x + y)²)^(−½) ≈ 1 − (x + y)²/2, so
    // f = 1, f_x = f_y = 0, f_xx = f_xy = f_yy = −1.
    let (a, b, c, l) = ([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
    let want = [1.0, 0.0, 0.0, -1.0, -1.0, -1.0];
    assert_eq!(bishop_weimer(a, b, c, l).0, want, "the closed form");
    assert_eq!(parts(&n_dot_l_over_length(a, b, c, l)), want, "the jet");
    // N = (x, 0, 1), L = +X: x(1 + x²)^(−½) ≈ x: only f_x = 1.
    let (a, l) = ([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let want = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(bishop_weimer(a, [0.0; 3], c, l).0, want, "the closed form");
    assert_eq!(parts(&n_dot_l_over_length(a, [0.0; 3], c, l)), want, "the jet");
}

fn vec3(range: std::ops::Range<f32>) -> impl Strategy<Value = [f32; 3]> {
    [range.clone(), range.clone(), range]
}

/// The jet's tolerance against the closed form, relative to each coefficient's magnitude
/// (its formula over absolute values, so that cancelling terms do not make a relative
/// tolerance meaningless): the jet takes about 40 f32 operations, each rounding by at most
/// ε/2. Measured over 200,000 random cases: at most 3.5 ε. 16 ε (1.9·10⁻⁶) leaves a
/// margin of four; a wrong term or factor is off by a large fraction of the magnitude.
const CLOSED_FORM_TOLERANCE: f64 = 16.0 * EPS;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_jet_of_n_dot_l_over_n_is_bishop_and_weimers_expansion(
        a in vec3(-1.0..1.0),
        b in vec3(-1.0..1.0),
        c in vec3(-1.0..1.0),
        l in vec3(-1.0..1.0),
    ) {
        let length = l.iter().map(|v| v * v).sum::<f32>().sqrt();
        prop_assume!(length > 0.1 && c.iter().map(|v| v * v).sum::<f32>() > 0.05);
        let l = l.map(|v| v / length);
        let jet = parts(&n_dot_l_over_length(a, b, c, l));
        let (want, magnitude) = bishop_weimer(a, b, c, l);
        for k in 0..6 {
            let error = (jet[k] - want[k]).abs();
            prop_assert!(
                error <= CLOSED_FORM_TOLERANCE * magnitude[k],
                "{}: jet {} vs closed form {} (error {:e}, magnitude {:e})",
                PART_NAMES[k], jet[k], want[k], error, magnitude[k]
            );
        }
    }
}

// ---- against central differences ----

/// What a composition needs: jets and f64 both have it.
trait Scalar: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    fn constant(c: f32) -> Self;
    fn times(self, k: f32) -> Self;
    fn recip(self) -> Self;
    fn rsqrt(self) -> Self;
    fn sqrt(self) -> Self;
    fn powf(self, p: f32) -> Self;
}

impl Scalar for Jet {
    fn constant(c: f32) -> Self {
        Jet::constant(c)
    }
    fn times(self, k: f32) -> Self {
        self * k
    }
    fn recip(self) -> Self {
        Jet::recip(self)
    }
    fn rsqrt(self) -> Self {
        Jet::rsqrt(self)
    }
    fn sqrt(self) -> Self {
        Jet::sqrt(self)
    }
    fn powf(self, p: f32) -> Self {
        Jet::powf(self, p)
    }
}

impl Scalar for f64 {
    fn constant(c: f32) -> Self {
        c as f64
    }
    fn times(self, k: f32) -> Self {
        self * k as f64
    }
    fn recip(self) -> Self {
        1.0 / self
    }
    fn rsqrt(self) -> Self {
        1.0 / f64::sqrt(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn powf(self, p: f32) -> Self {
        f64::powf(self, p as f64)
    }
}

const COMPOSITIONS: [&str; 7] = [
    "u·v·w",
    "2.5 u/v + 0.75",
    "u/|(u, v, w)|",
    "√(u·v) − w",
    "u^p / v",
    "(w·(u + v)^p)^(−½)·u − 0.75",
    "1/(u·u + v) · √w − u·w",
];

/// Compositions of the three linear functions `u, v, w` by every operation of [`Jet`].
fn composition<T: Scalar>(which: usize, [u, v, w]: [T; 3], p: f32) -> T {
    let k = T::constant(0.75);
    match which {
        0 => u * v * w,
        1 => (u * v.recip()).times(2.5) + k,
        2 => u * (u * u + v * v + w * w).rsqrt(),
        3 => (u * v).sqrt() - w,
        4 => u.powf(p) * v.recip(),
        5 => (w * (u + v).powf(p)).rsqrt() * u - k,
        6 => (u * u + v).recip() * w.sqrt() - u * w,
        _ => unreachable!(),
    }
}

/// The step of the central differences, `2⁻¹²` (exact in binary, so `±h` adds no error).
/// Their truncation error is `h²/6 |f'''|` for first and `h²/12 |f''''|` for second
/// derivatives, about 10⁻⁸ of the derivatives here; their rounding error in f64 is about
/// `4·2⁻⁵² |f| / h² ≈ 1.5·10⁻⁸ |f|`. Both are far below the f32 jet's own rounding.
const H: f64 = 1.0 / 4096.0;

/// The tolerance relative to the largest of the six numbers: the f32 jet's rounding over
/// up to about 60 operations, plus the differences' 10⁻⁸. Measured over 20,000 random
/// cases of every composition: at most 2.5·10⁻⁶. A wrong factor in any rule changes a
/// part by a good fraction of its size.
const DIFFERENCE_TOLERANCE: f64 = 1e-5;

/// `v, f_x, f_y, f_xx, f_xy, f_yy` of `f` at the origin by central differences.
fn central_differences(f: impl Fn(f64, f64) -> f64) -> [f64; 6] {
    let f0 = f(0.0, 0.0);
    [
        f0,
        (f(H, 0.0) - f(-H, 0.0)) / (2.0 * H),
        (f(0.0, H) - f(0.0, -H)) / (2.0 * H),
        (f(H, 0.0) - 2.0 * f0 + f(-H, 0.0)) / (H * H),
        (f(H, H) - f(H, -H) - f(-H, H) + f(-H, -H)) / (4.0 * H * H),
        (f(0.0, H) - 2.0 * f0 + f(0.0, -H)) / (H * H),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn jets_of_compositions_match_central_differences(
        values in vec3(0.5..2.0),
        slopes_x in vec3(-0.4..0.4),
        slopes_y in vec3(-0.4..0.4),
        p in -2.5f32..6.0,
    ) {
        let jets = [0, 1, 2].map(|k| Jet::linear(values[k], slopes_x[k], slopes_y[k]));
        for (which, name) in COMPOSITIONS.iter().enumerate() {
            let jet = parts(&composition(which, jets, p));
            let want = central_differences(|x, y| {
                let linear = [0, 1, 2].map(|k| {
                    values[k] as f64 + slopes_x[k] as f64 * x + slopes_y[k] as f64 * y
                });
                composition(which, linear, p)
            });
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for k in 0..6 {
                let error = (jet[k] - want[k]).abs();
                prop_assert!(
                    error <= DIFFERENCE_TOLERANCE * scale,
                    "{} (p = {}): {}: jet {} vs differences {} (error {:e}, scale {:e})",
                    name, p, PART_NAMES[k], jet[k], want[k], error, scale
                );
            }
        }
    }
}

// ---- forward differencing ----

/// The polynomial of `j` at `(dx, dy)` in f64: the value [`Forward`] should reproduce.
fn polynomial(j: &Jet, dx: f64, dy: f64) -> f64 {
    let [v, x, y, xx, xy, yy] = parts(j);
    v + x * dx + y * dy + 0.5 * xx * dx * dx + xy * dx * dy + 0.5 * yy * dy * dy
}

/// The sum of the polynomial's terms in absolute value at `(dx, dy)`: no value or
/// difference the stepping handles is larger (for `|dx| ≥ 1`).
fn magnitude(j: &Jet, dx: f64, dy: f64) -> f64 {
    let [v, x, y, xx, xy, yy] = parts(j).map(f64::abs);
    let (dx, dy) = (dx.abs().max(1.0), dy.abs());
    v + x * dx + y * dy + 0.5 * xx * dx * dx + xy * dx * dy + 0.5 * yy * dy * dy
}

/// The rounding bound of `k` steps from the start: every step rounds the value (by at
/// most ε/2 of a value ≤ M) and the difference (ε/2 of M), and a difference's error is
/// carried by every later step, so `k` steps err by at most about `(k + k²/2)·ε·M`; the
/// starting state's own error (`Jet::at`, a few ε M, carried `k` times) is covered by
/// counting `(k + 1)²` with a factor 4. Measured over 20,000 random scanlines of 64
/// pixels: at most 0.44 of this bound.
fn stepping_tolerance(k: u32, m: f64) -> f64 {
    let k = k as f64 + 1.0;
    4.0 * k * k * EPS * m
}

fn jet_strategy() -> impl Strategy<Value = Jet> {
    // About the sizes fast Phong sees per pixel: a value of order 1, slopes of a few
    // hundredths, second derivatives of a few thousandths.
    (-1.0f32..1.0, -0.05f32..0.05, -0.05f32..0.05, -2e-3f32..2e-3, -2e-3f32..2e-3, -2e-3f32..2e-3)
        .prop_map(|(v, x, y, xx, xy, yy)| Jet { v, x, y, xx, xy, yy })
}

#[test]
fn forward_differences_of_an_integer_polynomial_are_exact() {
    // Integer coefficients and offsets keep every value exact in f32, so stepping,
    // advancing and the lanes must all give exactly `Jet::at`.
    let j = Jet { v: 1.0, x: 2.0, y: -3.0, xx: 2.0, xy: 1.0, yy: 4.0 };
    let (dx, dy) = (-5.0, 2.0);
    let mut stepped = Forward::start(&j, dx, dy);
    for k in 0..40u32 {
        let want = j.at(dx + k as f32, dy);
        assert_eq!(want as f64, polynomial(&j, dx as f64 + k as f64, dy as f64));
        assert_eq!(stepped.value, want, "step {k}");
        let mut advanced = Forward::start(&j, dx, dy);
        advanced.advance(k, j.xx);
        assert_eq!(advanced, stepped, "advance({k})");
        let lanes = stepped.lanes(j.xx);
        for lane in 0..LANES {
            assert_eq!(lanes.lane(lane), j.at(dx + (k as usize + lane) as f32, dy), "lane {lane}");
        }
        stepped.step(j.xx);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn stepping_and_advancing_reproduce_the_polynomial(
        j in jet_strategy(),
        dx in -40.0f32..0.0,
        dy in -20.0f32..20.0,
        n in 1u32..=64,
    ) {
        let mut stepped = Forward::start(&j, dx, dy);
        for k in 0..=n {
            let at = dx as f64 + k as f64;
            let want = polynomial(&j, at, dy as f64);
            let tolerance = stepping_tolerance(k, magnitude(&j, at, dy as f64));
            let error = (stepped.value as f64 - want).abs();
            prop_assert!(error <= tolerance, "step {}: {} vs {} (error {:e} > {:e})",
                k, stepped.value, want, error, tolerance);
            let by_at = j.at(dx + k as f32, dy) as f64;
            prop_assert!((stepped.value as f64 - by_at).abs() <= tolerance,
                "step {}: {} vs Jet::at {}", k, stepped.value, by_at);
            let mut advanced = Forward::start(&j, dx, dy);
            advanced.advance(k, j.xx);
            let error = (advanced.value as f64 - want).abs();
            prop_assert!(error <= tolerance, "advance({}): {} vs {} (error {:e} > {:e})",
                k, advanced.value, want, error, tolerance);
            // The difference advanced too: one more step from either state agrees.
            let next = polynomial(&j, at + 1.0, dy as f64);
            let tolerance = stepping_tolerance(k + 1, magnitude(&j, at + 1.0, dy as f64));
            advanced.step(j.xx);
            prop_assert!((advanced.value as f64 - next).abs() <= tolerance,
                "advance({}) then step: {} vs {}", k, advanced.value, next);
            stepped.step(j.xx);
        }
    }

    #[test]
    fn lanes_group_by_group_reproduce_the_polynomial(
        j in jet_strategy(),
        dx in -40.0f32..0.0,
        dy in -20.0f32..20.0,
    ) {
        // As a scanline is shaded: LANES pixels from the lanes, then advance(LANES).
        let mut forward = Forward::start(&j, dx, dy);
        for group in 0..8u32 {
            let lanes: F32s = forward.lanes(j.xx);
            for lane in 0..LANES {
                let k = group * LANES as u32 + lane as u32;
                let at = dx as f64 + k as f64;
                let want = polynomial(&j, at, dy as f64);
                let tolerance = stepping_tolerance(k, magnitude(&j, at, dy as f64));
                let got = lanes.lane(lane) as f64;
                prop_assert!((got - want).abs() <= tolerance,
                    "pixel {}: lane {} gives {} vs {} (tolerance {:e})",
                    k, lane, got, want, tolerance);
            }
            forward.advance(LANES as u32, j.xx);
        }
    }
}
