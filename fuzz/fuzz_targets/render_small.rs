//! The whole path from scene text to pixels: parse (TOML, or JSON when the first byte
//! is `{`, as a JSON scene starts), shrink the accepted scene to a tiny render, then
//! rasterize and ray trace it through the display stage. Parsing may refuse; an accepted
//! scene must render. Bounds: inputs over `MAX_RENDER_INPUT` bytes are skipped, the
//! triangle budget is `MAX_RENDER_TRIANGLES`, and `shrink` caps the image at 32², the
//! lights at 8, shadow maps at 64² and the ray tracer's samples, depth and frosted
//! directions (see the crate's documentation).
#![no_main]

use illum::scene::Format;
use illum_fuzz::{parse, render_both, shrink, text, MAX_RENDER_INPUT, MAX_RENDER_TRIANGLES};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data, MAX_RENDER_INPUT) else { return };
    let format = match text.trim_start().starts_with('{') {
        true => Format::Json,
        false => Format::Toml,
    };
    if let Ok(mut scene) = parse(text, format, MAX_RENDER_TRIANGLES) {
        shrink(&mut scene);
        render_both(&scene);
    }
});
