//! Displaying light intensities on a bilevel device: the halftone patterns of every
//! level ([`HalftonePattern`], 2 × 2 and 3 × 3), and an intensity ramp through the
//! display stage's halftone and dither methods ([`display::apply`]).

use super::canvas::{canvas, centred, fill, stack};
use crate::display::{self, halftone::HalftonePattern, DisplaySpec, MethodKind};
use crate::lighting::Rgb;
use crate::output::Image8;

/// The halftone pattern of each level of an `n × n` cell on a bilevel device, each cell
/// magnified to `cell` pixels a side with its level below, in one labelled row.
fn pattern_row(n: u32, cell: u32) -> anyhow::Result<Image8> {
    let pattern = HalftonePattern::new(n)?;
    let levels = pattern.level_count(2);
    let (gap, block) = (cell / 3, cell / n);
    let mut out = canvas(levels * (cell + gap) + gap, cell + 62, [255; 3]);
    let cx = out.width as f32 / 2.0;
    centred(&mut out, &format!("{n} × {n} cells: {levels} levels"), cx, 4.0, 15.0);
    for s in 0..levels {
        let x0 = gap + s * (cell + gap);
        fill(&mut out, (x0 - 1, 27), (block * n + 2, block * n + 2), [120; 3]);
        for (i, &on) in pattern.cell(s).iter().enumerate() {
            let (a, b) = (i as u32 / n, i as u32 % n);
            let rgb = if on > 0 { [255; 3] } else { [0; 3] };
            fill(&mut out, (x0 + b * block, 28 + a * block), (block, block), rgb);
        }
        centred(&mut out, &s.to_string(), (x0 + cell / 2) as f32, (cell + 34) as f32, 14.0);
    }
    Ok(out)
}

/// The halftone patterns of every level, 2 × 2 and 3 × 3, bilevel pixels.
pub fn halftone_patterns(scale: f32) -> anyhow::Result<Image8> {
    let cell = ((54.0 * scale) as u32).max(18) / 6 * 6;
    let rows = [pattern_row(2, cell)?, pattern_row(3, cell)?];
    let width = rows.iter().map(|r| r.width).max().unwrap_or(1);
    let mut head = canvas(width, 34, [255; 3]);
    let title = "Halftone patterns for each intensity level";
    centred(&mut head, title, width as f32 / 2.0, 8.0, 18.0);
    let [two, three] = rows;
    Ok(stack(&[head, two, three]))
}

/// A linear intensity ramp from 0 to 1, `width × height`.
fn ramp(width: u32, height: u32) -> Vec<Rgb> {
    let step = |x: u32| x as f32 / (width - 1).max(1) as f32;
    (0..height).flat_map(|_| (0..width).map(|x| Rgb::new(step(x), step(x), step(x)))).collect()
}

/// The ramp through the display stage `spec` (a halftone's cells make it `n` times
/// larger, so its ramp is `n` times narrower), as RGB.
fn displayed(spec: &DisplaySpec, (w, h): (u32, u32), n: u32) -> anyhow::Result<Image8> {
    let image = display::apply(spec, w / n, h / n, &ramp(w / n, h / n))?;
    Ok(crate::output::to_rgb(image))
}

/// A labelled band: `label` above `image`, which is framed in grey (its white end
/// would vanish into the page).
fn band(label: &str, image: Image8) -> Image8 {
    let mut framed = canvas(image.width + 4, image.height + 4, [128; 3]);
    crate::output::blit(&mut framed, &image, 2, 2);
    let image = framed;
    let mut head = canvas(image.width + 20, 24, [255; 3]);
    let cx = head.width as f32 / 2.0;
    centred(&mut head, label, cx, 4.0, 14.0);
    stack(&[head, image])
}

/// An intensity ramp 0 → 1 on 256 levels, then on a bilevel device by ordered dither
/// (Bayer 4 × 4), Floyd–Steinberg error diffusion and 3 × 3 halftone cells.
pub fn dithered_ramp(scale: f32) -> anyhow::Result<Image8> {
    let size = (((600.0 * scale) as u32).max(120) / 6 * 6, ((48.0 * scale) as u32).max(18) / 3 * 3);
    let spec =
        |method, bayer, pattern| DisplaySpec { method, bayer, pattern, ..DisplaySpec::default() };
    let bands = [
        ("linear ramp, 256 levels", displayed(&DisplaySpec::default(), size, 1)?),
        (
            "ordered dither, Bayer 4 × 4, 2 levels",
            displayed(&spec(MethodKind::Ordered, Some(4), None), size, 1)?,
        ),
        (
            "Floyd–Steinberg error diffusion, 2 levels",
            displayed(&spec(MethodKind::FloydSteinberg, None, None), size, 1)?,
        ),
        (
            "halftone 3 × 3 cells, 2 levels",
            displayed(&spec(MethodKind::Halftone, None, Some(3)), size, 3)?,
        ),
    ];
    let mut head = canvas(size.0 + 20, 34, [255; 3]);
    let cx = head.width as f32 / 2.0;
    centred(&mut head, "A ramp of intensities on a bilevel display", cx, 8.0, 18.0);
    let mut parts = vec![head];
    parts.extend(bands.into_iter().map(|(label, image)| band(label, image)));
    Ok(stack(&parts))
}
