//! Scenes: what is rendered, as loaded from a scene file (TOML or JSON).
//!
//! [`Scene`] is the validated, world-space form every renderer reads; the file format is
//! documented in `docs/scene-format.md`.
//!
//! - [`load`] / [`parse`]: a scene file to a [`Scene`], or a [`SceneError`] naming the
//!   file, the line and the key (`scenes/x.toml:12: lights[1].cone: ...`).
//! - [`default_scene`]: the embedded `scenes/default.toml` (procedural shapes only).
//! - [`Scene::surface`]: a material's prepared illumination model, in whichever colour
//!   form the scene gives it (RGB, or spectral with `[spectral]`, [`SpectralScene`]).
//! - [`keys`]: every scene-file key described as data (symbol, range, default), for
//!   the explorer's generated controls ([`keys::schema_json`]).
//! - [`settings`](Shading): what the scene asks of the renderers — the method, the
//!   interpolation, the back-face rule, the renderer, the ray tracer's limits — each a
//!   single type with its default and range, shared by the file, the command line and the
//!   renderers.
//!
//! Inside: `file` (the keys as written, deserialised by serde with unknown keys
//! rejected), `build`, `lights`, `materials`, `objects` (defaults and validation, one
//! file per section), `spectral` (the third colour form), `check` and `locate` (turning a
//! key path into a line).

pub mod budget;
mod build;
pub mod camera;
mod check;
mod error;
mod file;
pub mod keys;
mod lights;
mod locate;
mod materials;
mod meshes;
mod objects;
mod set;
mod settings;
mod spectral;
mod validate;

pub use camera::Camera;
pub use error::SceneError;
pub use file::FresnelChoice;
pub use meshes::MeshCache;
pub use set::Set;
pub use settings::{BackFaces, Interpolation, RenderSettings, Renderer, Shading, TraceSettings};
pub use spectral::SpectralScene;
pub use validate::InvalidScene;

use crate::lighting::{Illumination, Material, Rgb};
use crate::mesh::Mesh;
use glam::Mat4;
use std::path::Path;

/// The most triangles a scene may have, over all its objects (about 2.5 GB of meshes).
pub const MAX_TRIANGLES: u64 = 50_000_000;

/// The largest image width or height accepted, in pixels.
pub const MAX_DIMENSION: u32 = 16384;
/// The largest image accepted, in pixels (width × height).
pub const MAX_PIXELS: u64 = crate::display::MAX_OUTPUT_PIXELS;

/// Checks an image size against [`MAX_DIMENSION`] and [`MAX_PIXELS`].
pub fn check_size(width: u32, height: u32) -> Result<(), String> {
    for (what, v) in [("width", width), ("height", height)] {
        if v == 0 || v > MAX_DIMENSION {
            return Err(format!("{what} must be in 1..={MAX_DIMENSION} pixels, got {v}"));
        }
    }
    let pixels = width as u64 * height as u64;
    if pixels > MAX_PIXELS {
        return Err(format!(
            "{width}x{height} is {pixels} pixels, more than the limit of {MAX_PIXELS}"
        ));
    }
    Ok(())
}

/// A scene file's syntax.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`), with the same keys.
    Json,
}

impl Format {
    /// The format a path's extension names, if any.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            _ => None,
        }
    }
}

/// Reads and validates the scene file at `path` (TOML or JSON by its extension).
/// Relative mesh paths resolve against the file's directory.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    load_with_warnings(path).map(|(scene, _)| scene)
}

/// As [`load`], also returning the warnings of loading, each naming its file (and line):
/// statements of its mesh and MTL files that are ignored, `usemtl` names no MTL file
/// defines, MTL files not found, a scene without objects.
pub fn load_with_warnings(path: &Path) -> Result<(Scene, Vec<String>), SceneError> {
    load_with_sets(Some(path), &[], &Options::default())
}

/// Parses and validates scene `text` read from `origin` (named in errors; relative mesh
/// paths resolve against its directory).
pub fn parse(text: &str, origin: &Path, format: Format) -> Result<Scene, SceneError> {
    parse_with(text, origin, format, &Options::default())
}

/// How [`parse_with`] builds a scene beyond what its text says.
#[derive(Clone, Copy)]
pub struct Options<'a> {
    /// The most triangles the scene may have in all (at most [`MAX_TRIANGLES`]): a
    /// primitive whose size its parameters give is refused before its mesh is made, a
    /// mesh file once it is read.
    pub max_triangles: u64,
    /// Where objects' meshes are kept between parses (an interactive editor's), if any.
    pub meshes: Option<&'a MeshCache>,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Options { max_triangles: MAX_TRIANGLES, meshes: None }
    }
}

/// As [`parse`], with `options`.
pub fn parse_with(
    text: &str,
    origin: &Path,
    format: Format,
    options: &Options,
) -> Result<Scene, SceneError> {
    parse_with_warnings(text, origin, format, options).map(|(scene, _)| scene)
}

/// As [`parse_with`], also returning the warnings of [`load_with_warnings`].
pub fn parse_with_warnings(
    text: &str,
    origin: &Path,
    format: Format,
    options: &Options,
) -> Result<(Scene, Vec<String>), SceneError> {
    parse_with_sets(text, origin, format, options, &[])
}

/// As [`parse_with_warnings`], with each of `sets` (`--set KEY=VALUE`) written over the
/// text before it is checked: the file's own errors keep their lines, and an error in a
/// set value names the flag.
pub fn parse_with_sets(
    text: &str,
    origin: &Path,
    format: Format,
    options: &Options,
    sets: &[Set],
) -> Result<(Scene, Vec<String>), SceneError> {
    let mut ctx = check::Ctx::new(text, origin, format, options);
    let file: file::SceneFile = match format {
        Format::Toml => toml::from_str(text).map_err(|e| ctx.toml_error(&e))?,
        Format::Json => {
            ctx.json_top_level()?;
            serde_json::from_str(text).map_err(|e| ctx.json_error(&e))?
        }
    };
    let file = if sets.is_empty() { file } else { set::apply_all(&mut ctx, sets)? };
    let scene = build::scene(&ctx, file)?;
    Ok((scene, ctx.warnings.into_inner()))
}

/// As [`load_with_warnings`], with `sets` written over the file ([`parse_with_sets`])
/// and `options`; without a path, over the embedded default scene.
pub fn load_with_sets(
    path: Option<&Path>,
    sets: &[Set],
    options: &Options,
) -> Result<(Scene, Vec<String>), SceneError> {
    let Some(path) = path else {
        let origin = Path::new("scenes/default.toml");
        return parse_with_sets(DEFAULT_SCENE, origin, Format::Toml, options, sets);
    };
    let format = Format::from_path(path).ok_or_else(|| {
        SceneError::file(path, "unknown scene format: the file name must end in .toml or .json")
    })?;
    let text = crate::input::read_text(path, crate::input::Kind::Scene)
        .map_err(|e| SceneError { file: e.file, line: e.line, key: None, message: e.message })?;
    parse_with_sets(&text, path, format, options, sets)
}

/// The text of the embedded default scene, `scenes/default.toml`.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/default.toml");

/// The embedded default scene: procedural shapes only, so it renders anywhere.
pub fn default_scene() -> Scene {
    // The embedded text is tested to load (tests/integration/scene.rs); failing here is a build defect.
    parse(DEFAULT_SCENE, Path::new("scenes/default.toml"), Format::Toml)
        .unwrap_or_else(|e| panic!("the embedded default scene is invalid: {e}"))
}

/// Output image settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear intensity of pixels no surface covers.
    pub background: Rgb,
}

impl ImageSettings {
    /// What a scene file's absent `[image]` keys take.
    pub const DEFAULT: ImageSettings =
        ImageSettings { width: 800, height: 600, background: Rgb::ZERO };
}

impl Default for ImageSettings {
    fn default() -> Self {
        ImageSettings::DEFAULT
    }
}

/// One object: a world-space mesh and its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// A name for messages.
    pub name: String,
    /// The mesh, already transformed to world space.
    pub mesh: Mesh,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// The object's own shading method, overriding the scene's.
    pub shading: Option<Shading>,
    /// The object's own back-face rule, overriding the scene's.
    pub back_faces: Option<BackFaces>,
    /// Whether the object casts shadows.
    pub cast_shadows: bool,
    /// Whether the object receives shadows.
    pub receive_shadows: bool,
    /// The closed-form shape the ray tracer intersects instead of `mesh` (with
    /// `[trace] analytic`), for a sphere, icosphere or cylinder primitive; `None` for
    /// everything else (the rasterizer always draws `mesh`).
    pub analytic: Option<Analytic>,
}

/// A primitive as its closed form: the unit shape and its placement in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Analytic {
    /// The unit shape, in object space.
    pub shape: Exact,
    /// `M`, object to world: the object's `T · R · S`.
    pub to_world: Mat4,
    /// `M⁻¹`, world to object.
    pub to_object: Mat4,
}

impl Analytic {
    /// `shape` placed by `to_world` (invertible: its scale factors are non-zero).
    pub fn new(shape: Exact, to_world: Mat4) -> Self {
        Analytic { shape, to_world, to_object: to_world.inverse() }
    }
}

/// The unit shapes with a closed-form ray intersection: those of the `sphere` (and
/// `icosphere`) and `cylinder` primitives, which their meshes tessellate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exact {
    /// `|x| = 1`.
    Sphere,
    /// `x² + z² = 1`, `|y| ≤ 1`, with the discs `y = ±1`, `x² + z² ≤ 1` if `capped`.
    Cylinder {
        /// Whether the discs close its ends.
        capped: bool,
    },
}

impl Object {
    /// An object of `mesh` with material index `material`, using the scene's shading
    /// method and back-face rule, casting and receiving shadows.
    pub fn new(name: &str, mesh: Mesh, material: usize) -> Self {
        Object {
            name: name.to_string(),
            mesh,
            material,
            shading: None,
            back_faces: None,
            cast_shadows: true,
            receive_shadows: true,
            analytic: None,
        }
    }

    /// The method it is drawn with: its own `shading`, else the scene's `default`.
    pub fn method(&self, default: Shading) -> Shading {
        self.shading.unwrap_or(default)
    }
}

impl Scene {
    /// Whether the rasterizer draws any object with `method` (what decides whether a
    /// setting only that method reads, such as Gouraud's `interpolation`, is read at all).
    pub fn draws_with(&self, method: Shading) -> bool {
        self.objects.iter().any(|o| o.method(self.render.shading) == method)
    }

    /// Renders every object with `method`, the scene's and the objects' own choices
    /// replaced (what `--shading` does).
    pub fn set_shading(&mut self, method: Shading) {
        self.render.shading = method;
        self.objects.iter_mut().for_each(|o| o.shading = None);
    }

    /// A copy of the scene with every object rendered by `method`.
    pub fn with_shading(&self, method: Shading) -> Scene {
        let mut scene = self.clone();
        scene.set_shading(method);
        scene
    }
}

/// A complete, validated scene in world space.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    /// Output image settings.
    pub image: ImageSettings,
    /// The camera.
    pub camera: Camera,
    /// Rendering settings.
    pub render: RenderSettings,
    /// Ambient level, lights (with their shadow settings) and specular form.
    pub illumination: Illumination,
    /// Materials, referenced by index from objects.
    pub materials: Vec<Material>,
    /// The objects.
    pub objects: Vec<Object>,
    /// The ray tracer's settings.
    pub trace: TraceSettings,
    /// How intensities are displayed (`[display]`).
    pub display: crate::display::DisplaySpec,
    /// The spectra of a spectral scene (`[spectral]`), `None` for an RGB one. Renderers
    /// need not look: [`Scene::surface`] applies them.
    pub spectral: Option<SpectralScene>,
}
