//! Displaying light intensities (the lecture's last illumination section): the stage
//! between the linear float image and the file.
//!
//! The renderers produce unclamped linear intensities I per channel. A display can show
//! only a few of them: L levels per pixel per channel, level j showing the intensity
//! D(j) of the display's response curve. The stage is two steps:
//!
//! 1. **transfer** ([`transfer`]): the response curve D and its inverse E —
//!    linear (the default), gamma γ, sRGB, or the lecture's ratio-spaced intensity
//!    levels I_k = r^k I_0 = I_0^((n−k)/n) ([`levels`]), each per channel;
//! 2. **method**: which level each device pixel shows —
//!    * `none`: the level nearest in code space, round(E(I)·(L − 1)); for the levels
//!      curve that is the nearest level in the ratio sense (nearest in log I);
//!    * [`halftone`]: n × n cells; **the output is n times larger each way**;
//!    * [`dither`]: ordered dither with a Bayer matrix;
//!    * [`diffusion`]: Floyd–Steinberg, Jarvis–Judice–Ninke or Stucki error diffusion.
//!
//!    The spatial methods mix two neighbouring levels so that the *light* averages to I
//!    (the eye integrates intensity, not codes); they first clamp I to what the device
//!    can show, [D(0), D(L − 1)] — for the levels curve [I_0, 1].
//!
//! Level j is written to the file as the code round(j · 255 / (L − 1)): evenly spaced
//! codes, which the display's own response turns into D(j). For the levels curve with
//! n = 255 that is code k for level k, and the lecture's monitor shows I_k for it.
//!
//! NaN intensities count as 0 (black; for the levels curve that is level 0, I_0); ±∞
//! clamp like any value out of range. Colour is processed per channel, each with its own
//! curve (the lecture's I_Bk = r_B^k I_B0); `grey` reduces to luminance first.

#[cfg(feature = "cli")]
pub mod args;
pub mod device;
pub mod diffusion;
pub mod dither;
pub mod error;
pub mod halftone;
pub mod levels;
pub mod spec;
pub mod transfer;

#[cfg(feature = "cli")]
pub use args::DisplayArgs;
pub use error::DisplayError;
pub use levels::levels_ladder;
pub use spec::{BlackLevel, DisplaySpec, MethodKind, TransferKind};

use crate::lighting::Rgb;
use crate::output::{quantize, Image8};
use crate::raster::{Frame, Tile};
use device::{CodeTable, Device};
use rayon::prelude::*;
use spec::{Method, Resolved};

/// Linear luminance weights (Rec. 709 / sRGB primaries), for `grey`.
pub const LUMINANCE: Rgb = Rgb::new(0.2126, 0.7152, 0.0722);

/// The largest output image [`apply`] makes, in pixels: the same limit as the rendered
/// image's (`scene::MAX_PIXELS`), after halftoning multiplies its size by n².
pub const MAX_OUTPUT_PIXELS: u64 = 100_000_000;

/// Runs the display stage on a `width × height` row-major linear image.
///
/// The result has 3 channels (1 with `grey`) and the input's size, except for
/// halftoning with an n × n pattern, which makes it n·width × n·height: each pixel
/// becomes a cell of n × n device pixels.
pub fn apply(
    spec: &DisplaySpec,
    width: u32,
    height: u32,
    pixels: &[Rgb],
) -> Result<Image8, DisplayError> {
    if pixels.len() as u64 != width as u64 * height as u64 {
        return Err(DisplayError::PixelCount { width, height, len: pixels.len() });
    }
    let (out_w, out_h) = spec.output_size(width, height)?;
    let stage = spec.resolve()?;
    if let Method::None = stage.method {
        return Ok(pixel_by_pixel(&stage, out_w, out_h, pixels));
    }
    let planes: Vec<Vec<u8>> = (0..stage.devices.len())
        .into_par_iter()
        .map(|c| levels_of(&stage, c, width as usize, pixels))
        .collect();
    Ok(interleave(&stage.devices, &planes, out_w, out_h))
}

/// As [`apply`], reading the intensities from `frame`'s tiles. The default stage (the
/// linear curve on 256 levels, no method) is applied as the tiles are read, without the
/// row-major copy of the linear intensities that [`Frame::pixels`] makes (24 MiB at
/// 1920×1080); any other stage runs on that copy.
pub fn apply_frame(spec: &DisplaySpec, frame: &Frame) -> Result<Image8, DisplayError> {
    let stage = spec.resolve()?;
    let (width, height) = (frame.width, frame.height);
    if !matches!(stage.method, Method::None) || !is_plain(&stage) {
        return apply(spec, width, height, &frame.pixels());
    }
    let mut data = vec![0u8; width as usize * height as usize * 3];
    frame.fill_rows(&mut data, 3, plain_row);
    Ok(Image8 { width, height, channels: 3, data })
}

/// The file codes of the tile's row `r` into `row`: what [`Tile::colour`] shows,
/// quantized. A tile no draw has reached since the last clear shows its background and is
/// not read (most of the frame, for one object in view); otherwise every channel value is
/// quantized alike, in lanes, and the undrawn pixels then given the background's codes.
/// (Pixel by pixel, choosing each pixel's colour first, the peer scenes' 1920×1080 frames
/// took 2.1–3.0 ms against 0.6–1.1.)
fn plain_row(tile: &Tile, r: usize, row: &mut [u8]) {
    let range = r * tile.width as usize..(r + 1) * tile.width as usize;
    let background = quantize3(tile.background);
    if tile.stale && !tile.drawn {
        // Sixteen pixels' codes a store, rather than a pixel's three bytes at a time.
        let pattern: [u8; 48] = std::array::from_fn(|k| background[k % 3]);
        let mut chunks = row.chunks_exact_mut(48);
        chunks.by_ref().for_each(|o| o.copy_from_slice(&pattern));
        let rest = chunks.into_remainder();
        rest.copy_from_slice(&pattern[..rest.len()]);
        return;
    }
    let values = crate::simd::channels_of(&tile.color[range.clone()]);
    row.iter_mut().zip(values).for_each(|(o, &i)| *o = quantize(i));
    if tile.stale {
        let undrawn = row.chunks_exact_mut(3).zip(&tile.depth[range]);
        undrawn
            .filter(|(_, &z)| z == f32::INFINITY)
            .for_each(|(o, _)| o.copy_from_slice(&background));
    }
}

/// A pixel's intensity to its three file codes.
pub type PixelCodes = fn(Rgb) -> [u8; 3];

/// The default stage's file codes of one pixel, if `spec` is that stage (the linear curve
/// on 256 levels, three plain channels, no method, the image's own size): what [`apply`]
/// writes for each pixel, so that a renderer may write its pixels as codes straight away.
pub fn plain_codes(
    spec: &DisplaySpec,
    width: u32,
    height: u32,
) -> Result<Option<PixelCodes>, DisplayError> {
    let stage = spec.resolve()?;
    let own_size = spec.output_size(width, height)? == (width, height);
    let plain = matches!(stage.method, Method::None) && is_plain(&stage) && own_size;
    Ok(plain.then_some(quantize3 as PixelCodes))
}

/// Whether `stage` writes each channel's [`quantize`]d intensity: three plain 8-bit
/// channels ([`Device::is_plain_8bit`]), not reduced to grey.
fn is_plain(stage: &Resolved) -> bool {
    !stage.grey && stage.devices.iter().all(Device::is_plain_8bit)
}

/// The file codes of a plain 8-bit pixel.
#[inline]
fn quantize3(p: Rgb) -> [u8; 3] {
    [quantize(p.x), quantize(p.y), quantize(p.z)]
}

/// `method = "none"` in one pass: each pixel's channels to their nearest levels and file
/// codes, what [`levels_of`] and [`interleave`] give in three (the explorer's frames go
/// through here: the three passes took 7 ms at 800×600).
fn pixel_by_pixel(stage: &Resolved, width: u32, height: u32, pixels: &[Rgb]) -> Image8 {
    const CHUNK: usize = 4096;
    let channels = stage.devices.len();
    let mut data = vec![0u8; pixels.len() * channels];
    if is_plain(stage) {
        // The default stage: a branch-free loop in lanes (at 1920×1080 0.43–0.57 ms; the
        // general loop below, by table, 4.2–4.3).
        (data.par_chunks_mut(CHUNK * 3).zip(pixels.par_chunks(CHUNK))).for_each(|(out, px)| {
            let values = crate::simd::channels_of(px);
            out.iter_mut().zip(values).for_each(|(o, &i)| *o = quantize(i));
        });
        return Image8 { width, height, channels: 3, data };
    }
    // Each device's codes by table ([`CodeTable`]), not by its curve's `powf` or `ln` per
    // value: at 1920×1080 the gamma curve took 24–25 ms that way, 4.2–4.3 by table.
    let tables: Vec<CodeTable> = stage.devices.par_iter().map(CodeTable::new).collect();
    (data.par_chunks_mut(CHUNK * channels).zip(pixels.par_chunks(CHUNK))).for_each(|(out, px)| {
        match &tables[..] {
            [grey] => out.iter_mut().zip(px).for_each(|(o, p)| *o = grey.byte(p.dot(LUMINANCE))),
            [r, g, b] => (out.chunks_exact_mut(3).zip(px))
                .for_each(|(o, p)| o.copy_from_slice(&[r.byte(p.x), g.byte(p.y), b.byte(p.z)])),
            _ => unreachable!("one device a channel: one with grey, else three"),
        }
    });
    Image8 { width, height, channels: channels as u8, data }
}

/// The device levels of channel `c`.
fn levels_of(stage: &Resolved, c: usize, width: usize, pixels: &[Rgb]) -> Vec<u8> {
    let plane: Vec<f32> = if stage.grey {
        pixels.par_iter().map(|p| p.dot(LUMINANCE)).collect()
    } else {
        pixels.par_iter().map(|p| p[c]).collect()
    };
    let device = &stage.devices[c];
    match &stage.method {
        Method::None => plane.par_iter().map(|&i| device.nearest_code(i)).collect(),
        Method::Halftone(pattern) => halftone::halftone_plane(&plane, width, device, pattern),
        Method::Ordered(dither) => dither::ordered_plane(&plane, width, device, dither),
        Method::Diffusion { kernel, serpentine } => {
            diffusion::diffuse(&plane, width, device, kernel, *serpentine).levels
        }
    }
}

/// Interleaves per-channel levels into file codes, each device's bytes by table.
fn interleave(devices: &[Device], planes: &[Vec<u8>], width: u32, height: u32) -> Image8 {
    const CHUNK: usize = 4096;
    let channels = devices.len();
    let bytes: Vec<[u8; 256]> = devices.iter().map(Device::bytes).collect();
    let mut data = vec![0u8; width as usize * height as usize * channels];
    data.par_chunks_mut(CHUNK * channels.max(1)).enumerate().for_each(|(k, out)| {
        for (c, (plane, bytes)) in planes.iter().zip(&bytes).enumerate() {
            let levels = &plane[k * CHUNK..][..out.len() / channels];
            let codes = out[c..].iter_mut().step_by(channels);
            codes.zip(levels).for_each(|(o, &j)| *o = bytes[j as usize]);
        }
    });
    Image8 { width, height, channels: channels as u8, data }
}
