//! The lecture's polygon rendering methods, each a shader for the rasterizer, with
//! shadows from the frame's shadow maps ([`crate::shadow`]) and transparency blended by
//! the rasterizer's A-buffer ([`mod@render`]).
//!
//! Where each method tests shadows: flat at the polygon's centroid (one visibility per
//! polygon, as its one intensity); Gouraud per pixel on the intensities interpolated from
//! the vertices, light by light ([`gouraud_shadowed`] says why); Phong and fast Phong per
//! pixel ([`shadowing`]).
//!
//! Mirrors (`k_r > 0`) add what they reflect from an environment map rendered at their
//! centre ([`environment`]).

pub mod environment;
pub mod fast_phong;
pub mod flat;
pub mod gouraud;
pub mod gouraud_shadowed;
pub mod inspect;
pub mod jet;
pub mod light_region;
pub mod phong;
pub mod polygon_scan;
pub mod render;
pub mod shadowing;
pub mod view;

pub use render::{
    render, render_into, EnvironmentStats, FastPhongPath, ObjectStats, PixelPath, RenderStats,
    Request,
};
pub use view::ObjectView;
