//! The covered pixels of one row of a triangle, found exactly from its edge functions
//! without a division per row.
//!
//! Along a row the edge functions are `w_i + k s_i` at pixel `k` (`s_i = a_i · ONE`, the
//! step per pixel), and pixel `k` is inside edge `i` when `w_i + k s_i ≥ 0`. An edge with
//! `s_i > 0` bounds `k` from below, `k ≥ ⌈−w_i/s_i⌉`; one with `s_i < 0` from above,
//! `k ≤ ⌊w_i/(−s_i)⌋`. Within a tile `k < TILE`, so each bound is estimated with the
//! reciprocal of `|s_i|` (taken once a triangle and tile) and then made exact by comparing
//! `k s_i` with `w_i` in integers: the estimate is off by at most one, as `k` is below 2⁶
//! and the relative error of the estimate about 2⁻²³.

use super::edge::{Edges, ONE};
use crate::simd::{F32s, LANES};

/// `2²³`: integers of at most this magnitude, and the sums of two of them, are exact in
/// `f32`, or (the sums up to `2²⁴ + 1`) rounded without a change of sign.
const LANE_EXACT: i64 = 1 << 23;

/// A triangle's per-pixel edge steps `s_i` and the reciprocals of their magnitudes.
#[derive(Clone, Copy, Debug)]
pub struct Steps {
    step: [i64; 3],
    inv: [f32; 3],
}

impl Steps {
    /// The steps of `edges`.
    #[inline]
    pub fn new(edges: &Edges) -> Steps {
        let step = edges.a.map(|a| a * ONE);
        Steps { step, inv: step.map(|s| 1.0 / s.unsigned_abs().max(1) as f32) }
    }

    /// The first and last pixel `k < len` of a row inside all three edges, whose values at
    /// its pixel 0 are `w`; `None` if there is none. Exactly the pixels for which every
    /// `w_i + k s_i ≥ 0`.
    #[inline(always)]
    pub fn covered(&self, w: [i64; 3], len: usize) -> Option<(usize, usize)> {
        let (mut first, mut last, n) = (0i64, len as i64 - 1, len as i64);
        for i in 0..3 {
            let (w, s) = (w[i], self.step[i]);
            if s > 0 && w < 0 {
                if -w > s * (n - 1) {
                    return None; // not even the last pixel is inside
                }
                first = first.max(ceil_div(-w, s, self.inv[i]));
            } else if w < 0 {
                return None; // outside, and no step brings the row in
            } else if s < 0 && w < -s * (n - 1) {
                last = last.min(floor_div(w, -s, self.inv[i]));
            }
        }
        (first <= last).then_some((first as usize, last as usize))
    }

    /// Whether [`Steps::covered_lanes`] is exact for rows of `len` pixels:
    /// `(len − 1)|s_i| ≤ 2²³` for every edge, and the row fits a group.
    #[inline]
    pub fn fit_lanes(&self, len: usize) -> bool {
        len <= LANES && self.step.iter().all(|s| s.abs() * (len as i64 - 1) <= LANE_EXACT)
    }

    /// The pixels `k` of a row (edge values `w` at pixel 0) inside all three edges, as
    /// bits of a group: `w_i + k s_i ≥ 0` in `f32` lanes, where [`Steps::fit_lanes`]
    /// holds exactly for the row's `len` pixels (the lanes past them are left for the
    /// caller to drop). `w_i` is first clamped to `[−2²³ − 1, 2²³]`, which keeps its sign
    /// and that of `w_i + k s_i` for `k < len`: beyond the clamp `|w_i| > 2²³ ≥ k |s_i|`.
    #[inline(always)]
    pub fn covered_lanes(&self, w: [i64; 3]) -> u32 {
        let k = F32s::lane_index();
        let inside = |i: usize| {
            let w = w[i].clamp(-LANE_EXACT - 1, LANE_EXACT) as f32;
            let s = self.step[i] as f32;
            (F32s::splat(w) + k * F32s::splat(s)).ge(F32s::splat(0.0)).bits()
        };
        inside(0) & inside(1) & inside(2)
    }
}

/// `⌈q/s⌉` for `0 < q`, `0 < s`, `q/s` small: the least `k` with `k s ≥ q`, from the
/// estimate `q · inv` (`inv ≈ 1/s`).
#[inline(always)]
fn ceil_div(q: i64, s: i64, inv: f32) -> i64 {
    let mut k = (q as f32 * inv).ceil() as i64;
    while k * s < q {
        k += 1;
    }
    while k > 0 && (k - 1) * s >= q {
        k -= 1;
    }
    k
}

/// `⌊w/t⌋` for `0 ≤ w`, `0 < t`, `w/t` small: the greatest `k` with `k t ≤ w`, from the
/// estimate `w · inv` (`inv ≈ 1/t`).
#[inline(always)]
fn floor_div(w: i64, t: i64, inv: f32) -> i64 {
    let mut k = (w as f32 * inv).floor() as i64;
    while k * t > w {
        k -= 1;
    }
    while (k + 1) * t <= w {
        k += 1;
    }
    k
}
