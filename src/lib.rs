//! **illum** — the classic illumination models and surface-rendering methods of computer
//! graphics (after Hearn & Baker), implemented completely and fast.
//!
//! Dependencies flow one way: [`scene`] → [`lighting`] (models) → [`raster`], [`shade`],
//! [`shadow`], [`trace`] (renderers) → [`display`] → [`output`].

// The only unsafe code is the x86 SIMD intrinsics, in `simd` (allowed there alone).
#![deny(unsafe_code)]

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
#[allow(unsafe_code)]
pub mod simd;
pub mod spectral;
pub mod trace;
