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
    /// The rays' directions, by axis.
    pub dir: [F32s; 3],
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
        let ray = |k: usize| rays[k.min(rays.len() - 1)];
        let lanes = |f: &dyn Fn(usize) -> f32| F32s::from_array(std::array::from_fn(f));
        let origin = [0, 1, 2].map(|a| lanes(&|k| ray(k).0.origin[a]));
        let dir = [0, 1, 2].map(|a| lanes(&|k| ray(k).0.dir[a]));
        let range = (lanes(&|k| ray(k).1), lanes(&|k| ray(k).2));
        RayPacket::from_lanes(origin, dir, range, rays.len())
    }

    /// The packet of the first `n` lanes of rays `origin + t dir` with ranges
    /// `(t_min, t_max)` (the other lanes repeating lane `n − 1`'s), or `None` when their
    /// shears do not share their axes. Each lane's shear is [`RayShear::new`]'s, by the
    /// same operations: `kz` the axis of greatest `|d|` (the first of equals), `kx`, `ky`
    /// swapped where `d[kz] < 0`, `S = (−d[kx]/d[kz], −d[ky]/d[kz], 1/d[kz])`.
    pub fn from_lanes(
        origin: [F32s; 3],
        dir: [F32s; 3],
        (t_min, t_max): (F32s, F32s),
        n: usize,
    ) -> Option<RayPacket> {
        let live = crate::simd::ALL_LANES >> (LANES - n);
        let uniform = |m: Mask| match m.bits() & live {
            0 => Some(false),
            bits if bits == live => Some(true),
            _ => None,
        };
        let [ax, ay, az] = dir.map(|d| d.max(-d));
        let x_most = ax.ge(ay) & ax.ge(az);
        let kz = if uniform(x_most)? {
            0
        } else if uniform(ay.ge(az))? {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if uniform(dir[kz].lt(F32s::splat(0.0)))? {
            std::mem::swap(&mut kx, &mut ky);
        }
        let minus = F32s::splat(-1.0); // `x · −1` is `−x` exactly, the sign of a zero too
        let s =
            [(dir[kx] * minus) / dir[kz], (dir[ky] * minus) / dir[kz], F32s::splat(1.0) / dir[kz]];
        let tiny = F32s::splat(1e-30);
        let safe = |d: F32s| {
            let floor = d.lt(F32s::splat(0.0)).select(-tiny, tiny);
            (d.max(-d).lt(tiny)).select(floor, d)
        };
        let inv = dir.map(|d| F32s::splat(1.0) / safe(d));
        let (o, d) = (origin.map(F32s::to_array), dir.map(F32s::to_array));
        let rays = std::array::from_fn(|k| Ray {
            origin: glam::Vec3::new(o[0][k], o[1][k], o[2][k]),
            dir: glam::Vec3::new(d[0][k], d[1][k], d[2][k]),
        });
        Some(RayPacket { origin, dir, inv, k: [kx, ky, kz], s, t_min, t_max, live, rays })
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
