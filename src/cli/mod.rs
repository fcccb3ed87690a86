//! The subcommands of the `illum` binary: the command-line layer, above the library.

pub mod bench;
pub mod bench_scene;
pub mod compare;
pub mod display;
pub mod figures;
pub mod huge_pages;
pub mod levels;
pub mod memory;
pub mod plot;
pub mod render;
pub mod serve;
pub mod signals;
pub mod sweep;

use std::fmt;

/// An error in what the user gave (exit code 2), as opposed to an internal failure (1).
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// The process exit code for an error: 2 for bad input (a flag, a scene, a mesh), 1
/// otherwise — an I/O error while writing the output (a full disk) is not bad input.
pub fn exit_code(err: &anyhow::Error) -> i32 {
    let bad = err.chain().any(|e| {
        e.is::<BadInput>()
            || e.is::<illum::scene::SceneError>()
            || e.is::<illum::scene::InvalidScene>()
            || e.is::<illum::display::DisplayError>()
            || e.is::<illum::mesh::MeshError>()
    });
    if bad {
        2
    } else {
        1
    }
}

/// Parses `WxH` (e.g. `1920x1080`).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("expected WxH, got {s:?}"))?;
    let parse = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("expected WxH, got {s:?}"));
    let (w, h) = (parse(w)?, parse(h)?);
    illum::scene::check_size(w, h)?;
    Ok((w, h))
}
