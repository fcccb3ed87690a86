//! The four methods' cost-and-error measurement (`illum::bench::methods`): its ground
//! truth (the true sphere, the exact model) and the ranking of the methods against it.

use glam::Vec3;
use illum::bench::methods::{error, ground_truth, unit_sphere_hit};
use illum::bench::scenes::sphere_scene;
use illum::scene::Shading;
use illum::shade::{render, Request};

#[test]
fn a_ray_meets_the_unit_sphere_where_the_closed_form_says() {
    let p = unit_sphere_hit(Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z).unwrap();
    assert!((p - Vec3::Z).length() < 1e-6);
    let d = Vec3::new(0.6, 0.0, -0.8);
    let o = Vec3::new(-1.2, 0.5, 2.0);
    let p = unit_sphere_hit(o, d).unwrap();
    assert!((p.length() - 1.0).abs() < 1e-6 && (p - o).cross(d).length() < 1e-5);
    assert_eq!(unit_sphere_hit(Vec3::new(0.0, 2.0, 3.0), Vec3::NEG_Z), None);
}

/// On the finest sphere Phong is the exact model to within the tables' error, and on
/// every tessellation the methods rank as the lecture says: flat worst, then Gouraud,
/// then Phong. (A ground truth with the wrong point or normal would break both.)
#[test]
fn the_methods_rank_against_the_true_sphere() {
    for (segments, rings) in [(16, 8), (256, 128)] {
        let scene = sphere_scene(segments, rings, 240, 135);
        let truth = ground_truth(&scene);
        let err = |m: Shading| {
            let scene = scene.with_shading(m);
            error(&render(&scene, &Request::default()).unwrap(), &truth)
        };
        let (flat, gouraud, phong) =
            (err(Shading::Flat), err(Shading::Gouraud), err(Shading::Phong));
        assert!(phong.pixels > 2000, "{phong:?}");
        assert!(
            flat.mean > gouraud.mean && gouraud.mean > phong.mean,
            "{flat:?} {gouraud:?} {phong:?}"
        );
        if segments == 256 {
            assert!(phong.max < 0.5, "{phong:?}");
        }
    }
}
