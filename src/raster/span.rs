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
