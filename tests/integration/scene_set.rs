//! `--set KEY=VALUE` in the library (`scene::parse_with_sets`): a set value gives exactly
//! the scene of the file edited to hold it, in TOML and JSON; a path to nothing is an
//! error naming it and what is there; a bad value fails the key's own check, reported
//! as the flag's (no line), while the file's own errors keep their lines.

use illum::scene::{parse, parse_with_sets, Format, Options, Scene, SceneError, Set};
use std::path::Path;

const SCENE: &str = r#"
[image]
width = 32
height = 24

[[lights]]
type = "point"
position = [0, 4, 4]
intensity = 0.8

[materials.red]
kd = [0.8, 0.1, 0.1]
ks = 0.5
ns = 10

[materials.floor]
kd = 0.5

[[objects]]
name = "ball"
primitive = "sphere"
segments = 8
rings = 4
material = "red"

[[objects]]
primitive = "plane"
material = "floor"
translate = [0, -1, 0]
"#;

fn with_sets(text: &str, format: Format, sets: &[&str]) -> Result<Scene, SceneError> {
    let sets: Vec<Set> = sets.iter().map(|s| Set::parse(s).unwrap()).collect();
    let origin = Path::new("x.toml");
    parse_with_sets(text, origin, format, &Options::default(), &sets).map(|(scene, _)| scene)
}

fn edited(from: &str, to: &str) -> Scene {
    assert!(SCENE.contains(from), "{from}");
    parse(&SCENE.replacen(from, to, 1), Path::new("x.toml"), Format::Toml).unwrap()
}

fn message(sets: &[&str]) -> String {
    with_sets(SCENE, Format::Toml, sets).expect_err("refused").to_string()
}

#[test]
fn a_set_value_is_the_file_edited() {
    let cases = [
        ("materials.red.ns=20", "ns = 10", "ns = 20"),
        ("lights[0].intensity=[1, 0, 0]", "intensity = 0.8", "intensity = [1, 0, 0]"),
        ("lights.0.intensity=0.3", "intensity = 0.8", "intensity = 0.3"),
        ("objects.ball.shading=flat", "name = \"ball\"", "name = \"ball\"\nshading = \"flat\""),
        ("objects[1].translate=[0, -2, 0]", "translate = [0, -1, 0]", "translate = [0, -2, 0]"),
        ("image.width=40", "width = 32", "width = 40"),
        ("render.shading=\"gouraud\"", "[image]", "[render]\nshading = \"gouraud\"\n[image]"),
    ];
    let plain = parse(SCENE, Path::new("x.toml"), Format::Toml).unwrap();
    for (set, from, to) in cases {
        let scene = with_sets(SCENE, Format::Toml, &[set]).unwrap();
        assert_eq!(scene, edited(from, to), "{set}");
        assert_ne!(scene, plain, "{set} changed nothing");
    }
}

#[test]
fn sets_apply_in_order_and_make_missing_sections() {
    let sets = ["display.transfer=gamma", "display.gamma=1.8", "display.gamma=2.2"];
    let scene = with_sets(SCENE, Format::Toml, &sets).unwrap();
    let text = format!("{SCENE}\n[display]\ntransfer = \"gamma\"\ngamma = 2.2\n");
    assert_eq!(scene, parse(&text, Path::new("x.toml"), Format::Toml).unwrap());
}

#[test]
fn a_set_works_on_json_too() {
    let json = r#"{"image": {"width": 32, "height": 24, "background": null},
      "lights": [{"type": "point", "position": [0, 4, 4], "intensity": 0.8}],
      "materials": {"red": {"kd": [0.8, 0.1, 0.1], "ks": 0.5, "ns": 10}, "floor": {"kd": 0.5}},
      "objects": [{"name": "ball", "primitive": "sphere", "segments": 8, "rings": 4, "material": "red"},
                  {"primitive": "plane", "material": "floor", "translate": [0, -1, 0]}]}"#;
    let from_json = with_sets(json, Format::Json, &["materials.red.ns=20"]).unwrap();
    assert_eq!(from_json, edited("ns = 10", "ns = 20"));
}

#[test]
fn a_path_to_nothing_names_it_and_what_is_there() {
    let cases = [
        (
            "materials.rde.ns=5",
            "--set materials.rde.ns=5: no material named `rde`; materials are: floor, red",
        ),
        (
            "materials.red.nss=5",
            "--set materials.red.nss=5: materials.red has no key `nss`; its keys are: ka, kd, ks,",
        ),
        (
            "lights[3].cone=5",
            "--set lights[3].cone=5: no light 3; the scene has 1 lights, lights[0] to lights[0]",
        ),
        ("objects.bal.shading=flat", "no object named `bal`; objects are: 0 (ball), 1"),
        ("camra.fov_y=30", "no section `camra`; the sections are: image, camera,"),
        ("camera.fov_y.x=30", "camera.fov_y holds a value, not a table of keys"),
        ("materials.red=5", "name a key of materials.red:"),
    ];
    for (set, needle) in cases {
        let m = message(&[set]);
        assert!(m.contains(needle), "{set}: {m:?} does not say {needle:?}");
    }
}

#[test]
fn a_bad_value_is_the_flags_error_not_a_lines() {
    let e = with_sets(SCENE, Format::Toml, &["materials.red.ns=-1"]).unwrap_err();
    assert_eq!(e.line, None);
    assert_eq!(
        e.to_string(),
        "--set materials.red.ns=-1: materials.red.ns: must not be negative, got -1"
    );
    let cases = [
        (
            "materials.red.ns=\"x\"",
            "--set materials.red.ns=\"x\": materials.red.ns: invalid type: string \"x\"",
        ),
        (
            "lights[0].position=[0, 1]",
            "--set lights[0].position=[0, 1]: lights[0].position: invalid length 2",
        ),
        (
            "objects.ball.material=blue",
            "--set objects.ball.material=blue: objects[0].material: unknown material `blue`",
        ),
        ("image.width=0", "--set image.width=0: image.width:"),
    ];
    for (set, needle) in cases {
        let m = message(&[set]);
        assert!(m.starts_with(needle), "{set}: {m:?} does not start {needle:?}");
    }
}

#[test]
fn the_files_own_errors_keep_their_lines() {
    let bad = SCENE.replacen("ns = 10", "ns = -10", 1);
    let e = with_sets(&bad, Format::Toml, &["materials.red.ks=0.2"]).unwrap_err();
    let line = SCENE.lines().position(|l| l == "ns = 10").unwrap() + 1;
    assert_eq!((e.line, e.key.as_deref()), (Some(line), Some("materials.red.ns")));
    // A key the set made required is the file's table's, told with the set.
    let e = with_sets(SCENE, Format::Toml, &["lights[0].type=spot"]).unwrap_err().to_string();
    assert!(e.starts_with("x.toml:6: lights[0].direction:"), "{e}");
    assert!(e.ends_with("(with --set lights[0].type=spot)"), "{e}");
}

#[test]
fn malformed_sets_are_refused_when_parsed() {
    for (text, needle) in [
        ("materials.red.ns", "expected KEY=VALUE"),
        ("=5", "the key path is empty"),
        ("materials..ns=5", "empty step"),
        ("materials.red.ns=1 2", "is not a TOML value"),
        ("materials.\"red.ns=1", "a quoted key is not closed"),
    ] {
        let e = Set::parse(text).unwrap_err();
        assert!(e.contains(needle), "{text}: {e:?}");
    }
    let quoted = Set::parse("materials.\"a.b\".ns=5").unwrap();
    assert_eq!(quoted.steps, ["materials", "a.b", "ns"]);
    assert_eq!(
        Set::parse("render.shading=phong").unwrap().value,
        Set::parse("render.shading=\"phong\"").unwrap().value
    );
}
