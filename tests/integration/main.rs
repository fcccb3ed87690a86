//! The integration tests: one test binary with a module per area, so the library is
//! linked once rather than once per file. Run one area with a filter, e.g.
//! `cargo test --test integration shading::`.

mod analytic;
mod area_light;
mod cli;
mod cli_plot;
mod cli_sweep;
mod common;
mod display;
mod display_units;
mod environment;
mod fast_surface;
mod figures;
mod fresnel_highlight;
mod gallery_scenes;
mod golden;
mod hostile;
mod inspect;
mod jet;
mod layering;
mod light_region;
mod lighting;
mod memory;
mod mesh;
mod methods;
mod plot;
mod png_output;
mod raster;
mod scene;
mod scene_file;
mod scene_keys;
mod scene_locate;
mod scene_set;
mod scene_spectral;
mod serve;
mod shading;
mod shadow;
mod shadow_lookup;
mod shadow_verdict;
mod simd;
mod span;
mod spectral;
mod trace;
mod trace_adc;
mod transparency;
mod wide;
