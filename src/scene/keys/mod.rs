//! One description of every scene-file key: its section, name, lecture symbol, kind and
//! range, default, unit and where it applies — the facts `docs/scene-format.md` states,
//! as data. The explorer (`illum serve`) builds its controls from [`schema_json`], so a
//! new key appears in the page with no new UI code.
//!
//! The ranges are those the validator applies (its constants where it has them), and
//! `tests/integration/scene_keys.rs` holds the table to both sides: every row of the
//! document's tables against [`KEYS`], and every bound against `scene::parse` (a value
//! on the bound is accepted, one just past it rejected with an error naming the key).
//!
//! The table is split by section: `settings` (`[image]`, `[camera]`, `[render]`,
//! `[ambient]`, `[trace]`, `[spectral]`), `lights`, `materials`, `objects`, `display`.

mod display;
mod lights;
mod materials;
mod objects;
mod settings;

use serde::Serialize;
use std::ops::RangeInclusive;

/// One key of one section of the scene format.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Key {
    /// The section: `image`, `camera`, `render`, `ambient`, `lights`, `materials`,
    /// `objects`, `trace`, `display` or `spectral`.
    pub section: &'static str,
    /// The key as a scene file writes it (`attenuation`).
    pub name: &'static str,
    /// The lecture's symbol in Unicode (`a₀ a₁ a₂`, `k_d`, `η`), or empty.
    pub symbol: &'static str,
    /// What values it takes.
    pub kind: Kind,
    /// Its value when absent.
    pub default: Value,
    /// Its unit (`degrees`, `world`, `pixels`), or empty.
    pub unit: &'static str,
    /// What it means, briefly.
    pub doc: &'static str,
    /// Where it is allowed: the light types (lights), the primitives (objects) or the
    /// transfer curves or methods (display); `None` where it applies everywhere. A key
    /// whose default or range differs between primitives has one entry per group.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub applies: Option<&'static [&'static str]>,
}

/// The values a key takes. Bounds are `None` where there is none.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Kind {
    /// One number.
    Number {
        /// The lower bound.
        min: Option<f64>,
        /// The upper bound.
        max: Option<f64>,
        /// Whether `min` itself is excluded.
        min_exclusive: bool,
        /// Whether `max` itself is excluded.
        max_exclusive: bool,
        /// Whether only whole numbers are accepted.
        integer: bool,
    },
    /// A fixed number of numbers, each within the bounds (inclusive).
    Vector {
        /// How many.
        len: usize,
        /// The lower bound of each.
        min: Option<f64>,
        /// The upper bound of each.
        max: Option<f64>,
    },
    /// A colour or intensity: one number (a grey) or `[R, G, B]`, each within the bounds.
    Colour {
        /// The lower bound of each channel.
        min: Option<f64>,
        /// The upper bound of each channel.
        max: Option<f64>,
        /// Whether `min` itself is excluded (the black level `I_0` excludes 0).
        min_exclusive: bool,
        /// Whether `max` itself is excluded (the black level `I_0` excludes 1).
        max_exclusive: bool,
    },
    /// `true` or `false`.
    Bool,
    /// One of a few strings.
    Choice {
        /// The strings.
        options: &'static [&'static str],
    },
    /// Free text (a name, a path).
    Text,
    /// A nested value the page edits as text: `flaps`, or a spectrum.
    Table,
}

/// A key's default, serialised as the JSON value (`null` for the last three).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number.
    Number(f32),
    /// An array of numbers.
    Vector(&'static [f32]),
    /// A bool.
    Bool(bool),
    /// A string (a choice, or a spectrum's name).
    Text(&'static str),
    /// No default: the key must be given (where it applies).
    Required,
    /// The default follows from other keys (`ka` is `kd`).
    Depends,
    /// Absent by default, and then off (no cone, no `illum`).
    Absent,
}

/// Every key, grouped by section (image, camera, render, ambient, lights, materials,
/// objects, trace, display, spectral).
pub const KEYS: &[Key] = &ALL;

/// The table as the explorer's `GET /api/schema` gives it: `{"keys": [...]}`.
pub fn schema_json() -> serde_json::Value {
    serde_json::json!({ "keys": KEYS })
}

/// The sections' tables. A const slice cannot be concatenated directly, so `ALL` copies
/// them into one array at compile time.
const SECTIONS: &[&[Key]] = &[
    settings::IMAGE,
    settings::CAMERA,
    settings::RENDER,
    settings::AMBIENT,
    lights::LIGHTS,
    materials::MATERIALS,
    objects::OBJECTS,
    settings::TRACE,
    display::DISPLAY,
    settings::SPECTRAL,
];

const COUNT: usize = {
    let (mut n, mut s) = (0, 0);
    while s < SECTIONS.len() {
        n += SECTIONS[s].len();
        s += 1;
    }
    n
};

const ALL: [Key; COUNT] = {
    let mut all = [SECTIONS[0][0]; COUNT]; // any key, overwritten below
    let (mut i, mut s) = (0, 0);
    while s < SECTIONS.len() {
        let mut k = 0;
        while k < SECTIONS[s].len() {
            all[i] = SECTIONS[s][k];
            i += 1;
            k += 1;
        }
        s += 1;
    }
    all
};

// Short constructors, so that each section's table states the facts of its keys and
// little else.

impl Key {
    /// A key of `section` with no symbol, no unit, applying everywhere.
    const fn new(
        section: &'static str,
        name: &'static str,
        kind: Kind,
        default: Value,
        doc: &'static str,
    ) -> Key {
        Key { section, name, symbol: "", kind, default, unit: "", doc, applies: None }
    }

    const fn symbol(self, symbol: &'static str) -> Key {
        Key { symbol, ..self }
    }

    const fn unit(self, unit: &'static str) -> Key {
        Key { unit, ..self }
    }

    const fn applies(self, applies: &'static [&'static str]) -> Key {
        Key { applies: Some(applies), ..self }
    }
}

/// A whole number in `range`.
const fn int(range: RangeInclusive<u32>) -> Kind {
    let (min, max) = (*range.start() as f64, *range.end() as f64);
    Kind::Number {
        min: Some(min),
        max: Some(max),
        min_exclusive: false,
        max_exclusive: false,
        integer: true,
    }
}

/// A number within the bounds, each `(value, exclusive)`.
const fn real(min: Option<(f64, bool)>, max: Option<(f64, bool)>) -> Kind {
    let (min, min_exclusive) = match min {
        Some((v, ex)) => (Some(v), ex),
        None => (None, false),
    };
    let (max, max_exclusive) = match max {
        Some((v, ex)) => (Some(v), ex),
        None => (None, false),
    };
    Kind::Number { min, max, min_exclusive, max_exclusive, integer: false }
}

/// `≥ 0`.
const NON_NEGATIVE: Kind = real(Some((0.0, false)), None);
/// `> 0`.
const POSITIVE: Kind = real(Some((0.0, true)), None);
/// Any finite number.
const ANY: Kind = real(None, None);
/// `[x, y, z]`, any finite values.
const VEC3: Kind = Kind::Vector { len: 3, min: None, max: None };
/// A colour or intensity `≥ 0` per channel.
const COLOUR: Kind =
    Kind::Colour { min: Some(0.0), max: None, min_exclusive: false, max_exclusive: false };
/// A colour in `[0, 1]` per channel.
const UNIT_COLOUR: Kind =
    Kind::Colour { min: Some(0.0), max: Some(1.0), min_exclusive: false, max_exclusive: false };

const fn choice(options: &'static [&'static str]) -> Kind {
    Kind::Choice { options }
}
