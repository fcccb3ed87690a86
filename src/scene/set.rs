//! `--set KEY=VALUE`: a scene key changed without editing the file.
//!
//! The value is written into the parsed document (a [`toml::Value`] tree, from TOML or
//! JSON) before it is deserialised and validated, so every check of the scene format
//! applies to it; an error in a set value names the flag (`--set materials.red.ns=-1:
//! materials.red.ns: must not be negative, got -1`), not a line of the file.
//!
//! A path uses the scene file's names: a section, then for `[[lights]]` an index
//! (`lights[0]` or `lights.0`), for `[[objects]]` an index or an object's `name`
//! (`objects.floor`), for `[materials.NAME]` the material's name, then the key
//! (`materials.red.ns`, `lights[1].cone`, `display.gamma`). Deeper steps go into a key
//! that holds a table (`lights[0].flaps.x`). A segment may be quoted (`materials."a.b".ns`).

use super::check::{self, Ctx};
use super::error::{KeyPath, SceneError};
use super::file::SceneFile;
use super::keys::{self, Kind};
use std::path::PathBuf;

/// One `--set KEY=VALUE`: where, and the value as a TOML value.
#[derive(Clone, Debug, PartialEq)]
pub struct Set {
    /// `KEY=VALUE` as given, for messages.
    pub text: String,
    /// The key path as written, split into its steps.
    pub steps: Vec<String>,
    /// The value.
    pub value: toml::Value,
}

/// The sections of a scene file, in the order of `docs/scene-format.md`.
const SECTIONS: [&str; 10] = [
    "image",
    "camera",
    "render",
    "ambient",
    "lights",
    "materials",
    "objects",
    "trace",
    "display",
    "spectral",
];

impl Set {
    /// Parses `KEY=VALUE`; VALUE is a TOML value (`0.5`, `[1, 0, 0]`, `"phong"`, `true`),
    /// or a bare word such as `phong`, taken as a string.
    pub fn parse(text: &str) -> Result<Set, String> {
        let (key, value) = text
            .split_once('=')
            .ok_or_else(|| format!("`{text}`: expected KEY=VALUE, e.g. materials.red.ns=20"))?;
        let steps = split_path(key.trim()).map_err(|e| format!("`{text}`: {e}"))?;
        let value = parse_value(value.trim()).map_err(|e| format!("`{text}`: {e}"))?;
        Ok(Set { text: text.to_string(), steps, value })
    }

    /// The key path as written (`materials.red.ns`).
    pub fn key(&self) -> String {
        self.text.split_once('=').map_or(&*self.text, |(k, _)| k).trim().to_string()
    }

    /// The last step of the path, the key's own name (`ns`).
    pub fn name(&self) -> &str {
        self.steps.last().map_or("", String::as_str)
    }

    /// An error in this set's value, without a line: the flag is where it came from.
    pub(crate) fn error(&self, key: Option<String>, message: impl Into<String>) -> SceneError {
        let file = PathBuf::from(format!("--set {}", self.text));
        SceneError { file, line: None, key, message: message.into() }
    }
}

/// `a.b[0]."c.d"` as its steps `a`, `b`, `0`, `c.d`.
fn split_path(path: &str) -> Result<Vec<String>, String> {
    let (mut steps, mut rest) = (Vec::new(), path);
    while !rest.is_empty() {
        let (step, after) = if let Some(quoted) = rest.strip_prefix('"') {
            let end = quoted.find('"').ok_or("a quoted key is not closed")?;
            (quoted[..end].to_string(), &quoted[end + 1..])
        } else if let Some(index) = rest.strip_prefix('[') {
            let end = index.find(']').ok_or("a `[` is not closed")?;
            (index[..end].trim().to_string(), &index[end + 1..])
        } else {
            let end = rest.find(['.', '[']).unwrap_or(rest.len());
            (rest[..end].trim().to_string(), &rest[end..])
        };
        if step.is_empty() {
            return Err("the key path has an empty step".into());
        }
        steps.push(step);
        rest = after.strip_prefix('.').unwrap_or(after);
        if after.starts_with('.') && rest.is_empty() {
            return Err("the key path ends with `.`".into());
        }
    }
    match steps.is_empty() {
        true => Err("the key path is empty".into()),
        false => Ok(steps),
    }
}

/// A TOML value, or a bare word (`phong`, `floyd-steinberg`) as a string.
fn parse_value(value: &str) -> Result<toml::Value, String> {
    let parsed = format!("v = {value}").parse::<toml::Table>();
    match parsed.ok().and_then(|mut t| t.remove("v")) {
        Some(v) => Ok(v),
        None if is_bare_word(value) => Ok(toml::Value::String(value.to_string())),
        None => Err(format!(
            "`{value}` is not a TOML value (a number, [x, y, z], \"text\", true or false)"
        )),
    }
}

fn is_bare_word(s: &str) -> bool {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '_';
    s.starts_with(|c: char| c.is_ascii_alphabetic()) && s.chars().all(word)
}

/// The scene text as a tree to set values in: TOML as is, JSON converted (a `null`
/// member, which the scene format reads as absent, is left out).
pub(crate) fn document(text: &str, format: super::Format) -> Result<toml::Value, String> {
    match format {
        super::Format::Toml => {
            text.parse::<toml::Table>().map(toml::Value::Table).map_err(|e| e.to_string())
        }
        super::Format::Json => {
            let json: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
            from_json(json).ok_or_else(|| "a `null` inside an array".to_string())
        }
    }
}

fn from_json(v: serde_json::Value) -> Option<toml::Value> {
    use serde_json::Value as J;
    Some(match v {
        J::Null => return None,
        J::Bool(b) => toml::Value::Boolean(b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64()?),
        },
        J::String(s) => toml::Value::String(s),
        J::Array(items) => {
            toml::Value::Array(items.into_iter().map(from_json).collect::<Option<_>>()?)
        }
        J::Object(members) => toml::Value::Table(
            members.into_iter().filter_map(|(k, v)| Some((k, from_json(v)?))).collect(),
        ),
    })
}

/// Writes `set`'s value into `doc`, returning the key path it set (objects by index, as
/// errors name them). A path to nothing in the scene is an error naming it and what is
/// there.
pub(crate) fn apply(doc: &mut toml::Value, set: &Set) -> Result<KeyPath, SceneError> {
    let fail = |message: String| set.error(None, message);
    let root = doc.as_table_mut().ok_or_else(|| fail("the scene is not a table".into()))?;
    let section = set.steps[0].as_str();
    if !SECTIONS.contains(&section) {
        return Err(fail(format!("no section `{section}`; the sections are: {}", list(SECTIONS))));
    }
    let mut path = KeyPath::default().key(section);
    let (table, rest) = match section {
        "lights" | "objects" => element(root, set, &mut path)?,
        "materials" => material(root, set, &mut path)?,
        _ => (section_table(root, section, set)?, &set.steps[1..]),
    };
    let Some((key, deeper)) = rest.split_first() else {
        return Err(fail(format!("name a key of {path}: {}", list(section_keys(section)))));
    };
    check_key(section, key, table, deeper, &path, set)?;
    path = path.key(key);
    let mut slot =
        table.entry(key.clone()).or_insert_with(|| toml::Value::Table(Default::default()));
    for step in deeper {
        let inner = slot.as_table_mut().ok_or_else(|| fail(format!("{path} is not a table")))?;
        path = path.key(step);
        slot = inner.entry(step.clone()).or_insert_with(|| toml::Value::Table(Default::default()));
    }
    *slot = set.value.clone();
    Ok(path)
}

/// The table of a section such as `[camera]`, made if the file has none.
fn section_table<'a>(
    root: &'a mut toml::Table,
    section: &str,
    set: &Set,
) -> Result<&'a mut toml::Table, SceneError> {
    let value = root.entry(section).or_insert_with(|| toml::Value::Table(Default::default()));
    value.as_table_mut().ok_or_else(|| set.error(Some(section.into()), "is not a table"))
}

/// `lights[i]` or `objects[i]` / `objects.NAME`, and the steps after it.
fn element<'a, 's>(
    root: &'a mut toml::Table,
    set: &'s Set,
    path: &mut KeyPath,
) -> Result<(&'a mut toml::Table, &'s [String]), SceneError> {
    let section = set.steps[0].as_str();
    let what = if section == "lights" { "light" } else { "object" };
    let items = match root.get_mut(section) {
        Some(toml::Value::Array(items)) => items,
        _ => return Err(set.error(None, format!("the scene has no {section}"))),
    };
    let Some(step) = set.steps.get(1) else {
        let message = format!("name a {what} of {section}: {}", element_names(items, section));
        return Err(set.error(None, message));
    };
    let index = match step.parse::<usize>() {
        Ok(i) => i,
        Err(_) if section == "objects" => (items.iter())
            .position(|o| o.get("name").and_then(toml::Value::as_str) == Some(step))
            .ok_or_else(|| {
                let message =
                    format!("no object named `{step}`; objects are: {}", object_names(items));
                set.error(None, message)
            })?,
        Err(_) => {
            let message =
                format!("`{step}` is not a light's index; {}", element_names(items, section));
            return Err(set.error(None, message));
        }
    };
    let names = element_names(items, section);
    *path = path.index(index);
    let no_such = || set.error(None, format!("no {what} {index}; {names}"));
    let table = items.get_mut(index).and_then(toml::Value::as_table_mut).ok_or_else(no_such)?;
    Ok((table, &set.steps[2..]))
}

/// `materials.NAME` and the steps after it.
fn material<'a, 's>(
    root: &'a mut toml::Table,
    set: &'s Set,
    path: &mut KeyPath,
) -> Result<(&'a mut toml::Table, &'s [String]), SceneError> {
    let materials = root.get_mut("materials").and_then(toml::Value::as_table_mut);
    let names = materials.as_ref().map(|m| list(m.keys())).unwrap_or_else(|| "none".into());
    let step = set.steps.get(1).map_or("", String::as_str);
    let found = materials.and_then(|m| m.get_mut(step)).and_then(toml::Value::as_table_mut);
    let Some(table) = found else {
        let message = match step {
            "" => format!("name a material: {names}"),
            _ => format!("no material named `{step}`; materials are: {names}"),
        };
        return Err(set.error(None, message));
    };
    *path = path.key(step);
    Ok((table, &set.steps[2..]))
}

/// Requires `key` to be a key of `section` (or one the file's table already holds, such
/// as the `color` alias), and steps past it only into a key holding a table.
fn check_key(
    section: &str,
    key: &str,
    table: &toml::Table,
    deeper: &[String],
    path: &KeyPath,
    set: &Set,
) -> Result<(), SceneError> {
    let known = keys::KEYS.iter().find(|k| k.section == section && k.name == key);
    if known.is_none() && !table.contains_key(key) {
        let message =
            format!("{path} has no key `{key}`; its keys are: {}", list(section_keys(section)));
        return Err(set.error(None, message));
    }
    let nested = known.is_some_and(|k| k.kind == Kind::Table)
        || table.get(key).is_some_and(toml::Value::is_table);
    if !deeper.is_empty() && !nested {
        let message = format!("{}.{key} holds a value, not a table of keys", path);
        return Err(set.error(None, message));
    }
    Ok(())
}

/// The keys of `section`, each once.
fn section_keys(section: &str) -> Vec<&'static str> {
    let mut names: Vec<&str> = Vec::new();
    for k in keys::KEYS.iter().filter(|k| k.section == section) {
        if !names.contains(&k.name) {
            names.push(k.name);
        }
    }
    names
}

/// The elements of `[[lights]]` or `[[objects]]`, in words.
fn element_names(items: &[toml::Value], section: &str) -> String {
    match (section, items.len()) {
        (_, 0) => format!("the scene has no {section}"),
        ("objects", _) => format!("objects are: {}", object_names(items)),
        (_, n) => format!("the scene has {n} lights, {section}[0] to {section}[{}]", n - 1),
    }
}

/// Each object as its index and name: `0 (floor), 1 (teapot)`.
fn object_names(items: &[toml::Value]) -> String {
    let name = |(i, o): (usize, &toml::Value)| match o.get("name").and_then(toml::Value::as_str) {
        Some(n) => format!("{i} ({n})"),
        None => i.to_string(),
    };
    items.iter().enumerate().map(name).collect::<Vec<_>>().join(", ")
}

fn list<S: AsRef<str>>(names: impl IntoIterator<Item = S>) -> String {
    names.into_iter().map(|s| s.as_ref().to_string()).collect::<Vec<_>>().join(", ")
}

/// Whether an error at `path` is about the value a set wrote: the set's path or under it.
pub(crate) fn covers(set_path: &KeyPath, path: &KeyPath) -> bool {
    starts_with(path, set_path)
}

/// Whether an error at `path` is about a table a set changed (a key a set light type
/// requires, say): the set's path lies inside the error key's table.
pub(crate) fn touches(set_path: &KeyPath, path: &KeyPath) -> bool {
    let table = KeyPath(path.0[..path.0.len().saturating_sub(1)].to_vec());
    starts_with(set_path, &table)
}

fn starts_with(path: &KeyPath, prefix: &KeyPath) -> bool {
    path.0.len() >= prefix.0.len() && path.0[..prefix.0.len()] == prefix.0[..]
}

/// Writes every set into the scene text of `ctx`, in order, and deserialises the result;
/// `ctx` keeps each set's path so that later checks name the flag. A value of the wrong
/// type is found after the set that wrote it.
pub(crate) fn apply_all(ctx: &mut Ctx, sets: &[Set]) -> Result<SceneFile, SceneError> {
    let mut doc = document(ctx.text, ctx.format).map_err(|e| SceneError::file(ctx.file, e))?;
    let mut file = SceneFile::default();
    for set in sets {
        let path = apply(&mut doc, set)?;
        file = doc.clone().try_into().map_err(|e: toml::de::Error| {
            let message = check::plain_words(e.message().trim(), super::Format::Toml);
            set.error(Some(path.to_string()), message)
        })?;
        ctx.sets.push((path, set.clone()));
    }
    Ok(file)
}
