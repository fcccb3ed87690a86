//! `[materials.NAME]`: the reflection coefficients in either of the lecture's colour
//! forms, plus the transparency and ray-tracing properties.

use super::check::{show_triple, Checked, Ctx};
use super::error::KeyPath;
use super::file::{MaterialFile, Triple};
use crate::lighting::colour::SurfaceColour;
use crate::lighting::{Material, ReflectionModel, Rgb};
use std::collections::BTreeMap;

/// `k_d` when none is given.
const DEFAULT_KD: f32 = 0.8;
/// `n_s` when none is given.
pub(super) const DEFAULT_NS: f32 = 32.0;
/// The largest MTL `illum` value (the MTL specification defines 0–10).
pub(super) const MAX_ILLUM: u32 = 10;

/// Every named material, in name order.
pub(crate) fn materials(
    ctx: &Ctx,
    path: &KeyPath,
    files: &BTreeMap<String, MaterialFile>,
) -> Checked<Vec<Material>> {
    files.iter().map(|(name, f)| material(ctx, &path.key(name), name, f)).collect()
}

/// One material: the colour form, `n_s`, `illum` and the transmission properties.
pub(crate) fn material(
    ctx: &Ctx,
    path: &KeyPath,
    name: &str,
    f: &MaterialFile,
) -> Checked<Material> {
    let colour = if is_spectral(f) {
        spectral_form(ctx, path, f)?
    } else if f.colour.is_some() || f.specular_colour.is_some() {
        scalar_form(ctx, path, f)?
    } else {
        per_channel_form(ctx, path, f)?
    };
    let n_s = ctx.non_negative(&path.key("ns"), f.ns.unwrap_or(DEFAULT_NS))?;
    let mut m = Material::new(name, colour, n_s);
    if let Some(illum) = f.illum {
        ctx.int_within(&path.key("illum"), illum, 0..=MAX_ILLUM)?;
        m.model = match illum {
            0 => ReflectionModel::Constant,
            1 => ReflectionModel::AmbientDiffuse,
            _ => ReflectionModel::Full,
        };
        m.illum = Some(illum as u8);
    }
    transmission(ctx, path, f, &mut m)?;
    m.check().map_err(|e| ctx.error(&path.key(e.key), e.message))?;
    Ok(m)
}

/// Form 1: coefficient vectors `(k_aR, k_aG, k_aB)`, …; `k_a` defaults to `k_d` (the
/// lecture's ambient term `k_d I_a`), `k_s` to 0.
fn per_channel_form(ctx: &Ctx, path: &KeyPath, f: &MaterialFile) -> Checked<SurfaceColour> {
    let k_d = ctx.rgb(&path.key("kd"), f.kd.unwrap_or(Triple::Scalar(DEFAULT_KD)))?;
    let k_a = match f.ka {
        Some(t) => ctx.rgb(&path.key("ka"), t)?,
        None => k_d,
    };
    let k_s = ctx.rgb(&path.key("ks"), f.ks.unwrap_or(Triple::Scalar(0.0)))?;
    Ok(SurfaceColour::PerChannel { k_a, k_d, k_s })
}

/// Form 2: scalar `k_a`, `k_d`, `k_s` with the colours `S_d` (`colour`) and `S_s`
/// (`specular_colour`), both white by default; `k_a` defaults to `k_d`.
fn scalar_form(ctx: &Ctx, path: &KeyPath, f: &MaterialFile) -> Checked<SurfaceColour> {
    let (k_a, k_d, k_s) = scalar_ks(ctx, path, f)?;
    let s_d = ctx.rgb(&path.key("colour"), f.colour.unwrap_or(Triple::Scalar(1.0)))?;
    let key = path.key("specular_colour");
    let s_s = ctx.rgb(&key, f.specular_colour.unwrap_or(Triple::Scalar(1.0)))?;
    Ok(SurfaceColour::Scalar { k_a, k_d, k_s, s_d, s_s })
}

/// Whether the material gives its colours as spectra (the third form).
pub(crate) fn is_spectral(f: &MaterialFile) -> bool {
    f.spectrum.is_some() || f.specular_spectrum.is_some()
}

/// Form 3: scalar `k_a`, `k_d`, `k_s` with the spectra `S_dλ`, `S_sλ`. The colours here
/// are placeholders: `scene::spectral` samples the spectra and sets the RGB stand-ins.
fn spectral_form(ctx: &Ctx, path: &KeyPath, f: &MaterialFile) -> Checked<SurfaceColour> {
    let rgb_keys =
        [("colour", f.colour.is_some()), ("specular_colour", f.specular_colour.is_some())];
    if let Some((key, _)) = rgb_keys.iter().find(|(_, given)| *given) {
        let message = "give a surface colour as `colour`/`specular_colour` (RGB) or as \
                       `spectrum`/`specular_spectrum` (spectral), not both";
        return Err(ctx.error(&path.key(key), message));
    }
    let (k_a, k_d, k_s) = scalar_ks(ctx, path, f)?;
    Ok(SurfaceColour::Scalar { k_a, k_d, k_s, s_d: Rgb::ONE, s_s: Rgb::ONE })
}

/// The scalar reflectivities `(k_a, k_d, k_s)` of forms 2 and 3; `k_a` defaults to `k_d`.
pub(crate) fn scalar_ks(ctx: &Ctx, path: &KeyPath, f: &MaterialFile) -> Checked<(f32, f32, f32)> {
    let k_d = scalar(ctx, &path.key("kd"), f.kd, DEFAULT_KD)?;
    let k_a = scalar(ctx, &path.key("ka"), f.ka, k_d)?;
    let k_s = scalar(ctx, &path.key("ks"), f.ks, 0.0)?;
    Ok((k_a, k_d, k_s))
}

/// A reflectivity of form 2 or 3, which must be a single number.
fn scalar(ctx: &Ctx, path: &KeyPath, t: Option<Triple>, default: f32) -> Checked<f32> {
    match t {
        None => Ok(default),
        Some(Triple::Scalar(k)) => ctx.non_negative(path, k),
        Some(v) => {
            let message = format!(
                "with `colour` or `specular_colour` (the second colour form) or `spectrum` \
                 or `specular_spectrum` (the spectral form) the k's are single numbers, \
                 got {}; without them, give per-channel vectors",
                show_triple(v)
            );
            Err(ctx.error(path, message))
        }
    }
}

/// `k_t`, `η`, `k_r`, `Tf`, emission, Fresnel (mirror and highlight) and roughness (given in degrees).
fn transmission(ctx: &Ctx, path: &KeyPath, f: &MaterialFile, m: &mut Material) -> Checked<()> {
    // Ranges (`k_t` in [0, 1], `η` > 0, ...) are `Material::check`'s, after this.
    m.k_t = f.kt.unwrap_or(m.k_t);
    m.eta = f.eta.unwrap_or(m.eta);
    let rgb = |key: &str, t: Option<Triple>, default: Rgb| match t {
        Some(t) => ctx.rgb(&path.key(key), t),
        None => Ok(default),
    };
    m.k_r = rgb("kr", f.kr, m.k_r)?;
    m.t_f = rgb("tf", f.tf, m.t_f)?;
    m.emission = rgb("emission", f.emission, m.emission)?;
    m.fresnel = f.fresnel.unwrap_or(m.fresnel);
    if let Some(choice) = f.specular_fresnel {
        m.specular_fresnel = choice.specular_fresnel(); // `η ≠ 1` is `Material::check`'s
    }
    if let Some(degrees) = f.roughness {
        let key = path.key("roughness");
        let ok = |v: f32| (0.0..90.0).contains(&v);
        m.roughness = ctx.within(&key, degrees, "[0, 90) degrees", ok)?.to_radians();
    }
    Ok(())
}
