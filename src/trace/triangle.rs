//! The watertight ray–triangle test of Woop, Benthin & Wald, "Watertight Ray/Triangle
//! Intersection", Journal of Computer Graphics Techniques 2(1), 2013.
//!
//! The ray is turned into a shear ([`RayShear`], once per ray) that maps it onto the +z
//! axis from the origin; each vertex is translated by the ray origin and sheared, and the
//! three 2D edge functions `U, V, W` of the sheared triangle decide the hit by their signs.
//! A vertex shared by two triangles is sheared to the same floats in both, and an edge
//! function depends only on its edge's two vertices, so the two triangles at a shared edge
//! see the same edge function with opposite signs: a ray through the edge hits at least
//! one of them — no cracks in a mesh, with no epsilon. (When an edge function rounds to
//! exactly 0 it is recomputed in `f64`, where the products of `f32`s are exact and the
//! difference rounds with the right sign.)

use crate::lighting::Real;
use glam::{Vec3, Vec3A};

/// A triangle `v0, v1, v2`, counter-clockwise seen from its front.
///
/// The vertices are stored as given (not as a vertex and two edges): the watertight test
/// needs a shared vertex to be the same floats in every triangle that uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// The first vertex.
    pub v0: Vec3A,
    /// The second vertex.
    pub v1: Vec3A,
    /// The third vertex.
    pub v2: Vec3A,
}

/// Where a ray meets a triangle: `P = v0 + u (v1 − v0) + v (v2 − v0) = origin + t dir`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriHit {
    /// The ray parameter.
    pub t: f32,
    /// Barycentric weight of `v1`.
    pub u: f32,
    /// Barycentric weight of `v2`.
    pub v: f32,
}

/// The per-ray part of the watertight test: the ray origin, the permutation of axes
/// `(kx, ky, kz)` with `kz` the dominant axis of the direction `d` (`kx`, `ky` swapped when
/// `d[kz] < 0` to keep the winding), and the shear `S_x = −d[kx]/d[kz]`,
/// `S_y = −d[ky]/d[kz]`, `S_z = 1/d[kz]` that maps `d` onto `(0, 0, 1)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayShear {
    /// The ray origin.
    pub origin: Vec3A,
    /// The axes: `k[0] = kx`, `k[1] = ky`, `k[2] = kz`.
    pub k: [usize; 3],
    /// `(S_x, S_y, S_z)`.
    pub s: Vec3A,
}

impl RayShear {
    /// The shear of the ray `origin + t dir` (`dir` non-zero).
    #[inline]
    pub fn new(origin: Vec3A, dir: Vec3A) -> Self {
        let a = dir.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let s = Vec3A::new(-dir[kx] / dir[kz], -dir[ky] / dir[kz], 1.0 / dir[kz]);
        RayShear { origin, k: [kx, ky, kz], s }
    }
}

impl Triangle {
    /// The triangle with vertices `a, b, c`.
    pub fn new(a: Vec3, b: Vec3, c: Vec3) -> Self {
        Triangle { v0: a.into(), v1: b.into(), v2: c.into() }
    }

    /// The edge `v1 − v0`.
    #[inline]
    pub fn e1(&self) -> Vec3A {
        self.v1 - self.v0
    }

    /// The edge `v2 − v0`.
    #[inline]
    pub fn e2(&self) -> Vec3A {
        self.v2 - self.v0
    }

    /// The nearest intersection of `origin + t dir` with `t_min < t < t_max`, if any
    /// (builds the ray's [`RayShear`]; loops over many triangles should build it once and
    /// call [`Triangle::intersect_sheared`]).
    #[inline]
    pub fn intersect(&self, origin: Vec3A, dir: Vec3A, t_min: f32, t_max: f32) -> Option<TriHit> {
        self.intersect_sheared(&RayShear::new(origin, dir), t_min, t_max)
    }

    /// The watertight test (Woop, Benthin & Wald, JCGT 2013) of the sheared ray `r`: the
    /// intersection with `t_min < t < t_max`, if any.
    ///
    /// With `A, B, C = v0, v1, v2 − origin` and, per vertex,
    /// `P_x = P[kx] + S_x P[kz]`, `P_y = P[ky] + S_y P[kz]`, `P_z = S_z P[kz]`, the edge
    /// functions are `U = C_x B_y − C_y B_x`, `V = A_x C_y − A_y C_x`,
    /// `W = B_x A_y − B_y A_x` (recomputed in `f64` when any is exactly 0). The ray misses
    /// when their signs are mixed or `det = U + V + W = 0`; otherwise
    /// `T = U A_z + V B_z + W C_z`, `t = T/det`, and the barycentric weights of `v1`, `v2`
    /// are `V/det`, `W/det`. The range of `t` is checked on `T` against `det` by
    /// sign-aware comparisons before the division. Edges and vertices are inclusive, both
    /// triangles at a shared edge may report it, which is harmless for the nearest hit.
    /// Rays in the triangle's plane miss.
    #[inline]
    pub fn intersect_sheared(&self, r: &RayShear, t_min: f32, t_max: f32) -> Option<TriHit> {
        let at = |p: Vec3A| Vec3A::to_array(&(p - r.origin));
        let s = [r.s.x, r.s.y, r.s.z];
        let [a, b, c] = [self.v0, self.v1, self.v2].map(|p| shear(at(p), r.k, s));
        let [u, v, w] = edges(a, b, c);
        if u == 0.0 || v == 0.0 || w == 0.0 {
            // On an edge or vertex to f32 precision: the products of f32s are exact in f64
            // and their difference rounds with the exact sign.
            let wide = |p: [f32; 3]| p.map(f64::from);
            let [u, v, w] = edges(wide(a), wide(b), wide(c));
            let z = [a[2], b[2], c[2]].map(f64::from);
            let (hit, t, u, v) = solve(u, v, w, z, t_min as f64, t_max as f64);
            let (t, u, v) = (t as f32, u as f32, v as f32);
            return (hit && t > t_min && t < t_max).then_some(TriHit { t, u, v });
        }
        let (hit, t, u, v) = solve(u, v, w, [a[2], b[2], c[2]], t_min, t_max);
        hit.then_some(TriHit { t, u, v })
    }

    #[inline]
    pub fn point(&self, u: f32, v: f32) -> Vec3 {
        (self.v0 + u * self.e1() + v * self.e2()).into()
    }

    /// The unit geometric normal `e1 × e2 / |e1 × e2|` (front side; zero if degenerate).
    #[inline]
    pub fn normal(&self) -> Vec3 {
        Vec3::from(self.e1().cross(self.e2())).normalize_or_zero()
    }

    /// Corner-wise minimum and maximum.
    pub fn bounds(&self) -> (Vec3A, Vec3A) {
        let (a, b, c) = (self.v0, self.v1, self.v2);
        (a.min(b).min(c), a.max(b).max(c))
    }
}

/// A vertex `P` (relative to the ray's origin) sheared onto the ray's frame:
/// `(P[kx] + S_x P[kz], P[ky] + S_y P[kz], S_z P[kz])`.
#[inline(always)]
pub(super) fn shear<F: Real>(p: [F; 3], k: [usize; 3], s: [F; 3]) -> [F; 3] {
    let [kx, ky, kz] = k;
    let [s_x, s_y, s_z] = s;
    [p[kx] + s_x * p[kz], p[ky] + s_y * p[kz], s_z * p[kz]]
}

/// The edge functions `U = C_x B_y − C_y B_x`, `V = A_x C_y − A_y C_x`,
/// `W = B_x A_y − B_y A_x` of the sheared vertices.
#[inline(always)]
pub(super) fn edges<F: Real>(a: [F; 3], b: [F; 3], c: [F; 3]) -> [F; 3] {
    let edge = |p: [F; 3], q: [F; 3]| p[0] * q[1] - p[1] * q[0];
    [edge(c, b), edge(a, c), edge(b, a)]
}

/// Whether the edge functions `u, v, w` and sheared depths `z` make a hit with
/// `t_min < t < t_max`, and its `(t, b1, b2)` (meaningful where it does): the signs must
/// not be mixed, and `T = U z_0 + V z_1 + W z_2` must lie within `(t_min, t_max)·det`,
/// compared as `T·sign(det)` against `t·|det|` before dividing (so `det = 0` misses);
/// the quotient is checked again so that the range holds exactly.
#[inline(always)]
pub(super) fn solve<F: Real>(
    u: F,
    v: F,
    w: F,
    z: [F; 3],
    t_min: F,
    t_max: F,
) -> (F::Mask, F, F, F) {
    let zero = F::splat(0.0);
    let mixed = (u.lt(zero) | v.lt(zero) | w.lt(zero)) & (u.gt(zero) | v.gt(zero) | w.gt(zero));
    let det = u + v + w;
    let t_scaled = u * z[0] + v * z[1] + w * z[2];
    let negative = det.lt(zero);
    let t_signed = F::select(negative, zero - t_scaled, t_scaled);
    let det_abs = F::select(negative, zero - det, det);
    let within = t_signed.gt(t_min * det_abs) & t_signed.lt(t_max * det_abs);
    let inv_det = det.recip();
    let t = t_scaled * inv_det;
    (!mixed & within & t.gt(t_min) & t.lt(t_max), t, v * inv_det, w * inv_det)
}
