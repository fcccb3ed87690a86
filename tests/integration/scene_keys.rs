//! The scene keys' table, `illum::scene::keys::KEYS`, held against the two things it
//! describes:
//!
//! - **docs/scene-format.md**: every row of its key tables (and of the primitives'
//!   parameters) is a key of the table with the same symbol, default, unit, range, light
//!   kinds and options, and every key of the table is a row;
//! - **the validator**, `scene::parse`: each bound is accepted on its inside and rejected
//!   just past it with an error naming the key; each choice's options are exactly the
//!   deserializer's; each `applies` list is where the key is accepted; every field of the
//!   file's serde structs has a key; and each default gives the same scene as leaving the
//!   key out.

use illum::display::{apply, DisplaySpec};
use illum::lighting::Rgb;
use illum::scene::keys::{schema_json, Key, Kind, Value, KEYS};
use illum::scene::{parse, Format, Scene, SceneError};
use std::collections::BTreeSet;
use std::path::Path;

fn parse_toml(text: &str) -> Result<Scene, SceneError> {
    parse(text, Path::new("t.toml"), Format::Toml)
}

/// The most triangles a range probe builds: a value at the top of a primitive's range
/// would otherwise build up to 20 million (8 s); refused by the budget instead, it has
/// passed its range check, which comes first.
const PROBE_TRIANGLES: u64 = 1_000_000;

/// [`parse_toml`] within [`PROBE_TRIANGLES`], the budget's refusal counted as acceptance
/// by the ranges.
fn parse_in_budget(text: &str) -> Result<(), SceneError> {
    let options = illum::scene::Options { max_triangles: PROBE_TRIANGLES, meshes: None };
    match illum::scene::parse_with(text, Path::new("t.toml"), Format::Toml, &options) {
        Err(e) if e.message.contains("objects would have") => Ok(()),
        other => other.map(drop),
    }
}

fn at(key: &Key) -> String {
    format!("{}.{}", key.section, key.name)
}

fn find(section: &str, name: &str) -> &'static Key {
    let mut keys = KEYS.iter().filter(|k| k.section == section && k.name == name);
    keys.next().unwrap_or_else(|| panic!("no key {section}.{name} in KEYS"))
}

fn options(section: &str, name: &str) -> &'static [&'static str] {
    match find(section, name).kind {
        Kind::Choice { options } => options,
        kind => panic!("{section}.{name} is not a choice: {kind:?}"),
    }
}

/// The backquoted names after "expected" in a serde message (`expected one of `a`, `b``,
/// `expected `a` or `b``, `expected `a``).
fn expected_names(message: &str) -> BTreeSet<String> {
    let rest = &message[message.find("expected").expect("an `expected ...` list")..];
    rest.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

// ---- The document's tables ----

/// One table of the document, under the section its heading introduces.
struct DocTable {
    section: Option<&'static str>,
    heading: String,
    columns: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl DocTable {
    fn cell<'a>(&self, row: &'a [String], column: &str) -> Option<&'a str> {
        let i = self.columns.iter().position(|c| c == column)?;
        Some(row[i].as_str())
    }
}

/// The section of the scene format a heading of the document introduces.
fn heading_section(heading: &str) -> Option<&'static str> {
    Some(match heading {
        "`[image]`" => "image",
        "`[camera]`" => "camera",
        "`[render]`" => "render",
        "`[ambient]`" => "ambient",
        "`[[lights]]`" | "Lights in a spectral scene" => "lights",
        "`[materials.NAME]`" | "Materials in a spectral scene" => "materials",
        "`[[objects]]`" => "objects",
        "`[trace]`" => "trace",
        "`[display]`" => "display",
        "`[spectral]`" => "spectral",
        _ => return None,
    })
}

/// A table row's cells; `\|` is a `|` inside a cell.
fn cells(line: &str) -> Vec<String> {
    let line = line.trim();
    let inner = line.strip_prefix('|').unwrap_or(line);
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let (mut cells, mut cell, mut escaped) = (vec![], String::new(), false);
    for c in inner.chars() {
        if escaped && c != '|' {
            cell.push('\\');
        }
        match c {
            '\\' if !escaped => escaped = true,
            '|' if !escaped => cells.push(std::mem::take(&mut cell).trim().to_string()),
            c => {
                cell.push(c);
                escaped = false;
            }
        }
    }
    cells.push(cell.trim().to_string());
    cells
}

fn doc_tables() -> Vec<DocTable> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scene-format.md");
    let text = std::fs::read_to_string(path).expect("docs/scene-format.md");
    let (mut tables, mut heading, mut fenced) = (vec![], String::new(), false);
    let mut table: Option<DocTable> = None;
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        }
        if !fenced && line.starts_with('|') {
            let row = cells(line);
            match &mut table {
                None => {
                    let section = heading_section(&heading);
                    table = Some(DocTable {
                        section,
                        heading: heading.clone(),
                        columns: row,
                        rows: vec![],
                    })
                }
                Some(_) if row.iter().all(|c| !c.is_empty() && c.chars().all(|c| c == '-')) => {}
                Some(t) => t.rows.push(row),
            }
            continue;
        }
        tables.extend(table.take());
        if let Some(h) = line.strip_prefix('#').filter(|_| !fenced) {
            heading = h.trim_start_matches('#').trim().to_string();
        }
    }
    tables.extend(table);
    for t in &tables {
        // A key table under a heading that names no section would be skipped unseen.
        let key_table = t.columns[0] == "key" || t.columns[0] == "`primitive`";
        assert!(
            !key_table || t.section.is_some(),
            "a key table under `{}`: which section?",
            t.heading
        );
    }
    tables
}

/// The first backquoted word: `colour` of "`colour` (or `color`)".
fn first_code(cell: &str) -> &str {
    cell.split('`').nth(1).unwrap_or(cell)
}

/// A default as the document writes it.
#[derive(Debug, PartialEq)]
enum DocDefault {
    Number(f32),
    Vector(Vec<f32>),
    Bool(bool),
    Text(String),
    Required,
    Absent,
    Depends,
}

/// The default a cell states: a trailing remark in parentheses is dropped (`[1, 0, 0]`
/// (none), *required* (spot: or `target`)); blank and "none" are absent; anything else
/// that is no value ("the scene's", `kd`) depends on other keys.
fn doc_default(cell: &str) -> DocDefault {
    let mut s = cell.replace('`', "");
    if s.ends_with(')') {
        if let Some(i) = s.find(" (") {
            s.truncate(i);
        }
    }
    let s = s.trim();
    let vector = || -> Option<Vec<f32>> {
        let inner = s.strip_prefix('[')?.strip_suffix(']')?;
        inner.split(',').map(|v| v.trim().parse().ok()).collect()
    };
    match s {
        "" | "none" => DocDefault::Absent,
        "*required*" => DocDefault::Required,
        "true" | "false" => DocDefault::Bool(s == "true"),
        _ if s.len() > 1 && s.starts_with('"') && s.ends_with('"') => {
            DocDefault::Text(s[1..s.len() - 1].to_string())
        }
        _ => match (vector(), s.parse()) {
            (Some(v), _) => DocDefault::Vector(v),
            (None, Ok(v)) => DocDefault::Number(v),
            (None, Err(_)) => DocDefault::Depends,
        },
    }
}

fn table_default(v: &Value) -> DocDefault {
    match *v {
        Value::Number(v) => DocDefault::Number(v),
        Value::Vector(v) => DocDefault::Vector(v.to_vec()),
        Value::Bool(b) => DocDefault::Bool(b),
        Value::Text(t) => DocDefault::Text(t.to_string()),
        Value::Required => DocDefault::Required,
        Value::Absent => DocDefault::Absent,
        Value::Depends => DocDefault::Depends,
    }
}

/// A kind's numeric bounds.
#[derive(Clone, Copy)]
struct Bounds {
    min: Option<(f64, bool)>,
    max: Option<(f64, bool)>,
    integer: bool,
}

fn bounds(kind: &Kind) -> Option<Bounds> {
    let bound = |v: Option<f64>, exclusive| v.map(|v| (v, exclusive));
    let b = match *kind {
        Kind::Number { min, max, min_exclusive, max_exclusive, integer } => {
            Bounds { min: bound(min, min_exclusive), max: bound(max, max_exclusive), integer }
        }
        Kind::Colour { min, max, min_exclusive, max_exclusive } => Bounds {
            min: bound(min, min_exclusive),
            max: bound(max, max_exclusive),
            integer: false,
        },
        Kind::Vector { min, max, .. } => {
            Bounds { min: bound(min, false), max: bound(max, false), integer: false }
        }
        _ => return None,
    };
    (b.min.is_some() || b.max.is_some()).then_some(b)
}

/// A range as the document's "valid" column writes it: `1..=16384`, `(0, 180]`, `≥ 0`.
fn range_text(kind: &Kind) -> Option<String> {
    let b = bounds(kind)?;
    Some(match (b.min, b.max) {
        (Some((lo, _)), Some((hi, _))) if b.integer => format!("{lo}..={hi}"),
        (Some((lo, lo_ex)), Some((hi, hi_ex))) => {
            let (open, close) = (if lo_ex { '(' } else { '[' }, if hi_ex { ')' } else { ']' });
            format!("{open}{lo}, {hi}{close}")
        }
        (Some((lo, ex)), None) => format!("{} {lo}", if ex { ">" } else { "≥" }),
        (None, Some((hi, ex))) => format!("{} {hi}", if ex { "<" } else { "≤" }),
        (None, None) => return None,
    })
}

/// The quoted strings of a cell: `"flat"`, `"gouraud"`.
fn quoted(cell: &str) -> BTreeSet<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .filter_map(|c| c.strip_prefix('"')?.strip_suffix('"').map(str::to_string))
        .collect()
}

/// Aliases the document names beside an option, which the table leaves out.
const OPTION_ALIASES: &[&str] = &["jjn", "jarvis-judice-ninke"];

/// What a key table's row says about `key` that disagrees with the table.
fn row_mismatches(tables: &[DocTable], t: &DocTable, row: &[String], key: &Key) -> Vec<String> {
    let mut out = vec![];
    let mut differ = |what: &str, doc: String, table: String| {
        if doc != table {
            out.push(format!("{}: {what}: the document says {doc:?}, KEYS {table:?}", at(key)));
        }
    };
    let symbol = t.cell(row, "symbol").unwrap_or("").replace('`', "");
    differ("symbol", symbol, key.symbol.to_string());
    if let Some(unit) = t.cell(row, "unit") {
        differ("unit", unit.to_string(), key.unit.to_string());
    }
    if let Some(kinds) = t.cell(row, "kinds") {
        let applies = key.applies.map_or("all".to_string(), |a| a.join(", "));
        differ("kinds", kinds.to_string(), applies);
    }
    let default = t.cell(row, "default").expect("a default column");
    differ(
        "default",
        format!("{:?}", doc_default(default)),
        format!("{:?}", table_default(&key.default)),
    );
    let valid = t.cell(row, "valid").expect("a valid column");
    if let Some(range) = range_text(&key.kind).filter(|r| !valid.contains(r.as_str())) {
        differ("range", valid.to_string(), range);
    }
    differ("valid = bool", (valid == "bool").to_string(), (key.kind == Kind::Bool).to_string());
    if let Kind::Choice { options: table } = key.kind {
        let want: BTreeSet<String> = match valid {
            "as in `[render]`" => options_set(options("render", key.name)),
            "see below" => primitives(tables).into_iter().map(|(p, _)| p).collect(),
            _ => quoted(valid)
                .into_iter()
                .filter(|o| !OPTION_ALIASES.contains(&o.as_str()))
                .collect(),
        };
        differ("options", format!("{want:?}"), format!("{:?}", options_set(table)));
    }
    out
}

fn options_set(options: &[&str]) -> BTreeSet<String> {
    options.iter().map(|o| o.to_string()).collect()
}

/// A primitive's parameter as the primitives table gives it: `(name, default, valid)`.
type Param = (String, String, String);

/// The primitives table: each primitive with its parameters.
fn primitives(tables: &[DocTable]) -> Vec<(String, Vec<Param>)> {
    let t = tables.iter().find(|t| t.columns[0] == "`primitive`").expect("the primitives table");
    let params = |cell: &str| {
        let mut out = vec![];
        let mut rest = cell;
        // `name` (default, valid) ...: a backquoted word directly followed by " (".
        while let Some((_, after)) = rest.split_once('`') {
            let Some((name, tail)) = after.split_once('`') else { break };
            rest = tail;
            if let Some((inner, tail)) = tail.strip_prefix(" (").and_then(|t| t.split_once(')')) {
                let (default, valid) = inner.split_once(", ").unwrap_or((inner, ""));
                out.push((name.to_string(), default.to_string(), valid.to_string()));
                rest = tail;
            }
        }
        out
    };
    t.rows
        .iter()
        .map(|r| (first_code(&r[0]).trim_matches('"').to_string(), params(&r[2])))
        .collect()
}

#[test]
fn the_documents_tables_agree_with_the_keys() {
    let tables = doc_tables();
    let mut failures = vec![];
    let mut documented: BTreeSet<(String, String)> = BTreeSet::new();
    for t in tables.iter().filter(|t| t.columns[0] == "key") {
        let section = t.section.expect("checked by doc_tables");
        for row in &t.rows {
            let name = first_code(&row[0]);
            let keys: Vec<&Key> =
                KEYS.iter().filter(|k| k.section == section && k.name == name).collect();
            match keys[..] {
                [key] => failures.extend(row_mismatches(&tables, t, row, key)),
                [] => failures.push(format!(
                    "{section}.{name}: in the document ({}), not in KEYS",
                    t.heading
                )),
                _ => failures
                    .push(format!("{section}.{name}: several keys, one row ({})", t.heading)),
            }
            documented.insert((section.to_string(), name.to_string()));
        }
    }
    // The primitives' parameters: each (parameter, primitive) is one key whose `applies`
    // holds the primitive, with the row's default and range.
    let mut covered: BTreeSet<(String, String)> = BTreeSet::new();
    for (primitive, params) in primitives(&tables) {
        for (name, default, valid) in params {
            let keys: Vec<&Key> = KEYS
                .iter()
                .filter(|k| k.section == "objects" && k.name == name)
                .filter(|k| k.applies.is_some_and(|a| a.contains(&primitive.as_str())))
                .collect();
            let [key] = keys[..] else {
                failures.push(format!(
                    "objects.{name} of {primitive}: {} keys apply, not one",
                    keys.len()
                ));
                continue;
            };
            if doc_default(&default) != table_default(&key.default) {
                failures.push(format!(
                    "objects.{name} of {primitive}: default: the document says {default:?}, KEYS {:?}",
                    key.default
                ));
            }
            if let Some(range) = range_text(&key.kind).filter(|r| !valid.contains(r.as_str())) {
                failures.push(format!(
                    "objects.{name} of {primitive}: range: the document says {valid:?}, KEYS {range:?}"
                ));
            }
            covered.insert((name, primitive.clone()));
        }
    }
    // Every key of the table is in the document.
    for key in KEYS {
        let in_table = documented.contains(&(key.section.to_string(), key.name.to_string()));
        let parameter = key.section == "objects" && key.applies.is_some();
        if parameter {
            for p in key.applies.unwrap() {
                if !covered.contains(&(key.name.to_string(), p.to_string())) {
                    failures.push(format!(
                        "{}: applies to {p}, which the document does not say",
                        at(key)
                    ));
                }
            }
        } else if !in_table {
            failures.push(format!("{}: in KEYS, not in the document's tables", at(key)));
        }
    }
    assert!(
        failures.is_empty(),
        "docs/scene-format.md and KEYS disagree:\n{}",
        failures.join("\n")
    );
}

// ---- The validator ----

/// The TOML of a default that is a value.
fn literal(v: &Value) -> Option<String> {
    Some(match *v {
        Value::Number(v) => v.to_string(),
        Value::Vector(v) => vector(v),
        Value::Bool(b) => b.to_string(),
        Value::Text(t) => format!("{t:?}"),
        Value::Required | Value::Depends | Value::Absent => return None,
    })
}

fn vector<T: ToString>(v: &[T]) -> String {
    let v: Vec<String> = v.iter().map(|c| c.to_string()).collect();
    format!("[{}]", v.join(", "))
}

/// A valid value of `key` that differs from leaving it out where it can.
fn sample(key: &Key) -> String {
    let mesh = concat!(env!("CARGO_MANIFEST_DIR"), "/models/cornell-box/CornellBox-Original.obj");
    let explicit = match (key.section, key.name) {
        ("lights", "type") => "\"spot\"",
        ("lights", "position") => "[0, 3, 0]",
        ("lights", "direction") => "[0, -1, 0]",
        ("lights", "target") => "[0, 0, 0]",
        ("lights", "cone") => "30",
        ("lights", "flaps") => "{ x = [-1, 1] }",
        ("lights", "size") => "[2, 0.5]",
        ("lights", "radius") => "0.5",
        ("materials", "ka") => "0.5",
        ("materials", "illum") => "1",
        ("objects", "name") => "\"n\"",
        ("objects", "mesh") => return format!("{mesh:?}"),
        ("objects", "primitive") => "\"sphere\"",
        ("objects", "material") => "\"m\"",
        ("objects", "shading") => "\"flat\"",
        ("objects", "back_faces") => "\"cull\"",
        ("display", "gamma") => "2.2",
        ("display", "levels") => "8",
        ("display", "i0") => "0.01",
        ("display", "output_levels") => "4",
        _ => "",
    };
    match (explicit, key.default) {
        ("", Value::Bool(b)) => (!b).to_string(),
        ("", v) => literal(&v).unwrap_or_else(|| panic!("{}: no sample value", at(key))),
        (s, _) => s.to_string(),
    }
}

/// The path an error about `key` names.
fn path(key: &Key) -> String {
    match key.section {
        "lights" | "objects" => format!("{}[0].{}", key.section, key.name),
        "materials" => format!("materials.m.{}", key.name),
        s => format!("{s}.{}", key.name),
    }
}

/// A minimal valid scene with `key` set to `value` (TOML), or left out if `None`: on a
/// light of type `on`, an object of primitive `on`, a display of transfer or method `on`
/// (the key's first `applies` when `None`), a material an object uses.
fn scene(key: &Key, on: Option<&str>, value: Option<&str>) -> String {
    let on = on.or(key.applies.map(|a| a[0]));
    let name = key.name;
    let set = value.map_or(String::new(), |v| format!("{name} = {v}\n"));
    let unquoted = value.map(|v| v.trim_matches('"'));
    let spectral = if name.contains("spectrum") { "[spectral]\n" } else { "" };
    match key.section {
        "lights" => {
            let ty = if name == "type" { unquoted.expect("a type") } else { on.unwrap_or("point") };
            let mut s = format!("{spectral}[[lights]]\n");
            if name != "type" {
                s += &format!("type = \"{ty}\"\n");
            }
            if ty != "directional" && name != "position" {
                s += "position = [0, 3, 0]\n";
            }
            if ty != "point" && name != "direction" && name != "target" {
                s += "direction = [0, -1, 0]\n";
            }
            // An area light needs its shape: a rectangle, unless the key is its size or radius.
            if ty == "area" && name != "size" && name != "radius" {
                s += "size = [1, 1]\n";
            }
            s + &set
        }
        "materials" => {
            // `specular_fresnel = "dielectric"` needs `eta ≠ 1` (its own test is below).
            let eta = if name == "specular_fresnel" { "eta = 1.5\n" } else { "" };
            format!("{spectral}[materials.m]\n{eta}{set}[[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\n")
        }
        "objects" => {
            let mut s = String::from(if name == "material" { "[materials.m]\n" } else { "" });
            s += "[[objects]]\n";
            if name != "primitive" && name != "mesh" {
                s += &format!("primitive = \"{}\"\n", on.unwrap_or("cube"));
            }
            s + &set
        }
        "display" => {
            let pick = |family: &str| match (name == family, on) {
                (true, _) => unquoted,
                (false, Some(on)) if options("display", family).contains(&on) => Some(on),
                _ => None,
            };
            let (transfer, method) = (pick("transfer"), pick("method"));
            // A small image, so that halftoning stays within the output limit at any n.
            let mut s = String::from("[image]\nwidth = 64\nheight = 48\n[display]\n");
            if let Some(t) = transfer.filter(|_| name != "transfer") {
                s += &format!("transfer = \"{t}\"\n");
            }
            if let Some(m) = method.filter(|_| name != "method") {
                s += &format!("method = \"{m}\"\n");
            }
            let needs: &[(&str, &str)] = match transfer {
                Some("gamma") => &[("gamma", "2.2")],
                Some("levels") => &[("levels", "8"), ("i0", "0.01")],
                _ => &[],
            };
            for (k, v) in needs.iter().filter(|(k, _)| *k != name) {
                s += &format!("{k} = {v}\n");
            }
            s + &set
        }
        "render" => {
            // With an object, so that a key read by some methods alone (`interpolation`:
            // all but flat) is judged against the shading `on`.
            let mut s = String::from("[render]\n");
            if let Some(on) = on.filter(|_| name != "shading") {
                s += &format!("shading = \"{on}\"\n");
            }
            s + &set + "[materials.m]\n[[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\n"
        }
        section => format!("[{section}]\n{set}"),
    }
}

/// Values to try of a bounded key: `(value, accepted)`. A bound is accepted if inclusive
/// and rejected if exclusive (then a step inside it is accepted); a step past it is
/// rejected; an integer key rejects a fraction.
fn probes(b: Bounds) -> Vec<(f64, bool)> {
    let step = |v: f64| if b.integer { 1.0 } else { 1e-3 * v.abs().max(1.0) };
    let mut probes = vec![];
    for (bound, sign) in [(b.min, -1.0), (b.max, 1.0)] {
        let Some((v, exclusive)) = bound else { continue };
        probes.push((v, !exclusive));
        if exclusive {
            probes.push((v - sign * step(v), true));
        }
        probes.push((v + sign * step(v), false));
    }
    if b.integer {
        let inside = b.min.or(b.max).map_or(0.0, |(v, _)| v);
        probes.push((inside + 0.5, false));
    }
    probes
}

/// `value` as `key` is written: a vector's last component (the rest as its default).
fn written(key: &Key, value: f64) -> String {
    match (key.kind, key.default) {
        (Kind::Vector { .. }, Value::Vector(v)) => {
            let mut v: Vec<f64> = v.iter().map(|&c| c.into()).collect();
            *v.last_mut().unwrap() = value;
            vector(&v)
        }
        (Kind::Vector { len, .. }, _) => vector(&vec![value; len]),
        _ => value.to_string(),
    }
}

/// The key path the error of an out-of-range `value` names.
fn error_path(key: &Key, value: f64) -> String {
    let max = bounds(&key.kind).and_then(|b| b.max).map(|(v, _)| v);
    // The plane's bound is the primitive's triangle limit, checked on the whole object.
    if (key.section, key.name, key.applies) == ("objects", "subdivisions", Some(&["plane"][..]))
        && max.is_some_and(|m| value > m)
    {
        return "objects[0]".to_string();
    }
    path(key)
}

#[test]
fn the_ranges_are_the_validators() {
    let mut failures = vec![];
    let mut tried = 0;
    for key in KEYS {
        let Some(b) = bounds(&key.kind) else { continue };
        for (value, accepted) in probes(b) {
            tried += 1;
            let v = written(key, value);
            let text = scene(key, None, Some(&v));
            let want = error_path(key, value);
            match (parse_in_budget(&text), accepted) {
                (Ok(_), true) => {}
                (Err(e), false) if e.key.as_deref() == Some(want.as_str()) => {}
                (Ok(_), false) => {
                    failures.push(format!("{}: {v} accepted, outside KEYS' range", at(key)))
                }
                (Err(e), true) => {
                    failures.push(format!("{}: {v} rejected, inside KEYS' range: {e}", at(key)))
                }
                (Err(e), false) => {
                    failures.push(format!("{}: {v}: the error names no `{want}`: {e}", at(key)))
                }
            }
        }
    }
    assert!(tried > 100, "only {tried} probes: are the bounds read?");
    assert!(failures.is_empty(), "KEYS' ranges are not the validator's:\n{}", failures.join("\n"));
}

#[test]
fn the_choices_are_the_deserializers() {
    let mut failures = vec![];
    for key in KEYS {
        let Kind::Choice { options } = key.kind else { continue };
        for option in options {
            let text = scene(key, None, Some(&format!("{option:?}")));
            if let Err(e) = parse_toml(&text) {
                failures.push(format!("{}: option {option:?} rejected: {e}", at(key)));
            }
        }
        // An unknown one is rejected, the message listing the deserializer's options.
        let text = scene(key, None, Some("\"zzz\""));
        match parse_toml(&text) {
            Ok(_) => failures.push(format!("{}: \"zzz\" accepted", at(key))),
            Err(e) => {
                let mut listed = expected_names(&e.message);
                listed.retain(|o| !OPTION_ALIASES.contains(&o.as_str()));
                if listed != options_set(options) {
                    failures
                        .push(format!("{}: the file takes {listed:?}, KEYS {options:?}", at(key)));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn applies_is_where_the_validator_accepts_a_key() {
    let mut failures = vec![];
    for key in KEYS {
        let Some(applies) = key.applies else { continue };
        let family = match key.section {
            "lights" => options("lights", "type"),
            "objects" => options("objects", "primitive"),
            "display" if options("display", "transfer").contains(&applies[0]) => {
                options("display", "transfer")
            }
            "display" => options("display", "method"),
            "render" => options("render", "shading"),
            s => panic!("{}: `applies` in section {s}", at(key)),
        };
        // Keys with one entry per group of primitives (`subdivisions`) apply to them all.
        let same = KEYS.iter().filter(|k| k.section == key.section && k.name == key.name);
        let all: BTreeSet<&str> = same.flat_map(|k| k.applies.unwrap_or(&[])).copied().collect();
        let value = sample(key);
        for on in family {
            let text = scene(key, Some(on), Some(&value));
            match (parse_toml(&text), applies.contains(on), all.contains(on)) {
                (Ok(_), true, _) | (Ok(_), false, true) => {}
                (Err(e), true, _) => failures.push(format!("{}: rejected on {on}: {e}", at(key))),
                (Ok(_), false, false) => failures.push(format!("{}: accepted on {on}", at(key))),
                (Err(e), false, _) if e.key.as_deref() == Some(path(key).as_str()) => {}
                (Err(e), false, _) => {
                    failures.push(format!("{}: on {on}, names another key: {e}", at(key)))
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "KEYS' `applies` is not the validator's:\n{}",
        failures.join("\n")
    );
}

/// Aliases the deserializer accepts beside a key of the table.
const KEY_ALIASES: &[&str] = &["color", "specular_color"];

#[test]
fn every_field_of_the_file_has_a_key() {
    let sections: BTreeSet<&str> = KEYS.iter().map(|k| k.section).collect();
    let root = parse_toml("zzz = 1\n").expect_err("an unknown section");
    let listed = expected_names(&root.message);
    assert_eq!(listed, sections.iter().map(|s| s.to_string()).collect(), "the file's sections");
    for section in sections {
        let text = match section {
            "lights" | "objects" => format!("[[{section}]]\nzzz = 1\n"),
            "materials" => "[materials.m]\nzzz = 1\n".to_string(),
            s => format!("[{s}]\nzzz = 1\n"),
        };
        let e = parse_toml(&text).expect_err("an unknown key");
        let mut fields = expected_names(&e.message);
        fields.retain(|f| !KEY_ALIASES.contains(&f.as_str()));
        let keys: BTreeSet<String> =
            KEYS.iter().filter(|k| k.section == section).map(|k| k.name.to_string()).collect();
        assert_eq!(fields, keys, "[{section}]: the file's fields (left) against KEYS (right)");
    }
}

#[test]
fn every_key_set_to_a_valid_value_parses() {
    for key in KEYS {
        let text = scene(key, None, Some(&sample(key)));
        if let Err(e) = parse_toml(&text) {
            panic!("{}: rejected:\n{text}\n{e}", at(key));
        }
    }
}

/// The display stage's output for a ramp of intensities, to compare display specs by
/// what they do (a spec keeps `pattern = 3` apart from no pattern).
fn displayed(spec: &DisplaySpec) -> illum::output::Image8 {
    let ramp: Vec<Rgb> = (0..64).map(|i| Rgb::splat(i as f32 / 50.0 - 0.1)).collect();
    apply(spec, 8, 8, &ramp).expect("a valid display")
}

#[test]
fn each_default_is_what_leaving_the_key_out_gives() {
    let mut failures = vec![];
    for key in KEYS {
        let Some(value) = literal(&key.default) else { continue };
        let (mut with, mut without) = (scene(key, None, Some(&value)), scene(key, None, None));
        // A spectrum puts the material in the spectral form, whatever its value: compare
        // two spectral materials, the other spectrum given (at its own default) in both.
        let other = match (key.section, key.name) {
            ("materials", "spectrum") => Some(find("materials", "specular_spectrum")),
            ("materials", "specular_spectrum") => Some(find("materials", "spectrum")),
            _ => None,
        };
        if let Some(other) = other {
            let given = format!("[materials.m]\n{} = {}\n", other.name, sample(other));
            with = with.replace("[materials.m]\n", &given);
            without = without.replace("[materials.m]\n", &given);
        }
        let (with, without) = match (parse_toml(&with), parse_toml(&without)) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                failures.push(format!("{}: {:?} / {:?}", at(key), a.err(), b.err()));
                continue;
            }
        };
        let same = match key.section {
            "display" => displayed(&with.display) == displayed(&without.display),
            _ => with == without,
        };
        if !same {
            failures.push(format!("{}: {value} gives another scene than no key", at(key)));
        }
    }
    assert!(failures.is_empty(), "KEYS' defaults are not the code's:\n{}", failures.join("\n"));
}

// ---- The schema ----

#[test]
fn the_schema_is_the_shape_the_explorer_reads() {
    let schema = schema_json();
    let keys = schema["keys"].as_array().expect("keys");
    assert_eq!(keys.len(), KEYS.len());
    let attenuation = keys.iter().find(|k| k["section"] == "lights" && k["name"] == "attenuation");
    let attenuation = attenuation.expect("lights.attenuation");
    assert_eq!(attenuation["symbol"], "a₀ a₁ a₂");
    assert_eq!(
        attenuation["kind"],
        serde_json::json!({"type": "vector", "len": 3, "min": 0.0, "max": null})
    );
    assert_eq!(attenuation["default"], serde_json::json!([1.0, 0.0, 0.0]));
    assert_eq!(attenuation["applies"], serde_json::json!(["point", "spot"]));
    let width = keys.iter().find(|k| k["section"] == "image" && k["name"] == "width").unwrap();
    assert!(width.get("applies").is_none(), "no `applies` where a key applies everywhere");
    let cone = keys.iter().find(|k| k["name"] == "cone").unwrap();
    assert_eq!(cone["default"], serde_json::Value::Null);
    let kinds: BTreeSet<&str> = keys.iter().map(|k| k["kind"]["type"].as_str().unwrap()).collect();
    let want = ["bool", "choice", "colour", "number", "table", "text", "vector"];
    assert_eq!(kinds, want.into_iter().collect());
    // Each key is one entry (per group of primitives), and says what it is.
    let mut seen = BTreeSet::new();
    for key in KEYS {
        assert!(seen.insert((key.section, key.name, key.applies)), "{} twice", at(key));
        assert!(!key.doc.is_empty(), "{}: no doc", at(key));
    }
}

/// `specular_fresnel = "dielectric"` normalises by `w(0)` of the material's `eta`, which is
/// 0 for `eta = 1`: refused, naming the key.
#[test]
fn a_dielectric_highlight_weight_needs_eta_other_than_1() {
    let text = "[materials.m]\nks = 0.5\nspecular_fresnel = \"dielectric\"\n[[objects]]\nprimitive = \"cube\"\nmaterial = \"m\"\n";
    let e = parse_toml(text).expect_err("eta = 1 (the default)");
    assert_eq!(e.key.as_deref(), Some("materials.m.specular_fresnel"), "{e}");
    assert!(parse_toml(&text.replace("ks = 0.5", "ks = 0.5\neta = 1.5")).is_ok());
}
