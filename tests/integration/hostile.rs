//! A catalogue of bad and hostile inputs (issue 12), each run through the binary: the
//! exit code (2 bad input, 1 a failure to write), a message naming the file, line, key or
//! flag, and no file left behind (neither the output nor a temporary file). Large files
//! are sparse and devices stand in for endless ones, so every case is quick.

use crate::common::illum_in as illum;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh, empty directory for one test.
fn test_dir(test: &str) -> PathBuf {
    crate::common::test_dir("hostile", test)
}

/// The names in `dir` other than `keep`.
fn left(dir: &Path, keep: &[&str]) -> Vec<String> {
    let names = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name());
    let names = names.map(|n| n.to_string_lossy().into_owned());
    names.filter(|n| !keep.contains(&n.as_str())).collect()
}

/// Runs `args` in `dir`; asserts the exit code, that stderr holds every `named` text, and
/// that nothing but `keep` is in `dir` afterwards. Returns stderr.
fn refused(dir: &Path, args: &[&str], code: i32, named: &[&str], keep: &[&str]) -> String {
    let output = illum(dir, args);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(code), "{args:?}: {stderr}");
    for n in named {
        assert!(stderr.contains(n), "{args:?}: stderr does not name {n:?}: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert_eq!(left(dir, keep), Vec::<String>::new(), "{args:?} left files behind");
    stderr
}

const SMALL: &str = "[image]\nwidth = 16\nheight = 12\n";
const CUBE: &str = "[[objects]]\nprimitive = \"cube\"\n";

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo runs");
    assert!(status.success());
}

#[test]
fn unreadable_scene_files_are_refused_without_blocking() {
    let dir = test_dir("scene_files");
    mkfifo(&dir.join("fifo.toml"));
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.toml")).unwrap();
    std::fs::create_dir(dir.join("dir.toml")).unwrap();
    std::os::unix::fs::symlink("loop.toml", dir.join("loop.toml")).unwrap();
    std::fs::File::create(dir.join("big.json")).unwrap().set_len(17 << 20).unwrap();
    std::fs::write(dir.join("latin1.toml"), b"[image]\nwidth = 16 # caf\xe9\n").unwrap();
    let keep = ["fifo.toml", "zero.toml", "dir.toml", "loop.toml", "big.json", "latin1.toml"];
    let cases: [(&str, &[&str]); 6] = [
        ("fifo.toml", &["fifo.toml: cannot read the scene file: a FIFO", "not a regular file"]),
        ("zero.toml", &["zero.toml: cannot read the scene file: a device"]),
        ("dir.toml", &["dir.toml: cannot read the scene file: a directory"]),
        ("loop.toml", &["loop.toml: cannot read the scene file"]),
        ("big.json", &["big.json: the scene file is 17825792 bytes, more than the limit"]),
        ("latin1.toml", &["latin1.toml:2: not UTF-8 text", "byte offset 24"]),
    ];
    for (scene, named) in cases {
        refused(&dir, &["render", scene, "-o", "out.png"], 2, named, &keep);
    }
}

#[test]
fn unreadable_mesh_and_mtl_files_are_refused_naming_them() {
    let dir = test_dir("mesh_files");
    mkfifo(&dir.join("fifo.obj"));
    std::fs::File::create(dir.join("big.obj")).unwrap().set_len(513 << 20).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.mtl")).unwrap();
    write(&dir, "tri.obj", "mtllib zero.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let keep = ["fifo.obj", "big.obj", "zero.mtl", "tri.obj", "s.toml"];
    let cases: [(&str, &[&str]); 3] = [
        (
            "fifo.obj",
            &["s.toml:5: objects[0].mesh: ", "fifo.obj: cannot read the OBJ file: a FIFO"],
        ),
        ("big.obj", &["objects[0].mesh", "big.obj: the OBJ file is 537919488 bytes"]),
        ("tri.obj", &["objects[0].mesh", "zero.mtl: cannot read the MTL file: a device"]),
    ];
    for (mesh, named) in cases {
        write(&dir, "s.toml", &format!("{SMALL}[[objects]]\nmesh = \"{mesh}\"\n"));
        refused(&dir, &["render", "s.toml", "-o", "out.png"], 2, named, &keep);
    }
}

#[test]
fn totals_over_the_limits_are_refused_before_any_work() {
    let dir = test_dir("totals");
    let light = |i| {
        format!("[[lights]]\ntype = \"point\"\nposition = [{i}, 3, 0]\nshadows = true\n")
            + "shadow_map_size = 8192\n"
    };
    let lights: String = (0..3).map(light).collect();
    write(&dir, "lights.toml", &format!("{SMALL}{lights}{CUBE}"));
    let halftone =
        "[image]\nwidth = 4000\nheight = 3000\n[display]\nmethod = \"halftone\"\n\npattern = 4\n";
    write(&dir, "halftone.toml", &format!("{halftone}{CUBE}"));
    let keep = ["lights.toml", "halftone.toml"];
    let lower = "lower `shadow_map_size` or set `shadows = false`";
    refused(&dir, &["render", "lights.toml"], 2, &["lights.toml:4: lights: ", lower], &keep);
    let named = ["halftone.toml:7: display.pattern: ", "lower the halftone pattern size"];
    refused(&dir, &["render", "halftone.toml"], 2, &named, &keep);
    let flags = ["render", "--size", "4000x4000", "--halftone", "9"];
    refused(&dir, &flags, 2, &["--size with --halftone: ", "36000 × 36000"], &keep);
    let compare = ["compare", "--size", "10000x10000"];
    refused(&dir, &compare, 2, &["--size 10000x10000: ", "40000x10040"], &keep);
}

#[test]
fn an_obj_beyond_the_triangle_budget_is_refused_before_its_meshes() {
    let dir = test_dir("obj_budget");
    write(&dir, "quads.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 2 3 4\n");
    let text = "[[objects]]\nmesh = \"quads.obj\"\n";
    let options = illum::scene::Options { max_triangles: 3, meshes: None };
    let origin = dir.join("s.toml");
    let err =
        illum::scene::parse_with(text, &origin, illum::scene::Format::Toml, &options).unwrap_err();
    assert_eq!((err.line, err.key.as_deref()), (Some(2), Some("objects[0].mesh")), "{err}");
    assert!(err.message.contains("its faces make 4 triangles, more than the 3"), "{err}");
}

#[test]
fn a_face_of_too_many_corners_is_refused_naming_its_line() {
    let dir = test_dir("long_face");
    let corners: String = (0..70_000).map(|i| format!(" {}", i % 3 + 1)).collect();
    write(&dir, "long.obj", &format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf{corners}\n"));
    write(&dir, "s.toml", &format!("{SMALL}[[objects]]\nmesh = \"long.obj\"\n"));
    let named = ["s.toml:5: objects[0].mesh: ", "long.obj:4: more than 65536 values"];
    refused(&dir, &["render", "s.toml", "-o", "o.png"], 2, &named, &["long.obj", "s.toml"]);
}

#[test]
fn plot_and_level_counts_and_sizes_are_bad_input() {
    let dir = test_dir("plots");
    let many: Vec<String> = (0..33).map(|i| i.to_string()).collect();
    let many = many.join(",");
    let cases: [(&[&str], &str); 6] = [
        (&["plot", "levels", "-n", "100000000"], "-n must be in 1..=10000"),
        (&["levels", "-n", "100000000"], "-n 100000000: must be in 1..=10000"),
        (&["levels", "--plot", "x.jpg"], "x.jpg: plot output must end in .png or .svg"),
        (&["plot", "cos-power", "--size", "1x1"], "--size 1x1: out of range"),
        (&["plot", "cos-power", "--ns", &many], "--ns: at most 32 values, got 33"),
        (&["plot", "spot", "--exponents", &many], "--exponents: at most 32 values"),
    ];
    for (args, named) in cases {
        refused(&dir, args, 2, &[named], &[]);
    }
}

#[test]
fn flags_of_the_other_renderer_and_bad_counts_exit_2() {
    let dir = test_dir("renderer_flags");
    let cases: [(&[&str], &str); 6] = [
        (&["--samples", "4"], "--samples: only the ray tracer reads it"),
        (&["--max-depth", "3"], "--max-depth: only the ray tracer reads it"),
        (&["--schlick"], "--schlick: only the ray tracer"),
        (&["--samples", "0"], "--samples: must be in 1..=16, got 0"),
        (&["--renderer", "raytrace", "--scalar"], "--scalar: only the rasterizer reads it"),
        (&["--renderer", "raytrace", "--shading", "flat"], "--shading: only the rasterizer"),
    ];
    for (flags, named) in cases {
        let mut args = vec!["render", "--size", "16x12", "-o", "out.png"];
        args.extend_from_slice(flags);
        refused(&dir, &args, 2, &[named], &[]);
    }
}

#[test]
fn messages_name_the_key_in_the_formats_words() {
    let dir = test_dir("messages");
    write(&dir, "wide.toml", "[image]\nwidth = 99999999999999999999\n");
    write(&dir, "array.json", "[1, 2]\n");
    write(&dir, "image.json", "{\"image\": [1]}\n");
    write(&dir, "far.toml", &format!("{SMALL}[camera]\neye = [0, 0, 1e20]\n{CUBE}"));
    write(&dir, "fov.json", "{\"camera\": {\"fov_y\": [1]}}\n");
    let keep = ["wide.toml", "array.json", "image.json", "far.toml", "fov.json"];
    let rust = ["i128", "u32", "f32", "struct", "File"];
    let cases: [(&str, &str); 4] = [
        ("wide.toml", "wide.toml:2: image.width: "),
        ("array.json", "array.json:1: invalid type: an array, expected an object of sections"),
        ("image.json", "image.json:1: image: invalid type: array"),
        ("fov.json", "fov.json:1: camera.fov_y: invalid type: array, expected a number"),
    ];
    for (scene, named) in cases {
        let stderr = refused(&dir, &["render", scene, "-o", "o.png"], 2, &[named], &keep);
        let message = stderr.split(named).nth(1).unwrap_or_default();
        assert!(!rust.iter().any(|r| message.contains(r)), "a Rust type name: {stderr}");
    }
    let output = illum(&dir, &["render", "far.toml", "-o", "far.png"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success() && !stderr.contains("must differ"), "{stderr}");
}

#[test]
fn an_empty_scene_and_ignored_mesh_statements_warn_once_with_file_and_line() {
    let dir = test_dir("warnings");
    write(&dir, "empty.toml", SMALL);
    let output = illum(&dir, &["render", "empty.toml", "-o", "empty.png"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("warning: empty.toml: the scene has no objects"), "{stderr}");
    let obj = "mtllib m.mtl\nmtllib gone.mtl\nvp 0 0\nvp 1 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\
               usemtl red\nusemtl blue\nf 1 2 3\n";
    write(&dir, "t.obj", obj);
    write(&dir, "m.mtl", "newmtl red\nKd 1 0 0\nmap_Kd red.png\nmap_Kd red.png\n");
    write(&dir, "t.toml", &format!("{SMALL}[[objects]]\nmesh = \"t.obj\"\n"));
    let output = illum(&dir, &["render", "t.toml", "-o", "t.png"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    for warning in [
        "t.obj:3: OBJ statement `vp` is not read",
        "t.obj:9: usemtl `blue`: no MTL file defines it",
        "m.mtl:3: MTL statement `map_Kd` is not read",
        "gone.mtl: mtllib: MTL file not found",
    ] {
        assert_eq!(stderr.matches(warning).count(), 1, "{warning}: {stderr}");
    }
    assert!(!stderr.contains("`red`"), "red is defined: {stderr}");
    // A file that is no MTL at all: a few warnings, not one per line.
    let passwd: String = (0..20).map(|i| format!("user{i}:x:{i}:{i}::/home:/bin/sh\n")).collect();
    write(&dir, "passwd", &passwd);
    write(&dir, "p.obj", "mtllib passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write(&dir, "p.toml", &format!("{SMALL}[[objects]]\nmesh = \"p.obj\"\n"));
    let output = illum(&dir, &["render", "p.toml", "-o", "p.png"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert_eq!(stderr.matches("warning: ").count(), 9, "{stderr}");
    assert!(stderr.contains("passwd:1: MTL statement `user0:x:0:0::/home:/bin/sh`"), "{stderr}");
    assert!(stderr.contains("passwd: 12 more kinds of MTL statement"), "{stderr}");
}

#[test]
fn write_failures_exit_1_naming_the_file_and_leave_nothing() {
    let dir = test_dir("write_failures");
    std::os::unix::fs::symlink("/dev/full", dir.join("full.png")).unwrap();
    let named = ["full.png: cannot write: No space left on device"];
    refused(&dir, &["render", "--size", "16x12", "-o", "full.png"], 1, &named, &["full.png"]);
    assert!(std::fs::symlink_metadata(dir.join("full.png")).unwrap().is_symlink());
    // A device is written, not replaced: /dev/null takes the image and stays a device.
    std::os::unix::fs::symlink("/dev/null", dir.join("null.png")).unwrap();
    let output = illum(&dir, &["render", "--size", "16x12", "-o", "null.png"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(std::fs::symlink_metadata(dir.join("null.png")).unwrap().is_symlink());
    std::fs::remove_file(dir.join("null.png")).unwrap();
    // A file-size limit (SIGXFSZ is ignored: the write fails instead of killing illum).
    let illum = env!("CARGO_BIN_EXE_illum");
    let script = format!("ulimit -f 1; exec {illum} render --size 256x256 -o big.png");
    let output = Command::new("sh").current_dir(&dir).args(["-c", &script]).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("big.png: cannot write: File too large"), "{stderr}");
    assert_eq!(left(&dir, &["full.png"]), Vec::<String>::new());
}

#[test]
fn a_249_character_output_name_works() {
    let dir = test_dir("long_name");
    let name = format!("{}.png", "n".repeat(245));
    assert_eq!(name.len(), 249);
    let output = illum(&dir, &["render", "--size", "16x12", "-o", &name]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(left(&dir, &[&name]), Vec::<String>::new());
}

#[test]
fn a_signal_while_writing_removes_the_temporary_file() {
    for signal in ["TERM", "INT"] {
        let dir = test_dir(&format!("signal_{signal}"));
        // Halftoning makes a small render a 4000 × 4000 image, long enough to encode.
        let args = ["render", "--size", "500x500", "--halftone", "8", "--grey", "-o", "big.png"];
        let mut child = Command::new(env!("CARGO_BIN_EXE_illum"))
            .current_dir(&dir)
            .args(args)
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let started = std::time::Instant::now();
        while left(&dir, &[]).is_empty() && started.elapsed().as_secs() < 30 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let tmp = left(&dir, &[]);
        assert!(tmp.iter().all(|n| n.starts_with(".illum-") && n.ends_with(".tmp")), "{tmp:?}");
        let pid = child.id().to_string();
        assert!(Command::new("kill")
            .args([&format!("-{signal}"), &pid])
            .status()
            .unwrap()
            .success());
        let status = child.wait().unwrap();
        assert!(!status.success(), "SIG{signal}: illum finished first ({tmp:?})");
        assert_eq!(left(&dir, &[]), Vec::<String>::new(), "SIG{signal} left files");
    }
}
