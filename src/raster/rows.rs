//! The covered pixels of several rows of one triangle packed into full groups of
//! [`LANES`] ([`TriangleShader::takes_rows`]). Within a tile a triangle's rows hold about ten
//! covered pixels each (the 5k benchmark sphere's hold 8 a group of 16 on average), so a
//! group shaded a row at a time leaves half its lanes idle; the per-pixel model, the
//! dearest part of a Phong pixel, is then paid twice over.
//!
//! Each row's covered pixels are depth-tested and their depths written as the row is
//! walked; the pixels that pass take the next free lanes of the group, a row's run split
//! between two groups where it does not fit, and a full group is shaded at once with each
//! lane's interpolants formed from the group's first pixel by the plane's `∂/∂x` and
//! `∂/∂y` ([`Offsets`]). The groups never mix triangles: the last one is shaded before the
//! next triangle is drawn, so every pixel's colour is written in the order the pixels
//! are drawn, as on the path that shades row by row.

use super::{Plane, Tile, TriangleShader};
use crate::lighting::Rgb;
use crate::simd::{F32s, Mask, Vec3s, LANES};
use glam::Vec3;

/// Where the lanes of a group lie: lane `k` at `dx[k]` columns right of and `dy[k]` rows
/// below the pixel whose centre is `(x, y)` (the group's first pixel, where its cursor is).
#[derive(Clone, Copy)]
pub struct Offsets {
    /// The first pixel's centre, in frame pixels.
    pub x: f32,
    /// The first pixel's centre, row.
    pub y: f32,
    /// Columns right of the first pixel, per lane (whole numbers).
    pub dx: F32s,
    /// Rows below it, per lane (whole numbers).
    pub dy: F32s,
}

impl Offsets {
    /// A plane's value in every lane, `c + dx ∂v/∂x + dy ∂v/∂y`, from its value `c` at the
    /// first pixel.
    #[inline(always)]
    pub fn plane(&self, c: f32, p: &Plane<f32>) -> F32s {
        self.at(c, p.a, p.b)
    }

    /// [`Offsets::plane`] of a vector-valued plane, component by component.
    #[inline(always)]
    pub fn plane3(&self, c: Vec3, p: &Plane<Vec3>) -> Vec3s {
        let (a, b) = (p.a, p.b);
        Vec3s { x: self.at(c.x, a.x, b.x), y: self.at(c.y, a.y, b.y), z: self.at(c.z, a.z, b.z) }
    }

    /// `c + dx a + dy b` in every lane.
    #[inline(always)]
    fn at(&self, c: f32, a: f32, b: f32) -> F32s {
        F32s::splat(c) + self.dx * F32s::splat(a) + self.dy * F32s::splat(b)
    }

    /// Lane `k`'s pixel centre.
    #[inline]
    pub fn centre(&self, k: usize) -> (f32, f32) {
        (self.x + self.dx.to_array()[k], self.y + self.dy.to_array()[k])
    }
}

/// [`TriangleShader::shade_rows`] lane by lane: each lane's own cursor
/// ([`TriangleShader::cursor`] at its pixel) and [`TriangleShader::shade`]; the default,
/// for a shader without a wide form of it (the wide forms are tested against the frame
/// drawn pixel by pixel).
#[inline]
pub fn shade_rows_lanes<S: TriangleShader + ?Sized>(
    shader: &S,
    setup: &S::Setup,
    at: &Offsets,
    mask: Mask,
) -> Vec3s {
    let mut out = [Rgb::ZERO; LANES];
    for (k, o) in out.iter_mut().enumerate().filter(|(k, _)| mask.test(*k)) {
        let (x, y) = at.centre(k);
        *o = shader.shade(setup, &shader.cursor(setup, x, y));
    }
    Vec3s::from_lanes(out)
}

/// One triangle's passing pixels in a tile, packed into a group of [`LANES`] lanes.
pub(super) struct RowGroup<C> {
    /// The cursor on the group's first pixel, and that pixel's column and row in the tile.
    origin: Option<(C, u32, u32)>,
    runs: [Run; LANES],
    count: usize,
    used: usize,
    passing: u32,
}

/// A run of a row's pixels in consecutive lanes of a group.
#[derive(Clone, Copy, Default)]
struct Run {
    /// The tile index lane 0 would have: the run's first pixel's, less its first lane.
    base: usize,
    /// The run's passing lanes.
    pass: u32,
    /// Its lanes.
    lanes: u32,
    /// Lane 0's column and the run's row, from the group's first pixel.
    dx: f32,
    dy: f32,
}

impl<C: Copy> RowGroup<C> {
    /// An empty group.
    pub fn new() -> Self {
        RowGroup { origin: None, runs: [Run::default(); LANES], count: 0, used: 0, passing: 0 }
    }

    /// The lanes still free.
    #[inline(always)]
    pub fn free(&self) -> usize {
        LANES - self.used
    }

    /// Adds a run of `n ≤ free()` pixels of a row, the first at tile index `i`, column and
    /// row `at` in the tile, of which those of `pass` (bit `j`: pixel `i + j`) passed;
    /// `cursor()` gives the cursor on its first pixel, asked only if the group is empty.
    // The lanes' offsets are kept per run and put together in registers when the group is
    // shaded: blended into vectors held in memory, each masked store stalled the next
    // run's load of them (a masked store is not forwarded to a load), a fifth of the time.
    #[inline(always)]
    pub fn add(
        &mut self,
        cursor: impl FnOnce() -> C,
        i: usize,
        at: (u32, u32),
        n: usize,
        pass: u32,
    ) {
        let (_, x0, y0) = *self.origin.get_or_insert_with(|| (cursor(), at.0, at.1));
        let o = self.used;
        // `i ≥ o`: a run in the group's first row follows its `o` lanes of that row; one in
        // the next row lies a tile row, at least as many pixels as the row before gave
        // lanes, past the group's start; one in a later row at least two tile rows
        // (`2 width ≥ LANES`: the wide path's rows are `LANES/2` pixels or more).
        let base = i.checked_sub(o).expect("a run's lane 0 lies within the tile");
        self.runs[self.count] = Run {
            base,
            pass: pass << o,
            lanes: ((1 << n) - 1) << o,
            dx: (at.0 as i32 - x0 as i32 - o as i32) as f32,
            dy: (at.1 - y0) as f32,
        };
        self.count += 1;
        self.used += n;
        self.passing |= pass << o;
    }

    /// Shades the group, if it holds any pixel, writes its colours and empties it.
    #[inline(always)]
    pub fn shade<S: TriangleShader<Cursor = C>>(
        &mut self,
        tile: &mut Tile,
        shader: &S,
        setup: &S::Setup,
    ) {
        if let Some((cursor, x0, y0)) = self.origin.take() {
            let runs = &self.runs[..self.count];
            let (mut dx, mut dy) = (F32s::splat(0.0), F32s::splat(0.0));
            for run in runs {
                let lanes = Mask::from_bits(run.lanes);
                dx = lanes.select(F32s::lane_index() + F32s::splat(run.dx), dx);
                dy = lanes.select(F32s::splat(run.dy), dy);
            }
            let at =
                Offsets { x: (tile.x0 + x0) as f32 + 0.5, y: (tile.y0 + y0) as f32 + 0.5, dx, dy };
            let colours = shader.shade_rows(setup, &cursor, &at, Mask::from_bits(self.passing));
            runs.iter().for_each(|run| colours.store_where(&mut tile.color[run.base..], run.pass));
        }
        (self.count, self.used, self.passing) = (0, 0, 0);
    }
}
