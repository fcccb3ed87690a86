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

/// `scenes/attenuation.toml` shows the lecture's `min(1, ·)`: its left light's unclamped
/// `1/(a0 + a1 d + a2 d²)` exceeds 1 on the floor below it and on the nearest sphere, so
/// `attenuation_clamp = false` brightens exactly the pixels whose surface point lies
/// within `d*` of that light (where `a0 + a1 d* + a2 d*² = 1`), facing it, and no others.
/// Pixels are classified from the analytic spheres and floor (not the tessellated ones),
/// with a margin of 15% of `d*` and of the sphere radius for the tessellation and
/// Gouraud's interpolation; pixels inside the margins are not judged.
#[test]
fn attenuation_scene_clamp_acts_on_the_surfaces_near_the_left_light() {
    use glam::Vec3;
    use illum::lighting::Source;
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/attenuation.toml");
    let mut clamped = scene::load(&path).unwrap();
    (clamped.image.width, clamped.image.height) = (240, 100);
    let Source::Point { position: light, attenuation: a } = clamped.illumination.lights[0].source
    else {
        panic!("the left light is a point light");
    };
    assert!(a.clamp, "the shipped scene clamps");
    let d_star = (-a.a1 + (a.a1 * a.a1 + 4.0 * a.a2 * (1.0 - a.a0)).sqrt()) / (2.0 * a.a2);
    let spheres: Vec<Vec3> = (-2..=2).map(|k| Vec3::new(2.0 * k as f32, 0.4, 0.0)).collect();
    let r = 0.4;

    let mut unclamped = clamped.clone();
    if let Source::Point { attenuation, .. } = &mut unclamped.illumination.lights[0].source {
        attenuation.clamp = false;
    }
    let (on, off) = (draw(&clamped, Renderer::Raster), draw(&unclamped, Renderer::Raster));
    let w = clamped.image.width;
    let (mut brighter, mut same) = (0, 0);
    for (k, (c, u)) in on.iter().zip(&off).enumerate() {
        let (col, row) = (k as u32 % w, k as u32 / w);
        assert!((*u - *c).min_element() >= -1e-6, "({col}, {row}): unclamped {u} < {c}");
        let (o, dir) = common::ray(&clamped, col, row);
        // The analytic surface under the pixel, unless it is near a sphere's outline.
        let mut hit: Option<(Vec3, Vec3)> = None; // (point, normal)
        let mut ambiguous = false;
        for &c in &spheres {
            let t = (c - o).dot(dir);
            let miss = (o + dir * t).distance(c);
            if (miss - r).abs() < 0.15 * r {
                ambiguous = true;
            } else if miss < r {
                let t = t - (r * r - miss * miss).sqrt();
                if hit.is_none_or(|(p, _)| t < (p - o).length()) {
                    hit = Some((o + dir * t, (o + dir * t - c) / r));
                }
            }
        }
        if hit.is_none() && dir.y < 0.0 {
            hit = Some((o - dir * (o.y / dir.y), Vec3::Y));
        }
        let Some((p, n)) = hit.filter(|_| !ambiguous) else { continue };
        let d = p.distance(light);
        let faces = n.dot((light - p) / d) > 0.2;
        let changed = (*u - *c).max_element() > 1e-3;
        if d < 0.85 * d_star && faces {
            assert!(changed, "({col}, {row}) at d = {d:.3} < d* = {d_star:.3}: {c} = {u}");
            brighter += 1;
        } else if d > 1.15 * d_star {
            assert!(!changed, "({col}, {row}) at d = {d:.3} > d* = {d_star:.3}: {c} ≠ {u}");
            same += 1;
        }
    }
    assert!(brighter > 200 && same > 10_000, "{brighter} brighter, {same} unchanged pixels");
    // The numbers in the scene's comment: the unclamped f(d) is 2.0 on the nearest
    // sphere's near side and 1.64 on the floor straight below the light.
    let f = |d: f32| 1.0 / (a.a0 + a.a1 * d + a.a2 * d * d);
    assert!((f(light.distance(spheres[0]) - r) - 2.0).abs() < 0.02, "nearest sphere");
    assert!((f(light.y) - 1.64).abs() < 0.005, "floor below the light");
    assert!((d_star - 3f32.sqrt()).abs() < 1e-4, "d* = {d_star}");
}

#[test]
fn area_light_scene_renders_alike_in_both_renderers() {
    let (scene, rastered) = draw_named("area-light.toml", Renderer::Raster);
    assert_not_blank("area-light rastered", &scene, &rastered, 0.6);
    let traced = draw(&scene, Renderer::Raytrace);
    assert_not_blank("area-light traced", &scene, &traced, 0.6);
    // The same lights and model: the mean difference is the tracer's noise and the
    // rasterizer's steps in the penumbra (measured 0.005 at 64 × 48).
    let mean = traced.iter().zip(&rastered).map(|(t, r)| t.distance(*r)).sum::<f32>()
        / traced.len() as f32;
    eprintln!("area-light: mean difference {mean:.4}");
    assert!(mean < 0.02, "area-light: mean difference {mean:.4} between the renderers");
}
