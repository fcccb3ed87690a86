//! Mirrors in the rasterizer (`illum::shade::environment`): the cube map's lookup against
//! its closed forms, a uniform environment reflected as exactly `W_R · colour` by every
//! method, the mirror sphere of `scenes/mirror.toml` against the ray tracer within a
//! stated error, and `[render] env_map_size` checked as a key.

use crate::common;
use glam::Vec3;
use illum::lighting::{mirror, Rgb};
use illum::scene::{self, Format, Renderer, Scene, Shading};
use illum::shade::environment::{EnvFace, EnvMap, Mirror};
use illum::shade::PixelPath;
use illum::shadow::ShadowMaps;
use std::path::Path;

/// Face `f`'s view frame `(forward, right, up)` as `View::looking` builds it:
/// `right = forward × hint`, `up = right × forward`, the hint `+Y` (or `+Z` for ±Y).
fn frame(f: usize) -> (Vec3, Vec3, Vec3) {
    let (x, y, z) = (Vec3::X, Vec3::Y, Vec3::Z);
    [(x, z, y), (-x, -z, y), (y, x, z), (-y, -x, z), (z, -x, y), (-z, x, y)][f]
}

/// A map of `size²` faces whose texel `(col, row)` of face `f` holds `(f, col, row)`:
/// bilinear reading returns `(f, u, v)` exactly where `(u, v)` lies between texel centres.
fn coordinate_map(size: u32) -> EnvMap {
    let views = EnvMap::views(Vec3::ZERO, size, 0.1, 10.0);
    let face = |f: usize| EnvFace {
        view: views[f],
        texels: (0..size * size)
            .map(|i| Vec3::new(f as f32, (i % size) as f32, (i / size) as f32))
            .collect(),
    };
    EnvMap { centre: Vec3::ZERO, size, faces: (0..6).map(face).collect() }
}

#[test]
fn each_face_looks_along_its_axis_with_the_stated_frame() {
    let map = coordinate_map(8);
    for (f, view) in map.faces.iter().map(|f| f.view).enumerate() {
        let (forward, right, up) = frame(f);
        let same = |a: Vec3, b: Vec3| (a - b).length() < 1e-6;
        assert!(same(view.forward, forward) && same(view.right, right) && same(view.up, up));
        // Widened by one texel each side: tan(half) = 1/(1 − 2/N).
        match view.projection {
            illum::shadow::frustum::Projection::Perspective { tan_half } => {
                assert!((tan_half - 1.0 / (1.0 - 2.0 / 8.0)).abs() < 1e-6)
            }
            p => panic!("face {f}: {p:?}"),
        }
    }
}

#[test]
fn an_axis_direction_reads_the_centre_of_its_face() {
    let map = coordinate_map(8);
    for f in 0..6 {
        let (forward, ..) = frame(f);
        // Between the four central texels of an even face: (3.5, 3.5).
        let e = map.lookup(forward * 2.5);
        assert!((e - Vec3::new(f as f32, 3.5, 3.5)).length() < 1e-5, "face {f}: {e}");
    }
    assert_eq!(map.lookup(Vec3::ZERO), Rgb::ZERO);
}

#[test]
fn a_direction_through_a_texel_centre_reads_that_texel() {
    let n = 16u32;
    let map = coordinate_map(n);
    let t = 1.0 / (1.0 - 2.0 / n as f32);
    for f in 0..6 {
        let (forward, right, up) = frame(f);
        // Texels 1..n−1: the 90° sector, the margin texel excepted.
        for (col, row) in [(1, 1), (1, 14), (14, 1), (14, 14), (7, 9), (3, 12)] {
            let x = ((col as f32 + 0.5) / n as f32 * 2.0 - 1.0) * t;
            let y = (1.0 - (row as f32 + 0.5) / n as f32 * 2.0) * t;
            let e = map.lookup(forward + right * x + up * y);
            let want = Vec3::new(f as f32, col as f32, row as f32);
            assert!((e - want).length() < 1e-4, "face {f} texel ({col}, {row}): {e}");
        }
    }
}

/// On a face edge (`|x| = |y|`) the 90° boundary lies one texel in from the border, at
/// `m − ½ = 0.5` (or `N − 1.5`): the bilinear taps stay on the face, and the two faces
/// meet there seamlessly.
#[test]
fn the_edges_between_faces_lie_half_a_texel_inside_each() {
    let n = 8.0f32;
    let map = coordinate_map(8);
    let at = |d: Vec3| map.lookup(d);
    let close = |a: Vec3, b: Vec3| (a - b).length() < 2e-3;
    // +X/+Y edge: ties go to +X (its top row), just past it +Y (its right column).
    assert!(close(at(Vec3::new(1.0, 1.0, 0.0)), Vec3::new(0.0, 3.5, 0.5)));
    assert!(close(at(Vec3::new(1.0, 1.0001, 0.0)), Vec3::new(2.0, n - 1.5, 3.5)));
    // +Z/−X edge: +Z's right is −X (its right column), −X's right is −Z (its left one).
    assert!(close(at(Vec3::new(-1.0, 0.0, 1.0001)), Vec3::new(4.0, n - 1.5, 3.5)));
    assert!(close(at(Vec3::new(-1.0001, 0.0, 1.0)), Vec3::new(1.0, 0.5, 3.5)));
    // A corner (1, 1, 1) goes to +X at its top-right margin boundary.
    assert!(close(at(Vec3::ONE), Vec3::new(0.0, n - 1.5, 0.5)));
}

/// A scene of one coarse sphere (its triangles wide enough for the SIMD spans) of
/// material `material` (TOML keys), nothing else, under a uniform `background`: its
/// environment map is the background in every direction.
fn lone_sphere(material: &str, background: [f32; 3], extra: &str) -> Scene {
    let text = format!(
        "[image]\nwidth = 192\nheight = 144\nbackground = {background:?}\n\
         [camera]\neye = [0, 0, 4]\ntarget = [0, 0, 0]\nfov_y = 40\n{extra}\n\
         [materials.m]\n{material}\n\
         [[objects]]\nprimitive = \"sphere\"\nsegments = 24\nrings = 12\nmaterial = \"m\"\n"
    );
    scene::parse(&text, Path::new("lone.toml"), Format::Toml).expect("the scene")
}

/// The pixels whose primary ray meets the sphere of `centre`, `radius` within
/// `inner · radius` of its centre (the silhouette, where tessellation differs, left out).
fn on_sphere(scene: &Scene, centre: Vec3, radius: f32, inner: f32) -> Vec<usize> {
    let (w, h) = (scene.image.width, scene.image.height);
    let hits = |i: &u32| {
        let (o, d) = common::ray(scene, i % w, i / w);
        let q = centre - o;
        (q - d * q.dot(d)).length() < inner * radius && q.dot(d) > 0.0
    };
    (0..w * h).filter(hits).map(|i| i as usize).collect()
}

#[test]
fn a_uniform_environment_is_reflected_as_w_r_times_its_colour_by_every_method() {
    let background = [0.3, 0.5, 0.7];
    let scene = lone_sphere("ka = 0\nkd = 0\nkr = [0.5, 0.6, 0.9]", background, "");
    let want = Vec3::new(0.5, 0.6, 0.9) * Vec3::from_array(background);
    let disc = on_sphere(&scene, Vec3::ZERO, 1.0, 0.98);
    assert!(disc.len() > 1000, "{} pixels", disc.len());
    for method in Shading::ALL {
        for path in [PixelPath::Wide, PixelPath::Scalar] {
            let frame = common::frame_with(&scene.with_shading(method), &ShadowMaps::none(), path);
            let pixels = frame.pixels();
            let worst = disc.iter().map(|&i| (pixels[i] - want).abs().max_element());
            let worst = worst.fold(0.0f32, f32::max);
            assert!(worst < 1e-6, "{method:?} {path:?}: off by {worst}");
        }
    }
    // Off, the sphere shows its local model only: black.
    let mut off = scene.clone();
    off.render.env_map_size = 0;
    let pixels = common::frame(&off).pixels();
    assert!(disc.iter().all(|&i| pixels[i] == Rgb::ZERO));
}

/// With `fresnel`, `W_R = k_r F(θ_i)`: at the disc's centre (`θ_i ≈ 0`) glass's
/// `F(0) = ((η − 1)/(η + 1))² = 0.04`, toward the rim up to 1.
#[test]
fn a_fresnel_mirror_weights_the_environment_by_f() {
    let scene = lone_sphere("ka = 0\nkd = 0\nkr = 1\nfresnel = true\neta = 1.5", [1.0; 3], "");
    let frame = common::frame(&scene);
    let centre = frame.at(96, 72);
    let f0 = illum::lighting::fresnel::dielectric(1.0, 1.0, 1.5);
    assert!((f0 - 0.04).abs() < 1e-6);
    assert!((centre - Vec3::splat(f0)).abs().max_element() < 2e-4, "{centre}");
    let rim = frame.at(96, 72 + 46); // near the silhouette: grazing incidence
    assert!(rim.x > 3.0 * f0, "{rim}");
}

#[test]
fn the_term_is_the_shared_weight_times_the_lookup_along_r() {
    let map = coordinate_map(8);
    let material = illum::lighting::Material { k_r: Rgb::new(0.2, 0.4, 0.8), ..Default::default() };
    let m = Mirror { map: &map, material: &material, schlick: false };
    let n = Vec3::new(0.3, 0.8, 0.2).normalize();
    let v = Vec3::new(-0.5, 0.4, 0.9).normalize();
    let r = 2.0 * n.dot(v) * n - v;
    let want = mirror::weight(&material, n.dot(v), 0.0) * map.lookup(r);
    assert_eq!(m.term(n, v), want);
    assert_eq!(mirror::weight(&material, 0.3, 0.5), material.k_r);
}

/// The mean and the 95th percentile of `|raster − traced|` over `pixels`, in 1/255 of the
/// clamped intensity, the largest channel per pixel.
fn errors(raster: &[Rgb], traced: &[Rgb], pixels: &[usize]) -> (f32, f32) {
    let clamp = |c: Rgb| c.clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
    let mut e: Vec<f32> =
        pixels.iter().map(|&i| (clamp(raster[i]) - clamp(traced[i])).abs().max_element()).collect();
    e.sort_by(f32::total_cmp);
    let mean = e.iter().sum::<f32>() / e.len() as f32;
    (mean, e[e.len() * 95 / 100])
}

/// The mirror scene at 160 × 120 in both renderers, on the sphere's disc.
fn mirror_errors(edit: impl Fn(&mut Scene)) -> (f32, f32) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mirror.toml");
    let mut scene = scene::load(&root).expect("scenes/mirror.toml");
    (scene.image.width, scene.image.height) = (160, 120);
    edit(&mut scene);
    let raster = common::frame(&scene).pixels();
    scene.render.renderer = Renderer::Raytrace;
    let traced = common::traced(&scene);
    let disc = on_sphere(&scene, Vec3::new(0.0, 1.4, 0.0), 0.7, 0.95);
    assert!(disc.len() > 400, "{} pixels on the sphere", disc.len());
    errors(&raster, &traced, &disc)
}

/// Measured (160 × 120, 1017 pixels of the disc): mean 11.0/255, p95 72/255. The error is
/// the map's parallax, taken at the centre (`α ≤ r/D`: 0.17 rad for the walls 4 away, 0.5
/// for the floor 1.4 below): the lines where the floor meets the walls, the box and the
/// ring (2.5 away) shift by a few pixels in the reflection, and those edges make the 95th
/// percentile; the sphere casts no shadow, which would show the floor's parallax most.
/// Asserted: mean ≤ 12/255, p95 ≤ 80/255, and without the mirror term (or with `R` wrong)
/// the mean is more than three times as large.
#[test]
fn the_mirror_sphere_matches_the_ray_tracer_within_the_stated_error() {
    let (mean, p95) = mirror_errors(|_| {});
    eprintln!("mirror sphere, raster against ray tracer: mean {mean:.2}/255, p95 {p95:.1}/255");
    assert!(mean <= 12.0 && p95 <= 80.0, "mean {mean}/255, p95 {p95}/255");
    let (mean_off, _) = mirror_errors(|s| s.render.env_map_size = 0);
    eprintln!("without the mirror term: mean {mean_off:.2}/255");
    assert!(mean_off > 3.0 * 12.0, "without the term: mean {mean_off}/255");
}

/// Every method's wide path against the scalar one on the mirror scene, without and with
/// shadow maps (with them Gouraud takes its wide per-pixel-shadow path); with maps a few
/// pixels may flip a shadow-map comparison by the interpolants' ulps, as
/// `wide::assert_wide_matches_scalar` allows (0.05%).
#[test]
fn the_wide_path_matches_the_scalar_one_on_a_mirror() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mirror.toml");
    let mut scene = scene::load(&root).expect("scenes/mirror.toml");
    // The scene's size: at 160 × 120 the sphere's triangles, a pixel or two across, are
    // all shaded pixel by pixel (the rasterizer's `WIDE_MIN`), and nothing would be tested.
    (scene.image.width, scene.image.height) = (480, 360);
    let built = ShadowMaps::build(&scene);
    for (maps, flips) in [(ShadowMaps::none(), 0), (built, 480 * 360 / 2000)] {
        for method in Shading::ALL {
            let scene = scene.with_shading(method);
            let wide = common::frame_with(&scene, &maps, PixelPath::Wide).pixels();
            let scalar = common::frame_with(&scene, &maps, PixelPath::Scalar).pixels();
            let diff: Vec<f32> =
                (wide.iter().zip(&scalar)).map(|(a, b)| (*a - *b).abs().max_element()).collect();
            let beyond = diff.iter().filter(|d| **d > 1e-4).count();
            let worst = diff.iter().filter(|d| **d <= 1e-4).fold(0.0f32, |m, d| m.max(*d));
            eprintln!("mirror {method:?}: max |wide − scalar| = {worst:e}, {beyond} beyond 1e-4");
            assert!(beyond <= flips, "{method:?}: {beyond} pixels beyond 1e-4");
        }
    }
}

#[test]
fn a_bad_env_map_size_is_an_error_naming_the_key() {
    for (value, expect) in [
        ("-1", "env_map_size"),
        ("4097", "env_map_size"),
        ("2.5", "env_map_size"),
        ("\"big\"", "env_map_size"),
    ] {
        let text = format!("[render]\nenv_map_size = {value}\n");
        let e = scene::parse(&text, Path::new("x.toml"), Format::Toml).unwrap_err().to_string();
        assert!(e.contains(expect) && e.contains("x.toml:2"), "{value}: {e}");
    }
    // Over the texel budget: 10 mirrors of 4096² faces.
    let mirrors: String = (0..10)
        .map(|k| {
            format!(
                "[[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\ntranslate = [{k}, 0, 0]\n"
            )
        })
        .collect();
    let text = format!("[render]\nenv_map_size = 4096\n[materials.m]\nkr = 0.5\n{mirrors}");
    let e = scene::parse(&text, Path::new("x.toml"), Format::Toml).unwrap_err().to_string();
    assert!(e.contains("render.env_map_size") && e.contains("limit"), "{e}");
    // The same mirrors are fine for the ray tracer, which traces I(R) instead.
    let traced = text.replace("[render]\n", "[render]\nrenderer = \"raytrace\"\n");
    assert!(scene::parse(&traced, Path::new("x.toml"), Format::Toml).is_ok());
    // Changed in code, the scene is refused when rendered, naming the key.
    let mut s = scene::parse("", Path::new("x.toml"), Format::Toml).unwrap();
    s.render.env_map_size = 5000;
    let e = illum::shade::render(&s, &Default::default()).unwrap_err().to_string();
    assert!(e.contains("render.env_map_size"), "{e}");
}

#[test]
fn the_command_line_refuses_a_bad_size_with_exit_2_and_writes_nothing() {
    let dir = common::test_dir("environment", "cli");
    let o = common::illum_in(&dir, &["render", "--set", "render.env_map_size=-3", "-o", "x.png"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("env_map_size"), "{stderr}");
    assert!(!dir.join("x.png").exists());
}

/// The memory estimate counts each mirror's six faces of RGB and the frame they are drawn
/// in, for the rasterizer only; measured against the binary's own peak (`--stats`).
#[test]
fn the_memory_estimate_counts_the_maps() {
    use illum::memory::{self, Estimate};
    let mut s = lone_sphere("kr = 0.5", [0.2; 3], "[render]\nenv_map_size = 512");
    let with = Estimate::of(&s).total();
    s.render.env_map_size = 0;
    let without = Estimate::of(&s).total();
    let texels = 6 * 512 * 512;
    let frame = 512 * 512 * memory::RASTER_PIXEL_BYTES;
    assert_eq!(with - without, texels * memory::ENV_TEXEL_BYTES + frame);
    s.render.env_map_size = 512;
    s.render.renderer = Renderer::Raytrace;
    let traced = Estimate::of(&s).total();
    s.render.env_map_size = 0;
    assert_eq!(traced, Estimate::of(&s).total(), "the ray tracer builds no maps");
    if !Path::new("/proc/self/status").exists() {
        return; // the peak is read from /proc (Linux)
    }
    let dir = common::test_dir("environment", "memory");
    let args = ["render", "--set", "render.env_map_size=1024", "--size", "200x150", "--stats"];
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mirror.toml");
    let o =
        common::illum_in(&dir, &[&args[..], &[scene.to_str().unwrap(), "-o", "m.png"]].concat());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let line = stderr.lines().find(|l| l.starts_with("memory: estimated")).expect(&stderr);
    let bytes: Vec<f64> =
        (line.split('(').skip(1)).map(|p| p.split(' ').next().unwrap().parse().unwrap()).collect();
    let ratio = bytes[0] / bytes[1];
    eprintln!(
        "mirror, 6 × 1024² map: estimated {} against peak {}: {ratio:.2}",
        bytes[0], bytes[1]
    );
    assert!((1.0 / 1.35..=1.35).contains(&ratio), "{line}");
    assert!(stderr.contains("environment maps: 1 mirror(s), 6 faces of 1024²"), "{stderr}");
}
