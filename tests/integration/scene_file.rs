//! Scene files read from disk with `illum::scene::load`: every `[trace]` and `[display]`
//! key as the `Scene` holds it (and its default), an object's `translate`/`rotate`/`scale`
//! against the closed-form transform of a primitive's vertices, `mesh = "…"` resolved
//! against the scene file's directory, and errors naming `FILE:LINE: KEY` for bad values
//! in each of those sections.
//!
//! Each test writes its files into its own directory under `CARGO_TARGET_TMPDIR`.

use glam::Vec3;
use illum::display::{BlackLevel, DisplaySpec, MethodKind, TransferKind};
use illum::scene::{load, Scene, TraceSettings};
use std::path::{Path, PathBuf};

/// A fresh, empty directory for one test.
fn test_dir(test: &str) -> PathBuf {
    crate::common::test_dir("scene_file", test)
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

/// Writes `text` to `dir/name` and loads it.
fn load_ok(dir: &Path, name: &str, text: &str) -> Scene {
    let path = write(&dir.join(name), text);
    load(&path).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Writes `text` to `dir/name`, which must fail to load; the path and the message.
fn load_err(dir: &Path, name: &str, text: &str) -> (PathBuf, String) {
    let path = write(&dir.join(name), text);
    match load(&path) {
        Ok(_) => panic!("accepted a bad scene:\n{text}"),
        Err(e) => (path, e.to_string()),
    }
}

/// `FILE:LINE: KEY: `, LINE being the line of `text` that holds `needle`.
fn located(path: &Path, text: &str, needle: &str, key: &str) -> String {
    let line = text.lines().position(|l| l.contains(needle)).expect("the needle") + 1;
    format!("{}:{line}: {key}: ", path.display())
}

// ---- [trace] ----

#[test]
fn every_trace_key_is_read() {
    let dir = test_dir("every_trace_key_is_read");
    let text =
        "[trace]\nmax_depth = 3\nsamples = 4\nfrosted_samples = 40\nschlick = true\nanalytic = false\n";
    let scene = load_ok(&dir, "trace.toml", text);
    let want = TraceSettings {
        max_depth: 3,
        samples: 4,
        frosted_samples: 40,
        schlick: true,
        analytic: false,
        ..TraceSettings::DEFAULT
    };
    assert_eq!(scene.trace, want);
}

#[test]
fn each_absent_trace_key_takes_its_documented_default() {
    // docs/scene-format.md: max_depth 8, samples 1, frosted_samples 16, schlick false,
    // analytic true.
    let dir = test_dir("each_absent_trace_key_takes_its_documented_default");
    let default = TraceSettings {
        max_depth: 8,
        samples: 1,
        frosted_samples: 16,
        schlick: false,
        analytic: true,
        ..TraceSettings::DEFAULT
    };
    assert_eq!(load_ok(&dir, "none.toml", "").trace, default, "no [trace] table");
    assert_eq!(load_ok(&dir, "empty.toml", "[trace]\n").trace, default, "an empty [trace]");
    let one_key = [
        ("max_depth = 0", TraceSettings { max_depth: 0, ..default }),
        ("samples = 16", TraceSettings { samples: 16, ..default }),
        ("frosted_samples = 1024", TraceSettings { frosted_samples: 1024, ..default }),
        ("schlick = true", TraceSettings { schlick: true, ..default }),
        ("analytic = false", TraceSettings { analytic: false, ..default }),
    ];
    for (i, (key, want)) in one_key.into_iter().enumerate() {
        let scene = load_ok(&dir, &format!("one{i}.toml"), &format!("[trace]\n{key}\n"));
        assert_eq!(scene.trace, want, "only {key}");
    }
}

#[test]
fn trace_values_at_the_ends_of_their_ranges_are_accepted() {
    let dir = test_dir("trace_values_at_the_ends_of_their_ranges_are_accepted");
    let low = "[trace]\nmax_depth = 0\nsamples = 1\nfrosted_samples = 1\nschlick = false\n";
    let want = TraceSettings {
        max_depth: 0,
        samples: 1,
        frosted_samples: 1,
        schlick: false,
        ..TraceSettings::DEFAULT
    };
    assert_eq!(load_ok(&dir, "low.toml", low).trace, want);
    let high = "[trace]\nmax_depth = 64\nsamples = 16\nfrosted_samples = 1024\n";
    let want = TraceSettings {
        max_depth: 64,
        samples: 16,
        frosted_samples: 1024,
        schlick: false,
        ..TraceSettings::DEFAULT
    };
    assert_eq!(load_ok(&dir, "high.toml", high).trace, want);
}

#[test]
fn bad_trace_values_name_file_line_and_key() {
    let dir = test_dir("bad_trace_values_name_file_line_and_key");
    let cases = [
        ("max_depth = 65", "trace.max_depth", "must be in 0..=64, got 65"),
        ("samples = 0", "trace.samples", "must be in 1..=16, got 0"),
        ("samples = 17", "trace.samples", "must be in 1..=16, got 17"),
        ("frosted_samples = 0", "trace.frosted_samples", "must be in 1..=1024, got 0"),
        ("frosted_samples = 1025", "trace.frosted_samples", "must be in 1..=1024, got 1025"),
        ("max_depth = -1", "trace.max_depth", "invalid value: integer `-1`"),
        ("schlick = \"yes\"", "trace.schlick", "invalid type: string \"yes\""),
        ("depth = 3", "trace.depth", "unknown key"),
    ];
    for (i, (bad, key, what)) in cases.into_iter().enumerate() {
        // The bad key on line 6, after a valid one, so that the line is the key's own.
        let text = format!("[image]\nwidth = 8\nheight = 8\n\n[trace]\n{bad}\n");
        let (path, e) = load_err(&dir, &format!("bad{i}.toml"), &text);
        let prefix = located(&path, &text, bad, key);
        assert!(e.starts_with(&format!("{prefix}{what}")), "{bad}: got {e}\nwant {prefix}{what}");
    }
}

// ---- [display] ----

/// The `[display]` table `body` as the loaded scene holds it.
fn display_of(dir: &Path, name: &str, body: &str) -> DisplaySpec {
    load_ok(dir, name, &format!("[display]\n{body}\n")).display
}

/// The documented defaults, spelled out (not `DisplaySpec::default()`, which could drift).
fn display_default() -> DisplaySpec {
    DisplaySpec {
        transfer: TransferKind::Linear,
        gamma: None,
        levels: None,
        i0: None,
        method: MethodKind::None,
        pattern: None,
        bayer: None,
        serpentine: false,
        output_levels: None,
        grey: false,
    }
}

#[test]
fn an_absent_display_table_is_the_linear_default() {
    let dir = test_dir("an_absent_display_table_is_the_linear_default");
    assert_eq!(load_ok(&dir, "none.toml", "").display, display_default());
    assert_eq!(display_of(&dir, "empty.toml", ""), display_default());
    let explicit = "transfer = \"linear\"\nmethod = \"none\"\nserpentine = false\ngrey = false";
    assert_eq!(display_of(&dir, "explicit.toml", explicit), display_default());
}

#[test]
fn gamma_ordered_output_levels_and_grey_are_read() {
    let dir = test_dir("gamma_ordered_output_levels_and_grey_are_read");
    let body = "transfer = \"gamma\"\ngamma = 2.2\nmethod = \"ordered\"\nbayer = 8\n\
                output_levels = 4\ngrey = true";
    let want = DisplaySpec {
        transfer: TransferKind::Gamma,
        gamma: Some(2.2),
        method: MethodKind::Ordered,
        bayer: Some(8),
        output_levels: Some(4),
        grey: true,
        ..display_default()
    };
    assert_eq!(display_of(&dir, "gamma.toml", body), want);
}

#[test]
fn levels_i0_and_halftone_pattern_are_read() {
    let dir = test_dir("levels_i0_and_halftone_pattern_are_read");
    let body = "transfer = \"levels\"\nlevels = 8\ni0 = [0.01, 0.02, 0.03]\n\
                method = \"halftone\"\npattern = 5";
    let want = DisplaySpec {
        transfer: TransferKind::Levels,
        levels: Some(8),
        i0: Some(BlackLevel::PerChannel([0.01, 0.02, 0.03])),
        method: MethodKind::Halftone,
        pattern: Some(5),
        ..display_default()
    };
    assert_eq!(display_of(&dir, "levels.toml", body), want);
    let body = "transfer = \"levels\"\nlevels = 255\ni0 = 0.005";
    let want = DisplaySpec {
        transfer: TransferKind::Levels,
        levels: Some(255),
        i0: Some(BlackLevel::One(0.005)),
        ..display_default()
    };
    assert_eq!(display_of(&dir, "one-i0.toml", body), want);
}

#[test]
fn srgb_and_the_error_diffusion_methods_are_read() {
    let dir = test_dir("srgb_and_the_error_diffusion_methods_are_read");
    let body = "transfer = \"srgb\"\nmethod = \"floyd-steinberg\"\nserpentine = true\n\
                output_levels = 3";
    let want = DisplaySpec {
        transfer: TransferKind::Srgb,
        method: MethodKind::FloydSteinberg,
        serpentine: true,
        output_levels: Some(3),
        ..display_default()
    };
    assert_eq!(display_of(&dir, "srgb.toml", body), want);
    for (i, (name, kind)) in [
        ("jarvis", MethodKind::Jarvis),
        ("jjn", MethodKind::Jarvis),
        ("stucki", MethodKind::Stucki),
        ("halftone", MethodKind::Halftone),
        ("ordered", MethodKind::Ordered),
    ]
    .into_iter()
    .enumerate()
    {
        let spec = display_of(&dir, &format!("method{i}.toml"), &format!("method = \"{name}\""));
        assert_eq!(spec, DisplaySpec { method: kind, ..display_default() }, "method = {name}");
    }
}

#[test]
fn trace_and_display_read_the_same_from_json() {
    let dir = test_dir("trace_and_display_read_the_same_from_json");
    let toml = "[trace]\nmax_depth = 2\nsamples = 3\nfrosted_samples = 5\nschlick = true\n\n\
                [display]\ntransfer = \"gamma\"\ngamma = 1.8\nmethod = \"stucki\"\n\
                serpentine = true\ngrey = true\n";
    let json = r#"{
  "trace": {"max_depth": 2, "samples": 3, "frosted_samples": 5, "schlick": true},
  "display": {
    "transfer": "gamma", "gamma": 1.8, "method": "stucki", "serpentine": true, "grey": true
  }
}"#;
    let (from_toml, from_json) = (load_ok(&dir, "s.toml", toml), load_ok(&dir, "s.json", json));
    let want = TraceSettings {
        max_depth: 2,
        samples: 3,
        frosted_samples: 5,
        schlick: true,
        ..TraceSettings::DEFAULT
    };
    assert_eq!((from_toml.trace, from_json.trace), (want, want));
    assert_eq!(from_toml.display, from_json.display);
    assert_eq!(from_json.display.method, MethodKind::Stucki);
}

#[test]
fn bad_display_types_name_file_line_and_key() {
    let dir = test_dir("bad_display_types_name_file_line_and_key");
    let cases = [
        ("grey = \"yes\"", "display.grey", "invalid type: string \"yes\""),
        ("transfer = \"gama\"", "display.transfer", "unknown variant `gama`"),
        ("method = \"dots\"", "display.method", "unknown variant `dots`"),
        ("levels = -3", "display.levels", "invalid value: integer `-3`"),
        ("i0 = \"dark\"", "display.i0", "a number or three numbers"),
        ("colour = 1", "display.colour", "unknown key"),
    ];
    for (i, (bad, key, what)) in cases.into_iter().enumerate() {
        let text = format!("[image]\nwidth = 8\n\n[display]\nserpentine = false\n{bad}\n");
        let (path, e) = load_err(&dir, &format!("bad{i}.toml"), &text);
        let prefix = located(&path, &text, bad, key);
        assert!(e.starts_with(&prefix), "{bad}: got {e}\nwant {prefix}…");
        assert!(e.contains(what), "{bad}: got {e}\nwant …{what}");
    }
}

/// Values of the right type that the display stage rejects (out of range, or a key of
/// another transfer or method), and the key each names.
const BAD_DISPLAY_VALUES: [(&str, &str, &str); 7] = [
    ("transfer = \"gamma\"\ngamma = -1", "gamma = -1", "display.gamma"),
    ("transfer = \"levels\"\ni0 = 0.01\nlevels = 300", "levels = 300", "display.levels"),
    ("transfer = \"levels\"\nlevels = 8\ni0 = 1.5", "i0 = 1.5", "display.i0"),
    ("method = \"halftone\"\npattern = 40", "pattern = 40", "display.pattern"),
    ("method = \"ordered\"\nbayer = 3", "bayer = 3", "display.bayer"),
    ("method = \"stucki\"\noutput_levels = 1", "output_levels = 1", "display.output_levels"),
    ("method = \"none\"\nbayer = 4", "bayer = 4", "display.bayer"),
];

#[test]
fn bad_display_values_name_the_file_and_the_key() {
    let dir = test_dir("bad_display_values_name_the_file_and_the_key");
    for (i, (body, bad, key)) in BAD_DISPLAY_VALUES.into_iter().enumerate() {
        let text = format!("[image]\nwidth = 8\n\n[display]\n{body}\n");
        let (path, e) = load_err(&dir, &format!("bad{i}.toml"), &text);
        assert!(e.starts_with(&format!("{}:", path.display())), "{bad}: {e}");
        assert!(e.contains(key), "{bad}: the key is not named: {e}");
        // A range error names the value; a key given where it does not apply (the last
        // case) is wrong whatever its value, and says where it applies instead.
        let value = bad.split(" = ").nth(1).unwrap();
        let named = e.contains(&format!("got {value}")) || e.contains("applies only with");
        assert!(named, "{bad}: the value is not named: {e}");
    }
}

/// These errors give the bad key's own line and path, as every other section does
/// (docs/scene-format.md, "Errors"); they gave the `[display]` header's line once.
#[test]
fn bad_display_values_name_the_line_of_the_key() {
    let dir = test_dir("bad_display_values_name_the_line_of_the_key");
    for (i, (body, bad, key)) in BAD_DISPLAY_VALUES.into_iter().enumerate() {
        let text = format!("[image]\nwidth = 8\n\n[display]\n{body}\n");
        let (path, e) = load_err(&dir, &format!("bad{i}.toml"), &text);
        let prefix = located(&path, &text, bad, key);
        assert!(e.starts_with(&prefix), "{bad}: got {e}\nwant {prefix}…");
    }
}

// ---- transforms ----

type M3 = [[f64; 3]; 3];

/// The rotation by `degrees` about axis 0 (X), 1 (Y) or 2 (Z), counter-clockwise looking
/// down the axis toward the origin (the right-hand rule).
fn rotation(axis: usize, degrees: f64) -> M3 {
    let (s, c) = degrees.to_radians().sin_cos();
    match axis {
        0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
        _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
    }
}

fn apply(m: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// A transform as the docs give it, `M = T · R_z · R_y · R_x · S` for `order = [0, 1, 2]`:
/// scaled, rotated about the axes in `order` (first applied first), translated. With
/// `scale_last` the scaling comes after the rotations instead (a wrong order, for checking
/// that the test tells them apart).
struct Transform {
    scale: [f64; 3],
    rotate: [f64; 3],
    translate: [f64; 3],
    order: [usize; 3],
    scale_last: bool,
}

impl Transform {
    fn rotate(&self, mut v: [f64; 3]) -> [f64; 3] {
        for axis in self.order {
            v = apply(&rotation(axis, self.rotate[axis]), v);
        }
        v
    }

    fn point(&self, p: Vec3) -> [f64; 3] {
        let p = p.to_array().map(f64::from);
        let scale = |v: [f64; 3]| [0, 1, 2].map(|k| v[k] * self.scale[k]);
        let q = if self.scale_last { scale(self.rotate(p)) } else { self.rotate(scale(p)) };
        [0, 1, 2].map(|k| q[k] + self.translate[k])
    }

    /// Normals by the inverse transpose, `R S⁻¹`, normalised.
    fn normal(&self, n: Vec3) -> [f64; 3] {
        let n = n.to_array().map(f64::from);
        let m = self.rotate([0, 1, 2].map(|k| n[k] / self.scale[k]));
        let length = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
        m.map(|c| c / length)
    }
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn f64s(v: Vec3) -> [f64; 3] {
    v.to_array().map(f64::from)
}

const TRANSFORM_KEYS: &str = "scale = [2, 0.5, 1.5]\nrotate = [30, 50, 70]\ntranslate = [1, -2, 3]";

fn documented_transform() -> Transform {
    Transform {
        scale: [2.0, 0.5, 1.5],
        rotate: [30.0, 50.0, 70.0],
        translate: [1.0, -2.0, 3.0],
        order: [0, 1, 2],
        scale_last: false,
    }
}

#[test]
fn an_objects_transform_is_scale_then_rotate_x_y_z_then_translate() {
    // docs/scene-format.md: M = T · R_z · R_y · R_x · S, each rotation right-handed about
    // the world origin. A cube's 24 vertices (flat faces) and their face normals, loaded
    // without and with the transform, against that closed form in f64.
    let dir = test_dir("an_objects_transform_is_scale_then_rotate_x_y_z_then_translate");
    let cube = "[[objects]]\nprimitive = \"cube\"\n";
    let plain = load_ok(&dir, "plain.toml", cube).objects.remove(0).mesh;
    let placed = load_ok(&dir, "placed.toml", &format!("{cube}{TRANSFORM_KEYS}\n"));
    let placed = &placed.objects[0].mesh;
    assert_eq!(placed.positions.len(), plain.positions.len());
    let m = documented_transform();
    // f32 positions of size ≤ 5 after about ten roundings: 10⁻⁵ is a few hundred ulps.
    for (i, (p, q)) in plain.positions.iter().zip(&placed.positions).enumerate() {
        let want = m.point(*p);
        assert!(distance(want, f64s(*q)) < 1e-5, "vertex {i}: {p} -> {q}, want {want:?}");
    }
    for (i, (n, q)) in plain.normals.iter().zip(&placed.normals).enumerate() {
        let want = m.normal(*n);
        assert!(distance(want, f64s(*q)) < 1e-5, "normal {i}: {n} -> {q}, want {want:?}");
    }
    // The angles tell the orders apart: every other order of the three rotations, and
    // scaling after rotating, moves some vertex by more than 0.5.
    let others = [[0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let wrong = others
        .map(|order| Transform { order, ..documented_transform() })
        .into_iter()
        .chain([Transform { scale_last: true, ..documented_transform() }]);
    for w in wrong {
        let moved = plain.positions.iter().map(|p| distance(w.point(*p), m.point(*p)));
        let most = moved.fold(0.0, f64::max);
        assert!(most > 0.5, "order {:?} (scale last: {}) is not told apart", w.order, w.scale_last);
    }
}

#[test]
fn each_rotation_turns_counter_clockwise_about_its_axis() {
    // Right-handed, by 90°: about X, (x, y, z) -> (x, −z, y), taking +Y to +Z; about Y,
    // (z, y, −x), taking +Z to +X; about Z, (−y, x, z), taking +X to +Y. Checked vertex by
    // vertex on a cube, independently of the matrices above.
    let dir = test_dir("each_rotation_turns_counter_clockwise_about_its_axis");
    let cube = "[[objects]]\nprimitive = \"cube\"\n";
    let plain = load_ok(&dir, "plain.toml", cube).objects.remove(0).mesh;
    type Turn = fn(Vec3) -> Vec3;
    let turns: [(&str, Turn); 3] = [
        ("[90, 0, 0]", |p| Vec3::new(p.x, -p.z, p.y)),
        ("[0, 90, 0]", |p| Vec3::new(p.z, p.y, -p.x)),
        ("[0, 0, 90]", |p| Vec3::new(-p.y, p.x, p.z)),
    ];
    for (i, (rotate, turn)) in turns.into_iter().enumerate() {
        let text = format!("{cube}rotate = {rotate}\n");
        let scene = load_ok(&dir, &format!("r{i}.toml"), &text);
        let mesh = &scene.objects[0].mesh;
        for (p, q) in plain.positions.iter().zip(&mesh.positions) {
            let want = turn(*p);
            assert!((*q - want).length() < 1e-6, "rotate = {rotate}: {p} -> {q}, want {want}");
        }
        for (n, q) in plain.normals.iter().zip(&mesh.normals) {
            let want = turn(*n);
            assert!((*q - want).length() < 1e-6, "rotate = {rotate}: normal {n} -> {q}");
        }
    }
}

#[test]
fn bad_transforms_name_file_line_and_key() {
    let dir = test_dir("bad_transforms_name_file_line_and_key");
    let cases = [
        ("rotate = [0, nan, 0]", "objects[1].rotate", "must be finite, got [0, NaN, 0]"),
        ("rotate = \"x\"", "objects[1].rotate", "invalid type: string \"x\""),
        ("translate = [1, inf, 2]", "objects[1].translate", "must be finite, got [1, inf, 2]"),
        ("translate = [1, 2]", "objects[1].translate", "invalid length 2"),
        ("scale = [1, 0, 1]", "objects[1].scale", "must be finite and non-zero, got [1, 0, 1]"),
        ("scale = 0", "objects[1].scale", "must be finite and non-zero, got 0"),
    ];
    for (i, (bad, key, what)) in cases.into_iter().enumerate() {
        let text = format!(
            "[[objects]]\nprimitive = \"cube\"\n\n[[objects]]\nprimitive = \"sphere\"\n{bad}\n"
        );
        let (path, e) = load_err(&dir, &format!("bad{i}.toml"), &text);
        let prefix = located(&path, &text, bad, key);
        assert!(e.starts_with(&format!("{prefix}{what}")), "{bad}: got {e}\nwant {prefix}{what}");
    }
}

// ---- mesh files ----

const QUAD_OBJ: &str =
    "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl tinted\nf 1 2 3 4\n";
const QUAD_MTL: &str = "newmtl tinted\nKa 0.05 0.05 0.05\nKd 0.1 0.2 0.3\nKs 0 0 0\n";
const TRIANGLE_OBJ: &str = "v 0 0 0\nv 2 0 0\nv 0 3 0\nf 1 2 3\n";

#[test]
fn mesh_paths_resolve_against_the_scene_files_directory() {
    // Neither path exists relative to the working directory (the package root), so only
    // resolving against the scene file's directory finds them; the OBJ's `mtllib` resolves
    // against the OBJ's own directory.
    let dir = test_dir("mesh_paths_resolve_against_the_scene_files_directory");
    write(&dir.join("scenes/local/quad.obj"), QUAD_OBJ);
    write(&dir.join("scenes/local/quad.mtl"), QUAD_MTL);
    write(&dir.join("shared/triangle.obj"), TRIANGLE_OBJ);
    let text = "[[objects]]\nmesh = \"local/quad.obj\"\n\n\
                [[objects]]\nmesh = \"../shared/triangle.obj\"\ntranslate = [0, 0, -2]\n";
    let scene = load_ok(&dir.join("scenes"), "s.toml", text);
    assert_eq!(scene.objects.len(), 2);
    let quad = &scene.objects[0];
    assert_eq!(quad.mesh.positions, [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y]);
    assert_eq!((quad.mesh.polygons.len(), quad.mesh.triangle_count()), (1, 2));
    let material = &scene.materials[quad.material];
    assert_eq!(material.k_d, Vec3::new(0.1, 0.2, 0.3), "the MTL's Kd");
    let triangle = &scene.objects[1].mesh;
    let want = [Vec3::new(0.0, 0.0, -2.0), Vec3::new(2.0, 0.0, -2.0), Vec3::new(0.0, 3.0, -2.0)];
    assert_eq!(triangle.positions, want);
}

#[test]
fn a_shipped_obj_copied_beside_the_scene_loads_as_the_original() {
    // tinyobjloader's `d`/`Tr` test (models/mtl-tests) and its MTL, copied into the
    // scene's directory, against the original named by its absolute path.
    let dir = test_dir("a_shipped_obj_copied_beside_the_scene_loads_as_the_original");
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/mtl-tests");
    for file in ["tr-and-d-issue-43.obj", "tr-and-d-issue-43.mtl"] {
        std::fs::create_dir_all(dir.join("m")).unwrap();
        std::fs::copy(models.join(file), dir.join("m").join(file)).unwrap();
    }
    let copy = load_ok(&dir, "copy.toml", "[[objects]]\nmesh = \"m/tr-and-d-issue-43.obj\"\n");
    let original = models.join("tr-and-d-issue-43.obj");
    let text = format!("[[objects]]\nmesh = {:?}\n", original.display().to_string());
    let original = load_ok(&dir, "original.toml", &text);
    assert!(copy.objects.len() >= 2, "one object per material part");
    assert_eq!(copy.objects, original.objects);
    assert_eq!(copy.materials, original.materials);
}

#[test]
fn bad_meshes_name_file_line_and_key() {
    let dir = test_dir("bad_meshes_name_file_line_and_key");
    write(&dir.join("meshes/bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    write(&dir.join("meshes/triangle.obj"), TRIANGLE_OBJ);
    let meshes = dir.join("meshes");
    let cases = [
        (
            "mesh = \"meshes/missing.obj\"",
            "objects[0].mesh",
            format!("{}: cannot read", meshes.join("missing.obj").display()),
        ),
        (
            "mesh = \"meshes/bad.obj\"",
            "objects[0].mesh",
            format!("{}:4: ", meshes.join("bad.obj").display()),
        ),
        ("mesh = 5", "objects[0].mesh", "invalid type: integer `5`".to_string()),
    ];
    for (i, (bad, key, what)) in cases.into_iter().enumerate() {
        let text = format!("[image]\nwidth = 8\n\n[[objects]]\n{bad}\n");
        let (path, e) = load_err(&dir, &format!("bad{i}.toml"), &text);
        let prefix = located(&path, &text, bad, key);
        assert!(e.starts_with(&format!("{prefix}{what}")), "{bad}: got {e}\nwant {prefix}{what}");
    }
    let text = "[[objects]]\nmesh = \"meshes/triangle.obj\"\nsegments = 8\n";
    let (path, e) = load_err(&dir, "parameter.toml", text);
    let prefix = located(&path, text, "segments", "objects[0].segments");
    assert!(e.starts_with(&format!("{prefix}not a parameter of a mesh file")), "{e}");
}

// ---- vectors ----

/// A vector key holds exactly its numbers, in TOML as in JSON: extra elements are an
/// error naming the file, line and key (TOML used to ignore them).
#[test]
fn a_vector_has_exactly_its_length() {
    let dir = test_dir("vector_length");
    let cases = [
        ("[camera]\neye = [0, 1, 4, \"junk\", {a = 1}]\n", "eye = ", "camera.eye"),
        ("[camera]\ntarget = [0, 0, 0, 0]\n", "target = ", "camera.target"),
        ("[camera]\nup = [0, 1]\n", "up = ", "camera.up"),
        (
            "[[lights]]\ntype = \"point\"\nposition = [0, 1, 2]\nattenuation = [1, 0, 0, -5]\n",
            "attenuation = ",
            "lights[0].attenuation",
        ),
        (
            "[[lights]]\ntype = \"spot\"\nposition = [0, 1, 2]\ndirection = [0, -1, 0]\n\
             flaps = { x = [-1, 1, 2] }\n",
            "flaps = ",
            "lights[0].flaps.x",
        ),
        (
            "[[objects]]\nprimitive = \"cube\"\ntranslate = [1, 2, 3, 4]\n",
            "translate = ",
            "objects[0].translate",
        ),
    ];
    for (i, (text, needle, key)) in cases.iter().enumerate() {
        let (path, message) = load_err(&dir, &format!("v{i}.toml"), text);
        let at = located(&path, text, needle, key);
        assert!(message.starts_with(&at), "{message}\nexpected it to start with {at}");
        assert!(message.contains("an array of"), "{message}");
    }
    let json = r#"{"camera": {"eye": [0, 1, 4, 5]}}"#;
    let (_, message) = load_err(&dir, "v.json", json);
    assert!(message.contains("camera.eye") && message.contains("an array of 3"), "{message}");
    // The right lengths still load.
    load_ok(&dir, "ok.toml", "[camera]\neye = [0, 1, 4]\n[[lights]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\nflaps = { x = [-1, 1] }\n");
}
