//! The cost of shadow maps, per light, for `illum bench`: on a scene with shadows, the
//! median time of building one light's map alone, and of whole frames (maps built and
//! used) with only that light's shadows, against frames without any shadows.
//!
//! The workload `illum bench` times is the benchmark sphere on a floor at 1920×1080:
//! `bench_shadow_cost(&with_floor(&sphere_scene(50, 50, 1920, 1080)), …)` (see
//! [`super::scenes`]).

use super::median_ms;
use crate::scene::Scene;
use crate::shade::{render, Request};
use crate::shadow::{LightMap, MapKind, ShadowMaps};

/// One row of the measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowCost {
    /// The light's index, or `None` for every light with shadows at once.
    pub light: Option<usize>,
    /// Its map's projection (`None` for the row of every light).
    pub kind: Option<MapKind>,
    /// Map size in texels (per face).
    pub map_size: u32,
    /// Faces rendered (1, or 6 for a cube map; summed for the row of every light).
    pub faces: usize,
    /// Median time to build the map(s), milliseconds.
    pub build_ms: f64,
    /// Median time of a whole frame with these shadows (maps included), milliseconds.
    pub frame_ms: f64,
    /// Median time of a frame without shadows, milliseconds.
    pub baseline_ms: f64,
}

impl ShadowCost {
    /// What the shadows add to a frame, milliseconds.
    pub fn cost_ms(&self) -> f64 {
        self.frame_ms - self.baseline_ms
    }
}

/// Times every light of `scene` that has shadows enabled (see the module documentation),
/// then all of them together.
pub fn bench_shadow_cost(scene: &Scene, frames: usize) -> Vec<ShadowCost> {
    let frame =
        |maps: &ShadowMaps| render(scene, &Request { maps: Some(maps), ..Request::default() });
    let baseline_ms = median_ms(frames, || frame(&ShadowMaps::none()));
    let lights = &scene.illumination.lights;
    let enabled: Vec<usize> = (0..lights.len()).filter(|&i| lights[i].shadow.enabled).collect();
    let mut rows = Vec::new();
    for &i in &enabled {
        let Some(map) = LightMap::build(scene, &lights[i]) else { continue };
        let build_ms = median_ms(frames, || LightMap::build(scene, &lights[i]));
        let frame_ms = median_ms(frames, || frame(&ShadowMaps::build_for(scene, |k| k == i)));
        let (kind, faces, map_size) = (Some(map.kind), map.faces.len(), lights[i].shadow.map_size);
        rows.push(ShadowCost {
            light: Some(i),
            kind,
            map_size,
            faces,
            build_ms,
            frame_ms,
            baseline_ms,
        });
    }
    if enabled.len() > 1 {
        let maps = ShadowMaps::build(scene);
        let faces = enabled.iter().filter_map(|&i| maps.get(i)).map(|m| m.faces.len()).sum();
        let map_size = enabled.iter().map(|&i| lights[i].shadow.map_size).max().unwrap_or(0);
        let build_ms = median_ms(frames, || ShadowMaps::build(scene));
        let frame_ms = median_ms(frames, || frame(&ShadowMaps::build(scene)));
        rows.push(ShadowCost {
            light: None,
            kind: None,
            map_size,
            faces,
            build_ms,
            frame_ms,
            baseline_ms,
        });
    }
    rows
}
