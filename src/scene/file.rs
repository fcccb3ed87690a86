//! The scene file as written: every section and key, deserialised by serde from TOML or
//! JSON before any validation. Unknown keys are rejected, so a typo is an error.
//! Absent keys are `None`; their defaults live in the validation (`build` and friends)
//! and in `docs/scene-format.md`.

use super::{BackFaces, Interpolation, Renderer, Shading, TraceSettings};
use crate::lighting::fresnel::{ALUMINIUM, COPPER, GOLD, SILVER};
use crate::lighting::{SpecularForm, SpecularFresnel};
use crate::mesh::NormalMode;
use crate::spectral::SpectrumSpec;
use serde::de::{self, Deserialize, Deserializer, SeqAccess, Visitor};
use serde::Deserialize as DeriveDeserialize;
use std::collections::BTreeMap;
use std::fmt;

/// A colour or intensity: three channels, or one number for all three (grey).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Triple {
    /// One value for R, G and B.
    Scalar(f32),
    /// `[R, G, B]`.
    Vector([f32; 3]),
}

impl Triple {
    /// The three channels.
    pub fn channels(self) -> [f32; 3] {
        match self {
            Triple::Scalar(v) => [v; 3],
            Triple::Vector(v) => v,
        }
    }
}

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(TripleVisitor)
    }
}

struct TripleVisitor;

impl<'de> Visitor<'de> for TripleVisitor {
    type Value = Triple;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number or an array of 3 numbers")
    }
    fn visit_f64<E>(self, v: f64) -> Result<Triple, E> {
        Ok(Triple::Scalar(v as f32))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Triple, E> {
        Ok(Triple::Scalar(v as f32))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Triple, E> {
        Ok(Triple::Scalar(v as f32))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Triple, A::Error> {
        let mut v = [0.0; 3];
        for (i, c) in v.iter_mut().enumerate() {
            *c = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(Triple::Vector(v))
    }
}

/// A vector key (`[x, y, z]`, a flap's `[min, max]`): exactly `N` numbers. serde's own
/// arrays read the first `N` elements and, from TOML, ignore the rest
/// (`eye = [0, 1, 4, "junk"]` was accepted); JSON refused them. Now both refuse.
fn exactly<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Option<[f32; N]>, D::Error> {
    d.deserialize_seq(ExactVisitor::<N>).map(Some)
}

struct ExactVisitor<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for ExactVisitor<N> {
    type Value = [f32; N];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of {N} numbers")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f32; N], A::Error> {
        let mut v = [0.0; N];
        for (i, c) in v.iter_mut().enumerate() {
            *c = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        let mut extra = 0;
        while seq.next_element::<de::IgnoredAny>()?.is_some() {
            extra += 1;
        }
        if extra > 0 {
            return Err(de::Error::invalid_length(N + extra, &self));
        }
        Ok(v)
    }
}

/// The whole file.
#[derive(DeriveDeserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    #[serde(default)]
    pub image: ImageFile,
    #[serde(default)]
    pub camera: CameraFile,
    #[serde(default)]
    pub render: RenderFile,
    #[serde(default)]
    pub ambient: AmbientFile,
    #[serde(default)]
    pub lights: Vec<LightFile>,
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialFile>,
    #[serde(default)]
    pub objects: Vec<ObjectFile>,
    #[serde(default)]
    pub trace: TraceSettings,
    #[serde(default)]
    pub display: crate::display::DisplaySpec,
    pub spectral: Option<SpectralFile>,
}

/// `[spectral]`: the wavelength grid and the ambient spectrum; its presence makes the
/// scene spectral (the lecture's third colour form).
#[derive(DeriveDeserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpectralFile {
    pub samples: Option<u32>,
    pub ambient: Option<SpectrumSpec>,
}

/// `[image]`.
#[derive(DeriveDeserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct ImageFile {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub background: Option<Triple>,
}

/// `[camera]`.
#[derive(DeriveDeserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraFile {
    #[serde(default, deserialize_with = "exactly")]
    pub eye: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "exactly")]
    pub target: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "exactly")]
    pub up: Option<[f32; 3]>,
    pub fov_y: Option<f32>,
    pub near: Option<f32>,
    pub far: Option<f32>,
}

/// `[render]`.
#[derive(DeriveDeserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RenderFile {
    pub shading: Option<Shading>,
    pub specular: Option<SpecularForm>,
    pub interpolation: Option<Interpolation>,
    pub back_faces: Option<BackFaces>,
    pub fast_phong_max_angle: Option<f32>,
    pub renderer: Option<Renderer>,
    pub env_map_size: Option<u32>,
}

/// `[ambient]`.
#[derive(DeriveDeserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct AmbientFile {
    pub intensity: Option<Triple>,
}

/// A light's `type`.
#[derive(DeriveDeserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum LightKind {
    Point,
    Directional,
    Spot,
    Area,
}

/// One `[[lights]]` entry; which keys a kind allows is checked in `lights`.
#[derive(DeriveDeserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightFile {
    #[serde(rename = "type")]
    pub kind: LightKind,
    #[serde(default, deserialize_with = "exactly")]
    pub position: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "exactly")]
    pub direction: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "exactly")]
    pub target: Option<[f32; 3]>,
    pub intensity: Option<Triple>,
    #[serde(default, deserialize_with = "exactly")]
    pub attenuation: Option<[f32; 3]>,
    pub attenuation_clamp: Option<bool>,
    pub exponent: Option<f32>,
    pub cone: Option<f32>,
    pub flaps: Option<FlapsFile>,
    #[serde(default, deserialize_with = "exactly")]
    pub size: Option<[f32; 2]>,
    pub radius: Option<f32>,
    pub samples: Option<u32>,
    pub shadows: Option<bool>,
    pub shadow_map_size: Option<u32>,
    pub shadow_bias: Option<f32>,
    pub shadow_slope_bias: Option<f32>,
    pub pcf: Option<u32>,
    pub spectrum: Option<SpectrumSpec>,
}

/// `flaps = { x = [min, max], y = [..], z = [..] }`.
#[derive(DeriveDeserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct FlapsFile {
    #[serde(default, deserialize_with = "exactly")]
    pub x: Option<[f32; 2]>,
    #[serde(default, deserialize_with = "exactly")]
    pub y: Option<[f32; 2]>,
    #[serde(default, deserialize_with = "exactly")]
    pub z: Option<[f32; 2]>,
}

/// One `[materials.NAME]` table.
#[derive(DeriveDeserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialFile {
    pub ka: Option<Triple>,
    pub kd: Option<Triple>,
    pub ks: Option<Triple>,
    #[serde(alias = "color")]
    pub colour: Option<Triple>,
    #[serde(alias = "specular_color")]
    pub specular_colour: Option<Triple>,
    pub ns: Option<f32>,
    pub illum: Option<u32>,
    pub kt: Option<f32>,
    pub eta: Option<f32>,
    pub kr: Option<Triple>,
    pub tf: Option<Triple>,
    pub emission: Option<Triple>,
    pub fresnel: Option<bool>,
    pub specular_fresnel: Option<FresnelChoice>,
    pub roughness: Option<f32>,
    pub spectrum: Option<SpectrumSpec>,
    pub specular_spectrum: Option<SpectrumSpec>,
}

/// `specular_fresnel` (and `--specular-fresnel`): off, the material's own `η`, or a metal
/// of [`crate::lighting::fresnel::METALS`].
#[derive(DeriveDeserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum FresnelChoice {
    /// `k_s` constant (`w(θ)` taken constant).
    Off,
    /// `k_s w(θ)/w(0)`, `w` of a dielectric of the material's `eta` (≠ 1).
    Dielectric,
    /// `w` of gold.
    Gold,
    /// `w` of silver.
    Silver,
    /// `w` of copper.
    Copper,
    /// `w` of aluminium.
    Aluminium,
}

impl FresnelChoice {
    /// The material's setting for this choice.
    pub fn specular_fresnel(self) -> SpecularFresnel {
        match self {
            FresnelChoice::Off => SpecularFresnel::Off,
            FresnelChoice::Dielectric => SpecularFresnel::Dielectric,
            FresnelChoice::Gold => SpecularFresnel::Conductor(GOLD),
            FresnelChoice::Silver => SpecularFresnel::Conductor(SILVER),
            FresnelChoice::Copper => SpecularFresnel::Conductor(COPPER),
            FresnelChoice::Aluminium => SpecularFresnel::Conductor(ALUMINIUM),
        }
    }
}

/// A procedural primitive's name.
#[derive(DeriveDeserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum PrimitiveKind {
    Sphere,
    Icosphere,
    Cube,
    Plane,
    Cylinder,
    Torus,
    Teapot,
}

/// One `[[objects]]` entry.
#[derive(DeriveDeserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObjectFile {
    pub name: Option<String>,
    pub mesh: Option<String>,
    pub primitive: Option<PrimitiveKind>,
    pub segments: Option<u32>,
    pub rings: Option<u32>,
    pub sides: Option<u32>,
    pub subdivisions: Option<u32>,
    pub capped: Option<bool>,
    pub major: Option<f32>,
    pub minor: Option<f32>,
    pub level: Option<u32>,
    pub material: Option<String>,
    #[serde(default, deserialize_with = "exactly")]
    pub translate: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "exactly")]
    pub rotate: Option<[f32; 3]>,
    pub scale: Option<Triple>,
    pub normals: Option<NormalMode>,
    pub weld: Option<bool>,
    pub shading: Option<Shading>,
    pub back_faces: Option<BackFaces>,
    pub cast_shadows: Option<bool>,
    pub receive_shadows: Option<bool>,
}
