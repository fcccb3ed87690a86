//! Adaptive depth control (`[trace] adc_bailout`): the ray tree cut where its branches no
//! longer show. At the default 1/255 the gallery's glass scenes keep every intensity
//! within 1/255 of the full tree's, and two glass spheres at the largest `max_depth`
//! finish in bounded work.

use illum::lighting::Rgb;
use illum::scene::{load, parse, Format, Scene};
use illum::trace;
use std::path::Path;

/// The linear intensities and the number of reflected and transmitted rays.
fn traced(scene: &Scene) -> (Vec<Rgb>, u64) {
    let (pixels, counts) = trace::render_counted(scene, false).unwrap();
    (pixels, counts.secondary)
}

/// A gallery scene at `width × height`.
fn gallery(name: &str, width: u32, height: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{name}.toml"));
    let mut scene = load(&path).unwrap();
    (scene.image.width, scene.image.height) = (width, height);
    scene
}

/// Two glass spheres (Fresnel, η = 1.5) one behind the other before a lit wall.
fn two_glass_spheres(max_depth: u32, adc_bailout: f32) -> Scene {
    let text = format!(
        r#"
[image]
width = 64
height = 48
[camera]
eye = [0, 0, 5]
target = [0, 0, 0]
fov_y = 40
[trace]
max_depth = {max_depth}
adc_bailout = {adc_bailout}
[[lights]]
type = "point"
position = [2, 3, 6]
intensity = 1
[materials.glass]
kd = 0.02
ks = 0.2
kt = 0.95
eta = 1.5
kr = 1.0
fresnel = true
[materials.wall]
kd = 0.8
[[objects]]
name = "front"
primitive = "sphere"
material = "glass"
translate = [0, 0, 1]
[[objects]]
name = "back"
primitive = "sphere"
material = "glass"
scale = 0.8
translate = [0.3, 0, -1]
[[objects]]
name = "wall"
primitive = "plane"
material = "wall"
rotate = [90, 0, 0]
scale = 8
translate = [0, 0, -3]
"#
    );
    parse(&text, Path::new("two-glass-spheres.toml"), Format::Toml).unwrap()
}

/// The largest difference of a channel between two images.
fn max_difference(a: &[Rgb], b: &[Rgb]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (*x - *y).abs().max_element()).fold(0.0, f32::max)
}

/// The cut's effect on `scene`: the largest change of an intensity, after checking that
/// rays were cut.
fn cut_error(name: &str, mut scene: Scene) -> f32 {
    scene.trace.adc_bailout = 0.0;
    let (full, full_rays) = traced(&scene);
    scene.trace.adc_bailout = 1.0 / 255.0;
    let (cut, cut_rays) = traced(&scene);
    let d = max_difference(&full, &cut);
    eprintln!("{name}: {cut_rays} secondary rays against {full_rays}; max difference {d}");
    assert!(cut_rays < full_rays, "{name}: nothing was cut ({cut_rays} rays)");
    d
}

#[test]
fn at_the_default_bailout_the_gallery_images_move_by_less_than_a_level() {
    // Linear intensities, the full tree (adc_bailout = 0) against the cut one. Measured:
    // at most 0.0006 (glass sphere) and 0.0003 (Cornell box, whose k_s = 4 highlights the
    // bound B allows for), with 45% and 39% fewer secondary rays.
    for (name, scene) in [
        ("glass sphere", gallery("glass-sphere", 96, 72)),
        ("Cornell box", gallery("cornell", 72, 72)),
    ] {
        let d = cut_error(name, scene);
        assert!(d <= 1.0 / 255.0, "{name}: an intensity moved by {d}");
    }
}

#[test]
fn through_two_glass_spheres_the_cut_branches_add_up_to_little_more() {
    // Each interface sends a Fresnel reflection (F ≈ 0.04) whose own reflection is cut
    // (0.04² < 1/255): a pixel loses many such branches, each under 1/255 of what it
    // would see, and their sum is a little more (measured: 0.0052, 1.3/255, with 80%
    // fewer rays at depth 12). The bound below guards that sum.
    let d = cut_error("two glass spheres", two_glass_spheres(12, 0.0));
    assert!(d <= 2.0 / 255.0, "an intensity moved by {d}");
}

#[test]
fn two_glass_spheres_at_the_largest_depth_take_bounded_work() {
    // The full tree doubles at every interface: 2^64 paths; the cut one grows with the
    // depth, not exponentially (here under 100 secondary rays a pixel).
    let scene = two_glass_spheres(64, 1.0 / 255.0);
    let (_, rays) = traced(&scene);
    let pixels = (scene.image.width * scene.image.height) as u64;
    assert!(rays < 100 * pixels, "{rays} secondary rays for {pixels} pixels");
    // And at depth 12 without the cut the same scene costs many times more.
    let (_, full) = traced(&two_glass_spheres(12, 0.0));
    assert!(full > 4 * rays, "{full} rays at depth 12 uncut against {rays} cut at 64");
}

#[test]
fn the_bailout_is_a_scene_key_checked_against_its_range() {
    for (value, ok) in [("0", true), ("1", true), ("0.5", true), ("-0.1", false), ("2", false)] {
        let text = format!("[trace]\nadc_bailout = {value}\n");
        let result = parse(&text, Path::new("x.toml"), Format::Toml);
        assert_eq!(result.is_ok(), ok, "adc_bailout = {value}: {result:?}");
        if let Err(e) = result {
            assert!(e.to_string().contains("adc_bailout"), "{e}");
        }
    }
}
