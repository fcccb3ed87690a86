//! Specular reflection: the Phong model `(V·R)^n_s` and its halfway-vector form `(N·H)^n_s`,
//! each written once for every number type ([`Vector`]: one point, SIMD lanes, jets).

use super::model::SpecularForm;
use super::real::{Real, Vector};
use glam::Vec3;

/// The direction of specular reflection, `R = 2(N·L)N − L` (unit when `N` and `L` are).
#[inline(always)]
pub fn reflect<V: Vector>(n: V, l: V) -> V {
    n.scale(V::S::splat(2.0) * n.dot(l)) - l
}

/// The halfway vector `H = (L + V) / |L + V|`, the unit bisector of `L` and `V`.
/// When `L = −V` the bisector is undefined; `N`-independent zero is returned
/// so that the specular term vanishes.
#[inline(always)]
pub fn halfway<V: Vector>(l: V, v: V) -> V {
    (l + v).normalize_or_zero()
}

/// `cos φ` of the specular term: `N·H` (the halfway form) or `V·R` (Phong's own form).
#[inline(always)]
pub fn cos_phi<V: Vector>(form: SpecularForm, n: V, l: V, v: V) -> V::S {
    match form {
        SpecularForm::Blinn => n.dot(halfway(l, v)),
        SpecularForm::Phong => v.dot(reflect(n, l)),
    }
}

/// `cos θ` of the highlight's Fresnel weight `w(θ)`, `θ` the angle of incidence on the
/// surface that mirrors `L` into `V`: for the halfway form the microfacets of normal `H`,
/// `cos θ = L·H` (`= V·H`); for Phong's form the surface itself, `cos θ = N·L`. At the
/// highlight's peak (`H = N`, or `R = V`) the two agree.
#[inline(always)]
pub fn cos_theta<V: Vector>(form: SpecularForm, n: V, l: V, v: V) -> V::S {
    match form {
        SpecularForm::Blinn => l.dot(halfway(l, v)),
        SpecularForm::Phong => n.dot(l),
    }
}

/// `cos^n_s φ` for `cos φ = c`, taken as 0 for `c ≤ 0` (φ beyond 90°); `c` is clamped to 1
/// against rounding (unit vectors can give `1 + ε`).
#[inline]
pub fn cos_power(c: f32, n_s: f32) -> f32 {
    if c <= 0.0 {
        0.0
    } else {
        c.min(1.0).powf(n_s)
    }
}

/// The Phong specular factor `(V·R)^n_s`, 0 where `N·L ≤ 0` (the light is behind the surface).
#[inline]
pub fn phong(n: Vec3, l: Vec3, v: Vec3, n_s: f32) -> f32 {
    specular(SpecularForm::Phong, n, l, v, n_s)
}

/// The halfway-vector (Blinn) specular factor `(N·H)^n_s`, 0 where `N·L ≤ 0`.
#[inline]
pub fn blinn(n: Vec3, l: Vec3, v: Vec3, n_s: f32) -> f32 {
    specular(SpecularForm::Blinn, n, l, v, n_s)
}

/// `cos^n_s φ` of `form`, 0 where `N·L ≤ 0`.
fn specular(form: SpecularForm, n: Vec3, l: Vec3, v: Vec3, n_s: f32) -> f32 {
    if n.dot(l) <= 0.0 {
        return 0.0;
    }
    cos_power(cos_phi(form, n, l, v), n_s)
}
