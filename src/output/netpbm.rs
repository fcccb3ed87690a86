//! The Netpbm formats, as the Netpbm specifications (pbm, pgm, ppm) define them:
//! writers for the binary P4 (PBM), P5 (PGM) and P6 (PPM), and a reader for all six,
//! P1 to P6, used to check what was written.
//!
//! A header is the magic number, then width, height and (not for PBM) maxval as ASCII
//! decimals separated by whitespace, with `#` comments to the end of a line; in the
//! binary formats a single whitespace character then precedes the raster. PBM packs 8
//! pixels a byte, most significant bit first, **1 = black**, each row padded to a whole
//! byte.

use super::Image8;
use anyhow::{bail, ensure, Context, Result};
use std::io::Write;

/// P6: `P6\n<w> <h>\n255\n` then RGB bytes (a grey image is written as R = G = B).
pub fn write_ppm(w: &mut dyn Write, image: &Image8) -> Result<()> {
    check(image)?;
    write!(w, "P6\n{} {}\n255\n", image.width, image.height)?;
    if image.channels == 3 {
        w.write_all(&image.data)?;
    } else {
        let rgb: Vec<u8> = image.data.iter().flat_map(|&g| [g, g, g]).collect();
        w.write_all(&rgb)?;
    }
    Ok(())
}

/// P5: `P5\n<w> <h>\n255\n` then grey bytes (an RGB image is reduced to its Rec. 601
/// luma, as Netpbm's `ppmtopgm` does).
pub fn write_pgm(w: &mut dyn Write, image: &Image8) -> Result<()> {
    check(image)?;
    write!(w, "P5\n{} {}\n255\n", image.width, image.height)?;
    w.write_all(&grey(image))?;
    Ok(())
}

/// P4: `P4\n<w> <h>\n` then rows packed 8 pixels a byte, MSB first, **1 = black**, each
/// row padded with 0 bits to a whole byte; a pixel is white when its grey value is ≥ 128.
pub fn write_pbm(w: &mut dyn Write, image: &Image8) -> Result<()> {
    check(image)?;
    write!(w, "P4\n{} {}\n", image.width, image.height)?;
    let grey = grey(image);
    let width = image.width as usize;
    let mut row = vec![0u8; width.div_ceil(8)];
    for line in grey.chunks(width.max(1)) {
        row.fill(0);
        for (x, &g) in line.iter().enumerate() {
            if g < 128 {
                row[x / 8] |= 0x80 >> (x % 8);
            }
        }
        w.write_all(&row)?;
    }
    Ok(())
}

/// An image must have 1 or 3 channels and `width × height × channels` bytes.
fn check(image: &Image8) -> Result<()> {
    ensure!(
        image.channels == 1 || image.channels == 3,
        "an image for Netpbm needs 1 or 3 channels, not {}",
        image.channels
    );
    let expected = image.width as u64 * image.height as u64 * image.channels as u64;
    ensure!(
        image.data.len() as u64 == expected,
        "a {} × {} image with {} channels needs {expected} bytes, not {}",
        image.width,
        image.height,
        image.channels,
        image.data.len()
    );
    Ok(())
}

/// The grey bytes of an image (Rec. 601 luma for RGB).
fn grey(image: &Image8) -> Vec<u8> {
    if image.channels == 1 {
        return image.data.clone();
    }
    image
        .data
        .chunks_exact(3)
        .map(|c| (0.299 * c[0] as f32 + 0.587 * c[1] as f32 + 0.114 * c[2] as f32).round() as u8)
        .collect()
}

/// Reads a Netpbm image (P1 to P6; the first image of a file). PBM and PGM give one
/// channel, PPM three; PBM black (1) reads as 0 and white (0) as 255; samples of any
/// maxval are rescaled to 0..=255.
pub fn read(bytes: &[u8]) -> Result<Image8> {
    let mut r = Reader { bytes, pos: 0 };
    ensure!(bytes.len() >= 2 && bytes[0] == b'P', "not a Netpbm file (no P1 to P6 magic number)");
    let kind = bytes[1];
    ensure!((b'1'..=b'6').contains(&kind), "not a Netpbm file (magic P{})", kind as char);
    r.pos = 2;
    let width = r.number("width")?;
    let height = r.number("height")?;
    let bilevel = kind == b'1' || kind == b'4';
    let maxval = if bilevel { 1 } else { r.number("maxval")? };
    ensure!((1..=65535).contains(&maxval), "maxval {maxval} is outside 1 to 65535");
    let channels = if kind == b'3' || kind == b'6' { 3 } else { 1 };
    let samples = width as usize * height as usize * channels;
    let data = match kind {
        b'1' => r.plain_bits(samples)?,
        b'4' => r.packed_bits(width as usize, height as usize)?,
        b'2' | b'3' => r.plain_samples(samples, maxval)?,
        _ => r.binary_samples(samples, maxval)?,
    };
    Ok(Image8 { width, height, channels: channels as u8, data })
}

/// A cursor over a Netpbm file.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    /// Skips whitespace and `#` comments.
    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'#' {
                while self.bytes.get(self.pos).is_some_and(|&b| b != b'\n' && b != b'\r') {
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() || b == 0x0b {
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// The next ASCII decimal number.
    fn number(&mut self, what: &str) -> Result<u32> {
        self.skip_space();
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(u8::is_ascii_digit) {
            self.pos += 1;
        }
        ensure!(self.pos > start, "expected the {what} at byte {start}");
        let text = std::str::from_utf8(&self.bytes[start..self.pos])?;
        text.parse().with_context(|| format!("the {what} {text} is too large"))
    }

    /// Moves past the single whitespace character that ends a binary header.
    fn raster(&mut self) -> Result<&[u8]> {
        match self.bytes.get(self.pos) {
            Some(b) if b.is_ascii_whitespace() => Ok(&self.bytes[self.pos + 1..]),
            _ => bail!("expected one whitespace character before the raster at byte {}", self.pos),
        }
    }

    /// P1: `0` (white) and `1` (black) characters, whitespace optional between them.
    fn plain_bits(&mut self, samples: usize) -> Result<Vec<u8>> {
        let mut data = Vec::with_capacity(samples);
        while data.len() < samples {
            self.skip_space();
            match self.bytes.get(self.pos) {
                Some(b'0') => data.push(255),
                Some(b'1') => data.push(0),
                Some(&b) => bail!("P1: unexpected byte {b:#04x} at {}", self.pos),
                None => bail!("P1: the raster ends after {} of {samples} pixels", data.len()),
            }
            self.pos += 1;
        }
        Ok(data)
    }

    /// P4: rows of ⌈w/8⌉ bytes, MSB first, 1 = black.
    fn packed_bits(&mut self, width: usize, height: usize) -> Result<Vec<u8>> {
        let stride = width.div_ceil(8);
        let raster = self.raster()?;
        ensure!(
            raster.len() >= stride * height,
            "P4: the raster has {} bytes, {} × {} needs {}",
            raster.len(),
            width,
            height,
            stride * height
        );
        let bit = |y: usize, x: usize| raster[y * stride + x / 8] & (0x80 >> (x % 8)) != 0;
        Ok((0..width * height).map(|i| if bit(i / width, i % width) { 0 } else { 255 }).collect())
    }

    /// P2 and P3: ASCII decimal samples.
    fn plain_samples(&mut self, samples: usize, maxval: u32) -> Result<Vec<u8>> {
        (0..samples).map(|_| scale(self.number("sample")?, maxval)).collect()
    }

    /// P5 and P6: one byte a sample for maxval < 256, else two, most significant first.
    fn binary_samples(&mut self, samples: usize, maxval: u32) -> Result<Vec<u8>> {
        let size = if maxval < 256 { 1 } else { 2 };
        let raster = self.raster()?;
        ensure!(
            raster.len() >= samples * size,
            "the raster has {} bytes, {samples} samples need {}",
            raster.len(),
            samples * size
        );
        raster
            .chunks_exact(size)
            .take(samples)
            .map(|s| scale(s.iter().fold(0, |v, &b| v << 8 | b as u32), maxval))
            .collect()
    }
}

/// A sample of `maxval` rescaled to 0..=255.
fn scale(v: u32, maxval: u32) -> Result<u8> {
    ensure!(v <= maxval, "sample {v} exceeds maxval {maxval}");
    Ok(((v * 255 + maxval / 2) / maxval) as u8)
}
