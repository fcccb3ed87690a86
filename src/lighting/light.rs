//! Light sources: point, directional and Warn spotlights, each with its intensity `I_l`
//! and whether (and how) it casts shadows. An area light ([`super::area`]) enters the
//! model as `n²` of these, its samples.

use super::area::AreaSample;
use super::attenuation::Attenuation;
use super::real::{Real, Vector};
use super::spot::WarnSpot;
use super::Rgb;
use crate::range::{int_within, non_negative, SettingError};
use glam::Vec3;

/// A light source of the scene, in world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// What kind of source it is, and where.
    pub source: Source,
    /// `I_l` per channel (along the axis, for a spot).
    pub intensity: Rgb,
    /// Whether it casts shadows, and the shadow map's settings. Both renderers read it:
    /// the rasterizer builds a map for it, the ray tracer sends shadow rays toward it.
    pub shadow: ShadowSettings,
    /// The area light's cell this light samples, if it is one of an area light's `n²`
    /// point lights ([`super::area::AreaLight::lights`]); `None` for a light of its own.
    pub area: Option<AreaSample>,
}

/// The kind of a light source and its geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A point source at `position` radiating equally in all directions.
    Point {
        /// Position in world space.
        position: Vec3,
        /// `f(d)`.
        attenuation: Attenuation,
    },
    /// A source at infinity shining along `direction`; not attenuated.
    Directional {
        /// The unit direction the light travels (from the light toward the scene).
        direction: Vec3,
    },
    /// Warn's spotlight.
    Spot {
        /// Position in world space.
        position: Vec3,
        /// `f(d)`.
        attenuation: Attenuation,
        /// Direction exponent, cone and flaps.
        warn: WarnSpot,
    },
}

/// One light's shadows: the lecture's hidden-surface method with the light at the view
/// position (a depth map per light in the rasterizer; shadow rays in the ray tracer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Whether the light casts shadows (`shadows`).
    pub enabled: bool,
    /// The depth map's width and height in texels (`shadow_map_size`, 16..=8192).
    pub map_size: u32,
    /// Constant depth bias (`shadow_bias`, ≥ 0).
    pub bias: f32,
    /// Slope-scaled depth bias (`shadow_slope_bias`, ≥ 0).
    pub slope_bias: f32,
    /// Percentage-closer filtering radius in texels (`pcf`, 0..=7; kernel `2·pcf + 1`).
    pub pcf: u32,
}

impl ShadowSettings {
    /// The range of `map_size`.
    pub const MAP_SIZES: std::ops::RangeInclusive<u32> = 16..=8192;
    /// The range of `pcf`.
    pub const PCF: std::ops::RangeInclusive<u32> = 0..=7;

    /// The default settings with shadows switched on.
    pub fn on() -> Self {
        ShadowSettings { enabled: true, ..ShadowSettings::default() }
    }

    /// Checks the map size and filter radius against their ranges and the biases
    /// (finite, ≥ 0); the error names the scene file's key.
    pub fn check(&self) -> Result<(), SettingError> {
        int_within("shadow_map_size", self.map_size, Self::MAP_SIZES)?;
        int_within("pcf", self.pcf, Self::PCF)?;
        non_negative("shadow_bias", self.bias)?;
        non_negative("shadow_slope_bias", self.slope_bias)
    }
}

impl ShadowSettings {
    /// No shadows; a 1024² map, bias 0.002, slope bias 2, PCF radius 1 when switched on:
    /// what a light's absent shadow keys take.
    pub const DEFAULT: ShadowSettings =
        ShadowSettings { enabled: false, map_size: 1024, bias: 0.002, slope_bias: 2.0, pcf: 1 };
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings::DEFAULT
    }
}

/// What one light delivers at a surface point (the scalar form of [`Arrival`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// `L`: the unit vector from the point toward the light.
    pub l: Vec3,
    /// Distance to the light (`f32::INFINITY` for a directional light).
    pub d: f32,
    /// The scalar factor on `I_l`: `f(d)` (times `cos^p γ` for a spot; 1 if directional).
    pub factor: f32,
}

/// What one light delivers at surface points, in any number type ([`Real`]): `L`, `d`,
/// the factor `f(d) cos^p γ` on `I_l`, and where it arrives at all.
#[derive(Clone, Copy)]
pub struct Arrival<T: Real> {
    /// `L`, the unit vector toward the light.
    pub l: T::V,
    /// `d`, the distance to the light (∞ for a directional light).
    pub d: T,
    /// `f(d)`, times `cos^p γ` for a spot; 1 for a directional light.
    pub factor: T,
    /// Where the light arrives: not at the light itself, and within a spot's cone, flaps
    /// and front half-space.
    pub reach: T::Mask,
}

impl Light {
    /// A point light casting no shadows.
    pub fn point(position: Vec3, intensity: Rgb, attenuation: Attenuation) -> Self {
        Light::new(Source::Point { position, attenuation }, intensity)
    }

    /// A directional light (travelling along the unit `direction`) casting no shadows.
    pub fn directional(direction: Vec3, intensity: Rgb) -> Self {
        Light::new(Source::Directional { direction }, intensity)
    }

    /// A Warn spotlight casting no shadows.
    pub fn spot(position: Vec3, intensity: Rgb, attenuation: Attenuation, warn: WarnSpot) -> Self {
        Light::new(Source::Spot { position, attenuation, warn }, intensity)
    }

    fn new(source: Source, intensity: Rgb) -> Self {
        Light { source, intensity, shadow: ShadowSettings::default(), area: None }
    }

    /// The same light with these shadow settings.
    pub fn with_shadow(self, shadow: ShadowSettings) -> Self {
        Light { shadow, ..self }
    }

    /// The lecture's law of a light at points `p`, written once for every renderer and
    /// number type: `L = (P_l − P)/d`, `d = |P_l − P|`, factor `f(d)` for a point
    /// ([`Attenuation::eval`]), `f(d) cos^p γ` with Warn's cone and flaps for a spot
    /// ([`WarnSpot::shine`], `pow` raising `cos γ` to `p`), 1 and `L = −direction` for a
    /// directional light.
    #[inline(always)]
    pub fn arrival<V: Vector>(&self, p: V, pow: impl Fn(V::S) -> V::S) -> Arrival<V::S> {
        type T<V> = <V as Vector>::S;
        match &self.source {
            Source::Directional { direction } => Arrival {
                l: V::splat(-*direction),
                d: T::<V>::splat(f32::INFINITY),
                factor: T::<V>::splat(1.0),
                reach: T::<V>::all(),
            },
            Source::Point { position, attenuation } => {
                let (l, d) = (V::splat(*position) - p).unit_and_length();
                let reach = d.gt(T::<V>::splat(0.0)); // at the light: no direction
                Arrival { l, d, factor: attenuation.eval(d), reach }
            }
            Source::Spot { position, attenuation, warn } => {
                let to_light = V::splat(*position) - p;
                let (l, d) = to_light.unit_and_length();
                let (spot, reach) = warn.shine(l, -to_light, pow);
                let reach = reach & d.gt(T::<V>::splat(0.0));
                Arrival { l, d, factor: attenuation.eval(d) * spot, reach }
            }
        }
    }

    /// The light arriving at `p` with powers by `powf`, or `None` where none does
    /// (outside a spot's cone or flaps, or at the light).
    #[inline]
    pub fn incident(&self, p: Vec3) -> Option<Incident> {
        let exponent = self.spot_exponent();
        let a = self.arrival(p, |c: f32| c.powf(exponent));
        (a.reach && a.factor > 0.0).then_some(Incident { l: a.l, d: a.d, factor: a.factor })
    }

    /// The light's attenuation `f(d)`, if it has one (a directional light has none).
    pub fn attenuation(&self) -> Option<&Attenuation> {
        match &self.source {
            Source::Point { attenuation, .. } | Source::Spot { attenuation, .. } => {
                Some(attenuation)
            }
            Source::Directional { .. } => None,
        }
    }

    /// A spot's direction exponent `p` (0 for the other lights).
    pub fn spot_exponent(&self) -> f32 {
        match &self.source {
            Source::Spot { warn, .. } => warn.exponent,
            _ => 0.0,
        }
    }

    /// Where the light comes from at `p`: `P_l − P` for a light with a position,
    /// `−direction` for a directional one (unnormalised; its side of a surface is all a
    /// shadow ray's origin needs).
    #[inline]
    pub fn toward(&self, p: Vec3) -> Vec3 {
        match &self.source {
            Source::Point { position, .. } | Source::Spot { position, .. } => *position - p,
            Source::Directional { direction } => -*direction,
        }
    }

    /// The light's position, if it has one.
    pub fn position(&self) -> Option<Vec3> {
        match &self.source {
            Source::Point { position, .. } | Source::Spot { position, .. } => Some(*position),
            Source::Directional { .. } => None,
        }
    }
}
