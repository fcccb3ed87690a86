//! The angle-dependent specular-reflection coefficient `w(θ)` of the Phong model section,
//! `I_spec = w(θ) I_l cos^n_s φ`, as the Fresnel reflectance of the surface.
//!
//! The lecture's plot of `w(θ)` for various materials is this reflectance: nearly flat and
//! high for metals, low (≈ 4 % for glass) at normal incidence for dielectrics, and rising
//! to `w(90°) = 1` ("all incident light is reflected") at grazing incidence.
//!
//! - [`dielectric`]: exact, unpolarised, for real indices `η_i`, `η_t` (1 beyond the
//!   critical angle: total internal reflection).
//! - [`schlick`]: Schlick's approximation of the same.
//! - [`conductor`]: exact, unpolarised, for a complex index `η + iκ` seen from air,
//!   with published `(η, κ)` for four metals ([`GOLD`], [`SILVER`], [`COPPER`],
//!   [`ALUMINIUM`]).
//! - [`HighlightFresnel`]: `w(θ)/w(0)`, the factor on `k_s` of a material with
//!   `specular_fresnel`, in every shading method and the ray tracer.

use super::real::Lanewise;
use super::Rgb;

/// Exact unpolarised Fresnel reflectance of a dielectric interface.
///
/// Light arrives in the medium of index `η_i` at angle `θ_i` to the normal
/// (`cos_theta_i = cos θ_i`, its sign ignored) and meets the medium of index `η_t`.
/// With Snell's law `sin θ_t = (η_i/η_t) sin θ_i`:
///
/// `r_s = (η_i cos θ_i − η_t cos θ_t) / (η_i cos θ_i + η_t cos θ_t)`,
/// `r_p = (η_t cos θ_i − η_i cos θ_t) / (η_t cos θ_i + η_i cos θ_t)`,
/// `w(θ_i) = F = (r_s² + r_p²) / 2`.
///
/// At normal incidence `F = ((η_t − η_i)/(η_t + η_i))²`; `F → 1` at grazing incidence;
/// `F = 1` when `sin θ_t ≥ 1` (total internal reflection). Equal indices reflect nothing.
#[inline]
pub fn dielectric(cos_theta_i: f32, eta_i: f32, eta_t: f32) -> f32 {
    if eta_i == eta_t {
        return 0.0;
    }
    let cos_i = cos_theta_i.abs().min(1.0);
    let sin_t = eta_i / eta_t * (1.0 - cos_i * cos_i).max(0.0).sqrt();
    if sin_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let r_s = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    let r_p = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    0.5 * (r_s * r_s + r_p * r_p)
}

/// Schlick's approximation of [`dielectric`]:
/// `F ≈ R_0 + (1 − R_0)(1 − cos θ)^5`, `R_0 = ((η_i − η_t)/(η_i + η_t))²`.
///
/// `θ` is the angle on the optically thinner side: `θ_i` when `η_i ≤ η_t`, else the
/// refracted `θ_t` (and 1 under total internal reflection), so that the curve is exact at
/// 0° and at 90° on both sides of the interface.
#[inline]
pub fn schlick(cos_theta_i: f32, eta_i: f32, eta_t: f32) -> f32 {
    let r0 = ((eta_i - eta_t) / (eta_i + eta_t)).powi(2);
    let cos_i = cos_theta_i.abs().min(1.0);
    let cos = if eta_i <= eta_t {
        cos_i
    } else {
        let sin2_t = (eta_i / eta_t).powi(2) * (1.0 - cos_i * cos_i);
        if sin2_t >= 1.0 {
            return 1.0;
        }
        (1.0 - sin2_t).sqrt()
    };
    r0 + (1.0 - r0) * (1.0 - cos).powi(5)
}

/// Exact unpolarised Fresnel reflectance of a conductor of complex index `η + iκ`
/// (relative to the incident medium, air), at angle `θ` (`cos_theta_i = cos θ`).
///
/// With `a² + b² = √((η² − κ² − sin²θ)² + 4η²κ²)` and `a² = ½(a² + b² + η² − κ² − sin²θ)`:
///
/// `R_s = (a² + b² − 2a cos θ + cos²θ) / (a² + b² + 2a cos θ + cos²θ)`,
/// `R_p = R_s (a² + b² − 2a sin θ tan θ + sin²θ tan²θ) / (a² + b² + 2a sin θ tan θ + sin²θ tan²θ)`,
/// `w(θ) = (R_s + R_p) / 2`.
///
/// At normal incidence `w = ((η − 1)² + κ²)/((η + 1)² + κ²)`; `w(90°) = 1`; with `κ = 0`
/// it equals [`dielectric`]`(cos θ, 1, η)`. (The `R_p` ratio is evaluated multiplied
/// through by `cos²θ` so that grazing incidence needs no `tan 90°`.)
pub fn conductor(cos_theta_i: f32, eta: f32, k: f32) -> f32 {
    let cos = cos_theta_i.abs().min(1.0);
    if cos == 0.0 {
        return 1.0; // the grazing limit, also where a²+b² may vanish
    }
    let (cos2, sin2) = (cos * cos, 1.0 - cos * cos);
    let d = eta * eta - k * k - sin2;
    let a2_plus_b2 = (d * d + 4.0 * eta * eta * k * k).sqrt();
    let a = (0.5 * (a2_plus_b2 + d)).max(0.0).sqrt();
    let r_s = (a2_plus_b2 - 2.0 * a * cos + cos2) / (a2_plus_b2 + 2.0 * a * cos + cos2);
    // R_p / R_s, numerator and denominator multiplied by cos²θ.
    let p_num = a2_plus_b2 * cos2 - 2.0 * a * cos * sin2 + sin2 * sin2;
    let p_den = a2_plus_b2 * cos2 + 2.0 * a * cos * sin2 + sin2 * sin2;
    let r_p = r_s * p_num / p_den;
    0.5 * (r_s + r_p)
}

/// A metal's complex refractive index `η + iκ` at three wavelengths (≈ red, green, blue).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetalIndex {
    /// The metal's name.
    pub name: &'static str,
    /// The wavelengths in nm, red, green, blue.
    pub wavelength_nm: [f32; 3],
    /// `η` (real part) at each wavelength.
    pub eta: [f32; 3],
    /// `κ` (extinction coefficient) at each wavelength.
    pub k: [f32; 3],
}

impl MetalIndex {
    /// `w(θ)` per channel: [`conductor`] at each of the three wavelengths.
    pub fn reflectance(&self, cos_theta: f32) -> [f32; 3] {
        std::array::from_fn(|c| conductor(cos_theta, self.eta[c], self.k[c]))
    }
}

// Source of the four tables below: H.-J. Hagemann, W. Gudat and C. Kunz, "Optical constants
// from the far infrared to the x-ray region: Mg, Al, Cu, Ag, Au, Bi, C, and Al2O3",
// DESY report SR-74/7 (1974), doi:10.3204/PUBDB-2018-00701. The report tabulates by photon
// energy; the wavelengths are λ = 1239.84 nm·eV / E. Each entry is the tabulated point
// nearest 650 nm (R), 550 nm (G) and 450 nm (B) — no interpolation.

/// Gold (Au), Hagemann, Gudat & Kunz (1974), at 619.9, 563.5, 442.8 nm.
pub const GOLD: MetalIndex = MetalIndex {
    name: "gold",
    wavelength_nm: [619.9, 563.5, 442.8],
    eta: [0.487, 0.613, 1.826],
    k: [3.31, 2.64, 1.81],
};

/// Silver (Ag), Hagemann, Gudat & Kunz (1974), at 619.9, 495.9, 413.3 nm (the nearest
/// tabulated points; the table is sparse in the visible).
pub const SILVER: MetalIndex = MetalIndex {
    name: "silver",
    wavelength_nm: [619.9, 495.9, 413.3],
    eta: [0.269, 0.237, 0.226],
    k: [4.18, 3.09, 2.28],
};

/// Copper (Cu), Hagemann, Gudat & Kunz (1974), at 652.5, 539.1, 442.8 nm.
pub const COPPER: MetalIndex = MetalIndex {
    name: "copper",
    wavelength_nm: [652.5, 539.1, 442.8],
    eta: [0.214, 1.037, 1.169],
    k: [3.67, 2.59, 2.36],
};

/// Aluminium (Al), Hagemann, Gudat & Kunz (1974), at 619.9, 495.9, 413.3 nm.
pub const ALUMINIUM: MetalIndex = MetalIndex {
    name: "aluminium",
    wavelength_nm: [619.9, 495.9, 413.3],
    eta: [1.292, 0.771, 0.548],
    k: [7.28, 5.91, 5.00],
};

/// The four metals, for plots of `w(θ)`.
pub const METALS: [MetalIndex; 4] = [GOLD, SILVER, COPPER, ALUMINIUM];

/// Whose reflectance weights the highlight (`specular_fresnel` of a material): a
/// dielectric of index `η` seen from air, or a named metal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HighlightIndex {
    /// [`dielectric`]`(cos θ, 1, η)`, the same in every channel.
    Dielectric {
        /// `η`, the material's index of refraction (≠ 1: equal indices reflect nothing).
        eta: f32,
    },
    /// [`conductor`] at the metal's three wavelengths, one per channel.
    Conductor(MetalIndex),
}

/// The lecture's `w(θ)` in the specular term, normalised at normal incidence:
/// `I_spec = k_s (w(θ)/w(0)) I_l cos^n_s φ`, per channel.
///
/// Dividing by `w(0)` keeps `k_s` the highlight's coefficient at normal incidence, so a
/// material keeps its brightness there and gains the rise of `w` toward grazing incidence
/// (`w(90°) = 1`: for glass `1/w(0) = 25` times `k_s`). `θ` is the angle of incidence of
/// the light on the surface that reflects it toward the eye: for the halfway form the
/// facets of normal `H`, `cos θ = L·H`; for Phong's `(V·R)` the surface itself,
/// `cos θ = N·L` ([`crate::lighting::specular::cos_theta`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HighlightFresnel {
    /// The reflecting material's index.
    pub index: HighlightIndex,
    /// `w(0)` per channel.
    pub w_0: [f32; 3],
}

impl HighlightFresnel {
    /// The weight of `index`, `None` where `w(0) = 0` in some channel (a dielectric of
    /// `η = 1`: no interface, nothing to normalise by).
    pub fn new(index: HighlightIndex) -> Option<Self> {
        let w = HighlightFresnel { index, w_0: [1.0; 3] };
        let w_0 = w.reflectance(1.0);
        w_0.iter().all(|&w| w > 0.0).then_some(HighlightFresnel { index, w_0 })
    }

    /// `w(θ)` per channel for `cos_theta = cos θ`.
    #[inline]
    pub fn reflectance(&self, cos_theta: f32) -> [f32; 3] {
        match self.index {
            HighlightIndex::Dielectric { eta } => [dielectric(cos_theta, 1.0, eta); 3],
            HighlightIndex::Conductor(metal) => metal.reflectance(cos_theta),
        }
    }

    /// `w(θ)/w(0)` per channel for `cos_theta = cos θ`: the factor on `k_s`.
    #[inline]
    pub fn weight(&self, cos_theta: f32) -> [f32; 3] {
        let w = self.reflectance(cos_theta);
        std::array::from_fn(|c| w[c] / self.w_0[c])
    }

    /// `k w(θ)/w(0)` per channel at each value of `cos_theta` (one point, or lanes): the
    /// weighted specular product `k = k_s I_l` as the model's sum uses it.
    #[inline(always)]
    pub fn scale<T: Lanewise>(&self, k: Rgb, cos_theta: T) -> T::V {
        cos_theta.per_lane(|c| {
            let w = self.weight(c);
            [k.x * w[0], k.y * w[1], k.z * w[2]]
        })
    }
}
