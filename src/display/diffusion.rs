//! Error diffusion: each pixel takes the device level nearest its intensity and passes
//! the error e = u − D(j) on to unvisited neighbours with a kernel's weights, so the
//! light lost at one pixel is made up by the next ones and the total is conserved.
//!
//! The kernels (`*` the current pixel, weights over the divisor):
//!
//! | Floyd–Steinberg (/16) | Jarvis–Judice–Ninke (/48) | Stucki (/42) |
//! |---|---|---|
//! | `· * 7` | `· · * 7 5` | `· · * 8 4` |
//! | `3 5 1` | `3 5 7 5 3` | `2 4 8 4 2` |
//! |         | `1 3 5 3 1` | `1 2 4 2 1` |
//!
//! Serpentine scanning runs odd rows right to left with the kernel mirrored, which
//! breaks up the diagonal "worms" of a raster scan.

use super::device::Device;

/// An error-diffusion kernel: taps (dx, dy, weight) with weights summing to the divisor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kernel {
    /// The kernel's name.
    pub name: &'static str,
    /// (dx, dy, weight): dx to the right in scan direction, dy down, dy = 0 ⇒ dx > 0.
    pub taps: &'static [(i8, i8, u8)],
    /// The sum of the weights.
    pub divisor: u8,
}

impl Kernel {
    /// Floyd and Steinberg (1976).
    pub const FLOYD_STEINBERG: Kernel = Kernel {
        name: "Floyd–Steinberg",
        taps: &[(1, 0, 7), (-1, 1, 3), (0, 1, 5), (1, 1, 1)],
        divisor: 16,
    };
    /// Jarvis, Judice and Ninke (1976).
    #[rustfmt::skip]
    pub const JARVIS_JUDICE_NINKE: Kernel = Kernel {
        name: "Jarvis–Judice–Ninke",
        taps: &[
            (1, 0, 7), (2, 0, 5),
            (-2, 1, 3), (-1, 1, 5), (0, 1, 7), (1, 1, 5), (2, 1, 3),
            (-2, 2, 1), (-1, 2, 3), (0, 2, 5), (1, 2, 3), (2, 2, 1),
        ],
        divisor: 48,
    };
    /// Stucki (1981).
    #[rustfmt::skip]
    pub const STUCKI: Kernel = Kernel {
        name: "Stucki",
        taps: &[
            (1, 0, 8), (2, 0, 4),
            (-2, 1, 2), (-1, 1, 4), (0, 1, 8), (1, 1, 4), (2, 1, 2),
            (-2, 2, 1), (-1, 2, 2), (0, 2, 4), (1, 2, 2), (2, 2, 1),
        ],
        divisor: 42,
    };
}

/// The result of diffusing one channel.
#[derive(Clone, Debug, PartialEq)]
pub struct Diffused {
    /// The device level of each pixel, row-major.
    pub levels: Vec<u8>,
    /// The error pushed past the image's edges (left, right and bottom), which no pixel
    /// can take up. Σ D(levels) + lost = Σ clamp(I) up to float rounding.
    pub lost: f64,
}

/// Diffuses one channel `width` wide onto `device`. The input is first clamped to what
/// the device can show, [D(0), D(L − 1)] (NaN counts as 0), so every error is at most
/// about a level step; the errors are carried in f64.
pub fn diffuse(
    plane: &[f32],
    width: usize,
    device: &Device,
    kernel: &Kernel,
    serpentine: bool,
) -> Diffused {
    const PAD: usize = 2; // the widest kernel reaches two pixels either side
    let stride = width + 2 * PAD;
    let taps: Vec<(isize, usize, f64)> = kernel
        .taps
        .iter()
        .map(|&(dx, dy, w)| (dx as isize, dy as usize, w as f64 / kernel.divisor as f64))
        .collect();
    // Three rows of pending error: this row and the two below, reused in turn.
    let mut rows = [vec![0f64; stride], vec![0f64; stride], vec![0f64; stride]];
    let mut levels = vec![0u8; plane.len()];
    let mut lost = 0.0;
    for (y, line) in plane.chunks(width.max(1)).enumerate() {
        let reverse = serpentine && y % 2 == 1;
        for step in 0..width {
            let x = if reverse { width - 1 - step } else { step };
            let u = rows[y % 3][PAD + x] + device.clamp(line[x]) as f64;
            let j = device.nearest_shown(u);
            levels[y * width + x] = j;
            let e = u - device.shown(j) as f64;
            for &(dx, dy, w) in &taps {
                let dx = if reverse { -dx } else { dx };
                rows[(y + dy) % 3][(PAD + x).wrapping_add_signed(dx)] += e * w;
            }
        }
        let done = &mut rows[y % 3];
        lost += done[..PAD].iter().chain(&done[PAD + width..]).sum::<f64>();
        done.fill(0.0);
    }
    let height = plane.len() / width.max(1);
    lost += rows[height % 3].iter().chain(&rows[(height + 1) % 3]).sum::<f64>();
    Diffused { levels, lost }
}
