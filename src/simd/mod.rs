//! Several-lane `f32` arithmetic for the per-pixel loops, the one place that touches the
//! instruction set: 16 lanes of AVX-512 where the build targets it, else 8 of AVX2, else 4
//! of SSE2 on x86_64 (part of its baseline, so always present), plain arrays of 4
//! elsewhere. `+ − × ÷ √` are
//! the IEEE operations of each lane, rounding exactly as the scalar ones do; the one
//! approximation is [`F32s::rsqrt`] (relative error about 2⁻²²), used for normalising. A
//! wide path built from these differs from the scalar path by that and by any reordering of
//! its arithmetic, which its tests bound.
//!
//! # Backends
//!
//! This file holds the API and the code shared by all backends; each backend is one file,
//! chosen at compile time, and [`BACKEND`] names the one built:
//!
//! | backend    | file          | lanes | built when                                              |
//! |------------|---------------|-------|---------------------------------------------------------|
//! | AVX-512    | `avx512.rs`   | 16    | x86_64 with `target_feature = "avx512f"`, no feature     |
//! | AVX2       | `avx2.rs`     | 8     | x86_64 with `avx2` but not `avx512f`, or with `simd-avx2` |
//! | SSE2       | `sse2.rs`     | 4     | x86_64 otherwise, or with the feature `simd-sse2`       |
//! | portable   | `portable.rs` | 4     | other architectures, or with the feature `simd-portable` |
//!
//! (`x86.rs` writes the AVX2 and SSE2 backends from one macro; AVX-512's conditions are
//! bit masks rather than vectors, so it is its own file.) `.cargo/config.toml` builds with
//! `-C target-cpu=native`, so a CPU with AVX-512 gets the 16-lane backend by default, one
//! with AVX2 the 8-lane one. The cargo
//! features exist mainly for testing, as tiny-skia's `simd` feature does: they compile a
//! backend this CPU's build would not, with the same compiler flags, so the dependencies
//! already built are reused (changing `RUSTFLAGS` instead rebuilds all of them).
//!
//! - `simd-avx2`: the 8-lane AVX2 backend even where the build has AVX-512 — what a build
//!   for a CPU without it gets. Without AVX2 it has no effect.
//! - `simd-sse2`: the 4-lane SSE2 backend even where the build has AVX2 — what a build for
//!   any x86_64 (`-C target-cpu=x86-64`) gets. Off x86_64 it has no effect (there is no
//!   SSE2 there): the portable backend is built as without it.
//! - `simd-portable`: the portable arrays on any architecture, x86_64 included.
//! - Both: `simd-portable` wins. Cargo unifies a crate's features across everything that
//!   depends on it (and `--all-features` turns both on), so a `compile_error!` would make
//!   such builds fail; each feature only narrows the instruction set used, and the
//!   narrower request honours both.
//!
//! # Safety
//!
//! The x86 backends are the crate's only unsafe code (`#![deny(unsafe_code)]` at the root,
//! allowed on this module alone); the portable backend has none. Each `unsafe` block says
//! which of these preconditions it relies on and why it holds:
//!
//! - *Instruction set*: an intrinsic may run only on a CPU with its instruction set. Each
//!   x86 file is compiled only under a `cfg` that guarantees it: `target_feature = "avx2"`
//!   (which implies AVX) for `avx2.rs` — the build's promise that the CPU has it — and
//!   SSE2, part of every x86_64, for `sse2.rs`.
//! - *Memory*: the unaligned loads and stores read or write one vector, [`LANES`] elements,
//!   at a pointer into an array of exactly [`LANES`] elements of the lane type.
//! - *Indices*: the AVX2 gather reads `table[i]` unchecked; `F32s::gather` is therefore an
//!   `unsafe fn` in every backend, and its one caller, [`F32s::lerp_table`], clamps the
//!   indices into the table first.
#![warn(unsafe_op_in_unsafe_fn)]

use glam::Vec3;
use std::ops::{Add, AddAssign, Neg, Sub};

// The backend selection. The four conditions are mutually exclusive and cover every
// target; `simd-portable` takes precedence over `simd-sse2`, which takes it over
// `simd-avx2`, which takes it over AVX-512.
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    not(any(feature = "simd-avx2", feature = "simd-sse2", feature = "simd-portable"))
))]
mod avx512;
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    not(any(feature = "simd-avx2", feature = "simd-sse2", feature = "simd-portable"))
))]
use avx512 as backend;

#[cfg(all(
    target_arch = "x86_64",
    not(feature = "simd-portable"),
    any(feature = "simd-sse2", not(target_feature = "avx512f"), feature = "simd-avx2")
))]
mod x86;

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    any(not(target_feature = "avx512f"), feature = "simd-avx2"),
    not(any(feature = "simd-sse2", feature = "simd-portable"))
))]
mod avx2;
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    any(not(target_feature = "avx512f"), feature = "simd-avx2"),
    not(any(feature = "simd-sse2", feature = "simd-portable"))
))]
use avx2 as backend;

#[cfg(all(
    target_arch = "x86_64",
    any(feature = "simd-sse2", not(target_feature = "avx2")),
    not(feature = "simd-portable")
))]
mod sse2;
#[cfg(all(
    target_arch = "x86_64",
    any(feature = "simd-sse2", not(target_feature = "avx2")),
    not(feature = "simd-portable")
))]
use sse2 as backend;

#[cfg(any(not(target_arch = "x86_64"), feature = "simd-portable"))]
mod portable;
#[cfg(any(not(target_arch = "x86_64"), feature = "simd-portable"))]
use portable as backend;

use backend::{Lanes, MaskLanes};

/// Lanes per vector: 16 for the AVX-512 backend, 8 for AVX2 (the default where the build
/// targets one of them, as `-C target-cpu=native` on a CPU that has it does), 4 for SSE2
/// and portable.
pub const LANES: usize = backend::LANES;

/// The backend built: `"AVX-512"`, `"AVX2"`, `"SSE2"` or `"portable"` (see the module doc).
pub const BACKEND: &str = backend::NAME;

/// Whether the backend stores a partial group's lanes by masked stores (AVX-512) rather
/// than one by one: what makes a wide path pay for spans of a few pixels.
pub const MASKED_STORES: bool = backend::MASKED_STORES;

/// The bits of a full mask, `2^LANES − 1`.
pub const ALL_LANES: u32 = (1 << LANES) - 1;

/// [`LANES`] `f32` lanes.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct F32s(Lanes);

/// [`LANES`] lane conditions, as produced by comparisons of [`F32s`] (all bits set or
/// clear).
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct Mask(MaskLanes);

impl F32s {
    /// The lane indices `[0, 1, …, LANES − 1]`, for stepping an interpolant across pixels.
    #[inline(always)]
    pub fn lane_index() -> Self {
        F32s::from_array(std::array::from_fn(|k| k as f32))
    }
    /// `self > other` per lane (false for NaN).
    #[inline(always)]
    pub fn gt(self, other: Self) -> Mask {
        other.lt(self)
    }
    /// `self ≥ other` per lane (false for NaN).
    #[inline(always)]
    pub fn ge(self, other: Self) -> Mask {
        other.le(self)
    }
    /// Lane `k`.
    #[inline(always)]
    pub fn lane(self, k: usize) -> f32 {
        self.to_array()[k]
    }
    /// The value every lane of `mask` holds, if they all hold the same one (and `mask`
    /// has a lane).
    #[inline(always)]
    pub fn common(self, mask: Mask) -> Option<f32> {
        let lanes = mask.bits();
        let first = self.lane(lanes.trailing_zeros() as usize % LANES);
        let same = self.ge(F32s::splat(first)) & self.le(F32s::splat(first));
        (lanes != 0 && same.bits() & lanes == lanes).then_some(first)
    }
    /// `table` read with linear interpolation at the fractional positions `t`:
    /// `a + (b − a) f` with `a = table[⌊t⌋]`, `b = table[⌊t⌋ + 1]`, `f = t − ⌊t⌋` — the
    /// scalar `PowTable::eval`'s arithmetic. `t` is first clamped to `[0, len − 2]` (NaN
    /// to 0), so every read is in bounds. `table` needs 2 to [`MAX_TABLE`] entries (then
    /// `len − 2` is exactly an `f32`, so the clamp cannot round past the end).
    #[inline(always)]
    pub fn lerp_table(table: &[f32], t: F32s) -> F32s {
        assert!((2..=MAX_TABLE).contains(&table.len()), "a table of 2 to 2^24 + 2 entries");
        let last = F32s::splat((table.len() - 2) as f32); // exact: len − 2 ≤ 2²⁴
        let t = t.max(F32s::splat(0.0)).min(last);
        let (k, index) = t.trunc_and_index();
        let frac = t - k;
        // SAFETY (indices): `t` is clamped to `[0, len − 2]` just above (`max` gives 0 for
        // NaN; `len − 2` is an exact f32), so each truncated index is in `0..=len − 2`: in
        // bounds of `table` (len entries) and of `table[1..]` (len − 1).
        let (a, b) = unsafe { (F32s::gather(table, index), F32s::gather(&table[1..], index)) };
        a + (b - a) * frac // b = table[k + 1]
    }
}

/// The channels of `colours` as one slice of floats, `[x₀, y₀, z₀, x₁, …]`: so that a loop
/// over each channel value alike (the display stage's quantizing) runs in lanes.
#[inline]
pub fn channels_of(colours: &[Vec3]) -> &[f32] {
    // `glam::Vec3` is `#[repr(C)] { x, y, z }` of `f32`: three floats, no padding.
    const _: () = assert!(std::mem::size_of::<Vec3>() == 12 && std::mem::align_of::<Vec3>() == 4);
    // SAFETY: by the layout above, `colours` is `3 · len` initialised floats, aligned for
    // `f32`, borrowed for as long as the result.
    unsafe { std::slice::from_raw_parts(colours.as_ptr().cast::<f32>(), colours.len() * 3) }
}

/// Asks for the cache lines holding `items` in order to write them (`prefetchw`): a
/// hint, which never faults and does nothing where the instruction set has none.
#[inline(always)]
pub fn prefetch_for_write<T>(items: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_ET0};
        let first = items.as_ptr().cast::<i8>();
        let (skew, bytes) = (first as usize % 64, std::mem::size_of_val(items));
        for line in (0..skew + bytes).step_by(64) {
            // SAFETY: a prefetch is a hint: it reads nothing and never faults. The
            // addresses are those of the slice's lines (`wrapping_*`: not dereferenced).
            unsafe { _mm_prefetch::<_MM_HINT_ET0>(first.wrapping_sub(skew).wrapping_add(line)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = items;
}

impl F32s {
    /// Each lane truncated toward zero, for lanes within the range of `i32` (others, and
    /// NaN, give a backend's own value).
    #[inline(always)]
    pub fn trunc(self) -> F32s {
        self.trunc_and_index().0
    }

    /// The first `values.len()` lanes from `values` (at most [`LANES`] of them), the
    /// others `fill`.
    #[inline(always)]
    pub fn load_or(values: &[f32], fill: f32) -> F32s {
        match <[f32; LANES]>::try_from(values) {
            Ok(full) => F32s::from_array(full),
            Err(_) => F32s::load_partial(&values[..values.len().min(LANES)], fill),
        }
    }
}

impl F32s {
    /// Lane `k` written to `out[k]` for each set bit `k` of `mask`, the other entries left
    /// as they are (a group's passing depths into a tile). `out` must reach the highest
    /// set lane.
    #[inline(always)]
    pub fn store_where(self, out: &mut [f32], mask: u32) {
        if let Some(mask) = lanes_within(mask, out.len()) {
            self.store_where_unchecked(out, mask);
        }
    }
}

impl Vec3s {
    /// Lane `k` written to `out[k]` for each set bit `k` of `mask`, the other entries left
    /// as they are (a group's passing colours into a tile). `out` must reach the highest
    /// set lane.
    #[inline(always)]
    pub fn store_where(self, out: &mut [Vec3], mask: u32) {
        if let Some(mask) = lanes_within(mask, out.len()) {
            self.store_where_unchecked(out, mask);
        }
    }
}

/// `mask`'s lanes, if it has any, checked to lie within a slice of `len` entries (the
/// precondition of the backends' `store_where_unchecked`).
#[inline(always)]
fn lanes_within(mask: u32, len: usize) -> Option<u32> {
    let mask = mask & ALL_LANES;
    (mask != 0).then(|| {
        let highest = mask.ilog2() as usize;
        assert!(len > highest, "a lane beyond the slice");
        mask
    })
}

// The stores, reductions and row reads of the backends without masked stores, reduction
// instructions or fast row transposes (all but AVX-512): the set lanes stored one by
// one, lowest first; the lanes reduced pairwise; rows read by gathers.
#[cfg(not(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    not(any(feature = "simd-avx2", feature = "simd-sse2", feature = "simd-portable"))
)))]
impl F32s {
    /// [`F32s::store_where`] with `mask` non-zero and `out` long enough: lane by lane.
    #[inline(always)]
    fn store_where_unchecked(self, out: &mut [f32], mask: u32) {
        store_set_lanes(&self.to_array(), out, mask);
    }

    /// The least lane (for lanes without NaN, as a map's bounds are).
    #[inline(always)]
    pub fn min_across(self) -> f32 {
        pairwise(self.to_array(), f32::min)
    }

    /// The greatest lane (for lanes without NaN).
    #[inline(always)]
    pub fn max_across(self) -> f32 {
        pairwise(self.to_array(), f32::max)
    }

    /// `table[i + j]` for `j` in `0..4`, as four vectors: four gathers.
    ///
    /// # Safety
    ///
    /// Every `i + 3` must be in `0..table.len()` (and every `i ≥ 0`).
    #[inline(always)]
    unsafe fn gather_rows_of_four(table: &[f32], i: [i32; LANES]) -> [F32s; 4] {
        // SAFETY: each `i + j ≤ i + 3` is in bounds of `table`, so `i` is in bounds of
        // `table[j..]` (this function's contract).
        std::array::from_fn(|j| unsafe { F32s::gather(&table[j..], i) })
    }
}

#[cfg(not(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    not(any(feature = "simd-avx2", feature = "simd-sse2", feature = "simd-portable"))
)))]
impl Vec3s {
    /// [`Vec3s::store_where`] with `mask` non-zero and `out` long enough: lane by lane.
    #[inline(always)]
    fn store_where_unchecked(self, out: &mut [Vec3], mask: u32) {
        store_set_lanes(&self.to_lanes(), out, mask);
    }
}

/// `out[k] = values[k]` for each set bit `k` of `mask`.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "avx512f"), allow(dead_code))]
#[inline(always)]
fn store_set_lanes<T: Copy>(values: &[T; LANES], out: &mut [T], mask: u32) {
    let mut lanes = mask;
    while lanes != 0 {
        let k = lanes.trailing_zeros() as usize; // the set bits only, lowest first
        out[k] = values[k];
        lanes &= lanes - 1;
    }
}

/// `f` folded over the lanes pairwise, halving them each step: `log₂ LANES` dependent
/// steps, not `LANES − 1`.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "avx512f"), allow(dead_code))]
#[inline(always)]
fn pairwise(mut lanes: [f32; LANES], f: impl Fn(f32, f32) -> f32) -> f32 {
    let mut n = LANES;
    while n > 1 {
        n /= 2;
        for i in 0..n {
            lanes[i] = f(lanes[i], lanes[i + n]);
        }
    }
    lanes[0]
}

/// `values` (fewer than [`LANES`]) padded with `fill`: the partial load of the backends
/// without masked loads.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "avx512f"), allow(dead_code))]
#[inline(always)]
fn padded(values: &[f32], fill: f32) -> [f32; LANES] {
    let mut lanes = [fill; LANES];
    lanes[..values.len()].copy_from_slice(values);
    lanes
}

/// A row-major grid of `f32` (a depth map) checked once for [`Grid::read`]: whole rows,
/// at most `i32::MAX` entries, at most 2²⁴ rows and columns (each index bound then an
/// exact `f32`).
#[derive(Clone, Copy, Debug)]
pub struct Grid<'a> {
    cells: &'a [f32],
    width: usize,
    rows: usize,
}

impl<'a> Grid<'a> {
    /// `cells` as rows of `width`, or `None` if they do not fit the limits above.
    pub fn new(cells: &'a [f32], width: usize) -> Option<Self> {
        let rows = cells.len().checked_div(width)?;
        let fits = rows > 0 && rows * width == cells.len() && cells.len() <= i32::MAX as usize;
        (fits && width <= 1 << 24 && rows <= 1 << 24).then_some(Grid { cells, width, rows })
    }

    /// `cells` as a `side × side` square, or `None` if they are not one within the limits
    /// above: [`Grid::new`] without its division (a 64-bit divide costs tens of cycles,
    /// more than the rest of a shadow lookup's set-up, and each lookup makes grids).
    #[inline]
    pub fn square(cells: &'a [f32], side: usize) -> Option<Self> {
        let fits = side > 0 && side <= 1 << 24 && side * side == cells.len();
        (fits && cells.len() <= i32::MAX as usize).then_some(Grid {
            cells,
            width: side,
            rows: side,
        })
    }

    /// `cells[r · width + c]` per lane, at row `r` and column `c` each first clamped into
    /// the grid (NaN to 0) and truncated: every read is in bounds, whatever the lanes hold.
    #[inline(always)]
    pub fn read(&self, row: F32s, col: F32s) -> F32s {
        let clamp = |x: F32s, n: usize| x.max(F32s::splat(0.0)).min(F32s::splat((n - 1) as f32));
        let (_, r) = clamp(row, self.rows).trunc_and_index();
        let (_, c) = clamp(col, self.width).trunc_and_index();
        let width = self.width as i32; // ≤ 2²⁴ (checked in `new`)
        let index: [i32; LANES] = std::array::from_fn(|k| r[k] * width + c[k]);
        // SAFETY (indices): `max` gives 0 for NaN and `rows − 1`, `width − 1` are exact
        // f32 (≤ 2²⁴, `new`), so each `r` is in `0..rows` and each `c` in `0..width`;
        // `r·width + c < rows·width = len ≤ i32::MAX` (`new`): no overflow, in bounds.
        unsafe { F32s::gather(self.cells, index) }
    }

    /// The scalar [`Grid::read`], with the same clamping.
    #[inline(always)]
    pub fn read_one(&self, row: f32, col: f32) -> f32 {
        let clamp = |x: f32, n: usize| x.max(0.0).min((n - 1) as f32) as usize;
        self.cells[clamp(row, self.rows) * self.width + clamp(col, self.width)]
    }

    /// The `(2 reach + 1)²` cells about (`row`, `col`) per lane, if every lane's lie in
    /// the grid (`row`, `col` whole numbers; false for NaN): then [`Window::tap`] reads
    /// them as [`Grid::read`] would, without clamping.
    #[inline(always)]
    pub fn window(&self, row: F32s, col: F32s, reach: usize) -> Option<Window<'a>> {
        let inside = |x: F32s, n: usize| {
            let (lo, hi) =
                (F32s::splat(reach as f32), F32s::splat(n.checked_sub(reach + 1)? as f32));
            Some((lo.le(x) & x.le(hi)).bits())
        };
        let all = (1u32 << LANES) - 1;
        if inside(row, self.rows)? & inside(col, self.width)? != all {
            return None;
        }
        let ((_, r), (_, c)) = (row.trunc_and_index(), col.trunc_and_index());
        let (width, reach_i) = (self.width as i32, reach as i32); // ≤ 2²⁴ (`new`)
        let base: [i32; LANES] =
            std::array::from_fn(|k| (r[k] - reach_i) * width + (c[k] - reach_i));
        let last = base.iter().copied().fold(0, i32::max);
        Some(Window { grid: *self, base, last, reach })
    }

    /// The scalar [`Grid::window`]: the index of the window's first cell.
    #[inline(always)]
    pub fn window_one(&self, row: f32, col: f32, reach: usize) -> Option<WindowOne<'a>> {
        let inside =
            |x: f32, n: usize| n > 2 * reach && reach as f32 <= x && x <= (n - 1 - reach) as f32;
        (inside(row, self.rows) && inside(col, self.width)).then(|| WindowOne {
            grid: *self,
            base: (row as usize - reach) * self.width + (col as usize - reach),
            reach,
        })
    }
}

/// A square of cells of four numbers each, row-major, read four numbers a lane at once:
/// what a lane reads of a [`Grid`] four times, in one load.
#[derive(Clone, Copy, Debug)]
pub struct Quads<'a> {
    cells: &'a [[f32; 4]],
    side: usize,
}

impl<'a> Quads<'a> {
    /// `cells` as a `side × side` square, or `None` if they are not one, or hold more
    /// than `i32::MAX` numbers (a lane's index into them is an `i32`).
    #[inline]
    pub fn square(cells: &'a [[f32; 4]], side: usize) -> Option<Self> {
        let fits = side > 0 && side <= 1 << 24 && side * side == cells.len();
        (fits && 4 * cells.len() <= i32::MAX as usize).then_some(Quads { cells, side })
    }

    /// The cell at row `r` and column `c` per lane, each first clamped into the square
    /// (NaN to 0) and truncated, as [`Grid::read`] clamps: its four numbers as four
    /// vectors.
    #[inline(always)]
    pub fn read(&self, row: F32s, col: F32s) -> [F32s; 4] {
        let last = F32s::splat((self.side - 1) as f32); // exact: side ≤ 2²⁴
        let clamp = |x: F32s| x.max(F32s::splat(0.0)).min(last);
        let ((_, r), (_, c)) = (clamp(row).trunc_and_index(), clamp(col).trunc_and_index());
        let side = self.side as i32;
        let index: [i32; LANES] = std::array::from_fn(|k| 4 * (r[k] * side + c[k]));
        // SAFETY (indices): each `r`, `c` is in `0..side` (the clamp; `max` gives 0 for
        // NaN), so `index + 3 < 4 side² = 4 len ≤ i32::MAX` (`square`): no overflow, and
        // in bounds of the cells' numbers.
        unsafe { F32s::gather_rows_of_four(self.cells.as_flattened(), index) }
    }

    /// The scalar [`Quads::read`], with the same clamping.
    #[inline(always)]
    pub fn read_one(&self, row: f32, col: f32) -> [f32; 4] {
        let clamp = |x: f32| x.max(0.0).min((self.side - 1) as f32) as usize;
        self.cells[clamp(row) * self.side + clamp(col)]
    }
}

/// [`LANES`] windows of a [`Grid`], each inside it ([`Grid::window`]).
#[derive(Clone, Copy, Debug)]
pub struct Window<'a> {
    grid: Grid<'a>,
    /// Per lane, the index of its first cell, `(row − reach, col − reach)`.
    base: [i32; LANES],
    /// The greatest of `base`.
    last: i32,
    reach: usize,
}

impl Window<'_> {
    /// The cell `(dr, dc)` from each lane's first (`dr`, `dc` in `0..=2 reach`).
    #[inline(always)]
    pub fn tap(&self, dr: usize, dc: usize) -> F32s {
        assert!(dr <= 2 * self.reach && dc <= 2 * self.reach, "a tap outside the window");
        let offset = dr * self.grid.width + dc;
        // SAFETY (indices): each lane's row lies in `reach..rows − reach` and its column
        // in `reach..width − reach` (`Grid::window`), so `base + offset` = the index of
        // (row − reach + dr, col − reach + dc), both within the grid: below `len`, and
        // `base` below `len − offset`, the length of the slice read.
        unsafe { F32s::gather(&self.grid.cells[offset..], self.base) }
    }

    /// The cells `(dr, dc + j)` from each lane's first for `j` in `0..4`, [`Window::tap`]
    /// of each, read as each lane's row of four where the backend reads rows faster than
    /// it gathers; the cells past the window's last column (`dc + j > 2 reach`) are those
    /// of the grid beyond it, or, at the grid's end, repeat the last one inside.
    #[inline(always)]
    pub fn taps_of_four(&self, dr: usize, dc: usize) -> [F32s; 4] {
        assert!(dr <= 2 * self.reach && dc <= 2 * self.reach, "a tap outside the window");
        let offset = dr * self.grid.width + dc;
        let cells = &self.grid.cells[offset..];
        if (self.last as usize) + 3 < cells.len() {
            // SAFETY (indices): every `base ≥ 0` (`Grid::window`) and `base + 3 ≤ last + 3`
            // is below `cells.len()`, just checked.
            return unsafe { F32s::gather_rows_of_four(cells, self.base) };
        }
        let last = 2 * self.reach;
        std::array::from_fn(|j| self.tap(dr, (dc + j).min(last)))
    }
}

/// One window of a [`Grid`] ([`Grid::window_one`]).
#[derive(Clone, Copy, Debug)]
pub struct WindowOne<'a> {
    grid: Grid<'a>,
    base: usize,
    reach: usize,
}

impl WindowOne<'_> {
    /// The window's reach: its taps are `(dr, dc)` in `0..=2 reach`.
    #[inline(always)]
    pub fn reach(&self) -> usize {
        self.reach
    }

    /// The scalar [`Window::tap`].
    #[inline(always)]
    pub fn tap(&self, dr: usize, dc: usize) -> f32 {
        assert!(dr <= 2 * self.reach && dc <= 2 * self.reach, "a tap outside the window");
        self.grid.cells[self.base + dr * self.grid.width + dc]
    }
}

/// The most entries [`F32s::lerp_table`] reads from: every index below it is exactly an
/// `f32`.
pub const MAX_TABLE: usize = (1 << 24) + 2;

impl Mask {
    /// Every lane set.
    #[inline(always)]
    pub fn all_set() -> Self {
        Mask::from_bools([true; LANES])
    }
    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.bits() != 0
    }
    /// Whether lane `k` is set.
    #[inline(always)]
    pub fn test(self, k: usize) -> bool {
        self.bits() & (1 << k) != 0
    }
}

impl AddAssign for F32s {
    #[inline(always)]
    fn add_assign(&mut self, o: F32s) {
        *self = *self + o;
    }
}

impl Neg for F32s {
    type Output = F32s;
    #[inline(always)]
    fn neg(self) -> F32s {
        F32s::splat(0.0) - self
    }
}

/// [`LANES`] 3-vectors, one per lane, stored as three [`F32s`] (structure of arrays).
#[derive(Clone, Copy, Debug)]
pub struct Vec3s {
    /// The x components.
    pub x: F32s,
    /// The y components.
    pub y: F32s,
    /// The z components.
    pub z: F32s,
}

impl Vec3s {
    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        Vec3s { x: F32s::splat(v.x), y: F32s::splat(v.y), z: F32s::splat(v.z) }
    }
    /// The vectors `c + k a` for lanes `k = 0..LANES`: a plane's value across pixels.
    #[inline(always)]
    pub fn ramp(c: Vec3, a: Vec3) -> Self {
        let k = F32s::lane_index();
        let r = |c: f32, a: f32| F32s::splat(c) + k * F32s::splat(a);
        Vec3s { x: r(c.x, a.x), y: r(c.y, a.y), z: r(c.z, a.z) }
    }
    /// The vectors `v`, lane `k` holding `v[k]`.
    #[inline(always)]
    pub fn from_lanes(v: [Vec3; LANES]) -> Self {
        Vec3s {
            x: F32s::from_array(v.map(|v| v.x)),
            y: F32s::from_array(v.map(|v| v.y)),
            z: F32s::from_array(v.map(|v| v.z)),
        }
    }
    /// The vectors, lane by lane.
    #[inline(always)]
    pub fn to_lanes(self) -> [Vec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|k| Vec3::new(x[k], y[k], z[k]))
    }
    /// Lane `k` as a vector.
    #[inline(always)]
    pub fn lane(self, k: usize) -> Vec3 {
        Vec3::new(self.x.lane(k), self.y.lane(k), self.z.lane(k))
    }
    /// The dot product per lane.
    #[inline(always)]
    pub fn dot(self, o: Self) -> F32s {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// The dot product of each lane with the one vector `o`.
    #[inline(always)]
    pub fn dot_splat(self, o: Vec3) -> F32s {
        self.x * F32s::splat(o.x) + self.y * F32s::splat(o.y) + self.z * F32s::splat(o.z)
    }
    /// Each lane scaled by its own factor.
    #[inline(always)]
    pub fn scale(self, s: F32s) -> Self {
        Vec3s { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    /// The length per lane.
    #[inline(always)]
    pub fn length(self) -> F32s {
        self.dot(self).sqrt()
    }
    /// Each lane divided by its length (by [`F32s::rsqrt`], so to about 2⁻²² relative),
    /// or zero where the length is zero or not finite (as `glam::Vec3::normalize_or_zero`).
    #[inline(always)]
    pub fn normalize_or_zero(self) -> Self {
        self.normalize_and_length().0
    }
    /// [`Vec3s::normalize_or_zero`] and the length per lane, from one `1/√`.
    #[inline(always)]
    pub fn normalize_and_length(self) -> (Self, F32s) {
        let d2 = self.dot(self);
        let rcp = d2.rsqrt();
        // rcp > 0 and finite: rcp < ∞ rejects ∞ and, being false for NaN, NaN too.
        let ok = rcp.gt(F32s::splat(0.0)) & rcp.lt(F32s::splat(f32::INFINITY));
        let s = ok.select(rcp, F32s::splat(0.0));
        (self.scale(s), d2 * s)
    }
}

impl Add for Vec3s {
    type Output = Vec3s;
    #[inline(always)]
    fn add(self, o: Vec3s) -> Vec3s {
        Vec3s { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl AddAssign for Vec3s {
    #[inline(always)]
    fn add_assign(&mut self, o: Vec3s) {
        *self = *self + o;
    }
}

impl Sub for Vec3s {
    type Output = Vec3s;
    #[inline(always)]
    fn sub(self, o: Vec3s) -> Vec3s {
        Vec3s { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl Neg for Vec3s {
    type Output = Vec3s;
    #[inline(always)]
    fn neg(self) -> Vec3s {
        Vec3s { x: -self.x, y: -self.y, z: -self.z }
    }
}
