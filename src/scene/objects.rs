//! `[[objects]]`: a mesh file or a procedural primitive, its material, its transform to
//! world space and its per-object overrides.

use super::check::{show_triple, Checked, Ctx};
use super::error::KeyPath;
use super::file::{ObjectFile, PrimitiveKind, Triple};
use super::{Analytic, Exact, Object};
use crate::lighting::Material;
use crate::mesh::obj::{self, ObjOptions};
use crate::mesh::primitives::{self, MAX_ICO_SUBDIVISIONS, MAX_SEGMENTS};
use crate::mesh::{teapot, Mesh, NormalMode};
use glam::{Mat4, Vec3};
use std::path::{Path, PathBuf};

/// Every object, in world space. Materials of mesh files (and the default material, if
/// an object needs it) are appended to `materials`; the scene's own come first.
pub(crate) fn objects(
    ctx: &Ctx,
    path: &KeyPath,
    files: &[ObjectFile],
    materials: &mut Vec<Material>,
) -> Checked<Vec<Object>> {
    let mut table = MaterialTable { named: materials.len(), materials };
    let mut objects = Vec::with_capacity(files.len());
    for (i, f) in files.iter().enumerate() {
        objects.extend(object(ctx, &path.index(i), f, &mut table)?);
    }
    Ok(objects)
}

/// The scene's materials, looked up by name, plus those appended for objects.
struct MaterialTable<'a> {
    /// How many of `materials` the scene file defines (the rest are appended).
    named: usize,
    materials: &'a mut Vec<Material>,
}

impl MaterialTable<'_> {
    /// The index of the scene material called `name`.
    fn named(&self, name: &str) -> Option<usize> {
        self.materials[..self.named].iter().position(|m| m.name == name)
    }

    /// The index of `m`, appending it unless an appended material equals it.
    fn add(&mut self, m: Material) -> usize {
        let appended = &self.materials[self.named..];
        match appended.iter().position(|a| *a == m) {
            Some(i) => self.named + i,
            None => {
                self.materials.push(m);
                self.materials.len() - 1
            }
        }
    }

    /// The material of an object that names none: the scene's `default`, if it defines
    /// one, else [`Material::default`].
    fn fallback(&mut self) -> usize {
        self.named("default").unwrap_or_else(|| self.add(Material::default()))
    }

    fn names(&self) -> String {
        let names: Vec<_> = self.materials[..self.named].iter().map(|m| m.name.as_str()).collect();
        if names.is_empty() {
            "none are defined".to_string()
        } else {
            format!("defined: {}", names.join(", "))
        }
    }
}

/// One `[[objects]]` entry: one object, or one per part of a mesh file.
fn object(
    ctx: &Ctx,
    path: &KeyPath,
    f: &ObjectFile,
    table: &mut MaterialTable,
) -> Checked<Vec<Object>> {
    let material = match &f.material {
        Some(name) => {
            let key = path.key("material");
            let message = || format!("unknown material `{name}` ({})", table.names());
            Some(table.named(name).ok_or_else(|| ctx.error(&key, message()))?)
        }
        None => None,
    };
    // Built parts are moved into the objects; only a cache's shared ones are copied.
    let parts = match ctx.meshes {
        Some(cache) => {
            let key = format!("{}\n{}", ctx.file.display(), geometry_key(f));
            std::sync::Arc::unwrap_or_clone(cache.get_or(key, || placed_parts(ctx, path, f))?)
        }
        None => placed_parts(ctx, path, f)?,
    };
    let analytic = analytic(ctx, path, f)?;
    let name = f.name.clone().unwrap_or_else(|| default_name(f));
    let several = parts.len() > 1;
    let mut objects = Vec::with_capacity(parts.len());
    for (part, mesh, mtl) in parts {
        let triangles = mesh.triangles.len() as u64;
        within_budget(ctx, path, triangles)?;
        ctx.triangles.set(ctx.triangles.get() + triangles);
        let material = match (material, mtl) {
            (Some(m), _) => m,
            (None, Some(mtl)) => table.add(mtl),
            (None, None) => table.fallback(),
        };
        let name = if several { format!("{name}/{part}") } else { name.clone() };
        objects.push(Object {
            shading: f.shading,
            back_faces: f.back_faces,
            cast_shadows: f.cast_shadows.unwrap_or(true),
            receive_shadows: f.receive_shadows.unwrap_or(true),
            analytic,
            ..Object::new(&name, mesh, material)
        });
    }
    Ok(objects)
}

/// The closed form of a sphere, icosphere or cylinder primitive, with its transform
/// (checked again here: the mesh may come from the cache).
fn analytic(ctx: &Ctx, path: &KeyPath, f: &ObjectFile) -> Checked<Option<Analytic>> {
    let shape = match f.primitive {
        Some(PrimitiveKind::Sphere | PrimitiveKind::Icosphere) => Exact::Sphere,
        Some(PrimitiveKind::Cylinder) => Exact::Cylinder { capped: f.capped.unwrap_or(true) },
        _ => return Ok(None),
    };
    let analytic = Analytic::new(shape, transform(ctx, path, f)?);
    if !analytic.to_object.is_finite() {
        let message = "too small: the transform cannot be inverted in 32-bit floats";
        return Err(ctx.error(&path.key("scale"), message));
    }
    Ok(Some(analytic))
}

/// A mesh part: its name, its mesh and its file's material.
pub(crate) type Part = (String, Mesh, Option<Material>);

/// An object's parts in world space: its mesh file's or its primitive's, transformed.
fn placed_parts(ctx: &Ctx, path: &KeyPath, f: &ObjectFile) -> Checked<Vec<Part>> {
    let transform = transform(ctx, path, f)?;
    let normals = f.normals.unwrap_or_default();
    let weld = f.weld.unwrap_or(false);
    let mut parts = match (&f.mesh, f.primitive) {
        (Some(_), Some(_)) => {
            return Err(ctx.error(&path.key("primitive"), "give `mesh` or `primitive`, not both"))
        }
        (None, None) => {
            let message = "missing: an object needs `mesh = \"file.obj\"` or `primitive = \"...\"`";
            return Err(ctx.error(&path.key("mesh"), message));
        }
        (Some(file), None) => mesh_file(ctx, path, f, file, ObjOptions { normals, weld })?,
        (None, Some(kind)) => {
            vec![(kind_name(kind).to_string(), primitive(ctx, path, f, kind)?, None)]
        }
    };
    for (_, mesh, _) in &mut parts {
        within_budget(ctx, path, mesh.triangles.len() as u64)?;
        place(ctx, path, mesh, transform, normals, weld)?;
    }
    Ok(parts)
}

/// What an object's parts are made of: every key of its geometry and transform (not its
/// name, material or flags), as written.
fn geometry_key(f: &ObjectFile) -> String {
    format!(
        "{:?}",
        (
            (&f.mesh, f.primitive, f.segments, f.rings, f.sides, f.subdivisions, f.capped),
            (f.major, f.minor, f.level, f.translate, f.rotate, f.scale, f.normals, f.weld),
        )
    )
}

/// The parts of an OBJ file, its path relative to the scene file's directory.
fn mesh_file(
    ctx: &Ctx,
    path: &KeyPath,
    f: &ObjectFile,
    file: &str,
    options: ObjOptions,
) -> Checked<Vec<Part>> {
    reject_parameters(ctx, path, f, None)?;
    let key = path.key("mesh");
    let resolved = resolve(ctx.file, file);
    let left = ctx.max_triangles.saturating_sub(ctx.triangles.get());
    let (parts, warnings) =
        obj::load_within(&resolved, &options, left).map_err(|e| ctx.error(&key, e.to_string()))?;
    ctx.warnings.borrow_mut().extend(warnings);
    if parts.is_empty() {
        return Err(ctx.error(&key, format!("{}: no faces", resolved.display())));
    }
    Ok(parts.into_iter().map(|p| (p.name, p.mesh, p.material)).collect())
}

/// `file` relative to the directory of the scene file `scene` (absolute paths as given).
fn resolve(scene: &Path, file: &str) -> PathBuf {
    let file = Path::new(file);
    match scene.parent() {
        Some(dir) if file.is_relative() => dir.join(file),
        _ => file.to_path_buf(),
    }
}

fn default_name(f: &ObjectFile) -> String {
    match (&f.mesh, f.primitive) {
        (Some(file), _) => {
            Path::new(file).file_stem().map_or(file.clone(), |s| s.to_string_lossy().into())
        }
        (None, Some(kind)) => kind_name(kind).to_string(),
        (None, None) => "object".to_string(),
    }
}

/// `M = T · R_z · R_y · R_x · S`: scaled, then rotated about X, then Y, then Z (degrees),
/// then translated.
fn transform(ctx: &Ctx, path: &KeyPath, f: &ObjectFile) -> Checked<Mat4> {
    let translate = match f.translate {
        Some(t) => ctx.vec3(&path.key("translate"), t)?,
        None => Vec3::ZERO,
    };
    let rotate = match f.rotate {
        Some(r) => ctx.vec3(&path.key("rotate"), r)?,
        None => Vec3::ZERO,
    };
    let scale = f.scale.unwrap_or(Triple::Scalar(1.0));
    let s = scale.channels();
    if !s.iter().all(|c| c.is_finite() && *c != 0.0) {
        let message = format!("must be finite and non-zero, got {}", show_triple(scale));
        return Err(ctx.error(&path.key("scale"), message));
    }
    let r = rotate * std::f32::consts::PI / 180.0;
    let rotation =
        Mat4::from_rotation_z(r.z) * Mat4::from_rotation_y(r.y) * Mat4::from_rotation_x(r.x);
    Ok(Mat4::from_translation(translate) * rotation * Mat4::from_scale(Vec3::from_array(s)))
}

/// Moves `mesh` to world space ([`Mesh::transform`] keeps a mirrored mesh's winding
/// counter-clockwise from outside); `average` and `area` normals are then recomputed from
/// the world-space polygons.
fn place(
    ctx: &Ctx,
    path: &KeyPath,
    mesh: &mut Mesh,
    m: Mat4,
    mode: NormalMode,
    weld: bool,
) -> Checked<()> {
    mesh.transform(m);
    if !mesh.positions.iter().all(|p| p.is_finite()) {
        let message = "the transform takes the mesh beyond the range of 32-bit floats";
        return Err(ctx.error(path, message));
    }
    if mode == NormalMode::Auto {
        return Ok(());
    }
    let counts: Vec<u32> = mesh.polygons.iter().map(|p| p.count).collect();
    let corners = std::mem::take(&mut mesh.corners);
    let positions = std::mem::take(&mut mesh.positions);
    *mesh = Mesh::from_corners(positions, &corners, &counts, None, mode, weld)
        .map_err(|e| ctx.error(path, format!("bad geometry: {e}")))?;
    Ok(())
}

/// The primitive's name in scene files.
fn kind_name(kind: PrimitiveKind) -> &'static str {
    match kind {
        PrimitiveKind::Sphere => "sphere",
        PrimitiveKind::Icosphere => "icosphere",
        PrimitiveKind::Cube => "cube",
        PrimitiveKind::Plane => "plane",
        PrimitiveKind::Cylinder => "cylinder",
        PrimitiveKind::Torus => "torus",
        PrimitiveKind::Teapot => "teapot",
    }
}

/// The most triangles a primitive may have (about 1 GB of mesh).
pub(super) const MAX_PRIMITIVE_TRIANGLES: u64 = 20_000_000;

/// A primitive's mesh from its parameters, each checked against its range. Meshes of
/// small primitives are kept for the rest of the parse ([`Ctx::shapes`]): a scene of many
/// equal shapes builds each once.
fn primitive(ctx: &Ctx, path: &KeyPath, f: &ObjectFile, kind: PrimitiveKind) -> Checked<Mesh> {
    let shape = shape(ctx, path, f, kind)?;
    let mut kept = ctx.shapes.borrow_mut();
    if let Some((_, mesh)) = kept.iter().find(|(s, _)| *s == shape) {
        return Ok(mesh.clone());
    }
    let mesh = shape.build();
    if kept.len() < MAX_KEPT_SHAPES && mesh.triangles.len() <= MAX_KEPT_TRIANGLES {
        kept.push((shape, mesh.clone()));
    }
    Ok(mesh)
}

/// The most primitive meshes one parse keeps, and the most triangles each may have.
const MAX_KEPT_SHAPES: usize = 16;
const MAX_KEPT_TRIANGLES: usize = 100_000;

/// A primitive with its parameters checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Shape {
    /// `"sphere"` and its parameters.
    Sphere { segments: u32, rings: u32 },
    /// `"icosphere"` and its parameters.
    Icosphere { subdivisions: u32 },
    /// `"cube"`, which has none.
    Cube,
    /// `"plane"` and its parameters.
    Plane { subdivisions: u32 },
    /// `"cylinder"` and its parameters.
    Cylinder { segments: u32, capped: bool },
    /// `"torus"` and its parameters.
    Torus { major: f32, minor: f32, segments: u32, sides: u32 },
    /// `"teapot"` and its parameters.
    Teapot { level: u32 },
}

impl Shape {
    /// Its mesh, before the object's transform.
    fn build(self) -> Mesh {
        match self {
            Shape::Sphere { segments, rings } => primitives::uv_sphere(segments, rings),
            Shape::Icosphere { subdivisions } => primitives::icosphere(subdivisions),
            Shape::Cube => primitives::cube(),
            Shape::Plane { subdivisions } => primitives::plane(subdivisions),
            Shape::Cylinder { segments, capped } => primitives::cylinder(segments, capped),
            Shape::Torus { major, minor, segments, sides } => {
                primitives::torus(major, minor, segments, sides)
            }
            Shape::Teapot { level } => teapot::teapot(level),
        }
    }
}

/// The primitive's parameters, each checked against its range.
fn shape(ctx: &Ctx, path: &KeyPath, f: &ObjectFile, kind: PrimitiveKind) -> Checked<Shape> {
    reject_parameters(ctx, path, f, Some(kind))?;
    let int = |key: &str, v: Option<u32>, default: u32, range| {
        ctx.int_within(&path.key(key), v.unwrap_or(default), range)
    };
    Ok(match kind {
        PrimitiveKind::Sphere => {
            let segments = int("segments", f.segments, 64, 3..=MAX_SEGMENTS)?;
            let rings = int("rings", f.rings, 32, 2..=MAX_SEGMENTS)?;
            check_triangles(ctx, path, 2 * segments as u64 * rings as u64)?;
            Shape::Sphere { segments, rings }
        }
        PrimitiveKind::Icosphere => {
            let subdivisions = int("subdivisions", f.subdivisions, 3, 0..=MAX_ICO_SUBDIVISIONS)?;
            Shape::Icosphere { subdivisions }
        }
        PrimitiveKind::Cube => Shape::Cube,
        PrimitiveKind::Plane => {
            let subdivisions = int("subdivisions", f.subdivisions, 1, 1..=MAX_SEGMENTS)?;
            check_triangles(ctx, path, 2 * subdivisions as u64 * subdivisions as u64)?;
            Shape::Plane { subdivisions }
        }
        PrimitiveKind::Cylinder => {
            let segments = int("segments", f.segments, 64, 3..=MAX_SEGMENTS)?;
            Shape::Cylinder { segments, capped: f.capped.unwrap_or(true) }
        }
        PrimitiveKind::Torus => {
            let positive = |key: &str, v: Option<f32>, default: f32| {
                ctx.within(&path.key(key), v.unwrap_or(default), "(0, inf)", |v| v > 0.0)
            };
            let major = positive("major", f.major, 1.0)?;
            let minor = positive("minor", f.minor, 0.25)?;
            let segments = int("segments", f.segments, 64, 3..=MAX_SEGMENTS)?;
            let sides = int("sides", f.sides, 32, 3..=MAX_SEGMENTS)?;
            check_triangles(ctx, path, 2 * segments as u64 * sides as u64)?;
            Shape::Torus { major, minor, segments, sides }
        }
        PrimitiveKind::Teapot => {
            Shape::Teapot { level: int("level", f.level, 8, 1..=teapot::MAX_LEVEL)? }
        }
    })
}

/// Refuses a primitive of `triangles` triangles beyond [`MAX_PRIMITIVE_TRIANGLES`], or
/// beyond what the scene's triangle budget has left.
fn check_triangles(ctx: &Ctx, path: &KeyPath, triangles: u64) -> Checked<()> {
    if triangles > MAX_PRIMITIVE_TRIANGLES {
        let message =
            format!("{triangles} triangles is more than the limit of {MAX_PRIMITIVE_TRIANGLES}");
        return Err(ctx.error(path, message));
    }
    within_budget(ctx, path, triangles)
}

/// Refuses `triangles` more when the scene's objects would then exceed its budget
/// ([`super::Options::max_triangles`]).
fn within_budget(ctx: &Ctx, path: &KeyPath, triangles: u64) -> Checked<()> {
    let total = ctx.triangles.get() + triangles;
    if total > ctx.max_triangles {
        let message = format!(
            "the scene's objects would have {total} triangles, more than the limit of {}",
            ctx.max_triangles
        );
        return Err(ctx.error(path, message));
    }
    Ok(())
}

/// A parameter that the primitive (or a mesh file, `kind = None`) does not take is an error.
fn reject_parameters(
    ctx: &Ctx,
    path: &KeyPath,
    f: &ObjectFile,
    kind: Option<PrimitiveKind>,
) -> Checked<()> {
    use PrimitiveKind::*;
    let parameters: [(&str, bool, &[PrimitiveKind]); 8] = [
        ("segments", f.segments.is_some(), &[Sphere, Cylinder, Torus]),
        ("rings", f.rings.is_some(), &[Sphere]),
        ("sides", f.sides.is_some(), &[Torus]),
        ("subdivisions", f.subdivisions.is_some(), &[Icosphere, Plane]),
        ("capped", f.capped.is_some(), &[Cylinder]),
        ("major", f.major.is_some(), &[Torus]),
        ("minor", f.minor.is_some(), &[Torus]),
        ("level", f.level.is_some(), &[Teapot]),
    ];
    for (key, given, takers) in parameters {
        if given && !kind.is_some_and(|k| takers.contains(&k)) {
            let what = kind.map_or("a mesh file".to_string(), |k| format!("a {}", kind_name(k)));
            let takers: Vec<_> = takers.iter().map(|&k| kind_name(k)).collect();
            let message = format!("not a parameter of {what} (only of: {})", takers.join(", "));
            return Err(ctx.error(&path.key(key), message));
        }
    }
    Ok(())
}
