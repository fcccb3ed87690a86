//! Ordered dither with Bayer matrices: each device pixel compares the pixel's position
//! between two levels with a threshold from a matrix tiled over the image, so a flat
//! region becomes a fixed, finely dispersed pattern at the image's own resolution.
//!
//! Bayer matrices of size 2^k by the standard recursion, M_1 = \[0\] and
//!
//! M_2N = [ 4 M_N      4 M_N + 2 ]
//!        [ 4 M_N + 3  4 M_N + 1 ],
//!
//! give M_2 = [0 2; 3 1] and thresholds t = (M + ½)/N², evenly spread in (0, 1).

use super::device::{Brackets, Device};
use super::DisplayError;
use rayon::prelude::*;

/// The Bayer index matrix of size `size` = 2^k (k ≤ 6), row-major, a permutation of
/// 0..size².
pub fn bayer(size: u32) -> Result<Vec<u32>, DisplayError> {
    if !size.is_power_of_two() || size > 64 {
        return Err(DisplayError::BayerSize { size });
    }
    let mut m = vec![0u32];
    let mut n = 1usize;
    while n < size as usize {
        let half = n;
        n *= 2;
        m = (0..n * n)
            .map(|i| {
                let (y, x) = (i / n, i % n);
                let offset = [[0, 2], [3, 1]][y / half][x / half];
                4 * m[(y % half) * half + x % half] + offset
            })
            .collect();
    }
    Ok(m)
}

/// An ordered dither: the Bayer thresholds (M + ½)/N², tiled over the image.
#[derive(Clone, Debug, PartialEq)]
pub struct OrderedDither {
    size: usize,
    thresholds: Vec<f32>,
}

impl OrderedDither {
    /// The dither with the Bayer matrix of size `size` = 2^k (1 to 64).
    pub fn new(size: u32) -> Result<Self, DisplayError> {
        let cells = (size * size) as f32;
        let thresholds = bayer(size)?.into_iter().map(|m| (m as f32 + 0.5) / cells).collect();
        Ok(OrderedDither { size: size as usize, thresholds })
    }

    /// The matrix size N.
    pub fn size(&self) -> u32 {
        self.size as u32
    }

    /// The threshold at image position (x, y).
    pub fn threshold(&self, x: usize, y: usize) -> f32 {
        self.row(y)[x % self.size]
    }

    /// The thresholds of the matrix row under image row `y`, which repeats across it.
    pub fn row(&self, y: usize) -> &[f32] {
        &self.thresholds[(y % self.size) * self.size..][..self.size]
    }
}

/// Dithers one channel to device levels: with I between D(j) and D(j + 1) at fraction f
/// of the step, the pixel shows j + 1 where f exceeds the threshold, else j. Over a whole
/// N × N tile of a flat region the share of j + 1 is f rounded to 1/N², so the mean
/// displayed intensity is within (D(j+1) − D(j))/(2N²) of I.
pub(crate) fn ordered_plane(
    plane: &[f32],
    width: usize,
    device: &Device,
    dither: &OrderedDither,
) -> Vec<u8> {
    let mut out = vec![0u8; plane.len()];
    if width == 0 {
        return out;
    }
    let brackets = Brackets::new(device);
    out.par_chunks_mut(width).zip(plane.par_chunks(width)).enumerate().for_each(
        |(y, (out_row, row))| {
            for ((o, &i), &t) in out_row.iter_mut().zip(row).zip(dither.row(y).iter().cycle()) {
                let (j, f) = brackets.of(i);
                *o = j + (f > t) as u8;
            }
        },
    );
    out
}
