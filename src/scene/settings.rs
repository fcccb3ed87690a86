//! What a scene asks of the renderers: the surface-rendering method, the interpolation,
//! the back-face rule, the renderer and the ray tracer's settings. Each setting is one
//! type, read from scene files (serde), from the command line (clap) and by the renderers,
//! with its default and its range written once, here.

use crate::range::{int_within, within, SettingError};
use serde::Deserialize;
use std::ops::RangeInclusive;

/// A surface-rendering method (`shading = ...`, `--shading`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Shading {
    /// Constant intensity per polygon, evaluated at its centroid with its face normal.
    Flat,
    /// Intensities computed at the vertices and interpolated.
    Gouraud,
    /// Normals interpolated, the full model per pixel.
    #[default]
    Phong,
    /// Bishop & Weimer's second-order Taylor expansion of Phong shading.
    FastPhong,
}

impl Shading {
    /// All four methods, in the lecture's order.
    pub const ALL: [Shading; 4] =
        [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong];

    /// Whether the method interpolates values across a polygon (every method but flat
    /// shading: Gouraud its intensities, Phong and fast Phong their normals), so that
    /// [`Interpolation`] applies to it.
    pub fn interpolates(self) -> bool {
        self != Shading::Flat
    }

    /// The name used in scene files and on the command line (`fast-phong`): the
    /// kebab case that serde's and clap's derives spell (a test binds the three).
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
            Shading::FastPhong => "fast-phong",
        }
    }
}

/// How a polygon's vertex values are interpolated across it (`interpolation = ...`):
/// Gouraud's intensities, Phong's and fast Phong's normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Perspective-correct (linear in eye space).
    #[default]
    Perspective,
    /// Linear in screen space, the lecture's edge-then-scanline recurrences.
    Screen,
}

/// What happens to triangles facing away from the viewer (`back_faces = ...`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum BackFaces {
    /// Cull on closed meshes, two-sided lighting on open ones.
    #[default]
    Auto,
    /// Draw them with the normal flipped toward the viewer.
    TwoSided,
    /// Do not draw them.
    Cull,
}

/// Which renderer draws the scene (`renderer = ...`, `--renderer`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Renderer {
    /// The polygon rasterizer with the lecture's surface-rendering methods.
    #[default]
    Raster,
    /// The ray tracer (reflection and Snell refraction).
    Raytrace,
}

/// How the rasterizer renders, unless an object overrides it (`[render]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// The surface-rendering method.
    pub shading: Shading,
    /// Interpolation of Gouraud intensities: perspective-correct or screen-space.
    pub interpolation: Interpolation,
    /// What happens to back faces.
    pub back_faces: BackFaces,
    /// Fast Phong falls back to exact Phong on a triangle whose vertex normals differ by
    /// more than this angle (degrees, in [`RenderSettings::MAX_ANGLES`]).
    pub fast_phong_max_angle: f32,
    /// The rasterizer or the ray tracer.
    pub renderer: Renderer,
    /// The width and height in texels of each face of a mirror's environment map in the
    /// rasterizer (`shade::environment`), in [`RenderSettings::ENV_MAP_SIZES`]; 0: no
    /// maps (mirrors show their local model only).
    pub env_map_size: u32,
}

impl RenderSettings {
    /// The range of `fast_phong_max_angle`, degrees.
    pub const MAX_ANGLES: RangeInclusive<f32> = 0.0..=180.0;
    /// The range of `env_map_size`, texels.
    pub const ENV_MAP_SIZES: RangeInclusive<u32> = 0..=4096;
    /// `env_map_size` by default: six 256² faces (1.5 MiB of intensities) a mirror.
    pub const DEFAULT_ENV_MAP_SIZE: u32 = 256;
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            shading: Shading::default(),
            interpolation: Interpolation::default(),
            back_faces: BackFaces::default(),
            fast_phong_max_angle: 30.0,
            renderer: Renderer::default(),
            env_map_size: RenderSettings::DEFAULT_ENV_MAP_SIZE,
        }
    }
}

/// The ray tracer's settings (`[trace]`, and `--samples`, `--max-depth`, `--schlick`).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TraceSettings {
    /// Recursion depth limit: reflections and refractions along a path (0: the local
    /// model with shadows only), in [`TraceSettings::MAX_DEPTHS`].
    pub max_depth: u32,
    /// `n` for `n × n` stratified samples per pixel, in [`TraceSettings::SAMPLES`].
    pub samples: u32,
    /// Directions averaged at the first frosted surface along a path, in
    /// [`TraceSettings::FROSTED_SAMPLES`].
    pub frosted_samples: u32,
    /// Schlick's approximation instead of the exact Fresnel reflectance.
    pub schlick: bool,
    /// Spheres and cylinders intersected in closed form ([`super::Analytic`]) rather
    /// than as their tessellation (which the rasterizer draws either way).
    pub analytic: bool,
    /// Adaptive depth control: a reflected or transmitted ray whose weight along its path
    /// (the product of the `k_r w(θ)`, `k_t t_f` factors it is scaled by) falls below
    /// this is not traced, as POV-Ray's `adc_bailout`; in [`TraceSettings::ADC_BAILOUT`],
    /// 0 traces every ray to `max_depth`.
    pub adc_bailout: f32,
}

impl TraceSettings {
    /// The range of `max_depth`.
    pub const MAX_DEPTHS: RangeInclusive<u32> = 0..=64;
    /// The range of `samples` (`n` of `n × n`).
    pub const SAMPLES: RangeInclusive<u32> = 1..=16;
    /// The range of `frosted_samples`.
    pub const FROSTED_SAMPLES: RangeInclusive<u32> = 1..=1024;
    /// The range of `adc_bailout`.
    pub const ADC_BAILOUT: RangeInclusive<f32> = 0.0..=1.0;

    /// Checks every value against its range; the error names the key.
    pub fn check(&self) -> Result<(), SettingError> {
        let keys = [
            ("max_depth", self.max_depth, Self::MAX_DEPTHS),
            ("samples", self.samples, Self::SAMPLES),
            ("frosted_samples", self.frosted_samples, Self::FROSTED_SAMPLES),
        ];
        for (key, value, range) in keys {
            int_within(key, value, range)?;
        }
        let bailout = Self::ADC_BAILOUT;
        within("adc_bailout", self.adc_bailout, "[0, 1]", |v| bailout.contains(&v))?;
        Ok(())
    }
}

impl TraceSettings {
    /// What a scene file's absent `[trace]` keys take.
    pub const DEFAULT: TraceSettings = TraceSettings {
        max_depth: 8,
        samples: 1,
        frosted_samples: 16,
        schlick: false,
        analytic: true,
        adc_bailout: 1.0 / 255.0,
    };
}

impl Default for TraceSettings {
    fn default() -> Self {
        TraceSettings::DEFAULT
    }
}
