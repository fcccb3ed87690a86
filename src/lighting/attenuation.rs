//! Intensity attenuation with distance.

use crate::simd::F32s;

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

    /// `f(d)` for a distance `d ≥ 0`.
    #[inline]
    pub fn eval(&self, d: f32) -> f32 {
        let f = 1.0 / (self.a0 + self.a1 * d + self.a2 * d * d);
        if self.clamp {
            f.min(1.0)
        } else {
            f
        }
    }

    /// `f(d) = min(1, 1/(a0 + a1 d + a2 d²))` ([`Attenuation::eval`]) in all lanes.
    #[inline(always)]
    pub fn eval_wide(&self, d: F32s) -> F32s {
        let s = F32s::splat;
        let f = s(1.0) / (s(self.a0) + s(self.a1) * d + s(self.a2) * d * d);
        if self.clamp {
            f.min(s(1.0))
        } else {
            f
        }
    }
}

impl Default for Attenuation {
    fn default() -> Self {
        Self::NONE
    }
}
