//! The wide (SIMD, `illum::simd::LANES` pixels at a time) paths against the scalar
//! reference path they replace.
//!
//! `TabledSurface::eval_with_wide` performs, lane by lane, the operations of
//! `TabledSurface::eval_with` except that it normalises `N`, `V`, `L` and `H` by `rsqrt` with
//! one Newton step (relative error about 2⁻²²) instead of `√` and `÷`. A relative error δ
//! in `N·H` becomes `n δ` in `(N·H)^n`, so the bound asserted is
//! `2·10⁻⁶ (1 + n_s + p) (1 + |I|)`, `p` the spot exponent: at most 6·10⁻⁴ at n_s = 300,
//! a sixth of 1/255. Across a frame the wide Phong shader forms pixel `k` of a group as
//! `c + k·a` where the scalar path adds `a` k times, which moves the interpolants by a few
//! ulps: whole frames are asserted equal within 1e-4 of linear intensity (0.026/255), with
//! exactly the same pixels covered and exactly the same depths — save the rare shadow-map
//! comparison that those ulps flip (see `assert_wide_matches_scalar`). Measured on the
//! scenes below (`cargo test --release --test integration wide:: -- --nocapture`): at most 1e-5.

use crate::common;
use glam::Vec3;
use illum::bench::scenes::sphere_scene;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::fresnel::GOLD;
use illum::lighting::pow_table::PowTable;
use illum::lighting::spot::{Flaps, LightFrame, Range, WarnSpot};
use illum::lighting::{
    Illumination, Light, Material, Rgb, SpecularForm, SpecularFresnel, TabledSurface,
};
use illum::scene::Shading;
use illum::scene::{self, Scene};
use illum::shade::PixelPath;
use illum::shadow::ShadowMaps;
use illum::simd::{F32s, Mask, Vec3s, LANES};
use proptest::prelude::*;
use std::cell::Cell;
use std::path::Path;

/// A light set exercising every branch: attenuation with and without the clamp, a spot
/// with cone, flaps and an exponent (table, `powf` below 2, or none), a directional light.
fn lights(clamp: bool, exponent: f32, cone: bool, flaps: bool) -> Vec<Light> {
    let range = |min, max| Some(Range { min, max });
    vec![
        Light::point(
            Vec3::new(1.5, 2.0, 1.0),
            Rgb::new(1.0, 0.9, 0.8),
            Attenuation { a0: 0.3, a1: 0.1, a2: 0.2, clamp },
        ),
        Light::spot(
            Vec3::new(-0.5, 1.5, 1.5),
            Rgb::new(0.5, 0.6, 0.9),
            Attenuation { a0: 1.0, a1: 0.0, a2: 0.05, clamp: true },
            WarnSpot {
                frame: LightFrame::new(Vec3::new(0.3, -1.0, -1.0)),
                exponent,
                cos_cone: cone.then(|| 35f32.to_radians().cos()),
                flaps: flaps.then_some(Flaps { x: range(-0.6, 0.8), y: None, z: range(0.5, 3.0) }),
            },
        ),
        Light::directional(Vec3::new(-0.2, -1.0, -0.3).normalize(), Rgb::splat(0.3)),
    ]
}

/// A made-up shadow visibility in [0, 1], different per light and point.
fn visibility(i: usize, p: Vec3) -> f32 {
    0.5 + 0.5 * (7.0 * p.x - 3.0 * p.y + p.z + i as f32).sin()
}

/// How far the highlight may move between the two paths because their `cos φ` (N·H or
/// V·R, from differently rounded normalisations) differ by up to `DELTA`: for `n_s < 1`
/// the slope of `x^n_s` is unbounded as `x → 0`, so the move is at most
/// `min(n_s x^(n_s−1) δ, δ^n_s)` (the second, `|x^a − y^a| ≤ |x − y|^a` for `a ≤ 1`),
/// times `k_s I_l f(d)`. For `n_s ≥ 1` the slope is at most `n_s`, in the base tolerance.
fn specular_slack(illum: &Illumination, m: &Material, p: Vec3, n: Vec3, v: Vec3) -> f32 {
    const DELTA: f32 = 2e-6;
    if m.n_s >= 1.0 || n == Vec3::ZERO {
        return 0.0;
    }
    let cos_phi = |l: Vec3| match illum.form {
        SpecularForm::Blinn => n.dot((l + v).normalize_or_zero()),
        SpecularForm::Phong => (2.0 * n.dot(l) * n - l).dot(v),
    };
    let slope = |x: f32| (m.n_s * x.max(0.0).powf(m.n_s - 1.0) * DELTA).min(DELTA.powf(m.n_s));
    let lit = illum.lights.iter().filter_map(|light| Some((light, light.incident(p)?)));
    lit.map(|(light, i)| {
        m.k_s.max_element() * light.intensity.max_element() * i.factor * slope(cos_phi(i.l))
    })
    .sum()
}

/// How far the Fresnel weight `w(θ)/w(0)` may move between the two paths when their
/// `cos θ` differ by up to `DELTA` (2·10⁻⁶): its slope in `cos θ` is at most 146 for glass
/// (`η` = 1.5, near grazing), 13 for gold (computed in Python, `cmath`), so at most
/// `150 δ k_s I_l f(d)` per light (`cos^n_s φ ≤ 1`).
fn fresnel_slack(illum: &Illumination, m: &Material, p: Vec3) -> f32 {
    if m.highlight_fresnel().is_none() {
        return 0.0;
    }
    let lit = illum.lights.iter().filter_map(|light| Some((light, light.incident(p)?)));
    let k_s = m.k_s.max_element();
    lit.map(|(light, i)| 150.0 * 2e-6 * k_s * light.intensity.max_element() * i.factor).sum()
}

fn lanes(v: Vec<f32>) -> [Vec3; LANES] {
    std::array::from_fn(|k| Vec3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn wide_evaluator_matches_the_scalar_one(
        p in prop::collection::vec(-1.5f32..1.5, 3 * LANES),
        n in prop::collection::vec(-1.0f32..1.0, 3 * LANES),
        n_s in prop_oneof![0.0f32..2.0, 2.0f32..300.0],
        exponent in prop_oneof![Just(0.0f32), 0.5f32..2.0, 2.0f32..40.0],
        (clamp, cone, flaps, phong_form, zero_normal) in any::<(bool, bool, bool, bool, bool)>(),
        wanted in 0u32..1 << LANES,
        fresnel in prop_oneof![
            Just(SpecularFresnel::Off),
            Just(SpecularFresnel::Dielectric),
            Just(SpecularFresnel::Conductor(GOLD)),
        ],
    ) {
        let form = if phong_form { SpecularForm::Phong } else { SpecularForm::Blinn };
        let illum = Illumination { i_a: Rgb::splat(0.1), form, lights: lights(clamp, exponent, cone, flaps) };
        let m = Material { n_s, k_s: Rgb::splat(0.6), eta: 1.5, specular_fresnel: fresnel, ..Material::default() };
        let surface = illum.surface(&m);
        let fast = TabledSurface::new(&surface);
        let (p, mut n) = (lanes(p), lanes(n).map(Vec3::normalize_or_zero));
        if zero_normal {
            n[1] = Vec3::ZERO; // a degenerate interpolated normal
        }
        let eye = Vec3::new(0.0, 1.0, 4.0);
        let v = p.map(|p| (eye - p).normalize_or_zero());
        let asked = Cell::new(0u64); // light-by-lane bits the wide path asked about
        let got = fast.eval_with_wide(
            Vec3s::from_lanes(p), Vec3s::from_lanes(n), Vec3s::from_lanes(v),
            Mask::from_bits(wanted),
            |i, p, lit| {
                asked.set(asked.get() | u64::from(lit.bits()) << (LANES * i));
                let p = p.to_lanes();
                F32s::from_array(std::array::from_fn(|k| visibility(i, p[k])))
            },
        ).to_lanes();
        for k in (0..LANES).filter(|k| wanted & (1 << k) != 0) {
            let scalar_asked = Cell::new(0u32);
            let want = fast.eval_with(p[k], n[k], v[k], |i, q| {
                scalar_asked.set(scalar_asked.get() | 1 << i);
                visibility(i, q)
            });
            let tol = 2e-6 * (1.0 + n_s + exponent) * (1.0 + want.abs().max_element())
                + specular_slack(&illum, &m, p[k], n[k], v[k])
                + fresnel_slack(&illum, &m, p[k]);
            prop_assert!((want - got[k]).abs().max_element() <= tol, "lane {k}: {want} vs {}", got[k]);
            let wide_asked = (0..3).filter(|i| asked.get() & (1 << (LANES * i + k)) != 0);
            prop_assert_eq!(wide_asked.fold(0, |b, i| b | 1 << i), scalar_asked.get(), "lane {}", k);
        }
        prop_assert_eq!(asked.get() & !(0..3).fold(0, |b, i| b | u64::from(wanted) << (LANES * i)), 0);
    }

    #[test]
    fn pow_table_wide_matches_scalar(
        x in prop::collection::vec(prop_oneof![-0.5f32..1.5, 0.0f32..0.01, Just(f32::NAN)], LANES),
        n in prop_oneof![0.0f32..2.0, 2.0f32..500.0, (1u32..300).prop_map(|n| n as f32)],
    ) {
        let t = PowTable::new(n);
        let got = t.eval_wide(F32s::from_array(std::array::from_fn(|k| x[k]))).to_array();
        for k in 0..LANES {
            let want = t.eval(x[k]);
            prop_assert!(want == got[k] || (want.is_nan() && got[k].is_nan()), "{} at {}: {} vs {}", n, x[k], want, got[k]);
        }
    }
}

/// Renders `scene` both ways with `method` and checks coverage, depth and colour: every
/// pixel within 1e-4, except that with shadow maps a pixel may differ by whole
/// percentage-closer taps where the few-ulp change in its `P` moves a depth comparison
/// across its threshold (measured: 2 of 480,000 pixels of the default scene); at most
/// 0.05% of the covered pixels may do so.
fn assert_wide_matches_scalar(scene: &Scene, method: Shading, what: &str) {
    let maps = ShadowMaps::build(scene);
    if !maps.is_empty() {
        // Without the maps, no pixel may differ beyond 1e-4: the flips are the shadows'.
        compare_wide_and_scalar(scene, method, &ShadowMaps::none(), what);
    }
    compare_wide_and_scalar(scene, method, &maps, what);
}

fn compare_wide_and_scalar(scene: &Scene, method: Shading, maps: &ShadowMaps, what: &str) {
    let scene = scene.with_shading(method);
    let wide = common::frame_with(&scene, maps, PixelPath::Wide);
    let scalar = common::frame_with(&scene, maps, PixelPath::Scalar);
    let (dw, ds) = (wide.depths(), scalar.depths());
    let same_depth = dw.iter().zip(&ds).all(|(a, b)| a.to_bits() == b.to_bits());
    assert!(same_depth, "{what} {method:?}: depths differ");
    let diff: Vec<f32> = (wide.pixels().iter().zip(scalar.pixels()))
        .map(|(a, b)| (*a - b).abs().max_element())
        .collect();
    let covered = ds.iter().filter(|d| d.is_finite()).count();
    assert!(covered > ds.len() / 20, "{what}: the object covers the frame ({covered} pixels)");
    let beyond = diff.iter().filter(|d| **d > 1e-4).count();
    let within = diff.iter().filter(|d| **d <= 1e-4).fold(0.0f32, |m, d| m.max(*d));
    let with = if maps.is_empty() { "no shadow maps" } else { "shadow maps" };
    eprintln!("{what} {method:?}, {with}: max |wide − scalar| = {within:e}; {beyond} beyond 1e-4");
    let flips_allowed = if maps.is_empty() { 0 } else { covered / 2000 };
    assert!(beyond <= flips_allowed, "{what} {method:?}: {beyond} pixels differ by more than 1e-4");
}

#[test]
fn wide_phong_matches_scalar_on_the_benchmark_sphere() {
    let scene = sphere_scene(50, 50, 480, 270);
    for method in [Shading::Phong, Shading::FastPhong] {
        assert_wide_matches_scalar(&scene, method, "bench sphere");
    }
}

/// Phong packs the passing pixels of several rows of a triangle into each group
/// (`illum::raster::rows`), a row's run split across two groups where it does not fit:
/// a floor of two triangles fills every row of every tile, and the frames' widths leave a
/// last column of tiles 8, 9 and 15 pixels wide (the narrowest the wide path takes, where
/// a group's runs come from most rows). The depth buffer is half covered by a sphere
/// first, so the floor's rows have gaps where the depth test fails.
#[test]
fn phong_rows_packed_into_groups_match_scalar_in_narrow_tiles() {
    use illum::scene::{Camera, ImageSettings, Object};
    let mut floor = illum::mesh::primitives::plane(1);
    floor.transform(glam::Mat4::from_scale(Vec3::splat(10.0)));
    let mut ball = illum::mesh::primitives::uv_sphere(24, 12);
    ball.transform(glam::Mat4::from_translation(Vec3::new(-1.0, 0.5, 0.5)));
    for width in [72, 73, 79] {
        let scene = Scene {
            image: ImageSettings { width, height: 48, background: Rgb::ZERO },
            camera: Camera { eye: Vec3::new(0.0, 6.0, 0.01), ..Camera::default() },
            illumination: Illumination {
                i_a: Rgb::splat(0.1),
                lights: vec![Light::point(Vec3::new(2.0, 2.0, 1.0), Rgb::ONE, Attenuation::NONE)],
                form: Default::default(),
            },
            materials: vec![Material { n_s: 20.0, ..Material::default() }],
            objects: vec![
                Object::new("ball", ball.clone(), 0),
                Object::new("floor", floor.clone(), 0),
            ],
            ..Scene::default()
        };
        assert_wide_matches_scalar(&scene, Shading::Phong, &format!("floor at width {width}"));
    }
}

/// A sphere of 32,768 triangles at 480×270, about two pixels each: nearly every span is
/// narrow, so unshadowed Phong gathers their pixels across triangles, eight at a time.
#[test]
fn gathered_phong_matches_scalar_on_a_fine_sphere() {
    let scene = sphere_scene(128, 128, 480, 270);
    assert_wide_matches_scalar(&scene, Shading::Phong, "fine sphere");
}

/// With `specular_fresnel` (glass floor and sphere, a gold sphere; the highlight at
/// grazing incidence, weights up to ~10).
#[test]
fn wide_paths_match_scalar_with_the_fresnel_weight() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut scene = scene::load(&root.join("fresnel-highlight.toml")).expect("the scene");
    (scene.image.width, scene.image.height) = (320, 180);
    for method in [Shading::Phong, Shading::FastPhong, Shading::Gouraud] {
        assert_wide_matches_scalar(&scene, method, "fresnel-highlight");
    }
}

#[test]
fn wide_phong_matches_scalar_on_the_gallery_scenes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    // Shadow maps (shadows, default), a spot with flaps (spotlight), transparency; at
    // their own sizes.
    // Gouraud's wide path divides `I/w` by `1/w` for a group at once (unshadowed, only on
    // backends with masked stores; with shadow maps on all, testing each pixel's
    // visibility); its vertices are lit a group at a time by the wide evaluator too (a few
    // 1e-6 at most).
    for name in ["default", "shadows", "spotlight", "transparency"] {
        let scene = scene::load(&root.join(format!("{name}.toml"))).expect(name);
        for method in [Shading::Flat, Shading::Phong, Shading::FastPhong, Shading::Gouraud] {
            assert_wide_matches_scalar(&scene, method, name);
        }
    }
}

/// Warn's `cos^p γ` is defined for `γ < 90°`: the light law (`Light::arrival`) in lanes
/// reaches exactly the points in front of a spot, lane by lane as the scalar law does,
/// for `p = 0, 0.5, 1`, at angles on both sides of 90°.
#[test]
fn wide_spot_arrival_stops_at_90_degrees_as_the_scalar_one() {
    let gammas = [89.0f32, 89.9, 89.99, 90.0, 90.01, 90.1, 135.0, 180.0];
    let at = |k: usize| {
        let g = gammas[k % gammas.len()].to_radians();
        2.0 * Vec3::new(g.sin(), 0.0, -g.cos()) // from a light at the origin aimed along −Z
    };
    for p in [0.0, 0.5, 1.0] {
        let warn =
            WarnSpot { frame: LightFrame::new(-Vec3::Z), exponent: p, cos_cone: None, flaps: None };
        let light = Light::spot(Vec3::ZERO, Rgb::ONE, Attenuation::NONE, warn);
        for start in (0..gammas.len()).step_by(LANES) {
            let points: [Vec3; LANES] = std::array::from_fn(|k| at(start + k));
            let wide = light.arrival(Vec3s::from_lanes(points), |c: F32s| {
                F32s::from_array(c.to_array().map(|x| x.powf(p)))
            });
            for (k, &q) in points.iter().enumerate() {
                let gamma = gammas[(start + k) % gammas.len()];
                let scalar = light.arrival(q, |c: f32| c.powf(p));
                assert_eq!(wide.reach.test(k), scalar.reach, "p = {p}, γ = {gamma}°");
                assert_eq!(scalar.reach, gamma < 90.0, "p = {p}, γ = {gamma}°");
                if scalar.reach {
                    let f = wide.factor.lane(k);
                    assert!((f - scalar.factor).abs() <= 1e-4, "p = {p}, γ = {gamma}°: {f}");
                }
            }
        }
    }
}

/// A spot aimed straight up over a floor lights none of it, whatever its exponent, in
/// every method on the wide and scalar paths and in the ray tracer: each floor pixel is
/// `k_a I_a` (to 1e-6: Gouraud interpolates it). The same spot turned down lights the floor (so the test can fail).
#[test]
fn a_spot_aimed_up_leaves_the_floor_below_it_dark() {
    let ambient = Rgb::splat(0.2 * 0.1);
    for p in [0.0, 0.5, 1.0] {
        for (axis, lit) in [(Vec3::Y, false), (-Vec3::Y, true)] {
            let scene = common::spot_over_floor(axis, p, (64, 48));
            let mut images = vec![("traced".to_string(), common::traced(&scene))];
            for method in [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong] {
                for path in [PixelPath::Wide, PixelPath::Scalar] {
                    let frame =
                        common::frame_with(&scene.with_shading(method), &ShadowMaps::none(), path);
                    images.push((format!("{method:?} {path:?}"), frame.pixels().to_vec()));
                }
            }
            for (what, pixels) in images {
                let floor_pixels: Vec<&Rgb> = pixels.iter().filter(|c| **c != Rgb::ZERO).collect();
                assert!(floor_pixels.len() > pixels.len() / 2, "{what}: the floor fills the frame");
                let dark = floor_pixels.iter().all(|c| (**c - ambient).abs().max_element() < 1e-6);
                assert_eq!(dark, !lit, "p = {p}, axis {axis}, {what}: floor dark = {dark}");
            }
        }
    }
}
