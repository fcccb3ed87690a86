//! The lecture's scan of a whole polygon, for screen-space Gouraud shading: along each
//! edge the scan line crosses, `I_4 = (y_4 − y_2)/(y_1 − y_2) I_1 + (y_1 − y_4)/(y_1 − y_2) I_2`,
//! then along the scan line between the two crossings,
//! `I_p = (x_5 − x_p)/(x_5 − x_4) I_4 + (x_p − x_4)/(x_5 − x_4) I_5`.
//!
//! The rasterizer draws triangles. On a triangle both steps are one plane; on a polygon
//! of more corners they are not, and interpolating each of its triangles on its own plane
//! draws a crease along the cut (and the result depends on which diagonal was cut). So a
//! triangle cut from a convex polygon takes its values from the polygon's edges at each
//! scan line ([`ScreenPolygons::crossings`]): the triangles of a polygon then show one
//! scan of the whole polygon, as the lecture's method draws it.
//!
//! Scanned so: polygons of four or more corners, all in front of the eye (`w > 0`),
//! convex on the screen and not degenerate. Any other triangle keeps its own plane.

use crate::mesh::Mesh;
use crate::raster::edge::{snap, SUBPIXEL_BITS};
use glam::{Vec2, Vec4};
use rayon::prelude::*;

/// Where a scan line crosses a polygon's edge from vertex `a` to vertex `b`: at `x`, with
/// the value `(1 − t) A_a + t A_b` of any per-vertex attribute `A`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Screen x of the crossing.
    pub x: f32,
    /// The edge's first vertex (mesh index).
    pub a: u32,
    /// The edge's second vertex.
    pub b: u32,
    /// How far along the edge, from `a` (0) to `b` (1).
    pub t: f32,
}

/// The screen positions of a mesh's vertices in one draw, and which polygons are scanned.
pub struct ScreenPolygons<'a> {
    mesh: &'a Mesh,
    /// Each vertex's position in pixels, as the rasterizer snaps it; `None` behind the eye.
    xy: Vec<Option<Vec2>>,
    /// Whether each polygon is scanned whole (decided once a polygon, not per triangle).
    scanned: Vec<bool>,
}

impl<'a> ScreenPolygons<'a> {
    /// The screen positions of `mesh`'s vertices from their clip coordinates `clip`, in a
    /// `width × height` frame.
    pub fn new(mesh: &'a Mesh, clip: &[Vec4], width: u32, height: u32) -> Self {
        let (w, h) = (width as f32, height as f32);
        let q = 1.0 / (1i64 << SUBPIXEL_BITS) as f32;
        let xy = (clip.par_iter())
            .map(|c| {
                let inv_w = 1.0 / c.w;
                let x = snap((c.x * inv_w * 0.5 + 0.5) * w) as f32 * q;
                let y = snap((0.5 - c.y * inv_w * 0.5) * h) as f32 * q;
                (c.w > 0.0).then_some(Vec2::new(x, y))
            })
            .collect::<Vec<_>>();
        let scanned = (0..mesh.polygons.len())
            .into_par_iter()
            .map(|p| {
                let corners = mesh.polygon(p);
                let screen: Option<Vec<Vec2>> = corners.iter().map(|&v| xy[v as usize]).collect();
                corners.len() > 3 && screen.is_some_and(|s| convex(&s))
            })
            .collect();
        ScreenPolygons { mesh, xy, scanned }
    }

    /// The polygon triangle `id` was cut from, if it is scanned as a polygon.
    pub fn scanned(&self, id: u32) -> Option<u32> {
        let p = self.mesh.triangle_polygon[id as usize];
        self.scanned[p as usize].then_some(p)
    }

    /// The two crossings of scan line `y` with polygon `p`'s edges, leftmost first; `None`
    /// where the line misses it or meets it in one point.
    pub fn crossings(&self, p: u32, y: f32) -> Option<(Crossing, Crossing)> {
        let corners = self.mesh.polygon(p as usize);
        let position = |v: u32| self.xy[v as usize].unwrap_or_default();
        let edges = (0..corners.len()).map(|k| (corners[k], corners[(k + 1) % corners.len()]));
        let mut hits = edges.filter_map(|(a, b)| crossing(a, b, position(a), position(b), y));
        let first = hits.next()?;
        let (left, right) = hits.fold((first, first), |(l, r), c| {
            (if c.x < l.x { c } else { l }, if c.x > r.x { c } else { r })
        });
        (right.x > left.x).then_some((left, right))
    }
}

/// Where scan line `y` crosses the edge from `a` (at `pa`) to `b` (at `pb`), the edge's
/// lower end included and its upper end not, so a vertex is met once.
pub fn crossing(a: u32, b: u32, pa: Vec2, pb: Vec2, y: f32) -> Option<Crossing> {
    let (lo, hi) = if pa.y <= pb.y { (pa.y, pb.y) } else { (pb.y, pa.y) };
    if !(lo <= y && y < hi) {
        return None;
    }
    // t = (y − y_a)/(y_b − y_a): the lecture's weights of I_1 and I_2 at y_4.
    let t = (y - pa.y) / (pb.y - pa.y);
    Some(Crossing { x: pa.x + t * (pb.x - pa.x), a, b, t })
}

/// Whether the polygon `xy` is convex and not degenerate: every turn the same way, none
/// straight, and one turn around in all (a star's turns are one-signed too).
fn convex(xy: &[Vec2]) -> bool {
    let n = xy.len();
    let turn = |k: usize| (xy[(k + 1) % n] - xy[k]).perp_dot(xy[(k + 2) % n] - xy[(k + 1) % n]);
    let turns: Vec<f32> = (0..n).map(turn).collect();
    let one_way = turns.iter().all(|&t| t > 0.0) || turns.iter().all(|&t| t < 0.0);
    let angle: f32 = (0..n)
        .map(|k| {
            let (u, v) = (xy[(k + 1) % n] - xy[k], xy[(k + 2) % n] - xy[(k + 1) % n]);
            u.perp_dot(v).atan2(u.dot(v)).abs()
        })
        .sum();
    one_way && (angle - std::f32::consts::TAU).abs() < 1e-3
}
