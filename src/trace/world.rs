//! The scene's triangles in one BVH and its exact shapes in another, and the local
//! geometry at a hit.

use super::analytic::{Shape, ShapeHit, Shapes};
use super::bvh::{Aabb, BoxRay, Bvh, Hit as TriHit, Tree};
use super::packet::RayPacket;
use super::ray::{offset_origin, Ray};
use super::triangle::Triangle;
use super::triangle_lanes::TriangleLanes;
use crate::mesh::Mesh;
use crate::scene::{Object, Scene};
use crate::simd::{F32s, LANES};
use glam::Vec3;

/// Which object and which of its triangles a BVH primitive is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriRef {
    /// Index into [`Scene::objects`].
    pub object: u32,
    /// Index into that object's [`Mesh::triangles`].
    pub triangle: u32,
}

/// A scene's surfaces for rays: its triangles in one BVH, and its exact shapes
/// ([`crate::scene::Analytic`]) in another, when `[trace] analytic` asks for them.
#[derive(Clone, Debug, Default)]
pub struct World {
    /// The hierarchy over every tessellated object's triangles.
    pub bvh: Bvh,
    /// Per BVH primitive ([`super::bvh::Hit::prim`]): its object and triangle.
    pub refs: Vec<TriRef>,
    /// The objects intersected in closed form.
    pub shapes: Shapes,
}

/// What a ray met nearest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hit {
    /// A triangle of the BVH.
    Triangle(TriHit),
    /// An exact shape.
    Shape(ShapeHit),
}

impl Hit {
    /// The ray parameter of the hit.
    #[inline]
    pub fn t(&self) -> f32 {
        match self {
            Hit::Triangle(h) => h.tri.t,
            Hit::Shape(h) => h.crossing.t,
        }
    }
}

impl World {
    /// The scene's world for the ray tracer: its spheres and cylinders exact unless
    /// `[trace] analytic = false`.
    pub fn new(scene: &Scene) -> World {
        World::build(scene, scene.trace.analytic)
    }

    /// Every object as its triangles, as the rasterizer draws it (for probing its frame).
    pub fn tessellated(scene: &Scene) -> World {
        World::build(scene, false)
    }

    /// Builds the hierarchy over the triangles of every object not made exact
    /// (`analytic`: those with a closed form are): their boxes are read from the meshes,
    /// and the triangles are then gathered from the meshes in leaf order, in parallel,
    /// straight into the hierarchy's lanes — no intermediate copy to reorder.
    fn build(scene: &Scene, analytic: bool) -> World {
        let exact = |o: &Object| analytic && o.analytic.is_some();
        let refs: Vec<TriRef> = (scene.objects.iter().enumerate())
            .filter(|(_, object)| !exact(object))
            .flat_map(|(o, object)| {
                (0..object.mesh.triangles.len() as u32)
                    .map(move |t| TriRef { object: o as u32, triangle: t })
            })
            .collect();
        let triangle = |r: &TriRef| {
            let mesh = &scene.objects[r.object as usize].mesh;
            let [a, b, c] = mesh.triangles[r.triangle as usize].map(|i| mesh.positions[i as usize]);
            Triangle::new(a, b, c)
        };
        let bounds = refs.iter().map(|r| {
            let (min, max) = triangle(r).bounds();
            Aabb { min, max }
        });
        let tree = Tree::build(bounds, super::triangle_lanes::LEAVES);
        let order = tree.order();
        let tris = TriangleLanes::gather(order.len(), |slot| triangle(&refs[order[slot] as usize]));
        let shapes = (scene.objects.iter().enumerate())
            .filter(|(_, object)| exact(object))
            .filter_map(|(o, object)| Some(Shape::new(object.analytic.as_ref()?, o as u32)));
        let bvh = Bvh::from_leaf_order(tree, tris);
        let mut shapes = Shapes::new(shapes.collect());
        shapes.isolate(|b| bvh.any_overlapping(b));
        World { bvh, refs, shapes }
    }

    /// The bytes the world keeps: the hierarchies, the triangles and their references,
    /// the shapes.
    pub fn bytes(&self) -> usize {
        self.bvh.bytes() + self.refs.capacity() * size_of::<TriRef>() + self.shapes.bytes()
    }

    /// The nearest hit with `t_min < t < t_max`.
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let r = BoxRay::new(ray);
        let triangle = self.bvh.nearest_boxed(&r, t_min, t_max);
        self.with_shapes(ray, &r, (t_min, t_max), triangle)
    }

    /// The nearest hit over `(0, ∞)` of `ray`, a secondary ray spawned at the surface `s`
    /// ([`Interface::spawn`]): [`World::nearest`], but for a ray that heads into the exact
    /// shape it starts on, when that shape is alone in the world, the shape's own far
    /// crossing ([`Shapes::nearest_inside`]) — the same hit, nothing else tested.
    #[inline]
    pub fn nearest_from(&self, s: &Interface, ray: &Ray) -> Option<Hit> {
        // `n_g` faces where the ray came from: the new ray heads in if it goes against `n_g`
        // after entering, or along it after leaving.
        let inward = (ray.dir.dot(s.n_g) < 0.0) == s.entering;
        let inside =
            s.shape.filter(|_| inward).and_then(|slot| self.shapes.nearest_inside(slot, ray));
        match inside {
            Some(hit) => Some(Hit::Shape(hit)),
            None => self.nearest(ray, 0.0, f32::INFINITY),
        }
    }

    /// Each lane's [`World::nearest`] within its `(t_min, t_max)`: the triangles met by
    /// the packet ([`Bvh::nearest_packet`]), then the exact shapes ray by ray for the
    /// lanes that meet their box before their triangle ([`Shapes::lanes_near`]).
    #[inline]
    pub fn nearest_packet(&self, p: &RayPacket) -> [Option<Hit>; LANES] {
        let triangles = self.bvh.nearest_packet(p);
        let t_max = p.t_max.to_array();
        let t_near = std::array::from_fn(|k| triangles[k].map_or(t_max[k], |h| h.tri.t));
        // A lane that misses the shapes' box can cross none of them: it keeps its triangle.
        let near = self.shapes.lanes_near(p, F32s::from_array(t_near));
        std::array::from_fn(|k| {
            if near >> k & 1 == 0 {
                return triangles[k].map(Hit::Triangle);
            }
            let ray = &p.rays[k];
            let range = (p.t_min.lane(k), p.t_max.lane(k));
            self.with_shapes(ray, &BoxRay::with_shear(ray, p.shear(k)), range, triangles[k])
        })
    }

    /// The nearer of a ray's triangle hit `triangle` and its exact shapes within
    /// `(t_min, t_max)`: a shape strictly nearer than the triangle wins.
    #[inline(always)]
    fn with_shapes(
        &self,
        ray: &Ray,
        r: &BoxRay,
        (t_min, t_max): (f32, f32),
        triangle: Option<TriHit>,
    ) -> Option<Hit> {
        let t_near = triangle.map_or(t_max, |h| h.tri.t);
        match self.shapes.nearest_boxed(ray, r, t_min, t_near) {
            Some(shape) => Some(Hit::Shape(shape)),
            None => triangle.map(Hit::Triangle),
        }
    }
}

/// The surface at a hit, as the ray sees it.
///
/// On an exact shape `n_g = n` is the shape's normal, `p_shadow = p`, and there is
/// no triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interface {
    /// The hit point, from the barycentric coordinates (more accurate than `o + t d`).
    pub p: Vec3,
    /// Where shadow rays start: `p` lifted onto the smooth surface the vertex normals
    /// describe ([`lift_to_smooth`]), so a tessellated curved surface does not shadow
    /// itself near the terminator.
    pub p_shadow: Vec3,
    /// The unit geometric (triangle-plane) normal, turned toward the incoming ray.
    pub n_g: Vec3,
    /// The unit shading normal: barycentric interpolation of the vertex normals
    /// (Phong), renormalised, turned to the same side as `n_g`.
    pub n: Vec3,
    /// Whether the ray enters the object: `D · N_geometric < 0` for the triangle's
    /// counter-clockwise (front) normal.
    pub entering: bool,
    /// Index into [`Scene::objects`].
    pub object: usize,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// Index into the object's mesh triangles; `None` on an exact shape.
    pub triangle: Option<usize>,
    /// The exact shape's slot ([`Shapes::shape`]); `None` on a triangle.
    pub shape: Option<u32>,
    /// The hit's barycentric coordinates on that triangle, weights of its vertices in
    /// order (perspective-correct: the ray's own); zero on an exact shape.
    pub barycentric: [f32; 3],
}

impl Interface {
    /// The surface hit by `ray` at `hit`.
    pub fn at(scene: &Scene, world: &World, ray: &Ray, hit: &Hit) -> Interface {
        match hit {
            Hit::Triangle(h) => Interface::on_triangle(scene, world, ray, h),
            Hit::Shape(h) => Interface::on_shape(scene, world, ray, h),
        }
    }

    /// The surface on an exact shape: its own normal is both `n_g` and `n` (nothing is
    /// interpolated), and shadow rays leave from `p` itself (there are no facets to
    /// lift it off).
    fn on_shape(scene: &Scene, world: &World, ray: &Ray, hit: &ShapeHit) -> Interface {
        let shape = world.shapes.shape(hit.slot);
        let at = shape.point(ray, hit.crossing);
        let entering = ray.dir.dot(at.n) < 0.0;
        let n = if entering { at.n } else { -at.n };
        let object = shape.object as usize;
        Interface {
            p: at.p,
            p_shadow: at.p,
            n_g: n,
            n,
            entering,
            object,
            material: scene.objects[object].material,
            triangle: None,
            shape: Some(hit.slot),
            barycentric: [0.0; 3],
        }
    }

    /// The surface on a triangle.
    fn on_triangle(scene: &Scene, world: &World, ray: &Ray, hit: &TriHit) -> Interface {
        let r = world.refs[hit.prim as usize];
        let object = &scene.objects[r.object as usize];
        let tri = world.bvh.triangle(hit.slot);
        let front = tri.normal();
        let entering = ray.dir.dot(front) < 0.0;
        let n_g = if entering { front } else { -front };
        let (u, v) = (hit.tri.u, hit.tri.v);
        let smooth = phong_normal(&object.mesh, r.triangle as usize, u, v);
        let n_s = if smooth == Vec3::ZERO { front } else { smooth };
        let flip = if n_s.dot(n_g) < 0.0 { -1.0 } else { 1.0 };
        let p = tri.point(u, v);
        let p_shadow = if smooth == Vec3::ZERO {
            p
        } else {
            let corners = [tri.v0, tri.v1, tri.v2].map(Vec3::from);
            let normals = object.mesh.triangles[r.triangle as usize]
                .map(|i| flip * object.mesh.normals[i as usize]);
            lift_to_smooth(p, corners, normals, [1.0 - u - v, u, v])
        };
        Interface {
            p,
            p_shadow,
            n_g,
            n: flip * n_s,
            entering,
            object: r.object as usize,
            material: object.material,
            triangle: Some(r.triangle as usize),
            shape: None,
            barycentric: [1.0 - u - v, u, v],
        }
    }

    /// `(η_i, η_t)` for a material of index `eta`, the outside being `η = 1`.
    #[inline]
    pub fn etas(&self, eta: f32) -> (f32, f32) {
        if self.entering {
            (1.0, eta)
        } else {
            (eta, 1.0)
        }
    }

    /// A secondary ray from the hit along `dir`, its origin moved off the surface to the
    /// side `dir` leaves toward ([`offset_origin`]).
    #[inline]
    pub fn spawn(&self, dir: Vec3) -> Ray {
        let side = if dir.dot(self.n_g) >= 0.0 { self.n_g } else { -self.n_g };
        Ray { origin: offset_origin(self.p, side), dir: dir.normalize() }
    }
}

/// Hanika's shadow-ray origin ("Hacking the Shadow Terminator", Ray Tracing Gems II,
/// ch. 4): `P' = Σ b_i P_i` with `P_i` the point `P` projected onto vertex `i`'s tangent
/// plane (through `V_i`, normal `N_i`) when `P` lies below it, else `P` itself:
/// `P_i = P − min(0, (P − V_i)·N_i) N_i`. On a convex patch this is the smooth surface
/// the vertex normals describe, which the flat facets lie inside of.
#[inline]
pub fn lift_to_smooth(p: Vec3, corners: [Vec3; 3], normals: [Vec3; 3], b: [f32; 3]) -> Vec3 {
    (0..3).fold(p, |acc, i| {
        let below = (p - corners[i]).dot(normals[i]).min(0.0);
        acc - b[i] * below * normals[i]
    })
}

/// `N = normalize((1 − u − v) N_0 + u N_1 + v N_2)` over triangle `t`'s vertex normals;
/// zero if the mesh has none or they cancel.
#[inline]
pub fn phong_normal(mesh: &Mesh, t: usize, u: f32, v: f32) -> Vec3 {
    if mesh.normals.len() != mesh.positions.len() {
        return Vec3::ZERO;
    }
    let [a, b, c] = mesh.triangles[t].map(|i| mesh.normals[i as usize]);
    ((1.0 - u - v) * a + u * b + v * c).normalize_or_zero()
}
