//! Light sources: point, directional and Warn spotlights, each with its intensity `I_l`
//! and whether (and how) it casts shadows.

use super::attenuation::Attenuation;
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

impl Default for ShadowSettings {
    /// No shadows; a 1024² map, bias 0.002, slope bias 2, PCF radius 1 when switched on.
    fn default() -> Self {
        ShadowSettings { enabled: false, map_size: 1024, bias: 0.002, slope_bias: 2.0, pcf: 1 }
    }
}

/// What one light delivers at a surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// `L`: the unit vector from the point toward the light.
    pub l: Vec3,
    /// Distance to the light (`f32::INFINITY` for a directional light).
    pub d: f32,
    /// The scalar factor on `I_l`: `f(d)` (times `cos^p γ` for a spot; 1 if directional).
    pub factor: f32,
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
        Light { source, intensity, shadow: ShadowSettings::default() }
    }

    /// The same light with these shadow settings.
    pub fn with_shadow(self, shadow: ShadowSettings) -> Self {
        Light { shadow, ..self }
    }

    /// The light arriving at `p`, or `None` when none does (outside a spot's cone or flaps).
    #[inline]
    pub fn incident(&self, p: Vec3) -> Option<Incident> {
        match &self.source {
            Source::Directional { direction } => {
                Some(Incident { l: -*direction, d: f32::INFINITY, factor: 1.0 })
            }
            Source::Point { position, attenuation } => {
                let to_light = *position - p;
                let d = to_light.length();
                if d <= 0.0 {
                    return None; // the point is at the light: no direction
                }
                Some(Incident { l: to_light / d, d, factor: attenuation.eval(d) })
            }
            Source::Spot { position, attenuation, warn } => {
                let to_light = *position - p;
                let spot = warn.eval(-to_light);
                if spot <= 0.0 {
                    return None;
                }
                let d = to_light.length();
                Some(Incident { l: to_light / d, d, factor: attenuation.eval(d) * spot })
            }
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
