//! Writing images: PNG and the Netpbm formats, always through a temporary file that is
//! renamed into place only when the whole image was written.

pub mod netpbm;
pub mod strips;
pub mod text;

use crate::lighting::Rgb;
use anyhow::{bail, Context, Result};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// An 8-bit image ready for a file: 1 channel (grey) or 3 (RGB), rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image8 {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// 1 (grey) or 3 (RGB).
    pub channels: u8,
    /// `width × height × channels` bytes.
    pub data: Vec<u8>,
}

impl Image8 {
    /// The classic linear quantisation: `round(clamp(I, 0, 1) · 255)` per channel.
    pub fn from_linear(width: u32, height: u32, pixels: &[Rgb]) -> Self {
        let data = pixels.iter().flat_map(|p| p.to_array().map(quantize)).collect();
        Image8 { width, height, channels: 3, data }
    }
}

/// `image` as RGB: a grey image's value in all three channels.
pub fn to_rgb(image: Image8) -> Image8 {
    match image.channels {
        1 => {
            Image8 { channels: 3, data: image.data.iter().flat_map(|&g| [g; 3]).collect(), ..image }
        }
        _ => image,
    }
}

/// Copies the RGB image `src` into the RGB image `dst` with its top-left corner at
/// `(x0, y0)`; it must fit.
pub fn blit(dst: &mut Image8, src: &Image8, x0: u32, y0: u32) {
    let row_bytes = (src.width * 3) as usize;
    for r in 0..src.height {
        let s = (r * src.width * 3) as usize;
        let d = (((y0 + r) * dst.width + x0) * 3) as usize;
        dst.data[d..d + row_bytes].copy_from_slice(&src.data[s..s + row_bytes]);
    }
}

/// `round(clamp(i, 0, 1) · 255)`; NaN maps to 0.
///
/// Written so that loops of it vectorise: `max`/`min` take NaN to 0 (they return the
/// other operand), and the rounded value, an integer in `[0, 255]`, is read from the low
/// byte of `r + 2²³` (exact: the float's unit in the last place is then 1). Rust's
/// float-to-integer `as` saturates, which the compiler did one lane at a time: 1.1 ns a
/// channel against 0.2 (measured standalone). Checked equal to
/// `(i.clamp(0.0, 1.0) * 255.0).round() as u8` for every `f32` bit pattern.
#[inline]
#[allow(clippy::manual_clamp)] // `clamp` keeps NaN; `max` and `min` drop it.
pub fn quantize(i: f32) -> u8 {
    let x = i.max(0.0).min(1.0) * 255.0;
    (x.round() + 8_388_608.0).to_bits() as u8
}

/// The file formats written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PNG.
    Png,
    /// Binary PPM (P6).
    Ppm,
    /// Binary PGM (P5).
    Pgm,
    /// Binary PBM (P4), bilevel.
    Pbm,
}

impl Format {
    /// The format named by a path's extension.
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        Ok(match ext.as_str() {
            "png" => Format::Png,
            "ppm" => Format::Ppm,
            "pgm" => Format::Pgm,
            "pbm" => Format::Pbm,
            _ => bail!("{}: unknown image format (use .png, .ppm, .pgm or .pbm)", path.display()),
        })
    }
}

/// Writes `image` to `path` in the format its extension names, atomically.
pub fn save(path: &Path, image: &Image8) -> Result<()> {
    let format = Format::from_path(path)?;
    write_atomic(path, |w| match format {
        Format::Png => write_png(w, image),
        Format::Ppm => netpbm::write_ppm(w, image),
        Format::Pgm => netpbm::write_pgm(w, image),
        Format::Pbm => netpbm::write_pbm(w, image),
    })
}

/// Writes through a temporary file beside `path`, renamed into place on success and
/// removed on failure, so no half-written file is ever left at `path`. The temporary
/// file is named `.illum-PID-N.tmp` (short, so any legal output name works) and is
/// registered while it exists, so that a signal ending the program removes it too
/// ([`remove_temp_files`]). A `path` that already exists and is not a regular file (a
/// device such as `/dev/null`, a FIFO) is written directly: it is never replaced.
pub fn write_atomic(path: &Path, body: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    if fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        let file = fs::OpenOptions::new().write(true).open(path);
        let file = file.with_context(|| format!("{}: cannot open", path.display()))?;
        let result = write_all(file, body, false);
        return result.with_context(|| format!("{}: cannot write", path.display()));
    }
    let tmp = temp_path(path);
    let file = create_registered(&tmp).with_context(|| {
        format!("{}: cannot create a temporary file beside it ({})", path.display(), tmp.display())
    })?;
    let result = write_all(file, body, true)
        .with_context(|| format!("{}: cannot write", path.display()))
        .and_then(|()| {
            fs::rename(&tmp, path).with_context(|| format!("{}: cannot write", path.display()))
        });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    unregister(&tmp);
    result
}

/// Runs `body` on a buffered `file`, then flushes it, and with `sync` syncs it to disk
/// (a device or a FIFO cannot be synced).
fn write_all(
    file: fs::File,
    body: impl FnOnce(&mut dyn Write) -> Result<()>,
    sync: bool,
) -> Result<()> {
    let mut w = BufWriter::new(file);
    body(&mut w)?;
    w.flush()?;
    let file = w.into_inner().map_err(|e| e.into_error())?;
    if sync {
        file.sync_all()?;
    }
    Ok(())
}

/// The temporary files [`write_atomic`] has open.
static TEMP_FILES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Creates `tmp` and registers it, under the registry's lock: a signal taken meanwhile
/// ([`remove_temp_files`]) waits, then finds it.
fn create_registered(tmp: &Path) -> std::io::Result<fs::File> {
    let mut files = TEMP_FILES.lock().unwrap_or_else(|e| e.into_inner());
    let file = fs::OpenOptions::new().write(true).create_new(true).open(tmp)?;
    files.push(tmp.to_path_buf());
    Ok(file)
}

/// Removes `tmp` from the registry of temporary files.
fn unregister(tmp: &Path) {
    let mut files = TEMP_FILES.lock().unwrap_or_else(|e| e.into_inner());
    files.retain(|f| f != tmp);
}

/// Removes every temporary file [`write_atomic`] is writing, for a program about to end
/// on a signal (`SIGINT`, `SIGTERM`). Writes that go on afterwards fail and leave nothing.
pub fn remove_temp_files() {
    let files = TEMP_FILES.lock().unwrap_or_else(|e| e.into_inner());
    for f in files.iter() {
        let _ = fs::remove_file(f);
    }
}

/// `.illum-PID-N.tmp` in `path`'s directory, `N` counting this process's files.
fn temp_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".illum-{}-{n}.tmp", std::process::id()))
}

/// The deflate level of every PNG written: zlib's default, which the png crate's
/// `Compression::Balanced` names. With per-row filter choice it roughly halves rendered
/// images; zlib's best level (9) made them 3–11% smaller still but took 0.2 s more at
/// 1920×1080, as long as tracing half the Cornell box.
pub const DEFLATE_LEVEL: u8 = 6;

/// Encodes `image` as PNG into `w`: an image of 4 strips or more ([`strips::strip_rows`])
/// is deflated in strips on every core, a smaller one as one stream on this thread.
pub fn write_png(w: &mut dyn Write, image: &Image8) -> Result<()> {
    let rows = strips::strip_rows(image);
    if (image.height as usize) < 4 * rows {
        return write_png_single(w, image);
    }
    strips::write_png_strips(w, image, rows)
}

/// Encodes `image` as PNG into `w` as one deflate stream, by the png crate, with its
/// adaptive filter choice per row at [`DEFLATE_LEVEL`].
pub fn write_png_single(w: &mut dyn Write, image: &Image8) -> Result<()> {
    let mut encoder = png_encoder(w, image);
    encoder.set_deflate_compression(png::DeflateCompression::Level(DEFLATE_LEVEL));
    encoder.set_filter(png::Filter::Adaptive);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&image.data)?;
    writer.finish()?;
    Ok(())
}

/// The png crate's encoder for `image`'s size and colour type (8 bits, grey or RGB).
fn png_encoder<'a>(w: &'a mut dyn Write, image: &Image8) -> png::Encoder<'a, &'a mut dyn Write> {
    let mut encoder = png::Encoder::new(w, image.width, image.height);
    encoder.set_color(if image.channels == 1 {
        png::ColorType::Grayscale
    } else {
        png::ColorType::Rgb
    });
    encoder.set_depth(png::BitDepth::Eight);
    encoder
}
