//! Micro-benchmarks (divan) of the rasterizer's shading methods on the benchmark sphere
//! at a small size; `illum bench` runs the full-size workloads of the issue.

use illum::bench::scenes::sphere_scene;
use illum::scene::Shading;
use illum::shade::{render, render_into, Request};

fn main() {
    divan::main();
}

#[divan::bench(args = ["flat", "gouraud", "phong", "fast-phong"])]
fn sphere_5k_640x360(bencher: divan::Bencher, method: &str) {
    let method = Shading::ALL.into_iter().find(|m| m.name() == method).expect("a method");
    let scene = sphere_scene(50, 50, 640, 360).with_shading(method);
    let request = Request::default();
    let mut frame = render(&scene, &request).expect("a valid scene");
    bencher.bench_local(|| render_into(&mut frame, &scene, &request).expect("a valid scene"));
}

/// Clearing a 1920×1080 frame (colour and depth), which every frame pays.
#[divan::bench]
fn clear_1920x1080(bencher: divan::Bencher) {
    let mut frame = illum::raster::Frame::new(1920, 1080, illum::lighting::Rgb::ZERO);
    bencher.bench_local(|| frame.clear(illum::lighting::Rgb::new(0.1, 0.2, 0.3)));
}
