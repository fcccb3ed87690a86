//! The benchmark scenes, built in code so they need no file.

use crate::lighting::spot::{LightFrame, WarnSpot};
use crate::lighting::{
    attenuation::Attenuation, Illumination, Light, Material, Rgb, ShadowSettings,
};
use crate::mesh::primitives::{plane, uv_sphere};
use crate::scene::{self, Camera, ImageSettings, Object, RenderSettings, Scene, SceneError};
use glam::{Mat4, Vec3};
use std::path::Path;

/// A UV sphere of radius 1 seen from distance 2.955 with a 45° field of view, so that at
/// 1920×1080 its disc covers about a third of the frame; an attenuated point light and a
/// Warn spotlight.
pub fn sphere_scene(segments: u32, rings: u32, width: u32, height: u32) -> Scene {
    let mut mesh = uv_sphere(segments, rings);
    mesh.refresh_polygons();
    let material = Material { n_s: 40.0, ..Material::default() };
    let spot_axis = Vec3::new(-1.0, -1.0, -1.0).normalize();
    let warn = WarnSpot {
        frame: LightFrame::new(spot_axis),
        exponent: 8.0,
        cos_cone: Some(0.94),
        flaps: None,
    };
    let lights = vec![
        Light::point(
            Vec3::new(3.0, 3.0, 4.0),
            Rgb::new(1.0, 0.95, 0.9),
            Attenuation { a0: 1.0, a1: 0.02, a2: 0.01, clamp: true },
        ),
        Light::spot(
            Vec3::new(2.0, 2.0, 2.0),
            Rgb::new(0.4, 0.5, 0.9),
            Attenuation { a0: 1.0, a1: 0.0, a2: 0.02, clamp: true },
            warn,
        ),
    ];
    Scene {
        image: ImageSettings { width, height, background: Rgb::ZERO },
        camera: Camera { eye: Vec3::new(0.0, 0.0, 2.955), ..Camera::default() },
        render: RenderSettings { fast_phong_max_angle: 30.0, ..RenderSettings::default() },
        illumination: Illumination { i_a: Rgb::splat(0.15), lights, form: Default::default() },
        materials: vec![material],
        objects: vec![Object::new("sphere", mesh, 0)],
        ..Scene::default()
    }
}

/// The Cornell box (McGuire's `CornellBox-Original`, shipped in `models/`) lit by a point
/// light just below its ceiling lamp, with shadows, at the given size.
pub fn cornell_scene(width: u32, height: u32) -> Result<Scene, SceneError> {
    let text = format!(
        "[image]\nwidth = {width}\nheight = {height}\n\
         [camera]\neye = [0, 1, 3.9]\ntarget = [0, 1, 0]\nfov_y = 40\n\
         [ambient]\nintensity = 0.1\n\
         [[lights]]\ntype = \"point\"\nposition = [0, 1.85, 0]\nintensity = 1.0\nshadows = true\n\
         [[objects]]\nmesh = \"models/cornell-box/CornellBox-Original.obj\"\n"
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let origin = if Path::new("models/cornell-box").is_dir() { Path::new(".") } else { root };
    scene::parse(&text, &origin.join("bench-cornell.toml"), scene::Format::Toml)
}

/// `scene` with a floor — the square `[−4, 4]²` at `y = −1`, under the benchmark sphere
/// of radius 1 at the origin — and shadows on every light (default settings).
pub fn with_floor(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    let mut mesh = plane(1);
    mesh.transform(
        Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)) * Mat4::from_scale(Vec3::splat(4.0)),
    );
    s.materials.push(Material::default());
    s.objects.push(Object::new("floor", mesh, s.materials.len() - 1));
    for light in &mut s.illumination.lights {
        light.shadow = ShadowSettings::on();
    }
    s
}
