//! The four surface-rendering methods' cost and error, measured on the same scenes
//! (`illum bench --methods`): Hearn & Baker put fast Phong at about twice Gouraud's cost
//! and exact Phong at six to seven times.
//!
//! Each workload is the benchmark sphere ([`super::scenes::sphere_scene`]: a UV sphere of
//! radius 1 at the origin, an attenuated point light and a Warn spotlight) at one
//! tessellation and one `n_s`. Per method: the median frame time through the SIMD path
//! and through the scalar path (pixel by pixel; the same for methods without a wide
//! shader), and the error against the ground truth: the exact model (powers by `powf`)
//! at every pixel on the true sphere — the pixel centre's ray meeting the analytic
//! sphere, its exact normal — in 1/255 of linear intensity, the largest channel. Pixels
//! near the silhouette (`N·V < 0.25`), where the tessellated outline and the true one
//! cover different pixels, are left out.

use super::median;
use super::scenes::sphere_scene;
use crate::lighting::Rgb;
use crate::raster::Frame;
use crate::scene::{InvalidScene, Scene, Shading};
use crate::shade::{render, render_into, PixelPath, Request};
use crate::trace::camera::PrimaryRays;
use glam::Vec3;
use std::time::Instant;

/// The tessellations (segments × rings) and exponents measured.
pub const WORKLOADS: [(u32, u32, f32); 6] = [
    (16, 8, 10.0),
    (16, 8, 100.0),
    (64, 32, 10.0),
    (64, 32, 100.0),
    (256, 128, 10.0),
    (256, 128, 100.0),
];

/// Pixels with `N·V` below this are too near the silhouette to judge.
pub const MIN_N_DOT_V: f32 = 0.25;

/// One method on one workload.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodRow {
    /// `sphere SxR, n_s N`.
    pub workload: String,
    /// The method.
    pub method: Shading,
    /// Median ms/frame through the SIMD path.
    pub simd_ms: f64,
    /// Median ms/frame pixel by pixel.
    pub scalar_ms: f64,
    /// The error against the ground truth.
    pub error: MethodError,
}

/// A frame's error against the ground truth, over the judged pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MethodError {
    /// The largest, in 1/255.
    pub max: f32,
    /// The mean, in 1/255.
    pub mean: f32,
    /// The share of judged pixels more than 2/255 off.
    pub over_2: f32,
    /// How many pixels were judged.
    pub pixels: usize,
}

/// Measures every method on every workload at `width × height`, `frames` frames each.
pub fn measure(width: u32, height: u32, frames: usize) -> Result<Vec<MethodRow>, InvalidScene> {
    let mut rows = Vec::new();
    for (segments, rings, n_s) in WORKLOADS {
        let mut scene = sphere_scene(segments, rings, width, height);
        scene.materials[0].n_s = n_s;
        let truth = ground_truth(&scene);
        for method in Shading::ALL {
            let scene = scene.with_shading(method);
            let (simd_ms, frame) = time(&scene, PixelPath::Wide, frames)?;
            let (scalar_ms, _) = time(&scene, PixelPath::Scalar, frames)?;
            let error = error(&frame, &truth);
            let workload = format!("sphere {segments}x{rings}, n_s {n_s}");
            rows.push(MethodRow { workload, method, simd_ms, scalar_ms, error });
        }
    }
    Ok(rows)
}

/// The median ms of `frames` frames of `scene` through `path`, one frame buffer reused,
/// and the last frame.
fn time(scene: &Scene, path: PixelPath, frames: usize) -> Result<(f64, Frame), InvalidScene> {
    let request = Request { path, ..Request::default() };
    let mut frame = render(scene, &request)?;
    render_into(&mut frame, scene, &request)?; // warm: the frame's buffers and the pool
    let mut ms = Vec::with_capacity(frames);
    for _ in 0..frames.max(1) {
        let start = Instant::now();
        render_into(&mut frame, scene, &request)?;
        ms.push(start.elapsed().as_secs_f64() * 1e3);
    }
    Ok((median(&mut ms), frame))
}

/// The exact model on the true unit sphere at each pixel centre, row-major; `None` where
/// the ray misses it or meets it too near the silhouette.
pub fn ground_truth(scene: &Scene) -> Vec<Option<Rgb>> {
    let (w, h) = (scene.image.width, scene.image.height);
    let rays = PrimaryRays::new(&scene.camera, w, h);
    let material = &scene.materials[0];
    let eye = scene.camera.eye;
    let at = |col: u32, row: u32| {
        let (ray, _, _) = rays.ray(col as f32 + 0.5, row as f32 + 0.5);
        let p = unit_sphere_hit(ray.origin, ray.dir)?;
        let (n, v) = (p.normalize(), (eye - p).normalize());
        (n.dot(v) >= MIN_N_DOT_V).then(|| scene.illumination.eval(material, p, n, v))
    };
    (0..h).flat_map(|row| (0..w).map(move |col| (col, row))).map(|(c, r)| at(c, r)).collect()
}

/// The nearer point where the ray `o + t d` (`d` unit) meets the unit sphere at the
/// origin, in f64: `t² + 2 (o·d) t + |o|² − 1 = 0`.
pub fn unit_sphere_hit(o: Vec3, d: Vec3) -> Option<Vec3> {
    let (o, d) = (o.as_dvec3(), d.as_dvec3());
    let b = o.dot(d);
    let disc = b * b - (o.length_squared() - 1.0);
    let t = -b - disc.sqrt();
    (disc >= 0.0 && t > 0.0).then(|| (o + d * t).as_vec3())
}

/// `frame` against `truth` where the truth is judged and the frame drew the sphere.
pub fn error(frame: &Frame, truth: &[Option<Rgb>]) -> MethodError {
    let depths = frame.depths();
    let errors: Vec<f32> = (frame.pixels().iter().zip(truth).zip(depths))
        .filter_map(|((got, want), depth)| {
            Some((*got - (*want)?).abs().max_element() * 255.0).filter(|_| depth.is_finite())
        })
        .collect();
    let n = errors.len().max(1) as f32;
    MethodError {
        max: errors.iter().copied().fold(0.0, f32::max),
        mean: errors.iter().sum::<f32>() / n,
        over_2: errors.iter().filter(|&&e| e > 2.0).count() as f32 / n,
        pixels: errors.len(),
    }
}
