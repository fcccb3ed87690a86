//! The watertight ray–triangle test of [`super::triangle`] for a leaf's triangles at once,
//! one triangle a SIMD lane: the hierarchy keeps its triangles' coordinates by lane
//! (structure of arrays, in leaf order), and a ray meets a leaf of up to [`LANES`]
//! triangles in one pass of the test.
//!
//! The lanes run the scalar test's own code (`shear`, `edges` and `solve` in
//! [`super::triangle`], generic over `f32`, `f64` and [`F32s`] through
//! [`Real`](crate::lighting::Real)) with the same IEEE operations in the same order, so each
//! lane's edge functions and hit are the scalar test's bit for bit. A lane whose edge
//! function is exactly 0 (the ray through an edge or vertex to `f32` precision) is handed
//! to the scalar test, which settles its sign in `f64`: the watertightness is the scalar
//! test's.

use super::bvh::Leaves;
use super::triangle::{edges, shear, solve, RayShear, TriHit, Triangle};
use crate::simd::{F32s, Mask, LANES};

/// The SAH's leaf cost for triangles tested a [`LANES`]-wide group at a time: a group's
/// test costs about two single tests. Measured on a traced 1024 × 512 sphere, costs of 1
/// to 8 made trees within 2% of each other in size and within the noise in speed.
pub const LEAVES: Leaves = Leaves { group: LANES, group_cost: 2.0 };

/// Triangles' vertex coordinates by lane: `coords[vertex][axis][slot]`, each array padded
/// with [`LANES`] zeros so that a full vector loads from any slot.
#[derive(Clone, Debug, Default)]
pub struct TriangleLanes {
    coords: [[Vec<f32>; 3]; 3],
    len: usize,
}

/// What the lanes of one group found: the hits among its live lanes (bit `k` for slot
/// `first + k`), each lane's `(t, b1, b2)`, and the lanes the scalar test must decide.
struct Group {
    hits: u32,
    t: F32s,
    b1: F32s,
    b2: F32s,
    exact: u32,
}

impl TriangleLanes {
    /// The triangles in slot order.
    pub fn new(tris: &[Triangle]) -> Self {
        TriangleLanes::gather(tris.len(), |slot| tris[slot])
    }

    /// The triangles `triangle(0) .. triangle(len − 1)` in slot order, gathered in
    /// parallel: the slots are halved recursively (`rayon::join`), each half writing its
    /// own part of every coordinate array.
    pub fn gather(len: usize, triangle: impl Fn(usize) -> Triangle + Sync) -> Self {
        let mut coords = [(); 9].map(|_| vec![0.0; len + LANES]);
        let columns = coords.each_mut().map(|c| &mut c[..len]);
        fill(columns, 0, &triangle);
        let [a, b, c, d, e, f, g, h, i] = coords;
        TriangleLanes { coords: [[a, b, c], [d, e, f], [g, h, i]], len }
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The triangle in `slot`.
    #[inline]
    pub fn get(&self, slot: usize) -> Triangle {
        let vertex = |v: usize| {
            let [x, y, z] = [0, 1, 2].map(|axis| self.coords[v][axis][slot]);
            glam::Vec3A::new(x, y, z)
        };
        Triangle { v0: vertex(0), v1: vertex(1), v2: vertex(2) }
    }

    /// The bytes kept.
    pub fn bytes(&self) -> usize {
        self.coords.iter().flatten().map(|c| c.capacity() * size_of::<f32>()).sum()
    }

    /// The nearest hit with `t_min < t < t_best` among slots `first .. first + count`:
    /// its slot and hit. Ties among a group's lanes go to the lower slot, as in a loop over
    /// the slots; a triangle the scalar test decides (an edge function exactly 0) replaces
    /// the best only if nearer.
    #[inline]
    pub fn nearest(
        &self,
        r: &RayShear,
        first: u32,
        count: u32,
        t_min: f32,
        mut t_best: f32,
    ) -> Option<(u32, TriHit)> {
        let mut best = None;
        for start in (first..first + count).step_by(LANES) {
            let n = (first + count - start).min(LANES as u32);
            let g = self.group(r, start, n, t_min, t_best);
            if let Some((k, hit)) = nearest_lane(&g, t_best) {
                (t_best, best) = (hit.t, Some((start + k, hit)));
            }
            for k in lanes(g.exact) {
                let tri = self.get((start + k) as usize);
                if let Some(hit) = tri.intersect_sheared(r, t_min, t_best) {
                    (t_best, best) = (hit.t, Some((start + k, hit)));
                }
            }
        }
        best
    }

    /// Calls `f(slot, t)` for every hit with `t_min < t < t_max` among slots
    /// `first .. first + count` until it returns `true`; returns whether it did.
    #[inline]
    pub fn for_each_hit(
        &self,
        r: &RayShear,
        first: u32,
        count: u32,
        t_min: f32,
        t_max: f32,
        mut f: impl FnMut(u32, f32) -> bool,
    ) -> bool {
        for start in (first..first + count).step_by(LANES) {
            let n = (first + count - start).min(LANES as u32);
            let g = self.group(r, start, n, t_min, t_max);
            if lanes(g.hits).any(|k| f(start + k, g.t.lane(k as usize))) {
                return true;
            }
            let exact = |k: u32| {
                let tri = self.get((start + k) as usize);
                tri.intersect_sheared(r, t_min, t_max).is_some_and(|h| f(start + k, h.t))
            };
            if lanes(g.exact).any(exact) {
                return true;
            }
        }
        false
    }

    /// The test over the `n ≤ LANES` slots from `start`.
    #[inline(always)]
    fn group(&self, r: &RayShear, start: u32, n: u32, t_min: f32, t_max: f32) -> Group {
        let live = if n as usize == LANES { crate::simd::ALL_LANES } else { (1 << n) - 1 };
        let o = [r.origin.x, r.origin.y, r.origin.z];
        let s = [r.s.x, r.s.y, r.s.z];
        let at = |vertex: usize| {
            let load = |axis: usize| {
                let c = &self.coords[vertex][axis][start as usize..start as usize + LANES];
                F32s::from_array(c.try_into().expect("LANES coordinates")) - F32s::splat(o[axis])
            };
            shear([load(0), load(1), load(2)], r.k, s)
        };
        let [a, b, c] = [at(0), at(1), at(2)];
        let [u, v, w] = edges(a, b, c);
        let zero = F32s::splat(0.0);
        let is_zero = |e: F32s| !(e.lt(zero) | e.gt(zero));
        let exact = (is_zero(u) | is_zero(v) | is_zero(w)).bits() & live;
        let z = [a[2], b[2], c[2]];
        let (hit, t, b1, b2) = solve(u, v, w, z, F32s::splat(t_min), F32s::splat(t_max));
        Group { hits: hit.bits() & live & !exact, t, b1, b2, exact }
    }
}

/// Slots below this many are gathered on one thread.
const GATHER_SERIAL: usize = 16_384;

/// Writes the triangles `triangle(first + k)` into `columns[3 v + axis][k]` (vertex `v`),
/// halving the slots between threads while they are many.
fn fill(columns: [&mut [f32]; 9], first: usize, triangle: &(impl Fn(usize) -> Triangle + Sync)) {
    let len = columns[0].len();
    if len <= GATHER_SERIAL {
        let mut columns = columns;
        for k in 0..len {
            let t = triangle(first + k);
            for (c, value) in
                columns.iter_mut().zip([t.v0, t.v1, t.v2].iter().flat_map(|v| v.to_array()))
            {
                c[k] = value;
            }
        }
        return;
    }
    let mid = len / 2;
    let (low, high): (Vec<_>, Vec<_>) = columns.into_iter().map(|c| c.split_at_mut(mid)).unzip();
    let (low, high) = (nine(low), nine(high));
    rayon::join(|| fill(low, first, triangle), || fill(high, first + mid, triangle));
}

/// The nine columns of a split.
fn nine(columns: Vec<&mut [f32]>) -> [&mut [f32]; 9] {
    columns.try_into().expect("nine columns")
}

/// The hit lane of least `t` below `t_best` (ties to the lowest lane) and its hit.
#[inline(always)]
fn nearest_lane(g: &Group, t_best: f32) -> Option<(u32, TriHit)> {
    if g.hits == 0 {
        return None;
    }
    let t_hits = Mask::from_bits(g.hits).select(g.t, F32s::splat(f32::INFINITY));
    let t = t_hits.min_across();
    let k = lanes(g.hits).find(|&k| g.t.lane(k as usize) == t)?;
    let hit = TriHit { t, u: g.b1.lane(k as usize), v: g.b2.lane(k as usize) };
    (t < t_best).then_some((k, hit))
}

/// The set bits of `bits`, lowest first.
#[inline(always)]
fn lanes(mut bits: u32) -> impl Iterator<Item = u32> {
    std::iter::from_fn(move || {
        let k = bits.trailing_zeros();
        bits &= bits.wrapping_sub(1);
        (k < 32).then_some(k)
    })
}
