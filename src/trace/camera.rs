//! Primary rays: one through each image point, as the rasterizer's gluLookAt +
//! gluPerspective camera projects it.

use super::ray::Ray;
use crate::scene::Camera;
use crate::simd::F32s;
use glam::{Mat4, Vec3};

/// The camera prepared for an image of `width × height` pixels.
///
/// Image point `(x, y)` (pixel `(col, row)` has its centre at `(col + 0.5, row + 0.5)`,
/// row 0 at the top) has normalised device coordinates
/// `x_ndc = 2x/width − 1`, `y_ndc = 1 − 2y/height`; its eye-space direction is
/// `(x_ndc · aspect · tan(fov_y/2), y_ndc · tan(fov_y/2), −1)`, which projection by
/// `Camera::projection(aspect)` maps back to `(x_ndc, y_ndc)`. The inverse of
/// `Camera::view` takes it to world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimaryRays {
    eye_to_world: Mat4,
    eye: Vec3,
    half_width: f32,
    half_height: f32,
    width: f32,
    height: f32,
    near: f32,
    far: f32,
}

impl PrimaryRays {
    /// The primary rays of `camera` for a `width × height` image.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let tan = (camera.fov_y.to_radians() * 0.5).tan();
        let aspect = width as f32 / height as f32;
        let eye_to_world = camera.view().inverse();
        PrimaryRays {
            eye_to_world,
            eye: eye_to_world.transform_point3(Vec3::ZERO),
            half_width: tan * aspect,
            half_height: tan,
            width: width as f32,
            height: height as f32,
            near: camera.near,
            far: camera.far,
        }
    }

    /// The ray through image point `(x, y)` and its parameter range `[t_min, t_max]`,
    /// which spans eye-space depths `near` to `far` (the rasterizer's clipping planes).
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> (Ray, f32, f32) {
        let x_ndc = 2.0 * x / self.width - 1.0;
        let y_ndc = 1.0 - 2.0 * y / self.height;
        let d_eye = Vec3::new(x_ndc * self.half_width, y_ndc * self.half_height, -1.0);
        // One unit of depth is |d_eye| along the unit ray.
        let scale = d_eye.length();
        let dir = self.eye_to_world.transform_vector3(d_eye / scale);
        (Ray { origin: self.eye, dir }, self.near * scale, self.far * scale)
    }

    /// [`PrimaryRays::ray`] for [`LANES`](crate::simd::LANES) image points at once, lane by lane by the same
    /// operations (glam's `length` and `transform_vector3` spelt out in their order):
    /// the rays' directions by axis and their ranges `(t_min, t_max)`; they all start at
    /// [`PrimaryRays::origin`].
    #[inline]
    pub fn rays_in_lanes(&self, x: F32s, y: F32s) -> ([F32s; 3], (F32s, F32s)) {
        let [one, two] = [1.0, 2.0].map(F32s::splat);
        let x_ndc = two * x / F32s::splat(self.width) - one;
        let y_ndc = one - two * y / F32s::splat(self.height);
        let d_eye =
            [x_ndc * F32s::splat(self.half_width), y_ndc * F32s::splat(self.half_height), -one];
        let scale = (d_eye[0] * d_eye[0] + d_eye[1] * d_eye[1] + d_eye[2] * d_eye[2]).sqrt();
        let unit = d_eye.map(|c| c / scale);
        let m = &self.eye_to_world;
        let axes = [m.x_axis, m.y_axis, m.z_axis];
        let dir = [0, 1, 2].map(|a| {
            let column = |j: usize| F32s::splat(axes[j][a]) * unit[j];
            column(2) + (column(1) + column(0))
        });
        (dir, (F32s::splat(self.near) * scale, F32s::splat(self.far) * scale))
    }

    /// Where every primary ray starts: the eye.
    pub fn origin(&self) -> Vec3 {
        self.eye
    }
}
