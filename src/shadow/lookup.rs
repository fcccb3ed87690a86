//! The shadow test: is the surface point `P` the nearest thing its light sees?
//!
//! `P` is carried into the light's view (`d`: its linear depth, `(u, v)`: its position on
//! the map in texels) and compared with the stored depths `d_map` of the texels around it.
//! A texel counts as lit when
//!
//! `d_tap − b ≤ d_map`, `b = bias · D + slope_bias · |∇d|`,
//!
//! - `bias`, the constant bias, a fraction of `D`, the diagonal of the bounding box of
//!   every object casting or receiving shadows ([`LightMap::extent`]): a length of the
//!   scene's own scale, whatever the light's distance (a map's depth range would grow
//!   with it and, for a far light, lift every shadow);
//! - `|∇d|`, the receiver's depth change per texel — `s tan θ` for a plane at angle `θ` to
//!   the light's rays, `s` one texel's world size — so `slope_bias` counts texels of the
//!   receiver's own slope, as OpenGL's `glPolygonOffset` factor does;
//! - `d_tap = d + ∇d · (c − (u, v))`: the depth of `P`'s own plane (its geometric normal
//!   `N_g`) at the texel centre `c`, not `d` itself (receiver-plane depth). The stored depth
//!   was sampled at texel centres, so a plane compared at the same place matches itself
//!   whatever its slope and however wide the filter: no acne from the filter kernel or
//!   from the offset of `P` within its texel. `|∇d|` is limited to [`MAX_SLOPE`] `· s` near
//!   grazing incidence.
//!
//! Percentage-closer filtering: with `pcf = k` the `(2k + 1)²` texels centred on `P`'s are
//! each tested and the visibility is the lit fraction (`k = 0`: one tap, 0 or 1). Points
//! off the map (outside a spot's square, beyond a directional map's bounds) are lit:
//! nothing that casts lies there; so are the taps of a kernel that fall off its edge.
//!
//! The test is written once, generic over [`MapReal`]: `f32` for one point, and
//! [`F32s`] for [`crate::simd::LANES`] points at once (the SIMD shaders' pixels), each
//! tap then one gather. Both run the same IEEE operations in the same order, so a lane
//! gives exactly what the scalar test gives for its point.

use super::blocks::BLOCK;
use super::frustum::{cube_face, Projection, View};
use super::map::{Face, LightMap, MapKind};
use crate::lighting::real::{Real, Vector};
use crate::simd::{F32s, Grid, Mask, Quads, Vec3s, Window, WindowOne};
use glam::Vec3;
use std::ops::Div;

/// The steepest receiver slope used, `tan θ` (θ ≈ 87°): beyond it the receiver-plane
/// extrapolation and the slope bias would grow without bound.
pub const MAX_SLOPE: f32 = 20.0;

/// What the test's geometry — a point's place on the map, the texel's size, the
/// receiver's gradient — needs of a number type beyond [`Real`]: `/` and `√`. `f64`
/// too: the verdicts on whole triangles ([`super::verdict`]) take the same laws.
pub trait PlaneReal: Real + Div<Output = Self> {
    /// `√x`.
    fn sqrt(self) -> Self;
}

impl PlaneReal for f32 {
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
}

impl PlaneReal for F32s {
    #[inline(always)]
    fn sqrt(self) -> F32s {
        F32s::sqrt(self)
    }
}

impl PlaneReal for f64 {
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
}

/// What the shadow test needs of a number type beyond [`PlaneReal`]: truncation and
/// reading the depth map.
pub trait MapReal: PlaneReal {
    /// Truncated toward zero (for values within `i32`; the test masks any other).
    fn trunc(self) -> Self;
    /// The stored depth at (`row`, `col`), both clamped into the map.
    fn read(map: &Grid, row: Self, col: Self) -> Self;
    /// The four numbers at (`row`, `col`) of a grid of fours, both clamped into it.
    fn read_quads(grid: &Quads, row: Self, col: Self) -> [Self; 4];
    /// (`row`, `col`) if every lane of `mask` holds the same pair (and `mask` has one).
    fn uniform(row: Self, col: Self, mask: Self::Mask) -> Option<(f32, f32)>;
    /// The texels within `reach` of (`row`, `col`), if all lie on the map.
    type Window<'a>;
    /// [`Grid::window`] (or its scalar form).
    fn window<'a>(map: &Grid<'a>, row: Self, col: Self, reach: usize) -> Option<Self::Window<'a>>;
    /// Texel (`dr`, `dc`) of the window, from its corner.
    fn tap(window: &Self::Window<'_>, dr: usize, dc: usize) -> Self;
    /// Texels (`dr`, `dc + j`) for `j` in `0..4`; those past the window's last column
    /// hold any depth.
    fn taps_of_four(window: &Self::Window<'_>, dr: usize, dc: usize) -> [Self; 4];
}

impl MapReal for f32 {
    #[inline(always)]
    fn trunc(self) -> f32 {
        f32::trunc(self)
    }
    #[inline(always)]
    fn read(map: &Grid, row: f32, col: f32) -> f32 {
        map.read_one(row, col)
    }
    #[inline(always)]
    fn read_quads(grid: &Quads, row: f32, col: f32) -> [f32; 4] {
        grid.read_one(row, col)
    }
    #[inline(always)]
    fn uniform(row: f32, col: f32, mask: bool) -> Option<(f32, f32)> {
        mask.then_some((row, col))
    }
    type Window<'a> = WindowOne<'a>;
    #[inline(always)]
    fn window<'a>(map: &Grid<'a>, row: f32, col: f32, reach: usize) -> Option<WindowOne<'a>> {
        map.window_one(row, col, reach)
    }
    #[inline(always)]
    fn tap(window: &WindowOne<'_>, dr: usize, dc: usize) -> f32 {
        window.tap(dr, dc)
    }
    #[inline(always)]
    fn taps_of_four(window: &WindowOne<'_>, dr: usize, dc: usize) -> [f32; 4] {
        let last = 2 * window.reach();
        std::array::from_fn(|j| window.tap(dr, (dc + j).min(last)))
    }
}

impl MapReal for F32s {
    #[inline(always)]
    fn trunc(self) -> F32s {
        F32s::trunc(self)
    }
    #[inline(always)]
    fn read(map: &Grid, row: F32s, col: F32s) -> F32s {
        map.read(row, col)
    }
    #[inline(always)]
    fn read_quads(grid: &Quads, row: F32s, col: F32s) -> [F32s; 4] {
        grid.read(row, col)
    }
    #[inline(always)]
    fn uniform(row: F32s, col: F32s, mask: Mask) -> Option<(f32, f32)> {
        Some((row.common(mask)?, col.common(mask)?))
    }
    type Window<'a> = Window<'a>;
    #[inline(always)]
    fn window<'a>(map: &Grid<'a>, row: F32s, col: F32s, reach: usize) -> Option<Window<'a>> {
        map.window(row, col, reach)
    }
    #[inline(always)]
    fn tap(window: &Window<'_>, dr: usize, dc: usize) -> F32s {
        window.tap(dr, dc)
    }
    #[inline(always)]
    fn taps_of_four(window: &Window<'_>, dr: usize, dc: usize) -> [F32s; 4] {
        window.taps_of_four(dr, dc)
    }
}

/// `a ≥ b`.
#[inline(always)]
fn ge<R: Real>(a: R, b: R) -> R::Mask {
    b.le(a)
}

/// `|x|`.
#[inline(always)]
fn abs<R: Real>(x: R) -> R {
    R::select(x.lt(R::splat(0.0)), R::splat(0.0) - x, x)
}

/// `a` or `b`.
#[inline(always)]
fn or<M: Copy + std::ops::BitAnd<Output = M> + std::ops::Not<Output = M>>(a: M, b: M) -> M {
    !(!a & !b)
}

impl LightMap {
    /// The fraction in `[0, 1]` of this light reaching `p` on a surface with geometric
    /// normal `n_g` (either orientation; zero if unknown).
    #[inline]
    pub fn visibility(&self, p: Vec3, n_g: Vec3) -> f32 {
        let face = match self.kind {
            MapKind::Cube => &self.faces[cube_face(p - self.origin)],
            MapKind::Perspective | MapKind::Directional => &self.faces[0],
        };
        face.test(p, n_g, &self.settings_in_world())
    }

    /// [`LightMap::visibility`] of [`LANES`](crate::simd::LANES) points on one plane
    /// (normal `n_g`); lanes outside `wanted` may hold anything, and give any value.
    #[inline]
    pub fn visibility_wide(&self, p: Vec3s, n_g: Vec3, wanted: Mask) -> F32s {
        let bias = self.settings_in_world();
        let face = match self.kind {
            MapKind::Cube => match self.common_cube_face(p, wanted) {
                Some(f) => f,
                // Lanes on different faces: each by the scalar test (the same law).
                None => {
                    let (lanes, points) = (wanted.bits(), p.to_lanes());
                    let each = |k: usize| lanes & (1 << k) != 0;
                    let v =
                        std::array::from_fn(|k| each(k).then(|| self.visibility(points[k], n_g)));
                    return F32s::from_array(v.map(|v| v.unwrap_or(1.0)));
                }
            },
            MapKind::Perspective | MapKind::Directional => 0,
        };
        self.faces[face].test(p, n_g, &bias)
    }

    /// The cube face every wanted lane of `p` lies on, if they share one: per lane the
    /// choice of [`cube_face`], made branch-free.
    #[inline(always)]
    fn common_cube_face(&self, p: Vec3s, wanted: Mask) -> Option<usize> {
        let q = p - Vec3s::splat(self.origin);
        let zero = F32s::splat(0.0);
        let (ax, ay, az) = (q.x.max(-q.x), q.y.max(-q.y), q.z.max(-q.z));
        let side =
            |c: F32s, base: f32| c.lt(zero).select(F32s::splat(base + 1.0), F32s::splat(base));
        let x_major = ax.ge(ay) & ax.ge(az);
        let face = x_major.select(side(q.x, 0.0), ay.ge(az).select(side(q.y, 2.0), side(q.z, 4.0)));
        face.common(wanted).map(|f| f as usize)
    }

    /// The settings the test takes, the constant bias in world units.
    pub(super) fn settings_in_world(&self) -> Bias {
        let s = &self.settings;
        Bias { constant: s.bias * self.extent, slope: s.slope_bias, pcf: s.pcf }
    }
}

/// The bias and filter of a test: `b = constant + slope · |∇d|`, `(2 pcf + 1)²` taps.
#[derive(Clone, Copy, Debug)]
pub struct Bias {
    /// The constant bias, world units.
    pub constant: f32,
    /// The slope bias, texels of the receiver's slope.
    pub slope: f32,
    /// The filter radius in texels.
    pub pcf: u32,
}

impl Face {
    /// Percentage-closer filtered shadow test of `p` (see the module documentation), with
    /// the constant bias `bias` in world units.
    pub fn visibility(&self, p: Vec3, n_g: Vec3, bias: f32, slope_bias: f32, pcf: u32) -> f32 {
        self.test(p, n_g, &Bias { constant: bias, slope: slope_bias, pcf })
    }

    /// The test of the module documentation, in any [`MapReal`]: one point or a lane each.
    #[inline(always)]
    pub fn test<R: MapReal>(&self, p: R::V, n_g: Vec3, bias: &Bias) -> R {
        let Some(map) = Grid::square(&self.depth, self.size as usize) else { return R::splat(1.0) };
        let view = &self.view;
        let q = p - R::V::splat(view.origin);
        let e = [q.dot_splat(view.right), q.dot_splat(view.up), q.dot_splat(view.forward)];
        let (u, v, on_map) = self.map_position(e);
        if !R::any(on_map) {
            return R::splat(1.0);
        }
        let d = e[2];
        let texel = self.texel_size(d);
        let grad = receiver_gradient(view, e, view.eye_direction(n_g), texel);
        let d_minus_b = d - (R::splat(bias.constant) + R::splat(bias.slope) * grad.length);
        let (col, row, k) = (u.trunc(), v.trunc(), bias.pcf as i32);
        let one = R::splat(1.0);
        if let Some(lit) =
            self.decided_by_blocks(&grad, d_minus_b, (col, row), (u, v), on_map, bias.pcf)
        {
            return R::select(on_map, lit, one);
        }
        let taps =
            Taps { d_minus_b, grad_u: grad.x, grad_v: grad.y, at: (u, v), centre: (col, row) };
        // Every lane's kernel on the map (lanes off it moved to where one is): each tap
        // read without clamping or testing the map's edges, the same depths compared.
        let (at_k, reach) = (R::splat(k as f32), k as usize);
        let (row_in, col_in) = (R::select(on_map, row, at_k), R::select(on_map, col, at_k));
        let lit = match R::window(&map, row_in, col_in, reach) {
            Some(window) => taps.lit_inside(&window, reach),
            None => taps.lit_clamped(&map, self.size, reach),
        };
        R::select(on_map, lit, one)
    }

    /// The visibility (1 or 0) where the bounds of the blocks of the centre texels
    /// `(col, row)` decide every lane on the map ([`super::blocks`]), or `None`.
    ///
    /// With the block's slopes `g` and centre `m`, `f(t) = d_tap − b − g · (t − m)` is
    /// linear in the tap's position `t`: `f(t) = f₀ + (∇d − g) · (t − (u, v))`,
    /// `f₀ = d − b − g · ((u, v) − m)`, and a tap lies at most `k + ½` texels from `(u, v)`
    /// in each axis, so `f` lies within `f₀ ± (|∂d/∂u − g_u| + |∂d/∂v − g_v|)(k + ½)`. Every
    /// tap is lit when that interval lies at or below the block's least bound, in shadow
    /// when it lies above the greatest. The interval is widened by 2⁻⁹ texel for the
    /// rounding of the offsets and by a relative 2⁻²⁰ of the terms for that of the sums,
    /// so a decided lane is what the taps would give.
    #[inline(always)]
    fn decided_by_blocks<R: MapReal>(
        &self,
        grad: &Gradient<R>,
        d_minus_b: R,
        (col, row): (R, R),
        (u, v): (R, R),
        on_map: R::Mask,
        pcf: u32,
    ) -> Option<R> {
        let blocks = self.blocks.as_ref().filter(|b| b.reach >= pcf)?;
        let side = blocks.side as usize;
        let per_block = R::splat(1.0 / BLOCK as f32); // a power of two: exact
        let (bc, br) = ((col * per_block).trunc(), (row * per_block).trunc());
        // Neighbouring pixels mostly share a block: one load then, not one a lane.
        let grid = Quads::square(&blocks.bounds, side)?;
        let [g_u, g_v, least, greatest] = match R::uniform(br, bc, on_map) {
            Some((r, c)) => grid.read_one(r, c).map(R::splat),
            None => R::read_quads(&grid, br, bc),
        };
        let (block, half) = (R::splat(BLOCK as f32), R::splat(BLOCK as f32 / 2.0));
        let along_u = g_u * (u - (bc * block + half));
        let along_v = g_v * (v - (br * block + half));
        let f_0 = d_minus_b - (along_u + along_v);
        let reach = R::splat(pcf as f32 + 0.5 + 1.0 / 512.0);
        let margin = (abs(grad.x - g_u) + abs(grad.y - g_v)) * reach;
        let taps = (abs(grad.x) + abs(grad.y)) * reach;
        let terms = abs(d_minus_b) + abs(along_u) + abs(along_v) + taps + margin;
        let slack = terms * R::splat(1.0 / (1 << 20) as f32);
        let lit = (f_0 + margin + slack).le(least);
        let dark = (f_0 - margin - slack).gt(greatest);
        let undecided = on_map & !or(lit, dark);
        (!R::any(undecided)).then(|| R::select(lit, R::splat(1.0), R::splat(0.0)))
    }

    /// `(u, v)`, the position of eye-space `e` on the map in texels, and where it is on
    /// the map (in front of a perspective light, inside `[0, N)²`; false for NaN).
    #[inline(always)]
    pub(super) fn map_position<R: PlaneReal>(&self, e: [R; 3]) -> (R, R, R::Mask) {
        let (x, y, in_front) = match self.view.projection {
            Projection::Perspective { tan_half } => {
                let s = e[2] * R::splat(tan_half);
                (e[0] / s, e[1] / s, e[2].gt(R::splat(0.0)))
            }
            Projection::Orthographic { half } => {
                (e[0] / R::splat(half), e[1] / R::splat(half), R::all())
            }
        };
        let (n, half, zero) = (R::splat(self.size as f32), R::splat(0.5), R::splat(0.0));
        let (u, v) = ((x * half + half) * n, (half - y * half) * n);
        (u, v, in_front & ge(u, zero) & u.lt(n) & ge(v, zero) & v.lt(n))
    }

    /// [`View::texel_size`] at linear depth `d`.
    #[inline(always)]
    pub(super) fn texel_size<R: PlaneReal>(&self, d: R) -> R {
        let size = self.size as f32;
        match self.view.projection {
            Projection::Perspective { tan_half } => R::splat(2.0 * tan_half) * d / R::splat(size),
            Projection::Orthographic { half } => R::splat(2.0 * half / size),
        }
    }
}

/// What the filter's taps compare: `d_tap = d − b + ∇d · (c − (u, v))` at each texel
/// centre `c` within `k` texels of the centre texel, against the stored depth there.
#[derive(Clone, Copy, Debug)]
pub struct Taps<R> {
    /// `d − b`.
    pub d_minus_b: R,
    /// `∂d/∂u`.
    pub grad_u: R,
    /// `∂d/∂v`.
    pub grad_v: R,
    /// `(u, v)`.
    pub at: (R, R),
    /// The centre texel (column, row): `(u, v)` truncated.
    pub centre: (R, R),
}

impl<R: MapReal> Taps<R> {
    /// `d_tap` at the texel `(dc, dr)` from the centre.
    #[inline(always)]
    fn depth(&self, dc: f32, dr: f32) -> (R, R, R) {
        let half = R::splat(0.5);
        let (r, c) = (self.centre.1 + R::splat(dr), self.centre.0 + R::splat(dc));
        let d_row = self.d_minus_b + self.grad_v * (r + half - self.at.1);
        (d_row + self.grad_u * (c + half - self.at.0), r, c)
    }

    /// The lit fraction of the taps within `reach`, each read from `window` (every lane's
    /// kernel on the map).
    #[inline(always)]
    pub fn lit_inside(&self, window: &R::Window<'_>, reach: usize) -> R {
        // The usual radii with constant bounds, so that the loops unroll and the taps'
        // reads overlap.
        match reach {
            0 => self.lit_within(window, 0),
            1 => self.lit_within(window, 1),
            2 => self.lit_within(window, 2),
            _ => self.lit_within(window, reach),
        }
    }

    /// [`Taps::lit_inside`], for `reach` known where it is inlined.
    #[inline(always)]
    fn lit_within(&self, window: &R::Window<'_>, reach: usize) -> R {
        let (mut lit, k, side) = (R::splat(0.0), reach as f32, 2 * reach + 1);
        let mut add = |dr: usize, dc: usize, stored: R| {
            let (d_tap, _, _) = self.depth(dc as f32 - k, dr as f32 - k);
            lit = lit + R::select(d_tap.le(stored), R::splat(1.0), R::splat(0.0));
        };
        for dr in 0..side {
            // A row's taps four at a time (one load a lane where the backend has it),
            // a last single one alone.
            for dc in (0..side).step_by(4) {
                if side - dc == 1 {
                    add(dr, dc, R::tap(window, dr, dc));
                    continue;
                }
                let four = R::taps_of_four(window, dr, dc);
                four.into_iter().take(side - dc).enumerate().for_each(|(j, t)| add(dr, dc + j, t));
            }
        }
        lit / R::splat((side * side) as f32)
    }

    /// [`Taps::lit_inside`] anywhere on a `size`-texel map: each read clamped into it, and
    /// each tap off it lit.
    #[inline(always)]
    pub fn lit_clamped(&self, map: &Grid, size: u32, reach: usize) -> R {
        let (zero, one, last) = (R::splat(0.0), R::splat(1.0), R::splat(size as f32 - 1.0));
        let (mut lit, k) = (zero, reach as f32);
        for dr in 0..=2 * reach {
            for dc in 0..=2 * reach {
                let (d_tap, r, c) = self.depth(dc as f32 - k, dr as f32 - k);
                let off = !(ge(r, zero) & r.le(last) & ge(c, zero) & c.le(last));
                lit = lit + R::select(or(off, d_tap.le(R::read(map, r, c))), one, zero);
            }
        }
        lit / R::splat(((2 * reach + 1) * (2 * reach + 1)) as f32)
    }
}

/// `∇d` per texel and its length.
pub(super) struct Gradient<R> {
    /// `∂d/∂u`.
    pub(super) x: R,
    /// `∂d/∂v`.
    pub(super) y: R,
    /// `|∇d|`, limited to `MAX_SLOPE · s`.
    pub(super) length: R,
}

/// `∇d = (∂d/∂u, ∂d/∂v)` per texel of the plane through eye-space point `e` with
/// eye-space normal `n`: orthographic `s (−n_x, n_y)/n_z`; perspective
/// `s (−n_x, n_y)/(n · e/d)` (`u` runs along `right`, `v` against `up`). Its length is
/// limited to `MAX_SLOPE · s` (the steepest slope in the same direction); a zero or
/// non-finite normal gives zero.
#[inline(always)]
pub(super) fn receiver_gradient<R: PlaneReal>(
    view: &View,
    e: [R; 3],
    n: Vec3,
    texel: R,
) -> Gradient<R> {
    let den = match view.projection {
        Projection::Perspective { .. } => {
            (R::splat(n.x) * e[0] + R::splat(n.y) * e[1] + R::splat(n.z) * e[2]) / e[2]
        }
        Projection::Orthographic { .. } => R::splat(n.z),
    };
    let (tx, ty) = (-n.x, n.y);
    let s = texel / den;
    let (gx, gy) = (R::splat(tx) * s, R::splat(ty) * s);
    let length = (gx * gx + gy * gy).sqrt();
    let limit = R::splat(MAX_SLOPE) * texel;
    let within = length.le(limit); // false for NaN (an edge-on plane, den = 0)
                                   // Near grazing (or edge-on): the steepest allowed slope in the same direction.
    let t = (tx * tx + ty * ty).sqrt();
    let (sx, sy, steep) = match t > 0.0 && t.is_finite() {
        true => {
            let sign = R::select(den.lt(R::splat(0.0)), R::splat(-1.0), R::splat(1.0));
            (R::splat(tx / t) * limit * sign, R::splat(ty / t) * limit * sign, limit)
        }
        false => (R::splat(0.0), R::splat(0.0), R::splat(0.0)),
    };
    Gradient {
        x: R::select(within, gx, sx),
        y: R::select(within, gy, sy),
        length: R::select(within, length, steep),
    }
}
