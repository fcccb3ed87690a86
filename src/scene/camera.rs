//! The viewing transform, as gluLookAt and gluPerspective define it.

use glam::{Mat4, Vec3, Vec4};

/// A perspective camera: eye, target and up as gluLookAt; `fov_y` (degrees), aspect,
/// near and far as gluPerspective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The eye (viewer) position.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// The up direction.
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y: f32,
    /// Distance to the near clipping plane (> 0).
    pub near: f32,
    /// Distance to the far clipping plane (> near).
    pub far: f32,
}

impl Camera {
    /// gluLookAt: world → eye space, the eye at the origin looking down −z.
    pub fn view(&self) -> Mat4 {
        // The directions in f64: |target − eye|² overflows f32 for coordinates past ~1e19.
        let f = (self.target.as_dvec3() - self.eye.as_dvec3()).normalize();
        let s = f.cross(self.up.as_dvec3()).normalize();
        let (f, s) = (f.as_vec3(), s.as_vec3());
        let u = s.cross(f);
        Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        )
    }

    /// gluPerspective: eye space → clip space, depth mapped to `[−w, w]`.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let f = 1.0 / (self.fov_y.to_radians() * 0.5).tan();
        let (n, far) = (self.near, self.far);
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, (far + n) / (n - far), -1.0),
            Vec4::new(0.0, 0.0, 2.0 * far * n / (n - far), 0.0),
        )
    }

    /// World → clip space for an image of the given aspect (width / height).
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }
}

impl Camera {
    /// What a scene file's absent `[camera]` keys take (`docs/scene-format.md`, and the
    /// explorer's key table, `scene::keys`, read it).
    pub const DEFAULT: Camera = Camera {
        eye: Vec3::new(0.0, 1.0, 4.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y: 45.0,
        near: 0.1,
        far: 100.0,
    };
}

impl Default for Camera {
    fn default() -> Self {
        Camera::DEFAULT
    }
}
