//! `[[lights]]`: point, directional and Warn spot lights, with their shadow settings.

use super::check::{Checked, Ctx};
use super::error::KeyPath;
use super::file::{FlapsFile, LightFile, LightKind, Triple};
use crate::lighting::attenuation::Attenuation;
use crate::lighting::spot::{Flaps, LightFrame, Range, WarnSpot};
use crate::lighting::{Light, Rgb, ShadowSettings};
use glam::Vec3;

/// Every light, with its shadow settings.
pub(crate) fn lights(ctx: &Ctx, path: &KeyPath, files: &[LightFile]) -> Checked<Vec<Light>> {
    let lights = files.iter().enumerate().map(|(i, f)| {
        let path = path.index(i);
        Ok(light(ctx, &path, f)?.with_shadow(shadow(ctx, &path, f)?))
    });
    lights.collect()
}

fn light(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<Light> {
    reject_foreign_keys(ctx, path, f)?;
    let intensity = ctx.rgb(&path.key("intensity"), f.intensity.unwrap_or(Triple::Scalar(1.0)))?;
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
        LightKind::Spot => spot(ctx, path, f, intensity)?,
    })
}

fn spot(ctx: &Ctx, path: &KeyPath, f: &LightFile, intensity: Rgb) -> Checked<Light> {
    let position = position(ctx, path, f)?;
    let axis = match (f.direction, f.target) {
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
            let message = "missing: a spot light needs `direction` (or `target`)";
            return Err(ctx.error(&path.key("direction"), message));
        }
    };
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
    };
    let spot_only = "only a spot light (type = \"spot\") has this key";
    let spot_keys = [
        ("target", f.target.is_some(), spot_only),
        ("exponent", f.exponent.is_some(), spot_only),
        ("cone", f.cone.is_some(), spot_only),
        ("flaps", f.flaps.is_some(), spot_only),
    ];
    let spot_keys = if f.kind == LightKind::Spot { &[][..] } else { &spot_keys[..] };
    match foreign.iter().chain(spot_keys).find(|(_, given, _)| *given) {
        Some((key, _, why)) => Err(ctx.error(&path.key(key), *why)),
        None => Ok(()),
    }
}

fn shadow(ctx: &Ctx, path: &KeyPath, f: &LightFile) -> Checked<ShadowSettings> {
    let d = ShadowSettings::default();
    let s = ShadowSettings {
        enabled: f.shadows.unwrap_or(d.enabled),
        map_size: f.shadow_map_size.unwrap_or(d.map_size),
        bias: f.shadow_bias.unwrap_or(d.bias),
        slope_bias: f.shadow_slope_bias.unwrap_or(d.slope_bias),
        pcf: f.pcf.unwrap_or(d.pcf),
    };
    s.check().map_err(|e| ctx.error(&path.key(e.key), e.message))?;
    Ok(s)
}
