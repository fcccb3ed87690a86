//! Coherent rays traced together, one a SIMD lane: a packet of [`LANES`] rays (a block of
//! primary rays) walks the hierarchy once, each node's box tested for every lane at once,
//! and meets each triangle of a leaf in one pass of the watertight test across the lanes
//! ([`super::triangle_lanes::TriangleLanes::nearest_packet`]).
//!
//! A single ray's walk is a chain of dependent steps that leaves most of the machine idle;
//! a packet does the same steps for [`LANES`] rays at the cost of one. Each lane runs the
//! scalar test's own arithmetic on its own ray ([`RayShear`] made by the scalar code), and
//! the nearest hit is defined independently of the order leaves are visited in (the least
//! `t`, the lowest slot among equal `t`, [`super::triangle_lanes::nearer`]), so a lane's
//! hit is, bit for bit, the one its ray finds alone.
//!
//! The lanes' shears must share their axes `(kx, ky, kz)` (the dominant axis of the
//! direction and its sign): the vertices are then permuted alike in every lane. A block
//! of primary rays does, unless it straddles a direction in which two axes are equally
//! dominant; a packet that does not is traced ray by ray.

use super::ray::Ray;
use super::triangle::RayShear;
use crate::simd::{F32s, Mask, LANES};
use glam::Vec3A;

/// `1 + 2γ₃`: the widening of a slab's exit parameter, as in the single ray's box test.
const SLAB_WIDEN: f32 = super::bvh::SLAB_WIDEN;

/// Up to [`LANES`] rays in lanes, ready for box and triangle tests.
#[derive(Clone, Copy, Debug)]
pub struct RayPacket {
    /// The rays' origins, by axis.
    pub origin: [F32s; 3],
    /// The safe reciprocal of each direction component (a zero taken as `±10⁻³⁰`), by axis.
    pub inv: [F32s; 3],
    /// The axes `(kx, ky, kz)` every lane's shear shares.
    pub k: [usize; 3],
    /// `(S_x, S_y, S_z)` of each lane's shear, by component.
    pub s: [F32s; 3],
    /// Each lane's `t_min`.
    pub t_min: F32s,
    /// Each lane's `t_max`.
    pub t_max: F32s,
    /// The lanes that hold a ray (bit `k` for lane `k`).
    pub live: u32,
    /// Each lane's ray, for what is decided ray by ray.
    pub rays: [Ray; LANES],
}

impl RayPacket {
    /// The packet of `rays` (at most [`LANES`]) with their ranges `(t_min, t_max)`, or
    /// `None` when their shears do not share their axes.
    pub fn new(rays: &[(Ray, f32, f32)]) -> Option<RayPacket> {
        assert!(!rays.is_empty() && rays.len() <= LANES, "1 to LANES rays in a packet");
        let shear = |k: usize| {
            let (ray, _, _) = rays[k.min(rays.len() - 1)];
            RayShear::new(ray.origin.into(), ray.dir.into())
        };
        let shears: [RayShear; LANES] = std::array::from_fn(shear);
        let k = shears[0].k;
        if shears.iter().any(|s| s.k != k) {
            return None;
        }
        let lanes = |f: &dyn Fn(usize) -> f32| F32s::from_array(std::array::from_fn(f));
        let ray = |k: usize| rays[k.min(rays.len() - 1)];
        let safe = |d: f32| if d.abs() < 1e-30 { 1e-30f32.copysign(d) } else { d };
        let origin = [0, 1, 2].map(|a| lanes(&|k| shears[k].origin[a]));
        let inv = [0, 1, 2].map(|a| F32s::splat(1.0) / lanes(&|k| safe(ray(k).0.dir[a])));
        Some(RayPacket {
            origin,
            inv,
            k,
            s: [0, 1, 2].map(|a| lanes(&|k| shears[k].s[a])),
            t_min: lanes(&|k| ray(k).1),
            t_max: lanes(&|k| ray(k).2),
            live: crate::simd::ALL_LANES >> (LANES - rays.len()),
            rays: std::array::from_fn(|k| ray(k).0),
        })
    }

    /// Lane `k`'s shear, as the scalar test takes it.
    #[inline]
    pub fn shear(&self, k: usize) -> RayShear {
        let o = Vec3A::new(self.origin[0].lane(k), self.origin[1].lane(k), self.origin[2].lane(k));
        let s = Vec3A::new(self.s[0].lane(k), self.s[1].lane(k), self.s[2].lane(k));
        RayShear { origin: o, k: self.k, s }
    }

    /// The lanes whose ray meets the box `[min, max]` within `[t_min, t_best]`: the single
    /// ray's conservative slab test, lane by lane.
    #[inline(always)]
    pub fn enter(&self, min: [f32; 3], max: [f32; 3], t_best: F32s) -> Mask {
        let mut near = self.t_min;
        let mut far = t_best;
        for a in 0..3 {
            let t0 = (F32s::splat(min[a]) - self.origin[a]) * self.inv[a];
            let t1 = (F32s::splat(max[a]) - self.origin[a]) * self.inv[a];
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1) * F32s::splat(SLAB_WIDEN));
        }
        near.le(far) & Mask::from_bits(self.live)
    }
}

/// The nearest triangle hit of each lane of a packet so far: its `t`, barycentric weights
/// and slot (as the bits of an `f32`, so that a select moves it with the others).
#[derive(Clone, Copy, Debug)]
pub struct PacketBest {
    /// Each lane's nearest `t` (its `t_max` while it has no hit).
    pub t: F32s,
    /// Barycentric weight of `v1`.
    pub b1: F32s,
    /// Barycentric weight of `v2`.
    pub b2: F32s,
    /// The hit triangle's slot, as `f32::from_bits(slot)`.
    pub slot: F32s,
    /// The lanes with a hit.
    pub hits: u32,
}

impl PacketBest {
    /// No hits yet: each lane's `t` its `t_max`.
    pub fn new(t_max: F32s) -> PacketBest {
        let zero = F32s::splat(0.0);
        PacketBest { t: t_max, b1: zero, b2: zero, slot: zero, hits: 0 }
    }

    /// Lane `k`'s hit set to `hit` on slot `slot`.
    pub fn set(&mut self, k: usize, slot: u32, hit: super::triangle::TriHit) {
        let set = |v: &mut F32s, x: f32| {
            let mut lanes = v.to_array();
            lanes[k] = x;
            *v = F32s::from_array(lanes);
        };
        set(&mut self.t, hit.t);
        set(&mut self.b1, hit.u);
        set(&mut self.b2, hit.v);
        set(&mut self.slot, f32::from_bits(slot));
        self.hits |= 1 << k;
    }

    /// The lanes of `tied`, whose hit on slot `slot` has the same `t` as their best so
    /// far, take it if theirs is of a higher slot ([`super::triangle_lanes::nearer`]).
    #[cold]
    pub fn tie(&mut self, slot: u32, tied: u32, (t, b1, b2): (F32s, F32s, F32s)) {
        for k in (0..LANES).filter(|&k| tied >> k & 1 == 1) {
            if self.slot.lane(k).to_bits() > slot {
                let hit = super::triangle::TriHit { t: t.lane(k), u: b1.lane(k), v: b2.lane(k) };
                self.set(k, slot, hit);
            }
        }
    }

    /// Lane `k`'s hit, if it has one: `(slot, t, b1, b2)`.
    #[inline]
    pub fn lane(&self, k: usize) -> Option<(u32, f32, f32, f32)> {
        (self.hits >> k & 1 == 1).then(|| {
            let slot = self.slot.lane(k).to_bits();
            (slot, self.t.lane(k), self.b1.lane(k), self.b2.lane(k))
        })
    }
}
