//! The AVX2 backend: 8 lanes in `__m256`. Compiled only where the build enables AVX2
//! (`cfg(target_feature = "avx2")`, e.g. by `-C target-cpu=native` on a CPU that has it),
//! which is the instruction-set precondition of every intrinsic here.

use super::x86::x86_backend;
use super::{F32s, Mask};
use std::arch::x86_64::*;

/// Lanes per vector.
pub(super) const LANES: usize = 8;
/// Whether a partial group is stored by masked stores ([`super::F32s::store_where`]).
pub(super) const MASKED_STORES: bool = false;
/// The backend's name, for [`super::BACKEND`].
pub(super) const NAME: &str = "AVX2";
/// The vector of lanes.
pub(super) type Lanes = __m256;
/// A mask: all bits of a lane set or clear, as the comparisons produce.
pub(super) type MaskLanes = __m256;

x86_backend!(
    _mm256_add_ps,
    _mm256_sub_ps,
    _mm256_mul_ps,
    _mm256_div_ps,
    _mm256_and_ps,
    _mm256_or_ps,
    _mm256_andnot_ps,
    _mm256_xor_ps,
    _mm256_set1_ps,
    _mm256_loadu_ps,
    _mm256_storeu_ps,
    _mm256_sqrt_ps,
    _mm256_rsqrt_ps,
    _mm256_min_ps,
    _mm256_max_ps,
    |a, b| _mm256_cmp_ps::<_CMP_LT_OQ>(a, b),
    |a, b| _mm256_cmp_ps::<_CMP_LE_OQ>(a, b),
    _mm256_cvttps_epi32,
    _mm256_storeu_si256,
    _mm256_loadu_si256,
    _mm256_castsi256_ps,
    _mm256_set1_epi32,
    _mm256_movemask_ps,
    _mm256_and_si256,
    _mm256_cmpeq_epi32,
    _mm256_cvtepi32_ps
);

impl F32s {
    /// `table[i]` for the lane indices `i`, by the AVX2 gather, which does not check them.
    ///
    /// # Safety
    ///
    /// Every index must be in `0..table.len()`.
    #[inline(always)]
    pub(super) unsafe fn gather(table: &[f32], i: [i32; LANES]) -> Self {
        debug_assert!(i.iter().all(|&i| (i as usize) < table.len()));
        // SAFETY: AVX2 is enabled (this file's cfg); the unaligned load reads LANES i32
        // from `i`, which holds exactly LANES; the gather reads `table[i]` for each lane,
        // in bounds by this function's contract (scale 4 = the size of an f32).
        unsafe {
            let i = _mm256_loadu_si256(i.as_ptr().cast());
            F32s(_mm256_i32gather_ps::<4>(table.as_ptr(), i))
        }
    }
}
