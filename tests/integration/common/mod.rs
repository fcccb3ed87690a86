//! Helpers shared by the integration tests: formulas evaluated independently of the
//! renderer, for checking it at sample pixels.

use glam::Vec3;
use illum::scene::Scene;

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
    let request = illum::shade::Request { maps: Some(maps), path, stats: false };
    illum::shade::render(scene, &request).expect("a valid scene")
}

/// The ray tracer's image of `scene` with its own `[trace]` settings.
pub fn traced(scene: &Scene) -> Vec<illum::lighting::Rgb> {
    illum::trace::render(scene, false).expect("a valid scene")
}
