//! Constant-intensity (flat) shading: one intensity per polygon of the mesh, evaluated
//! once at its centroid with its (Newell) face normal — not OpenGL's provoking vertex.
//! Shadows likewise: each light's visibility is tested once, at the centroid, so a
//! polygon is lit or shadowed as a whole (fractionally where the filter straddles an
//! edge) and shadow boundaries follow the receiver's polygons.

use super::ObjectView;
use crate::lighting::Rgb;
use crate::raster::{Gradients, ScreenTriangle, TriangleShader};
use crate::simd::{Mask, Vec3s};

/// Flat shading of one object.
///
/// The polygon's intensity is evaluated in the triangle setup, so only for the triangles
/// that are drawn: back faces the rule culls and triangles outside the view cost nothing
/// (half of a closed mesh's polygons face away). A polygon split into several triangles,
/// or a triangle cut by clipping, evaluates it once for each, to the same value.
pub struct Flat<'a> {
    view: &'a ObjectView<'a>,
}

impl<'a> Flat<'a> {
    /// Flat shading of `view`'s object.
    pub fn new(view: &'a ObjectView<'a>) -> Self {
        Flat { view }
    }

    /// The model evaluated once for polygon `p`: at the centroid `P_c`, with the face
    /// normal `N` (flipped toward the eye under two-sided lighting), `V` from `P_c` to the
    /// eye and each light's shadow visibility at `P_c`.
    fn polygon_intensity(&self, p: usize) -> Rgb {
        let (view, mesh) = (self.view, self.view.mesh);
        let (c, mut n) = (mesh.polygon_centroids[p], mesh.polygon_normals[p]);
        if view.two_sided && n.dot(view.eye - c) < 0.0 {
            n = -n;
        }
        match view.shadows {
            None => view.intensity(c, n),
            Some(maps) => view.intensity_with(c, n, |i, p| maps.visibility(i, p, n)),
        }
    }
}

impl TriangleShader for Flat<'_> {
    type Setup = Rgb;
    type Cursor = ();

    #[inline]
    fn setup(&self, tri: &ScreenTriangle, _: &Gradients) -> Option<Rgb> {
        let polygon = self.view.mesh.triangle_polygon[tri.id as usize];
        Some(self.polygon_intensity(polygon as usize))
    }

    #[inline]
    fn cursor(&self, _: &Rgb, _: f32, _: f32) {}

    #[inline]
    fn step(&self, _: &Rgb, _: &mut ()) {}

    #[inline]
    fn shade(&self, i: &Rgb, _: &()) -> Rgb {
        *i
    }

    const WIDE: bool = true;

    #[inline]
    fn shade_wide(&self, i: &Rgb, _: &(), _: Mask) -> Vec3s {
        Vec3s::splat(*i)
    }

    #[inline]
    fn advance(&self, _: &Rgb, _: &mut (), _: u32) {}
}
