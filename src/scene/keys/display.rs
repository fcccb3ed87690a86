//! `[display]`: the transfer curve and the method that maps intensities to the device's
//! levels. `applies` names the transfer or method a key belongs to (the names differ, so
//! one list serves both).

use super::{choice, int, Key, Kind, Value, POSITIVE};

const fn display(name: &'static str, kind: Kind, default: Value, doc: &'static str) -> Key {
    Key::new("display", name, kind, default, doc)
}

// `display::spec` and its modules check these ranges with literals (no constants).

/// `[display]`.
pub(super) const DISPLAY: &[Key] = &[
    display(
        "transfer",
        choice(&["linear", "gamma", "srgb", "levels"]),
        Value::Text("linear"),
        "the transfer curve: clamp and scale; I^(1/γ); the sRGB curve; ratio-spaced levels",
    ),
    display("gamma", POSITIVE, Value::Required, "the gamma of gamma correction I^(1/γ)")
        .symbol("γ")
        .applies(&["gamma"]),
    display("levels", int(1..=255), Value::Required, "n: the n + 1 levels I_k = I_0^((n−k)/n)")
        .symbol("n")
        .applies(&["levels"]),
    display(
        "i0",
        Kind::Colour { min: Some(0.0), max: Some(1.0), min_exclusive: true, max_exclusive: true },
        Value::Required,
        "the display's black level (monitors: 0.005–0.025), per channel if three",
    )
    .symbol("I_0")
    .applies(&["levels"]),
    display(
        "method",
        choice(&["none", "halftone", "ordered", "floyd-steinberg", "jarvis", "stucki"]),
        Value::Text("none"),
        "nearest level; n × n halftone cells; Bayer ordered dither; error diffusion",
    ),
    display("pattern", int(1..=16), Value::Number(3.0), "halftone cell size n × n")
        .symbol("n")
        .applies(&["halftone"]),
    // 1..=64 and a power of two: the bounds are the range, the doc says the rest.
    display("bayer", int(1..=64), Value::Number(4.0), "Bayer matrix size, a power of two")
        .applies(&["ordered"]),
    display(
        "serpentine",
        Kind::Bool,
        Value::Bool(false),
        "error diffusion: scan alternate rows right to left",
    )
    .applies(&["floyd-steinberg", "jarvis", "stucki"]),
    display(
        "output_levels",
        int(2..=256),
        Value::Depends,
        "m levels per pixel per channel: 256 for method none, else 2",
    )
    .symbol("m")
    .applies(&["linear", "gamma", "srgb"]),
    display(
        "grey",
        Kind::Bool,
        Value::Bool(false),
        "reduce to luminance Y = 0.2126 R + 0.7152 G + 0.0722 B first",
    ),
];
