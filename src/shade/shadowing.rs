//! Shadow lookups inside the per-pixel shaders, chosen at compile time: a shader generic
//! over [`Shadowing`] is compiled twice, and its [`Unshadowed`] copy carries no position,
//! no normal and no test — every associated type is `()` and every visibility the constant
//! 1, which folds away. [`Shadowed`] asks the frame's [`ShadowMaps`].
//!
//! Two uses: Phong already interpolates the surface point and needs only the triangle's
//! geometric normal ([`Shadowing::Face`]); fast Phong and per-pixel-shadowed Gouraud do
//! not, so [`Shadowing::Planes`] and [`Shadowing::Cursor`] add the planes of `P/w` and
//! `1/w` and the recurrences that step them, `P = (P/w)/(1/w)` exact under perspective.

use super::ObjectView;
use crate::raster::{Gradients, Plane, ScreenTriangle};
use crate::shadow::{ShadowMaps, TriangleVerdicts, Verdict};
use crate::simd::{F32s, Mask, Vec3s};
use glam::Vec3;

/// Whether and how a shader tests shadows.
pub trait Shadowing: Sync {
    /// Whether shadows are tested at all.
    const ENABLED: bool;
    /// Per triangle, for a shader that knows the surface point: the geometric normal.
    type Face: Send + Sync + 'static;
    /// Per triangle, for a shader that does not: the normal and the planes of `P/w`, `1/w`.
    type Planes: Send + Sync + 'static;
    /// Per pixel: `P/w` and `1/w`.
    type Cursor: Copy;

    /// The data of the original triangle `tri.id`.
    fn face(&self, view: &ObjectView, tri: &ScreenTriangle) -> Self::Face;
    /// The face and its position planes.
    fn planes(&self, view: &ObjectView, tri: &ScreenTriangle, grad: &Gradients) -> Self::Planes;
    /// The state at pixel centre `(x, y)`.
    fn cursor(&self, planes: &Self::Planes, x: f32, y: f32) -> Self::Cursor;
    /// One pixel to the right.
    fn step(&self, planes: &Self::Planes, cursor: &mut Self::Cursor);
    /// `pixels` to the right at once.
    fn advance(&self, planes: &Self::Planes, cursor: &mut Self::Cursor, pixels: u32) {
        (0..pixels).for_each(|_| self.step(planes, cursor));
    }
    /// The surface point under the cursor.
    fn point(&self, cursor: &Self::Cursor) -> Vec3;
    /// The surface points of the cursor's pixel and the next `LANES − 1` to its right,
    /// one per lane (`P/w` and `1/w` stepped by a multiply, as Phong's wide path does).
    fn points_wide(&self, planes: &Self::Planes, cursor: &Self::Cursor) -> Vec3s;
    /// The face of `planes`.
    fn face_of<'p>(&self, planes: &'p Self::Planes) -> &'p Self::Face;
    /// The fraction of light `light` reaching `p` on `face`.
    fn visibility(&self, face: &Self::Face, light: usize, p: Vec3) -> f32;
    /// [`Shadowing::visibility`] of one point per lane (lanes outside `wanted`: any value).
    fn visibility_wide(&self, face: &Self::Face, light: usize, p: Vec3s, wanted: Mask) -> F32s;
}

/// No shadows: nothing stored, nothing tested.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unshadowed;

impl Shadowing for Unshadowed {
    const ENABLED: bool = false;
    type Face = ();
    type Planes = ();
    type Cursor = ();

    #[inline]
    fn face(&self, _: &ObjectView, _: &ScreenTriangle) {}
    #[inline]
    fn planes(&self, _: &ObjectView, _: &ScreenTriangle, _: &Gradients) {}
    #[inline]
    fn cursor(&self, _: &(), _: f32, _: f32) {}
    #[inline]
    fn step(&self, _: &(), _: &mut ()) {}
    #[inline]
    fn point(&self, _: &()) -> Vec3 {
        Vec3::ZERO
    }
    #[inline]
    fn points_wide(&self, _: &(), _: &()) -> Vec3s {
        Vec3s::splat(Vec3::ZERO)
    }
    #[inline]
    fn face_of<'p>(&self, planes: &'p ()) -> &'p () {
        planes
    }
    #[inline]
    fn visibility(&self, _: &(), _: usize, _: Vec3) -> f32 {
        1.0
    }
    #[inline]
    fn visibility_wide(&self, _: &(), _: usize, _: Vec3s, _: Mask) -> F32s {
        F32s::splat(1.0)
    }
}

/// Shadows from the frame's maps.
#[derive(Clone, Copy, Debug)]
pub struct Shadowed<'a> {
    /// The maps, one per light.
    pub maps: &'a ShadowMaps,
    /// The index in the scene of the object drawn (whose triangles the maps' verdicts
    /// are kept for).
    pub object: usize,
}

/// The screen area (pixels) from which a triangle is judged whole by each light the
/// first time it is drawn ([`ShadowMaps::verdicts`]; a smaller one the second time, so
/// that a frame drawn once does not judge triangles that hold a pixel or two).
pub const JUDGED_AREA: f32 = 4.0;

/// A triangle's geometric normal `N_g = (P_1 − P_0) × (P_2 − P_0)`, normalised, and what
/// each light's map says of the whole triangle.
#[derive(Clone, Copy, Debug)]
pub struct ShadowFace {
    /// `N_g`.
    pub normal: Vec3,
    /// The lights that light all of it, or none of it.
    pub verdicts: TriangleVerdicts,
}

/// The face with the planes of `P/w` and `1/w`.
pub struct PositionPlanes {
    normal: ShadowFace,
    position: Plane<Vec3>,
    inv_w: Plane<f32>,
}

/// `P/w` and `1/w` at one pixel.
#[derive(Clone, Copy, Debug)]
pub struct PositionCursor {
    position: Vec3,
    inv_w: f32,
}

impl PositionCursor {
    /// `1/w` at the pixel.
    #[inline]
    pub fn inv_w(&self) -> f32 {
        self.inv_w
    }

    /// `1/w` at the pixel and the next `LANES − 1` to its right, one per lane.
    #[inline]
    pub fn inv_w_wide(&self, planes: &PositionPlanes) -> F32s {
        F32s::splat(self.inv_w) + F32s::lane_index() * F32s::splat(planes.inv_w.a)
    }
}

impl Shadowing for Shadowed<'_> {
    const ENABLED: bool = true;
    type Face = ShadowFace;
    type Planes = PositionPlanes;
    type Cursor = PositionCursor;

    #[inline]
    fn face(&self, view: &ObjectView, tri: &ScreenTriangle) -> ShadowFace {
        let [a, b, c] = view.vertex_positions(tri.id);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        let worth = screen_area(tri) >= JUDGED_AREA;
        let verdicts = self.maps.verdicts(self.object, tri.id, ([a, b, c], normal), worth);
        ShadowFace { normal, verdicts }
    }

    fn planes(&self, view: &ObjectView, tri: &ScreenTriangle, grad: &Gradients) -> PositionPlanes {
        let q = tri.v.map(|v| v.inv_w);
        let p = tri.attr(view.vertex_positions(tri.id));
        PositionPlanes {
            normal: self.face(view, tri),
            position: grad.plane(p[0] * q[0], p[1] * q[1], p[2] * q[2]),
            inv_w: grad.plane(q[0], q[1], q[2]),
        }
    }

    #[inline]
    fn cursor(&self, s: &PositionPlanes, x: f32, y: f32) -> PositionCursor {
        PositionCursor { position: s.position.at(x, y), inv_w: s.inv_w.at(x, y) }
    }

    #[inline]
    fn step(&self, s: &PositionPlanes, c: &mut PositionCursor) {
        c.position += s.position.a;
        c.inv_w += s.inv_w.a;
    }

    /// `k` steps as one multiply each.
    #[inline]
    fn advance(&self, s: &PositionPlanes, c: &mut PositionCursor, pixels: u32) {
        let k = pixels as f32;
        c.position += s.position.a * k;
        c.inv_w += s.inv_w.a * k;
    }

    #[inline]
    fn point(&self, c: &PositionCursor) -> Vec3 {
        c.position / c.inv_w
    }

    #[inline]
    fn points_wide(&self, s: &PositionPlanes, c: &PositionCursor) -> Vec3s {
        let w = F32s::splat(1.0) / c.inv_w_wide(s);
        Vec3s::ramp(c.position, s.position.a).scale(w)
    }

    #[inline]
    fn face_of<'p>(&self, planes: &'p PositionPlanes) -> &'p ShadowFace {
        &planes.normal
    }

    // The verdicts inlined into the shaders (most pixels' lights are decided by their
    // triangle's), the lookups of open ones called.
    #[inline(always)]
    fn visibility(&self, face: &ShadowFace, light: usize, p: Vec3) -> f32 {
        match face.verdicts.of(light) {
            Verdict::Lit => 1.0,
            Verdict::Dark => 0.0,
            Verdict::Open => self.open(face, light, p),
        }
    }

    #[inline(always)]
    fn visibility_wide(&self, face: &ShadowFace, light: usize, p: Vec3s, wanted: Mask) -> F32s {
        match face.verdicts.of(light) {
            Verdict::Lit => F32s::splat(1.0),
            Verdict::Dark => F32s::splat(0.0),
            Verdict::Open => self.open_wide(face, light, p, wanted),
        }
    }
}

impl Shadowed<'_> {
    /// The lookup of an open triangle's point.
    #[inline(never)]
    fn open(&self, face: &ShadowFace, light: usize, p: Vec3) -> f32 {
        self.maps.visibility(light, p, face.normal)
    }

    /// The lookup of an open triangle's points, one per lane.
    #[inline(never)]
    fn open_wide(&self, face: &ShadowFace, light: usize, p: Vec3s, wanted: Mask) -> F32s {
        self.maps.visibility_wide(light, p, face.normal, wanted)
    }
}

/// The area of `tri` on the screen, pixels.
#[inline]
fn screen_area(tri: &ScreenTriangle) -> f32 {
    let [a, b, c] = tri.v;
    ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)).abs() * 0.5
}
