//! The triangle test a leaf at a time (one triangle a SIMD lane) against the scalar
//! watertight test it is written from, triangle by triangle: the same nearest hit, bit
//! for bit, and the same set of all hits, over groups shorter and longer than a vector,
//! for random soups and for rays through a grid's shared edges and vertices, where the
//! edge functions are exactly 0 and the lanes hand the triangle to the scalar test.

use crate::common::arb_vec;
use glam::{Vec3, Vec3A};
use illum::simd::LANES;
use illum::trace::triangle::{RayShear, TriHit, Triangle};
use illum::trace::triangle_lanes::TriangleLanes;
use proptest::prelude::*;

/// The nearest hit among `slots`, triangle by triangle, each tested over the whole range:
/// the least `t`, the first slot among equal `t`.
fn scalar_nearest(
    tris: &[Triangle],
    r: &RayShear,
    slots: std::ops::Range<u32>,
    t_min: f32,
    t_max: f32,
) -> Option<(u32, TriHit)> {
    let mut best: Option<(u32, TriHit)> = None;
    for slot in slots {
        if let Some(h) = tris[slot as usize].intersect_sheared(r, t_min, t_max) {
            if best.is_none_or(|(_, b)| h.t < b.t) {
                best = Some((slot, h));
            }
        }
    }
    best
}

/// Every hit among `slots`, triangle by triangle, with its `t` as bits.
fn scalar_hits(
    tris: &[Triangle],
    r: &RayShear,
    slots: std::ops::Range<u32>,
    t_max: f32,
) -> Vec<(u32, u32)> {
    let hit =
        |s: u32| tris[s as usize].intersect_sheared(r, 0.0, t_max).map(|h| (s, h.t.to_bits()));
    slots.filter_map(hit).collect()
}

/// Every hit the lanes report among `slots`, sorted by slot.
fn lane_hits(
    lanes: &TriangleLanes,
    r: &RayShear,
    first: u32,
    count: u32,
    t_max: f32,
) -> Vec<(u32, u32)> {
    let mut hits = Vec::new();
    lanes.for_each_hit(r, first, count, 0.0, t_max, |slot, t| {
        hits.push((slot, t.to_bits()));
        false
    });
    hits.sort_unstable();
    hits
}

/// Checks one ray against every range of slots `first .. first + count` with
/// `count ≤ 2·LANES + 3` (one group, several, a partial last one) and against all the
/// slots; returns the hits found among all.
fn check_ray(
    tris: &[Triangle],
    lanes: &TriangleLanes,
    origin: Vec3,
    dir: Vec3,
    t_max: f32,
) -> usize {
    let r = RayShear::new(origin.into(), Vec3A::from(dir));
    let n = tris.len() as u32;
    let short =
        |first: u32| (1..=(2 * LANES as u32 + 3).min(n - first.min(n))).map(move |c| (first, c));
    let ranges = [0, 1, n / 3].into_iter().flat_map(short).chain([(0, n)]);
    let mut found = 0;
    for (first, count) in ranges {
        let slots = first..first + count;
        let want = scalar_nearest(tris, &r, slots.clone(), 0.0, t_max);
        let got = lanes.nearest(&r, (first, count), (0.0, t_max), None);
        assert_eq!(got, want, "nearest over {slots:?}, ray {origin} + t {dir}");
        let want = scalar_hits(tris, &r, slots.clone(), t_max);
        assert_eq!(lane_hits(lanes, &r, first, count, t_max), want, "all hits over {slots:?}");
        found = want.len();
    }
    found
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Random soups (with some degenerate triangles: an edge of zero length or three
    /// vertices in a line) and random rays, to infinity and to a finite `t_max`.
    #[test]
    fn a_leaf_in_lanes_finds_what_the_scalar_test_finds(
        corners in prop::collection::vec((arb_vec(1.0), arb_vec(0.5), arb_vec(0.5), 0..8u8), 1..40),
        rays in prop::collection::vec((arb_vec(2.0), arb_vec(1.0), 0.5f32..4.0), 8),
    ) {
        let tri = |&(a, e1, e2, kind): &(Vec3, Vec3, Vec3, u8)| match kind {
            0 => Triangle::new(a, a, a + e2),
            1 => Triangle::new(a, a + e1, a + 2.0 * e1),
            _ => Triangle::new(a, a + e1, a + e2),
        };
        let tris: Vec<Triangle> = corners.iter().map(tri).collect();
        let lanes = TriangleLanes::new(&tris);
        prop_assert_eq!(lanes.len(), tris.len());
        for (k, t) in tris.iter().enumerate() {
            prop_assert_eq!(lanes.get(k), *t);
        }
        for &(origin, dir, t_max) in &rays {
            if dir.length() < 1e-3 { continue; }
            check_ray(&tris, &lanes, origin, dir.normalize(), f32::INFINITY);
            check_ray(&tris, &lanes, origin, dir.normalize(), t_max);
        }
    }
}

/// A 4 × 4 grid of unit squares in z = 0, two triangles each, and rays straight down
/// through every vertex, edge midpoint and cell centre: at the vertices and edges an edge
/// function is exactly 0, so the lanes must pass those triangles to the scalar test. Each
/// ray hits (the grid has no cracks), and the lanes agree with the scalar test.
#[test]
fn rays_through_a_grids_shared_edges_and_vertices_hit_as_the_scalar_test_does() {
    let tris = crate::common::unit_grid(4);
    let lanes = TriangleLanes::new(&tris);
    let n = tris.len() as u32;
    let mut rays = 0;
    for y in 0..=8 {
        for x in 0..=8 {
            let origin = Vec3::new(x as f32 * 0.5, y as f32 * 0.5, 1.0);
            let dir = Vec3::new(0.0, 0.0, -1.0);
            let r = RayShear::new(origin.into(), dir.into());
            let hit = lanes.nearest(&r, (0, n), (0.0, f32::INFINITY), None);
            assert_eq!(hit.map(|(_, h)| h.t), Some(1.0), "ray down through ({x}/2, {y}/2)");
            assert!(check_ray(&tris, &lanes, origin, dir, f32::INFINITY) > 0);
            rays += 1;
        }
    }
    assert_eq!(rays, 81);
}

/// Two triangles sharing an edge that passes within `ε²` of the ray (ε = 2⁻¹³): in `f32`
/// the edge function `(1 + ε)(−1 + ε) − 1·(−1)` rounds to 0, as if the ray went through
/// the edge, and both would be hit; its exact value is `ε²`, which the scalar test finds in
/// `f64`, so exactly one is. The lanes must hand both to it and agree.
#[test]
fn an_edge_function_that_rounds_to_zero_is_settled_exactly_as_the_scalar_test_settles_it() {
    let eps = (-13f32).exp2();
    let (b, c) = (Vec3::new(-1.0, -1.0 + eps, 0.0), Vec3::new(1.0 + eps, 1.0, 0.0));
    assert_eq!((1.0 + eps) * (-1.0 + eps) + 1.0, 0.0, "the edge function rounds to 0 in f32");
    let tris = [
        Triangle::new(Vec3::new(-1.0, 1.0, 0.0), b, c),
        Triangle::new(c, b, Vec3::new(1.0, -1.0, 0.0)),
    ];
    let lanes = TriangleLanes::new(&tris);
    let (origin, dir) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0));
    let r = RayShear::new(origin.into(), dir.into());
    let hits = scalar_hits(&tris, &r, 0..2, f32::INFINITY);
    assert_eq!(hits.len(), 1, "the exact sign leaves one triangle hit: {hits:?}");
    assert_eq!(lane_hits(&lanes, &r, 0, 2, f32::INFINITY), hits);
    check_ray(&tris, &lanes, origin, dir, f32::INFINITY);
}

/// Gathering triangles in parallel (the slots halved between threads above 16,384) lays
/// them out as building from a slice does: every slot's triangle, in order, for sizes
/// below, at and above the threshold.
#[test]
fn triangles_gathered_in_parallel_are_the_slices_triangles_in_order() {
    let tri = |k: usize| {
        let p = Vec3::new(k as f32, (k % 7) as f32, -(k as f32) * 0.5);
        Triangle::new(p, p + Vec3::X, p + Vec3::new(0.25, 1.0, k as f32))
    };
    for len in [0, 1, 16_384, 16_385, 40_001] {
        let tris: Vec<Triangle> = (0..len).map(tri).collect();
        let gathered = TriangleLanes::gather(len, tri);
        assert_eq!(gathered.len(), len);
        assert!((0..len).all(|k| gathered.get(k) == tris[k]), "{len} triangles");
        let padding = 9 * LANES * size_of::<f32>();
        assert_eq!(gathered.bytes(), 36 * len + padding, "{len} triangles: 36 bytes each");
    }
}
