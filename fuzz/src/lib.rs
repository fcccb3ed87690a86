//! What the fuzz targets share: the bounds that keep one input quick, the paths the
//! inputs pretend to come from, and the small render of an accepted scene.
//!
//! The bounds are the target's, not the library's: the library accepts big but legal
//! inputs (a scene file of 16 MiB, 50,000,000 triangles, a 16384² image) that would take
//! seconds or gigabytes, which libFuzzer would report as a timeout or an out-of-memory,
//! though nothing is wrong. So each target caps the input's length, passes a small
//! triangle budget to the parser (which refuses more, as it refuses more than its own
//! limit) and shrinks an accepted scene's image and budgets before rendering it.

use illum::scene::{self, Format, Options, Scene};
use std::path::{Path, PathBuf};

/// The longest input a parsing target reads, in bytes: enough for every shipped scene
/// and small mesh, and short enough that one input parses in milliseconds.
pub const MAX_INPUT: usize = 64 << 10;

/// The longest scene the render target reads, in bytes: each accepted scene is also
/// rendered, twice.
pub const MAX_RENDER_INPUT: usize = 16 << 10;

/// The triangles a parsed scene may have in the parsing targets (the library's limit is
/// 50,000,000): a 4096 × 4096 sphere is legal and would take seconds to build.
pub const MAX_PARSE_TRIANGLES: u64 = 50_000;

/// The triangles a scene may have in the render target, whose every light may build a
/// shadow map of them.
pub const MAX_RENDER_TRIANGLES: u64 = 5_000;

/// The largest image side the render target renders (the scene's size is clamped).
pub const MAX_SIDE: u32 = 32;

/// The most lights the render target keeps (the rest are dropped): each may have a
/// cube of shadow maps, and every shaded point sums over them all.
pub const MAX_LIGHTS: usize = 8;

/// The largest shadow map side the render target builds (the smallest legal is 16).
pub const MAX_MAP_SIZE: u32 = 64;

/// `data` as text if it is short enough for a parsing target and UTF-8 (as the scene
/// reader requires of a file; [`illum::input::read_text`] refuses other bytes before
/// the parser sees them).
pub fn text(data: &[u8], max: usize) -> Option<&str> {
    if data.len() > max {
        return None;
    }
    std::str::from_utf8(data).ok()
}

/// The file a fuzzed scene claims to be, in the repository's `scenes/` folder, so that a
/// shipped scene's `mesh = "../models/…"` (the seeds) loads the shipped model.
pub fn scene_origin(format: Format) -> PathBuf {
    let name = match format {
        Format::Toml => "fuzz.toml",
        Format::Json => "fuzz.json",
    };
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes").join(name)
}

/// The file a fuzzed OBJ or MTL claims to be: in a folder that does not exist, so a
/// relative `mtllib` is an MTL file not found (a warning). An absolute one is read from
/// disk as the CLI would (regular files only, within the MTL size limit).
pub fn mesh_origin(name: &str) -> PathBuf {
    Path::new("/nonexistent-illum-fuzz").join(name)
}

/// Parses scene `text` as `format` within the triangle budget `max_triangles`. A panic
/// is the finding; an error is a correct answer to bad input.
pub fn parse(text: &str, format: Format, max_triangles: u64) -> Result<Scene, scene::SceneError> {
    let options = Options { max_triangles, meshes: None };
    scene::parse_with(text, &scene_origin(format), format, &options)
}

/// Shrinks an accepted scene to what a render target can afford, every value kept in
/// its legal range: at most [`MAX_SIDE`]² pixels, [`MAX_LIGHTS`] lights with shadow maps
/// of at most [`MAX_MAP_SIZE`]², and the ray tracer's samples, depth and frosted
/// directions each at most 2, 4 and 4.
pub fn shrink(scene: &mut Scene) {
    scene.image.width = scene.image.width.min(MAX_SIDE);
    scene.image.height = scene.image.height.min(MAX_SIDE);
    scene.illumination.lights.truncate(MAX_LIGHTS);
    for light in &mut scene.illumination.lights {
        light.shadow.map_size = light.shadow.map_size.min(MAX_MAP_SIZE);
    }
    let trace = &mut scene.trace;
    trace.samples = trace.samples.min(2);
    trace.max_depth = trace.max_depth.min(4);
    trace.frosted_samples = trace.frosted_samples.min(4);
}

/// Renders `scene` with the rasterizer and with the ray tracer, each through the display
/// stage. A scene the parser accepted must render: an error here is a finding too (the
/// parser's checks and the renderers' disagree), so it panics with the error.
pub fn render_both(scene: &Scene) {
    let (w, h) = (scene.image.width, scene.image.height);
    let request = illum::shade::Request::default();
    let frame = illum::shade::render(scene, &request)
        .unwrap_or_else(|e| panic!("an accepted scene does not rasterize: {e}"));
    illum::display::apply(&scene.display, w, h, &frame.pixels())
        .unwrap_or_else(|e| panic!("the display stage refuses a rasterized frame: {e}"));
    let traced = illum::trace::render(scene, false)
        .unwrap_or_else(|e| panic!("an accepted scene does not ray trace: {e}"));
    illum::display::apply(&scene.display, w, h, &traced)
        .unwrap_or_else(|e| panic!("the display stage refuses a traced image: {e}"));
}
