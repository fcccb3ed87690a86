//! Depth bounds per block of a map, so that most lookups skip the filter.
//!
//! Far from any shadow edge all `(2k + 1)²` taps of the percentage-closer filter agree:
//! every one lit, or every one in shadow. Each block of [`BLOCK`]`²` texels keeps the
//! slopes `g = (g_u, g_v)` of its stored depths (per texel, along a row and down a
//! column) and the least and greatest of `d_map − g · (t − m)` over every texel `t` a
//! kernel of radius `k` centred in the block can reach, `m` the block's centre and texel
//! `(c, r)` at `t = (c + ½, r + ½)`: the depths' bounds about the plane through `m` with
//! those slopes (`+∞` as the greatest where the kernel reaches off the map, whose taps
//! count as lit).
//!
//! A lookup's tap depths lie on the receiver's own plane, so `d_tap − b − g · (t − m)` is
//! linear over the kernel; when its largest value lies at or below the least bound every
//! tap is lit (visibility 1), and when its smallest lies above the greatest every tap is
//! in shadow (0), without reading a tap ([`super::lookup`] widens the bounds past
//! rounding). Bounds of the depths themselves (`g = 0`) fail on every sloped receiver:
//! across a block its own stored depth varies by `(8 + 2k) |∇d|`, more than the bias.
//! The slopes are the differences across the region's middle row and column; where they
//! do not narrow the bounds (a block across an edge, or holding empty texels) the block
//! keeps `g = 0`.

use crate::simd::{F32s, LANES};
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
    /// Per block, row-major, the four numbers a lookup reads together ([`Bound`]):
    /// `[g_u, g_v, least, greatest]` — the depth's change per texel along a row and down
    /// a column, the least `d_map − g · (t − m)` a kernel from the block reaches, and the
    /// greatest (`+∞` where a kernel reaches off the map). Side by side, so that a lane
    /// reads its block's in one load.
    pub bounds: Vec<[f32; 4]>,
}

/// One block's slopes and bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// `(g_u, g_v)`.
    pub slope: (f32, f32),
    /// The least `d_map − g · (t − m)`.
    pub least: f32,
    /// The greatest (`+∞` off the map).
    pub greatest: f32,
}

impl Bound {
    /// The bounds of a region of `+∞` alone (what [`Blocks::of`] finds there: no finite
    /// slope, so the depths' own bounds).
    pub const EMPTY: Bound =
        Bound { slope: (0.0, 0.0), least: f32::INFINITY, greatest: f32::INFINITY };
}

impl Blocks {
    /// The bounds of a `size × size` map of `depth` for kernels of radius `reach`.
    pub fn of(depth: &[f32], size: u32, reach: u32) -> Blocks {
        Blocks::of_known(depth, size, reach, |_| false)
    }

    /// As [`Blocks::of`], told by `empty` which regions (columns `c0..=c1`, rows
    /// `r0..=r1`, as `[c0, r0, c1, r1]`) are known to hold `+∞` alone (undrawn tiles),
    /// whose bounds are then set without reading them.
    pub fn of_known(
        depth: &[f32],
        size: u32,
        reach: u32,
        empty: impl Fn([u32; 4]) -> bool + Sync,
    ) -> Blocks {
        let side = size.div_ceil(BLOCK);
        let n = (side * side) as usize;
        let mut bounds = vec![[0.0; 4]; n];
        // One row of blocks a task, written in place: its regions' rows stay in cache.
        let w = side as usize;
        bounds.par_chunks_mut(w).enumerate().for_each(|(by, row)| {
            for (bx, out) in row.iter_mut().enumerate() {
                let region = Region::of(size, reach, (bx as u32, by as u32));
                let b = match empty(region.rect()) {
                    true => Bound::EMPTY,
                    false => block_bound(depth, size, &region),
                };
                *out = [b.slope.0, b.slope.1, b.least, b.greatest];
            }
        });
        Blocks { reach, side, bounds }
    }

    /// Block `b`'s bounds.
    pub fn get(&self, b: usize) -> Bound {
        let [g_u, g_v, least, greatest] = self.bounds[b];
        Bound { slope: (g_u, g_v), least, greatest }
    }
}

/// The texels block `(bx, by)` widened by `reach` covers, clipped to the map.
struct Region {
    /// The first and last column.
    cols: (usize, usize),
    /// The first and last row.
    rows: (usize, usize),
    /// Whether it reached off the map.
    off: bool,
    /// The block's centre `m`, texels.
    centre: (f32, f32),
}

impl Region {
    fn of(size: u32, reach: u32, (bx, by): (u32, u32)) -> Region {
        let span = |b: u32| {
            let lo = (b * BLOCK) as i64 - reach as i64;
            let hi = ((b + 1) * BLOCK).min(size) as i64 - 1 + reach as i64;
            let off = lo < 0 || hi > size as i64 - 1;
            ((lo.max(0) as usize, hi.min(size as i64 - 1) as usize), off)
        };
        let ((cols, off_x), (rows, off_y)) = (span(bx), span(by));
        let centre = ((bx * BLOCK + BLOCK / 2) as f32, (by * BLOCK + BLOCK / 2) as f32);
        Region { cols, rows, off: off_x || off_y, centre }
    }

    /// Its columns `c0..=c1` and rows `r0..=r1` as `[c0, r0, c1, r1]`.
    fn rect(&self) -> [u32; 4] {
        let ((c0, c1), (r0, r1)) = (self.cols, self.rows);
        [c0, r0, c1, r1].map(|t| t as u32)
    }

    /// The depth at (`row`, `col`) of a `size`-wide map.
    fn at(depth: &[f32], size: u32, (row, col): (usize, usize)) -> f32 {
        depth[row * size as usize + col]
    }

    /// `t − m` of texel (`row`, `col`).
    fn offset(&self, (row, col): (usize, usize)) -> (f32, f32) {
        (col as f32 + 0.5 - self.centre.0, row as f32 + 0.5 - self.centre.1)
    }

    /// The greatest `|u − m_u|` and `|v − m_v|` of its texels.
    fn extent(&self) -> (f32, f32) {
        let (a, b) =
            (self.offset((self.rows.0, self.cols.0)), self.offset((self.rows.1, self.cols.1)));
        (a.0.abs().max(b.0.abs()), a.1.abs().max(b.1.abs()))
    }
}

/// The bounds of a block's `region`: about the plane with the region's slopes where that
/// narrows them, else of the depths themselves.
fn block_bound(depth: &[f32], size: u32, region: &Region) -> Bound {
    let g = slopes(depth, size, region).unwrap_or((0.0, 0.0));
    let (flat, sloped) = residual_bounds(depth, size, region, g);
    let width = |b: &Bound| b.greatest - b.least;
    // An empty texel (+∞) makes the sloped width NaN or +∞: the flat bounds are kept.
    let best = if width(&sloped) < width(&flat) { sloped } else { flat };
    Bound { greatest: if region.off { f32::INFINITY } else { best.greatest }, ..best }
}

/// The depths' slopes across the region's middle row and middle column (exact for a plane
/// in an orthographic map, near it in a perspective one), if finite. They set only how
/// tight the bounds are, never whether they hold.
fn slopes(depth: &[f32], size: u32, region: &Region) -> Option<(f32, f32)> {
    let ((c0, c1), (r0, r1)) = (region.cols, region.rows);
    let (r_mid, c_mid) = ((r0 + r1) / 2, (c0 + c1) / 2);
    let across = |a: f32, b: f32, n: usize| if n > 0 { (b - a) / n as f32 } else { 0.0 };
    let at = |t| Region::at(depth, size, t);
    let g_u = across(at((r_mid, c0)), at((r_mid, c1)), c1 - c0);
    let g_v = across(at((r0, c_mid)), at((r1, c_mid)), r1 - r0);
    (g_u.is_finite() && g_v.is_finite()).then_some((g_u, g_v))
}

/// The least and greatest depth over the region (exact), and of `d_map − g · (t − m)`,
/// each of those widened by a bound on the rounding of computing it in `f32`: relative
/// `2⁻²⁰` of the terms' magnitudes (a few operations of `2⁻²⁴` each). One pass for both:
/// the region is read once.
fn residual_bounds(
    depth: &[f32],
    size: u32,
    region: &Region,
    (g_u, g_v): (f32, f32),
) -> (Bound, Bound) {
    let inf = F32s::splat(f32::INFINITY);
    let (mut lo, mut hi, mut least, mut greatest) = (inf, -inf, inf, -inf);
    let (c0, c1) = region.cols;
    for row in region.rows.0..=region.rows.1 {
        let texels = &depth[row * size as usize + c0..=row * size as usize + c1];
        let (u0, v) = region.offset((row, c0));
        let base = F32s::splat(g_v * v);
        for start in chunk_starts(texels.len()) {
            let (z, i) = lanes_from(texels, start);
            let u = F32s::splat(u0) + i;
            let r = z - (base + F32s::splat(g_u) * u);
            // A map holds no NaN (a NaN depth fails the rasterizer's depth test), so
            // `min`/`max`'s NaN rule does not matter.
            (lo, hi) = (lo.min(z), hi.max(z));
            (least, greatest) = (least.min(r), greatest.max(r));
        }
    }
    let (lo, hi) = (lo.min_across(), hi.max_across());
    let (least, greatest) = (least.min_across(), greatest.max_across());
    let flat = Bound { slope: (0.0, 0.0), least: lo, greatest: hi };
    let (u_max, v_max) = region.extent();
    let along = g_u.abs() * u_max + g_v.abs() * v_max;
    let slack = (lo.abs().max(hi.abs()) + along) * (1.0 / (1 << 20) as f32);
    (flat, Bound { slope: (g_u, g_v), least: least - slack, greatest: greatest + slack })
}

/// The starts of the [`LANES`]-wide chunks covering a row of `len` texels: every
/// `LANES`-th, and the last chunk moved back to end at the row's end (overlapping the one
/// before: a texel seen twice moves no extreme). A row narrower than a chunk is one chunk
/// at 0, read by [`lanes_from`] with its last texel repeated.
fn chunk_starts(len: usize) -> impl Iterator<Item = usize> {
    let full = len.saturating_sub(LANES);
    (0..full).step_by(LANES).chain(std::iter::once(full))
}

/// The `LANES` texels of `row` from `start` and their indices in the row (one vector load;
/// a short row repeats its last texel, with its index).
#[inline(always)]
fn lanes_from(row: &[f32], start: usize) -> (F32s, F32s) {
    let part = &row[start..(start + LANES).min(row.len())];
    let last = part.len() - 1;
    let index = F32s::lane_index().min(F32s::splat(last as f32)) + F32s::splat(start as f32);
    (F32s::load_or(part, part[last]), index)
}
