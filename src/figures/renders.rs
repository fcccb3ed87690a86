//! Figures rendered from scenes: the project's shipped scenes (`scenes/*.toml`) and one
//! embedded sphere, varied by `--set`-style keys ([`Set`]) and put side by side.

use super::canvas::row;
use crate::display;
use crate::output::{to_rgb, Image8};
use crate::plot::{self, scanline};
use crate::scene::{self, Options, Renderer, Scene, Set, Shading};
use crate::shade::{render, Request};
use std::path::{Path, PathBuf};

/// A shiny sphere under one light, for the highlight's `n_s` panels.
const SPHERE: &str = r#"
[image]
width = 200
height = 200
background = [0.02, 0.02, 0.03]

[camera]
eye = [0.0, 0.0, 4.0]
target = [0.0, 0.0, 0.0]
fov_y = 34

[render]
shading = "phong"
specular = "phong"

[ambient]
intensity = 0.1

[[lights]]
type = "directional"
direction = [-0.4, -0.45, -1.0]
intensity = 1.0

[materials.shiny]
kd = [0.15, 0.3, 0.65]
ks = 0.6
ns = 10

[[objects]]
name = "ball"
primitive = "sphere"
segments = 64
rings = 32
material = "shiny"
"#;

/// The specular exponents of the highlight panels.
pub const N_S: [u32; 5] = [1, 5, 20, 80, 300];
/// The transparency coefficients of the k_t panels.
pub const K_T: [f32; 3] = [0.2, 0.5, 0.85];

/// The path of a shipped scene: `scenes/NAME` of the source tree this was built from.
pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)
}

fn sets(keys: &[String]) -> anyhow::Result<Vec<Set>> {
    keys.iter().map(|k| Set::parse(k).map_err(anyhow::Error::msg)).collect()
}

/// The size keys `image.width`/`image.height` of `(w, h)` scaled by `scale`.
fn size_keys((w, h): (u32, u32), scale: f32) -> Vec<String> {
    let px = |v: u32| ((v as f32 * scale).round() as u32).max(16);
    vec![format!("image.width={}", px(w)), format!("image.height={}", px(h))]
}

/// The shipped scene `name` with `keys` set.
fn shipped(name: &str, keys: &[String]) -> anyhow::Result<Scene> {
    let path = scene_path(name);
    Ok(scene::load_with_sets(Some(&path), &sets(keys)?, &Options::default())?.0)
}

/// The embedded sphere with `keys` set.
fn sphere(keys: &[String]) -> anyhow::Result<Scene> {
    let origin = Path::new("figures/sphere.toml");
    let options = Options::default();
    Ok(scene::parse_with_sets(SPHERE, origin, scene::Format::Toml, &options, &sets(keys)?)?.0)
}

/// `scene` rendered by its renderer and put through its display stage, as RGB.
pub fn image(scene: &Scene) -> anyhow::Result<Image8> {
    let (w, h) = (scene.image.width, scene.image.height);
    let image = match scene.render.renderer {
        Renderer::Raster => {
            display::apply_frame(&scene.display, &render(scene, &Request::default())?)?
        }
        Renderer::Raytrace => {
            display::apply(&scene.display, w, h, &crate::trace::render(scene, false)?)?
        }
    };
    Ok(to_rgb(image))
}

/// The highlight for several `n_s`: the same sphere, `I_spec = k_s I_l cos^n_s φ`.
pub fn specular_panels(scale: f32) -> anyhow::Result<Image8> {
    let mut panels = Vec::new();
    for n_s in N_S {
        let mut keys = size_keys((200, 200), scale);
        keys.push(format!("materials.shiny.ns={n_s}"));
        panels.push((format!("n_s = {n_s}"), image(&sphere(&keys)?)?));
    }
    Ok(row("Specular highlights for several n_s (Phong model)", &panels))
}

/// The ambient levels and the light directions of the diffuse-reflection panels.
pub const AMBIENT: [f32; 3] = [0.3, 0.6, 1.0];
/// Directions towards which the light shines, for the diffuse-reflection panels.
pub const DIRECTIONS: [[f32; 3]; 3] = [[1.0, -0.3, -0.5], [0.0, -0.4, -1.0], [-1.0, 0.6, -0.4]];

/// `I_diff = k_a I_a + k_d I_l (N·L)` on a matte sphere: ambient light alone at several
/// `I_a`, then a light from several directions.
pub fn diffuse_panels(scale: f32) -> anyhow::Result<Image8> {
    let mut panels = Vec::new();
    let matte = |keys: &mut Vec<String>| {
        keys.extend(size_keys((150, 150), scale));
        keys.extend(["materials.shiny.ks=0".into(), "materials.shiny.ka=[0.15, 0.3, 0.65]".into()]);
    };
    for i_a in AMBIENT {
        let mut keys = vec![format!("ambient.intensity={i_a}"), "lights[0].intensity=0".into()];
        matte(&mut keys);
        panels.push((format!("I_a = {i_a}"), image(&sphere(&keys)?)?));
    }
    for [x, y, z] in DIRECTIONS {
        let mut keys = vec![format!("lights[0].direction=[{x}, {y}, {z}]")];
        matte(&mut keys);
        // L points to the light, against the direction it shines (+ 0.0: no "-0").
        let l = [-x, -y, -z].map(|c| c + 0.0);
        panels.push((format!("L ∝ ({}, {}, {})", l[0], l[1], l[2]), image(&sphere(&keys)?)?));
    }
    Ok(row(
        "Diffuse reflection: ambient light alone, then a light from several directions",
        &panels,
    ))
}

/// Warn's three controls on a lit floor (`scenes/spotlight.toml`).
pub fn warn(scale: f32) -> anyhow::Result<Image8> {
    let scene = shipped("spotlight.toml", &size_keys((640, 360), scale))?;
    let caption = "exponent p = 30  |  cone δ = 20°  |  flaps x, y".to_string();
    Ok(row("Warn model: spotlights on a floor", &[(caption, image(&scene)?)]))
}

/// `I = (1 − k_t) I_refl + k_t I_trans` for several `k_t` (`scenes/transparency.toml`).
pub fn transparency(scale: f32) -> anyhow::Result<Image8> {
    let mut panels = Vec::new();
    for k_t in K_T {
        let mut keys = size_keys((320, 200), scale);
        keys.extend(["glass", "amber", "tint"].map(|m| format!("materials.{m}.kt={k_t}")));
        panels.push((format!("k_t = {k_t}"), image(&shipped("transparency.toml", &keys)?)?));
    }
    Ok(row("Transparency: I = (1 − k_t) I_refl + k_t I_trans", &panels))
}

/// The shadows of `scenes/shadows.toml`, and the scene with both lights' shadows off.
pub fn shadows(scale: f32) -> anyhow::Result<Image8> {
    let keys = size_keys((360, 270), scale);
    let mut off = keys.clone();
    off.extend(["lights[0].shadows=false".into(), "lights[1].shadows=false".into()]);
    let panels = [
        ("shadow maps from each light".to_string(), image(&shipped("shadows.toml", &keys)?)?),
        ("no shadows".to_string(), image(&shipped("shadows.toml", &off)?)?),
    ];
    Ok(row("Shadows: hidden surfaces with the light at the view position", &panels))
}

/// The Mach-band scene (`scenes/mach-bands.toml`) under Gouraud and Phong shading.
pub fn mach_images(scale: f32) -> anyhow::Result<[Image8; 2]> {
    let render_with = |method: &str| {
        let mut keys = size_keys((480, 320), scale);
        keys.push(format!("render.shading={method}"));
        image(&shipped("mach-bands.toml", &keys)?)
    };
    Ok([render_with("gouraud")?, render_with("phong")?])
}

/// The two Mach-band images side by side, the profiled row marked.
pub fn mach_bands(images: &[Image8; 2]) -> Image8 {
    let marked = images.clone().map(|mut image| {
        let (y, w) = (mach_row(image.height), image.width as usize);
        for x in (0..w).step_by(4) {
            let i = (y as usize * w + x) * 3;
            image.data[i..i + 3].copy_from_slice(&[230, 60, 40]);
        }
        image
    });
    let [gouraud, phong] = marked;
    let panels = [("Gouraud".to_string(), gouraud), ("Phong".to_string(), phong)];
    row("Mach bands: Gouraud against Phong shading (dotted: the profiled row)", &panels)
}

/// The row profiled: `scenes/mach-bands.toml`'s row 120 of 320.
fn mach_row(height: u32) -> u32 {
    height * 120 / 320
}

/// The intensity along the marked row of each image and its derivative.
pub fn mach_profile(images: &[Image8; 2]) -> Result<plot::Figure, plot::PlotError> {
    let y = mach_row(images[0].height);
    let luma = |image: &Image8| -> Vec<f64> {
        let w = image.width as usize;
        let line = &image.data[y as usize * w * 3..][..w * 3];
        line.chunks(3)
            .map(|p| scanline::Channel::Luma.of([0, 1, 2].map(|c| p[c] as f64 / 255.0)))
            .collect()
    };
    let profiles =
        [("Gouraud".to_string(), luma(&images[0])), ("Phong".to_string(), luma(&images[1]))];
    let w = images[0].width;
    let view = scanline::ScanlineView {
        row: y,
        channel: scanline::Channel::Luma,
        // Inside the silhouettes, so the slope's steps are not dwarfed by its edges.
        columns: Some((w * 62 / 480, w * 218 / 480)),
        span: 3,
    };
    scanline::scanline_figure(&profiles, view)
}

/// The four methods side by side on the default scene (every object drawn by each).
pub fn methods(scale: f32) -> anyhow::Result<Image8> {
    let keys = sets(&size_keys((280, 210), scale))?;
    let scene = scene::load_with_sets(None, &keys, &Options::default())?.0;
    let mut panels = Vec::new();
    for method in Shading::ALL {
        panels.push((method_name(method).to_string(), image(&scene.with_shading(method))?));
    }
    Ok(row("The polygon-rendering methods side by side", &panels))
}

fn method_name(method: Shading) -> &'static str {
    match method {
        Shading::Flat => "constant intensity",
        Shading::Gouraud => "Gouraud",
        Shading::Phong => "Phong",
        Shading::FastPhong => "fast Phong",
    }
}
