//! `[materials.NAME]`: the reflection coefficients in the lecture's colour forms, the
//! transparency and ray-tracing properties, and the spectra.

use super::{choice, int, real, Key, Kind, Value, COLOUR, NON_NEGATIVE, POSITIVE, UNIT_COLOUR};
use crate::scene::materials::{DEFAULT_NS, MAX_ILLUM};

const fn material(name: &'static str, kind: Kind, default: Value, doc: &'static str) -> Key {
    Key::new("materials", name, kind, default, doc)
}

/// `[materials.NAME]`.
pub(super) const MATERIALS: &[Key] = &[
    material(
        "ka",
        COLOUR,
        Value::Depends,
        "ambient reflection coefficient; kd when absent (the lecture's k_d I_a)",
    )
    .symbol("k_a"),
    // 0.8 is `materials::DEFAULT_KD` (an f32, whose f64 would print as 0.800000011920929).
    material("kd", COLOUR, Value::Number(0.8), "diffuse reflection coefficient").symbol("k_d"),
    material("ks", COLOUR, Value::Number(0.0), "specular reflection coefficient").symbol("k_s"),
    material(
        "colour",
        COLOUR,
        Value::Vector(&[1.0, 1.0, 1.0]),
        "form 2: the diffuse (and ambient) surface colour; ka, kd, ks are then numbers",
    )
    .symbol("S_d"),
    material(
        "specular_colour",
        COLOUR,
        Value::Vector(&[1.0, 1.0, 1.0]),
        "form 2: the specular colour",
    )
    .symbol("S_s"),
    material(
        "ns",
        NON_NEGATIVE,
        Value::Number(DEFAULT_NS),
        "specular-reflection parameter: the exponent of cos^n_s φ",
    )
    .symbol("n_s"),
    material(
        "illum",
        int(0..=MAX_ILLUM),
        Value::Absent,
        "the MTL illumination model: 0 unlit k_d, 1 ambient + diffuse, 2 and up + specular",
    ),
    material(
        "kt",
        real(Some((0.0, false)), Some((1.0, false))),
        Value::Number(0.0),
        "transparency coefficient: I = (1 − k_t) I_refl + k_t I_trans",
    )
    .symbol("k_t"),
    material("eta", POSITIVE, Value::Number(1.0), "index of refraction (Snell's law)").symbol("η"),
    material(
        "kr",
        UNIT_COLOUR,
        Value::Number(0.0),
        "mirror reflectivity: adds k_r w(θ) I(R), traced by the ray tracer, from an environment map in the rasterizer",
    )
    .symbol("k_r"),
    material(
        "tf",
        UNIT_COLOUR,
        Value::Vector(&[1.0, 1.0, 1.0]),
        "transmission filter (MTL Tf) applied to transmitted light",
    ),
    material("emission", COLOUR, Value::Number(0.0), "light the surface emits (MTL Ke), unlit")
        .unit("intensity"),
    material("fresnel", Kind::Bool, Value::Bool(false), "scale kr by the Fresnel reflectance w(θ)")
        .symbol("w(θ)"),
    material(
        "specular_fresnel",
        choice(&["off", "dielectric", "gold", "silver", "copper", "aluminium"]),
        Value::Text("off"),
        "weight ks by w(θ)/w(0): of eta (dielectric, eta ≠ 1) or of a metal; θ from L·H (N·L for V·R)",
    )
    .symbol("w(θ)/w(0)"),
    material(
        "roughness",
        // `Material::MAX_ROUGHNESS` is π/2 radians; the file gives degrees.
        real(Some((0.0, false)), Some((90.0, true))),
        Value::Number(0.0),
        "frosted glass: the half-angle of the cone refracted rays spread over",
    )
    .unit("degrees"),
    material(
        "spectrum",
        Kind::Table,
        Value::Text("equal-energy"),
        "spectral scenes only: the diffuse reflectance, replacing colour",
    )
    .symbol("S_dλ"),
    material(
        "specular_spectrum",
        Kind::Table,
        Value::Text("equal-energy"),
        "spectral scenes only: the specular reflectance, replacing specular_colour",
    )
    .symbol("S_sλ"),
];
