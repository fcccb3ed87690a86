//! The ray tracer, `--renderer raytrace`: the same [`Scene`], materials and local
//! illumination model as the rasterizer, plus what needs rays — shadows, mirror
//! reflection (the lecture's reflecting light sources), refraction by Snell's law with the
//! lecture's transmission vector `T`, total internal reflection, the transparency blend
//! `I = (1 − k_t) I_refl + k_t I_trans`, the Fresnel `w(θ)`, and frosted glass.
//!
//! | module | what |
//! |---|---|
//! | [`camera`] | primary rays of the gluLookAt/gluPerspective camera |
//! | [`ray`] | rays; offsetting secondary-ray origins off the surface |
//! | [`triangle`] | watertight ray–triangle test (Woop, Benthin & Wald 2013) |
//! | [`triangle_lanes`] | the same test for a leaf's triangles at once, one a SIMD lane |
//! | [`packet`] | coherent rays (a block of primary rays) traced together, one a SIMD lane |
//! | [`analytic`] | exact spheres and cylinders: closed-form intersection, exact normals |
//! | [`bvh`] | bounding-volume hierarchy: nodes, traversal, the triangle hierarchy |
//! | [`bvh_build`] | its binned-SAH build, in parallel |
//! | [`world`] | the scene's triangles and exact shapes; the surface at a hit (normals, entering/leaving) |
//! | [`refract`] | Snell's law, `T = ((η_i/η_r) cos θ_i − cos θ_r) N − (η_i/η_r) L` |
//! | [`frosted`] | diffuse refraction: directions spread over a cone |
//! | [`sampling`] | PCG32 per-pixel random numbers, stratified samples |
//! | [`integrator`] | the recursion: local model + shadows, mirror, refraction |
//! | [`render`](mod@render) | tiles in parallel, supersampling, progress bar, ray counts |
//!
//! All surfaces are two-sided for rays (a refracted ray must see the inside of a closed
//! mesh), whatever the rasterizer's back-face rule.

pub mod analytic;
pub mod bvh;
pub mod bvh_build;
pub mod camera;
pub mod frosted;
pub mod integrator;
pub mod packet;
pub mod ray;
pub mod refract;
pub mod render;
pub mod sampling;
pub mod triangle;
pub mod triangle_lanes;
pub mod world;

pub use integrator::Tracer;
pub use ray::Ray;
pub use render::{Pilot, RayCounts};

use crate::lighting::Rgb;
use crate::scene::{InvalidScene, Scene};
use std::time::Instant;

/// Traces `scene` at `scene.image` size with its `[trace]` settings: linear intensities,
/// row-major, row 0 at the top; rays that meet nothing see `scene.image.background`.
/// With `progress`, a progress bar on stderr (when it is a terminal).
pub fn render(scene: &Scene, progress: bool) -> Result<Vec<Rgb>, InvalidScene> {
    Ok(render_counted(scene, progress)?.0)
}

/// As [`render`](fn@render), with the rays traced.
pub fn render_counted(
    scene: &Scene,
    progress: bool,
) -> Result<(Vec<Rgb>, RayCounts), InvalidScene> {
    scene.validate()?;
    let tracer = Tracer::new(scene)?;
    let (width, height) = (scene.image.width, scene.image.height);
    Ok(render::render_image(&tracer, width, height, progress))
}

/// As [`render_counted`], first tracing the pilot grid ([`render::pilot`]: 1/256 of the
/// pixels) and giving `on_pilot` its estimate of the whole image's time, before the image
/// starts: the command line says how long a slow render will take.
pub fn render_piloted(
    scene: &Scene,
    progress: bool,
    on_pilot: impl FnOnce(Pilot),
) -> Result<(Vec<Rgb>, RayCounts), InvalidScene> {
    render_piloted_as(scene, progress, on_pilot, |i| i)
}

/// As [`render_piloted`], each pixel written as `pixel_as(I)` ([`render::render_image_as`]).
pub fn render_piloted_as<P: Copy + Default + Send>(
    scene: &Scene,
    progress: bool,
    on_pilot: impl FnOnce(Pilot),
    pixel_as: impl Fn(Rgb) -> P + Sync,
) -> Result<(Vec<P>, RayCounts), InvalidScene> {
    scene.validate()?;
    let tracer = Tracer::new(scene)?;
    let size = (scene.image.width, scene.image.height);
    on_pilot(render::pilot(&tracer, size.0, size.1));
    Ok(render::render_image_as(&tracer, size, progress, pixel_as))
}

/// What [`bench_rays`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchResult {
    /// Wall time of tracing the image (BVH build excluded), seconds.
    pub seconds: f64,
    /// Wall time of building the BVH, seconds.
    pub build_seconds: f64,
    /// Rays traced.
    pub rays: RayCounts,
    /// Bytes the world keeps (nodes, triangles in leaf order, their references, the
    /// exact shapes).
    pub bvh_bytes: usize,
    /// Triangles in the BVH.
    pub triangles: usize,
    /// Shapes intersected exactly.
    pub shapes: usize,
}

impl BenchResult {
    /// Primary plus shadow rays per second.
    pub fn primary_shadow_per_second(&self) -> f64 {
        (self.rays.primary + self.rays.shadow) as f64 / self.seconds
    }
}

/// Traces `scene` with its settings and reports the time and the rays counted while
/// tracing.
pub fn bench_rays(scene: &Scene) -> Result<BenchResult, InvalidScene> {
    Ok(bench_image(scene)?.1)
}

/// As [`bench_rays`], with the image traced.
pub fn bench_image(scene: &Scene) -> Result<(Vec<Rgb>, BenchResult), InvalidScene> {
    scene.validate()?;
    let start = Instant::now();
    let tracer = Tracer::new(scene)?;
    let build_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let (width, height) = (scene.image.width, scene.image.height);
    let (pixels, rays) = render::render_image(&tracer, width, height, false);
    let seconds = start.elapsed().as_secs_f64();
    let world = &tracer.world;
    let (bvh_bytes, triangles, shapes) = (world.bytes(), world.bvh.len(), world.shapes.len());
    Ok((pixels, BenchResult { seconds, build_seconds, rays, bvh_bytes, triangles, shapes }))
}
