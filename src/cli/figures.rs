//! `illum figures [-o DIR]`: every figure of the lecture, with an index, into a folder.

use super::BadInput;
use illum::figures::{self, Options};
use std::path::PathBuf;

/// Options of `illum figures`.
#[derive(clap::Args, Debug, Clone)]
pub struct FiguresArgs {
    /// The folder to write into (made if missing).
    #[arg(short, long, default_value = "docs/figures")]
    pub output: PathBuf,
    /// A factor on every figure's size, 0.25 to 1 (smaller is faster, for a quick look).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f32,
}

/// Writes the figures.
pub fn run(args: &FiguresArgs) -> anyhow::Result<()> {
    if !(0.25..=1.0).contains(&args.scale) {
        return Err(BadInput(format!("--scale {}: must be within 0.25 to 1", args.scale)).into());
    }
    let dir = &args.output;
    if dir.exists() && !dir.is_dir() {
        return Err(BadInput(format!("-o {}: not a directory", dir.display())).into());
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("-o {}: cannot make the folder: {e}", dir.display()))?;
    let written = figures::write_all(dir, Options { scale: args.scale })?;
    eprintln!("wrote {} files into {}", written.len(), dir.display());
    Ok(())
}
