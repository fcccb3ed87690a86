//! A bounding-volume hierarchy: a flat node array over any primitives' boxes ([`Tree`],
//! built in [`super::bvh_build`]), ordered stack traversal, and the triangle hierarchy
//! ([`Bvh`]) the tracer's world is made of.
//!
//! Written here rather than taken from `obvhs`: the tracer needs, besides the nearest hit,
//! an all-hits traversal with early exit for shadow rays that pass through transparent
//! occluders (each attenuates; an opaque one stops the ray), and the build is short, with
//! no conversion of the scene into another library's types.

use super::bvh_build;
use super::packet::{PacketBest, RayPacket};
use super::ray::Ray;
use super::triangle::{RayShear, TriHit, Triangle};
use super::triangle_lanes::{self, TriangleLanes};
use crate::simd::{F32s, LANES};
use glam::{Vec3, Vec3A};

pub use super::bvh_build::{Leaves, MAX_LEAF};

/// `1 + 2γ₃`, `γ₃ = 3ε/(1 − 3ε)`, ε = 2⁻²⁴ (half an ULP of 1): the widening of a slab's
/// exit parameter in [`BoxRay::enter`].
pub(super) const SLAB_WIDEN: f32 = 1.0 + 2.0 * GAMMA_3;
/// `γ₃` for `f32`.
const GAMMA_3: f32 = 3.0 * (f32::EPSILON / 2.0) / (1.0 - 3.0 * (f32::EPSILON / 2.0));
/// Traversal stack size: at most SAH_DEPTH + log2(2³²) levels.
const STACK: usize = 96;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Vec3A,
    /// Maximum corner.
    pub max: Vec3A,
}

impl Aabb {
    /// The empty box (grows to anything).
    pub const EMPTY: Aabb = Aabb { min: Vec3A::INFINITY, max: Vec3A::NEG_INFINITY };

    /// The union with another box.
    #[inline]
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// Whether the two boxes share a point.
    #[inline]
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.cmple(o.max).all() && o.min.cmple(self.max).all()
    }

    /// Half the surface area (the SAH only compares areas).
    #[inline]
    pub fn half_area(&self) -> f32 {
        let e = (self.max - self.min).max(Vec3A::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// A node: its box and either two children at `first`, `first + 1` (`count == 0`) or
/// `count` primitives from leaf slot `first`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Node {
    /// The box's minimum corner.
    pub min: Vec3,
    /// The first child, or the first leaf slot.
    pub first: u32,
    /// The box's maximum corner.
    pub max: Vec3,
    /// 0 for an interior node; else the number of primitives in the leaf.
    pub count: u32,
}

/// A ray prepared for box tests and, by its [`RayShear`] (built once per ray, not per
/// triangle), for the watertight triangle test.
pub struct BoxRay {
    o: Vec3A,
    inv: Vec3A,
    /// The ray's shear for [`Triangle::intersect_sheared`].
    pub shear: RayShear,
}

impl BoxRay {
    /// The ray's box-test form.
    pub fn new(ray: &Ray) -> Self {
        BoxRay::with_shear(ray, RayShear::new(ray.origin.into(), ray.dir.into()))
    }

    /// The box-test form of `ray` whose shear is already made.
    #[inline]
    pub fn with_shear(ray: &Ray, shear: RayShear) -> Self {
        let d = Vec3A::from(ray.dir);
        // Zero components become ±1e-30 so that `(min − o) · inv` is never 0 · ∞ = NaN.
        let safe = d.abs().max(Vec3A::splat(1e-30)) * d.signum();
        BoxRay { o: Vec3A::from(ray.origin), inv: Vec3A::ONE / safe, shear }
    }

    /// Entry parameter into the node's box within `[t_min, t_max]`, if the ray meets it.
    ///
    /// Conservative: each slab's exit parameter is scaled by `1 + 2γ₃`
    /// (`γₙ = n ε/(1 − n ε)`, ε = 2⁻²⁴), which covers the rounding of `(x − o) · inv`
    /// (Pharr, Jakob & Humphreys, *Physically Based Rendering*, 4th ed., §6.1.2), so a ray
    /// that meets the box in exact arithmetic is never culled.
    #[inline]
    fn enter(&self, n: &Node, t_min: f32, t_max: f32) -> Option<f32> {
        let t0 = (Vec3A::from(n.min) - self.o) * self.inv;
        let t1 = (Vec3A::from(n.max) - self.o) * self.inv;
        let near = t0.min(t1).max_element().max(t_min);
        let far = (t0.max(t1) * SLAB_WIDEN).min_element().min(t_max);
        (near <= far).then_some(near)
    }
}

/// A hierarchy over primitives known only by their boxes: the caller keeps the primitives
/// in leaf-slot order ([`Tree::order`]) and tests them in the traversals' callbacks.
#[derive(Clone, Debug, Default)]
pub struct Tree {
    nodes: Vec<Node>,
    order: Vec<u32>,
    /// The depth (levels of nodes), which bounds the traversal stacks.
    levels: usize,
}

/// The traversal stack of a tree of fewer levels than this: the stack is an array the
/// traversal must fill before use (safe Rust), and a short one costs a third of the
/// deepest's ([`STACK`]); most trees are 20–30 levels deep.
const SHALLOW: usize = 32;

impl Tree {
    /// Builds the hierarchy over the primitives with these boxes (numbered in order).
    pub fn build(bounds: impl ExactSizeIterator<Item = Aabb>, leaves: Leaves) -> Tree {
        let built = bvh_build::build(bounds, leaves);
        let mut tree = Tree { nodes: built.nodes, order: built.order, levels: 0 };
        tree.levels = tree.depth();
        tree
    }

    /// The root's box (every primitive's), if the tree has any.
    #[inline]
    pub fn root_box(&self) -> Option<([f32; 3], [f32; 3])> {
        self.nodes.first().map(|n| (n.min.into(), n.max.into()))
    }

    /// `order()[slot]`: the number of the primitive in leaf slot `slot`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// The nearest hit with `t_min < t < t_max`: `test(first, count, t_best)` tests the
    /// leaf of slots `first .. first + count` and returns the `(t, hit)` of the best hit
    /// so far if it has one (its own nearest, if nearer than `t_best`, or the best it
    /// merged its hits into); the walk prunes by that `t`.
    #[inline]
    pub fn nearest<H>(
        &self,
        r: &BoxRay,
        t_min: f32,
        t_max: f32,
        test: impl FnMut(u32, u32, f32) -> Option<(f32, H)>,
    ) -> Option<H> {
        // The ordered traversal keeps at most one entry a level.
        if self.levels < SHALLOW {
            self.nearest_with::<SHALLOW, H>(r, t_min, t_max, test)
        } else {
            self.nearest_with::<STACK, H>(r, t_min, t_max, test)
        }
    }

    /// [`Tree::nearest`] with a stack of `N` entries (more than the levels).
    #[inline(always)]
    fn nearest_with<const N: usize, H>(
        &self,
        r: &BoxRay,
        t_min: f32,
        t_max: f32,
        mut test: impl FnMut(u32, u32, f32) -> Option<(f32, H)>,
    ) -> Option<H> {
        let mut best = None;
        let mut t_best = t_max;
        let mut stack = [(0u32, 0f32); N];
        let mut sp = 0;
        let mut node = 0usize;
        self.nodes.first().and_then(|n| r.enter(n, t_min, t_best))?;
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                if let Some((t, h)) = test(n.first, n.count, t_best) {
                    t_best = t;
                    best = Some(h);
                }
            } else {
                let (a, b) = (n.first as usize, n.first as usize + 1);
                let ta = r.enter(&self.nodes[a], t_min, t_best);
                let tb = r.enter(&self.nodes[b], t_min, t_best);
                match (ta, tb) {
                    (Some(x), Some(y)) => {
                        let (near, far, t_far) = if x <= y { (a, b, y) } else { (b, a, x) };
                        stack[sp] = (far as u32, t_far);
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node still nearer than the best hit so far.
            loop {
                if sp == 0 {
                    return best;
                }
                sp -= 1;
                let (next, t_enter) = stack[sp];
                if t_enter <= t_best {
                    node = next as usize;
                    break;
                }
            }
        }
    }

    /// Calls `visit(first, count)` for every leaf (slots `first .. first + count`) whose
    /// box the ray meets within `[t_min, t_max]`, in no particular order, until `visit`
    /// returns `true`; returns whether it did.
    #[inline]
    pub fn visit(
        &self,
        r: &BoxRay,
        t_min: f32,
        t_max: f32,
        visit: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        // Depth first, both children pushed: at most one entry a level, plus one.
        if self.levels < SHALLOW {
            self.visit_with::<SHALLOW>(r, t_min, t_max, visit)
        } else {
            self.visit_with::<STACK>(r, t_min, t_max, visit)
        }
    }

    /// [`Tree::visit`] with a stack of `N` entries (more than the levels).
    #[inline(always)]
    fn visit_with<const N: usize>(
        &self,
        r: &BoxRay,
        t_min: f32,
        t_max: f32,
        mut visit: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack = [0u32; N];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            if r.enter(n, t_min, t_max).is_none() {
                continue;
            }
            if n.count == 0 {
                stack[sp] = n.first;
                stack[sp + 1] = n.first + 1;
                sp += 2;
                continue;
            }
            if visit(n.first, n.count) {
                return true;
            }
        }
        false
    }

    /// Whether `leaf(first, count)` holds for some leaf (slots `first .. first + count`)
    /// whose box overlaps `b`: a query made while a world is built, not per ray.
    pub fn any_leaf_overlapping(&self, b: &Aabb, mut leaf: impl FnMut(u32, u32) -> bool) -> bool {
        let mut stack = if self.nodes.is_empty() { vec![] } else { vec![0u32] };
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if !b.overlaps(&Aabb { min: n.min.into(), max: n.max.into() }) {
                continue;
            }
            if n.count == 0 {
                stack.extend([n.first, n.first + 1]);
            } else if leaf(n.first, n.count) {
                return true;
            }
        }
        false
    }

    /// The packet's walk for [`Tree::nearest`]: every node whose box some lane meets
    /// within its best `t` so far (`best.t`), the nearer child first along the first
    /// lane's direction; `test(leaf, lanes, best)` tests the leaf of slots
    /// `leaf.0 .. leaf.0 + leaf.1` for the lanes of `lanes` (those that met its box) and
    /// merges their hits into `best`.
    #[inline]
    pub fn nearest_packet(
        &self,
        p: &RayPacket,
        best: &mut PacketBest,
        test: impl FnMut((u32, u32), u32, &mut PacketBest),
    ) {
        // Depth first, both children pushed: at most one entry a level, plus one.
        if self.levels < SHALLOW {
            self.nearest_packet_with::<SHALLOW>(p, best, test)
        } else {
            self.nearest_packet_with::<STACK>(p, best, test)
        }
    }

    /// [`Tree::nearest_packet`] with a stack of `N` entries (more than the levels).
    #[inline(always)]
    fn nearest_packet_with<const N: usize>(
        &self,
        p: &RayPacket,
        best: &mut PacketBest,
        mut test: impl FnMut((u32, u32), u32, &mut PacketBest),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let d = p.rays[p.live.trailing_zeros() as usize].dir;
        let (mut stack, mut sp) = ([0u32; N], 1);
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            let lanes = p.enter(n.min.into(), n.max.into(), best.t).bits();
            if lanes == 0 {
                continue;
            }
            if n.count > 0 {
                test((n.first, n.count), lanes, best);
                continue;
            }
            let (a, b) = (&self.nodes[n.first as usize], &self.nodes[n.first as usize + 1]);
            let b_nearer = (b.min + b.max - a.min - a.max).dot(d) < 0.0;
            stack[sp] = n.first + u32::from(!b_nearer);
            stack[sp + 1] = n.first + u32::from(b_nearer);
            sp += 2;
        }
    }

    /// The packet's walk for [`Tree::visit`], in its order (depth first, the second child
    /// first): every leaf whose box some lane of `lanes` meets within `[t_min, t_max]`,
    /// as `visit(leaf, entered)`, which returns the lanes of `entered` still going on; the
    /// walk ends when none is. Each lane meets the leaves its ray alone would, in the same
    /// order.
    #[inline]
    pub fn visit_packet(
        &self,
        p: &RayPacket,
        lanes: u32,
        visit: impl FnMut((u32, u32), u32) -> u32,
    ) {
        if self.levels < SHALLOW {
            self.visit_packet_with::<SHALLOW>(p, lanes, visit)
        } else {
            self.visit_packet_with::<STACK>(p, lanes, visit)
        }
    }

    /// [`Tree::visit_packet`] with a stack of `N` entries (more than the levels).
    #[inline(always)]
    fn visit_packet_with<const N: usize>(
        &self,
        p: &RayPacket,
        mut lanes: u32,
        mut visit: impl FnMut((u32, u32), u32) -> u32,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let (mut stack, mut sp) = ([0u32; N], 1);
        while sp > 0 && lanes != 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            let entered = p.enter(n.min.into(), n.max.into(), p.t_max).bits() & lanes;
            if entered == 0 {
                continue;
            }
            if n.count == 0 {
                stack[sp] = n.first;
                stack[sp + 1] = n.first + 1;
                sp += 2;
                continue;
            }
            lanes = (lanes & !entered) | visit((n.first, n.count), entered);
        }
    }

    /// The depth of the tree (1 for a single leaf), for diagnostics.
    pub fn depth(&self) -> usize {
        fn depth(nodes: &[Node], i: usize) -> usize {
            let n = &nodes[i];
            if n.count > 0 {
                return 1;
            }
            1 + depth(nodes, n.first as usize).max(depth(nodes, n.first as usize + 1))
        }
        if self.nodes.is_empty() {
            0
        } else {
            depth(&self.nodes, 0)
        }
    }

    /// The bytes the tree keeps (nodes and order).
    pub fn bytes(&self) -> usize {
        self.nodes.capacity() * size_of::<Node>() + self.order.capacity() * size_of::<u32>()
    }
}

/// A hit found by the BVH.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter and barycentric coordinates.
    pub tri: TriHit,
    /// The triangle's index in the slice the BVH was built from.
    pub prim: u32,
    /// The triangle's slot in [`Bvh::triangle`] order.
    pub slot: u32,
}

/// The hierarchy over triangles, which it stores in leaf order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    tree: Tree,
    tris: TriangleLanes,
}

impl Bvh {
    /// Builds the hierarchy over `tris` (their indices become [`Hit::prim`]).
    pub fn build(tris: &[Triangle]) -> Bvh {
        Bvh::from_triangles(tris.to_vec())
    }

    /// Builds the hierarchy over `tris`, reordering them in place into leaf order.
    pub fn from_triangles(mut tris: Vec<Triangle>) -> Bvh {
        let bounds = tris.iter().map(|t| {
            let (min, max) = t.bounds();
            Aabb { min, max }
        });
        let tree = Tree::build(bounds, triangle_lanes::LEAVES);
        permute(&mut tris, &tree.order);
        Bvh::from_leaf_order(tree, TriangleLanes::new(&tris))
    }

    /// The hierarchy `tree` over triangles already in its leaf order:
    /// `tris.get(slot)` is the triangle numbered `tree.order()[slot]`.
    pub fn from_leaf_order(tree: Tree, tris: TriangleLanes) -> Bvh {
        assert_eq!(tree.order.len(), tris.len(), "one triangle per leaf slot");
        Bvh { tree, tris }
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// Whether there are no triangles.
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// The triangle in `slot` (see [`Hit::slot`]).
    #[inline]
    pub fn triangle(&self, slot: u32) -> Triangle {
        self.tris.get(slot as usize)
    }

    /// Whether some triangle's box overlaps `b`.
    pub fn any_overlapping(&self, b: &Aabb) -> bool {
        let overlaps = |slot: u32| {
            let (min, max) = self.triangle(slot).bounds();
            b.overlaps(&Aabb { min, max })
        };
        self.tree.any_leaf_overlapping(b, |first, count| (first..first + count).any(overlaps))
    }

    /// The nearest hit with `t_min < t < t_max`.
    pub fn nearest(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        self.nearest_boxed(&BoxRay::new(ray), t_min, t_max)
    }

    /// [`Bvh::nearest`] with the ray's box-test form `r` already made.
    #[inline]
    pub fn nearest_boxed(&self, r: &BoxRay, t_min: f32, t_max: f32) -> Option<Hit> {
        // Each leaf is tested over the ray's whole range and merged with the best so far
        // (`TriangleLanes::nearest`); the walk prunes by the best `t`.
        let mut best = None;
        let (slot, tri) = self.tree.nearest(r, t_min, t_max, |first, count, _| {
            best = self.tris.nearest(&r.shear, (first, count), (t_min, t_max), best);
            best.map(|(slot, h)| (h.t, (slot, h)))
        })?;
        Some(Hit { tri, prim: self.tree.order[slot as usize], slot })
    }

    /// Each lane's nearest hit within its `(t_min, t_max)`, as [`Bvh::nearest_boxed`]
    /// finds it for the lane's ray alone.
    #[inline]
    pub fn nearest_packet(&self, p: &RayPacket) -> [Option<Hit>; LANES] {
        let mut best = PacketBest::new(p.t_max);
        self.tree.nearest_packet(p, &mut best, |leaf, lanes, best| {
            self.tris.nearest_packet(p, leaf, lanes, best)
        });
        std::array::from_fn(|k| {
            let (slot, t, u, v) = best.lane(k)?;
            Some(Hit { tri: TriHit { t, u, v }, prim: self.tree.order[slot as usize], slot })
        })
    }

    /// Each lane's product of `pass[prim]` over the triangles its ray crosses within
    /// `(t_min, t_max)`, taken in the order [`Bvh::for_each_hit_boxed`] meets them (so
    /// the same floats), a lane stopping where its product reaches 0: a shadow ray's
    /// transmission through the triangles, as the single ray's loop forms it.
    #[inline]
    pub fn pass_packet(&self, p: &RayPacket, pass: &[f32]) -> F32s {
        let mut product = F32s::splat(1.0);
        let order = &self.tree.order;
        self.tree.visit_packet(p, p.live, |leaf, lanes| {
            let pass_of = |slot: u32| pass[order[slot as usize] as usize];
            self.tris.pass_packet(p, leaf, lanes, &mut product, pass_of)
        });
        product
    }

    /// Calls `f(prim, t)` for every hit with `t_min < t < t_max`, in no particular order,
    /// until `f` returns `true`; returns whether it did.
    pub fn for_each_hit(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        f: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        self.for_each_hit_boxed(&BoxRay::new(ray), t_min, t_max, f)
    }

    /// [`Bvh::for_each_hit`] with the ray's box-test form `r` already made.
    #[inline]
    pub fn for_each_hit_boxed(
        &self,
        r: &BoxRay,
        t_min: f32,
        t_max: f32,
        mut f: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        self.tree.visit(r, t_min, t_max, |first, count| {
            let order = &self.tree.order;
            self.tris.for_each_hit(&r.shear, first, count, t_min, t_max, |slot, t| {
                f(order[slot as usize], t)
            })
        })
    }

    /// The depth of the tree (1 for a single leaf), for diagnostics.
    pub fn depth(&self) -> usize {
        self.tree.depth()
    }

    /// The bytes the hierarchy keeps (nodes, order and triangles).
    pub fn bytes(&self) -> usize {
        self.tree.bytes() + self.tris.bytes()
    }
}

/// Reorders `items` in place so that `items[k]` becomes the old `items[order[k]]`, by
/// following the permutation's cycles (no second copy of the items).
fn permute<T: Copy>(items: &mut [T], order: &[u32]) {
    let mut done = vec![false; items.len()];
    for start in 0..items.len() {
        if done[start] {
            continue;
        }
        let first = items[start];
        let mut j = start;
        loop {
            done[j] = true;
            let src = order[j] as usize;
            if src == start {
                items[j] = first;
                break;
            }
            items[j] = items[src];
            j = src;
        }
    }
}

/// Pads a box by 8 ULPs-ish (`1e-6` relative) of its extent and coordinates, plus `1e-6`
/// near the origin: the watertight test rounds each vertex's sheared coordinates, so it may
/// report a hit a few ULPs outside the exact triangle, which the box must still cover.
pub fn pad(b: Aabb) -> Aabb {
    let extent = (b.max - b.min).max_element();
    let magnitude = b.min.abs().max(b.max.abs()).max_element();
    let eps = BOX_PAD * (1.0 + extent + magnitude);
    Aabb { min: b.min - Vec3A::splat(eps), max: b.max + Vec3A::splat(eps) }
}

/// The relative padding of [`pad`].
const BOX_PAD: f32 = 1e-6;
