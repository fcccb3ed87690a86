//! `illum bench`: frame times of every shading method on the workloads.

use illum::bench::median;
use illum::bench::scenes::{cornell_scene, sphere_scene, with_floor};
use illum::bench::shadow::bench_shadow_cost;
use illum::scene::{Scene, Shading};
use illum::shade::{render, render_into, Request};
use std::time::Instant;

/// Options of `illum bench`.
#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// Frames timed per workload (the median is reported), 1 to 10000.
    #[arg(long, default_value_t = 15, value_parser = parse_frames)]
    pub frames: usize,
    /// Only the workloads whose name contains this text.
    #[arg(long)]
    pub filter: Option<String>,
    /// Image size, WxH (default 1920x1080; with --scene, the scene's own).
    #[arg(long, value_parser = super::parse_size)]
    pub size: Option<(u32, u32)>,
    /// Time this scene file as `illum render` would make it (shadow maps, frame, display
    /// stage; or BVH, trace, display stage), instead of the built-in workloads.
    #[arg(long, value_name = "FILE", conflicts_with = "filter")]
    pub scene: Option<std::path::PathBuf>,
    /// With --scene: build the shadow maps once and reuse them in every frame, as the
    /// explorer does while neither the lights nor the casters move.
    #[arg(long, requires = "scene")]
    pub keep_maps: bool,
    /// With --scene (rasterized): what the shadows add to a frame whose maps are kept —
    /// frames with the scene's shadows and frames with every light's shadows off,
    /// alternated in rounds of five so that both see the same machine load.
    #[arg(long, requires = "scene", conflicts_with = "keep_maps")]
    pub shadow_cost: bool,
    /// The four methods' cost (SIMD and scalar paths, and the ratio to Gouraud) and error
    /// against the exact model on the true sphere, at several tessellations and n_s.
    #[arg(long, conflicts_with_all = ["filter", "scene"])]
    pub methods: bool,
}

/// `--frames`: 1 to 10,000 (0 would time nothing; a huge count would run for days).
fn parse_frames(s: &str) -> Result<usize, String> {
    let n: usize = s.parse().map_err(|_| format!("expected a number of frames, got {s:?}"))?;
    if (1..=10_000).contains(&n) {
        Ok(n)
    } else {
        Err(format!("must be in 1..=10000, got {n}"))
    }
}

/// One timed configuration: a scene with its method set.
struct Workload {
    name: String,
    scene: Scene,
}

fn workloads(width: u32, height: u32, filter: Option<&str>) -> Vec<Workload> {
    let spheres = [("sphere-5k", 50, 50), ("sphere-1M", 1000, 500)];
    let wanted = |name: &str| filter.is_none_or(|f| name.contains(f));
    let mut out = Vec::new();
    for (name, segments, rings) in spheres {
        if !Shading::ALL.iter().any(|m| wanted(&format!("{name}/{}", m.name()))) {
            continue;
        }
        let scene = sphere_scene(segments, rings, width, height);
        for method in Shading::ALL {
            let name = format!("{name}/{}", method.name());
            out.push(Workload { name, scene: scene.with_shading(method) });
        }
    }
    out
}

/// Times the ray tracer on the Cornell box: primary + shadow rays per second.
fn bench_trace(width: u32, height: u32, frames: usize) -> anyhow::Result<()> {
    let scene = cornell_scene(width, height)?;
    let mut seconds = Vec::new();
    let mut last = None;
    for _ in 0..frames {
        let r = illum::trace::bench_rays(&scene)?;
        seconds.push(r.seconds);
        last = Some(r);
    }
    let r = last.expect("at least one frame");
    let m = median(&mut seconds);
    let rays = r.rays.primary + r.rays.shadow;
    println!(
        "{:<24} {:>10} {:>10.1} {:>12.2}   primary + shadow: {:.2} Mrays/s ({} rays/frame)",
        "trace/cornell-original",
        scene.objects.iter().map(|o| o.mesh.triangle_count()).sum::<usize>(),
        m * 1e3,
        (width as f64 * height as f64) / (m * 1e6),
        rays as f64 / m / 1e6,
        rays
    );
    Ok(())
}

/// Runs the benchmark and prints one line per workload.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if let Some(path) = &args.scene {
        let maps = match (args.keep_maps, args.shadow_cost) {
            (_, true) => super::bench_scene::Maps::CostOfKept,
            (true, false) => super::bench_scene::Maps::Kept,
            (false, false) => super::bench_scene::Maps::Built,
        };
        return super::bench_scene::run(path, args.size, args.frames, maps);
    }
    if args.methods {
        let (width, height) = args.size.unwrap_or((1920, 1080));
        return bench_methods(width, height, args.frames);
    }
    let (width, height) = args.size.unwrap_or((1920, 1080));
    let frames = args.frames;
    println!(
        "illum bench: {width}x{height}, median of {frames} frames, {} threads, SIMD {} x {}",
        rayon::current_num_threads(),
        illum::simd::LANES,
        illum::simd::BACKEND
    );
    println!("{:<24} {:>10} {:>10} {:>12}", "workload", "triangles", "ms/frame", "Mpixels/s");
    for w in workloads(width, height, args.filter.as_deref()) {
        if args.filter.as_ref().is_some_and(|f| !w.name.contains(f.as_str())) {
            continue;
        }
        // One frame buffer reused across frames, as an interactive renderer would.
        let request = Request::default();
        let mut frame = render(&w.scene, &request)?;
        let mut ms = Vec::with_capacity(frames);
        for _ in 0..frames {
            let t = Instant::now();
            render_into(&mut frame, &w.scene, &request)?;
            std::hint::black_box(&frame);
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let m = median(&mut ms);
        let tris = w.scene.objects[0].mesh.triangle_count();
        let mpix = (width as f64 * height as f64) / (m * 1e3);
        println!("{:<24} {:>10} {:>10.2} {:>12.1}", w.name, tris, m, mpix);
    }
    if args.filter.as_ref().is_none_or(|f| "shadow/sphere-5k+floor".contains(f.as_str())) {
        bench_shadows(width, height, frames);
    }
    if args.filter.as_ref().is_none_or(|f| "trace/cornell-original".contains(f.as_str())) {
        bench_trace(width, height, frames.min(3))?;
    }
    Ok(())
}

/// `--methods`: one line per method and workload.
fn bench_methods(width: u32, height: u32, frames: usize) -> anyhow::Result<()> {
    println!(
        "illum bench --methods: {width}x{height}, median of {frames} frames, {} threads, SIMD {} x {}; \
         error against the exact model on the true sphere (N·V ≥ {}), in 1/255",
        rayon::current_num_threads(),
        illum::simd::LANES,
        illum::simd::BACKEND,
        illum::bench::methods::MIN_N_DOT_V
    );
    println!(
        "{:<24} {:<11} {:>8} {:>9} {:>9} {:>9} {:>8} {:>8} {:>7}",
        "workload",
        "method",
        "SIMD ms",
        "scalar ms",
        "/Gouraud",
        "scalar/G",
        "max",
        "mean",
        ">2/255"
    );
    let rows = illum::bench::methods::measure(width, height, frames)?;
    for row in &rows {
        let gouraud =
            rows.iter().find(|r| r.workload == row.workload && r.method == Shading::Gouraud);
        let g = gouraud.expect("every workload has Gouraud");
        let e = row.error;
        println!(
            "{:<24} {:<11} {:>8.2} {:>9.2} {:>9.2} {:>9.2} {:>8.2} {:>8.3} {:>6.1}%",
            row.workload,
            row.method.name(),
            row.simd_ms,
            row.scalar_ms,
            row.simd_ms / g.simd_ms,
            row.scalar_ms / g.scalar_ms,
            e.max,
            e.mean,
            e.over_2 * 100.0
        );
    }
    Ok(())
}

/// The cost of shadow maps per light: the 5k sphere on a floor, Phong, each light's map
/// alone and both together, against the same frame without shadows.
fn bench_shadows(width: u32, height: u32, frames: usize) {
    let scene = with_floor(&sphere_scene(50, 50, width, height)).with_shading(Shading::Phong);
    for row in bench_shadow_cost(&scene, frames) {
        let which = match (row.light, row.kind) {
            (Some(i), Some(kind)) => format!("light {i} ({kind:?}, {} face(s))", row.faces),
            _ => format!("all lights ({} faces)", row.faces),
        };
        println!(
            "{:<24} {:>10} {:>10.2}   map build {:.2} ms, frame {:.2} ms vs {:.2} ms without: {:+.2} ms  [{which}, {}²]",
            "shadow/sphere-5k+floor",
            "",
            row.frame_ms,
            row.build_ms,
            row.frame_ms,
            row.baseline_ms,
            row.cost_ms(),
            row.map_size
        );
    }
}
