//! OBJ + MTL loading through `tobj`.
//!
//! The file is first checked line by line here ([`check`]), so that a malformed file
//! gets an error naming its line (tobj reports only an error kind) and tobj never sees
//! input it handles badly: numbers must parse and be finite, `v` has 3, 4 (`w ≠ 0`) or
//! 6 (with a colour, which is dropped) numbers, `vn` 3, `vt` 1–3, a face at least 3
//! corners whose indices (1-based, or negative counting back from the last element
//! defined) are in range. Comments are stripped and CRLF, tabs and repeated blanks
//! normalised before tobj parses the text, one line for one line, so line numbers agree.
//!
//! tobj splits the file into models at `o`, `g` and `usemtl`; each becomes one
//! [`ObjPart`]. Polygons stay whole (`triangulate: false`; [`Mesh::from_corners`] splits
//! them). Vertices are the file's positions (`single_index: false`), so the texture
//! seams of an OBJ with UVs do not split vertices and the averaged normals stay smooth
//! across them; where the file's normals are used, a position is split only where its
//! normal differs. The file's normals are used (under [`NormalMode::Auto`]) only when
//! every face corner names one; otherwise the normals are averaged.
//!
//! A missing MTL file (or an undefined `usemtl` name) gives parts with `material: None`,
//! with a warning ([`load_within`]), as does each statement not read (`vp`, `cstype`, …),
//! once per kind. `mtllib` paths are relative to the OBJ file's directory; where they
//! may lead is the caller's policy (see `docs/scene-format.md`). MTL syntax: see
//! [`super::mtl`].

use super::error::MeshError;
use super::{mtl, Mesh, NormalMode};
use crate::input::{self, Kind};
use crate::lighting::Material;
use std::cell::RefCell;
use std::path::Path;

/// Options for loading an OBJ file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObjOptions {
    /// How vertex normals are obtained.
    pub normals: NormalMode,
    /// Weld vertices that share a position before averaging normals.
    pub weld: bool,
}

/// One part of an OBJ file: the faces of one object/group with one material.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjPart {
    /// The object or group name.
    pub name: String,
    /// Its mesh (in the file's coordinates).
    pub mesh: Mesh,
    /// Its MTL material, if the file gives one.
    pub material: Option<Material>,
}

/// What [`check`] learnt about a valid file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Checked {
    /// The text for tobj: one line per input line, comments stripped, blanks normalised.
    pub text: String,
    /// Number of faces.
    pub faces: usize,
    /// Number of triangles the faces split into (a face of `k` corners makes `k − 2`).
    pub triangles: u64,
    /// Whether every face corner names a normal (`v//vn` or `v/vt/vn`).
    pub all_normals: bool,
    /// Each statement this reader ignores, once, with the line of its first use.
    pub ignored: Vec<(usize, String)>,
    /// Each `usemtl` name, once, with the line of its first use.
    pub usemtl: Vec<(usize, String)>,
}

/// Loads an OBJ file and its MTL materials: one [`ObjPart`] per object/group/material.
pub fn load(path: &Path, options: &ObjOptions) -> Result<Vec<ObjPart>, MeshError> {
    load_within(path, options, u64::MAX).map(|(parts, _)| parts)
}

/// As [`load`], refusing a file whose faces make more than `max_triangles` triangles
/// once it is checked, before its meshes are built; also returns the warnings, each
/// `FILE:LINE: message`: statements ignored (once per kind), `usemtl` names no MTL file
/// defines, MTL files not found and statements the MTL reader ignores.
pub fn load_within(
    path: &Path,
    options: &ObjOptions,
    max_triangles: u64,
) -> Result<(Vec<ObjPart>, Vec<String>), MeshError> {
    let bytes = input::read(path, Kind::Obj).map_err(|e| MeshError {
        file: path.to_path_buf(),
        line: None,
        message: e.message,
    })?;
    parse_within(path, &bytes, options, max_triangles)
}

/// As [`load_within`], for the OBJ file's contents `bytes` already read from `path` (which
/// errors and warnings name, and against whose directory `mtllib` paths resolve; the MTL
/// files are read from disk). [`load_within`] reads the file and calls this, so a
/// fuzzer or a test exercises the same code on text in memory.
pub fn parse_within(
    path: &Path,
    bytes: &[u8],
    options: &ObjOptions,
    max_triangles: u64,
) -> Result<(Vec<ObjPart>, Vec<String>), MeshError> {
    let error = |line, message| MeshError { file: path.to_path_buf(), line, message };
    let text = String::from_utf8_lossy(bytes);
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text); // a UTF-8 byte-order mark
    let checked = check(text).map_err(|(l, m)| error(Some(l), m))?;
    if checked.faces == 0 {
        return Err(error(None, "the file has no faces".into()));
    }
    if checked.triangles > max_triangles {
        let message = format!(
            "its faces make {} triangles, more than the {max_triangles} left within the \
             scene's limit; use a smaller mesh or fewer objects",
            checked.triangles
        );
        return Err(error(None, message));
    }
    let directory = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let materials = RefCell::new(Vec::new());
    let mtl_error = RefCell::new(None);
    let warnings = RefCell::new(Vec::new());
    let load_options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let loaded = tobj::load_obj_buf(&mut checked.text.as_bytes(), &load_options, |name| {
        load_mtl(&directory.join(name), &materials, &mtl_error, &warnings)
    });
    if let Some(e) = mtl_error.into_inner() {
        return Err(e);
    }
    let (models, _) = loaded.map_err(|e| error(None, format!("OBJ parse error: {e}")))?;
    let materials = materials.into_inner();
    let mut warnings = warnings.into_inner();
    warnings.extend(obj_warnings(path, &checked, &materials));
    let use_given = options.normals == NormalMode::Auto && checked.all_normals;
    let mut parts = Vec::with_capacity(models.len());
    for model in models {
        let mesh = part_mesh(&model.mesh, use_given, options).map_err(|m| error(None, m))?;
        if !mesh.polygons.is_empty() {
            let material = model.mesh.material_id.and_then(|i| materials.get(i).cloned());
            parts.push(ObjPart { name: model.name, mesh, material });
        }
    }
    Ok((parts, warnings))
}

/// The warnings of the OBJ text itself: ignored statements and undefined `usemtl` names.
fn obj_warnings(path: &Path, checked: &Checked, materials: &[Material]) -> Vec<String> {
    let at = |line: &usize| format!("{}:{line}", path.display());
    let ignored: Vec<(usize, &str)> =
        checked.ignored.iter().map(|(line, key)| (*line, key.as_str())).collect();
    let ignored = super::error::ignored_statements(path, "OBJ", &ignored);
    let undefined =
        checked.usemtl.iter().filter(|(_, name)| !materials.iter().any(|m| m.name == *name));
    let undefined = undefined.map(|(line, name)| {
        format!(
            "{}: usemtl `{name}`: no MTL file defines it; its faces get the default material",
            at(line)
        )
    });
    ignored.into_iter().chain(undefined).collect()
}

/// tobj's material loader: parses the MTL file at `path` into `materials` and hands tobj
/// the names (through a synthetic MTL of `newmtl` lines, so that tobj builds its own
/// name map). A missing file is not an error; a malformed one is stored in `error`.
fn load_mtl(
    path: &Path,
    materials: &RefCell<Vec<Material>>,
    error: &RefCell<Option<MeshError>>,
    warnings: &RefCell<Vec<String>>,
) -> tobj::MTLLoadResult {
    let parsed = match input::read(path, Kind::Mtl) {
        Err(e) if e.not_found => {
            let message = format!(
                "{}: mtllib: MTL file not found; its materials are not used",
                path.display()
            );
            warnings.borrow_mut().push(message);
            return Err(tobj::LoadError::OpenFileFailed);
        }
        Err(e) => Err(MeshError { file: e.file, line: None, message: e.message }),
        Ok(bytes) => mtl::parse_with_warnings(path, &String::from_utf8_lossy(&bytes)),
    };
    match parsed {
        Ok((parsed, ignored)) => {
            warnings.borrow_mut().extend(ignored);
            let names: String = parsed.iter().map(|m| format!("newmtl {}\n", m.name)).collect();
            materials.borrow_mut().extend(parsed);
            tobj::load_mtl_buf(&mut names.as_bytes())
        }
        Err(e) => {
            error.borrow_mut().get_or_insert(e);
            Err(tobj::LoadError::MaterialParseError)
        }
    }
}

/// The mesh of one tobj model. With `use_given`, vertices are the distinct
/// (position, normal) pairs of the corners; otherwise the model's positions.
fn part_mesh(m: &tobj::Mesh, use_given: bool, options: &ObjOptions) -> Result<Mesh, String> {
    let positions: Vec<glam::Vec3> =
        m.positions.chunks_exact(3).map(glam::Vec3::from_slice).collect();
    let counts = if m.face_arities.is_empty() {
        vec![3; m.indices.len() / 3]
    } else {
        m.face_arities.clone()
    };
    let has_normals = m.normal_indices.len() == m.indices.len() && !m.normals.is_empty();
    if !(use_given && has_normals) {
        return Mesh::from_corners(
            positions,
            &m.indices,
            &counts,
            None,
            options.normals,
            options.weld,
        );
    }
    let pair = |(&p, &n): (&u32, &u32)| (p as u64) << 32 | n as u64;
    let keys: Vec<u64> = m.indices.iter().zip(&m.normal_indices).map(pair).collect();
    let mut vertices = keys.clone();
    vertices.sort_unstable();
    vertices.dedup();
    let corners: Vec<u32> =
        keys.iter().map(|k| vertices.binary_search(k).unwrap_or(0) as u32).collect();
    let normal =
        |n: usize| glam::Vec3::from_slice(m.normals.get(3 * n..3 * n + 3).unwrap_or(&[0.0; 3]));
    let vertex_positions = vertices.iter().map(|&v| positions[(v >> 32) as usize]).collect();
    let vertex_normals = vertices.iter().map(|&v| normal((v & 0xffff_ffff) as usize)).collect();
    Mesh::from_corners(
        vertex_positions,
        &corners,
        &counts,
        Some(vertex_normals),
        options.normals,
        options.weld,
    )
}

/// Running counts of the elements defined so far (OBJ indices refer to earlier lines).
#[derive(Default)]
struct Counts {
    v: usize,
    vt: usize,
    vn: usize,
}

/// The most corners one face may have (and values one line may hold): ear clipping a
/// large concave polygon takes time quadratic in its corners.
pub const MAX_FACE_CORNERS: usize = 65_536;

/// Checks an OBJ text line by line; the error is `(1-based line, message)`.
pub fn check(text: &str) -> Result<Checked, (usize, String)> {
    let mut counts = Counts::default();
    let mut out = Checked {
        text: String::with_capacity(text.len()),
        faces: 0,
        triangles: 0,
        all_normals: true,
        ignored: Vec::new(),
        usemtl: Vec::new(),
    };
    for (index, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or_default();
        let words: Vec<&str> = content.split_whitespace().take(MAX_FACE_CORNERS + 2).collect();
        if words.len() > MAX_FACE_CORNERS + 1 {
            let message = format!(
                "more than {MAX_FACE_CORNERS} values on one line (the limit of a face's corners)"
            );
            return Err((index + 1, message));
        }
        let keep = check_line(&words, &mut counts, &mut out).map_err(|m| (index + 1, m))?;
        note(&words, index + 1, &mut out);
        match (keep, words.first()) {
            (false, _) => {}
            // Vertex colours are not used, and tobj rejects a file where only some `v` have them.
            (true, Some(&"v")) if words.len() == 7 => out.text.push_str(&words[..4].join(" ")),
            // tobj wants `vt u v`; the specification's `v` defaults to 0.
            (true, Some(&"vt")) if words.len() == 2 => {
                out.text.push_str(&format!("{} 0", words.join(" ")))
            }
            (true, _) => out.text.push_str(&words.join(" ")),
        }
        out.text.push('\n');
    }
    Ok(out)
}

/// The statements read (or, for `l` and `p`, dropped on purpose): any other is noted.
const READ: [&str; 11] = ["v", "vt", "vn", "f", "l", "p", "o", "g", "s", "usemtl", "mtllib"];

/// Notes the first use of an ignored statement and of each `usemtl` name.
fn note(words: &[&str], line: usize, out: &mut Checked) {
    let Some((&key, values)) = words.split_first() else { return };
    let (list, name) = match key {
        "usemtl" => (&mut out.usemtl, values.join(" ")),
        _ if READ.contains(&key) => return,
        _ => (&mut out.ignored, key.to_string()),
    };
    if !list.iter().any(|(_, n)| *n == name) {
        list.push((line, name));
    }
}

/// Checks one line's words; returns whether tobj should see the line (lines and points
/// are dropped, being no surfaces).
fn check_line(words: &[&str], counts: &mut Counts, out: &mut Checked) -> Result<bool, String> {
    let Some((&key, values)) = words.split_first() else { return Ok(true) };
    match key {
        "v" => {
            let xyz = numbers(values)?;
            match xyz.len() {
                3 | 6 => {}
                4 if xyz[3] == 0.0 => return Err("v: the weight w is 0".into()),
                4 => {}
                n => return Err(format!("v: expected 3, 4 or 6 numbers, found {n}")),
            }
            counts.v += 1;
        }
        "vn" if numbers(values)?.len() == 3 => counts.vn += 1,
        "vn" => return Err(format!("vn: expected 3 numbers, found {}", values.len())),
        "vt" if (1..=3).contains(&numbers(values)?.len()) => counts.vt += 1,
        "vt" => return Err(format!("vt: expected 1 to 3 numbers, found {}", values.len())),
        "f" => check_face(values, counts, out)?,
        "l" | "p" => return Ok(false),
        "usemtl" | "mtllib" if values.is_empty() => return Err(format!("{key} without a name")),
        _ => {}
    }
    Ok(true)
}

/// Parses finite numbers; the error quotes the offending word.
fn numbers(values: &[&str]) -> Result<Vec<f32>, String> {
    values
        .iter()
        .map(|w| match w.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(format!("'{w}' is not finite")),
            Err(_) => Err(format!("'{w}' is not a number")),
        })
        .collect()
}

/// Checks a face's corners `v`, `v/vt`, `v//vn` or `v/vt/vn`.
fn check_face(values: &[&str], counts: &Counts, out: &mut Checked) -> Result<(), String> {
    if values.len() < 3 {
        return Err(format!("f: a face needs at least 3 corners, found {}", values.len()));
    }
    for corner in values {
        let parts: Vec<&str> = corner.split('/').collect();
        if parts.len() > 3 || parts[0].is_empty() {
            return Err(format!("f: '{corner}' is not v, v/vt, v//vn or v/vt/vn"));
        }
        resolve(parts[0], counts.v, "vertex")?;
        if let Some(vt) = parts.get(1).filter(|s| !s.is_empty()) {
            resolve(vt, counts.vt, "texture coordinate")?;
        }
        match parts.get(2).filter(|s| !s.is_empty()) {
            Some(vn) => resolve(vn, counts.vn, "normal")?,
            None => out.all_normals = false,
        }
    }
    out.faces += 1;
    out.triangles += values.len() as u64 - 2;
    Ok(())
}

/// Checks a 1-based (or negative, counted from the last) index against `count` so far.
fn resolve(word: &str, count: usize, what: &str) -> Result<(), String> {
    let i: i64 = word.parse().map_err(|_| format!("f: '{word}' is not a {what} index"))?;
    let in_range = match i {
        0 => false,
        i if i > 0 => i as u64 <= count as u64,
        i => i.unsigned_abs() <= count as u64,
    };
    if in_range {
        Ok(())
    } else {
        Err(format!("f: {what} index {i} out of range ({count} defined before this line)"))
    }
}
