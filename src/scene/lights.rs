//! `[[lights]]`: point, directional, Warn spot and area lights, with their shadow
//! settings. An area light becomes its `n²` sample lights here ([`AreaLight::lights`]),
//! so every renderer, the shadow maps' budget and the memory estimate see point lights.

use super::check::{Checked, Ctx};
use super::error::KeyPath;
use super::file::{FlapsFile, LightFile, LightKind, Triple};
use crate::lighting::area::{AreaLight, Shape};
use crate::lighting::attenuation::Attenuation;
use crate::lighting::spot::{Flaps, LightFrame, Range, WarnSpot};
use crate::lighting::{Light, Rgb, ShadowSettings};
use glam::Vec3;

/// Every light, with its shadow settings; an area light as its samples, in file order.
pub(crate) fn lights(ctx: &Ctx, path: &KeyPath, files: &[LightFile]) -> Checked<Vec<Light>> {
    let mut lights = Vec::with_capacity(files.len());
    for (i, f) in files.iter().enumerate() {
        let path = path.index(i);
        reject_foreign_keys(ctx, &path, f)?;
        let shadow = shadow(ctx, &path, f)?;
        match f.kind {
            LightKind::Area => lights.extend(area(ctx, &path, f)?.lights(shadow)),
            _ => lights.push(light(ctx, &path, f)?.with_shadow(shadow)),
        }
    }
    Ok(lights)
}

/// A light's `intensity` (an area light's total power `Φ`).
fn intensity(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<Rgb> {
    ctx.rgb(&path.key("intensity"), f.intensity.unwrap_or(Triple::Scalar(1.0)))
}

fn light(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<Light> {
    let intensity = intensity(ctx, path, f)?;
    Ok(match f.kind {
        LightKind::Directional => {
            let direction = required(ctx, path, "direction", f.direction)?;
            let direction = ctx.direction(&path.key("direction"), direction)?;
            Light::directional(direction, intensity)
        }
        LightKind::Point => {
            let position = position(ctx, path, f)?;
            Light::point(position, intensity, attenuation(ctx, path, f)?)
        }
        // An area light never comes here: `lights` expands it into its samples.
        LightKind::Spot | LightKind::Area => spot(ctx, path, f, intensity)?,
    })
}

/// An area light: `position` its centre, `direction` (or `target`) its normal, `size`
/// (a rectangle) or `radius` (a disc), `samples`, `intensity` its total power.
fn area(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<AreaLight> {
    let centre = position(ctx, path, f)?;
    let normal = axis(ctx, path, f, centre, "an area light")?;
    let shape = shape(ctx, path, f)?;
    let samples = f.samples.unwrap_or(AREA_SAMPLES);
    let samples = ctx.int_within(&path.key("samples"), samples, AreaLight::SAMPLES)?;
    let power = intensity(ctx, path, f)?;
    Ok(AreaLight { centre, frame: LightFrame::new(normal), shape, power, samples })
}

/// `size = [width, height]` makes a rectangle, `radius` a disc: exactly one is given.
fn shape(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<Shape> {
    let positive = |v: f32| v > 0.0;
    match (f.size, f.radius) {
        (Some([width, height]), None) => {
            let key = path.key("size");
            ctx.within(&key, width, "(0, ∞) for the width", positive)?;
            ctx.within(&key, height, "(0, ∞) for the height", positive)?;
            Ok(Shape::Rectangle { width, height })
        }
        (None, Some(radius)) => {
            let radius = ctx.within(&path.key("radius"), radius, "(0, ∞)", positive)?;
            Ok(Shape::Disc { radius })
        }
        (Some(_), Some(_)) => Err(ctx.error(
            &path.key("radius"),
            "give `size` (a rectangle) or `radius` (a disc), not both",
        )),
        (None, None) => Err(ctx.error(
            &path.key("size"),
            "missing: an area light needs `size = [width, height]` (a rectangle) or `radius` (a disc)",
        )),
    }
}

/// An area light's `samples` when absent: 4 × 4 points.
pub const AREA_SAMPLES: u32 = 4;

/// An area light's samples' `shadow_map_size` when absent: 256² each, as `n²` maps
/// share what one light's 1024² would take (16 × 256² = 1024²).
pub const AREA_MAP_SIZE: u32 = 256;

fn spot(ctx: &Ctx, path: &KeyPath, f: &LightFile, intensity: Rgb) -> Checked<Light> {
    let position = position(ctx, path, f)?;
    let axis = axis(ctx, path, f, position, "a spot light")?;
    let exponent = ctx.non_negative(&path.key("exponent"), f.exponent.unwrap_or(0.0))?;
    let cos_cone = match f.cone {
        Some(delta) => {
            let key = path.key("cone");
            let ok = |v: f32| v > 0.0 && v <= 180.0;
            Some(ctx.within(&key, delta, "(0, 180] degrees", ok)?.to_radians().cos())
        }
        None => None,
    };
    let flaps = match &f.flaps {
        Some(flaps) => Some(self::flaps(ctx, &path.key("flaps"), flaps)?),
        None => None,
    };
    let warn = WarnSpot { frame: LightFrame::new(axis), exponent, cos_cone, flaps };
    Ok(Light::spot(position, intensity, attenuation(ctx, path, f)?, warn))
}

/// The unit axis from `direction`, or from `position` toward `target`: a spot's axis, an
/// area light's normal (`what` names the light in the message).
fn axis(ctx: &Ctx, path: &KeyPath, f: &LightFile, position: Vec3, what: &str) -> Checked<Vec3> {
    Ok(match (f.direction, f.target) {
        (Some(_), Some(_)) => {
            return Err(ctx.error(&path.key("target"), "give `direction` or `target`, not both"))
        }
        (Some(d), None) => ctx.direction(&path.key("direction"), d)?,
        (None, Some(t)) => {
            let key = path.key("target");
            let to_target = ctx.vec3(&key, t)? - position;
            let message = "must differ from the light's position";
            to_target.try_normalize().ok_or_else(|| ctx.error(&key, message))?
        }
        (None, None) => {
            let message = format!("missing: {what} needs `direction` (or `target`)");
            return Err(ctx.error(&path.key("direction"), message));
        }
    })
}

fn flaps(ctx: &Ctx, path: &KeyPath, f: &FlapsFile) -> Checked<Flaps> {
    let range = |axis: &str, r: Option<[f32; 2]>| -> Checked<Option<Range>> {
        let Some([min, max]) = r else { return Ok(None) };
        let key = path.key(axis);
        ctx.finite(&key, min)?;
        ctx.finite(&key, max)?;
        if min >= max {
            return Err(ctx.error(&key, format!("needs min < max, got [{min}, {max}]")));
        }
        Ok(Some(Range { min, max }))
    };
    Ok(Flaps { x: range("x", f.x)?, y: range("y", f.y)?, z: range("z", f.z)? })
}

fn position(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<Vec3> {
    let position = required(ctx, path, "position", f.position)?;
    ctx.vec3(&path.key("position"), position)
}

/// `f(d) = min(1, 1/(a0 + a1 d + a2 d²))`: coefficients `≥ 0`, not all zero.
fn attenuation(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<Attenuation> {
    let clamp = f.attenuation_clamp.unwrap_or(true);
    let Some([a0, a1, a2]) = f.attenuation else {
        return Ok(Attenuation { clamp, ..Attenuation::NONE });
    };
    let key = path.key("attenuation");
    let shown = format!("[{a0}, {a1}, {a2}]");
    if ![a0, a1, a2].iter().all(|a| a.is_finite() && *a >= 0.0) {
        return Err(ctx.error(&key, format!("must be finite and not negative, got {shown}")));
    }
    if a0 + a1 + a2 <= 0.0 {
        return Err(ctx.error(&key, format!("must not be all zero (f(d) = 1/0), got {shown}")));
    }
    Ok(Attenuation { a0, a1, a2, clamp })
}

fn required(ctx: &Ctx, path: &KeyPath, key: &str, v: Option<[f32; 3]>) -> Checked<[f32; 3]> {
    v.ok_or_else(|| ctx.error(&path.key(key), "required key is missing"))
}

/// Keys that belong to another kind of light are errors, not silently ignored.
fn reject_foreign_keys(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<()> {
    let at_infinity = "a directional light lies at infinity: no position, no attenuation";
    let inverse_square = "an area light falls off by the inverse square law of its samples";
    let foreign = match f.kind {
        LightKind::Spot => vec![],
        LightKind::Point => {
            vec![("direction", f.direction.is_some(), "a point light has no direction")]
        }
        LightKind::Directional => vec![
            ("position", f.position.is_some(), at_infinity),
            ("attenuation", f.attenuation.is_some(), at_infinity),
            ("attenuation_clamp", f.attenuation_clamp.is_some(), at_infinity),
        ],
        LightKind::Area => vec![
            ("attenuation", f.attenuation.is_some(), inverse_square),
            ("attenuation_clamp", f.attenuation_clamp.is_some(), inverse_square),
        ],
    };
    let spot_only = "only a spot light (type = \"spot\") has this key";
    let aimed = "only a spot or area light has this key";
    let area_only = "only an area light (type = \"area\") has this key";
    let spot_keys = [
        ("exponent", f.exponent.is_some(), spot_only),
        ("cone", f.cone.is_some(), spot_only),
        ("flaps", f.flaps.is_some(), spot_only),
    ];
    let target = [("target", f.target.is_some(), aimed)];
    let area_keys = [
        ("size", f.size.is_some(), area_only),
        ("radius", f.radius.is_some(), area_only),
        ("samples", f.samples.is_some(), area_only),
    ];
    let (spot, area) = (f.kind == LightKind::Spot, f.kind == LightKind::Area);
    let mut checks: Vec<(&str, bool, &str)> = foreign;
    if !spot {
        checks.extend(spot_keys);
    }
    if !spot && !area {
        checks.extend(target);
    }
    if !area {
        checks.extend(area_keys);
    }
    match checks.iter().find(|(_, given, _)| *given) {
        Some((key, _, why)) => Err(ctx.error(&path.key(key), *why)),
        None => Ok(()),
    }
}

/// The shadow settings; an area light's samples' maps are [`AREA_MAP_SIZE`]² unless
/// `shadow_map_size` says otherwise.
fn shadow(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<ShadowSettings> {
    let d = ShadowSettings::default();
    let map_size = if f.kind == LightKind::Area { AREA_MAP_SIZE } else { d.map_size };
    let s = ShadowSettings {
        enabled: f.shadows.unwrap_or(d.enabled),
        map_size: f.shadow_map_size.unwrap_or(map_size),
        bias: f.shadow_bias.unwrap_or(d.bias),
        slope_bias: f.shadow_slope_bias.unwrap_or(d.slope_bias),
        pcf: f.pcf.unwrap_or(d.pcf),
    };
    s.check().map_err(|e| ctx.error(&path.key(e.key), e.message))?;
    Ok(s)
}
