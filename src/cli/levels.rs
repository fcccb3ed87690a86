//! `illum levels --i0 0.01 -n 255 [--plot FILE]`: prints the lecture's intensity ladder
//! I_k = r^k I_0, r = (1/I_0)^(1/n), as a table of k, I_k and I_k / I_(k−1), and can
//! plot it.

use super::BadInput;
use illum::display::levels::{levels_ladder, write_ladder};
use illum::display::DisplayError;
use std::io::{self, Write};
use std::path::PathBuf;

/// Arguments of `illum levels`.
#[derive(clap::Args, Clone, Debug)]
pub struct LevelsArgs {
    /// I_0, the display's black level, in (0, 1) (monitors: 0.005 to 0.025).
    #[arg(long, value_name = "I0", default_value_t = 0.01)]
    pub i0: f64,
    /// n: the ladder has n + 1 levels, I_0 to I_n = 1.
    #[arg(short = 'n', value_name = "N", default_value_t = 255)]
    pub n: u32,
    /// Also plot the ladder (linear and log axes) to FILE, .png or .svg.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// Prints the ladder to standard output (and plots it with `--plot`).
pub fn run(args: &LevelsArgs) -> anyhow::Result<()> {
    let i0 = args.i0 as f32;
    let max = illum::plot::levels::MAX_N;
    if args.n > max {
        return Err(BadInput(format!("-n {}: must be in 1..={max}", args.n)).into());
    }
    levels_ladder(i0, args.n).map_err(|e| BadInput(flag_message(&e)))?;
    if let Some(path) = &args.plot {
        illum::plot::Format::from_path(path).map_err(|e| BadInput(e.to_string()))?;
    }
    let mut out = io::stdout().lock();
    match write_ladder(&mut out, i0, args.n).and_then(|()| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => return Err(e.into()),
        _ => {}
    }
    if let Some(path) = &args.plot {
        let figure = illum::plot::levels::levels_figure(args.i0 as f32, args.n)?;
        illum::plot::render(&figure, path, illum::plot::DEFAULT_SIZE)?;
    }
    Ok(())
}

/// The error in terms of the command's flags rather than the `[display]` keys.
fn flag_message(e: &DisplayError) -> String {
    match e {
        DisplayError::BlackLevel { value } => {
            format!("--i0 {value}: the black level I_0 must lie strictly between 0 and 1")
        }
        DisplayError::TooFewLevels { n } => {
            format!("-n {n}: need n >= 1 (the ladder has n + 1 levels)")
        }
        other => other.to_string(),
    }
}
