//! The complete local illumination model with many lights.
//!
//! `I = k_a I_a + Σ_i f(d_i) I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]`, plus the material's
//! emission `K_e` (zero unless a file gives it), which shines unlit.
//!
//! Evaluation is split in two: per material (per frame) the products `k_a I_a`,
//! `k_d I_li` and `k_s I_li` are formed once ([`Surface`]); per point only the geometric
//! factors `f(d_i)`, `N·L_i` and `(N·H_i)^n_s` remain. The spectral colour form supplies
//! its own products (summed over wavelength) through [`Surface::from_terms`].

use super::specular;
use super::{Light, Material, ReflectionModel, Rgb};
use glam::Vec3;

/// Which specular term the model uses (`specular = "blinn" | "phong"`, `--specular`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SpecularForm {
    /// `k_s I_l (N·H)^n_s`, `H = (L + V)/|L + V|`: the halfway vector.
    #[default]
    Blinn,
    /// `k_s I_l (V·R)^n_s`, `R = 2(N·L)N − L`: Phong's own form.
    Phong,
}

/// The lights of a scene with the model's settings.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Illumination {
    /// `I_a`, the ambient level.
    pub i_a: Rgb,
    /// The light sources.
    pub lights: Vec<Light>,
    /// `(V·R)` or `(N·H)`.
    pub form: SpecularForm,
}

impl Illumination {
    /// The model prepared for one material.
    pub fn surface(&self, m: &Material) -> Surface<'_> {
        let terms = self
            .lights
            .iter()
            .map(|l| LightTerms { kd_il: m.k_d * l.intensity, ks_il: m.k_s * l.intensity })
            .collect();
        Surface::from_terms(self, m, m.k_a * self.i_a, terms)
    }

    /// The intensity leaving `p` with unit normal `n` toward the unit direction `v`
    /// (surface to eye). Convenience for one-off evaluations; renderers use [`Surface`].
    pub fn eval(&self, m: &Material, p: Vec3, n: Vec3, v: Vec3) -> Rgb {
        self.surface(m).eval(p, n, v)
    }
}

/// One light's products with a material: `k_d I_l` and `k_s I_l`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerms {
    /// `k_d I_l` per channel.
    pub kd_il: Rgb,
    /// `k_s I_l` per channel.
    pub ks_il: Rgb,
}

/// The model prepared for one material: per-light products formed, geometry pending.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface<'a> {
    /// The light sources.
    pub lights: &'a [Light],
    /// Per-light products, parallel to `lights`.
    pub terms: Vec<LightTerms>,
    /// `k_a I_a` plus emission: what the surface shows unlit.
    pub ambient: Rgb,
    /// `n_s`.
    pub n_s: f32,
    /// `(V·R)` or `(N·H)`.
    pub form: SpecularForm,
    /// Whether the specular term applies at all.
    pub specular: bool,
    /// `illum 0`: the constant colour, if the material is unlit.
    pub constant: Option<Rgb>,
}

impl<'a> Surface<'a> {
    /// A surface from ready-made products (`ka_ia = k_a I_a`, one [`LightTerms`] per light).
    pub fn from_terms(
        illum: &'a Illumination,
        m: &Material,
        ka_ia: Rgb,
        terms: Vec<LightTerms>,
    ) -> Self {
        let specular =
            m.model == ReflectionModel::Full && terms.iter().any(|t| t.ks_il != Rgb::ZERO);
        Surface {
            lights: &illum.lights,
            terms,
            ambient: ka_ia + m.emission,
            n_s: m.n_s,
            form: illum.form,
            specular,
            constant: (m.model == ReflectionModel::Constant).then_some(m.k_d + m.emission),
        }
    }

    /// `I` at point `p`, unit normal `n`, unit view direction `v` (surface to eye).
    #[inline]
    pub fn eval(&self, p: Vec3, n: Vec3, v: Vec3) -> Rgb {
        self.eval_with(p, n, v, |_, _| 1.0)
    }

    /// As [`Surface::eval`], with `visible(i, p)` in `[0, 1]` scaling light `i`'s direct
    /// contribution (1: lit, 0: in shadow).
    #[inline]
    pub fn eval_with(
        &self,
        p: Vec3,
        n: Vec3,
        v: Vec3,
        visible: impl Fn(usize, Vec3) -> f32,
    ) -> Rgb {
        if let Some(c) = self.constant {
            return c;
        }
        let mut i = self.ambient;
        for (index, (light, t)) in self.lights.iter().zip(&self.terms).enumerate() {
            let Some(inc) = light.incident(p) else { continue };
            let n_dot_l = n.dot(inc.l);
            if n_dot_l <= 0.0 {
                continue;
            }
            let lit = inc.factor * visible(index, p);
            if lit <= 0.0 {
                continue;
            }
            i += lit * self.direct(t, n, inc.l, v, n_dot_l);
        }
        i
    }

    /// One light's `k_d I_l (N·L) + k_s I_l (spec)^n_s`, for `N·L > 0`.
    #[inline]
    pub fn direct(&self, t: &LightTerms, n: Vec3, l: Vec3, v: Vec3, n_dot_l: f32) -> Rgb {
        let diffuse = t.kd_il * n_dot_l;
        if !self.specular {
            return diffuse;
        }
        let spec = match self.form {
            SpecularForm::Phong => specular::cos_power(v.dot(specular::reflect(n, l)), self.n_s),
            SpecularForm::Blinn => specular::cos_power(n.dot(specular::halfway(l, v)), self.n_s),
        };
        diffuse + t.ks_il * spec
    }
}
