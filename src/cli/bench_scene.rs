//! `illum bench --scene FILE`: the frame `illum render FILE` would make, timed — median
//! milliseconds over frames, one frame buffer reused, each stage on its own line so that
//! a side-by-side table (scripts/bench-peers.sh) can quote the same work as a peer.

use super::BadInput;
use illum::bench::median;
use illum::display;
use illum::raster::phases;
use illum::raster::Frame;
use illum::scene::{self, Renderer, Scene};
use illum::shade::{render, render_into, Request};
use illum::shadow::ShadowMaps;
use std::path::Path;
use std::time::Instant;

/// Milliseconds of each frame's stages.
#[derive(Default)]
struct Stages {
    maps: Vec<f64>,
    draw: Vec<f64>,
    display: Vec<f64>,
    total: Vec<f64>,
    /// The draw's pipeline phases ([`phases::PHASES`]), then what they leave out.
    phases: [Vec<f64>; 6],
}

/// How the rasterizer's shadow maps are had.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Maps {
    /// Built every frame, as `illum render` builds them.
    Built,
    /// Built once, before the frames, as the explorer keeps them.
    Kept,
    /// Kept, and frames with them alternated with frames without any shadows
    /// ([`shadow_cost`]).
    CostOfKept,
}

/// Loads `path`, applies `size`, and prints the medians of `frames` frames, the shadow
/// maps had as `maps` says.
pub fn run(path: &Path, size: Option<(u32, u32)>, frames: usize, maps: Maps) -> anyhow::Result<()> {
    let (mut scene, warnings) = scene::load_with_warnings(path)?;
    warnings.iter().for_each(|w| eprintln!("illum: warning: {w}"));
    if let Some((w, h)) = size {
        (scene.image.width, scene.image.height) = (w, h);
    }
    scene.validate().map_err(|e| BadInput(format!("--size: {e}")))?;
    let triangles: usize = scene.objects.iter().map(|o| o.mesh.triangle_count()).sum();
    let (w, h) = (scene.image.width, scene.image.height);
    println!(
        "illum bench --scene {}: {w}x{h}, {triangles} triangles, median of {frames} frames, \
         {} threads, SIMD {} x {}",
        path.display(),
        rayon::current_num_threads(),
        illum::simd::LANES,
        illum::simd::BACKEND
    );
    match (scene.render.renderer, maps) {
        (Renderer::Raster, Maps::CostOfKept) => shadow_cost(&scene, frames),
        (Renderer::Raster, _) => raster(&scene, frames, maps == Maps::Kept),
        (Renderer::Raytrace, Maps::CostOfKept) => {
            Err(BadInput("--shadow-cost: the scene is ray traced (shadow rays, no maps)".into())
                .into())
        }
        (Renderer::Raytrace, _) => raytrace(&scene, frames),
    }
}

/// The rasterizer: shadow maps (rebuilt every frame, as `illum render` builds them, or
/// with `keep_maps` built once, as the explorer keeps them), the frame drawn into a
/// reused buffer, and the display stage.
fn raster(scene: &Scene, frames: usize, keep_maps: bool) -> anyhow::Result<()> {
    let mut frame = render(scene, &Request::default())?;
    let kept = keep_maps.then(|| ShadowMaps::build(scene));
    let mut stages = Stages::default();
    let mut faults = 0;
    for n in 0..=frames {
        // The warm-up frame (n = 0) is left out, as in the times.
        let faults_before = super::memory::minor_faults().filter(|_| n > 0);
        let start = Instant::now();
        let built;
        let maps = match &kept {
            Some(maps) => maps,
            None => {
                built = ShadowMaps::build(scene);
                &built
            }
        };
        let drawn = Instant::now();
        phases::take(); // the maps' draw calls: not the frame's
        let request = Request { maps: Some(maps), ..Request::default() };
        render_into(&mut frame, scene, &request)?;
        let displayed = Instant::now();
        let spent = phases::take().map(|d| d.as_secs_f64() * 1e3);
        for (v, t) in stages.phases.iter_mut().zip(spent) {
            v.push(t);
        }
        stages.phases[5].push(ms(displayed - drawn) - spent.iter().sum::<f64>());
        std::hint::black_box(display::apply_frame(&scene.display, &frame)?);
        let end = Instant::now();
        let faults_after = super::memory::minor_faults();
        faults += faults_before.zip(faults_after).map_or(0, |(a, b)| b - a);
        stages.maps.push(ms(drawn - start));
        stages.draw.push(ms(displayed - drawn));
        stages.display.push(ms(end - displayed));
        stages.total.push(ms(end - start));
    }
    print_stages(&mut stages, "draw");
    print_phases(&mut stages.phases);
    println!("page faults/frame {}", faults / frames.max(1) as u64);
    Ok(())
}

/// What the shadows add to a frame whose maps are kept. Rounds alternate the scene with
/// its maps (built once, before the rounds) and the scene with every light's shadows
/// off, each drawn into its own reused frame with the display stage applied: a round is
/// [`ROUND`] frames of one of them, the first of which (caches warming to it) is not
/// timed. Prints the medians of each and of the ratios of the rounds' medians, pair by
/// pair: a ratio of rounds timed back to back is steadier on a shared machine than a
/// ratio of two runs' medians.
fn shadow_cost(scene: &Scene, frames: usize) -> anyhow::Result<()> {
    let mut unshadowed = scene.clone();
    unshadowed.illumination.lights.iter_mut().for_each(|l| l.shadow.enabled = false);
    let (maps, none) = (ShadowMaps::build(scene), ShadowMaps::none());
    let runs = [(scene, &maps), (&unshadowed, &none)];
    let buffer =
        |(s, m): (&Scene, &ShadowMaps)| render(s, &Request { maps: Some(m), ..Request::default() });
    let mut buffers = [buffer(runs[0])?, buffer(runs[1])?];
    let (mut times_of, mut ratios) = ([Vec::new(), Vec::new()], Vec::new());
    for _ in 0..frames.div_ceil(ROUND - 1) {
        let round = |k: usize, buffers: &mut [Frame; 2]| -> anyhow::Result<Vec<f64>> {
            let ((s, m), frame) = (runs[k], &mut buffers[k]);
            let request = Request { maps: Some(m), ..Request::default() };
            let mut times = Vec::new();
            for _ in 0..ROUND {
                let start = Instant::now();
                render_into(frame, s, &request)?;
                std::hint::black_box(display::apply_frame(&s.display, frame)?);
                times.push(ms(start.elapsed()));
            }
            Ok(times.split_off(1))
        };
        let (mut a, mut b) = (round(0, &mut buffers)?, round(1, &mut buffers)?);
        ratios.push(median(&mut a) / median(&mut b));
        times_of[0].extend(a);
        times_of[1].extend(b);
    }
    let [with, without] = times_of.map(|mut v| median(&mut v));
    println!("with shadows (maps kept) {with:>8.2} ms");
    println!("without shadows          {without:>8.2} ms");
    let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().copied().fold(0.0, f64::max);
    let ratio = median(&mut ratios);
    let added = (ratio - 1.0) * 100.0;
    println!("shadows add {added:.0}% (median of the rounds' ratios {ratio:.3}, {lo:.3}-{hi:.3})");
    Ok(())
}

/// Frames of a round of [`shadow_cost`], the first not timed.
const ROUND: usize = 5;

/// The ray tracer: the BVH built and the image traced, every frame.
fn raytrace(scene: &Scene, frames: usize) -> anyhow::Result<()> {
    let mut stages = Stages::default();
    let (mut rays, mut bytes, mut counts) = (0, 0.0, (0, 0));
    for _ in 0..=frames {
        let start = Instant::now();
        let (pixels, r) = illum::trace::bench_image(scene)?;
        let traced = Instant::now();
        let (w, h) = (scene.image.width, scene.image.height);
        std::hint::black_box(display::apply(&scene.display, w, h, &pixels)?);
        let end = Instant::now();
        stages.maps.push(r.build_seconds * 1e3);
        stages.draw.push(r.seconds * 1e3);
        stages.display.push(ms(end - traced));
        stages.total.push(ms(end - start));
        rays = r.rays.primary + r.rays.shadow + r.rays.secondary;
        bytes = r.bvh_bytes as f64 / r.triangles.max(1) as f64;
        counts = (r.triangles, r.shapes);
    }
    print_stages(&mut stages, "trace");
    let trace_s = median(&mut stages.draw) / 1e3;
    println!("rays/frame {rays}  Mrays/s {:.2}", rays as f64 / trace_s / 1e6);
    println!("traced: {} triangles, {} exact shapes", counts.0, counts.1);
    println!("bvh bytes/triangle {bytes:.1}");
    Ok(())
}

/// One line per stage, the first (warm-up) frame left out; `total` is the line a script
/// reads (`ms/frame`).
fn print_stages(s: &mut Stages, draw: &str) {
    let first = if draw == "trace" { "bvh" } else { "maps" };
    for (name, v) in [(first, &mut s.maps), (draw, &mut s.draw), ("display", &mut s.display)] {
        println!("{name:<10} {:>10.2} ms", median(&mut v[1..]));
    }
    println!("ms/frame   {:>10.2}", median(&mut s.total[1..]));
}

/// The draw's phases, medians (so they need not add up to the draw's median exactly).
fn print_phases(phases: &mut [Vec<f64>; 6]) {
    let names = phases::PHASES.map(|p| p.name());
    let names = names.iter().chain(&["vertices+other"]);
    let line: Vec<String> = names
        .zip(phases.iter_mut())
        .map(|(n, v)| format!("{n} {:.2}", median(&mut v[1..])))
        .collect();
    println!("  draw phases ms: {}", line.join(", "));
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}
