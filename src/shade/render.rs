//! A frame of a scene, in four passes:
//!
//! 1. **Shadow maps** ([`ShadowMaps::build`]): once per frame, before any shading, one
//!    depth map per light with `shadows = true` (none otherwise; nothing is spent then);
//!    then an **environment map** per mirror (`k_r > 0`, [`super::environment`]): the
//!    scene drawn by passes 2–4 from the mirror's centre into six faces, the mirror left
//!    out and no mirror terms (none is spent without mirrors).
//! 2. **Opaque objects** (`k_t = 0`), each by its surface-rendering method, depth-tested
//!    into one frame.
//! 3. **Transparent objects** (`k_t > 0`), after all opaque ones, with
//!    [`draw_transparent`]: every fragment nearer than the opaque surface is kept in the
//!    tile's A-buffer with its `I_refl` (the same shaders, shadows included) and its `k_t`.
//!    Transparent surfaces are **two-sided and never culled** (a glass sphere shows its
//!    back wall through its front), lit on the side facing the viewer, and **do not write
//!    depth** (what lies behind them stays visible).
//! 4. **Resolve** ([`Frame::resolve_transparency`]): per pixel the fragments are sorted by
//!    depth and blended farthest first, `I = (1 − k_t) I_refl + k_t I_trans`, `I_trans`
//!    being what lies behind (the opaque surface or the background, then each nearer
//!    fragment in turn) — correct for any number of overlapping transparent surfaces
//!    submitted in any order, not a per-object sort.
//!
//! The rasterizer's transparency does **not bend rays**: `I_trans` is whatever lies
//! straight behind the pixel, as if `η = 1` (no Snell refraction, no Fresnel `w(θ)`, no
//! frosted blur from `roughness`). The ray tracer (`illum render --renderer raytrace`,
//! [`crate::trace`]) refracts by Snell's law with the lecture's transmission vector `T`;
//! `docs/transparency.md` compares the two.

use super::environment::{self, EnvMaps, Mirror};
use super::fast_phong::{FastPhong, FastPhongCounts, Tally};
use super::flat::Flat;
use super::gouraud::Gouraud;
use super::gouraud_shadowed::{GouraudShadowed, MAX_SHADOWED};
use super::phong::Phong;
use super::polygon_scan::ScreenPolygons;
use super::shadowing::{Shadowed, Shadowing, Unshadowed};
use super::ObjectView;
use crate::lighting::TabledSurface;
use crate::raster::phases::{self, Phase};
use crate::raster::{draw, draw_transparent, Cull, Frame, TriangleShader};
use crate::scene::{BackFaces, Interpolation, InvalidScene, Object, Scene, Shading};
use crate::shadow::frustum::View;
use crate::shadow::ShadowMaps;
use glam::{Mat4, Vec3, Vec4};
use rayon::prelude::*;
use std::time::Instant;

/// How a frame is rendered, beyond what the scene says (the scene says everything else:
/// to render with another method, set it on the scene, e.g. [`Scene::set_shading`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Request<'a> {
    /// Shadow maps built beforehand (to time them apart, to dump them, or to keep them
    /// between frames while neither the lights nor the casters move); `None` builds the
    /// scene's maps for this frame.
    pub maps: Option<&'a ShadowMaps>,
    /// Which per-pixel path shades.
    pub path: PixelPath,
    /// Whether to count what each object's method did ([`RenderStats`]).
    pub stats: bool,
    /// The mirrors' environment maps built beforehand ([`environment_maps`], with the
    /// same shadow maps and path; kept while neither the scene nor its lights change:
    /// they do not depend on the camera); `None` builds them for this frame.
    pub envs: Option<&'a EnvMaps>,
}

/// The environment maps of `scene`'s mirrors ([`environment::build`]), drawn with the
/// shadow maps `maps` by the pixel path `path`: what a [`Request`] may carry.
pub fn environment_maps(
    scene: &Scene,
    maps: &ShadowMaps,
    path: PixelPath,
) -> Result<EnvMaps, InvalidScene> {
    scene.validate()?;
    let models = prepared_models(scene, path)?;
    Ok(environment::build(scene, maps, &models, path))
}

/// Each material's prepared model (its power tables, or the exact powers for the
/// reference path).
fn prepared_models(scene: &Scene, path: PixelPath) -> Result<Vec<TabledSurface<'_>>, InvalidScene> {
    let surfaces = (0..scene.materials.len()).map(|m| scene.surface(m));
    let surfaces = surfaces.collect::<Result<Vec<_>, _>>()?;
    Ok(surfaces
        .iter()
        .map(|s| match path {
            PixelPath::Reference => TabledSurface::exact(s),
            PixelPath::Wide | PixelPath::Scalar => TabledSurface::new(s),
        })
        .collect())
}

/// What a frame's objects did, when the request asked ([`Request::stats`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// One entry per object drawn, in drawing order (opaque, then transparent).
    pub objects: Vec<ObjectStats>,
    /// The mirrors' environment maps, if the frame had any.
    pub environment: Option<EnvironmentStats>,
}

/// What a frame's environment maps cost ([`super::environment`]).
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentStats {
    /// How many maps (one per mirror object).
    pub maps: usize,
    /// Each face's width and height in texels.
    pub size: u32,
    /// Their texels over all faces.
    pub texels: u64,
    /// The time building them took, seconds.
    pub seconds: f64,
}

/// What one object's method did.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectStats {
    /// The object's name.
    pub name: String,
    /// Its surface-rendering method.
    pub method: Shading,
    /// For fast Phong: the triangles on each path.
    pub fast_phong: Option<FastPhongPath>,
}

/// Which path fast Phong took on an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FastPhongPath {
    /// Triangle by triangle: the Taylor path, or exact Phong and why.
    Counted(FastPhongCounts),
    /// Exact Phong for the whole object: more lights than the fast path handles.
    ExactForLights(usize),
    /// Exact Phong for the whole object: a mirror with an environment map, whose
    /// `W_R E(R)` needs Phong's per-pixel normal and point ([`super::environment`]).
    ExactForMirror,
}

/// The per-pixel path of the rasterizer's shaders.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PixelPath {
    /// Several pixels at a time ([`crate::simd::LANES`]) where a method has a SIMD form,
    /// the powers by table.
    #[default]
    Wide,
    /// Pixel by pixel through the same shaders and tables ([`Frame::pixel_by_pixel`]): the scalar path
    /// the wide one is tested against (`illum render --scalar`).
    Scalar,
    /// Pixel by pixel with every power by `powf`: the exact model, through the same
    /// shaders (`illum render --reference`).
    Reference,
}

/// Renders `scene` into a new frame of its size.
pub fn render(scene: &Scene, request: &Request) -> Result<Frame, InvalidScene> {
    let image = &scene.image;
    let mut frame = Frame::new(image.width, image.height, image.background);
    render_into(&mut frame, scene, request)?;
    Ok(frame)
}

/// Renders `scene` into `frame`, reusing its memory when it already has the scene's size
/// (repeated renders: a benchmark, an interactive view); what each object's method did,
/// if the request asks.
pub fn render_into(
    frame: &mut Frame,
    scene: &Scene,
    request: &Request,
) -> Result<RenderStats, InvalidScene> {
    scene.validate()?;
    // On one of rayon's workers: each object's (and each shadow map's) parallel loops
    // then split their work from inside the pool, rather than each waking a worker from
    // this thread and sleeping on a latch (which cost ~45 µs an object).
    rayon::scope(|_| render_in_pool(frame, scene, request))
}

/// [`render_into`]'s work, on a worker thread.
fn render_in_pool(
    frame: &mut Frame,
    scene: &Scene,
    request: &Request,
) -> Result<RenderStats, InvalidScene> {
    let image = &scene.image;
    let start = Instant::now();
    if (frame.width, frame.height) == (image.width, image.height) {
        frame.clear(image.background);
    } else {
        *frame = Frame::new(image.width, image.height, image.background);
    }
    phases::record(Phase::Clear, start);
    let built;
    let maps = match request.maps {
        Some(maps) => maps,
        None => {
            built = ShadowMaps::build(scene);
            &built
        }
    };
    let models = prepared_models(scene, request.path)?;
    let started = Instant::now();
    let built_envs;
    let envs = match request.envs {
        Some(envs) => envs,
        None => {
            built_envs = environment::build(scene, maps, &models, request.path);
            &built_envs
        }
    };
    let environment = (request.stats && !envs.is_empty()).then(|| EnvironmentStats {
        maps: envs.len(),
        size: scene.render.env_map_size,
        texels: envs.texel_count(),
        seconds: started.elapsed().as_secs_f64(),
    });
    frame.pixel_by_pixel = request.path != PixelPath::Wide;
    let frame_ctx = FrameCtx { envs: Some(envs), ..FrameCtx::camera(scene, maps, &models) };
    let frame_ctx = FrameCtx { stats: request.stats, ..frame_ctx };
    Ok(RenderStats { objects: frame_ctx.draw(frame), environment })
}

/// What every object of a frame shares: the scene, its shadow maps, each material's
/// prepared model with its tables, the point it is seen from and its projection, the
/// object left out (an environment map's own mirror), the mirrors' environment maps
/// (none inside those maps: one level of reflection) and whether to count what the
/// methods did.
pub(super) struct FrameCtx<'a> {
    scene: &'a Scene,
    maps: &'a ShadowMaps,
    models: &'a [TabledSurface<'a>],
    /// The viewer position `V` points to.
    eye: Vec3,
    /// World → clip space.
    view_projection: Mat4,
    /// The object not drawn, if any.
    skip: Option<usize>,
    /// The environment maps whose mirror terms are added, if any.
    envs: Option<&'a EnvMaps>,
    stats: bool,
}

impl<'a> FrameCtx<'a> {
    /// The scene seen by its camera, without mirror terms or stats.
    fn camera(scene: &'a Scene, maps: &'a ShadowMaps, models: &'a [TabledSurface<'a>]) -> Self {
        let image = &scene.image;
        let aspect = image.width as f32 / image.height as f32;
        let view_projection = scene.camera.view_projection(aspect);
        let (eye, skip, envs, stats) = (scene.camera.eye, None, None, false);
        FrameCtx { scene, maps, models, eye, view_projection, skip, envs, stats }
    }

    /// The scene seen from `view`'s origin through its projection, without object `skip`
    /// and without mirror terms: one face of an environment map.
    pub(super) fn from_point(
        scene: &'a Scene,
        maps: &'a ShadowMaps,
        models: &'a [TabledSurface<'a>],
        view: &View,
        skip: usize,
    ) -> Self {
        let view_projection = view.clip_matrix();
        FrameCtx {
            eye: view.origin,
            view_projection,
            skip: Some(skip),
            ..Self::camera(scene, maps, models)
        }
    }
}

impl FrameCtx<'_> {
    /// Every object into `frame`: the opaque ones, then the transparent ones, then the
    /// blend; what each did, if asked.
    pub(super) fn draw(&self, frame: &mut Frame) -> Vec<ObjectStats> {
        let mut stats = Vec::new();
        let scene = self.scene;
        let k_t = |(_, o): &(usize, &Object)| scene.materials[o.material].k_t;
        let drawn = scene.objects.iter().enumerate().filter(|(i, _)| Some(*i) != self.skip);
        let (transparent, opaque): (Vec<_>, Vec<_>) = drawn.partition(|o| k_t(o) > 0.0);
        for (i, object) in opaque {
            let pass = Pass::Opaque(back_face_rule(scene, object));
            stats.extend(self.draw_object(frame, i, object, pass));
        }
        for &(i, object) in &transparent {
            let pass = Pass::Transparent { k_t: k_t(&(i, object)) };
            stats.extend(self.draw_object(frame, i, object, pass));
        }
        if !transparent.is_empty() {
            let start = Instant::now();
            frame.resolve_transparency();
            phases::record(Phase::Resolve, start);
        }
        stats
    }

    /// One object by its method; what it did, if the frame counts.
    fn draw_object(
        &self,
        frame: &mut Frame,
        index: usize,
        object: &Object,
        pass: Pass,
    ) -> Option<ObjectStats> {
        let scene = self.scene;
        let method = object.method(scene.render.shading);
        let (two_sided, culls_back_faces) = match pass {
            Pass::Opaque((cull, two_sided)) => (two_sided, cull == Cull::Back),
            Pass::Transparent { .. } => (true, false),
        };
        let model = &self.models[object.material];
        let maps = self.maps;
        let receives = object.receive_shadows && !maps.is_empty() && !model.is_constant();
        let mirror = self.envs.and_then(|envs| envs.get(index)).map(|map| Mirror {
            map,
            material: &scene.materials[object.material],
            schlick: scene.trace.schlick,
        });
        let view = ObjectView {
            mesh: &object.mesh,
            model,
            eye: self.eye,
            two_sided,
            shadows: receives.then_some(maps),
            interpolation: scene.render.interpolation,
            mirror,
            culls_back_faces,
        };
        let vp = self.view_projection;
        // Kept by the frame: allocated afresh, its 16 bytes a vertex came back as new zeroed
        // pages every frame.
        let mut clip: Vec<Vec4> = frame.scratch.take();
        object.mesh.positions.par_iter().map(|p| vp * p.extend(1.0)).collect_into_vec(&mut clip);
        let batch = Batch { clip: &clip, tris: &object.mesh.triangles, pass };
        let shadowed = view.shadows.map(|maps| Shadowed { maps, object: index });
        let perspective = scene.render.interpolation == Interpolation::Perspective;
        let a = scene.render.fast_phong_max_angle;
        let tally = Tally::default();
        let counting = self.stats.then_some(&tally);
        let mut fast = None;
        match (method, shadowed) {
            (Shading::Flat, _) => batch.draw(frame, &Flat::new(&view)),
            (Shading::Gouraud, None) if perspective => {
                draw_gouraud::<true>(frame, &view, &batch, |g| g)
            }
            (Shading::Gouraud, None) => {
                let polygons = ScreenPolygons::new(&object.mesh, &clip, frame.width, frame.height);
                draw_gouraud::<false>(frame, &view, &batch, |g| g.scan_polygons(polygons))
            }
            (Shading::Gouraud, Some(s)) if perspective => gouraud::<true>(frame, &view, s, &batch),
            (Shading::Gouraud, Some(s)) => gouraud::<false>(frame, &view, s, &batch),
            (Shading::Phong, None) => batch.draw(frame, &Phong::new(&view)),
            (Shading::Phong, Some(s)) => batch.draw(frame, &Phong::with_shadows(&view, s)),
            (Shading::FastPhong, None) => {
                fast = Some(fast_phong(frame, &view, a, Unshadowed, &batch, counting))
            }
            (Shading::FastPhong, Some(s)) => {
                fast = Some(fast_phong(frame, &view, a, s, &batch, counting))
            }
        }
        frame.scratch.give(clip);
        let fast_phong = fast.map(|path| match path {
            Fast::Taylor => FastPhongPath::Counted(tally.counts()),
            Fast::ExactForLights => FastPhongPath::ExactForLights(view.surface().lights.len()),
            Fast::ExactForMirror => FastPhongPath::ExactForMirror,
        });
        self.stats.then(|| ObjectStats { name: object.name.clone(), method, fast_phong })
    }
}

/// The culling rule and whether back faces are lit two-sided, for an object.
pub fn back_face_rule(scene: &Scene, object: &Object) -> (Cull, bool) {
    match object.back_faces.unwrap_or(scene.render.back_faces) {
        BackFaces::Auto if object.mesh.closed => (Cull::Back, false),
        BackFaces::Auto | BackFaces::TwoSided => (Cull::None, true),
        BackFaces::Cull => (Cull::Back, false),
    }
}

/// How an object's triangles reach the frame.
#[derive(Clone, Copy)]
enum Pass {
    /// Depth-tested and written, with the object's culling rule and two-sidedness.
    Opaque((Cull, bool)),
    /// Into the A-buffer, two-sided, with this transparency coefficient.
    Transparent { k_t: f32 },
}

/// The triangles to draw: their clip-space vertices and indices, and the pass.
struct Batch<'a> {
    clip: &'a [Vec4],
    tris: &'a [[u32; 3]],
    pass: Pass,
}

impl Batch<'_> {
    fn draw<S: TriangleShader>(&self, frame: &mut Frame, shader: &S) {
        match self.pass {
            Pass::Opaque((cull, _)) => draw(frame, shader, self.clip, self.tris, cull),
            Pass::Transparent { k_t } => {
                draw_transparent(frame, shader, self.clip, self.tris, Cull::None, k_t)
            }
        }
    }
}

/// Gouraud without shadows, its vertex intensities in a buffer the frame keeps between
/// draws; `finish` completes the shader (the polygons of screen-space Gouraud).
fn draw_gouraud<'a, const P: bool>(
    frame: &mut Frame,
    view: &'a ObjectView<'a>,
    batch: &Batch,
    finish: impl FnOnce(Gouraud<'a, P>) -> Gouraud<'a, P>,
) {
    let buffer = frame.scratch.take();
    let shader = finish(Gouraud::<P>::reusing(view, !frame.pixel_by_pixel, buffer));
    batch.draw(frame, &shader);
    frame.scratch.give(shader.into_intensities());
}

/// Gouraud with per-pixel shadows, monomorphised over the number of lights with maps.
fn gouraud<const P: bool>(frame: &mut Frame, view: &ObjectView, s: Shadowed, batch: &Batch) {
    let lights = s.maps.shadowed_lights();
    let first = |k: usize| lights.get(k).copied().unwrap_or(0);
    match lights.len().min(MAX_SHADOWED) {
        0 => draw_gouraud::<P>(frame, view, batch, |g| g),
        1 => batch.draw(frame, &GouraudShadowed::<P, 1>::new(view, s, [first(0)])),
        2 => batch.draw(frame, &GouraudShadowed::<P, 2>::new(view, s, [0, 1].map(first))),
        3 => batch.draw(frame, &GouraudShadowed::<P, 3>::new(view, s, [0, 1, 2].map(first))),
        _ => batch.draw(frame, &GouraudShadowed::<P, 4>::new(view, s, [0, 1, 2, 3].map(first))),
    }
}

/// Which path fast Phong took on an object.
enum Fast {
    /// The Taylor path, triangle by triangle.
    Taylor,
    /// Exact Phong: more lights than the Taylor path handles.
    ExactForLights,
    /// Exact Phong: a mirror, whose `E(R)` needs Phong's per-pixel normal and point.
    ExactForMirror,
}

/// Fast Phong monomorphised over the number of lights (and whether shadows are tested),
/// counting into `tally` if given; exact Phong beyond [`super::fast_phong::MAX_LIGHTS`]
/// and on a mirror ([`super::environment`] says why). Which path ran.
fn fast_phong<S: Shadowing + Copy>(
    frame: &mut Frame,
    view: &ObjectView,
    a: f32,
    s: S,
    batch: &Batch,
    tally: Option<&Tally>,
) -> Fast {
    if view.mirror.is_some() {
        batch.draw(frame, &Phong::with_shadows(view, s));
        return Fast::ExactForMirror;
    }
    match view.surface().lights.len() {
        0 => draw_fast::<0, S>(frame, view, (a, s), batch, tally),
        1 => draw_fast::<1, S>(frame, view, (a, s), batch, tally),
        2 => draw_fast::<2, S>(frame, view, (a, s), batch, tally),
        3 => draw_fast::<3, S>(frame, view, (a, s), batch, tally),
        4 => draw_fast::<4, S>(frame, view, (a, s), batch, tally),
        _ => {
            batch.draw(frame, &Phong::with_shadows(view, s));
            return Fast::ExactForLights;
        }
    }
    Fast::Taylor
}

/// [`FastPhong`] of `L` lights with angle limit `a` and shadow test `s`.
fn draw_fast<const L: usize, S: Shadowing + Copy>(
    frame: &mut Frame,
    view: &ObjectView,
    (a, s): (f32, S),
    batch: &Batch,
    tally: Option<&Tally>,
) {
    let shader = FastPhong::<L, S>::with_shadows(view, a, s);
    match tally {
        Some(tally) => batch.draw(frame, &shader.counting(tally)),
        None => batch.draw(frame, &shader),
    }
}
