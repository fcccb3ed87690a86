//! `illum render`: a scene file (or the embedded default scene) to an image file.
//!
//! Every flag that mirrors a scene key is applied to the loaded scene, then checked with
//! the same rule as the key ([`Scene`]'s own checks), so the renderers see one scene.

use super::memory::MemoryLimit;
use super::sweep::{parse_set_list, SetList};
use super::BadInput;
use anyhow::Result;
use illum::display::{self, DisplayArgs, DisplayError};
use illum::lighting::SpecularForm;
use illum::memory::Estimate;
use illum::output::{save, Image8};
use illum::raster::Frame;
use illum::scene::InvalidScene;
use illum::scene::{self, FresnelChoice, Interpolation, MeshCache, Renderer, Scene, Shading};
use illum::shade::fast_phong::MAX_LIGHTS;
use illum::shade::{render_into, FastPhongPath, ObjectStats, PixelPath, RenderStats, Request};
use illum::shadow::ShadowMaps;
use illum::trace;
use std::path::{Path, PathBuf};

/// Options shared by `render` and `compare`: the scene and what overrides it for every
/// method.
#[derive(clap::Args, Debug, Clone)]
pub struct SceneArgs {
    /// Scene file (.toml or .json); the embedded default scene when omitted.
    pub scene: Option<PathBuf>,
    /// Specular term (overrides `[render] specular`).
    #[arg(long, value_enum)]
    pub specular: Option<SpecularForm>,
    /// How Gouraud's intensities and Phong's and fast Phong's normals are interpolated
    /// (overrides `[render] interpolation`).
    #[arg(long, value_enum)]
    pub interpolation: Option<Interpolation>,
    /// Fast Phong's angle limit in degrees, [0, 180]: a triangle whose vertex normals
    /// differ by more is shaded by exact Phong (overrides `[render] fast_phong_max_angle`).
    #[arg(long, value_name = "DEGREES", allow_negative_numbers = true, value_parser = parse_max_angle)]
    pub fast_phong_max_angle: Option<f32>,
    /// The highlight's Fresnel weight `k_s w(θ)/w(0)` for every material (overrides each
    /// `[materials.NAME] specular_fresnel`; `dielectric` uses each material's `eta`).
    #[arg(long, value_enum, value_name = "KIND")]
    pub specular_fresnel: Option<FresnelChoice>,
    /// Image size WxH (overrides `[image]`).
    #[arg(long, value_parser = super::parse_size)]
    pub size: Option<(u32, u32)>,
    /// How intensities are displayed (overrides the scene's `[display]`).
    #[command(flatten)]
    pub display: DisplayArgs,
    /// The most memory the render may be estimated to need before it is refused (e.g.
    /// 4G, 512M, or none); by default 3/4 of the memory this process may use.
    #[arg(long, value_name = "SIZE", allow_negative_numbers = true, value_parser = super::memory::parse_memory_limit)]
    pub memory_limit: Option<MemoryLimit>,
    /// Set a scene key, as in the scene file: `materials.red.ns=20`, `lights[0].intensity=0.5`,
    /// `objects.floor.shading=flat`; repeatable (`illum sweep`: a list, `ns=5,20,80`).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_set_list)]
    pub set: Vec<SetList>,
}

impl SceneArgs {
    /// Loads the scene with its `--set` values and applies the overrides.
    pub fn load(&self) -> Result<Scene> {
        self.load_with(&self.single_sets()?, None)
    }

    /// Each `--set` with its one value (a list of values is `illum sweep`'s).
    fn single_sets(&self) -> Result<Vec<scene::Set>> {
        let one = |list: &SetList| match list.0.as_slice() {
            [set] => Ok(set.clone()),
            sets => Err(BadInput(format!(
                "--set {}=…: {} values; a list of values is for illum sweep, give one here",
                sets[0].key(),
                sets.len()
            ))),
        };
        Ok(self.set.iter().map(one).collect::<Result<_, _>>()?)
    }

    /// Loads the scene with `sets` written over it (its meshes kept in `meshes`, if
    /// given) and applies the other overrides.
    pub fn load_with(&self, sets: &[scene::Set], meshes: Option<&MeshCache>) -> Result<Scene> {
        let options = scene::Options { meshes, ..Default::default() };
        let (mut scene, warnings) = scene::load_with_sets(self.scene.as_deref(), sets, &options)?;
        warnings.iter().for_each(|w| eprintln!("illum: warning: {w}"));
        if let Some(form) = self.specular {
            scene.illumination.form = form;
        }
        if let Some(i) = self.interpolation {
            scene.render.interpolation = i;
        }
        if let Some(angle) = self.fast_phong_max_angle {
            scene.render.fast_phong_max_angle = angle;
        }
        if let Some(choice) = self.specular_fresnel {
            set_specular_fresnel(&mut scene, choice)?;
        }
        if let Some((w, h)) = self.size {
            (scene.image.width, scene.image.height) = (w, h);
        }
        self.display.apply_to(&mut scene.display);
        // The file's [display] was valid when it loaded: what fails now is a flag's.
        scene.display.validate().map_err(|e| BadInput(display_flag_error(&e)))?;
        let (w, h) = (scene.image.width, scene.image.height);
        scene.display.output_size(w, h).map_err(|e| self.output_size_error(&e))?;
        Ok(scene)
    }

    /// Refuses `scene` (as it will be rendered) when its memory estimate is over the
    /// limit, with the estimate's parts and what to lower.
    pub fn check_memory(&self, scene: &Scene) -> Result<Estimate> {
        let estimate = Estimate::of(scene);
        if let Some((limit, source)) = super::memory::resolve(self.memory_limit) {
            let file = self.scene.as_ref().map(|p| format!("{}: ", p.display()));
            estimate
                .check(limit, &source)
                .map_err(|m| BadInput(format!("{}{m}", file.unwrap_or_default())))?;
        }
        Ok(estimate)
    }

    /// The display stage's output too large, in the words of the flags that made it so
    /// (the scene file's own keys were checked when it loaded).
    fn output_size_error(&self, e: &DisplayError) -> anyhow::Error {
        let flags = match (self.size.is_some(), self.display.halftone.is_some()) {
            (true, true) => "--size with --halftone",
            (true, false) => "--size",
            _ => "--halftone",
        };
        BadInput(format!("{flags}: {}", e.detail())).into()
    }
}

/// `--specular-fresnel`: every material's `specular_fresnel`, each checked by the key's
/// rule (`dielectric` needs the material's `eta ≠ 1`).
fn set_specular_fresnel(scene: &mut Scene, choice: FresnelChoice) -> Result<()> {
    for m in &mut scene.materials {
        m.specular_fresnel = choice.specular_fresnel();
        if let Err(e) = m.check() {
            let name = &m.name;
            return Err(
                BadInput(format!("--specular-fresnel: material `{name}`: {}", e.message)).into()
            );
        }
    }
    Ok(())
}

/// A display error in the words of the flags: the flag that set the key, and for a key
/// missing or out of place, the flag (not the `[display]` key) that chooses its transfer
/// or method. The scene file's own `[display]` was checked when it loaded, and a flag
/// choosing a transfer or method clears the keys of the one it replaces, so these were
/// made by flags: `--i0` is missing only after `--levels` chose the ladder, and a key out
/// of place was given by its flag.
pub fn display_flag_error(e: &DisplayError) -> String {
    let flag = match e.key() {
        Some("i0") => "--i0",
        Some("levels") => "--levels",
        Some("gamma") => "--gamma",
        Some("pattern") => "--halftone",
        Some("bayer") => "--dither",
        Some("output_levels") => "--device-levels",
        Some("serpentine") => "--serpentine",
        _ => return e.to_string(),
    };
    let owner_is_a_flag = match e {
        DisplayError::Missing { .. } => true,
        DisplayError::Conflict { why, .. } => why.starts_with("applies only with "),
        _ => false,
    };
    let keys_to_flags = [
        ("transfer = \"levels\"", "--levels"),
        ("transfer = \"gamma\"", "--gamma"),
        ("method = \"halftone\"", "--halftone"),
        ("method = \"ordered\"", "--dither bayerN"),
    ];
    let mut detail = e.detail();
    if owner_is_a_flag {
        detail = keys_to_flags.iter().fold(detail, |d, (key, flag)| d.replace(key, flag));
    }
    format!("{flag}: {detail}")
}

/// Options of `illum render`.
#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// The scene and its overrides.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Surface-rendering method for every object (overrides the scene's and the objects').
    #[arg(long, value_enum)]
    pub shading: Option<Shading>,
    /// Output image (.png, .ppm, .pgm, .pbm).
    #[arg(short, long, default_value = "illum.png")]
    pub output: PathBuf,
    /// Renderer (overrides `[render] renderer`).
    #[arg(long, value_enum)]
    pub renderer: Option<Renderer>,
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
    /// Rasterize through the scalar path: one pixel at a time, the same model and power
    /// tables as the default SIMD path (several pixels at once), which is tested against it.
    #[arg(long, conflicts_with = "reference")]
    pub scalar: bool,
    /// Print what each object's method did (fast Phong: triangles by Taylor series and
    /// by exact Phong, and why), or the rays the ray tracer traced, and the memory
    /// estimated before rendering against the peak measured after.
    #[arg(long)]
    pub stats: bool,
    /// Rasterize through the reference path: one pixel at a time with every power
    /// (`cos^n_s φ`, `cos^p γ`) by `powf` — the exact model through the same shaders.
    #[arg(long)]
    pub reference: bool,
}

impl RenderArgs {
    /// The scene with its `--set` values and every override applied and checked.
    pub fn load(&self) -> Result<Scene> {
        self.load_with(&self.scene.single_sets()?, None)
    }

    /// The scene with `sets` written over it (its meshes kept in `meshes`, if given) and
    /// every other override applied and checked.
    pub fn load_with(&self, sets: &[scene::Set], meshes: Option<&MeshCache>) -> Result<Scene> {
        let mut scene = self.scene.load_with(sets, meshes)?;
        if let Some(method) = self.shading {
            scene.set_shading(method);
        }
        if let Some(renderer) = self.renderer {
            scene.render.renderer = renderer;
        }
        let (interpolation, angle) = (&self.scene.interpolation, &self.scene.fast_phong_max_angle);
        let interpolating = (Shading::interpolates, "Gouraud, Phong or fast Phong");
        warn_if_unread(&scene, interpolation.is_some(), "--interpolation", interpolating);
        let fast_phong = (|m| m == Shading::FastPhong, "fast Phong");
        warn_if_unread(&scene, angle.is_some(), "--fast-phong-max-angle", fast_phong);
        let t = &mut scene.trace;
        t.samples = self.samples.unwrap_or(t.samples);
        t.max_depth = self.max_depth.unwrap_or(t.max_depth);
        t.schlick |= self.schlick;
        // The file's values were checked when it loaded: what fails now is a flag's.
        t.check().map_err(|e| BadInput(format!("--{}: {}", e.key.replace('_', "-"), e.message)))?;
        self.check_renderer_flags(scene.render.renderer)?;
        Ok(scene)
    }

    /// A flag that only one renderer reads, given while the other renders, is an error
    /// (it would change nothing): `--samples`, `--max-depth` and `--schlick` are the ray
    /// tracer's; `--shading`, `--interpolation`, `--scalar`, `--reference` and `--stats`
    /// the rasterizer's.
    fn check_renderer_flags(&self, renderer: Renderer) -> Result<()> {
        let (given, other, switch) = match renderer {
            Renderer::Raster => (self.tracer_flags(), "ray tracer", "raytrace"),
            Renderer::Raytrace => (self.raster_flags(), "rasterizer", "raster"),
        };
        match given.first() {
            None => Ok(()),
            Some(flag) => Err(BadInput(format!(
                "{flag}: only the {other} reads it, and this scene is rendered by the other \
                 renderer; add --renderer {switch} or leave out {flag}"
            ))
            .into()),
        }
    }

    /// The ray tracer's own flags that were given.
    fn tracer_flags(&self) -> Vec<&'static str> {
        let given = [
            (self.samples.is_some(), "--samples"),
            (self.max_depth.is_some(), "--max-depth"),
            (self.schlick, "--schlick"),
        ];
        given.into_iter().filter_map(|(g, flag)| g.then_some(flag)).collect()
    }

    /// The rasterizer's own flags that were given.
    fn raster_flags(&self) -> Vec<&'static str> {
        let given = [
            (self.shading.is_some(), "--shading"),
            (self.scene.interpolation.is_some(), "--interpolation"),
            (self.scene.fast_phong_max_angle.is_some(), "--fast-phong-max-angle"),
            (self.scalar, "--scalar"),
            (self.reference, "--reference"),
        ];
        given.into_iter().filter_map(|(g, flag)| g.then_some(flag)).collect()
    }
}

/// A flag read by some shading methods alone (`--interpolation`: every method but flat;
/// `--fast-phong-max-angle`: fast Phong), given while the rasterizer draws no object with
/// one of them, changes nothing: a warning says so. (The same key in a scene file is an
/// error; on the command line it may come with a `--shading` trying methods.)
fn warn_if_unread(
    scene: &Scene,
    given: bool,
    flag: &str,
    (reads, label): (impl Fn(Shading) -> bool, &str),
) {
    let drawn = scene.objects.iter().any(|o| reads(o.method(scene.render.shading)));
    let raster = scene.render.renderer == Renderer::Raster;
    if given && raster && !scene.objects.is_empty() && !drawn {
        eprintln!(
            "illum: warning: {flag}: only {label} shading reads it, and no object is drawn \
             with {label} (shading {}); it changes nothing",
            scene.render.shading.name()
        );
    }
}

/// `--fast-phong-max-angle`: a number of degrees in [`scene::RenderSettings::MAX_ANGLES`],
/// the range of the scene key.
fn parse_max_angle(s: &str) -> Result<f32, String> {
    let angle: f32 = s.parse().map_err(|e| format!("{e}"))?;
    match scene::RenderSettings::MAX_ANGLES.contains(&angle) {
        true => Ok(angle),
        false => Err(format!("must be in [0, 180] degrees, got {s}")),
    }
}

/// Checks the output path before any work is done.
pub fn check_output(path: &Path) -> Result<()> {
    illum::output::Format::from_path(path).map_err(|e| BadInput(e.to_string()))?;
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

/// A frame of `scene` and what its objects did.
fn rasterize(scene: &Scene, request: &Request) -> Result<(Frame, RenderStats), InvalidScene> {
    let image = &scene.image;
    let mut frame = Frame::new(image.width, image.height, image.background);
    let stats = render_into(&mut frame, scene, request)?;
    Ok((frame, stats))
}

/// One object's line of `--stats` on stderr.
fn print_stats(o: &ObjectStats) {
    let counts = match o.fast_phong {
        None => String::new(),
        Some(FastPhongPath::ExactForLights(n)) => {
            format!(
                ": exact Phong throughout ({n} lights; the Taylor path takes at most {MAX_LIGHTS})"
            )
        }
        Some(FastPhongPath::ExactForMirror) => {
            ": exact Phong throughout (a mirror: W_R E(R) needs the per-pixel normal)".into()
        }
        Some(FastPhongPath::Counted(c)) => format!(
            ": {} triangles by Taylor series, {} by exact Phong ({} diverging normals, \
             {} smaller than {} px², {} cut by a spot's edge, {} by the attenuation's clamp)",
            c.taylor,
            c.fallbacks(),
            c.diverging_normals,
            c.small,
            illum::shade::fast_phong::MIN_AREA,
            c.spot_edge,
            c.clamp_edge
        ),
    };
    eprintln!("object '{}': {}{counts}", o.name, o.method.name());
}

/// Renders and writes the image.
pub fn run(args: &RenderArgs) -> Result<()> {
    check_output(&args.output)?;
    let scene = args.load()?;
    let estimate = args.scene.check_memory(&scene)?;
    let image = image_of(args, &scene)?;
    save(&args.output, &image)?;
    if args.stats {
        print_memory(&estimate);
    }
    eprintln!("wrote {} ({}x{})", args.output.display(), image.width, image.height);
    Ok(())
}

/// The image `illum render` writes for `scene` (loaded by [`RenderArgs::load`]): its
/// frame by the renderer and pixel path the flags choose, through the display stage.
pub fn image_of(args: &RenderArgs, scene: &Scene) -> Result<Image8> {
    let renderer = scene.render.renderer;
    // Shadow maps are built once: the rasterizer uses them, and they are dumped if asked.
    let maps = match (renderer, &args.dump_shadow_maps) {
        (Renderer::Raster, _) | (_, Some(_)) => {
            with_spinner("building shadow maps", || ShadowMaps::build(scene))
        }
        (Renderer::Raytrace, None) => ShadowMaps::none(),
    };
    if let Some(dir) = &args.dump_shadow_maps {
        for path in illum::shadow::dump::dump(&maps, dir)? {
            eprintln!("wrote {}", path.display());
        }
    }
    let (w, h) = (scene.image.width, scene.image.height);
    let image = match renderer {
        Renderer::Raster => {
            let path = match (args.scalar, args.reference) {
                (_, true) => PixelPath::Reference,
                (true, _) => PixelPath::Scalar,
                _ => PixelPath::Wide,
            };
            let request = Request { maps: Some(&maps), path, stats: args.stats, envs: None };
            let (frame, stats) = with_spinner("rasterizing", || rasterize(scene, &request))?;
            stats.objects.iter().for_each(print_stats);
            if let Some(e) = &stats.environment {
                eprintln!(
                    "environment maps: {} mirror(s), 6 faces of {}² each, {} texels, built in {:.1} ms",
                    e.maps,
                    e.size,
                    e.texels,
                    e.seconds * 1e3
                );
            }
            display::apply_frame(&scene.display, &frame)?
        }
        Renderer::Raytrace => {
            let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
            let stats = |rays: trace::RayCounts| {
                if args.stats {
                    eprintln!(
                        "rays: {} primary, {} shadow, {} reflected or transmitted",
                        rays.primary, rays.shadow, rays.secondary
                    );
                }
            };
            // The default display stage is per pixel: the tracer writes its codes (no
            // image of intensities, 12 bytes a pixel of fresh memory).
            if let Some(codes) = display::plain_codes(&scene.display, w, h)? {
                let (pixels, rays) =
                    trace::render_piloted_as(scene, terminal, tell_estimate, codes)?;
                stats(rays);
                let data = pixels.into_flattened();
                return Ok(Image8 { width: w, height: h, channels: 3, data });
            }
            let (pixels, rays) = trace::render_piloted(scene, terminal, tell_estimate)?;
            stats(rays);
            display::apply(&scene.display, w, h, &pixels)?
        }
    };
    Ok(image)
}

/// A ray-traced image estimated to take at least this long is announced before it
/// starts.
const ANNOUNCE_SECONDS: f64 = 10.0;

/// Says on stderr how long the image will take, when that is long.
fn tell_estimate(pilot: trace::Pilot) {
    let seconds = pilot.estimate_seconds();
    if seconds >= ANNOUNCE_SECONDS {
        eprintln!(
            "illum: ray tracing will take about {} (estimated from {} of its {} pixels)",
            duration(seconds),
            pilot.pixels,
            pilot.of
        );
    }
}

/// `seconds` as `1 h 5 min`, `3 min 20 s` or `42 s`.
fn duration(seconds: f64) -> String {
    let s = seconds.round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, s % 3600 / 60),
    }
}

/// `--stats`: the memory estimated before rendering, part by part, and the peak measured.
fn print_memory(estimate: &Estimate) {
    let peak = super::memory::peak_resident();
    eprintln!(
        "memory: estimated {} ({} bytes), peak resident {} ({} bytes)",
        illum::memory::gib(estimate.total()),
        estimate.total(),
        peak.map_or("unknown".into(), illum::memory::gib),
        peak.unwrap_or(0)
    );
    for part in &estimate.parts {
        eprintln!("  {}: {}", part.what, illum::memory::gib(part.bytes));
    }
}
