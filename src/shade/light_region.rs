//! Where over a triangle a light's switches hold: a spotlight's cone, flaps and back
//! half-space, and the attenuation's `min(1, ·)`. Fast Phong expands the smooth part of
//! the model in a Taylor series and must fall back to exact Phong where a switch changes
//! *inside* a triangle — which sampling the corners and the centre cannot see when the
//! boundary passes between them (a spot's whole pool inside two floor triangles).
//!
//! - A half-space (flaps: `x ∈ [min, max]` in the light's frame; `γ < 90°` for a spot
//!   at any `p`) is linear in `P`: its extremes over a triangle are at the corners.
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
/// its cone, its flaps and its front half-space.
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

/// `(γ_min, γ_max)`: the range of the angle between the unit axis `z` and the directions
/// from the apex to the points of the triangle with corners `q` (given relative to the
/// apex), in radians in [0, π]. γ_min is 0 if the ray along `z` meets the triangle, else
/// the angle to its nearest edge arc; γ_max is π if the ray along −`z` meets it, else π
/// minus the angle from −`z` to its nearest edge arc. An apex on a corner gives (0, π).
/// [`spot_reach`] compares it with the cone's half-angle δ.
pub fn angle_range(z: Vec3, q: &[Vec3; 3]) -> (f32, f32) {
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

/// The distance from `p` to the nearest point of the triangle with corners `c`: to its
/// plane where the foot of the perpendicular lies inside the triangle, else to the
/// nearest edge (for a degenerate triangle, always to the nearest edge).
/// [`clamp_region`] uses it as the nearest distance to the light.
pub fn distance_to_triangle(p: Vec3, c: &[Vec3; 3]) -> f32 {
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
