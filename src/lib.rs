//! **illum** — the classic illumination models and surface-rendering methods of computer
//! graphics (after Hearn & Baker), implemented completely and fast.
//!
//! Dependencies flow one way: [`scene`] → [`lighting`] (models) → [`raster`], [`shade`],
//! [`shadow`], [`trace`] (renderers) → [`display`] → [`output`].

pub mod cli;
pub mod display;
pub mod lighting;
pub mod mesh;
pub mod output;
pub mod plot;
pub mod raster;
pub mod scene;
pub mod shade;
pub mod shadow;
pub mod simd;
pub mod spectral;
pub mod trace;
