//! **illum** — the classic illumination models and surface-rendering methods of computer
//! graphics (after Hearn & Baker), implemented completely and fast.
//!
//! # Layers
//!
//! Dependencies flow one way: the scene feeds the models, the models the renderers, the
//! renderers the display stage and the output. Each module uses only modules of lower
//! layers (`tests/integration/layering.rs` reads this table and fails on an import
//! against it); the command line (`src/main.rs`, `src/cli/`) is the binary, above them all.
//!
//! | layer | modules | what |
//! |---|---|---|
//! | 0 | [`range`], [`simd`], [`input`] | documented ranges of settings; SIMD lanes; bounded reads of input files |
//! | 1 | [`lighting`] | the illumination models, one file per term |
//! | 2 | [`spectral`], [`mesh`], [`output`], [`raster`] | spectra; meshes; image files; the rasterizer |
//! | 3 | [`display`] | gamma, levels, halftone, dither |
//! | 4 | [`scene`], [`plot`] | scenes as loaded and validated; the lecture's curves |
//! | 5 | [`shadow`], [`trace`] | shadow maps; the ray tracer |
//! | 6 | [`shade`] | the surface-rendering methods on the rasterizer |
//! | 7 | [`bench`](mod@bench), [`memory`] | benchmark workloads; a render's memory, estimated before it starts |
//! | 7 | [`figures`] | every figure of the lecture: plots, diagrams, renders |
//! | 8 | [`serve`] | the explorer: the HTTP server of `illum serve` |
//!
//! # Features
//!
//! All on by default. Without them (`default-features = false`) the library renders,
//! ray traces and displays with 43 crates rather than 99, as the fuzz targets build it.
//!
//! | feature | what | crates |
//! |---|---|---|
//! | `cli` | the settings' command-line parsing ([`display::DisplayArgs`], clap's `ValueEnum`); the ray tracer's progress bar | clap, indicatif |
//! | `plot` | [`plot`], [`figures`] | plotters |
//! | `serve` | [`serve`] | axum, tokio |

// The only unsafe code is the x86 SIMD intrinsics, in `simd` (allowed there alone).
#![deny(unsafe_code)]

pub mod bench;
pub mod display;
#[cfg(feature = "plot")]
pub mod figures;
pub mod input;
pub mod lighting;
pub mod memory;
pub mod mesh;
pub mod output;
#[cfg(feature = "plot")]
pub mod plot;
pub mod range;
pub mod raster;
pub mod scene;
#[cfg(feature = "serve")]
pub mod serve;
pub mod shade;
pub mod shadow;
#[allow(unsafe_code)]
pub mod simd;
pub mod spectral;
pub mod trace;
