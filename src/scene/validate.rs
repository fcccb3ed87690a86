//! [`Scene::validate`]: what every renderer needs of a scene, checked once before a frame.
//! A scene loaded from a file already passed these checks with its lines named; a scene
//! built or edited in code gets them here, with the same ranges (each written once, on
//! its type: [`Material::check`], [`TraceSettings::check`], [`ShadowSettings::check`]).
//!
//! [`Material::check`]: crate::lighting::Material::check
//! [`TraceSettings::check`]: super::TraceSettings::check
//! [`ShadowSettings::check`]: crate::lighting::ShadowSettings::check

use super::{check_size, Scene};
use crate::range::{int_within, within, SettingError};
use crate::spectral::SpectralError;

/// Why a scene cannot be rendered.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InvalidScene {
    /// The image size is out of range.
    #[error("image: {0}")]
    Image(String),
    /// A setting of a section (`trace`, `render`) is out of range.
    #[error("{section}.{error}")]
    Setting {
        /// The section, e.g. `trace`.
        section: &'static str,
        /// The key and what is wrong.
        error: SettingError,
    },
    /// A material's value is out of range.
    #[error("material '{material}': {error}")]
    Material {
        /// The material's name.
        material: String,
        /// The key and what is wrong.
        error: SettingError,
    },
    /// A light's shadow setting is out of range.
    #[error("lights[{light}].{error}")]
    Light {
        /// The light's index.
        light: usize,
        /// The key and what is wrong.
        error: SettingError,
    },
    /// An object refers to something that does not exist.
    #[error("object '{object}': {message}")]
    Object {
        /// The object's name.
        object: String,
        /// What is wrong.
        message: String,
    },
    /// The lights' shadow maps together exceed [`super::budget::MAX_SHADOW_TEXELS`].
    #[error("lights: {0}")]
    Shadows(String),
    /// The display stage's settings are invalid or its output too large.
    #[error(transparent)]
    Display(#[from] crate::display::DisplayError),
    /// The spectra of a spectral scene do not match its lights or materials.
    #[error(transparent)]
    Spectral(#[from] SpectralError),
}

impl Scene {
    /// Checks the image size, the `[render]` and `[trace]` settings, every light's shadow
    /// settings and all their maps' texels together, the display stage's output size,
    /// every material's values, every object's references and the spectra.
    pub fn validate(&self) -> Result<(), InvalidScene> {
        check_size(self.image.width, self.image.height).map_err(InvalidScene::Image)?;
        let setting = |section| move |error| InvalidScene::Setting { section, error };
        self.trace.check().map_err(setting("trace"))?;
        let angle = self.render.fast_phong_max_angle;
        let angles = super::RenderSettings::MAX_ANGLES;
        within("fast_phong_max_angle", angle, "[0, 180] degrees", |v| angles.contains(&v))
            .map_err(setting("render"))?;
        let size = self.render.env_map_size;
        int_within("env_map_size", size, super::RenderSettings::ENV_MAP_SIZES)
            .map_err(setting("render"))?;
        let mirrors = super::budget::mirrors(&self.objects, &self.materials);
        super::budget::check_env_budget(&self.render, mirrors).map_err(|m| {
            InvalidScene::Setting { section: "render", error: SettingError::new("env_map_size", m) }
        })?;
        for (light, l) in self.illumination.lights.iter().enumerate() {
            l.shadow.check().map_err(|error| InvalidScene::Light { light, error })?;
        }
        super::budget::check_shadow_budget(&self.illumination.lights)
            .map_err(InvalidScene::Shadows)?;
        self.display.output_size(self.image.width, self.image.height)?;
        for m in &self.materials {
            let material = m.name.clone();
            m.check().map_err(|error| InvalidScene::Material { material, error })?;
        }
        self.objects.iter().try_for_each(|o| self.check_object(o))?;
        (0..self.materials.len()).try_for_each(|m| self.surface(m).map(drop))?;
        Ok(())
    }

    /// The object's material exists and its triangles index its vertices.
    fn check_object(&self, o: &super::Object) -> Result<(), InvalidScene> {
        let error = |message: String| InvalidScene::Object { object: o.name.clone(), message };
        let n = self.materials.len();
        if o.material >= n {
            return Err(error(format!(
                "material index {} out of range ({n} materials)",
                o.material
            )));
        }
        let mesh = &o.mesh;
        let vertices = mesh.positions.len();
        if mesh.normals.len() != vertices {
            let normals = mesh.normals.len();
            return Err(error(format!("{normals} normals for {vertices} vertices")));
        }
        match mesh.triangles.iter().flatten().find(|&&i| i as usize >= vertices) {
            Some(i) => {
                Err(error(format!("triangle vertex {i} out of range ({vertices} vertices)")))
            }
            None => Ok(()),
        }
    }
}
