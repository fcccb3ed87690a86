//! The model with its powers read from tables: [`TabledSurface`], what every shading
//! method evaluates per pixel. The equation is [`Surface::sum`]'s, the same code as the
//! exact reference ([`Surface::eval`]); only `(N·H)^n_s` and each spot's `cos^p γ` are
//! raised by a [`PowTable`] prepared once per frame for the material (and each spot) —
//! by repeated squaring for a whole exponent, else from a table — instead of by `powf`.
//! The difference from the reference is bounded by those forms' errors ([`PowTable`])
//! and tested.

use super::model::Powers;
use super::pow_table::{PowTable, TableRead};
use super::{Rgb, Source, Surface};
use crate::simd::{F32s, Mask as Lanes, Vec3s};
use glam::Vec3;

/// A material's prepared model with its power tables.
pub struct TabledSurface<'a> {
    /// The prepared model (per-light products).
    pub surface: Surface<'a>,
    /// `x^n_s`, if the surface has a specular term.
    specular: Option<PowTable>,
    /// Each spot's `x^p` (`None` for the other lights and for `p = 0`).
    spot: Vec<Option<PowTable>>,
}

impl<'a> TabledSurface<'a> {
    /// Tables for `surface`'s `n_s` and each spotlight's exponent.
    pub fn new(surface: &Surface<'a>) -> Self {
        Self::with(surface, PowTable::new)
    }

    /// The same evaluator with every power by `powf` (tables of no entries): the exact
    /// model through the renderers' own code, for the reference path.
    pub fn exact(surface: &Surface<'a>) -> Self {
        Self::with(surface, PowTable::exact)
    }

    fn with(surface: &Surface<'a>, table: fn(f32) -> PowTable) -> Self {
        let spot = (surface.lights.iter())
            .map(|l| match &l.source {
                Source::Spot { warn, .. } if warn.exponent != 0.0 => Some(table(warn.exponent)),
                _ => None,
            })
            .collect();
        let specular = surface.specular.then(|| table(surface.n_s));
        TabledSurface { surface: surface.clone(), specular, spot }
    }

    /// `x^n_s` by the material's table (0 without a specular term): what fast Phong reads
    /// its expanded `N·H` through.
    #[inline(always)]
    pub fn specular_power<T: TableRead>(&self, x: T) -> T {
        match &self.specular {
            Some(table) => T::read(table, x),
            None => T::splat(0.0),
        }
    }

    /// The model at `p` with unit normal `n` and unit direction to the eye `v`
    /// ([`Surface::sum`] with tabled powers).
    #[inline(always)]
    pub fn eval(&self, p: Vec3, n: Vec3, v: Vec3) -> Rgb {
        self.eval_with(p, n, v, |_, _| 1.0)
    }

    /// As [`TabledSurface::eval`], with `visible(i, p)` in `[0, 1]` scaling light `i`'s
    /// direct term, asked only where light `i` reaches `p` on the lit side (`N·L_i > 0`).
    ///
    /// `inline(always)`: inside a shader's per-pixel `shade` LLVM otherwise outlines the
    /// chain once the rasterizer's loop inlines `shade` (measured: Phong 50% slower).
    #[inline(always)]
    pub fn eval_with(
        &self,
        p: Vec3,
        n: Vec3,
        v: Vec3,
        visible: impl Fn(usize, Vec3) -> f32,
    ) -> Rgb {
        self.surface.sum(self, p, n, v, true, |i, p, _| visible(i, p))
    }

    /// [`TabledSurface::eval_with`] for [`crate::simd::LANES`] pixels at once, one per lane,
    /// `L` and `H` normalised by [`F32s::rsqrt`]: only the lanes of `wanted` are
    /// meaningful, and `visible(i, p, lit)` is asked only for the lanes of `lit`.
    #[inline(always)]
    pub fn eval_with_wide(
        &self,
        p: Vec3s,
        n: Vec3s,
        v: Vec3s,
        wanted: Lanes,
        visible: impl Fn(usize, Vec3s, Lanes) -> F32s,
    ) -> Vec3s {
        self.surface.sum(self, p, n, v, wanted, visible)
    }

    /// Light `k`'s direct term alone, `f(d) I_l [k_d (N·L) + k_s (N·H)^n_s]` (zero where
    /// it does not reach `p` or `N·L ≤ 0`, and for a constant-colour surface).
    #[inline]
    pub fn light_term(&self, k: usize, p: Vec3, n: Vec3, v: Vec3) -> Rgb {
        if self.surface.constant.is_some() {
            return Rgb::ZERO;
        }
        let term = self.surface.direct(self, k, (p, n, v), true, &|_, _, _| 1.0);
        term.unwrap_or(Rgb::ZERO)
    }

    /// What the surface shows unlit: `k_a I_a` plus emission (the constant colour of an
    /// `illum 0` surface).
    #[inline]
    pub fn unlit(&self) -> Rgb {
        self.surface.constant.unwrap_or(self.surface.ambient)
    }

    /// Whether the surface is a constant colour (`illum 0`): no light, so no shadow.
    pub fn is_constant(&self) -> bool {
        self.surface.constant.is_some()
    }
}

impl<T: TableRead> Powers<T> for TabledSurface<'_> {
    #[inline(always)]
    fn specular(&self, c: T) -> T {
        self.specular_power(c)
    }

    #[inline(always)]
    fn spot(&self, k: usize, c: T) -> T {
        match &self.spot[k] {
            Some(table) => T::read(table, c),
            None => T::splat(1.0), // p = 0: never asked
        }
    }
}
