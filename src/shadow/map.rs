//! Depth maps: the scene's casters drawn from the light by the same rasterizer as the
//! image, keeping only the depth of the nearest surface per texel.
//!
//! - a **positional light** (spot or point) gets one perspective map over the narrowest
//!   cone that holds everything it can shadow, if that is at most [`MAX_CONE_DEG`]: a
//!   spot's cone `δ` (along its axis), or the cone from the light around the bounding
//!   sphere of the shadowed geometry (a light outside the scene: a distant lamp's map
//!   covers the scene, not the sky). Half-angle `atan(tan α · margin)`, the margin keeping
//!   the filter kernel on the map;
//! - otherwise — a light among the geometry, without a narrow cone (a spot without one
//!   lights a hemisphere, with `p = 0` every direction) — a cube map of six faces;
//! - a **directional light**: one orthographic map fitted to the bounds of every object
//!   that casts or receives shadows.
//!
//! Near and far planes are fitted per light to the geometry (see [`super::frustum`]).
//! Memory: a face is rendered into the depth of a [`Frame`] (`raster::draw_depth`: its
//! colour buffer is allocated but never written, so never faulted in) and copied out as
//! linear depth (4 bytes a texel), with the bounds of its blocks ([`super::blocks`]); one
//! frame is reused for every face of a size ([`Scratch`]), so the peak is one frame's
//! depth plus the maps kept (and both are kept for the next build: [`super::spare`]) — for an 8192² cube map 256 MiB + 1.5 GiB.

use super::blocks::Blocks;
use super::frustum::{self, Projection, View};
use super::spare;
use crate::lighting::{Light, Rgb, ShadowSettings, Source};
use crate::mesh::Mesh;
use crate::raster::{draw_depth, Cull, Frame, Gradients, ScreenTriangle, TriangleShader, TILE};
use crate::scene::{Object, Scene};
use crate::simd::{Mask, Vec3s};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// One perspective face covers at most this half-angle (degrees); wider, a light gets a
/// cube map — one face would spend most of its texels on its rim.
pub const MAX_CONE_DEG: f32 = 60.0;

/// Which projection a light's map uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    /// One perspective face: along a spot's axis over its cone, or toward the geometry
    /// over the cone around its bounding sphere, whichever is narrower.
    Perspective,
    /// Six perspective faces around a positional light.
    Cube,
    /// One orthographic face along a directional light.
    Directional,
}

/// One rendered depth image.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// The view it was rendered from.
    pub view: View,
    /// Width and height in texels.
    pub size: u32,
    /// Linear depth of the nearest caster per texel, row-major from the top; `+∞` where
    /// none.
    pub depth: Vec<f32>,
    /// The depth bounds per block that let lookups skip the filter, if computed.
    pub blocks: Option<Blocks>,
}

/// The depth map of one light, with its settings.
#[derive(Clone, Debug, PartialEq)]
pub struct LightMap {
    /// Which projection.
    pub kind: MapKind,
    /// One face, or six for a cube map (in the order of [`frustum::cube_views`]).
    pub faces: Vec<Face>,
    /// The light's position, for choosing a cube face.
    pub origin: Vec3,
    /// The light's shadow settings.
    pub settings: ShadowSettings,
    /// `D`, the diagonal of the bounding box of every object casting or receiving
    /// shadows: the length the constant bias is a fraction of.
    pub extent: f32,
}

/// The cheapest shader: the rasterizer's depth test is all a map needs.
struct DepthOnly;

impl TriangleShader for DepthOnly {
    type Setup = ();
    type Cursor = ();

    fn setup(&self, _: &ScreenTriangle, _: &Gradients) -> Option<()> {
        Some(())
    }
    #[inline]
    fn cursor(&self, _: &(), _: f32, _: f32) {}
    #[inline]
    fn step(&self, _: &(), _: &mut ()) {}
    #[inline]
    fn shade(&self, _: &(), _: &()) -> Rgb {
        Rgb::ZERO
    }
    // A group at a time: a map's texels are tested and written by vectors.
    const WIDE: bool = true;
    #[inline]
    fn shade_wide(&self, _: &(), _: &(), _: Mask) -> Vec3s {
        Vec3s::splat(Rgb::ZERO)
    }
}

/// A frame reused for every face of one size, so that a cube map allocates (and the
/// system zeroes) one 16-byte-a-texel frame instead of six.
#[derive(Default)]
pub struct Scratch(Option<Frame>);

impl Scratch {
    /// A cleared `size × size` frame: this build's, or the last build's ([`spare`]).
    fn frame(&mut self, size: u32) -> &mut Frame {
        if !matches!(&self.0, Some(f) if f.width == size && f.height == size) {
            // The frame of another size kept for the next build, not dropped.
            if let Some(other) = std::mem::replace(&mut self.0, spare::frame(size)) {
                spare::give_frame(other);
            }
        }
        match &mut self.0 {
            Some(f) => f.clear(Rgb::ZERO),
            slot => *slot = Some(Frame::new(size, size, Rgb::ZERO)),
        }
        self.0.as_mut().expect("set above")
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if let Some(frame) = self.0.take() {
            spare::give_frame(frame);
        }
    }
}

impl Drop for Face {
    fn drop(&mut self) {
        spare::give_depths(std::mem::take(&mut self.depth));
    }
}

impl Face {
    /// Draws `casters` from `view` into a `size × size` map (both sides of every
    /// triangle: open meshes cast shadows too).
    pub fn render(view: View, size: u32, casters: &[&Mesh]) -> Face {
        Face::render_with(view, size, casters, &mut Scratch::default(), None)
    }

    /// As [`Face::render`], drawing in `scratch`'s frame, with the bounds of its blocks
    /// for kernels of radius `reach` if given.
    pub fn render_with(
        view: View,
        size: u32,
        casters: &[&Mesh],
        scratch: &mut Scratch,
        reach: Option<u32>,
    ) -> Face {
        let frame = scratch.frame(size);
        let m = view.clip_matrix();
        // The clip-space vertices in the frame's scratch, as the colour frame keeps them:
        // allocated afresh for every mesh of every face, a large caster's came back as new
        // zeroed pages each time.
        let mut clip: Vec<Vec4> = frame.scratch.take();
        for mesh in casters {
            mesh.positions.par_iter().map(|p| m * p.extend(1.0)).collect_into_vec(&mut clip);
            draw_depth(frame, &DepthOnly, &clip, &mesh.triangles, Cull::None);
        }
        frame.scratch.give(clip);
        let depth = linear_depths(frame, &view);
        let blocks = reach.map(|k| Blocks::of_known(&depth, size, k, |r| undrawn(frame, r)));
        Face { view, size, depth, blocks }
    }

    /// The stored depth at texel `(col, row)`.
    #[inline]
    pub fn at(&self, col: u32, row: u32) -> f32 {
        self.depth[(row * self.size + col) as usize]
    }
}

/// Whether no draw reached any tile of `frame` under columns `c0..=c1`, rows `r0..=r1`.
fn undrawn(frame: &Frame, [c0, r0, c1, r1]: [u32; 4]) -> bool {
    let tiles = |a: u32, b: u32| a / TILE..=b / TILE;
    let tile = |tx: u32, ty: u32| &frame.tiles[(ty * frame.tiles_x + tx) as usize];
    tiles(r0, r1).all(|ty| tiles(c0, c1).all(|tx| !tile(tx, ty).drawn))
}

/// The frame's depths row-major, as linear depth along the view.
fn linear_depths(frame: &Frame, view: &View) -> Vec<f32> {
    let width = frame.width as usize;
    // Every entry is set below, so a kept array's old depths need no clearing. One band
    // of tile rows at a time: the tiles of a band fill disjoint rows.
    let mut depth = spare::depths(width * frame.height as usize);
    let bands = depth.par_chunks_mut(width * TILE as usize);
    let linear = view.linear_depth_fn();
    bands.zip(frame.tiles.par_chunks(frame.tiles_x as usize)).for_each(|(band, tiles)| {
        for tile in tiles {
            for r in 0..tile.height as usize {
                let src = &tile.depth[r * tile.width as usize..(r + 1) * tile.width as usize];
                let start = r * width + tile.x0 as usize;
                let row = &mut band[start..start + src.len()];
                if tile.drawn {
                    row.iter_mut().zip(src).for_each(|(d, z)| *d = linear(*z));
                } else {
                    row.fill(f32::INFINITY); // known empty: its depths are not read
                }
            }
        }
    });
    depth
}

/// What the maps of one light are fitted to: every object casting or receiving shadows.
struct Geometry<'a> {
    casters: Vec<&'a Mesh>,
    all: Vec<&'a Mesh>,
}

impl<'a> Geometry<'a> {
    fn of(scene: &'a Scene) -> Self {
        let takes_part = |o: &&Object| o.cast_shadows || o.receive_shadows;
        Geometry {
            casters: scene.objects.iter().filter(|o| o.cast_shadows).map(|o| &o.mesh).collect(),
            all: scene.objects.iter().filter(takes_part).map(|o| &o.mesh).collect(),
        }
    }

    fn points(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.all.iter().flat_map(|m| m.positions.iter().copied())
    }

    /// A sphere around every finite point: the bounding box's centre and the largest
    /// distance from it.
    fn bounding_sphere(&self) -> Option<(Vec3, f32)> {
        let (lo, hi) = self.bounds()?;
        let centre = (lo + hi) * 0.5;
        let radius = self.points().filter(|p| p.is_finite()).map(|p| p.distance(centre));
        Some((centre, radius.fold(0.0, f32::max) * 1.001 + 1e-6))
    }

    /// The finite points' bounding box.
    fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let (lo, hi) = (self.points().filter(|p| p.is_finite()))
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
        (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    /// The diagonal of the finite points' bounding box.
    fn extent(&self) -> f32 {
        self.bounds().map_or(0.0, |(lo, hi)| lo.distance(hi))
    }

    /// The largest distance from `o` to any vertex.
    fn max_distance(&self, o: Vec3) -> f32 {
        let far = |m: &&Mesh| {
            let d = m.positions.par_iter().filter(|p| p.is_finite()).map(|p| p.distance(o));
            d.reduce(|| 0.0, f32::max)
        };
        self.all.iter().map(far).fold(0.0, f32::max)
    }

    /// A lower bound of the distance from `o` to every caster triangle: per triangle the
    /// larger of its plane's distance and the distance to its bounding sphere.
    fn caster_distance(&self, o: Vec3) -> f32 {
        let near = |m: &&Mesh| {
            let bound = m.triangles.par_iter().map(|t| {
                let [a, b, c] = t.map(|v| m.positions[v as usize]);
                let centre = (a + b + c) / 3.0;
                let radius = a.distance(centre).max(b.distance(centre)).max(c.distance(centre));
                let normal = (b - a).cross(c - a).normalize_or_zero();
                let lower = normal.dot(o - a).abs().max(o.distance(centre) - radius);
                if lower.is_finite() {
                    lower
                } else {
                    f32::INFINITY
                }
            });
            bound.reduce(|| f32::INFINITY, f32::min)
        };
        self.casters.iter().map(near).fold(f32::INFINITY, f32::min).max(0.0)
    }
}

impl LightMap {
    /// Renders `light`'s map for `scene` with the light's shadow settings (whether or not
    /// they are enabled); `None` when nothing casts a shadow or there is nothing to fit
    /// the map to.
    pub fn build(scene: &Scene, light: &Light) -> Option<LightMap> {
        Self::build_with(scene, light, &mut Scratch::default())
    }

    /// How many faces `light`'s map would have in `scene` (1 for a perspective or
    /// directional map, 6 for a cube map, 0 for none), found as [`LightMap::build`] finds
    /// them but without drawing: what the memory estimate counts before rendering.
    pub fn face_count(scene: &Scene, light: &Light) -> usize {
        let geometry = Geometry::of(scene);
        if geometry.casters.iter().all(|m| m.triangles.is_empty()) {
            return 0;
        }
        views(light, &geometry, light.shadow).map_or(0, |(_, views, _)| views.len())
    }

    /// As [`LightMap::build`], drawing in `scratch`'s frame.
    pub fn build_with(scene: &Scene, light: &Light, scratch: &mut Scratch) -> Option<LightMap> {
        let settings = light.shadow;
        let geometry = Geometry::of(scene);
        if geometry.casters.iter().all(|m| m.triangles.is_empty()) {
            return None;
        }
        let (kind, views, origin) = views(light, &geometry, settings)?;
        let size = settings.map_size;
        let render = |v| Face::render_with(v, size, &geometry.casters, scratch, Some(settings.pcf));
        let faces = views.into_iter().map(render).collect();
        Some(LightMap { kind, faces, origin, settings, extent: geometry.extent() })
    }
}

/// The views of `light`'s map, fitted to `geometry`.
fn views(
    light: &Light,
    geometry: &Geometry,
    settings: ShadowSettings,
) -> Option<(MapKind, Vec<View>, Vec3)> {
    let margin = frustum::margin_factor(settings.map_size, settings.pcf);
    let (origin, cone) = match &light.source {
        Source::Directional { direction } => {
            let view = frustum::directional_view(*direction, geometry.points(), margin)?;
            return Some((MapKind::Directional, vec![view], Vec3::ZERO));
        }
        Source::Point { position, .. } => (*position, None),
        Source::Spot { position, warn, .. } => {
            let cone = warn.cos_cone.map(|c| (warn.frame.z, c.clamp(-1.0, 1.0).acos()));
            (*position, cone)
        }
    };
    // The narrower of the spot's cone and the cone around the geometry's bounding sphere.
    let around = geometry.bounding_sphere().and_then(|(centre, radius)| {
        let (to, dist) = ((centre - origin).normalize_or_zero(), centre.distance(origin));
        (dist > radius && to != Vec3::ZERO).then(|| (to, (radius / dist).asin()))
    });
    let max = MAX_CONE_DEG.to_radians();
    let narrowest = [cone, around].into_iter().flatten().filter(|(_, a)| *a <= max);
    let fitted = narrowest.min_by(|a, b| a.1.total_cmp(&b.1));
    let (kind, tan_half, forward) = match fitted {
        Some((axis, half)) => (MapKind::Perspective, half.tan().max(1e-4) * margin, axis),
        None => (MapKind::Cube, margin, Vec3::X),
    };
    let cos_corner = 1.0 / (1.0 + 2.0 * tan_half * tan_half).sqrt();
    let (near, far) = frustum::perspective_range(
        geometry.max_distance(origin),
        geometry.caster_distance(origin),
        cos_corner,
    )?;
    let fit = |v: View| View { near, far, ..v };
    let views = match kind {
        MapKind::Cube => frustum::cube_views(origin, tan_half).map(fit).to_vec(),
        _ => vec![fit(View::looking(origin, forward, Projection::Perspective { tan_half }))],
    };
    Some((kind, views, origin))
}
