//! Second-order jets: truncated Taylor polynomials in screen `(dx, dy)`,
//! `f ≈ f₀ + f_x dx + f_y dy + ½ f_xx dx² + f_xy dx dy + ½ f_yy dy²`,
//! with the arithmetic that carries them through `+`, `×`, `1/s` and `1/√s`.
//! Fast Phong uses them to expand `N·L/|N|` and `N·H/|N|` about a point exactly to
//! second order, whatever expression the specular form needs.

use crate::lighting::real::{Real, Vector};
use crate::simd::F32s;
use std::ops::{Add, Mul, Neg, Sub};

/// A function's value and first and second partial derivatives at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet {
    /// `f₀`.
    pub v: f32,
    /// `∂f/∂x`.
    pub x: f32,
    /// `∂f/∂y`.
    pub y: f32,
    /// `∂²f/∂x²`.
    pub xx: f32,
    /// `∂²f/∂x∂y`.
    pub xy: f32,
    /// `∂²f/∂y²`.
    pub yy: f32,
}

impl Jet {
    /// The linear function `v + a dx + b dy`.
    pub fn linear(v: f32, a: f32, b: f32) -> Jet {
        Jet { v, x: a, y: b, ..Jet::default() }
    }

    /// A constant.
    pub fn constant(v: f32) -> Jet {
        Jet { v, ..Jet::default() }
    }

    /// `φ(f)` by the chain rule, given `φ(f₀)`, `φ'(f₀)`, `φ''(f₀)`:
    /// `(φ∘f)_x = φ' f_x`, `(φ∘f)_xy = φ'' f_x f_y + φ' f_xy`.
    fn chain(self, phi: f32, d1: f32, d2: f32) -> Jet {
        Jet {
            v: phi,
            x: d1 * self.x,
            y: d1 * self.y,
            xx: d2 * self.x * self.x + d1 * self.xx,
            xy: d2 * self.x * self.y + d1 * self.xy,
            yy: d2 * self.y * self.y + d1 * self.yy,
        }
    }

    /// `1/f`: `φ' = −1/f²`, `φ'' = 2/f³`.
    pub fn recip(self) -> Jet {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    /// `1/√f`: `φ' = −½ f^(−3/2)`, `φ'' = ¾ f^(−5/2)`.
    pub fn rsqrt(self) -> Jet {
        let r = 1.0 / self.v.sqrt();
        let r3 = r * r * r;
        self.chain(r, -0.5 * r3, 0.75 * r3 * r * r)
    }

    /// `f^p` (`f > 0`): `φ' = p f^(p−1)`, `φ'' = p(p−1) f^(p−2)`.
    pub fn powf(self, p: f32) -> Jet {
        let f = self.v;
        let phi = f.powf(p);
        self.chain(phi, p * phi / f, p * (p - 1.0) * phi / (f * f))
    }

    /// `√f` (`f > 0`): `φ' = ½ f^(−1/2)`, `φ'' = −¼ f^(−3/2)`.
    pub fn sqrt(self) -> Jet {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.v))
    }

    /// The polynomial's value at offset `(dx, dy)`.
    pub fn at(&self, dx: f32, dy: f32) -> f32 {
        self.v
            + self.x * dx
            + self.y * dy
            + 0.5 * self.xx * dx * dx
            + self.xy * dx * dy
            + 0.5 * self.yy * dy * dy
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            x: self.x + o.x,
            y: self.y + o.y,
            xx: self.xx + o.xx,
            xy: self.xy + o.xy,
            yy: self.yy + o.yy,
        }
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        self + o * -1.0
    }
}

impl Mul<f32> for Jet {
    type Output = Jet;
    fn mul(self, k: f32) -> Jet {
        Jet {
            v: self.v * k,
            x: self.x * k,
            y: self.y * k,
            xx: self.xx * k,
            xy: self.xy * k,
            yy: self.yy * k,
        }
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// The product rule, truncated at second order.
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            x: self.v * o.x + self.x * o.v,
            y: self.v * o.y + self.y * o.v,
            xx: self.v * o.xx + 2.0 * self.x * o.x + self.xx * o.v,
            xy: self.v * o.xy + self.x * o.y + self.y * o.x + self.xy * o.v,
            yy: self.v * o.yy + 2.0 * self.y * o.y + self.yy * o.v,
        }
    }
}

/// A vector of jets: `N(dx, dy)` component by component.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JetVec3(pub [Jet; 3]);

impl JetVec3 {
    /// The affine vector function `c + a dx + b dy`.
    pub fn linear(c: glam::Vec3, a: glam::Vec3, b: glam::Vec3) -> Self {
        JetVec3([0, 1, 2].map(|k| Jet::linear(c[k], a[k], b[k])))
    }

    /// A constant vector.
    pub fn constant(c: glam::Vec3) -> Self {
        JetVec3([0, 1, 2].map(|k| Jet::constant(c[k])))
    }

    /// `self · u` for a constant vector `u`.
    pub fn dot_const(&self, u: glam::Vec3) -> Jet {
        self.0[0] * u.x + self.0[1] * u.y + self.0[2] * u.z
    }

    /// `self · o`.
    pub fn dot(&self, o: &JetVec3) -> Jet {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    /// `self · self`.
    pub fn length_squared(&self) -> Jet {
        self.dot(self)
    }

    /// Every component times the scalar jet `s`.
    pub fn scale(&self, s: Jet) -> JetVec3 {
        JetVec3(self.0.map(|c| c * s))
    }

    /// `self / |self|`.
    pub fn normalize(&self) -> JetVec3 {
        self.scale(self.length_squared().rsqrt())
    }

    /// The value at the expansion point.
    pub fn value(&self) -> glam::Vec3 {
        glam::Vec3::new(self.0[0].v, self.0[1].v, self.0[2].v)
    }
}

impl Add for JetVec3 {
    type Output = JetVec3;
    fn add(self, o: JetVec3) -> JetVec3 {
        JetVec3([0, 1, 2].map(|k| self.0[k] + o.0[k]))
    }
}

impl Sub for JetVec3 {
    type Output = JetVec3;
    fn sub(self, o: JetVec3) -> JetVec3 {
        JetVec3([0, 1, 2].map(|k| self.0[k] - o.0[k]))
    }
}

impl Neg for JetVec3 {
    type Output = JetVec3;
    fn neg(self) -> JetVec3 {
        JetVec3(self.0.map(|c| c * -1.0))
    }
}

/// Jets as a number type of the model's laws ([`Real`]): the laws of the light
/// ([`crate::lighting::Light::arrival`]) and of the specular term expand through them. A
/// comparison is decided at the expansion point — fast Phong expands only triangles where
/// no switch of the law (a spot's edge, the attenuation's `min`) changes inside
/// (`super::light_region`), so there the point's branch is the whole triangle's.
impl Real for Jet {
    type Mask = bool;
    type V = JetVec3;

    fn splat(v: f32) -> Jet {
        Jet::constant(v)
    }
    fn recip(self) -> Jet {
        Jet::recip(self)
    }
    fn min(self, other: Jet) -> Jet {
        if other.v < self.v {
            other
        } else {
            self
        }
    }
    fn gt(self, other: Jet) -> bool {
        self.v > other.v
    }
    fn lt(self, other: Jet) -> bool {
        self.v < other.v
    }
    fn le(self, other: Jet) -> bool {
        self.v <= other.v
    }
    fn all() -> bool {
        true
    }
    fn any(m: bool) -> bool {
        m
    }
    fn select(m: bool, a: Jet, b: Jet) -> Jet {
        if m {
            a
        } else {
            b
        }
    }
}

impl Vector for JetVec3 {
    type S = Jet;

    fn splat(v: glam::Vec3) -> JetVec3 {
        JetVec3::constant(v)
    }
    fn dot(self, o: JetVec3) -> Jet {
        JetVec3::dot(&self, &o)
    }
    fn dot_splat(self, o: glam::Vec3) -> Jet {
        self.dot_const(o)
    }
    fn scale(self, s: Jet) -> JetVec3 {
        JetVec3::scale(&self, s)
    }
    /// `d = √(v·v)` and `v · (1/d)`, through the chain rule.
    fn unit_and_length(self) -> (JetVec3, Jet) {
        let d = self.length_squared().sqrt();
        (JetVec3::scale(&self, d.recip()), d)
    }
    /// `v / |v|` by `1/√(v·v)` (a jet's length is never zero where fast Phong expands).
    fn normalize_or_zero(self) -> JetVec3 {
        self.normalize()
    }
}

/// Forward differencing of a jet's polynomial along a scanline: at `dx`, `dx + 1`, …
/// the value changes by `Δ = α(2dx + 1) + β`, and `Δ` by `2α`: two additions a pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forward {
    /// The current value.
    pub value: f32,
    /// The first forward difference.
    pub delta: f32,
}

impl Forward {
    /// The state at offset `(dx, dy)` from the expansion point.
    #[inline]
    pub fn start(j: &Jet, dx: f32, dy: f32) -> Forward {
        let alpha = 0.5 * j.xx;
        let beta = j.x + j.xy * dy;
        Forward { value: j.at(dx, dy), delta: alpha * (2.0 * dx + 1.0) + beta }
    }

    /// One pixel to the right; `second = ∂²f/∂x² = 2α`.
    #[inline]
    pub fn step(&mut self, second: f32) {
        self.value += self.delta;
        self.delta += second;
    }

    /// The values here and at the next `LANES − 1` pixels to the right, one per lane:
    /// `f(k) = value + k·delta + k(k−1)/2·second`, the closed form of `k` steps (the same
    /// polynomial, rounded differently).
    #[inline(always)]
    pub fn lanes(&self, second: f32) -> F32s {
        let k = F32s::lane_index();
        let steps = k * (k - F32s::splat(1.0)) * F32s::splat(0.5);
        F32s::splat(self.value) + k * F32s::splat(self.delta) + steps * F32s::splat(second)
    }

    /// `n` pixels to the right at once (the closed form of `n` steps).
    #[inline]
    pub fn advance(&mut self, n: u32, second: f32) {
        let n = n as f32;
        self.value += n * self.delta + 0.5 * n * (n - 1.0) * second;
        self.delta += n * second;
    }
}
