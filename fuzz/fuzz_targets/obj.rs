//! The OBJ reader (`illum::mesh::obj::parse_within`, what `load_within` calls once the
//! file is read) on any bytes, with each normal mode and welding: parts or an error,
//! never a panic. Bounds: inputs over `MAX_INPUT` bytes are skipped and the triangle
//! budget is `MAX_PARSE_TRIANGLES`, as for a scene (the reader refuses more before it
//! builds a mesh).
#![no_main]

use illum::mesh::obj::{parse_within, ObjOptions};
use illum::mesh::NormalMode;
use illum_fuzz::{mesh_origin, MAX_INPUT, MAX_PARSE_TRIANGLES};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > MAX_INPUT {
        return;
    }
    // The length picks the options, so the seeds stay plain OBJ files and a mutation
    // (which changes the length) meets another mode.
    let choice = data.len();
    let normals = match choice % 3 {
        0 => NormalMode::Auto,
        1 => NormalMode::Average,
        _ => NormalMode::AreaWeighted,
    };
    let options = ObjOptions { normals, weld: choice.is_multiple_of(2) };
    let _ = parse_within(&mesh_origin("fuzz.obj"), data, &options, MAX_PARSE_TRIANGLES);
});
