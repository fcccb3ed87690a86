//! The macro writing the two x86 backends (`avx2.rs`, `sse2.rs`), which differ only in the
//! intrinsics they name: one text for both, so that they cannot drift apart.

/// Writes an x86 backend's `F32s`, `Mask` and operators from its intrinsics (`_mm…` for
/// SSE2, `_mm256…` for AVX2); `$lt` and `$le` are the comparisons, as closures because the
/// AVX2 one takes its predicate as a const generic. The invoking file brings `F32s`,
/// `Mask`, `LANES` and the intrinsics into scope.
///
/// Every `unsafe` block here calls intrinsics of the invoking file's instruction set,
/// which its `cfg` guarantees (module doc of `simd`, *Safety*: "instruction set"); blocks
/// that also pass pointers say why the memory is valid.
macro_rules! x86_backend {
    ($add:ident, $sub:ident, $mul:ident, $div:ident, $and:ident, $or:ident, $andnot:ident,
     $xor:ident, $set1:ident, $loadu:ident, $storeu:ident, $sqrt:ident, $rsqrt:ident,
     $min:ident, $max:ident, $lt:expr, $le:expr, $cvtt:ident, $storeu_si:ident,
     $loadu_si:ident, $cast_ps:ident, $set1_epi32:ident, $movemask:ident,
     $and_si:ident, $cmpeq_epi32:ident, $cvtepi32:ident) => {
        impl F32s {
            /// All lanes `v`.
            #[inline(always)]
            pub fn splat(v: f32) -> Self {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                F32s(unsafe { $set1(v) })
            }
            /// The lanes of `a`.
            #[inline(always)]
            pub fn from_array(a: [f32; LANES]) -> Self {
                // SAFETY: instruction set enabled (cfg); the unaligned load reads one
                // vector, LANES f32, from `a`, which holds exactly LANES f32.
                F32s(unsafe { $loadu(a.as_ptr()) })
            }
            /// `values` (fewer than LANES) in the first lanes, `fill` in the others.
            #[inline(always)]
            pub(super) fn load_partial(values: &[f32], fill: f32) -> Self {
                F32s::from_array(super::padded(values, fill))
            }
            /// The lanes as an array.
            #[inline(always)]
            pub fn to_array(self) -> [f32; LANES] {
                let mut out = [0.0; LANES];
                // SAFETY: instruction set enabled (cfg); the unaligned store writes one
                // vector, LANES f32, to `out`, which holds exactly LANES f32.
                unsafe { $storeu(out.as_mut_ptr(), self.0) };
                out
            }
            /// `√x` per lane.
            #[inline(always)]
            pub fn sqrt(self) -> Self {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                F32s(unsafe { $sqrt(self.0) })
            }
            /// `1/√x` per lane: the hardware estimate (relative error ≤ 1.5·2⁻¹²) refined
            /// by one Newton–Raphson step, `y ← y (3 − x y²)/2`, to about 2⁻²² — a
            /// fraction of the time of `√` and `÷`.
            #[inline(always)]
            pub fn rsqrt(self) -> Self {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                let y = F32s(unsafe { $rsqrt(self.0) });
                y * (F32s::splat(1.5) - F32s::splat(0.5) * self * y * y)
            }
            /// The smaller of each pair of lanes (`other` where either is NaN).
            #[inline(always)]
            pub fn min(self, other: Self) -> Self {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                F32s(unsafe { $min(self.0, other.0) })
            }
            /// The larger of each pair of lanes (`other` where either is NaN).
            #[inline(always)]
            pub fn max(self, other: Self) -> Self {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                F32s(unsafe { $max(self.0, other.0) })
            }
            /// `self < other` per lane (false for NaN).
            #[inline(always)]
            pub fn lt(self, other: Self) -> Mask {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                Mask(unsafe { $lt(self.0, other.0) })
            }
            /// `self ≤ other` per lane (false for NaN).
            #[inline(always)]
            pub fn le(self, other: Self) -> Mask {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                Mask(unsafe { $le(self.0, other.0) })
            }
            /// The integer part of each lane, truncated toward zero. Lanes outside the
            /// range of `i32`, and NaN, give a backend's own value: `i32::MIN` on x86,
            /// the saturated value (0 for NaN) in the portable backend.
            #[inline(always)]
            pub fn trunc_to_i32(self) -> [i32; LANES] {
                let mut out = [0i32; LANES];
                // SAFETY: instruction set enabled (cfg); the unaligned store writes one
                // vector, LANES i32, to `out`, which holds exactly LANES i32.
                unsafe { $storeu_si(out.as_mut_ptr().cast(), $cvtt(self.0)) };
                out
            }
            /// Each lane truncated toward zero (within `i32`), and the integers as an array.
            #[inline(always)]
            pub(super) fn trunc_and_index(self) -> (Self, [i32; LANES]) {
                let mut out = [0i32; LANES];
                // SAFETY: instruction set enabled (cfg); the unaligned store writes one
                // vector, LANES i32, to `out`, which holds exactly LANES i32.
                unsafe {
                    let i = $cvtt(self.0);
                    $storeu_si(out.as_mut_ptr().cast(), i);
                    (F32s($cvtepi32(i)), out)
                }
            }
        }

        impl Mask {
            /// The mask of the booleans `b`.
            #[inline(always)]
            pub fn from_bools(b: [bool; LANES]) -> Self {
                let bits = b.map(|b| if b { u32::MAX } else { 0 });
                // SAFETY: instruction set enabled (cfg); the unaligned load reads one
                // vector, LANES 32-bit integers, from `bits`, which holds exactly LANES.
                Mask(unsafe { $cast_ps($loadu_si(bits.as_ptr().cast())) })
            }
            /// Lane `k` set where bit `k` of `bits` is.
            #[inline(always)]
            pub fn from_bits(bits: u32) -> Self {
                let lane_bit: [i32; LANES] = std::array::from_fn(|k| 1 << k);
                // SAFETY: instruction set enabled (cfg); the unaligned load reads one
                // vector, LANES i32, from `lane_bit`, which holds exactly LANES i32.
                unsafe {
                    let lane_bit = $loadu_si(lane_bit.as_ptr().cast());
                    let set = $and_si($set1_epi32(bits as i32), lane_bit);
                    Mask($cast_ps($cmpeq_epi32(set, lane_bit)))
                }
            }
            /// Lane `k` is set where bit `k` is.
            #[inline(always)]
            pub fn bits(self) -> u32 {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                unsafe { $movemask(self.0) as u32 }
            }
            /// `a` where the mask is set, `b` elsewhere.
            #[inline(always)]
            pub fn select(self, a: F32s, b: F32s) -> F32s {
                let m = self.0;
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                F32s(unsafe { $or($and(m, a.0), $andnot(m, b.0)) })
            }
        }

        x86_backend!(@binary Add, add, $add, F32s);
        x86_backend!(@binary Sub, sub, $sub, F32s);
        x86_backend!(@binary Mul, mul, $mul, F32s);
        x86_backend!(@binary Div, div, $div, F32s);
        x86_backend!(@binary BitAnd, bitand, $and, Mask);
        x86_backend!(@binary BitOr, bitor, $or, Mask);

        impl std::ops::Not for Mask {
            type Output = Mask;
            #[inline(always)]
            fn not(self) -> Mask {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                Mask(unsafe { $xor(self.0, $cast_ps($set1_epi32(-1))) })
            }
        }
    };
    (@binary $trait:ident, $f:ident, $intrinsic:ident, $ty:ident) => {
        impl std::ops::$trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $f(self, o: $ty) -> $ty {
                // SAFETY: the instruction set is enabled (cfg of the invoking file).
                $ty(unsafe { $intrinsic(self.0, o.0) })
            }
        }
    };
}

pub(super) use x86_backend;
