//! The draw call: triangle setup and binning in parallel chunks, then every tile
//! rasterized in parallel, each walking its bins in submission order.

use super::clip::{clip_triangle, outcode, ClipVertex};
use super::edge::{area2, snap, Edges, HALF, ONE};
use super::framebuffer::Fragment;
use super::gather::Gathered;
use super::phases::{self, Phase};
use super::rows::RowGroup;
use super::span::Steps;
use super::{Frame, Gradients, Plane, ScreenTriangle, ScreenVertex, Tile, TriangleShader, TILE};
use crate::simd::{prefetch_for_write, F32s, Mask, Vec3s, LANES};
use glam::{Vec2, Vec4};
use rayon::prelude::*;
use std::time::Instant;

/// Which triangles are dropped by their facing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// Draw both sides.
    None,
    /// Drop triangles facing away from the viewer.
    Back,
}

/// A triangle after setup: its edge functions, pixel bounds, depth plane and shader data.
struct Prepared<S> {
    edges: Edges,
    /// Inclusive pixel bounds `[col0, row0, col1, row1]`, within the frame.
    bounds: [u32; 4],
    depth: Plane<f32>,
    setup: S,
}

/// The triangles of one chunk of the input and, per tile, which of them touch it.
struct Chunk<S> {
    tris: Vec<Prepared<S>>,
    /// The rows of tiles its triangles touch, `rows.0..rows.1`: the bins cover only these,
    /// so a small object costs its own tiles, not the whole frame's.
    rows: (usize, usize),
    bin_start: Vec<u32>,
    bin: Vec<u32>,
}

impl<S> Default for Chunk<S> {
    fn default() -> Self {
        Chunk { tris: Vec::new(), rows: (0, 0), bin_start: Vec::new(), bin: Vec::new() }
    }
}

impl<S> Chunk<S> {
    /// The triangles touching tile `tile`, whose row is `row` (of `tiles_x` tiles).
    fn in_tile(&self, tile: usize, row: usize, tiles_x: usize) -> &[u32] {
        if row < self.rows.0 || row >= self.rows.1 {
            return &[];
        }
        let local = tile - self.rows.0 * tiles_x;
        &self.bin[self.bin_start[local] as usize..self.bin_start[local + 1] as usize]
    }
}

/// Fixed frame facts the setup needs.
#[derive(Clone, Copy)]
struct Viewport {
    width: u32,
    height: u32,
    tiles_x: u32,
}

/// Rasterizes `triangles` (indices into `clip`, clip-space vertex positions) into `frame`
/// with `shader`, depth-tested against what the frame holds.
pub fn draw<S: TriangleShader>(
    frame: &mut Frame,
    shader: &S,
    clip: &[Vec4],
    triangles: &[[u32; 3]],
    cull: Cull,
) {
    draw_into(frame, shader, clip, triangles, cull, Sink::Opaque);
}

/// Rasterizes `triangles` into `frame`'s depth alone (a shadow map): the depth test and
/// write of [`draw`], the colour left as it is — the 12 bytes a pixel a depth map never
/// reads are never written (nor, in a new frame, faulted in).
pub fn draw_depth<S: TriangleShader>(
    frame: &mut Frame,
    shader: &S,
    clip: &[Vec4],
    triangles: &[[u32; 3]],
    cull: Cull,
) {
    draw_into(frame, shader, clip, triangles, cull, Sink::Depth);
}

/// Rasterizes transparent `triangles` with transparency coefficient `k_t`: every fragment
/// nearer than the opaque surface is kept (an A-buffer), for
/// [`Frame::resolve_transparency`] to blend in depth order whatever the submission order.
pub fn draw_transparent<S: TriangleShader>(
    frame: &mut Frame,
    shader: &S,
    clip: &[Vec4],
    triangles: &[[u32; 3]],
    cull: Cull,
    k_t: f32,
) {
    draw_into(frame, shader, clip, triangles, cull, Sink::Fragments { k_t });
}

/// Where covered pixels go.
#[derive(Clone, Copy)]
enum Sink {
    /// Depth-tested writes of colour and depth.
    Opaque,
    /// Depth-tested writes of depth alone.
    Depth,
    /// Fragments kept for blending (depth-tested against the opaque depth, not written).
    Fragments { k_t: f32 },
}

fn draw_into<S: TriangleShader>(
    frame: &mut Frame,
    shader: &S,
    clip: &[Vec4],
    triangles: &[[u32; 3]],
    cull: Cull,
    sink: Sink,
) {
    let vp = Viewport { width: frame.width, height: frame.height, tiles_x: frame.tiles_x };
    // The buffers of the last draw call with this shader type, refilled in place.
    let mut scratch = std::mem::take(&mut frame.scratch);
    let mut projected: Vec<Projected> = scratch.take();
    let start = Instant::now();
    project(clip, vp, &mut projected);
    let start = phases::record(Phase::Project, start);
    let chunk_len = (triangles.len() / (rayon::current_num_threads() * 8)).clamp(256, 16384);
    let mut chunks: Vec<Chunk<S::Setup>> = scratch.take();
    chunks.resize_with(triangles.len().div_ceil(chunk_len), Chunk::default);
    for_each_in_parallel(&mut chunks, &|c, chunk| {
        let tris = &triangles[c * chunk_len..((c + 1) * chunk_len).min(triangles.len())];
        let first = (c * chunk_len) as u32;
        prepare_chunk(chunk, shader, clip, &projected, (tris, first), cull, vp);
    });
    let start = phases::record(Phase::Setup, start);
    // The reference path tests every pixel of the triangle's box against its edges; the
    // fast paths find each row's covered pixels first ([`super::span`]).
    let path = match frame.pixel_by_pixel {
        true => Path::Reference,
        false if S::WIDE => Path::Wide,
        false => Path::Covered,
    };
    let gather = S::GATHER && path == Path::Wide && matches!(sink, Sink::Opaque);
    let tiles_x = frame.tiles_x as usize;
    let (first_row, end_row) = (chunks.iter().filter(|c| c.rows.0 < c.rows.1))
        .fold((usize::MAX, 0), |(lo, hi), c| (lo.min(c.rows.0), hi.max(c.rows.1)));
    if first_row < end_row {
        let band = &mut frame.tiles[first_row * tiles_x..end_row * tiles_x];
        for_each_in_parallel(band, &|i, tile| {
            let (t, row) = (first_row * tiles_x + i, first_row + i / tiles_x);
            let mut tris = chunks
                .iter()
                .flat_map(|c| c.in_tile(t, row, tiles_x).iter().map(|&k| &c.tris[k as usize]))
                .peekable();
            if tris.peek().is_some() {
                tile.begin_draw();
            }
            if gather {
                let mut gathered = Gathered::new();
                tris.for_each(|tri| raster_triangle(tile, tri, shader, path, &mut gathered));
                gathered.shade(tile, shader);
            } else {
                tris.for_each(|tri| raster_triangle(tile, tri, shader, path, &mut Direct(sink)));
            }
        });
    }
    phases::record(Phase::Raster, start);
    scratch.give(chunks);
    scratch.give(projected);
    frame.scratch = scratch;
}

/// `f(i, &mut items[i])` for every item, in parallel. `f` is called through a pointer,
/// once per item (a chunk of triangles, a tile), so the parallel machinery is compiled
/// once per item type rather than once per shader — the pipeline is instantiated for
/// every shader, and rayon's generics were a quarter of the library's code.
fn for_each_in_parallel<T: Send>(items: &mut [T], f: &(dyn Fn(usize, &mut T) + Sync)) {
    items.par_iter_mut().enumerate().for_each(|(i, item)| f(i, item));
}

/// Every vertex projected once (not generic: shared by every shader's pipeline).
fn project(clip: &[Vec4], vp: Viewport, projected: &mut Vec<Projected>) {
    clip.par_iter().map(|&v| Projected::new(v, vp)).collect_into_vec(projected);
}

/// A vertex projected once per draw: its outcode and, when it needs no clipping, its
/// snapped screen position, depth and `1/w` (shared by all its triangles).
#[derive(Clone, Copy)]
struct Projected {
    code: u8,
    fixed: (i32, i32),
    z: f32,
    inv_w: f32,
}

/// Outcode bit marking a non-finite vertex (its triangles are skipped).
const INVALID: u8 = 0x80;

impl Projected {
    fn new(c: Vec4, vp: Viewport) -> Self {
        if !c.is_finite() {
            return Projected { code: INVALID, fixed: (0, 0), z: 0.0, inv_w: 0.0 };
        }
        let code = outcode(c);
        if code != 0 {
            return Projected { code, fixed: (0, 0), z: 0.0, inv_w: 0.0 };
        }
        let (sv, (x, y)) = to_screen(c, glam::Vec3::ZERO, vp);
        Projected { code, fixed: (x as i32, y as i32), z: sv.z, inv_w: sv.inv_w }
    }

    /// The screen vertex with barycentric weights `bary` and its fixed-point position.
    #[inline]
    fn screen(&self, bary: glam::Vec3) -> (ScreenVertex, (i64, i64)) {
        let q = 1.0 / ONE as f32;
        let (x, y) = self.fixed;
        let v =
            ScreenVertex { x: x as f32 * q, y: y as f32 * q, z: self.z, inv_w: self.inv_w, bary };
        (v, (x as i64, y as i64))
    }
}

/// Sets up the triangles `tris` (the first being number `first` of the draw call) into
/// `chunk`, reusing its memory.
fn prepare_chunk<S: TriangleShader>(
    chunk: &mut Chunk<S::Setup>,
    shader: &S,
    clip: &[Vec4],
    projected: &[Projected],
    (tris, first): (&[[u32; 3]], u32),
    cull: Cull,
    vp: Viewport,
) {
    let prepared = &mut chunk.tris;
    prepared.clear();
    prepared.reserve(tris.len());
    let mut polygon = Vec::with_capacity(9);
    for (i, t) in tris.iter().enumerate() {
        let pv = t.map(|v| projected[v as usize]);
        let (all, any) =
            (pv[0].code & pv[1].code & pv[2].code, pv[0].code | pv[1].code | pv[2].code);
        if all != 0 || any & INVALID != 0 {
            continue; // entirely outside one plane, or not finite: skipped without harm
        }
        let id = first + i as u32;
        if any == 0 {
            let [a, b, c] = [0, 1, 2].map(|k| pv[k].screen(glam::Vec3::AXES[k]));
            prepare(shader, [a.0, b.0, c.0], [a.1, b.1, c.1], id, cull, vp, prepared);
            continue;
        }
        clip_triangle(t.map(|v| clip[v as usize]), any, &mut polygon);
        for k in 1..polygon.len().saturating_sub(1) {
            let [a, b, c] = [polygon[0], polygon[k], polygon[k + 1]]
                .map(|c: ClipVertex| to_screen(c.clip, c.bary, vp));
            prepare(shader, [a.0, b.0, c.0], [a.1, b.1, c.1], id, cull, vp, prepared);
        }
    }
    bin(chunk, vp);
}

/// The viewport transform, snapping x and y to the sub-pixel grid; returns the vertex and
/// its fixed-point position.
#[inline]
fn to_screen(c: Vec4, bary: glam::Vec3, vp: Viewport) -> (ScreenVertex, (i64, i64)) {
    let inv_w = 1.0 / c.w;
    let (x, y) = (
        snap((c.x * inv_w * 0.5 + 0.5) * vp.width as f32),
        snap((0.5 - c.y * inv_w * 0.5) * vp.height as f32),
    );
    let q = 1.0 / ONE as f32;
    let v =
        ScreenVertex { x: x as f32 * q, y: y as f32 * q, z: c.z * inv_w * 0.5 + 0.5, inv_w, bary };
    (v, (x, y))
}

/// Triangle setup: edge functions, bounds, culling, depth plane and the shader's setup.
#[inline(always)]
fn prepare<S: TriangleShader>(
    shader: &S,
    v: [ScreenVertex; 3],
    p: [(i64, i64); 3],
    id: u32,
    cull: Cull,
    vp: Viewport,
    out: &mut Vec<Prepared<S::Setup>>,
) {
    // The cheap tests first: half a closed mesh's triangles face away.
    let front = area2(p) < 0;
    if cull == Cull::Back && !front {
        return;
    }
    let Some(bounds) = pixel_bounds(p, vp) else { return };
    let Some((edges, _)) = Edges::new(p) else { return };
    let pos = v.map(|v| Vec2::new(v.x, v.y));
    let Some(grad) = Gradients::new(pos[0], pos[1], pos[2]) else { return };
    let tri = ScreenTriangle { v, id, front };
    let Some(setup) = shader.setup(&tri, &grad) else { return };
    let depth = grad.plane(v[0].z, v[1].z, v[2].z);
    out.push(Prepared { edges, bounds, depth, setup });
}

/// The inclusive range of pixels whose centres may lie inside, clipped to the frame.
fn pixel_bounds(p: [(i64, i64); 3], vp: Viewport) -> Option<[u32; 4]> {
    let (min_x, max_x) = (p[0].0.min(p[1].0).min(p[2].0), p[0].0.max(p[1].0).max(p[2].0));
    let (min_y, max_y) = (p[0].1.min(p[1].1).min(p[2].1), p[0].1.max(p[1].1).max(p[2].1));
    // Pixel c has its centre at c·ONE + HALF.
    let first = |m: i64| (m - HALF + ONE - 1).div_euclid(ONE).max(0);
    let last = |m: i64, n: u32| (m - HALF).div_euclid(ONE).min(n as i64 - 1);
    let (c0, c1) = (first(min_x), last(max_x, vp.width));
    let (r0, r1) = (first(min_y), last(max_y, vp.height));
    (c0 <= c1 && r0 <= r1).then_some([c0 as u32, r0 as u32, c1 as u32, r1 as u32])
}

/// Sorts the chunk's triangles into per-tile bins (a counting sort), keeping their order.
fn bin<S>(chunk: &mut Chunk<S>, vp: Viewport) {
    let tiles_of = |b: &[u32; 4]| {
        let (tx0, tx1, ty0, ty1) = (b[0] / TILE, b[2] / TILE, b[1] / TILE, b[3] / TILE);
        (ty0..=ty1).flat_map(move |ty| (tx0..=tx1).map(move |tx| (ty * vp.tiles_x + tx) as usize))
    };
    let Chunk { tris, rows, bin_start, bin } = chunk;
    let row_of = |b: &[u32; 4]| ((b[1] / TILE) as usize, (b[3] / TILE) as usize + 1);
    *rows = (tris.iter().map(|t| row_of(&t.bounds)))
        .fold((usize::MAX, 0), |(lo, hi), (r0, r1)| (lo.min(r0), hi.max(r1)));
    if tris.is_empty() {
        *rows = (0, 0);
    }
    // Bins for the tiles of rows `rows` only, indexed from the first of them.
    let (offset, tiles) = (rows.0 * vp.tiles_x as usize, (rows.1 - rows.0) * vp.tiles_x as usize);
    bin_start.clear();
    bin_start.resize(tiles + 1, 0);
    for t in tris.iter() {
        for tile in tiles_of(&t.bounds) {
            bin_start[tile - offset + 1] += 1;
        }
    }
    for i in 0..tiles {
        bin_start[i + 1] += bin_start[i];
    }
    let mut fill = bin_start.clone(); // one entry per tile: small
    bin.clear();
    bin.resize(bin_start[tiles] as usize, 0);
    for (k, t) in tris.iter().enumerate() {
        for tile in tiles_of(&t.bounds) {
            bin[fill[tile - offset] as usize] = k as u32;
            fill[tile - offset] += 1;
        }
    }
}

/// Walks the part of a triangle inside one tile: per row the edge functions, depth and
/// shader state are set up once, then advanced by additions pixel by pixel.
fn raster_triangle<'a, S: TriangleShader, P: Passing<'a, S>>(
    tile: &mut Tile,
    t: &'a Prepared<S::Setup>,
    shader: &S,
    path: Path,
    passing: &mut P,
) {
    let c0 = t.bounds[0].max(tile.x0);
    let c1 = t.bounds[2].min(tile.x0 + tile.width - 1);
    let r0 = t.bounds[1].max(tile.y0);
    let r1 = t.bounds[3].min(tile.y0 + tile.height - 1);
    if c0 > c1 || r0 > r1 {
        return;
    }
    let len = (c1 - c0 + 1) as usize;
    let rows = Rows { cols: (c0, len), rows: (r0, r1) };
    // A depth map's triangles are small on the map (the default scene's spot map averages
    // 7.6 texels a row): a row no wider than a group is tested in one, its edges in lanes.
    if path == Path::Wide && matches!(passing.sink(), Sink::Depth) {
        let steps = Steps::new(&t.edges);
        if steps.fit_lanes(len) {
            return rows.each(tile, t, shader, |tile, span, _| depth_lanes(tile, t, span, &steps));
        }
    }
    // Within a tile every row of the triangle spans the same columns. Narrow triangles
    // (a million-triangle sphere's are a pixel or two across) would fill a group's lanes
    // with one pixel, and cost more to find the covered pixels of than to test.
    let path = match path {
        Path::Wide if len >= WIDE_MIN => Path::Wide,
        Path::Wide | Path::Covered if len >= COVERED_MIN => Path::Covered,
        _ => Path::Reference,
    };
    if path == Path::Reference {
        return rows.each(tile, t, shader, |tile, span, c| {
            walk_pixels::<S, true>(tile, (t, shader), span, (0, span.len - 1), c, passing)
        });
    }
    let steps = Steps::new(&t.edges);
    if path == Path::Wide {
        passing.before_direct_writes(tile, shader);
        let sink = passing.sink();
        if matches!(sink, Sink::Opaque) && shader.takes_rows(&t.setup) {
            let mut group = RowGroup::new();
            rows.each(tile, t, shader, |tile, span, c| {
                raster_span_rows(tile, t, shader, span, &steps, c, &mut group)
            });
            return group.shade(tile, shader, &t.setup);
        }
        rows.each(tile, t, shader, |tile, span, c| {
            raster_span_wide(tile, t, shader, sink, span, &steps, c)
        })
    } else {
        rows.each(tile, t, shader, |tile, span, mut c| {
            let Some(covered) = steps.covered(span.w, span.len) else { return };
            shader.advance(&t.setup, &mut c, covered.0 as u32);
            walk_pixels::<S, false>(tile, (t, shader), span, covered, c, passing)
        })
    }
}

/// What becomes of a pixel of a narrow span that passes the depth test.
trait Passing<'a, S: TriangleShader> {
    /// Pixel `at.0` of `tile` at depth `at.1`, of triangle `t`, with the cursor `c` on it.
    fn pass(
        &mut self,
        tile: &mut Tile,
        t: &'a Prepared<S::Setup>,
        shader: &S,
        at: (usize, f32),
        c: &S::Cursor,
    );
    /// Called before a triangle's pixels are written directly (the wide path).
    fn before_direct_writes(&mut self, _tile: &mut Tile, _shader: &S) {}
    /// Where the directly written pixels go.
    fn sink(&self) -> Sink;
}

/// Each pixel shaded and written at once.
struct Direct(Sink);

impl<'a, S: TriangleShader> Passing<'a, S> for Direct {
    #[inline(always)]
    fn pass(
        &mut self,
        tile: &mut Tile,
        t: &'a Prepared<S::Setup>,
        shader: &S,
        (i, z): (usize, f32),
        c: &S::Cursor,
    ) {
        write(tile, self.0, i, z, shader.shade(&t.setup, c));
    }
    fn sink(&self) -> Sink {
        self.0
    }
}

/// Pixels gathered across triangles ([`Gathered`]), for an opaque draw.
impl<'a, S: TriangleShader> Passing<'a, S> for Gathered<'a, S> {
    #[inline(always)]
    fn pass(
        &mut self,
        tile: &mut Tile,
        t: &'a Prepared<S::Setup>,
        shader: &S,
        (i, z): (usize, f32),
        c: &S::Cursor,
    ) {
        self.push(tile, shader, (i, z), (&t.setup, *c));
    }
    #[inline(always)]
    fn before_direct_writes(&mut self, tile: &mut Tile, shader: &S) {
        self.shade(tile, shader); // the gathered pixels' colours before any written directly
    }
    fn sink(&self) -> Sink {
        Sink::Opaque
    }
}

/// The rows of a triangle within a tile: columns `cols.0` and the `cols.1` after it, rows
/// `rows.0..=rows.1`.
struct Rows {
    cols: (u32, usize),
    rows: (u32, u32),
}

impl Rows {
    /// `walk(tile, span, cursor)` for each row, with the edge functions, depth and shader
    /// state at its first pixel; rows of [`COVERED_MIN`] pixels or more fetched
    /// [`AHEAD`] rows ahead ([`prefetch_row`]).
    #[inline(always)]
    fn each<S: TriangleShader>(
        &self,
        tile: &mut Tile,
        t: &Prepared<S::Setup>,
        shader: &S,
        mut walk: impl FnMut(&mut Tile, Span, S::Cursor),
    ) {
        let (c0, len) = self.cols;
        let (x, fx) = (c0 as i64 * ONE + HALF, c0 as f32 + 0.5);
        for row in self.rows.0..=self.rows.1 {
            let (y, fy) = (row as i64 * ONE + HALF, row as f32 + 0.5);
            let span = Span {
                w: t.edges.at(x, y),
                z: t.depth.at(fx, fy),
                start: ((row - tile.y0) * tile.width + (c0 - tile.x0)) as usize,
                at: (c0 - tile.x0, row - tile.y0),
                len,
            };
            if len >= COVERED_MIN && row + AHEAD <= self.rows.1 {
                prefetch_row(tile, (c0, len), row + AHEAD);
            }
            walk(tile, span, shader.cursor(&t.setup, fx, fy));
        }
    }
}

/// How many rows ahead of the one being drawn a triangle's pixels are fetched into the
/// cache ([`prefetch_row`]). Measured on the 5k benchmark sphere (frames alternated in one
/// process, 2026-12-25): 2 and 4 alike, 8 and 16 slower.
const AHEAD: u32 = 4;

/// Asks for the colours of row `row` of a triangle's columns `cols` in the tile, in order
/// to write them. A frame's colours (12 bytes a pixel, 25 MB at 1920 × 1080) are not in
/// the cache when a draw reaches them, and each group's stores then waited for their
/// lines: with the rows fetched a few ahead, 5k Gouraud's frame took 3.3–3.4 ms against
/// 4.7 and Phong's 5.8–6.6 against 7.3–8.0 (frames alternated in one process). The
/// depths are not asked for: the tile's first draw of the frame clears them, so they are
/// in the cache already, and asking cost 2–6% (six alternations).
#[inline(always)]
fn prefetch_row(tile: &Tile, (c0, len): (u32, usize), row: u32) {
    let i = ((row - tile.y0) * tile.width + (c0 - tile.x0)) as usize;
    prefetch_for_write(&tile.color[i..i + len]);
}

/// How a tile's rows are walked.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Path {
    /// Every pixel of the box tested against the edges: the scalar reference.
    Reference,
    /// Each row's covered pixels found first, then shaded pixel by pixel.
    Covered,
    /// Each row's covered pixels found first, then shaded [`LANES`] at a time.
    Wide,
}

/// The narrowest span whose covered pixels are found before it is walked: testing a
/// pixel costs less than finding the range of a span of a few.
const COVERED_MIN: usize = 8;

/// The narrowest span (within a tile) a wide shader is handed by groups of [`LANES`]:
/// half a group. Narrower ones go pixel by pixel, or to a gathering shader's groups.
/// Measured with 16 lanes on the 1M sphere, 4 instead of 8 made Gouraud (wide, not
/// gathering) 9% slower and Phong (shading the spans of 4 to 7 by groups of 16 rather
/// than gathering them) 17% slower.
const WIDE_MIN: usize = LANES / 2;

/// One row of a triangle within a tile: the edge functions and depth at its first pixel,
/// and where it lies in the tile.
#[derive(Clone, Copy)]
struct Span {
    w: [i64; 3],
    z: f32,
    start: usize,
    /// Its first pixel's column and row in the tile.
    at: (u32, u32),
    len: usize,
}

/// Pixels `first..=last` of a span, the cursor on pixel `first`: each depth-tested
/// (`z₀ + k ∂z/∂x`, as the wide path forms it, so all paths agree exactly) and, if
/// nearer, passed on ([`Passing`]). With `TEST_EDGES` (and `first = 0`) each is first
/// tested against the edges (the reference); without, all are known to be inside (the
/// covered pixels of [`Steps::covered`], the cursor advanced to the first of them).
#[inline(always)]
fn walk_pixels<'a, S: TriangleShader, const TEST_EDGES: bool>(
    tile: &mut Tile,
    (t, shader): (&'a Prepared<S::Setup>, &S),
    span: Span,
    (first, last): (usize, usize),
    mut cursor: S::Cursor,
    passing: &mut impl Passing<'a, S>,
) {
    let step = t.edges.a.map(|a| a * ONE);
    let (mut w, mut k) = (span.w, first as f32);
    for i in span.start + first..=span.start + last {
        let z = span.z + k * t.depth.a;
        // Inside all three edges (no sign bit set) and nearer than what is there.
        let inside = !TEST_EDGES || (w[0] | w[1] | w[2]) >= 0;
        if inside && z < tile.depth[i] {
            passing.pass(tile, t, shader, (i, z), &cursor);
        }
        if TEST_EDGES {
            w = [w[0] + step[0], w[1] + step[1], w[2] + step[2]];
        }
        k += 1.0;
        shader.step(&t.setup, &mut cursor);
    }
}

/// A span [`LANES`] pixels at a time. The covered pixels of the row are found exactly from
/// the edge functions ([`Steps::covered`]) rather than tested one by one; each group of `LANES`
/// of them is depth-tested at once (`z₀ + k ∂z/∂x`, as [`raster_span`] forms it) and
/// shaded at once from the row's cursor ([`TriangleShader::shade_wide_from`]), so exactly
/// the same pixels pass at the same depths as pixel by pixel.
#[inline(always)]
fn raster_span_wide<S: TriangleShader>(
    tile: &mut Tile,
    t: &Prepared<S::Setup>,
    shader: &S,
    sink: Sink,
    span: Span,
    steps: &Steps,
    cursor: S::Cursor,
) {
    let Some((first, last)) = steps.covered(span.w, span.len) else { return };
    let (z0, dz) = (F32s::splat(span.z), F32s::splat(t.depth.a));
    for g in (first..=last).step_by(LANES) {
        let n = (last + 1 - g).min(LANES);
        let i = span.start + g;
        let z = z0 + (F32s::splat(g as f32) + F32s::lane_index()) * dz;
        let pass = z.lt(load_depths(&tile.depth[i..i + n])).bits() & ((1 << n) - 1);
        if pass == 0 {
            continue;
        }
        let colours = shader.shade_wide_from(&t.setup, &cursor, g as u32, Mask::from_bits(pass));
        write_group(tile, sink, i, pass, z, colours);
    }
}

/// A span's covered pixels depth-tested [`LANES`] at a time or as many as `group` has
/// lanes free, exactly as [`raster_span_wide`] tests them, their depths written and the
/// passing ones packed into `group` ([`RowGroup`]), which is shaded whenever it is full.
#[inline(always)]
fn raster_span_rows<S: TriangleShader>(
    tile: &mut Tile,
    t: &Prepared<S::Setup>,
    shader: &S,
    span: Span,
    steps: &Steps,
    cursor: S::Cursor,
    group: &mut RowGroup<S::Cursor>,
) {
    let Some((first, last)) = steps.covered(span.w, span.len) else { return };
    let (z0, dz) = (F32s::splat(span.z), F32s::splat(t.depth.a));
    let mut g = first;
    while g <= last {
        let n = (last + 1 - g).min(group.free());
        let i = span.start + g;
        let z = z0 + (F32s::splat(g as f32) + F32s::lane_index()) * dz;
        let pass = z.lt(load_depths(&tile.depth[i..i + n])).bits() & ((1 << n) - 1);
        if pass != 0 {
            z.store_where(&mut tile.depth[i..], pass);
            let on_first = || {
                let mut c = cursor;
                shader.advance(&t.setup, &mut c, g as u32);
                c
            };
            group.add(on_first, i, (span.at.0 + g as u32, span.at.1), n, pass);
            if group.free() == 0 {
                group.shade(tile, shader, &t.setup);
            }
        }
        g += n;
    }
}

/// A row of a depth-only draw, no wider than a group, as one group: its pixels inside the
/// edges found in lanes ([`Steps::covered_lanes`], exact where [`Steps::fit_lanes`]
/// holds), depth-tested at `z₀ + k ∂z/∂x` as every path forms it, the passing depths
/// stored.
#[inline(always)]
fn depth_lanes<T>(tile: &mut Tile, t: &Prepared<T>, span: Span, steps: &Steps) {
    let i = span.start;
    let z = F32s::splat(span.z) + F32s::lane_index() * F32s::splat(t.depth.a);
    // The padding of `−∞` fails the lanes past the row.
    let nearer = z.lt(load_depths(&tile.depth[i..i + span.len])).bits();
    let pass = nearer & steps.covered_lanes(span.w);
    if pass != 0 {
        z.store_where(&mut tile.depth[i..], pass);
    }
}

/// Stores the lanes of `pass` (bit `k`: pixel `i + k`) that passed the depth test: a
/// whole group of an opaque surface (or of a depth map) as slice copies, part of one by
/// masked stores where the backend has them, fragments lane by lane.
#[inline(always)]
fn write_group(tile: &mut Tile, sink: Sink, i: usize, pass: u32, z: F32s, colours: Vec3s) {
    if let Sink::Opaque | Sink::Depth = sink {
        let colour = matches!(sink, Sink::Opaque);
        if pass == (1 << LANES) - 1 {
            tile.depth[i..i + LANES].copy_from_slice(&z.to_array());
            if colour {
                tile.color[i..i + LANES].copy_from_slice(&colours.to_lanes());
            }
        } else {
            z.store_where(&mut tile.depth[i..], pass);
            if colour {
                colours.store_where(&mut tile.color[i..], pass);
            }
        }
        return;
    }
    let (z, colours) = (z.to_array(), colours.to_lanes());
    let mut lanes = pass;
    while lanes != 0 {
        let k = lanes.trailing_zeros() as usize; // the set bits only, lowest first
        write(tile, sink, i + k, z[k], colours[k]);
        lanes &= lanes - 1;
    }
}

/// Up to [`LANES`] depths, padded with `−∞` (which no depth is nearer than).
#[inline(always)]
fn load_depths(depth: &[f32]) -> F32s {
    F32s::load_or(depth, f32::NEG_INFINITY)
}

/// Stores a shaded pixel that passed the depth test.
#[inline(always)]
fn write(tile: &mut Tile, sink: Sink, i: usize, z: f32, colour: crate::lighting::Rgb) {
    match sink {
        Sink::Opaque => {
            tile.depth[i] = z;
            tile.color[i] = colour;
        }
        Sink::Depth => tile.depth[i] = z,
        Sink::Fragments { k_t } => {
            tile.fragments.push(Fragment { pixel: i as u32, z, colour, k_t })
        }
    }
}
