//! Whole triangles judged before their pixels ask: a triangle every point of which the
//! shadow test ([`super::lookup`]) would find lit — or in shadow — is known to be, and
//! its pixels skip the test.
//!
//! At a point `P` with centre texel in block `B` ([`super::blocks`]: slopes `g`, centre
//! `m`, bounds `least` and `greatest` of `d_map − g · (t − m)` over every tap `t` its
//! kernels reach), each tap satisfies `d_tap − g · (t − m) ∈ F_B(P) ± M_B(P)` with
//!
//! `F_B = d − b − g · ((u, v) − m)`, `M_B = (|∂d/∂u − g_u| + |∂d/∂v − g_v|)(k + ½)`,
//!
//! so every tap is lit when `F_B + M_B ≤ least` and every tap is in shadow when
//! `F_B − M_B > greatest` (`+∞` where a kernel reaches off the map, whose taps count as
//! lit). A triangle `T` is *lit* when the first holds at every point of `T` for every
//! block its map footprint touches, *dark* when the second does. Over `T` the extremes of
//! each part lie at its vertices:
//!
//! - on `T`'s plane `1/d` is affine in `(u, v)` for a perspective map (`d` itself for an
//!   orthographic one), so `d − g · (u, v)` is convex in `(u, v)` and greatest at a
//!   vertex of the footprint, a triangle; for its least the two terms are bounded
//!   apart, `d` being affine in `P` and `g · (u, v)` a ratio of affine functions of `P`
//!   with a positive denominator;
//! - `∇d = (−n_x, n_y) ψ` with one factor `ψ` of fixed sign whose magnitude grows with
//!   `d` (`∝ d²`, or `∝ d` where [`MAX_SLOPE`] clamps it), so `b = b₀ + s |∇d|` and
//!   `M_B`, convex in `ψ`, are extreme at the vertices of least and greatest `d`.
//!
//! Where the blocks leave `T` open — a block holding two surfaces, or a curved one —
//! its taps are judged one by one ([`Effort::Texels`], for a footprint of at most
//! [`MAX_TEXELS`] taps). With an unclamped gradient `∇d` is the exact derivative of the
//! plane's depth `D(u, v)` (`c / ℓ(u, v)`, `ℓ` affine: convex), so a tap's
//! `d + ∇d · (t − (u, v))` is `D`'s tangent at the point, at most `D(t)` and at least
//! `D(t) − (∇d · Δ)²/D`: every tap at `t` is lit when `D(t) − b ≤ d_map(t)` and in shadow
//! when `D(t) − b − (∇d · Δ)²/D > d_map(t)`, whichever point of `T` takes it.
//!
//! A shaded point lies within `δ` of `T` (the interpolation's rounding: at most 7 × 10⁻⁷ of
//! the triangle's largest coordinate measured, [`POSITION_SLACK`] allowed), and the test
//! rounds its sums: the bounds are widened by what `δ` moves each term and by
//! [`ROUNDING`] of the terms' magnitudes, so a verdict is what the test says at every
//! pixel of `T`. A cube map's triangle is judged in every face one of its points may
//! pick, and each must say the same; a triangle edge-on to the light, behind part of it,
//! or touching more than [`MAX_BLOCKS`] blocks stays open.

use super::lookup::{receiver_gradient, Bias, MAX_SLOPE};
use super::map::{Face, LightMap, MapKind};
use crate::shadow::blocks::{Blocks, BLOCK};
use crate::shadow::frustum::Projection;
use glam::{DVec3, Vec3};

/// What a light's map says of a whole triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Points differ, or the bounds cannot tell: each pixel asks.
    Open,
    /// Every point is lit (visibility 1).
    Lit,
    /// Every point is in shadow (visibility 0).
    Dark,
}

/// How hard a triangle is judged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effort {
    /// By the blocks' bounds only: a few operations a block its footprint touches.
    Blocks,
    /// Where the blocks leave it open, also by every tap its points may take (at most
    /// [`MAX_TEXELS`] of them, a few operations each).
    Texels,
}

/// `δ`, as a fraction of the triangle's largest coordinate: 2⁻¹⁵ ≈ 3 × 10⁻⁵, about 40
/// times the farthest any shaded point lay from its triangle's plane in the default scene
/// and on a two-triangle floor at 3000 × 2000 (5 × 10⁻⁷ and 7 × 10⁻⁷).
pub const POSITION_SLACK: f64 = 1.0 / 32768.0;

/// The test's rounding allowed, relative to the magnitudes of its terms: 2⁻¹⁶, far above
/// the few operations of 2⁻²⁴ each it takes.
pub const ROUNDING: f64 = 1.0 / 65536.0;

/// The most taps judging a triangle texel by texel ([`Effort::Texels`]) reads.
pub const MAX_TEXELS: usize = 1024;

/// The most blocks a triangle's footprint may touch (a larger one stays open: its pixels
/// are better judged one group at a time).
pub const MAX_BLOCKS: usize = 1024;

impl LightMap {
    /// The verdict on the triangle with world vertices `tri` and geometric normal `n_g`
    /// (the one the shaders pass to [`LightMap::visibility`]).
    pub fn verdict(&self, tri: [Vec3; 3], n_g: Vec3) -> Verdict {
        self.verdict_with(tri, n_g, Effort::Texels)
    }

    /// [`LightMap::verdict`] with `effort`.
    pub fn verdict_with(&self, tri: [Vec3; 3], n_g: Vec3, effort: Effort) -> Verdict {
        if !(tri.iter().all(|p| p.is_finite()) && n_g.is_finite()) {
            return Verdict::Open;
        }
        let largest = |p: &Vec3| p.abs().max_element() as f64;
        let coordinate = tri.iter().map(largest).fold(0.0, f64::max);
        let delta = POSITION_SLACK * coordinate + ROUNDING * largest(&self.origin);
        let bias = self.settings_in_world();
        if self.kind != MapKind::Cube {
            return self.faces[0].verdict(tri, n_g, (delta, effort), &bias);
        }
        // Each face a point of the triangle may pick must say the same.
        let q = tri.map(|p| wide(p) - wide(self.origin));
        let mut said = None;
        for face in (0..6).filter(|&f| may_pick(q, f, delta)) {
            let verdict = self.faces[face].verdict(tri, n_g, (delta, effort), &bias);
            if verdict == Verdict::Open || said.is_some_and(|s| s != verdict) {
                return Verdict::Open;
            }
            said = Some(verdict);
        }
        said.unwrap_or(Verdict::Open)
    }
}

/// Whether a point within `delta` of the triangle with corners `q` (less the light's
/// position) may pick cube face `face` ([`super::frustum::cube_face`]: axis `a` and sign
/// `s`, where `s q_a ≥ |q_b|` and `s q_a ≥ |q_c|`). `s q_a − |q_b|` is at most
/// `s q_a − σ q_b` for either sign `σ`, whose greatest value over the triangle is at a
/// corner: a face is ruled out when the least such bound lies below zero by the room
/// for `delta` and rounding.
fn may_pick(q: [DVec3; 3], face: usize, delta: f64) -> bool {
    let (a, s) = (face / 2, if face.is_multiple_of(2) { 1.0 } else { -1.0 });
    let largest = q.iter().map(|q| q.abs().max_element()).fold(0.0, f64::max);
    let room = 2.0 * delta + ROUNDING * largest;
    let bound = |b: usize, sigma: f64| {
        q.iter().map(|q| s * q[a] - sigma * q[b]).fold(f64::NEG_INFINITY, f64::max)
    };
    let others = (0..3).filter(|&b| b != a);
    let least = others.flat_map(|b| [bound(b, 1.0), bound(b, -1.0)]).fold(f64::INFINITY, f64::min);
    least >= -room
}

/// A vertex seen from the light: its depth, map position and the test's depth gradient.
#[derive(Clone, Copy, Debug)]
struct Corner {
    d: f64,
    u: f64,
    v: f64,
    /// `∇d` per texel, as [`super::lookup`] forms it.
    grad: (f64, f64),
    /// `|∇d|`, clamped as there.
    length: f64,
    /// `max(|e_x|, |e_y|) / d` (perspective), how fast `(u, v)` moves with `P`.
    ratio: f64,
    /// `n · e`: the plane's offset from the light, the same at every point of it.
    offset: f64,
    /// Whether `|∇d|` is at (or within rounding of) its limit [`MAX_SLOPE`].
    clamped: bool,
}

/// What a triangle's corners say, for every block.
struct Footprint {
    corners: [Corner; 3],
    /// The plane's normal in light eye space.
    normal: DVec3,
    /// How far `(u, v)` may move for `δ` and rounding, texels.
    slack_uv: f64,
    /// How far the gradient's factor `ψ` may move, relative.
    slack_psi: f64,
}

impl Face {
    /// The verdict on `tri` in this face (see the module documentation).
    fn verdict(
        &self,
        tri: [Vec3; 3],
        n_g: Vec3,
        (delta, effort): (f64, Effort),
        bias: &Bias,
    ) -> Verdict {
        let Some(blocks) = self.blocks.as_ref().filter(|b| b.reach >= bias.pcf) else {
            return Verdict::Open;
        };
        if self.depth.len() != self.size as usize * self.size as usize {
            return Verdict::Open;
        }
        let e = tri.map(|p| self.eye(p));
        if let Projection::Perspective { .. } = self.view.projection {
            if e.iter().all(|e| e.z < -delta) {
                return Verdict::Lit; // behind the light: off its map
            }
            if !e.iter().all(|e| e.z > delta) {
                return Verdict::Open;
            }
        }
        let n = self.view.eye_direction(n_g);
        let Some(f) = self.footprint(e, n, delta) else { return Verdict::Open };
        match self.judge(&f, blocks, delta, bias) {
            Verdict::Open if effort == Effort::Texels => self.judge_texels(&f, delta, bias),
            verdict => verdict,
        }
    }

    /// Light eye space `e` of `p`, in `f64`.
    fn eye(&self, p: Vec3) -> DVec3 {
        let v = &self.view;
        let q = wide(p) - wide(v.origin);
        DVec3::new(wide(v.right).dot(q), wide(v.up).dot(q), wide(v.forward).dot(q))
    }

    /// The corners of `e` (eye-space normal `n`) and their slack; `None` for a plane
    /// (nearly) edge-on to the light, where `ψ` changes sign or grows without bound.
    fn footprint(&self, e: [DVec3; 3], n: Vec3, delta: f64) -> Option<Footprint> {
        let corners = e.map(|e| self.corner(e, n));
        let size = self.size as f64;
        let (slack_uv, slack_psi) = match self.view.projection {
            Projection::Perspective { tan_half } => {
                let least = |f: fn(&Corner) -> f64| corners.iter().map(f).fold(f64::MAX, f64::min);
                let offset = least(|c| c.offset.abs());
                let same_side = corners.iter().all(|c| c.offset * corners[0].offset > 0.0);
                let edge_on = offset <= 1e-3 * e.iter().map(|e| e.length()).fold(0.0, f64::max);
                if !same_side || edge_on {
                    return None;
                }
                let (d, ratio) =
                    (least(|c| c.d), corners.iter().map(|c| c.ratio).fold(0.0, f64::max));
                let t = tan_half as f64;
                (
                    size * delta * (1.0 + ratio) / (2.0 * t * d),
                    3.0 * delta / d + 2.0 * delta / offset,
                )
            }
            Projection::Orthographic { half } => {
                if n.z.abs() <= 1e-3 {
                    return None;
                }
                (size * delta / (2.0 * half as f64), 0.0)
            }
        };
        let slack_uv = slack_uv + ROUNDING * size;
        Some(Footprint { corners, normal: wide(n), slack_uv, slack_psi })
    }

    /// [`Corner`] of eye-space point `e` on a plane with eye-space normal `n`: the
    /// test's own `(u, v)`, texel size and gradient ([`super::lookup`]), in `f64`.
    fn corner(&self, e: DVec3, n: Vec3) -> Corner {
        let (u, v, _) = self.map_position([e.x, e.y, e.z]);
        let texel = self.texel_size(e.z);
        let g = receiver_gradient(&self.view, [e.x, e.y, e.z], n, texel);
        let limit = MAX_SLOPE as f64 * texel;
        // NaN counts as clamped.
        let clamped = g.length.is_nan() || g.length > limit * (1.0 - 1.0 / 1024.0);
        let ratio = match self.view.projection {
            Projection::Perspective { .. } => e.x.abs().max(e.y.abs()) / e.z,
            Projection::Orthographic { .. } => 0.0,
        };
        let (grad, length, offset) = ((g.x, g.y), g.length, wide(n).dot(e));
        Corner { d: e.z, u, v, grad, length, ratio, offset, clamped }
    }

    /// Lit, dark or open, block by block over the footprint's bounding box.
    fn judge(&self, f: &Footprint, blocks: &Blocks, delta: f64, bias: &Bias) -> Verdict {
        let size = self.size as f64;
        let c = &f.corners;
        let (u_lo, u_hi) = spread(c.map(|c| c.u), f.slack_uv);
        let (v_lo, v_hi) = spread(c.map(|c| c.v), f.slack_uv);
        if u_hi < 0.0 || v_hi < 0.0 || u_lo >= size || v_lo >= size {
            return Verdict::Lit; // every point off the map
        }
        let on_map = u_lo >= 0.0 && v_lo >= 0.0 && u_hi < size && v_hi < size;
        let last = blocks.side as f64 - 1.0;
        let block = |x: f64| (x / BLOCK as f64).floor().clamp(0.0, last) as usize;
        let (cols, rows) = ((block(u_lo), block(u_hi)), (block(v_lo), block(v_hi)));
        if (cols.1 - cols.0 + 1) * (rows.1 - rows.0 + 1) > MAX_BLOCKS {
            return Verdict::Open;
        }
        let parts = Parts::of(f, delta, bias);
        let signed = |(a, b): (usize, usize)| (a as i64, b as i64);
        let judge = |col: i64, row: i64| parts.block(blocks, col as usize, row as usize, f);
        every(signed(rows), signed(cols), on_map, judge)
    }

    /// Lit, dark or open, texel by texel over every tap a point of the triangle may take
    /// (see the module documentation): each stored depth against the plane's own depth
    /// `D(t)` at the tap, less the bias. For a footprint of at most [`MAX_TEXELS`] taps
    /// and an unclamped gradient.
    fn judge_texels(&self, f: &Footprint, delta: f64, bias: &Bias) -> Verdict {
        let (c, k, size) = (&f.corners, bias.pcf as i64, self.size as i64);
        if c.iter().any(|c| c.clamped) {
            return Verdict::Open;
        }
        let (u_lo, u_hi) = spread(c.map(|c| c.u), f.slack_uv);
        let (v_lo, v_hi) = spread(c.map(|c| c.v), f.slack_uv);
        let span = |lo: f64, hi: f64| (lo.floor() as i64 - k, hi.floor() as i64 + k);
        let (cols, rows) = (span(u_lo, u_hi), span(v_lo, v_hi));
        let on = |(a, b): (i64, i64)| a >= 0 && b < size;
        let all_on = on(cols) && on(rows) && u_lo >= 0.0 && v_lo >= 0.0;
        let clip = |(a, b): (i64, i64)| (a.max(0), b.min(size - 1));
        let (cols, rows) = (clip(cols), clip(rows));
        let count = (cols.1 - cols.0 + 1).max(0) * (rows.1 - rows.0 + 1).max(0);
        if count == 0 || count as usize > MAX_TEXELS {
            return Verdict::Open;
        }
        let Some(plane) = PlaneDepth::of(self, f, delta, (cols, rows)) else {
            return Verdict::Open;
        };
        let parts = Parts::of(f, delta, bias);
        let slack =
            plane.moved + ROUNDING * (plane.most + parts.b.1 + parts.grad * (parts.reach + 1.0));
        // The tap's depth lies below the plane's tangent at the point by at most this much.
        let bend = plane.bend * (parts.grad * parts.reach).powi(2);
        every(rows, cols, all_on, |col, row| {
            let stored = self.depth[(row * size + col) as usize] as f64;
            let (lo, hi) = plane.at(self, col, row);
            (hi - parts.b.0 + slack <= stored, lo - parts.b.1 - bend - slack > stored)
        })
    }
}

/// The triangle's plane `n · e = c` seen from the light: its depth at a texel centre for
/// the least and greatest `c` of the corners.
struct PlaneDepth {
    normal: DVec3,
    offset: (f64, f64),
    /// How far a point within `δ` of the plane moves its depth, at most.
    moved: f64,
    /// The greatest depth at the corners (for the rounding).
    most: f64,
    /// The factor of `(|∇d| (k + ½))²`, the corners' gradient, bounding the tangent's
    /// distance below the plane at a tap, `(∇d · Δ)²/D` (perspective; zero orthographic).
    bend: f64,
}

impl PlaneDepth {
    /// `None` where the plane runs behind the light (or edge-on) within the texels.
    fn of(
        face: &Face,
        f: &Footprint,
        delta: f64,
        (cols, rows): ((i64, i64), (i64, i64)),
    ) -> Option<Self> {
        let c = &f.corners;
        let (lo, hi) = spread(c.map(|c| c.offset), 0.0);
        let most = spread(c.map(|c| c.d), 0.0).1;
        let plane = PlaneDepth { normal: f.normal, offset: (lo, hi), moved: 0.0, most, bend: 0.0 };
        match face.view.projection {
            Projection::Perspective { .. } => {
                // `D = c / ℓ(t)`, `ℓ` affine: one sign over the rectangle if at its corners.
                let corners =
                    [(cols.0, rows.0), (cols.1, rows.0), (cols.0, rows.1), (cols.1, rows.1)];
                let ell = corners.map(|(col, row)| plane.ell(face, col, row));
                let side = |x: f64| x * lo > 0.0 && x * hi > 0.0;
                if !(lo * hi > 0.0 && ell.iter().all(|&l| side(l))) {
                    return None;
                }
                let least_ell = ell.iter().map(|l| l.abs()).fold(f64::INFINITY, f64::min);
                let most_ell = ell.iter().map(|l| l.abs()).fold(0.0, f64::max);
                let (c_lo, c_hi) = (lo.abs().min(hi.abs()), lo.abs().max(hi.abs()));
                let (deepest, shallowest) = (c_hi / least_ell, c_lo / most_ell);
                let nearest = spread(c.map(|c| c.d), 0.0).0;
                // `|∇d| ∝ d²`: over the taps at most `(deepest / nearest)²` times the
                // corners' greatest; `D` at least `shallowest`.
                let bend = (deepest / nearest).powi(4) / shallowest;
                let moved = delta * deepest / c_lo;
                Some(PlaneDepth { moved, most: most.max(deepest), bend, ..plane })
            }
            Projection::Orthographic { .. } => {
                Some(PlaneDepth { moved: delta / f.normal.z.abs(), ..plane })
            }
        }
    }

    /// `ℓ(t)` at texel `(col, row)`'s centre (perspective): `n · (x tan, y tan, 1)`.
    fn ell(&self, face: &Face, col: i64, row: i64) -> f64 {
        let (x, y) = face.map_xy(col, row);
        let Projection::Perspective { tan_half } = face.view.projection else { return 1.0 };
        let t = tan_half as f64;
        self.normal.x * x * t + self.normal.y * y * t + self.normal.z
    }

    /// The plane's depth at texel `(col, row)`'s centre, for the least and greatest `c`.
    fn at(&self, face: &Face, col: i64, row: i64) -> (f64, f64) {
        let (n, (lo, hi)) = (self.normal, self.offset);
        match face.view.projection {
            Projection::Perspective { .. } => {
                let ell = self.ell(face, col, row);
                let (a, b) = (lo / ell, hi / ell);
                (a.min(b), a.max(b))
            }
            Projection::Orthographic { half } => {
                let (x, y) = face.map_xy(col, row);
                let along = n.x * x * half as f64 + n.y * y * half as f64;
                let (a, b) = ((lo - along) / n.z, (hi - along) / n.z);
                (a.min(b), a.max(b))
            }
        }
    }
}

impl Face {
    /// The map coordinates `(x, y)` in `[−1, 1]` of texel `(col, row)`'s centre.
    fn map_xy(&self, col: i64, row: i64) -> (f64, f64) {
        let size = self.size as f64;
        (2.0 * (col as f64 + 0.5) / size - 1.0, 1.0 - 2.0 * (row as f64 + 0.5) / size)
    }
}

/// The terms of `F_B ± M_B` that do not depend on the block.
struct Parts {
    /// `k + ½`.
    reach: f64,
    /// The least and greatest `d`, and of `b = b₀ + s |∇d|` (each with its slack).
    d: (f64, f64),
    b: (f64, f64),
    /// The greatest `|∂d/∂u| + |∂d/∂v|`.
    grad: f64,
    /// `δ`.
    delta: f64,
}

impl Parts {
    fn of(f: &Footprint, delta: f64, bias: &Bias) -> Parts {
        let c = &f.corners;
        let (d, length) = (spread(c.map(|c| c.d), 0.0), spread(c.map(|c| c.length), 0.0));
        let slack_length = length.1 * f.slack_psi;
        let (b0, s) = (bias.constant as f64, bias.slope as f64);
        let b = (b0 + s * (length.0 - slack_length), b0 + s * (length.1 + slack_length));
        let grad = c.iter().map(|c| c.grad.0.abs() + c.grad.1.abs()).fold(0.0, f64::max);
        Parts { reach: bias.pcf as f64 + 0.5, d, b, grad, delta }
    }

    /// Whether block `(col, row)`'s bounds find every tap lit, and every tap dark.
    fn block(&self, blocks: &Blocks, col: usize, row: usize, f: &Footprint) -> (bool, bool) {
        let bound = blocks.get(row * blocks.side as usize + col);
        let (g_u, g_v) = (bound.slope.0 as f64, bound.slope.1 as f64);
        let half = BLOCK as f64 / 2.0;
        let m = (col as f64 * BLOCK as f64 + half, row as f64 * BLOCK as f64 + half);
        let c = &f.corners;
        let along = c.map(|c| g_u * c.u + g_v * c.v);
        let phi = [0, 1, 2].map(|i| c[i].d - along[i]);
        let margin = c.map(|c| (c.grad.0 - g_u).abs() + (c.grad.1 - g_v).abs());
        let margin = spread(margin, 0.0).1 * self.reach + self.grad * f.slack_psi * self.reach;
        // What moving `P` by `δ` (and `(u, v)` by their rounding) changes, and the tap
        // sums' rounding.
        let moved = self.delta + (g_u.abs() + g_v.abs() + self.grad) * f.slack_uv;
        let terms = self.d.1 + self.b.1 + margin + self.grad * (self.reach + 1.0);
        let slack = moved + ROUNDING * terms;
        let g_m = g_u * m.0 + g_v * m.1;
        let greatest_f = spread(phi, 0.0).1 + g_m - self.b.0;
        let least_f = self.d.0 - spread(along, 0.0).1 + g_m - self.b.1;
        let lit = greatest_f + margin + slack <= bound.least as f64;
        let dark = least_f - margin - slack > bound.greatest as f64;
        (lit, dark)
    }
}

/// Lit if `each` finds every cell of the rectangle lit, dark if it finds every one dark
/// (and `may_be_dark`), else open — stopping at the first cell that rules out both.
fn every(
    rows: (i64, i64),
    cols: (i64, i64),
    may_be_dark: bool,
    mut each: impl FnMut(i64, i64) -> (bool, bool),
) -> Verdict {
    let (mut lit, mut dark) = (true, may_be_dark);
    for row in rows.0..=rows.1 {
        for col in cols.0..=cols.1 {
            let (l, d) = each(col, row);
            (lit, dark) = (lit && l, dark && d);
            if !(lit || dark) {
                return Verdict::Open;
            }
        }
    }
    match (lit, dark) {
        (true, _) => Verdict::Lit,
        (false, true) => Verdict::Dark,
        (false, false) => Verdict::Open,
    }
}

/// The least and greatest of `x`, widened by `slack`.
fn spread(x: [f64; 3], slack: f64) -> (f64, f64) {
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo - slack, hi + slack)
}

/// `v` in `f64`.
fn wide(v: Vec3) -> DVec3 {
    v.as_dvec3()
}
