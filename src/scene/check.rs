//! Validation helpers: the context that turns a key path into a located [`SceneError`],
//! and the checks every section shares (finite, non-negative, within a range).

use super::error::{KeyPath, SceneError, Seg};
use super::file::Triple;
use super::locate::{self, Node};
use super::Format;
use crate::lighting::Rgb;
use glam::Vec3;
use std::cell::OnceCell;
use std::ops::RangeInclusive;
use std::path::Path;

/// The scene text being read, for locating errors.
pub(crate) struct Ctx<'a> {
    /// The text.
    pub text: &'a str,
    /// The file it came from; relative mesh paths resolve against its directory.
    pub file: &'a Path,
    /// TOML or JSON.
    pub format: Format,
    /// The most triangles the whole scene may have.
    pub max_triangles: u64,
    /// The triangles of the objects built so far.
    pub triangles: std::cell::Cell<u64>,
    /// Objects' meshes kept from earlier parses, if the caller keeps them.
    pub meshes: Option<&'a super::MeshCache>,
    /// What loading noticed without refusing (ignored mesh-file statements, no objects).
    pub warnings: std::cell::RefCell<Vec<String>>,
    /// Small primitives' meshes built so far, before their objects' transforms.
    pub shapes: std::cell::RefCell<Vec<(super::objects::Shape, crate::mesh::Mesh)>>,
    /// The `--set` values written over the text, with the paths they set: an error at or
    /// under one names the flag, not a line.
    pub sets: Vec<(KeyPath, super::set::Set)>,
    tree: OnceCell<Option<Node>>,
}

/// The result of a check.
pub(crate) type Checked<T> = Result<T, SceneError>;

impl<'a> Ctx<'a> {
    /// A context for `text` read from `file`.
    pub fn new(
        text: &'a str,
        file: &'a Path,
        format: Format,
        options: &super::Options<'a>,
    ) -> Self {
        let (triangles, tree) = (std::cell::Cell::new(0), OnceCell::new());
        let max_triangles = options.max_triangles.min(super::MAX_TRIANGLES);
        let (meshes, warnings) = (options.meshes, Default::default());
        let shapes = Default::default();
        let sets = Vec::new();
        Ctx { text, file, format, max_triangles, triangles, meshes, warnings, shapes, sets, tree }
    }

    fn tree(&self) -> Option<&Node> {
        self.tree.get_or_init(|| locate::tree(self.text, self.format)).as_ref()
    }

    /// An error at `path`, with the line of its value (of its table, if the key is absent).
    pub fn error(&self, path: &KeyPath, message: impl Into<String>) -> SceneError {
        let set = self.sets.iter().rev().find(|(at, _)| super::set::covers(at, path));
        if let Some((_, set)) = set {
            return set.error(Some(path.to_string()), message);
        }
        let mut message = message.into();
        let touched = self.sets.iter().filter(|(at, _)| super::set::touches(at, path));
        for (_, set) in touched {
            message += &format!(" (with --set {})", set.text);
        }
        let line = self.tree().and_then(|root| {
            let (node, depth) = root.find(&path.0);
            (depth > 0 || path.0.is_empty()).then(|| locate::line_at(self.text, node.start))
        });
        let key = (!path.0.is_empty()).then(|| path.to_string());
        SceneError { file: self.file.to_path_buf(), line, key, message }
    }

    /// A TOML syntax or type error, with the key found from its span.
    pub fn toml_error(&self, e: &toml::de::Error) -> SceneError {
        let offset = e.span().map(|s| s.start);
        let mut message = e.message().trim().replace('\n', "; ");
        // toml 1 no longer names a duplicate key in the message (0.8 did), only spans it
        // (in the header of a duplicate `[table]` too): name it again, as written.
        if message == "duplicate key" {
            if let Some(key) = e.span().and_then(|s| self.text.get(s)) {
                message = format!("duplicate key `{key}`");
            }
        }
        self.serde_error(offset, &message)
    }

    /// A JSON syntax or type error, with the key found from its line and column.
    pub fn json_error(&self, e: &serde_json::Error) -> SceneError {
        // serde_json's (1-based) column is that of the last character read: inside the
        // offending value, or at the `}` of an object missing a key.
        let offset = (e.line() > 0).then(|| locate::offset_of(self.text, e.line(), e.column()));
        // A value refused by its first character (`[` where a number belongs) is reported
        // before it, at the `:` or a blank: the key is that of the value that follows.
        let offset = offset.map(|o| {
            let rest = &self.text[o..];
            o + rest.len() - rest.trim_start_matches(|c: char| c == ':' || c.is_whitespace()).len()
        });
        let text = e.to_string();
        let message = text.rfind(" at line ").map_or(text.as_str(), |i| &text[..i]);
        self.serde_error(offset, message)
    }

    /// A JSON scene whose top level is not an object, in words (serde would read an
    /// array's elements as the sections and report the first one).
    pub fn json_top_level(&self) -> Checked<()> {
        let rest = self.text.trim_start_matches(|c: char| c.is_whitespace() || c == '\u{feff}');
        let what = match rest.chars().next() {
            Some('{') => return Ok(()),
            None => "nothing",
            Some('[') => "an array",
            Some('"') => "a string",
            Some(_) => "a value",
        };
        let offset = self.text.len() - rest.len();
        let line = Some(locate::line_at(self.text, offset));
        let message = format!(
            "invalid type: {what}, expected an object of sections, as {{\"image\": {{…}}, \
             \"objects\": […]}}"
        );
        Err(SceneError { file: self.file.to_path_buf(), line, key: None, message })
    }

    fn serde_error(&self, offset: Option<usize>, message: &str) -> SceneError {
        let message = &plain_words(message, self.format);
        let file = self.file.to_path_buf();
        let Some(offset) = offset else {
            return SceneError { file, line: None, key: None, message: message.to_string() };
        };
        let line = Some(locate::line_at(self.text, offset));
        let mut path = KeyPath(self.tree().map(|t| t.path_at(offset)).unwrap_or_default());
        let mut message = message.to_string();
        for (prefix, replacement) in [("unknown field", "unknown key"), ("missing field", "")] {
            if let Some(name) = quoted_after(&message, prefix) {
                // An unknown `[table]`'s span (its header) holds its own key: no repeat.
                if path.0.last() != Some(&Seg::Key(name.clone())) {
                    path = path.key(&name);
                }
                message = if replacement.is_empty() {
                    "required key is missing".to_string()
                } else {
                    message.replacen(&format!("{prefix} `{name}`"), replacement, 1)
                };
            }
        }
        let key = (!path.0.is_empty()).then(|| path.to_string());
        SceneError { file, line, key, message }
    }

    /// Requires `v` to be finite.
    pub fn finite(&self, path: &KeyPath, v: f32) -> Checked<f32> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(path, format!("must be a finite number, got {v}")))
        }
    }

    /// Requires `v` to be finite and `≥ 0`.
    pub fn non_negative(&self, path: &KeyPath, v: f32) -> Checked<f32> {
        if self.finite(path, v)? < 0.0 {
            return Err(self.error(path, format!("must not be negative, got {v}")));
        }
        Ok(v)
    }

    /// Requires `v` to be finite and to satisfy `ok`; `what` names the valid range in the
    /// message, e.g. "(0, 180) degrees".
    pub fn within(
        &self,
        path: &KeyPath,
        v: f32,
        what: &str,
        ok: impl FnOnce(f32) -> bool,
    ) -> Checked<f32> {
        if !ok(self.finite(path, v)?) {
            return Err(self.error(path, format!("must be in {what}, got {v}")));
        }
        Ok(v)
    }

    /// Requires an integer within `range`.
    pub fn int_within(&self, path: &KeyPath, v: u32, range: RangeInclusive<u32>) -> Checked<u32> {
        if !range.contains(&v) {
            let (lo, hi) = (range.start(), range.end());
            return Err(self.error(path, format!("must be in {lo}..={hi}, got {v}")));
        }
        Ok(v)
    }

    /// A point or direction with finite coordinates.
    pub fn vec3(&self, path: &KeyPath, v: [f32; 3]) -> Checked<Vec3> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Vec3::from_array(v))
        } else {
            Err(self.error(path, format!("must be finite, got {}", show(v))))
        }
    }

    /// A unit direction from finite, non-zero coordinates.
    pub fn direction(&self, path: &KeyPath, v: [f32; 3]) -> Checked<Vec3> {
        let d = self.vec3(path, v)?;
        let unit = d.normalize_or_zero();
        if unit == Vec3::ZERO {
            return Err(self.error(path, format!("must be a non-zero direction, got {}", show(v))));
        }
        Ok(unit)
    }

    /// A colour, intensity or coefficient vector: finite and `≥ 0` in every channel.
    pub fn rgb(&self, path: &KeyPath, t: Triple) -> Checked<Rgb> {
        let v = t.channels();
        if !v.iter().all(|c| c.is_finite()) {
            return Err(self.error(path, format!("must be finite, got {}", show_triple(t))));
        }
        if v.iter().any(|&c| c < 0.0) {
            return Err(self.error(path, format!("must not be negative, got {}", show_triple(t))));
        }
        Ok(Rgb::from_array(v))
    }
}

/// A serde message in the scene format's words: no Rust type names (`struct ImageFile`,
/// `f32`, `i128`, `sequence`), but tables or objects, arrays and numbers.
pub(crate) fn plain_words(message: &str, format: Format) -> String {
    let table = match format {
        Format::Toml => "a table",
        Format::Json => "an object",
    };
    let mut out = drop_struct_names(message, table);
    // serde reads a struct from an array too, and then complains of its length.
    if out.starts_with("invalid length") && out.ends_with("of keys") {
        if let Some(at) = out.find(", expected") {
            out.replace_range(..at, "invalid type: array");
        }
    }
    for (from, to) in [
        (" as i128", ""),
        (" as u128", ""),
        ("expected u32", "expected a whole number from 0 to 4294967295"),
        ("expected u8", "expected a whole number from 0 to 255"),
        ("expected f32", "expected a number"),
        ("expected f64", "expected a number"),
        ("invalid type: sequence", "invalid type: array"),
        ("expected a sequence", "expected an array"),
    ] {
        out = out.replace(from, to);
    }
    out.replace(
        "invalid type: map",
        &format!("invalid type: {}", &table[table.find(' ').unwrap_or(0) + 1..]),
    )
}

/// `expected struct XFile` (or `… with N elements`) as `expected a table of keys`.
fn drop_struct_names(message: &str, table: &str) -> String {
    let mut out = message.to_string();
    let mut from = 0;
    while let Some(found) = out[from..].find("expected struct ") {
        let at = from + found + "expected ".len();
        let name = &out[at + "struct ".len()..];
        let mut end =
            at + "struct ".len() + name.find(|c: char| !c.is_alphanumeric()).unwrap_or(name.len());
        if let Some(rest) = out[end..].strip_prefix(" with ") {
            end += rest.find("elements").map_or(0, |e| " with ".len() + e + "elements".len());
        }
        out.replace_range(at..end, &format!("{table} of keys"));
        from = at;
    }
    out
}

/// The name in backquotes right after `prefix` at the start of `message`.
fn quoted_after(message: &str, prefix: &str) -> Option<String> {
    let rest = message.strip_prefix(prefix)?.strip_prefix(" `")?;
    rest.find('`').map(|end| rest[..end].to_string())
}

/// `[x, y, z]` as written in a scene file.
pub(crate) fn show(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

/// A [`Triple`] as written in a scene file.
pub(crate) fn show_triple(t: Triple) -> String {
    match t {
        Triple::Scalar(v) => v.to_string(),
        Triple::Vector(v) => show(v),
    }
}
