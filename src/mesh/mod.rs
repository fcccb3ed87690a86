//! Polygon meshes: the file's polygons kept for the lecture's per-polygon rules,
//! split into triangles for rasterization.
//!
//! - [`obj`]: OBJ loading through `tobj`; [`mtl`]: MTL materials; [`error`]: their errors.
//! - [`primitives`]: procedural shapes (spheres, cube, plane, cylinder, torus).
//! - [`teapot`]: the Utah teapot from Newell's Bézier patches.
//! - [`normals`]: Newell face normals and the averaged vertex normals
//!   `N_v = ΣN_k / |ΣN_k|`.
//! - [`build`]: [`Mesh::from_polygons`], which keeps each polygon whole for the
//!   per-polygon rules and splits it into triangles ([`triangulate`]: ear clipping).
//! - [`weld`]: which vertices share a position.

pub mod build;
pub mod error;
pub mod mtl;
pub mod normals;
pub mod obj;
pub mod primitives;
pub mod teapot;
pub mod triangulate;
pub mod weld;

pub use error::MeshError;

use glam::{Mat4, Vec3};

/// One polygon of the mesh: `count` consecutive entries of [`Mesh::corners`] from `first`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Polygon {
    /// Index of its first corner in [`Mesh::corners`].
    pub first: u32,
    /// Number of corners (≥ 3).
    pub count: u32,
}

/// How vertex normals are obtained (`normals = "auto" | "average" | "area"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalMode {
    /// The file's own normals (a primitive's analytic ones) where present, else `Average`.
    #[default]
    Auto,
    /// Always the lecture's average `N_v = ΣN_k / |ΣN_k|` of the unit normals of the
    /// polygons sharing the vertex.
    Average,
    /// Always the same average weighted by polygon area.
    #[serde(rename = "area")]
    AreaWeighted,
}

/// A polygon mesh with per-vertex normals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Vertex indices of every polygon, polygon after polygon.
    pub corners: Vec<u32>,
    /// The polygons as given (an OBJ quad stays one polygon).
    pub polygons: Vec<Polygon>,
    /// Unit Newell normal of each polygon.
    pub polygon_normals: Vec<Vec3>,
    /// Centroid (mean of the corners) of each polygon.
    pub polygon_centroids: Vec<Vec3>,
    /// The triangles drawn: vertex indices, counter-clockwise seen from the front.
    pub triangles: Vec<[u32; 3]>,
    /// The polygon each triangle was cut from.
    pub triangle_polygon: Vec<u32>,
    /// Whether every edge is shared by exactly two polygons (no boundary). Edges are
    /// compared by position, so a cube stored with separate vertices per face is closed.
    pub closed: bool,
}

impl Mesh {
    /// The vertex indices of polygon `p`.
    pub fn polygon(&self, p: usize) -> &[u32] {
        let poly = self.polygons[p];
        &self.corners[poly.first as usize..(poly.first + poly.count) as usize]
    }

    /// Applies an affine transform to positions (and its inverse transpose to normals),
    /// then refreshes the per-polygon data. A mirroring transform (negative determinant)
    /// would turn every polygon inside out, so the winding of polygons and triangles is
    /// reversed to keep the front (the side the normals point to) counter-clockwise.
    pub fn transform(&mut self, m: Mat4) {
        let normal_matrix = m.inverse().transpose();
        for p in &mut self.positions {
            *p = m.transform_point3(*p);
        }
        for n in &mut self.normals {
            *n = normal_matrix.transform_vector3(*n).normalize_or_zero();
        }
        if m.determinant() < 0.0 {
            for poly in &self.polygons {
                self.corners[poly.first as usize..(poly.first + poly.count) as usize].reverse();
            }
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
        self.refresh_polygons();
    }

    /// Recomputes polygon normals and centroids from the positions.
    pub fn refresh_polygons(&mut self) {
        let (normals, centroids) = (0..self.polygons.len())
            .map(|p| {
                let corners = self.polygon(p);
                let pts = corners.iter().map(|&i| self.positions[i as usize]);
                (normals::newell(pts.clone()), normals::centroid(pts))
            })
            .unzip();
        self.polygon_normals = normals;
        self.polygon_centroids = centroids;
    }

    /// The number of triangles drawn.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
}
