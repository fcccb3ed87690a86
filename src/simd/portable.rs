//! The portable backend: 4 lanes in plain arrays, which the compiler may vectorise itself.
//! No unsafe code. Built on architectures other than x86_64, or with the feature
//! `simd-portable` on any (see the module doc of `simd`).

use super::{F32s, Mask};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Not, Sub};

/// Lanes per vector.
pub(super) const LANES: usize = 4;
/// Whether a partial group is stored by masked stores ([`super::F32s::store_where`]).
pub(super) const MASKED_STORES: bool = false;
/// The backend's name, for [`super::BACKEND`].
pub(super) const NAME: &str = "portable";
/// The lanes.
pub(super) type Lanes = [f32; LANES];
/// A mask: one boolean per lane.
pub(super) type MaskLanes = [bool; LANES];

/// The lanes `f(0), f(1), …`.
fn each(f: impl FnMut(usize) -> f32) -> F32s {
    F32s(std::array::from_fn(f))
}

impl F32s {
    /// All lanes `v`.
    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        F32s([v; LANES])
    }
    /// The lanes of `a`.
    #[inline(always)]
    pub fn from_array(a: [f32; LANES]) -> Self {
        F32s(a)
    }
    /// `values` (fewer than LANES) in the first lanes, `fill` in the others.
    #[inline(always)]
    pub(super) fn load_partial(values: &[f32], fill: f32) -> Self {
        F32s(super::padded(values, fill))
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES] {
        self.0
    }
    /// `√x` per lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        F32s(self.0.map(f32::sqrt))
    }
    /// `1/√x` per lane (here exactly, as `1 / x.sqrt()`).
    #[inline(always)]
    pub fn rsqrt(self) -> Self {
        F32s(self.0.map(|x| 1.0 / x.sqrt()))
    }
    /// The smaller of each pair of lanes (`other` where either is NaN).
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        each(|k| if self.0[k] < o.0[k] { self.0[k] } else { o.0[k] })
    }
    /// The larger of each pair of lanes (`other` where either is NaN).
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        each(|k| if self.0[k] > o.0[k] { self.0[k] } else { o.0[k] })
    }
    /// `self < other` per lane (false for NaN).
    #[inline(always)]
    pub fn lt(self, o: Self) -> Mask {
        Mask(std::array::from_fn(|k| self.0[k] < o.0[k]))
    }
    /// `self ≤ other` per lane (false for NaN).
    #[inline(always)]
    pub fn le(self, o: Self) -> Mask {
        Mask(std::array::from_fn(|k| self.0[k] <= o.0[k]))
    }
    /// The integer part of each lane, truncated toward zero. Lanes outside the range of
    /// `i32`, and NaN, give a backend's own value: `i32::MIN` on x86, the saturated value
    /// (0 for NaN) in the portable backend.
    #[inline(always)]
    pub fn trunc_to_i32(self) -> [i32; LANES] {
        self.0.map(|v| v as i32)
    }
    /// Each lane truncated toward zero (within `i32`), and the integers as an array.
    #[inline(always)]
    pub(super) fn trunc_and_index(self) -> (Self, [i32; LANES]) {
        let i = self.trunc_to_i32();
        (F32s(i.map(|i| i as f32)), i)
    }
    /// `table[i]` for the lane indices `i`, lane by lane.
    ///
    /// # Safety
    ///
    /// Every index must be in `0..table.len()`: the AVX2 backend's contract, shared so
    /// that `lerp_table` is one text. Here the reads are bounds-checked all the same.
    #[inline(always)]
    pub(super) unsafe fn gather(table: &[f32], i: [i32; LANES]) -> Self {
        F32s(i.map(|i| table[i as usize]))
    }
}

impl Mask {
    /// The mask of the booleans `b`.
    #[inline(always)]
    pub fn from_bools(b: [bool; LANES]) -> Self {
        Mask(b)
    }
    /// Lane `k` is set where bit `k` is.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        (0..LANES).map(|k| u32::from(self.0[k]) << k).sum()
    }
    /// Lane `k` set where bit `k` of `bits` is.
    #[inline(always)]
    pub fn from_bits(bits: u32) -> Self {
        Mask(std::array::from_fn(|k| bits & (1 << k) != 0))
    }
    /// `a` where the mask is set, `b` elsewhere.
    #[inline(always)]
    pub fn select(self, a: F32s, b: F32s) -> F32s {
        each(|k| if self.0[k] { a.0[k] } else { b.0[k] })
    }
}

macro_rules! binary {
    ($trait:ident, $f:ident, $op:tt, $ty:ident) => {
        impl $trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $f(self, o: $ty) -> $ty {
                $ty(std::array::from_fn(|k| self.0[k] $op o.0[k]))
            }
        }
    };
}
binary!(Add, add, +, F32s);
binary!(Sub, sub, -, F32s);
binary!(Mul, mul, *, F32s);
binary!(Div, div, /, F32s);
binary!(BitAnd, bitand, &, Mask);
binary!(BitOr, bitor, |, Mask);

impl Not for Mask {
    type Output = Mask;
    #[inline(always)]
    fn not(self) -> Mask {
        Mask(self.0.map(|b| !b))
    }
}
