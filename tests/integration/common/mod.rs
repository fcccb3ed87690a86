//! Helpers shared by the integration tests: formulas evaluated independently of the
//! renderer, for checking it at sample pixels.

use glam::Vec3;
use illum::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory `area/test` for one test, under the target's test folder.
pub fn test_dir(area: &str, test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(area).join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `illum` binary run with `args` in `dir` (where relative paths and a default
/// output name land).
pub fn illum_in(dir: &Path, args: &[&str]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_illum"));
    command.current_dir(dir).args(args).output().expect("illum runs")
}

/// The primary ray through pixel centre `(col + ½, row + ½)`, as gluPerspective defines it.
pub fn ray(scene: &Scene, col: u32, row: u32) -> (Vec3, Vec3) {
    let c = &scene.camera;
    let (w, h) = (scene.image.width as f32, scene.image.height as f32);
    let f = (c.target - c.eye).normalize();
    let s = f.cross(c.up).normalize();
    let u = s.cross(f);
    let t = (c.fov_y.to_radians() * 0.5).tan();
    let x = ((col as f32 + 0.5) / w * 2.0 - 1.0) * t * w / h;
    let y = (1.0 - (row as f32 + 0.5) / h * 2.0) * t;
    (c.eye, (f + s * x + u * y).normalize())
}

/// The rasterizer's frame of `scene` (shadow maps built, the wide path).
pub fn frame(scene: &Scene) -> illum::raster::Frame {
    illum::shade::render(scene, &illum::shade::Request::default()).expect("a valid scene")
}

/// The rasterizer's frame of `scene` with every object shaded by `method`.
pub fn frame_as(scene: &Scene, method: illum::scene::Shading) -> illum::raster::Frame {
    frame(&scene.with_shading(method))
}

/// The rasterizer's frame of `scene` with the given shadow maps and path.
pub fn frame_with(
    scene: &Scene,
    maps: &illum::shadow::ShadowMaps,
    path: illum::shade::PixelPath,
) -> illum::raster::Frame {
    let request = illum::shade::Request { maps: Some(maps), path, ..Default::default() };
    illum::shade::render(scene, &request).expect("a valid scene")
}

/// The ray tracer's image of `scene` with its own `[trace]` settings.
pub fn traced(scene: &Scene) -> Vec<illum::lighting::Rgb> {
    illum::trace::render(scene, false).expect("a valid scene")
}

/// A spot at (0, 1, 0) aimed along `axis` with exponent `p` and neither cone nor flaps,
/// over a 6 × 6 floor at y = 0 seen from (0, 5, 2), `width × height`, `I_a` = 0.1 and the
/// floor's `k_a` = 0.2: the scene of the tests that a spot lights only what is in front
/// of it.
pub fn spot_over_floor(axis: Vec3, p: f32, (width, height): (u32, u32)) -> Scene {
    use illum::lighting::attenuation::Attenuation;
    use illum::lighting::spot::{LightFrame, WarnSpot};
    use illum::lighting::{Illumination, Light, Material, Rgb};
    use illum::scene::{Camera, ImageSettings, Object};
    let warn = WarnSpot { frame: LightFrame::new(axis), exponent: p, cos_cone: None, flaps: None };
    let spot = Light::spot(Vec3::new(0.0, 1.0, 0.0), Rgb::ONE, Attenuation::NONE, warn);
    let mut floor = illum::mesh::primitives::plane(4);
    floor.transform(glam::Mat4::from_scale(Vec3::splat(3.0)));
    Scene {
        image: ImageSettings { width, height, background: Rgb::ZERO },
        camera: Camera { eye: Vec3::new(0.0, 5.0, 2.0), target: Vec3::ZERO, ..Camera::default() },
        illumination: Illumination {
            i_a: Rgb::splat(0.1),
            form: Default::default(),
            lights: vec![spot],
        },
        materials: vec![Material { k_a: Rgb::splat(0.2), ..Material::default() }],
        objects: vec![Object::new("floor", floor, 0)],
        ..Scene::default()
    }
}

/// An `n × n` grid of unit squares in `z = 0` from the origin, two triangles each (sharing
/// the square's diagonal), counter-clockwise seen from `+z`: rays through its shared
/// edges and vertices meet edge functions that are exactly 0.
pub fn unit_grid(n: i32) -> Vec<illum::trace::triangle::Triangle> {
    use illum::trace::triangle::Triangle;
    let square = |(i, j): (i32, i32)| {
        let p = |x: i32, y: i32| Vec3::new((i + x) as f32, (j + y) as f32, 0.0);
        [Triangle::new(p(0, 0), p(1, 0), p(1, 1)), Triangle::new(p(0, 0), p(1, 1), p(0, 1))]
    };
    (0..n).flat_map(|j| (0..n).map(move |i| (i, j))).flat_map(square).collect()
}

/// Vectors with each coordinate uniform in `(−r, r)`, for property tests.
pub fn arb_vec(r: f32) -> impl proptest::strategy::Strategy<Value = Vec3> {
    use proptest::strategy::Strategy;
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}
