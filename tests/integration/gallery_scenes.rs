//! The gallery's scenes (`scenes/*.toml`, rendered by `scripts/gallery.sh`): each loads,
//! names the renderer it is shown with, and renders at a small size to an image that
//! shows the scene's objects rather than a blank background. A few checks go further,
//! where the scene exists to show a difference: the same transparent scene agrees in both
//! renderers away from the glass, and Gouraud and Phong differ on the coarse cylinder.

use crate::common;
use illum::lighting::Rgb;
use illum::scene::{self, Renderer, Scene};
use std::path::PathBuf;

/// One 8-bit output level.
const ONE_LEVEL: f32 = 1.0 / 255.0;

/// `scenes/NAME.toml`, loaded at the same aspect ratio within 64 × 48 pixels.
fn small(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name);
    let mut scene = scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let (w, h) = (scene.image.width as f32, scene.image.height as f32);
    let scale = (64.0 / w).min(48.0 / h);
    scene.image.width = (w * scale).round() as u32;
    scene.image.height = (h * scale).round() as u32;
    scene
}

/// The scene drawn by `renderer`; the tracer with one sample per pixel and few frosted
/// directions: the images only have to be right, not smooth.
fn draw(scene: &Scene, renderer: Renderer) -> Vec<Rgb> {
    match renderer {
        Renderer::Raster => common::frame(scene).pixels(),
        Renderer::Raytrace => {
            let mut fast = scene.clone();
            fast.trace.samples = 1;
            fast.trace.frosted_samples = scene.trace.frosted_samples.min(4);
            common::traced(&fast)
        }
    }
}

/// The scene drawn by the renderer it names, after checking that it names `expected`.
fn draw_named(name: &str, expected: Renderer) -> (Scene, Vec<Rgb>) {
    let scene = small(name);
    assert_eq!(scene.render.renderer, expected, "{name}: [render] renderer");
    let pixels = draw(&scene, expected);
    assert_eq!(pixels.len(), (scene.image.width * scene.image.height) as usize);
    (scene, pixels)
}

/// Fails unless most pixels show a surface (not the background), every value is finite
/// and non-negative, and the image has real contrast.
fn assert_not_blank(name: &str, scene: &Scene, pixels: &[Rgb], min_covered: f32) {
    let background = scene.image.background;
    assert!(
        pixels.iter().all(|p| p.is_finite() && p.min_element() >= 0.0),
        "{name}: a NaN, infinite or negative intensity"
    );
    let covered = pixels.iter().filter(|p| p.distance(background) > 2.0 * ONE_LEVEL).count();
    let fraction = covered as f32 / pixels.len() as f32;
    assert!(fraction >= min_covered, "{name}: only {fraction:.2} of the pixels show a surface");
    let luma = |p: &Rgb| p.dot(Rgb::new(0.2126, 0.7152, 0.0722)).min(1.0);
    let (lo, hi) =
        pixels.iter().map(luma).fold((1.0f32, 0.0f32), |(lo, hi), l| (lo.min(l), hi.max(l)));
    assert!(hi - lo > 0.3, "{name}: luminance only spans {lo:.3}..{hi:.3}");
}

#[test]
fn glass_sphere_traces() {
    let (scene, pixels) = draw_named("glass-sphere.toml", Renderer::Raytrace);
    assert_not_blank("glass-sphere", &scene, &pixels, 0.95);
}

#[test]
fn cornell_box_traces() {
    let (scene, pixels) = draw_named("cornell.toml", Renderer::Raytrace);
    assert_not_blank("cornell", &scene, &pixels, 0.9);
}

#[test]
fn frosted_panes_trace() {
    let (scene, pixels) = draw_named("frosted.toml", Renderer::Raytrace);
    assert_not_blank("frosted", &scene, &pixels, 0.95);
}

#[test]
fn glass_pair_renders_alike_in_both_renderers_away_from_the_glass() {
    let (scene, traced) = draw_named("glass-pair.toml", Renderer::Raytrace);
    assert_not_blank("glass-pair traced", &scene, &traced, 0.95);
    let rastered = draw(&scene, Renderer::Raster);
    assert_not_blank("glass-pair rastered", &scene, &rastered, 0.95);
    // The top corners see the striped wall directly: the same local model in both.
    let w = scene.image.width as usize;
    for (x, y) in [(1, 1), (w - 2, 1)] {
        let (t, r) = (traced[y * w + x], rastered[y * w + x]);
        assert!(t.distance(r) < 0.02, "pixel ({x}, {y}): traced {t}, rastered {r}");
    }
    // Through the glass they differ: the ray tracer bends the rays.
    let differ = traced.iter().zip(&rastered).filter(|(t, r)| t.distance(**r) > 0.05).count();
    assert!(differ > traced.len() / 20, "only {differ} pixels differ between the renderers");
}

#[test]
fn mach_bands_gouraud_and_phong_differ_on_the_coarse_cylinder() {
    let (mut scene, gouraud) = draw_named("mach-bands.toml", Renderer::Raster);
    assert_not_blank("mach-bands gouraud", &scene, &gouraud, 0.3);
    scene.render.shading = illum::scene::Shading::Phong;
    scene.objects.iter_mut().for_each(|o| o.shading = None);
    let phong = draw(&scene, Renderer::Raster);
    assert_not_blank("mach-bands phong", &scene, &phong, 0.3);
    let differ = gouraud.iter().zip(&phong).filter(|(g, p)| g.distance(**p) > ONE_LEVEL).count();
    let n = gouraud.len();
    assert!(differ > n / 10, "Gouraud and Phong differ on only {differ} of {n} pixels");
}
