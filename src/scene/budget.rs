//! Totals bounded over the whole scene, checked before anything is allocated: the shadow
//! maps' texels over all lights (each within its own `shadow_map_size` is not enough: ten
//! thousand lights with shadows would need hundreds of GB), and the display stage's output
//! (halftoning multiplies the image's pixels by n²), and the mirrors' environment maps'
//! texels in the rasterizer. The triangles over all objects are
//! counted as the objects are built (`objects.rs`, [`super::MAX_TRIANGLES`]).

use super::{Object, RenderSettings, Renderer};
use crate::lighting::{Light, Material, Source};

/// The most shadow-map texels over all lights with `shadows = true` (2 GiB of 32-bit
/// depths): one 8192² cube map (6 · 8192² texels) fits, as do 85 default 1024² ones.
pub const MAX_SHADOW_TEXELS: u64 = 1 << 29;

/// The most texels `light`'s shadow map may take: six faces of `shadow_map_size²` for a
/// point or spot light (a cube map, unless a narrow cone lets one face do), one for a
/// directional light; 0 without shadows.
pub fn shadow_texels(light: &Light) -> u64 {
    if !light.shadow.enabled {
        return 0;
    }
    let faces = match light.source {
        Source::Directional { .. } => 1,
        _ => 6,
    };
    let size = light.shadow.map_size as u64;
    faces * size * size
}

/// The lights' shadow maps within [`MAX_SHADOW_TEXELS`], or a message saying what to lower.
pub fn check_shadow_budget(lights: &[Light]) -> Result<(), String> {
    let total: u64 = lights.iter().map(shadow_texels).sum();
    if total <= MAX_SHADOW_TEXELS {
        return Ok(());
    }
    let casting = lights.iter().filter(|l| l.shadow.enabled).count();
    Err(format!(
        "the shadow maps of the {casting} lights with shadows would take {total} texels \
         ({} MiB), more than the limit of {MAX_SHADOW_TEXELS}; lower `shadow_map_size` or \
         set `shadows = false` on some lights",
        (total * 4) >> 20
    ))
}

/// The most environment-map texels over all mirrors (`k_r > 0`) the rasterizer draws
/// (1.5 GiB of RGB intensities): 341 default maps of six 256² faces, or two of 4096².
pub const MAX_ENV_TEXELS: u64 = 1 << 27;

/// How many of `objects` are mirrors: their material reflects (`k_r > 0` in a channel).
pub fn mirrors(objects: &[Object], materials: &[Material]) -> usize {
    let reflects =
        |o: &&Object| materials.get(o.material).is_some_and(|m| m.k_r.max_element() > 0.0);
    objects.iter().filter(reflects).count()
}

/// The texels of `mirrors` environment maps under `render`: six faces of
/// `env_map_size²` each in the rasterizer, none in the ray tracer (it traces `I(R)`).
pub fn env_texels(render: &RenderSettings, mirrors: usize) -> u64 {
    if render.renderer != Renderer::Raster {
        return 0;
    }
    let size = render.env_map_size as u64;
    6 * size * size * mirrors as u64
}

/// The environment maps within [`MAX_ENV_TEXELS`], or a message saying what to lower.
pub fn check_env_budget(render: &RenderSettings, mirrors: usize) -> Result<(), String> {
    let total = env_texels(render, mirrors);
    if total <= MAX_ENV_TEXELS {
        return Ok(());
    }
    Err(format!(
        "the environment maps of the {mirrors} mirrors (k_r > 0) would take {total} texels \
         ({} MiB), more than the limit of {MAX_ENV_TEXELS}; lower `env_map_size` (0 turns \
         the maps off) or `kr` on some materials",
        (total * 12) >> 20
    ))
}
