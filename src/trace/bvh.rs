//! A bounding-volume hierarchy over triangles: binned surface-area-heuristic build
//! (Wald, 2007), flat node array, ordered stack traversal.
//!
//! Written here rather than taken from `obvhs`: the tracer needs, besides the nearest hit,
//! an all-hits traversal with early exit for shadow rays that pass through transparent
//! occluders (each attenuates; an opaque one stops the ray), and the build is ~150 lines
//! with no conversion of the scene into another library's types.
//!
//! SAH cost of splitting a node of area `A` into `(A_L, N_L)`, `(A_R, N_R)`:
//! `C = C_trav + (A_L N_L + A_R N_R)/A` with `C_trav = 1` and one unit per triangle test;
//! a node becomes a leaf when no split beats `N`, unless it holds more than
//! [`MAX_LEAF`] triangles.

use super::ray::Ray;
use super::triangle::{RayShear, TriHit, Triangle};
use glam::{Vec3, Vec3A};

/// SAH bins per axis.
const BINS: usize = 12;
/// Largest leaf the build keeps when SAH would rather not split.
pub const MAX_LEAF: usize = 8;
/// Below this depth SAH splits; deeper, median splits bound the depth of the tree.
const SAH_DEPTH: u32 = 48;
/// `1 + 2γ₃`, `γ₃ = 3ε/(1 − 3ε)`, ε = 2⁻²⁴ (half an ULP of 1): the widening of a slab's
/// exit parameter in [`RayA::enter`].
const SLAB_WIDEN: f32 = 1.0 + 2.0 * GAMMA_3;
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

    /// Half the surface area (the SAH only compares areas).
    #[inline]
    pub fn half_area(&self) -> f32 {
        let e = (self.max - self.min).max(Vec3A::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// A node: its box and either two children at `first`, `first + 1` (`count == 0`) or
/// `count` triangles from slot `first`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    min: Vec3,
    first: u32,
    max: Vec3,
    count: u32,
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

/// The hierarchy and its triangles, stored in leaf order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    tris: Vec<Triangle>,
    order: Vec<u32>,
}

/// A ray prepared for box tests and, by its [`RayShear`] (built once per ray, not per
/// triangle), for the watertight triangle test.
struct RayA {
    o: Vec3A,
    inv: Vec3A,
    shear: RayShear,
}

impl RayA {
    fn new(ray: &Ray) -> Self {
        let d = Vec3A::from(ray.dir);
        // Zero components become ±1e-30 so that `(min − o) · inv` is never 0 · ∞ = NaN.
        let safe = d.abs().max(Vec3A::splat(1e-30)) * d.signum();
        let o = Vec3A::from(ray.origin);
        RayA { o, inv: Vec3A::ONE / safe, shear: RayShear::new(o, d) }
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

impl Bvh {
    /// Builds the hierarchy over `tris` (their indices become [`Hit::prim`]).
    pub fn build(tris: &[Triangle]) -> Bvh {
        if tris.is_empty() {
            return Bvh::default();
        }
        let bounds: Vec<Aabb> = tris
            .iter()
            .map(|t| {
                let (min, max) = t.bounds();
                Aabb { min, max }
            })
            .collect();
        let mut b = Builder {
            centroids: bounds.iter().map(|b| (b.min + b.max) * 0.5).collect(),
            bounds,
            indices: (0..tris.len() as u32).collect(),
            nodes: vec![Node { min: Vec3::ZERO, first: 0, max: Vec3::ZERO, count: 0 }],
        };
        b.build(0, 0, tris.len(), 0);
        let tris = b.indices.iter().map(|&i| tris[i as usize]).collect();
        Bvh { nodes: b.nodes, tris, order: b.indices }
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
    pub fn triangle(&self, slot: u32) -> &Triangle {
        &self.tris[slot as usize]
    }

    /// The nearest hit with `t_min < t < t_max`.
    pub fn nearest(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let r = RayA::new(ray);
        let mut best: Option<Hit> = None;
        let mut t_best = t_max;
        let mut stack = [(0u32, 0f32); STACK];
        let mut sp = 0;
        let mut node = 0usize;
        self.nodes.first().and_then(|n| r.enter(n, t_min, t_best))?;
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                for slot in n.first..n.first + n.count {
                    if let Some(h) =
                        self.tris[slot as usize].intersect_sheared(&r.shear, t_min, t_best)
                    {
                        t_best = h.t;
                        best = Some(Hit { tri: h, prim: self.order[slot as usize], slot });
                    }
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

    /// Calls `f(prim, t)` for every hit with `t_min < t < t_max`, in no particular order,
    /// until `f` returns `true`; returns whether it did.
    pub fn for_each_hit(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        mut f: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let r = RayA::new(ray);
        let mut stack = [0u32; STACK];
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
            for slot in n.first..n.first + n.count {
                let tri = &self.tris[slot as usize];
                if let Some(h) = tri.intersect_sheared(&r.shear, t_min, t_max) {
                    if f(self.order[slot as usize], h.t) {
                        return true;
                    }
                }
            }
        }
        false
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
}

/// Build state: per-triangle boxes and centroids, and the permutation being partitioned.
struct Builder {
    bounds: Vec<Aabb>,
    centroids: Vec<Vec3A>,
    indices: Vec<u32>,
    nodes: Vec<Node>,
}

/// A chosen split: axis and the first bin on the right.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
    lo: f32,
    scale: f32,
}

impl Builder {
    fn build(&mut self, node: usize, start: usize, end: usize, depth: u32) {
        let ids = &self.indices[start..end];
        let bounds = ids.iter().fold(Aabb::EMPTY, |b, &i| b.union(self.bounds[i as usize]));
        let count = end - start;
        let mid = if count == 1 {
            None
        } else if depth < SAH_DEPTH {
            self.sah_split(start, end, &bounds)
                .filter(|s| s.cost < count as f32 || count > MAX_LEAF)
                .map(|s| self.partition(start, end, s))
                .filter(|&m| m > start && m < end)
                .or_else(|| (count > MAX_LEAF).then(|| self.median(start, end, &bounds)))
        } else {
            Some(self.median(start, end, &bounds))
        };
        let padded = pad(bounds);
        let (first, n) = match mid {
            None => (start as u32, count as u32),
            Some(_) => (self.nodes.len() as u32, 0),
        };
        self.nodes[node] = Node { min: padded.min.into(), first, max: padded.max.into(), count: n };
        if let Some(mid) = mid {
            let blank = self.nodes[node];
            self.nodes.push(blank);
            self.nodes.push(blank);
            self.build(first as usize, start, mid, depth + 1);
            self.build(first as usize + 1, mid, end, depth + 1);
        }
    }

    /// The cheapest binned SAH split of the triangles in `start..end`.
    fn sah_split(&self, start: usize, end: usize, bounds: &Aabb) -> Option<Split> {
        let ids = &self.indices[start..end];
        let (c_min, c_max) =
            ids.iter().fold((Vec3A::INFINITY, Vec3A::NEG_INFINITY), |(a, b), &i| {
                let c = self.centroids[i as usize];
                (a.min(c), b.max(c))
            });
        let mut best: Option<Split> = None;
        for axis in 0..3 {
            let extent = c_max[axis] - c_min[axis];
            if extent <= 0.0 {
                continue;
            }
            let scale = BINS as f32 / extent;
            let mut boxes = [Aabb::EMPTY; BINS];
            let mut counts = [0usize; BINS];
            for &i in ids {
                let b = bin_of(self.centroids[i as usize][axis], c_min[axis], scale);
                boxes[b] = boxes[b].union(self.bounds[i as usize]);
                counts[b] += 1;
            }
            // Suffix sweep: area·count of bins b.. ; then a prefix sweep evaluates each plane.
            let mut right = [0f32; BINS];
            let (mut acc, mut n) = (Aabb::EMPTY, 0);
            for b in (1..BINS).rev() {
                acc = acc.union(boxes[b]);
                n += counts[b];
                right[b] = acc.half_area() * n as f32;
            }
            let (mut acc, mut n) = (Aabb::EMPTY, 0);
            for b in 1..BINS {
                acc = acc.union(boxes[b - 1]);
                n += counts[b - 1];
                let cost = 1.0 + (acc.half_area() * n as f32 + right[b]) / bounds.half_area();
                if best.is_none_or(|s| cost < s.cost) {
                    best = Some(Split { axis, bin: b, cost, lo: c_min[axis], scale });
                }
            }
        }
        best
    }

    /// Moves the triangles left of the split before the others; returns the boundary.
    fn partition(&mut self, start: usize, end: usize, s: Split) -> usize {
        let (mut i, mut j) = (start, end);
        while i < j {
            let c = self.centroids[self.indices[i] as usize][s.axis];
            if bin_of(c, s.lo, s.scale) < s.bin {
                i += 1;
            } else {
                j -= 1;
                self.indices.swap(i, j);
            }
        }
        i
    }

    /// Splits at the median centroid along the box's longest axis.
    fn median(&mut self, start: usize, end: usize, bounds: &Aabb) -> usize {
        let e = bounds.max - bounds.min;
        let axis = if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        };
        let mid = (start + end) / 2;
        let centroids = &self.centroids;
        self.indices[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
            centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
        });
        mid
    }
}

#[inline]
fn bin_of(c: f32, lo: f32, scale: f32) -> usize {
    (((c - lo) * scale) as usize).min(BINS - 1)
}

/// Pads a box by 8 ULPs-ish (`1e-6` relative) of its extent and coordinates, plus `1e-6`
/// near the origin: the watertight test rounds each vertex's sheared coordinates, so it may
/// report a hit a few ULPs outside the exact triangle, which the box must still cover.
fn pad(b: Aabb) -> Aabb {
    let extent = (b.max - b.min).max_element();
    let magnitude = b.min.abs().max(b.max.abs()).max_element();
    let eps = BOX_PAD * (1.0 + extent + magnitude);
    Aabb { min: b.min - Vec3A::splat(eps), max: b.max + Vec3A::splat(eps) }
}

/// The relative padding of [`pad`].
const BOX_PAD: f32 = 1e-6;
