//! A frame of a scene, in four passes:
//!
//! 1. **Shadow maps** ([`ShadowMaps::build`]): once per frame, before any shading, one
//!    depth map per light with `shadows = true` (none otherwise; nothing is spent then).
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

use super::fast_phong::FastPhong;
use super::flat::Flat;
use super::gouraud::Gouraud;
use super::gouraud_shadowed::{GouraudShadowed, MAX_SHADOWED};
use super::phong::Phong;
use super::shadowing::{Shadowed, Shadowing, Unshadowed};
use super::{BackFaces, Interpolation, ObjectView, Shading};
use crate::lighting::FastSurface;
use crate::raster::{draw, draw_transparent, Cull, Frame, Scalar, TriangleShader};
use crate::scene::{Object, Scene};
use crate::shadow::ShadowMaps;
use glam::{Mat4, Vec4};
use rayon::prelude::*;
use std::path::PathBuf;

/// What [`render_with_options`] does beyond [`render`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// A method replacing every object's shading method.
    pub shading: Option<Shading>,
    /// A directory to write each shadow map into as a PNG ([`crate::shadow::dump`]).
    pub dump_shadow_maps: Option<PathBuf>,
    /// Shade pixel by pixel, through the scalar reference path ([`Scalar`]), instead of
    /// several pixels at a time where a method can.
    pub scalar: bool,
}

/// Renders `scene` with each object's own method (or the scene's).
pub fn render(scene: &Scene) -> Frame {
    render_with(scene, None)
}

/// Renders `scene`, with `method` (if given) replacing every object's shading method.
pub fn render_with(scene: &Scene, method: Option<Shading>) -> Frame {
    render_with_maps(scene, method, &ShadowMaps::build(scene))
}

/// As [`render_with`], also writing the shadow maps if asked: for
/// `illum render --dump-shadow-maps DIR`. Fails only if a map cannot be written.
pub fn render_with_options(scene: &Scene, options: &RenderOptions) -> anyhow::Result<Frame> {
    let maps = ShadowMaps::build(scene);
    if let Some(dir) = &options.dump_shadow_maps {
        crate::shadow::dump::dump(&maps, dir)?;
    }
    Ok(match options.scalar {
        true => render_scalar(scene, options.shading, &maps),
        false => render_with_maps(scene, options.shading, &maps),
    })
}

/// Renders `scene` with shadow maps already built (e.g. [`ShadowMaps::none`] to render
/// without shadows, or maps timed separately).
pub fn render_with_maps(scene: &Scene, method: Option<Shading>, maps: &ShadowMaps) -> Frame {
    render_new(scene, method, maps, false)
}

/// As [`render_with_maps`], every method shading pixel by pixel: the scalar reference
/// path ([`Scalar`]) that the wide (SIMD) paths are tested against (`illum render --scalar`).
pub fn render_scalar(scene: &Scene, method: Option<Shading>, maps: &ShadowMaps) -> Frame {
    render_new(scene, method, maps, true)
}

/// A new frame of the scene's size with everything drawn into it.
fn render_new(scene: &Scene, method: Option<Shading>, maps: &ShadowMaps, scalar: bool) -> Frame {
    let image = &scene.image;
    let mut frame = Frame::new(image.width, image.height, image.background);
    draw_scene(&mut frame, scene, method, maps, scalar);
    frame
}

/// As [`render_with`], into an existing frame of the scene's size (cleared first), so
/// that repeated renders reuse its memory. The shadow maps are built anew.
pub fn render_into(frame: &mut Frame, scene: &Scene, method: Option<Shading>) {
    let image = &scene.image;
    assert_eq!((frame.width, frame.height), (image.width, image.height), "frame size");
    frame.clear(image.background);
    draw_scene(frame, scene, method, &ShadowMaps::build(scene), false);
}

/// Every object into `frame`: the opaque ones, then the transparent ones, then the blend.
fn draw_scene(
    frame: &mut Frame,
    scene: &Scene,
    method: Option<Shading>,
    maps: &ShadowMaps,
    scalar: bool,
) {
    let image = &scene.image;
    let view_projection = scene.camera.view_projection(image.width as f32 / image.height as f32);
    let k_t = |o: &Object| scene.materials[o.material].k_t;
    let (transparent, opaque): (Vec<&Object>, Vec<&Object>) =
        scene.objects.iter().partition(|o| k_t(o) > 0.0);
    for object in opaque {
        let pass = Pass::Opaque(back_face_rule(scene, object));
        draw_object(frame, scene, object, method, (view_projection, scalar), maps, pass);
    }
    for object in &transparent {
        let pass = Pass::Transparent { k_t: k_t(object) };
        draw_object(frame, scene, object, method, (view_projection, scalar), maps, pass);
    }
    if !transparent.is_empty() {
        frame.resolve_transparency();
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

/// The triangles to draw: their clip-space vertices and indices, the pass, and whether
/// through the scalar path.
struct Batch<'a> {
    clip: &'a [Vec4],
    tris: &'a [[u32; 3]],
    pass: Pass,
    scalar: bool,
}

impl Batch<'_> {
    fn draw<S: TriangleShader>(&self, frame: &mut Frame, shader: &S) {
        if S::WIDE && self.scalar {
            self.draw_with(frame, &Scalar(shader));
        } else {
            self.draw_with(frame, shader);
        }
    }

    fn draw_with<S: TriangleShader>(&self, frame: &mut Frame, shader: &S) {
        match self.pass {
            Pass::Opaque((cull, _)) => draw(frame, shader, self.clip, self.tris, cull),
            Pass::Transparent { k_t } => {
                draw_transparent(frame, shader, self.clip, self.tris, Cull::None, k_t)
            }
        }
    }
}

fn draw_object(
    frame: &mut Frame,
    scene: &Scene,
    object: &Object,
    method: Option<Shading>,
    (vp, scalar): (Mat4, bool),
    maps: &ShadowMaps,
    pass: Pass,
) {
    let method = method.or(object.shading).unwrap_or(scene.render.shading);
    let two_sided = match pass {
        Pass::Opaque((_, two_sided)) => two_sided,
        Pass::Transparent { .. } => true,
    };
    let surface = scene.surface(object.material);
    let receives = object.receive_shadows && !maps.is_empty() && surface.constant.is_none();
    let view = ObjectView {
        mesh: &object.mesh,
        fast: FastSurface::new(&surface),
        surface,
        eye: scene.camera.eye,
        two_sided,
        shadows: receives.then_some(maps),
    };
    let clip: Vec<Vec4> = object.mesh.positions.par_iter().map(|p| vp * p.extend(1.0)).collect();
    let batch = Batch { clip: &clip, tris: &object.mesh.triangles, pass, scalar };
    let shadowed = view.shadows.map(|maps| Shadowed { maps });
    let perspective = scene.render.interpolation == Interpolation::Perspective;
    match (method, shadowed) {
        (Shading::Flat, _) => batch.draw(frame, &Flat::new(&view)),
        (Shading::Gouraud, None) if perspective => batch.draw(frame, &Gouraud::<true>::new(&view)),
        (Shading::Gouraud, None) => batch.draw(frame, &Gouraud::<false>::new(&view)),
        (Shading::Gouraud, Some(s)) if perspective => gouraud::<true>(frame, &view, s, &batch),
        (Shading::Gouraud, Some(s)) => gouraud::<false>(frame, &view, s, &batch),
        (Shading::Phong, None) => batch.draw(frame, &Phong::new(&view)),
        (Shading::Phong, Some(s)) => batch.draw(frame, &Phong::with_shadows(&view, s)),
        (Shading::FastPhong, None) => fast_phong(frame, &view, scene, Unshadowed, &batch),
        (Shading::FastPhong, Some(s)) => fast_phong(frame, &view, scene, s, &batch),
    }
}

/// Gouraud with per-pixel shadows, monomorphised over the number of lights with maps.
fn gouraud<const P: bool>(frame: &mut Frame, view: &ObjectView, s: Shadowed, batch: &Batch) {
    let lights = s.maps.shadowed_lights();
    let first = |k: usize| lights.get(k).copied().unwrap_or(0);
    match lights.len().min(MAX_SHADOWED) {
        0 => batch.draw(frame, &Gouraud::<P>::new(view)),
        1 => batch.draw(frame, &GouraudShadowed::<P, 1>::new(view, s, [first(0)])),
        2 => batch.draw(frame, &GouraudShadowed::<P, 2>::new(view, s, [0, 1].map(first))),
        3 => batch.draw(frame, &GouraudShadowed::<P, 3>::new(view, s, [0, 1, 2].map(first))),
        _ => batch.draw(frame, &GouraudShadowed::<P, 4>::new(view, s, [0, 1, 2, 3].map(first))),
    }
}

/// Fast Phong monomorphised over the number of lights (and whether shadows are tested);
/// exact Phong beyond [`super::fast_phong::MAX_LIGHTS`].
fn fast_phong<S: Shadowing + Copy>(
    frame: &mut Frame,
    view: &ObjectView,
    scene: &Scene,
    s: S,
    batch: &Batch,
) {
    let a = scene.render.fast_phong_max_angle;
    match view.surface.lights.len() {
        0 => batch.draw(frame, &FastPhong::<0, S>::with_shadows(view, a, s)),
        1 => batch.draw(frame, &FastPhong::<1, S>::with_shadows(view, a, s)),
        2 => batch.draw(frame, &FastPhong::<2, S>::with_shadows(view, a, s)),
        3 => batch.draw(frame, &FastPhong::<3, S>::with_shadows(view, a, s)),
        4 => batch.draw(frame, &FastPhong::<4, S>::with_shadows(view, a, s)),
        _ => batch.draw(frame, &Phong::with_shadows(view, s)),
    }
}
