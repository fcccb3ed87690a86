//! The pixel inspector ([`illum::shade::inspect`]) against the rendered frame: its sum is
//! the pixel's value under Phong shading, and its terms add up to its sum.

use illum::lighting::Rgb;
use illum::scene::{self, Scene, Shading};
use illum::shade::inspect::Inspector;
use illum::shadow::ShadowMaps;

/// The default scene, smaller, under `method`.
fn scene(method: Shading) -> Scene {
    let mut scene = scene::default_scene().with_shading(method);
    (scene.image.width, scene.image.height) = (200, 150);
    scene
}

/// Whether the inspector sees the same object at a pixel and its eight neighbours (away
/// from silhouettes, where the frame's pixel and the ray may meet different surfaces).
fn interior(inspector: &Inspector, col: u32, row: u32) -> Option<usize> {
    let object = inspector.probe(col, row).ok()??.object;
    for (dx, dy) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
        let (c, r) = ((col as i32 + dx) as u32, (row as i32 + dy) as u32);
        if inspector.probe(c, r).ok()??.object != object {
            return None;
        }
    }
    Some(object)
}

#[test]
fn inspector_sum_is_the_phong_pixel_within_1_255() {
    // Most of the image is covered: the check is not vacuous.
    let checked = sum_is_the_pixel(scene(Shading::Phong));
    assert!(checked > 500, "only {checked} pixels checked");
}

/// With `interpolation = "screen"` the inspector weighs the vertex normals as the
/// rasterizer's screen-space plane does. On a coarse sphere seen from close by, the two
/// weightings differ by far more than the tolerance, so the check is not vacuous.
#[test]
fn inspector_sum_is_the_screen_space_phong_pixel_within_1_255() {
    let text = "[image]\nwidth = 200\nheight = 150\n[camera]\neye = [0.4, 0.5, 1.9]\n\
        fov_y = 60\n[render]\ninterpolation = \"screen\"\n[[lights]]\ntype = \"point\"\n\
        position = [2, 3, 4]\n[materials.m]\nks = 0.5\nns = 20\n[[objects]]\n\
        primitive = \"sphere\"\nsegments = 8\nrings = 5\nmaterial = \"m\"\n";
    let scene = scene::parse(text, std::path::Path::new("x.toml"), scene::Format::Toml).unwrap();
    let checked = sum_is_the_pixel(scene.clone());
    assert!(checked > 300, "only {checked} pixels checked");
    let mut persp = scene.clone();
    persp.render.interpolation = scene::Interpolation::Perspective;
    let (a, b) = (crate::common::frame(&scene), crate::common::frame(&persp));
    let diff = a.pixels().into_iter().zip(b.pixels()).map(|(a, b)| (a - b).abs().max_element());
    assert!(diff.fold(0.0, f32::max) > 4.0 / 255.0);
}

/// Checks the inspector's sum against the frame's pixel on a grid of interior pixels;
/// returns how many were checked.
fn sum_is_the_pixel(scene: Scene) -> usize {
    let maps = ShadowMaps::build(&scene);
    let frame = crate::common::frame_with(&scene, &maps, Default::default());
    let inspector = Inspector::new(&scene, &maps).unwrap();
    let (mut checked, mut worst) = (0, 0.0f32);
    for row in (3..147).step_by(6) {
        for col in (3..197).step_by(6) {
            if interior(&inspector, col, row).is_none() {
                continue;
            }
            let probe = inspector.probe(col, row).unwrap().unwrap();
            let error = (probe.sum - frame.at(col, row)).abs().max_element();
            assert!(
                error <= 1.0 / 255.0,
                "pixel ({col}, {row}): inspector {} against the frame's {} (error {error})",
                probe.sum,
                frame.at(col, row)
            );
            (checked, worst) = (checked + 1, worst.max(error));
        }
    }
    eprintln!("{checked} pixels, largest error {worst} ({} / 255)", worst * 255.0);
    checked
}

/// A mirror's sum holds its `W_R E(R)`, from maps the inspector renders as the frame does.
#[test]
fn inspector_sum_is_the_phong_pixel_on_a_mirror() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mirror.toml");
    let mut scene = scene::load(&root).unwrap();
    (scene.image.width, scene.image.height) = (200, 150);
    let checked = sum_is_the_pixel(scene.clone());
    assert!(checked > 500, "only {checked} pixels checked");
    let maps = ShadowMaps::build(&scene);
    let inspector = Inspector::new(&scene, &maps).unwrap();
    let centre = inspector.probe(100, 62).unwrap().unwrap();
    assert_eq!(scene.objects[centre.object].name, "mirror sphere");
    assert!(centre.mirror.max_element() > 0.1, "{}", centre.mirror);
}

#[test]
fn inspector_terms_add_up_to_its_sum() {
    let scene = scene(Shading::Phong);
    let maps = ShadowMaps::build(&scene);
    let inspector = Inspector::new(&scene, &maps).unwrap();
    let (mut lit, mut shadowed, mut spot_cut) = (0, 0, 0);
    for row in (0..150).step_by(10) {
        for col in (0..200).step_by(10) {
            let Some(p) = inspector.probe(col, row).unwrap() else { continue };
            let mut total = p.ambient + p.mirror;
            for l in &p.lights {
                assert!((l.diffuse + l.specular - l.term).abs().max_element() < 1e-5);
                total += l.term;
                lit += usize::from(l.term != Rgb::ZERO);
                shadowed += usize::from(l.visibility < 1.0 && l.n_dot_l > 0.0);
                spot_cut += usize::from(l.spot.is_some_and(|s| !s.in_cone));
            }
            assert!((total - p.sum).abs().max_element() < 1e-5, "({col}, {row})");
        }
    }
    // The default scene shows lit points, shadowed points and the spot's cone edge.
    assert!(lit > 100 && shadowed > 5 && spot_cut > 5, "{lit} {shadowed} {spot_cut}");
}

#[test]
fn inspector_factors_are_the_lecture_formulas() {
    let scene = scene(Shading::Phong);
    let maps = ShadowMaps::none();
    let inspector = Inspector::new(&scene, &maps).unwrap();
    let p = inspector.probe(100, 75).unwrap().expect("the teapot is at the centre");
    let lights = &scene.illumination.lights;
    for (probe, light) in p.lights.iter().zip(lights) {
        let position = light.position().unwrap();
        let d = (position - p.p).length();
        assert!((probe.d - d).abs() < 1e-4 * d);
        assert!((probe.l - (position - p.p) / d).length() < 1e-5);
        let a = light.attenuation().unwrap();
        let f = (1.0 / (a.a0 + a.a1 * d + a.a2 * d * d)).min(1.0);
        assert!((probe.f_d - f).abs() < 1e-6, "f(d) {} against {f}", probe.f_d);
        assert!((probe.n_dot_l - p.n.dot(probe.l)).abs() < 1e-6);
        let h = (probe.l + p.v).normalize();
        assert!((probe.h - h).length() < 1e-5);
        assert!((probe.r - (2.0 * p.n.dot(probe.l) * p.n - probe.l)).length() < 1e-5);
    }
}

/// The probe's spot factor follows the light law behind the light: a spot aimed straight
/// up over a floor reports `cos^p γ = 0` there (not `0^0 = 1` for `p = 0`), does not reach
/// it, and adds nothing; the same spot aimed down reports `cos^p γ` and lights it.
#[test]
fn inspector_spot_factor_is_zero_behind_the_light_whatever_p() {
    use glam::Vec3;
    for p in [0.0f32, 1.0] {
        for (axis, lit) in [(Vec3::Y, false), (-Vec3::Y, true)] {
            let scene =
                crate::common::spot_over_floor(axis, p, (200, 150)).with_shading(Shading::Phong);
            let maps = ShadowMaps::none();
            let inspector = Inspector::new(&scene, &maps).unwrap();
            let probe = inspector.probe(100, 75).unwrap().expect("the floor is at the centre");
            let light = &probe.lights[0];
            let s = light.spot.expect("a spot");
            let what = format!("p = {p}, axis {axis}");
            assert_eq!(s.cos_gamma > 0.0, lit, "{what}: cos γ = {}", s.cos_gamma);
            let want = if lit { s.cos_gamma.powf(p) } else { 0.0 };
            assert!((s.factor - want).abs() < 1e-3, "{what}: factor {}", s.factor);
            assert_eq!(light.reaches, lit, "{what}");
            assert_eq!(light.term != Rgb::ZERO, lit, "{what}: term {}", light.term);
        }
    }
}

/// With `specular_fresnel` the probe shows `w(θ)`, `w(0)` and their ratio at `cos θ = L·H`,
/// its specular term is `k_s I_l (w(θ)/w(0)) cos^n_s φ` times the light's factors, its
/// terms add up to its sum, and the sum is the Phong pixel (within 1/255).
#[test]
fn inspector_shows_the_fresnel_weight_and_still_sums_to_the_pixel() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut scene = scene::load(&root.join("fresnel-highlight.toml")).expect("the scene");
    (scene.image.width, scene.image.height) = (320, 180);
    let maps = ShadowMaps::none();
    let frame = illum::shade::render(
        &scene,
        &illum::shade::Request { maps: Some(&maps), ..Default::default() },
    )
    .unwrap();
    let inspector = Inspector::new(&scene, &maps).unwrap();
    let (mut weighted, mut checked) = (0, 0);
    for row in (92..180).step_by(4) {
        for col in (100..220).step_by(4) {
            let Some(p) = inspector.probe(col, row).unwrap() else { continue };
            let mut total = p.ambient;
            for l in &p.lights {
                let w = l.fresnel.expect("every material of the scene has the weight");
                assert!((w.cos_theta - l.l.dot(l.h)).abs() < 1e-6);
                assert!(
                    (w.weight - w.w_theta / w.w_0).abs().max_element()
                        < 1e-5 * w.weight.max_element()
                );
                let f = if l.reaches && l.n_dot_l > 0.0 { l.f_d * l.visibility } else { 0.0 };
                let spec = l.ks_il * w.weight * (l.specular_power * f);
                assert!(
                    (l.specular - spec).abs().max_element() < 1e-5 * (1.0 + spec.max_element())
                );
                total += l.term;
                weighted += usize::from(w.weight.x > 3.0 && l.specular.x > 0.05);
            }
            assert!((total - p.sum).abs().max_element() < 1e-5, "({col}, {row})");
            if interior(&inspector, col, row).is_some() {
                let error = (p.sum - frame.at(col, row)).abs().max_element();
                assert!(error < 1.0 / 255.0, "({col}, {row}): {} vs {}", p.sum, frame.at(col, row));
                checked += 1;
            }
        }
    }
    assert!(weighted > 10 && checked > 100, "{weighted} weighted, {checked} checked");
}
