//! The rasterizer: homogeneous clipping, fixed-point edge functions with a top-left fill
//! rule, a depth buffer, and the frame cut into tiles rendered in parallel.
//!
//! Work is split as the lecture's methods need it: per triangle a setup
//! ([`TriangleShader::setup`]), per pixel only additions ([`TriangleShader::step`]) and
//! the shading itself. The pipeline is monomorphised over the shader: no dynamic dispatch
//! per pixel.
//!
//! Outside the reference path each row's covered pixels are found first, exactly, from
//! the edge functions ([`span`]), and only they are walked. A shader with a SIMD path
//! ([`TriangleShader::WIDE`]: flat, Phong, fast Phong, Gouraud with per-pixel shadows) is
//! handed [`LANES`] of them at a time ([`TriangleShader::shade_wide_from`]), depth-tested
//! a group at a time; the interpolants of lane `k` are the row's cursor's plus
//! `first + k` steps. Phong packs the passing pixels of several rows of a triangle into
//! full groups instead ([`TriangleShader::takes_rows`], [`rows`]). Each row's colours are
//! fetched into the cache a few rows ahead. A frame with
//! [`Frame::pixel_by_pixel`] set drives every shader pixel by pixel over every pixel of
//! the triangle's box: the scalar path the fast ones are tested against.

pub mod attr;
pub mod clip;
pub mod edge;
pub mod framebuffer;
mod gather;
pub mod phases;
pub mod pipeline;
pub mod rows;
pub mod scratch;
pub mod span;

pub use attr::{Attr, Gradients, Plane};
pub use framebuffer::{Fragment, Frame, Tile, TILE};
pub use pipeline::{draw, draw_depth, draw_transparent, Cull};
pub use rows::Offsets;

use crate::lighting::Rgb;
use crate::simd::{Mask, Vec3s, LANES};
use glam::Vec3;

/// A vertex after projection: screen position (pixels, y down), window depth, `1/w`, and
/// its barycentric weights with respect to the triangle it was clipped from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenVertex {
    /// Screen x in pixels (snapped to the sub-pixel grid).
    pub x: f32,
    /// Screen y in pixels, row 0 at the top (snapped).
    pub y: f32,
    /// Window depth `z/w · ½ + ½`.
    pub z: f32,
    /// `1/w`, for perspective-correct interpolation.
    pub inv_w: f32,
    /// Weights of the original triangle's vertices (a unit vector when not clipped).
    pub bary: Vec3,
}

/// A triangle ready to rasterize.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenTriangle {
    /// Its vertices.
    pub v: [ScreenVertex; 3],
    /// Index of the original triangle in the draw call.
    pub id: u32,
    /// Whether it faces the viewer (counter-clockwise in normalised device coordinates).
    pub front: bool,
}

impl ScreenTriangle {
    /// A per-vertex attribute of the original triangle, carried to this triangle's
    /// vertices through their barycentric weights: the attribute itself when the
    /// triangle was not clipped (its weights the unit vectors, where the weighted sum
    /// gives the same finite values), without its 27 products.
    #[inline]
    pub fn attr<T: Attr>(&self, original: [T; 3]) -> [T; 3] {
        if self.v.map(|v| v.bary) == [Vec3::X, Vec3::Y, Vec3::Z] {
            return original;
        }
        self.v.map(|v| original[0] * v.bary.x + original[1] * v.bary.y + original[2] * v.bary.z)
    }
}

/// A surface-rendering method as the rasterizer drives it.
pub trait TriangleShader: Sync {
    /// Per-triangle data (e.g. interpolation planes).
    type Setup: Send + Sync + 'static;
    /// Per-pixel interpolation state, advanced by additions.
    type Cursor: Copy;

    /// Per-triangle setup; `None` skips the triangle.
    fn setup(&self, tri: &ScreenTriangle, grad: &Gradients) -> Option<Self::Setup>;
    /// The state at pixel centre `(x, y)` (the start of a span).
    fn cursor(&self, setup: &Self::Setup, x: f32, y: f32) -> Self::Cursor;
    /// Advances the state one pixel to the right.
    fn step(&self, setup: &Self::Setup, cursor: &mut Self::Cursor);
    /// The intensity of a covered, visible pixel.
    fn shade(&self, setup: &Self::Setup, cursor: &Self::Cursor) -> Rgb;

    /// Whether the rasterizer should hand this shader [`LANES`] pixels of a span at a time
    /// ([`TriangleShader::shade_wide`]) rather than one.
    const WIDE: bool = false;

    /// The intensities of the [`LANES`] pixels from `cursor` rightwards, one per lane; only the
    /// lanes of `mask` (covered and visible) are used. By default, [`TriangleShader::shade`]
    /// pixel by pixel — the scalar reference every wide shader is tested against.
    #[inline]
    fn shade_wide(&self, setup: &Self::Setup, cursor: &Self::Cursor, mask: Mask) -> Vec3s {
        shade_lanes(self, setup, cursor, mask)
    }

    /// [`TriangleShader::shade_wide`] for the [`LANES`] pixels from `first` pixels right of
    /// `cursor`'s. By default the cursor is advanced ([`TriangleShader::advance`]); a
    /// shader whose interpolants are planes forms them from `cursor` directly, so that
    /// the row's cursor is not rewritten group by group (its stores and reloads, of other
    /// widths, were not forwarded).
    #[inline(always)]
    fn shade_wide_from(
        &self,
        setup: &Self::Setup,
        cursor: &Self::Cursor,
        first: u32,
        mask: Mask,
    ) -> Vec3s {
        let mut c = *cursor;
        self.advance(setup, &mut c, first);
        self.shade_wide(setup, &c, mask)
    }

    /// Whether the rasterizer should fill each group of [`LANES`] with the passing pixels
    /// of several rows of the triangle of `setup` ([`TriangleShader::shade_rows`],
    /// [`rows`]) rather than shade its rows a group at a time: for shaders whose per-pixel
    /// work outweighs the packing's. Only for opaque draws on the fast path.
    #[inline(always)]
    fn takes_rows(&self, setup: &Self::Setup) -> bool {
        let _ = setup;
        false
    }

    /// The intensities of [`LANES`] pixels of one triangle, lane `k` at the offsets `at`
    /// gives it from the pixel `cursor` is on (any rows of the triangle); only the lanes of
    /// `mask` are used. By default each lane's own cursor and [`TriangleShader::shade`]
    /// ([`rows::shade_rows_lanes`]).
    #[inline]
    fn shade_rows(
        &self,
        setup: &Self::Setup,
        cursor: &Self::Cursor,
        at: &Offsets,
        mask: Mask,
    ) -> Vec3s {
        let _ = cursor;
        rows::shade_rows_lanes(self, setup, at, mask)
    }

    /// Whether the rasterizer should gather the covered pixels of narrow spans (narrower
    /// than half a group of [`LANES`]: a fine mesh's triangles a pixel or two across), from any
    /// of a tile's triangles, and shade them [`LANES`] at a time
    /// ([`TriangleShader::shade_gathered`]) instead of one by one. Only for opaque draws on
    /// the fast path.
    const GATHER: bool = false;

    /// The intensities of up to [`LANES`] pixels, lane `k` that of `pixels[k]`, given by
    /// its triangle's setup and its cursor (the state at the pixel). By default,
    /// [`TriangleShader::shade`] pixel by pixel.
    #[inline]
    fn shade_gathered(&self, pixels: &[(&Self::Setup, Self::Cursor)]) -> Vec3s {
        let mut out = [Rgb::ZERO; LANES];
        for (o, (setup, cursor)) in out.iter_mut().zip(pixels) {
            *o = self.shade(setup, cursor);
        }
        Vec3s::from_lanes(out)
    }

    /// Advances the state `pixels` to the right.
    #[inline]
    fn advance(&self, setup: &Self::Setup, cursor: &mut Self::Cursor, pixels: u32) {
        for _ in 0..pixels {
            self.step(setup, cursor);
        }
    }
}

/// [`TriangleShader::shade`] for the lanes of `mask`, stepping a copy of `cursor` pixel
/// by pixel: the default [`TriangleShader::shade_wide`], and what a wide shader falls back
/// to where it has no SIMD form.
#[inline]
pub fn shade_lanes<S: TriangleShader + ?Sized>(
    shader: &S,
    setup: &S::Setup,
    cursor: &S::Cursor,
    mask: Mask,
) -> Vec3s {
    let mut c = *cursor;
    let mut out = [Rgb::ZERO; LANES];
    for (k, o) in out.iter_mut().enumerate() {
        if mask.test(k) {
            *o = shader.shade(setup, &c);
        }
        shader.step(setup, &mut c);
    }
    Vec3s::from_lanes(out)
}
