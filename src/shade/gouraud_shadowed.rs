//! Gouraud shading with shadows, tested per pixel.
//!
//! Gouraud's intensities are computed at the vertices and interpolated; a shadow is not a
//! property of the receiver's vertices but of the occluder's outline, which crosses the
//! receiver's polygons anywhere. Tested at the vertices, a shadow smaller than a receiver
//! polygon would vanish (a teapot's on a two-triangle floor: entirely) and every shadow
//! edge would follow the receiver's mesh. So the lighting stays Gouraud's and only the
//! visibility is per pixel: each shadowed light's direct term is interpolated on its own,
//!
//! `I(x, y) = I₀(x, y) + Σ_j v_j(P(x, y)) I_j(x, y)`,
//!
//! `I_j` light `j`'s term `f(d) I_l [k_d (N·L) + k_s (N·H)^n_s]` at the vertices,
//! interpolated like Gouraud's `I`; `I₀` the rest (ambient, emission, the lights
//! without maps and a mirror's `W_R E(R)`); `v_j` the light's shadow-map visibility at the pixel's surface point
//! `P = (P/w)/(1/w)`. Where every `v_j = 1` this is exactly plain Gouraud (the terms sum to
//! the vertex intensity). Beyond [`MAX_SHADOWED`] lights with maps, the further lights'
//! visibility is tested at the vertices and folded into `I₀`.

use super::shadowing::{PositionCursor, PositionPlanes, Shadowed, Shadowing};
use super::ObjectView;
use crate::lighting::Rgb;
use crate::raster::{Gradients, Plane, ScreenTriangle, TriangleShader};
use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;
use rayon::prelude::*;

/// The most lights whose shadows are tested per pixel (the shader is compiled per count).
pub const MAX_SHADOWED: usize = 4;

/// Gouraud shading with per-pixel shadows of `S` lights; `PERSPECTIVE` as in
/// [`super::gouraud::Gouraud`].
pub struct GouraudShadowed<'a, const PERSPECTIVE: bool, const S: usize> {
    view: &'a ObjectView<'a>,
    shadow: Shadowed<'a>,
    /// The indices of the lights tested per pixel.
    lights: [usize; S],
    /// `I₀` at each vertex.
    base: Vec<Rgb>,
    /// `I_j` at each vertex.
    terms: Vec<[Rgb; S]>,
}

/// Per-triangle planes of `I₀` and each `I_j` (over `w` if perspective) and the position.
pub struct Setup<const S: usize> {
    base: Plane<Rgb>,
    terms: [Plane<Rgb>; S],
    position: PositionPlanes,
}

/// The interpolants at one pixel.
#[derive(Clone, Copy)]
pub struct Cursor<const S: usize> {
    base: Rgb,
    terms: [Rgb; S],
    position: PositionCursor,
}

impl<'a, const PERSPECTIVE: bool, const S: usize> GouraudShadowed<'a, PERSPECTIVE, S> {
    /// Splits the model at every vertex; `lights` are the lights tested per pixel (the
    /// first `S` with maps).
    pub fn new(view: &'a ObjectView<'a>, shadow: Shadowed<'a>, lights: [usize; S]) -> Self {
        let mesh = view.mesh;
        let mut shader = GouraudShadowed { view, shadow, lights, base: vec![], terms: vec![] };
        (shader.base, shader.terms) = (mesh.positions.par_iter().zip(&mesh.normals))
            .map(|(&p, &n)| shader.vertex(p, n))
            .unzip();
        shader
    }

    /// `I₀` and the `I_j` at a vertex with unit normal `n`.
    fn vertex(&self, p: Vec3, n: Vec3) -> (Rgb, [Rgb; S]) {
        let (view, maps) = (self.view, self.shadow.maps);
        let v = (view.eye - p).normalize_or_zero();
        let per_pixel = |k: usize| self.lights.contains(&k);
        let base = view.model.eval_with(p, n, v, |k, p| {
            if per_pixel(k) {
                0.0
            } else {
                maps.visibility(k, p, n)
            }
        });
        let base = base + view.mirror_term(n, v); // unshadowed: its map holds its shadows
        (base, self.lights.map(|k| view.model.light_term(k, p, n, v)))
    }

    /// The original triangle's vertex values (re-evaluated with the flipped normals on a
    /// back face under two-sided lighting).
    fn corners(&self, tri: &ScreenTriangle) -> [(Rgb, [Rgb; S]); 3] {
        let t = self.view.mesh.triangles[tri.id as usize];
        if tri.front || !self.view.two_sided {
            return t.map(|v| (self.base[v as usize], self.terms[v as usize]));
        }
        let (p, n) = (self.view.vertex_positions(tri.id), self.view.vertex_normals(tri.id, false));
        [0, 1, 2].map(|k| self.vertex(p[k], n[k]))
    }
}

impl<const PERSPECTIVE: bool, const S: usize> TriangleShader
    for GouraudShadowed<'_, PERSPECTIVE, S>
{
    type Setup = Setup<S>;
    type Cursor = Cursor<S>;

    fn setup(&self, tri: &ScreenTriangle, grad: &Gradients) -> Option<Setup<S>> {
        let c = self.corners(tri);
        let q = tri.v.map(|v| if PERSPECTIVE { v.inv_w } else { 1.0 });
        let plane = |i: [Rgb; 3]| {
            let i = tri.attr(i);
            grad.plane(i[0] * q[0], i[1] * q[1], i[2] * q[2])
        };
        Some(Setup {
            base: plane(c.map(|c| c.0)),
            terms: std::array::from_fn(|j| plane(c.map(|c| c.1[j]))),
            position: self.shadow.planes(self.view, tri, grad),
        })
    }

    #[inline]
    fn cursor(&self, s: &Setup<S>, x: f32, y: f32) -> Cursor<S> {
        Cursor {
            base: s.base.at(x, y),
            terms: s.terms.map(|t| t.at(x, y)),
            position: self.shadow.cursor(&s.position, x, y),
        }
    }

    #[inline]
    fn step(&self, s: &Setup<S>, c: &mut Cursor<S>) {
        c.base += s.base.a;
        for (t, plane) in c.terms.iter_mut().zip(&s.terms) {
            *t += plane.a;
        }
        self.shadow.step(&s.position, &mut c.position);
    }

    /// `pixels` steps as one multiply each.
    #[inline]
    fn advance(&self, s: &Setup<S>, c: &mut Cursor<S>, pixels: u32) {
        let k = pixels as f32;
        c.base += s.base.a * k;
        for (t, plane) in c.terms.iter_mut().zip(&s.terms) {
            *t += plane.a * k;
        }
        self.shadow.advance(&s.position, &mut c.position, pixels);
    }

    #[inline]
    fn shade(&self, s: &Setup<S>, c: &Cursor<S>) -> Rgb {
        let p = self.shadow.point(&c.position);
        let face = self.shadow.face_of(&s.position);
        let mut i = c.base;
        for (t, &k) in c.terms.iter().zip(&self.lights) {
            if *t != Rgb::ZERO {
                i += *t * self.shadow.visibility(face, k, p);
            }
        }
        if PERSPECTIVE {
            i * (1.0 / c.position.inv_w())
        } else {
            i
        }
    }

    const WIDE: bool = true;

    /// [`GouraudShadowed::shade`] for [`crate::simd::LANES`] pixels, one per lane: the
    /// interpolants of pixel `k` the cursor's plus `k` steps (a multiply, so a few ulps
    /// from the scalar path's additions), each light's visibility by the wide lookup.
    #[inline]
    fn shade_wide(&self, s: &Setup<S>, c: &Cursor<S>, mask: Mask) -> Vec3s {
        let p = self.shadow.points_wide(&s.position, &c.position);
        let face = self.shadow.face_of(&s.position);
        let mut i = Vec3s::ramp(c.base, s.base.a);
        for ((t, plane), &k) in c.terms.iter().zip(&s.terms).zip(&self.lights) {
            if *t == Rgb::ZERO && plane.a == Rgb::ZERO {
                continue; // light k adds nothing across these lanes
            }
            let v = self.shadow.visibility_wide(face, k, p, mask);
            i += Vec3s::ramp(*t, plane.a).scale(v);
        }
        if PERSPECTIVE {
            i.scale(F32s::splat(1.0) / c.position.inv_w_wide(&s.position))
        } else {
            i
        }
    }
}
