//! `illum bench`: frame times of every shading method on the workloads.

use crate::lighting::spot::{LightFrame, WarnSpot};
use crate::lighting::{attenuation::Attenuation, Illumination, Light, Material, Rgb};
use crate::mesh::primitives::uv_sphere;
use crate::scene::{Camera, ImageSettings, Object, RenderSettings, Scene};
use crate::shade::{render_into, render_with, Shading};
use glam::Vec3;
use std::path::Path;
use std::time::Instant;

/// Options of `illum bench`.
#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// Frames timed per workload (the median is reported).
    #[arg(long, default_value_t = 15)]
    pub frames: usize,
    /// Only the workloads whose name contains this text.
    #[arg(long)]
    pub filter: Option<String>,
    /// Image size, WxH.
    #[arg(long, default_value = "1920x1080", value_parser = super::parse_size)]
    pub size: (u32, u32),
}

/// One timed configuration.
struct Workload {
    name: String,
    scene: Scene,
    method: Shading,
}

/// A UV sphere of radius 1 seen from distance 2.955 with a 45° field of view, so that at
/// 1920×1080 its disc covers about a third of the frame; an attenuated point light and a
/// Warn spotlight.
pub fn sphere_scene(segments: u32, rings: u32, width: u32, height: u32) -> Scene {
    let mut mesh = uv_sphere(segments, rings);
    mesh.refresh_polygons();
    let material = Material { n_s: 40.0, ..Material::default() };
    let spot_axis = Vec3::new(-1.0, -1.0, -1.0).normalize();
    let lights = vec![
        Light::Point {
            position: Vec3::new(3.0, 3.0, 4.0),
            intensity: Rgb::new(1.0, 0.95, 0.9),
            attenuation: Attenuation { a0: 1.0, a1: 0.02, a2: 0.01, clamp: true },
        },
        Light::Spot {
            position: Vec3::new(2.0, 2.0, 2.0),
            intensity: Rgb::new(0.4, 0.5, 0.9),
            attenuation: Attenuation { a0: 1.0, a1: 0.0, a2: 0.02, clamp: true },
            warn: WarnSpot {
                frame: LightFrame::new(spot_axis),
                exponent: 8.0,
                cos_cone: Some(0.94),
                flaps: None,
            },
        },
    ];
    Scene {
        image: ImageSettings { width, height, background: Rgb::ZERO },
        camera: Camera { eye: Vec3::new(0.0, 0.0, 2.955), ..Camera::default() },
        render: RenderSettings { fast_phong_max_angle: 30.0, ..RenderSettings::default() },
        illumination: Illumination { i_a: Rgb::splat(0.15), lights, form: Default::default() },
        materials: vec![material],
        objects: vec![Object {
            name: "sphere".into(),
            mesh,
            material: 0,
            shading: None,
            back_faces: None,
            cast_shadows: true,
            receive_shadows: true,
        }],
        ..Scene::default()
    }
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
            out.push(Workload {
                name: format!("{name}/{}", method.name()),
                scene: scene.clone(),
                method,
            });
        }
    }
    out
}

/// Median of the samples (sorted in place).
pub fn median(samples: &mut [f64]) -> f64 {
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    if n % 2 == 1 {
        samples[n / 2]
    } else {
        0.5 * (samples[n / 2 - 1] + samples[n / 2])
    }
}

/// The Cornell box (McGuire's `CornellBox-Original`, shipped in `models/`) lit by a point
/// light just below its ceiling lamp, with shadows, at the given size.
pub fn cornell_scene(width: u32, height: u32) -> anyhow::Result<Scene> {
    let text = format!(
        "[image]\nwidth = {width}\nheight = {height}\n\
         [camera]\neye = [0, 1, 3.9]\ntarget = [0, 1, 0]\nfov_y = 40\n\
         [ambient]\nintensity = 0.1\n\
         [[lights]]\ntype = \"point\"\nposition = [0, 1.85, 0]\nintensity = 1.0\nshadows = true\n\
         [[objects]]\nmesh = \"models/cornell-box/CornellBox-Original.obj\"\n"
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let origin = if Path::new("models/cornell-box").is_dir() { Path::new(".") } else { root };
    Ok(crate::scene::parse(&text, &origin.join("bench-cornell.toml"), crate::scene::Format::Toml)?)
}

/// Times the ray tracer on the Cornell box: primary + shadow rays per second.
fn bench_trace(width: u32, height: u32, frames: usize) -> anyhow::Result<()> {
    let scene = cornell_scene(width, height)?;
    let mut seconds = Vec::new();
    let mut last = None;
    for _ in 0..frames {
        let r = crate::trace::bench_rays(&scene, width, height)?;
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
    let (width, height) = args.size;
    let frames = args.frames.max(1);
    println!(
        "illum bench: {width}x{height}, median of {frames} frames, {} threads, SIMD {} x {}",
        rayon::current_num_threads(),
        crate::simd::LANES,
        crate::simd::BACKEND
    );
    println!("{:<24} {:>10} {:>10} {:>12}", "workload", "triangles", "ms/frame", "Mpixels/s");
    for w in workloads(width, height, args.filter.as_deref()) {
        if args.filter.as_ref().is_some_and(|f| !w.name.contains(f.as_str())) {
            continue;
        }
        // One frame buffer reused across frames, as an interactive renderer would.
        let mut frame = render_with(&w.scene, Some(w.method));
        let mut ms: Vec<f64> = (0..frames)
            .map(|_| {
                let t = Instant::now();
                render_into(&mut frame, &w.scene, Some(w.method));
                std::hint::black_box(&frame);
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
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

/// The cost of shadow maps per light: the 5k sphere on a floor, Phong, each light's map
/// alone and both together, against the same frame without shadows.
fn bench_shadows(width: u32, height: u32, frames: usize) {
    let scene = crate::shadow::bench::with_floor(&sphere_scene(50, 50, width, height));
    for row in crate::shadow::bench::bench_shadow_cost(&scene, Some(Shading::Phong), frames) {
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
