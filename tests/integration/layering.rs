//! The library's layering, as `src/lib.rs` states it, holds: every `crate::…` path in a
//! module of `src/` names only modules of lower layers (or its own). The table is read
//! from `src/lib.rs` itself, so the statement and the check cannot drift apart.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Module → layer, from the rows `//! | N | [`a`], [`b`] | … |` of the table in lib.rs.
fn layers(lib_rs: &str) -> BTreeMap<String, u32> {
    let mut layers = BTreeMap::new();
    for line in lib_rs.lines() {
        let cells: Vec<&str> = line.trim_start_matches("//!").split('|').map(str::trim).collect();
        let [_, layer, modules, ..] = cells[..] else { continue };
        let Ok(layer) = layer.parse::<u32>() else { continue };
        // Each module is a link, ``[`name`]`` or ``[`name`](mod@name)``: its name is
        // the text between the first two backquotes.
        for module in modules.split(',') {
            let name = module.split('`').nth(1).unwrap_or_default();
            layers.insert(name.to_string(), layer);
        }
    }
    layers
}

/// The top-level modules a file's code names through `crate::`, comments left out.
fn imports(code: &str) -> Vec<String> {
    let code: String =
        code.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let mut found = Vec::new();
    let mut rest = code.as_str();
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // `use crate::{a::{x, y}, b};`: the first segment of each path at depth 0.
            found.extend(top_level_paths(group).iter().map(|p| first_segment(p.trim())));
        } else {
            found.push(first_segment(rest));
        }
    }
    found.retain(|m| !m.is_empty());
    found
}

/// The comma-separated paths of a `{…}` group (its opening brace already taken) up to
/// its closing brace, nested groups kept whole.
fn top_level_paths(group: &str) -> Vec<&str> {
    let (mut depth, mut start, mut paths) = (0, 0, Vec::new());
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                paths.push(&group[start..i]);
                return paths;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                paths.push(&group[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    paths
}

fn first_segment(path: &str) -> String {
    path.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

/// Every `.rs` file under `dir`.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_module_uses_only_lower_layers() {
    let root = src();
    let layers = layers(&std::fs::read_to_string(root.join("lib.rs")).unwrap());
    assert!(layers.len() >= 10, "the layer table of src/lib.rs: {layers:?}");
    let mut all = Vec::new();
    files(&root, &mut all);
    let mut violations = Vec::new();
    for file in &all {
        let rel = file.strip_prefix(&root).unwrap();
        let top = rel.components().next().unwrap().as_os_str().to_string_lossy();
        let top = top.trim_end_matches(".rs").to_string();
        if ["lib", "main", "cli"].contains(&top.as_str()) {
            continue; // the crate root and the binary, above every layer
        }
        let Some(&own) = layers.get(&top) else {
            violations.push(format!("{}: module `{top}` is not in lib.rs's table", rel.display()));
            continue;
        };
        for used in imports(&std::fs::read_to_string(file).unwrap()) {
            match layers.get(&used) {
                _ if used == top => {}
                Some(&layer) if layer < own => {}
                Some(&layer) => violations.push(format!(
                    "{}: `{top}` (layer {own}) uses `{used}` (layer {layer})",
                    rel.display()
                )),
                None => violations.push(format!("{}: uses unknown `{used}`", rel.display())),
            }
        }
    }
    assert!(violations.is_empty(), "imports against the layering:\n{}", violations.join("\n"));
}

#[test]
fn the_checker_sees_an_import_against_the_layering() {
    let layers =
        layers("//! | 0 | [`simd`] | x |\n//! | 1 | [`lighting`], [`mesh`](mod@mesh) | y |\n");
    assert_eq!(layers.get("mesh"), Some(&1));
    let code = "use crate::{simd::{F32s, Mask}, mesh::Mesh};\n// crate::scene in a comment\n\
                fn f() { crate::lighting::x(); }";
    assert_eq!(imports(code), ["simd", "mesh", "lighting"]);
}
