//! Depth bounds per block of a map, so that most lookups skip the filter.
//!
//! Far from any shadow edge all `(2k + 1)²` taps of the percentage-closer filter agree:
//! every one lit, or every one in shadow. For each block of [`BLOCK`]`²` texels the map
//! keeps the least and the greatest stored depth over every texel a kernel of radius `k`
//! centred in the block can reach (`+∞` as the greatest where that reaches off the map,
//! whose taps count as lit). A lookup whose tap depths `d_tap − b` all lie at or below the
//! least is lit (visibility 1) and one whose tap depths all lie above the greatest is in
//! shadow (0), without reading a tap: the result the taps would give, as long as the
//! bounds on `d_tap` are conservative ([`super::lookup`] widens them past rounding).

use rayon::prelude::*;

/// The side of a block, in texels.
pub const BLOCK: u32 = 8;

/// The bounds of every block of one face.
#[derive(Clone, Debug, PartialEq)]
pub struct Blocks {
    /// The filter radius `k` the bounds cover (a lookup with a larger one cannot use them).
    pub reach: u32,
    /// Blocks per row (and per column).
    pub side: u32,
    /// Per block, row-major: the least stored depth a kernel from it reaches.
    pub least: Vec<f32>,
    /// Per block: the greatest, `+∞` where a kernel from it reaches off the map.
    pub greatest: Vec<f32>,
}

impl Blocks {
    /// The bounds of a `size × size` map of `depth` for kernels of radius `reach`.
    pub fn of(depth: &[f32], size: u32, reach: u32) -> Blocks {
        let side = size.div_ceil(BLOCK);
        let bounds: Vec<(f32, f32)> = (0..side * side)
            .into_par_iter()
            .map(|b| block_bounds(depth, size, reach, (b % side, b / side)))
            .collect();
        let (least, greatest) = bounds.into_iter().unzip();
        Blocks { reach, side, least, greatest }
    }
}

/// The least and greatest depth over the texels of block `(bx, by)` widened by `reach`.
fn block_bounds(depth: &[f32], size: u32, reach: u32, (bx, by): (u32, u32)) -> (f32, f32) {
    let span = |b: u32| {
        let lo = (b * BLOCK) as i64 - reach as i64;
        let hi = ((b + 1) * BLOCK).min(size) as i64 - 1 + reach as i64;
        let off = lo < 0 || hi > size as i64 - 1;
        (lo.max(0) as usize, hi.min(size as i64 - 1) as usize, off)
    };
    let ((c0, c1, off_x), (r0, r1, off_y)) = (span(bx), span(by));
    let (mut least, mut greatest) = (f32::INFINITY, f32::NEG_INFINITY);
    for r in r0..=r1 {
        // Comparisons rather than `f32::min`/`max` (whose NaN rule keeps the loop scalar):
        // a map holds no NaN (a NaN depth fails the rasterizer's depth test).
        for &d in &depth[r * size as usize + c0..=r * size as usize + c1] {
            least = if d < least { d } else { least };
            greatest = if d > greatest { d } else { greatest };
        }
    }
    (least, if off_x || off_y { f32::INFINITY } else { greatest })
}
