//! Warn's studio spotlight: a point light whose intensity is shaped by a direction
//! exponent, an optional cone and optional flaps.

use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;

/// An axis-aligned limit `[min, max]` in the light's own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower limit.
    pub min: f32,
    /// Upper limit.
    pub max: f32,
}

impl Range {
    /// Whether `t` lies within `[min, max]`.
    #[inline]
    pub fn contains(&self, t: f32) -> bool {
        t >= self.min && t <= self.max
    }
}

/// Warn's flaps: light passes only where the point, in the light's frame, lies within
/// every given range of its coordinates in the light's frame ([`LightFrame`]), with the
/// origin at the light.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flaps {
    /// Limits on `x`.
    pub x: Option<Range>,
    /// Limits on `y`.
    pub y: Option<Range>,
    /// Limits on `z` (distance along the axis).
    pub z: Option<Range>,
}

/// The spotlight's orthonormal frame: `z` is the unit spot axis, `x = normalize(z × up)`
/// with `up = +Y` (or `+X` when the axis is nearly vertical), and `y = x × z`. It is
/// left-handed on purpose: looking along the axis, `x` is to the right and `y` up (for the
/// axis −Z the frame is `x = +X`, `y = +Y`), which is how flap limits read naturally.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightFrame {
    /// The frame's x axis (world space).
    pub x: Vec3,
    /// The frame's y axis (world space).
    pub y: Vec3,
    /// The spot axis (world space, unit).
    pub z: Vec3,
}

impl LightFrame {
    /// The frame for a spot axis (normalised here).
    pub fn new(axis: Vec3) -> Self {
        let z = axis.normalize();
        let up = if z.y.abs() > 0.999 { Vec3::X } else { Vec3::Y };
        let x = z.cross(up).normalize();
        let y = x.cross(z);
        LightFrame { x, y, z }
    }

    /// A world-space offset from the light expressed in this frame.
    #[inline]
    pub fn local(&self, offset: Vec3) -> Vec3 {
        Vec3::new(offset.dot(self.x), offset.dot(self.y), offset.dot(self.z))
    }
}

/// Warn's model: the intensity toward a point is `I_l cos^p γ`, `γ` the angle between the
/// spot axis and the direction from the light to the point; zero where `γ > δ` (the cone's
/// half-angle) and outside the flaps. With `p > 0` it is also zero where `γ ≥ 90°`; with
/// `p = 0` the light is uniform within the cone and flaps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WarnSpot {
    /// The light's frame; `frame.z` is the spot axis.
    pub frame: LightFrame,
    /// The direction exponent `p` (0 gives a uniform point light).
    pub exponent: f32,
    /// `cos δ` for the cone half-angle `δ`, if a cone is given.
    pub cos_cone: Option<f32>,
    /// The flaps, if given.
    pub flaps: Option<Flaps>,
}

impl WarnSpot {
    /// The spot factor `cos^p γ` (with cone and flaps) for `offset = P − P_light`.
    #[inline]
    pub fn eval(&self, offset: Vec3) -> f32 {
        let d = offset.length();
        if d <= 0.0 {
            return 0.0;
        }
        let cos_gamma = offset.dot(self.frame.z) / d;
        if let Some(cos_delta) = self.cos_cone {
            if cos_gamma < cos_delta {
                return 0.0;
            }
        }
        if !self.within_flaps(offset) {
            return 0.0;
        }
        if self.exponent == 0.0 {
            return 1.0; // uniform within the cone and flaps, behind the light too
        }
        if cos_gamma <= 0.0 {
            return 0.0; // cos^p γ is undefined for γ ≥ 90° and non-integer p
        }
        cos_gamma.powf(self.exponent)
    }

    /// Whether `offset = P − P_light` passes the flaps (always, without flaps).
    #[inline]
    pub fn within_flaps(&self, offset: Vec3) -> bool {
        let Some(flaps) = &self.flaps else { return true };
        let q = self.frame.local(offset);
        let ok = |r: &Option<Range>, t: f32| r.is_none_or(|r| r.contains(t));
        ok(&flaps.x, q.x) && ok(&flaps.y, q.y) && ok(&flaps.z, q.z)
    }

    /// Whether each lane's `offset = P − P_light` passes the flaps, `x_min ≤ offset·x ≤
    /// x_max` and so on for `y`, `z` in the light's frame ([`WarnSpot::within_flaps`]).
    #[inline(always)]
    pub fn within_flaps_wide(&self, offset: Vec3s) -> Mask {
        let mut inside = Mask::all_set();
        let Some(flaps) = &self.flaps else { return inside };
        let axes = [(flaps.x, self.frame.x), (flaps.y, self.frame.y), (flaps.z, self.frame.z)];
        for (range, axis) in axes {
            if let Some(r) = range {
                let t = offset.dot_splat(axis);
                inside = inside & F32s::splat(r.min).le(t) & t.le(F32s::splat(r.max));
            }
        }
        inside
    }
}
