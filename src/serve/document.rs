//! The explorer's state: a **document** — the scene file's keys as JSON, what the page
//! edits — with its **origin**, the file it came from, whose folder its `mesh` paths
//! resolve against and may not leave.
//!
//! A document becomes a [`Scene`] through the same parser as a scene file
//! ([`scene::parse_with`]), so the page, `illum render` and the exported TOML read one
//! format with one set of checks, and an error names the key as the command line does.

use super::limits::Limits;
use super::ApiError;
use crate::scene::{self, Format, MeshCache, Scene, SceneError};
use serde_json::Value;
use std::path::{Component, Path, PathBuf};

/// A document and where it came from.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
pub struct Document {
    /// The file it came from: a scene of the served folder (`"teapot.toml"`) or an
    /// upload (`"upload/3/name.toml"`).
    pub origin: String,
    /// The scene file's keys as JSON.
    pub scene: Value,
}

impl Document {
    /// The document of scene file `text` (TOML or JSON) from `origin`.
    pub fn from_text(origin: &str, text: &str, format: Format) -> Result<Document, ApiError> {
        let scene = match format {
            Format::Toml => {
                let table: toml::Table = toml::from_str(text)
                    .map_err(|e| ApiError::bad(format!("{origin}: {}", e.message().trim())))?;
                serde_json::to_value(table).map_err(|e| ApiError::bad(format!("{origin}: {e}")))?
            }
            Format::Json => {
                serde_json::from_str(text).map_err(|e| ApiError::bad(format!("{origin}: {e}")))?
            }
        };
        Ok(Document { origin: origin.to_string(), scene })
    }

    /// The document as a scene TOML, which `illum render` draws as the page does.
    pub fn to_toml(&self) -> Result<String, ApiError> {
        let body = toml::to_string(&self.scene)
            .map_err(|e| ApiError::bad(format!("the scene cannot be written as TOML: {e}")))?;
        Ok(format!("# Exported by `illum serve` from {}.\n\n{body}", self.origin))
    }

    /// The scene, parsed and validated with its meshes resolved in `folder` (the folder
    /// of its file) and read only from inside `root` (the served folder or its upload's),
    /// within the server's limits.
    /// Objects whose geometry is unchanged take their meshes from `meshes`.
    pub fn to_scene(
        &self,
        (folder, root): (&Path, &Path),
        limits: &Limits,
        meshes: &MeshCache,
    ) -> Result<Scene, ApiError> {
        limits.check_document(&self.scene)?;
        check_mesh_paths(&self.scene, folder, root)?;
        let text = serde_json::to_string(&self.scene)
            .map_err(|e| ApiError::bad(format!("{}: {e}", self.origin)))?;
        let origin = folder.join(file_name(&self.origin));
        let options = scene::Options { max_triangles: limits.max_triangles, meshes: Some(meshes) };
        let scene = scene::parse_with(&text, &origin, Format::Json, &options)
            .map_err(|e| ApiError::bad(self.describe(e)))?;
        limits.check_scene(&scene)?;
        Ok(scene)
    }

    /// A scene error in the document's words: its origin and key (a line of the JSON the
    /// page sent would mean nothing to the user).
    fn describe(&self, e: SceneError) -> String {
        let located = SceneError { file: PathBuf::from(&self.origin), line: None, ..e };
        located.to_string()
    }
}

/// The last component of an origin (`"upload/3/a.toml"` → `"a.toml"`).
fn file_name(origin: &str) -> &str {
    origin.rsplit('/').next().unwrap_or(origin)
}

/// Every `objects[i].mesh`, resolved in `folder`, is a regular file inside `root` (no
/// absolute path, no `..` or symbolic link leading out of it), and so is every `mtllib`
/// it names that exists: no file outside `root` is ever read.
pub fn check_mesh_paths(scene: &Value, folder: &Path, root: &Path) -> Result<(), ApiError> {
    let Some(objects) = scene.get("objects").and_then(Value::as_array) else { return Ok(()) };
    for (i, object) in objects.iter().enumerate() {
        let Some(mesh) = object.get("mesh") else { continue };
        let key = format!("objects[{i}].mesh");
        let Some(mesh) = mesh.as_str() else {
            return Err(ApiError::bad(format!("{key}: must be a string")));
        };
        let path = inside(root, folder, Path::new(mesh))
            .map_err(|e| ApiError::bad(format!("{key}: {e}")))?;
        let dir = path.parent().unwrap_or(folder);
        for library in mtl_libraries(&path) {
            // A missing MTL file is no error (the mesh loader skips it); one that exists
            // must be inside the root like the mesh.
            if Path::new(&library).is_absolute() || dir.join(&library).exists() {
                inside(root, dir, Path::new(&library))
                    .map_err(|e| ApiError::bad(format!("{key}: mtllib {library}: {e}")))?;
            }
        }
    }
    Ok(())
}

/// `relative` resolved in `folder`, if it is a regular file inside `root` (symbolic
/// links followed).
pub fn inside(root: &Path, folder: &Path, relative: &Path) -> Result<PathBuf, String> {
    let shown = relative.display();
    let escapes = || format!("{shown}: only files inside the served folder can be read");
    if !relative_only(relative) {
        return Err(escapes());
    }
    let root = root.canonicalize().map_err(|e| format!("the served folder: {e}"))?;
    let real = folder.join(relative).canonicalize().map_err(|e| format!("{shown}: {e}"))?;
    if !real.starts_with(&root) {
        return Err(escapes());
    }
    if !real.is_file() {
        return Err(format!("{shown}: not a regular file"));
    }
    Ok(real)
}

/// Whether `relative` is a non-empty relative path (no root, no drive prefix).
fn relative_only(relative: &Path) -> bool {
    let mut components = relative.components().peekable();
    components.peek().is_some()
        && components
            .all(|c| matches!(c, Component::Normal(_) | Component::ParentDir | Component::CurDir))
}

/// The `mtllib` names of the OBJ file at `path` (none if it cannot be read: the scene's
/// own parser reports that).
fn mtl_libraries(path: &Path) -> Vec<String> {
    let Ok(text) = crate::input::read_text(path, crate::input::Kind::Obj) else {
        return Vec::new();
    };
    // As the OBJ reader takes it: the rest of the line, which may hold spaces.
    text.lines()
        .filter_map(|line| line.trim_start().strip_prefix("mtllib"))
        .filter(|rest| rest.starts_with([' ', '\t']))
        .map(|rest| rest.trim().to_string())
        .collect()
}
