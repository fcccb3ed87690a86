//! The SIMD backends' checks on their own: the lanes' operations (`simd`), the wide paths
//! against the scalar path (`wide`, `shading`, `shadow_lookup`), the rasterizer's fast
//! paths, whose groups are a backend's lanes, against its reference (`raster`, `span`),
//! the ray tracer's triangle test a leaf at a time and its packets of rays against the
//! scalar one (`triangle_lanes`, `packet`)
//! and the golden images (`golden`), the same modules the integration binary runs. They
//! are a separate, small test binary so that `.ci/run` can build them for each backend's
//! feature without the whole integration binary, and without the library's default
//! features, which they do not need
//! (`cargo test --no-default-features --features simd-sse2 --test backends`); `cargo test`
//! leaves it out (`test = false` in Cargo.toml), since the integration binary already runs
//! these modules on the default backend.

// Helpers of tests/integration/common that only other modules use.
#![allow(dead_code)]

#[path = "integration/common/mod.rs"]
mod common;
#[path = "integration/golden.rs"]
mod golden;
#[path = "integration/packet.rs"]
mod packet;
#[path = "integration/raster.rs"]
mod raster;
#[path = "integration/shading.rs"]
mod shading;
#[path = "integration/shadow_lookup.rs"]
mod shadow_lookup;
#[path = "integration/simd.rs"]
mod simd;
#[path = "integration/span.rs"]
mod span;
#[path = "integration/triangle_lanes.rs"]
mod triangle_lanes;
#[path = "integration/wide.rs"]
mod wide;
