//! Fast Phong shading (Bishop & Weimer, SIGGRAPH 1986).
//!
//! Phong shading interpolates the normal `N(x, y) = A x + B y + C` across a triangle and
//! evaluates the model per pixel. Bishop and Weimer expand the diffuse term
//! `N·L/|N|` in a second-order Taylor series in screen `x, y`,
//! `T₅x² + T₄xy + T₃y² + T₂x + T₁y + T₀`, and evaluate it by forward differences:
//! two additions a pixel. The specular term `N·H/|N|` is expanded the same way and raised
//! to `n_s` by table.
//!
//! What we do, precisely:
//! - the expansion point is the triangle's screen centroid, which keeps the truncation
//!   error small (it grows with the cube of the distance from that point); the Taylor
//!   coefficients come from exact second-order jet arithmetic ([`super::jet`]);
//! - `N` is interpolated from the unit vertex normals, as `N/w` (perspective-correct) or,
//!   with `interpolation = "screen"`, affinely in screen space as in the paper;
//! - the lecture and the paper assume light and eye far away, so that `L` and `H` are
//!   constant. We do not: with local lights and a local viewer, `L_i`, `V` and `H_i` vary
//!   over the triangle, and so do `f(d_i)` and the spot factor `cos^p γ`. The jets carry
//!   all of it: the surface point `P(x, y) = (P/w)(x, y) / (1/w)(x, y)` (perspective
//!   exact), `L_i = (P_li − P)/|P_li − P|`, `V = (E − P)/|E − P|`, `d_i = |P_li − P|`,
//!   and we expand per light `D_i = f(d_i) cos^p γ_i (N̂·L_i)`, `F_i = f(d_i) cos^p γ_i` and
//!   `S_i = N̂·Ĥ_i` (or `V·R_i = 2 (N̂·L_i)(N̂·V) − L_i·V` for the `(V·R)^n_s` form), each
//!   a second-order polynomial, so the per-pixel work stays three forward differences a
//!   light: `I = k_a I_a + Σ_i [k_d I_li D_i + k_s I_li F_i S_i^n_s]`. With a material's
//!   `specular_fresnel` the Fresnel weight's `cos θ_i` (`L_i·Ĥ_i`, or `N̂·L_i`) is
//!   expanded too, a fourth difference, and `w(θ_i)/w(0)` applied to it per pixel by the
//!   model's own [`HighlightFresnel::scale`](crate::lighting::fresnel::HighlightFresnel). With a distant light
//!   and viewer this is exactly the paper's method. Interpolated as `N/w`, the normal's
//!   direction is perspective-correct (its length does not matter);
//! - per triangle we fall back to exact Phong when the vertex normals diverge by more
//!   than a stated angle (the expansion is poor there), when a spotlight's cone or flaps
//!   or the attenuation's `min(1, ·)` cut the triangle (the terms are not smooth there;
//!   found from the geometry, not by sampling: [`super::light_region`]), when the
//!   triangle covers fewer than [`MIN_AREA`] pixels (the setup would cost more than it
//!   saves), or when the scene has more than [`MAX_LIGHTS`] lights.
//!
//! Accuracy against exact Phong is measured by the tests (`tests/integration/shading.rs`).
//!
//! Shadows: with `S = `[`Shadowed`](super::shadowing::Shadowed) the cursor also steps the
//! planes of `P/w` and `1/w`, and each light's term is scaled by its shadow-map visibility
//! at `P = (P/w)/(1/w)`, per pixel. Shadows are not smooth, so they are not expanded. With
//! the default `S = `[`Unshadowed`] none of this exists in the compiled shader.

use super::jet::{Forward, Jet, JetVec3};
use super::light_region::{self, Region};
use super::phong::{self, Phong};
use super::shadowing::{Shadowing, Unshadowed};
use super::ObjectView;
use crate::lighting::{specular, Light, Rgb, Source};
use crate::raster::{rows, shade_lanes, Gradients, Offsets, ScreenTriangle, TriangleShader};
use crate::simd::{F32s, Mask, Vec3s, LANES};
use glam::{Vec2, Vec3};
use std::sync::atomic::{AtomicU64, Ordering};

/// The most lights the fast path handles; scenes with more use exact Phong.
pub const MAX_LIGHTS: usize = 4;

/// Triangles smaller than this many pixels are shaded by exact Phong: with so few pixels
/// the Taylor setup costs more than it saves.
pub const MIN_AREA: f32 = 12.0;

/// Fast Phong shading of one object lit by `L` lights; `S` says whether shadows are
/// tested.
pub struct FastPhong<'a, const L: usize, S: Shadowing = Unshadowed> {
    view: &'a ObjectView<'a>,
    exact: Phong<'a, S>,
    cos_max_angle: f32,
    tally: Option<&'a Tally>,
}

/// One light's expanded terms over one triangle.
#[derive(Clone, Copy, Debug, Default)]
pub struct LightPoly {
    /// `D = F (N̂·L)` about the centroid.
    diffuse: Jet,
    /// `S = N̂·Ĥ` (or `V·R`) about the centroid.
    specular: Jet,
    /// `cos θ = L·Ĥ` (or `N̂·L`) of the Fresnel weight about the centroid.
    cos_theta: Jet,
    /// `F = f(d) cos^p γ` about the centroid.
    factor: Jet,
    /// `k_d I_l`.
    kd: Rgb,
    /// `k_s I_l` (zero without a specular term).
    ks: Rgb,
}

/// Forward-difference state of one light's three terms.
#[derive(Clone, Copy, Debug, Default)]
pub struct LightCursor {
    diffuse: Forward,
    specular: Forward,
    cos_theta: Forward,
    factor: Forward,
}

/// Per-triangle data: the expansions, or exact Phong's planes for a fallback triangle;
/// `P` and `F` are the shadow test's planes and face data (`()` without shadows).
pub enum Setup<const L: usize, P = (), F = ()> {
    /// Taylor expansions about `centre` (screen).
    Fast {
        /// The expansion point.
        centre: Vec2,
        /// One expansion per light.
        lights: [LightPoly; L],
        /// The planes of `P/w` and `1/w` for the shadow test.
        shadow: P,
    },
    /// This triangle is shaded by exact Phong.
    Exact(phong::Setup<F>),
}

/// Per-pixel state: forward differences per light (and the shadow test's `P/w`, `1/w`),
/// or exact Phong's interpolants.
#[derive(Clone, Copy)]
pub enum Cursor<const L: usize, C = ()> {
    /// Forward-difference state per light.
    Fast([LightCursor; L], C),
    /// Exact Phong.
    Exact(phong::Cursor),
}

impl<'a, const L: usize> FastPhong<'a, L> {
    /// Fast Phong for `view`, whose scene has exactly `L` lights, without shadows; exact
    /// Phong is used on triangles whose vertex normals differ by more than `max_angle_deg`.
    pub fn new(view: &'a ObjectView<'a>, max_angle_deg: f32) -> Self {
        FastPhong::with_shadows(view, max_angle_deg, Unshadowed)
    }
}

impl<'a, const L: usize, S: Shadowing> FastPhong<'a, L, S> {
    /// As [`FastPhong::new`], with the shadow test `shadow`.
    pub fn with_shadows(view: &'a ObjectView<'a>, max_angle_deg: f32, shadow: S) -> Self {
        assert_eq!(view.surface().lights.len(), L, "FastPhong::<L> needs exactly L lights");
        FastPhong {
            view,
            exact: Phong::with_shadows(view, shadow),
            cos_max_angle: max_angle_deg.to_radians().cos(),
            tally: None,
        }
    }

    /// The same shader counting each triangle's path in `tally`.
    pub fn counting(self, tally: &'a Tally) -> Self {
        FastPhong { tally: Some(tally), ..self }
    }

    fn shadow(&self) -> &S {
        self.exact.shadowing()
    }

    fn normals_diverge(&self, n: &[Vec3; 3]) -> bool {
        let c = self.cos_max_angle;
        n[0].dot(n[1]) < c || n[1].dot(n[2]) < c || n[0].dot(n[2]) < c
    }

    /// The expansions, or why this triangle needs exact Phong.
    fn expand(&self, tri: &ScreenTriangle, grad: &Gradients) -> Result<Expansion<L>, Fallback> {
        let unit = self.view.vertex_normals(tri.id, tri.front);
        if self.normals_diverge(&unit) {
            return Err(Fallback::DivergingNormals);
        }
        if screen_area(tri) < MIN_AREA {
            return Err(Fallback::Small);
        }
        let q = tri.v.map(|v| v.inv_w);
        let n = tri.attr(unit);
        let corners = tri.attr(self.view.vertex_positions(tri.id));
        let centre = tri.v.iter().map(|v| Vec2::new(v.x, v.y)).sum::<Vec2>() / 3.0;
        let linear = |v: [Vec3; 3], q: [f32; 3]| {
            let plane = grad.plane(v[0] * q[0], v[1] * q[1], v[2] * q[2]);
            JetVec3::linear(plane.at(centre.x, centre.y), plane.a, plane.b)
        };
        let q_plane = grad.plane(q[0], q[1], q[2]);
        let inv_q = Jet::linear(q_plane.at(centre.x, centre.y), q_plane.a, q_plane.b).recip();
        let n_hat = linear(n, self.view.normal_weights(q)).normalize();
        let geometry = Geometry { n_hat, p: linear(corners, q).scale(inv_q), corners };
        let v_hat = (JetVec3::constant(self.view.eye) - geometry.p).normalize();
        let mut lights = [LightPoly::default(); L];
        for (i, poly) in lights.iter_mut().enumerate() {
            *poly = self.expand_light(i, &geometry, &v_hat)?;
        }
        Ok((centre, lights))
    }

    /// Light `i`'s expansions, or the edge of the law that cuts the triangle.
    fn expand_light(&self, i: usize, g: &Geometry, v_hat: &JetVec3) -> Result<LightPoly, Fallback> {
        let s = self.view.surface();
        let light = &s.lights[i];
        let p_c = g.p.value();
        if let Source::Spot { position, warn, .. } = &light.source {
            match light_region::spot_reach(*position, warn, &g.corners) {
                Region::Cut => return Err(Fallback::SpotEdge),
                Region::Nowhere => return Ok(LightPoly::default()),
                Region::Everywhere => {}
            }
        }
        // The samples must agree too (they decide at the region's rounding margins).
        let lit = |p: Vec3| light.incident(p).is_some();
        let centre_lit = lit(p_c);
        if g.corners.iter().any(|&p| lit(p) != centre_lit) {
            return Err(Fallback::SpotEdge);
        }
        if !centre_lit {
            return Ok(LightPoly::default());
        }
        if !clamp_is_uniform(light, &g.corners, p_c) {
            return Err(Fallback::ClampEdge);
        }
        let exponent = light.spot_exponent();
        let a = light.arrival(g.p, |c: Jet| c.powf(exponent));
        let (l_hat, factor) = (a.l, a.factor);
        let n_dot_l = g.n_hat.dot(&l_hat);
        let specular = specular::cos_phi(s.form, g.n_hat, l_hat, *v_hat);
        let cos_theta = specular::cos_theta(s.form, g.n_hat, l_hat, *v_hat);
        let t = &s.terms[i];
        let ks = if s.specular { t.ks_il } else { Rgb::ZERO };
        let diffuse = factor * n_dot_l;
        Ok(LightPoly { diffuse, specular, cos_theta, factor, kd: t.kd_il, ks })
    }
}

/// A triangle's expansions: the expansion point and one polynomial set per light.
type Expansion<const L: usize> = (Vec2, [LightPoly; L]);

/// Why a triangle is shaded by exact Phong rather than by its Taylor expansion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fallback {
    /// Its vertex normals differ by more than the angle limit.
    DivergingNormals,
    /// It covers fewer than [`MIN_AREA`] pixels.
    Small,
    /// A spotlight's cone, flaps or back half-space cuts it.
    SpotEdge,
    /// The attenuation's `min(1, ·)` switches inside it.
    ClampEdge,
}

/// How many triangles took the Taylor path and how many fell back, and why: counted
/// when a render asks (`Request::stats`), per object.
#[derive(Debug, Default)]
pub struct Tally {
    taylor: AtomicU64,
    fallbacks: [AtomicU64; 4],
}

impl Tally {
    fn count(&self, outcome: Result<(), Fallback>) {
        let counter = match outcome {
            Ok(()) => &self.taylor,
            Err(reason) => &self.fallbacks[reason as usize],
        };
        counter.fetch_add(1, Ordering::Relaxed);
    }

    /// The counts so far.
    pub fn counts(&self) -> FastPhongCounts {
        let n = |c: &AtomicU64| c.load(Ordering::Relaxed);
        let f = &self.fallbacks;
        FastPhongCounts {
            taylor: n(&self.taylor),
            diverging_normals: n(&f[Fallback::DivergingNormals as usize]),
            small: n(&f[Fallback::Small as usize]),
            spot_edge: n(&f[Fallback::SpotEdge as usize]),
            clamp_edge: n(&f[Fallback::ClampEdge as usize]),
        }
    }
}

/// Screen triangles (after clipping) shaded by fast Phong's Taylor path, and those that
/// fell back to exact Phong, by reason ([`Fallback`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FastPhongCounts {
    /// Shaded by the Taylor expansions.
    pub taylor: u64,
    /// Fell back: the vertex normals diverge.
    pub diverging_normals: u64,
    /// Fell back: too small to pay for the setup.
    pub small: u64,
    /// Fell back: a spot's edge cuts the triangle.
    pub spot_edge: u64,
    /// Fell back: the attenuation's clamp switches inside it.
    pub clamp_edge: u64,
}

impl FastPhongCounts {
    /// Every triangle set up.
    pub fn total(&self) -> u64 {
        self.taylor + self.fallbacks()
    }

    /// The triangles that fell back to exact Phong.
    pub fn fallbacks(&self) -> u64 {
        self.diverging_normals + self.small + self.spot_edge + self.clamp_edge
    }
}

/// The triangle's interpolated geometry as jets about its centroid.
struct Geometry {
    /// The unit normal `N̂(x, y)`.
    n_hat: JetVec3,
    /// The surface point `P(x, y)`.
    p: JetVec3,
    /// The (clipped) triangle's corners in world space.
    corners: [Vec3; 3],
}

/// Whether the attenuation's `min(1, ·)` holds or releases `f(d)` alike over the whole
/// triangle (the region found from the geometry, [`light_region::clamp_region`], and the
/// corner samples agreeing with the centre): the law is smooth there and can be expanded.
fn clamp_is_uniform(light: &Light, corners: &[Vec3; 3], p_c: Vec3) -> bool {
    let (Some(position), Some(attenuation)) = (light.position(), light.attenuation()) else {
        return true; // a directional light is not attenuated
    };
    let clamped = |q: Vec3| attenuation.clamps((position - q).length());
    let at_centre = clamped(p_c);
    let region = light_region::clamp_region(position, attenuation, corners);
    region == if at_centre { Region::Everywhere } else { Region::Nowhere }
        && corners.iter().all(|&q| clamped(q) == at_centre)
}

/// A gathered pixel's exact-Phong planes and cursor, if its triangle fell back to exact
/// Phong.
fn exact_input<'s, const L: usize, P, F, C>(
    (setup, cursor): &(&'s Setup<L, P, F>, Cursor<L, C>),
) -> Option<(&'s phong::Setup<F>, phong::Cursor)> {
    match (setup, cursor) {
        (Setup::Exact(planes), Cursor::Exact(e)) => Some((planes, *e)),
        _ => None,
    }
}

/// The triangle's area in pixels.
fn screen_area(tri: &ScreenTriangle) -> f32 {
    let [a, b, c] = tri.v.map(|v| Vec2::new(v.x, v.y));
    0.5 * (b - a).perp_dot(c - a).abs()
}

impl<const L: usize, S: Shadowing> TriangleShader for FastPhong<'_, L, S> {
    type Setup = Setup<L, S::Planes, S::Face>;
    type Cursor = Cursor<L, S::Cursor>;

    #[inline]
    fn setup(&self, tri: &ScreenTriangle, grad: &Gradients) -> Option<Self::Setup> {
        let expanded = self.expand(tri, grad);
        if let Some(tally) = self.tally {
            tally.count(expanded.as_ref().map(drop).map_err(|&reason| reason));
        }
        Some(match expanded {
            Ok((centre, lights)) => {
                Setup::Fast { centre, lights, shadow: self.shadow().planes(self.view, tri, grad) }
            }
            Err(_) => Setup::Exact(self.exact.planes(tri, grad)),
        })
    }

    #[inline]
    fn cursor(&self, s: &Self::Setup, x: f32, y: f32) -> Self::Cursor {
        match s {
            Setup::Fast { centre, lights, shadow } => {
                let (dx, dy) = (x - centre.x, y - centre.y);
                let terms = lights.map(|p| LightCursor {
                    diffuse: Forward::start(&p.diffuse, dx, dy),
                    specular: Forward::start(&p.specular, dx, dy),
                    cos_theta: Forward::start(&p.cos_theta, dx, dy),
                    factor: Forward::start(&p.factor, dx, dy),
                });
                Cursor::Fast(terms, self.shadow().cursor(shadow, x, y))
            }
            Setup::Exact(planes) => Cursor::Exact(self.exact.cursor(planes, x, y)),
        }
    }

    #[inline]
    fn step(&self, s: &Self::Setup, c: &mut Self::Cursor) {
        match (s, c) {
            (Setup::Fast { lights, shadow, .. }, Cursor::Fast(f, position)) => {
                for (p, c) in lights.iter().zip(f.iter_mut()) {
                    c.diffuse.step(p.diffuse.xx);
                    c.specular.step(p.specular.xx);
                    c.cos_theta.step(p.cos_theta.xx);
                    c.factor.step(p.factor.xx);
                }
                self.shadow().step(shadow, position);
            }
            (Setup::Exact(planes), Cursor::Exact(e)) => self.exact.step(planes, e),
            _ => {}
        }
    }

    #[inline]
    fn shade(&self, s: &Self::Setup, c: &Self::Cursor) -> Rgb {
        let surface = self.view.surface();
        if let Some(constant) = surface.constant {
            return constant;
        }
        match (s, c) {
            (Setup::Fast { lights, shadow, .. }, Cursor::Fast(f, position)) => {
                let mut i = surface.ambient;
                let (at, face) = (self.shadow().point(position), self.shadow().face_of(shadow));
                for (k, (p, c)) in lights.iter().zip(f.iter()).enumerate() {
                    if c.diffuse.value > 0.0 {
                        let power = self.view.model.specular_power(c.specular.value);
                        let spec = c.factor.value * power;
                        let ks = match &surface.fresnel {
                            None => p.ks,
                            Some(w) => w.scale(p.ks, c.cos_theta.value),
                        };
                        let term = p.kd * c.diffuse.value + ks * spec;
                        i += if S::ENABLED {
                            term * self.shadow().visibility(face, k, at)
                        } else {
                            term
                        };
                    }
                }
                i
            }
            (Setup::Exact(planes), Cursor::Exact(e)) => self.exact.shade(planes, e),
            _ => Rgb::ZERO,
        }
    }

    // Wide: the exact-Phong fallback triangles take Phong's wide path (and match plain
    // Phong pixel for pixel); the Taylor triangles evaluate their polynomials for all
    // lanes at once (`Forward::lanes`), shadows by the wide lookup.
    const WIDE: bool = true;

    #[inline]
    fn shade_wide(&self, s: &Self::Setup, c: &Self::Cursor, mask: Mask) -> Vec3s {
        match (s, c) {
            (Setup::Exact(planes), Cursor::Exact(e)) => self.exact.shade_wide(planes, e, mask),
            (Setup::Fast { lights, shadow, .. }, Cursor::Fast(f, position)) => {
                self.taylor_wide(lights, f, mask, |k, lit| {
                    let face = self.shadow().face_of(shadow);
                    let p = self.shadow().points_wide(shadow, position);
                    self.shadow().visibility_wide(face, k, p, lit)
                })
            }
            _ => shade_lanes(self, s, c, mask),
        }
    }

    /// The exact-Phong fallback triangles' rows are packed as Phong's are (so that they
    /// match plain Phong's pixels); the Taylor triangles' polynomials step along a row.
    #[inline(always)]
    fn takes_rows(&self, s: &Self::Setup) -> bool {
        matches!(s, Setup::Exact(_))
    }

    #[inline]
    fn shade_rows(&self, s: &Self::Setup, c: &Self::Cursor, at: &Offsets, mask: Mask) -> Vec3s {
        match (s, c) {
            (Setup::Exact(planes), Cursor::Exact(e)) => self.exact.shade_rows(planes, e, at, mask),
            _ => rows::shade_rows_lanes(self, s, at, mask),
        }
    }

    /// As Phong's, narrow spans' pixels are gathered.
    const GATHER: bool = true;

    /// The exact-Phong fallback's pixels through Phong's own gathered path (so that they
    /// match plain Phong's), the Taylor triangles' pixels one by one.
    #[inline]
    fn shade_gathered(&self, pixels: &[(&Self::Setup, Self::Cursor)]) -> Vec3s {
        let mut out = [Rgb::ZERO; LANES];
        let Some(first) = pixels.iter().find_map(exact_input) else {
            pixels.iter().zip(&mut out).for_each(|((s, c), o)| *o = self.shade(s, c));
            return Vec3s::from_lanes(out);
        };
        // The exact pixels packed into the first `m` lanes; `lanes[j]` is where each goes.
        let (mut inputs, mut lanes, mut m) = ([first; LANES], [0; LANES], 0);
        for (k, pixel) in pixels.iter().enumerate() {
            match exact_input(pixel) {
                Some(input) => {
                    (inputs[m], lanes[m]) = (input, k);
                    m += 1;
                }
                None => out[k] = self.shade(pixel.0, &pixel.1),
            }
        }
        let colours = self.exact.shade_gathered(&inputs[..m]).to_lanes();
        (0..m).for_each(|j| out[lanes[j]] = colours[j]);
        Vec3s::from_lanes(out)
    }

    #[inline]
    fn advance(&self, s: &Self::Setup, c: &mut Self::Cursor, pixels: u32) {
        match (s, c) {
            (Setup::Exact(planes), Cursor::Exact(e)) => self.exact.advance(planes, e, pixels),
            (Setup::Fast { lights, shadow, .. }, Cursor::Fast(f, position)) => {
                for (p, c) in lights.iter().zip(f.iter_mut()) {
                    c.diffuse.advance(pixels, p.diffuse.xx);
                    c.specular.advance(pixels, p.specular.xx);
                    c.cos_theta.advance(pixels, p.cos_theta.xx);
                    c.factor.advance(pixels, p.factor.xx);
                }
                self.shadow().advance(shadow, position, pixels);
            }
            _ => {}
        }
    }
}

impl<const L: usize, S: Shadowing> FastPhong<'_, L, S> {
    /// The Taylor terms of [`TriangleShader::shade`] for all lanes at once:
    /// `I = k_a I_a + Σ_i v_i [k_d I_li D_i + k_s I_li F_i S_i^n_s]` where `D_i > 0`, `v_i`
    /// light `i`'s shadow visibility (`visible(i, lanes)`; 1 without shadows).
    #[inline(always)]
    fn taylor_wide(
        &self,
        lights: &[LightPoly; L],
        f: &[LightCursor; L],
        mask: Mask,
        visible: impl Fn(usize, Mask) -> F32s,
    ) -> Vec3s {
        let surface = self.view.surface();
        if let Some(constant) = surface.constant {
            return Vec3s::splat(constant);
        }
        let zero = F32s::splat(0.0);
        let mut i = Vec3s::splat(surface.ambient);
        for (k, (p, c)) in lights.iter().zip(f.iter()).enumerate() {
            let diffuse = c.diffuse.lanes(p.diffuse.xx);
            let lit = mask & diffuse.gt(zero);
            if !lit.any() {
                continue;
            }
            let power = self.view.model.specular_power(c.specular.lanes(p.specular.xx));
            let spec = c.factor.lanes(p.factor.xx) * power;
            let v = if S::ENABLED { visible(k, lit) } else { F32s::splat(1.0) };
            let ks = match &surface.fresnel {
                None => Vec3s::splat(p.ks),
                Some(w) => w.scale(p.ks, c.cos_theta.lanes(p.cos_theta.xx)),
            };
            let channel = |kd: f32, ks: F32s| {
                let term = F32s::splat(kd) * diffuse + ks * spec;
                lit.select(if S::ENABLED { term * v } else { term }, zero)
            };
            i += Vec3s {
                x: channel(p.kd.x, ks.x),
                y: channel(p.kd.y, ks.y),
                z: channel(p.kd.z, ks.z),
            };
        }
        i
    }
}
