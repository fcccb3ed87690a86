//! `illum sweep`: one image per value of a scene key (or per combination of several
//! keys' values) and a labelled contact sheet, e.g. the lecture's "varying n_s" figure:
//! `illum sweep --set materials.porcelain.ns=5,20,80,200 -o ns.png`.
//!
//! Each image is rendered exactly as `illum render --set KEY=VALUE` with the same flags
//! renders it ([`render::image_of`]); every scene is loaded, so every value checked,
//! before the first is rendered, and nothing is left written unless all of them were.

use super::compare::{blit, label_height, to_rgb};
use super::render::{self, check_output, RenderArgs};
use super::BadInput;
use anyhow::Result;
use illum::output::text::{draw_text, text_width};
use illum::output::{save, Image8};
use illum::scene::{MeshCache, Scene, Set};
use std::path::{Path, PathBuf};

/// The most images one sweep renders (the product of the `--set` lists' lengths).
pub const MAX_IMAGES: usize = 64;

/// One `--set KEY=VALUE[,VALUE…]`: the key with one or more values, each a [`Set`].
#[derive(Clone, Debug, PartialEq)]
pub struct SetList(pub Vec<Set>);

/// `KEY=V1,V2,…`, splitting at the commas outside brackets and quotes (`[1, 0, 0]` is
/// one value).
pub fn parse_set_list(text: &str) -> Result<SetList, String> {
    let (key, values) =
        text.split_once('=').ok_or_else(|| format!("`{text}`: expected KEY=VALUE[,VALUE…]"))?;
    let sets = top_level_items(values)
        .into_iter()
        .map(|value| Set::parse(&format!("{}={}", key.trim(), value.trim())))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SetList(sets))
}

/// The comma-separated items of `s` at depth 0 (outside `[]`, `{}` and quotes).
fn top_level_items(s: &str) -> Vec<&str> {
    let (mut items, mut depth, mut quote, mut start) = (Vec::new(), 0i32, None, 0);
    for (i, c) in s.char_indices() {
        match (quote, c) {
            (Some(q), _) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                items.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&s[start..]);
    items
}

const OUTPUT_HELP: &str =
    "The contact sheet (.png, .ppm, .pgm, .pbm); image k is written beside it as STEM-k.EXT";
const SET_HELP: &str = "A scene key and its values, comma-separated (`materials.red.ns=5,20,80`, \
    `lights[0].intensity=[1, 0, 0],0.5`); several --set: every combination";

/// Options of `illum sweep`: those of `illum render`, with `--set` taking lists.
#[derive(clap::Args, Debug, Clone)]
#[command(mut_arg("output", |a| a.default_value("sweep.png").help(OUTPUT_HELP)))]
#[command(mut_arg("set", |a| a.value_name("KEY=V1,V2,…").required(true).help(SET_HELP)))]
pub struct SweepArgs {
    /// The scene, its `--set KEY=V1,V2,…` lists and the render flags; `-o` names the
    /// contact sheet, and image k is written beside it as `STEM-k.EXT`.
    #[command(flatten)]
    pub render: RenderArgs,
}

/// The combinations of one value from each list, the last list varying fastest.
fn combinations(lists: &[SetList]) -> Vec<Vec<Set>> {
    lists.iter().fold(vec![Vec::new()], |acc, list| {
        let extend = |prefix: &Vec<Set>| {
            list.0.iter().map(|s| [prefix.clone(), vec![s.clone()]].concat()).collect::<Vec<_>>()
        };
        acc.iter().flat_map(extend).collect()
    })
}

/// The number of combinations, refused above [`MAX_IMAGES`] before anything is loaded.
fn count(lists: &[SetList]) -> Result<usize> {
    if lists.is_empty() {
        let example = "e.g. --set materials.porcelain.ns=5,20,80";
        return Err(
            BadInput(format!("--set: give the key to sweep and its values, {example}")).into()
        );
    }
    let n = lists.iter().try_fold(1usize, |n, l| n.checked_mul(l.0.len()));
    match n {
        Some(n) if n <= MAX_IMAGES => Ok(n),
        _ => {
            let lengths: Vec<String> = lists.iter().map(|l| l.0.len().to_string()).collect();
            Err(BadInput(format!(
                "--set: {} values make more than {MAX_IMAGES} images, the most one sweep renders; \
                 give fewer values",
                lengths.join(" × ")
            ))
            .into())
        }
    }
}

/// A cell's caption: `ns = 5`, or `ns = 5, kd = 0.3` for a combination.
pub fn caption(sets: &[Set]) -> String {
    let value = |v: &toml::Value| match v {
        toml::Value::String(s) => s.clone(),
        v => v.to_string(),
    };
    sets.iter()
        .map(|s| format!("{} = {}", s.name(), value(&s.value)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Image `k` (from 1) of `n` beside the sheet: `ns.png` → `ns-01.png`.
pub fn image_path(sheet: &Path, k: usize, n: usize) -> PathBuf {
    let stem = sheet.file_stem().map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
    let ext = sheet.extension().map_or("png".into(), |e| e.to_string_lossy().into_owned());
    let digits = n.to_string().len();
    sheet.with_file_name(format!("{stem}-{k:0digits$}.{ext}"))
}

/// Renders every combination and writes the images and the sheet.
pub fn run(args: &SweepArgs) -> Result<()> {
    let r = &args.render;
    check_output(&r.output)?;
    if r.dump_shadow_maps.is_some() {
        return Err(BadInput("--dump-shadow-maps: only illum render writes them".into()).into());
    }
    let n = count(&r.scene.set)?;
    let combos = combinations(&r.scene.set);
    // Every value is checked before the first render; the scenes are loaded again to
    // render (one at a time, so a sweep holds one scene), their meshes from the cache.
    let meshes = MeshCache::default();
    let load = |sets: &Vec<Set>| r.load_with(sets, Some(&meshes));
    let checked = |sets: &Vec<Set>| -> Result<(u32, u32)> {
        let scene = load(sets)?;
        r.scene.check_memory(&scene)?; // each image's render, one at a time
        Ok(output_size(&scene)?)
    };
    let sizes = combos.iter().map(checked).collect::<Result<Vec<_>>>()?;
    let cell = same_size(&sizes, &combos)?;
    let cols = columns(&r.scene.set, n);
    let sheet_size = sheet_size(cell, cols, n)?;
    let images =
        combos.iter().map(|sets| render::image_of(r, &load(sets)?)).collect::<Result<Vec<_>>>()?;
    let captions: Vec<String> = combos.iter().map(|c| caption(c)).collect();
    let sheet = contact_sheet(&images, &captions, cell, cols, sheet_size);
    let paths: Vec<PathBuf> = (1..=n).map(|k| image_path(&r.output, k, n)).collect();
    write_all(&paths, &images, &r.output, &sheet)?;
    for (path, caption) in paths.iter().zip(&captions) {
        eprintln!("wrote {} ({caption})", path.display());
    }
    eprintln!("wrote {} ({}x{}, {n} cells)", r.output.display(), sheet.width, sheet.height);
    Ok(())
}

/// A scene's image size after the display stage.
fn output_size(s: &Scene) -> Result<(u32, u32), illum::display::DisplayError> {
    s.display.output_size(s.image.width, s.image.height)
}

/// The one size of every image, or an error naming the values that change it.
fn same_size(sizes: &[(u32, u32)], combos: &[Vec<Set>]) -> Result<(u32, u32)> {
    let first = sizes[0];
    for (&size, sets) in sizes.iter().zip(combos) {
        if size != first {
            let given: Vec<&str> = sets.iter().map(|s| s.text.as_str()).collect();
            return Err(BadInput(format!(
                "--set {}: the images differ in size, and a contact sheet needs one size",
                given.join(" --set ")
            ))
            .into());
        }
    }
    Ok(first)
}

/// One row for a single list of up to 8 values, a row per value of the first list for
/// two or more lists (its last list across), else a square-ish grid.
fn columns(lists: &[SetList], n: usize) -> u32 {
    let cols = match lists {
        [_] if n <= 8 => n,
        [.., last] if lists.len() >= 2 => last.0.len(),
        _ => (n as f64).sqrt().ceil() as usize,
    };
    cols as u32
}

/// The sheet's size, within the image limits.
fn sheet_size((w, h): (u32, u32), cols: u32, n: usize) -> Result<(u32, u32)> {
    let rows = (n as u32).div_ceil(cols);
    let (sw, sh) = (w as u64 * cols as u64, (h + label_height(h)) as u64 * rows as u64);
    let fits = |v: u64| u32::try_from(v).ok();
    if let Some((sw, sh)) = fits(sw).zip(fits(sh)) {
        if illum::scene::check_size(sw, sh).is_ok() {
            return Ok((sw, sh));
        }
    }
    Err(BadInput(format!(
        "the contact sheet of {n} cells of {w}x{h} would be {sw}x{sh}, more than the limit of \
         {} pixels a side and {} in all; lower --size",
        illum::scene::MAX_DIMENSION,
        illum::scene::MAX_PIXELS
    ))
    .into())
}

/// The images in `cols` columns, each under its caption.
fn contact_sheet(
    images: &[Image8],
    captions: &[String],
    (w, h): (u32, u32),
    cols: u32,
    (sw, sh): (u32, u32),
) -> Image8 {
    let bar = label_height(h);
    let mut sheet =
        Image8 { width: sw, height: sh, channels: 3, data: vec![24; (sw * sh * 3) as usize] };
    for (k, (image, text)) in images.iter().zip(captions).enumerate() {
        let (x0, y0) = ((k as u32 % cols) * w, (k as u32 / cols) * (h + bar));
        blit(&mut sheet, &to_rgb(image.clone()), x0, y0 + bar);
        // As large as the bar allows, smaller where the caption would overrun its cell.
        let full = bar as f32 * 0.7;
        let size = full * (0.95 * w as f32 / text_width(text, full).max(1.0)).min(1.0);
        let tx = x0 as f32 + (w as f32 - text_width(text, size)).max(0.0) * 0.5;
        draw_text(&mut sheet, text, tx, y0 as f32 + bar as f32 * 0.12, size, [235, 235, 235]);
    }
    sheet
}

/// Writes every image and then the sheet, each atomically; if one fails, the files this
/// run wrote are removed again.
fn write_all(
    paths: &[PathBuf],
    images: &[Image8],
    sheet_path: &Path,
    sheet: &Image8,
) -> Result<()> {
    let (mut written, sheet_path) = (Vec::new(), sheet_path.to_path_buf());
    let all = paths.iter().zip(images).chain([(&sheet_path, sheet)]);
    for (path, image) in all {
        if let Err(e) = save(path, image) {
            written.iter().for_each(|p: &&PathBuf| drop(std::fs::remove_file(p)));
            return Err(e);
        }
        written.push(path);
    }
    Ok(())
}
