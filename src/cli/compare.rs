//! `illum compare`: the four polygon-rendering methods side by side, labelled.

use super::render::{check_output, SceneArgs};
use anyhow::Result;
use illum::display;
use illum::output::text::{draw_text, text_width};
use illum::output::{save, Image8};
use illum::scene::{Scene, Shading};
use illum::shade::{render, Request};
use std::path::PathBuf;

/// Options of `illum compare`.
#[derive(clap::Args, Debug, Clone)]
pub struct CompareArgs {
    /// The scene and its overrides (`--size` is the size of each cell; each cell goes
    /// through the display stage, `[display]` or the flags, as `illum render` would).
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output image.
    #[arg(short, long, default_value = "compare.png")]
    pub output: PathBuf,
    /// Cells in one row (4) or a 2×2 grid.
    #[arg(long, value_enum, default_value = "row")]
    pub layout: Layout,
}

/// How the cells are arranged.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// flat | Gouraud | Phong | fast Phong.
    Row,
    /// Two rows of two.
    Grid,
}

/// The label bar's height in pixels, for a cell of height `h`.
pub fn label_height(h: u32) -> u32 {
    (h / 12).clamp(16, 40)
}

/// The caption of each method.
pub fn caption(method: Shading) -> &'static str {
    match method {
        Shading::Flat => "flat (constant intensity)",
        Shading::Gouraud => "Gouraud",
        Shading::Phong => "Phong",
        Shading::FastPhong => "fast Phong (Bishop & Weimer)",
    }
}

/// Renders the four methods and writes the labelled grid.
pub fn run(args: &CompareArgs) -> Result<()> {
    check_output(&args.output)?;
    let scene = args.scene.load()?;
    args.scene.check_memory(&scene)?; // the cells are rendered one after another
    let (w, h) = scene.display.output_size(scene.image.width, scene.image.height)?;
    let bar = label_height(h);
    let cols = if args.layout == Layout::Row { 4 } else { 2 };
    let (gw, gh) = grid_size(args, (w, h), cols)?;
    let cells = Shading::ALL.map(|method| cell(&scene, method));
    let cells = cells.into_iter().collect::<Result<Vec<_>>>()?;
    let mut grid =
        Image8 { width: gw, height: gh, channels: 3, data: vec![24; (gw * gh * 3) as usize] };
    for (k, (method, cell)) in Shading::ALL.into_iter().zip(&cells).enumerate() {
        let (x0, y0) = ((k as u32 % cols) * w, (k as u32 / cols) * (h + bar));
        blit(&mut grid, cell, x0, y0 + bar);
        let size = bar as f32 * 0.7;
        let text = caption(method);
        let tx = x0 as f32 + (w as f32 - text_width(text, size)).max(0.0) * 0.5;
        draw_text(&mut grid, text, tx, y0 as f32 + bar as f32 * 0.12, size, [235, 235, 235]);
    }
    save(&args.output, &grid)?;
    eprintln!("wrote {} ({gw}x{gh})", args.output.display());
    Ok(())
}

/// The grid's size for cells of `cell` pixels in `cols` columns, within the image limits;
/// the error names the cell size the user gave (`--size` or the scene's `[image]`).
fn grid_size(args: &CompareArgs, (w, h): (u32, u32), cols: u32) -> Result<(u32, u32)> {
    let rows = 4 / cols;
    let (gw, gh) = (w as u64 * cols as u64, (h + label_height(h)) as u64 * rows as u64);
    let fits = |v: u64| u32::try_from(v).ok();
    let checked = fits(gw).zip(fits(gh)).map(|(gw, gh)| (gw, gh, illum::scene::check_size(gw, gh)));
    if let Some((gw, gh, Ok(()))) = checked {
        return Ok((gw, gh));
    }
    let given = match args.scene.size {
        Some((sw, sh)) => format!("--size {sw}x{sh}"),
        None => "the scene's [image] size".to_string(),
    };
    let (layout, or) = match cols {
        4 => ("four cells in a row", " (or use --layout grid)"),
        _ => ("a 2x2 grid of cells", ""),
    };
    Err(super::BadInput(format!(
        "{given}: {layout} with their labels make a {gw}x{gh} image, more than the limit of \
         {} pixels a side and {} in all; lower the size{or}",
        illum::scene::MAX_DIMENSION,
        illum::scene::MAX_PIXELS
    ))
    .into())
}

/// One method's image after the scene's display stage, as RGB.
fn cell(scene: &Scene, method: Shading) -> Result<Image8> {
    let scene = scene.with_shading(method);
    let pixels = render(&scene, &Request::default())?.pixels();
    let image = display::apply(&scene.display, scene.image.width, scene.image.height, &pixels)?;
    Ok(to_rgb(image))
}

pub use illum::output::{blit, to_rgb};
