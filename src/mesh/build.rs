//! Building a [`Mesh`] from polygons: validation, triangulation, polygon normals and
//! centroids, vertex normals and the `closed` test.

use super::normals::{self, newell_vector};
use super::triangulate::EarClipper;
use super::weld::position_classes;
use super::{Mesh, NormalMode, Polygon};
use glam::Vec3;

/// A polygon is degenerate when its area is at most this fraction of its longest edge
/// squared (a sliver no pixel centre can fall in).
const SLIVER: f32 = 1e-7;

impl Mesh {
    /// Builds a mesh from vertex `positions` and `polygons` (each a list of vertex indices,
    /// counter-clockwise seen from the front).
    ///
    /// - Indices are validated; the error names the polygon and the index.
    /// - Degenerate polygons (fewer than 3 distinct corners after dropping repeated
    ///   consecutive indices, or no area) are skipped, so polygon `p` of the result is not
    ///   necessarily `polygons[p]`.
    /// - Each polygon stays one [`super::Polygon`] for the per-polygon rules (its unit
    ///   Newell normal and centroid) and is ear-clipped into triangles in its Newell plane.
    /// - Vertex normals follow `mode` (see [`NormalMode`]): the given ones for `Auto`
    ///   when present (a zero or non-finite given normal is replaced by the average), else
    ///   the lecture's average `N_v = ΣN_k / |ΣN_k|` over the polygons sharing the vertex
    ///   (a quad counts once), optionally area-weighted.
    /// - Where the average cancels (`ΣN_k ≈ 0`: a triangle and its reversed duplicate, as
    ///   in the Stanford bunny) a vertex has no normal facing all its polygons: each
    ///   polygon's corner there takes that polygon's own unit normal, the first polygon
    ///   on the vertex itself and each other polygon on a copy of it appended to
    ///   `positions` (same position), so no corner is shaded with a normal pointing away
    ///   from its polygon.
    /// - `weld`: vertices at identical positions share one normal accumulation (the mesh
    ///   keeps its vertices).
    /// - `closed` compares positions, not indices, so a cube with separate face vertices is
    ///   closed: every edge (between distinct positions) is shared by exactly two polygons.
    pub fn from_polygons(
        positions: Vec<Vec3>,
        polygons: &[Vec<u32>],
        given_normals: Option<Vec<Vec3>>,
        mode: NormalMode,
        weld: bool,
    ) -> Result<Mesh, String> {
        let counts: Vec<u32> = polygons.iter().map(|p| p.len() as u32).collect();
        let corners: Vec<u32> = polygons.concat();
        Mesh::from_corners(positions, &corners, &counts, given_normals, mode, weld)
    }

    /// [`Mesh::from_polygons`] for polygons given flat: polygon `p` has `counts[p]`
    /// consecutive indices of `corners`. Avoids one allocation per polygon for large
    /// procedural meshes.
    pub fn from_corners(
        positions: Vec<Vec3>,
        corners: &[u32],
        counts: &[u32],
        given_normals: Option<Vec<Vec3>>,
        mode: NormalMode,
        weld: bool,
    ) -> Result<Mesh, String> {
        validate(&positions, corners, counts, given_normals.as_deref())?;
        let mut mesh = Mesh { positions, ..Mesh::default() };
        let areas = mesh.add_polygons(corners, counts);
        let classes = position_classes(&mesh.positions);
        let identity: Vec<u32>;
        let key = if weld {
            &classes
        } else {
            identity = (0..mesh.positions.len() as u32).collect();
            &identity
        };
        let normals = mesh.vertex_normals(key, &areas, mode, given_normals);
        mesh.closed = mesh.is_closed(&classes);
        mesh.normals = mesh.own_normals_where_cancelled(normals);
        Ok(mesh)
    }

    /// Appends the non-degenerate polygons with their Newell normals, centroids and
    /// triangles; returns each kept polygon's area.
    fn add_polygons(&mut self, corners: &[u32], counts: &[u32]) -> Vec<f32> {
        let mut areas = Vec::with_capacity(counts.len());
        self.reserve(corners.len(), counts.len());
        let mut clipper = EarClipper::default();
        let mut start = 0usize;
        for &count in counts {
            let given = &corners[start..start + count as usize];
            start += count as usize;
            let first = self.corners.len();
            push_distinct(&mut self.corners, given);
            let polygon = &self.corners[first..];
            let pts = polygon.iter().map(|&i| self.positions[i as usize]);
            let newell = newell_vector(pts.clone());
            if polygon.len() < 3 || is_sliver(newell, polygon, &self.positions) {
                self.corners.truncate(first);
                continue;
            }
            let normal = newell.normalize();
            let p = self.polygons.len() as u32;
            let before = self.triangles.len();
            if polygon.len() == 3 {
                self.triangles.push([polygon[0], polygon[1], polygon[2]]);
            } else if is_convex_quad(polygon, &self.positions, normal) {
                let [a, b, c, d] = [polygon[0], polygon[1], polygon[2], polygon[3]];
                self.triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                clipper.clip(polygon, &self.positions, normal, &mut self.triangles);
            }
            let added = self.triangles.len() - before;
            self.triangle_polygon.extend(std::iter::repeat_n(p, added));
            self.polygon_centroids.push(normals::centroid(pts));
            self.polygon_normals.push(normal);
            let count = (self.corners.len() - first) as u32;
            self.polygons.push(Polygon { first: first as u32, count });
            areas.push(0.5 * newell.length());
        }
        areas
    }

    fn reserve(&mut self, corners: usize, polygons: usize) {
        self.corners.reserve(corners);
        self.polygons.reserve(polygons);
        self.polygon_normals.reserve(polygons);
        self.polygon_centroids.reserve(polygons);
        self.triangles.reserve(corners.saturating_sub(2 * polygons));
        self.triangle_polygon.reserve(corners.saturating_sub(2 * polygons));
    }

    /// Vertex normals per `mode`; `key` maps each vertex to its accumulation slot. `None`
    /// where the average cancels and no valid normal was given.
    fn vertex_normals(
        &self,
        key: &[u32],
        areas: &[f32],
        mode: NormalMode,
        given: Option<Vec<Vec3>>,
    ) -> Vec<Option<Vec3>> {
        let weighted = mode == NormalMode::AreaWeighted;
        let contributions = (0..self.polygons.len()).map(|p| {
            let n = self.polygon_normals[p];
            (self.polygon(p), if weighted { n * areas[p] } else { n })
        });
        let n = self.positions.len();
        let averaged = normals::accumulate(n, key, contributions);
        match (mode, given) {
            (NormalMode::Auto, Some(given)) => given
                .iter()
                .zip(averaged)
                .map(|(g, a)| g.is_finite().then(|| g.try_normalize()).flatten().or(a))
                .collect(),
            _ => averaged,
        }
    }

    /// The vertex normals, with each vertex that has none (`None`: its average cancels)
    /// given the unit normal of the first polygon using it, and each further polygon's
    /// corner there moved to a copy of the vertex with that polygon's own normal; the
    /// polygon's corners and triangles are renumbered to the copy.
    fn own_normals_where_cancelled(&mut self, normals: Vec<Option<Vec3>>) -> Vec<Vec3> {
        let mut out: Vec<Vec3> = normals.iter().map(|n| n.unwrap_or(Vec3::ZERO)).collect();
        if normals.iter().all(Option::is_some) {
            return out;
        }
        let mut owner = vec![u32::MAX; normals.len()];
        let mut copies = std::collections::HashMap::new(); // (polygon, vertex) → copy
        for (p, polygon) in self.polygons.iter().enumerate() {
            let p = p as u32;
            let normal = self.polygon_normals[p as usize];
            let range = polygon.first as usize..(polygon.first + polygon.count) as usize;
            for corner in &mut self.corners[range] {
                let v = *corner as usize;
                if normals[v].is_some() || owner[v] == p {
                    continue;
                }
                if owner[v] == u32::MAX {
                    (owner[v], out[v]) = (p, normal);
                    continue;
                }
                *corner = *copies.entry((p, *corner)).or_insert_with(|| {
                    self.positions.push(self.positions[v]);
                    out.push(normal);
                    (self.positions.len() - 1) as u32
                });
            }
        }
        for (t, &p) in self.triangles.iter_mut().zip(&self.triangle_polygon) {
            for v in t.iter_mut() {
                if let Some(&copy) = copies.get(&(p, *v)) {
                    *v = copy;
                }
            }
        }
        out
    }

    /// Whether every edge between distinct positions is used by exactly two polygons.
    /// Edges `(lo, hi)` are grouped by `lo` with a counting sort (linear), then each small
    /// group is sorted by `hi` and must hold every `hi` exactly twice.
    fn is_closed(&self, classes: &[u32]) -> bool {
        let mut start = vec![0u32; self.positions.len() + 1];
        self.for_each_edge(classes, |lo, _| start[lo as usize + 1] += 1);
        for v in 0..self.positions.len() {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut his = vec![0u32; start[self.positions.len()] as usize];
        self.for_each_edge(classes, |lo, hi| {
            his[fill[lo as usize] as usize] = hi;
            fill[lo as usize] += 1;
        });
        !his.is_empty()
            && start.windows(2).all(|w| {
                let group = &mut his[w[0] as usize..w[1] as usize];
                group.sort_unstable();
                group.chunk_by(|a, b| a == b).all(|run| run.len() == 2)
            })
    }

    /// Calls `f(lo, hi)` for every polygon edge between distinct position classes.
    fn for_each_edge(&self, classes: &[u32], mut f: impl FnMut(u32, u32)) {
        for p in 0..self.polygons.len() {
            let polygon = self.polygon(p);
            for (k, &a) in polygon.iter().enumerate() {
                let b = polygon[(k + 1) % polygon.len()];
                let (a, b) = (classes[a as usize], classes[b as usize]);
                if a != b {
                    f(a.min(b), a.max(b));
                }
            }
        }
    }
}

/// Checks indices, finiteness and the normal count; the error names polygon and index.
fn validate(
    positions: &[Vec3],
    corners: &[u32],
    counts: &[u32],
    normals: Option<&[Vec3]>,
) -> Result<(), String> {
    if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
        return Err(format!("vertex {v} has a non-finite position {}", positions[v]));
    }
    if let Some(normals) = normals.filter(|n| n.len() != positions.len()) {
        let (n, v) = (normals.len(), positions.len());
        return Err(format!("{n} normals given for {v} vertices"));
    }
    let total: u64 = counts.iter().map(|&c| c as u64).sum();
    if total != corners.len() as u64 {
        return Err(format!("polygon sizes sum to {total}, but {} indices given", corners.len()));
    }
    let mut start = 0usize;
    for (p, &count) in counts.iter().enumerate() {
        let polygon = &corners[start..start + count as usize];
        start += count as usize;
        if let Some(&i) = polygon.iter().find(|&&i| i as usize >= positions.len()) {
            let n = positions.len();
            return Err(format!("polygon {p}: vertex index {i} out of range ({n} vertices)"));
        }
    }
    Ok(())
}

/// Appends `given` without repeated consecutive indices (cyclically).
fn push_distinct(out: &mut Vec<u32>, given: &[u32]) {
    let first = out.len();
    for &i in given {
        if out.len() == first || out[out.len() - 1] != i {
            out.push(i);
        }
    }
    while out.len() > first + 1 && out[out.len() - 1] == out[first] {
        out.pop();
    }
}

/// Whether `polygon` is a quad turning left (about `normal`) at every corner by more than
/// the clipper's straight-corner limit: then the fan from corner 0 is what ear clipping
/// gives, found without setting the clipper up (the common case of quad meshes).
fn is_convex_quad(polygon: &[u32], positions: &[Vec3], normal: Vec3) -> bool {
    let [a, b, c, d] = match polygon {
        &[a, b, c, d] => [a, b, c, d].map(|i| positions[i as usize]),
        _ => return false,
    };
    let turns_left = |p: Vec3, q: Vec3, r: Vec3| {
        let (e, f) = (q - p, r - q);
        e.cross(f).dot(normal) > 1e-5 * e.length() * f.length()
    };
    turns_left(d, a, b) && turns_left(a, b, c) && turns_left(b, c, d) && turns_left(c, d, a)
}

/// Whether a polygon's area is negligible against its longest edge squared (or zero).
fn is_sliver(newell: Vec3, polygon: &[u32], positions: &[Vec3]) -> bool {
    let longest_sq = (0..polygon.len())
        .map(|k| {
            let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
            positions[a as usize].distance_squared(positions[b as usize])
        })
        .fold(0.0f32, f32::max);
    0.5 * newell.length() <= SLIVER * longest_sq
}
