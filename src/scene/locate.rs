//! Where a key is in the scene text: a tree of byte spans, built only when an error needs
//! a line or a key.
//!
//! Both formats get their spans from their parser's public API, never from a scanner of
//! our own:
//!
//! - TOML: [`toml::de::DeTable::parse`], the spanned document `toml` itself deserialises
//!   from. Its spans are those of values, of `[table]` headers, and (for a table only
//!   implied by a dotted header, `materials` in `[materials.red]`) of the first key that
//!   implies it.
//! - JSON: `serde_json`'s `raw_value` feature. A `&RawValue` deserialised from a `&str`
//!   borrows exactly the bytes of its value from that text, so its pointer less the
//!   text's is its byte offset; objects and arrays are opened one level at a time as maps
//!   and sequences of further `&RawValue`s. (`serde_path_to_error` would name the key of a
//!   serde error, but not the line of a key that fails a later check, such as
//!   `lights[1].cone` out of range, which needs the span tree anyway.)
//!
//! The tree maps a key path to a line, and a byte offset (of a serde error) back to a key
//! path.

use super::error::Seg;
use super::Format;
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::value::RawValue;
use std::fmt;
use std::ops::Range;
use toml::de::{DeTable, DeValue};

/// A value of the document and where it is.
#[derive(Debug)]
pub(crate) struct Node {
    /// Where the value starts: its first byte, or for a TOML table its header (or the
    /// first key implying it). Errors about the value, or about a key missing from it,
    /// are reported on this line.
    pub start: usize,
    /// The bytes of the value and of everything in it: for a TOML table, from its header
    /// to the end of its last value, sub-tables (wherever they are) included.
    extent: Range<usize>,
    /// Its children.
    pub kind: Kind,
}

/// A node's children.
#[derive(Debug)]
pub(crate) enum Kind {
    /// A table (object) with its keys.
    Table(Vec<(String, Node)>),
    /// An array.
    Array(Vec<Node>),
    /// A string, number, boolean or date.
    Leaf,
}

/// The span tree of `text`, or `None` if it does not parse.
pub(crate) fn tree(text: &str, format: Format) -> Option<Node> {
    match format {
        Format::Toml => {
            let root = DeTable::parse(text).ok()?;
            // The root's own span is empty (0..0): it starts the document.
            Some(toml_table(0..0, root.get_ref()))
        }
        Format::Json => json_node(serde_json::from_str(text).ok()?, text, 0),
    }
}

fn toml_node(span: Range<usize>, value: &DeValue) -> Node {
    match value {
        DeValue::Table(table) => toml_table(span, table),
        DeValue::Array(items) => {
            let items = items.iter().map(|v| toml_node(v.span(), v.get_ref())).collect();
            Node::new(span, Kind::Array(items))
        }
        _ => Node::new(span, Kind::Leaf),
    }
}

fn toml_table(span: Range<usize>, table: &DeTable) -> Node {
    let entries = table
        .iter()
        .map(|(key, v)| (key.get_ref().to_string(), toml_node(v.span(), v.get_ref())))
        .collect();
    Node::new(span, Kind::Table(entries))
}

/// Nesting deeper than this is not located: serde_json's own limit when it deserialises.
const MAX_JSON_DEPTH: usize = 128;

/// The node of the JSON value `raw`, a slice of `text`, at nesting `depth`; `None` if it
/// is not such a slice (it always is when `raw` was deserialised from `text`), does not
/// parse, or nests too deep.
fn json_node(raw: &RawValue, text: &str, depth: usize) -> Option<Node> {
    let value = raw.get();
    let start = (value.as_ptr() as usize).checked_sub(text.as_ptr() as usize)?;
    let span = start..start + value.len();
    text.get(span.clone())?;
    // Each level re-reads its own bytes, so this is O(size × depth). A `&RawValue` is read
    // without serde_json's depth limit and each `from_str` below starts at depth 0: the
    // limit here keeps both the time and this recursion bounded.
    if depth > MAX_JSON_DEPTH {
        return None;
    }
    let kind = match value.as_bytes().first()? {
        b'{' => {
            let JsonEntries(entries) = serde_json::from_str(value).ok()?;
            let node = |(k, v)| Some((k, json_node(v, text, depth + 1)?));
            Kind::Table(entries.into_iter().map(node).collect::<Option<_>>()?)
        }
        b'[' => {
            let items: Vec<&RawValue> = serde_json::from_str(value).ok()?;
            let node = |v| json_node(v, text, depth + 1);
            Kind::Array(items.into_iter().map(node).collect::<Option<_>>()?)
        }
        _ => Kind::Leaf,
    };
    Some(Node::new(span, kind))
}

/// A JSON object's members in document order, their values not yet read.
struct JsonEntries<'a>(Vec<(String, &'a RawValue)>);

impl<'de> Deserialize<'de> for JsonEntries<'de> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(JsonEntriesVisitor)
    }
}

struct JsonEntriesVisitor;

impl<'de> Visitor<'de> for JsonEntriesVisitor {
    type Value = JsonEntries<'de>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(JsonEntries(entries))
    }
}

/// The 1-based line holding byte `offset`.
pub(crate) fn line_at(text: &str, offset: usize) -> usize {
    let end = floor_char_boundary(text, offset.min(text.len()));
    text[..end].matches('\n').count() + 1
}

/// The byte offset of 1-based `line` and `column`, the column counted in bytes (as
/// serde_json counts it), kept on a character boundary.
pub(crate) fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum();
    floor_char_boundary(text, (start + column.saturating_sub(1)).min(text.len()))
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The best match so far in [`Node::path_at`]: its start, depth and path.
type Closest = (usize, usize, Vec<Seg>);

impl Node {
    /// A node starting at `span.start` whose extent covers `span` and all of `kind`'s.
    fn new(span: Range<usize>, kind: Kind) -> Node {
        let children: Vec<&Node> = match &kind {
            Kind::Table(entries) => entries.iter().map(|(_, n)| n).collect(),
            Kind::Array(items) => items.iter().collect(),
            Kind::Leaf => Vec::new(),
        };
        let start = children.iter().map(|n| n.extent.start).fold(span.start, usize::min);
        let end = children.iter().map(|n| n.extent.end).fold(span.end, usize::max);
        Node { start: span.start, extent: start..end, kind }
    }

    fn children(&self) -> Vec<(Seg, &Node)> {
        match &self.kind {
            Kind::Table(entries) => entries.iter().map(|(k, n)| (Seg::Key(k.clone()), n)).collect(),
            Kind::Array(items) => {
                items.iter().enumerate().map(|(i, n)| (Seg::Index(i), n)).collect()
            }
            Kind::Leaf => Vec::new(),
        }
    }

    /// The deepest node along `path` that exists (the table a missing key belongs in),
    /// and how many steps of `path` it took.
    pub fn find(&self, path: &[Seg]) -> (&Node, usize) {
        let Some((first, rest)) = path.split_first() else { return (self, 0) };
        let child = match (&self.kind, first) {
            (Kind::Table(entries), Seg::Key(k)) => {
                entries.iter().find(|(name, _)| name == k).map(|(_, n)| n)
            }
            (Kind::Array(items), Seg::Index(i)) => items.get(*i),
            _ => None,
        };
        child.map_or((self, 0), |c| {
            let (node, depth) = c.find(rest);
            (node, depth + 1)
        })
    }

    /// The path of the node that holds byte `offset` most closely: of the nodes whose
    /// extent holds it and that start at or before it, the one that starts last, and the
    /// deepest of those. Extents alone are not enough in TOML, where they overlap: a
    /// table's extent reaches its last sub-table, over any table defined in between, but
    /// that table's header is the later start (and a value starts after its table's).
    pub fn path_at(&self, offset: usize) -> Vec<Seg> {
        let mut best = (0, 0, Vec::new());
        self.closest(offset, &mut Vec::new(), &mut best);
        best.2
    }

    fn closest(&self, offset: usize, path: &mut Vec<Seg>, best: &mut Closest) {
        for (seg, child) in self.children() {
            // A node's extent holds all of its descendants': none outside it can match.
            if !child.extent.contains(&offset) {
                continue;
            }
            path.push(seg);
            if child.start <= offset && (child.start, path.len()) > (best.0, best.1) {
                *best = (child.start, path.len(), path.clone());
            }
            child.closest(offset, path, best);
            path.pop();
        }
    }
}
