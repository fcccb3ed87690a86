//! The SIMD lanes (`illum::simd`) against the scalar `f32` operations and glam, through
//! the public API: whichever backend the build selects (`cargo test` for this CPU,
//! `--features simd-avx2`, `simd-sse2` or `simd-portable` for the others).

use glam::Vec3;
use illum::simd::{F32s, Mask, Vec3s, ALL_LANES, BACKEND, LANES};

/// The lanes `v[k % v.len()]`, so that one list of cases fills 4, 8 or 16 lanes.
fn lanes(v: &[f32]) -> F32s {
    F32s::from_array(std::array::from_fn(|k| v[k % v.len()]))
}

#[test]
fn the_features_select_the_backend() {
    let want = if cfg!(feature = "simd-portable") || !cfg!(target_arch = "x86_64") {
        "portable"
    } else if cfg!(feature = "simd-sse2") || !cfg!(target_feature = "avx2") {
        "SSE2"
    } else if cfg!(feature = "simd-avx2") || !cfg!(target_feature = "avx512f") {
        "AVX2"
    } else {
        "AVX-512"
    };
    assert_eq!(BACKEND, want);
    assert_eq!(
        LANES,
        [("AVX-512", 16), ("AVX2", 8)].iter().find(|b| b.0 == BACKEND).map_or(4, |b| b.1)
    );
    assert_eq!(ALL_LANES, (1 << LANES) - 1);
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
fn min_and_max_across_find_the_extreme_lane_wherever_it_is() {
    for at in 0..LANES {
        let mut v: [f32; LANES] = std::array::from_fn(|k| 10.0 + k as f32 * 0.5);
        v[at] = -3.0;
        assert_eq!(F32s::from_array(v).min_across(), -3.0, "least in lane {at}");
        v[at] = f32::INFINITY;
        assert_eq!(F32s::from_array(v).max_across(), f32::INFINITY, "greatest in lane {at}");
        let want = v.iter().copied().filter(|x| x.is_finite()).fold(f32::INFINITY, f32::min);
        assert_eq!(F32s::from_array(v).min_across(), want);
    }
}

#[test]
fn masks_combine_and_select() {
    let m = Mask::from_bits(0x5555_5555 & ALL_LANES);
    let n = Mask::from_bits(0x3333_3333 & ALL_LANES);
    assert_eq!(m.bits(), 0x5555_5555 & ALL_LANES);
    assert_eq!((m & n).bits(), 0x1111_1111 & ALL_LANES);
    assert_eq!((m | n).bits(), 0x7777_7777 & ALL_LANES);
    assert_eq!((!m).bits(), 0xAAAA_AAAA & ALL_LANES);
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

/// The clamp keeps the reads in bounds up to the longest table `lerp_table` takes,
/// where `len − 2 = 2²⁴` is still exactly an `f32`, and a longer table (whose `len − 2`
/// could round up past the end) is refused rather than read out of bounds.
#[test]
fn lerp_table_stays_in_the_longest_table_and_refuses_a_longer_one() {
    let len = illum::simd::MAX_TABLE;
    let mut table = vec![0.0f32; len]; // zeroed pages: only the ones read are touched
    table[len - 2] = 2.0;
    table[len - 1] = 3.0;
    for t in [f32::INFINITY, len as f32, f32::NAN, -1.0, 0.5] {
        let got = F32s::lerp_table(&table, F32s::splat(t)).lane(0);
        let want = if t > 1.0 { 2.0 } else { 0.0 }; // the clamp lands on len − 2
        assert_eq!(got, want, "t = {t}");
    }
    table.push(0.0);
    let longer = std::panic::catch_unwind(|| F32s::lerp_table(&table, F32s::splat(1e9)));
    assert!(longer.is_err(), "a table of 2^24 + 3 entries is refused");
}

#[test]
fn lerp_table_interpolates_and_clamps() {
    let table = [0.0f32, 10.0, 30.0, 60.0];
    let t = lanes(&[0.5, 1.25, 2.0, -3.0, f32::NAN, 2.5, 9.0, 1.0]);
    let want = [5.0f32, 15.0, 30.0, 0.0, 0.0, 30.0, 30.0, 10.0];
    let got = F32s::lerp_table(&table, t);
    for k in 0..LANES {
        assert_eq!(got.lane(k), want[k % 8], "lane {k}");
    }
}

/// `store_where` writes exactly the lanes of its mask, in F32s and Vec3s, whatever the
/// slice's length past the highest one (the masked stores must not touch the others).
#[test]
fn store_where_writes_exactly_the_set_lanes() {
    let values = F32s::from_array(std::array::from_fn(|k| k as f32 + 1.0));
    let colours = Vec3s::from_lanes(std::array::from_fn(|k| Vec3::new(k as f32, -(k as f32), 0.5)));
    let masks = [1u32, 0b1010, ALL_LANES, ALL_LANES >> 1, 1 << (LANES - 1), 0x5555 & ALL_LANES];
    for mask in masks {
        let len = 32 - mask.leading_zeros() as usize; // exactly reaching the highest lane
        for extra in [0, 3] {
            let mut depth = vec![-7.0f32; len + extra];
            let mut colour = vec![Vec3::splat(-7.0); len + extra];
            values.store_where(&mut depth, mask);
            colours.store_where(&mut colour, mask);
            for k in 0..len + extra {
                let set = k < LANES && mask & (1 << k) != 0;
                assert_eq!(
                    depth[k],
                    if set { k as f32 + 1.0 } else { -7.0 },
                    "mask {mask:b} lane {k}"
                );
                let want = if set { colours.lane(k) } else { Vec3::splat(-7.0) };
                assert_eq!(colour[k], want, "mask {mask:b} lane {k}");
            }
        }
    }
    let mut none = vec![0.0f32; 2];
    values.store_where(&mut none, 0); // no lane: nothing written, no length needed
    assert_eq!(none, [0.0, 0.0]);
}

#[test]
#[should_panic(expected = "a lane beyond the slice")]
fn store_where_refuses_a_slice_short_of_its_highest_lane() {
    let mut short = vec![0.0f32; 1];
    F32s::splat(1.0).store_where(&mut short, 0b10);
}
