//! The rasterizer: watertight coverage under the top-left rule (property-tested), the depth
//! test, the clip planes' outcodes, clipping at the near plane, and degenerate input; the
//! frame's deferred clear and the setup buffers it keeps between draw calls.

use glam::{Mat4, Vec3, Vec4};
use illum::lighting::Rgb;
use illum::raster::clip::outcode;
use illum::raster::scratch::Scratch;
use illum::raster::{
    draw, draw_depth, Cull, Fragment, Frame, Gradients, ScreenTriangle, TriangleShader,
};
use illum::scene::Camera;
use proptest::prelude::*;

/// Paints every covered pixel with one colour.
struct Constant(Rgb);

impl TriangleShader for Constant {
    type Setup = ();
    type Cursor = ();
    fn setup(&self, _: &ScreenTriangle, _: &Gradients) -> Option<()> {
        Some(())
    }
    fn cursor(&self, _: &(), _: f32, _: f32) {}
    fn step(&self, _: &(), _: &mut ()) {}
    fn shade(&self, _: &(), _: &()) -> Rgb {
        self.0
    }
}

/// How many of `triangles` cover each pixel: each drawn alone into a fresh frame, so the
/// depth test cannot hide a pixel drawn twice.
fn coverage(w: u32, h: u32, clip: &[Vec4], triangles: &[[u32; 3]], cull: Cull) -> Vec<u32> {
    let mut count = vec![0u32; (w * h) as usize];
    for t in triangles {
        let mut frame = Frame::new(w, h, Rgb::ZERO);
        draw(&mut frame, &Constant(Rgb::ONE), clip, std::slice::from_ref(t), cull);
        for (c, d) in count.iter_mut().zip(frame.depths()) {
            *c += u32::from(d.is_finite());
        }
    }
    count
}

/// An `n × n` grid of quads over `[-extent, extent]²` (each split in two triangles, both
/// counter-clockwise), interior vertices moved by `jitter` (at most a fifth of a cell, so no
/// triangle folds over: each corner stays on its side of the opposite diagonal).
fn grid(n: usize, extent: f32, jitter: &[(f32, f32)], z: f32) -> (Vec<Vec4>, Vec<[u32; 3]>) {
    let step = 2.0 * extent / n as f32;
    let mut verts = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let interior = i > 0 && j > 0 && i < n && j < n;
            let (jx, jy) =
                if interior { jitter[(j * (n + 1) + i) % jitter.len()] } else { (0.0, 0.0) };
            let x = -extent + (i as f32 + 0.2 * jx) * step;
            let y = -extent + (j as f32 + 0.2 * jy) * step;
            verts.push(Vec4::new(x, y, z, 1.0));
        }
    }
    let idx = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut tris = Vec::new();
    for j in 0..n {
        for i in 0..n {
            tris.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
            tris.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
        }
    }
    (verts, tris)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A jittered grid covering more than the screen covers every pixel exactly once.
    #[test]
    fn grid_covers_every_pixel_exactly_once(
        jitter in prop::collection::vec((-1.0f32..1.0, -1.0f32..1.0), 64),
        w in 23u32..90, h in 17u32..80,
    ) {
        let (clip, tris) = grid(7, 1.2, &jitter, 0.0);
        let count = coverage(w, h, &clip, &tris, Cull::None);
        prop_assert!(count.iter().all(|&c| c == 1), "coverage counts: {:?}", histogram(&count));
    }

    /// Vertices exactly on pixel centres and edges through them: still exactly once.
    #[test]
    fn edges_through_pixel_centres_are_owned_once(w in 8u32..40, h in 8u32..40, n in 2usize..6) {
        // Grid lines at pixel-centre positions: x_ndc such that the screen x is k + 0.5.
        let (mut clip, tris) = grid(n, 1.0, &[(0.0, 0.0)], 0.0);
        for v in &mut clip {
            let sx = ((v.x * 0.5 + 0.5) * w as f32).floor() + 0.5;
            let sy = ((v.y * 0.5 + 0.5) * h as f32).floor() + 0.5;
            v.x = (sx / w as f32 - 0.5) * 2.0;
            v.y = (sy / h as f32 - 0.5) * 2.0;
        }
        let count = coverage(w, h, &clip, &tris, Cull::None);
        prop_assert!(count.iter().all(|&c| c <= 1), "a pixel drawn twice: {:?}", histogram(&count));
        // Pixels strictly inside the grid's span are covered.
        let inner = |v: f32, n: u32| ((v * 0.5 + 0.5) * n as f32).floor() as u32;
        let (x0, x1) = (inner(clip[0].x, w) + 1, inner(clip[n].x, w));
        let (y0, y1) = (inner(clip[0].y, h) + 1, inner(clip[clip.len() - 1].y, h));
        for row in (h - y1)..(h - y0) {
            for col in x0..x1 {
                prop_assert_eq!(count[(row * w + col) as usize], 1, "pixel ({}, {})", col, row);
            }
        }
    }
}

proptest! {
    /// The outcode has bit `i` exactly where the vertex is outside clip plane `i`, the
    /// plane's dot product negative: near `z ≥ −w`, far `z ≤ w`, then the guard band
    /// `x ≥ −2w`, `x ≤ 2w`, `y ≥ −2w`, `y ≤ 2w`. Half the cases put the vertex on a
    /// plane, where the sign of a zero decides nothing.
    #[test]
    fn outcodes_are_the_clip_planes_signs(
        v in prop::array::uniform4(-1e6f32..1e6),
        on in 0usize..12,
        sign in prop::bool::ANY,
    ) {
        let g = illum::raster::clip::GUARD;
        let planes = [[0., 0., 1., 1.], [0., 0., -1., 1.], [1., 0., 0., g], [-1., 0., 0., g],
            [0., 1., 0., g], [0., -1., 0., g]].map(Vec4::from_array);
        let mut v = Vec4::from_array(v);
        let s = if sign { 1.0 } else { -1.0 };
        match on {
            0 | 1 => v.z = s * v.w,
            2 | 3 => v.x = s * g * v.w,
            4 | 5 => v.y = s * g * v.w,
            _ => {}
        }
        let expected = (0..6).fold(0u8, |c, i| c | (((planes[i].dot(v) < 0.0) as u8) << i));
        prop_assert_eq!(outcode(v), expected, "{:?}", v);
    }
}

fn histogram(count: &[u32]) -> [usize; 4] {
    let mut h = [0; 4];
    for &c in count {
        h[(c as usize).min(3)] += 1;
    }
    h
}

/// A ground plane in perspective that passes behind the eye is clipped at the near plane
/// without cracks: the visible part of the plane is covered exactly once.
#[test]
fn near_plane_clipping_is_watertight() {
    let camera = Camera {
        eye: Vec3::new(0.0, 1.0, 0.0),
        target: Vec3::new(0.0, 0.6, -3.0),
        ..Camera::default()
    };
    let (w, h) = (96, 64);
    let vp: Mat4 = camera.view_projection(w as f32 / h as f32);
    // The grid lies in y = 0 from z = -40 to z = +40 (through and behind the eye).
    let (flat, tris) = grid(16, 40.0, &[(0.3, -0.2), (-0.4, 0.1), (0.2, 0.5)], 0.0);
    let clip: Vec<Vec4> = flat.iter().map(|v| vp * Vec4::new(v.x, 0.0, -v.y, 1.0)).collect();
    let count = coverage(w, h, &clip, &tris, Cull::None);
    assert!(count.iter().all(|&c| c <= 1), "overlap: {:?}", histogram(&count));
    // Every pixel below the horizon sees the plane.
    let below: Vec<u32> = (0..h).filter(|&r| count[(r * w) as usize] == 1).collect();
    assert!(below.len() > 20, "the plane covers the lower rows");
    let first = below[0];
    for row in first..h {
        for col in 0..w {
            assert_eq!(count[(row * w + col) as usize], 1, "crack at ({col}, {row})");
        }
    }
}

/// The depth test keeps the nearest surface, whatever the submission order.
#[test]
fn depth_test_keeps_nearest_in_both_orders() {
    let near = [
        Vec4::new(-0.8, -0.8, -0.5, 1.0),
        Vec4::new(0.8, -0.8, -0.5, 1.0),
        Vec4::new(0.0, 0.8, -0.5, 1.0),
    ];
    let far = [
        Vec4::new(-0.9, 0.9, 0.5, 1.0),
        Vec4::new(0.0, -0.9, 0.5, 1.0),
        Vec4::new(0.9, 0.9, 0.5, 1.0),
    ];
    let clip: Vec<Vec4> = near.iter().chain(&far).copied().collect();
    let (red, blue) = (Rgb::X, Rgb::Z);
    for order in [[0usize, 1], [1, 0]] {
        let mut frame = Frame::new(40, 40, Rgb::ZERO);
        for &k in &order {
            let (tri, colour) = if k == 0 { ([0, 1, 2], red) } else { ([3, 5, 4], blue) };
            draw(&mut frame, &Constant(colour), &clip, &[tri], Cull::None);
        }
        assert_eq!(frame.at(20, 20), red, "centre shows the near triangle, order {order:?}");
        assert_eq!(frame.at(3, 3), blue, "top-left corner shows only the far triangle");
    }
}

/// Back-face culling drops clockwise triangles only.
#[test]
fn back_faces_are_culled() {
    let clip = [
        Vec4::new(-1.0, -1.0, 0.0, 1.0),
        Vec4::new(1.0, -1.0, 0.0, 1.0),
        Vec4::new(0.0, 1.0, 0.0, 1.0),
    ];
    let front = coverage(16, 16, &clip, &[[0, 1, 2]], Cull::Back);
    let back = coverage(16, 16, &clip, &[[0, 2, 1]], Cull::Back);
    assert!(front.iter().sum::<u32>() > 50);
    assert_eq!(back.iter().sum::<u32>(), 0);
}

/// Degenerate triangles (zero area, NaN, infinite, entirely behind the eye) draw nothing
/// and do not panic.
#[test]
fn degenerate_triangles_are_skipped() {
    let clip = [
        Vec4::new(-1.0, -1.0, 0.0, 1.0),
        Vec4::new(1.0, 1.0, 0.0, 1.0),
        Vec4::new(0.0, 0.0, 0.0, 1.0),
        Vec4::new(f32::NAN, 0.0, 0.0, 1.0),
        Vec4::new(f32::INFINITY, 0.0, 0.0, 1.0),
        Vec4::new(0.0, 0.0, 2.0, -1.0),
        Vec4::new(1.0, 0.0, 2.0, -1.0),
        Vec4::new(0.0, 1.0, 2.0, -1.0),
    ];
    let tris = [[0, 1, 2], [0, 1, 3], [0, 4, 2], [5, 6, 7], [0, 0, 1]];
    assert_eq!(coverage(32, 32, &clip, &tris, Cull::None).iter().sum::<u32>(), 0);
}

#[test]
fn a_cleared_frame_shows_the_new_background_and_blends_over_it() {
    let (old, new) = (Rgb::new(0.9, 0.1, 0.1), Rgb::new(0.1, 0.2, 0.3));
    let mut frame = Frame::new(70, 3, old);
    let tile = &mut frame.tiles[1]; // columns 64..70
    tile.depth[0] = 0.5;
    tile.color[0] = Rgb::ONE;
    frame.clear(new);
    assert!(frame.pixels().iter().all(|&p| p == new), "stale entries never show");
    let glass = Rgb::new(0.0, 1.0, 0.0);
    frame.tiles[1].fragments.push(Fragment { pixel: 2, z: 0.5, colour: glass, k_t: 0.25 });
    frame.resolve_transparency();
    let want = glass * 0.75 + new * 0.25;
    assert!((frame.at(66, 0) - want).abs().max_element() < 1e-6, "over the background");
    assert_eq!(frame.at(65, 0), new);
    assert_eq!(frame.depth_at(66, 0), f32::INFINITY, "transparency writes no depth");
}

/// The deferred clear: a frame drawn, cleared and drawn again shows only the second
/// draw — the first one's nearer depths neither block it nor show, in the tiles the
/// second reaches and in those it does not.
#[test]
fn a_cleared_frame_keeps_nothing_of_the_last_draw() {
    let quad = |x0: f32, x1: f32, z: f32| {
        let c = [(x0, -0.9), (x1, -0.9), (x1, 0.9), (x0, 0.9)];
        let clip: Vec<Vec4> = c.iter().map(|&(x, y)| Vec4::new(x, y, z, 1.0)).collect();
        (clip, vec![[0, 1, 2], [0, 2, 3]])
    };
    let mut frame = Frame::new(200, 80, Rgb::ZERO);
    let (near, far) = (quad(-1.0, 1.0, -0.5), quad(-1.0, -0.2, 0.5));
    draw(&mut frame, &Ramp::<true>, &near.0, &near.1, Cull::None);
    let near_z = frame.depth_at(10, 40);
    frame.clear(Rgb::ONE);
    draw(&mut frame, &Ramp::<true>, &far.0, &far.1, Cull::None);
    assert!(frame.depth_at(10, 40) > near_z, "the far quad passes where the near one was");
    assert_eq!(frame.at(10, 40).x, 10.5, "and shows its own colour");
    // Column 100 lies in a tile the far quad (columns 0..80) reaches, 199 in one it does not.
    for col in [100, 199] {
        assert_eq!(frame.depth_at(col, 40), f32::INFINITY, "column {col} is undrawn");
        assert_eq!(frame.at(col, 40), Rgb::ONE, "column {col} shows the background");
    }
    let image = illum::display::apply_frame(&Default::default(), &frame).unwrap();
    let at = |col: usize| &image.data[(40 * 200 + col) * 3..][..3];
    assert!(at(100) == [255; 3] && at(199) == [255; 3], "and so does the displayed image");
}

#[test]
fn buffers_come_back_by_type_with_their_capacity() {
    let mut s = Scratch::default();
    let mut v: Vec<u64> = s.take();
    assert_eq!(v.capacity(), 0);
    v.reserve(1000);
    s.give(v);
    s.give(vec![1u8; 10]);
    let v: Vec<u64> = s.take();
    assert!(v.capacity() >= 1000);
    let b: Vec<u8> = s.take();
    assert_eq!(b, vec![1u8; 10]);
    assert!(s.take::<Vec<u8>>().is_empty(), "taken out until given back");
}

/// Paints pixel `(x, y)` of triangle `id` with `(x + step count, y, id)`: the colour tells
/// which triangle drew a pixel and whether the cursor reached it by the right number of
/// steps. `WIDE` hands it to the rasterizer's group path (with the default, pixel-by-pixel
/// `shade_wide` and `advance`, so every path should give exactly the same frame); `GATHER`
/// has the pixels of narrow spans gathered across triangles and shaded by groups (the
/// default `shade_gathered`), whose colours must land in the same order as if written at once.
struct Ramp<const WIDE: bool, const GATHER: bool = false>;

impl<const WIDE: bool, const GATHER: bool> TriangleShader for Ramp<WIDE, GATHER> {
    type Setup = f32;
    type Cursor = (f32, f32);
    fn setup(&self, tri: &ScreenTriangle, _: &Gradients) -> Option<f32> {
        Some(tri.id as f32)
    }
    fn cursor(&self, _: &f32, x: f32, y: f32) -> (f32, f32) {
        (x, y)
    }
    fn step(&self, _: &f32, c: &mut (f32, f32)) {
        c.0 += 1.0;
    }
    fn shade(&self, id: &f32, c: &(f32, f32)) -> Rgb {
        Rgb::new(c.0, c.1, *id)
    }
    const WIDE: bool = WIDE;
    const GATHER: bool = GATHER;
}

/// Triangles with corners anywhere in (and somewhat beyond) the view, sized from a
/// fraction of a pixel to the whole frame, at depths in (−1, 1); the last, at the back,
/// covers the middle of the view, so every soup covers something.
fn soup(corners: &[(f32, f32, f32)], sizes: &[f32]) -> (Vec<Vec4>, Vec<[u32; 3]>) {
    let mut clip = Vec::new();
    for (k, chunk) in corners.chunks_exact(3).enumerate() {
        let (cx, cy, _) = chunk[0];
        let size = sizes[k % sizes.len()];
        for &(x, y, z) in chunk {
            clip.push(Vec4::new(cx + size * x, cy + size * y, z, 1.0));
        }
    }
    clip.extend([(-0.9, -0.8), (0.9, -0.7), (0.1, 0.9)].map(|(x, y)| Vec4::new(x, y, 0.995, 1.0)));
    let tris = (0..clip.len() as u32 / 3).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect();
    (clip, tris)
}

/// The frame `shader` draws of `clip`, pixel by pixel (the reference) or not.
fn drawn<S: TriangleShader>(
    shader: &S,
    size: (u32, u32),
    soup: &(Vec<Vec4>, Vec<[u32; 3]>),
    reference: bool,
) -> Frame {
    let mut frame = Frame::new(size.0, size.1, Rgb::ZERO);
    frame.pixel_by_pixel = reference;
    draw(&mut frame, shader, &soup.0, &soup.1, Cull::None);
    frame
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The fast paths — each row's covered pixels found from the edge functions first
    /// (`raster::span`), then walked one by one or a group at a time — draw exactly the
    /// frame the reference draws by testing every pixel of each triangle's box: the same
    /// pixels, depths (bit for bit) and cursor values, whichever triangle wins a pixel.
    #[test]
    fn fast_paths_draw_exactly_the_reference_frame(
        corners in prop::collection::vec((-1.3f32..1.3, -1.3f32..1.3, -0.99f32..0.99), 3 * 40),
        sizes in prop::collection::vec(prop::sample::select(vec![0.004f32, 0.02, 0.1, 0.5, 2.0]), 1..6),
        w in 40u32..200, h in 30u32..150,
    ) {
        let soup = soup(&corners, &sizes);
        let both = |f: &dyn Fn(bool) -> Frame| (f(false), f(true));
        for path in ["covered", "wide", "wide, gathered"] {
            let (fast, reference) = match path {
                "covered" => both(&|r| drawn(&Ramp::<false>, (w, h), &soup, r)),
                "wide" => both(&|r| drawn(&Ramp::<true>, (w, h), &soup, r)),
                _ => both(&|r| drawn(&Ramp::<true, true>, (w, h), &soup, r)),
            };
            let bits = |f: &Frame| f.depths().iter().map(|d| d.to_bits()).collect::<Vec<_>>();
            prop_assert!(bits(&fast) == bits(&reference), "{}: depths differ", path);
            let covered = reference.depths().iter().filter(|d| d.is_finite()).count();
            prop_assert!(covered > 0, "the soup covers nothing");
            let same = fast.pixels().iter().zip(reference.pixels()).all(|(a, b)| *a == b);
            prop_assert!(same, "{}: colours differ", path);
        }
        // A shadow map's draw: depth alone, a group at a time against pixel by pixel.
        let depth_only = |r| {
            let mut frame = Frame::new(w, h, Rgb::ZERO);
            frame.pixel_by_pixel = r;
            draw_depth(&mut frame, &Ramp::<true>, &soup.0, &soup.1, Cull::None);
            frame
        };
        let (fast, reference) = (depth_only(false), depth_only(true));
        let bits = |f: &Frame| f.depths().iter().map(|d| d.to_bits()).collect::<Vec<_>>();
        prop_assert!(bits(&fast) == bits(&reference), "depth only: depths differ");
        prop_assert!(bits(&reference) == bits(&drawn(&Ramp::<false>, (w, h), &soup, true)));
    }
}

/// A depth map's rows no wider than a group, each tested in one, keep the top-left rule
/// where it decides: on grids whose vertices lie on pixel centres (cells of 3 and 7
/// pixels, both split along a diagonal), so that pixel centres lie exactly on horizontal,
/// vertical and diagonal edges. The depths drawn the fast way equal those drawn pixel by
/// pixel, bit for bit.
#[test]
fn depth_only_groups_keep_the_fill_rule_on_pixel_centres() {
    // Over [−63/64, 63/64] a 64-pixel frame's vertices land on the centres of pixels 0
    // and 63, and the steps (3/32, 7/32) are exact.
    let extent = 63.0 / 64.0;
    let (mut clip, mut tris) = grid(21, extent, &[(0.0, 0.0)], 0.5);
    let (near, near_tris) = grid(9, extent, &[(0.0, 0.0)], 0.2);
    let base = clip.len() as u32;
    clip.extend(near);
    tris.extend(near_tris.iter().map(|t| t.map(|i| i + base)));
    // The near grid over the left half only, so that both grids' edges are drawn.
    tris.retain(|t| t[0] < base || clip[t[0] as usize].x < 0.0);
    let depth_only = |reference| {
        let mut frame = Frame::new(64, 64, Rgb::ZERO);
        frame.pixel_by_pixel = reference;
        draw_depth(&mut frame, &Ramp::<true>, &clip, &tris, Cull::None);
        frame
    };
    let bits = |f: &Frame| f.depths().iter().map(|d| d.to_bits()).collect::<Vec<_>>();
    let (fast, reference) = (depth_only(false), depth_only(true));
    let covered = reference.depths().iter().filter(|d| d.is_finite()).count();
    assert!(covered > 3000, "the grids cover {covered} of 4096 pixels");
    assert!(bits(&fast) == bits(&reference), "depths differ");
}
