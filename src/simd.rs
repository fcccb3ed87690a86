//! Several-lane `f32` arithmetic for the per-pixel loops, the one place that touches the
//! instruction set: 8 lanes of AVX2 where the build targets it, else 4 of SSE2 on x86_64
//! (part of its baseline, so always present), plain arrays of 4 elsewhere. `+ − × ÷ √` are the IEEE operations of each lane, rounding exactly as the
//! scalar ones do; the one approximation is [`F32s::rsqrt`] (relative error about 2⁻²²),
//! used for normalising. A wide path built from these differs from the scalar path
//! by that and by any reordering of its arithmetic, which its tests bound.

use glam::Vec3;
use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// Lanes per vector: 8 where the build targets AVX2 (`-C target-cpu=native` on a CPU that
/// has it, as `.cargo/config.toml` asks), else 4.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
pub const LANES: usize = 8;
/// Lanes per vector: 8 where the build targets AVX2, else 4.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
pub const LANES: usize = 4;

/// The instruction set the lanes use.
pub const BACKEND: &str = if cfg!(all(target_arch = "x86_64", target_feature = "avx2")) {
    "AVX2"
} else if cfg!(target_arch = "x86_64") {
    "SSE2"
} else {
    "portable"
};

/// The bits of a full mask, `2^LANES − 1`.
pub const ALL_LANES: u32 = (1 << LANES) - 1;

#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
type Lanes = __m256;
#[cfg(all(target_arch = "x86_64", not(target_feature = "avx2")))]
type Lanes = __m128;
#[cfg(not(target_arch = "x86_64"))]
type Lanes = [f32; LANES];
#[cfg(target_arch = "x86_64")]
type MaskLanes = Lanes;
#[cfg(not(target_arch = "x86_64"))]
type MaskLanes = [bool; LANES];

/// [`LANES`] `f32` lanes.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct F32s(Lanes);

/// [`LANES`] lane conditions, as produced by comparisons of [`F32s`] (all bits set or
/// clear).
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct Mask(MaskLanes);

/// Writes the x86 backends: `$p` is the intrinsic prefix (`_mm` or `_mm256`), `$si` the
/// integer vector type.
#[cfg(target_arch = "x86_64")]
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
                F32s(unsafe { $set1(v) })
            }
            /// The lanes of `a`.
            #[inline(always)]
            pub fn from_array(a: [f32; LANES]) -> Self {
                F32s(unsafe { $loadu(a.as_ptr()) })
            }
            /// The lanes as an array.
            #[inline(always)]
            pub fn to_array(self) -> [f32; LANES] {
                let mut out = [0.0; LANES];
                unsafe { $storeu(out.as_mut_ptr(), self.0) };
                out
            }
            /// `√x` per lane.
            #[inline(always)]
            pub fn sqrt(self) -> Self {
                F32s(unsafe { $sqrt(self.0) })
            }
            /// `1/√x` per lane: the hardware estimate (relative error ≤ 1.5·2⁻¹²) refined
            /// by one Newton–Raphson step, `y ← y (3 − x y²)/2`, to about 2⁻²² — a
            /// fraction of the time of `√` and `÷`.
            #[inline(always)]
            pub fn rsqrt(self) -> Self {
                let y = F32s(unsafe { $rsqrt(self.0) });
                y * (F32s::splat(1.5) - F32s::splat(0.5) * self * y * y)
            }
            /// The smaller of each pair of lanes (`other` where either is NaN).
            #[inline(always)]
            pub fn min(self, other: Self) -> Self {
                F32s(unsafe { $min(self.0, other.0) })
            }
            /// The larger of each pair of lanes (`other` where either is NaN).
            #[inline(always)]
            pub fn max(self, other: Self) -> Self {
                F32s(unsafe { $max(self.0, other.0) })
            }
            /// `self < other` per lane (false for NaN).
            #[inline(always)]
            pub fn lt(self, other: Self) -> Mask {
                Mask(unsafe { $lt(self.0, other.0) })
            }
            /// `self ≤ other` per lane (false for NaN).
            #[inline(always)]
            pub fn le(self, other: Self) -> Mask {
                Mask(unsafe { $le(self.0, other.0) })
            }
            /// The integer part of each lane, truncated toward zero.
            #[inline(always)]
            pub fn trunc_to_i32(self) -> [i32; LANES] {
                let mut out = [0i32; LANES];
                unsafe { $storeu_si(out.as_mut_ptr().cast(), $cvtt(self.0)) };
                out
            }
            /// Each lane truncated toward zero (within `i32`), and the integers as an array.
            #[inline(always)]
            fn trunc_and_index(self) -> (Self, [i32; LANES]) {
                let i = unsafe { $cvtt(self.0) };
                let mut out = [0i32; LANES];
                unsafe { $storeu_si(out.as_mut_ptr().cast(), i) };
                (F32s(unsafe { $cvtepi32(i) }), out)
            }
        }

        impl Mask {
            /// The mask of the booleans `b`.
            #[inline(always)]
            pub fn from_bools(b: [bool; LANES]) -> Self {
                let bits = b.map(|b| if b { u32::MAX } else { 0 });
                Mask(unsafe { $cast_ps($loadu_si(bits.as_ptr().cast())) })
            }
            /// Lane `k` set where bit `k` of `bits` is.
            #[inline(always)]
            pub fn from_bits(bits: u32) -> Self {
                let lane_bit: [i32; LANES] = std::array::from_fn(|k| 1 << k);
                unsafe {
                    let lane_bit = $loadu_si(lane_bit.as_ptr().cast());
                    let set = $and_si($set1_epi32(bits as i32), lane_bit);
                    Mask($cast_ps($cmpeq_epi32(set, lane_bit)))
                }
            }
            /// Lane `k` is set where bit `k` is.
            #[inline(always)]
            pub fn bits(self) -> u32 {
                unsafe { $movemask(self.0) as u32 }
            }
            /// `a` where the mask is set, `b` elsewhere.
            #[inline(always)]
            pub fn select(self, a: F32s, b: F32s) -> F32s {
                let m = self.0;
                F32s(unsafe { $or($and(m, a.0), $andnot(m, b.0)) })
            }
        }

        x86_backend!(@binary Add, add, $add, F32s);
        x86_backend!(@binary Sub, sub, $sub, F32s);
        x86_backend!(@binary Mul, mul, $mul, F32s);
        x86_backend!(@binary Div, div, $div, F32s);
        x86_backend!(@binary BitAnd, bitand, $and, Mask);
        x86_backend!(@binary BitOr, bitor, $or, Mask);

        impl Not for Mask {
            type Output = Mask;
            #[inline(always)]
            fn not(self) -> Mask {
                Mask(unsafe { $xor(self.0, $cast_ps($set1_epi32(-1))) })
            }
        }
    };
    (@binary $trait:ident, $f:ident, $intrinsic:ident, $ty:ident) => {
        impl $trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $f(self, o: $ty) -> $ty {
                $ty(unsafe { $intrinsic(self.0, o.0) })
            }
        }
    };
}

// AVX2: the build enables the feature (`cfg(target_feature)`), so the intrinsics' one
// precondition holds wherever this code runs.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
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

#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
impl F32s {
    /// `table[i]` for the lane indices `i`, all known to be in bounds.
    #[inline(always)]
    fn gather(table: &[f32], i: [i32; LANES]) -> Self {
        debug_assert!(i.iter().all(|&i| (i as usize) < table.len()));
        // Safety: the callers clamp every index into the table (see `lerp_table`).
        unsafe {
            let i = _mm256_loadu_si256(i.as_ptr().cast());
            F32s(_mm256_i32gather_ps::<4>(table.as_ptr(), i))
        }
    }
}

// SSE2: part of the x86_64 baseline, so always present.
#[cfg(all(target_arch = "x86_64", not(target_feature = "avx2")))]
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

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
impl F32s {
    /// `table[i]` for the lane indices `i`.
    #[inline(always)]
    fn gather(table: &[f32], i: [i32; LANES]) -> Self {
        let mut out = [0.0; LANES];
        for (o, i) in out.iter_mut().zip(i) {
            *o = table[i as usize];
        }
        F32s::from_array(out)
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod portable {
    //! Portable lanes: plain arrays, which the compiler may vectorise itself.
    use super::*;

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
        /// The integer part of each lane, truncated toward zero.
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
}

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
    /// `table` read with linear interpolation at the fractional positions `t`:
    /// `a + (b − a) f` with `a = table[⌊t⌋]`, `b = table[⌊t⌋ + 1]`, `f = t − ⌊t⌋` — the
    /// scalar `PowTable::eval`'s arithmetic. `t` is first clamped to `[0, len − 2]`
    /// (NaN to 0), so every read is in bounds. `table` needs at least two entries.
    #[inline(always)]
    pub fn lerp_table(table: &[f32], t: F32s) -> F32s {
        assert!(table.len() >= 2 && table.len() < i32::MAX as usize);
        let last = F32s::splat((table.len() - 2) as f32);
        let t = t.max(F32s::splat(0.0)).min(last);
        let (k, index) = t.trunc_and_index();
        let frac = t - k;
        let a = F32s::gather(table, index);
        let b = F32s::gather(&table[1..], index); // table[k + 1]
        a + (b - a) * frac
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    fn lanes(v: &[f32]) -> F32s {
        F32s::from_array(std::array::from_fn(|k| v[k % v.len()]))
    }

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = [1.5f32, -2.0, 0.0, 7.25, 3.0, -0.5, 1e-3, 9.0];
        let b = [0.5f32, 4.0, -3.0, 7.25, -1.0, -0.5, 2e-3, 1e30];
        let (va, vb) = (lanes(&a), lanes(&b));
        for k in 0..LANES {
            let (a, b) = (a[k % 8], b[k % 8]);
            assert_eq!((va + vb).lane(k), a + b);
            assert_eq!((va - vb).lane(k), a - b);
            assert_eq!((va * vb).lane(k), a * b);
            assert_eq!((va / vb).lane(k), a / b);
            assert_eq!(va.max(vb).lane(k), a.max(b));
            assert_eq!(va.min(vb).lane(k), a.min(b));
            assert_eq!(va.lt(vb).test(k), a < b);
            assert_eq!(va.ge(vb).test(k), a >= b);
            assert_eq!(va.max(-va).sqrt().lane(k), a.abs().sqrt());
        }
        let t = lanes(&[2.9, -2.9, 0.0, 4096.5]).trunc_to_i32();
        assert_eq!(t[..4], [2, -2, 0, 4096]);
        let x = [1e-30f32, 0.3, 7.0, 3e30];
        let r = lanes(&x).rsqrt().to_array();
        for (k, r) in r.into_iter().enumerate() {
            let want = 1.0 / (x[k % 4] as f64).sqrt();
            assert!(((r as f64 - want) / want).abs() < 4e-7, "rsqrt({}) = {r}", x[k % 4]);
        }
    }

    #[test]
    fn masks_combine_and_select() {
        let m = Mask::from_bits(0b0101_0101 & ALL_LANES);
        let n = Mask::from_bits(0b0011_0011 & ALL_LANES);
        assert_eq!(m.bits(), 0b0101_0101 & ALL_LANES);
        assert_eq!((m & n).bits(), 0b0001_0001 & ALL_LANES);
        assert_eq!((m | n).bits(), 0b0111_0111 & ALL_LANES);
        assert_eq!((!m).bits(), 0b1010_1010 & ALL_LANES);
        assert_eq!(Mask::all_set().bits(), ALL_LANES);
        assert!(!(m & !m).any());
        let s = m.select(F32s::splat(1.0), F32s::splat(-1.0)).to_array();
        assert!(s.iter().enumerate().all(|(k, &v)| v == if k % 2 == 0 { 1.0 } else { -1.0 }));
    }

    #[test]
    fn vectors_match_glam() {
        let v = [Vec3::new(1.0, 2.0, 2.0), Vec3::ZERO, Vec3::new(-3.0, 0.0, 4.0), Vec3::X];
        let soa = Vec3s::from_lanes(std::array::from_fn(|k| v[k % 4]));
        let (n, len) = soa.normalize_and_length();
        for k in 0..LANES {
            let v = v[k % 4];
            assert!((n.lane(k) - v.normalize_or_zero()).abs().max_element() < 1e-6);
            assert!((len.lane(k) - v.length()).abs() <= 1e-6 * v.length());
            assert_eq!(soa.dot_splat(Vec3::Y).lane(k), v.dot(Vec3::Y));
            assert_eq!(soa.to_lanes()[k], v);
        }
        let r = Vec3s::ramp(Vec3::new(1.0, 0.0, -1.0), Vec3::new(0.5, 1.0, 2.0));
        assert_eq!(r.lane(3), Vec3::new(2.5, 3.0, 5.0));
    }
}
