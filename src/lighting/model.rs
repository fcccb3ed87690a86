//! The complete local illumination model with many lights.
//!
//! `I = k_a I_a + Σ_i f(d_i) I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]`, plus the material's
//! emission `K_e` (zero unless a file gives it), which shines unlit. With a material's
//! `specular_fresnel`, `k_s` is the lecture's `w(θ)` normalised, `k_s w(θ_i)/w(0)`
//! ([`HighlightFresnel`]).
//!
//! Evaluation is split in two: per material (per frame) the products `k_a I_a`,
//! `k_d I_li` and `k_s I_li` are formed once ([`Surface`]); per point only the geometric
//! factors `f(d_i)`, `N·L_i` and `(N·H_i)^n_s` remain. The spectral colour form supplies
//! its own products (summed over wavelength) through [`Surface::from_terms`].

use super::fresnel::HighlightFresnel;
use super::real::{Lanewise, Real, Vector};
use super::specular;
use super::{Light, Material, ReflectionModel, Rgb};
use glam::Vec3;

/// Which specular term the model uses (`specular = "blinn" | "phong"`, `--specular`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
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
    /// `w(θ)/w(0)` on `k_s`, if the material asks for it (`specular_fresnel`).
    pub fresnel: Option<HighlightFresnel>,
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
            fresnel: m.highlight_fresnel(),
            constant: (m.model == ReflectionModel::Constant).then_some(m.k_d + m.emission),
        }
    }

    /// `I` at point `p`, unit normal `n`, unit view direction `v` (surface to eye), with
    /// the powers by `powf`: the exact model, the reference of every renderer.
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
        self.sum(&Exact(self), p, n, v, true, |i, p, _| visible(i, p))
    }

    /// The model at points `p` (unit normals `n`, unit view directions `v`), in any number
    /// type, with the powers from `powers`:
    ///
    /// `I = k_a I_a + Σ_i f(d_i) cos^p γ_i I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]`
    /// (or `(V·R_i)^n_s`; `k_s w(θ_i)/w(0)` with [`Surface::fresnel`]), light `i`'s term scaled by `visible(i, p, lit)` in `[0, 1]`.
    /// Only the points of `wanted` count (the others may hold anything); `visible` is
    /// asked only where light `i` reaches a wanted point on its lit side (`lit`), and its
    /// value elsewhere is ignored. Every renderer evaluates the model through this.
    #[inline(always)]
    pub fn sum<V: Vector<S: Lanewise>, P: Powers<V::S>>(
        &self,
        powers: &P,
        p: V,
        n: V,
        v: V,
        wanted: Mask<V>,
        visible: impl Fn(usize, V, Mask<V>) -> V::S,
    ) -> V {
        if let Some(c) = self.constant {
            return V::splat(c);
        }
        let mut i = V::splat(self.ambient);
        for (k, (light, t)) in self.lights.iter().zip(&self.terms).enumerate() {
            if let Some(term) = self.term(powers, (k, light, t), (p, n, v), wanted, &visible) {
                i = i + term;
            }
        }
        i
    }

    /// Light `k`'s term of [`Surface::sum`], `f(d) I_l [k_d (N·L) + k_s (N·H)^n_s]` times
    /// its visibility, or `None` where it lights no wanted point.
    #[inline(always)]
    pub fn direct<V: Vector<S: Lanewise>, P: Powers<V::S>>(
        &self,
        powers: &P,
        k: usize,
        pnv: (V, V, V),
        wanted: Mask<V>,
        visible: &impl Fn(usize, V, Mask<V>) -> V::S,
    ) -> Option<V> {
        let light = (k, &self.lights[k], &self.terms[k]);
        self.term(powers, light, pnv, wanted, visible)
    }

    /// [`Surface::direct`] for light `k` with its products `t`.
    #[inline(always)]
    fn term<V: Vector<S: Lanewise>, P: Powers<V::S>>(
        &self,
        powers: &P,
        (k, light, t): (usize, &Light, &LightTerms),
        (p, n, v): (V, V, V),
        wanted: Mask<V>,
        visible: &impl Fn(usize, V, Mask<V>) -> V::S,
    ) -> Option<V> {
        if t.kd_il == Rgb::ZERO && (!self.specular || t.ks_il == Rgb::ZERO) {
            return None; // k_d I_l = k_s I_l = 0 (clear glass): no term, no visibility to ask
        }
        let zero = V::S::splat(0.0);
        let a = light.arrival(p, |c| powers.spot(k, c));
        let n_dot_l = n.dot(a.l);
        let lit = wanted & a.reach & n_dot_l.gt(zero);
        if !V::S::any(lit) {
            return None;
        }
        let f = V::S::select(lit, a.factor * visible(k, p, lit), zero);
        if !V::S::any(lit & f.gt(zero)) {
            return None; // in shadow: no specular power to take
        }
        let mut colour = V::splat(t.kd_il).scale(n_dot_l);
        if self.specular {
            let spec = powers.specular(specular::cos_phi(self.form, n, a.l, v));
            let ks_il = match &self.fresnel {
                None => V::splat(t.ks_il),
                Some(w) => w.scale(t.ks_il, specular::cos_theta(self.form, n, a.l, v)),
            };
            colour = colour + ks_il.scale(spec);
        }
        Some(colour.scale(f))
    }
}

/// Where a condition holds, for points of the vector type `V`.
pub type Mask<V> = <<V as Vector>::S as Real>::Mask;

/// How an evaluator raises the model's cosines to their powers: `cos^n_s φ` and each
/// spot's `cos^p γ` — by `powf` ([`Exact`]) or by table ([`crate::lighting::TabledSurface`]).
pub trait Powers<T: Real> {
    /// `cos^n_s φ` for `c = cos φ`: 0 for `c ≤ 0`, `c` clamped to 1.
    fn specular(&self, c: T) -> T;
    /// Light `k`'s `cos^p γ` for `c = cos γ` (asked only of spots with `p ≠ 0`, and used
    /// only where `c > 0`).
    fn spot(&self, k: usize, c: T) -> T;
}

/// The powers of a surface by `powf`: the exact model.
pub struct Exact<'s, 'a>(pub &'s Surface<'a>);

impl Powers<f32> for Exact<'_, '_> {
    #[inline]
    fn specular(&self, c: f32) -> f32 {
        specular::cos_power(c, self.0.n_s)
    }
    #[inline]
    fn spot(&self, k: usize, c: f32) -> f32 {
        c.powf(self.0.lights[k].spot_exponent())
    }
}
