//! The large buffers of shadow maps no longer used, kept for the next maps.
//!
//! The explorer rebuilds a light's maps whenever the light or a caster moves, and
//! `illum bench` every frame: each build drew its faces in a fresh frame and copied them
//! into fresh depth arrays (4 MiB a face at 1024²). Fresh memory of that size comes from
//! the system, every page faulted in and zeroed by the kernel: measured on the default
//! scene's seven faces, half the time of building its maps (51 → 27 ms a frame when the
//! memory was reused). So a map's depth arrays, when it is dropped, and the frame its faces
//! were drawn in, when a build ends, are kept here (at most [`KEEP_BYTES`]) and the next
//! build takes them. What is kept is memory the last maps had in use, so the peak stays
//! what it was.

use crate::raster::Frame;
use std::sync::Mutex;

/// The most bytes of depth arrays kept, and the largest frame (in texels) kept.
pub const KEEP_BYTES: usize = 64 << 20;
/// The largest frame kept for the next build: 2048² texels (16 MiB of depth).
pub const KEEP_FRAME_TEXELS: usize = 2048 * 2048;

struct Spare {
    depths: Vec<Vec<f32>>,
    frame: Option<Frame>,
}

static SPARE: Mutex<Spare> = Mutex::new(Spare { depths: Vec::new(), frame: None });

fn spare() -> std::sync::MutexGuard<'static, Spare> {
    // A panic elsewhere while holding the lock leaves buffers that are still valid.
    SPARE.lock().unwrap_or_else(|e| e.into_inner())
}

/// An array of `n` depths holding anything (a kept one of that size, with the old map's
/// depths, or else zeros), for a caller that writes every entry: a kept one is not
/// written twice.
pub fn depths(n: usize) -> Vec<f32> {
    let mut s = spare();
    match s.depths.iter().position(|d| d.len() == n) {
        Some(i) => s.depths.swap_remove(i),
        None => vec![0.0; n],
    }
}

/// Keeps `depths` for [`depths`], unless that would keep more than [`KEEP_BYTES`].
pub fn give_depths(depths: Vec<f32>) {
    let mut s = spare();
    let kept: usize = s.depths.iter().map(|d| d.capacity() * 4).sum();
    if depths.capacity() > 0 && kept + depths.capacity() * 4 <= KEEP_BYTES {
        s.depths.push(depths);
    }
}

/// The kept frame, if it is `size × size`.
pub fn frame(size: u32) -> Option<Frame> {
    let mut s = spare();
    s.frame.take_if(|f| f.width == size && f.height == size)
}

/// Keeps `frame` for [`frame`] (replacing any other), unless it is over
/// [`KEEP_FRAME_TEXELS`].
pub fn give_frame(frame: Frame) {
    if (frame.width as usize) * (frame.height as usize) <= KEEP_FRAME_TEXELS {
        spare().frame = Some(frame);
    }
}
