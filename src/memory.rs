//! What rendering a scene will hold in memory, estimated before anything is allocated,
//! so that a scene the machine cannot hold is refused with a message saying what to
//! lower instead of failing (or being killed) half-way.
//!
//! Each limit of the scene format bounds one part (the triangles, the pixels, the shadow
//! maps' texels, the display stage's output); together, at their limits, they reach tens
//! of GiB. The estimate is a sum of parts, each a count the scene states times the bytes
//! a unit of it costs. The per-unit figures are peak resident memory measured on this
//! project's release build (Linux, glibc, 2026-12-18; `VmHWM`, as `illum render --stats`
//! prints it) and rounded up, so the estimate is meant to be a little above the peak:
//!
//! | part | measured | counted |
//! |---|---|---|
//! | rasterizer, a triangle (mesh, clip positions, setup, bins) | 84 B (16.8M-triangle sphere at 64 × 64) to 125 B (1M at 1000 × 1000: larger triangles touch more bins) | [`RASTER_TRIANGLE_BYTES`] |
//! | rasterizer with shadow maps, a triangle (the maps' draw buffers, which the allocator keeps while the image is drawn; and 4 B of [verdicts](crate::shadow::verdict) a receiving triangle) | 93–105 B more (measured before the verdicts) | [`SHADOW_TRIANGLE_BYTES`] |
//! | ray tracer, a triangle (mesh, triangles, BVH; the build's records while it runs) | 115 B (4.2M-triangle sphere) to 117 B (0.5M, 1M; 168–185 B before the triangles were kept by lane, 2026-12-25) | [`TRACE_TRIANGLE_BYTES`] |
//! | ray tracer, a triangle of an exact sphere or cylinder's mesh (built with the scene, not traced) | 75 B (0.5M-triangle sphere), 84 B (1M), 86 B (4.2M) | [`MESH_TRIANGLE_BYTES`] |
//! | rasterizer, a pixel (tiles, resolved image) | 22–23 B (4M to 25M pixels) | [`RASTER_PIXEL_BYTES`] |
//! | ray tracer, a pixel (its image of intensities, kept only for a display stage other than the default) | 18–19 B | [`TRACE_PIXEL_BYTES`] |
//! | a shadow-map texel kept, and the frame a face is drawn in | 3.3 B + 16 B | 4 B and [`MAP_FRAME_BYTES`] |
//! | an environment-map texel kept (RGB), and the frame a face is drawn in (one mirror, 6 × 2048²: peak 388 MiB, counted 444 MiB) | 12 B + a frame's pixel | [`ENV_TEXEL_BYTES`] and [`RASTER_PIXEL_BYTES`] |
//! | the process (code, tables, thread stacks: a 32-triangle sphere at 64 × 64, 2026-12-24) | 7.6–8.0 MB | [`BASE_BYTES`] |
//! | an object (its record, mesh allocations, its share of the parsed file) | 1,007 B (250,000 cubes) | [`OBJECT_BYTES`] |
//! | an output pixel after the display stage (halftoning enlarges the image) | 5.3–5.8 B | [`OUTPUT_PIXEL_BYTES`] |
//!
//! Not counted: transparent objects' fragment lists (they grow with how many transparent
//! surfaces overlap a pixel) and the transient memory of reading OBJ files (done before
//! the estimate, bounded by the file-size limits).

use crate::scene::{Object, Renderer, Scene};
use crate::shadow::LightMap;

/// The process itself: code, tables, thread stacks (peak 7.6–8.0 MB rendering a
/// 32-triangle sphere at 64 × 64, 2026-12-24).
pub const BASE_BYTES: u64 = 10 << 20;
/// An `[[objects]]` entry: the object, its mesh's own allocations, and its share of the
/// parsed scene file.
pub const OBJECT_BYTES: u64 = 1024;
/// A triangle drawn by the rasterizer.
pub const RASTER_TRIANGLE_BYTES: u64 = 128;
/// A triangle's share of the shadow maps' draw buffers, when any light has a map.
pub const SHADOW_TRIANGLE_BYTES: u64 = 112;
/// A triangle in the ray tracer's world.
pub const TRACE_TRIANGLE_BYTES: u64 = 120;
/// A triangle of a mesh the ray tracer does not trace (an exact shape's, kept for the
/// rasterizer).
pub const MESH_TRIANGLE_BYTES: u64 = 84;
/// A pixel of the rasterizer's frame.
pub const RASTER_PIXEL_BYTES: u64 = 24;
/// A pixel of the ray tracer's image.
pub const TRACE_PIXEL_BYTES: u64 = 20;
/// A texel of the frame a shadow-map face is drawn in (one, reused for every face).
pub const MAP_FRAME_BYTES: u64 = 16;
/// A texel of a shadow map kept for the image (its linear depth; the block bounds add
/// an eighth of a byte).
pub const MAP_TEXEL_BYTES: u64 = 4;
/// A texel of a mirror's environment map kept for the image (its RGB intensity).
pub const ENV_TEXEL_BYTES: u64 = 12;
/// A pixel of the output image.
pub const OUTPUT_PIXEL_BYTES: u64 = 6;

/// One part of the estimate: what it is, its bytes, and what lowers it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// What the bytes hold, with the count they come from.
    pub what: String,
    /// The estimated bytes.
    pub bytes: u64,
    /// What the user can lower to shrink it.
    pub lower: &'static str,
}

/// The estimated peak memory of rendering a scene, part by part.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Estimate {
    /// The parts, largest first.
    pub parts: Vec<Part>,
}

impl Estimate {
    /// The estimate for rendering `scene` with its renderer (`scene.render.renderer`).
    pub fn of(scene: &Scene) -> Estimate {
        let triangles: u64 = scene.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum();
        let pixels = scene.image.width as u64 * scene.image.height as u64;
        let objects = scene.objects.len() as u64;
        let mut parts = vec![
            Part { what: "the program".into(), bytes: BASE_BYTES, lower: "" },
            Part {
                what: format!("the scene's {objects} objects"),
                bytes: objects * OBJECT_BYTES,
                lower: "the number of objects (one mesh file holds many shapes)",
            },
        ];
        match scene.render.renderer {
            Renderer::Raster => parts.extend(raster_parts(scene, triangles, pixels)),
            Renderer::Raytrace => parts.extend(trace_parts(scene, pixels)),
        }
        parts.push(output_part(scene));
        parts.sort_by_key(|p| std::cmp::Reverse(p.bytes));
        Estimate { parts }
    }

    /// The sum of the parts.
    pub fn total(&self) -> u64 {
        self.parts.iter().map(|p| p.bytes).sum()
    }

    /// `Ok` when the total is within `limit` bytes; otherwise a message with the total,
    /// the limit (`limit_source` says where it comes from) and the largest parts, each
    /// with what to lower.
    pub fn check(&self, limit: u64, limit_source: &str) -> Result<(), String> {
        let total = self.total();
        if total <= limit {
            return Ok(());
        }
        Err(format!(
            "rendering this scene would need about {}, more than the memory limit of {} \
             ({limit_source}); {}",
            gib(total),
            gib(limit),
            self.advice().join("; ")
        ))
    }

    /// What to lower, one line per remedy, the remedy saving most first, each with the
    /// parts it shrinks; parts under 2 % of the total are left out.
    fn advice(&self) -> Vec<String> {
        let total = self.total();
        let mut remedies: Vec<(&str, u64, Vec<String>)> = Vec::new();
        for p in self.parts.iter().filter(|p| !p.lower.is_empty() && p.bytes * 50 >= total) {
            let part = format!("{} ≈ {}", p.what, gib(p.bytes));
            if let Some(r) = remedies.iter_mut().find(|r| r.0 == p.lower) {
                r.1 += p.bytes;
                r.2.push(part);
            } else {
                remedies.push((p.lower, p.bytes, vec![part]));
            }
        }
        remedies.sort_by_key(|r| std::cmp::Reverse(r.1));
        remedies
            .iter()
            .map(|(lower, _, parts)| format!("lower {lower}: {}", parts.join(", ")))
            .collect()
    }
}

/// The rasterizer's parts: its triangles, its frame, and the shadow maps.
fn raster_parts(scene: &Scene, triangles: u64, pixels: u64) -> Vec<Part> {
    let mut parts = vec![
        triangle_part("the rasterizer's", triangles, RASTER_TRIANGLE_BYTES),
        pixel_part(scene, "the rasterizer's frame", pixels, RASTER_PIXEL_BYTES),
    ];
    let maps: Vec<(u64, u64)> = (scene.illumination.lights.iter())
        .filter(|l| l.shadow.enabled)
        .map(|l| (LightMap::face_count(scene, l) as u64, l.shadow.map_size as u64))
        .filter(|&(faces, _)| faces > 0)
        .collect();
    let mirrors = crate::shade::environment::mirror_count(scene) as u64;
    if mirrors > 0 {
        parts.push(env_part(mirrors, scene.render.env_map_size as u64));
    }
    if !maps.is_empty() {
        parts.push(shadow_part(&maps));
        parts.push(triangle_part(
            "the shadow maps' draw buffers for",
            triangles,
            SHADOW_TRIANGLE_BYTES,
        ));
    }
    parts
}

/// The ray tracer's parts: its world (triangles and BVH), the meshes of the objects it
/// intersects exactly (built with the scene, the rasterizer's, not traced), and its image.
fn trace_parts(scene: &Scene, pixels: u64) -> Vec<Part> {
    let exact = |o: &&Object| scene.trace.analytic && o.analytic.is_some();
    let count = |o: &Object| o.mesh.triangle_count() as u64;
    let meshes: u64 = scene.objects.iter().filter(exact).map(count).sum();
    let traced: u64 = scene.objects.iter().map(count).sum::<u64>() - meshes;
    let mut parts = vec![triangle_part("the ray tracer's world of", traced, TRACE_TRIANGLE_BYTES)];
    if meshes > 0 {
        let whose = "the meshes of the exact spheres and cylinders (not traced),";
        parts.push(triangle_part(whose, meshes, MESH_TRIANGLE_BYTES));
    }
    // With the default display stage the tracer writes the file codes themselves (the
    // output image's part), and keeps no image of intensities.
    let (w, h) = (scene.image.width, scene.image.height);
    if !matches!(crate::display::plain_codes(&scene.display, w, h), Ok(Some(_))) {
        parts.push(Part {
            what: format!("the ray tracer's image of {pixels} pixels"),
            bytes: pixels * TRACE_PIXEL_BYTES,
            lower: "the image size (`[image]` or --size)",
        });
    }
    parts
}

fn triangle_part(whose: &str, triangles: u64, bytes: u64) -> Part {
    Part {
        what: format!("{whose} {triangles} triangles"),
        bytes: triangles * bytes,
        lower: "the triangle count (a primitive's `segments`/`rings`/`sides`, or a lighter mesh)",
    }
}

fn pixel_part(scene: &Scene, what: &str, pixels: u64, bytes: u64) -> Part {
    let (w, h) = (scene.image.width, scene.image.height);
    Part {
        what: format!("{what} of {w} × {h} pixels"),
        bytes: pixels * bytes,
        lower: "the image size (`[image]` or --size)",
    }
}

/// `maps`: (faces, size) of each light's map. The kept texels, and one frame of the
/// largest size to draw faces in.
fn shadow_part(maps: &[(u64, u64)]) -> Part {
    let kept: u64 = maps.iter().map(|&(faces, size)| faces * size * size).sum();
    let frame = maps.iter().map(|&(_, size)| size * size).max().unwrap_or(0);
    Part {
        what: format!("the shadow maps of {} light(s), {kept} texels", maps.len()),
        bytes: kept * MAP_TEXEL_BYTES + frame * MAP_FRAME_BYTES,
        lower: "`shadow_map_size`, or set `shadows = false` on some lights",
    }
}

/// The environment maps of `mirrors` objects, six `size²` faces each, and the frame a
/// face is drawn in (one, reused).
fn env_part(mirrors: u64, size: u64) -> Part {
    let kept = 6 * size * size * mirrors;
    Part {
        what: format!("the environment maps of {mirrors} mirror(s), {kept} texels"),
        bytes: kept * ENV_TEXEL_BYTES + size * size * RASTER_PIXEL_BYTES,
        lower: "`[render] env_map_size` (0: no maps), or `kr` on some materials",
    }
}

/// The display stage's output image (halftoning makes it `n²` times the image).
fn output_part(scene: &Scene) -> Part {
    let (w, h) = (scene.image.width, scene.image.height);
    let (ow, oh) = scene.display.output_size(w, h).unwrap_or((w, h));
    Part {
        what: format!("the output image of {ow} × {oh} pixels"),
        bytes: ow as u64 * oh as u64 * OUTPUT_PIXEL_BYTES,
        lower: "the image size (`[image]` or --size), or the halftone pattern size",
    }
}

/// `bytes` in GiB (or MiB below one GiB), for messages.
pub fn gib(bytes: u64) -> String {
    match bytes >= 1 << 30 {
        true => format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64),
        false => format!("{:.0} MiB", bytes as f64 / (1u64 << 20) as f64),
    }
}
