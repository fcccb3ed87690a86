//! The program's allocator: the system's, with every large block advised to use
//! transparent huge pages (`madvise(MADV_HUGEPAGE)`, Linux).
//!
//! A fresh page costs a fault when first written: about 4.4 µs for each 4 KiB page on
//! this kind of machine, so the 32 MB of a million-triangle BVH build's records cost
//! 36 ms in faults before any work, and every large frame, map or image its share. Where
//! the kernel offers huge pages only on request (`/sys/kernel/mm/transparent_hugepage/
//! enabled` = `madvise`, the Debian default), one fault maps 2 MiB instead. Only the
//! 2 MiB-aligned part of a block of at least [`LARGE`] bytes is advised: small blocks
//! keep ordinary pages, and a block is never given memory beyond its own pages. Elsewhere
//! (other systems, or huge pages off) the advice is ignored and nothing changes.

use std::alloc::{GlobalAlloc, Layout, System};

/// Blocks of at least this many bytes are advised.
pub const LARGE: usize = 4 << 20;

/// The huge-page size the advice is aligned to.
const HUGE: usize = 2 << 20;

/// [`System`], advising large blocks.
pub struct Allocator;

// SAFETY: every method forwards to `System` with the caller's arguments and returns its
// result unchanged; `advise` only gives the kernel a hint about pages inside the block
// just allocated, which does not change their contents or validity.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded (see above).
        let p = unsafe { System.alloc(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded.
        let p = unsafe { System.alloc_zeroed(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        // SAFETY: forwarded.
        unsafe { System.dealloc(p, layout) }
    }

    unsafe fn realloc(&self, p: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        // SAFETY: forwarded.
        let q = unsafe { System.realloc(p, layout, size) };
        advise(q, size);
        q
    }
}

/// Advises the 2 MiB-aligned pages inside `[p, p + size)`, for a large block.
#[cfg(target_os = "linux")]
fn advise(p: *mut u8, size: usize) {
    if p.is_null() || size < LARGE {
        return;
    }
    let start = (p as usize).next_multiple_of(HUGE);
    let end = (p as usize + size) / HUGE * HUGE;
    if end > start {
        // SAFETY: the range lies inside the block `System` just returned (aligned inward),
        // and MADV_HUGEPAGE changes no memory contents; its result is only advice, so a
        // failure is ignored.
        #[allow(unsafe_code)]
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

/// Elsewhere: no advice.
#[cfg(not(target_os = "linux"))]
fn advise(_: *mut u8, _: usize) {}
