//! Where scene errors are located: the line and the key path of an error found after
//! parsing (a key's value, or a missing key's table) and of a serde error (from its byte
//! span in TOML, its line and column in JSON), in the corners of both syntaxes: arrays of
//! tables, tables implied by dotted headers or dotted keys, tables defined between a table
//! and its sub-tables, quoted and escaped keys, strings that contain brackets, and JSON
//! that does not parse or nests too deep.

use illum::scene::{parse, Format, SceneError};
use std::path::Path;

/// The error of scene `text`, which must fail.
fn error(text: &str, format: Format) -> SceneError {
    let origin = Path::new(if format == Format::Toml { "x.toml" } else { "x.json" });
    match parse(text, origin, format) {
        Ok(_) => panic!("accepted a bad scene:\n{text}"),
        Err(e) => e,
    }
}

/// The line, key and message of TOML `text`'s error.
fn toml(text: &str) -> (Option<usize>, Option<String>, String) {
    let e = error(text, Format::Toml);
    (e.line, e.key, e.message)
}

/// The line, key and message of JSON `text`'s error.
fn json(text: &str) -> (Option<usize>, Option<String>, String) {
    let e = error(text, Format::Json);
    (e.line, e.key, e.message)
}

/// `(line, key)` as [`toml`] and [`json`] give them.
fn at(line: usize, key: &str) -> (Option<usize>, Option<String>) {
    (Some(line), Some(key.to_string()))
}

const LIGHTS: &str =
    "[image]\nwidth = 10\n\n[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n\
                      [[lights]]\ntype = \"spot\"\nposition = [0, 1, 0]\n";

#[test]
fn toml_keys_in_arrays_of_tables_map_to_lines_and_back() {
    // A value that fails a check: its own line.
    let (line, key, message) = toml(&format!("{LIGHTS}direction = [0, -1, 0]\ncone = 190\n"));
    assert_eq!((line, key), at(12, "lights[1].cone"));
    assert!(message.starts_with("must be in (0, 180] degrees"), "{message}");
    // A serde type error: from its span back to the key.
    let (line, key, message) = toml(&format!("{LIGHTS}direction = [0, -1, 0]\ncone = \"wide\"\n"));
    assert_eq!((line, key), at(12, "lights[1].cone"));
    assert!(message.starts_with("invalid type: string \"wide\""), "{message}");
    // A key missing after parsing, and one serde misses: the line of their table's header.
    let (line, key, message) = toml(LIGHTS);
    assert_eq!((line, key), at(8, "lights[1].direction"));
    assert!(message.starts_with("missing: a spot light needs `direction`"), "{message}");
    let (line, key, message) = toml(&LIGHTS.replace("type = \"spot\"\n", ""));
    assert_eq!(
        (line, key, message.as_str()),
        (Some(8), Some("lights[1].type".into()), "required key is missing")
    );
}

#[test]
fn toml_tables_implied_by_dotted_headers_are_located() {
    let text = "[image]\nwidth = 1\n\n[materials.red]\nkd = 1\n\n[materials.blue]\nns = -2\n";
    assert_eq!(toml(text).1, Some("materials.blue.ns".to_string()));
    assert_eq!(toml(text).0, Some(8));
    let text = "[image]\nwidth = 1\n\n[materials.red]\nkd = \"x\"\n\n[materials.blue]\nns = 2\n";
    let (line, key, _) = toml(text);
    assert_eq!((line, key), at(5, "materials.red.kd"));
    // A sub-table before its parent's own header, which comes later.
    let text = "[materials.red]\nkd = -1\n\n[materials]\n";
    let (line, key, _) = toml(text);
    assert_eq!((line, key), at(2, "materials.red.kd"));
}

#[test]
fn toml_tables_implied_by_dotted_keys_are_located() {
    let text = "[[lights]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\n\
                flaps.x = [1, -1]\n";
    let (line, key, message) = toml(text);
    assert_eq!(
        (line, key, message.as_str()),
        (Some(5), Some("lights[0].flaps.x".into()), "needs min < max, got [1, -1]")
    );
    // A dotted key where a value, not a table, belongs.
    let (line, key, message) = toml("[camera]\neye.x = 1\n");
    assert_eq!((line, key), at(2, "camera.eye"));
    assert!(message.starts_with("invalid type: table"), "{message}");
}

#[test]
fn toml_tables_between_a_table_and_its_sub_tables_own_their_keys() {
    // `materials` reaches from line 1 to line 6, over `[render]` and `[[objects]]`; a
    // key of those is theirs (in lexical order they come after `materials`).
    let text = "[materials.a]\nkd = 1\n[render]\nshadng = \"flat\"\n[materials.b]\nkd = 1\n";
    let (line, key, message) = toml(text);
    assert_eq!((line, key), at(4, "render.shadng"));
    assert!(message.starts_with("unknown key, expected one of `shading`"), "{message}");
    let text = "[materials.a]\nkd = 1\n[[objects]]\nprimitive = \"cube\"\nshading = 3\n\
                [materials.b]\nkd = 1\n";
    let (line, key, _) = toml(text);
    assert_eq!((line, key), at(5, "objects[0].shading"));
    let text = "[materials.a]\nkd = 1\n[[objects]]\nname = \"x\"\n[materials.b]\nkd = 1\n";
    let (line, key, _) = toml(text);
    assert_eq!((line, key), at(3, "objects[0].mesh"));
}

#[test]
fn toml_root_keys_and_quoted_keys() {
    let (line, key, message) = toml("[image]\nwidth = 8\n\nfoo = 1\n");
    assert_eq!((line, key), at(4, "image.foo"), "a key after a table belongs to it");
    assert!(message.starts_with("unknown key"), "{message}");
    let (line, key, message) = toml("foo = 1\n[image]\nwidth = 8\n");
    assert_eq!((line, key), at(1, "foo"));
    assert!(message.starts_with("unknown key"), "{message}");
    let (line, key, message) = toml("\n\nimage = 5\n");
    assert_eq!((line, key), at(3, "image"));
    assert!(message.starts_with("invalid type: integer `5`"), "{message}");
    let (line, key, _) = toml("[materials.\"my red\"]\nks = 0.5\nkd = -1\n");
    assert_eq!((line, key), at(3, "materials.\"my red\".kd"));
    let (line, key, _) = toml("[objects]\nprimitive = \"cube\"\n");
    assert_eq!(line, Some(1), "a table where an array of tables belongs: its header");
    assert_eq!(key.as_deref(), Some("objects"));
}

#[test]
fn toml_syntax_errors_name_the_line_and_a_duplicate_key() {
    let (line, key, message) = toml("[image]\nwidth = 8\nwidth = 9\n");
    assert_eq!((line, key, message.as_str()), (Some(3), None, "duplicate key `width`"));
    let (line, key, message) = toml("[image]\nwidth = 8\n\n[image]\nheight = 8\n");
    assert_eq!((line, key, message.as_str()), (Some(4), None, "duplicate key `image`"));
    let (line, key, message) = toml("[camera]\neye = [0, 0, 1\n");
    assert_eq!((line, key), (Some(2), None));
    assert!(!message.is_empty());
}

#[test]
fn toml_integers_too_large_for_any_type_name_their_key() {
    // toml 0.8 refused these while parsing ("number too large to fit in target type"),
    // unlocated; toml 1 hands them to serde, which names the key.
    let (line, key, message) = toml("[image]\nheight = 10\nwidth = 99999999999999999999\n");
    assert_eq!((line, key), at(3, "image.width"));
    assert!(message.contains("99999999999999999999"), "{message}");
}

#[test]
fn json_keys_map_to_lines_and_back_past_escaped_strings() {
    // The first object's name holds an escaped quote and the brackets `}]`.
    let objects = "{\n \"objects\": [\n  {\"name\": \"a\\\"}]\", \"primitive\": \"cube\"},\n  \
                   {\"primitive\": \"sphere\", \"segments\": SEGMENTS}\n ]\n}\n";
    let (line, key, message) = json(&objects.replace("SEGMENTS", "2"));
    assert_eq!((line, key), at(4, "objects[1].segments"));
    assert_eq!(message, "must be in 3..=4096, got 2");
    let (line, key, message) = json(&objects.replace("SEGMENTS", "\"many\""));
    assert_eq!((line, key), at(4, "objects[1].segments"));
    assert!(message.starts_with("invalid type: string \"many\""), "{message}");
    // A value on the line after its key is reported on its own line.
    let (line, key, _) = json("{\"image\": {\"width\":\n  20000}}");
    assert_eq!((line, key), at(2, "image.width"));
    // An escaped key is decoded, and quoted in the path.
    let (line, key, _) = json("{\"materials\": {\n \"r\\u00e9d\": {\"kd\": -1}}}");
    assert_eq!((line, key), at(2, "materials.\"réd\".kd"));
}

#[test]
fn json_missing_keys_point_at_their_object() {
    // serde_json reports a key serde misses at the object's closing brace.
    let (line, key, message) = json("{\"lights\": [\n  {\"position\": [0, 1, 0]\n  }\n]}");
    assert_eq!(
        (line, key, message.as_str()),
        (Some(3), Some("lights[0].type".into()), "required key is missing")
    );
    // A key missing after parsing: the line where its object starts.
    let (line, key, message) = json("{\"lights\": [\n  {\"type\": \"point\"\n  }\n]}");
    assert_eq!(
        (line, key, message.as_str()),
        (Some(2), Some("lights[0].position".into()), "required key is missing")
    );
    let text = "{\"lights\": [\n  {\"type\": \"spot\",\n   \"position\": [0, 1, 0]}\n]}";
    let (line, key, _) = json(text);
    assert_eq!((line, key), at(2, "lights[0].direction"));
}

#[test]
fn invalid_json_is_located_by_line_alone() {
    for (text, line) in [
        ("{\n  \"image\": {\"width\": 8,,}\n}", 2),
        ("{\"image\": {\"width\": 8}} x", 1),
        ("{\"image\":\n {\"width\" 8}}", 2),
        ("{\"image\": {\"width\": [1, 2}}", 1),
        ("{\"objects\": [{\"name\": \"open}]}", 1),
    ] {
        let (got_line, key, _) = json(text);
        assert_eq!((got_line, key), (Some(line), None), "{text}");
    }
}

#[test]
fn json_nested_too_deep_is_not_located() {
    // Valid JSON, refused by serde (an array for the scene): the key path is not looked
    // for past serde_json's own nesting limit, so this returns, and promptly.
    let deep = "[".repeat(100_000) + &"]".repeat(100_000);
    let (line, key, message) = json(&deep);
    assert_eq!((line, key), (Some(1), None));
    assert!(message.starts_with("invalid type: an array"), "{message}");
}
