//! Environment maps: the lecture's reflecting light sources in the rasterizer.
//!
//! A mirror (`k_r > 0`) reflects what its mirror direction sees,
//! `I_refl = I_local + W_R I(R)` with `R = 2(N·V)N − V` and `W_R = k_r w(θ_i)`
//! ([`crate::lighting::mirror`], the law the ray tracer traces). The rasterizer has no
//! rays to trace, so for each mirror object it renders, once per frame, a colour cube
//! map `E` at the centre `c` of the object's bounding box, and each shaded point adds
//! `W_R E(R)` ([`Mirror::term`]):
//!
//! - **the map**: six `size × size` faces (`[render] env_map_size`, 256 by default; 0
//!   disables the maps, and mirrors then show their local model only), along `±X, ±Y,
//!   ±Z` with the shadow maps' cube-face conventions ([`frustum::cube_views`],
//!   [`frustum::cube_face`]), each widened by one texel ([`frustum::margin_factor`]) so
//!   that a bilinear lookup near a face's edge reads only its own face; drawn by the
//!   image's own rasterizer and methods, with the scene's lights, shadow maps and
//!   transparency, in linear intensities (before the display stage), `V` pointing to `c`;
//! - **without the object itself** (from its centre it cannot see itself), and **one
//!   level of reflection**: inside the maps, every mirror is drawn without its mirror term;
//! - **the lookup**: `R` picks the face by its largest component, is projected onto it and
//!   read bilinearly between texel centres ([`EnvMap::lookup`]);
//! - **the error**: `E(R)` is what `c` sees along `R`, the ray tracer's `I(R)` what the
//!   surface point `P` sees. For a point `X` the reflected ray meets at distance `D` from
//!   `c`, the two directions differ by the parallax angle
//!   `α ≈ |(P − c) × R| / D ≤ r / D` (`r = |P − c|`): exact for an infinitely distant
//!   environment, and an image of nearby objects displaced by up to `r/D` radians.
//!
//! Where each method applies it (`N` the method's own normal): Phong per pixel with its
//! interpolated normal; Gouraud at the vertices with their normals, interpolated with
//! the rest of the vertex intensity (the faithful Gouraud form: a reflection smaller than
//! a polygon blurs or vanishes, as a highlight does); flat once per polygon at its
//! centroid with its face normal (one colour per polygon); fast Phong draws a mirror
//! object by exact Phong throughout — `E(R)` is a picture, not a smooth function a
//! Taylor series could follow, and it needs Phong's per-pixel normal and point anyway.

use super::render::{FrameCtx, PixelPath};
use crate::lighting::{mirror, Material, Rgb, TabledSurface};
use crate::raster::Frame;
use crate::scene::{Object, Scene};
use crate::shadow::frustum::{self, View, MIN_NEAR_FRACTION};
use crate::shadow::ShadowMaps;
use crate::simd::{Mask, Vec3s, LANES};
use glam::Vec3;

/// One face of a cube map: its view and its intensities, row-major from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvFace {
    /// The view it was rendered from (a 90° face widened by one texel).
    pub view: View,
    /// `size²` linear intensities, row 0 at the top (the view's `up`).
    pub texels: Vec<Rgb>,
}

/// A colour cube map: what the point `centre` sees in every direction.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvMap {
    /// Where it was rendered from.
    pub centre: Vec3,
    /// The faces' width and height in texels.
    pub size: u32,
    /// `+X, −X, +Y, −Y, +Z, −Z`, in the order of [`frustum::cube_views`].
    pub faces: Vec<EnvFace>,
}

impl EnvMap {
    /// The six views of a `size`-texel map at `centre` with depth range `near..far`.
    pub fn views(centre: Vec3, size: u32, near: f32, far: f32) -> [View; 6] {
        let tan_half = frustum::margin_factor(size, 0);
        frustum::cube_views(centre, tan_half).map(|v| View { near, far, ..v })
    }

    /// `E(R)`: the intensity seen along direction `r` (any length), bilinear between the
    /// texel centres of the face `r` points into; zero for `r = 0`.
    #[inline]
    pub fn lookup(&self, r: Vec3) -> Rgb {
        let face = &self.faces[frustum::cube_face(r)];
        let Some((x, y)) = face.view.ndc(face.view.eye_direction(r)) else {
            return Rgb::ZERO;
        };
        let n = self.size as f32;
        face.bilinear(self.size, (x + 1.0) * 0.5 * n - 0.5, (1.0 - y) * 0.5 * n - 0.5)
    }

    /// The texels over all faces.
    pub fn texel_count(&self) -> u64 {
        6 * self.size as u64 * self.size as u64
    }
}

impl EnvFace {
    /// The intensity at texel coordinates `(u, v)` (texel `(c, r)`'s centre at `(c, r)`),
    /// bilinear, clamped into the face.
    #[inline]
    fn bilinear(&self, size: u32, u: f32, v: f32) -> Rgb {
        let last = (size - 1) as f32;
        let (u, v) = (u.clamp(0.0, last), v.clamp(0.0, last));
        let (c0, r0) = (u.floor(), v.floor());
        let (fu, fv) = (u - c0, v - r0);
        let (c0, r0) = (c0 as u32, r0 as u32);
        let (c1, r1) = ((c0 + 1).min(size - 1), (r0 + 1).min(size - 1));
        let t = |c: u32, r: u32| self.texels[(r * size + c) as usize];
        let top = t(c0, r0) * (1.0 - fu) + t(c1, r0) * fu;
        let bottom = t(c0, r1) * (1.0 - fu) + t(c1, r1) * fu;
        top * (1.0 - fv) + bottom * fv
    }
}

/// The environment maps of a frame: one per mirror object, by object index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnvMaps {
    maps: Vec<Option<EnvMap>>,
}

impl EnvMaps {
    /// Object `i`'s map, if it is a mirror with one.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&EnvMap> {
        self.maps.get(i).and_then(Option::as_ref)
    }

    /// How many maps there are.
    pub fn len(&self) -> usize {
        self.maps.iter().flatten().count()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The texels over all maps.
    pub fn texel_count(&self) -> u64 {
        self.maps.iter().flatten().map(EnvMap::texel_count).sum()
    }
}

/// Whether `object` of `scene` gets an environment map: its material reflects
/// (`k_r > 0` in some channel) and the maps are on (`env_map_size > 0`).
pub fn is_mirror(scene: &Scene, object: &Object) -> bool {
    scene.render.env_map_size > 0 && scene.materials[object.material].k_r.max_element() > 0.0
}

/// How many objects of `scene` get a map, found as [`build`] finds them: what the memory
/// estimate and the texel budget count.
pub fn mirror_count(scene: &Scene) -> usize {
    scene.objects.iter().filter(|o| is_mirror(scene, o)).count()
}

/// The maps of every mirror object of `scene`, drawn with its shadow maps `maps`, its
/// prepared `models`, by the pixel path `path` (so the scalar path's image is the scalar
/// path's throughout).
pub fn build(
    scene: &Scene,
    maps: &ShadowMaps,
    models: &[TabledSurface],
    path: PixelPath,
) -> EnvMaps {
    let size = scene.render.env_map_size;
    let mut frame = None;
    let maps = (scene.objects.iter().enumerate())
        .map(|(i, object)| {
            is_mirror(scene, object).then(|| {
                let frame = frame.get_or_insert_with(|| Frame::new(size, size, Rgb::ZERO));
                let ctx = |view: &View| FrameCtx::from_point(scene, maps, models, view, i);
                render_map(scene, &object.mesh.positions, size, frame, path, ctx)
            })
        })
        .collect();
    EnvMaps { maps }
}

/// The map at the centre of the bounding box of `positions` (the mirror's vertices),
/// each face drawn in `frame` by `ctx(view)`'s frame.
fn render_map<'a>(
    scene: &Scene,
    positions: &[Vec3],
    size: u32,
    frame: &mut Frame,
    path: PixelPath,
    ctx: impl Fn(&View) -> FrameCtx<'a>,
) -> EnvMap {
    let centre = bounds_centre(positions);
    let far = farthest(scene, centre).max(1e-3) * 1.01;
    let faces = EnvMap::views(centre, size, far * MIN_NEAR_FRACTION, far).map(|view| {
        frame.clear(scene.image.background);
        frame.pixel_by_pixel = path != PixelPath::Wide;
        ctx(&view).draw(frame);
        EnvFace { view, texels: frame.pixels() }
    });
    EnvMap { centre, size, faces: Vec::from(faces) }
}

/// The centre of the bounding box of the finite points (the origin if none).
fn bounds_centre(points: &[Vec3]) -> Vec3 {
    let finite = points.iter().filter(|p| p.is_finite());
    let (lo, hi) =
        finite.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    if lo.is_finite() && hi.is_finite() {
        (lo + hi) * 0.5
    } else {
        Vec3::ZERO
    }
}

/// The largest distance from `c` to a finite vertex of any object: the maps' far plane.
fn farthest(scene: &Scene, c: Vec3) -> f32 {
    let points = scene.objects.iter().flat_map(|o| o.mesh.positions.iter());
    points.filter(|p| p.is_finite()).map(|p| p.distance(c)).fold(0.0, f32::max)
}

/// The mirror term of one object in one frame: its map and its material's weight law.
#[derive(Clone, Copy, Debug)]
pub struct Mirror<'a> {
    /// The object's environment map.
    pub map: &'a EnvMap,
    /// Its material (`k_r`, `fresnel`, `η`).
    pub material: &'a Material,
    /// `[trace] schlick`: Schlick's approximation for `w(θ_i)`, as the ray tracer.
    pub schlick: bool,
}

impl Mirror<'_> {
    /// `W_R E(R)` at a point with unit normal `n` seen along unit `v`:
    /// `W_R = k_r w(θ_i)` with `cos θ_i = N·V` (the outside `η = 1` to the material's `η`),
    /// `R = 2(N·V)N − V`.
    #[inline]
    pub fn term(&self, n: Vec3, v: Vec3) -> Rgb {
        let m = self.material;
        let cos_i = n.dot(v).clamp(0.0, 1.0);
        let w_r = mirror::weight(m, cos_i, mirror::reflectance(cos_i, 1.0, m.eta, self.schlick));
        if w_r == Rgb::ZERO {
            return Rgb::ZERO;
        }
        w_r * self.map.lookup(mirror::direction(n, v))
    }

    /// [`Mirror::term`] for [`LANES`] points `p` with normals `n` seen from `eye`, lane by
    /// lane by the scalar term (a lookup is a gather: one law, one place); lanes outside
    /// `mask` give zero.
    #[inline]
    pub fn term_wide(&self, p: Vec3s, n: Vec3s, eye: Vec3, mask: Mask) -> Vec3s {
        let (p, n) = (p.to_lanes(), n.to_lanes());
        let mut out = [Rgb::ZERO; LANES];
        for (k, o) in out.iter_mut().enumerate() {
            if mask.test(k) {
                *o = self.term(n[k], (eye - p[k]).normalize_or_zero());
            }
        }
        Vec3s::from_lanes(out)
    }
}
