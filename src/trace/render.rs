//! The image: tiles traced in parallel with rayon, `n × n` stratified samples per pixel.

use super::camera::PrimaryRays;
use super::integrator::{Ctx, Tracer};
use super::packet::RayPacket;
use super::ray::Ray;
use super::sampling::{stratified, Pcg32};
use super::world::Interface;
use crate::lighting::Rgb;
use crate::simd::{F32s, LANES};
use glam::Vec3;
#[cfg(feature = "cli")]
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
#[cfg(feature = "cli")]
use std::io::IsTerminal;

/// Tile edge in pixels.
pub const TILE: u32 = 32;

/// Rays traced, summed over tiles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays (`samples²` per pixel).
    pub primary: u64,
    /// Shadow rays (at most one per light per shaded hit).
    pub shadow: u64,
    /// Reflected and transmitted rays.
    pub secondary: u64,
}

impl RayCounts {
    fn add(self, o: RayCounts) -> RayCounts {
        RayCounts {
            primary: self.primary + o.primary,
            shadow: self.shadow + o.shadow,
            secondary: self.secondary + o.secondary,
        }
    }
}

/// One tile: its top-left pixel and size.
#[derive(Clone, Copy, Debug)]
struct Tile {
    x0: u32,
    y0: u32,
    w: u32,
    h: u32,
}

/// Traces a `width × height` image (row-major, row 0 at the top) and counts the rays.
///
/// Each band of [`TILE`] rows is one task, its tiles traced left to right straight into
/// the image: no buffer per tile to copy from (at 1920×1080 those were 25 MB of fresh
/// pages, each faulted in by the kernel, and a copy).
pub fn render_image(
    tracer: &Tracer,
    width: u32,
    height: u32,
    progress: bool,
) -> (Vec<Rgb>, RayCounts) {
    render_image_as(tracer, (width, height), progress, |i| i)
}

/// As [`render_image`], each pixel's intensity `I` written as `pixel_as(I)`: the display
/// stage's file codes, for one that is per pixel, so that the intensities are never kept.
pub fn render_image_as<P: Copy + Default + Send>(
    tracer: &Tracer,
    (width, height): (u32, u32),
    progress: bool,
    pixel_as: impl Fn(Rgb) -> P + Sync,
) -> (Vec<P>, RayCounts) {
    let camera = PrimaryRays::new(&tracer.scene.camera, width, height);
    let bar = progress_bar(progress, (height.div_ceil(TILE) * width.div_ceil(TILE)) as u64);
    let mut image = vec![P::default(); width as usize * height as usize];
    let bands = image.par_chunks_mut((width * TILE) as usize).enumerate();
    let total = bands
        .map(|(ty, band)| {
            let y0 = ty as u32 * TILE;
            let h = TILE.min(height - y0);
            let tiles = (0..width.div_ceil(TILE)).map(|tx| {
                let x0 = tx * TILE;
                Tile { x0, y0, w: TILE.min(width - x0), h }
            });
            let counts = tiles.map(|tile| {
                let counts = render_tile(tracer, &camera, tile, (band, width), &pixel_as);
                bar.inc(1);
                counts
            });
            counts.fold(RayCounts::default(), RayCounts::add)
        })
        .reduce(RayCounts::default, RayCounts::add);
    bar.finish_and_clear();
    (image, total)
}

/// Every pilot pixel stands for a `PILOT_STRIDE × PILOT_STRIDE` block of the image: the
/// pilot traces 1/256 of the pixels.
pub const PILOT_STRIDE: u32 = 16;

/// What tracing a sparse grid of the image's pixels took: the time the whole image will
/// take, estimated before it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pilot {
    /// The pixels traced, one near the centre of each `PILOT_STRIDE²` block.
    pub pixels: u64,
    /// The image's pixels.
    pub of: u64,
    /// The seconds the pilot took.
    pub seconds: f64,
}

impl Pilot {
    /// The estimated seconds for the whole image: the pilot's time per pixel times the
    /// pixels (both traced in parallel on the same threads).
    pub fn estimate_seconds(&self) -> f64 {
        self.seconds * self.of as f64 / self.pixels.max(1) as f64
    }
}

/// Traces the pilot grid of a `width × height` image (in parallel, as the image is) and
/// times it. The pixels are the image's own (same samples, same seeds), so the time is
/// theirs; their values are not kept.
pub fn pilot(tracer: &Tracer, width: u32, height: u32) -> Pilot {
    let camera = PrimaryRays::new(&tracer.scene.camera, width, height);
    let centre = |i: u32, n: u32| (i * PILOT_STRIDE + PILOT_STRIDE / 2).min(n - 1);
    let points: Vec<(u32, u32)> = (0..height.div_ceil(PILOT_STRIDE))
        .flat_map(|j| (0..width.div_ceil(PILOT_STRIDE)).map(move |i| (i, j)))
        .map(|(i, j)| (centre(i, width), centre(j, height)))
        .collect();
    let start = std::time::Instant::now();
    points.par_iter().for_each(|&(col, row)| {
        let mut ctx = Ctx::new(Pcg32::for_pixel(col, row));
        std::hint::black_box(pixel(tracer, &camera, col, row, &mut ctx));
    });
    let seconds = start.elapsed().as_secs_f64();
    Pilot { pixels: points.len() as u64, of: width as u64 * height as u64, seconds }
}

/// A bar on stderr when asked for and stderr is a terminal; hidden otherwise.
#[cfg(feature = "cli")]
fn progress_bar(progress: bool, tiles: u64) -> ProgressBar {
    if !progress || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(tiles);
    if let Ok(style) = ProgressStyle::with_template("ray tracing {bar:40} {pos}/{len} tiles {eta}")
    {
        bar.set_style(style);
    }
    bar
}

/// Without the `cli` feature (and so without indicatif) there is no bar: the two calls the
/// render makes, doing nothing.
#[cfg(not(feature = "cli"))]
struct ProgressBar;

#[cfg(not(feature = "cli"))]
impl ProgressBar {
    fn inc(&self, _tiles: u64) {}
    fn finish_and_clear(&self) {}
}

/// No bar without the `cli` feature.
#[cfg(not(feature = "cli"))]
fn progress_bar(_progress: bool, _tiles: u64) -> ProgressBar {
    ProgressBar
}

/// Traces `tile` into `band`, the image's rows from the tile's first (`width` pixels
/// each), and counts its rays.
fn render_tile<P>(
    tracer: &Tracer,
    camera: &PrimaryRays,
    tile: Tile,
    (band, width): (&mut [P], u32),
    pixel_as: impl Fn(Rgb) -> P,
) -> RayCounts {
    if tracer.samples() == 1 {
        return render_tile_packets(tracer, camera, tile, (band, width), pixel_as);
    }
    let mut counts = RayCounts::default();
    for row in tile.y0..tile.y0 + tile.h {
        let start = ((row - tile.y0) * width + tile.x0) as usize;
        let pixels = &mut band[start..start + tile.w as usize];
        for (col, out) in (tile.x0..tile.x0 + tile.w).zip(pixels) {
            let mut ctx = Ctx::new(Pcg32::for_pixel(col, row));
            *out = pixel_as(pixel(tracer, camera, col, row, &mut ctx));
            counts = counts.add(RayCounts {
                primary: ctx.primary,
                shadow: ctx.shadow.get(),
                secondary: ctx.secondary,
            });
        }
    }
    counts
}

/// The block of pixels one packet of primary rays covers: [`LANES`] pixels, as square as
/// the lanes allow (4 × 4, 4 × 2, 2 × 2), so that its rays stay close together.
const BLOCK: (u32, u32) = if LANES >= 8 { (4, LANES as u32 / 4) } else { (2, LANES as u32 / 2) };

/// [`render_tile`] for one sample a pixel: its pixel centres traced a block at a time, the
/// block's primary rays in one packet ([`World::nearest_packet`](super::world::World::nearest_packet)), each pixel shaded from
/// its lane's hit as [`pixel`] shades it.
fn render_tile_packets<P>(
    tracer: &Tracer,
    camera: &PrimaryRays,
    tile: Tile,
    (band, width): (&mut [P], u32),
    pixel_as: impl Fn(Rgb) -> P,
) -> RayCounts {
    let mut counts = RayCounts::default();
    let (bw, bh) = BLOCK;
    for y0 in (tile.y0..tile.y0 + tile.h).step_by(bh as usize) {
        for x0 in (tile.x0..tile.x0 + tile.w).step_by(bw as usize) {
            let w = bw.min(tile.x0 + tile.w - x0);
            let n = (w * bh.min(tile.y0 + tile.h - y0)) as usize;
            let at = |k: usize| (x0 + k as u32 % w, y0 + k as u32 / w);
            let shaded = block(tracer, camera, n, at);
            for (k, (i, c)) in shaded.into_iter().enumerate().take(n) {
                let (col, row) = at(k);
                band[((row - tile.y0) * width + col) as usize] = pixel_as(i);
                counts = counts.add(c);
            }
        }
    }
    counts
}

/// The `n ≤ LANES` pixels `at(0) .. at(n − 1)` traced as one packet (ray by ray if their
/// shears differ, [`RayPacket::new`]): each one's intensity and rays, as [`pixel`] gives
/// them for one sample.
fn block(
    tracer: &Tracer,
    camera: &PrimaryRays,
    n: usize,
    at: impl Fn(usize) -> (u32, u32),
) -> [(Rgb, RayCounts); LANES] {
    let centres = |axis: fn((u32, u32)) -> u32| {
        let centre = |k: usize| axis(at(k.min(n - 1))) as f32 + stratified(0, 1, 0.5);
        F32s::from_array(std::array::from_fn(centre))
    };
    let (dir, range) = camera.rays_in_lanes(centres(|p| p.0), centres(|p| p.1));
    let (origin, d) = (camera.origin(), dir.map(F32s::to_array));
    let rays: [Ray; LANES] =
        std::array::from_fn(|k| Ray { origin, dir: Vec3::new(d[0][k], d[1][k], d[2][k]) });
    let hits = match RayPacket::from_lanes(origin.to_array().map(F32s::splat), dir, range, n) {
        Some(packet) => tracer.world.nearest_packet(&packet),
        None => {
            let (t_min, t_max) = (range.0.to_array(), range.1.to_array());
            std::array::from_fn(|k| tracer.world.nearest(&rays[k], t_min[k], t_max[k]))
        }
    };
    let (scene, world) = (tracer.scene, &tracer.world);
    let surfaces =
        std::array::from_fn(|k| hits[k].map(|h| Interface::at(scene, world, &rays[k], &h)));
    let known = tracer.primary_visibility(&surfaces);
    std::array::from_fn(|k| {
        if k >= n {
            return (Rgb::ZERO, RayCounts::default());
        }
        let (col, row) = at(k);
        let mut ctx = Ctx::new(Pcg32::for_pixel(col, row));
        ctx.primary += 1;
        let i = match &surfaces[k] {
            Some(s) => tracer.shade_at(&rays[k], s, 0, &mut ctx, known.as_ref().map(|v| &v[k])),
            None => scene.image.background,
        };
        let i = (Rgb::ZERO + i) / 1.0; // as `pixel` sums and averages one sample (−0 → +0)
        (i, RayCounts { primary: ctx.primary, shadow: ctx.shadow.get(), secondary: ctx.secondary })
    })
}

/// The mean of `n × n` stratified samples over the pixel; one sample is the pixel centre,
/// more are jittered within their strata.
fn pixel(tracer: &Tracer, camera: &PrimaryRays, col: u32, row: u32, ctx: &mut Ctx) -> Rgb {
    let n = tracer.samples();
    let mut sum = Rgb::ZERO;
    for sy in 0..n {
        for sx in 0..n {
            let (jx, jy) =
                if n == 1 { (0.5, 0.5) } else { (ctx.rng.next_f32(), ctx.rng.next_f32()) };
            let x = col as f32 + stratified(sx, n, jx);
            let y = row as f32 + stratified(sy, n, jy);
            let (ray, t_min, t_max) = camera.ray(x, y);
            ctx.primary += 1;
            sum += tracer.radiance(&ray, t_min, t_max, 0, ctx);
        }
    }
    sum / (n * n) as f32
}
