//! `illum render`'s overrides, by running the binary on small scenes in a temporary
//! directory: each flag gives exactly the image (decoded PNG bytes) of the same scene with
//! the matching key written in its file, differs from the image without it, and where it
//! has a closed-form effect (a size, a transfer curve, a set of device levels) that is
//! checked too. Bad values exit with code 2, name the flag or value on stderr and leave no
//! file behind.

use crate::common;
use illum::output::Image8;
use illum::scene::load;
use illum::shade::PixelPath;
use illum::shadow::ShadowMaps;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// A fresh, empty directory for one test.
fn test_dir(test: &str) -> PathBuf {
    crate::common::test_dir("cli", test)
}

fn illum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum")).args(args).output().expect("illum runs")
}

/// A decoded 8-bit PNG.
#[derive(Debug, PartialEq, Eq)]
struct Png {
    width: u32,
    height: u32,
    channels: usize,
    data: Vec<u8>,
}

impl Png {
    fn read(path: &Path) -> Png {
        let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let decoder = png::Decoder::new(std::io::BufReader::new(file));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut data = vec![0; reader.output_buffer_size().expect("a size that fits in memory")];
        let info = reader.next_frame(&mut data).expect("PNG data");
        data.truncate(info.buffer_size());
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        let channels = match info.color_type {
            png::ColorType::Grayscale => 1,
            png::ColorType::Rgb => 3,
            other => panic!("{}: unexpected colour type {other:?}", path.display()),
        };
        Png { width: info.width, height: info.height, channels, data }
    }

    fn distinct(&self) -> Vec<u8> {
        let mut values = self.data.clone();
        values.sort_unstable();
        values.dedup();
        values
    }
}

/// `illum render SCENE -o DIR/OUT ARGS…`, which must succeed; the image it wrote.
fn render(dir: &Path, out: &str, scene: &Path, args: &[&str]) -> Png {
    let out = dir.join(out);
    let mut all = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let output = illum(&all);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "illum {all:?} failed: {stderr}");
    Png::read(&out)
}

/// The test scene, 64 × 48: a faceted sphere, a rotated cube and a floor under a point
/// light, a spot and a directional light, all casting shadows (64² maps), with `added`
/// lines appended to the tables they name (`("render", "shading = \"flat\"")`; `"sphere"`
/// is the sphere's `[[objects]]` table; `"image"` replaces the size).
fn scene_text(added: &[(&str, &str)]) -> String {
    let table = |name: &str| -> String {
        added.iter().filter(|(t, _)| *t == name).map(|(_, line)| format!("{line}\n")).collect()
    };
    let mut image = table("image");
    if image.is_empty() {
        image = "width = 64\nheight = 48\n".to_string();
    }
    format!(
        r#"[image]
{image}background = [0.05, 0.05, 0.1]

[camera]
eye = [0, 1.6, 4.2]
target = [0, 0.4, 0]
fov_y = 40

[render]
{render}
[trace]
{trace}
[display]
{display}
[ambient]
intensity = 0.12

[[lights]]
type = "point"
position = [2, 3, 3]
intensity = 0.8
attenuation = [1, 0.02, 0.01]
shadows = true
shadow_map_size = 64

[[lights]]
type = "spot"
position = [-2, 4, 1]
target = [0, 0, 0]
exponent = 8
cone = 35
intensity = [0.9, 0.85, 0.7]
shadows = true
shadow_map_size = 64

[[lights]]
type = "directional"
direction = [-0.3, -1, -0.5]
intensity = 0.25
shadows = true
shadow_map_size = 64

[materials.red]
kd = [0.75, 0.15, 0.1]
ks = 0.7
ns = 40

[materials.gold]
ka = [0.25, 0.18, 0.06]
kd = [0.75, 0.55, 0.18]
ks = [0.65, 0.55, 0.35]
ns = 25
kr = 0.4

[materials.floor]
kd = [0.5, 0.5, 0.45]
ks = 0.1
ns = 8

[[objects]]
primitive = "sphere"
segments = 14
rings = 7
material = "red"
scale = 0.7
translate = [-0.5, 0.7, 0]
{sphere}
[[objects]]
primitive = "cube"
material = "gold"
scale = 0.4
rotate = [15, 35, 0]
translate = [0.9, 0.4, 0.3]

[[objects]]
primitive = "plane"
subdivisions = 4
material = "floor"
scale = 3
"#,
        render = table("render"),
        trace = table("trace"),
        display = table("display"),
        sphere = table("sphere"),
    )
}

/// Writes the test scene with `added` lines to `dir/name`.
fn scene_file(dir: &Path, name: &str, added: &[(&str, &str)]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, scene_text(added)).unwrap();
    path
}

/// The test scene rendered without overrides, rendered once for every test that
/// compares with it.
fn base() -> &'static Png {
    static BASE: OnceLock<Png> = OnceLock::new();
    BASE.get_or_init(|| {
        // One directory per process: a runner with a process per test (cargo nextest)
        // would otherwise have them remove and rewrite each other's files.
        let dir = test_dir(&format!("base-{}", std::process::id()));
        render(&dir, "base.png", &scene_file(&dir, "base.toml", &[]), &[])
    })
}

/// `flag` on the plain scene gives exactly the image of the scene with `key` in `table`,
/// and not the image without either. Returns the image.
fn flag_is_the_key(test: &str, flag: &[&str], table: &str, key: &str) -> Png {
    let dir = test_dir(test);
    let by_flag = render(&dir, "flag.png", &scene_file(&dir, "plain.toml", &[]), flag);
    let keyed = scene_file(&dir, "keyed.toml", &[(table, key)]);
    let by_key = render(&dir, "key.png", &keyed, &[]);
    assert!(by_flag == by_key, "{flag:?} differs from [{table}] {key}");
    assert!(by_flag != *base(), "{flag:?} changes nothing: the test shows nothing");
    by_flag
}

// ---- the scene overrides ----

#[test]
fn shading_flags_are_the_render_tables_shading() {
    for (method, test) in [
        ("flat", "shading_flat"),
        ("gouraud", "shading_gouraud"),
        ("fast-phong", "shading_fast_phong"),
    ] {
        let key = format!("shading = \"{method}\"");
        flag_is_the_key(test, &["--shading", method], "render", &key);
    }
}

#[test]
fn a_shading_flag_overrides_the_file_and_each_objects_own() {
    let dir = test_dir("a_shading_flag_overrides_the_file_and_each_objects_own");
    // The file says Gouraud, the sphere flat; --shading phong makes all of it Phong,
    // which is the scene's default.
    let file = scene_file(
        &dir,
        "mixed.toml",
        &[("render", "shading = \"gouraud\""), ("sphere", "shading = \"flat\"")],
    );
    assert!(render(&dir, "mixed.png", &file, &["--shading", "phong"]) == *base());
    // And --shading flat is the whole scene flat, the sphere included.
    let all_flat = scene_file(&dir, "flat.toml", &[("render", "shading = \"flat\"")]);
    let want = render(&dir, "flat.png", &all_flat, &[]);
    let sphere_gouraud = scene_file(&dir, "sphere.toml", &[("sphere", "shading = \"gouraud\"")]);
    assert!(render(&dir, "override.png", &sphere_gouraud, &["--shading", "flat"]) == want);
}

#[test]
fn the_specular_flag_is_the_render_tables_specular() {
    flag_is_the_key("specular", &["--specular", "phong"], "render", "specular = \"phong\"");
}

#[test]
fn the_interpolation_flag_is_the_render_tables_interpolation() {
    // Gouraud shading, where the interpolation applies, on both sides.
    let dir = test_dir("interpolation");
    let gouraud = ("render", "shading = \"gouraud\"");
    let plain = scene_file(&dir, "plain.toml", &[gouraud]);
    let by_flag = render(&dir, "flag.png", &plain, &["--interpolation", "screen"]);
    let keyed =
        scene_file(&dir, "keyed.toml", &[gouraud, ("render", "interpolation = \"screen\"")]);
    assert!(by_flag == render(&dir, "key.png", &keyed, &[]));
    assert!(by_flag != render(&dir, "perspective.png", &plain, &[]), "screen = perspective?");
    let back = render(&dir, "back.png", &keyed, &["--interpolation", "perspective"]);
    assert!(back == render(&dir, "perspective2.png", &plain, &[]), "the flag overrides the key");
}

#[test]
fn the_size_flag_sets_the_image_size() {
    let dir = test_dir("size");
    let by_flag =
        render(&dir, "flag.png", &scene_file(&dir, "plain.toml", &[]), &["--size", "40x30"]);
    assert_eq!((by_flag.width, by_flag.height, by_flag.channels), (40, 30, 3));
    let keyed = scene_file(&dir, "keyed.toml", &[("image", "width = 40\nheight = 30")]);
    assert!(by_flag == render(&dir, "key.png", &keyed, &[]));
    let tall = render(&dir, "tall.png", &keyed, &["--size", "7X50"]);
    assert_eq!((tall.width, tall.height), (7, 50), "either x, and the flag beats the file");
}

#[test]
fn the_renderer_flag_is_the_render_tables_renderer() {
    let traced = flag_is_the_key(
        "renderer",
        &["--renderer", "raytrace"],
        "render",
        "renderer = \"raytrace\"",
    );
    let dir = test_dir("renderer_back");
    let keyed = scene_file(&dir, "keyed.toml", &[("render", "renderer = \"raytrace\"")]);
    assert!(render(&dir, "raster.png", &keyed, &["--renderer", "raster"]) == *base());
    assert!(traced.data.iter().any(|&v| v > 0), "a blank image");
}

#[test]
fn the_samples_flag_is_the_trace_tables_samples() {
    let dir = test_dir("samples");
    let traced = ("render", "renderer = \"raytrace\"");
    let plain = scene_file(&dir, "plain.toml", &[traced]);
    let by_flag = render(&dir, "flag.png", &plain, &["--samples", "2"]);
    let keyed = scene_file(&dir, "keyed.toml", &[traced, ("trace", "samples = 2")]);
    assert!(by_flag == render(&dir, "key.png", &keyed, &[]));
    assert!(by_flag != render(&dir, "one.png", &plain, &[]), "2 × 2 samples = 1?");
    assert!(
        render(&dir, "back.png", &keyed, &["--samples", "1"])
            == render(&dir, "one2.png", &plain, &[])
    );
}

/// `scenes/glass-sphere.toml` with `from` replaced by `to`, written to `dir/name`.
fn glass_sphere(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(shipped_glass_sphere()).unwrap();
    assert!(text.contains(from), "glass-sphere.toml has {from:?}");
    let path = dir.join(name);
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path
}

fn shipped_glass_sphere() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/glass-sphere.toml")
}

/// The glass sphere small and with one sample a pixel, on every render of it.
const SMALL_GLASS: [&str; 4] = ["--size", "64x48", "--samples", "1"];

#[test]
fn the_max_depth_flag_is_the_trace_tables_max_depth() {
    // The sphere is seen only by refraction: at depth 0 it gets the local model alone.
    let dir = test_dir("max_depth");
    let default = render(&dir, "default.png", &shipped_glass_sphere(), &SMALL_GLASS);
    let flag = [&SMALL_GLASS[..], &["--max-depth", "0"]].concat();
    let by_flag = render(&dir, "flag.png", &shipped_glass_sphere(), &flag);
    assert!(by_flag != default, "--max-depth 0 changes nothing");
    let keyed = glass_sphere(&dir, "keyed.toml", "max_depth = 8", "max_depth = 0");
    assert!(by_flag == render(&dir, "key.png", &keyed, &SMALL_GLASS));
}

#[test]
fn the_schlick_flag_is_the_trace_tables_schlick() {
    let dir = test_dir("schlick");
    let default = render(&dir, "default.png", &shipped_glass_sphere(), &SMALL_GLASS);
    let flag = [&SMALL_GLASS[..], &["--schlick"]].concat();
    let by_flag = render(&dir, "flag.png", &shipped_glass_sphere(), &flag);
    assert!(by_flag != default, "--schlick changes nothing");
    let keyed = glass_sphere(&dir, "keyed.toml", "\n[trace]\n", "\n[trace]\nschlick = true\n");
    assert!(by_flag == render(&dir, "key.png", &keyed, &SMALL_GLASS));
}

// ---- the display flags ----

/// The code values a linear byte `b` allows after the encoding `encode` to `levels`
/// evenly spaced codes: `b` was round(255 I), so I lies within half a step of b/255.
fn allowed(b: u8, levels: u32, encode: impl Fn(f64) -> f64) -> std::ops::RangeInclusive<u8> {
    let top = (levels - 1) as f64;
    let code = |i: f64| {
        let level = (encode(i.clamp(0.0, 1.0)) * top).round();
        (level * 255.0 / top).round() as u8
    };
    let b = b as f64;
    code((b - 0.5) / 255.0 - 1e-6)..=code((b + 0.5) / 255.0 + 1e-6)
}

/// Every byte of `image` within what the base image's byte allows under `encode`.
fn check_encoding(image: &Png, levels: u32, encode: impl Fn(f64) -> f64, what: &str) {
    let base = base();
    assert_eq!((image.width, image.height, image.channels), (base.width, base.height, 3));
    for (k, (&got, &linear)) in image.data.iter().zip(&base.data).enumerate() {
        let range = allowed(linear, levels, &encode);
        assert!(
            range.contains(&got),
            "{what}: byte {k}: linear {linear} gives {got}, not in {range:?}"
        );
    }
}

#[test]
fn the_gamma_flag_is_gamma_correction() {
    let image = flag_is_the_key(
        "gamma",
        &["--gamma", "2.2"],
        "display",
        "transfer = \"gamma\"\ngamma = 2.2",
    );
    check_encoding(&image, 256, |i| i.powf(1.0 / 2.2), "--gamma 2.2");
}

#[test]
fn the_srgb_flag_is_the_srgb_curve() {
    let image = flag_is_the_key("srgb", &["--srgb"], "display", "transfer = \"srgb\"");
    let srgb = |i: f64| if i <= 0.0031308 { 12.92 * i } else { 1.055 * i.powf(1.0 / 2.4) - 0.055 };
    check_encoding(&image, 256, srgb, "--srgb");
}

#[test]
fn the_levels_flags_are_the_lectures_ladder() {
    let flag = ["--levels", "8", "--i0", "0.01"];
    let key = "transfer = \"levels\"\nlevels = 8\ni0 = 0.01";
    let image = flag_is_the_key("levels", &flag, "display", key);
    // n + 1 = 9 levels at codes round(k·255/8); level k shows I_k = I_0^((8−k)/8), the
    // nearest in log I: code k = round(8 (1 − ln I / ln I_0)), 0 at or below I_0.
    let ladder = |i: f64| if i <= 0.01 { 0.0 } else { 1.0 - i.ln() / 0.01f64.ln() };
    check_encoding(&image, 9, ladder, "--levels 8 --i0 0.01");
    assert!(image.distinct().len() <= 9);
}

#[test]
fn the_device_levels_flag_is_output_levels() {
    let image =
        flag_is_the_key("device_levels", &["--device-levels", "4"], "display", "output_levels = 4");
    check_encoding(&image, 4, |i| i, "--device-levels 4");
    assert!(image.distinct().iter().all(|v| [0, 85, 170, 255].contains(v)));
}

#[test]
fn the_halftone_flag_makes_n_by_n_bilevel_cells() {
    let image = flag_is_the_key(
        "halftone",
        &["--halftone", "3"],
        "display",
        "method = \"halftone\"\npattern = 3",
    );
    let base = base();
    assert_eq!((image.width, image.height), (3 * base.width, 3 * base.height), "3 times each way");
    assert_eq!(image.distinct(), [0, 255], "bilevel");
    // A cell shows n² + 1 = 10 levels: the share of its pixels on is the pixel's
    // intensity to within half a level (1/18) and the linear byte's rounding.
    let w = base.width as usize;
    for (p, &linear) in base.data.iter().enumerate() {
        let (x, y, c) = (p / 3 % w, p / 3 / w, p % 3);
        let on = (0..9)
            .filter(|k| {
                let (cx, cy) = (3 * x + k % 3, 3 * y + k / 3);
                image.data[(cy * 3 * w + cx) * 3 + c] == 255
            })
            .count();
        let error = (on as f64 / 9.0 - linear as f64 / 255.0).abs();
        assert!(error <= 1.0 / 18.0 + 0.5 / 255.0 + 1e-9, "pixel {p}: {on}/9 on for {linear}/255");
    }
}

#[test]
fn the_dither_flags_are_the_methods() {
    for (test, kind, key) in [
        ("dither_fs", "floyd-steinberg", "method = \"floyd-steinberg\""),
        ("dither_bayer", "bayer4", "method = \"ordered\"\nbayer = 4"),
        ("dither_stucki", "stucki", "method = \"stucki\""),
    ] {
        let image = flag_is_the_key(test, &["--dither", kind], "display", key);
        assert_eq!(image.distinct(), [0, 255], "--dither {kind} is bilevel");
    }
}

#[test]
fn the_serpentine_flag_is_the_display_tables_serpentine() {
    let dir = test_dir("serpentine");
    let plain = scene_file(&dir, "plain.toml", &[]);
    let by_flag =
        render(&dir, "flag.png", &plain, &["--dither", "floyd-steinberg", "--serpentine"]);
    let keyed = scene_file(
        &dir,
        "keyed.toml",
        &[("display", "method = \"floyd-steinberg\"\nserpentine = true")],
    );
    assert!(by_flag == render(&dir, "key.png", &keyed, &[]));
    let forward = render(&dir, "forward.png", &plain, &["--dither", "floyd-steinberg"]);
    assert!(by_flag != forward, "--serpentine changes nothing");
}

#[test]
fn the_grey_flag_writes_one_channel_of_luminance() {
    let image = flag_is_the_key("grey", &["--grey"], "display", "grey = true");
    let base = base();
    assert_eq!((image.width, image.height, image.channels), (base.width, base.height, 1));
    // Y = 0.2126 R + 0.7152 G + 0.0722 B of the linear intensities, each known from its
    // byte to half a step (pixels with a clipped channel say nothing about Y).
    for (p, (&got, rgb)) in image.data.iter().zip(base.data.chunks(3)).enumerate() {
        if rgb.contains(&255) {
            continue;
        }
        let y = |offset: f64| -> u8 {
            let weights = [0.2126, 0.7152, 0.0722];
            let l: f64 =
                (0..3).map(|c| weights[c] * ((rgb[c] as f64 + offset) / 255.0).max(0.0)).sum();
            (l.clamp(0.0, 1.0) * 255.0).round() as u8
        };
        assert!((y(-0.5)..=y(0.5)).contains(&got), "pixel {p}: {rgb:?} gives grey {got}");
    }
}

#[test]
fn display_flags_replace_the_files_display_table() {
    // The file's transfer and method are replaced, not combined with the flags'.
    let dir = test_dir("display_flags_replace_the_files_display_table");
    let table = "transfer = \"levels\"\nlevels = 4\ni0 = 0.02\n\
                 method = \"floyd-steinberg\"\nserpentine = true";
    let file = scene_file(&dir, "levels.toml", &[("display", table)]);
    let gamma = render(&dir, "gamma.png", &file, &["--gamma", "2.2", "--halftone", "3"]);
    let want = scene_file(
        &dir,
        "want.toml",
        &[("display", "transfer = \"gamma\"\ngamma = 2.2\nmethod = \"halftone\"\npattern = 3")],
    );
    assert!(gamma == render(&dir, "want.png", &want, &[]));
}

// ---- the rendering path ----

#[test]
fn the_scalar_flag_renders_through_the_scalar_reference() {
    // Shadow acne (a floor shadowing itself with no depth bias) turns the last-bit
    // differences of the SIMD and the scalar paths into lit or shadowed pixels, so the two
    // images differ; --scalar must give exactly the library's scalar image, and the
    // default exactly its SIMD one.
    let dir = test_dir("scalar");
    let scene = dir.join("acne.toml");
    std::fs::write(
        &scene,
        "[image]\nwidth = 96\nheight = 72\n[camera]\neye = [0, 2, 4]\ntarget = [0, 0, 0]\n\
         [[lights]]\ntype = \"spot\"\nposition = [1, 4, 1]\ntarget = [0, 0, 0]\ncone = 40\n\
         shadows = true\nshadow_map_size = 256\nshadow_bias = 0\nshadow_slope_bias = 0\npcf = 0\n\
         [[objects]]\nprimitive = \"plane\"\nscale = 2\n",
    )
    .unwrap();
    let loaded = load(&scene).unwrap();
    let maps = ShadowMaps::build(&loaded);
    let bytes = |pixels: &[illum::lighting::Rgb]| Image8::from_linear(96, 72, pixels).data;
    let scalar = bytes(&common::frame_with(&loaded, &maps, PixelPath::Scalar).pixels());
    let wide = bytes(&common::frame_with(&loaded, &maps, PixelPath::Wide).pixels());
    assert!(scalar != wide, "the scene no longer tells the paths apart on this CPU");
    assert!(render(&dir, "scalar.png", &scene, &["--scalar"]).data == scalar, "--scalar");
    assert!(render(&dir, "wide.png", &scene, &[]).data == wide, "the default");
}

#[test]
fn dump_shadow_maps_writes_every_face_and_leaves_the_image_alone() {
    let dir = test_dir("dump_shadow_maps");
    let maps = dir.join("maps");
    let plain = scene_file(&dir, "plain.toml", &[]);
    let image = render(&dir, "out.png", &plain, &["--dump-shadow-maps", maps.to_str().unwrap()]);
    assert!(image == *base(), "dumping the maps changes the image");
    let mut names: Vec<String> = std::fs::read_dir(&maps)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    // Light 0 is the point light (a cube map), 1 the spot, 2 the directional light.
    let mut want: Vec<String> = ["+x", "-x", "+y", "-y", "+z", "-z"]
        .iter()
        .map(|f| format!("light0-cube-{f}.png"))
        .chain(["light1-perspective.png".into(), "light2-directional.png".into()])
        .collect();
    want.sort();
    assert_eq!(names, want);
    for name in &names {
        let map = Png::read(&maps.join(name));
        assert_eq!((map.width, map.height, map.channels), (64, 64, 1), "{name}");
        // Faces that see the scene hold depths (other cube faces look at nothing).
        let sees = ["light0-cube--y.png", "light1-perspective.png", "light2-directional.png"];
        if sees.contains(&name.as_str()) {
            assert!(map.distinct().len() > 2, "{name}: a depth image, not a blank");
        }
    }
    // The ray tracer, which does not use the maps, builds and writes them too.
    let traced_maps = dir.join("traced");
    let traced = render(
        &dir,
        "traced.png",
        &plain,
        &["--renderer", "raytrace", "--dump-shadow-maps", traced_maps.to_str().unwrap()],
    );
    assert_eq!(std::fs::read_dir(&traced_maps).unwrap().count(), 8);
    assert!(traced == render(&dir, "traced-plain.png", &plain, &["--renderer", "raytrace"]));
}

// ---- bad input ----

#[test]
fn bad_values_exit_2_name_the_value_and_write_nothing() {
    let dir = test_dir("bad_values");
    let scene = scene_file(&dir, "scene.toml", &[]);
    let out_dir = dir.join("out");
    let cases: [(&[&str], &str); 16] = [
        (&["--samples", "0", "--renderer", "raytrace"], "--samples: must be in 1..=16, got 0"),
        (&["--samples", "17", "--renderer", "raytrace"], "--samples: must be in 1..=16, got 17"),
        (&["--max-depth", "999", "--renderer", "raytrace"], "--max-depth: must be in 0..=64"),
        (&["--size", "0x5"], "0x5"),
        (&["--size", "64"], "--size"),
        (&["--size", "20000x10"], "20000x10"),
        (
            &["--gamma=-1"],
            "--gamma: γ must be a finite number greater than 0 (typically 1.8 to 2.6), got -1",
        ),
        (&["--gamma", "-1"], "-1"),
        (&["--shading", "smooth"], "smooth"),
        (&["--specular", "torrance"], "torrance"),
        (&["--interpolation", "bilinear"], "bilinear"),
        (&["--renderer", "radiosity"], "radiosity"),
        (&["--halftone", "0"], "--halftone: the halftone pattern size n must be 1 to 16"),
        (&["--device-levels", "1"], "--device-levels: need 2 <= m <= 256"),
        (&["--dither", "bayer3"], "--dither: the Bayer matrix size must be 2^k"),
        (&["--levels", "8"], "--i0: is missing"),
    ];
    for (i, (args, named)) in cases.into_iter().enumerate() {
        std::fs::create_dir_all(&out_dir).unwrap();
        let out = out_dir.join(format!("out{i}.png"));
        let mut all = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()];
        all.extend_from_slice(args);
        let output = illum(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: stderr does not name {named:?}: {stderr}");
        let left: Vec<_> =
            std::fs::read_dir(&out_dir).unwrap().map(|e| e.unwrap().path()).collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
}

/// A display key the flags left missing or out of place is named as the flag, in the
/// flags' words (`--levels`, not `transfer = "levels"`); the same fault in a scene file
/// names the file's key and line.
#[test]
fn display_flag_errors_name_the_flags_not_the_keys() {
    let dir = test_dir("display_flag_errors");
    let out = dir.join("out.png");
    let gamma = scene_file(&dir, "gamma.toml", &[("display", "transfer = \"gamma\"\ngamma = 2.2")]);
    let gamma = gamma.to_str().unwrap();
    let missing = "illum: error: --i0: is missing: --levels needs the black level I_0\n";
    let misplaced = "illum: error: --i0: applies only with --levels\n";
    let cases: [(&[&str], &str); 4] = [
        (&["--levels", "8"], missing),
        (&[gamma, "--levels", "8"], missing),
        (&["--i0", "0.01"], misplaced),
        (&[gamma, "--i0", "0.01"], misplaced),
    ];
    for (args, want) in cases {
        let mut all = vec!["render", "--size", "32x24", "-o", out.to_str().unwrap()];
        all.extend_from_slice(args);
        let output = illum(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr, want, "{args:?}");
        assert!(!out.exists(), "{args:?} wrote an image");
    }
    // The same missing key in the file: the file's key and line.
    let file = scene_file(&dir, "levels.toml", &[("display", "transfer = \"levels\"\nlevels = 8")]);
    let output = illum(&["render", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("display.i0: is missing: transfer = \"levels\""), "{stderr}");
    assert!(!stderr.contains("--i0"), "{stderr}");
}

#[test]
fn the_fast_phong_angle_flag_is_the_render_tables_key() {
    // Fast Phong, where the angle limit applies; 0° sends every triangle to exact Phong.
    let dir = test_dir("fast_phong_max_angle");
    // 320×240: at 64×48 every sphere triangle is too small for the Taylor path anyway.
    let fast = [("render", "shading = \"fast-phong\""), ("image", "width = 320\nheight = 240")];
    let plain = scene_file(&dir, "plain.toml", &fast);
    let by_flag = render(&dir, "flag.png", &plain, &["--fast-phong-max-angle", "0"]);
    let keyed = [&fast[..], &[("render", "fast_phong_max_angle = 0")]].concat();
    let keyed = scene_file(&dir, "keyed.toml", &keyed);
    assert!(by_flag == render(&dir, "key.png", &keyed, &[]));
    assert!(by_flag != render(&dir, "default.png", &plain, &[]), "0° = the default limit?");
    for bad in ["-1", "180.5", "nan", "wide"] {
        let out = dir.join("bad.png");
        let args = ["render", plain.to_str().unwrap(), "-o", out.to_str().unwrap()];
        let output = illum(&[&args[..], &["--fast-phong-max-angle", bad]].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{bad}: {stderr}");
        assert!(stderr.contains("--fast-phong-max-angle"), "{bad}: {stderr}");
        assert!(!out.exists(), "{bad}: an image was written");
    }
    let out = dir.join("phong.png");
    let args = ["render", plain.to_str().unwrap(), "-o", out.to_str().unwrap()];
    let output =
        illum(&[&args[..], &["--shading", "phong", "--fast-phong-max-angle", "10"]].concat());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stderr.contains("--fast-phong-max-angle: only fast Phong shading reads it"),
        "{stderr}"
    );
}

/// `--interpolation` with every object drawn flat changes nothing: the image is written,
/// and a warning on stderr says so; with Gouraud or Phong there is no warning.
#[test]
fn interpolation_with_only_flat_objects_warns() {
    let dir = test_dir("interpolation_warns");
    let scene = scene_file(&dir, "scene.toml", &[]);
    let warning = "illum: warning: --interpolation: only Gouraud, Phong or fast Phong shading \
                   reads it, and no object is drawn with Gouraud, Phong or fast Phong (shading \
                   flat); it changes nothing";
    let cases: [(&[&str], &[&str]); 4] = [
        (&["--shading", "flat", "--interpolation", "screen"], &[warning]),
        (&["--shading", "gouraud", "--interpolation", "screen"], &[]),
        (&["--shading", "phong", "--interpolation", "screen"], &[]),
        (&["--shading", "flat"], &[]),
    ];
    for (i, (args, want)) in cases.into_iter().enumerate() {
        let out = dir.join(format!("out{i}.png"));
        let mut all = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()];
        all.extend_from_slice(args);
        let output = illum(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{args:?}: {stderr}");
        let warnings: Vec<&str> = stderr.lines().filter(|l| l.contains("warning")).collect();
        assert_eq!(warnings, want, "{args:?}");
        assert!(out.exists(), "{args:?} wrote no image");
    }
}

#[test]
fn a_bad_scene_or_output_name_exits_2() {
    let dir = test_dir("bad_scene");
    let out = dir.join("out.png");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[trace]\nsamples = 0\n").unwrap();
    let missing = dir.join("missing.toml");
    let gif = dir.join("out.gif");
    let cases = [
        (
            bad.to_str().unwrap(),
            out.to_str().unwrap(),
            format!("{}:2: trace.samples", bad.display()),
        ),
        (missing.to_str().unwrap(), out.to_str().unwrap(), missing.display().to_string()),
        (bad.to_str().unwrap(), gif.to_str().unwrap(), "gif".to_string()),
    ];
    for (scene, out, named) in cases {
        let output = illum(&["render", scene, "-o", out]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{scene} -o {out}: {stderr}");
        assert!(stderr.contains(&named), "stderr does not name {named:?}: {stderr}");
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["bad.toml"], "only the scene is left");
}

/// Flags get the validation of what they mirror: `--frames` counts at least one frame,
/// `--ns` is an exponent the model takes; bad values exit 2 and write nothing.
#[test]
fn bad_bench_and_plot_flags_exit_2() {
    let dir = test_dir("bad_flags");
    for frames in ["0", "99999999999"] {
        let out = illum(&["bench", "--frames", frames, "--filter", "none"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--frames {frames}: {err}");
        assert!(err.contains("--frames"), "{err}");
    }
    for ns in ["-1", "nan", "inf"] {
        let path = dir.join(format!("cos-{ns}.png"));
        let out = illum(&["plot", "cos-power", "--ns", ns, "-o", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--ns {ns}: {err}");
        assert!(err.contains("--ns"), "{err}");
        assert!(!path.exists(), "--ns {ns} wrote a plot");
    }
}

/// `--specular-fresnel`: `dielectric` on a material of `eta = 1` (the default scene's) is
/// refused with exit 2 naming the flag and the material, and writes nothing; on the shipped scene (its own weights on), `off` darkens the grazing highlight.
#[test]
fn specular_fresnel_flag_is_checked_and_applied() {
    let dir = test_dir("specular-fresnel");
    let out = dir.join("out.png");
    let o = out.to_str().unwrap();
    let output = illum(&["render", "--size", "32x24", "--specular-fresnel", "dielectric", "-o", o]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--specular-fresnel: material `"), "{stderr}");
    assert!(stderr.contains("eta"), "{stderr}");
    assert!(!out.exists(), "wrote an image");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/fresnel-highlight.toml");
    let mut images = vec![];
    for flag in [&["--specular-fresnel", "off"][..], &[]] {
        let path = dir.join(format!("{}.png", flag.len()));
        let p = path.to_str().unwrap();
        let output = illum(&[&["render", scene, "--size", "160x90", "-o", p], flag].concat());
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        images.push(Png::read(&path));
    }
    // The floor's highlight below the horizon, centre column: brighter with the weight.
    let at = |png: &Png, x: usize, y: usize| png.data[(y * png.width as usize + x) * png.channels];
    let (off, on) = (at(&images[0], 80, 70), at(&images[1], 80, 70));
    assert!(on as f32 > 1.5 * off as f32, "off {off}, on {on}");
}
