//! `illum render --set`, `illum sweep` and `illum display`, by running the binary: a set
//! value renders the same file as the scene edited to hold it; a sweep writes one image
//! per value, each the image `illum render --set` writes, and a sheet whose cells are
//! those images; `illum display` gives a ramp exactly the lecture's levels. Bad input
//! exits 2 with a message and writes nothing.

use crate::common::illum_in;
use std::path::{Path, PathBuf};

/// A fresh, empty directory for one test.
fn test_dir(test: &str) -> PathBuf {
    crate::common::test_dir("cli_sweep", test)
}

/// Runs `illum ARGS` in `dir`, requiring success.
fn ok(dir: &Path, args: &[&str]) {
    let out = illum_in(dir, args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// Exits with 2, says `needle` on stderr, and leaves `dir` as it was (`keep` files).
fn refused(dir: &Path, args: &[&str], needle: &str, keep: usize) {
    let out = illum_in(dir, args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err:?} does not say {needle:?}");
    let left = std::fs::read_dir(dir).unwrap().count();
    assert_eq!(left, keep, "{args:?} left files behind in {}", dir.display());
}

/// A decoded 8-bit PNG: width, height, channels, bytes.
fn read_png(path: &Path) -> (u32, u32, usize, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    let mut data = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut data).unwrap();
    data.truncate(info.buffer_size());
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    (info.width, info.height, info.color_type.samples(), data)
}

const SCENE: &str = r#"
[image]
width = 40
height = 30
background = 0.1

[camera]
eye = [0, 0.5, 4]
target = [0, 0, 0]

[[lights]]
type = "point"
position = [2, 3, 4]
intensity = 0.9

[materials.red]
kd = [0.8, 0.1, 0.1]
ks = 0.6
ns = 10

[[objects]]
name = "ball"
primitive = "sphere"
segments = 16
rings = 8
material = "red"
"#;

fn scene_in(dir: &Path) {
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
}

#[test]
fn a_set_renders_the_file_edited() {
    let dir = test_dir("set_is_edit");
    scene_in(&dir);
    std::fs::write(dir.join("e.toml"), SCENE.replace("ns = 10", "ns = 60")).unwrap();
    ok(&dir, &["render", "s.toml", "--set", "materials.red.ns=60", "-o", "set.png"]);
    ok(&dir, &["render", "e.toml", "-o", "edited.png"]);
    ok(&dir, &["render", "s.toml", "-o", "plain.png"]);
    let bytes = |n: &str| std::fs::read(dir.join(n)).unwrap();
    assert_eq!(bytes("set.png"), bytes("edited.png"));
    assert_ne!(bytes("set.png"), bytes("plain.png"));
    // The embedded default scene takes sets too.
    let default = ["render", "--size", "40x30", "--set", "materials.porcelain.ns=5", "-o", "d.png"];
    ok(&dir, &default);
}

#[test]
fn bad_sets_exit_2_naming_the_flag_and_write_nothing() {
    let dir = test_dir("bad_sets");
    scene_in(&dir);
    let render = |set: &str| ["render", "s.toml", "--set", set, "-o", "out.png"].map(String::from);
    for (set, needle) in [
        (
            "materials.rde.ns=5",
            "--set materials.rde.ns=5: no material named `rde`; materials are: red",
        ),
        (
            "materials.red.ns=-1",
            "--set materials.red.ns=-1: materials.red.ns: must not be negative",
        ),
        ("lights[0].cone=30", "--set lights[0].cone=30: lights[0].cone:"),
        ("materials.red.ns=5,10", "a list of values is for illum sweep"),
    ] {
        let args = render(set);
        refused(&dir, &args.iter().map(String::as_str).collect::<Vec<_>>(), needle, 1);
    }
}

#[test]
fn a_sweep_writes_each_render_and_a_sheet_of_them() {
    let dir = test_dir("sweep");
    scene_in(&dir);
    let values = ["2", "20", "200"];
    ok(&dir, &["sweep", "s.toml", "--set", "materials.red.ns=2,20,200", "-o", "ns.png"]);
    let (sw, sh, _, sheet) = read_png(&dir.join("ns.png"));
    assert_eq!(sw, 3 * 40, "one row of three cells");
    let bar = sh - 30;
    assert!(bar > 0, "a label bar above the cells");
    for (k, value) in values.iter().enumerate() {
        let name = format!("ns-{}.png", k + 1);
        let single = format!("single-{k}.png");
        ok(
            &dir,
            &["render", "s.toml", "--set", &format!("materials.red.ns={value}"), "-o", &single],
        );
        let image = std::fs::read(dir.join(&name)).unwrap();
        assert_eq!(image, std::fs::read(dir.join(&single)).unwrap(), "{name} is render --set");
        let (w, h, c, pixels) = read_png(&dir.join(&name));
        assert_eq!((w, h, c), (40, 30, 3));
        for row in 0..h as usize {
            let at = ((row + bar as usize) * sw as usize + k * 40) * 3;
            let cell_row = &sheet[at..at + 40 * 3];
            assert_eq!(cell_row, &pixels[row * 120..(row + 1) * 120], "cell {k} row {row}");
        }
    }
    let (_, _, _, first) = read_png(&dir.join("ns-1.png"));
    let (_, _, _, last) = read_png(&dir.join("ns-3.png"));
    assert_ne!(first, last, "n_s changes the image");
}

#[test]
fn two_lists_sweep_their_product_last_fastest() {
    let dir = test_dir("product");
    scene_in(&dir);
    let args = ["sweep", "s.toml", "--size", "20x16", "--set", "materials.red.ns=2,50"];
    let args = [&args[..], &["--set", "lights[0].intensity=[1, 0, 0],0.4", "-o", "p.png"]].concat();
    ok(&dir, &args);
    let (sw, sh, _, _) = read_png(&dir.join("p.png"));
    assert_eq!(sw, 2 * 20, "two columns: the last list's values");
    assert!(sh > 2 * 16, "two rows with their labels");
    let fourth = ["render", "s.toml", "--size", "20x16", "--set", "materials.red.ns=50"];
    ok(&dir, &[&fourth[..], &["--set", "lights[0].intensity=0.4", "-o", "r.png"]].concat());
    let bytes = |n: &str| std::fs::read(dir.join(n)).unwrap();
    assert_eq!(bytes("p-4.png"), bytes("r.png"));
    assert!(!dir.join("p-5.png").exists());
}

#[test]
fn a_sweep_refuses_before_writing_anything() {
    let dir = test_dir("sweep_refused");
    scene_in(&dir);
    let many = (1..=65).map(|n| n.to_string()).collect::<Vec<_>>().join(",");
    let many = format!("materials.red.ns={many}");
    refused(&dir, &["sweep", "s.toml", "--set", &many, "-o", "m.png"], "more than 64 images", 1);
    let bad = ["sweep", "s.toml", "--set", "materials.red.ns=5,-1,7", "-o", "b.png"];
    refused(&dir, &bad, "--set materials.red.ns=-1: materials.red.ns: must not be negative", 1);
    refused(&dir, &["sweep", "s.toml", "-o", "b.png"], "required arguments were not provided", 1);
    let sizes = ["sweep", "s.toml", "--set", "image.width=20,40", "-o", "b.png"];
    refused(&dir, &sizes, "the images differ in size", 1);
}

/// The lecture's level k nearest to `i` in the ratio sense, found by search over the
/// ladder I_k = I_0^((n−k)/n): the k minimising |ln I − ln I_k| (I clamped to [I_0, 1]),
/// or `None` where two levels are within 1e-6 of a tie.
fn nearest_by_search(i: f64, i0: f64, n: u32) -> Option<u32> {
    let i = i.clamp(i0, 1.0);
    let mut d: Vec<(f64, u32)> =
        (0..=n).map(|k| ((i.ln() - i0.powf((n - k) as f64 / n as f64).ln()).abs(), k)).collect();
    d.sort_by(|a, b| a.0.total_cmp(&b.0));
    (d[1].0 - d[0].0 > 1e-6).then_some(d[0].1)
}

#[test]
fn a_ramp_displays_as_the_lectures_levels() {
    let dir = test_dir("ramp_levels");
    let (n, i0, w) = (4u32, 0.01f64, 256u32);
    let args = ["display", "--ramp", "--size", "256x2", "--levels", "4", "--i0", "0.01"];
    ok(&dir, &[&args[..], &["-o", "r.png"]].concat());
    let (width, height, channels, data) = read_png(&dir.join("r.png"));
    assert_eq!((width, height, channels), (w, 2, 3));
    let mut seen = std::collections::BTreeSet::new();
    for x in 0..w {
        let i = x as f64 / (w - 1) as f64;
        let Some(k) = nearest_by_search(i, i0, n) else { continue };
        let code = (k as f64 * 255.0 / n as f64).round() as u8;
        for row in 0..2 {
            let at = ((row * w + x) * 3) as usize;
            assert_eq!(&data[at..at + 3], &[code; 3], "x = {x}, I = {i}: level {k}");
        }
        seen.insert(code);
    }
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), [0, 64, 128, 191, 255]);
    // Linear, the ramp itself: I = x / 255 across 256 pixels is code x; the wedge's step
    // k of 10 is round(255 k / 9).
    ok(&dir, &["display", "--ramp", "--size", "256x1", "-o", "linear.png"]);
    let (_, _, _, data) = read_png(&dir.join("linear.png"));
    let expected: Vec<u8> = (0..=255u8).flat_map(|x| [x; 3]).collect();
    assert_eq!(data, expected);
    ok(&dir, &["display", "--wedge", "10", "--size", "100x1", "-o", "wedge.png"]);
    let (_, _, _, data) = read_png(&dir.join("wedge.png"));
    let step = |x: usize| (255.0 * (x / 10) as f64 / 9.0).round() as u8;
    assert_eq!(data, (0..100).flat_map(|x| [step(x); 3]).collect::<Vec<_>>());
}

#[test]
fn a_png_is_displayed_as_its_stored_intensities() {
    let dir = test_dir("png_input");
    scene_in(&dir);
    ok(&dir, &["render", "s.toml", "-o", "r.png"]);
    ok(&dir, &["display", "r.png", "-o", "same.png"]);
    let bytes = |n: &str| std::fs::read(dir.join(n)).unwrap();
    assert_eq!(bytes("same.png"), bytes("r.png"), "no flags: an 8-bit RGB image unchanged");
    // A 16-bit grey image: I = v / 65535, written as round(255 I) in R, G and B.
    let values: [u16; 4] = [0, 0x64ff, 40000, 65535];
    let file = std::fs::File::create(dir.join("g16.png")).unwrap();
    let mut encoder = png::Encoder::new(file, 4, 1);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Sixteen);
    let raw: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    encoder.write_header().unwrap().write_image_data(&raw).unwrap();
    ok(&dir, &["display", "g16.png", "-o", "g.png"]);
    let (_, _, channels, data) = read_png(&dir.join("g.png"));
    assert_eq!(channels, 3);
    let expected: Vec<u8> =
        values.iter().flat_map(|&v| [(v as f64 / 65535.0 * 255.0).round() as u8; 3]).collect();
    assert_eq!(data, expected);
}

#[test]
fn display_halftones_a_wedge_and_refuses_bad_input() {
    let dir = test_dir("display_halftone");
    ok(&dir, &["display", "--wedge", "10", "--size", "100x8", "--halftone", "3", "-o", "h.png"]);
    let (w, h, _, data) = read_png(&dir.join("h.png"));
    assert_eq!((w, h), (300, 24), "each pixel a 3 × 3 cell");
    assert!(data.iter().all(|&v| v == 0 || v == 255), "bilevel");
    // Step k of 10 has I = k / 9: each of its cells shows exactly k of its 9 dots.
    for k in 0..10 {
        let cols = (k * 30..(k + 1) * 30).map(|x| x as usize);
        let on: usize =
            cols.map(|x| (0..24).filter(|&y| data[(y * 300 + x) * 3] == 255).count()).sum();
        let mean = on as f64 / (30 * 24) as f64;
        assert!((mean - k as f64 / 9.0).abs() < 1e-9, "step {k}: {mean}");
    }
    let big = ["display", "--ramp", "--size", "4000x3000", "--halftone", "4", "-o", "x.png"];
    refused(&dir, &big, "--size with --halftone: a 4000 × 3000 image halftoned with n = 4", 1);
    refused(&dir, &["display", "--ramp", "--levels", "4", "-o", "x.png"], "--i0: is missing", 1);
    std::fs::write(dir.join("not.png"), "text").unwrap();
    refused(&dir, &["display", "not.png", "-o", "x.png"], "not.png: Invalid PNG signature", 2);
}
