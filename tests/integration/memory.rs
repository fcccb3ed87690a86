//! The memory estimate of a render (`illum::memory`, issue 12): its parts in closed form,
//! its agreement with the peak the binary measures on itself (`--stats`), and the refusal
//! of a scene over `--memory-limit`, saying what to lower, with nothing written; and
//! `illum bench --scene`, which times the same render stage by stage.

use crate::common::illum_in as illum;
use illum::memory::{self, Estimate};
use illum::scene::{self, Format, Renderer, Scene};
use std::path::{Path, PathBuf};
use std::process::Output;

/// A sphere of `segments × rings` (2·segments·(rings−1) triangles), one point light.
fn sphere_scene(renderer: &str, segments: u32, rings: u32, shadows: bool) -> String {
    format!(
        "[image]\nwidth = 64\nheight = 64\n[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n\
         fov_y = 30\n[render]\nrenderer = \"{renderer}\"\n[[lights]]\ntype = \"point\"\n\
         position = [2, 3, 4]\nshadows = {shadows}\nshadow_map_size = 2048\n\
         [materials.m]\nkd = 0.7\n[[objects]]\nprimitive = \"sphere\"\nsegments = {segments}\n\
         rings = {rings}\nmaterial = \"m\"\n"
    )
}

fn toml(text: &str) -> Result<Scene, scene::SceneError> {
    scene::parse(text, Path::new("test.toml"), Format::Toml)
}

/// A fresh, empty directory for one test.
fn test_dir(test: &str) -> PathBuf {
    crate::common::test_dir("memory", test)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_parts_are_the_counts_times_their_bytes() {
    let mut s = toml(&sphere_scene("raster", 64, 32, true)).unwrap();
    (s.image.width, s.image.height) = (300, 200);
    let triangles = 2 * 64 * 31;
    assert_eq!(s.objects[0].mesh.triangle_count(), triangles);
    let t = triangles as u64;
    // The light is outside the sphere: one perspective face of 2048².
    let texels = 2048 * 2048;
    let expected = memory::BASE_BYTES
        + memory::OBJECT_BYTES
        + t * (memory::RASTER_TRIANGLE_BYTES + memory::SHADOW_TRIANGLE_BYTES)
        + 300 * 200 * (memory::RASTER_PIXEL_BYTES + memory::OUTPUT_PIXEL_BYTES)
        + texels * (memory::MAP_TEXEL_BYTES + memory::MAP_FRAME_BYTES);
    assert_eq!(Estimate::of(&s).total(), expected);
    // Ray traced, the sphere is exact: its mesh is built (for the rasterizer), not traced.
    // With the default display stage the tracer writes the file codes (the output's
    // part) and keeps no image of intensities; with another it keeps one.
    s.render.renderer = Renderer::Raytrace;
    let pixels = 300 * 200 * memory::OUTPUT_PIXEL_BYTES;
    let base = memory::BASE_BYTES + memory::OBJECT_BYTES + pixels;
    assert_eq!(Estimate::of(&s).total(), base + t * memory::MESH_TRIANGLE_BYTES);
    s.trace.analytic = false;
    assert_eq!(Estimate::of(&s).total(), base + t * memory::TRACE_TRIANGLE_BYTES);
    s.display = ::toml::from_str("method = \"ordered\"").unwrap();
    let intensities = 300 * 200 * memory::TRACE_PIXEL_BYTES;
    let total = base + intensities + t * memory::TRACE_TRIANGLE_BYTES;
    assert_eq!(Estimate::of(&s).total(), total);
}

#[test]
fn a_cube_map_counts_six_faces_and_halftoning_enlarges_the_output() {
    // The light inside a box of planes: no narrow cone holds the geometry.
    let text = "[image]\nwidth = 100\nheight = 100\n[display]\nmethod = \"halftone\"\npattern = 4\n\
        [[lights]]\ntype = \"point\"\nposition = [0, 0.5, 0]\nshadows = true\nshadow_map_size = 256\n\
        [[objects]]\nprimitive = \"cube\"\nscale = 3\nback_faces = \"two-sided\"\n";
    let s = toml(text).unwrap();
    let parts = Estimate::of(&s).parts;
    let maps = parts.iter().find(|p| p.what.contains("shadow maps of")).unwrap();
    let texels = 6 * 256 * 256;
    let frame = 256 * 256;
    assert_eq!(maps.bytes, texels * memory::MAP_TEXEL_BYTES + frame * memory::MAP_FRAME_BYTES);
    let output = parts.iter().find(|p| p.what.contains("output image")).unwrap();
    assert_eq!(output.bytes, 400 * 400 * memory::OUTPUT_PIXEL_BYTES);
}

#[test]
fn a_scene_over_the_limit_is_refused_saying_what_to_lower() {
    let s = toml(&sphere_scene("raytrace", 1024, 512, false)).unwrap();
    let e = Estimate::of(&s);
    assert!(e.check(e.total(), "test").is_ok());
    let message = e.check(e.total() - 1, "the test's limit").unwrap_err();
    for named in ["the test's limit", "1046528 triangles", "`segments`"] {
        assert!(message.contains(named), "{named:?} not in {message}");
    }
}

/// `--stats` prints `memory: estimated … (N bytes), peak resident … (M bytes)`.
fn estimated_and_peak(stderr: &str) -> (u64, u64) {
    let line = stderr.lines().find(|l| l.starts_with("memory: estimated")).expect(stderr);
    let bytes: Vec<u64> =
        (line.split('(').skip(1)).map(|p| p.split(' ').next().unwrap().parse().unwrap()).collect();
    (bytes[0], bytes[1])
}

/// Within this factor of the measured peak either way: the per-unit figures are peaks
/// measured on larger scenes, and the allocator's behaviour varies with the sizes.
const AGREEMENT: f64 = 1.35;

#[test]
fn the_estimate_is_near_the_peak_the_binary_measures() {
    if !Path::new("/proc/self/status").exists() {
        return; // the peak is read from /proc (Linux)
    }
    let dir = test_dir("peak");
    let cases = [
        ("raster", false, "1000x1000", "trace.analytic=true"),
        ("raster", true, "600x600", "trace.analytic=true"),
        ("raytrace", false, "600x600", "trace.analytic=true"),
        ("raytrace", false, "600x600", "trace.analytic=false"),
    ];
    for (renderer, shadows, size, analytic) in cases {
        std::fs::write(dir.join("s.toml"), sphere_scene(renderer, 512, 512, shadows)).unwrap();
        let args =
            ["render", "s.toml", "--size", size, "--stats", "-o", "o.png", "--set", analytic];
        let o = illum(&dir, &args);
        assert!(o.status.success(), "{}", stderr(&o));
        let (estimated, peak) = estimated_and_peak(&stderr(&o));
        let ratio = estimated as f64 / peak as f64;
        let case = format!(
            "{renderer}, {analytic}, shadows {shadows}, {size}: {estimated} against {peak}"
        );
        eprintln!("{case}: {ratio:.2}");
        assert!((1.0 / AGREEMENT..=AGREEMENT).contains(&ratio), "{case}");
    }
}

#[test]
fn the_limit_flag_refuses_before_any_work_and_writes_nothing() {
    let dir = test_dir("refused");
    std::fs::write(dir.join("s.toml"), sphere_scene("raster", 1024, 512, true)).unwrap();
    let o = illum(&dir, &["render", "s.toml", "--memory-limit", "64M", "-o", "o.png"]);
    let text = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    for named in ["s.toml", "64 MiB", "--memory-limit", "shadow_map_size", "`segments`"] {
        assert!(text.contains(named), "{named:?} not in {text}");
    }
    assert!(!dir.join("o.png").exists());
    let o = illum(&dir, &["compare", "s.toml", "--memory-limit", "64M", "-o", "o.png"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = illum(
        &dir,
        &["render", "s.toml", "--memory-limit", "none", "--size", "32x32", "-o", "o.png"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn bad_limits_are_refused_naming_the_flag() {
    let dir = test_dir("bad_limits");
    for bad in ["lots", "-1", "0", "4X", "nan"] {
        let o = illum(&dir, &["render", "--memory-limit", bad, "-o", "o.png"]);
        let text = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{bad}: {text}");
        assert!(text.contains("--memory-limit"), "{bad}: {text}");
        assert!(!dir.join("o.png").exists());
    }
}

/// `illum bench --scene`: each stage's median and the whole, for either renderer, and
/// bad input refused.
#[test]
fn bench_scene_times_each_stage_of_either_renderer() {
    let dir = test_dir("bench_scene");
    for (renderer, stages) in [("raster", ["maps", "draw"]), ("raytrace", ["bvh", "trace"])] {
        std::fs::write(dir.join("s.toml"), sphere_scene(renderer, 16, 8, true)).unwrap();
        let o = illum(&dir, &["bench", "--scene", "s.toml", "--frames", "2", "--size", "40x30"]);
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(out.contains("40x30, 224 triangles, median of 2 frames"), "{out}");
        let ms = |stage: &str| -> f64 {
            let line = out.lines().find(|l| l.split_whitespace().next() == Some(stage));
            line.and_then(|l| l.split_whitespace().nth(1)?.parse().ok()).expect(&out)
        };
        let parts = ms(stages[0]) + ms(stages[1]) + ms("display");
        // The whole is timed around the stages, and each median is of its own frames.
        assert!(ms("ms/frame") > 0.0 && parts > 0.0, "{out}");
    }
    let o = illum(&dir, &["bench", "--scene", "missing.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing.toml"));
    let o = illum(&dir, &["bench", "--scene", "s.toml", "--filter", "phong"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// `illum bench --scene --shadow-cost`: both kinds of frame timed and their ratio; a ray
/// traced scene (which has no maps) refused.
#[test]
fn bench_shadow_cost_times_frames_with_and_without_shadows() {
    let dir = test_dir("bench_shadow_cost");
    std::fs::write(dir.join("s.toml"), sphere_scene("raster", 16, 8, true)).unwrap();
    let args = ["bench", "--scene", "s.toml", "--frames", "3", "--size", "40x30", "--shadow-cost"];
    let o = illum(&dir, &args);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", stderr(&o));
    let ms = |label: &str| -> f64 {
        let line = out.lines().find(|l| l.starts_with(label)).expect(&out);
        line.split_whitespace().rev().nth(1).and_then(|v| v.parse().ok()).expect(&out)
    };
    assert!(ms("with shadows") > 0.0 && ms("without shadows") > 0.0, "{out}");
    let added = out.lines().find(|l| l.starts_with("shadows add ")).expect(&out);
    let ratio: f64 =
        added.split("ratios ").nth(1).and_then(|r| r.split(',').next()?.parse().ok()).expect(&out);
    assert!(ratio > 0.0 && ratio.is_finite(), "{out}");
    std::fs::write(dir.join("t.toml"), sphere_scene("raytrace", 16, 8, true)).unwrap();
    let o = illum(&dir, &["bench", "--scene", "t.toml", "--frames", "1", "--shadow-cost"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--shadow-cost"), "{}", stderr(&o));
    let o = illum(&dir, &["bench", "--scene", "s.toml", "--shadow-cost", "--keep-maps"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
