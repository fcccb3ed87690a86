//! `[[lights]]`: point, directional, Warn spot and area lights, with their shadow settings.

use super::{choice, int, real, Key, Kind, Value, COLOUR, NON_NEGATIVE, POSITIVE, VEC3};
use crate::lighting::area::AreaLight;
use crate::lighting::ShadowSettings;

const POSITIONED: &[&str] = &["point", "spot", "area"];
const ATTENUATED: &[&str] = &["point", "spot"];
const AIMED: &[&str] = &["directional", "spot", "area"];
const FACING: &[&str] = &["spot", "area"];
const SPOT: &[&str] = &["spot"];
const AREA: &[&str] = &["area"];

/// The code's own shadow defaults.
const SHADOW: ShadowSettings = ShadowSettings::DEFAULT;

const fn light(name: &'static str, kind: Kind, default: Value, doc: &'static str) -> Key {
    Key::new("lights", name, kind, default, doc)
}

/// `[[lights]]`.
pub(super) const LIGHTS: &[Key] = &[
    light(
        "type",
        choice(&["point", "directional", "spot", "area"]),
        Value::Required,
        "the kind of source",
    ),
    light("position", VEC3, Value::Required, "where the light is (an area light's centre)")
        .unit("world")
        .applies(POSITIONED),
    light(
        "direction",
        VEC3,
        Value::Required,
        "directional: the way the light travels; spot: the axis; area: the normal, the way it faces (or give target)",
    )
    .unit("direction")
    .applies(AIMED),
    light("target", VEC3, Value::Absent, "instead of direction: the axis points to it")
        .unit("world")
        .applies(FACING),
    light(
        "intensity",
        COLOUR,
        Value::Number(1.0),
        "the source intensity (a spot's, on its axis; an area light's total power Φ)",
    )
        .symbol("I_l")
        .unit("intensity"),
    light(
        "attenuation",
        // Each ≥ 0; that they are not all 0 is a condition on the three together.
        Kind::Vector { len: 3, min: Some(0.0), max: None },
        Value::Vector(&[1.0, 0.0, 0.0]),
        "f(d) = min(1, 1/(a₀ + a₁ d + a₂ d²)), d the distance to the light",
    )
    .symbol("a₀ a₁ a₂")
    .applies(ATTENUATED),
    light(
        "attenuation_clamp",
        Kind::Bool,
        Value::Bool(true),
        "false drops the min(1, ·) (OpenGL's form)",
    )
    .symbol("min(1, ·)")
    .applies(ATTENUATED),
    light(
        "exponent",
        NON_NEGATIVE,
        Value::Number(0.0),
        "Warn's exponent: the intensity toward a point is I_l cos^p γ (none behind the light, γ ≥ 90°, whatever p)",
    )
    .symbol("p")
    .applies(SPOT),
    light(
        "cone",
        real(Some((0.0, true)), Some((180.0, false))),
        Value::Absent,
        "the cone's half-angle: no light where γ > δ",
    )
    .symbol("δ")
    .unit("degrees")
    .applies(SPOT),
    light(
        "flaps",
        Kind::Table,
        Value::Absent,
        "Warn's flaps { x = [min, max], y = .., z = .. } in the light's frame",
    )
    .unit("world")
    .applies(SPOT),
    light(
        "size",
        // Each > 0, which a vector's bounds cannot say; the validator checks it.
        Kind::Vector { len: 2, min: None, max: None },
        Value::Required,
        "a rectangle's [width, height] along the light's frame x and y (or give radius)",
    )
    .unit("world")
    .applies(AREA),
    light("radius", POSITIVE, Value::Required, "a disc's radius (instead of size)")
        .unit("world")
        .applies(AREA),
    light(
        "samples",
        int(AreaLight::SAMPLES),
        Value::Number(4.0),
        "n: the light is sampled by n × n stratified points, each a point light with its own shadow",
    )
    .symbol("n")
    .applies(AREA),
    light("shadows", Kind::Bool, Value::Bool(SHADOW.enabled), "whether the light casts shadows"),
    light(
        "shadow_map_size",
        int(ShadowSettings::MAP_SIZES),
        Value::Number(SHADOW.map_size as f32),
        "the depth map's width and height",
    )
    .unit("texels"),
    light("shadow_bias", NON_NEGATIVE, Value::Number(SHADOW.bias), "constant depth bias")
        .unit("depth"),
    light(
        "shadow_slope_bias",
        NON_NEGATIVE,
        Value::Number(SHADOW.slope_bias),
        "slope-scaled depth bias",
    ),
    light(
        "pcf",
        int(ShadowSettings::PCF),
        Value::Number(SHADOW.pcf as f32),
        "percentage-closer filtering radius: a (2·pcf + 1)² kernel",
    )
    .unit("texels"),
    light(
        "spectrum",
        Kind::Table,
        Value::Text("D65"),
        "spectral scenes only: the light's spectrum; intensity is then its luminance",
    )
    .symbol("I_lλ"),
];
