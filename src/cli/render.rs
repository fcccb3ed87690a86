//! `illum render`: a scene file (or the embedded default scene) to an image file.

use super::BadInput;
use crate::display::{self, DisplayArgs};
use crate::lighting::SpecularForm;
use crate::output::save;
use crate::scene::Renderer;
use crate::scene::{self, Scene};
use crate::shade::render::{render_scalar, render_with_maps};
use crate::shade::{Interpolation, Shading};
use crate::shadow::ShadowMaps;
use crate::trace::{self, TraceOptions};
use anyhow::{Context, Result};
use clap::ValueEnum;
use std::path::{Path, PathBuf};

/// Shading methods as command-line values.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadingArg {
    /// Constant intensity per polygon.
    Flat,
    /// Interpolated vertex intensities.
    Gouraud,
    /// Interpolated normals, the model per pixel.
    Phong,
    /// Bishop & Weimer's Taylor-series Phong.
    FastPhong,
}

impl From<ShadingArg> for Shading {
    fn from(s: ShadingArg) -> Shading {
        match s {
            ShadingArg::Flat => Shading::Flat,
            ShadingArg::Gouraud => Shading::Gouraud,
            ShadingArg::Phong => Shading::Phong,
            ShadingArg::FastPhong => Shading::FastPhong,
        }
    }
}

/// Specular forms as command-line values.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularArg {
    /// `(N·H)^n_s`.
    Blinn,
    /// `(V·R)^n_s`.
    Phong,
}

/// Gouraud interpolation as command-line values.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum InterpolationArg {
    /// Perspective-correct.
    Perspective,
    /// The lecture's screen-space recurrences.
    Screen,
}

/// Options shared by `render` and `compare`: the scene and what overrides it.
#[derive(clap::Args, Debug, Clone)]
pub struct SceneArgs {
    /// Scene file (.toml or .json); the embedded default scene when omitted.
    pub scene: Option<PathBuf>,
    /// Surface-rendering method for every object (overrides the scene).
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,
    /// Specular term (overrides the scene).
    #[arg(long, value_enum)]
    pub specular: Option<SpecularArg>,
    /// Gouraud interpolation (overrides the scene).
    #[arg(long, value_enum)]
    pub interpolation: Option<InterpolationArg>,
    /// Image size WxH (overrides the scene).
    #[arg(long, value_parser = super::parse_size)]
    pub size: Option<(u32, u32)>,
}

impl SceneArgs {
    /// Loads the scene and applies the overrides.
    pub fn load(&self) -> Result<Scene> {
        let mut scene = match &self.scene {
            Some(path) => scene::load(path)?,
            None => scene::default_scene(),
        };
        if let Some(s) = self.shading {
            scene.render.shading = s.into();
            scene.objects.iter_mut().for_each(|o| o.shading = None);
        }
        if let Some(s) = self.specular {
            scene.illumination.form = match s {
                SpecularArg::Blinn => SpecularForm::Blinn,
                SpecularArg::Phong => SpecularForm::Phong,
            };
        }
        if let Some(i) = self.interpolation {
            scene.render.interpolation = match i {
                InterpolationArg::Perspective => Interpolation::Perspective,
                InterpolationArg::Screen => Interpolation::Screen,
            };
        }
        if let Some((w, h)) = self.size {
            scene.image.width = w;
            scene.image.height = h;
        }
        Ok(scene)
    }
}

/// Options of `illum render`.
#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// The scene and its overrides.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output image (.png, .ppm, .pgm, .pbm).
    #[arg(short, long, default_value = "illum.png")]
    pub output: PathBuf,
    /// Renderer (overrides the scene's `[render] renderer`).
    #[arg(long, value_enum)]
    pub renderer: Option<RendererArg>,
    /// Ray tracer: `n` for `n × n` samples per pixel (overrides `[trace] samples`).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Ray tracer: recursion depth limit (overrides `[trace] max_depth`).
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Ray tracer: Schlick's approximation for the Fresnel reflectance w(θ).
    #[arg(long)]
    pub schlick: bool,
    /// Write every light's shadow map (each face) as a PNG into this directory.
    #[arg(long, value_name = "DIR")]
    pub dump_shadow_maps: Option<PathBuf>,
    /// Rasterize through the scalar reference path (one pixel at a time) instead of the
    /// SIMD path (several pixels at once); for checking the two against each other.
    #[arg(long)]
    pub scalar: bool,
    /// How intensities are displayed (override the scene's `[display]`).
    #[command(flatten)]
    pub display: DisplayArgs,
}

/// Renderers as command-line values.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RendererArg {
    /// The polygon rasterizer.
    Raster,
    /// The ray tracer.
    Raytrace,
}

impl RenderArgs {
    /// The ray tracer's options: the scene's `[trace]` with the command line's overrides.
    fn trace_options(&self, scene: &Scene) -> TraceOptions {
        let t = &scene.trace;
        TraceOptions {
            max_depth: self.max_depth.unwrap_or(t.max_depth),
            samples: self.samples.unwrap_or(t.samples),
            frosted_samples: t.frosted_samples,
            schlick: self.schlick || t.schlick,
            progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        }
    }
}

/// Checks the output path before any work is done.
pub fn check_output(path: &Path) -> Result<()> {
    crate::output::Format::from_path(path).map_err(|e| BadInput(e.to_string()))?;
    Ok(())
}

/// Runs `work` with a spinner on stderr when stderr is a terminal (the ray tracer has its
/// own progress bar; a raster frame has no natural progress count).
pub fn with_spinner<T>(message: &'static str, work: impl FnOnce() -> T) -> T {
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return work();
    }
    let spinner = indicatif::ProgressBar::new_spinner().with_message(message);
    spinner.enable_steady_tick(std::time::Duration::from_millis(100));
    let out = work();
    spinner.finish_and_clear();
    out
}

/// Renders and writes the image.
pub fn run(args: &RenderArgs) -> Result<()> {
    check_output(&args.output)?;
    let scene = args.scene.load()?;
    let mut spec = scene.display.clone();
    args.display.apply_to(&mut spec);
    spec.validate()?;
    let renderer = match args.renderer {
        Some(RendererArg::Raytrace) => Renderer::Raytrace,
        Some(RendererArg::Raster) => Renderer::Raster,
        None => scene.render.renderer,
    };
    // Shadow maps are built once: the rasterizer uses them, and they are dumped if asked.
    let maps = match (renderer, &args.dump_shadow_maps) {
        (Renderer::Raster, _) | (_, Some(_)) => ShadowMaps::build(&scene),
        (Renderer::Raytrace, None) => ShadowMaps::none(),
    };
    if let Some(dir) = &args.dump_shadow_maps {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create", dir.display()))?;
        for path in crate::shadow::dump::dump(&maps, dir)? {
            eprintln!("wrote {}", path.display());
        }
    }
    let pixels = match renderer {
        Renderer::Raster => {
            let render = if args.scalar { render_scalar } else { render_with_maps };
            with_spinner("rasterizing", || render(&scene, None, &maps).pixels())
        }
        Renderer::Raytrace => trace::render(&scene, &args.trace_options(&scene))?,
    };
    let (w, h) = (scene.image.width, scene.image.height);
    let image = display::apply(&spec, w, h, &pixels)?;
    save(&args.output, &image).with_context(|| format!("writing {}", args.output.display()))?;
    eprintln!("wrote {} ({}x{})", args.output.display(), image.width, image.height);
    Ok(())
}
