//! What one request may ask of the server: documented maxima of pixels, lights, objects,
//! triangles, samples and body size, checked before any work (hostile input is
//! expected: the explorer may be opened to a network with `--host`).

use super::ApiError;
use crate::scene::Scene;
use serde_json::Value;

/// The server's limits (`GET /api/schema` reports them; `docs/explorer-api.md` lists them).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Limits {
    /// The most pixels of an image (`width × height`, before halftoning).
    pub max_pixels: u64,
    /// The most pixels of the display stage's output (halftoning multiplies by `n²`).
    pub max_output_pixels: u64,
    /// The most `[[lights]]`.
    pub max_lights: usize,
    /// The most lights once each area light counts as its `samples²` point lights (each
    /// with its own shadow map, all evaluated at every pixel).
    pub max_light_samples: usize,
    /// The most `[[objects]]` entries.
    pub max_objects: usize,
    /// The most triangles over all objects.
    pub max_triangles: u64,
    /// The most `[trace] samples` (`n` of `n × n` per pixel).
    pub max_samples: u32,
    /// The most `[trace] frosted_samples`.
    pub max_frosted_samples: u32,
    /// The largest `[trace] max_depth`.
    pub max_depth: u32,
    /// The largest shadow map (`shadow_map_size`).
    pub max_shadow_map: u32,
    /// The largest face of a mirror's environment map (`[render] env_map_size`).
    pub max_env_map: u32,
    /// The largest request body in bytes (an upload's files in all).
    pub max_body_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_pixels: 2048 * 2048,
            max_output_pixels: 4096 * 4096,
            max_lights: 16,
            max_light_samples: 64,
            max_objects: 64,
            max_triangles: 4_000_000,
            max_samples: 4,
            max_frosted_samples: 64,
            max_depth: 16,
            max_shadow_map: 4096,
            max_env_map: 1024,
            max_body_bytes: 32 << 20,
        }
    }
}

impl Limits {
    /// The counts a document gives outright, before it is parsed (parsing builds meshes).
    pub fn check_document(&self, scene: &Value) -> Result<(), ApiError> {
        let count = |key: &str| scene.get(key).and_then(Value::as_array).map_or(0, Vec::len);
        let over = |what: &str, n: usize, max: usize| {
            ApiError::bad(format!("{what}: {n} is more than the explorer's limit of {max}"))
        };
        if count("lights") > self.max_lights {
            return Err(over("lights", count("lights"), self.max_lights));
        }
        if count("objects") > self.max_objects {
            return Err(over("objects", count("objects"), self.max_objects));
        }
        Ok(())
    }

    /// What only the parsed scene tells: its size, its ray tracer's work, its maps.
    pub fn check_scene(&self, scene: &Scene) -> Result<(), ApiError> {
        let (w, h) = (scene.image.width as u64, scene.image.height as u64);
        let t = &scene.trace;
        let map = scene.illumination.lights.iter().map(|l| l.shadow.map_size).max();
        let samples = scene.illumination.lights.len() as u64;
        let checks: [(&str, u64, u64); 8] = [
            (
                "lights, each area light counted by its samples²",
                samples,
                self.max_light_samples as u64,
            ),
            ("image: width × height", w * h, self.max_pixels),
            (
                "image and display.pattern: output pixels",
                w * h * halftone(scene).pow(2),
                self.max_output_pixels,
            ),
            ("trace.samples", t.samples.into(), self.max_samples.into()),
            ("trace.frosted_samples", t.frosted_samples.into(), self.max_frosted_samples.into()),
            ("trace.max_depth", t.max_depth.into(), self.max_depth.into()),
            ("lights[].shadow_map_size", map.unwrap_or(0).into(), self.max_shadow_map.into()),
            ("render.env_map_size", scene.render.env_map_size.into(), self.max_env_map.into()),
        ];
        for (what, value, max) in checks {
            if value > max {
                let message = format!("{what}: {value} is more than the explorer's limit of {max}");
                return Err(ApiError::bad(message));
            }
        }
        Ok(())
    }
}

/// The halftone cell size `n` of the scene's display stage (1 without halftoning).
fn halftone(scene: &Scene) -> u64 {
    match scene.display.resolve().map(|stage| stage.method) {
        Ok(crate::display::spec::Method::Halftone(pattern)) => pattern.size().into(),
        _ => 1,
    }
}
