//! Phong shading: vertex normals and positions interpolated (perspective-correct, or the
//! normal linearly in screen space with `interpolation = "screen"`, the lecture's
//! recurrences), the normal renormalised, and the full illumination model evaluated at
//! every pixel — shadows too: each light's term is scaled by its visibility at the
//! pixel's own point. A mirror adds `W_R E(R)` per pixel with the interpolated normal
//! ([`super::environment`]).

use super::shadowing::{Shadowing, Unshadowed};
use super::ObjectView;
use crate::lighting::Rgb;
use crate::raster::{Gradients, Offsets, Plane, ScreenTriangle, TriangleShader};
use crate::simd::{F32s, Mask, Vec3s, LANES};
use glam::Vec3;

/// Phong shading of one object; `S` says whether shadows are tested.
pub struct Phong<'a, S: Shadowing = Unshadowed> {
    view: &'a ObjectView<'a>,
    shadow: S,
}

/// Per-triangle planes of `N/w` (or `N`, in screen space), `P/w` and `1/w`, and the
/// shadow test's face data.
pub struct Setup<F = ()> {
    normal: Plane<Vec3>,
    position: Plane<Vec3>,
    inv_w: Plane<f32>,
    face: F,
}

/// The interpolants at one pixel.
#[derive(Clone, Copy)]
pub struct Cursor {
    normal: Vec3,
    position: Vec3,
    inv_w: f32,
}

impl<'a> Phong<'a> {
    /// Phong shading for `view`, without shadows.
    pub fn new(view: &'a ObjectView<'a>) -> Self {
        Phong { view, shadow: Unshadowed }
    }
}

impl<'a, S: Shadowing> Phong<'a, S> {
    /// Phong shading for `view` with the shadow test `shadow`.
    pub fn with_shadows(view: &'a ObjectView<'a>, shadow: S) -> Self {
        Phong { view, shadow }
    }

    /// The shadow test.
    pub fn shadowing(&self) -> &S {
        &self.shadow
    }

    /// The per-triangle planes (shared with fast Phong's fallback).
    #[inline(always)]
    pub fn planes(&self, tri: &ScreenTriangle, grad: &Gradients) -> Setup<S::Face> {
        let q = tri.v.map(|v| v.inv_w);
        let q_n = self.view.normal_weights(q);
        let n = tri.attr(self.view.vertex_normals(tri.id, tri.front));
        let p = tri.attr(self.view.vertex_positions(tri.id));
        let (n, p) = ([0, 1, 2].map(|k| n[k] * q_n[k]), [0, 1, 2].map(|k| p[k] * q[k]));
        Setup {
            normal: grad.plane(n[0], n[1], n[2]),
            position: grad.plane(p[0], p[1], p[2]),
            inv_w: grad.plane(q[0], q[1], q[2]),
            face: self.shadow.face(self.view, tri),
        }
    }
}

impl<S: Shadowing> Phong<'_, S> {
    /// The model at the lanes' points `p` with unit normals `n`, each light's term scaled
    /// by its shadow visibility in lanes, for triangle setup `s`.
    #[inline(always)]
    fn shade_lanes(&self, s: &Setup<S::Face>, p: Vec3s, n: Vec3s, mask: Mask) -> Vec3s {
        if !S::ENABLED {
            return self.view.intensity_wide(p, n, mask);
        }
        self.view.intensity_wide_with(p, n, mask, |i, p, lit| {
            self.shadow.visibility_wide(&s.face, i, p, lit)
        })
    }
}

impl<S: Shadowing> TriangleShader for Phong<'_, S> {
    type Setup = Setup<S::Face>;
    type Cursor = Cursor;

    #[inline(always)]
    fn setup(&self, tri: &ScreenTriangle, grad: &Gradients) -> Option<Self::Setup> {
        Some(self.planes(tri, grad))
    }

    #[inline]
    fn cursor(&self, s: &Self::Setup, x: f32, y: f32) -> Cursor {
        Cursor { normal: s.normal.at(x, y), position: s.position.at(x, y), inv_w: s.inv_w.at(x, y) }
    }

    #[inline]
    fn step(&self, s: &Self::Setup, c: &mut Cursor) {
        c.normal += s.normal.a;
        c.position += s.position.a;
        c.inv_w += s.inv_w.a;
    }

    #[inline]
    fn shade(&self, s: &Self::Setup, c: &Cursor) -> Rgb {
        let w = 1.0 / c.inv_w;
        let n = c.normal.normalize_or_zero();
        let p = c.position * w;
        if S::ENABLED {
            self.view.intensity_with(p, n, |i, p| self.shadow.visibility(&s.face, i, p))
        } else {
            self.view.intensity(p, n)
        }
    }

    const WIDE: bool = true;

    /// [`Phong::shade`] for [`crate::simd::LANES`] pixels, one per lane: the interpolants
    /// of pixel `k` are the cursor's plus `k` steps (a multiply instead of `k` additions,
    /// so they may differ from the scalar path's by a few ulps), then the same model.
    #[inline(always)]
    fn shade_wide(&self, s: &Self::Setup, c: &Cursor, mask: Mask) -> Vec3s {
        let k = F32s::lane_index();
        let inv_w = F32s::splat(c.inv_w) + k * F32s::splat(s.inv_w.a);
        let w = F32s::splat(1.0) / inv_w;
        let n = Vec3s::ramp(c.normal, s.normal.a).normalize_or_zero();
        let p = Vec3s::ramp(c.position, s.position.a).scale(w);
        self.shade_lanes(s, p, n, mask)
    }

    /// Several rows' pixels are packed into full groups.
    #[inline(always)]
    fn takes_rows(&self, _: &Self::Setup) -> bool {
        true
    }

    /// [`Phong::shade_wide`] for pixels of any rows: lane `k`'s interpolants are the
    /// cursor's plus `dx_k` steps along the row and `dy_k` down (two multiplies, so again
    /// a few ulps from the scalar path's additions), then the same model.
    #[inline(always)]
    fn shade_rows(&self, s: &Self::Setup, c: &Cursor, at: &Offsets, mask: Mask) -> Vec3s {
        let w = F32s::splat(1.0) / at.plane(c.inv_w, &s.inv_w);
        let n = at.plane3(c.normal, &s.normal).normalize_or_zero();
        let p = at.plane3(c.position, &s.position).scale(w);
        self.shade_lanes(s, p, n, mask)
    }

    /// The pixels of narrow spans are gathered: their cursors hold all a pixel needs.
    const GATHER: bool = true;

    /// [`Phong::shade`] for up to [`crate::simd::LANES`] pixels of any triangles, one per
    /// lane, by the same model as [`Phong::shade_wide`]; with shadows, each lane's light
    /// is tested against its own triangle's face (by the scalar test: the lanes' faces
    /// differ).
    #[inline(always)]
    fn shade_gathered(&self, pixels: &[(&Self::Setup, Cursor)]) -> Vec3s {
        let lane = |k: usize| *pixels.get(k).unwrap_or(&pixels[0]); // unused lanes: pixel 0
        let lanes: [(&Self::Setup, Cursor); LANES] = std::array::from_fn(lane);
        let w = F32s::splat(1.0) / F32s::from_array(lanes.map(|(_, c)| c.inv_w));
        let n = Vec3s::from_lanes(lanes.map(|(_, c)| c.normal)).normalize_or_zero();
        let p = Vec3s::from_lanes(lanes.map(|(_, c)| c.position)).scale(w);
        let mask = Mask::from_bits((1 << pixels.len()) - 1);
        if !S::ENABLED {
            return self.view.intensity_wide(p, n, mask);
        }
        self.view.intensity_wide_with(p, n, mask, |i, p, lit| {
            let (p, lit) = (p.to_lanes(), lit.bits());
            let visible = |k: usize| match lit & (1 << k) {
                0 => 0.0,
                _ => self.shadow.visibility(&lanes[k].0.face, i, p[k]),
            };
            F32s::from_array(std::array::from_fn(visible))
        })
    }

    #[inline]
    fn advance(&self, s: &Self::Setup, c: &mut Cursor, pixels: u32) {
        let k = pixels as f32;
        c.normal += s.normal.a * k;
        c.position += s.position.a * k;
        c.inv_w += s.inv_w.a * k;
    }
}
