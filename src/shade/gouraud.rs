//! Gouraud shading: the model evaluated at each vertex with its averaged normal, the
//! intensities interpolated over the polygon.
//!
//! Perspective-correct interpolation (default) interpolates `I/w` and `1/w` linearly in
//! screen space. The screen-space form is the lecture's: along each edge
//! `I_4 = (y_4 − y_2)/(y_1 − y_2) I_1 + (y_1 − y_4)/(y_1 − y_2) I_2`, then along the
//! scanline `I_p = (x_5 − x_p)/(x_5 − x_4) I_4 + (x_p − x_4)/(x_5 − x_4) I_5`, done by the
//! recurrences `I' = I + ΔI` per scanline and per pixel. On a triangle both steps are
//! the same plane `I(x, y)`, whose x-step `∂I/∂x = (I_5 − I_4)/(x_5 − x_4)` is constant,
//! so the rasterizer adds it once per pixel and starts each span from the plane. A
//! triangle cut from a convex polygon of more corners takes `I_4`, `I_5` and the x-step
//! from the polygon's own edges at each scan line ([`super::polygon_scan`]), so the
//! polygon is scanned whole, without a crease along the cut.

use super::polygon_scan::ScreenPolygons;
use super::ObjectView;
use crate::lighting::Rgb;
use crate::mesh::Mesh;
use crate::raster::{Gradients, Plane, ScreenTriangle, TriangleShader};
use crate::simd::{F32s, Mask, Vec3s, LANES};
use glam::Vec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU8, Ordering};

/// Gouraud shading of one object; `PERSPECTIVE` selects perspective-correct interpolation.
pub struct Gouraud<'a, const PERSPECTIVE: bool> {
    view: &'a ObjectView<'a>,
    /// The model at each vertex with its (front) normal.
    vertex_intensity: Vec<Rgb>,
    /// Screen space only: the polygons scanned whole.
    polygons: Option<ScreenPolygons<'a>>,
}

/// Per-triangle planes: `I/w` and `1/w` (perspective) or `I` with `1/w` unused; and the
/// polygon scanned whole in its place, if any.
pub struct Setup {
    intensity: Plane<Rgb>,
    inv_w: Plane<f32>,
    polygon: Option<u32>,
}

/// The interpolants at one pixel: `I` (or `I/w`), `1/w`, and the x-step of `I`.
#[derive(Clone, Copy)]
pub struct Cursor {
    i: Rgb,
    inv_w: f32,
    di_dx: Rgb,
}

impl<'a, const PERSPECTIVE: bool> Gouraud<'a, PERSPECTIVE> {
    /// Evaluates the model at every vertex: [`crate::simd::LANES`] vertices at a time by
    /// the wide evaluator if `wide`, else one by one (the scalar reference).
    pub fn new(view: &'a ObjectView<'a>, wide: bool) -> Self {
        Gouraud::reusing(view, wide, Vec::new())
    }

    /// As [`Gouraud::new`], the intensities written into `buffer` (its contents are
    /// replaced): a frame keeps it between draws ([`Gouraud::into_intensities`]), since
    /// allocated afresh each frame a million-triangle mesh's 6 MB came back as new
    /// zeroed pages.
    pub fn reusing(view: &'a ObjectView<'a>, wide: bool, mut buffer: Vec<Rgb>) -> Self {
        let mesh = view.mesh;
        let many_lights = view.surface().lights.len() >= FRONT_TEST_LIGHTS;
        let front = (view.culls_back_faces && many_lights).then(|| front_vertices(mesh, view.eye));
        let lit = |i: usize| front.as_ref().is_none_or(|f| f[i].load(Ordering::Relaxed) != 0);
        if wide && mesh.normals.len() == mesh.positions.len() {
            intensities_wide(view, lit, &mut buffer);
        } else {
            (mesh.positions.par_iter().zip(&mesh.normals).enumerate())
                .map(|(i, (&p, &n))| if lit(i) { view.intensity(p, n) } else { Rgb::ZERO })
                .collect_into_vec(&mut buffer);
        }
        Gouraud { view, vertex_intensity: buffer, polygons: None }
    }

    /// The buffer of the vertex intensities, for the next [`Gouraud::reusing`].
    pub fn into_intensities(self) -> Vec<Rgb> {
        self.vertex_intensity
    }

    /// This shader scanning convex polygons whole (screen space only): `polygons` holds
    /// the draw's screen positions of the mesh's vertices.
    pub fn scan_polygons(self, polygons: ScreenPolygons<'a>) -> Self {
        Gouraud { polygons: (!PERSPECTIVE).then_some(polygons), ..self }
    }

    /// The polygon triangle `tri` is scanned with, if any: back faces lit two-sided take
    /// other intensities than the vertices', so they keep their own plane.
    fn scanned(&self, tri: &ScreenTriangle) -> Option<u32> {
        let own = tri.front || !self.view.two_sided;
        self.polygons.as_ref().filter(|_| own).and_then(|p| p.scanned(tri.id))
    }

    /// `I` and its x-step at `(x, y)` from polygon `p`'s edges at scan line `y` (kept out
    /// of line: the cursor of every span is inlined, and few spans are scanned).
    #[inline(never)]
    fn scan(&self, p: u32, x: f32, y: f32) -> Option<(Rgb, Rgb)> {
        let (l, r) = self.polygons.as_ref()?.crossings(p, y)?;
        let i = |c: super::polygon_scan::Crossing| {
            let (a, b) = (self.vertex_intensity[c.a as usize], self.vertex_intensity[c.b as usize]);
            a * (1.0 - c.t) + b * c.t
        };
        let (i4, i5) = (i(l), i(r));
        let di_dx = (i5 - i4) / (r.x - l.x);
        Some((i4 + di_dx * (x - l.x), di_dx))
    }

    /// The intensities at the original triangle's vertices (re-evaluated with the flipped
    /// normals on a back face under two-sided lighting).
    #[inline(always)]
    fn corner_intensities(&self, tri: &ScreenTriangle) -> [Rgb; 3] {
        let t = self.view.mesh.triangles[tri.id as usize];
        if tri.front || !self.view.two_sided {
            return t.map(|v| self.vertex_intensity[v as usize]);
        }
        let (p, n) = (self.view.vertex_positions(tri.id), self.view.vertex_normals(tri.id, false));
        [0, 1, 2].map(|k| self.view.intensity(p[k], n[k]))
    }
}

impl<const PERSPECTIVE: bool> TriangleShader for Gouraud<'_, PERSPECTIVE> {
    type Setup = Setup;
    type Cursor = Cursor;

    #[inline(always)]
    fn setup(&self, tri: &ScreenTriangle, grad: &Gradients) -> Option<Setup> {
        let i = tri.attr(self.corner_intensities(tri));
        let q = tri.v.map(|v| v.inv_w);
        let i = if PERSPECTIVE { [0, 1, 2].map(|k| i[k] * q[k]) } else { i };
        let (intensity, inv_w) = (grad.plane(i[0], i[1], i[2]), grad.plane(q[0], q[1], q[2]));
        Some(Setup { intensity, inv_w, polygon: self.scanned(tri) })
    }

    #[inline(always)]
    fn cursor(&self, s: &Setup, x: f32, y: f32) -> Cursor {
        let scanned = s.polygon.and_then(|p| self.scan(p, x, y));
        let (i, di_dx) = scanned.unwrap_or((s.intensity.at(x, y), s.intensity.a));
        Cursor { i, inv_w: if PERSPECTIVE { s.inv_w.at(x, y) } else { 1.0 }, di_dx }
    }

    #[inline]
    fn step(&self, s: &Setup, c: &mut Cursor) {
        c.i += c.di_dx;
        if PERSPECTIVE {
            c.inv_w += s.inv_w.a;
        }
    }

    #[inline]
    fn shade(&self, _: &Setup, c: &Cursor) -> Rgb {
        if PERSPECTIVE {
            c.i / c.inv_w
        } else {
            c.i
        }
    }

    // Groups of pixels only where a partial group's pixels are stored by masked stores:
    // with AVX2, stored one by one, the wide path made 5k Gouraud slower (2.14 against
    // 1.46 ms), with AVX-512 faster (1.50 against 1.74).
    const WIDE: bool = crate::simd::MASKED_STORES;

    /// [`Gouraud::shade`] for [`LANES`] pixels: [`Gouraud::shade_wide_from`] the cursor's
    /// own pixel.
    #[inline]
    fn shade_wide(&self, s: &Setup, c: &Cursor, mask: Mask) -> Vec3s {
        self.shade_wide_from(s, c, 0, mask)
    }

    /// Pixel `first + k`'s `I/w` and `1/w` are the cursor's plus `first + k` steps (a
    /// multiply instead of that many additions), then the same division per lane.
    #[inline]
    fn shade_wide_from(&self, s: &Setup, c: &Cursor, first: u32, _: Mask) -> Vec3s {
        let k = F32s::splat(first as f32) + F32s::lane_index();
        let along = |c: f32, a: f32| F32s::splat(c) + k * F32s::splat(a);
        let i = Vec3s {
            x: along(c.i.x, c.di_dx.x),
            y: along(c.i.y, c.di_dx.y),
            z: along(c.i.z, c.di_dx.z),
        };
        if !PERSPECTIVE {
            return i;
        }
        let inv_w = along(c.inv_w, s.inv_w.a);
        Vec3s { x: i.x / inv_w, y: i.y / inv_w, z: i.z / inv_w }
    }

    #[inline]
    fn advance(&self, s: &Setup, c: &mut Cursor, pixels: u32) {
        let k = pixels as f32;
        c.i += c.di_dx * k;
        if PERSPECTIVE {
            c.inv_w += s.inv_w.a * k;
        }
    }
}

/// The model at every vertex `i` with `lit(i)` (zero at the others), [`LANES`] vertices at
/// a time ([`ObjectView::intensity_wide`]), into `out`: every entry is written, so a
/// buffer of the right length is reused as it is, without clearing it first.
fn intensities_wide(view: &ObjectView, lit: impl Fn(usize) -> bool + Sync, out: &mut Vec<Rgb>) {
    let mesh = view.mesh;
    if out.len() != mesh.positions.len() {
        out.clear();
        out.resize(mesh.positions.len(), Rgb::ZERO);
    }
    let groups = out.par_chunks_mut(LANES).with_min_len(64).enumerate();
    groups.for_each(|(g, group)| {
        let first = g * LANES;
        let wanted = (0..group.len()).filter(|&k| lit(first + k)).fold(0, |m, k| m | 1 << k);
        if wanted == 0 {
            group.fill(Rgb::ZERO);
            return;
        }
        let lanes = |v: &[Vec3]| {
            Vec3s::from_lanes(std::array::from_fn(|k| v[(first + k).min(v.len() - 1)]))
        };
        let (p, n) = (lanes(&mesh.positions), lanes(&mesh.normals));
        let i = view.intensity_wide(p, n, Mask::from_bits(wanted)).to_lanes();
        for (k, o) in group.iter_mut().enumerate() {
            *o = if wanted & 1 << k != 0 { i[k] } else { Rgb::ZERO };
        }
    });
}

/// The fewest lights for which [`front_vertices`] pays for itself. On the 1M sphere with
/// two lights (one run, the two ways on alternate frames) `Gouraud::new` took 6.84 ms with
/// the test and 4.05 without: lighting all 500,000 vertices about 2 ms a light, so the
/// half the test spares about 1 ms a light, against the test's 4.4–4.8 ms. It pays from
/// about five lights. With fewer every vertex is lit; the triangles drawn are the same,
/// and so the image.
const FRONT_TEST_LIGHTS: usize = 5;

/// Which vertices belong to a triangle that may face the eye: with back faces culled,
/// the others' intensities are never drawn (half of a closed mesh's). A triangle counts
/// as facing unless `(B − A) × (C − A) · (E − A)` is below `−10⁻⁴` of the product of
/// their lengths, so that one the rasterizer might still find front-facing, edge-on
/// within rounding, keeps its intensities. One flag a vertex of `mesh`: 1 where marked.
pub fn front_vertices(mesh: &Mesh, eye: Vec3) -> Vec<AtomicU8> {
    let front: Vec<AtomicU8> = mesh.positions.iter().map(|_| AtomicU8::new(0)).collect();
    mesh.triangles.par_iter().for_each(|t| {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let (n, to_eye) = ((b - a).cross(c - a), eye - a);
        // `n·e ≥ −10⁻⁴ |n| |e|`, squared where `n·e` is negative: no square roots.
        let n_dot_e = n.dot(to_eye);
        let margin = 1e-8 * n.length_squared() * to_eye.length_squared();
        if n_dot_e >= 0.0 || n_dot_e * n_dot_e <= margin {
            t.iter().for_each(|&i| front[i as usize].store(1, Ordering::Relaxed));
        }
    });
    front
}
