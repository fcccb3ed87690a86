//! The PNG encode alone, one stream against strips on every core, on the default scene
//! rendered at 1920 × 1080 (`cargo bench -p illum-bench --bench png`): the two
//! alternated, 11 runs each, the median and range of each and the file sizes printed.

use illum::output::{self, Image8};
use std::time::Instant;

fn main() {
    let mut scene = illum::scene::default_scene();
    (scene.image.width, scene.image.height) = (1920, 1080);
    let frame = illum::shade::render(&scene, &Default::default()).expect("a valid scene");
    let image = Image8::from_linear(frame.width, frame.height, &frame.pixels());
    let single = |b: &mut Vec<u8>| output::write_png_single(b, &image);
    let strips = |b: &mut Vec<u8>| output::write_png(b, &image);
    let (mut t_single, mut t_strips) = (Vec::new(), Vec::new());
    let (mut n_single, mut n_strips) = (0, 0);
    for _ in 0..11 {
        n_single = time(&single, &mut t_single);
        n_strips = time(&strips, &mut t_strips);
    }
    report("one stream", &mut t_single, n_single);
    report("strips", &mut t_strips, n_strips);
}

/// Runs `encode` once, pushes its milliseconds onto `times`; the bytes it wrote.
fn time(encode: &dyn Fn(&mut Vec<u8>) -> anyhow::Result<()>, times: &mut Vec<f64>) -> usize {
    let mut bytes = Vec::new();
    let start = Instant::now();
    encode(&mut bytes).expect("encodes");
    times.push(start.elapsed().as_secs_f64() * 1e3);
    bytes.len()
}

fn report(what: &str, times: &mut [f64], bytes: usize) {
    times.sort_by(f64::total_cmp);
    let (min, median, max) = (times[0], times[times.len() / 2], times[times.len() - 1]);
    println!("{what:>10}: median {median:.1} ms (range {min:.1}-{max:.1}), {bytes} bytes");
}
