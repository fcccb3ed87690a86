//! Gouraud's front-vertex test: with back faces culled and many lights, only the vertices
//! of triangles that may face the eye are lit; checked against the closed form in `f64`.

use glam::Vec3;
use illum::mesh::Mesh;
use illum::shade::gouraud::front_vertices;
use std::sync::atomic::Ordering;

/// The marked vertices of `triangles` over `positions`, seen from `eye`.
fn marked(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>, eye: Vec3) -> Vec<bool> {
    let mesh = Mesh { positions, triangles, ..Mesh::default() };
    front_vertices(&mesh, eye).iter().map(|f| f.load(Ordering::Relaxed) != 0).collect()
}

/// `n·e / (|n| |e|)` of triangle `t`, in `f64`.
fn facing(p: &[Vec3], t: [u32; 3], eye: Vec3) -> f64 {
    let [a, b, c] = t.map(|i| p[i as usize].as_dvec3());
    let (n, e) = ((b - a).cross(c - a), eye.as_dvec3() - a);
    n.dot(e) / (n.length() * e.length())
}

/// Every vertex of a triangle facing the eye, or edge-on within the margin, is marked,
/// and none used only by triangles facing away beyond it: random triangles sharing
/// vertices against the closed form in `f64`, those within a tenth of the margin of
/// its edge left out; then single triangles tilted to either side of the margin.
#[test]
fn front_vertices_are_those_of_the_triangles_that_may_face_the_eye() {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 23) as f32 - 1.0
    };
    let eye = Vec3::new(0.0, 0.0, 5.0);
    let positions: Vec<Vec3> = (0..3000).map(|_| Vec3::new(next(), next(), next())).collect();
    let triangles: Vec<[u32; 3]> = (0..2998).map(|i| [i, i + 1, i + 2]).collect();
    let front = marked(positions.clone(), triangles.clone(), eye);
    let mut away = vec![true; positions.len()]; // used only by triangles clearly facing away
    for &t in &triangles {
        let r = facing(&positions, t, eye);
        if r > -0.9e-4 {
            t.iter().for_each(|&i| assert!(front[i as usize], "{t:?}: {r}"));
        }
        if r > -1.1e-4 {
            t.iter().for_each(|&i| away[i as usize] = false);
        }
    }
    let unmarked = (0..positions.len()).filter(|&i| away[i]).inspect(|&i| assert!(!front[i]));
    assert!(unmarked.count() > 100, "too few vertices facing away to test");
    for (r, expected) in [(-0.5e-4, true), (-2e-4, false), (0.0, true), (1e-3, true)] {
        let phi = f32::asin(r);
        let p = vec![Vec3::ZERO, Vec3::Y, Vec3::new(-phi.sin(), 0.0, phi.cos())];
        assert_eq!(marked(p, vec![[0, 1, 2]], eye), vec![expected; 3], "n·e/|n||e| = {r}");
    }
}
