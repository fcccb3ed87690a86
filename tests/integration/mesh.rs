//! Meshes: polygon rules vs. triangles, Newell normals, ear clipping, vertex normals,
//! primitives, OBJ/MTL loading and errors, the Bézier teapot. Closed-form expectations
//! are computed here independently of the library.

use glam::Vec3;
use illum::lighting::ReflectionModel;
use illum::mesh::obj::{self, ObjOptions};
use illum::mesh::teapot::{teapot, CONTROL_POINTS, PATCHES};
use illum::mesh::{normals, primitives, weld, Mesh, NormalMode};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

const EPS: f32 = 1e-5;

fn close(a: Vec3, b: Vec3, eps: f32) -> bool {
    (a - b).abs().max_element() <= eps
}

/// Newell's vector written out from its definition.
fn newell_by_hand(p: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        n += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    n
}

fn corners_of(m: &Mesh, p: usize) -> Vec<Vec3> {
    m.polygon(p).iter().map(|&i| m.positions[i as usize]).collect()
}

fn triangle_normal(m: &Mesh, t: [u32; 3]) -> Vec3 {
    let [a, b, c] = t.map(|i| m.positions[i as usize]);
    (b - a).cross(c - a)
}

/// A grid of non-planar quads on the saddle `y = 0.3 (x² − z²) + 0.2 x z`.
fn saddle_grid(n: u32) -> (Vec<Vec3>, Vec<Vec<u32>>) {
    let mut positions = Vec::new();
    for i in 0..=n {
        for k in 0..=n {
            let (x, z) = (i as f32 / n as f32 * 2.0 - 1.0, k as f32 / n as f32 * 2.0 - 1.0);
            positions.push(Vec3::new(x, 0.3 * (x * x - z * z) + 0.2 * x * z, z));
        }
    }
    let at = |i: u32, k: u32| i * (n + 1) + k;
    let quads = (0..n)
        .flat_map(|i| {
            (0..n).map(move |k| vec![at(i, k), at(i, k + 1), at(i + 1, k + 1), at(i + 1, k)])
        })
        .collect();
    (positions, quads)
}

/// Expected averaged normals: Σ of the unit normals of the given polygons at each vertex.
fn expected_average(positions: &[Vec3], polygons: &[Vec<u32>]) -> Vec<Vec3> {
    let mut sum = vec![Vec3::ZERO; positions.len()];
    for poly in polygons {
        let pts: Vec<Vec3> = poly.iter().map(|&i| positions[i as usize]).collect();
        let n = newell_by_hand(&pts).normalize();
        for &v in poly {
            sum[v as usize] += n;
        }
    }
    sum.iter().map(|s| s.normalize()).collect()
}

#[test]
fn quad_mesh_and_its_triangulated_copy_differ_exactly_where_the_polygon_rules_say() {
    let (positions, quads) = saddle_grid(4);
    let quad =
        Mesh::from_polygons(positions.clone(), &quads, None, NormalMode::Average, false).unwrap();
    let tris: Vec<Vec<u32>> = quad.triangles.iter().map(|t| t.to_vec()).collect();
    let tri =
        Mesh::from_polygons(positions.clone(), &tris, None, NormalMode::Average, false).unwrap();

    // The same triangles are drawn.
    assert_eq!(quad.triangles, tri.triangles);
    assert_eq!((quad.polygons.len(), tri.polygons.len()), (16, 32));
    assert_eq!(quad.triangle_polygon, (0..16).flat_map(|p| [p, p]).collect::<Vec<u32>>());

    // Flat shading: one centroid and Newell normal per quad, per triangle in the copy.
    for p in 0..16 {
        let c = corners_of(&quad, p);
        let centroid = (c[0] + c[1] + c[2] + c[3]) / 4.0;
        assert!(close(quad.polygon_centroids[p], centroid, EPS));
        assert!(close(quad.polygon_normals[p], newell_by_hand(&c).normalize(), EPS));
        for t in [2 * p, 2 * p + 1] {
            let [a, b, cc] = tri.triangles[t].map(|i| positions[i as usize]);
            assert!(close(tri.polygon_centroids[t], (a + b + cc) / 3.0, EPS));
            assert!(close(tri.polygon_normals[t], (b - a).cross(cc - a).normalize(), EPS));
            // A non-planar quad's Newell normal is neither triangle's normal.
            assert!(tri.polygon_normals[t].dot(quad.polygon_normals[p]) < 1.0 - 1e-5);
        }
    }

    // Vertex normals: a quad counts once, but twice when split if the vertex lies on its
    // diagonal.
    let want_quad = expected_average(&positions, &quads);
    let want_tri = expected_average(&positions, &tris);
    let mut differ = 0;
    for v in 0..positions.len() {
        assert!(close(quad.normals[v], want_quad[v], EPS), "quad normal at {v}");
        assert!(close(tri.normals[v], want_tri[v], EPS), "triangle normal at {v}");
        differ += (quad.normals[v].dot(tri.normals[v]) < 1.0 - 1e-7) as usize;
    }
    assert!(differ > 0, "the two averages must differ somewhere on a curved grid");

    // On a plane every rule gives the same normal, so nothing differs.
    let flat = primitives::plane(3);
    let polys: Vec<Vec<u32>> = (0..flat.polygons.len()).map(|p| flat.polygon(p).to_vec()).collect();
    let tris: Vec<Vec<u32>> = flat.triangles.iter().map(|t| t.to_vec()).collect();
    let a = Mesh::from_polygons(flat.positions.clone(), &polys, None, NormalMode::Average, false)
        .unwrap();
    let b = Mesh::from_polygons(flat.positions.clone(), &tris, None, NormalMode::Average, false)
        .unwrap();
    assert!(a
        .normals
        .iter()
        .zip(&b.normals)
        .all(|(x, y)| close(*x, *y, 1e-6) && close(*x, Vec3::Y, 1e-6)));
}

#[test]
fn newell_normal_of_a_non_planar_quad() {
    // N = (Σ(y_i−y_j)(z_i+z_j), Σ(z_i−z_j)(x_i+x_j), Σ(x_i−x_j)(y_i+y_j)) = (−1, −1, 2).
    let quad = [Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::Y];
    let want = Vec3::new(-1.0, -1.0, 2.0) / 6f32.sqrt();
    assert!(close(normals::newell(quad.iter().copied()), want, 1e-6));
    assert!(close(normals::newell_vector(quad.iter().copied()), Vec3::new(-1.0, -1.0, 2.0), 1e-6));
    let m = Mesh::from_polygons(quad.to_vec(), &[vec![0, 1, 2, 3]], None, NormalMode::Auto, false)
        .unwrap();
    assert!(close(m.polygon_normals[0], want, 1e-6));
    assert!(close(m.polygon_centroids[0], Vec3::new(0.5, 0.5, 0.25), 1e-6));
    // Translation does not change it (the sum is taken relative to a corner).
    let far = quad.map(|p| p + Vec3::splat(1.0e4));
    assert!(close(normals::newell(far.iter().copied()), want, 1e-4));
}

/// Checks that `m`'s triangles of polygon 0 are CCW about its normal and cover its area.
fn assert_clipped_exactly(m: &Mesh, area: f32) {
    let n = m.polygon_normals[0];
    let mut sum = 0.0;
    for &t in &m.triangles {
        let cross = triangle_normal(m, t);
        assert!(cross.dot(n) > 0.0, "triangle {t:?} is not counter-clockwise");
        sum += 0.5 * cross.length();
    }
    assert!((sum - area).abs() <= 1e-4 * area, "area {sum} vs {area}");
}

#[test]
fn ear_clipping_splits_a_concave_polygon_exactly() {
    // An arrow (concave at vertex 3) tilted out of every coordinate plane. Its area in
    // the plane: shoelace on the 2-D outline = 8.
    let outline = [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (2.0, 1.0), (0.0, 3.0)];
    let (u, v) = (Vec3::new(1.0, 0.2, 0.1).normalize(), Vec3::new(-0.1, 0.3, 1.0));
    let v = (v - u * u.dot(v)).normalize();
    let positions: Vec<Vec3> =
        outline.iter().map(|&(x, y)| u * x + v * y + Vec3::splat(5.0)).collect();
    let m = Mesh::from_polygons(
        positions.clone(),
        &[vec![0, 1, 2, 3, 4]],
        None,
        NormalMode::Auto,
        false,
    )
    .unwrap();
    assert_eq!(m.triangles.len(), 3);
    assert!(close(m.polygon_normals[0], u.cross(v), 1e-5));
    assert_clipped_exactly(&m, 8.0);
    // The only diagonals inside are 0–3 and 1–3 (0–2, 1–4 and 2–4 cross the notch; a
    // fan from 0 would be wrong), so the triangles are these, up to rotation.
    let mut got: Vec<[u32; 3]> = m.triangles.iter().map(|t| rotate_min_first(*t)).collect();
    got.sort();
    assert_eq!(got, vec![[0, 1, 3], [0, 3, 4], [1, 2, 3]]);
}

fn rotate_min_first(t: [u32; 3]) -> [u32; 3] {
    let k = (0..3).min_by_key(|&k| t[k]).unwrap();
    [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
}

proptest! {
    /// Star-shaped polygons (random radii at increasing angles) are simple and often
    /// concave; their ear clipping covers the area exactly with CCW triangles.
    #[test]
    fn ear_clipping_of_random_star_polygons(radii in prop::collection::vec(0.2f32..2.0, 3..24)) {
        let n = radii.len();
        let positions: Vec<Vec3> = radii
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let a = std::f32::consts::TAU * k as f32 / n as f32;
                Vec3::new(r * a.cos(), 0.5, -r * a.sin())
            })
            .collect();
        let area = 0.5 * newell_by_hand(&positions).length();
        let m = Mesh::from_polygons(positions, &[(0..n as u32).collect()], None, NormalMode::Auto, false).unwrap();
        prop_assert!(close(m.polygon_normals[0], Vec3::Y, 1e-5));
        prop_assert!(m.triangles.len() <= n - 2);
        assert_clipped_exactly(&m, area);
    }
}

proptest! {
    /// Arbitrary (non-planar, self-intersecting) polygons never fail or panic, and every
    /// triangle cut from them is counter-clockwise about the polygon's Newell normal.
    #[test]
    fn arbitrary_polygons_give_only_front_facing_triangles(
        points in prop::collection::vec((-1.0f32..1.0, -1.0f32..1.0, -0.3f32..0.3), 3..16)
    ) {
        let positions: Vec<Vec3> = points.iter().map(|&(x, y, z)| Vec3::new(x, y, z)).collect();
        let n = positions.len();
        let m = Mesh::from_polygons(positions, &[(0..n as u32).collect()], None, NormalMode::Auto, false).unwrap();
        prop_assert!(m.triangles.len() <= n - 2);
        for (t, &p) in m.triangles.iter().zip(&m.triangle_polygon) {
            prop_assert!(triangle_normal(&m, *t).dot(m.polygon_normals[p as usize]) > 0.0);
        }
    }
}

#[test]
fn mirroring_transform_keeps_the_front_counter_clockwise() {
    let mut m = primitives::cube();
    m.transform(glam::Mat4::from_scale(Vec3::new(-2.0, 1.0, 1.0)));
    assert_outward(&m, |_| Vec3::ZERO);
    for p in 0..m.polygons.len() {
        let n = m.polygon_normals[p];
        assert!(m.polygon(p).iter().all(|&v| close(m.normals[v as usize], n, 1e-6)));
    }
    assert!(m.closed);
}

#[test]
fn average_and_area_weighted_normals_by_hand() {
    // Vertex 0 is shared by a triangle of area 2 facing +z and one of area 0.5 facing +y.
    let positions = vec![
        Vec3::ZERO,
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 0.0),
    ];
    let polys = [vec![0, 1, 2], vec![0, 3, 4]];
    let build = |mode| Mesh::from_polygons(positions.clone(), &polys, None, mode, false).unwrap();
    let (avg, weighted) = (build(NormalMode::Average), build(NormalMode::AreaWeighted));
    assert!(close(avg.normals[0], Vec3::new(0.0, 1.0, 1.0) / 2f32.sqrt(), 1e-6));
    assert!(close(weighted.normals[0], Vec3::new(0.0, 0.5, 2.0) / 4.25f32.sqrt(), 1e-6));
    for m in [&avg, &weighted] {
        assert!(close(m.normals[1], Vec3::Z, 1e-6) && close(m.normals[3], Vec3::Y, 1e-6));
    }
}

#[test]
fn weld_shares_normal_accumulation_but_keeps_vertices() {
    // Two triangles meeting at a right angle along x, with separate vertices on the edge.
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::ZERO, Vec3::Y, Vec3::X];
    let polys = [vec![0, 1, 2], vec![3, 4, 5]];
    let apart =
        Mesh::from_polygons(positions.clone(), &polys, None, NormalMode::Average, false).unwrap();
    let welded =
        Mesh::from_polygons(positions.clone(), &polys, None, NormalMode::Average, true).unwrap();
    assert_eq!(welded.positions.len(), 6);
    assert!(close(apart.normals[0], -Vec3::Y, 1e-6) && close(apart.normals[3], -Vec3::Z, 1e-6));
    let shared = Vec3::new(0.0, -1.0, -1.0) / 2f32.sqrt();
    for v in [0, 1, 3, 5] {
        assert!(close(welded.normals[v], shared, 1e-6), "vertex {v}: {}", welded.normals[v]);
    }
    assert!(close(welded.normals[2], -Vec3::Y, 1e-6));
    assert_eq!(weld::position_classes(&positions), vec![0, 1, 2, 0, 4, 1]);
}

/// The same triangle twice, wound both ways: `ΣN_k = 0` at every vertex. Each polygon's
/// corners take that polygon's own normal (the second one's on copies of the vertices),
/// so neither copy is shaded with a normal pointing away from it.
#[test]
fn cancelling_normals_fall_back_to_each_polygons_own_normal() {
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
    for weld in [false, true] {
        let m = Mesh::from_polygons(
            positions.clone(),
            &[vec![0, 1, 2], vec![0, 2, 1]],
            None,
            NormalMode::Average,
            weld,
        )
        .unwrap();
        assert_eq!(m.polygon_normals, vec![Vec3::Z, -Vec3::Z]);
        for (t, tri) in m.triangles.iter().enumerate() {
            let face = m.polygon_normals[m.triangle_polygon[t] as usize];
            for &v in tri {
                let n = m.normals[v as usize];
                assert!(close(n, face, 1e-6), "weld {weld}, triangle {t}, vertex {v}: {n}");
            }
        }
        // The copies sit where the originals do: the second polygon is the same triangle.
        let corners = |p: usize| m.polygon(p).iter().map(|&v| m.positions[v as usize]);
        assert_eq!(corners(1).collect::<Vec<_>>(), vec![Vec3::ZERO, Vec3::Y, Vec3::X]);
        assert_eq!(m.polygon(0), &[0, 1, 2]);
        assert!(m.closed, "weld {weld}");
    }
    // Given vertices apart (weld = false), each polygon's corners are its own already.
    let apart = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ZERO, Vec3::X, Vec3::Y];
    let polys = [vec![0, 1, 2], vec![3, 5, 4]];
    let m = Mesh::from_polygons(apart, &polys, None, NormalMode::Average, true).unwrap();
    assert_eq!(m.positions.len(), 6, "no copies needed");
    assert!(m.normals[..3].iter().all(|n| close(*n, Vec3::Z, 1e-6)), "{:?}", m.normals);
    assert!(m.normals[3..].iter().all(|n| close(*n, -Vec3::Z, 1e-6)), "{:?}", m.normals);
}

#[test]
fn invalid_and_degenerate_polygons() {
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 0.0, 0.0), Vec3::ONE];
    let err = Mesh::from_polygons(
        positions.clone(),
        &[vec![0, 1, 2], vec![0, 7, 1]],
        None,
        NormalMode::Auto,
        false,
    )
    .unwrap_err();
    assert!(err.contains("polygon 1") && err.contains('7'), "{err}");
    let nan = vec![Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 0.0, 0.0)];
    assert!(Mesh::from_polygons(nan, &[vec![0, 1, 2]], None, NormalMode::Auto, false).is_err());
    let short = Some(vec![Vec3::Y; 2]);
    assert!(Mesh::from_polygons(
        positions.clone(),
        &[vec![0, 1, 2]],
        short,
        NormalMode::Auto,
        false
    )
    .is_err());
    // Repeated index, two corners, collinear corners, repeated closing index: skipped.
    let polys = [vec![0, 0, 1], vec![0, 1], vec![0, 1, 3], vec![0, 1, 2, 0], vec![1, 4, 2]];
    let m = Mesh::from_polygons(positions, &polys, None, NormalMode::Auto, false).unwrap();
    assert_eq!(m.polygons.len(), 2);
    assert_eq!(m.polygon(0), &[0, 1, 2]);
    assert_eq!(m.triangles, vec![[0, 1, 2], [1, 4, 2]]);
    assert_eq!(m.triangle_polygon, vec![0, 1]);
    assert!(!m.closed);
}

#[test]
fn given_normals_are_used_by_auto_only_and_invalid_ones_replaced() {
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
    let given = vec![Vec3::new(0.0, 0.0, 2.0), Vec3::new(1.0, 0.0, 1.0), Vec3::ZERO];
    let polys = [vec![0, 1, 2]];
    let auto = Mesh::from_polygons(
        positions.clone(),
        &polys,
        Some(given.clone()),
        NormalMode::Auto,
        false,
    )
    .unwrap();
    assert!(close(auto.normals[0], Vec3::Z, 1e-6));
    assert!(close(auto.normals[1], Vec3::new(1.0, 0.0, 1.0) / 2f32.sqrt(), 1e-6));
    assert!(close(auto.normals[2], Vec3::Z, 1e-6)); // zero given -> averaged
    let avg =
        Mesh::from_polygons(positions, &polys, Some(given), NormalMode::Average, false).unwrap();
    assert!(avg.normals.iter().all(|n| close(*n, Vec3::Z, 1e-6)));
}

/// Every polygon's normal points away from `centre(centroid)`.
fn assert_outward(m: &Mesh, centre: impl Fn(Vec3) -> Vec3) {
    for p in 0..m.polygons.len() {
        let c = m.polygon_centroids[p];
        assert!(m.polygon_normals[p].dot(c - centre(c)) > 0.0, "polygon {p} faces inward");
    }
    for (t, &p) in m.triangles.iter().zip(&m.triangle_polygon) {
        assert!(triangle_normal(m, *t).dot(m.polygon_normals[p as usize]) > 0.0);
    }
}

#[test]
fn sphere_normals_are_their_positions() {
    let uv = primitives::uv_sphere(32, 16);
    let ico = primitives::icosphere(3);
    for m in [&uv, &ico] {
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((p.length() - 1.0).abs() < 1e-6 && close(*n, *p, 1e-6));
        }
        assert_outward(m, |_| Vec3::ZERO);
        // The lecture's average approximates them: within 2° at this tessellation.
        let polys: Vec<Vec<u32>> = (0..m.polygons.len()).map(|p| m.polygon(p).to_vec()).collect();
        let avg =
            Mesh::from_polygons(m.positions.clone(), &polys, None, NormalMode::Average, false)
                .unwrap();
        assert!(avg
            .normals
            .iter()
            .zip(&m.positions)
            .all(|(n, p)| n.dot(*p) > 2f32.to_radians().cos()));
    }
    assert_eq!(
        (uv.positions.len(), uv.polygons.len(), uv.triangles.len()),
        (32 * 15 + 2, 32 * 16, 2 * 32 * 15)
    );
    assert_eq!((ico.positions.len(), ico.triangles.len()), (10 * 64 + 2, 20 * 64));
}

#[test]
fn primitives_closed_counts_and_orientation() {
    let cube = primitives::cube();
    let capped = primitives::cylinder(16, true);
    let open = primitives::cylinder(16, false);
    let torus = primitives::torus(2.0, 0.5, 24, 12);
    let plane = primitives::plane(5);
    for (m, closed) in [
        (&primitives::uv_sphere(12, 6), true),
        (&primitives::icosphere(1), true),
        (&cube, true),
        (&torus, true),
        (&capped, true),
        (&plane, false),
        (&open, false),
    ] {
        assert_eq!(m.closed, closed);
    }
    assert_eq!((cube.positions.len(), cube.polygons.len(), cube.triangles.len()), (24, 6, 12));
    assert_outward(&cube, |_| Vec3::ZERO);
    assert!(cube
        .normals
        .iter()
        .zip(&cube.positions)
        .all(|(n, p)| n.abs().max_element() == 1.0 && n.dot(*p) == 1.0));
    assert_eq!((capped.polygons.len(), capped.triangles.len()), (18, 4 * 16 - 4));
    assert_eq!(capped.polygon(16).len(), 16); // each cap is one polygon
    assert!(close(capped.polygon_centroids[16], Vec3::Y, 1e-6));
    assert_outward(&capped, |c| Vec3::new(0.0, c.y * 0.5, 0.0));
    assert_eq!((torus.positions.len(), torus.polygons.len()), (24 * 12, 24 * 12));
    let tube_centre = |c: Vec3| Vec3::new(c.x, 0.0, c.z).normalize() * 2.0;
    assert_outward(&torus, tube_centre);
    for (p, n) in torus.positions.iter().zip(&torus.normals) {
        assert!(close(*n, (*p - tube_centre(*p)) / 0.5, 1e-5));
    }
    assert_eq!((plane.positions.len(), plane.polygons.len()), (36, 25));
    assert!(plane.polygon_normals.iter().chain(&plane.normals).all(|n| close(*n, Vec3::Y, 1e-6)));
    let (min, max) = bounds(&plane);
    assert_eq!((min, max), (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0)));
}

#[test]
fn primitive_parameters_are_clamped_to_valid_meshes() {
    let tiny = primitives::uv_sphere(0, 0);
    assert_eq!((tiny.polygons.len(), tiny.triangles.len()), (6, 6));
    assert!(tiny.closed);
    assert_eq!(primitives::plane(0).polygons.len(), 1);
    assert_eq!(primitives::cylinder(1, true).polygons.len(), 5);
    let torus = primitives::torus(f32::NAN, -1.0, 2, 2);
    assert_eq!(torus.polygons.len(), 9);
    assert!(torus.closed && torus.positions.iter().all(|p| p.is_finite()));
    assert_eq!(primitives::icosphere(99).triangles.len(), 20 * 4usize.pow(8));
}

fn bounds(m: &Mesh) -> (Vec3, Vec3) {
    m.positions
        .iter()
        .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(a, b), p| (a.min(*p), b.max(*p)))
}

#[test]
fn teapot_data_bbox_and_patch_count() {
    assert_eq!((PATCHES.len(), CONTROL_POINTS.len()), (32, 306));
    assert!(PATCHES.iter().flatten().all(|&k| (k as usize) < 306));
    let m = teapot(10);
    let (min, max) = bounds(&m);
    assert!(close(min, Vec3::new(-3.0, 0.0, -2.0), 1e-3), "{min}");
    assert!(close(max, Vec3::new(3.434, 3.15, 2.0), 1e-3), "{max}");
    for level in [2, 5, 10] {
        assert_eq!(teapot(level).polygons.len(), 32 * level as usize * level as usize);
    }
    // The classic 6,320-triangle tessellation is level 10.
    assert_eq!(m.triangles.len(), 6320);
    // Welded: the only repeated position is where the handle touches the body (a crease).
    let classes = weld::position_classes(&m.positions);
    let repeated = classes.iter().enumerate().filter(|&(v, &c)| c as usize != v).count();
    assert_eq!(repeated, 1);
    // Smooth normals agree with the polygons around them.
    for p in 0..m.polygons.len() {
        assert!(m
            .polygon(p)
            .iter()
            .all(|&v| m.normals[v as usize].dot(m.polygon_normals[p]) > 0.3));
    }
    // The lid's top: all patches meet in one vertex with the averaged (here vertical) normal.
    let top = m.positions.iter().position(|p| close(*p, Vec3::new(0.0, 3.15, 0.0), 1e-6)).unwrap();
    assert!(close(m.normals[top], Vec3::Y, 1e-5));
}

// ---------------------------------------------------------------- OBJ and MTL

/// A fresh temporary directory for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("illum-mesh-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn load(path: &Path) -> Result<Vec<obj::ObjPart>, illum::mesh::MeshError> {
    obj::load(path, &ObjOptions::default())
}

const QUAD_NEGATIVE: &str = "# a unit square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n";

#[test]
fn obj_negative_indices_and_crlf() {
    let dir = temp_dir("negative");
    let parts = load(&write(&dir, "quad.obj", QUAD_NEGATIVE)).unwrap();
    assert_eq!(parts.len(), 1);
    let m = &parts[0].mesh;
    assert_eq!((m.polygons.len(), m.triangles.len()), (1, 2));
    let corners: Vec<Vec3> = corners_of(m, 0);
    assert_eq!(corners, vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y]);
    assert!(m.normals.iter().all(|n| close(*n, Vec3::Z, 1e-6)));
    let crlf = load(&write(&dir, "crlf.obj", &QUAD_NEGATIVE.replace('\n', "\r\n"))).unwrap();
    assert_eq!(crlf, parts);
    // Colour on some vertices only, and a one-number texture coordinate.
    let mixed = "v 0 0 0 1 0 0\nv 1 0 0\nv 1 1 0 0 1 0\nv 0 1 0\nvt 0.5\nf -4/1 -3/1 -2/1 -1/1\n";
    assert_eq!(load(&write(&dir, "mixed.obj", mixed)).unwrap()[0].mesh, parts[0].mesh);
    let bom = load(&write(&dir, "bom.obj", &format!("\u{feff}{QUAD_NEGATIVE}"))).unwrap();
    assert_eq!(bom, parts);
    let tabs = "v\t0 0 0  # inline comment\nv 1\t0 0\nv 1 1 0\nv 0 1 0\nf  1 2\t3 4 # last\n";
    assert_eq!(load(&write(&dir, "tabs.obj", tabs)).unwrap()[0].mesh, parts[0].mesh);
}

#[test]
fn obj_without_normals_averages_and_with_normals_uses_them() {
    let dir = temp_dir("normals");
    // A tent: two quads meeting at a ridge along z.
    let tent = "v 0 0 0\nv 0 0 1\nv 1 1 1\nv 1 1 0\nv 2 0 1\nv 2 0 0\nf 1 2 3 4\nf 4 3 5 6\n";
    let m = &load(&write(&dir, "tent.obj", tent)).unwrap()[0].mesh;
    let left = Vec3::new(-1.0, 1.0, 0.0).normalize();
    let right = Vec3::new(1.0, 1.0, 0.0).normalize();
    assert!(close(m.polygon_normals[0], left, 1e-6) && close(m.polygon_normals[1], right, 1e-6));
    let ridge = m.positions.iter().position(|p| *p == Vec3::new(1.0, 1.0, 1.0)).unwrap();
    assert!(close(m.normals[ridge], Vec3::Y, 1e-6));
    // With normals (one per face: a hard ridge), Auto keeps them and splits the ridge.
    let with_vn = format!(
        "{}vn -1 1 0\nvn 1 1 0\nf 1//1 2//1 3//1 4//1\nf 4//2 3//2 5//2 6//2\n",
        &tent[..tent.find('f').unwrap()]
    );
    let path = write(&dir, "tent_vn.obj", &with_vn);
    let given = &load(&path).unwrap()[0].mesh;
    assert_eq!(given.positions.len(), 8);
    assert!((0..2).all(|p| given.polygon(p).iter().all(|&v| close(
        given.normals[v as usize],
        given.polygon_normals[p],
        1e-6
    ))));
    let recomputed = &obj::load(&path, &ObjOptions { normals: NormalMode::Average, weld: false })
        .unwrap()[0]
        .mesh;
    assert_eq!(recomputed.positions.len(), 6);
    assert_eq!(recomputed.normals, m.normals);
}

#[test]
fn obj_missing_mtl_gives_no_material_and_groups_split_parts() {
    let dir = temp_dir("missing-mtl");
    let text = format!(
        "mtllib nowhere.mtl\ng first\nusemtl red\n{QUAD_NEGATIVE}g second\nv 0 0 1\nf -5 -4 -1\n"
    );
    let parts = load(&write(&dir, "two.obj", &text)).unwrap();
    assert_eq!(parts.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(), ["first", "second"]);
    assert!(parts.iter().all(|p| p.material.is_none()));
    assert_eq!(parts[1].mesh.polygons.len(), 1);
}

#[test]
fn obj_materials_map_onto_the_model() {
    let dir = temp_dir("materials");
    let mtl = "newmtl flat\nKd 0.5\nillum 0\n\
               newmtl matte\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nillum 1\n\
               newmtl shiny\nKs 0.9 0.8 0.7\nNs 64\nillum 2\n\
               newmtl mirror\nKs 0.9\nillum 5\nKe 1 2 3\n\
               newmtl glass\nKs 0.1\nNi 1.5\nTf 0.9 0.8 0.7\nillum 7\n\
               newmtl veil\nd 0.25\nillum 4\n";
    write(&dir, "m.mtl", mtl);
    let mut text = String::from("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for name in ["flat", "matte", "shiny", "mirror", "glass", "veil"] {
        text += &format!("usemtl {name}\nf 1 2 3\n");
    }
    let parts = load(&write(&dir, "m.obj", &text)).unwrap();
    let mats: Vec<_> = parts.iter().map(|p| p.material.clone().unwrap()).collect();
    assert_eq!(
        mats.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(),
        ["flat", "matte", "shiny", "mirror", "glass", "veil"]
    );
    let [flat, matte, shiny, mirror, glass, veil] = &mats[..] else { unreachable!() };
    assert_eq!(
        (flat.model, flat.k_d, flat.illum),
        (ReflectionModel::Constant, Vec3::splat(0.5), Some(0))
    );
    assert_eq!(
        (matte.model, matte.k_a, matte.k_d),
        (ReflectionModel::AmbientDiffuse, Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.4, 0.5, 0.6))
    );
    assert_eq!(
        (shiny.model, shiny.k_s, shiny.n_s, shiny.k_r),
        (ReflectionModel::Full, Vec3::new(0.9, 0.8, 0.7), 64.0, Vec3::ZERO)
    );
    assert_eq!(
        (mirror.k_r, mirror.fresnel, mirror.emission, mirror.k_t),
        (Vec3::splat(0.9), true, Vec3::new(1.0, 2.0, 3.0), 0.0)
    );
    assert_eq!(
        (glass.k_r, glass.fresnel, glass.eta, glass.t_f, glass.k_t, glass.illum),
        (Vec3::splat(0.1), true, 1.5, Vec3::new(0.9, 0.8, 0.7), 1.0, Some(7))
    );
    assert_eq!((veil.k_t, veil.fresnel, veil.illum), (0.75, false, Some(4)));
}

#[test]
fn mtl_d_wins_over_tr_in_either_order() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/mtl-tests/tr-and-d-issue-43.obj");
    let parts = load(&path).unwrap();
    let mut seen: Vec<(String, f32)> =
        parts.iter().filter_map(|p| p.material.as_ref()).map(|m| (m.name.clone(), m.k_t)).collect();
    seen.sort_by(|a, b| a.0.cmp(&b.0));
    seen.dedup();
    // Material.001 says `d 0.75` then `Tr 0.5`; Material.002 the other way round.
    assert_eq!(seen, [("Material.001".to_string(), 0.25), ("Material.002".to_string(), 0.25)]);
    // Tr alone is read as k_t.
    let dir = temp_dir("tr");
    write(&dir, "tr.mtl", "newmtl t\nTr 0.4\n");
    let parts =
        load(&write(&dir, "tr.obj", &format!("mtllib tr.mtl\nusemtl t\n{QUAD_NEGATIVE}"))).unwrap();
    assert_eq!(parts[0].material.as_ref().unwrap().k_t, 0.4);
}

/// Loads `text` as `bad.obj` and returns the error.
fn obj_error(dir: &Path, text: &str) -> illum::mesh::MeshError {
    let path = write(dir, "bad.obj", text);
    let err = load(&path).unwrap_err();
    assert_eq!(err.file, path);
    err
}

#[test]
fn malformed_obj_errors_name_file_and_line() {
    let dir = temp_dir("malformed");
    let cases = [
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", 4, "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 4, "texture coordinate"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//2 2//2 3//2\n", 4, "normal"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4, "at least 3"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 4, "not a vertex index"),
        ("v 0 0 0\nv 1 0.5.0 0\n", 2, "not a number"),
        ("v 0 0 0\nv 1 NaN 0\nv 0 1 0\nf 1 2 3\n", 2, "not finite"),
        ("v 0 0 inf\n", 1, "not finite"),
        ("v 0 0 1e39\n", 1, "not finite"),
        ("\r\nv 0 0\r\n", 2, "expected 3, 4 or 6"),
        ("v 0 0 0 0\n", 1, "w is 0"),
        ("vn 0 1\n", 1, "vn"),
        ("usemtl\n", 1, "usemtl"),
        ("v 0 0 0\n", 0, "no faces"),
    ];
    for (text, line, what) in cases {
        let err = obj_error(&dir, text);
        assert_eq!(err.line, (line > 0).then_some(line), "{text:?}: {err}");
        assert!(err.message.contains(what), "{text:?}: {err}");
        let shown = err.to_string();
        assert!(shown.starts_with(&err.file.display().to_string()), "{shown}");
        if line > 0 {
            assert!(shown.contains(&format!("bad.obj:{line}: ")), "{shown}");
        }
    }
    let missing = dir.join("missing.obj");
    let err = load(&missing).unwrap_err();
    assert_eq!((err.file.as_path(), err.line), (missing.as_path(), None));
    assert!(err.message.contains("cannot read"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    /// Random lines of OBJ-like tokens: loading returns a mesh or an error, never panics,
    /// and an error from the line check names a line of the file.
    #[test]
    fn random_obj_text_never_panics(lines in prop::collection::vec(random_obj_line(), 0..24)) {
        let dir = temp_dir("random");
        let header = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
        let text: String = lines.iter().fold(header.to_string(), |text, line| text + line + "\n");
        let path = write(&dir, "random.obj", &text);
        if let Err(e) = load(&path) {
            prop_assert!(e.line.is_none_or(|l| l > 6 && l <= 6 + lines.len()), "{e}");
        }
    }
}

/// A valid OBJ line, or a random one made of OBJ-like tokens.
fn random_obj_line() -> impl Strategy<Value = String> {
    let valid = [
        "v 0 0 0",
        "v 1 0 0",
        "v 0 1 1",
        "vt 0 1",
        "vn 0 0 1",
        "f 1 2 3",
        "f -1 -2 -3 -4",
        "f 1/1/1 2/1/1 3/1/1",
        "g part",
        "usemtl m",
    ];
    let tokens = [
        "v", "vt", "vn", "f", "l", "g", "o", "usemtl", "mtllib", "s", "0", "1", "-1", "2", "-3",
        "0.5", "1e40", "nan", "x", "1/1", "2//1", "-1/-1/-1", "3/1/2", "/", "//", "1/2/3/4", "#",
    ];
    prop_oneof![
        12 => prop::sample::select(valid.to_vec()).prop_map(String::from),
        1 => prop::collection::vec(prop::sample::select(tokens.to_vec()), 0..7)
            .prop_map(|w| w.join(" ")),
    ]
}

#[test]
fn malformed_mtl_errors_name_file_line_and_key() {
    let dir = temp_dir("bad-mtl");
    let obj = write(&dir, "uses.obj", &format!("mtllib bad.mtl\n{QUAD_NEGATIVE}"));
    let cases = [
        ("newmtl a\nNs -1\n", 2, "Ns"),
        ("newmtl a\nKd 0.5 0.5 0.5\nNi 0\n", 3, "Ni"),
        ("newmtl a\nd 1.5\n", 2, "d"),
        ("newmtl a\nTr -0.1\n", 2, "Tr"),
        ("newmtl a\nKa 0.1 -0.2 0.3\n", 2, "Ka"),
        ("newmtl a\nKs 0.1 0.2\n", 2, "Ks"),
        ("newmtl a\nKe x\n", 2, "Ke"),
        ("newmtl a\nTf spectral file.rfl\n", 2, "Tf"),
        ("newmtl a\nillum 11\n", 2, "illum"),
        ("newmtl a\nNs nan\n", 2, "Ns"),
        ("Kd 1 1 1\n", 1, "newmtl"),
        ("newmtl\n", 1, "newmtl"),
    ];
    for (text, line, key) in cases {
        let mtl = write(&dir, "bad.mtl", text);
        let err = load(&obj).unwrap_err();
        assert_eq!((err.file.as_path(), err.line), (mtl.as_path(), Some(line)), "{text:?}: {err}");
        assert!(err.message.starts_with(key) || err.message.contains(key), "{text:?}: {err}");
    }
}

#[test]
fn spot_quad_and_triangle_versions() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/spot");
    let quads = load(&dir.join("spot_quadrangulated.obj")).unwrap();
    let tris = load(&dir.join("spot_triangulated.obj")).unwrap();
    assert_eq!((quads.len(), tris.len()), (1, 1));
    let (q, t) = (&quads[0].mesh, &tris[0].mesh);
    assert_eq!((q.polygons.len(), q.triangles.len(), q.closed), (2928, 5856, true));
    assert_eq!((t.polygons.len(), t.triangles.len(), t.closed), (5856, 5856, true));
    // Vertices are the file's positions (its UV seams do not split them).
    assert_eq!((q.positions.len(), t.positions.len()), (2930, 2930));
}

#[test]
fn mcguire_teapot_loads_with_averaged_normals() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/teapot-mcguire/teapot.obj");
    let parts = load(&path).unwrap();
    let polygons: usize = parts.iter().map(|p| p.mesh.polygons.len()).sum();
    let triangles: usize = parts.iter().map(|p| p.mesh.triangles.len()).sum();
    assert_eq!((polygons, triangles), (8028, 15704));
    let sizes = |m: &Mesh| {
        (0..m.polygons.len()).map(|p| m.polygon(p).len()).collect::<std::collections::BTreeSet<_>>()
    };
    assert!(parts.iter().any(|p| sizes(&p.mesh).contains(&3) && sizes(&p.mesh).contains(&4)));
    let average =
        obj::load(&path, &ObjOptions { normals: NormalMode::Average, weld: false }).unwrap();
    assert_eq!(parts, average);
    let material = parts[0].material.as_ref().unwrap();
    assert_eq!(
        (material.name.as_str(), material.k_d, material.k_s, material.n_s),
        ("default", Vec3::ONE, Vec3::splat(0.2), 10.0)
    );
    assert_eq!((material.k_t, material.eta, material.illum), (0.0, 1.5, Some(2)));
}

/// `parse_within` (what the fuzz target `obj` calls on bytes in memory) is what
/// `load_within` does once it has read the file: the same parts and warnings for a shipped
/// model with its MTL file, and the same refusal of a file over the triangle budget.
#[test]
fn parse_within_on_the_bytes_is_load_within_on_the_file() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/cornell-box/CornellBox-Original.obj");
    let bytes = std::fs::read(&path).unwrap();
    let options = ObjOptions { normals: NormalMode::AreaWeighted, weld: true };
    let loaded = obj::load_within(&path, &options, u64::MAX).unwrap();
    let parsed = obj::parse_within(&path, &bytes, &options, u64::MAX).unwrap();
    assert!(!loaded.0.is_empty());
    assert!(loaded.0.iter().any(|part| part.material.is_some()), "the MTL file was read");
    assert_eq!(parsed, loaded);
    let loaded = obj::load_within(&path, &options, 3).unwrap_err().to_string();
    let parsed = obj::parse_within(&path, &bytes, &options, 3).unwrap_err().to_string();
    assert!(loaded.contains("CornellBox-Original.obj"), "{loaded}");
    assert_eq!(parsed, loaded);
}
