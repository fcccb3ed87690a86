//! `[spectral]` and the `spectrum` keys: scenes in the lecture's third colour form, and
//! [`Scene::surface`], the one place a renderer asks for a material's prepared model.
//!
//! A scene is spectral when it has a `[spectral]` table. Then every light has a spectrum
//! `I_lλ` (its `spectrum`, D65 if none) and so has the ambient (`[spectral] ambient`, D65
//! if none). Each is normalised to luminance `Y = scale` (see [`crate::spectral`]) and
//! multiplied by its `intensity`, which is therefore a luminance: one number (or three
//! equal ones), since an RGB colour names no single spectrum.
//!
//! - A material with `spectrum` and/or `specular_spectrum` (`S_dλ`, `S_sλ`, equal-energy
//!   if absent) is shaded by [`spectral::surface`]: its products are summed over
//!   wavelength.
//! - A material without spectra keeps its RGB products `k_d I_l`, with each light's RGB
//!   intensity set to `RGB(I_lλ)`, the colour a perfect white reflector shows under it (and
//!   `I_a` to `RGB(I_aλ)`). An RGB material with `k_d = 1` is then exactly the
//!   equal-energy reflector, so RGB and spectral materials mix consistently.
//! - A spectral material's RGB coefficients ([`Material::k_d`] ...) are stand-ins: `k`
//!   times the reflectance's colour under D65 at `Y = 1`, clipped at 0. They are what
//!   `illum = 0` (unlit) shows and what a renderer that ignores spectra would use.

use super::check::{show_triple, Checked, Ctx};
use super::error::KeyPath;
use super::file::{MaterialFile, SceneFile, Triple};
use super::materials::{is_spectral, scalar_ks};
use super::Scene;
use crate::lighting::{Illumination, Material, Rgb, Surface};
use crate::spectral::{self, Sampling, SpectralLights, SpectralMaterial, Spectrum, SpectrumSpec};

/// A spectral scene's spectra: the lights' and the spectral materials'.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralScene {
    /// The wavelength grid, `I_aλ` and each light's `I_lλ` (parallel to
    /// [`Illumination::lights`]).
    pub lights: SpectralLights,
    /// Per material, parallel to [`Scene::materials`]: its spectra, or `None` for a
    /// material in an RGB form (including those an object's MTL file brings).
    pub materials: Vec<Option<SpectralMaterial>>,
}

impl Scene {
    /// The illumination model prepared for material `material` (an index into
    /// [`Scene::materials`]; out of range panics, as indexing does): the spectral products
    /// for a material with spectra, else [`Illumination::surface`].
    ///
    /// Fails if the scene was edited after loading so that its light spectra no longer
    /// match its lights ([`Scene::validate`] asks every material before a frame).
    pub fn surface(&self, material: usize) -> Result<Surface<'_>, spectral::SpectralError> {
        let m = &self.materials[material];
        let spectral =
            self.spectral.as_ref().and_then(|s| Some((s.materials.get(material)?.as_ref()?, s)));
        match spectral {
            Some((sm, s)) => spectral::surface(&self.illumination, m, sm, &s.lights),
            None => Ok(self.illumination.surface(m)),
        }
    }
}

/// The spectra of a scene with `[spectral]`, setting the RGB intensities of
/// `illumination` and the stand-ins of `materials` (the file's own materials first, as
/// `materials::materials` orders them); `None` for an RGB scene.
pub(crate) fn spectral(
    ctx: &Ctx,
    file: &SceneFile,
    illumination: &mut Illumination,
    materials: &mut [Material],
) -> Checked<Option<SpectralScene>> {
    let root = KeyPath::default();
    let Some(spectral) = &file.spectral else {
        reject_spectra(ctx, file)?;
        return Ok(None);
    };
    let key = root.key("spectral").key("samples");
    let samples = spectral.samples.unwrap_or(Sampling::DEFAULT_SAMPLES as u32);
    ctx.int_within(&key, samples, 2..=Sampling::MAX_SAMPLES as u32)?;
    let sampling = Sampling::new(samples as usize).map_err(|e| ctx.error(&key, e.to_string()))?;
    let lights = light_spectra(ctx, file, &sampling)?;
    let white = Spectrum::from_values(vec![1.0; sampling.len()]);
    illumination.i_a = lights.rgb(&white, &lights.ambient);
    for (light, i_l) in illumination.lights.iter_mut().zip(&lights.lights) {
        light.intensity = lights.rgb(&white, i_l);
    }
    let d65 = Spectrum::light(&SpectrumSpec::D65, &sampling)
        .map_err(|e| ctx.error(&root.key("spectral"), e.to_string()))?;
    let mut spectral_materials = Vec::with_capacity(materials.len());
    for ((name, f), m) in file.materials.iter().zip(materials.iter_mut()) {
        let path = root.key("materials").key(name);
        let sm = is_spectral(f).then(|| material(ctx, &path, f, m, &lights, &d65));
        spectral_materials.push(sm.transpose()?);
    }
    Ok(Some(SpectralScene { lights, materials: spectral_materials }))
}

/// A material's spectra `S_dλ`, `S_sλ` (equal-energy by default), setting `m`'s RGB
/// stand-ins: `k` times the reflectance's colour under `d65` (D65 at `Y = 1`), clipped at 0.
fn material(
    ctx: &Ctx,
    path: &KeyPath,
    f: &MaterialFile,
    m: &mut Material,
    lights: &SpectralLights,
    d65: &Spectrum,
) -> Checked<SpectralMaterial> {
    let (k_a, k_d, k_s) = scalar_ks(ctx, path, f)?;
    let reflectance = |key: &str, spec: &Option<SpectrumSpec>| {
        let spec = spec.as_ref().unwrap_or(&SpectrumSpec::EqualEnergy);
        Spectrum::reflectance(spec, &lights.sampling)
            .map_err(|e| ctx.error(&path.key(key), e.to_string()))
    };
    let s_d = reflectance("spectrum", &f.spectrum)?;
    let s_s = reflectance("specular_spectrum", &f.specular_spectrum)?;
    let stand_in = |k: f32, s: &Spectrum| (lights.rgb(s, d65) * k).max(Rgb::ZERO);
    (m.k_a, m.k_d, m.k_s) = (stand_in(k_a, &s_d), stand_in(k_d, &s_d), stand_in(k_s, &s_s));
    let (k_a, k_d, k_s) = (k_a as f64, k_d as f64, k_s as f64);
    Ok(SpectralMaterial { k_a, k_d, k_s, s_d, s_s })
}

/// `I_aλ` and each `I_lλi`: the spectrum (D65 by default) at luminance `Y = scale`, times
/// the grey `intensity`.
fn light_spectra(ctx: &Ctx, file: &SceneFile, sampling: &Sampling) -> Checked<SpectralLights> {
    let root = KeyPath::default();
    let light = |path: &KeyPath, spec: &Option<SpectrumSpec>, i: f64| {
        let spec = spec.as_ref().unwrap_or(&SpectrumSpec::D65);
        let unit = Spectrum::light(spec, sampling).map_err(|e| ctx.error(path, e.to_string()))?;
        Ok(Spectrum::from_values(unit.values().iter().map(|v| v * i).collect()))
    };
    let why = "give the colour as `[spectral] ambient`";
    let i_a = grey(ctx, &root.key("ambient").key("intensity"), file.ambient.intensity, 0.0, why)?;
    let ambient_spec = file.spectral.as_ref().and_then(|s| s.ambient.clone());
    let ambient = light(&root.key("spectral").key("ambient"), &ambient_spec, i_a)?;
    let mut lights = Vec::with_capacity(file.lights.len());
    for (i, f) in file.lights.iter().enumerate() {
        let path = root.key("lights").index(i);
        if f.kind == super::file::LightKind::Area {
            let why = "area lights are not available in spectral scenes (yet)";
            return Err(ctx.error(&path.key("type"), why));
        }
        let why = "give the colour as `spectrum`";
        let i_l = grey(ctx, &path.key("intensity"), f.intensity, 1.0, why)?;
        lights.push(light(&path.key("spectrum"), &f.spectrum, i_l)?);
    }
    Ok(SpectralLights { sampling: sampling.clone(), ambient, lights })
}

/// An intensity in a spectral scene: a luminance, one number or three equal ones.
fn grey(ctx: &Ctx, path: &KeyPath, t: Option<Triple>, default: f32, why: &str) -> Checked<f64> {
    let Some(t) = t else { return Ok(default as f64) };
    let [r, g, b] = ctx.rgb(path, t)?.to_array();
    if r != g || g != b {
        let message = format!(
            "in a spectral scene an intensity scales its spectrum's luminance, so it is one \
             number, got {}; {why}",
            show_triple(t)
        );
        return Err(ctx.error(path, message));
    }
    Ok(r as f64)
}

/// Without `[spectral]` there is no wavelength grid: a spectrum is an error, not ignored.
fn reject_spectra(ctx: &Ctx, file: &SceneFile) -> Checked<()> {
    let root = KeyPath::default();
    let lights = file.lights.iter().enumerate().filter(|(_, f)| f.spectrum.is_some());
    let mut given = lights.map(|(i, _)| root.key("lights").index(i).key("spectrum"));
    let mut materials = file.materials.iter().flat_map(|(name, f)| {
        let path = root.key("materials").key(name);
        let keys = [
            ("spectrum", f.spectrum.is_some()),
            ("specular_spectrum", f.specular_spectrum.is_some()),
        ];
        keys.into_iter().filter(|(_, g)| *g).map(move |(k, _)| path.key(k))
    });
    match given.next().or_else(|| materials.next()) {
        Some(path) => {
            let message = "a spectrum needs the scene's `[spectral]` table (its wavelength \
                           samples); add `[spectral]`";
            Err(ctx.error(&path, message))
        }
        None => Ok(()),
    }
}
