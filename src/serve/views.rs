//! The explorer's images, each the command line's own pipeline — the renderer, then the
//! display stage ([`crate::display::apply`]) — so the page shows what `illum render` of
//! the exported TOML writes:
//!
//! - [`image`]: the scene as it is (its method, renderer and display), at `1/scale` of
//!   its size for the ray tracer's progressive refinement;
//! - [`methods`]: flat | Gouraud | Phong | fast Phong in one row;
//! - [`diff`]: `|A − B| · gain` of two methods through a colour scale, with the largest
//!   and mean difference;
//! - [`profile`]: one row's linear intensities under Gouraud and Phong.

use super::ApiError;
use crate::display;
use crate::lighting::Rgb;
use crate::output::Image8;
use crate::raster::Frame;
use crate::scene::{Renderer, Scene, Shading};
use crate::shade::environment::EnvMaps;
use crate::shade::{render_into, Request};
use crate::shadow::ShadowMaps;
use crate::trace;
use std::cell::RefCell;

/// An image for the page: RGBA8, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgba {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub data: Vec<u8>,
}

impl Rgba {
    /// An image of one colour.
    fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Rgba {
        let data = rgba.repeat(width as usize * height as usize);
        Rgba { width, height, data }
    }

    /// The display stage's output (grey or RGB) with opaque alpha.
    pub fn from_image(image: &Image8) -> Rgba {
        let channels = image.channels as usize;
        let data = image
            .data
            .chunks_exact(channels)
            .flat_map(|px| match px {
                [g] => [*g, *g, *g, 255],
                _ => [px[0], px[1], px[2], 255],
            })
            .collect();
        Rgba { width: image.width, height: image.height, data }
    }

    /// Copies `src` here with its top-left corner at column `x0`.
    fn blit(&mut self, src: &Rgba, x0: u32) {
        let row = src.width as usize * 4;
        for r in 0..src.height.min(self.height) as usize {
            let d = (r * self.width as usize + x0 as usize) * 4;
            self.data[d..d + row].copy_from_slice(&src.data[r * row..(r + 1) * row]);
        }
    }
}

/// The scene's linear intensities, by its renderer (the rasterizer with `maps` and, if
/// given, the mirrors' environment maps `envs`).
pub fn linear(
    scene: &Scene,
    maps: &ShadowMaps,
    envs: Option<&EnvMaps>,
) -> Result<Vec<Rgb>, ApiError> {
    let bad = |e: crate::scene::InvalidScene| ApiError::bad(e.to_string());
    match scene.render.renderer {
        Renderer::Raster => {
            let request = Request { maps: Some(maps), envs, ..Request::default() };
            with_frame(|frame| {
                render_into(frame, scene, &request).map_err(bad)?;
                Ok(frame.pixels())
            })
        }
        Renderer::Raytrace => trace::render(scene, false).map_err(bad),
    }
}

/// The largest frame a pool thread keeps between requests, in pixels (16 bytes each).
const KEPT_FRAME_PIXELS: u32 = 1 << 22;

thread_local! {
    /// This pool thread's last frame: the next render of the same size reuses it rather
    /// than allocating (and faulting in) 16 bytes a pixel again.
    static FRAME: RefCell<Frame> = RefCell::new(Frame::new(0, 0, Rgb::ZERO));
}

/// `f` with this thread's frame, which is dropped afterwards if larger than
/// [`KEPT_FRAME_PIXELS`]. A render that waits in one of rayon's joins may have another
/// request's render run on the same thread: that one, finding the frame in use, gets a
/// new frame of its own.
fn with_frame<T>(f: impl FnOnce(&mut Frame) -> T) -> T {
    FRAME.with(|cell| match cell.try_borrow_mut() {
        Ok(mut frame) => {
            let out = f(&mut frame);
            if frame.width.saturating_mul(frame.height) > KEPT_FRAME_PIXELS {
                *frame = Frame::new(0, 0, Rgb::ZERO);
            }
            out
        }
        Err(_) => f(&mut Frame::new(0, 0, Rgb::ZERO)),
    })
}

/// The display stage of the scene on `pixels`.
pub fn displayed(scene: &Scene, pixels: &[Rgb]) -> Result<Image8, ApiError> {
    let (w, h) = (scene.image.width, scene.image.height);
    display::apply(&scene.display, w, h, pixels).map_err(|e| ApiError::bad(e.to_string()))
}

/// The scene as `illum render` draws it, at `1/scale` of its size in each direction.
pub fn image(scene: &Scene, maps: &ShadowMaps, scale: u32) -> Result<Rgba, ApiError> {
    image_from(scene, scale, |s| linear(s, maps, None).map(std::sync::Arc::new))
}

/// As [`image`], the linear intensities shared (kept by the explorer's cache).
pub fn image_from(
    scene: &Scene,
    scale: u32,
    linear: impl FnOnce(&Scene) -> Result<std::sync::Arc<Vec<Rgb>>, ApiError>,
) -> Result<Rgba, ApiError> {
    if scale <= 1 {
        return Ok(Rgba::from_image(&displayed(scene, &linear(scene)?)?));
    }
    let mut small = scene.clone();
    small.image.width = scene.image.width.div_ceil(scale);
    small.image.height = scene.image.height.div_ceil(scale);
    Ok(Rgba::from_image(&displayed(&small, &linear(&small)?)?))
}

/// One method's displayed image (the rasterizer, whatever the scene's renderer).
fn method_image(scene: &Scene, maps: &ShadowMaps, method: Shading) -> Result<Image8, ApiError> {
    let mut scene = scene.with_shading(method);
    scene.render.renderer = Renderer::Raster;
    displayed(&scene, &linear(&scene, maps, None)?)
}

/// The gap between the cells of [`methods`], in pixels.
pub const GAP: u32 = 4;

/// Flat | Gouraud | Phong | fast Phong of the scene in one row, [`GAP`] pixels apart.
pub fn methods(scene: &Scene, maps: &ShadowMaps) -> Result<Rgba, ApiError> {
    let cells = Shading::ALL.map(|m| method_image(scene, maps, m).map(|i| Rgba::from_image(&i)));
    let cells = cells.into_iter().collect::<Result<Vec<_>, _>>()?;
    let (w, h) = (cells[0].width, cells[0].height);
    let mut row = Rgba::filled(4 * w + 3 * GAP, h, [24, 24, 24, 255]);
    for (k, cell) in cells.iter().enumerate() {
        row.blit(cell, k as u32 * (w + GAP));
    }
    Ok(row)
}

/// `|A − B|` of two methods' displayed images: the colour-scaled map (the largest channel
/// difference times `gain`), and the largest and mean difference in 1/255.
pub fn diff(
    scene: &Scene,
    maps: &ShadowMaps,
    (a, b): (Shading, Shading),
    gain: f32,
) -> Result<(Rgba, f32, f32), ApiError> {
    let (ia, ib) = (method_image(scene, maps, a)?, method_image(scene, maps, b)?);
    let c = ia.channels as usize;
    let d: Vec<u8> = (ia.data.chunks_exact(c).zip(ib.data.chunks_exact(c)))
        .map(|(p, q)| p.iter().zip(q).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0))
        .collect();
    let max = d.iter().copied().max().unwrap_or(0) as f32;
    let mean = d.iter().map(|&x| x as f64).sum::<f64>() / d.len().max(1) as f64;
    let data = d.iter().flat_map(|&x| heat(x as f32 * gain / 255.0)).collect();
    Ok((Rgba { width: ia.width, height: ia.height, data }, max, mean as f32))
}

/// The difference map's colour scale at `t` (clamped to [0, 1]): black → blue → red →
/// yellow → white, in four equal steps.
pub fn heat(t: f32) -> [u8; 4] {
    const STOPS: [[f32; 3]; 5] =
        [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]];
    let x = t.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f32;
    let channel = |i: usize| STOPS[k][i] + (STOPS[k + 1][i] - STOPS[k][i]) * f;
    let [r, g, b] = [0, 1, 2].map(|i| (channel(i) * 255.0).round() as u8);
    [r, g, b, 255]
}

/// One row's linear intensities under Gouraud and under Phong.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Profile {
    /// The row (0 at the top).
    pub row: u32,
    /// The image width: the number of samples of each method.
    pub width: u32,
    /// Gouraud's intensities, `[R, G, B]` per column.
    pub gouraud: Vec<[f32; 3]>,
    /// Phong's.
    pub phong: Vec<[f32; 3]>,
}

/// The profile of `row` (the rasterizer, before the display stage).
pub fn profile(scene: &Scene, maps: &ShadowMaps, row: u32) -> Result<Profile, ApiError> {
    let (w, h) = (scene.image.width, scene.image.height);
    if row >= h {
        return Err(ApiError::bad(format!("row: must be in 0..{h}, got {row}")));
    }
    let of = |method| -> Result<Vec<[f32; 3]>, ApiError> {
        let mut scene = scene.with_shading(method);
        scene.render.renderer = Renderer::Raster;
        let pixels = linear(&scene, maps, None)?;
        let start = (row * w) as usize;
        Ok(pixels[start..start + w as usize].iter().map(|p| p.to_array()).collect())
    };
    Ok(Profile { row, width: w, gouraud: of(Shading::Gouraud)?, phong: of(Shading::Phong)? })
}
