//! The illumination model of the lecture, one small module per term.
//!
//! Every quantity is a linear, unclamped float intensity per channel ([`Rgb`]);
//! clamping happens only at output (see [`crate::output`]).
//!
//! | module | lecture section | equation |
//! |---|---|---|
//! | [`ambient`] | Basic illumination model | `k_a I_a` |
//! | [`diffuse`] | Lambertian reflectors | `k_d I_l (N·L)` |
//! | [`specular`] | Phong model | `k_s I_l (V·R)^n_s`, `k_s I_l (N·H)^n_s` |
//! | [`attenuation`] | Intensity attenuation | `f(d) = min(1, 1/(a0 + a1 d + a2 d²))` |
//! | [`fresnel`] | Phong model: `w(θ)` | Fresnel reflectance of dielectrics and conductors |
//! | [`spot`] | Warn model | `I_l cos^p γ`, cone, flaps |
//! | [`light`] | Light sources | point, directional, spot |
//! | [`area`] | Light sources: distributed | `∫ L cos θ_l cos θ_s / d² dA` by `n²` stratified point lights |
//! | [`mirror`] | Light sources: reflecting surfaces | `I_refl = I_local + k_r w(θ_i) I(R)`, `R = 2(N·V)N − V` |
//! | [`colour`] | Colour consideration | per-channel `k`, or scalar `k` with `S_d`, `S_s` |
//! | [`model`] | Multiple light sources | `I = k_a I_a + Σ f(d_i) I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]` |
//! | [`tabled`] | (the same, per pixel) | the model with its powers read from tables |
//!
//! Each law is written once, generic over the number type it is evaluated in ([`real`]:
//! one value, SIMD lanes, second-order jets), and every renderer evaluates the model
//! through [`Surface::sum`].

pub mod ambient;
pub mod area;
pub mod attenuation;
pub mod colour;
pub mod diffuse;
pub mod fresnel;
pub mod light;
pub mod material;
pub mod mirror;
pub mod model;
pub mod pow_table;
pub mod real;
pub mod specular;
pub mod spot;
pub mod tabled;

/// A linear intensity per channel (R, G, B). Not clamped until output.
pub type Rgb = glam::Vec3;

pub use light::{Incident, Light, ShadowSettings, Source};
pub use material::{Material, ReflectionModel, SpecularFresnel};
pub use model::{Exact, Illumination, LightTerms, Powers, SpecularForm, Surface};
pub use real::{Lanewise, Real, Vector};
pub use tabled::TabledSurface;
