//! `[[objects]]`: a mesh file or a procedural primitive, its material, its transform and
//! its overrides; and each primitive's parameters.

use super::settings::{OBJECT_BACK_FACES, OBJECT_SHADINGS};
use super::{choice, int, Key, Kind, Value, POSITIVE, VEC3};
use crate::mesh::primitives::{MAX_ICO_SUBDIVISIONS, MAX_SEGMENTS};
use crate::mesh::teapot;
use crate::scene::objects::MAX_PRIMITIVE_TRIANGLES;

const fn object(name: &'static str, kind: Kind, default: Value, doc: &'static str) -> Key {
    Key::new("objects", name, kind, default, doc)
}

/// The most plane subdivisions: the plane's `2 s²` triangles are the primitive limit's
/// only factor, so its bound is that of the key itself (3162, below `MAX_SEGMENTS`).
const MAX_PLANE_SUBDIVISIONS: u32 = (MAX_PRIMITIVE_TRIANGLES / 2).isqrt() as u32;

/// `[[objects]]`.
pub(super) const OBJECTS: &[Key] = &[
    object("name", Kind::Text, Value::Depends, "a name for messages; the file stem or primitive"),
    object("mesh", Kind::Text, Value::Absent, "an OBJ file, relative to the scene file"),
    object(
        "primitive",
        choice(&["sphere", "icosphere", "cube", "plane", "cylinder", "torus", "teapot"]),
        Value::Absent,
        "a procedural shape (give it or mesh)",
    ),
    object(
        "material",
        Kind::Text,
        Value::Depends,
        "the object's material: a defined name; else `default` or a built-in grey",
    ),
    object("translate", VEC3, Value::Vector(&[0.0, 0.0, 0.0]), "translation").unit("world"),
    object("rotate", VEC3, Value::Vector(&[0.0, 0.0, 0.0]), "rotation about X, then Y, then Z")
        .unit("degrees"),
    // Each factor non-zero (a negative one mirrors): not a bound, so none is given.
    object(
        "scale",
        VEC3,
        Value::Vector(&[1.0, 1.0, 1.0]),
        "scale factors, each non-zero; one number scales all three",
    ),
    object(
        "normals",
        choice(&["auto", "average", "area"]),
        Value::Text("auto"),
        "vertex normals: the file's own, else averaged; always averaged; area-weighted",
    ),
    object(
        "weld",
        Kind::Bool,
        Value::Bool(false),
        "average normals across vertices at the same position",
    ),
    object("shading", choice(OBJECT_SHADINGS), Value::Depends, "this object's rendering method"),
    object("back_faces", choice(OBJECT_BACK_FACES), Value::Depends, "this object's back-face rule"),
    object("cast_shadows", Kind::Bool, Value::Bool(true), "whether the object casts shadows"),
    object("receive_shadows", Kind::Bool, Value::Bool(true), "whether shadows fall on it"),
    // The primitives' parameters (`objects::reject_parameters` says which takes which).
    object("segments", int(3..=MAX_SEGMENTS), Value::Number(64.0), "divisions around the axis")
        .applies(&["sphere", "cylinder", "torus"]),
    object("rings", int(2..=MAX_SEGMENTS), Value::Number(32.0), "divisions pole to pole")
        .applies(&["sphere"]),
    object(
        "subdivisions",
        int(0..=MAX_ICO_SUBDIVISIONS),
        Value::Number(3.0),
        "icosahedron subdivisions: 20 · 4^subdivisions triangles",
    )
    .applies(&["icosphere"]),
    object("subdivisions", int(1..=MAX_PLANE_SUBDIVISIONS), Value::Number(1.0), "quads per side")
        .applies(&["plane"]),
    object("capped", Kind::Bool, Value::Bool(true), "whether the ends are closed")
        .applies(&["cylinder"]),
    object("major", POSITIVE, Value::Number(1.0), "the tube centre's radius").applies(&["torus"]),
    object("minor", POSITIVE, Value::Number(0.25), "the tube's radius").applies(&["torus"]),
    object("sides", int(3..=MAX_SEGMENTS), Value::Number(32.0), "divisions around the tube")
        .applies(&["torus"]),
    object(
        "level",
        int(1..=teapot::MAX_LEVEL),
        Value::Number(8.0),
        "each of the 32 patches cut into level × level quads",
    )
    .applies(&["teapot"]),
];
