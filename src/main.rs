//! The `illum` command line: render scenes, compare the shading methods, benchmark.

// The unsafe blocks are the FFI calls of `restore_sigpipe`, `signals` and `huge_pages` (the
// allocator), allowed there alone.
#![deny(unsafe_code)]

mod cli;

use clap::{Parser, Subcommand};

/// The system allocator, large blocks on huge pages ([`cli::huge_pages`]).
#[global_allocator]
static ALLOCATOR: cli::huge_pages::Allocator = cli::huge_pages::Allocator;

/// illum — the classic illumination models and surface-rendering methods.
#[derive(Parser)]
#[command(name = "illum", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (or the embedded default scene) to an image.
    Render(cli::render::RenderArgs),
    /// Render flat | Gouraud | Phong | fast Phong side by side, labelled.
    Compare(cli::compare::CompareArgs),
    /// One image per value of a scene key (`--set KEY=V1,V2,…`) and a labelled contact sheet.
    Sweep(cli::sweep::SweepArgs),
    /// The display stage (levels, halftone, dither, gamma) on a PNG, a ramp or a step wedge.
    Display(cli::display::DisplayCmdArgs),
    /// Print (or plot) the lecture's intensity levels I_k = r^k I_0.
    Levels(cli::levels::LevelsArgs),
    /// Plot the lecture's curves (cos^n_s φ, w(θ), f(d), Warn's spot, levels, a scanline).
    Plot(cli::plot::PlotArgs),
    /// Write every figure of the lecture (plots, diagrams, renders) into a folder.
    Figures(cli::figures::FiguresArgs),
    /// Time every shading method on the benchmark workloads.
    Bench(cli::bench::BenchArgs),
    /// The explorer: every parameter of a scene live in a browser, with a pixel inspector.
    Serve(cli::serve::ServeArgs),
}

fn main() {
    restore_sigpipe();
    cli::signals::watch();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Render(a) => cli::render::run(a),
        Command::Compare(a) => cli::compare::run(a),
        Command::Sweep(a) => cli::sweep::run(a),
        Command::Display(a) => cli::display::run(a),
        Command::Levels(a) => cli::levels::run(a),
        Command::Plot(a) => cli::plot::run(a),
        Command::Figures(a) => cli::figures::run(a),
        Command::Bench(a) => cli::bench::run(a),
        Command::Serve(a) => cli::serve::run(a),
    };
    if let Err(err) = result {
        eprintln!("illum: error: {err:#}");
        std::process::exit(cli::exit_code(&err));
    }
}

/// Output piped into a program that stops reading (`illum bench | head`) ends illum quietly,
/// as it does other Unix tools, instead of panicking on the failed write: Rust ignores
/// SIGPIPE by default; this restores the default action.
fn restore_sigpipe() {
    #[cfg(unix)]
    #[allow(unsafe_code)]
    // SAFETY: an FFI call whose arguments are valid: a signal number and SIG_DFL, the
    // default action rather than a handler (so no code of ours runs in signal context);
    // and it runs first in `main`, before any other thread (rayon's pool) exists that
    // could change dispositions at the same time.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
