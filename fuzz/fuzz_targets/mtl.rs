//! The MTL reader (`illum::mesh::mtl::parse_with_warnings`, what the OBJ reader calls on
//! each MTL file's text) on any bytes, decoded as the OBJ reader decodes them (lossily):
//! materials or an error, never a panic. Bound: inputs over `MAX_INPUT` bytes are skipped.
#![no_main]

use illum::mesh::mtl::parse_with_warnings;
use illum_fuzz::{mesh_origin, MAX_INPUT};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() <= MAX_INPUT {
        let text = String::from_utf8_lossy(data);
        let _ = parse_with_warnings(&mesh_origin("fuzz.mtl"), &text);
    }
});
