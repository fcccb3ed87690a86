//! Surface optical properties.

use super::colour::SurfaceColour;
use super::fresnel::{HighlightFresnel, HighlightIndex, MetalIndex};
use super::Rgb;
use crate::range::{unit_channels, within, SettingError};

/// Which terms of the model a surface uses (MTL `illum` 0–2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ReflectionModel {
    /// `illum 0`: a constant colour `k_d` (plus emission `K_e`), no lighting.
    Constant,
    /// `illum 1`: ambient + diffuse.
    AmbientDiffuse,
    /// `illum 2`: ambient + diffuse + specular.
    #[default]
    Full,
}

/// A surface's optical properties: the model's coefficients and, for the transparency
/// and ray-tracing stages, its transmission and refraction properties.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// A name for messages.
    pub name: String,
    /// `k_a` per channel.
    pub k_a: Rgb,
    /// `k_d` per channel.
    pub k_d: Rgb,
    /// `k_s` per channel.
    pub k_s: Rgb,
    /// `n_s`, the specular-reflection parameter (≥ 0).
    pub n_s: f32,
    /// Which terms apply.
    pub model: ReflectionModel,
    /// `k_t`, the transparency coefficient in `[0, 1]` (0: opaque).
    pub k_t: f32,
    /// `η`, the index of refraction (> 0).
    pub eta: f32,
    /// `k_r`, the mirror reflectivity (per channel, 0: none): the weight of `I(R)` in both
    /// renderers ([`super::mirror`]).
    pub k_r: Rgb,
    /// Transmission filter `Tf` applied to transmitted light.
    pub t_f: Rgb,
    /// Emission `Ke`, added unlit.
    pub emission: Rgb,
    /// Whether `k_r` is scaled by the Fresnel reflectance `w(θ)` (MTL illum 5, 7).
    pub fresnel: bool,
    /// Whether the specular coefficient is weighted by `w(θ)/w(0)`, and whose `w`.
    pub specular_fresnel: SpecularFresnel,
    /// Roughness of diffuse refraction (frosted glass): cone half-angle in radians (0: clear).
    pub roughness: f32,
    /// The MTL `illum` value as given, if any (kept for the transparency stages).
    pub illum: Option<u8>,
}

impl Material {
    /// A material from reflection coefficients in either colour form.
    pub fn new(name: &str, colour: SurfaceColour, n_s: f32) -> Self {
        let (k_a, k_d, k_s) = colour.coefficients();
        Material {
            name: name.to_string(),
            k_a,
            k_d,
            k_s,
            n_s,
            model: ReflectionModel::Full,
            k_t: 0.0,
            eta: 1.0,
            k_r: Rgb::ZERO,
            t_f: Rgb::ONE,
            emission: Rgb::ZERO,
            fresnel: false,
            specular_fresnel: SpecularFresnel::Off,
            roughness: 0.0,
            illum: None,
        }
    }
}

/// `specular_fresnel`: the specular coefficient `k_s` (constant), or `k_s w(θ)/w(0)` with
/// the Fresnel reflectance of the material's own `η` or of a metal
/// ([`HighlightFresnel`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum SpecularFresnel {
    /// `k_s` constant: the lecture's simplification, `w(θ)` taken constant.
    #[default]
    Off,
    /// A dielectric of the material's `η`, seen from air.
    Dielectric,
    /// A metal's complex index at three wavelengths.
    Conductor(MetalIndex),
}

impl Material {
    /// The highlight's Fresnel weight, if the material asks for one (and `w(0) > 0`).
    pub fn highlight_fresnel(&self) -> Option<HighlightFresnel> {
        match self.specular_fresnel {
            SpecularFresnel::Off => None,
            SpecularFresnel::Dielectric => {
                HighlightFresnel::new(HighlightIndex::Dielectric { eta: self.eta })
            }
            SpecularFresnel::Conductor(metal) => {
                HighlightFresnel::new(HighlightIndex::Conductor(metal))
            }
        }
    }
}

impl Material {
    /// The largest roughness, radians: a cone half-angle below 90°.
    pub const MAX_ROUGHNESS: f32 = std::f32::consts::FRAC_PI_2;

    /// Checks the values the model and the renderers rely on against their ranges; the
    /// error names the scene file's key (`kt`, `eta`, …). `k_a`, `k_d`, `k_s`, emission:
    /// finite, ≥ 0; `n_s` ≥ 0; `k_t` in [0, 1]; `η` > 0; `k_r` and `Tf` in [0, 1] per
    /// channel; roughness in [0, π/2) radians; `specular_fresnel = "dielectric"` needs
    /// `η ≠ 1`.
    pub fn check(&self) -> Result<(), SettingError> {
        for (key, k) in [("ka", self.k_a), ("kd", self.k_d), ("ks", self.k_s)] {
            non_negative_channels(key, k)?;
        }
        non_negative_channels("emission", self.emission)?;
        within("ns", self.n_s, "[0, inf)", |v| v >= 0.0)?;
        within("kt", self.k_t, "[0, 1]", |v| (0.0..=1.0).contains(&v))?;
        within("eta", self.eta, "(0, inf)", |v| v > 0.0)?;
        unit_channels("kr", self.k_r)?;
        unit_channels("tf", self.t_f)?;
        if self.specular_fresnel == SpecularFresnel::Dielectric && self.eta == 1.0 {
            let message = "\"dielectric\" weights k_s by w(θ)/w(0) of the material's eta, \
                           and eta = 1 reflects nothing (w(0) = 0): give eta ≠ 1";
            return Err(SettingError::new("specular_fresnel", message.to_string()));
        }
        let what = "[0, pi/2) radians";
        within("roughness", self.roughness, what, |v| (0.0..Self::MAX_ROUGHNESS).contains(&v))
    }
}

/// An error unless every channel is finite and `≥ 0`.
fn non_negative_channels(key: &'static str, v: Rgb) -> Result<(), SettingError> {
    let c = v.to_array();
    if c.iter().all(|c| c.is_finite() && *c >= 0.0) {
        return Ok(());
    }
    let shown = format!("[{}, {}, {}]", c[0], c[1], c[2]);
    Err(SettingError::new(key, format!("must be finite and not negative, got {shown}")))
}

impl Default for Material {
    fn default() -> Self {
        let grey = Rgb::splat(0.8);
        Material::new(
            "default",
            SurfaceColour::PerChannel { k_a: grey * 0.25, k_d: grey, k_s: Rgb::splat(0.3) },
            32.0,
        )
    }
}
