//! Micro-benchmarks (divan) of the rasterizer's shading methods on the benchmark sphere
//! at a small size; `illum bench` runs the full-size workloads of the issue.

use illum::bench::scenes::sphere_scene;
use illum::scene::Shading;
use illum::shade::{render, render_into, Request};

fn main() {
    divan::main();
}

#[divan::bench(args = ["flat", "gouraud", "phong", "fast-phong"])]
fn sphere_5k_640x360(bencher: divan::Bencher, method: &str) {
    let method = Shading::ALL.into_iter().find(|m| m.name() == method).expect("a method");
    let scene = sphere_scene(50, 50, 640, 360).with_shading(method);
    let request = Request::default();
    let mut frame = render(&scene, &request).expect("a valid scene");
    bencher.bench_local(|| render_into(&mut frame, &scene, &request).expect("a valid scene"));
}

/// Clearing a 1920×1080 frame (colour and depth), which every frame pays.
#[divan::bench]
fn clear_1920x1080(bencher: divan::Bencher) {
    let mut frame = illum::raster::Frame::new(1920, 1080, illum::lighting::Rgb::ZERO);
    bencher.bench_local(|| frame.clear(illum::lighting::Rgb::new(0.1, 0.2, 0.3)));
}

/// 2,000 small cubes (24,000 triangles in all) in a 50 × 40 grid under a point light with
/// a cube shadow map, Phong at 320×240: what a draw call costs beyond its triangles (each
/// object is one draw per shadow-map face and one in the frame).
#[divan::bench]
fn many_small_objects_2000(bencher: divan::Bencher) {
    let scene = many_cubes(50, 40);
    let request = Request::default();
    let mut frame = render(&scene, &request).expect("a valid scene");
    bencher.bench_local(|| render_into(&mut frame, &scene, &request).expect("a valid scene"));
}

fn many_cubes(columns: u32, rows: u32) -> illum::scene::Scene {
    use glam::{Mat4, Vec3};
    use illum::lighting::attenuation::Attenuation;
    use illum::lighting::{Illumination, Light, Material, Rgb};
    use illum::scene::{Camera, ImageSettings, Object, Scene};
    let objects = (0..columns * rows).map(|i| {
        let mut cube = illum::mesh::primitives::cube();
        let at = Vec3::new((i % columns) as f32, (i / columns) as f32, 0.0);
        cube.transform(Mat4::from_translation(at) * Mat4::from_scale(Vec3::splat(0.3)));
        Object::new(&format!("cube {i}"), cube, 0)
    });
    let centre = Vec3::new(columns as f32 / 2.0, rows as f32 / 2.0, 0.0);
    let mut light = Light::point(centre + Vec3::Z * 8.0, Rgb::ONE, Attenuation::NONE);
    light.shadow.enabled = true;
    Scene {
        image: ImageSettings { width: 320, height: 240, background: Rgb::ZERO },
        camera: Camera { eye: centre + Vec3::Z * 60.0, target: centre, ..Camera::default() },
        illumination: Illumination {
            i_a: Rgb::splat(0.1),
            lights: vec![light],
            form: Default::default(),
        },
        materials: vec![Material::default()],
        objects: objects.collect(),
        ..Scene::default()
    }
}
