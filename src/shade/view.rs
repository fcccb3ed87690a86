//! [`ObjectView`]: one object as every shader sees it in one frame — its mesh, its
//! material's prepared model, the eye, its two-sidedness, the frame's shadow maps and its
//! mirror term.

use super::environment::Mirror;
use crate::lighting::{Rgb, Surface, TabledSurface};
use crate::mesh::Mesh;
use crate::scene::Interpolation;
use crate::shadow::ShadowMaps;
use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;

/// One object as a shader sees it in one frame.
pub struct ObjectView<'a> {
    /// The world-space mesh.
    pub mesh: &'a Mesh,
    /// The illumination model prepared for the object's material, with its power tables
    /// (built once per frame per material).
    pub model: &'a TabledSurface<'a>,
    /// The eye position (world space), for the local viewer `V`.
    pub eye: Vec3,
    /// Whether back faces are lit with the normal flipped toward the viewer.
    pub two_sided: bool,
    /// The frame's shadow maps, if this object receives shadows and any light has one.
    pub shadows: Option<&'a ShadowMaps>,
    /// How Phong and fast Phong interpolate the normal: `N/w` (perspective-correct) or
    /// `N` linearly in screen space (the lecture's recurrences along edges and scan
    /// lines). The surface point is perspective-correct either way: it is where the
    /// pixel's ray meets the triangle.
    pub interpolation: Interpolation,
    /// The mirror term `W_R E(R)` from the object's environment map, if it is a mirror
    /// and the frame has maps ([`super::environment`]); added by every method.
    pub mirror: Option<Mirror<'a>>,
    /// Whether the draw culls back faces (then what only back faces use need not be
    /// computed).
    pub culls_back_faces: bool,
}

impl<'a> ObjectView<'a> {
    /// The prepared model's per-light products.
    #[inline]
    pub fn surface(&self) -> &Surface<'a> {
        &self.model.surface
    }

    /// The unit normals of the original triangle `id`'s vertices, flipped for a
    /// back-facing triangle under two-sided lighting.
    #[inline]
    pub fn vertex_normals(&self, id: u32, front: bool) -> [Vec3; 3] {
        let n = self.mesh.triangles[id as usize].map(|v| self.mesh.normals[v as usize]);
        if !front && self.two_sided {
            n.map(|n| -n)
        } else {
            n
        }
    }

    /// The weights of a triangle's vertex normals in their interpolation plane: `1/w_k`
    /// (the plane of `N/w`, perspective-correct) or 1 (`N` linear in screen space).
    #[inline]
    pub fn normal_weights(&self, inv_w: [f32; 3]) -> [f32; 3] {
        match self.interpolation {
            Interpolation::Perspective => inv_w,
            Interpolation::Screen => [1.0; 3],
        }
    }

    /// The world positions of the original triangle `id`'s vertices.
    #[inline]
    pub fn vertex_positions(&self, id: u32) -> [Vec3; 3] {
        self.mesh.triangles[id as usize].map(|v| self.mesh.positions[v as usize])
    }

    /// The model at `p` with unit normal `n`, seen from the eye, with the mirror term.
    #[inline(always)]
    pub fn intensity(&self, p: Vec3, n: Vec3) -> Rgb {
        let v = (self.eye - p).normalize_or_zero();
        self.model.eval(p, n, v) + self.mirror_term(n, v)
    }

    /// As [`ObjectView::intensity`], each light `i`'s direct term scaled by
    /// `visible(i, p)` (its shadow-map visibility); the mirror term is not shadowed (its
    /// map holds the shadows it sees).
    #[inline(always)]
    pub fn intensity_with(&self, p: Vec3, n: Vec3, visible: impl Fn(usize, Vec3) -> f32) -> Rgb {
        let v = (self.eye - p).normalize_or_zero();
        self.model.eval_with(p, n, v, visible) + self.mirror_term(n, v)
    }

    /// [`ObjectView::intensity_with`] of [`crate::simd::LANES`] points with unit normals,
    /// one per lane (the lanes of `mask`; the others give any value): `V` normalised by
    /// `rsqrt`, the model by its wide evaluator ([`TabledSurface::eval_with_wide`]), each
    /// light `i`'s term scaled by `visible(i, p, lit)` for the lanes `lit` it reaches.
    #[inline(always)]
    pub fn intensity_wide_with(
        &self,
        p: Vec3s,
        n: Vec3s,
        mask: Mask,
        visible: impl Fn(usize, Vec3s, Mask) -> F32s,
    ) -> Vec3s {
        let v = (Vec3s::splat(self.eye) - p).normalize_or_zero();
        let local = self.model.eval_with_wide(p, n, v, mask, visible);
        match &self.mirror {
            None => local,
            Some(m) => local + m.term_wide(p, n, self.eye, mask),
        }
    }

    /// [`ObjectView::intensity`] of [`crate::simd::LANES`] points, one per lane.
    #[inline(always)]
    pub fn intensity_wide(&self, p: Vec3s, n: Vec3s, mask: Mask) -> Vec3s {
        self.intensity_wide_with(p, n, mask, |_, _, _| F32s::splat(1.0))
    }

    /// `W_R E(R)` with unit normal `n` and unit view vector `v`; zero if not a mirror.
    #[inline(always)]
    pub fn mirror_term(&self, n: Vec3, v: Vec3) -> Rgb {
        self.mirror.as_ref().map_or(Rgb::ZERO, |m| m.term(n, v))
    }
}
