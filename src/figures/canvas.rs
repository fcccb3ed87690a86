//! Raster figures put together from images: a white RGB canvas, filled rectangles,
//! labels in the bundled font, and a labelled row of images (panels side by side).

use crate::output::text::{draw_text, text_width};
use crate::output::{blit, Image8};

/// The label height of a panel's caption bar, in pixels.
pub const LABEL: u32 = 22;

/// A `width × height` RGB image of one colour.
pub fn canvas(width: u32, height: u32, rgb: [u8; 3]) -> Image8 {
    let data = (0..width as usize * height as usize).flat_map(|_| rgb).collect();
    Image8 { width, height, channels: 3, data }
}

/// Fills the rectangle at `(x, y)`, `w × h` pixels, clipped to the image.
pub fn fill(image: &mut Image8, (x, y): (u32, u32), (w, h): (u32, u32), rgb: [u8; 3]) {
    for row in y..(y + h).min(image.height) {
        for col in x..(x + w).min(image.width) {
            let i = ((row * image.width + col) * 3) as usize;
            image.data[i..i + 3].copy_from_slice(&rgb);
        }
    }
}

/// `text` centred on `cx` with its top at `y`, `size` pixels high, black.
pub fn centred(image: &mut Image8, text: &str, cx: f32, y: f32, size: f32) {
    let x = (cx - text_width(text, size) / 2.0).max(0.0);
    draw_text(image, text, x, y, size, [20, 20, 20]);
}

/// The RGB `panels` in a row under `title`, each captioned below, on white.
pub fn row(title: &str, panels: &[(String, Image8)]) -> Image8 {
    let gap = 8;
    let width = panels.iter().map(|(_, p)| p.width + gap).sum::<u32>() + gap;
    let height = panels.iter().map(|(_, p)| p.height).max().unwrap_or(0);
    let top = 34;
    let mut out = canvas(width.max(200), top + height + LABEL + gap, [255; 3]);
    let cx = out.width as f32 / 2.0;
    centred(&mut out, title, cx, 8.0, 18.0);
    let mut x = gap;
    for (caption, panel) in panels {
        blit(&mut out, panel, x, top);
        centred(&mut out, caption, (x + panel.width / 2) as f32, (top + height + 3) as f32, 14.0);
        x += panel.width + gap;
    }
    out
}

/// `images` stacked top to bottom (RGB, each as wide as the widest), on white.
pub fn stack(images: &[Image8]) -> Image8 {
    let width = images.iter().map(|i| i.width).max().unwrap_or(1);
    let height = images.iter().map(|i| i.height).sum::<u32>().max(1);
    let mut out = canvas(width, height, [255; 3]);
    let mut y = 0;
    for image in images {
        blit(&mut out, image, (width - image.width) / 2, y);
        y += image.height;
    }
    out
}
