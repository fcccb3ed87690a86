//! Exact primitives: spheres and cylinders intersected in closed form, with their exact
//! normals, instead of as the triangles that tessellate them ([`crate::scene::Analytic`]).
//!
//! Each shape is the unit shape of its primitive placed by the object's `M = T · R · S`.
//! A ray `o + t d` is taken to object space as `o' = M⁻¹ o`, `d' = M⁻¹ d` (`d'` is not
//! renormalised, so `t` is the world ray's own and hits compare with the triangles'), met
//! with the unit shape, and the normal taken back by the inverse transpose,
//! `N = normalize((M⁻¹)ᵀ N')`, which is exact for a non-uniformly scaled sphere (an
//! ellipsoid) too. The `plane` primitive, a finite square, is already exact as its two
//! triangles; the torus (a quartic) and the teapot stay tessellated.

use super::bvh::{pad, Aabb, BoxRay, Leaves, Tree};
use super::packet::RayPacket;
use super::ray::Ray;
use crate::scene::{Analytic, Exact};
use crate::simd::{F32s, Mask, LANES};
use glam::{Affine3A, Mat3A, Vec3, Vec3A};

/// One placed shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    exact: Exact,
    to_object: Affine3A,
    to_world: Affine3A,
    /// `(M⁻¹)ᵀ` of the linear part: object-space normals to world space.
    normal_to_world: Mat3A,
    /// Index into [`crate::scene::Scene::objects`].
    pub object: u32,
}

/// Where a ray crosses a shape: its parameter and which part of the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// The ray parameter.
    pub t: f32,
    /// The part crossed.
    pub part: Part,
}

/// A part of a shape's surface, which decides how a point on it is projected onto it
/// and what its normal is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The unit sphere.
    Sphere,
    /// The cylinder's side, `x² + z² = 1`.
    Side,
    /// The disc at `y = +1` (`true`) or `y = −1`.
    Cap(bool),
}

/// The surface at a crossing, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// The point, projected onto the exact surface in object space, then placed.
    pub p: Vec3,
    /// The unit outward normal.
    pub n: Vec3,
}

impl Shape {
    /// The shape `a` of object `object`.
    pub fn new(a: &Analytic, object: u32) -> Shape {
        let to_world = Affine3A::from_mat4(a.to_world);
        let to_object = Affine3A::from_mat4(a.to_object);
        let normal_to_world = to_object.matrix3.transpose();
        Shape { exact: a.shape, to_object, to_world, normal_to_world, object }
    }

    /// The world-space box: the unit cube `[−1, 1]³`, which holds both unit shapes,
    /// placed, padded as the triangles' are.
    pub fn bounds(&self) -> Aabb {
        let corner = |k: u32| Vec3A::new(sign(k & 1), sign(k & 2), sign(k & 4));
        let placed = (0..8).map(|k| self.to_world.transform_point3a(corner(k)));
        pad(placed.fold(Aabb::EMPTY, |b, p| Aabb { min: b.min.min(p), max: b.max.max(p) }))
    }

    /// The ray in object space, `(o', d')`.
    #[inline]
    fn local(&self, ray: &Ray) -> (Vec3A, Vec3A) {
        let o = self.to_object.transform_point3a(ray.origin.into());
        (o, self.to_object.transform_vector3a(ray.dir.into()))
    }

    /// Every crossing with `t_min < t < t_max` (at most two for these convex shapes,
    /// four candidates for the cylinder), unordered; `None` for a missing one.
    #[inline]
    pub fn crossings(&self, ray: &Ray, t_min: f32, t_max: f32) -> [Option<Crossing>; 4] {
        let (o, d) = self.local(ray);
        let within = |t: f32, part| (t_min < t && t < t_max).then_some(Crossing { t, part });
        match self.exact {
            Exact::Sphere => {
                let [t0, t1] = unit_roots(o, d).map_or([f32::NAN; 2], |(a, b)| [a, b]);
                [within(t0, Part::Sphere), within(t1, Part::Sphere), None, None]
            }
            Exact::Cylinder { capped } => {
                let [a, b] = side_roots(o, d).map(|t| t.and_then(|t| within(t, Part::Side)));
                let [c, e] = match capped {
                    true => {
                        cap_roots(o, d).map(|t| t.and_then(|(t, top)| within(t, Part::Cap(top))))
                    }
                    false => [None, None],
                };
                [a, b, c, e]
            }
        }
    }

    /// The nearest crossing with `t_min < t < t_max`.
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Crossing> {
        let nearer = |best: Option<Crossing>, c: Option<Crossing>| match (best, c) {
            (Some(b), Some(c)) if c.t < b.t => Some(c),
            (None, c) => c,
            (b, _) => b,
        };
        self.crossings(ray, t_min, t_max).into_iter().fold(None, nearer)
    }

    /// The surface where `ray` crosses at `c`: the object-space point `o' + t d'` moved
    /// onto the part it crossed (radially for the sphere and the side, to `y = ±1` for a
    /// disc), so that it lies on the surface to rounding whatever the error of `t`, and
    /// the part's normal taken to world space.
    pub fn point(&self, ray: &Ray, c: Crossing) -> Point {
        let (o, d) = self.local(ray);
        let q = o + c.t * d;
        let (q, n) = match c.part {
            Part::Sphere => (q / q.length(), q),
            Part::Side => {
                let radial = Vec3A::new(q.x, 0.0, q.z);
                let radial = radial / radial.length();
                (Vec3A::new(radial.x, q.y, radial.z), radial)
            }
            Part::Cap(top) => (Vec3A::new(q.x, sign(top as u32), q.z), Vec3A::Y * sign(top as u32)),
        };
        let p = self.to_world.transform_point3a(q).into();
        Point { p, n: (self.normal_to_world * n).normalize().into() }
    }
}

/// A sphere's two crossings with a packet's rays, lane by lane: each lane's `(t₀, t₁)` of
/// [`unit_roots`] with whether each lies within the lane's `(t_min, t_max)`.
pub struct LaneCrossings {
    /// `t₀ ≤ t₁` where the lane's line meets the sphere.
    pub t: [F32s; 2],
    /// Whether `t₀`, `t₁` is a crossing within the range.
    pub within: [Mask; 2],
    /// The lanes the lanes' arithmetic does not decide (`o'·d' = 0`, where the root's sign
    /// follows the sign of a zero), to be taken ray by ray.
    pub scalar: u32,
}

impl Shape {
    /// The crossings of the packet's rays with this shape, if it is a sphere: the lanes
    /// run [`Shape::crossings`]'s arithmetic (glam's products and sums in their order, and
    /// [`unit_roots`]'s), so each lane's `t` is the single ray's, bit for bit. `None` for
    /// a cylinder, which is taken ray by ray.
    #[inline]
    pub fn crossings_packet(&self, p: &RayPacket) -> Option<LaneCrossings> {
        if self.exact != Exact::Sphere {
            return None;
        }
        let m = &self.to_object;
        let axes = [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis];
        let apply = |v: &[F32s; 3], i: usize| {
            let column = |j: usize| F32s::splat(axes[j][i]) * v[j];
            column(0) + column(1) + column(2)
        };
        let o = [0, 1, 2].map(|i| apply(&p.origin, i) + F32s::splat(m.translation[i]));
        let d = [0, 1, 2].map(|i| apply(&p.dir, i));
        Some(unit_roots_lanes(o, d, (p.t_min, p.t_max), p.live))
    }
}

/// [`unit_roots`] lane by lane, and whether each root is within `(t_min, t_max)`.
#[inline(always)]
fn unit_roots_lanes(
    o: [F32s; 3],
    d: [F32s; 3],
    (t_min, t_max): (F32s, F32s),
    live: u32,
) -> LaneCrossings {
    let dot = |u: &[F32s; 3], v: &[F32s; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (zero, one) = (F32s::splat(0.0), F32s::splat(1.0));
    let a = dot(&d, &d);
    let b = dot(&o, &d);
    let b_over_a = b / a;
    let w = [0, 1, 2].map(|i| o[i] - b_over_a * d[i]);
    let l = dot(&w, &w).sqrt();
    let delta = a * (one - l) * (one + l);
    let meets = delta.gt(zero) & (a.lt(zero) | a.gt(zero));
    let root = delta.sqrt();
    let minus = F32s::splat(-1.0);
    let signed_root = b.lt(zero).select(root * minus, root);
    let q = (b + signed_root) * minus;
    let (t0, t1) = (q / a, (dot(&o, &o) - one) / q);
    let ordered = t0.le(t1);
    let t = [ordered.select(t0, t1), ordered.select(t1, t0)];
    let within = t.map(|t| meets & t.gt(t_min) & t.lt(t_max));
    let b_zero = !(b.lt(zero) | b.gt(zero));
    LaneCrossings { t, within, scalar: (b_zero & meets).bits() & live }
}

impl Shapes {
    /// Each lane's `product` times `pass[object]` for every crossing of an exact shape its
    /// ray makes within its range, in the order [`Shapes::for_each_hit_boxed`] meets them
    /// (the shapes in the hierarchy's order, a shape's crossings nearer first), for the
    /// lanes of `lanes` (those still letting light through); a lane stops at 0.
    pub fn pass_packet(&self, p: &RayPacket, lanes: u32, product: &mut F32s, pass: &[f32]) {
        if self.shapes.is_empty() || lanes == 0 {
            return;
        }
        self.tree.visit_packet(p, lanes, |(first, count), mut entered| {
            for shape in &self.shapes[first as usize..(first + count) as usize] {
                let factor = F32s::splat(pass[shape.object as usize]);
                let mut scalar = entered;
                if let Some(c) = shape.crossings_packet(p) {
                    for within in c.within {
                        let crossed = within & Mask::from_bits(entered & !c.scalar);
                        *product = crossed.select(*product * factor, *product);
                    }
                    scalar = c.scalar & entered;
                }
                if scalar != 0 {
                    *product = shape.pass_by_ray(p, scalar, *product, pass[shape.object as usize]);
                }
                entered &= product.gt(F32s::splat(0.0)).bits();
            }
            entered
        });
    }
}

impl Shape {
    /// [`Shapes::pass_packet`]'s product for the lanes of `lanes`, ray by ray.
    #[cold]
    fn pass_by_ray(&self, p: &RayPacket, lanes: u32, product: F32s, factor: f32) -> F32s {
        let mut lanes_of = product.to_array();
        for k in (0..LANES).filter(|&k| lanes >> k & 1 == 1) {
            let range = (p.t_min.lane(k), p.t_max.lane(k));
            for _ in self.crossings(&p.rays[k], range.0, range.1).into_iter().flatten() {
                if lanes_of[k] > 0.0 {
                    lanes_of[k] *= factor;
                }
            }
        }
        F32s::from_array(lanes_of)
    }
}

/// `+1` for a non-zero `bit`, else `−1`.
#[inline]
fn sign(bit: u32) -> f32 {
    if bit != 0 {
        1.0
    } else {
        -1.0
    }
}

/// The roots `t₀ ≤ t₁` of `|o + t d|² = 1`, if the line passes strictly inside the unit
/// sphere (a tangent line misses).
///
/// With `a = d·d`, `b = o·d` and `c = o·o − 1` the roots are `(−b ± √Δ)/a`,
/// `Δ = b² − a c`. `Δ` is formed as `a (1 − l)(1 + l)`, `l = |o − (b/a) d|` the distance
/// from the centre to the line's nearest point, which has no cancellation near the
/// silhouette (where `b² ≈ a c`; pbrt-v4's `Sphere::BasicIntersect`); then
/// `q = −(b + sign(b) √Δ)`, `t = q/a` and `c/q` (the stable form, no `−b + √Δ`).
#[inline]
pub fn unit_roots(o: Vec3A, d: Vec3A) -> Option<(f32, f32)> {
    let a = d.dot(d);
    if a == 0.0 {
        return None;
    }
    let b = o.dot(d);
    let l = (o - (b / a) * d).length();
    let delta = a * (1.0 - l) * (1.0 + l);
    if delta.is_nan() || delta <= 0.0 {
        return None;
    }
    let q = -(b + delta.sqrt().copysign(b));
    let (t0, t1) = (q / a, (o.dot(o) - 1.0) / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// The crossings of the cylinder's side `x² + z² = 1` with `|y| ≤ 1`: [`unit_roots`] of
/// the ray projected on the XZ plane.
#[inline]
fn side_roots(o: Vec3A, d: Vec3A) -> [Option<f32>; 2] {
    let flat = Vec3A::new(1.0, 0.0, 1.0);
    let Some((t0, t1)) = unit_roots(o * flat, d * flat) else { return [None, None] };
    [t0, t1].map(|t| ((o.y + t * d.y).abs() <= 1.0).then_some(t))
}

/// The crossings of the discs `y = ±1`, `x² + z² < 1`, with whether each is the top one.
#[inline]
fn cap_roots(o: Vec3A, d: Vec3A) -> [Option<(f32, bool)>; 2] {
    if d.y == 0.0 {
        return [None, None];
    }
    [true, false].map(|top| {
        let t = (sign(top as u32) - o.y) / d.y;
        let (x, z) = (o.x + t * d.x, o.z + t * d.z);
        (x * x + z * z < 1.0).then_some((t, top))
    })
}

/// How far beyond a shape's box something else must stay for the shape to be alone
/// ([`Shapes::isolate`]), relative to the box's size and place: far more than a secondary
/// ray's origin is moved off the surface ([`super::ray::offset_origin`]) or a crossing's
/// `t` is rounded by.
pub const ALONE_MARGIN: f32 = 1e-3;

/// `b` widened by [`ALONE_MARGIN`].
fn widen(b: Aabb) -> Aabb {
    let extent = (b.max - b.min).max_element();
    let magnitude = b.min.abs().max(b.max.abs()).max_element();
    let eps = Vec3A::splat(ALONE_MARGIN * (extent + magnitude));
    Aabb { min: b.min - eps, max: b.max + eps }
}

/// Every exact shape of a scene in one hierarchy, the shapes kept in its leaf order.
#[derive(Clone, Debug, Default)]
pub struct Shapes {
    tree: Tree,
    shapes: Vec<Shape>,
    /// Per slot: whether nothing else of the world comes near the shape ([`Shapes::isolate`]).
    alone: Vec<bool>,
}

/// A ray's nearest crossing of a shape: which one (its leaf slot) and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHit {
    /// The shape's slot in [`Shapes::shape`] order.
    pub slot: u32,
    /// The crossing.
    pub crossing: Crossing,
}

impl Shapes {
    /// The hierarchy over `shapes`.
    pub fn new(shapes: Vec<Shape>) -> Shapes {
        let tree = Tree::build(shapes.iter().map(Shape::bounds), Leaves::SINGLE);
        let shapes: Vec<Shape> = tree.order().iter().map(|&i| shapes[i as usize]).collect();
        let alone = vec![false; shapes.len()];
        Shapes { tree, shapes, alone }
    }

    /// Marks each shape that is alone in the world: its box, widened by
    /// [`ALONE_MARGIN`], overlaps no other shape's box and no box for which
    /// `occupied(box)` holds (the triangles'). Nothing else can then be crossed within
    /// that box ([`Shapes::nearest_inside`]).
    pub fn isolate(&mut self, occupied: impl Fn(&Aabb) -> bool) {
        let boxes: Vec<Aabb> = self.shapes.iter().map(Shape::bounds).collect();
        self.alone = (boxes.iter().enumerate())
            .map(|(i, b)| {
                let near = widen(*b);
                let mut others = boxes.iter().enumerate().filter(|&(j, _)| j != i);
                !occupied(&near) && !others.any(|(_, o)| o.overlaps(&near))
            })
            .collect();
    }

    /// The nearest crossing of a ray that starts on the shape in `slot` (a secondary ray
    /// heading inside it), if the shape is alone in the world ([`Shapes::isolate`]): then
    /// it is the ray's nearest hit in the whole world, found without testing anything
    /// else. The ray's origin lies in the shape's widened box (on the surface, moved off
    /// it by far less than the margin) and so does the crossing, so every point between
    /// them does too, and nothing else comes there. `None` if the shape is not alone or
    /// the ray does not cross it.
    #[inline]
    pub fn nearest_inside(&self, slot: u32, ray: &Ray) -> Option<ShapeHit> {
        if !self.alone[slot as usize] {
            return None;
        }
        let crossing = self.shapes[slot as usize].nearest(ray, 0.0, f32::INFINITY)?;
        Some(ShapeHit { slot, crossing })
    }

    /// The number of shapes.
    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// The shape in `slot`.
    #[inline]
    pub fn shape(&self, slot: u32) -> &Shape {
        &self.shapes[slot as usize]
    }

    /// The lanes of the packet `p` whose rays may cross some shape within
    /// `(t_min, t_near)`: those that meet the box around all of them (the single ray's
    /// conservative slab test, lane by lane). The others cross none there.
    #[inline]
    pub fn lanes_near(&self, p: &RayPacket, t_near: F32s) -> u32 {
        self.tree.root_box().map_or(0, |(min, max)| p.enter(min, max, t_near).bits())
    }

    /// Whether the shape in `slot` is alone in the world ([`Shapes::isolate`]).
    pub fn is_alone(&self, slot: u32) -> bool {
        self.alone[slot as usize]
    }

    /// The nearest crossing with `t_min < t < t_max`.
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<ShapeHit> {
        self.nearest_boxed(ray, &BoxRay::new(ray), t_min, t_max)
    }

    /// [`Shapes::nearest`] with the ray's box-test form `r` already made.
    #[inline]
    pub fn nearest_boxed(&self, ray: &Ray, r: &BoxRay, t_min: f32, t_max: f32) -> Option<ShapeHit> {
        if self.shapes.is_empty() {
            return None;
        }
        self.tree.nearest(r, t_min, t_max, |first, count, mut t_best| {
            let mut best = None;
            for slot in first..first + count {
                if let Some(crossing) = self.shapes[slot as usize].nearest(ray, t_min, t_best) {
                    t_best = crossing.t;
                    best = Some((t_best, ShapeHit { slot, crossing }));
                }
            }
            best
        })
    }

    /// Calls `f(object, t)` for every crossing with `t_min < t < t_max`, in no
    /// particular order, until `f` returns `true`; returns whether it did.
    #[inline]
    pub fn for_each_hit(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        f: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        self.for_each_hit_boxed(ray, &BoxRay::new(ray), t_min, t_max, f)
    }

    /// [`Shapes::for_each_hit`] with the ray's box-test form `r` already made.
    #[inline]
    pub fn for_each_hit_boxed(
        &self,
        ray: &Ray,
        r: &BoxRay,
        t_min: f32,
        t_max: f32,
        mut f: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        if self.shapes.is_empty() {
            return false;
        }
        self.tree.visit(r, t_min, t_max, |first, count| {
            (first..first + count).any(|slot| {
                let shape = &self.shapes[slot as usize];
                let mut crossings = shape.crossings(ray, t_min, t_max).into_iter().flatten();
                crossings.any(|c| f(shape.object, c.t))
            })
        })
    }

    /// The bytes kept: the hierarchy and the shapes.
    pub fn bytes(&self) -> usize {
        self.tree.bytes() + self.shapes.capacity() * size_of::<Shape>() + self.alone.capacity()
    }
}
