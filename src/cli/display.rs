//! `illum display`: the display stage (transfer curve, then levels, halftone or dither) on
//! any image — a PNG, or a built-in ramp or step wedge — so that halftoning and the
//! lecture's levels can be studied on a photograph too.
//!
//! A PNG's stored values are taken as the intensities I the stage receives, `I = v / 255`
//! (`v / 65535` for 16 bits), as a rendered frame's linear intensities are: with no flags
//! the stage writes `round(I · 255)`, so an 8-bit RGB file comes back unchanged. A grey
//! image gives R = G = B; alpha is dropped; a palette is expanded.

use super::render::{check_output, display_flag_error};
use super::BadInput;
use anyhow::Result;
use illum::display::{self, DisplayArgs, DisplaySpec};
use illum::input::{self, Kind};
use illum::lighting::Rgb;
use illum::output::save;
use illum::plot::scanline::MAX_DECODED_BYTES;
use std::path::{Path, PathBuf};

/// Options of `illum display`.
#[derive(clap::Args, Debug, Clone)]
#[command(group(clap::ArgGroup::new("source").required(true).args(["input", "ramp", "wedge"])))]
pub struct DisplayCmdArgs {
    /// A PNG image (grey or RGB, 8 or 16 bits; alpha is ignored).
    pub input: Option<PathBuf>,
    /// A horizontal ramp instead: I = x / (width − 1) from 0 at the left to 1 at the right.
    #[arg(long, conflicts_with_all = ["input", "wedge"])]
    pub ramp: bool,
    /// A step wedge instead: N equal steps I_k = k / (N − 1) from left to right.
    #[arg(long, value_name = "N", conflicts_with = "input",
          value_parser = clap::value_parser!(u32).range(2..=4096))]
    pub wedge: Option<u32>,
    /// The ramp's or wedge's size WxH [default: 512x64].
    #[arg(long, conflicts_with = "input", value_parser = super::parse_size)]
    pub size: Option<(u32, u32)>,
    /// How intensities are displayed (the flags of `illum render`).
    #[command(flatten)]
    pub display: DisplayArgs,
    /// Output image (.png, .ppm, .pgm, .pbm).
    #[arg(short, long, default_value = "display.png")]
    pub output: PathBuf,
}

/// The ramp's and wedge's size when `--size` is not given.
pub const TEST_IMAGE_SIZE: (u32, u32) = (512, 64);

/// Runs the display stage on the input and writes the result.
pub fn run(args: &DisplayCmdArgs) -> Result<()> {
    check_output(&args.output)?;
    let mut spec = DisplaySpec::default();
    args.display.apply_to(&mut spec);
    spec.validate().map_err(|e| BadInput(display_flag_error(&e)))?;
    let (w, h, pixels) = match &args.input {
        Some(path) => read_png(path)?,
        None => test_image(args),
    };
    let flags = if args.size.is_some() { "--size with --halftone" } else { "--halftone" };
    spec.output_size(w, h).map_err(|e| BadInput(format!("{flags}: {}", e.detail())))?;
    let image = display::apply(&spec, w, h, &pixels)?;
    save(&args.output, &image)?;
    eprintln!("wrote {} ({}x{})", args.output.display(), image.width, image.height);
    Ok(())
}

/// The ramp or the wedge, grey, at `--size`.
fn test_image(args: &DisplayCmdArgs) -> (u32, u32, Vec<Rgb>) {
    let (w, h) = args.size.unwrap_or(TEST_IMAGE_SIZE);
    let row: Vec<Rgb> = (0..w).map(|x| Rgb::splat(test_intensity(args.wedge, x, w))).collect();
    (w, h, (0..h).flat_map(|_| row.iter().copied()).collect())
}

/// Column `x`'s intensity: the ramp's x / (w − 1), or the wedge's k / (N − 1) with
/// k = ⌊x N / w⌋.
pub fn test_intensity(wedge: Option<u32>, x: u32, w: u32) -> f32 {
    match wedge {
        None => x as f32 / (w.max(2) - 1) as f32,
        Some(n) => {
            let k = (x as u64 * n as u64 / w as u64) as u32;
            k.min(n - 1) as f32 / (n - 1) as f32
        }
    }
}

/// The PNG at `path` as intensities `v / (2^bits − 1)`, read within the input limits.
fn read_png(path: &Path) -> Result<(u32, u32, Vec<Rgb>)> {
    let fail = |e: &dyn std::fmt::Display| BadInput(format!("{}: {e}", path.display()));
    let bytes = input::read(path, Kind::Image).map_err(|e| BadInput(e.to_string()))?;
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(|e| fail(&e))?;
    let size = reader.output_buffer_size().ok_or_else(|| fail(&"too large to decode"))?;
    if size as u64 > 2 * MAX_DECODED_BYTES {
        return Err(
            fail(&format!("decodes to {size} bytes, more than {}", 2 * MAX_DECODED_BYTES)).into()
        );
    }
    let mut buf = vec![0; size];
    let frame = reader.next_frame(&mut buf).map_err(|e| fail(&e))?;
    illum::scene::check_size(frame.width, frame.height).map_err(|e| fail(&e))?;
    let (color, depth) = reader.output_color_type();
    let samples = color.samples();
    let wide = depth == png::BitDepth::Sixteen;
    let value = |b: &[u8], i: usize| match wide {
        true => u16::from_be_bytes([b[2 * i], b[2 * i + 1]]) as f32 / 65535.0,
        false => b[i] as f32 / 255.0,
    };
    let bytes_per_pixel = samples * if wide { 2 } else { 1 };
    let mut pixels = Vec::with_capacity(frame.width as usize * frame.height as usize);
    for row in buf[..frame.line_size * frame.height as usize].chunks(frame.line_size) {
        let row = &row[..frame.width as usize * bytes_per_pixel];
        pixels.extend(row.chunks(bytes_per_pixel).map(|p| match samples {
            1 | 2 => Rgb::splat(value(p, 0)),
            _ => Rgb::new(value(p, 0), value(p, 1), value(p, 2)),
        }));
    }
    Ok((frame.width, frame.height, pixels))
}
