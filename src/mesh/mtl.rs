//! MTL materials mapped onto the illumination model's [`Material`].
//!
//! The file is read here, not by `tobj`: tobj 4.0.5 panics on a colour with fewer than
//! three numbers (`Kd 0.5`, which the MTL specification allows), leaves `Tr`, `Tf` as
//! unparsed strings, and keeps no line numbers for error messages. `tobj` still resolves
//! `usemtl` names (see [`super::obj`]).
//!
//! Keys read (others, such as texture maps, are ignored with a warning, once per key),
//! with the defaults of tinyobjloader where a key is absent:
//!
//! | key | meaning | maps to | default | valid |
//! |---|---|---|---|---|
//! | `Ka`, `Kd`, `Ks` | `r [g b]` | `k_a`, `k_d`, `k_s` per channel | 0 | ≥ 0 |
//! | `Ns` | specular exponent | `n_s` | 1 | ≥ 0 |
//! | `Ni` | index of refraction | `η` | 1 | > 0 |
//! | `d` | dissolve (opacity) | `k_t = 1 − d` | 1 | [0, 1] |
//! | `Tr` | transparency | `k_t = Tr` | 0 | [0, 1] |
//! | `Tf` | transmission filter | `t_f` | 1 | ≥ 0 |
//! | `Ke` | emission | `emission` | 0 | ≥ 0 |
//! | `illum` | model 0–10 | see below | 2 | 0–10 |
//!
//! `illum` (kept as given in [`Material::illum`]):
//!
//! - 0: [`ReflectionModel::Constant`] (the colour `k_d`, unlit); 1:
//!   [`ReflectionModel::AmbientDiffuse`]; 2 and above (or absent): [`ReflectionModel::Full`];
//! - 3 reflection, 4 glass, 5 Fresnel mirror, 6 refraction, 7 refraction with Fresnel,
//!   8 reflection and 9 glass without ray tracing: mirror reflectivity `k_r = Ks`;
//!   5 and 7 also set `fresnel` (`k_r` scaled by the Fresnel reflectance `w(θ)`);
//!   10 (shadow matte) is kept in `illum` only.
//!
//! Transparency: `k_t = 1 − d` if `d` is given, else `Tr` if given; with neither,
//! `k_t = 1` for the refraction models 6 and 7 (whose transmitted term `T_f I_t` the
//! specification does not weight by `d`; the filter `Tf` then sets how much passes) and 0
//! (opaque) otherwise. The factor `(1 − Ks)` of that term is left to the ray tracer.
//!
//! **`d` wins over `Tr`** when a material gives both, in either order: `d` is the key of
//! the MTL specification, `Tr` a non-standard inverse of it that exporters add beside
//! `d`, often inconsistently. This is tinyobjloader's rule since its issue 43 (whose test
//! file, with `d 0.75` and `Tr 0.5` in both orders, loads as `k_t = 0.25` twice).

use super::error::MeshError;
use crate::lighting::colour::SurfaceColour;
use crate::lighting::{Material, ReflectionModel, Rgb};
use std::path::Path;

/// The keys of one `newmtl` block as given.
#[derive(Clone, Debug, Default)]
struct Entry {
    name: String,
    k_a: Option<Rgb>,
    k_d: Option<Rgb>,
    k_s: Option<Rgb>,
    emission: Option<Rgb>,
    t_f: Option<Rgb>,
    n_s: Option<f32>,
    eta: Option<f32>,
    dissolve: Option<f32>,
    transparency: Option<f32>,
    illum: Option<u8>,
}

/// Parses an MTL file's text into materials, in file order. The error names `file`, the
/// line and the key.
pub fn parse(file: &Path, text: &str) -> Result<Vec<Material>, MeshError> {
    parse_with_warnings(file, text).map(|(materials, _)| materials)
}

/// As [`parse`], also returning a warning (`FILE:LINE: …`) for each statement not read
/// (texture maps, `Pr`, …), once per statement, at its first line.
pub fn parse_with_warnings(
    file: &Path,
    text: &str,
) -> Result<(Vec<Material>, Vec<String>), MeshError> {
    let mut ignored: Vec<(usize, &str)> = Vec::new();
    let mut materials = Vec::new();
    let mut current: Option<Entry> = None;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text); // a UTF-8 byte-order mark
    for (index, raw) in text.lines().enumerate() {
        let error =
            |message: String| MeshError { file: file.into(), line: Some(index + 1), message };
        let content = raw.split('#').next().unwrap_or_default();
        let mut words = content.split_whitespace();
        let Some(key) = words.next() else { continue };
        let values: Vec<&str> = words.collect();
        if key == "newmtl" {
            let name = values.join(" ");
            if name.is_empty() {
                return Err(error("newmtl without a material name".into()));
            }
            materials.extend(current.take().map(|e| to_material(&e)));
            current = Some(Entry { name, ..Entry::default() });
            continue;
        }
        if !is_read(key) {
            if !ignored.iter().any(|(_, k)| *k == key) {
                ignored.push((index + 1, key));
            }
            continue;
        }
        let entry = current.as_mut().ok_or_else(|| error(format!("{key} before any newmtl")))?;
        set(entry, key, &values).map_err(|m| error(format!("{key}: {m}")))?;
    }
    materials.extend(current.take().map(|e| to_material(&e)));
    Ok((materials, super::error::ignored_statements(file, "MTL", &ignored)))
}

/// Whether `key` is one this module reads.
fn is_read(key: &str) -> bool {
    matches!(key, "Ka" | "Kd" | "Ks" | "Ke" | "Tf" | "Ns" | "Ni" | "d" | "Tr" | "illum")
}

/// Stores one key's validated value.
fn set(entry: &mut Entry, key: &str, values: &[&str]) -> Result<(), String> {
    match key {
        "Ka" => entry.k_a = Some(colour(values)?),
        "Kd" => entry.k_d = Some(colour(values)?),
        "Ks" => entry.k_s = Some(colour(values)?),
        "Ke" => entry.emission = Some(colour(values)?),
        "Tf" => entry.t_f = Some(colour(values)?),
        "Ns" => entry.n_s = Some(scalar(values, |x| x >= 0.0, "must be ≥ 0")?),
        "Ni" => entry.eta = Some(scalar(values, |x| x > 0.0, "must be > 0")?),
        "Tr" => entry.transparency = Some(scalar(values, unit, "must be in [0, 1]")?),
        "d" => {
            // `d -halo factor`: the halo variant is read as plain `d`.
            let values = if values.first() == Some(&"-halo") { &values[1..] } else { values };
            entry.dissolve = Some(scalar(values, unit, "must be in [0, 1]")?);
        }
        _ => entry.illum = Some(illum(values)?),
    }
    Ok(())
}

fn unit(x: f32) -> bool {
    (0.0..=1.0).contains(&x)
}

/// A finite number.
fn number(word: &str) -> Result<f32, String> {
    match word.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("'{word}' is not finite")),
        Err(_) => Err(format!("'{word}' is not a number")),
    }
}

/// `r [g b]`: one value stands for all three channels; each must be ≥ 0.
fn colour(values: &[&str]) -> Result<Rgb, String> {
    if matches!(values.first(), Some(&"spectral") | Some(&"xyz")) {
        return Err(format!("the '{}' colour form is not supported", values[0]));
    }
    let rgb = match values {
        [r] => Rgb::splat(number(r)?),
        [r, g, b] => Rgb::new(number(r)?, number(g)?, number(b)?),
        _ => return Err(format!("expected 1 or 3 numbers, found {}", values.len())),
    };
    if rgb.min_element() < 0.0 {
        return Err(format!("{rgb} is negative"));
    }
    Ok(rgb)
}

/// The first value (exporters sometimes repeat it, as in `Tr 0 0`), checked by `valid`.
fn scalar(values: &[&str], valid: impl Fn(f32) -> bool, rule: &str) -> Result<f32, String> {
    let word = values.first().ok_or("missing value")?;
    let x = number(word)?;
    if valid(x) {
        Ok(x)
    } else {
        Err(format!("{x} {rule}"))
    }
}

/// An `illum` model number 0–10.
fn illum(values: &[&str]) -> Result<u8, String> {
    match values {
        [n] => {
            n.parse::<u8>().ok().filter(|&n| n <= 10).ok_or(format!("'{n}' is not a model 0–10"))
        }
        _ => Err(format!("expected one model number, found {}", values.len())),
    }
}

/// The material of one `newmtl` block (mapping in the module documentation).
fn to_material(e: &Entry) -> Material {
    let k_a = e.k_a.unwrap_or(Rgb::ZERO);
    let k_d = e.k_d.unwrap_or(Rgb::ZERO);
    let k_s = e.k_s.unwrap_or(Rgb::ZERO);
    let mut m = Material::new(&e.name, SurfaceColour::PerChannel { k_a, k_d, k_s }, 1.0);
    m.n_s = e.n_s.unwrap_or(1.0);
    m.model = match e.illum {
        Some(0) => ReflectionModel::Constant,
        Some(1) => ReflectionModel::AmbientDiffuse,
        _ => ReflectionModel::Full,
    };
    let refracts = matches!(e.illum, Some(6 | 7));
    m.k_r = if matches!(e.illum, Some(3..=9)) { k_s } else { Rgb::ZERO };
    m.fresnel = matches!(e.illum, Some(5 | 7));
    m.k_t = match (e.dissolve, e.transparency) {
        (Some(d), _) => 1.0 - d,
        (None, Some(tr)) => tr,
        (None, None) => f32::from(u8::from(refracts)),
    };
    m.eta = e.eta.unwrap_or(1.0);
    m.t_f = e.t_f.unwrap_or(Rgb::ONE);
    m.emission = e.emission.unwrap_or(Rgb::ZERO);
    m.illum = e.illum;
    m
}
