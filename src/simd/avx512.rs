//! The AVX-512 backend: 16 lanes in `__m512`, conditions in `__mmask16` (one bit a lane,
//! as the comparisons produce them). Compiled only where the build enables AVX-512F
//! (`cfg(target_feature = "avx512f")`, e.g. by `-C target-cpu=native` on a CPU that has
//! it), which is the instruction-set precondition of every intrinsic here. Where the CPU
//! runs 512-bit operations at full width (measured on this project's machine: twelve
//! independent `vfmadd` chains take the same time in `zmm` as in `ymm` registers) each
//! instruction does twice the AVX2 backend's work.

use super::{F32s, Mask};
use std::arch::x86_64::*;

/// Lanes per vector.
pub(super) const LANES: usize = 16;
/// Whether a partial group is stored by masked stores ([`super::F32s::store_where`]).
pub(super) const MASKED_STORES: bool = true;
/// The backend's name, for [`super::BACKEND`].
pub(super) const NAME: &str = "AVX-512";
/// The vector of lanes.
pub(super) type Lanes = __m512;
/// A mask: bit `k` for lane `k`.
pub(super) type MaskLanes = __mmask16;

// SAFETY (every block in this file unless it says more): AVX-512F is enabled (this file's
// cfg), the instruction set of each intrinsic called.
impl F32s {
    /// All lanes `v`.
    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        F32s(unsafe { _mm512_set1_ps(v) })
    }
    /// The lanes of `a`.
    #[inline(always)]
    pub fn from_array(a: [f32; LANES]) -> Self {
        // SAFETY: also, the unaligned load reads one vector, LANES f32, from `a`, which
        // holds exactly LANES f32.
        F32s(unsafe { _mm512_loadu_ps(a.as_ptr()) })
    }
    /// `values` (fewer than LANES) in the first lanes, `fill` in the others: a masked
    /// load, which reads only the lanes of its mask.
    #[inline(always)]
    pub(super) fn load_partial(values: &[f32], fill: f32) -> Self {
        debug_assert!(values.len() < LANES);
        let mask = ((1u32 << values.len()) - 1) as u16;
        // SAFETY: also, the masked load reads only lanes `0..values.len()`, from
        // `values`, which holds that many f32 (a masked-off lane's memory is not accessed).
        F32s(unsafe { _mm512_mask_loadu_ps(_mm512_set1_ps(fill), mask, values.as_ptr()) })
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES] {
        let mut out = [0.0; LANES];
        // SAFETY: also, the unaligned store writes one vector, LANES f32, to `out`, which
        // holds exactly LANES f32.
        unsafe { _mm512_storeu_ps(out.as_mut_ptr(), self.0) };
        out
    }
    /// The least lane (for lanes without NaN, as a map's bounds are).
    #[inline(always)]
    pub fn min_across(self) -> f32 {
        unsafe { _mm512_reduce_min_ps(self.0) }
    }
    /// The greatest lane (for lanes without NaN).
    #[inline(always)]
    pub fn max_across(self) -> f32 {
        unsafe { _mm512_reduce_max_ps(self.0) }
    }
    /// `√x` per lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        F32s(unsafe { _mm512_sqrt_ps(self.0) })
    }
    /// `1/√x` per lane: the hardware estimate (relative error below 2⁻¹⁴) refined by one
    /// Newton–Raphson step, `y ← y (3 − x y²)/2`, to about 2⁻²² as in the other x86
    /// backends.
    #[inline(always)]
    pub fn rsqrt(self) -> Self {
        let y = F32s(unsafe { _mm512_rsqrt14_ps(self.0) });
        y * (F32s::splat(1.5) - F32s::splat(0.5) * self * y * y)
    }
    /// The smaller of each pair of lanes (`other` where either is NaN).
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        F32s(unsafe { _mm512_min_ps(self.0, other.0) })
    }
    /// The larger of each pair of lanes (`other` where either is NaN).
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        F32s(unsafe { _mm512_max_ps(self.0, other.0) })
    }
    /// `self < other` per lane (false for NaN).
    #[inline(always)]
    pub fn lt(self, other: Self) -> Mask {
        Mask(unsafe { _mm512_cmp_ps_mask::<_CMP_LT_OQ>(self.0, other.0) })
    }
    /// `self ≤ other` per lane (false for NaN).
    #[inline(always)]
    pub fn le(self, other: Self) -> Mask {
        Mask(unsafe { _mm512_cmp_ps_mask::<_CMP_LE_OQ>(self.0, other.0) })
    }
    /// The integer part of each lane, truncated toward zero. Lanes outside the range of
    /// `i32`, and NaN, give `i32::MIN`, as in the other x86 backends.
    #[inline(always)]
    pub fn trunc_to_i32(self) -> [i32; LANES] {
        self.trunc_and_index().1
    }
    /// Each lane truncated toward zero (within `i32`), and the integers as an array.
    #[inline(always)]
    pub(super) fn trunc_and_index(self) -> (Self, [i32; LANES]) {
        let mut out = [0i32; LANES];
        // SAFETY: also, the unaligned store writes one vector, LANES i32, to `out`, which
        // holds exactly LANES i32.
        unsafe {
            let i = _mm512_cvttps_epi32(self.0);
            _mm512_storeu_si512(out.as_mut_ptr().cast(), i);
            (F32s(_mm512_cvtepi32_ps(i)), out)
        }
    }
    /// `table[i]` for the lane indices `i`, by the AVX-512 gather, which does not check
    /// them.
    ///
    /// # Safety
    ///
    /// Every index must be in `0..table.len()`.
    #[inline(always)]
    pub(super) unsafe fn gather(table: &[f32], i: [i32; LANES]) -> Self {
        debug_assert!(i.iter().all(|&i| (i as usize) < table.len()));
        // SAFETY: also, the unaligned load reads LANES i32 from `i`, which holds exactly
        // LANES; the gather reads `table[i]` for each lane, in bounds by this function's
        // contract (scale 4 = the size of an f32).
        unsafe {
            let i = _mm512_loadu_si512(i.as_ptr().cast());
            F32s(_mm512_i32gather_ps::<4>(i, table.as_ptr()))
        }
    }

    /// `table[i + j]` for `j` in `0..4`, as four vectors: each lane's four consecutive
    /// cells read as one 128-bit load and the sixteen rows transposed in registers (a
    /// 4 × 4 transpose within each 128-bit block). Zen 4 takes about 7 ns for a 16-lane
    /// gather: in a micro-benchmark the nine gathers of a 3 × 3 filter took 53 ns, three
    /// of these reads 20 ns.
    ///
    /// # Safety
    ///
    /// Every `i + 3` must be in `0..table.len()` (and every `i ≥ 0`).
    #[inline(always)]
    pub(super) unsafe fn gather_rows_of_four(table: &[f32], i: [i32; LANES]) -> [Self; 4] {
        debug_assert!(i.iter().all(|&i| i >= 0 && (i as usize) + 3 < table.len()));
        let row = |lane: usize| {
            // SAFETY: also, the unaligned 128-bit load reads table[i..i + 4], in bounds
            // by this function's contract.
            unsafe { _mm_loadu_ps(table.as_ptr().add(i[lane] as usize)) }
        };
        // Vector `a` holds the rows of lanes a, a + 4, a + 8, a + 12 in its four blocks,
        // so that after the transpose block b of column j holds lanes 4b..4b + 4.
        let block = |a: usize| unsafe {
            let v = _mm512_castps128_ps512(row(a));
            let v = _mm512_insertf32x4::<1>(v, row(a + 4));
            let v = _mm512_insertf32x4::<2>(v, row(a + 8));
            _mm512_insertf32x4::<3>(v, row(a + 12))
        };
        let (a, b, c, d) = (block(0), block(1), block(2), block(3));
        unsafe {
            let (ab_lo, ab_hi) = (_mm512_unpacklo_ps(a, b), _mm512_unpackhi_ps(a, b));
            let (cd_lo, cd_hi) = (_mm512_unpacklo_ps(c, d), _mm512_unpackhi_ps(c, d));
            let pd = _mm512_castps_pd;
            let ps = |v: __m512d| F32s(_mm512_castpd_ps(v));
            [
                ps(_mm512_unpacklo_pd(pd(ab_lo), pd(cd_lo))),
                ps(_mm512_unpackhi_pd(pd(ab_lo), pd(cd_lo))),
                ps(_mm512_unpacklo_pd(pd(ab_hi), pd(cd_hi))),
                ps(_mm512_unpackhi_pd(pd(ab_hi), pd(cd_hi))),
            ]
        }
    }
}

impl Mask {
    /// The mask of the booleans `b`.
    #[inline(always)]
    pub fn from_bools(b: [bool; LANES]) -> Self {
        Mask(b.iter().enumerate().fold(0, |m, (k, &on)| m | (u16::from(on) << k)))
    }
    /// Lane `k` set where bit `k` of `bits` is.
    #[inline(always)]
    pub fn from_bits(bits: u32) -> Self {
        Mask(bits as u16) // the bits above LANES name no lane
    }
    /// Lane `k` is set where bit `k` is.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        u32::from(self.0)
    }
    /// `a` where the mask is set, `b` elsewhere.
    #[inline(always)]
    pub fn select(self, a: F32s, b: F32s) -> F32s {
        // The blend takes its second operand where the mask is set.
        F32s(unsafe { _mm512_mask_blend_ps(self.0, b.0, a.0) })
    }
}

macro_rules! binary {
    ($trait:ident, $f:ident, $intrinsic:ident) => {
        impl std::ops::$trait for F32s {
            type Output = F32s;
            #[inline(always)]
            fn $f(self, o: F32s) -> F32s {
                F32s(unsafe { $intrinsic(self.0, o.0) })
            }
        }
    };
}
binary!(Add, add, _mm512_add_ps);
binary!(Sub, sub, _mm512_sub_ps);
binary!(Mul, mul, _mm512_mul_ps);
binary!(Div, div, _mm512_div_ps);

impl std::ops::BitAnd for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitand(self, o: Mask) -> Mask {
        Mask(self.0 & o.0)
    }
}

impl std::ops::BitOr for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitor(self, o: Mask) -> Mask {
        Mask(self.0 | o.0)
    }
}

impl std::ops::Not for Mask {
    type Output = Mask;
    #[inline(always)]
    fn not(self) -> Mask {
        Mask(!self.0)
    }
}

impl F32s {
    /// [`F32s::store_where`] with `mask` non-zero and `out` long enough: one masked store.
    #[inline(always)]
    pub(super) fn store_where_unchecked(self, out: &mut [f32], mask: u32) {
        // SAFETY: also, the masked store writes only the lanes of `mask`, each below
        // `out.len()` (checked by `store_where`); a masked-off lane's memory is not
        // accessed.
        unsafe { _mm512_mask_storeu_ps(out.as_mut_ptr(), mask as u16, self.0) };
    }
}

impl super::Vec3s {
    /// [`super::Vec3s::store_where`] with `mask` non-zero and `out` long enough: the lanes
    /// interleaved into `x₀ y₀ z₀ x₁ …` in registers (two permutes for each 16 floats),
    /// then three masked stores, lane `k`'s bit spread over its three floats.
    #[inline(always)]
    pub(super) fn store_where_unchecked(self, out: &mut [glam::Vec3], mask: u32) {
        let spread = spread_three(mask);
        let dst = out.as_mut_ptr().cast::<f32>();
        for (j, (xy, tz)) in INTERLEAVE.iter().enumerate() {
            let part = (spread >> (16 * j)) as u16;
            if part == 0 {
                continue;
            }
            // SAFETY: also, the index loads read 16 i32 from arrays of 16; `Vec3` is three
            // `f32` (`repr(C)`), so `out` holds 3·len floats, and the masked store writes
            // only the floats of set lanes, each within `out` (`store_where` checked the
            // highest lane): the offset `16j` is at or before a set float, so within
            // `out`, and no masked-off float is accessed.
            unsafe {
                let (xy, tz) = (
                    _mm512_loadu_si512(xy.as_ptr().cast()),
                    _mm512_loadu_si512(tz.as_ptr().cast()),
                );
                let t = _mm512_permutex2var_ps(self.x.0, xy, self.y.0);
                let v = _mm512_permutex2var_ps(t, tz, self.z.0);
                _mm512_mask_storeu_ps(dst.add(16 * j), part, v);
            }
        }
    }
}

/// For each 16 floats `j` of the interleaved `x₀ y₀ z₀ x₁ …` (float `f = 16j + p` is
/// component `f mod 3` of lane `f / 3`): the indices taking `x` (0–15) or `y` (16–31), then
/// those keeping that (0–15) or taking `z` (16–31).
const INTERLEAVE: [([i32; 16], [i32; 16]); 3] = {
    let mut table = [([0; 16], [0; 16]); 3];
    let mut f = 0;
    while f < 48 {
        let (j, p, k) = (f / 16, f % 16, (f / 3) as i32);
        table[j].0[p] = match f % 3 {
            0 => k,
            1 => 16 + k,
            _ => 0,
        };
        table[j].1[p] = if f % 3 == 2 { 16 + k } else { p as i32 };
        f += 1;
    }
    table
};

/// Each bit `k` of `mask` (below 16) copied to bits `3k`, `3k + 1` and `3k + 2`: lane `k`'s
/// three floats. The bits land 3 apart (one deposit), and `× 7` fills each with its two
/// neighbours without carries.
#[inline(always)]
fn spread_three(mask: u32) -> u64 {
    #[cfg(target_feature = "bmi2")]
    // SAFETY: BMI2 is enabled (this cfg).
    let spaced = unsafe { _pdep_u64(u64::from(mask), 0x2492_4924_9249) };
    #[cfg(not(target_feature = "bmi2"))]
    let spaced = (0..LANES).fold(0u64, |m, k| m | u64::from(mask >> k & 1) << (3 * k));
    spaced * 7
}
