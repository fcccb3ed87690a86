//! The scene parser on TOML text: any input is parsed into a scene or refused with an
//! error, never a panic. Bounds: inputs over `MAX_INPUT` bytes are skipped and the
//! triangle budget is `MAX_PARSE_TRIANGLES` (see the crate's documentation).
#![no_main]

use illum::scene::Format;
use illum_fuzz::{parse, text, MAX_INPUT, MAX_PARSE_TRIANGLES};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Some(text) = text(data, MAX_INPUT) {
        let _ = parse(text, Format::Toml, MAX_PARSE_TRIANGLES);
    }
});
