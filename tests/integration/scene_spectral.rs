//! Spectral colour in scene files: `[spectral]`, light and material `spectrum` keys, the
//! errors (file, line, key), [`Scene::surface`]'s dispatch, and renders by every shading
//! method and the ray tracer.

use crate::common;
use approx::assert_abs_diff_eq;
use glam::{DVec3, Vec3};
use illum::lighting::Rgb;
use illum::scene::Shading;
use illum::scene::{parse, Format, Scene, SceneError};
use illum::spectral::xyz::{linear_srgb_to_xyz, xyz_to_linear_srgb};
use illum::spectral::{self, Spectrum};
use std::path::Path;

fn toml(text: &str) -> Result<Scene, SceneError> {
    parse(text, Path::new("scenes/x.toml"), Format::Toml)
}

fn toml_error(text: &str) -> String {
    match toml(text) {
        Ok(_) => panic!("accepted a bad scene:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The same text as JSON (through `toml::Value`, as `tests/integration/scene.rs` does).
fn as_json(text: &str) -> String {
    let value: toml::Value = toml::from_str(text).unwrap();
    serde_json::to_string_pretty(&value).unwrap()
}

fn assert_close(got: Vec3, want: Vec3, tol: f32, what: &str) {
    let err = (got - want).abs().max_element();
    assert!(err <= tol, "{what}: got {got}, want {want} (error {err} > {tol})");
}

fn material(scene: &Scene, name: &str) -> usize {
    scene.materials.iter().position(|m| m.name == name).unwrap()
}

const SCENE: &str = r#"
[spectral]
samples = 81
ambient = "D65"

[ambient]
intensity = 0.2

[[lights]]
type = "directional"
direction = [0, 0, -1]
spectrum = { blackbody = 3200, scale = 0.9 }

[[lights]]
type = "point"
position = [0, 2, 3]
intensity = 0.5

[materials.paint]
ka = 0.3
kd = 0.7
ks = 0.4
ns = 40
spectrum = [[400, 0.05], [600, 0.7], [700, 0.8]]
specular_spectrum = "equal-energy"

[materials.rgb]
kd = [0.8, 0.2, 0.1]
ks = 0.5

[[objects]]
primitive = "sphere"
material = "paint"

[[objects]]
primitive = "cube"
material = "rgb"
"#;

#[test]
fn spectral_scene_parses() {
    let scene = toml(SCENE).unwrap();
    let s = scene.spectral.as_ref().expect("a spectral scene");
    let grid = &s.lights.sampling;
    assert_eq!(grid.len(), 81);
    assert_eq!((grid.wavelengths()[0], grid.d_lambda()), (380.0, 5.0));
    // Each spectrum at its luminance: `scale` for the blackbody, `intensity` × D65 for the
    // light without a spectrum, [ambient] intensity × D65 for the ambient.
    let y = |i: &Spectrum| grid.luminance(i.values());
    assert_eq!(s.lights.lights.len(), 2);
    assert_abs_diff_eq!(y(&s.lights.lights[0]), 0.9, epsilon = 1e-12);
    assert_abs_diff_eq!(y(&s.lights.lights[1]), 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(y(&s.lights.ambient), 0.2f32 as f64, epsilon = 1e-12);
    // The RGB intensities RGB materials see: M⁻¹ XYZ of each spectrum.
    let rgb_of = |i: &Spectrum| xyz_to_linear_srgb(grid.xyz(i.values())).as_vec3();
    let lights = &scene.illumination.lights;
    assert_eq!(lights[0].intensity, rgb_of(&s.lights.lights[0]));
    assert!(lights[0].intensity.x > 1.5 * lights[0].intensity.z, "3200 K is warm");
    let y_rgb = linear_srgb_to_xyz(lights[0].intensity.as_dvec3()).y;
    assert_abs_diff_eq!(y_rgb, 0.9, epsilon = 1e-6);
    assert_close(lights[1].intensity, Vec3::splat(0.5), 1e-3, "D65 light at Y = 0.5");
    assert_close(scene.illumination.i_a, Vec3::splat(0.2), 1e-3, "D65 ambient at Y = 0.2");
    // Materials, parallel to scene.materials: paint spectral, rgb not.
    let (paint, rgb) = (material(&scene, "paint"), material(&scene, "rgb"));
    assert_eq!(s.materials.len(), scene.materials.len());
    assert!(s.materials[rgb].is_none());
    let sm = s.materials[paint].as_ref().expect("paint has spectra");
    assert_eq!((sm.k_a, sm.k_d, sm.k_s), (0.3f32 as f64, 0.7f32 as f64, 0.4f32 as f64));
    let at = |nm: f64| sm.s_d.values()[((nm - 380.0) / 5.0) as usize];
    // Linear between the pairs, held beyond the ends.
    assert_eq!((at(380.0), at(400.0), at(700.0), at(780.0)), (0.05, 0.05, 0.8, 0.8));
    assert_abs_diff_eq!(at(500.0), 0.375, epsilon = 1e-12);
    assert!(sm.s_s.values().iter().all(|&v| v == 1.0));
    // The RGB stand-in: k_d times the reflectance's colour under D65 at Y = 1.
    let d65 = Spectrum::light(&spectral::SpectrumSpec::D65, grid).unwrap();
    let stand_in = xyz_to_linear_srgb(grid.xyz_of_product(&sm.s_d, &d65)) * 0.7f32 as f64;
    assert_close(scene.materials[paint].k_d, stand_in.max(DVec3::ZERO).as_vec3(), 1e-6, "k_d");
    assert_eq!(scene.materials[rgb].k_d, Vec3::new(0.8, 0.2, 0.1));
}

#[test]
fn json_gives_the_same_spectral_scene() {
    let json = as_json(SCENE);
    let from_json = parse(&json, Path::new("scenes/x.json"), Format::Json).unwrap();
    assert_eq!(from_json, toml(SCENE).unwrap());
}

#[test]
fn samples_and_ambient_defaults() {
    let scene = toml("[spectral]\n[[objects]]\nprimitive = \"cube\"\n").unwrap();
    let s = scene.spectral.unwrap();
    assert_eq!(s.lights.sampling.len(), 81);
    // No [ambient]: I_a = 0, whatever its spectrum.
    assert!(s.lights.ambient.values().iter().all(|&v| v == 0.0));
    assert_eq!(scene.illumination.i_a, Vec3::ZERO);
    // The default material an object gets is RGB.
    assert_eq!(s.materials, vec![None]);
    let scene = toml("[spectral]\nsamples = 401\n").unwrap();
    assert_eq!(scene.spectral.unwrap().lights.sampling.len(), 401);
    assert!(toml("[[objects]]\nprimitive = \"cube\"\n").unwrap().spectral.is_none());
}

#[test]
fn errors_name_file_line_and_key() {
    let cases: &[(&str, &str)] = &[
        (
            "[spectral]\nsamples = 1\n",
            "scenes/x.toml:2: spectral.samples: must be in 2..=4001, got 1",
        ),
        (
            "[spectral]\nsamples = 4002\n",
            "scenes/x.toml:2: spectral.samples: must be in 2..=4001, got 4002",
        ),
        (
            "[spectral]\nambient = \"daylight\"\n",
            "scenes/x.toml:2: spectral.ambient: unknown spectrum name `daylight`",
        ),
        (
            "[spectral]\n\n[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nspectrum = \"D66\"\n",
            "scenes/x.toml:6: lights[0].spectrum: unknown spectrum name `D66`",
        ),
        (
            "[spectral]\n[materials.m]\nspectrum = [[500, 0.5], [450, 0.6]]\n",
            "scenes/x.toml:3: materials.m.spectrum: malformed spectrum: pair 1 [450, 0.6]: \
             wavelengths must increase",
        ),
        (
            "[spectral]\n[materials.m]\nspectrum = [[500, 0.5]]\n",
            "scenes/x.toml:3: materials.m.spectrum: malformed spectrum: needs at least 2",
        ),
        (
            "[spectral]\n[materials.m]\nspectrum = [[400, -0.1], [500, 0.5]]\n",
            "scenes/x.toml:3: materials.m.spectrum: malformed spectrum: pair 0 [400, -0.1]: \
             value must not be negative",
        ),
        (
            "[spectral]\n[materials.m]\nspecular_spectrum = { blackbody = -5 }\n",
            "scenes/x.toml:3: materials.m.specular_spectrum: malformed spectrum: blackbody",
        ),
        (
            "[spectral]\n[materials.m]\n\nspectrum = { line = 589 }\n",
            "scenes/x.toml:4: materials.m.spectrum: a monochromatic line is a light's spectrum",
        ),
        (
            "[spectral]\n[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nspectrum = { line = 900 }\n",
            "scenes/x.toml:5: lights[0].spectrum: light spectrum { line = 900 } has no luminance",
        ),
        (
            "[spectral]\n[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nintensity = [1, 0.5, 0.2]\n",
            "scenes/x.toml:5: lights[0].intensity: in a spectral scene an intensity scales its \
             spectrum's luminance, so it is one number, got [1, 0.5, 0.2]; give the colour as \
             `spectrum`",
        ),
        (
            "[spectral]\n[ambient]\nintensity = [0.1, 0.2, 0.1]\n",
            "scenes/x.toml:3: ambient.intensity: in a spectral scene",
        ),
        (
            "[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nspectrum = \"D65\"\n",
            "scenes/x.toml:4: lights[0].spectrum: a spectrum needs the scene's `[spectral]` table",
        ),
        (
            "[materials.m]\nkd = 0.5\nspecular_spectrum = \"D65\"\n",
            "scenes/x.toml:3: materials.m.specular_spectrum: a spectrum needs the scene's \
             `[spectral]` table",
        ),
        (
            "[spectral]\n[materials.m]\ncolour = [1, 0, 0]\nspectrum = \"D65\"\n",
            "scenes/x.toml:3: materials.m.colour: give a surface colour as",
        ),
        (
            "[spectral]\n[materials.m]\nkd = [1, 0, 0]\nspectrum = \"D65\"\n",
            "scenes/x.toml:3: materials.m.kd: with `colour` or `specular_colour`",
        ),
        ("[spectral]\nsample = 81\n", "scenes/x.toml:2: spectral.sample: unknown key"),
    ];
    for (text, want) in cases {
        let e = toml_error(text);
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}...");
    }
}

#[test]
fn serde_shape_errors_are_located() {
    // Pairs that are not pairs, and a wrong type: serde's messages, at the value.
    let e = toml_error("[spectral]\n[materials.m]\nspectrum = [400, 0.5]\n");
    assert!(e.starts_with("scenes/x.toml:3: materials.m.spectrum"), "{e}");
    let e = toml_error("[spectral]\n[materials.m]\nspectrum = [[400, \"a\"], [500, 1]]\n");
    assert!(e.starts_with("scenes/x.toml:3: materials.m.spectrum"), "{e}");
    let e = toml_error("[spectral]\nsamples = -3\n");
    assert!(e.starts_with("scenes/x.toml:2: spectral.samples"), "{e}");
}

#[test]
fn json_errors_name_line_and_key() {
    let json = "{\n  \"spectral\": {\"samples\": 81},\n  \"lights\": [\n    {\"type\": \"point\", \
                \"position\": [0, 1, 0],\n     \"spectrum\": \"D66\"}\n  ]\n}\n";
    let e = parse(json, Path::new("scenes/x.json"), Format::Json).unwrap_err().to_string();
    let want = "scenes/x.json:5: lights[0].spectrum: unknown spectrum name `D66`";
    assert!(e.starts_with(want), "{e}");
    let json = "{\n  \"spectral\": {\n    \"samples\": 9999\n  }\n}\n";
    let e = parse(json, Path::new("scenes/x.json"), Format::Json).unwrap_err().to_string();
    assert_eq!(e, "scenes/x.json:3: spectral.samples: must be in 2..=4001, got 9999");
}

#[test]
fn scene_surface_dispatches_by_colour_form() {
    let scene = toml(SCENE).unwrap();
    let s = scene.spectral.as_ref().unwrap();
    let (paint, rgb) = (material(&scene, "paint"), material(&scene, "rgb"));
    let sm = s.materials[paint].as_ref().unwrap();
    let direct = spectral::surface(&scene.illumination, &scene.materials[paint], sm, &s.lights);
    assert_eq!(scene.surface(paint), direct);
    assert_eq!(scene.surface(rgb), Ok(scene.illumination.surface(&scene.materials[rgb])));
    // The spectral products are not the RGB stand-ins': the dispatch matters.
    let stand_in = scene.illumination.surface(&scene.materials[paint]);
    let (a, b) = (scene.surface(paint).unwrap().terms[0].kd_il, stand_in.terms[0].kd_il);
    assert!((a - b).abs().max_element() > 0.01, "spectral {a} vs stand-in {b}");
    // A scene edited after loading so that its spectra no longer match its lights is an
    // error, from the surface and from both renderers, not a silent fallback to RGB.
    let mut edited = scene.clone();
    edited.illumination.lights.pop();
    let e = edited.surface(paint).unwrap_err().to_string();
    assert!(e.contains("1 lights but 2 light spectra"), "{e}");
    let e = illum::shade::render(&edited, &Default::default()).unwrap_err().to_string();
    assert!(e.contains("1 lights but 2 light spectra"), "{e}");
    assert!(illum::trace::render(&edited, false).is_err());
    // An RGB scene is unchanged.
    let plain =
        toml("[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\n[materials.m]\n").unwrap();
    assert_eq!(plain.surface(0), Ok(plain.illumination.surface(&plain.materials[0])));
}

/// A 9 × 9 view of a plane facing the camera (normal +Z), lit head-on by a directional
/// light; the centre pixel's ray meets the plane at the origin.
fn plane_scene(light: &str, material: &str, spectral: bool) -> Scene {
    let table = if spectral { "[spectral]\n" } else { "" };
    toml(&format!(
        "{table}[image]\nwidth = 9\nheight = 9\n[camera]\neye = [0, 0, 3]\nfov_y = 40\n\
         [[lights]]\ntype = \"directional\"\ndirection = [0, 0, -1]\n{light}\n\
         [materials.m]\nns = 10\n{material}\n\
         [[objects]]\nprimitive = \"plane\"\nmaterial = \"m\"\nrotate = [90, 0, 0]\nscale = 2\n"
    ))
    .unwrap()
}

const METHODS: [Shading; 4] = [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong];

fn traced_centre(scene: &Scene) -> Rgb {
    let pixels = illum::trace::render(scene, false).unwrap();
    pixels[4 * 9 + 4]
}

#[test]
fn equal_energy_reflector_under_d65_renders_as_rgb_white() {
    // Tolerance 1e-3: RGB(D65 at Y = 1) differs from (1, 1, 1) by the CIE 5 nm D65 white
    // (0.31272, 0.32903) against sRGB's (0.3127, 0.3290): measured (1.00004, 1.00001,
    // 0.99973) by every method and the ray tracer, 2.7e-4 off in blue.
    let spectral = plane_scene(
        "spectrum = \"D65\"",
        "ka = 0\nkd = 1\nks = 0\nspectrum = \"equal-energy\"",
        true,
    );
    let rgb = plane_scene("intensity = 1", "ka = 0\nkd = 1\nks = 0", false);
    assert!(spectral.spectral.as_ref().unwrap().materials[0].is_some());
    for method in METHODS {
        let want = common::frame_as(&rgb, method).at(4, 4);
        // Within 1e-6, not exactly: Phong's wide (SIMD) path normalises by rsqrt (2⁻²²).
        assert_close(want, Vec3::ONE, 1e-6, &format!("{method:?}: k_d = 1 under a white light"));
        let got = common::frame_as(&spectral, method).at(4, 4);
        assert_close(got, want, 1e-3, &format!("{method:?}"));
    }
    assert_close(traced_centre(&spectral), traced_centre(&rgb), 1e-3, "ray tracer");
}

/// The two metamers of `scenes/spectral.toml`: the same grey under D65.
const METAMERS: [&str; 2] = [
    "[[380, 0.45], [400, 0.731], [420, 0.822], [440, 0.662], [460, 0.36], [480, 0.112], \
     [500, 0.069], [520, 0.248], [540, 0.527], [560, 0.716], [580, 0.679], [600, 0.441], \
     [620, 0.165], [640, 0.043], [660, 0.157], [680, 0.447], [700, 0.73], [720, 0.826], \
     [740, 0.672], [760, 0.371], [780, 0.122]]",
    "[[380, 0.45], [400, 0.169], [420, 0.078], [440, 0.238], [460, 0.54], [480, 0.788], \
     [500, 0.831], [520, 0.652], [540, 0.373], [560, 0.184], [580, 0.221], [600, 0.459], \
     [620, 0.735], [640, 0.857], [660, 0.743], [680, 0.453], [700, 0.17], [720, 0.074], \
     [740, 0.228], [760, 0.529], [780, 0.778]]",
];

fn metamer_scene(light: &str, which: usize) -> Scene {
    let material = format!("ka = 0\nkd = 1\nks = 0\nspectrum = {}", METAMERS[which]);
    plane_scene(light, &material, true)
}

/// The model at the centre pixel: the origin, normal and view direction +Z.
fn model_at_centre(scene: &Scene) -> Rgb {
    scene.surface(0).unwrap().eval(Vec3::ZERO, Vec3::Z, Vec3::Z)
}

#[test]
fn ray_tracer_shades_with_spectral_products() {
    // Metamers: one grey (0.45) under D65 (to the 3 decimals the pairs are written with),
    // far apart under a 2856 K blackbody; the tracer shows the spectral model, not the
    // RGB stand-ins (which are the D65 colours, equal for both).
    let d65: Vec<Rgb> = (0..2).map(|i| traced_centre(&metamer_scene("", i))).collect();
    assert_close(d65[0], d65[1], 1e-3, "metamers under D65");
    assert_close(d65[0], Vec3::splat(0.45), 1e-3, "grey 0.45");
    let lamp = "spectrum = { blackbody = 2856 }";
    let scenes: Vec<Scene> = (0..2).map(|i| metamer_scene(lamp, i)).collect();
    let a: Vec<Rgb> = scenes.iter().map(traced_centre).collect();
    assert!((a[0] - a[1]).abs().max_element() > 0.3, "metamers under 2856 K: {a:?}");
    for (scene, got) in scenes.iter().zip(&a) {
        assert_close(*got, model_at_centre(scene), 1e-5, "the spectral model");
    }
}

#[test]
fn rasterizer_shades_with_spectral_products() {
    let scenes: Vec<Scene> =
        (0..2).map(|i| metamer_scene("spectrum = { blackbody = 2856 }", i)).collect();
    for method in METHODS {
        let a: Vec<Rgb> = scenes.iter().map(|s| common::frame_as(s, method).at(4, 4)).collect();
        assert!((a[0] - a[1]).abs().max_element() > 0.3, "{method:?}: {a:?}");
        for (scene, got) in scenes.iter().zip(&a) {
            assert_close(*got, model_at_centre(scene), 1e-5, "the spectral model");
        }
    }
}
