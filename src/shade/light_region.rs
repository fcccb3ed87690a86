//! Where over a triangle a light's switches hold: a spotlight's cone, flaps and back
//! half-space, and the attenuation's `min(1, ·)`. Fast Phong expands the smooth part of
//! the model in a Taylor series and must fall back to exact Phong where a switch changes
//! *inside* a triangle — which sampling the corners and the centre cannot see when the
//! boundary passes between them (a spot's whole pool inside two floor triangles).
//!
//! - A half-space (flaps: `x ∈ [min, max]` in the light's frame; `γ < 90°` for a spot
//!   with `p > 0`) is linear in `P`: its extremes over a triangle are at the corners.
//! - The cone `γ ≤ δ`: the angle from the axis ranges over the triangle seen from the
//!   light between `γ_min` (0 if the axis ray pierces it, else the nearest edge arc) and
//!   `γ_max` (π if the backward ray pierces it, else the farthest edge arc).
//! - The clamp `a₀ + a₁d + a₂d² < 1`, increasing in `d`: `d` ranges from the triangle's
//!   distance to the light (its nearest point) to its farthest corner.

use crate::lighting::attenuation::Attenuation;
use crate::lighting::spot::WarnSpot;
use glam::Vec3;

/// How a condition holds over a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// At no point.
    Nowhere,
    /// At every point.
    Everywhere,
    /// At some points and not others.
    Cut,
}

impl Region {
    /// Both conditions (`self` and `other`).
    fn and(self, other: Region) -> Region {
        match (self, other) {
            (Region::Nowhere, _) | (_, Region::Nowhere) => Region::Nowhere,
            (Region::Everywhere, Region::Everywhere) => Region::Everywhere,
            _ => Region::Cut,
        }
    }

    /// From the range `[lo, hi]` of a quantity and the condition `value < limit`.
    fn below(lo: f32, hi: f32, limit: f32) -> Region {
        if hi < limit {
            Region::Everywhere
        } else if lo >= limit {
            Region::Nowhere
        } else {
            Region::Cut
        }
    }
}

/// Where the spot `warn` at `position` sends light over the triangle `corners`: inside
/// its cone, its flaps and (with `p > 0`) its front half-space.
pub fn spot_reach(position: Vec3, warn: &WarnSpot, corners: &[Vec3; 3]) -> Region {
    let q = corners.map(|c| c - position);
    let half_space = |axis: Vec3, min: f32, max: f32| {
        let t = q.map(|q| q.dot(axis));
        let (lo, hi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        Region::below(-hi, -lo, -min).and(Region::below(lo, hi, max))
    };
    let mut region = Region::Everywhere;
    for (axis, min, max) in warn.limits().into_iter().flatten() {
        region = region.and(half_space(axis, min, max));
    }
    if let Some(cos_delta) = warn.cos_cone {
        let (lo, hi) = angle_range(warn.frame.z, &q);
        let delta = cos_delta.clamp(-1.0, 1.0).acos();
        region = region.and(Region::below(lo, hi, delta + ANGLE_EPS));
    }
    region
}

/// Where `min(1, ·)` clamps (`a₀ + a₁d + a₂d² < 1`) over the triangle, `d` the distance
/// to the light at `position`.
pub fn clamp_region(position: Vec3, a: &Attenuation, corners: &[Vec3; 3]) -> Region {
    if !a.clamp {
        return Region::Nowhere;
    }
    // The denominator increases with d: its range is that of d's ends.
    let far = corners.iter().map(|c| c.distance(position)).fold(0.0, f32::max);
    let near = distance_to_triangle(position, corners);
    Region::below(a.denominator(near), a.denominator(far), 1.0)
}

/// Angles within this (radians) of the cone's edge count as on it.
const ANGLE_EPS: f32 = 1e-4;

/// `[γ_min, γ_max]`: the angles from unit axis `z` of the triangle with corners `q`
/// (relative to the apex).
fn angle_range(z: Vec3, q: &[Vec3; 3]) -> (f32, f32) {
    let a = q.map(|q| q.normalize_or_zero());
    if a.contains(&Vec3::ZERO) {
        return (0.0, std::f32::consts::PI); // the apex on a corner: every direction
    }
    let edges = [(a[0], a[1]), (a[1], a[2]), (a[2], a[0])];
    let nearest = |u: Vec3| edges.iter().map(|&(p, q)| arc_angle(u, p, q)).fold(f32::MAX, f32::min);
    let lo = if pierces(z, q) { 0.0 } else { nearest(z) };
    let hi = if pierces(-z, q) { std::f32::consts::PI } else { std::f32::consts::PI - nearest(-z) };
    (lo, hi)
}

/// The smallest angle between unit `u` and the great-circle arc from unit `a` to `b`.
fn arc_angle(u: Vec3, a: Vec3, b: Vec3) -> f32 {
    let angle = |v: Vec3| u.dot(v).clamp(-1.0, 1.0).acos();
    let ends = angle(a).min(angle(b));
    let n = a.cross(b);
    let p = u - n * (u.dot(n) / n.length_squared());
    let Some(p) = p.try_normalize().filter(|_| n.length_squared() > 1e-12) else { return ends };
    let on_arc = a.cross(p).dot(n) >= 0.0 && p.cross(b).dot(n) >= 0.0;
    if on_arc {
        angle(p).min(ends)
    } else {
        ends
    }
}

/// Whether the ray from the apex along `d` meets the triangle `q` (relative to the apex).
fn pierces(d: Vec3, q: &[Vec3; 3]) -> bool {
    let (e1, e2) = (q[1] - q[0], q[2] - q[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-20 {
        return false; // the ray lies in the triangle's plane: the edges decide
    }
    let s = -q[0];
    let u = s.dot(p) / det;
    let r = s.cross(e1);
    let v = d.dot(r) / det;
    let t = e2.dot(r) / det;
    u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0
}

/// The distance from `p` to the triangle: to its plane where the foot lies inside, else
/// to the nearest edge.
fn distance_to_triangle(p: Vec3, c: &[Vec3; 3]) -> f32 {
    let n = (c[1] - c[0]).cross(c[2] - c[0]);
    if let Some(n) = n.try_normalize() {
        let foot = p - n * n.dot(p - c[0]);
        let inside = (0..3).all(|k| (c[(k + 1) % 3] - c[k]).cross(foot - c[k]).dot(n) >= 0.0);
        if inside {
            return n.dot(p - c[0]).abs();
        }
    }
    let segment = |a: Vec3, b: Vec3| {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
        p.distance(a + ab * t)
    };
    segment(c[0], c[1]).min(segment(c[1], c[2])).min(segment(c[2], c[0]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::spot::{Flaps, LightFrame, Range};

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
        let c =
            [0.0f32, 120.0, 240.0].map(|a| (r * a.to_radians().cos(), r * a.to_radians().sin()));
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
        // The regression this module fixes: a floor of two triangles, a spot's pool well
        // inside them. Fast Phong must fall back to exact Phong there, pixel for pixel.
        use crate::lighting::{Illumination, Light, Material, Rgb};
        use crate::scene::{Camera, ImageSettings, Object, Scene, Shading};
        use crate::shade::{render, Request};
        let mut mesh = crate::mesh::primitives::plane(1);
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
}
