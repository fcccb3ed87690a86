//! Distributed (area) light sources: a rectangle or a disc emitting as a Lambertian
//! surface, sampled by `n × n` stratified points, each a point light.
//!
//! The light emits a total power `Φ` (per channel, the scene's `intensity`) from its
//! front face of area `A`, with the same radiance `L = Φ/(π A)` in every direction of
//! its front half-space. At a surface point the direct term is the integral over the
//! light's area
//!
//! `E = ∫_A L cos θ_l cos θ_s / d² dA`,
//!
//! `θ_l` the angle at the light between its normal and the direction to the point,
//! `θ_s` the angle at the surface between `N` and `L`, `d` the distance. It is estimated
//! by `n²` stratified samples, one per cell of area `A/n²`: sample `k` at `P_k` is a point
//! light of intensity `I_k(θ_l) = L (A/n²) cos θ_l = Φ/(π n²) cos θ_l` — Warn's spot
//! with exponent `p = 1` facing the light's normal, attenuated by exactly `1/d²`
//! ([`Attenuation::INVERSE_SQUARE`]) — so every renderer evaluates it through the one
//! model (`Surface::sum`), each sample with its own shadow. Far from the light (`d² ≫ A`)
//! the samples merge into one point light of intensity `I = L A cos θ_l = Φ cos θ_l / π`.
//!
//! The rasterizer takes each sample at its cell's centre (`n²` fixed point lights, each
//! with its own shadow map); the ray tracer jitters each within its cell at every shading
//! point ([`AreaSample::at`]), so the penumbra is noise rather than `n²` overlapping hard
//! shadows. A disc's cells are the square's under Shirley and Chiu's concentric map,
//! which keeps their areas equal.

use super::attenuation::Attenuation;
use super::spot::{LightFrame, WarnSpot};
use super::{Light, Rgb, Source};
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_PI_4, PI};

/// The shape of an area light, in its frame's `x`, `y` plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A `width × height` rectangle centred on the light's position, `width` along the
    /// frame's `x`, `height` along its `y`.
    Rectangle {
        /// Extent along `x`.
        width: f32,
        /// Extent along `y`.
        height: f32,
    },
    /// A disc of `radius` centred on the light's position.
    Disc {
        /// The radius.
        radius: f32,
    },
}

impl Shape {
    /// The area `A`.
    pub fn area(&self) -> f32 {
        match *self {
            Shape::Rectangle { width, height } => width * height,
            Shape::Disc { radius } => PI * radius * radius,
        }
    }

    /// The point of the shape at `(u, v)` in `[0, 1]²`, in the frame's `(x, y)`:
    /// uniform in area (the rectangle linearly, the disc by the concentric map).
    pub fn point(&self, u: f32, v: f32) -> Vec2 {
        match *self {
            Shape::Rectangle { width, height } => Vec2::new((u - 0.5) * width, (v - 0.5) * height),
            Shape::Disc { radius } => concentric(2.0 * u - 1.0, 2.0 * v - 1.0) * radius,
        }
    }
}

/// Shirley and Chiu's concentric map of the square `[−1, 1]²` onto the unit disc:
/// squares nested about the centre go to rings, preserving the ratio of areas.
fn concentric(a: f32, b: f32) -> Vec2 {
    if a == 0.0 && b == 0.0 {
        return Vec2::ZERO;
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, FRAC_PI_4 * (b / a))
    } else {
        (b, 2.0 * FRAC_PI_4 - FRAC_PI_4 * (a / b))
    };
    Vec2::new(phi.cos(), phi.sin()) * r
}

/// An area light: a rectangle or disc at `centre`, facing its frame's `z` (the normal,
/// the way it emits), of total power `Φ`, sampled by `samples × samples` points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    /// The shape's centre in world space.
    pub centre: Vec3,
    /// The light's frame ([`LightFrame`]): `z` its unit normal.
    pub frame: LightFrame,
    /// Its shape and size.
    pub shape: Shape,
    /// `Φ`, the total power per channel.
    pub power: Rgb,
    /// `n` of the `n × n` stratified samples.
    pub samples: u32,
}

impl AreaLight {
    /// The range of `samples`: up to 8 × 8 = 64 point lights.
    pub const SAMPLES: std::ops::RangeInclusive<u32> = 1..=8;

    /// `L = Φ/(π A)`, the radiance per channel.
    pub fn radiance(&self) -> Rgb {
        self.power / (PI * self.shape.area())
    }

    /// `I = Φ/(π n²)`: each sample's intensity along the light's normal
    /// (`L · A/n²`).
    pub fn sample_intensity(&self) -> Rgb {
        self.power / (PI * (self.samples * self.samples) as f32)
    }

    /// The world point of the light at `(u, v)` in `[0, 1]²`.
    pub fn point(&self, u: f32, v: f32) -> Vec3 {
        let q = self.shape.point(u, v);
        self.centre + q.x * self.frame.x + q.y * self.frame.y
    }

    /// The `n²` point lights standing for this light, each at its cell's centre, row by
    /// row: Warn spots with `p = 1` facing the normal, attenuated by `1/d²`, of intensity
    /// [`AreaLight::sample_intensity`], all with the light's shadow settings `shadow`.
    pub fn lights(&self, shadow: super::ShadowSettings) -> Vec<Light> {
        let n = self.samples;
        let cells = (0..n).flat_map(|j| (0..n).map(move |i| (i, j)));
        cells.map(|(i, j)| self.sample(AreaSample { light: *self, i, j }, shadow)).collect()
    }

    fn sample(&self, cell: AreaSample, shadow: super::ShadowSettings) -> Light {
        let warn = WarnSpot { frame: self.frame, exponent: 1.0, cos_cone: None, flaps: None };
        let position = cell.at(0.5, 0.5);
        let source = Source::Spot { position, attenuation: Attenuation::INVERSE_SQUARE, warn };
        Light { source, intensity: self.sample_intensity(), shadow, area: Some(cell) }
    }
}

/// One sample of an area light: cell `(i, j)` of its `n × n` grid over `[0, 1]²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaSample {
    /// The light sampled.
    pub light: AreaLight,
    /// The cell's column.
    pub i: u32,
    /// The cell's row.
    pub j: u32,
}

impl AreaSample {
    /// The world point at fraction `(s, t)` of this cell (`(0.5, 0.5)`: its centre).
    pub fn at(&self, s: f32, t: f32) -> Vec3 {
        let n = self.light.samples as f32;
        self.light.point((self.i as f32 + s) / n, (self.j as f32 + t) / n)
    }
}

impl Light {
    /// This light moved to fraction `(s, t)` of its area-light cell (the ray tracer's
    /// jitter); a light that is no area sample is returned unchanged.
    pub fn jittered(&self, s: f32, t: f32) -> Light {
        let (Some(cell), Source::Spot { attenuation, warn, .. }) = (&self.area, &self.source)
        else {
            return self.clone();
        };
        let source =
            Source::Spot { position: cell.at(s, t), attenuation: *attenuation, warn: *warn };
        Light { source, ..self.clone() }
    }
}
