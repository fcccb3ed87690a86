//! The pixel inspector's answer: [`crate::shade::inspect`]'s terms at a pixel as JSON,
//! with the pixel's value as rendered and as displayed, and where each vector ends on
//! the image (for the arrows drawn over it). The shape is in `docs/explorer-api.md`.

use super::views::displayed;
use super::ApiError;
use crate::lighting::{Light, Rgb, Source};
use crate::scene::Scene;
use crate::shade::inspect::{Inspector, LightProbe, Probe};
use crate::shadow::ShadowMaps;
use glam::Vec3;
use serde_json::{json, Value};

/// How long the drawn vectors are, as a fraction of the distance from the eye to `P`.
const ARROW: f32 = 0.12;

/// The inspector's JSON for pixel `(col, row)` of `scene`, whose linear intensities are
/// `pixels` (row-major, as [`super::views::linear`] renders them).
pub fn inspect(
    scene: &Scene,
    maps: &ShadowMaps,
    pixels: &[Rgb],
    col: u32,
    row: u32,
) -> Result<Value, ApiError> {
    let (w, h) = (scene.image.width, scene.image.height);
    if col >= w || row >= h {
        return Err(ApiError::bad(format!("x, y: ({col}, {row}) is outside the {w}x{h} image")));
    }
    let rendered = pixels[(row * w + col) as usize];
    let image = displayed(scene, pixels)?;
    let shown = displayed_at(&image, w, col, row);
    let bad = |e: crate::scene::InvalidScene| ApiError::bad(e.to_string());
    let inspector = Inspector::new(scene, maps).map_err(bad)?;
    let base = json!({"pixel": [col, row], "rendered": rgb(rendered), "displayed": shown});
    let Some(probe) = inspector.probe(col, row).map_err(bad)? else {
        return Ok(merge(base, json!({"hit": false})));
    };
    Ok(merge(base, terms(scene, &inspector, &probe)))
}

/// The probe's terms and the arrows' ends.
fn terms(scene: &Scene, inspector: &Inspector, probe: &Probe) -> Value {
    let eye_distance = (scene.camera.eye - probe.p).length();
    let end = |dir: Vec3| inspector.project(probe.p + dir * (ARROW * eye_distance));
    let lights = &scene.illumination.lights;
    let per_light: Vec<Value> =
        (probe.lights.iter().enumerate()).map(|(i, l)| light_json(i, &lights[i], l)).collect();
    let arrows: Vec<Value> = (probe.lights.iter())
        .map(|l| json!({"L": end(l.l), "R": end(l.r), "H": end(l.h)}))
        .collect();
    json!({
        "hit": true,
        "object": scene.objects[probe.object].name,
        "method": probe.method.name(),
        "point": vec3(probe.p), "N": vec3(probe.n), "V": vec3(probe.v),
        "ambient": {"ka": rgb(probe.k_a), "Ia": rgb(probe.i_a), "term": rgb(probe.ambient)},
        "lights": per_light,
        "mirror": rgb(probe.mirror),
        "sum": rgb(probe.sum),
        "screen": {"point": inspector.project(probe.p), "N": end(probe.n), "V": end(probe.v), "lights": arrows},
    })
}

/// One light's factors (an area light's sample is a spot of `p = 1`, typed "area").
fn light_json(index: usize, light: &Light, l: &LightProbe) -> Value {
    let kind = match light.source {
        _ if light.area.is_some() => "area",
        Source::Point { .. } => "point",
        Source::Directional { .. } => "directional",
        Source::Spot { .. } => "spot",
    };
    let spot = l.spot.map(|s| {
        json!({"cos_gamma": s.cos_gamma, "exponent": s.exponent, "factor": s.factor,
               "in_cone": s.in_cone, "in_flaps": s.in_flaps})
    });
    json!({
        "index": index, "type": kind,
        "L": vec3(l.l), "R": vec3(l.r), "H": vec3(l.h),
        "d": finite(l.d), "f_d": l.f_d, "Il": rgb(light.intensity), "spot": spot,
        "reaches": l.reaches, "shadow": l.visibility, "n_dot_l": l.n_dot_l,
        "kd_Il": rgb(l.kd_il), "diffuse": rgb(l.diffuse),
        "cos_phi": l.cos_phi, "cos_phi_ns": l.specular_power,
        "ks_Il": rgb(l.ks_il), "specular": rgb(l.specular), "term": rgb(l.term),
        "fresnel": l.fresnel.map(|w| json!({"cos_theta": w.cos_theta, "w_theta": rgb(w.w_theta),
            "w_0": rgb(w.w_0), "weight": rgb(w.weight)})),
    })
}

/// The displayed value at a pixel: its cell's mean under halftoning (`n × n` device
/// pixels per pixel), else the pixel itself, as `[R, G, B]` in 0..=255.
fn displayed_at(image: &crate::output::Image8, width: u32, col: u32, row: u32) -> [f32; 3] {
    let n = image.width / width.max(1);
    let c = image.channels as usize;
    let mut sum = [0.0f32; 3];
    for y in row * n..(row + 1) * n {
        for x in col * n..(col + 1) * n {
            let i = (y * image.width + x) as usize * c;
            for (k, s) in sum.iter_mut().enumerate() {
                *s += image.data[i + k.min(c - 1)] as f32;
            }
        }
    }
    sum.map(|s| s / (n * n).max(1) as f32)
}

fn merge(mut a: Value, b: Value) -> Value {
    if let (Some(a), Value::Object(b)) = (a.as_object_mut(), b) {
        a.extend(b);
    }
    a
}

fn rgb(c: Rgb) -> [f32; 3] {
    c.to_array()
}

fn vec3(v: Vec3) -> [f32; 3] {
    v.to_array()
}

/// A distance as JSON: `null` for ∞ (a directional light).
fn finite(d: f32) -> Option<f32> {
    d.is_finite().then_some(d)
}
