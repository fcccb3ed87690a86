//! Intensity attenuation with distance.

use super::real::Real;

/// The inverse linear-quadratic attenuation `f(d) = min(1, 1/(a0 + a1 d + a2 d²))`.
///
/// With `clamp = false` the `min(1, ·)` is dropped, which is OpenGL's form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attenuation {
    /// `a0`, the constant term; keeps `f(d)` from growing too large at small `d`.
    pub a0: f32,
    /// `a1`, the linear term.
    pub a1: f32,
    /// `a2`, the quadratic term (the physical `1/d²`).
    pub a2: f32,
    /// Whether `f(d)` is limited to 1 (the lecture's form).
    pub clamp: bool,
}

impl Attenuation {
    /// No attenuation: `f(d) = 1`.
    pub const NONE: Attenuation = Attenuation { a0: 1.0, a1: 0.0, a2: 0.0, clamp: true };

    /// The physical inverse square law, `f(d) = 1/d²` with no `min(1, ·)`: an area
    /// light's samples ([`super::area`]), whose intensity is radiance times area.
    pub const INVERSE_SQUARE: Attenuation = Attenuation { a0: 0.0, a1: 0.0, a2: 1.0, clamp: false };

    /// The denominator `a0 + a1 d + a2 d²`, increasing in `d ≥ 0`.
    #[inline(always)]
    pub fn denominator<T: Real>(&self, d: T) -> T {
        T::splat(self.a0) + T::splat(self.a1) * d + T::splat(self.a2) * d * d
    }

    /// `f(d) = min(1, 1/(a0 + a1 d + a2 d²))` for a distance `d ≥ 0` (without the `min`
    /// when `clamp` is off), in any number type: one distance, lanes of them, or a jet.
    #[inline(always)]
    pub fn eval<T: Real>(&self, d: T) -> T {
        let f = self.denominator(d).recip();
        if self.clamp {
            f.min(T::splat(1.0))
        } else {
            f
        }
    }

    /// Whether the `min(1, ·)` holds `f(d)` at 1 at distance `d` (where the law is not
    /// smooth: fast Phong must not expand across it).
    #[inline]
    pub fn clamps(&self, d: f32) -> bool {
        self.clamp && self.denominator(d) < 1.0
    }
}

impl Default for Attenuation {
    fn default() -> Self {
        Self::NONE
    }
}
