//! The SSE2 backend: 4 lanes in `__m128`. SSE2 is part of the x86_64 baseline, so every
//! x86_64 CPU meets the instruction-set precondition of the intrinsics here. Built on
//! x86_64 without AVX2, or with the feature `simd-sse2` (see the module doc of `simd`).

use super::x86::x86_backend;
use super::{F32s, Mask};
use std::arch::x86_64::*;

/// Lanes per vector.
pub(super) const LANES: usize = 4;
/// Whether a partial group is stored by masked stores ([`super::F32s::store_where`]).
pub(super) const MASKED_STORES: bool = false;
/// The backend's name, for [`super::BACKEND`].
pub(super) const NAME: &str = "SSE2";
/// The vector of lanes.
pub(super) type Lanes = __m128;
/// A mask: all bits of a lane set or clear, as the comparisons produce.
pub(super) type MaskLanes = __m128;

x86_backend!(
    _mm_add_ps,
    _mm_sub_ps,
    _mm_mul_ps,
    _mm_div_ps,
    _mm_and_ps,
    _mm_or_ps,
    _mm_andnot_ps,
    _mm_xor_ps,
    _mm_set1_ps,
    _mm_loadu_ps,
    _mm_storeu_ps,
    _mm_sqrt_ps,
    _mm_rsqrt_ps,
    _mm_min_ps,
    _mm_max_ps,
    |a, b| _mm_cmplt_ps(a, b),
    |a, b| _mm_cmple_ps(a, b),
    _mm_cvttps_epi32,
    _mm_storeu_si128,
    _mm_loadu_si128,
    _mm_castsi128_ps,
    _mm_set1_epi32,
    _mm_movemask_ps,
    _mm_and_si128,
    _mm_cmpeq_epi32,
    _mm_cvtepi32_ps
);

impl F32s {
    /// `table[i]` for the lane indices `i`, lane by lane (SSE2 has no gather).
    ///
    /// # Safety
    ///
    /// Every index must be in `0..table.len()`: the AVX2 backend's contract, shared so
    /// that `lerp_table` is one text. Here the reads are bounds-checked all the same.
    #[inline(always)]
    pub(super) unsafe fn gather(table: &[f32], i: [i32; LANES]) -> Self {
        F32s::from_array(i.map(|i| table[i as usize]))
    }
}
