//! Halftone patterns: each pixel becomes an n × n cell of device pixels, so a bilevel
//! device shows n² + 1 intensity levels, and a device with m levels per pixel
//! n²(m − 1) + 1 (Hearn & Baker's "halftone approximations"). **The output image is n
//! times larger each way.**
//!
//! A cell at level s (0 ≤ s ≤ n²(m − 1)) raises every pixel to ⌊s/n²⌋ and the pixels
//! of rank < s mod n² one level more. The rank matrix is fixed, so the patterns are
//! cumulative: a pixel on at one level stays on at every higher level.
//!
//! The order follows the textbook's rules: the dot grows from the centre outwards (like
//! the growing dots of a printed halftone), and the patterns avoid lines, since a full
//! row of a cell, repeated across a flat region, shows as a line. For a general n:
//! 1. the cells of one wrapped diagonal, {(a, b) : (a + b) mod n = c}, come last, with c
//!    chosen to keep that diagonal as far from the centre as possible. It holds one cell
//!    of every row and every column, so no row or column is entirely on before level
//!    n² − n + 1 — the most any order can do, since n − 1 dark pixels cannot cover n rows;
//! 2. within each group, nearer the centre first, ties broken by angle, so equal rings
//!    fill one side at a time rather than symmetrically.
//!
//! Some line is unavoidable at some level: on a repeated 3 × 3 cell, three dark pixels
//! in three different rows and columns always lie on a wrapped diagonal. This order
//! moves those lines onto the diagonal, where the eye is least sensitive to them (the
//! reason print screens are set at 45°); they show as fine diagonal hatching at levels
//! n² − n to n² − 1. At low levels the dark gaps between the growing dots are, as in
//! any clustered-dot halftone, rows and columns of dark pixels.
//!
//! For n = 2 this gives exactly the book's matrix D2 = [3 1; 0 2]. For n = 3 the book's
//! D3 = [7 2 6; 4 0 1; 3 8 5] fills its middle row at level 5 (ranks 0, 1 and 4); this
//! order, [8 1 5; 2 0 7; 3 6 4], keeps every row and column open up to level 6.

use super::device::{Brackets, Device};
use super::DisplayError;
use rayon::prelude::*;

/// The order in which the pixels of an n × n halftone cell turn on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HalftonePattern {
    n: usize,
    /// rank[a · n + b] ∈ 0..n²: row a, column b.
    rank: Vec<u16>,
}

impl HalftonePattern {
    /// The pattern of size `n` (1 to 16).
    pub fn new(n: u32) -> Result<Self, DisplayError> {
        if !(1..=16).contains(&n) {
            return Err(DisplayError::PatternSize { n });
        }
        let n = n as usize;
        let c = farthest_diagonal(n);
        let mut cells: Vec<(usize, usize)> = (0..n * n).map(|i| (i / n, i % n)).collect();
        let key = |&(a, b): &(usize, usize)| ((a + b) % n == c, dist2(n, a, b), angle(n, a, b));
        cells.sort_by(|p, q| {
            let (p, q) = (key(p), key(q));
            p.0.cmp(&q.0).then(p.1.cmp(&q.1)).then(p.2.total_cmp(&q.2))
        });
        let mut rank = vec![0; n * n];
        for (r, &(a, b)) in cells.iter().enumerate() {
            rank[a * n + b] = r as u16;
        }
        Ok(HalftonePattern { n, rank })
    }

    /// The cell size n.
    pub fn size(&self) -> u32 {
        self.n as u32
    }

    /// The rank of the pixel in row `a`, column `b`: it turns on at level rank + 1.
    pub fn rank(&self, a: u32, b: u32) -> u32 {
        self.rank[a as usize * self.n + b as usize] as u32
    }

    /// The number of cell levels with m-level pixels, n²(m − 1) + 1.
    pub fn level_count(&self, m: u32) -> u32 {
        (self.n * self.n) as u32 * (m - 1) + 1
    }

    /// The pixel levels (row-major, n × n) of cell level `s` (0 ≤ s < level_count).
    pub fn cell(&self, s: u32) -> Vec<u8> {
        let nn = (self.n * self.n) as u32;
        let (base, extra) = (s / nn, s % nn);
        self.rank.iter().map(|&r| (base + (u32::from(r) < extra) as u32) as u8).collect()
    }
}

/// The c whose wrapped diagonal (a + b) mod n = c stays farthest from the centre
/// (largest smallest distance; the first such c).
fn farthest_diagonal(n: usize) -> usize {
    let nearest = |c: usize| (0..n).map(|a| dist2(n, a, (c + n - a) % n)).min().unwrap_or(0);
    (0..n).rev().max_by_key(|&c| nearest(c)).unwrap_or(0)
}

/// Squared distance from the cell centre, in half-pixel units (exact integers).
fn dist2(n: usize, a: usize, b: usize) -> i64 {
    let (y, x) = (2 * a as i64 - (n as i64 - 1), 2 * b as i64 - (n as i64 - 1));
    y * y + x * x
}

/// Angle about the centre, y up, in (−π, π].
fn angle(n: usize, a: usize, b: usize) -> f64 {
    let (y, x) = ((n as f64 - 1.0) - 2.0 * a as f64, 2.0 * b as f64 - (n as f64 - 1.0));
    y.atan2(x)
}

/// Halftones one channel: `plane` is `width` wide; the result is n·width wide, n times
/// as tall, in device levels. Each pixel's cell level is the one whose mean displayed
/// intensity is nearest the pixel's (the eye averages light over the cell).
pub(crate) fn halftone_plane(
    plane: &[f32],
    width: usize,
    device: &Device,
    pattern: &HalftonePattern,
) -> Vec<u8> {
    let n = pattern.n;
    let (out_width, nn) = (width * n, (n * n) as f32);
    let mut out = vec![0u8; plane.len() * n * n];
    if width == 0 {
        return out;
    }
    let brackets = Brackets::new(device);
    out.par_chunks_mut(out_width * n).zip(plane.par_chunks(width)).for_each(|(block, row)| {
        for (x, &i) in row.iter().enumerate() {
            let (j, f) = brackets.of(i);
            let extra = (f * nn).round() as u16;
            for (a, ranks) in pattern.rank.chunks_exact(n).enumerate() {
                let cell_row = &mut block[a * out_width + x * n..][..n];
                cell_row.iter_mut().zip(ranks).for_each(|(o, &r)| *o = j + (r < extra) as u8);
            }
        }
    });
    out
}
