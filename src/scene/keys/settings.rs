//! The sections of plain settings: `[image]`, `[camera]`, `[render]`, `[ambient]`,
//! `[trace]` and `[spectral]`.

use super::{choice, int, real, Key, Kind, Value, ANY, COLOUR, VEC3};
use crate::scene::{Camera, ImageSettings, RenderSettings, TraceSettings, MAX_DIMENSION};
use crate::spectral::Sampling;

// The defaults are the code's own, read from the settings' `DEFAULT`s.
const IMG: ImageSettings = ImageSettings::DEFAULT;
const CAM: Camera = Camera::DEFAULT;
const TRACING: TraceSettings = TraceSettings::DEFAULT;

/// `[image]`.
pub(super) const IMAGE: &[Key] = &[
    Key::new(
        "image",
        "width",
        int(1..=MAX_DIMENSION),
        Value::Number(IMG.width as f32),
        "image width",
    )
    .unit("pixels"),
    Key::new(
        "image",
        "height",
        int(1..=MAX_DIMENSION),
        Value::Number(IMG.height as f32),
        "image height",
    )
    .unit("pixels"),
    Key::new(
        "image",
        "background",
        COLOUR,
        Value::Vector(&[IMG.background.x, IMG.background.y, IMG.background.z]),
        "what pixels no surface covers show",
    )
    .unit("intensity"),
];

/// `[camera]`: gluLookAt's eye, target and up, gluPerspective's field of view and
/// clipping distances.
pub(super) const CAMERA: &[Key] = &[
    Key::new(
        "camera",
        "eye",
        VEC3,
        Value::Vector(&[CAM.eye.x, CAM.eye.y, CAM.eye.z]),
        "gluLookAt's eye: the viewer position V points to",
    )
    .unit("world"),
    Key::new(
        "camera",
        "target",
        VEC3,
        Value::Vector(&[CAM.target.x, CAM.target.y, CAM.target.z]),
        "the point looked at; must differ from eye",
    )
    .unit("world"),
    Key::new(
        "camera",
        "up",
        VEC3,
        Value::Vector(&[CAM.up.x, CAM.up.y, CAM.up.z]),
        "which way is up; non-zero, not parallel to target − eye",
    )
    .unit("direction"),
    Key::new(
        "camera",
        "fov_y",
        real(Some((0.0, true)), Some((180.0, true))),
        Value::Number(CAM.fov_y),
        "vertical field of view",
    )
    .unit("degrees"),
    Key::new(
        "camera",
        "near",
        real(Some((0.0, true)), None),
        Value::Number(CAM.near),
        "near clipping distance",
    )
    .unit("world"),
    // `far > near` depends on another key, so no bound of its own.
    Key::new(
        "camera",
        "far",
        ANY,
        Value::Number(CAM.far),
        "far clipping distance; greater than near",
    )
    .unit("world"),
];

const SHADINGS: &[&str] = &["flat", "gouraud", "phong", "fast-phong"];
const BACK_FACES: &[&str] = &["auto", "two-sided", "cull"];

/// `[render]`.
pub(super) const RENDER: &[Key] = &[
    Key::new(
        "render",
        "shading",
        choice(SHADINGS),
        Value::Text("phong"),
        "the polygon-rendering method: constant intensity, Gouraud, Phong, fast Phong",
    ),
    Key::new(
        "render",
        "specular",
        choice(&["blinn", "phong"]),
        Value::Text("blinn"),
        "the specular term: k_s I_l (N·H)^n_s, or k_s I_l (V·R)^n_s",
    ),
    Key::new(
        "render",
        "interpolation",
        choice(&["perspective", "screen"]),
        Value::Text("perspective"),
        "Gouraud's intensities, Phong's and fast Phong's normals: perspective-correct, or the lecture's screen-space recurrences",
    )
    // Flat shading interpolates nothing: the explorer sets it aside (and out of the
    // document) while the shading is flat, as a scene file accepts it only then.
    .applies(&["gouraud", "phong", "fast-phong"]),
    Key::new(
        "render",
        "back_faces",
        choice(BACK_FACES),
        Value::Text("auto"),
        "auto: cull on closed meshes, two-sided lighting on open ones",
    ),
    Key::new(
        "render",
        "fast_phong_max_angle",
        Kind::Number {
            min: Some(*RenderSettings::MAX_ANGLES.start() as f64),
            max: Some(*RenderSettings::MAX_ANGLES.end() as f64),
            min_exclusive: false,
            max_exclusive: false,
            integer: false,
        },
        Value::Number(30.0),
        "fast Phong falls back to Phong where vertex normals differ by more than this",
    )
    .unit("degrees"),
    Key::new(
        "render",
        "renderer",
        choice(&["raster", "raytrace"]),
        Value::Text("raster"),
        "the polygon rasterizer, or the ray tracer ([trace])",
    ),
    Key::new(
        "render",
        "env_map_size",
        int(RenderSettings::ENV_MAP_SIZES),
        Value::Number(RenderSettings::DEFAULT_ENV_MAP_SIZE as f32),
        "the rasterizer's mirrors (kr > 0): each face of the cube map of what a mirror reflects, rendered at its centre; 0: none",
    )
    .unit("texels"),
];

/// The per-object overrides of `[render]` share its options.
pub(super) const OBJECT_SHADINGS: &[&str] = SHADINGS;
/// The per-object back-face rules.
pub(super) const OBJECT_BACK_FACES: &[&str] = BACK_FACES;

/// `[ambient]`.
pub(super) const AMBIENT: &[Key] = &[Key::new(
    "ambient",
    "intensity",
    COLOUR,
    Value::Number(0.0),
    "the ambient light level; each surface receives k_a I_a",
)
.symbol("I_a")
.unit("intensity")];

/// `[trace]`: the ray tracer's limits.
pub(super) const TRACE: &[Key] = &[
    Key::new(
        "trace",
        "max_depth",
        int(TraceSettings::MAX_DEPTHS),
        Value::Number(TRACING.max_depth as f32),
        "the recursion limit: reflections and refractions along one path",
    ),
    Key::new(
        "trace",
        "samples",
        int(TraceSettings::SAMPLES),
        Value::Number(TRACING.samples as f32),
        "n for n × n samples per pixel",
    ),
    Key::new(
        "trace",
        "frosted_samples",
        int(TraceSettings::FROSTED_SAMPLES),
        Value::Number(TRACING.frosted_samples as f32),
        "directions averaged at the first frosted surface along a path",
    ),
    Key::new(
        "trace",
        "adc_bailout",
        real(Some((0.0, false)), Some((1.0, false))),
        Value::Number(TRACING.adc_bailout),
        "adaptive depth control: a reflected or transmitted ray whose weight falls below this is not traced",
    ),
    Key::new(
        "trace",
        "schlick",
        Kind::Bool,
        Value::Bool(TRACING.schlick),
        "Schlick's approximation instead of the exact Fresnel reflectance",
    ),
    Key::new(
        "trace",
        "analytic",
        Kind::Bool,
        Value::Bool(TRACING.analytic),
        "spheres and cylinders intersected exactly, not as their tessellation",
    ),
];

/// `[spectral]`: its presence makes the scene spectral.
pub(super) const SPECTRAL: &[Key] = &[
    Key::new(
        "spectral",
        "samples",
        int(2..=Sampling::MAX_SAMPLES as u32),
        Value::Number(Sampling::DEFAULT_SAMPLES as f32),
        "the number of wavelengths from 380 to 780 nm; 81 is the CIE's 5 nm grid",
    ),
    Key::new(
        "spectral",
        "ambient",
        Kind::Table,
        Value::Text("D65"),
        "the ambient light's spectrum, at the luminance [ambient] intensity",
    )
    .symbol("I_aλ"),
];
