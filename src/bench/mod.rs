//! The benchmark workloads and their timing, shared by `illum bench`, the divan
//! micro-benchmarks and the tests that check the fast paths on the same scenes.
//!
//! - [`scenes`]: the benchmark sphere (5k and 1M triangles), the Cornell box, a floor to
//!   cast shadows on;
//! - [`mod@shadow`]: what shadow maps cost per light;
//! - [`methods`]: the four methods' cost and error against the exact model on the true
//!   surface.

pub mod methods;
pub mod scenes;
pub mod shadow;

use std::time::Instant;

/// The median of `samples` (sorted in place; 0 for none).
pub fn median(samples: &mut [f64]) -> f64 {
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => samples[n / 2],
        _ => 0.5 * (samples[n / 2 - 1] + samples[n / 2]),
    }
}

/// The median of `frames` runs of `f` (at least one), in milliseconds, after one warm-up
/// run.
pub fn median_ms<T>(frames: usize, mut f: impl FnMut() -> T) -> f64 {
    std::hint::black_box(f());
    let mut ms: Vec<f64> = (0..frames.max(1))
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(&mut ms)
}
