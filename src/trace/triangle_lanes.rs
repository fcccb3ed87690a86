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
use super::packet::{PacketBest, RayPacket};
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
        // Coordinate by coordinate, not by an array `map`: that was left a call, its
        // floats passed back through memory (a fifth of a hit record's time).
        let c = &self.coords;
        let vertex = |v: usize| glam::Vec3A::new(c[v][0][slot], c[v][1][slot], c[v][2][slot]);
        Triangle { v0: vertex(0), v1: vertex(1), v2: vertex(2) }
    }

    /// The bytes kept.
    pub fn bytes(&self) -> usize {
        self.coords.iter().flatten().map(|c| c.capacity() * size_of::<f32>()).sum()
    }

    /// `best` and the hits with `t_min < t < t_max` among slots `first .. first + count`:
    /// the one of least `t`, the lowest slot among equal `t` ([`nearer`]). Each triangle is
    /// tested against the ray's whole range, not against the best so far, so the result
    /// does not depend on the order leaves are visited in (a packet visits them in
    /// another). A triangle whose edge function is exactly 0 is decided by the scalar test.
    #[inline]
    pub fn nearest(
        &self,
        r: &RayShear,
        (first, count): (u32, u32),
        (t_min, t_max): (f32, f32),
        mut best: Option<(u32, TriHit)>,
    ) -> Option<(u32, TriHit)> {
        for start in (first..first + count).step_by(LANES) {
            let n = (first + count - start).min(LANES as u32);
            let g = self.group(r, start, n, t_min, t_max);
            if let Some((k, hit)) = nearest_lane(&g) {
                best = nearer(best, (start + k, hit));
            }
            for k in lanes(g.exact) {
                let tri = self.get((start + k) as usize);
                if let Some(hit) = tri.intersect_sheared(r, t_min, t_max) {
                    best = nearer(best, (start + k, hit));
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

    /// Each lane's [`TriangleLanes::nearest`] among slots `first .. first + count`, for
    /// the lanes of `lanes` (those whose ray met the leaf's box), merged into `best`: the
    /// least `t`, the lowest slot among equal `t`.
    #[inline]
    pub fn nearest_packet(
        &self,
        p: &RayPacket,
        (first, count): (u32, u32),
        lanes: u32,
        best: &mut PacketBest,
    ) {
        let lanes = Mask::from_bits(lanes);
        let mut exact = 0;
        for slot in first..first + count {
            let (hit, zero, t, b1, b2) = self.packet_test(p, slot, p.t_max);
            let hit = hit & lanes;
            let nearer = hit & t.lt(best.t);
            let tied = (hit & !nearer & !t.gt(best.t)).bits();
            best.t = nearer.select(t, best.t);
            best.b1 = nearer.select(b1, best.b1);
            best.b2 = nearer.select(b2, best.b2);
            best.slot = nearer.select(F32s::splat(f32::from_bits(slot)), best.slot);
            best.hits |= nearer.bits();
            if tied != 0 {
                best.tie(slot, tied, (t, b1, b2));
            }
            exact |= (zero & lanes).bits();
        }
        if exact != 0 {
            self.decide_exact(p, (first, count), exact, best);
        }
    }

    /// The triangles among slots `first .. first + count` whose edge functions are exactly
    /// 0 in some lane of `exact`, decided by the scalar test lane by lane.
    #[cold]
    fn decide_exact(
        &self,
        p: &RayPacket,
        (first, count): (u32, u32),
        exact: u32,
        best: &mut PacketBest,
    ) {
        for k in lanes(exact).map(|k| k as usize) {
            let (shear, range) = (p.shear(k), (p.t_min.lane(k), p.t_max.lane(k)));
            let lane = best.lane(k);
            let lane = lane.map(|(slot, t, u, v)| (slot, TriHit { t, u, v }));
            if let Some((slot, hit)) = self.nearest(&shear, (first, count), range, lane) {
                best.set(k, slot, hit);
            }
        }
    }

    /// Each lane of `lanes`' `product` times `pass_of(slot)` for every slot among
    /// `first .. first + count` its ray crosses within its `(t_min, t_max)`, in the order
    /// [`TriangleLanes::for_each_hit`] reports them (a group's hits in slot order, then
    /// those the scalar test decides); returns the lanes whose product is still above 0.
    #[inline]
    pub fn pass_packet(
        &self,
        p: &RayPacket,
        (first, count): (u32, u32),
        mut lanes: u32,
        product: &mut F32s,
        pass_of: impl Fn(u32) -> f32,
    ) -> u32 {
        for start in (first..first + count).step_by(LANES) {
            let end = (first + count).min(start + LANES as u32);
            let mut exact = [0u32; LANES];
            for slot in start..end {
                let (hit, zero, _, _, _) = self.packet_test(p, slot, p.t_max);
                let hit = hit & Mask::from_bits(lanes);
                *product = hit.select(*product * F32s::splat(pass_of(slot)), *product);
                exact[(slot - start) as usize] = zero.bits() & lanes;
            }
            if exact.iter().any(|&e| e != 0) {
                self.pass_exact(p, start, &exact, product, &pass_of);
            }
            lanes &= product.gt(F32s::splat(0.0)).bits();
            if lanes == 0 {
                break;
            }
        }
        lanes
    }

    /// The lanes of `exact[j]` that cross slot `start + j`, decided by the scalar test in
    /// slot order, their products times `pass_of(slot)`.
    #[cold]
    fn pass_exact(
        &self,
        p: &RayPacket,
        start: u32,
        exact: &[u32; LANES],
        product: &mut F32s,
        pass_of: &impl Fn(u32) -> f32,
    ) {
        let mut lanes_of = product.to_array();
        for (j, &bits) in exact.iter().enumerate() {
            let slot = start + j as u32;
            let tri = self.get(slot as usize);
            for k in lanes(bits).map(|k| k as usize) {
                let range = (p.t_min.lane(k), p.t_max.lane(k));
                if tri.intersect_sheared(&p.shear(k), range.0, range.1).is_some() {
                    lanes_of[k] *= pass_of(slot);
                }
            }
        }
        *product = F32s::from_array(lanes_of);
    }

    /// Slot `slot`'s triangle against every lane of the packet within `(t_min, t_max)`:
    /// the hits (lanes with an edge function exactly 0 left out), those lanes, and each
    /// lane's `(t, b1, b2)`.
    #[inline(always)]
    fn packet_test(&self, p: &RayPacket, slot: u32, t_max: F32s) -> (Mask, Mask, F32s, F32s, F32s) {
        let slot = slot as usize;
        let at = |vertex: usize| {
            let load = |axis: usize| F32s::splat(self.coords[vertex][axis][slot]) - p.origin[axis];
            shear([load(0), load(1), load(2)], p.k, p.s)
        };
        let [a, b, c] = [at(0), at(1), at(2)];
        let [u, v, w] = edges(a, b, c);
        let zero = F32s::splat(0.0);
        let is_zero = |e: F32s| !(e.lt(zero) | e.gt(zero));
        let exact = is_zero(u) | is_zero(v) | is_zero(w);
        let (hit, t, b1, b2) = solve(u, v, w, [a[2], b[2], c[2]], p.t_min, t_max);
        (hit & !exact, exact, t, b1, b2)
    }

    /// The test over the `n ≤ LANES` slots from `start`.
    #[inline(always)]
    fn group(&self, r: &RayShear, start: u32, n: u32, t_min: f32, t_max: f32) -> Group {
        let live = if n as usize == LANES { crate::simd::ALL_LANES } else { (1 << n) - 1 };
        let o = [r.origin.x, r.origin.y, r.origin.z];
        let s = [r.s.x, r.s.y, r.s.z].map(F32s::splat);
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

/// The nearer of the best hit so far and a candidate `(slot, hit)`: the one of least `t`,
/// of the lower slot if their `t` are equal — an order of the hits that does not depend
/// on the order they are found in.
#[inline(always)]
pub fn nearer(best: Option<(u32, TriHit)>, candidate: (u32, TriHit)) -> Option<(u32, TriHit)> {
    match best {
        Some((slot, hit)) if (hit.t, slot) <= (candidate.1.t, candidate.0) => best,
        _ => Some(candidate),
    }
}

/// The hit lane of least `t` (ties to the lowest lane) and its hit.
#[inline(always)]
fn nearest_lane(g: &Group) -> Option<(u32, TriHit)> {
    if g.hits == 0 {
        return None;
    }
    let t_hits = Mask::from_bits(g.hits).select(g.t, F32s::splat(f32::INFINITY));
    let t = t_hits.min_across();
    let k = lanes(g.hits).find(|&k| g.t.lane(k as usize) == t)?;
    Some((k, TriHit { t, u: g.b1.lane(k as usize), v: g.b2.lane(k as usize) }))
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
