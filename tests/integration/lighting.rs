//! Closed-form tests of every formula in `illum::lighting` (lecture: "Basic Illumination
//! Model", "Phong Model", "Warn Model", "Intensity Attenuation", "Color Consideration").
//!
//! Each expected value is worked out by hand in the test from the lecture's equation, never
//! taken from the library. Tolerances: `EPS = 1e-6` absolute for single f32 operations on
//! values of order 1 (a few ulp), `TOL = 1e-5` for chains of operations such as
//! normalisations and `powf` (whose relative error grows with `n_s`).

use approx::assert_relative_eq;
use glam::Vec3;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::colour::SurfaceColour;
use illum::lighting::diffuse::lambert;
use illum::lighting::spot::{Flaps, LightFrame, Range, WarnSpot};
use illum::lighting::{ambient::Ambient, specular};
use illum::lighting::{Illumination, Light, Material, ReflectionModel, Rgb, SpecularForm};
use proptest::prelude::*;

/// Tolerance for a single f32 operation on values of order 1.
const EPS: f32 = 1e-6;
/// Tolerance for chains of f32 operations (normalise, `powf`).
const TOL: f32 = 1e-5;

/// `cos` of an angle in degrees, in f64 so the expected value is more exact than the code.
fn cosd(deg: f64) -> f32 {
    deg.to_radians().cos() as f32
}

/// `sin` of an angle in degrees.
fn sind(deg: f64) -> f32 {
    deg.to_radians().sin() as f32
}

/// `cos^n γ` in f64, rounded to f32.
fn cos_pow(deg: f64, n: f64) -> f32 {
    deg.to_radians().cos().powf(n) as f32
}

/// The unit vector in the x-y plane at `deg` from +Y toward +X (a normal `N = +Y`).
fn in_plane(deg: f64) -> Vec3 {
    Vec3::new(sind(deg), cosd(deg), 0.0)
}

/// Asserts two vectors agree component-wise within `eps`.
fn assert_vec_eq(got: Vec3, want: Vec3, eps: f32) {
    assert!((got - want).abs().max_element() <= eps, "got {got:?}, want {want:?} (±{eps})");
}

// ---------------------------------------------------------------------------------------
// Ambient and Lambert
// ---------------------------------------------------------------------------------------

#[test]
fn ambient_is_ka_times_ia_per_channel() {
    let ambient = Ambient { i_a: Rgb::new(0.2, 0.5, 1.0) };
    let got = ambient.eval(Rgb::new(0.5, 0.4, 0.1));
    // k_aR I_aR = 0.1, k_aG I_aG = 0.2, k_aB I_aB = 0.1
    assert_vec_eq(got, Rgb::new(0.1, 0.2, 0.1), EPS);
}

#[test]
fn lambert_at_60_degrees_is_half_kd_il_per_channel() {
    let n = Vec3::Y;
    let l = in_plane(60.0);
    let k_d = Rgb::new(0.8, 0.4, 0.2);
    let i_l = Rgb::new(1.0, 0.5, 2.0);
    let got = lambert(k_d, i_l, n.dot(l));
    // cos 60° = 0.5: (0.5·0.8·1, 0.5·0.4·0.5, 0.5·0.2·2)
    assert_vec_eq(got, Rgb::new(0.4, 0.1, 0.2), EPS);
}

#[test]
fn lambert_at_90_degrees_and_beyond_is_zero() {
    let k_d = Rgb::new(0.8, 0.4, 0.2);
    let i_l = Rgb::ONE;
    // θ = 90° exactly: L = X (in_plane(90) would carry cos 90° ≈ 6e-17 from rounding).
    assert_eq!(lambert(k_d, i_l, Vec3::Y.dot(Vec3::X)), Rgb::ZERO);
    for deg in [90.5, 91.0, 120.0, 180.0] {
        let n_dot_l = Vec3::Y.dot(in_plane(deg));
        assert_eq!(lambert(k_d, i_l, n_dot_l), Rgb::ZERO, "θ = {deg}°");
    }
}

#[test]
fn lambert_follows_cosine_law_at_several_angles() {
    let k_d = Rgb::new(0.9, 0.6, 0.3);
    let i_l = Rgb::new(0.7, 1.0, 0.4);
    for deg in [0.0, 15.0, 30.0, 45.0, 75.0, 89.0] {
        let got = lambert(k_d, i_l, Vec3::Y.dot(in_plane(deg)));
        let c = cosd(deg);
        let want = Rgb::new(0.9 * 0.7 * c, 0.6 * c, 0.3 * 0.4 * c);
        assert_vec_eq(got, want, EPS);
    }
}

// ---------------------------------------------------------------------------------------
// R, H and the specular factors
// ---------------------------------------------------------------------------------------

#[test]
fn reflect_matches_hand_computed_vectors() {
    // N = Y, L = (0.6, 0.8, 0): N·L = 0.8, R = 1.6 N − L = (−0.6, 0.8, 0).
    let r = specular::reflect(Vec3::Y, Vec3::new(0.6, 0.8, 0.0));
    assert_vec_eq(r, Vec3::new(-0.6, 0.8, 0.0), EPS);
    assert_relative_eq!(r.length(), 1.0, epsilon = EPS);

    // N = (0, 0.6, 0.8), L = Z: N·L = 0.8, R = 1.6 (0, 0.6, 0.8) − Z = (0, 0.96, 0.28).
    let r = specular::reflect(Vec3::new(0.0, 0.6, 0.8), Vec3::Z);
    assert_vec_eq(r, Vec3::new(0.0, 0.96, 0.28), EPS);
    assert_relative_eq!(r.length(), 1.0, epsilon = EPS);

    // N = (1, 2, 2)/3, L = X: N·L = 1/3, R = (2/9)(1, 2, 2) − X = (−7/9, 4/9, 4/9).
    let r = specular::reflect(Vec3::new(1.0, 2.0, 2.0) / 3.0, Vec3::X);
    assert_vec_eq(r, Vec3::new(-7.0, 4.0, 4.0) / 9.0, EPS);
    assert_relative_eq!(r.length(), 1.0, epsilon = EPS);
}

#[test]
fn reflect_satisfies_r_plus_l_equals_2_n_dot_l_n() {
    // The lecture's defining relation R + L = (2 N·L) N.
    let n = Vec3::new(2.0, 3.0, 6.0) / 7.0;
    let l = Vec3::new(0.0, 0.6, 0.8);
    let r = specular::reflect(n, l);
    // N·L = (1.8 + 4.8)/7 = 6.6/7
    assert_vec_eq(r + l, 2.0 * (6.6 / 7.0) * n, EPS);
}

#[test]
fn halfway_matches_hand_computed_vectors() {
    // L = X, V = Y: H = (1, 1, 0)/√2.
    let h = specular::halfway(Vec3::X, Vec3::Y);
    let s = std::f32::consts::FRAC_1_SQRT_2;
    assert_vec_eq(h, Vec3::new(s, s, 0.0), EPS);

    // L = (0.6, 0.8, 0), V = Z: L + V = (0.6, 0.8, 1), |L + V| = √2.
    let h = specular::halfway(Vec3::new(0.6, 0.8, 0.0), Vec3::Z);
    assert_vec_eq(h, Vec3::new(0.6 * s, 0.8 * s, s), EPS);
    assert_relative_eq!(h.length(), 1.0, epsilon = EPS);
}

#[test]
fn halfway_degenerate_l_equals_minus_v_gives_zero_specular() {
    let l = Vec3::new(0.6, 0.8, 0.0);
    let v = -l;
    assert_eq!(specular::halfway(l, v), Vec3::ZERO);
    // N·L = 0.8 > 0, so only the degenerate H can make the factor vanish.
    for n_s in [0.0, 1.0, 32.0] {
        assert_eq!(specular::blinn(Vec3::Y, l, v, n_s), 0.0, "n_s = {n_s}");
    }
}

#[test]
fn phong_factor_is_cos_phi_to_the_ns_with_v_10_degrees_off_r() {
    // N = Y, L at 40°: R at −40°. V at −50° (in plane) is 10° off R.
    let n = Vec3::Y;
    let l = in_plane(40.0);
    let v = in_plane(-50.0);
    for n_s in [1.0, 10.0, 50.0] {
        let got = specular::phong(n, l, v, n_s);
        assert_relative_eq!(got, cos_pow(10.0, n_s as f64), max_relative = TOL);
    }
    // V 10° off R out of the plane: V = cos 10° R + sin 10° Z (Z ⊥ R).
    let r = in_plane(-40.0);
    let v = cosd(10.0) * r + sind(10.0) * Vec3::Z;
    assert_relative_eq!(specular::phong(n, l, v, 20.0), cos_pow(10.0, 20.0), max_relative = TOL);
}

#[test]
fn blinn_factor_is_cos_alpha_to_the_ns() {
    // N = Y, L at 40°, V at −20°: H bisects at 10°, so N·H = cos 10°; and V is 20° off
    // R (at −40°), so α = φ/2 when V is coplanar with L and R.
    let n = Vec3::Y;
    let l = in_plane(40.0);
    let v = in_plane(-20.0);
    for n_s in [1.0, 8.0, 100.0] {
        let got = specular::blinn(n, l, v, n_s);
        assert_relative_eq!(got, cos_pow(10.0, n_s as f64), max_relative = TOL);
        let phong = specular::phong(n, l, v, n_s);
        assert_relative_eq!(phong, cos_pow(20.0, n_s as f64), max_relative = TOL);
    }
}

#[test]
fn halfway_angle_exceeds_half_phi_when_v_is_out_of_plane() {
    // The lecture: α = φ/2 when V is coplanar with L and R, otherwise α > φ/2.
    let n = Vec3::Y;
    let l = in_plane(40.0);
    let r = in_plane(-40.0);
    let v = cosd(10.0) * r + sind(10.0) * Vec3::Z; // φ = 10°
    let alpha = n.dot(specular::halfway(l, v)).acos().to_degrees();
    assert!(alpha > 5.0 + 1e-3, "α = {alpha}° should exceed φ/2 = 5°");
}

#[test]
fn specular_is_zero_where_n_dot_l_is_not_positive_even_if_v_dot_r_is() {
    let n = Vec3::Y;
    // L 10° below the horizon (θ = 100°): R = 2(N·L)N − L, and V = R so V·R = 1.
    let l = in_plane(100.0);
    let v = specular::reflect(n, l);
    assert!(v.dot(specular::reflect(n, l)) > 0.99, "V·R > 0 here");
    assert_eq!(specular::phong(n, l, v, 10.0), 0.0);
    // Blinn with V = N: N·H > 0 there, but the light is behind the surface.
    assert!(n.dot(specular::halfway(l, n)) > 0.0);
    assert_eq!(specular::blinn(n, l, n, 10.0), 0.0);
    // Grazing, N·L = 0 exactly: L = X, R = −X, V = −X.
    assert_eq!(specular::phong(n, Vec3::X, -Vec3::X, 10.0), 0.0);
    assert_eq!(specular::blinn(n, Vec3::X, Vec3::new(-0.6, 0.8, 0.0), 10.0), 0.0);
}

#[test]
fn cos_power_is_zero_beyond_90_degrees_and_one_for_ns_zero() {
    assert_eq!(specular::cos_power(-0.5, 2.0), 0.0); // cos² would be 0.25: cut off
    assert_eq!(specular::cos_power(0.0, 3.0), 0.0);
    assert_eq!(specular::cos_power(0.5, 0.0), 1.0);
    assert_relative_eq!(specular::cos_power(0.5, 3.0), 0.125, epsilon = EPS);
    assert_relative_eq!(specular::cos_power(0.9, 2.5), 0.9f32.powf(2.5), epsilon = EPS);
}

// ---------------------------------------------------------------------------------------
// Attenuation
// ---------------------------------------------------------------------------------------

#[test]
fn attenuation_matches_inverse_quadratic_at_several_distances() {
    let f = Attenuation { a0: 1.0, a1: 0.5, a2: 0.25, clamp: true };
    // 1/(1 + 0.5 d + 0.25 d²)
    for (d, want) in [(0.0f32, 1.0), (1.0, 1.0 / 1.75), (2.0, 1.0 / 3.0), (4.0, 1.0 / 7.0)] {
        assert_relative_eq!(f.eval(d), want, max_relative = EPS);
    }
    assert_relative_eq!(f.eval(10.0f32), 1.0 / 31.0, max_relative = EPS);
}

#[test]
fn attenuation_clamp_limits_to_one_and_unclamped_exceeds_one() {
    let clamped = Attenuation { a0: 0.25, a1: 0.5, a2: 0.25, clamp: true };
    let open = Attenuation { clamp: false, ..clamped };
    // d = 0: 1/0.25 = 4; d = 0.5: 1/0.5625 = 16/9; d = 1: 1/1 = 1; d = 3: 1/4.
    assert_relative_eq!(open.eval(0.0f32), 4.0, max_relative = EPS);
    assert_relative_eq!(open.eval(0.5f32), 16.0 / 9.0, max_relative = EPS);
    assert_eq!(clamped.eval(0.0), 1.0);
    assert_eq!(clamped.eval(0.5), 1.0);
    for (d, want) in [(1.0f32, 1.0), (3.0, 0.25)] {
        assert_relative_eq!(clamped.eval(d), want, max_relative = EPS);
        assert_relative_eq!(open.eval(d), want, max_relative = EPS);
    }
}

#[test]
fn attenuation_none_is_one_everywhere() {
    for d in [0.0, 1.0, 1e3, 1e6] {
        assert_eq!(Attenuation::NONE.eval(d), 1.0);
        assert_eq!(Attenuation::default().eval(d), 1.0);
    }
}

// ---------------------------------------------------------------------------------------
// Warn spotlight
// ---------------------------------------------------------------------------------------

/// A Warn spot along −Z (frame x = +X, y = +Y) with the given settings.
fn spot_down_z(exponent: f32, cone_deg: Option<f64>, flaps: Option<Flaps>) -> WarnSpot {
    WarnSpot { frame: LightFrame::new(-Vec3::Z), exponent, cos_cone: cone_deg.map(cosd), flaps }
}

/// The offset at angle `gamma` (degrees) from the −Z axis, toward +X, at distance `d`.
fn off_axis(gamma: f64, d: f32) -> Vec3 {
    d * Vec3::new(sind(gamma), 0.0, -cosd(gamma))
}

#[test]
fn light_frame_follows_its_stated_construction() {
    // Axis −Z: up = Y, x = normalize(−Z × Y) = X, y = X × (−Z) = Y.
    let f = LightFrame::new(Vec3::new(0.0, 0.0, -3.0));
    assert_vec_eq(f.x, Vec3::X, EPS);
    assert_vec_eq(f.y, Vec3::Y, EPS);
    assert_vec_eq(f.z, -Vec3::Z, EPS);

    // Axis (1, −1, 0)/√2: z × Y = (0, 0, 1/√2) → x = Z; y = Z × z = (1, 1, 0)/√2.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let f = LightFrame::new(Vec3::new(1.0, -1.0, 0.0));
    assert_vec_eq(f.z, Vec3::new(s, -s, 0.0), EPS);
    assert_vec_eq(f.x, Vec3::Z, EPS);
    assert_vec_eq(f.y, Vec3::new(s, s, 0.0), EPS);

    // Nearly vertical axis −Y: up = X, x = normalize(−Y × X) = Z, y = Z × (−Y) = X.
    let f = LightFrame::new(-Vec3::Y);
    assert_vec_eq(f.x, Vec3::Z, EPS);
    assert_vec_eq(f.y, Vec3::X, EPS);

    // local() gives the coordinates on those axes.
    let f = LightFrame::new(Vec3::new(1.0, -1.0, 0.0));
    let offset = 2.0 * f.x - 3.0 * f.y + 5.0 * f.z;
    assert_vec_eq(f.local(offset), Vec3::new(2.0, -3.0, 5.0), TOL);
}

#[test]
fn spot_factor_is_cos_to_the_p_of_gamma() {
    let spot = spot_down_z(10.0, None, None);
    for gamma in [0.0, 10.0, 30.0, 60.0] {
        let got = spot.eval(off_axis(gamma, 5.0));
        assert_relative_eq!(got, cos_pow(gamma, 10.0), max_relative = TOL, epsilon = EPS);
    }
    // Independent of distance along the same direction.
    let near = spot.eval(off_axis(30.0, 0.1));
    let far = spot.eval(off_axis(30.0, 100.0));
    assert_relative_eq!(near, far, max_relative = TOL);
}

#[test]
fn spot_cone_boundary_lit_just_inside_dark_just_outside() {
    let spot = spot_down_z(2.0, Some(20.0), None);
    let inside = spot.eval(off_axis(19.9, 3.0));
    assert_relative_eq!(inside, cos_pow(19.9, 2.0), max_relative = TOL);
    assert_eq!(spot.eval(off_axis(20.1, 3.0)), 0.0);
    assert_eq!(spot.eval(off_axis(45.0, 3.0)), 0.0);
    // Out of the x-z plane too: γ = 19.9° toward +Y, and 20.1° toward −Y.
    let toward_y = |g: f64| 3.0 * Vec3::new(0.0, sind(g), -cosd(g));
    assert!(spot.eval(toward_y(19.9)) > 0.0);
    assert_eq!(spot.eval(toward_y(-20.1)), 0.0);
}

#[test]
fn spot_flap_boundaries_in_x_y_z_on_both_sides() {
    let flaps = Flaps {
        x: Some(Range { min: -1.0, max: 2.0 }),
        y: Some(Range { min: -0.5, max: 1.5 }),
        z: Some(Range { min: 1.0, max: 10.0 }),
    };
    // Axis (1, −1, 0): frame x = Z, y = (1, 1, 0)/√2, z = (1, −1, 0)/√2 (hand-computed above).
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let (fx, fy, fz) = (Vec3::Z, Vec3::new(s, s, 0.0), Vec3::new(s, -s, 0.0));
    let spot = WarnSpot {
        frame: LightFrame::new(Vec3::new(1.0, -1.0, 0.0)),
        exponent: 0.0,
        cos_cone: None,
        flaps: Some(flaps),
    };
    let at = |x: f32, y: f32, z: f32| spot.eval(x * fx + y * fy + z * fz);
    let d = 0.01;
    // (inside, outside) pairs across each of the six flaps; z = 5 keeps γ < 90°.
    let cases = [
        ("x max", at(2.0 - d, 0.0, 5.0), at(2.0 + d, 0.0, 5.0)),
        ("x min", at(-1.0 + d, 0.0, 5.0), at(-1.0 - d, 0.0, 5.0)),
        ("y max", at(0.0, 1.5 - d, 5.0), at(0.0, 1.5 + d, 5.0)),
        ("y min", at(0.0, -0.5 + d, 5.0), at(0.0, -0.5 - d, 5.0)),
        ("z max", at(0.0, 0.0, 10.0 - d), at(0.0, 0.0, 10.0 + d)),
        ("z min", at(0.0, 0.0, 1.0 + d), at(0.0, 0.0, 1.0 - d)),
    ];
    for (name, inside, outside) in cases {
        assert_eq!(inside, 1.0, "{name}: just inside should be lit (p = 0)");
        assert_eq!(outside, 0.0, "{name}: just outside should be dark");
    }
}

#[test]
fn spot_flaps_combine_with_the_exponent() {
    // Inside the flaps the factor is still cos^p γ.
    let flaps = Flaps { x: Some(Range { min: -2.0, max: 2.0 }), y: None, z: None };
    let spot = spot_down_z(4.0, None, Some(flaps));
    let offset = Vec3::new(1.0, 0.0, -2.0); // tan γ = 1/2, cos γ = 2/√5
    let want = (2.0f32 / 5f32.sqrt()).powi(4); // = 16/25
    assert_relative_eq!(spot.eval(offset), want, max_relative = TOL);
    assert_relative_eq!(want, 0.64, max_relative = TOL);
}

#[test]
fn spot_absent_cone_and_flaps_mean_no_limit() {
    // p = 1, no cone, no flaps: even γ = 85° gets cos 85°.
    let spot = spot_down_z(1.0, None, None);
    for gamma in [45.0, 80.0, 85.0, 89.0] {
        let got = spot.eval(off_axis(gamma, 2.0));
        assert_relative_eq!(got, cos_pow(gamma, 1.0), max_relative = TOL);
    }
    // Flaps with every range absent do not limit either.
    let open = spot_down_z(1.0, None, Some(Flaps::default()));
    for gamma in [0.0, 45.0, 85.0] {
        let offset = off_axis(gamma, 1e3);
        assert_eq!(open.eval(offset), spot.eval(offset));
    }
}

#[test]
fn spot_exponent_zero_is_uniform_in_front_of_the_light() {
    // cos^0 γ = 1 in front of the light; behind it see the next test.
    let spot = spot_down_z(0.0, None, None);
    for gamma in [0.0, 30.0, 60.0, 85.0, 89.0] {
        assert_eq!(spot.eval(off_axis(gamma, 3.0)), 1.0, "γ = {gamma}°");
    }
}

/// The lecture's `cos^p γ` is defined for `γ < 90°`: a spot never lights points behind it,
/// whatever `p` (with `p = 0` it used to light them fully, with `p = 0.5` or 1 not at all).
#[test]
fn spot_never_lights_behind_it_whatever_its_exponent() {
    for p in [0.0, 0.5, 1.0] {
        for cone in [None, Some(120.0), Some(180.0)] {
            let spot = spot_down_z(p as f32, cone, None);
            let light = Light::spot(Vec3::ZERO, Rgb::ONE, Attenuation::NONE, spot);
            for gamma in [89.0, 89.9, 89.99] {
                let want = cos_pow(gamma, p);
                assert!(want > 0.0, "γ = {gamma}° is in front of the light");
                let at = off_axis(gamma, 2.0);
                assert_relative_eq!(spot.eval(at), want, max_relative = 1e-3);
                let factor = light.incident(at).map(|i| i.factor);
                assert_relative_eq!(factor.expect("lit in front"), want, max_relative = 1e-3);
            }
            for gamma in [90.01, 90.1, 91.0, 135.0, 180.0] {
                let at = off_axis(gamma, 2.0);
                assert_eq!(spot.eval(at), 0.0, "p = {p}, cone {cone:?}, γ = {gamma}°");
                assert!(light.incident(at).is_none(), "p = {p}, cone {cone:?}, γ = {gamma}°");
            }
            // γ = 90° exactly (cos γ = 0): not lit either (`0^0` would be 1).
            assert_eq!(spot.eval(Vec3::X), 0.0, "p = {p}, γ = 90°");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Light::incident
// ---------------------------------------------------------------------------------------

#[test]
fn point_light_incident_gives_unit_l_distance_and_attenuation() {
    let att = Attenuation { a0: 1.0, a1: 0.5, a2: 0.25, clamp: true };
    let light = Light::point(Vec3::new(2.0, 3.0, 3.0), Rgb::ONE, att);
    // From p = (1, 1, 1): P_l − p = (1, 2, 2), d = 3, L = (1, 2, 2)/3, f(3) = 1/(1 + 1.5 + 2.25).
    let inc = light.incident(Vec3::ONE).expect("a point light always arrives");
    assert_vec_eq(inc.l, Vec3::new(1.0, 2.0, 2.0) / 3.0, EPS);
    assert_relative_eq!(inc.d, 3.0, max_relative = EPS);
    assert_relative_eq!(inc.factor, 1.0 / 4.75, max_relative = EPS);
    assert_eq!(light.intensity, Rgb::ONE);
    assert_eq!(light.position(), Some(Vec3::new(2.0, 3.0, 3.0)));
}

#[test]
fn directional_light_incident_is_not_attenuated() {
    let light = Light::directional(Vec3::new(0.0, -0.6, -0.8), Rgb::ONE);
    for p in [Vec3::ZERO, Vec3::new(1e4, -3e3, 5.0), Vec3::splat(-1e5)] {
        let inc = light.incident(p).expect("a directional light always arrives");
        // L points back toward the light: −direction.
        assert_vec_eq(inc.l, Vec3::new(0.0, 0.6, 0.8), EPS);
        assert_eq!(inc.d, f32::INFINITY);
        assert_eq!(inc.factor, 1.0);
    }
    assert_eq!(light.position(), None);
}

#[test]
fn spot_light_incident_gives_l_distance_and_attenuated_spot_factor() {
    let att = Attenuation { a0: 0.5, a1: 0.0, a2: 0.125, clamp: true };
    let light = Light::spot(
        Vec3::new(0.0, 4.0, 0.0),
        Rgb::new(1.0, 0.5, 0.25),
        att,
        WarnSpot {
            frame: LightFrame::new(-Vec3::Y),
            exponent: 2.0,
            cos_cone: Some(cosd(40.0)),
            flaps: None,
        },
    );
    // p = (3, 0, 0): P_l − p = (−3, 4, 0), d = 5, L = (−0.6, 0.8, 0);
    // the light-to-point direction (0.6, −0.8, 0) is at γ with cos γ = 0.8 (36.87° < 40°);
    // f(5) = 1/(0.5 + 0.125·25) = 1/3.625; factor = f(5)·0.8².
    let inc = light.incident(Vec3::new(3.0, 0.0, 0.0)).expect("inside the cone");
    assert_vec_eq(inc.l, Vec3::new(-0.6, 0.8, 0.0), EPS);
    assert_relative_eq!(inc.d, 5.0, max_relative = EPS);
    assert_relative_eq!(inc.factor, 0.64 / 3.625, max_relative = TOL);
    // p = (4, 0, 0): cos γ = 4/√32 = 0.707 (45° > 40°): outside the cone, nothing arrives.
    assert_eq!(light.incident(Vec3::new(4.0, 0.0, 0.0)), None);
}

// ---------------------------------------------------------------------------------------
// Colour forms
// ---------------------------------------------------------------------------------------

/// Form 1 coefficients and the equivalent form 2 (`S_d = k_d / k`, `S_s = k_s / k`).
fn both_colour_forms() -> (SurfaceColour, SurfaceColour) {
    let (k_a, k_d, k_s) =
        (Rgb::new(0.21, 0.105, 0.042), Rgb::new(0.7, 0.35, 0.14), Rgb::new(0.5, 0.4, 0.3));
    let (ka, kd, ks) = (0.21, 0.7, 0.5);
    // k_aB = k_a S_dB must hold too: k_a/k_d = 0.3 in every channel above.
    let per_channel = SurfaceColour::PerChannel { k_a, k_d, k_s };
    let scalar = SurfaceColour::Scalar { k_a: ka, k_d: kd, k_s: ks, s_d: k_d / kd, s_s: k_s / ks };
    (per_channel, scalar)
}

#[test]
fn colour_forms_give_the_same_coefficients() {
    let (per_channel, scalar) = both_colour_forms();
    let (a1, d1, s1) = per_channel.coefficients();
    let (a2, d2, s2) = scalar.coefficients();
    assert_vec_eq(a2, a1, EPS);
    assert_vec_eq(d2, d1, EPS);
    assert_vec_eq(s2, s1, EPS);
    // Form 2 by hand: (k_a S_d, k_d S_d, k_s S_s).
    let scalar = SurfaceColour::Scalar {
        k_a: 0.5,
        k_d: 0.8,
        k_s: 0.25,
        s_d: Rgb::new(1.0, 0.5, 0.0),
        s_s: Rgb::new(1.0, 1.0, 0.4),
    };
    let (a, d, s) = scalar.coefficients();
    assert_vec_eq(a, Rgb::new(0.5, 0.25, 0.0), EPS);
    assert_vec_eq(d, Rgb::new(0.8, 0.4, 0.0), EPS);
    assert_vec_eq(s, Rgb::new(0.25, 0.25, 0.1), EPS);
}

#[test]
fn colour_forms_give_the_same_intensity_through_the_model() {
    let (per_channel, scalar) = both_colour_forms();
    let illum = two_light_scene(SpecularForm::Blinn);
    let m1 = Material::new("form 1", per_channel, 20.0);
    let m2 = Material::new("form 2", scalar, 20.0);
    let (p, n, v) = (Vec3::ZERO, Vec3::Y, in_plane(-30.0));
    let i1 = illum.eval(&m1, p, n, v);
    let i2 = illum.eval(&m2, p, n, v);
    assert!(i1.min_element() > 0.01, "a lit point: {i1:?}");
    assert_vec_eq(i2, i1, TOL);
}

// ---------------------------------------------------------------------------------------
// The full model
// ---------------------------------------------------------------------------------------

const I_A: Rgb = Rgb::new(0.2, 0.3, 0.1);
const I_L1: Rgb = Rgb::new(1.0, 0.8, 0.6);
const I_L2: Rgb = Rgb::new(0.5, 0.5, 1.0);
const K_A: Rgb = Rgb::new(0.1, 0.2, 0.3);
const K_D: Rgb = Rgb::new(0.6, 0.5, 0.4);
const K_S: Rgb = Rgb::new(0.3, 0.4, 0.5);
const N_S: f32 = 20.0;

/// Two lights over the point `p = 0` with `N = +Y`, seen from `V` at −30° (toward −X):
/// 1. a point light at (0, 2, 0): `L_1 = N`, `d_1 = 2`, `f(2) = 1/(1 + 1 + 1) = 1/3`;
///    `N·L_1 = 1`, `H_1` at −15° (`N·H_1 = cos 15°`), `R_1 = N` (`V·R_1 = cos 30°`);
/// 2. a directional light from +45°: `N·L_2 = cos 45°`, `H_2` at +7.5°
///    (`N·H_2 = cos 7.5°`), `R_2` at −45° (`V·R_2 = cos 15°`).
fn two_light_scene(form: SpecularForm) -> Illumination {
    let point = Light::point(
        Vec3::new(0.0, 2.0, 0.0),
        I_L1,
        Attenuation { a0: 1.0, a1: 0.5, a2: 0.25, clamp: true },
    );
    let directional = Light::directional(-in_plane(45.0), I_L2);
    Illumination { i_a: I_A, lights: vec![point, directional], form }
}

fn full_material() -> Material {
    Material::new("test", SurfaceColour::PerChannel { k_a: K_A, k_d: K_D, k_s: K_S }, N_S)
}

/// The lecture's `I = k_a I_a + Σ f(d_i) I_li [k_d (N·L_i) + k_s (spec_i)^n_s]` for the
/// scene of [`two_light_scene`], given each light's cosine of the specular angle (degrees).
fn by_hand(spec_deg: [f64; 2], with_specular: bool, light_on: [f32; 2]) -> Rgb {
    let ks = if with_specular { K_S } else { Rgb::ZERO };
    let light1 = (1.0 / 3.0) * I_L1 * (K_D * 1.0 + ks * cos_pow(spec_deg[0], N_S as f64));
    let light2 = 1.0 * I_L2 * (K_D * cosd(45.0) + ks * cos_pow(spec_deg[1], N_S as f64));
    K_A * I_A + light_on[0] * light1 + light_on[1] * light2
}

#[test]
fn full_model_blinn_two_lights_matches_hand_evaluation() {
    let illum = two_light_scene(SpecularForm::Blinn);
    let m = full_material();
    let (p, n, v) = (Vec3::ZERO, Vec3::Y, in_plane(-30.0));
    let want = by_hand([15.0, 7.5], true, [1.0, 1.0]);
    assert_vec_eq(illum.eval(&m, p, n, v), want, TOL);
    assert_vec_eq(illum.surface(&m).eval(p, n, v), want, TOL);
}

#[test]
fn full_model_phong_two_lights_matches_hand_evaluation() {
    let illum = two_light_scene(SpecularForm::Phong);
    let m = full_material();
    let (p, n, v) = (Vec3::ZERO, Vec3::Y, in_plane(-30.0));
    let want = by_hand([30.0, 15.0], true, [1.0, 1.0]);
    assert_vec_eq(illum.eval(&m, p, n, v), want, TOL);
    assert_vec_eq(illum.surface(&m).eval(p, n, v), want, TOL);
}

#[test]
fn full_model_lambert_at_60_degrees_is_half_kd_il() {
    // One directional light at 60°, no ambient or specular: I = 0.5 k_d I_l per channel.
    let illum = Illumination {
        i_a: Rgb::ZERO,
        lights: vec![Light::directional(-in_plane(60.0), I_L1)],
        form: SpecularForm::Blinn,
    };
    let m = Material::new(
        "matte",
        SurfaceColour::PerChannel { k_a: K_A, k_d: K_D, k_s: Rgb::ZERO },
        N_S,
    );
    let got = illum.eval(&m, Vec3::ZERO, Vec3::Y, Vec3::Y);
    assert_vec_eq(got, 0.5 * K_D * I_L1, EPS);
}

#[test]
fn full_model_constant_returns_kd() {
    let illum = two_light_scene(SpecularForm::Blinn);
    let mut m = full_material();
    m.model = ReflectionModel::Constant;
    for v in [in_plane(-30.0), Vec3::Y] {
        assert_eq!(illum.eval(&m, Vec3::ZERO, Vec3::Y, v), K_D);
    }
    // Even where no light reaches.
    assert_eq!(illum.eval(&m, Vec3::ZERO, -Vec3::Y, Vec3::Y), K_D);
}

#[test]
fn full_model_ambient_diffuse_has_no_specular() {
    let m = Material { model: ReflectionModel::AmbientDiffuse, ..full_material() };
    let (p, n, v) = (Vec3::ZERO, Vec3::Y, in_plane(-30.0));
    let want = by_hand([15.0, 7.5], false, [1.0, 1.0]);
    for form in [SpecularForm::Blinn, SpecularForm::Phong] {
        let illum = two_light_scene(form);
        assert_vec_eq(illum.eval(&m, p, n, v), want, TOL);
    }
}

/// A surface with `k_d = k_s = 0` (clear glass) has no direct term: the model gives
/// `k_a I_a` and never asks a light's visibility (so the ray tracer casts no shadow ray
/// from it); with either coefficient it asks, once per light that reaches the point.
#[test]
fn a_surface_without_diffuse_or_specular_asks_no_visibility() {
    let illum = two_light_scene(SpecularForm::Blinn);
    let (p, n, v) = (Vec3::ZERO, Vec3::Y, in_plane(-30.0));
    let asked = |k_d: Rgb, k_s: Rgb| {
        let m = Material::new("m", SurfaceColour::PerChannel { k_a: K_A, k_d, k_s }, N_S);
        let calls = std::cell::Cell::new(0);
        let i = illum.surface(&m).eval_with(p, n, v, |_, _| {
            calls.set(calls.get() + 1);
            1.0
        });
        (calls.get(), i)
    };
    assert_eq!(asked(Rgb::ZERO, Rgb::ZERO), (0, K_A * I_A));
    assert_eq!(asked(K_D, Rgb::ZERO).0, 2);
    assert_eq!(asked(Rgb::ZERO, K_S).0, 2);
}

#[test]
fn full_model_visibility_zero_removes_exactly_that_light() {
    let illum = two_light_scene(SpecularForm::Blinn);
    let m = full_material();
    let surface = illum.surface(&m);
    let (p, n, v) = (Vec3::ZERO, Vec3::Y, in_plane(-30.0));
    let only =
        |keep: usize| surface.eval_with(p, n, v, move |i, _| if i == keep { 1.0 } else { 0.0 });
    assert_vec_eq(only(1), by_hand([15.0, 7.5], true, [0.0, 1.0]), TOL);
    assert_vec_eq(only(0), by_hand([15.0, 7.5], true, [1.0, 0.0]), TOL);
    // Both hidden: ambient alone; half visibility scales that light's term by one half.
    assert_vec_eq(surface.eval_with(p, n, v, |_, _| 0.0), K_A * I_A, EPS);
    let half = surface.eval_with(p, n, v, |i, _| if i == 0 { 0.5 } else { 1.0 });
    assert_vec_eq(half, by_hand([15.0, 7.5], true, [0.5, 1.0]), TOL);
}

#[test]
fn full_model_light_behind_the_surface_adds_nothing() {
    // A directional light 10° below the horizon, V on its mirror direction (V·R = 1):
    // neither diffuse nor specular, only k_a I_a.
    let l = in_plane(100.0);
    let v = specular::reflect(Vec3::Y, l);
    for form in [SpecularForm::Blinn, SpecularForm::Phong] {
        let illum = Illumination { i_a: I_A, lights: vec![Light::directional(-l, I_L1)], form };
        assert_vec_eq(illum.eval(&full_material(), Vec3::ZERO, Vec3::Y, v), K_A * I_A, EPS);
    }
}

#[test]
fn full_model_degenerate_halfway_leaves_only_diffuse() {
    // V = −L with N·L > 0 (the eye below the surface): Blinn's H is undefined, so no specular.
    let l = in_plane(60.0);
    let illum = Illumination {
        i_a: Rgb::ZERO,
        lights: vec![Light::directional(-l, I_L1)],
        form: SpecularForm::Blinn,
    };
    let got = illum.eval(&full_material(), Vec3::ZERO, Vec3::Y, -l);
    assert_vec_eq(got, 0.5 * K_D * I_L1, EPS);
}

#[test]
fn full_model_with_spot_light_matches_hand_evaluation() {
    // The spot of `spot_light_incident_…` lighting p = (3, 0, 0), N = Y, V = L (so H = L,
    // N·H = N·L = 0.8): I = k_a I_a + f(5) 0.8² I_l [k_d 0.8 + k_s 0.8^n_s].
    let light = Light::spot(
        Vec3::new(0.0, 4.0, 0.0),
        I_L2,
        Attenuation { a0: 0.5, a1: 0.0, a2: 0.125, clamp: true },
        WarnSpot {
            frame: LightFrame::new(-Vec3::Y),
            exponent: 2.0,
            cos_cone: Some(cosd(40.0)),
            flaps: None,
        },
    );
    let illum = Illumination { i_a: I_A, lights: vec![light], form: SpecularForm::Blinn };
    let v = Vec3::new(-0.6, 0.8, 0.0);
    let got = illum.eval(&full_material(), Vec3::new(3.0, 0.0, 0.0), Vec3::Y, v);
    let want =
        K_A * I_A + (0.64 / 3.625) * I_L2 * (K_D * 0.8 + K_S * 0.8f64.powf(N_S as f64) as f32);
    assert_vec_eq(got, want, TOL);
}

// ---------------------------------------------------------------------------------------
// Properties
// ---------------------------------------------------------------------------------------

/// A unit vector from spherical angles (uniform enough for these properties).
fn unit() -> impl Strategy<Value = Vec3> {
    (0.0f32..std::f32::consts::TAU, -1.0f32..=1.0).prop_map(|(phi, z)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

proptest! {
    #[test]
    fn reflect_is_unit_and_keeps_n_dot_l(n in unit(), l in unit()) {
        let r = specular::reflect(n, l);
        prop_assert!((r.length() - 1.0).abs() <= TOL, "|R| = {}", r.length());
        prop_assert!((n.dot(r) - n.dot(l)).abs() <= TOL);
    }

    #[test]
    fn blinn_factor_is_in_unit_interval(
        n in unit(), l in unit(), v in unit(), n_s in 0.0f32..200.0,
    ) {
        let b = specular::blinn(n, l, v, n_s);
        // ≤ 1 up to the rounding of N·H (a few ulp above 1), raised to n_s.
        let max = (1.0 + 4.0 * f32::EPSILON).powf(n_s);
        prop_assert!((0.0..=max).contains(&b), "blinn = {b}");
    }

    #[test]
    fn clamped_attenuation_is_in_zero_one(
        a0 in 0.0f32..10.0, a1 in 0.0f32..10.0, a2 in 0.0f32..10.0, d in 0.0f32..100.0,
    ) {
        let f = Attenuation { a0, a1, a2, clamp: true }.eval(d);
        prop_assert!(f > 0.0 && f <= 1.0, "f({d}) = {f}");
    }

    #[test]
    fn attenuation_decreases_with_distance(
        a0 in 0.0f32..10.0, a1 in 0.0f32..10.0, a2 in 0.0f32..10.0,
        d1 in 0.0f32..100.0, step in 0.0f32..100.0, clamp in any::<bool>(),
    ) {
        let f = Attenuation { a0, a1, a2, clamp };
        let d2 = d1 + step;
        prop_assert!(f.eval(d2) <= f.eval(d1), "f({d2}) > f({d1})");
    }
}
