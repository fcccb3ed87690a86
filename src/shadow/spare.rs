//! The large buffers of shadow maps no longer used, kept for the next maps.
//!
//! The explorer rebuilds a light's maps whenever the light or a caster moves, and
//! `illum bench` every frame: each build drew its faces in a fresh frame and copied them
//! into fresh depth arrays (4 MiB a face at 1024²). Fresh memory of that size comes from
//! the system, every page faulted in and zeroed by the kernel: measured on the default
//! scene's seven faces, half the time of building its maps (51 → 27 ms a frame when the
//! memory was reused). So a map's depth arrays, when it is dropped, and the frames its faces
//! were drawn in (one a size), when a build ends or moves to another size, are kept here
//! (at most [`KEEP_BYTES`] and [`KEEP_FRAME_TEXELS`]) and the next build takes them. What
//! is kept is memory the last maps had in use; a build with maps of two sizes holds the
//! frame of the other size while it draws, rather than freeing it.

use crate::raster::Frame;
use std::sync::Mutex;

/// The most bytes of depth arrays kept, and the largest frame (in texels) kept.
pub const KEEP_BYTES: usize = 64 << 20;
/// The most texels of frames kept for the next build, over all their sizes: two frames of
/// 2048² (16 MiB of depth each), or one and smaller ones. One frame a size: a scene whose
/// lights have maps of two sizes (`scenes/shadows.toml`: a spot's 2048², a cube's 1024²)
/// drew each build's faces in both, and with one frame kept it allocated the other
/// afresh every build, its depths faulted in page by page (11,000 faults a frame).
pub const KEEP_FRAME_TEXELS: usize = 2 * 2048 * 2048;

struct Spare {
    depths: Vec<Vec<f32>>,
    frames: Vec<Frame>,
}

static SPARE: Mutex<Spare> = Mutex::new(Spare { depths: Vec::new(), frames: Vec::new() });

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

/// The kept frame of `size × size`, if any.
pub fn frame(size: u32) -> Option<Frame> {
    let mut s = spare();
    let i = s.frames.iter().position(|f| f.width == size && f.height == size)?;
    Some(s.frames.swap_remove(i))
}

/// Keeps `frame` for [`frame`], in place of a kept frame of its size; the frames kept
/// longest go first while the kept frames hold more than [`KEEP_FRAME_TEXELS`].
pub fn give_frame(frame: Frame) {
    let texels = |f: &Frame| f.width as usize * f.height as usize;
    let mut s = spare();
    s.frames.retain(|f| f.width != frame.width || f.height != frame.height);
    s.frames.push(frame);
    while s.frames.iter().map(texels).sum::<usize>() > KEEP_FRAME_TEXELS {
        s.frames.remove(0);
    }
}
