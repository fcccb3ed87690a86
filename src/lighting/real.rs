//! The number types the model is evaluated in, so that each law is written once: one
//! `f32` (the scalar path and the ray tracer), [`LANES`](crate::simd::LANES) of them at
//! once ([`F32s`], the SIMD path and the ray tracer's triangles a leaf at a time,
//! `crate::trace::triangle_lanes`), second-order jets (fast Phong's Taylor expansions,
//! `crate::shade::jet`), and `f64` (the shadow verdicts' bounds on a whole triangle,
//! `crate::shadow::verdict`, and the watertight triangle test's exact-sign fallback,
//! `crate::trace::triangle`) — as pbrt-v4 writes its scattering functions once for every
//! integrator.
//!
//! [`Real`] is the arithmetic a law needs of a number: `+ − ×`, `1/x`, `min`, and
//! comparisons giving a [`Real::Mask`] (a `bool`, a lane mask); [`Vector`] that of its
//! 3-vectors: dot products and normalisation. Each type keeps its own rounding: `f32`
//! divides by the length, [`F32s`] normalises by `rsqrt` with a Newton step (the SIMD
//! path's one approximation), a jet carries its derivatives through the chain rule.

use crate::simd::{F32s, Mask, Vec3s};
use glam::{DVec3, Vec3};
use std::ops::{Add, BitAnd, BitOr, Mul, Neg, Not, Sub};

/// A number type a law of the model is evaluated in.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// Where a condition holds: one `bool`, or a mask of lanes.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// A 3-vector of this type (a point, a direction, an RGB intensity).
    type V: Vector<S = Self>;

    /// The constant `v`.
    fn splat(v: f32) -> Self;
    /// `1/x`.
    fn recip(self) -> Self;
    /// The smaller of the two.
    fn min(self, other: Self) -> Self;
    /// `self > other`.
    fn gt(self, other: Self) -> Self::Mask;
    /// `self < other`.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self ≤ other`.
    fn le(self, other: Self) -> Self::Mask;
    /// Everywhere.
    fn all() -> Self::Mask;
    /// Whether the mask holds anywhere.
    fn any(m: Self::Mask) -> bool;
    /// `a` where `m` holds, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

/// A 3-vector of a [`Real`] type.
pub trait Vector: Copy + Add<Output = Self> + Sub<Output = Self> + Neg<Output = Self> {
    /// Its components' type.
    type S: Real<V = Self>;

    /// The constant vector `v`.
    fn splat(v: Vec3) -> Self;
    /// `self · o`.
    fn dot(self, o: Self) -> Self::S;
    /// `self · o` for a constant `o`.
    fn dot_splat(self, o: Vec3) -> Self::S;
    /// `s self`.
    fn scale(self, s: Self::S) -> Self;
    /// `(v/|v|, |v|)`; where `|v|` is 0 the direction is meaningless, and the caller masks it.
    fn unit_and_length(self) -> (Self, Self::S);
    /// `v/|v|`, or zero where `|v|` is 0 or not finite.
    fn normalize_or_zero(self) -> Self;
}

impl Real for f32 {
    type Mask = bool;
    type V = Vec3;

    #[inline(always)]
    fn splat(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn recip(self) -> f32 {
        1.0 / self
    }
    #[inline(always)]
    fn min(self, other: f32) -> f32 {
        f32::min(self, other)
    }
    #[inline(always)]
    fn gt(self, other: f32) -> bool {
        self > other
    }
    #[inline(always)]
    fn lt(self, other: f32) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: f32) -> bool {
        self <= other
    }
    #[inline(always)]
    fn all() -> bool {
        true
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: f32, b: f32) -> f32 {
        if m {
            a
        } else {
            b
        }
    }
}

impl Vector for Vec3 {
    type S = f32;

    #[inline(always)]
    fn splat(v: Vec3) -> Vec3 {
        v
    }
    #[inline(always)]
    fn dot(self, o: Vec3) -> f32 {
        Vec3::dot(self, o)
    }
    #[inline(always)]
    fn dot_splat(self, o: Vec3) -> f32 {
        Vec3::dot(self, o)
    }
    #[inline(always)]
    fn scale(self, s: f32) -> Vec3 {
        self * s
    }
    #[inline(always)]
    fn unit_and_length(self) -> (Vec3, f32) {
        let d = self.length();
        (self / d, d)
    }
    #[inline(always)]
    fn normalize_or_zero(self) -> Vec3 {
        Vec3::normalize_or_zero(self)
    }
}

impl Real for F32s {
    type Mask = Mask;
    type V = Vec3s;

    #[inline(always)]
    fn splat(v: f32) -> Self {
        F32s::splat(v)
    }
    #[inline(always)]
    fn recip(self) -> F32s {
        F32s::splat(1.0) / self
    }
    #[inline(always)]
    fn min(self, other: F32s) -> F32s {
        F32s::min(self, other)
    }
    #[inline(always)]
    fn gt(self, other: F32s) -> Mask {
        F32s::gt(self, other)
    }
    #[inline(always)]
    fn lt(self, other: F32s) -> Mask {
        F32s::lt(self, other)
    }
    #[inline(always)]
    fn le(self, other: F32s) -> Mask {
        F32s::le(self, other)
    }
    #[inline(always)]
    fn all() -> Mask {
        Mask::all_set()
    }
    #[inline(always)]
    fn any(m: Mask) -> bool {
        m.any()
    }
    #[inline(always)]
    fn select(m: Mask, a: F32s, b: F32s) -> F32s {
        m.select(a, b)
    }
}

impl Vector for Vec3s {
    type S = F32s;

    #[inline(always)]
    fn splat(v: Vec3) -> Vec3s {
        Vec3s::splat(v)
    }
    #[inline(always)]
    fn dot(self, o: Vec3s) -> F32s {
        Vec3s::dot(self, o)
    }
    #[inline(always)]
    fn dot_splat(self, o: Vec3) -> F32s {
        Vec3s::dot_splat(self, o)
    }
    #[inline(always)]
    fn scale(self, s: F32s) -> Vec3s {
        Vec3s::scale(self, s)
    }
    #[inline(always)]
    fn unit_and_length(self) -> (Vec3s, F32s) {
        self.normalize_and_length()
    }
    #[inline(always)]
    fn normalize_or_zero(self) -> Vec3s {
        Vec3s::normalize_or_zero(self)
    }
}

/// A number type of plain `f32` values, one or in lanes: a law with no form in [`Real`]'s
/// arithmetic (the Fresnel reflectance, with its square roots and branches) is applied
/// to each value by its one scalar definition. (Jets are not: a jet's value would lose
/// its derivatives; fast Phong expands the law's argument and applies it per pixel.)
pub trait Lanewise: Real {
    /// The three channels `f(x)` of each value `x`, as a vector.
    fn per_lane(self, f: impl Fn(f32) -> [f32; 3]) -> Self::V;
}

impl Lanewise for f32 {
    #[inline(always)]
    fn per_lane(self, f: impl Fn(f32) -> [f32; 3]) -> Vec3 {
        Vec3::from_array(f(self))
    }
}

impl Lanewise for F32s {
    #[inline(always)]
    fn per_lane(self, f: impl Fn(f32) -> [f32; 3]) -> Vec3s {
        let values = self.to_array().map(f);
        let channel = |c: usize| F32s::from_array(std::array::from_fn(|k| values[k][c]));
        Vec3s { x: channel(0), y: channel(1), z: channel(2) }
    }
}

impl Real for f64 {
    type Mask = bool;
    type V = DVec3;

    #[inline(always)]
    fn splat(v: f32) -> Self {
        v as f64
    }
    #[inline(always)]
    fn recip(self) -> f64 {
        1.0 / self
    }
    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
    #[inline(always)]
    fn gt(self, other: f64) -> bool {
        self > other
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: f64) -> bool {
        self <= other
    }
    #[inline(always)]
    fn all() -> bool {
        true
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
}

impl Vector for DVec3 {
    type S = f64;

    #[inline(always)]
    fn splat(v: Vec3) -> DVec3 {
        v.as_dvec3()
    }
    #[inline(always)]
    fn dot(self, o: DVec3) -> f64 {
        DVec3::dot(self, o)
    }
    #[inline(always)]
    fn dot_splat(self, o: Vec3) -> f64 {
        DVec3::dot(self, o.as_dvec3())
    }
    #[inline(always)]
    fn scale(self, s: f64) -> DVec3 {
        self * s
    }
    #[inline(always)]
    fn unit_and_length(self) -> (DVec3, f64) {
        let d = self.length();
        (self / d, d)
    }
    #[inline(always)]
    fn normalize_or_zero(self) -> DVec3 {
        DVec3::normalize_or_zero(self)
    }
}
