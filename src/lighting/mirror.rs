//! Reflecting light sources: what the mirror direction sees lights the surface.
//!
//! `I_refl = I_local + W_R I(R)`, `R = 2(N·V)N − V` ([`direction`]), with the mirror
//! weight `W_R = k_r w(θ_i)` ([`weight`]): `w = 1` unless the material's `fresnel`, then
//! `w(θ_i) = F`, the Fresnel reflectance of the interface (`cos θ_i = N·V`,
//! [`reflectance`]). A Fresnel material with `η = 1` defines no dielectric interface (it
//! would reflect nothing); its weight is Schlick's curve through `k_r` at normal
//! incidence, `k_r + (1 − k_r)(1 − cos θ_i)^5` (the MTL specification's `Fr(N·V, Ks)`).
//!
//! One law for both renderers: the ray tracer traces `I(R)` (`trace::integrator`), the
//! rasterizer reads it from an environment map rendered at the object's centre
//! ([`crate::shade::environment`]).

use super::{fresnel, specular, Material, Rgb};
use glam::Vec3;

/// The mirror direction `R = 2(N·V)N − V` (unit when `N` and `V` are).
#[inline]
pub fn direction(n: Vec3, v: Vec3) -> Vec3 {
    specular::reflect(n, v)
}

/// `w(θ_i)` of the interface from `η_i` into `η_t`: the exact Fresnel reflectance
/// ([`fresnel::dielectric`]), or Schlick's approximation ([`fresnel::schlick`]) if
/// `schlick` (`[trace] schlick`).
#[inline]
pub fn reflectance(cos_i: f32, eta_i: f32, eta_t: f32, schlick: bool) -> f32 {
    if schlick {
        fresnel::schlick(cos_i, eta_i, eta_t)
    } else {
        fresnel::dielectric(cos_i, eta_i, eta_t)
    }
}

/// The mirror weight `W_R`: `k_r`, times `w(θ_i) = f` for a Fresnel material (see the
/// module notes for `η = 1`).
#[inline]
pub fn weight(m: &Material, cos_i: f32, f: f32) -> Rgb {
    if !m.fresnel || m.k_r == Rgb::ZERO {
        return m.k_r;
    }
    if m.eta != 1.0 {
        return m.k_r * f;
    }
    let g = (1.0 - cos_i).clamp(0.0, 1.0).powi(5);
    m.k_r + (Rgb::ONE - m.k_r) * g
}
