//! Where a frame's time goes, for `illum bench --scene`: the wall time of each phase of
//! the pipeline, summed over the frame's draw calls (each phase runs on every thread at
//! once). A few clock reads a draw call, nothing per triangle or pixel. What the phases
//! leave out of a frame is the per-object work before them: clip-space positions, the
//! materials' tables and, for Gouraud, the lighting model at every vertex.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// A phase of drawing a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Clearing the frame: marking its tiles undrawn (their depths are reset as the
    /// first draw reaches each, in [`Phase::Raster`]).
    Clear,
    /// Projecting every vertex once (outcodes, snapped screen positions).
    Project,
    /// Triangle setup (culling, clipping, edge functions, the shader's per-triangle
    /// setup) and binning the triangles into tile rows.
    Setup,
    /// Scan conversion: per pixel the edge and depth tests, the interpolation and the
    /// shading, tile by tile.
    Raster,
    /// The transparent fragments blended in depth order.
    Resolve,
}

/// The phases in the order they are printed.
pub const PHASES: [Phase; 5] =
    [Phase::Clear, Phase::Project, Phase::Setup, Phase::Raster, Phase::Resolve];

static NANOS: [AtomicU64; 5] = [const { AtomicU64::new(0) }; 5];

impl Phase {
    /// Its name, as printed.
    pub fn name(self) -> &'static str {
        ["clear", "project", "setup+bin", "raster", "resolve"][self as usize]
    }
}

/// Adds the time since `start` to `phase`; returns now, the next phase's start.
#[inline]
pub fn record(phase: Phase, start: Instant) -> Instant {
    let now = Instant::now();
    NANOS[phase as usize].fetch_add((now - start).as_nanos() as u64, Ordering::Relaxed);
    now
}

/// The time of each phase (in [`PHASES`] order) since the last call, and back to zero.
pub fn take() -> [Duration; 5] {
    std::array::from_fn(|i| Duration::from_nanos(NANOS[i].swap(0, Ordering::Relaxed)))
}
