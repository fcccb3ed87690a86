//! Scene files: every shipped scene loads, the defaults, the two colour forms, TOML and
//! JSON agree, transforms, and every class of bad input gives an error naming the file,
//! the line and the key.

use approx::assert_relative_eq;
use glam::Vec3;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::{Light, Material, ReflectionModel, ShadowSettings, Source, SpecularForm};
use illum::scene::{
    check_size, default_scene, load, parse, BackFaces, Format, Interpolation, Scene, SceneError,
    Shading, MAX_DIMENSION, MAX_PIXELS,
};
use std::path::{Path, PathBuf};

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn toml(text: &str) -> Result<Scene, SceneError> {
    parse(text, Path::new("scenes/x.toml"), Format::Toml)
}

fn json(text: &str) -> Result<Scene, SceneError> {
    parse(text, Path::new("scenes/x.json"), Format::Json)
}

/// The error message of a TOML scene that must fail.
fn toml_error(text: &str) -> String {
    match toml(text) {
        Ok(_) => panic!("accepted a bad scene:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn json_error(text: &str) -> String {
    match json(text) {
        Ok(_) => panic!("accepted a bad scene:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn shipped_scenes() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(manifest_dir().join("scenes"))
        .expect("scenes/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
}

#[test]
fn every_shipped_scene_loads() {
    let paths = shipped_scenes();
    assert!(paths.len() >= 5, "expected the shipped scenes, found {paths:?}");
    for path in paths {
        let scene = load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scene.objects.is_empty(), "{}: no objects", path.display());
        assert!(scene.objects.iter().all(|o| o.mesh.triangle_count() > 0), "{}", path.display());
        assert!(scene.objects.iter().all(|o| o.material < scene.materials.len()));
    }
}

#[test]
fn default_scene_is_the_shipped_file_and_a_showcase() {
    let scene = default_scene();
    assert_eq!(scene, load(&manifest_dir().join("scenes/default.toml")).unwrap());
    assert_eq!((scene.image.width, scene.image.height), (800, 600));
    assert!(scene.illumination.i_a.min_element() > 0.0, "ambient light");
    let lights = &scene.illumination.lights;
    let attenuated_point = lights.iter().any(
        |l| matches!(&l.source, Source::Point { attenuation, .. } if *attenuation != Attenuation::NONE),
    );
    assert!(attenuated_point, "an attenuated point light");
    let spot_with_cone = lights
        .iter()
        .any(|l| matches!(&l.source, Source::Spot { warn, .. } if warn.cos_cone.is_some()));
    assert!(spot_with_cone, "a Warn spotlight with a cone");
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    for name in ["teapot", "sphere", "torus", "floor"] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
    let shiny = scene.materials.iter().any(|m| m.k_s.max_element() > 0.3 && m.n_s >= 32.0);
    let matte = scene.materials.iter().any(|m| m.model == ReflectionModel::AmbientDiffuse);
    assert!(shiny && matte);
}

#[test]
fn defaults_of_an_almost_empty_scene() {
    let scene = toml("[[objects]]\nprimitive = \"cube\"\n").unwrap();
    assert_eq!((scene.image.width, scene.image.height), (800, 600));
    assert_eq!(scene.image.background, Vec3::ZERO);
    assert_eq!(scene.camera, illum::scene::Camera::default());
    assert_eq!(scene.render.shading, Shading::Phong);
    assert_eq!(scene.render.interpolation, Interpolation::Perspective);
    assert_eq!(scene.render.back_faces, BackFaces::Auto);
    assert_eq!(scene.render.fast_phong_max_angle, 30.0);
    assert_eq!(scene.illumination.form, SpecularForm::Blinn);
    assert_eq!(scene.illumination.i_a, Vec3::ZERO);
    assert!(scene.illumination.lights.is_empty());
    // An object without a material gets the default one.
    assert_eq!(scene.materials, vec![Material::default()]);
    let object = &scene.objects[0];
    assert_eq!((object.name.as_str(), object.material), ("cube", 0));
    assert_eq!((object.shading, object.back_faces), (None, None));
    assert!(object.cast_shadows && object.receive_shadows);
}

#[test]
fn light_and_material_defaults() {
    let scene = toml(
        "[[lights]]\ntype = \"point\"\nposition = [1, 2, 3]\n\
         [materials.m]\n\
         [[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\n",
    )
    .unwrap();
    let expected = Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::ONE, Attenuation::NONE);
    assert_eq!(scene.illumination.lights, vec![expected]);
    let shadow =
        ShadowSettings { enabled: false, map_size: 1024, bias: 0.002, slope_bias: 2.0, pcf: 1 };
    assert_eq!(scene.illumination.lights[0].shadow, shadow);
    let m = &scene.materials[0];
    // k_a defaults to k_d (the lecture's ambient term k_d I_a), k_s to 0.
    assert_eq!(
        (m.k_d, m.k_a, m.k_s, m.n_s),
        (Vec3::splat(0.8), Vec3::splat(0.8), Vec3::ZERO, 32.0)
    );
    assert_eq!((m.model, m.illum, m.k_t, m.eta), (ReflectionModel::Full, None, 0.0, 1.0));
    assert_eq!(
        (m.k_r, m.t_f, m.emission, m.fresnel, m.roughness),
        (Vec3::ZERO, Vec3::ONE, Vec3::ZERO, false, 0.0)
    );
}

#[test]
fn a_scene_material_called_default_is_the_fallback() {
    let scene = toml("[materials.default]\nkd = 0.1\n[[objects]]\nprimitive = \"cube\"\n").unwrap();
    assert_eq!(scene.materials.len(), 1);
    assert_eq!(scene.materials[0].k_d, Vec3::splat(0.1));
    assert_eq!(scene.objects[0].material, 0);
}

#[test]
fn every_key_is_read() {
    let scene = toml(
        r#"
[image]
width = 320
height = 200
background = [0.1, 0.2, 0.3]
[camera]
eye = [1, 2, 3]
target = [0, 1, 0]
up = [0, 0, 1]
fov_y = 60
near = 0.5
far = 50
[render]
shading = "fast-phong"
specular = "phong"
interpolation = "screen"
back_faces = "two-sided"
fast_phong_max_angle = 12.5
[ambient]
intensity = [0.1, 0.2, 0.3]
[[lights]]
type = "spot"
position = [0, 4, 0]
direction = [0, -2, 0]
intensity = 2
attenuation = [1, 0.1, 0.01]
attenuation_clamp = false
exponent = 20
cone = 60
flaps = { x = [-1, 1], z = [0.5, 10] }
shadows = true
shadow_map_size = 2048
shadow_bias = 0.01
shadow_slope_bias = 1.5
pcf = 3
[[lights]]
type = "directional"
direction = [0, 0, -5]
[materials.glass]
kd = [0.1, 0.2, 0.3]
illum = 7
kt = 0.9
eta = 1.5
kr = 0.1
tf = [0.9, 1, 0.9]
emission = 0.05
fresnel = true
roughness = 10
[[objects]]
name = "ring"
primitive = "torus"
major = 2
minor = 0.5
segments = 12
sides = 8
material = "glass"
shading = "gouraud"
back_faces = "cull"
cast_shadows = false
receive_shadows = false
normals = "area"
"#,
    )
    .unwrap();
    assert_eq!((scene.image.width, scene.image.height), (320, 200));
    assert_eq!(scene.image.background, Vec3::new(0.1, 0.2, 0.3));
    let c = scene.camera;
    assert_eq!((c.eye, c.target, c.up), (Vec3::new(1.0, 2.0, 3.0), Vec3::Y, Vec3::Z));
    assert_eq!((c.fov_y, c.near, c.far), (60.0, 0.5, 50.0));
    let r = scene.render;
    assert_eq!(
        (r.shading, r.interpolation, r.back_faces),
        (Shading::FastPhong, Interpolation::Screen, BackFaces::TwoSided)
    );
    assert_eq!(r.fast_phong_max_angle, 12.5);
    assert_eq!(scene.illumination.form, SpecularForm::Phong);
    let spot = &scene.illumination.lights[0];
    let Source::Spot { position, attenuation, warn } = spot.source.clone() else {
        panic!("a spot light")
    };
    assert_eq!((position, spot.intensity), (Vec3::new(0.0, 4.0, 0.0), Vec3::splat(2.0)));
    assert_eq!(attenuation, Attenuation { a0: 1.0, a1: 0.1, a2: 0.01, clamp: false });
    assert_eq!(warn.frame.z, -Vec3::Y, "the direction is normalised");
    assert_eq!(warn.exponent, 20.0);
    assert_relative_eq!(warn.cos_cone.unwrap(), 0.5, epsilon = 1e-6);
    let flaps = warn.flaps.unwrap();
    assert_eq!(flaps.x.map(|r| (r.min, r.max)), Some((-1.0, 1.0)));
    assert_eq!(flaps.y, None);
    assert_eq!(flaps.z.map(|r| (r.min, r.max)), Some((0.5, 10.0)));
    assert_eq!(
        spot.shadow,
        ShadowSettings { enabled: true, map_size: 2048, bias: 0.01, slope_bias: 1.5, pcf: 3 }
    );
    assert_eq!(scene.illumination.lights[1], Light::directional(-Vec3::Z, Vec3::ONE));
    let m = &scene.materials[0];
    assert_eq!(
        (m.model, m.illum, m.k_t, m.eta, m.fresnel),
        (ReflectionModel::Full, Some(7), 0.9, 1.5, true)
    );
    assert_eq!(
        (m.k_r, m.t_f, m.emission),
        (Vec3::splat(0.1), Vec3::new(0.9, 1.0, 0.9), Vec3::splat(0.05))
    );
    assert_relative_eq!(m.roughness, 10f32.to_radians());
    let o = &scene.objects[0];
    assert_eq!(
        (o.name.as_str(), o.material, o.shading, o.back_faces),
        ("ring", 0, Some(Shading::Gouraud), Some(BackFaces::Cull))
    );
    assert!(!o.cast_shadows && !o.receive_shadows);
    assert_eq!(o.mesh.triangle_count(), 2 * 12 * 8);
}

#[test]
fn illum_values_select_the_reflection_model() {
    for (illum, model) in [
        (0, ReflectionModel::Constant),
        (1, ReflectionModel::AmbientDiffuse),
        (2, ReflectionModel::Full),
        (5, ReflectionModel::Full),
    ] {
        let scene = toml(&format!("[materials.m]\nillum = {illum}\n")).unwrap();
        assert_eq!(
            (scene.materials[0].model, scene.materials[0].illum),
            (model, Some(illum as u8))
        );
    }
}

#[test]
fn the_two_colour_forms_give_the_same_material() {
    // Form 2 with k_d = 0.5, S_d = k_d(form 1) / 0.5, and so on.
    let form1 = "[materials.m]\nka = [0.1, 0.05, 0.025]\nkd = [0.4, 0.2, 0.1]\nks = [0.3, 0.15, 0.6]\nns = 50\n";
    let form2 = "[materials.m]\nka = 0.125\nkd = 0.5\nks = 0.75\ncolour = [0.8, 0.4, 0.2]\nspecular_colour = [0.4, 0.2, 0.8]\nns = 50\n";
    let (a, b) = (&toml(form1).unwrap().materials[0], &toml(form2).unwrap().materials[0]);
    for (x, y) in [(a.k_a, b.k_a), (a.k_d, b.k_d), (a.k_s, b.k_s)] {
        assert_relative_eq!(x.to_array()[..], y.to_array()[..], max_relative = 1e-6);
    }
    assert_eq!(Material { k_a: a.k_a, k_d: a.k_d, k_s: a.k_s, ..b.clone() }, *a);
    // A scalar in form 1 is a grey vector; `color` is accepted for `colour`.
    let grey = &toml("[materials.m]\nkd = 0.5\n").unwrap().materials[0];
    assert_eq!(grey.k_d, Vec3::splat(0.5));
    let american = &toml("[materials.m]\nkd = 0.5\ncolor = [1, 0, 0]\n").unwrap().materials[0];
    assert_eq!(american.k_d, Vec3::new(0.5, 0.0, 0.0));
}

#[test]
fn json_and_toml_of_the_same_scene_agree() {
    let toml_text = r#"
[image]
width = 64
height = 48
[camera]
eye = [0, 1, 5]
[ambient]
intensity = 0.2
[[lights]]
type = "spot"
position = [0, 5, 0]
target = [0, 0, 0]
cone = 30
flaps = { y = [-1, 1] }
[materials.red]
kd = [0.8, 0.1, 0.1]
ks = 0.5
[[objects]]
primitive = "sphere"
segments = 8
rings = 4
material = "red"
scale = [1, 2, 1]
"#;
    let json_text = r#"{
  "image": {"width": 64, "height": 48},
  "camera": {"eye": [0, 1, 5]},
  "ambient": {"intensity": 0.2},
  "lights": [{"type": "spot", "position": [0, 5, 0], "target": [0, 0, 0], "cone": 30,
              "flaps": {"y": [-1, 1]}}],
  "materials": {"red": {"kd": [0.8, 0.1, 0.1], "ks": 0.5}},
  "objects": [{"primitive": "sphere", "segments": 8, "rings": 4, "material": "red",
               "scale": [1, 2, 1]}]
}"#;
    assert_eq!(toml(toml_text).unwrap(), json(json_text).unwrap());
}

#[test]
fn every_shipped_scene_reads_the_same_as_json() {
    for path in shipped_scenes() {
        let text = std::fs::read_to_string(&path).unwrap();
        let value: toml::Value = toml::from_str(&text).unwrap();
        let json_text = serde_json::to_string_pretty(&value).unwrap();
        let from_json = parse(&json_text, &path.with_extension("json"), Format::Json);
        assert_eq!(load(&path).unwrap(), from_json.unwrap(), "{}", path.display());
    }
}

/// The positions of a plane (corners (±1, 0, ±1)) after `transform`, rounded.
fn plane_corners(transform: &str) -> (Vec<[i32; 3]>, Vec3) {
    let text = format!("[[objects]]\nprimitive = \"plane\"\n{transform}\n");
    let scene = toml(&text).unwrap();
    let mesh = &scene.objects[0].mesh;
    let mut corners: Vec<[i32; 3]> =
        mesh.positions.iter().map(|p| p.to_array().map(|c| c.round() as i32)).collect();
    corners.sort();
    (corners, mesh.normals[0])
}

#[test]
fn transforms_scale_then_rotate_x_y_z_then_translate() {
    let (corners, normal) = plane_corners("scale = [2, 1, 3]\ntranslate = [0, 5, 0]");
    assert_eq!(corners, vec![[-2, 5, -3], [-2, 5, 3], [2, 5, -3], [2, 5, 3]]);
    assert_relative_eq!(normal.to_array()[..], [0.0, 1.0, 0.0][..], epsilon = 1e-6);
    // R = R_y(90°) R_x(90°): (x, 0, z) -> (0, -z, -x), and +Y -> +X.
    // (The other order, R_x R_y, would give (z, x, 0) and +Z.)
    let (corners, normal) = plane_corners("rotate = [90, 90, 0]");
    assert_eq!(corners, vec![[0, -1, -1], [0, -1, 1], [0, 1, -1], [0, 1, 1]]);
    assert_relative_eq!(normal.to_array()[..], [1.0, 0.0, 0.0][..], epsilon = 1e-6);
}

#[test]
fn a_mirroring_scale_keeps_triangles_facing_outward() {
    let scene =
        toml("[[objects]]\nprimitive = \"sphere\"\nsegments = 8\nrings = 4\nscale = [-1, 2, 1]\n")
            .unwrap();
    let mesh = &scene.objects[0].mesh;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
        let geometric = (b - a).cross(c - a);
        let vertex_normals: Vec3 = t.iter().map(|&v| mesh.normals[v as usize]).sum();
        assert!(geometric.dot(vertex_normals) > 0.0, "triangle {t:?} faces inward");
    }
}

#[test]
fn normals_average_recomputes_vertex_normals() {
    // A cube's own normals are the face normals; the lecture's average over the three
    // faces at a welded corner is the diagonal.
    let scene =
        toml("[[objects]]\nprimitive = \"cube\"\nnormals = \"average\"\nweld = true\n").unwrap();
    let mesh = &scene.objects[0].mesh;
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        assert_relative_eq!(n.to_array()[..], p.normalize().to_array()[..], epsilon = 1e-5);
    }
}

#[test]
fn relative_mesh_paths_resolve_against_the_scene_file() {
    let dir = std::env::temp_dir().join(format!("illum-scene-test-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("meshes/quad.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
        .unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "[[objects]]\nmesh = \"meshes/quad.obj\"\ntranslate = [0, 0, -1]\n",
    )
    .unwrap();
    let result = load(&dir.join("s.toml"));
    std::fs::remove_dir_all(&dir).unwrap();
    let scene = result.unwrap();
    assert_eq!(scene.objects.len(), 1);
    let mesh = &scene.objects[0].mesh;
    assert_eq!((mesh.polygons.len(), mesh.triangle_count()), (1, 2));
    assert!(mesh.positions.iter().all(|p| p.z == -1.0));
}

// ---- errors: file, line and key in the message ----

#[test]
fn malformed_toml_names_the_line() {
    let e = toml_error("[image]\nwidth = 8\n[camera\neye = [0, 0, 1]\n");
    assert!(e.starts_with("scenes/x.toml:3: "), "{e}");
    // toml's own wording (0.8 said "invalid table header; expected `.`, `]`").
    assert!(e.contains("unclosed table, expected `]`"), "{e}");
    let e = toml_error("[image]\nwidth = 8\nwidth = 9\n");
    assert!(e.starts_with("scenes/x.toml:3: ") && e.contains("duplicate key"), "{e}");
}

#[test]
fn unknown_keys_are_rejected() {
    let e = toml_error("[image]\nwidth = 8\nheigth = 9\n");
    assert!(e.starts_with("scenes/x.toml:3: image.heigth: unknown key"), "{e}");
    assert!(e.contains("`height`"), "lists the valid keys: {e}");
    let e = toml_error("[imag]\nwidth = 8\n");
    assert!(e.starts_with("scenes/x.toml:1: imag: unknown key"), "{e}");
    let e = toml_error("[[lights]]\ntype = \"point\"\nposition = [0, 0, 0]\n\n[[lights]]\ntype = \"spot\"\nkone = 3\n");
    assert!(e.starts_with("scenes/x.toml:7: lights[1].kone: unknown key"), "{e}");
    let e = toml_error("[materials.red]\nkd = 1\n[materials.blue]\nkdd = 1\n");
    assert!(e.starts_with("scenes/x.toml:4: materials.blue.kdd: unknown key"), "{e}");
}

#[test]
fn wrong_types_name_the_key() {
    let e = toml_error("[camera]\nfov_y = \"wide\"\n");
    assert!(e.starts_with("scenes/x.toml:2: camera.fov_y: invalid type: string \"wide\""), "{e}");
    let e = toml_error("[[lights]]\ntype = \"point\"\nposition = [0, 0]\n");
    assert!(e.starts_with("scenes/x.toml:3: lights[0].position: invalid length 2"), "{e}");
    let e = toml_error("[[lights]]\ntype = \"lamp\"\n");
    assert!(e.starts_with("scenes/x.toml:2: lights[0].type: unknown variant `lamp`"), "{e}");
    let e = toml_error("[render]\nshading = \"smooth\"\n");
    assert!(e.starts_with("scenes/x.toml:2: render.shading: unknown variant `smooth`"), "{e}");
    let e = toml_error("[materials.m]\nkd = [1, \"x\", 1]\n");
    assert!(e.starts_with("scenes/x.toml:2: materials.m.kd"), "{e}");
    let e = toml_error("[image]\nwidth = -5\n");
    assert!(e.starts_with("scenes/x.toml:2: image.width: invalid value: integer `-5`"), "{e}");
}

#[test]
fn missing_required_keys_point_at_their_table() {
    let e = toml_error("[image]\nwidth = 8\n\n[[lights]]\nintensity = 1\n");
    assert_eq!(e, "scenes/x.toml:4: lights[0].type: required key is missing");
    let e = toml_error("[[lights]]\ntype = \"point\"\nintensity = 1\n");
    assert_eq!(e, "scenes/x.toml:1: lights[0].position: required key is missing");
    let e = toml_error("[[objects]]\nname = \"x\"\n");
    assert!(e.starts_with("scenes/x.toml:1: objects[0].mesh: missing"), "{e}");
}

#[test]
fn out_of_range_values_name_line_and_key() {
    let light = "[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n[[lights]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\n";
    let e = toml_error(&format!("{light}cone = 190\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].cone: must be in (0, 180] degrees, got 190");
    let e = toml_error(&format!("{light}cone = 0\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].cone: must be in (0, 180] degrees, got 0");
    let e = toml_error(&format!("{light}exponent = -2\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].exponent: must not be negative, got -2");
    let e = toml_error(&format!("{light}intensity = [1, -0.5, 1]\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].intensity: must not be negative, got [1, -0.5, 1]");
    let e = toml_error(&format!("{light}flaps = {{ x = [1, -1] }}\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].flaps.x: needs min < max, got [1, -1]");
    let e = toml_error(&format!("{light}attenuation = [0, 0, 0]\n"));
    assert!(e.starts_with("scenes/x.toml:9: lights[1].attenuation: must not be all zero"), "{e}");
    let e = toml_error(&format!("{light}attenuation = [1, -0.1, 0]\n"));
    assert!(
        e.starts_with("scenes/x.toml:9: lights[1].attenuation: must be finite and not negative"),
        "{e}"
    );
    let e = toml_error(&format!("{light}shadow_map_size = 9000\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].shadow_map_size: must be in 16..=8192, got 9000");
    let e = toml_error(&format!("{light}pcf = 8\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].pcf: must be in 0..=7, got 8");
    let e = toml_error(&format!("{light}shadow_bias = -0.1\n"));
    assert_eq!(e, "scenes/x.toml:9: lights[1].shadow_bias: must not be negative, got -0.1");
}

#[test]
fn negative_or_out_of_range_material_values_are_rejected() {
    let cases = [
        ("kd = [0.5, -0.1, 0.5]", "materials.m.kd: must not be negative, got [0.5, -0.1, 0.5]"),
        ("ka = -1", "materials.m.ka: must not be negative, got -1"),
        ("colour = 1\nks = -0.5", "materials.m.ks: must not be negative, got -0.5"),
        ("ns = -1", "materials.m.ns: must not be negative, got -1"),
        ("illum = 11", "materials.m.illum: must be in 0..=10, got 11"),
        ("kt = 1.5", "materials.m.kt: must be in [0, 1], got 1.5"),
        ("eta = 0", "materials.m.eta: must be in (0, inf), got 0"),
        ("roughness = 90", "materials.m.roughness: must be in [0, 90) degrees, got 90"),
        ("tf = [1, 1, -1]", "materials.m.tf: must not be negative, got [1, 1, -1]"),
    ];
    for (body, expected) in cases {
        let e = toml_error(&format!("[materials.m]\n{body}\n"));
        let line = 1 + body.lines().count();
        assert_eq!(e, format!("scenes/x.toml:{line}: {expected}"));
    }
    let e = toml_error("[materials.m]\nkd = [1, 0, 0]\ncolour = [1, 1, 1]\n");
    assert!(e.starts_with("scenes/x.toml:2: materials.m.kd: with `colour`"), "{e}");
}

#[test]
fn nan_and_infinity_are_rejected_everywhere() {
    let cases = [
        (
            "[materials.m]\nns = nan\n",
            "scenes/x.toml:2: materials.m.ns: must be a finite number, got NaN",
        ),
        ("[materials.m]\nkd = inf\n", "scenes/x.toml:2: materials.m.kd: must be finite, got inf"),
        (
            "[camera]\neye = [0, nan, 1]\n",
            "scenes/x.toml:2: camera.eye: must be finite, got [0, NaN, 1]",
        ),
        (
            "[camera]\nfov_y = inf\n",
            "scenes/x.toml:2: camera.fov_y: must be a finite number, got inf",
        ),
        (
            "[ambient]\nintensity = -inf\n",
            "scenes/x.toml:2: ambient.intensity: must be finite, got -inf",
        ),
        (
            "[[objects]]\nprimitive = \"cube\"\ntranslate = [1e39, 0, 0]\n",
            "scenes/x.toml:3: objects[0].translate: must be finite, got [inf, 0, 0]",
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(toml_error(text), expected);
    }
}

#[test]
fn degenerate_geometry_is_rejected() {
    let cases = [
        ("[camera]\neye = [1, 1, 1]\ntarget = [1, 1, 1]\n", "scenes/x.toml:3: camera.target: must differ from eye"),
        ("[camera]\neye = [0, 5, 0]\ntarget = [0, 0, 0]\nup = [0, 2, 0]\n", "scenes/x.toml:4: camera.up: must not be zero or parallel to the view direction (target - eye)"),
        ("[camera]\nup = [0, 0, 0]\n", "scenes/x.toml:2: camera.up: must not be zero or parallel to the view direction (target - eye)"),
        ("[camera]\nnear = 0\n", "scenes/x.toml:2: camera.near: must be in (0, far), got 0"),
        ("[camera]\nnear = 2\nfar = 1\n", "scenes/x.toml:3: camera.far: must be in (near, inf) with near = 2, got 1"),
        ("[camera]\nfov_y = 180\n", "scenes/x.toml:2: camera.fov_y: must be in (0, 180) degrees, got 180"),
        ("[[lights]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n", "scenes/x.toml:3: lights[0].direction: must be a non-zero direction, got [0, 0, 0]"),
        ("[[objects]]\nprimitive = \"cube\"\nscale = [1, 0, 1]\n", "scenes/x.toml:3: objects[0].scale: must be finite and non-zero, got [1, 0, 1]"),
        ("[[objects]]\nprimitive = \"torus\"\nminor = 0\n", "scenes/x.toml:3: objects[0].minor: must be in (0, inf), got 0"),
        ("[[objects]]\nprimitive = \"cube\"\nscale = 3e38\ntranslate = [3e38, 0, 0]\n", "scenes/x.toml:1: objects[0]: the transform takes the mesh beyond the range of 32-bit floats"),
    ];
    for (text, expected) in cases {
        assert_eq!(toml_error(text), expected);
    }
}

#[test]
fn keys_of_another_light_kind_are_errors() {
    let e = toml_error(
        "[[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nattenuation = [1, 0, 0]\n",
    );
    assert!(
        e.starts_with(
            "scenes/x.toml:4: lights[0].attenuation: a directional light lies at infinity"
        ),
        "{e}"
    );
    let e = toml_error("[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\ncone = 30\n");
    assert!(e.starts_with("scenes/x.toml:4: lights[0].cone: only a spot light"), "{e}");
    let e = toml_error("[[lights]]\ntype = \"spot\"\nposition = [0, 1, 0]\n");
    assert!(e.starts_with("scenes/x.toml:1: lights[0].direction: missing"), "{e}");
}

#[test]
fn object_errors_name_the_object_key() {
    let e = toml_error("[materials.red]\n[[objects]]\nprimitive = \"cube\"\nmaterial = \"rde\"\n");
    assert_eq!(e, "scenes/x.toml:4: objects[0].material: unknown material `rde` (defined: red)");
    let e = toml_error("[[objects]]\nprimitive = \"cube\"\nrings = 4\n");
    assert!(e.starts_with("scenes/x.toml:3: objects[0].rings: not a parameter of a cube"), "{e}");
    let e = toml_error("[[objects]]\nprimitive = \"sphere\"\nsegments = 2\n");
    assert_eq!(e, "scenes/x.toml:3: objects[0].segments: must be in 3..=4096, got 2");
    let e = toml_error("[[objects]]\nprimitive = \"cube\"\nmesh = \"a.obj\"\n");
    assert!(
        e.starts_with("scenes/x.toml:2: objects[0].primitive: give `mesh` or `primitive`"),
        "{e}"
    );
}

#[test]
fn a_missing_mesh_file_passes_the_mesh_error_through() {
    let e = toml_error(
        "[[objects]]\nprimitive = \"cube\"\n\n[[objects]]\nmesh = \"nope/missing.obj\"\n",
    );
    assert!(e.starts_with("scenes/x.toml:5: objects[1].mesh: "), "{e}");
    assert!(e.contains("scenes/nope/missing.obj"), "names the resolved mesh path: {e}");
}

#[test]
fn absurd_sizes_are_rejected() {
    let e = toml_error("[image]\nwidth = 20000\n");
    assert_eq!(e, "scenes/x.toml:2: image.width: must be in 1..=16384, got 20000");
    let e = toml_error("[image]\nheight = 0\n");
    assert_eq!(e, "scenes/x.toml:2: image.height: must be in 1..=16384, got 0");
    let e = toml_error("[image]\nwidth = 16384\nheight = 16384\n");
    assert!(
        e.starts_with("scenes/x.toml:1: image: 16384x16384 is 268435456 pixels, more than"),
        "{e}"
    );
    let e = toml_error("[[objects]]\nprimitive = \"sphere\"\nsegments = 4096\nrings = 4096\n");
    assert!(e.starts_with("scenes/x.toml:1: objects[0]: 33554432 triangles"), "{e}");
    let e = toml_error("[image]\nwidth = 99999999999\n");
    assert!(e.starts_with("scenes/x.toml:2: image.width: invalid value"), "{e}");
}

#[test]
fn check_size_limits() {
    assert_eq!((MAX_DIMENSION, MAX_PIXELS), (16384, 100_000_000));
    assert!(check_size(1, 1).is_ok());
    assert!(check_size(MAX_DIMENSION, 6000).is_ok());
    assert_eq!(check_size(0, 5).unwrap_err(), "width must be in 1..=16384 pixels, got 0");
    assert_eq!(check_size(5, 16385).unwrap_err(), "height must be in 1..=16384 pixels, got 16385");
    assert!(check_size(10001, 10000).unwrap_err().contains("more than the limit of 100000000"));
}

#[test]
fn json_errors_name_the_line_and_key() {
    let e = json_error("{\n  \"image\": {\"width\": 8,,}\n}");
    assert!(e.starts_with("scenes/x.json:2: "), "{e}");
    let e = json_error("{\n  \"image\": {\n    \"widht\": 8\n  }\n}");
    assert!(e.starts_with("scenes/x.json:3: image.widht: unknown key"), "{e}");
    let e = json_error("{\n  \"camera\": {\n    \"fov_y\": \"wide\"\n  }\n}");
    assert!(e.starts_with("scenes/x.json:3: camera.fov_y: invalid type: string \"wide\""), "{e}");
    let text = "{\"lights\": [\n  {\"type\": \"point\", \"position\": [0, 1, 0]},\n  {\"type\": \"spot\", \"position\": [0, 1, 0], \"direction\": [0, -1, 0],\n   \"cone\": 190}\n]}";
    assert_eq!(
        json_error(text),
        "scenes/x.json:4: lights[1].cone: must be in (0, 180] degrees, got 190"
    );
}

#[test]
fn file_errors_name_the_file() {
    let e = load(Path::new("scenes/does-not-exist.toml")).unwrap_err();
    assert_eq!((e.line, e.key.as_deref()), (None, None));
    assert!(
        e.to_string().starts_with("scenes/does-not-exist.toml: cannot read the scene file"),
        "{e}"
    );
    let e = load(Path::new("scenes/default.yaml")).unwrap_err();
    assert!(e.to_string().contains("must end in .toml or .json"), "{e}");
}

#[test]
fn scene_error_display_leaves_out_what_is_unknown() {
    let full = SceneError {
        file: "a.toml".into(),
        line: Some(3),
        key: Some("k".into()),
        message: "m".into(),
    };
    assert_eq!(full.to_string(), "a.toml:3: k: m");
    let bare = SceneError { line: None, key: None, ..full.clone() };
    assert_eq!(bare.to_string(), "a.toml: m");
}

#[test]
fn the_colour_forms_scene_pairs_equal_materials() {
    let scene = load(&manifest_dir().join("scenes/colour-forms.toml")).unwrap();
    let find = |name: &str| scene.materials.iter().find(|m| m.name == name).unwrap();
    for surface in ["plastic", "metal", "matte"] {
        let (a, b) = (find(&format!("{surface}-1")), find(&format!("{surface}-2")));
        for (x, y) in [(a.k_a, b.k_a), (a.k_d, b.k_d), (a.k_s, b.k_s)] {
            assert_relative_eq!(x.to_array()[..], y.to_array()[..], max_relative = 1e-6);
        }
        assert_eq!(a.n_s, b.n_s);
    }
}

#[test]
fn json_type_errors_on_one_character_values_name_the_key() {
    for (text, key) in [
        ("{\"render\": {\"shading\": 5}}", "render.shading"),
        ("{\"image\": {\"width\": -5}}", "image.width"),
        ("{\"image\": {\"width\": 5.5}}", "image.width"),
        (
            "{\"lights\": [{\"type\": \"point\", \"position\": [1, 2, \"x\"]}]}",
            "lights[0].position[2]",
        ),
        ("{\"objects\": [{\"primitive\": \"cube\", \"weld\": 1}]}", "objects[0].weld"),
    ] {
        let e = json_error(text);
        assert!(e.starts_with(&format!("scenes/x.json:1: {key}: ")), "{e}");
    }
}

#[test]
fn each_methods_name_reads_back_from_a_file() {
    // One name per method: what `name()` spells, the scene file (serde's derive) reads and
    // the command line (clap's derive) accepts.
    for method in Shading::ALL {
        let scene = toml(&format!("[render]\nshading = \"{}\"\n", method.name())).unwrap();
        assert_eq!(scene.render.shading, method);
        let on_the_command_line = clap::ValueEnum::to_possible_value(&method).unwrap();
        assert_eq!(on_the_command_line.get_name(), method.name());
    }
    assert_eq!(Shading::FastPhong.name(), "fast-phong");
}

/// A scene parsed with a [`illum::scene::MeshCache`] is the scene parsed without one, and
/// only objects whose geometry or transform changed are built again.
#[test]
fn parsing_with_a_mesh_cache_gives_the_same_scene_and_rebuilds_only_what_changed() {
    use illum::scene::{parse, parse_with, Format, MeshCache, Options};
    let origin = std::path::Path::new("scenes/default.toml");
    let cache = MeshCache::default();
    let options = Options { meshes: Some(&cache), ..Options::default() };
    let text = illum::scene::DEFAULT_SCENE;
    let first = parse_with(text, origin, Format::Toml, &options).unwrap();
    assert_eq!(cache.len(), 4, "one entry per object");
    let edited = text.replace("ns = 80", "ns = 7").replace("fov_y = 38", "fov_y = 30");
    let again = parse_with(&edited, origin, Format::Toml, &options).unwrap();
    assert_eq!(cache.len(), 4, "a material and camera change built no mesh");
    assert_eq!(again, parse(&edited, origin, Format::Toml).unwrap());
    assert_ne!(again, first);
    let moved = edited.replace("translate = [-2.1, 0.65, 1.0]", "translate = [-2.0, 0.65, 1.0]");
    let moved = parse_with(&moved, origin, Format::Toml, &options).unwrap();
    assert_eq!(cache.len(), 5, "the moved sphere was built again");
    assert_ne!(moved.objects[2].mesh, again.objects[2].mesh);
    assert_eq!(moved.objects[1].mesh, again.objects[1].mesh);
}

/// `interpolation` is read by every method but flat: where every object is drawn flat it
/// would be silently ignored, so it is an error naming the key and its line; an object
/// drawn with Gouraud, Phong or fast Phong (its own `shading`) or leaving the key out is
/// accepted.
#[test]
fn interpolation_with_only_flat_objects_is_an_error() {
    let sphere = "[[objects]]\nprimitive = \"sphere\"\n";
    let render = "[render]\nshading = \"flat\"\n";
    let e = toml_error(&format!("{render}interpolation = \"screen\"\n{sphere}"));
    let want = "scenes/x.toml:3: render.interpolation: applies only to Gouraud, Phong and fast \
                Phong shading, and every object is drawn with flat shading";
    assert!(e.starts_with(want), "{e}");
    toml(&format!("{render}{sphere}")).unwrap();
    for method in ["gouraud", "phong", "fast-phong"] {
        let own = format!("{render}interpolation = \"screen\"\n{sphere}shading = \"{method}\"\n");
        let scene = toml(&own).unwrap();
        assert_eq!(scene.render.interpolation, Interpolation::Screen);
        let scene_wide = format!("[render]\nshading = \"{method}\"\ninterpolation = \"screen\"\n");
        toml(&format!("{scene_wide}{sphere}")).unwrap();
        toml(&format!("{scene_wide}{sphere}shading = \"flat\"\n")).unwrap_err();
    }
}
