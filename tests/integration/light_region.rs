//! `shade/light_region.rs`, where over a triangle a light's switches hold: a spot's cone
//! (through the angle range seen from the light), its flaps and back half-space, and the
//! attenuation's clamp (through the triangle's distance to the light); and fast Phong's
//! fallback to exact Phong where they change inside a triangle.

use glam::Vec3;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::spot::{Flaps, LightFrame, Range, WarnSpot};
use illum::shade::light_region::{
    angle_range, clamp_region, distance_to_triangle, spot_reach, Region,
};

/// A spot at the origin shining down −Y with cone half-angle `delta` degrees.
fn spot(delta: f32, exponent: f32, flaps: Option<Flaps>) -> WarnSpot {
    let cos_cone = Some(delta.to_radians().cos());
    WarnSpot { frame: LightFrame::new(-Vec3::Y), exponent, cos_cone, flaps }
}

/// A triangle in the plane y = −1 with the given (x, z) corners.
fn floor(c: [(f32, f32); 3]) -> [Vec3; 3] {
    c.map(|(x, z)| Vec3::new(x, -1.0, z))
}

#[test]
fn a_pool_inside_a_large_triangle_is_a_cut_not_darkness() {
    // Corners and centroid all outside the 20° cone, the pool (radius tan 20° ≈ 0.36)
    // wholly inside: the corner samples alone would call it unlit.
    let big = floor([(-10.0, -10.0), (10.0, -10.0), (0.0, 20.0)]);
    assert_eq!(spot_reach(Vec3::ZERO, &spot(20.0, 0.0, None), &big), Region::Cut);
    let small = floor([(-0.1, -0.1), (0.1, -0.1), (0.0, 0.1)]);
    assert_eq!(spot_reach(Vec3::ZERO, &spot(20.0, 0.0, None), &small), Region::Everywhere);
    let away = floor([(3.0, 3.0), (4.0, 3.0), (3.0, 4.0)]);
    assert_eq!(spot_reach(Vec3::ZERO, &spot(20.0, 0.0, None), &away), Region::Nowhere);
    // A strip crossing the pool with its corners on both sides, outside the cone.
    let strip = floor([(-5.0, -0.05), (5.0, -0.05), (0.0, 0.05)]);
    assert_eq!(spot_reach(Vec3::ZERO, &spot(20.0, 0.0, None), &strip), Region::Cut);
}

#[test]
fn the_angle_range_matches_the_closed_form() {
    // An equilateral triangle centred on the axis at distance 1, circumradius r:
    // γ_min = 0, γ_max = atan r at the corners.
    let r = 0.5f32;
    let c = [0.0f32, 120.0, 240.0].map(|a| (r * a.to_radians().cos(), r * a.to_radians().sin()));
    let (lo, hi) = angle_range(-Vec3::Y, &floor(c));
    assert_eq!(lo, 0.0);
    assert!((hi - r.atan()).abs() < 1e-6, "{hi}");
    // Off the axis: γ_min to the nearest edge, here the edge x = 1 (z from −1 to 1)
    // whose nearest point to the axis direction is (1, −1, 0): 45°.
    let (lo, _) = angle_range(-Vec3::Y, &floor([(1.0, -1.0), (3.0, 0.0), (1.0, 1.0)]));
    assert!((lo - std::f32::consts::FRAC_PI_4).abs() < 1e-6, "{lo}");
}

#[test]
fn flaps_and_the_back_half_space_are_linear() {
    // Flaps y ∈ [−0.5, 0.5] in the light's frame (world x, for a spot shining down);
    // a long triangle from x = −5 to 5 has every corner outside the window yet
    // crosses it.
    let window = Flaps { x: None, y: Some(Range { min: -0.5, max: 0.5 }), z: None };
    let warn = WarnSpot { cos_cone: None, ..spot(90.0, 0.0, Some(window)) };
    let long = floor([(-5.0, -0.1), (5.0, -0.1), (5.0, 0.1)]);
    assert_eq!(spot_reach(Vec3::ZERO, &warn, &long), Region::Cut);
    // With p > 0 nothing behind the spot is lit: a triangle above it.
    let warn = WarnSpot { cos_cone: None, ..spot(90.0, 2.0, None) };
    let above = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0)];
    assert_eq!(spot_reach(Vec3::ZERO, &warn, &above), Region::Nowhere);
}

/// The front half-space `γ < 90°` bounds a spot at any exponent, `p = 0` too: over a
/// triangle above, across and below the plane through a spot shining down, the region
/// agrees with the per-pixel law (`Light::incident`) at the corners and at points inside
/// — all lit where it says everywhere, none where it says nowhere, both where it says cut
/// — including corners exactly on the plane (`γ = 90°`, not lit).
#[test]
fn the_front_half_space_bounds_every_spot_and_agrees_with_the_pixels() {
    use illum::lighting::{Light, Rgb};
    let at = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let triangles = [
        ([at(0.0, 1.0, 0.0), at(1.0, 1.0, 0.0), at(0.0, 1.0, 1.0)], Region::Nowhere),
        ([at(0.0, 0.0, 0.0), at(1.0, 0.5, 0.0), at(0.0, 0.5, 1.0)], Region::Nowhere),
        ([at(1.0, 0.0, 0.0), at(2.0, 0.5, 0.0), at(1.0, 0.5, 1.0)], Region::Nowhere),
        ([at(1.0, 0.0, 0.0), at(2.0, -0.5, 0.0), at(1.0, -0.5, 1.0)], Region::Cut),
        ([at(1.0, -1.0, 0.0), at(2.0, 1.0, 0.0), at(1.0, 1.0, 1.0)], Region::Cut),
        ([at(1.0, -0.1, 0.0), at(2.0, -1.0, 0.0), at(1.0, -1.0, 1.0)], Region::Everywhere),
    ];
    for p in [0.0, 0.5, 1.0, 2.0] {
        for cone in [None, Some(120f32.to_radians().cos())] {
            let warn = WarnSpot { cos_cone: cone, ..spot(90.0, p, None) };
            let light = Light::spot(Vec3::ZERO, Rgb::ONE, Attenuation::NONE, warn);
            for (k, (t, want)) in triangles.iter().enumerate() {
                let what = format!("p = {p}, cone {cone:?}, triangle {k}");
                assert_eq!(spot_reach(Vec3::ZERO, &warn, t), *want, "{what}");
                let mut lit = Vec::new();
                for (i, j) in (0..=8).flat_map(|i| (0..=8 - i).map(move |j| (i, j))) {
                    let (u, v) = (i as f32 / 8.0, j as f32 / 8.0);
                    let q = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
                    if q != Vec3::ZERO {
                        lit.push(light.incident(q).is_some());
                    }
                }
                let (any, all) = (lit.iter().any(|&l| l), lit.iter().all(|&l| l));
                let seen = match (any, all) {
                    (false, _) => Region::Nowhere,
                    (true, true) => Region::Everywhere,
                    (true, false) => Region::Cut,
                };
                assert_eq!(seen, *want, "{what}: the pixels");
            }
        }
    }
}

#[test]
fn the_clamp_sphere_inside_a_large_triangle_is_a_cut() {
    // f(d) = min(1, 1/(0.5 + 0.5 d²)) clamps for d < 1; a triangle 0.5 below the
    // light, corners 10 away: its nearest point (0.5) is within, its corners beyond.
    let a = Attenuation { a0: 0.5, a1: 0.0, a2: 0.5, clamp: true };
    let c = [(-10.0, -10.0), (10.0, -10.0), (0.0, 20.0)].map(|(x, z)| Vec3::new(x, -0.5, z));
    assert_eq!(clamp_region(Vec3::ZERO, &a, &c), Region::Cut);
    assert!((distance_to_triangle(Vec3::ZERO, &c) - 0.5).abs() < 1e-6);
    let far = c.map(|p| p + Vec3::new(0.0, -5.0, 0.0));
    assert_eq!(clamp_region(Vec3::ZERO, &a, &far), Region::Nowhere);
    let near = [0.1, 0.2, 0.3].map(|t| Vec3::new(t, -0.1, 0.0) + Vec3::Z * t * t);
    assert_eq!(clamp_region(Vec3::ZERO, &a, &near), Region::Everywhere);
}

#[test]
fn fast_phong_shows_a_spot_pool_inside_two_floor_triangles() {
    // The regression `light_region` fixes: a floor of two triangles, a spot's pool well
    // inside them. Fast Phong must fall back to exact Phong there, pixel for pixel.
    use illum::lighting::{Illumination, Light, Material, Rgb};
    use illum::scene::{Camera, ImageSettings, Object, Scene, Shading};
    use illum::shade::{render, Request};
    let mut mesh = illum::mesh::primitives::plane(1);
    mesh.transform(glam::Mat4::from_scale(Vec3::splat(10.0)));
    let warn = WarnSpot { exponent: 4.0, ..spot(20.0, 0.0, None) };
    let light = Light::spot(Vec3::new(1.0, 4.0, 0.5), Rgb::ONE, Attenuation::NONE, warn);
    let scene = Scene {
        image: ImageSettings { width: 120, height: 90, background: Rgb::ZERO },
        camera: Camera { eye: Vec3::new(0.0, 9.0, 0.01), ..Camera::default() },
        illumination: Illumination {
            i_a: Rgb::splat(0.1),
            lights: vec![light],
            form: Default::default(),
        },
        materials: vec![Material::default()],
        objects: vec![Object::new("floor", mesh, 0)],
        ..Scene::default()
    };
    let frame = |m| render(&scene.with_shading(m), &Request::default()).unwrap().pixels();
    let (exact, fast) = (frame(Shading::Phong), frame(Shading::FastPhong));
    let worst = (exact.iter().zip(&fast)).map(|(a, b)| (*a - *b).abs().max_element());
    assert!(worst.fold(0.0, f32::max) < 1e-6);
    assert!(exact.iter().any(|p| p.x > 0.5), "the pool is lit");
}
