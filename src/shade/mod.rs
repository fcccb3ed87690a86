//! The lecture's polygon rendering methods, each a shader for the rasterizer, with
//! shadows from the frame's shadow maps ([`crate::shadow`]) and transparency blended by
//! the rasterizer's A-buffer ([`mod@render`]).
//!
//! Where each method tests shadows: flat at the polygon's centroid (one visibility per
//! polygon, as its one intensity); Gouraud per pixel on the intensities interpolated from
//! the vertices, light by light ([`gouraud_shadowed`] says why); Phong and fast Phong per
//! pixel ([`shadowing`]).

/// A surface-rendering method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    /// Constant intensity per polygon, evaluated at its centroid with its face normal.
    Flat,
    /// Intensities computed at the vertices and interpolated.
    Gouraud,
    /// Normals interpolated, the full model per pixel.
    #[default]
    Phong,
    /// Bishop & Weimer's second-order Taylor expansion of Phong shading.
    FastPhong,
}

impl Shading {
    /// All four methods, in the lecture's order.
    pub const ALL: [Shading; 4] =
        [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong];

    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
            Shading::FastPhong => "fast-phong",
        }
    }
}

/// How Gouraud intensities are interpolated across a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Perspective-correct (linear in eye space).
    #[default]
    Perspective,
    /// Linear in screen space, the lecture's edge-then-scanline recurrences.
    Screen,
}

/// What happens to triangles facing away from the viewer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BackFaces {
    /// Cull on closed meshes, two-sided lighting on open ones.
    #[default]
    Auto,
    /// Draw them with the normal flipped toward the viewer.
    TwoSided,
    /// Do not draw them.
    Cull,
}

pub mod fast_phong;
pub mod flat;
pub mod gouraud;
pub mod gouraud_shadowed;
pub mod jet;
pub mod light_region;
pub mod phong;
pub mod render;
pub mod shadowing;

pub use render::{
    render, render_into, render_scalar, render_with, render_with_maps, render_with_options,
    RenderOptions,
};

use crate::lighting::{FastSurface, Rgb, Surface};
use crate::mesh::Mesh;
use crate::shadow::ShadowMaps;
use glam::Vec3;

/// One object as a shader sees it in one frame.
pub struct ObjectView<'a> {
    /// The world-space mesh.
    pub mesh: &'a Mesh,
    /// The illumination model prepared for the object's material.
    pub surface: Surface<'a>,
    /// Its per-pixel evaluator (power tables), tested against `surface`.
    pub fast: FastSurface<'a>,
    /// The eye position (world space), for the local viewer `V`.
    pub eye: Vec3,
    /// Whether back faces are lit with the normal flipped toward the viewer.
    pub two_sided: bool,
    /// The frame's shadow maps, if this object receives shadows and any light has one.
    pub shadows: Option<&'a ShadowMaps>,
}

impl ObjectView<'_> {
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

    /// The world positions of the original triangle `id`'s vertices.
    #[inline]
    pub fn vertex_positions(&self, id: u32) -> [Vec3; 3] {
        self.mesh.triangles[id as usize].map(|v| self.mesh.positions[v as usize])
    }

    /// The model at `p` with unit normal `n`, seen from the eye.
    #[inline(always)]
    pub fn intensity(&self, p: Vec3, n: Vec3) -> Rgb {
        self.fast.eval(p, n, (self.eye - p).normalize_or_zero())
    }

    /// As [`ObjectView::intensity`], each light `i`'s direct term scaled by
    /// `visible(i, p)` (its shadow-map visibility).
    #[inline(always)]
    pub fn intensity_with(&self, p: Vec3, n: Vec3, visible: impl Fn(usize, Vec3) -> f32) -> Rgb {
        self.fast.eval_with(p, n, (self.eye - p).normalize_or_zero(), visible)
    }
}
