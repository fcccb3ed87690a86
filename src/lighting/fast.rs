//! The per-pixel evaluator of the model: the same equation as [`Surface::eval`] (the
//! scalar reference), with the powers `(N·H)^n_s` and the spot's `cos^p γ` read from
//! tables and each light's distance computed once. Its difference from the reference is
//! bounded by the tables' interpolation error (see [`PowTable`]) and tested.

use super::pow_table::PowTable;
use super::specular::{halfway, reflect};
use super::{Light, LightTerms, Rgb, Source, SpecularForm, Surface};
use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;

/// [`Surface`] with power tables, for the inner loops.
pub struct FastSurface<'a> {
    lights: &'a [Light],
    terms: Vec<LightTerms>,
    ambient: Rgb,
    form: SpecularForm,
    constant: Option<Rgb>,
    specular: Option<PowTable>,
    spot: Vec<Option<PowTable>>,
}

impl<'a> FastSurface<'a> {
    /// Tables for `surface`'s `n_s` and each spotlight's exponent.
    pub fn new(surface: &Surface<'a>) -> Self {
        let spot = surface
            .lights
            .iter()
            .map(|l| match &l.source {
                Source::Spot { warn, .. } if warn.exponent != 0.0 => {
                    Some(PowTable::new(warn.exponent))
                }
                _ => None,
            })
            .collect();
        FastSurface {
            lights: surface.lights,
            terms: surface.terms.clone(),
            ambient: surface.ambient,
            form: surface.form,
            constant: surface.constant,
            specular: surface.specular.then(|| PowTable::new(surface.n_s)),
            spot,
        }
    }

    /// `I = k_a I_a + Σ_i f(d_i) I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]` at `p`, unit normal
    /// `n`, unit direction to the eye `v`.
    ///
    /// The evaluation chain is `inline(always)`: inside a shader's per-pixel `shade` LLVM
    /// otherwise outlines it once the rasterizer's loop inlines `shade` (measured: Phong
    /// 50% slower on the benchmark sphere).
    #[inline(always)]
    pub fn eval(&self, p: Vec3, n: Vec3, v: Vec3) -> Rgb {
        // The constant visibility folds away: this compiles to the loop without it.
        self.eval_with(p, n, v, |_, _| 1.0)
    }

    /// As [`FastSurface::eval`], with `visible(i, p)` in `[0, 1]` scaling light `i`'s
    /// direct term (1: lit, 0: in shadow), as [`Surface::eval_with`] does. It is asked only
    /// for lights that reach `p` on the lit side (`N·L_i > 0`).
    #[inline(always)]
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
        for (k, light) in self.lights.iter().enumerate() {
            let Some((l, factor)) = self.incident(k, light, p) else { continue };
            let n_dot_l = n.dot(l);
            if n_dot_l <= 0.0 {
                continue;
            }
            let lit = visible(k, p);
            if lit <= 0.0 {
                continue;
            }
            let t = &self.terms[k];
            i += (factor * lit) * (t.kd_il * n_dot_l + t.ks_il * self.specular_factor(n, l, v));
        }
        i
    }

    /// Light `k`'s direct term alone, `f(d) I_l [k_d (N·L) + k_s (N·H)^n_s]` (zero where
    /// it does not reach `p` or `N·L ≤ 0`, and for a constant-colour surface).
    #[inline]
    pub fn light_term(&self, k: usize, p: Vec3, n: Vec3, v: Vec3) -> Rgb {
        if self.constant.is_some() {
            return Rgb::ZERO;
        }
        let Some((l, factor)) = self.incident(k, &self.lights[k], p) else { return Rgb::ZERO };
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 {
            return Rgb::ZERO;
        }
        let t = &self.terms[k];
        factor * (t.kd_il * n_dot_l + t.ks_il * self.specular_factor(n, l, v))
    }

    /// What the surface shows unlit: `k_a I_a` plus emission (the constant colour of an
    /// `illum 0` surface).
    #[inline]
    pub fn unlit(&self) -> Rgb {
        self.constant.unwrap_or(self.ambient)
    }

    /// Whether the surface is a constant colour (`illum 0`): no light, so no shadow.
    pub fn is_constant(&self) -> bool {
        self.constant.is_some()
    }

    /// `(N·H)^n_s` or `(V·R)^n_s` by table (0 without a specular term).
    #[inline(always)]
    fn specular_factor(&self, n: Vec3, l: Vec3, v: Vec3) -> f32 {
        let Some(table) = &self.specular else { return 0.0 };
        match self.form {
            SpecularForm::Blinn => table.eval(n.dot(halfway(l, v))),
            SpecularForm::Phong => table.eval(v.dot(reflect(n, l))),
        }
    }

    /// `L` and `f(d) cos^p γ` for light `k` at `p`, or `None` outside a spot.
    #[inline(always)]
    fn incident(&self, k: usize, light: &Light, p: Vec3) -> Option<(Vec3, f32)> {
        match &light.source {
            Source::Directional { direction } => Some((-*direction, 1.0)),
            Source::Point { position, attenuation } => {
                let to_light = *position - p;
                let d = to_light.length();
                (d > 0.0).then(|| (to_light / d, attenuation.eval(d)))
            }
            Source::Spot { position, attenuation, warn } => {
                let to_light = *position - p;
                let d = to_light.length();
                if d <= 0.0 {
                    return None;
                }
                let l = to_light / d;
                let cos_gamma = -l.dot(warn.frame.z);
                let outside_cone = warn.cos_cone.is_some_and(|c| cos_gamma < c);
                if outside_cone || !warn.within_flaps(-to_light) {
                    return None;
                }
                let spot = match &self.spot[k] {
                    None => 1.0,
                    Some(_) if cos_gamma <= 0.0 => return None,
                    Some(t) => t.eval(cos_gamma),
                };
                Some((l, attenuation.eval(d) * spot))
            }
        }
    }

    /// `I = k_a I_a + Σ_i f(d_i) I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]` (or `(V·R_i)^n_s`)
    /// for [`crate::simd::LANES`] pixels at once, one per lane: [`FastSurface::eval_with`]
    /// with the unit vectors `L`, `H` normalised by [`F32s::rsqrt`] (`tests/integration/wide.rs` bounds
    /// the difference). Only the lanes of `wanted` are meaningful (the others may hold
    /// anything); `visible(i, p, lit)` is asked only for wanted lanes where light `i`
    /// reaches on the lit side (the lanes of `lit`), and its other lanes are ignored.
    #[inline(always)]
    pub fn eval_with_wide(
        &self,
        p: Vec3s,
        n: Vec3s,
        v: Vec3s,
        wanted: Mask,
        visible: impl Fn(usize, Vec3s, Mask) -> F32s,
    ) -> Vec3s {
        if let Some(c) = self.constant {
            return Vec3s::splat(c);
        }
        let zero = F32s::splat(0.0);
        let mut i = Vec3s::splat(self.ambient);
        for (k, light) in self.lights.iter().enumerate() {
            let (l, factor, reach) = self.incident_wide(k, light, p);
            let n_dot_l = n.dot(l);
            let lit = wanted & reach & n_dot_l.gt(zero);
            if !lit.any() {
                continue;
            }
            let f = lit.select(factor * visible(k, p, lit), zero);
            let specular = self.specular_factor_wide(n, l, v);
            let t = &self.terms[k];
            // Channel by channel as the scalar `f · (k_d I_l (N·L) + k_s I_l (N·H)^n_s)`.
            let channel =
                |kd: f32, ks: f32| (F32s::splat(kd) * n_dot_l + F32s::splat(ks) * specular) * f;
            i += Vec3s {
                x: channel(t.kd_il.x, t.ks_il.x),
                y: channel(t.kd_il.y, t.ks_il.y),
                z: channel(t.kd_il.z, t.ks_il.z),
            };
        }
        i
    }

    /// `(N·H)^n_s` or `(V·R)^n_s` in all lanes.
    #[inline(always)]
    fn specular_factor_wide(&self, n: Vec3s, l: Vec3s, v: Vec3s) -> F32s {
        let Some(table) = &self.specular else { return F32s::splat(0.0) };
        match self.form {
            SpecularForm::Blinn => table.eval_wide(n.dot((l + v).normalize_or_zero())),
            SpecularForm::Phong => {
                let r = n.scale(F32s::splat(2.0) * n.dot(l)) - l;
                table.eval_wide(v.dot(r))
            }
        }
    }

    /// `L`, `f(d) cos^p γ` and where light `k` reaches, in all lanes.
    #[inline(always)]
    fn incident_wide(&self, k: usize, light: &Light, p: Vec3s) -> (Vec3s, F32s, Mask) {
        let zero = F32s::splat(0.0);
        match &light.source {
            Source::Directional { direction } => {
                (Vec3s::splat(-*direction), F32s::splat(1.0), Mask::all_set())
            }
            Source::Point { position, attenuation } => {
                let (l, d) = (Vec3s::splat(*position) - p).normalize_and_length();
                (l, attenuation.eval_wide(d), d.gt(zero))
            }
            Source::Spot { position, attenuation, warn } => {
                let to_light = Vec3s::splat(*position) - p;
                let (l, d) = to_light.normalize_and_length();
                let cos_gamma = -l.dot_splat(warn.frame.z);
                let mut reach = d.gt(zero) & warn.within_flaps_wide(-to_light);
                if let Some(c) = warn.cos_cone {
                    reach = reach & !cos_gamma.lt(F32s::splat(c));
                }
                let spot = match &self.spot[k] {
                    None => F32s::splat(1.0),
                    Some(t) => {
                        reach = reach & !cos_gamma.le(zero);
                        t.eval_wide(cos_gamma)
                    }
                };
                (l, attenuation.eval_wide(d) * spot, reach)
            }
        }
    }
}
