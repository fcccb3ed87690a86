//! Four-lane `f32` arithmetic for the per-pixel loops, the one place that touches the
//! instruction set: SSE2 on x86_64 (part of its baseline, so always present), plain arrays
//! elsewhere. `+ − × ÷ √` are the IEEE operations of each lane, rounding exactly as the
//! scalar ones do; the one approximation is [`F32x4::rsqrt`] (relative error about 2⁻²²),
//! used for normalising. A four-pixel path built from these differs from the scalar path
//! by that and by any reordering of its arithmetic, which its tests bound.

use glam::Vec3;
use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

#[cfg(target_arch = "x86_64")]
type Lanes = __m128;
#[cfg(target_arch = "x86_64")]
type MaskLanes = __m128;
#[cfg(not(target_arch = "x86_64"))]
type Lanes = [f32; 4];
#[cfg(not(target_arch = "x86_64"))]
type MaskLanes = [bool; 4];

/// Four `f32` lanes.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct F32x4(Lanes);

/// Four lane conditions, as produced by comparisons of [`F32x4`] (all bits set or clear).
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct Mask4(MaskLanes);

#[cfg(target_arch = "x86_64")]
mod lanes {
    //! SSE2: every intrinsic used here is in the x86_64 baseline, so the `unsafe` blocks
    //! have no feature precondition to uphold.
    use super::*;

    impl F32x4 {
        /// All four lanes `v`.
        #[inline(always)]
        pub fn splat(v: f32) -> Self {
            F32x4(unsafe { _mm_set1_ps(v) })
        }
        /// The lanes `[a, b, c, d]`.
        #[inline(always)]
        pub fn from_array(a: [f32; 4]) -> Self {
            F32x4(unsafe { _mm_loadu_ps(a.as_ptr()) })
        }
        /// The lanes as an array.
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            let mut out = [0.0; 4];
            unsafe { _mm_storeu_ps(out.as_mut_ptr(), self.0) };
            out
        }
        /// `√x` per lane.
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F32x4(unsafe { _mm_sqrt_ps(self.0) })
        }
        /// `1/√x` per lane: the hardware estimate (relative error ≤ 1.5·2⁻¹²) refined by
        /// one Newton–Raphson step, `y ← y (3 − x y²)/2`, to about 2⁻²² — a tenth of the
        /// time of `√` and `÷`.
        #[inline(always)]
        pub fn rsqrt(self) -> Self {
            let y = F32x4(unsafe { _mm_rsqrt_ps(self.0) });
            let half = F32x4::splat(0.5);
            y * (F32x4::splat(1.5) - half * self * y * y)
        }
        /// The smaller of each pair of lanes (`other` where either is NaN).
        #[inline(always)]
        pub fn min(self, other: Self) -> Self {
            F32x4(unsafe { _mm_min_ps(self.0, other.0) })
        }
        /// The larger of each pair of lanes (`other` where either is NaN).
        #[inline(always)]
        pub fn max(self, other: Self) -> Self {
            F32x4(unsafe { _mm_max_ps(self.0, other.0) })
        }
        /// `self < other` per lane (false for NaN).
        #[inline(always)]
        pub fn lt(self, other: Self) -> Mask4 {
            Mask4(unsafe { _mm_cmplt_ps(self.0, other.0) })
        }
        /// `self ≤ other` per lane (false for NaN).
        #[inline(always)]
        pub fn le(self, other: Self) -> Mask4 {
            Mask4(unsafe { _mm_cmple_ps(self.0, other.0) })
        }
        /// The integer part of each lane, truncated toward zero.
        #[inline(always)]
        pub fn trunc_to_i32(self) -> [i32; 4] {
            let mut out = [0i32; 4];
            unsafe { _mm_storeu_si128(out.as_mut_ptr().cast(), _mm_cvttps_epi32(self.0)) };
            out
        }
    }

    impl Mask4 {
        /// The mask of four booleans.
        #[inline(always)]
        pub fn from_bools(b: [bool; 4]) -> Self {
            let bits = b.map(|b| if b { u32::MAX } else { 0 });
            Mask4(unsafe { _mm_castsi128_ps(_mm_loadu_si128(bits.as_ptr().cast())) })
        }
        /// Lane `k` is set where bit `k` is.
        #[inline(always)]
        pub fn bits(self) -> u32 {
            unsafe { _mm_movemask_ps(self.0) as u32 }
        }
        /// `a` where the mask is set, `b` elsewhere.
        #[inline(always)]
        pub fn select(self, a: F32x4, b: F32x4) -> F32x4 {
            let m = self.0;
            F32x4(unsafe { _mm_or_ps(_mm_and_ps(m, a.0), _mm_andnot_ps(m, b.0)) })
        }
    }

    macro_rules! binary {
        ($trait:ident, $f:ident, $intrinsic:ident, $ty:ident) => {
            impl $trait for $ty {
                type Output = $ty;
                #[inline(always)]
                fn $f(self, o: $ty) -> $ty {
                    $ty(unsafe { $intrinsic(self.0, o.0) })
                }
            }
        };
    }
    binary!(Add, add, _mm_add_ps, F32x4);
    binary!(Sub, sub, _mm_sub_ps, F32x4);
    binary!(Mul, mul, _mm_mul_ps, F32x4);
    binary!(Div, div, _mm_div_ps, F32x4);
    binary!(BitAnd, bitand, _mm_and_ps, Mask4);
    binary!(BitOr, bitor, _mm_or_ps, Mask4);

    impl Not for Mask4 {
        type Output = Mask4;
        #[inline(always)]
        fn not(self) -> Mask4 {
            Mask4(unsafe { _mm_xor_ps(self.0, _mm_castsi128_ps(_mm_set1_epi32(-1))) })
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod lanes {
    //! Portable lanes: plain arrays, which the compiler may vectorise itself.
    use super::*;

    impl F32x4 {
        /// All four lanes `v`.
        #[inline(always)]
        pub fn splat(v: f32) -> Self {
            F32x4([v; 4])
        }
        /// The lanes `[a, b, c, d]`.
        #[inline(always)]
        pub fn from_array(a: [f32; 4]) -> Self {
            F32x4(a)
        }
        /// The lanes as an array.
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            self.0
        }
        /// `√x` per lane.
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F32x4(self.0.map(f32::sqrt))
        }
        /// `1/√x` per lane (here exactly, as `1 / x.sqrt()`).
        #[inline(always)]
        pub fn rsqrt(self) -> Self {
            F32x4(self.0.map(|x| 1.0 / x.sqrt()))
        }
        /// The smaller of each pair of lanes (`other` where either is NaN).
        #[inline(always)]
        pub fn min(self, o: Self) -> Self {
            F32x4(std::array::from_fn(|k| if self.0[k] < o.0[k] { self.0[k] } else { o.0[k] }))
        }
        /// The larger of each pair of lanes (`other` where either is NaN).
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            F32x4(std::array::from_fn(|k| if self.0[k] > o.0[k] { self.0[k] } else { o.0[k] }))
        }
        /// `self < other` per lane (false for NaN).
        #[inline(always)]
        pub fn lt(self, o: Self) -> Mask4 {
            Mask4(std::array::from_fn(|k| self.0[k] < o.0[k]))
        }
        /// `self ≤ other` per lane (false for NaN).
        #[inline(always)]
        pub fn le(self, o: Self) -> Mask4 {
            Mask4(std::array::from_fn(|k| self.0[k] <= o.0[k]))
        }
        /// The integer part of each lane, truncated toward zero.
        #[inline(always)]
        pub fn trunc_to_i32(self) -> [i32; 4] {
            self.0.map(|v| v as i32)
        }
    }

    impl Mask4 {
        /// The mask of four booleans.
        #[inline(always)]
        pub fn from_bools(b: [bool; 4]) -> Self {
            Mask4(b)
        }
        /// Lane `k` is set where bit `k` is.
        #[inline(always)]
        pub fn bits(self) -> u32 {
            (0..4).map(|k| u32::from(self.0[k]) << k).sum()
        }
        /// `a` where the mask is set, `b` elsewhere.
        #[inline(always)]
        pub fn select(self, a: F32x4, b: F32x4) -> F32x4 {
            F32x4(std::array::from_fn(|k| if self.0[k] { a.0[k] } else { b.0[k] }))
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
    binary!(Add, add, +, F32x4);
    binary!(Sub, sub, -, F32x4);
    binary!(Mul, mul, *, F32x4);
    binary!(Div, div, /, F32x4);
    binary!(BitAnd, bitand, &, Mask4);
    binary!(BitOr, bitor, |, Mask4);

    impl Not for Mask4 {
        type Output = Mask4;
        #[inline(always)]
        fn not(self) -> Mask4 {
            Mask4(self.0.map(|b| !b))
        }
    }
}

impl F32x4 {
    /// The lane indices `[0, 1, 2, 3]`, for stepping an interpolant across four pixels.
    #[inline(always)]
    pub fn lane_index() -> Self {
        F32x4::from_array([0.0, 1.0, 2.0, 3.0])
    }
    /// `self > other` per lane (false for NaN).
    #[inline(always)]
    pub fn gt(self, other: Self) -> Mask4 {
        other.lt(self)
    }
    /// `self ≥ other` per lane (false for NaN).
    #[inline(always)]
    pub fn ge(self, other: Self) -> Mask4 {
        other.le(self)
    }
    /// Lane `k`.
    #[inline(always)]
    pub fn lane(self, k: usize) -> f32 {
        self.to_array()[k]
    }
}

impl Mask4 {
    /// Every lane set.
    #[inline(always)]
    pub fn all_set() -> Self {
        Mask4::from_bools([true; 4])
    }
    /// Lane `k` set where bit `k` of `bits` is.
    #[inline(always)]
    pub fn from_bits(bits: u32) -> Self {
        Mask4::from_bools([0, 1, 2, 3].map(|k| bits & (1 << k) != 0))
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

impl AddAssign for F32x4 {
    #[inline(always)]
    fn add_assign(&mut self, o: F32x4) {
        *self = *self + o;
    }
}

impl Neg for F32x4 {
    type Output = F32x4;
    #[inline(always)]
    fn neg(self) -> F32x4 {
        F32x4::splat(0.0) - self
    }
}

/// Four 3-vectors, one per lane, stored as three [`F32x4`] (structure of arrays).
#[derive(Clone, Copy, Debug)]
pub struct Vec3x4 {
    /// The x components.
    pub x: F32x4,
    /// The y components.
    pub y: F32x4,
    /// The z components.
    pub z: F32x4,
}

impl Vec3x4 {
    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        Vec3x4 { x: F32x4::splat(v.x), y: F32x4::splat(v.y), z: F32x4::splat(v.z) }
    }
    /// All lanes zero.
    #[inline(always)]
    pub fn zero() -> Self {
        Vec3x4::splat(Vec3::ZERO)
    }
    /// The vectors `c + k a` for lanes `k = 0..4`: a plane's value across four pixels.
    #[inline(always)]
    pub fn ramp(c: Vec3, a: Vec3) -> Self {
        let k = F32x4::lane_index();
        let r = |c: f32, a: f32| F32x4::splat(c) + k * F32x4::splat(a);
        Vec3x4 { x: r(c.x, a.x), y: r(c.y, a.y), z: r(c.z, a.z) }
    }
    /// The four vectors `v`, lane `k` holding `v[k]`.
    #[inline(always)]
    pub fn from_lanes(v: [Vec3; 4]) -> Self {
        Vec3x4 {
            x: F32x4::from_array(v.map(|v| v.x)),
            y: F32x4::from_array(v.map(|v| v.y)),
            z: F32x4::from_array(v.map(|v| v.z)),
        }
    }
    /// The four vectors, lane by lane.
    #[inline(always)]
    pub fn to_lanes(self) -> [Vec3; 4] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        [0, 1, 2, 3].map(|k| Vec3::new(x[k], y[k], z[k]))
    }
    /// Lane `k` as a vector.
    #[inline(always)]
    pub fn lane(self, k: usize) -> Vec3 {
        Vec3::new(self.x.lane(k), self.y.lane(k), self.z.lane(k))
    }
    /// The dot product per lane.
    #[inline(always)]
    pub fn dot(self, o: Self) -> F32x4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// The dot product of each lane with the one vector `o`.
    #[inline(always)]
    pub fn dot_splat(self, o: Vec3) -> F32x4 {
        self.x * F32x4::splat(o.x) + self.y * F32x4::splat(o.y) + self.z * F32x4::splat(o.z)
    }
    /// Each lane scaled by its own factor.
    #[inline(always)]
    pub fn scale(self, s: F32x4) -> Self {
        Vec3x4 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    /// The length per lane.
    #[inline(always)]
    pub fn length(self) -> F32x4 {
        self.dot(self).sqrt()
    }
    /// Each lane divided by its length (by [`F32x4::rsqrt`], so to about 2⁻²² relative),
    /// or zero where the length is zero or not finite (as `glam::Vec3::normalize_or_zero`).
    #[inline(always)]
    pub fn normalize_or_zero(self) -> Self {
        self.normalize_and_length().0
    }
    /// [`Vec3x4::normalize_or_zero`] and the length per lane, from one `1/√`.
    #[inline(always)]
    pub fn normalize_and_length(self) -> (Self, F32x4) {
        let d2 = self.dot(self);
        let rcp = d2.rsqrt();
        // rcp > 0 and finite: rcp < ∞ rejects ∞ and, being false for NaN, NaN too.
        let ok = rcp.gt(F32x4::splat(0.0)) & rcp.lt(F32x4::splat(f32::INFINITY));
        let s = ok.select(rcp, F32x4::splat(0.0));
        (self.scale(s), d2 * s)
    }
    /// `m` lanes of `a`, the others of `b`.
    #[inline(always)]
    pub fn select(m: Mask4, a: Self, b: Self) -> Self {
        Vec3x4 { x: m.select(a.x, b.x), y: m.select(a.y, b.y), z: m.select(a.z, b.z) }
    }
    /// `s · v` with one vector `v` for all lanes and a factor per lane.
    #[inline(always)]
    pub fn splat_scaled(v: Vec3, s: F32x4) -> Self {
        Vec3x4 { x: F32x4::splat(v.x) * s, y: F32x4::splat(v.y) * s, z: F32x4::splat(v.z) * s }
    }
}

impl Add for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn add(self, o: Vec3x4) -> Vec3x4 {
        Vec3x4 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl AddAssign for Vec3x4 {
    #[inline(always)]
    fn add_assign(&mut self, o: Vec3x4) {
        *self = *self + o;
    }
}

impl Sub for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn sub(self, o: Vec3x4) -> Vec3x4 {
        Vec3x4 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl Neg for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn neg(self) -> Vec3x4 {
        Vec3x4 { x: -self.x, y: -self.y, z: -self.z }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = [1.5f32, -2.0, 0.0, 7.25];
        let b = [0.5f32, 4.0, -3.0, 7.25];
        let (va, vb) = (F32x4::from_array(a), F32x4::from_array(b));
        for k in 0..4 {
            assert_eq!((va + vb).lane(k), a[k] + b[k]);
            assert_eq!((va - vb).lane(k), a[k] - b[k]);
            assert_eq!((va * vb).lane(k), a[k] * b[k]);
            assert_eq!((va / vb).lane(k), a[k] / b[k]);
            assert_eq!(va.max(vb).lane(k), a[k].max(b[k]));
            assert_eq!(va.min(vb).lane(k), a[k].min(b[k]));
            assert_eq!(va.lt(vb).test(k), a[k] < b[k]);
            assert_eq!(va.ge(vb).test(k), a[k] >= b[k]);
        }
        assert_eq!(
            F32x4::from_array([4.0, 9.0, 0.25, 2.0]).sqrt().to_array()[..3],
            [2.0, 3.0, 0.5]
        );
        assert_eq!(F32x4::from_array([2.9, -2.9, 0.0, 4096.5]).trunc_to_i32(), [2, -2, 0, 4096]);
        let x = [1e-30f32, 0.3, 7.0, 3e30];
        let r = F32x4::from_array(x).rsqrt().to_array();
        for (x, r) in x.into_iter().zip(r) {
            let want = 1.0 / (x as f64).sqrt();
            assert!(((r as f64 - want) / want).abs() < 4e-7, "rsqrt({x}) = {r}");
        }
    }

    #[test]
    fn masks_combine_and_select() {
        let m = Mask4::from_bools([true, false, true, false]);
        let n = Mask4::from_bools([true, true, false, false]);
        assert_eq!(m.bits(), 0b0101);
        assert_eq!((m & n).bits(), 0b0001);
        assert_eq!((m | n).bits(), 0b0111);
        assert_eq!((!m).bits(), 0b1010);
        assert!(!(m & !m).any());
        let s = m.select(F32x4::splat(1.0), F32x4::splat(-1.0));
        assert_eq!(s.to_array(), [1.0, -1.0, 1.0, -1.0]);
    }

    #[test]
    fn vectors_match_glam() {
        let v = [Vec3::new(1.0, 2.0, 2.0), Vec3::ZERO, Vec3::new(-3.0, 0.0, 4.0), Vec3::X];
        let soa = Vec3x4::from_lanes(v);
        let (n, len) = soa.normalize_and_length();
        for (k, v) in v.into_iter().enumerate() {
            assert!((n.lane(k) - v.normalize_or_zero()).abs().max_element() < 1e-6);
            assert!((len.lane(k) - v.length()).abs() <= 1e-6 * v.length());
            assert_eq!(soa.dot_splat(Vec3::Y).lane(k), v.dot(Vec3::Y));
        }
        let r = Vec3x4::ramp(Vec3::new(1.0, 0.0, -1.0), Vec3::new(0.5, 1.0, 2.0));
        assert_eq!(r.lane(3), Vec3::new(2.5, 3.0, 5.0));
    }
}
