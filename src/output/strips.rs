//! PNG encoding on every core, as pigz and mtpng do it: the filtered scanlines are cut
//! into strips of whole rows, each strip is deflated on its own thread at the same level,
//! and the pieces are joined into one zlib stream.
//!
//! Each strip but the last ends with a sync flush (an empty stored block), which leaves
//! the deflate stream byte-aligned and with no final block, so the next strip's blocks
//! follow it directly; the last strip is finished (its last block marked final). One
//! zlib header goes in front and the Adler-32 of all the filtered bytes, combined from
//! the strips' own, behind. A strip starts with an empty history window, so its first
//! matches are found only within itself: at 1920 × 1080 that costs under 1% of the file.
//! Each row's filter is chosen as the png crate's `Filter::Adaptive` chooses it, so the
//! filtered bytes are the ones the single-stream encoder deflates.

use super::{Image8, DEFLATE_LEVEL};
use anyhow::{bail, Result};
use flate2::{Compress, Compression, FlushCompress, Status};
use rayon::prelude::*;
use std::io::Write;

/// The filtered bytes a strip holds at least (whole rows): large enough that a strip's
/// fresh history window costs little, small enough that a full-HD image makes a score
/// of strips for the cores to share.
pub const STRIP_BYTES: usize = 256 << 10;

/// The rows of one strip of `image`: as many as [`STRIP_BYTES`] of filtered rows take.
pub fn strip_rows(image: &Image8) -> usize {
    STRIP_BYTES.div_ceil(filtered_row_len(image))
}

/// A filtered row's length: the filter byte and `width × channels` bytes.
fn filtered_row_len(image: &Image8) -> usize {
    1 + image.width as usize * image.channels as usize
}

/// Encodes `image` as PNG into `w`, its scanlines deflated in strips of `rows` rows
/// (the last strip may be shorter) in parallel, at [`DEFLATE_LEVEL`].
pub fn write_png_strips(w: &mut dyn Write, image: &Image8, rows: usize) -> Result<()> {
    let stride = image.width as usize * image.channels as usize;
    let expected = stride * image.height as usize;
    if rows == 0 || image.height == 0 || image.data.len() != expected {
        let (width, height, len) = (image.width, image.height, image.data.len());
        bail!("PNG strips of {rows} rows of a {width}×{height} image of {len} bytes ({expected} expected)");
    }
    let bpp = image.channels as usize;
    let strips: Vec<(usize, usize)> = (0..image.height as usize)
        .step_by(rows)
        .map(|y| (y, rows.min(image.height as usize - y)))
        .collect();
    let last = strips.len() - 1;
    let pieces = strips
        .par_iter()
        .enumerate()
        .map(|(i, &(y, n))| encode_strip(&image.data, stride, bpp, y, n, i == last))
        .collect::<Result<Vec<Piece>>>()?;
    let mut writer = super::png_encoder(w, image).write_header()?;
    for chunk in zlib_stream(pieces).chunks(i32::MAX as usize) {
        writer.write_chunk(png::chunk::IDAT, chunk)?;
    }
    writer.finish()?;
    Ok(())
}

/// One strip's deflated bytes, with the Adler-32 and length of the filtered bytes.
struct Piece {
    deflated: Vec<u8>,
    adler: u32,
    len: usize,
}

/// Filters rows `y .. y + n` of the image `data` (`stride` bytes a row, `bpp` a pixel)
/// and deflates them, ending with a sync flush or, if `last`, finished.
fn encode_strip(
    data: &[u8],
    stride: usize,
    bpp: usize,
    y: usize,
    n: usize,
    last: bool,
) -> Result<Piece> {
    let zeros = vec![0; stride];
    let mut filtered = vec![0; n * (stride + 1)];
    for (r, out) in filtered.chunks_exact_mut(stride + 1).enumerate() {
        let row = &data[(y + r) * stride..][..stride];
        let prior = if y + r == 0 { &zeros[..] } else { &data[(y + r - 1) * stride..][..stride] };
        out[0] = filter_row(bpp, prior, row, &mut out[1..]);
    }
    let adler = simd_adler32::adler32(&filtered.as_slice());
    Ok(Piece { deflated: deflate(&filtered, last)?, adler, len: filtered.len() })
}

/// The zlib stream of the pieces in order: the header, their deflated bytes, and the
/// big-endian Adler-32 of everything they deflated.
fn zlib_stream(pieces: Vec<Piece>) -> Vec<u8> {
    // CMF 0x78: deflate with a 32 KiB window; FLG 0x9C: the default level's FLEVEL (2)
    // and the check bits that make 0x789C a multiple of 31 (RFC 1950).
    let mut stream = vec![0x78, 0x9C];
    stream.reserve(pieces.iter().map(|p| p.deflated.len()).sum::<usize>() + 4);
    let mut adler = 1; // the Adler-32 of no bytes
    for piece in pieces {
        stream.extend_from_slice(&piece.deflated);
        adler = adler32_combine(adler, piece.adler, piece.len);
    }
    stream.extend_from_slice(&adler.to_be_bytes());
    stream
}

/// The Adler-32 of `A ‖ B` from `adler_a` = Adler-32(A), `adler_b` = Adler-32(B) and
/// `len_b` = |B| (zlib's `adler32_combine`). With `s₁ = 1 + Σ dᵢ` and `s₂ = Σₖ s₁(k)`
/// (the running `s₁` after each byte), mod 65521: `s₁(AB) = s₁(A) + s₁(B) − 1` and
/// `s₂(AB) = s₂(A) + s₂(B) + |B| (s₁(A) − 1)`, since each of B's running sums in AB is
/// its own plus `s₁(A) − 1`. The checksum is `s₂ · 2¹⁶ + s₁`.
pub fn adler32_combine(adler_a: u32, adler_b: u32, len_b: usize) -> u32 {
    const M: u64 = 65521;
    let (a1, a2) = (u64::from(adler_a & 0xffff), u64::from(adler_a >> 16));
    let (b1, b2) = (u64::from(adler_b & 0xffff), u64::from(adler_b >> 16));
    let n = len_b as u64 % M;
    let s1 = (a1 + b1 + M - 1) % M;
    let s2 = (a2 + b2 + n * a1 + M - n) % M;
    ((s2 << 16) | s1) as u32
}

/// `data` as raw deflate blocks at [`DEFLATE_LEVEL`], ended by a sync flush (byte-aligned,
/// no final block) or, if `last`, finished.
fn deflate(data: &[u8], last: bool) -> Result<Vec<u8>> {
    let flush = if last { FlushCompress::Finish } else { FlushCompress::Sync };
    let mut z = Compress::new(Compression::new(u32::from(DEFLATE_LEVEL)), false);
    let mut out = Vec::with_capacity(data.len() / 4 + 1024);
    loop {
        let status = z.compress_vec(&data[z.total_in() as usize..], &mut out, flush)?;
        // A flush is complete once all the input is in and the output was not filled:
        // a full buffer may hold back the rest of it.
        let flushed = z.total_in() as usize == data.len() && out.len() < out.capacity();
        if status == Status::StreamEnd || (!last && flushed) {
            return Ok(out);
        }
        out.reserve(out.capacity());
    }
}

/// The filter types of PNG (specification §9.2), by their byte; None (0) is never
/// chosen by the adaptive heuristic.
const SUB: u8 = 1;
const UP: u8 = 2;
const AVERAGE: u8 = 3;
const PAETH: u8 = 4;

/// Writes `row` filtered into `out` and returns the filter's byte, chosen as libpng's
/// default heuristic and the png crate's `Filter::Adaptive` choose it: of Up, Sub,
/// Average and Paeth, tried in that order, the one whose output has the least sum of
/// absolute values read as signed bytes, `Σ |(x as i8)|`; a tie goes to the later, and a
/// sum of 0 ends the search. `prior` is the row above (zeros above the first).
fn filter_row(bpp: usize, prior: &[u8], row: &[u8], out: &mut [u8]) -> u8 {
    let (mut best, mut best_cost) = (UP, u64::MAX);
    let mut tried = UP;
    for filter in [UP, SUB, AVERAGE, PAETH] {
        apply(filter, bpp, prior, row, out);
        tried = filter;
        let cost = signed_sum(out);
        if cost <= best_cost {
            (best, best_cost) = (filter, cost);
            if cost == 0 {
                break;
            }
        }
    }
    if tried != best {
        apply(best, bpp, prior, row, out);
    }
    best
}

/// `Σ |(x as i8)|` over `bytes`: small when the filter predicted well.
fn signed_sum(bytes: &[u8]) -> u64 {
    // Summed in u32 lanes per 4 KiB, which vectorises; 4096 · 128 fits.
    bytes
        .chunks(4096)
        .map(|c| u64::from(c.iter().map(|&x| u32::from((x as i8).unsigned_abs())).sum::<u32>()))
        .sum()
}

/// `out = row − predictor`, bytewise mod 256, for `filter`'s predictor of each byte from
/// `a`, the byte `bpp` to its left (0 in the first pixel), `b`, the byte above it in
/// `prior`, and `c`, the byte above `a`: Sub `a`, Up `b`, Average `⌊(a + b)/2⌋`, Paeth
/// [`paeth`].
fn apply(filter: u8, bpp: usize, prior: &[u8], row: &[u8], out: &mut [u8]) {
    let n = row.len();
    let (head, tail) = out.split_at_mut(bpp.min(n));
    let (a, x) = (&row[..n - head.len()], &row[head.len()..]);
    let (c, b) = (&prior[..n - head.len()], &prior[head.len()..]);
    // The first pixel's a and c are 0, so every predictor but Sub's is a function of b.
    for ((o, &x0), &b0) in head.iter_mut().zip(row).zip(prior) {
        *o = x0.wrapping_sub(match filter {
            SUB => 0,
            AVERAGE => b0 / 2,
            _ => b0,
        });
    }
    match filter {
        SUB => tail.iter_mut().zip(x).zip(a).for_each(|((o, &x), &a)| *o = x.wrapping_sub(a)),
        UP => tail.iter_mut().zip(x).zip(b).for_each(|((o, &x), &b)| *o = x.wrapping_sub(b)),
        AVERAGE => tail.iter_mut().zip(x).zip(a.iter().zip(b)).for_each(|((o, &x), (&a, &b))| {
            *o = x.wrapping_sub(((u16::from(a) + u16::from(b)) >> 1) as u8)
        }),
        _ => tail
            .iter_mut()
            .zip(x)
            .zip(a.iter().zip(b).zip(c))
            .for_each(|((o, &x), ((&a, &b), &c))| *o = x.wrapping_sub(paeth(a, b, c))),
    }
}

/// Paeth's predictor: of `a` (left), `b` (above) and `c` (above left), the one nearest
/// `p = a + b − c`, ties going to `a`, then `b`.
#[inline]
fn paeth(a: u8, b: u8, c: u8) -> u8 {
    let (a16, b16, c16) = (i16::from(a), i16::from(b), i16::from(c));
    let pa = (b16 - c16).abs(); // |p − a|
    let pb = (a16 - c16).abs(); // |p − b|
    let pc = (a16 + b16 - 2 * c16).abs(); // |p − c|
    if pa <= pb && pa <= pc {
        a
    } else if pb <= pc {
        b
    } else {
        c
    }
}
