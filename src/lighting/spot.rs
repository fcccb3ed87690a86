//! Warn's studio spotlight: a point light whose intensity is shaped by a direction
//! exponent, an optional cone and optional flaps.

use super::real::{Real, Vector};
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
/// half-angle), outside the flaps, and behind the light (`γ ≥ 90°`, where the lecture's
/// `cos^p γ` is not defined), whatever `p`; with `p = 0` the light is uniform in front of
/// it within the cone and flaps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WarnSpot {
    /// The light's frame; `frame.z` is the spot axis.
    pub frame: LightFrame,
    /// The direction exponent `p` (0 gives a light uniform over its front half-space).
    pub exponent: f32,
    /// `cos δ` for the cone half-angle `δ`, if a cone is given.
    pub cos_cone: Option<f32>,
    /// The flaps, if given.
    pub flaps: Option<Flaps>,
}

impl WarnSpot {
    /// The spot factor `cos^p γ` (0 outside the cone and flaps, and behind the light) for
    /// `offset = P − P_light`, with `powf`: the reference for plots and
    /// tests. Renderers evaluate the same law through [`WarnSpot::shine`].
    pub fn eval(&self, offset: Vec3) -> f32 {
        let (l, d) = (-offset).unit_and_length();
        let (factor, reach) = self.shine(l, offset, |c: f32| c.powf(self.exponent));
        if d > 0.0 && reach {
            factor
        } else {
            0.0
        }
    }

    /// Warn's law at points `P` seen from the light: `cos^p γ` with `cos γ = −L·z` (`L` the
    /// unit vector from `P` toward the light, `z` the spot axis), `pow(cos γ)` giving the
    /// power (by `powf`, a table, or a jet's chain rule), and where the light reaches:
    /// within the cone (`cos γ ≥ cos δ`), the flaps (`min ≤ (P − P_light)·axis ≤ max`),
    /// and in front of the light (`cos γ > 0`), whatever `p`: the lecture's `cos^p γ` is
    /// defined for `γ < 90°` only (and `0^0` would light `γ = 90°`); with `p = 0` the
    /// light is uniform there. `offset = P − P_light`. Over a triangle the same
    /// conditions are decided by [`WarnSpot::limits`] and the cone's angle range
    /// (`crate::shade::light_region`).
    #[inline(always)]
    pub fn shine<V: Vector>(
        &self,
        l: V,
        offset: V,
        pow: impl Fn(V::S) -> V::S,
    ) -> (V::S, <V::S as Real>::Mask) {
        let cos_gamma = self.cos_gamma(l);
        let reach = self.in_flaps(offset) & self.in_cone(cos_gamma) & self.in_front(cos_gamma);
        (self.power(cos_gamma, pow), reach)
    }

    /// `cos^p γ` by `pow`, meant where [`WarnSpot::in_front`]: 1 with `p = 0` (a uniform
    /// light, and no `0^0` to evaluate).
    #[inline(always)]
    pub fn power<T: Real>(&self, cos_gamma: T, pow: impl Fn(T) -> T) -> T {
        match self.exponent == 0.0 {
            true => T::splat(1.0),
            false => pow(cos_gamma),
        }
    }

    /// Where the point is in front of the light, `cos γ > 0` (`γ < 90°`): the lecture's
    /// `cos^p γ` is defined there only, so behind the light nothing arrives, whatever `p`.
    #[inline(always)]
    pub fn in_front<T: Real>(&self, cos_gamma: T) -> T::Mask {
        !cos_gamma.le(T::splat(0.0))
    }

    /// `cos γ = −L·z` for `L` the unit vector from the point toward the light.
    #[inline(always)]
    pub fn cos_gamma<V: Vector>(&self, l: V) -> V::S {
        <V::S as Real>::splat(0.0) - l.dot_splat(self.frame.z)
    }

    /// Where the point at `offset = P − P_light` is within every flap (everywhere without
    /// flaps).
    #[inline(always)]
    pub fn in_flaps<V: Vector>(&self, offset: V) -> <V::S as Real>::Mask {
        let splat = <V::S as Real>::splat;
        let mut inside = <V::S as Real>::all();
        if let Some(flaps) = &self.flaps {
            for (axis, min, max) in flaps.limits(&self.frame).into_iter().flatten() {
                let t = offset.dot_splat(axis);
                inside = inside & splat(min).le(t) & t.le(splat(max));
            }
        }
        inside
    }

    /// Where `γ ≤ δ`, the cone's half-angle (everywhere without a cone).
    #[inline(always)]
    pub fn in_cone<T: Real>(&self, cos_gamma: T) -> T::Mask {
        match self.cos_cone {
            Some(cos_delta) => !cos_gamma.lt(T::splat(cos_delta)),
            None => T::all(),
        }
    }

    /// The half-spaces the light passes, as `min ≤ (P − P_light)·axis ≤ max`: each flap's
    /// range, and (at any `p`) the front half-space `(P − P_light)·z > 0` —
    /// [`WarnSpot::shine`]'s `cos γ > 0`, as `cos γ = (P − P_light)·z / |P − P_light|`.
    /// Linear in `P`, so over a triangle each is decided at its corners
    /// (`crate::shade::light_region`).
    pub fn limits(&self) -> [Option<(Vec3, f32, f32)>; 4] {
        let f = &self.frame;
        let front = Some((f.z, f32::MIN_POSITIVE, f32::INFINITY));
        let [x, y, z] = self.flaps.map_or([None; 3], |flaps| flaps.limits(f));
        [front, x, y, z]
    }
}

impl Flaps {
    /// Each given flap as `(axis, min, max)` in the light's frame `f`.
    #[inline(always)]
    pub fn limits(&self, f: &LightFrame) -> [Option<(Vec3, f32, f32)>; 3] {
        let flap = |r: Option<Range>, axis: Vec3| r.map(|r| (axis, r.min, r.max));
        [flap(self.x, f.x), flap(self.y, f.y), flap(self.z, f.z)]
    }
}
