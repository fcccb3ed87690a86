//! The light at the view position: the views a depth map is rendered from and the
//! fitting of their depth ranges to the scene.
//!
//! A view is an orthonormal frame at `origin` — `right`, `up`, and `forward`, the
//! direction the light looks — with a projection: perspective from a positional light,
//! orthographic for a directional one. Light eye space is `e = (right·q, up·q, forward·q)`
//! with `q = P − origin`; `e.z` is the *linear depth* `d` every map stores and every lookup
//! compares.

use glam::{Mat4, Vec3, Vec4};

/// How a view projects onto its square map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// From the light's position; `tan_half = tan(fov/2)`, the same in x and y.
    Perspective {
        /// Tangent of half the field of view.
        tan_half: f32,
    },
    /// Parallel rays (a directional light); the map covers `[−half, half]²` in `e.x, e.y`.
    Orthographic {
        /// Half the side of the covered square, world units.
        half: f32,
    },
}

/// One view of a light: the camera a depth map is rendered with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The light's position (perspective), or a point on the central ray (orthographic).
    pub origin: Vec3,
    /// Map x axis (world).
    pub right: Vec3,
    /// Map y axis (world; map rows run downward, against it).
    pub up: Vec3,
    /// The viewing direction (world, unit).
    pub forward: Vec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Linear depth of the near plane (> 0 for perspective).
    pub near: f32,
    /// Linear depth of the far plane (> near).
    pub far: f32,
}

impl View {
    /// An orthonormal frame looking along `forward` (normalised here), `up` close to `+Y`
    /// (or `+Z` when looking nearly straight up or down).
    pub fn looking(origin: Vec3, forward: Vec3, projection: Projection) -> View {
        let forward = forward.normalize();
        let up_hint = if forward.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        let right = forward.cross(up_hint).normalize();
        let up = right.cross(forward);
        View { origin, right, up, forward, projection, near: 0.0, far: 1.0 }
    }

    /// `P` in light eye space: `(right·q, up·q, forward·q)`, `q = P − origin`.
    #[inline]
    pub fn eye(&self, p: Vec3) -> Vec3 {
        let q = p - self.origin;
        Vec3::new(self.right.dot(q), self.up.dot(q), self.forward.dot(q))
    }

    /// A direction in light eye space.
    #[inline]
    pub fn eye_direction(&self, n: Vec3) -> Vec3 {
        Vec3::new(self.right.dot(n), self.up.dot(n), self.forward.dot(n))
    }

    /// World → clip space for the rasterizer: `x, y` to `[−1, 1]` over the map, window
    /// depth `0` at `near` and `1` at `far`.
    pub fn clip_matrix(&self) -> Mat4 {
        let o = self.origin;
        let row = |a: Vec3| a.extend(-a.dot(o));
        let view =
            Mat4::from_cols(row(self.right), row(self.up), row(self.forward), Vec4::W).transpose();
        let (n, f) = (self.near, self.far);
        let projection = match self.projection {
            Projection::Perspective { tan_half: t } => Mat4::from_cols(
                Vec4::new(1.0 / t, 0.0, 0.0, 0.0),
                Vec4::new(0.0, 1.0 / t, 0.0, 0.0),
                Vec4::new(0.0, 0.0, (f + n) / (f - n), 1.0),
                Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
            ),
            Projection::Orthographic { half: h } => Mat4::from_cols(
                Vec4::new(1.0 / h, 0.0, 0.0, 0.0),
                Vec4::new(0.0, 1.0 / h, 0.0, 0.0),
                Vec4::new(0.0, 0.0, 2.0 / (f - n), 0.0),
                Vec4::new(0.0, 0.0, -(f + n) / (f - n), 1.0),
            ),
        };
        projection * view
    }

    /// The linear depth `d` of window depth `z_win` (the inverse of the projection's
    /// depth mapping): perspective `d = 2fn / ((f + n) − z_ndc (f − n))`, orthographic
    /// `d = n + z_win (f − n)`; `+∞` stays `+∞` (nothing drawn).
    #[inline]
    pub fn linear_depth(&self, z_win: f32) -> f32 {
        self.linear_depth_fn()(z_win)
    }

    /// [`View::linear_depth`] with the projection chosen once: a branch-free function
    /// for converting a whole map (the compiler vectorises the loop calling it).
    #[inline]
    pub fn linear_depth_fn(&self) -> impl Fn(f32) -> f32 + Sync {
        let (n, f) = (self.near, self.far);
        let perspective = matches!(self.projection, Projection::Perspective { .. });
        let (two_fn, f_plus_n, f_minus_n) = (2.0 * f * n, f + n, f - n);
        move |z_win: f32| {
            let d = if perspective {
                let z_ndc = 2.0 * z_win - 1.0;
                two_fn / (f_plus_n - z_ndc * f_minus_n)
            } else {
                n + z_win * f_minus_n
            };
            if z_win.is_finite() {
                d
            } else {
                f32::INFINITY
            }
        }
    }

    /// Map coordinates in `[−1, 1]²` (x right, y up) of eye-space `e`, if in front.
    #[inline]
    pub fn ndc(&self, e: Vec3) -> Option<(f32, f32)> {
        match self.projection {
            Projection::Perspective { tan_half } => {
                (e.z > 0.0).then(|| (e.x / (e.z * tan_half), e.y / (e.z * tan_half)))
            }
            Projection::Orthographic { half } => Some((e.x / half, e.y / half)),
        }
    }

    /// The world-space side of one texel of a `size`-texel map at linear depth `d`.
    #[inline]
    pub fn texel_size(&self, d: f32, size: u32) -> f32 {
        match self.projection {
            Projection::Perspective { tan_half } => 2.0 * tan_half * d / size as f32,
            Projection::Orthographic { half } => 2.0 * half / size as f32,
        }
    }
}

/// The six views of a cube map, `+X, −X, +Y, −Y, +Z, −Z`, each a little wider than 90°
/// (`tan_half ≥ 1`) so that a filter kernel around any point of its own 90° sector stays
/// inside it.
pub fn cube_views(origin: Vec3, tan_half: f32) -> [View; 6] {
    let projection = Projection::Perspective { tan_half };
    [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z]
        .map(|axis| View::looking(origin, axis, projection))
}

/// The cube face whose 90° sector contains direction `q` (from the light), by its
/// largest component: the index into [`cube_views`].
#[inline]
pub fn cube_face(q: Vec3) -> usize {
    let a = q.abs();
    if a.x >= a.y && a.x >= a.z {
        usize::from(q.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(q.y < 0.0)
    } else {
        4 + usize::from(q.z < 0.0)
    }
}

/// The factor `1/(1 − 2m/N)` that widens a view so that `m` texels of an `N`-texel map lie
/// beyond the region it must cover, `m = min(pcf + 1, N/4)`.
pub fn margin_factor(size: u32, pcf: u32) -> f32 {
    let m = (pcf + 1).min(size / 4) as f32;
    1.0 / (1.0 - 2.0 * m / size as f32)
}

/// Near planes closer than this fraction of the far plane are pushed out to it: the
/// hyperbolic window depth keeps about `2⁻²⁴ · far/near` relative precision at the far
/// plane (here `6·10⁻⁵ far`, a thirtieth of the default constant bias when the light is
/// within the scene, `far ≈ D`). Casters nearer to the light than this are clipped away
/// (they could only shadow a tiny solid angle).
pub const MIN_NEAR_FRACTION: f32 = 1e-3;

/// The depth range of perspective views from `origin` whose rays make at most the angle
/// `acos(cos_corner)` with their axis: far beyond every point of `points`, near before
/// every caster triangle (`caster_distance`: a lower bound of their distance to the
/// light). `None` if nothing lies at a positive distance.
pub fn perspective_range(
    max_distance: f32,
    caster_distance: f32,
    cos_corner: f32,
) -> Option<(f32, f32)> {
    if !(max_distance > 0.0 && max_distance.is_finite()) {
        return None;
    }
    let far = max_distance * 1.01 + 1e-6;
    let near = (0.95 * caster_distance * cos_corner).clamp(far * MIN_NEAR_FRACTION, far * 0.5);
    Some((near, far))
}

/// Fits the orthographic view along `direction` to the points' bounds (in the light's
/// frame), widened by `margin` (see [`margin_factor`]). `None` without finite points.
pub fn directional_view(
    direction: Vec3,
    points: impl Iterator<Item = Vec3>,
    margin: f32,
) -> Option<View> {
    let frame = View::looking(Vec3::ZERO, direction, Projection::Orthographic { half: 1.0 });
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in points.filter(|p| p.is_finite()) {
        let e = frame.eye(p);
        (lo, hi) = (lo.min(e), hi.max(e));
    }
    if !lo.is_finite() || !hi.is_finite() {
        return None;
    }
    let centre = (lo + hi) * 0.5;
    let extent = (hi - lo).max_element().max(1e-3);
    let half = 0.5 * (hi.x - lo.x).max(hi.y - lo.y).max(1e-3 * extent) * margin;
    let pad = 0.01 * extent;
    Some(View {
        origin: frame.right * centre.x + frame.up * centre.y,
        projection: Projection::Orthographic { half },
        near: lo.z - pad,
        far: hi.z + pad,
        ..frame
    })
}
