//! Shadows by the lecture's hidden-surface method with the light source at the view
//! position: per light the scene is rendered from the light keeping only depth (a
//! *shadow map*, the lecture's "surface pattern array" of the shadow areas); a surface
//! point farther from the light than what the light sees there is in shadow and receives
//! no diffuse or specular light from it, only ambient.
//!
//! - [`frustum`]: the light's views — perspective for a spotlight (over its cone) and for
//!   any positional light outside the scene (over the scene), a cube map of six faces for
//!   a point light among the geometry, orthographic fitted to the scene for a directional
//!   light ([`map`] says which when) — and their depth ranges;
//! - [`map`]: the depth maps, rendered by the image's own rasterizer ([`crate::raster`])
//!   with a depth-only shader;
//! - [`lookup`]: the test, with a constant plus slope-scaled bias, receiver-plane depth and
//!   percentage-closer filtering;
//! - [`blocks`]: depth bounds per block of a map, with which a lookup far from a shadow
//!   edge is decided without reading its taps;
//! - [`verdict`]: whole triangles found lit or in shadow from those bounds (or tap by
//!   tap where they cannot tell), so that their pixels skip the test;
//! - [`spare`]: the buffers of dropped maps, kept for the next build (no fresh pages);
//! - [`dump`]: each map as a PNG (`illum render --dump-shadow-maps DIR`).
//!
//! What shadows cost per light is measured by `illum bench` ([`crate::bench::shadow`]).
//!
//! What the scene controls (`docs/scene-format.md`): per light `shadows`,
//! `shadow_map_size`, `shadow_bias`, `shadow_slope_bias` and `pcf` ([`ShadowSettings`],
//! on the [`Light`](crate::lighting::Light));
//! per object `cast_shadows` (drawn into the maps) and `receive_shadows` (tested against
//! them). Maps are built once per frame, before shading, only for lights with shadows
//! enabled ([`ShadowMaps::build`]); the shaders then ask [`ShadowMaps::visibility`].
//!
//! Limits, stated: a transparent object (`k_t > 0`) that casts shadows casts them like
//! an opaque one (a depth map holds one surface per texel; the ray tracer, `--renderer
//! raytrace`, lets `k_t` of the light through instead) — give it `cast_shadows = false`
//! to let the light pass. Geometry nearer to a light than [`frustum::MIN_NEAR_FRACTION`]
//! of its farthest object is clipped from its map.

pub mod blocks;
pub mod dump;
pub mod frustum;
pub mod lookup;
pub mod map;
pub mod spare;
pub mod verdict;

pub use map::{Face, LightMap, MapKind};
pub use verdict::{Effort, Verdict};

use crate::lighting::ShadowSettings;
use crate::scene::Scene;
use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;
use std::sync::atomic::{AtomicU32, Ordering};

/// The shadow maps of a frame: one optional [`LightMap`] per light of the scene, and
/// the [`Verdict`]s on the triangles of the objects that receive shadows, found as the
/// shaders ask for them ([`ShadowMaps::verdicts`]) and kept with the maps (the explorer
/// draws many frames with them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShadowMaps {
    lights: Vec<Option<LightMap>>,
    verdicts: Verdicts,
}

/// Per object, per triangle: the lights (of index below [`Verdicts::LIGHTS`]) that light
/// all of it, and those that light none of it. Bit 31 set: found; bits `i` and `16 + i`:
/// light `i` lit or dark; bit 15 with bit 31: some light left open by the blocks alone
/// (judged fully when asked again); bit 15 alone: asked for once, not judged.
#[derive(Debug, Default)]
struct Verdicts {
    objects: Vec<Vec<AtomicU32>>,
}

impl Verdicts {
    /// How many lights the verdicts cover.
    const LIGHTS: usize = 15;
    const FOUND: u32 = 1 << 31;
    const SEEN: u32 = 1 << 15;

    /// An empty cache for each object of `scene` that receives shadows.
    fn for_scene(scene: &Scene) -> Self {
        let cells = |o: &crate::scene::Object| match o.receive_shadows {
            true => (0..o.mesh.triangles.len()).map(|_| AtomicU32::new(0)).collect(),
            false => Vec::new(),
        };
        Verdicts { objects: scene.objects.iter().map(cells).collect() }
    }
}

/// The cache holds what the maps imply: copies start from what is found so far.
impl Clone for Verdicts {
    fn clone(&self) -> Self {
        let copy = |cells: &Vec<AtomicU32>| {
            cells.iter().map(|c| AtomicU32::new(c.load(Ordering::Relaxed))).collect()
        };
        Verdicts { objects: self.objects.iter().map(copy).collect() }
    }
}

/// The cache holds nothing the maps do not imply: maps are equal whatever it has found.
impl PartialEq for Verdicts {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// A triangle's verdicts as bit masks over the lights.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TriangleVerdicts {
    /// Bit `i`: light `i` lights every point of the triangle.
    pub lit: u16,
    /// Bit `i`: light `i` lights no point of it.
    pub dark: u16,
}

impl TriangleVerdicts {
    /// Light `i`'s verdict.
    #[inline]
    pub fn of(&self, i: usize) -> Verdict {
        let bit = 1u16.checked_shl(i as u32).unwrap_or(0);
        match (self.lit & bit != 0, self.dark & bit != 0) {
            (true, _) => Verdict::Lit,
            (false, true) => Verdict::Dark,
            (false, false) => Verdict::Open,
        }
    }
}

impl ShadowMaps {
    /// No shadows at all.
    pub fn none() -> Self {
        ShadowMaps::default()
    }

    /// Renders the map of every light whose [`ShadowSettings::enabled`] is set.
    pub fn build(scene: &Scene) -> Self {
        Self::build_for(scene, |_| true)
    }

    /// As [`ShadowMaps::build`], for only the lights `i` with `wanted(i)`.
    pub fn build_for(scene: &Scene, wanted: impl Fn(usize) -> bool) -> Self {
        let lights = &scene.illumination.lights;
        let enabled: Vec<bool> =
            (0..lights.len()).map(|i| lights[i].shadow.enabled && wanted(i)).collect();
        if !enabled.contains(&true) {
            return ShadowMaps::none();
        }
        // On one of rayon's workers, as `shade::render_into`: each object's parallel loops
        // then split from inside the pool instead of waking it from this thread.
        rayon::scope(|_| {
            let mut scratch = map::Scratch::default();
            let lights = (lights.iter().zip(enabled))
                .map(|(light, on)| {
                    on.then(|| LightMap::build_with(scene, light, &mut scratch)).flatten()
                })
                .collect();
            ShadowMaps { lights, verdicts: Verdicts::for_scene(scene) }
        })
    }

    /// Whether no light has a map (nothing is ever in shadow).
    pub fn is_empty(&self) -> bool {
        self.lights.iter().all(Option::is_none)
    }

    /// Light `i`'s map, if it has one.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&LightMap> {
        self.lights.get(i).and_then(Option::as_ref)
    }

    /// The indices of the lights that have a map, in order.
    pub fn shadowed_lights(&self) -> Vec<usize> {
        (0..self.lights.len()).filter(|&i| self.get(i).is_some()).collect()
    }

    /// The fraction in `[0, 1]` of light `i` reaching `p` on a surface with geometric
    /// normal `n_g` (1 for a light without a map).
    #[inline]
    pub fn visibility(&self, i: usize, p: Vec3, n_g: Vec3) -> f32 {
        match self.get(i) {
            Some(map) => map.visibility(p, n_g),
            None => 1.0,
        }
    }

    /// [`ShadowMaps::visibility`] of [`crate::simd::LANES`] points on one plane (normal
    /// `n_g`); lanes outside `wanted` give any value.
    #[inline]
    pub fn visibility_wide(&self, i: usize, p: Vec3s, n_g: Vec3, wanted: Mask) -> F32s {
        match self.get(i) {
            Some(map) => map.visibility_wide(p, n_g, wanted),
            None => F32s::splat(1.0),
        }
    }

    /// Every light's verdict on triangle `id` of object `object` (world vertices `tri`,
    /// geometric normal `n_g`), kept once found. Judging pays only when its pixels are
    /// shaded again: the first time a triangle is asked for it is judged by the blocks
    /// alone if `worth` it (large on the screen), else not at all; the second time — the
    /// next frame drawn with these maps, or another piece of it — fully
    /// ([`verdict::Effort`]). So a frame drawn once pays little and kept maps judge every
    /// triangle as well as they can. All open for an object without a cache.
    pub fn verdicts(
        &self,
        object: usize,
        id: u32,
        (tri, n_g): ([Vec3; 3], Vec3),
        worth: bool,
    ) -> TriangleVerdicts {
        let cells = self.verdicts.objects.get(object);
        let Some(cell) = cells.and_then(|c| c.get(id as usize)) else {
            return TriangleVerdicts::default();
        };
        let (found, seen) = (Verdicts::FOUND, Verdicts::SEEN);
        let mut bits = cell.load(Ordering::Relaxed);
        let effort = match (bits & found != 0, bits & seen != 0) {
            (true, false) => None,
            (false, false) if !worth => {
                cell.store(seen, Ordering::Relaxed);
                return TriangleVerdicts::default();
            }
            (false, false) => Some(Effort::Blocks),
            (_, true) => Some(Effort::Texels),
        };
        if let Some(effort) = effort {
            // Racing threads find the same bits: no ordering is needed.
            bits = found;
            for (i, map) in self.lights.iter().enumerate().take(Verdicts::LIGHTS) {
                match map.as_ref().map(|m| m.verdict_with(tri, n_g, effort)) {
                    Some(Verdict::Lit) => bits |= 1 << i,
                    Some(Verdict::Dark) => bits |= 1 << (16 + i),
                    // Left open by the blocks alone: judged again, fully, next time.
                    Some(Verdict::Open) if effort == Effort::Blocks => bits |= seen,
                    _ => {}
                }
            }
            cell.store(bits, Ordering::Relaxed);
        }
        TriangleVerdicts { lit: bits as u16 & 0x7fff, dark: (bits >> 16) as u16 & 0x7fff }
    }

    /// The same maps without triangle verdicts: every pixel asks its map (what the
    /// verdicts are tested against).
    pub fn without_verdicts(mut self) -> Self {
        self.verdicts = Verdicts::default();
        self
    }

    /// The settings of every light with a map, by light index.
    pub fn settings(&self) -> impl Iterator<Item = (usize, &ShadowSettings)> {
        (self.lights.iter().enumerate()).filter_map(|(i, m)| Some((i, &m.as_ref()?.settings)))
    }
}
