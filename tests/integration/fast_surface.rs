//! The per-pixel evaluator (`TabledSurface`, power tables) against the scalar reference
//! (`Surface::eval`): the same model within the tables' stated interpolation bound.

use glam::Vec3;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::pow_table::{PowTable, MAX_SQUARED, SIZE};
use illum::lighting::spot::{Flaps, LightFrame, Range, WarnSpot};
use illum::lighting::{Illumination, Light, Material, Rgb, SpecularForm, TabledSurface};
use proptest::prelude::*;

fn illumination(form: SpecularForm) -> Illumination {
    Illumination {
        i_a: Rgb::splat(0.1),
        form,
        lights: vec![
            Light::point(
                Vec3::new(2.0, 3.0, 1.0),
                Rgb::new(1.0, 0.9, 0.8),
                Attenuation { a0: 0.5, a1: 0.1, a2: 0.05, clamp: true },
            ),
            Light::directional(Vec3::new(-0.2, -1.0, -0.3).normalize(), Rgb::splat(0.3)),
            Light::spot(
                Vec3::new(-1.0, 2.0, 2.0),
                Rgb::new(0.5, 0.6, 0.9),
                Attenuation::NONE,
                WarnSpot {
                    frame: LightFrame::new(Vec3::new(1.0, -2.0, -2.0)),
                    exponent: 12.0,
                    cos_cone: Some(30f32.to_radians().cos()),
                    flaps: Some(Flaps { x: Some(Range { min: -1.0, max: 1.0 }), y: None, z: None }),
                },
            ),
        ],
    }
}

/// The table's stated bound `n(n−1)/(8·SIZE²)` for `n ≥ 2` (below that `powf` is used).
fn bound(n: f32) -> f32 {
    if n < 2.0 {
        0.0
    } else {
        n * (n - 1.0) / (8.0 * (SIZE * SIZE) as f32)
    }
}

proptest! {
    #[test]
    fn fast_surface_matches_reference(
        px in -1.0f32..1.0, py in -1.0f32..1.0, pz in -1.0f32..1.0,
        nx in -1.0f32..1.0, ny in -1.0f32..1.0, nz in -1.0f32..1.0,
        n_s in 1.0f32..200.0, phong_form in any::<bool>(),
    ) {
        let n = Vec3::new(nx, ny, nz);
        prop_assume!(n.length() > 0.1);
        let (p, n) = (Vec3::new(px, py, pz), n.normalize());
        let form = if phong_form { SpecularForm::Phong } else { SpecularForm::Blinn };
        let illum = illumination(form);
        let m = Material { n_s, k_s: Rgb::splat(0.6), ..Material::default() };
        let reference = illum.surface(&m);
        let fast = TabledSurface::new(&reference);
        let v = (Vec3::new(0.0, 1.0, 4.0) - p).normalize();
        let (want, got) = (reference.eval(p, n, v), fast.eval(p, n, v));
        // Each light's specular and spot powers may each be off by their table bound.
        let tol = 3.0 * (bound(n_s) + bound(12.0)) + 1e-5;
        prop_assert!((want - got).abs().max_element() <= tol, "{want} vs {got}, tol {tol}");
    }

    #[test]
    fn pow_table_within_its_bound(x in prop_oneof![0.0f32..0.001, 0.0f32..1.0], n in 0.0f32..500.0) {
        let t = PowTable::new(n);
        prop_assert!((t.eval(x) - x.powf(n)).abs() <= bound(n) + 1e-6);
    }

    /// A whole exponent is raised by repeated squaring: within `n·2⁻²⁴` of `x^n` relative
    /// (one rounding a product, at most `n − 1` of them in effect), or 0 where `x^n` is
    /// below the normal range.
    #[test]
    fn whole_powers_within_their_bound(
        x in prop_oneof![0.0f32..0.01, 0.0f32..1.0, 0.99f32..1.0],
        n in prop_oneof![1u32..=64, 1u32..=2000, Just(MAX_SQUARED)],
    ) {
        let want = (x as f64).powi(n as i32);
        let got = PowTable::new(n as f32).eval(x) as f64;
        let tol = want * n as f64 * f64::from(f32::EPSILON) / 2.0 + f64::from(f32::MIN_POSITIVE);
        prop_assert!((got - want).abs() <= tol, "{}^{}: {} vs {}", x, n, got, want);
    }
}

/// Repeated squaring is exact where the products are (powers of two, down to `2⁻¹²⁶`),
/// gives 0 below the cut `2^(−126/n)` and the normal value just above it.
#[test]
fn whole_powers_exact_on_powers_of_two_and_cut_below_the_normal_range() {
    for n in [1u32, 2, 3, 8, 32, 100, 126] {
        let t = PowTable::new(n as f32);
        assert_eq!(t.eval(0.5), 0.5f32.powi(n as i32), "0.5^{n}");
        assert_eq!(t.eval(1.0), 1.0);
        assert_eq!(t.eval(2.0), 1.0, "x clamped to 1");
        assert_eq!(t.eval(-0.5), 0.0);
    }
    assert_eq!(PowTable::new(127.0).eval(0.5), 0.0, "2^-127 is subnormal");
    let t = PowTable::new(32.0);
    let cut = (-126.0f64 / 32.0).exp2() as f32;
    assert_eq!(t.eval(cut * 0.999), 0.0);
    let above = t.eval(cut * 1.001);
    assert!((f32::MIN_POSITIVE..1.1 * f32::MIN_POSITIVE).contains(&above), "{above}");
}
