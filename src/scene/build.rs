//! From the file as written to the validated [`Scene`]: defaults applied, every value
//! checked, each section by its own function.

use super::check::{Checked, Ctx};
use super::error::KeyPath;
use super::file::{CameraFile, ImageFile, RenderFile, SceneFile};
use super::{
    budget, check_size, lights, materials, objects, spectral, Camera, ImageSettings,
    RenderSettings, Scene, MAX_DIMENSION,
};
use crate::lighting::Illumination;

/// The scene described by `file`.
pub(crate) fn scene(ctx: &Ctx, file: SceneFile) -> Checked<Scene> {
    let root = KeyPath::default();
    let image = image(ctx, &root.key("image"), &file.image)?;
    let camera = camera(ctx, &root.key("camera"), &file.camera)?;
    let render = render(ctx, &root.key("render"), &file.render)?;
    let ambient = root.key("ambient").key("intensity");
    let i_a = match file.ambient.intensity {
        Some(t) => ctx.rgb(&ambient, t)?,
        None => glam::Vec3::ZERO,
    };
    let lights = lights::lights(ctx, &root.key("lights"), &file.lights)?;
    budget::check_shadow_budget(&lights).map_err(|m| ctx.error(&root.key("lights"), m))?;
    let mut materials = materials::materials(ctx, &root.key("materials"), &file.materials)?;
    let objects = objects::objects(ctx, &root.key("objects"), &file.objects, &mut materials)?;
    let mirrors = budget::mirrors(&objects, &materials);
    budget::check_env_budget(&render, mirrors)
        .map_err(|m| ctx.error(&root.key("render").key("env_map_size"), m))?;
    if objects.is_empty() {
        let message = "the scene has no objects: the image shows only the background";
        ctx.warnings.borrow_mut().push(format!("{}: {message}", ctx.file.display()));
    }
    // Flat shading interpolates nothing: `interpolation` given where every object is
    // drawn flat would be silently ignored.
    let interpolated = objects.iter().any(|o| o.method(render.shading).interpolates());
    if file.render.interpolation.is_some() && !objects.is_empty() && !interpolated {
        let message = format!(
            "applies only to Gouraud, Phong and fast Phong shading, and every object is drawn \
             with {} shading; leave it out or choose another shading",
            render.shading.name()
        );
        return Err(ctx.error(&root.key("render").key("interpolation"), message));
    }
    let form = file.render.specular.unwrap_or_default();
    let mut illumination = Illumination { i_a, lights, form };
    let mut spectral = spectral::spectral(ctx, &file, &mut illumination, &mut materials)?;
    if let Some(s) = &mut spectral {
        s.materials.resize(materials.len(), None); // those objects' MTL files brought
    }
    let trace = file.trace;
    trace.check().map_err(|e| ctx.error(&root.key("trace").key(e.key), e.message))?;
    let display = file.display;
    display.output_size(image.width, image.height).map_err(|e| {
        let table = root.key("display");
        ctx.error(&e.key().map_or(table.clone(), |k| table.key(k)), e.detail())
    })?;
    Ok(Scene { image, camera, render, illumination, materials, objects, trace, display, spectral })
}

fn image(ctx: &Ctx, path: &KeyPath, f: &ImageFile) -> Checked<ImageSettings> {
    let default = ImageSettings::default();
    let width = f.width.unwrap_or(default.width);
    let height = f.height.unwrap_or(default.height);
    ctx.int_within(&path.key("width"), width, 1..=MAX_DIMENSION)?;
    ctx.int_within(&path.key("height"), height, 1..=MAX_DIMENSION)?;
    check_size(width, height).map_err(|message| ctx.error(path, message))?;
    let background = match f.background {
        Some(t) => ctx.rgb(&path.key("background"), t)?,
        None => default.background,
    };
    Ok(ImageSettings { width, height, background })
}

fn camera(ctx: &Ctx, path: &KeyPath, f: &CameraFile) -> Checked<Camera> {
    let d = Camera::default();
    let point = |key: &str, v: Option<[f32; 3]>, default| match v {
        Some(v) => ctx.vec3(&path.key(key), v),
        None => Ok(default),
    };
    let eye = point("eye", f.eye, d.eye)?;
    let target = point("target", f.target, d.target)?;
    let up = point("up", f.up, d.up)?;
    // In f64: a squared length of f32 coordinates near 1e20 overflows f32.
    let view = target.as_dvec3() - eye.as_dvec3();
    if view.length() <= 1e-6 * eye.as_dvec3().length().max(1.0) {
        return Err(ctx.error(&path.key("target"), "must differ from eye"));
    }
    if view.normalize().cross(up.as_dvec3().normalize_or_zero()).length() < 1e-4 {
        let message = "must not be zero or parallel to the view direction (target - eye)";
        return Err(ctx.error(&path.key("up"), message));
    }
    let fov_y = f.fov_y.unwrap_or(d.fov_y);
    ctx.within(&path.key("fov_y"), fov_y, "(0, 180) degrees", |v| v > 0.0 && v < 180.0)?;
    let near = f.near.unwrap_or(d.near);
    ctx.within(&path.key("near"), near, "(0, far)", |v| v > 0.0)?;
    let far = f.far.unwrap_or(d.far);
    let what = format!("(near, inf) with near = {near}");
    ctx.within(&path.key("far"), far, &what, |v| v > near)?;
    Ok(Camera { eye, target, up, fov_y, near, far })
}

fn render(ctx: &Ctx, path: &KeyPath, f: &RenderFile) -> Checked<RenderSettings> {
    let d = RenderSettings::default();
    let key = path.key("fast_phong_max_angle");
    let max_angle = f.fast_phong_max_angle.unwrap_or(d.fast_phong_max_angle);
    let angles = RenderSettings::MAX_ANGLES;
    ctx.within(&key, max_angle, "[0, 180] degrees", |v| angles.contains(&v))?;
    let env_map_size = f.env_map_size.unwrap_or(d.env_map_size);
    ctx.int_within(&path.key("env_map_size"), env_map_size, RenderSettings::ENV_MAP_SIZES)?;
    Ok(RenderSettings {
        shading: f.shading.unwrap_or(d.shading),
        interpolation: f.interpolation.unwrap_or(d.interpolation),
        back_faces: f.back_faces.unwrap_or(d.back_faces),
        fast_phong_max_angle: max_angle,
        renderer: f.renderer.unwrap_or(d.renderer),
        env_map_size,
    })
}
