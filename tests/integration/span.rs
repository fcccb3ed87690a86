//! Each row's covered pixels found from the edge functions without a division
//! (`raster::span::Steps::covered`), or a group at a time in `f32` lanes
//! (`Steps::covered_lanes`), against testing every pixel.

use illum::raster::edge::{Edges, ONE};
use illum::raster::span::Steps;
use illum::simd::LANES;

/// The covered range by testing every pixel, the definition.
fn by_testing(step: [i64; 3], w: [i64; 3], len: usize) -> Option<(usize, usize)> {
    let inside = |k: usize| (0..3).all(|i| w[i] + k as i64 * step[i] >= 0);
    let first = (0..len).find(|&k| inside(k))?;
    let last = (0..len).rev().find(|&k| inside(k))?;
    Some((first, last))
}

/// A small deterministic generator from `seed` (xorshift): `next(m)` is a whole number in
/// `[−m, m]`.
fn uniform(seed: u64) -> impl FnMut(i64) -> i64 {
    let mut x = seed;
    move |m| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % (2 * m as u64 + 1)) as i64 - m
    }
}

#[test]
fn covered_is_every_pixel_inside_all_edges() {
    // Steps and values of every sign and size, including exact multiples (a pixel centre
    // on an edge).
    let mut next = uniform(0x9E37_79B9_7F4A_7C15);
    for case in 0..200_000 {
        let scale = [1, 7, ONE, 1 << 14, 1 << 20][case % 5];
        let a = [0, 1, 2].map(|_| next(scale));
        let step = a.map(|a| a * ONE);
        let len = 1 + (next(32) + 32) as usize % 64;
        let w = [0, 1, 2].map(|i| match next(3) {
            0 => -step[i] * next(70), // on an edge at some pixel
            _ => next(scale * ONE * 70),
        });
        let edges = Edges { a, b: [0; 3], c: [0; 3] };
        let got = Steps::new(&edges).covered(w, len);
        assert_eq!(got, by_testing(step, w, len), "steps {step:?}, w {w:?}, len {len}");
    }
}

/// The pixels inside all three edges as bits, by testing each, the definition.
fn bits_by_testing(step: [i64; 3], w: [i64; 3], len: usize) -> u32 {
    let inside = |k: usize| (0..3).all(|i| w[i] + k as i64 * step[i] >= 0);
    (0..len).filter(|&k| inside(k)).fold(0, |bits, k| bits | 1 << k)
}

#[test]
fn covered_lanes_is_every_pixel_inside_all_edges_where_it_fits() {
    let mut next = uniform(0x2545_F491_4F6C_DD1D);
    let mut fitted = 0;
    for case in 0..200_000 {
        let scale = [1, 7, ONE, 1 << 12, 1 << 15][case % 5];
        // Steps of a power of two too, whose multiples reach 2²³ exactly (the clamp's edge).
        let a = [0, 1, 2].map(|_| match next(2) {
            0 => (if next(1) < 0 { -1 } else { 1 }) << (next(6) + 6),
            _ => next(scale),
        });
        let step = a.map(|a| a * ONE);
        let len = 1 + (next(32) + 32) as usize % LANES;
        let edge = 1i64 << 23;
        let w = [0, 1, 2].map(|i| match next(4) {
            0 => -step[i] * next(20),                 // on an edge at some pixel
            1 => edge + next(8),                      // about the clamp above
            2 => -edge - 1 - next(8).abs() - next(1), // and below
            _ => next(scale * ONE * 20),
        });
        let steps = Steps::new(&Edges { a, b: [0; 3], c: [0; 3] });
        if !steps.fit_lanes(len) {
            continue;
        }
        fitted += 1;
        let got = steps.covered_lanes(w) & ((1u64 << len) - 1) as u32;
        assert_eq!(got, bits_by_testing(step, w, len), "steps {step:?}, w {w:?}, len {len}");
    }
    assert!(fitted > 100_000, "only {fitted} cases fit the lanes");
}
