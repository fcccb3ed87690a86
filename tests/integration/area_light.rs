//! Area lights (`type = "area"`) against their closed forms: the irradiance on the axis
//! of a disc, `E = π L r²/(h² + r²)`, and at a point on the normal through a rectangle's
//! centre (four corner form factors), through the model as every renderer evaluates it
//! (`Surface::eval`, `k_d = 1`, nothing else), with the samples at their cells' centres
//! (the rasterizer's) and jittered (the ray tracer's); the far-away limit of a point
//! light of intensity `I = L A cos θ_l`; the penumbra on a floor, 10%–90% wide, in both
//! renderers against each other and against the geometry; and the keys' errors.

use glam::Vec3;
use illum::lighting::area::{AreaLight, Shape};
use illum::lighting::spot::LightFrame;
use illum::lighting::{Illumination, Light, Material, Rgb, ShadowSettings};
use illum::scene::{parse, Format, Scene};
use std::f32::consts::PI;
use std::path::Path;

/// An area light at the origin facing `normal`, of power `Φ = 1`.
fn area(shape: Shape, normal: Vec3, samples: u32) -> AreaLight {
    let frame = LightFrame::new(normal);
    AreaLight { centre: Vec3::ZERO, frame, shape, power: Rgb::ONE, samples }
}

/// `Σ_k I_k f(d_k) cos θ_lk (N·L_k)` at `p` with normal `n`: the model with `k_d = 1`,
/// `k_a = k_s = 0`, i.e. the irradiance the lights give `p`.
fn irradiance(lights: Vec<Light>, p: Vec3, n: Vec3) -> f32 {
    let illumination = Illumination { lights, ..Illumination::default() };
    let m = Material { k_a: Rgb::ZERO, k_d: Rgb::ONE, k_s: Rgb::ZERO, ..Material::default() };
    illumination.eval(&m, p, n, n).x
}

/// The mean over `rounds` of [`irradiance`] with every sample jittered within its cell
/// (stratified, as the ray tracer takes them), by a fixed LCG.
fn jittered_irradiance(light: &AreaLight, p: Vec3, n: Vec3, rounds: u32) -> f32 {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let lights = light.lights(ShadowSettings::default());
    let sum: f32 = (0..rounds)
        .map(|_| irradiance(lights.iter().map(|l| l.jittered(next(), next())).collect(), p, n))
        .sum();
    sum / rounds as f32
}

/// The form factor from a point to a `x × y` rectangle (in units of the height) on the
/// normal through one of its corners, the rectangle parallel to the receiving element.
fn corner_form_factor(x: f64, y: f64) -> f64 {
    let (a, b) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / a * (y / a).atan() + y / b * (x / b).atan()) / (2.0 * std::f64::consts::PI)
}

#[test]
fn a_discs_irradiance_on_its_axis_is_the_closed_form() {
    let (r, n) = (0.5f32, 8);
    let light = area(Shape::Disc { radius: r }, Vec3::NEG_Y, n);
    let l = light.radiance().x;
    for h in [0.5f32, 1.0, 3.0] {
        let p = Vec3::new(0.0, -h, 0.0);
        let want = PI * l * r * r / (h * h + r * r);
        let centred = irradiance(light.lights(ShadowSettings::default()), p, Vec3::Y);
        let jittered = jittered_irradiance(&light, p, Vec3::Y, 400);
        let (e_c, e_j) = ((centred / want - 1.0).abs(), (jittered / want - 1.0).abs());
        eprintln!("disc h = {h}: centred off by {e_c:.5}, jittered by {e_j:.5}");
        assert!(e_c < 0.02, "h = {h}: cell centres {centred} against {want} ({e_c:.4})");
        assert!(e_j < 0.005, "h = {h}: jittered {jittered} against {want} ({e_j:.4})");
    }
}

#[test]
fn a_rectangles_irradiance_on_its_axis_is_the_closed_form() {
    let (w, hgt, n) = (1.2f32, 0.6f32, 8);
    let light = area(Shape::Rectangle { width: w, height: hgt }, Vec3::Z, n);
    let l = light.radiance().x as f64;
    for h in [0.4f32, 1.0, 4.0] {
        let p = Vec3::new(0.0, 0.0, h);
        // Four corners' rectangles of half-sides (w/2, hgt/2): E = π L · 4 F.
        let f = corner_form_factor((w / 2.0 / h) as f64, (hgt / 2.0 / h) as f64);
        let want = (std::f64::consts::PI * l * 4.0 * f) as f32;
        let centred = irradiance(light.lights(ShadowSettings::default()), p, Vec3::NEG_Z);
        let jittered = jittered_irradiance(&light, p, Vec3::NEG_Z, 400);
        let (e_c, e_j) = ((centred / want - 1.0).abs(), (jittered / want - 1.0).abs());
        eprintln!("rectangle h = {h}: centred off by {e_c:.5}, jittered by {e_j:.5}");
        assert!(e_c < 0.02, "h = {h}: cell centres {centred} against {want} ({e_c:.4})");
        assert!(e_j < 0.005, "h = {h}: jittered {jittered} against {want} ({e_j:.4})");
    }
}

#[test]
fn far_away_an_area_light_is_a_point_light_of_intensity_l_a_cos_theta() {
    let light = area(Shape::Rectangle { width: 0.02, height: 0.01 }, Vec3::new(0.3, -1.0, 0.2), 2);
    let i = light.radiance().x * light.shape.area(); // I = L A along the normal
    for p in [Vec3::new(0.5, -3.0, 1.0), Vec3::new(-2.0, -1.0, 0.5), Vec3::new(0.0, -8.0, 0.0)] {
        let n = Vec3::new(0.1, 1.0, -0.2).normalize();
        let (to_light, d) = ((-p).normalize(), p.length());
        let cos_l = (-to_light).dot(light.frame.z);
        let want = i * cos_l * n.dot(to_light) / (d * d);
        let got = irradiance(light.lights(ShadowSettings::default()), p, n);
        eprintln!("far: at {p}: off by {:.2e}", (got / want - 1.0).abs());
        assert!((got / want - 1.0).abs() < 1e-3, "at {p}: {got} against {want}");
    }
    // And nothing behind it.
    assert_eq!(irradiance(light.lights(ShadowSettings::default()), Vec3::Y, Vec3::NEG_Y), 0.0);
}

/// A floor lit by a `w`-wide square light at height `H`, an opaque board at height `h`
/// covering `x < 0`, seen straight down from below the board: the penumbra on the floor
/// spans `x ∈ [−P/2, P/2]`, `P = w h/(H − h)`.
const PENUMBRA_SCENE: &str = r#"
[image]
width = 160
height = 40
background = 0
[camera]
eye = [0, 0.5, 0]
target = [0, 0, 0]
up = [0, 0, -1]
fov_y = 30
[render]
shading = "phong"
[ambient]
intensity = 0
[[lights]]
type = "area"
position = [0, 3, 0]
direction = [0, -1, 0]
size = [1, 1]
intensity = 20
samples = 8
shadows = true
shadow_map_size = 512
pcf = 1
[trace]
samples = 1
[materials.floor]
kd = 1
ks = 0
[[objects]]
name = "board"
primitive = "cube"
scale = [2, 0.01, 2]
translate = [-2, 1, 0]
[[objects]]
name = "floor"
primitive = "plane"
scale = 4
material = "floor"
"#;

/// The 10%–90% width, in pixels, of the rise of a profile from its minimum to its
/// maximum (crossings by linear interpolation).
fn rise_width(profile: &[f32]) -> f32 {
    let (lo, hi) = profile.iter().fold((f32::MAX, f32::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let crossing = |level: f32| {
        let t = lo + level * (hi - lo);
        let k = profile.iter().position(|&v| v >= t).expect("the profile rises");
        let (a, b) = (profile[k - 1], profile[k]);
        (k - 1) as f32 + (t - a) / (b - a)
    };
    crossing(0.9) - crossing(0.1)
}

/// The mean of each column over the image's rows.
fn column_profile(pixels: &[Rgb], width: usize) -> Vec<f32> {
    let rows = pixels.len() / width;
    let column = |c: usize| (0..rows).map(|r| pixels[r * width + c].x).sum::<f32>() / rows as f32;
    (0..width).map(column).collect()
}

#[test]
fn both_renderers_give_the_penumbra_of_the_geometry() {
    let scene: Scene = parse(PENUMBRA_SCENE, Path::new("penumbra.toml"), Format::Toml).unwrap();
    let width = scene.image.width as usize;
    let raster = column_profile(&crate::common::frame(&scene).pixels(), width);
    let traced = column_profile(&crate::common::traced(&scene), width);
    // The floor's half-width seen from 0.5 above it, in world units per pixel.
    let aspect = scene.image.width as f32 / scene.image.height as f32;
    let world_per_pixel = 2.0 * 0.5 * (15f32.to_radians().tan()) * aspect / width as f32;
    let (w, big_h, h) = (1.0, 3.0, 1.0);
    let penumbra = w * h / (big_h - h) / world_per_pixel;
    let (r, t) = (rise_width(&raster), rise_width(&traced));
    // The visible part of the light grows linearly across the penumbra, so 10%–90% is
    // about 0.8 of it; measured: raster {r}, traced {t}, geometry 0.8 P = {0.8 P}.
    let expected = 0.8 * penumbra;
    eprintln!("penumbra 10-90%: raster {r:.1} px, traced {t:.1} px, 0.8 P = {expected:.1} px");
    assert!((r / t - 1.0).abs() < 0.1, "raster {r:.1} px against traced {t:.1} px");
    for (what, got) in [("raster", r), ("traced", t)] {
        assert!((got / expected - 1.0).abs() < 0.15, "{what}: {got:.1} px, 0.8 P = {expected:.1}");
    }
}

#[test]
fn bad_area_light_keys_are_errors_naming_the_key() {
    let base = "[[lights]]\ntype = \"area\"\nposition = [0, 3, 0]\n";
    let cases = [
        ("direction = [0, -1, 0]\nsize = [0, 1]\n", "lights[0].size"),
        ("direction = [0, -1, 0]\nsize = [1, -2]\n", "lights[0].size"),
        ("direction = [0, 0, 0]\nsize = [1, 1]\n", "lights[0].direction"),
        ("size = [1, 1]\n", "lights[0].direction"),
        ("direction = [0, -1, 0]\n", "lights[0].size"),
        ("direction = [0, -1, 0]\nradius = 0\n", "lights[0].radius"),
        ("direction = [0, -1, 0]\nsize = [1, 1]\nradius = 1\n", "lights[0].radius"),
        ("direction = [0, -1, 0]\nsize = [1, 1]\nsamples = 0\n", "lights[0].samples"),
        ("direction = [0, -1, 0]\nsize = [1, 1]\nsamples = 9\n", "lights[0].samples"),
        (
            "direction = [0, -1, 0]\nsize = [1, 1]\nattenuation = [1, 0, 0]\n",
            "lights[0].attenuation",
        ),
        ("direction = [0, -1, 0]\nsize = [1, 1]\nexponent = 2\n", "lights[0].exponent"),
    ];
    for (keys, named) in cases {
        let text = format!("{base}{keys}");
        let e = parse(&text, Path::new("t.toml"), Format::Toml).expect_err(&text);
        assert_eq!(e.key.as_deref(), Some(named), "{text}: {e}");
    }
    let point = "[[lights]]\ntype = \"point\"\nposition = [0, 3, 0]\nsamples = 4\n";
    let e = parse(point, Path::new("t.toml"), Format::Toml).expect_err("samples on a point");
    assert_eq!(e.key.as_deref(), Some("lights[0].samples"), "{e}");
}

#[test]
fn an_area_light_is_its_samples_and_the_cli_refuses_a_bad_one_with_exit_2() {
    let text = "[[lights]]\ntype = \"area\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\n\
                radius = 0.5\nsamples = 3\nintensity = 9\nshadows = true\n";
    let scene = parse(text, Path::new("t.toml"), Format::Toml).unwrap();
    let lights = &scene.illumination.lights;
    assert_eq!(lights.len(), 9);
    let total: f32 = lights.iter().map(|l| l.intensity.x).sum();
    assert!((total - 9.0 / PI).abs() < 1e-5, "Σ I_k = Φ/π, got {total}");
    assert!(lights.iter().all(|l| l.shadow.enabled && l.shadow.map_size == 256));
    let dir = std::env::temp_dir().join(format!("illum-area-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, text.replace("samples = 3", "samples = 0")).unwrap();
    let out = dir.join("out.png");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["render", file.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("bad.toml:6: lights[0].samples"), "{stderr}");
    assert!(!out.exists(), "no output on bad input");
    std::fs::remove_dir_all(&dir).ok();
}
