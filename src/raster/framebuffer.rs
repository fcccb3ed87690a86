//! The frame: a linear-intensity colour buffer and a depth buffer, stored tile by tile so
//! that tiles can be rendered in parallel with plain `&mut` borrows.
//!
//! Clearing writes no pixel (a deferred clear, as GPUs do it): it marks every tile
//! undrawn, and the first draw call to reach a tile resets its depths to `+∞` then, while
//! the tile is in cache for its triangles ([`Tile::begin_draw`]); a tile no triangle
//! reaches is never written. A pixel at infinite depth, or in an undrawn tile, shows the
//! background whatever its colour entry holds; the colour of an undrawn pixel is written
//! only when transparency is blended over it ([`Tile::resolve_transparency`]). At
//! 1920×1080 this saves writing 8 MiB of depth and 24 MiB of colour per frame.

use super::scratch::Scratch;
use crate::lighting::Rgb;

/// Tile edge length in pixels: the unit of cache locality and of parallelism.
pub const TILE: u32 = 64;

/// One tile of the frame: a rectangle of at most `TILE × TILE` pixels.
#[derive(Clone, Debug)]
pub struct Tile {
    /// Left pixel column.
    pub x0: u32,
    /// Top pixel row.
    pub y0: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear intensities, row-major within the tile; where `depth` is infinite and
    /// `stale` is set, the entry is stale and the pixel shows `background` ([`Tile::colour`]).
    pub color: Vec<Rgb>,
    /// What undrawn pixels show.
    pub background: Rgb,
    /// Whether undrawn pixels' `color` entries are stale (since the last clear).
    pub stale: bool,
    /// Window-space depth in [0, 1] per pixel; `+∞` where nothing was drawn. Meaningful
    /// only if `drawn` ([`Tile::depth_at`]).
    pub depth: Vec<f32>,
    /// Whether a draw call has had a triangle reach this tile since the last clear; if
    /// not, every pixel is undrawn, at depth `+∞`, whatever `depth` holds.
    pub drawn: bool,
    /// Transparent fragments awaiting [`Frame::resolve_transparency`] (the A-buffer).
    pub fragments: Vec<Fragment>,
}

/// A transparent surface's contribution at one pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// The pixel's index within its tile.
    pub pixel: u32,
    /// Window depth.
    pub z: f32,
    /// `I_refl`, the light the surface itself reflects.
    pub colour: Rgb,
    /// `k_t`, its transparency coefficient.
    pub k_t: f32,
}

impl Tile {
    /// The depth of pixel `i`: its entry, or `+∞` in a tile no draw has reached.
    #[inline]
    pub fn depth_at(&self, i: usize) -> f32 {
        if self.drawn {
            self.depth[i]
        } else {
            f32::INFINITY
        }
    }

    /// The colour pixel `i` shows: its entry, or the background if it was never drawn.
    #[inline]
    pub fn colour(&self, i: usize) -> Rgb {
        if self.stale && self.depth_at(i) == f32::INFINITY {
            self.background
        } else {
            self.color[i]
        }
    }

    /// The deferred clear of a tile a draw call reaches: its depths reset to `+∞` if no
    /// draw has reached it since the last clear.
    #[inline]
    pub fn begin_draw(&mut self) {
        if !self.drawn {
            self.depth.fill(f32::INFINITY);
            self.drawn = true;
        }
    }

    /// Writes the background into the entries of undrawn pixels, so that every entry of
    /// `color` is what its pixel shows.
    pub fn materialise(&mut self) {
        if self.stale {
            let drawn = self.drawn;
            for (c, d) in self.color.iter_mut().zip(&self.depth) {
                if !drawn || *d == f32::INFINITY {
                    *c = self.background;
                }
            }
            self.stale = false;
        }
    }

    /// Blends the fragments over the opaque colour, farthest first:
    /// `I = (1 − k_t) I_refl + k_t I_trans`, `I_trans` being what lies behind.
    pub fn resolve_transparency(&mut self) {
        if self.fragments.is_empty() {
            return;
        }
        // I_trans of an undrawn pixel is the background; sorting by (pixel, depth) makes
        // the result independent of submission order.
        self.materialise();
        self.fragments.sort_unstable_by(|a, b| a.pixel.cmp(&b.pixel).then(b.z.total_cmp(&a.z)));
        for f in &self.fragments {
            let i = f.pixel as usize;
            self.color[i] = f.colour * (1.0 - f.k_t) + self.color[i] * f.k_t;
        }
        self.fragments.clear();
    }
}

/// A frame of `width × height` pixels (row 0 at the top), held as tiles.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Number of tile columns.
    pub tiles_x: u32,
    /// Number of tile rows.
    pub tiles_y: u32,
    /// The tiles, row of tiles after row of tiles.
    pub tiles: Vec<Tile>,
    /// The draw calls' setup buffers, kept for the next frame drawn into this one.
    pub scratch: Scratch,
    /// Whether wide shaders are driven pixel by pixel ([`TriangleShader::shade`]) rather
    /// than [`crate::simd::LANES`] pixels at a time: the scalar path the wide one is
    /// tested against. A run-time choice, so each shader's pipeline is compiled once.
    ///
    /// [`TriangleShader::shade`]: super::TriangleShader::shade
    pub pixel_by_pixel: bool,
}

impl Frame {
    /// A frame cleared to `background` and infinite depth.
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
        let tiles = (0..tiles_y)
            .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
            .map(|(tx, ty)| {
                let (x0, y0) = (tx * TILE, ty * TILE);
                let (w, h) = (TILE.min(width - x0), TILE.min(height - y0));
                let n = (w * h) as usize;
                Tile {
                    x0,
                    y0,
                    width: w,
                    height: h,
                    color: vec![background; n],
                    background,
                    stale: false,
                    depth: vec![f32::INFINITY; n],
                    drawn: false,
                    fragments: Vec::new(),
                }
            })
            .collect();
        let scratch = Scratch::default();
        Frame { width, height, tiles_x, tiles_y, tiles, scratch, pixel_by_pixel: false }
    }

    /// Clears every pixel to `background` and infinite depth, reusing the memory and
    /// writing no pixel (see the module's comment).
    pub fn clear(&mut self, background: Rgb) {
        for t in &mut self.tiles {
            t.background = background;
            t.stale = true;
            t.drawn = false;
            t.fragments.clear();
        }
    }

    fn locate(&self, col: u32, row: u32) -> (&Tile, usize) {
        let tile = &self.tiles[((row / TILE) * self.tiles_x + col / TILE) as usize];
        (tile, ((row - tile.y0) * tile.width + (col - tile.x0)) as usize)
    }

    /// The colour at pixel (col, row).
    pub fn at(&self, col: u32, row: u32) -> Rgb {
        let (tile, i) = self.locate(col, row);
        tile.colour(i)
    }

    /// The depth at pixel (col, row).
    pub fn depth_at(&self, col: u32, row: u32) -> f32 {
        let (tile, i) = self.locate(col, row);
        tile.depth_at(i)
    }

    /// Blends every tile's transparent fragments (see [`Tile::resolve_transparency`]).
    pub fn resolve_transparency(&mut self) {
        use rayon::prelude::*;
        self.tiles.par_iter_mut().for_each(Tile::resolve_transparency);
    }

    /// The colours row-major, row 0 at the top.
    pub fn pixels(&self) -> Vec<Rgb> {
        self.gather(Tile::colour)
    }

    /// The depths row-major, row 0 at the top.
    pub fn depths(&self) -> Vec<f32> {
        self.gather(Tile::depth_at)
    }

    /// `value(tile, i)` of every pixel (`i` its index in the tile), row-major, row 0 at
    /// the top: what [`Frame::pixels`] and [`Frame::depths`] are made by.
    pub fn gather<T: Copy + Default + Send>(
        &self,
        value: impl Fn(&Tile, usize) -> T + Sync,
    ) -> Vec<T> {
        let mut out = vec![T::default(); self.width as usize * self.height as usize];
        self.fill_rows(&mut out, 1, |tile, r, row| {
            let first = r * tile.width as usize;
            row.iter_mut().enumerate().for_each(|(c, o)| *o = value(tile, first + c));
        });
        out
    }

    /// Fills `out`, row-major with `per_pixel` values a pixel, one tile row at a time:
    /// `fill(tile, r, row)` writes the values of the tile's row `r` into `row` (its
    /// `tile.width · per_pixel` entries). Bands of tile rows in parallel; called once a
    /// tile row, so the per-pixel loop is the caller's own (and vectorises).
    pub fn fill_rows<T: Send>(
        &self,
        out: &mut [T],
        per_pixel: usize,
        fill: impl Fn(&Tile, usize, &mut [T]) + Sync,
    ) {
        use rayon::prelude::*;
        let width = self.width as usize * per_pixel;
        assert_eq!(out.len(), width * self.height as usize, "one entry per pixel value");
        // One band of tile rows at a time: the tiles of a band fill disjoint rows.
        let bands = out.par_chunks_mut((width * TILE as usize).max(1));
        bands.zip(self.tiles.par_chunks(self.tiles_x.max(1) as usize)).for_each(|(band, tiles)| {
            for tile in tiles {
                for r in 0..tile.height as usize {
                    let start = r * width + tile.x0 as usize * per_pixel;
                    fill(tile, r, &mut band[start..start + tile.width as usize * per_pixel]);
                }
            }
        });
    }
}
