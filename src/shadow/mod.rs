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

pub use map::{Face, LightMap, MapKind};

use crate::lighting::ShadowSettings;
use crate::scene::Scene;
use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;

/// The shadow maps of a frame: one optional [`LightMap`] per light of the scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShadowMaps {
    lights: Vec<Option<LightMap>>,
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
            ShadowMaps { lights }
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

    /// The settings of every light with a map, by light index.
    pub fn settings(&self) -> impl Iterator<Item = (usize, &ShadowSettings)> {
        (self.lights.iter().enumerate()).filter_map(|(i, m)| Some((i, &m.as_ref()?.settings)))
    }
}
