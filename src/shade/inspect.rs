//! The pixel inspector: at the surface point a pixel shows, every term of the lecture's
//! equation with its numbers,
//!
//! `I = k_a I_a + Σ_i v_i f(d_i) cos^p γ_i I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]`
//!
//! (`(V·R_i)^n_s` for Phong's own form; `v_i` the shadow-map visibility; `k_s` weighted by
//! `w(θ_i)/w(0)` with `specular_fresnel`, shown with `cos θ_i`, `w(θ_i)` and `w(0)`), evaluated by the
//! renderers' own code: the point and its interpolated normal are found by casting the
//! pixel centre's primary ray ([`crate::trace::camera::PrimaryRays`]) into the scene, the
//! light law is [`Light::arrival`](crate::lighting::Light::arrival), each light's term
//! [`Surface::direct`] and the sum [`Surface::sum`], with the same power tables
//! ([`TabledSurface`]) and shadow maps as the frame. So for Phong shading the sum is the
//! pixel's value (to float rounding: the rasterizer interpolates `N/w` and `P/w` in
//! screen space, the ray its barycentric coordinates; with `interpolation = "screen"` the
//! normal is weighted as the rasterizer's plane of `N` weighs it). For flat and Gouraud shading the
//! pixel's value is the method's interpolation of the model evaluated elsewhere (the
//! polygon's centroid, its vertices); the probe still gives the model at the point, which
//! is what those methods approximate. A mirror's `W_R E(R)` ([`super::environment`]) is
//! read from environment maps the inspector renders as the frame does.

use super::environment::{EnvMaps, Mirror};
use super::render::{environment_maps, PixelPath};
use crate::lighting::fresnel::HighlightFresnel;
use crate::lighting::{specular, Light, Rgb, Source, Surface, TabledSurface};
use crate::scene::{Interpolation, InvalidScene, Scene, Shading};
use crate::shadow::ShadowMaps;
use crate::trace::camera::PrimaryRays;
use crate::trace::world::{Interface, World};
use glam::Vec3;

/// The model's terms at the surface point under one pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Index into [`Scene::objects`].
    pub object: usize,
    /// The object's surface-rendering method.
    pub method: Shading,
    /// The surface point `P` (world space).
    pub p: Vec3,
    /// `N`, the unit shading normal (the vertex normals interpolated), toward the viewer.
    pub n: Vec3,
    /// `V`, the unit vector from `P` toward the eye.
    pub v: Vec3,
    /// `k_a` of the object's material.
    pub k_a: Rgb,
    /// `I_a`.
    pub i_a: Rgb,
    /// `k_a I_a` plus the material's emission: what the point shows unlit.
    pub ambient: Rgb,
    /// One entry per light of the scene, in order.
    pub lights: Vec<LightProbe>,
    /// `W_R E(R)`, a mirror's reflection from its environment map
    /// ([`super::environment`]); zero on other objects.
    pub mirror: Rgb,
    /// `I`, the sum: [`Surface::sum`] at the point, plus `mirror`.
    pub sum: Rgb,
}

/// One light's factors at the point.
#[derive(Clone, Debug, PartialEq)]
pub struct LightProbe {
    /// `L`, the unit vector toward the light.
    pub l: Vec3,
    /// `R = 2(N·L)N − L`, the mirror direction of `L`.
    pub r: Vec3,
    /// `H = (L + V)/|L + V|`, the halfway vector.
    pub h: Vec3,
    /// `d`, the distance to the light (∞ for a directional light).
    pub d: f32,
    /// `f(d)` (1 for a directional light).
    pub f_d: f32,
    /// Warn's factor, for a spot.
    pub spot: Option<SpotProbe>,
    /// Whether the light arrives at all (not cut by a cone or flaps, not behind a spot,
    /// not at the light).
    pub reaches: bool,
    /// The fraction of the light the shadow map lets through (1 without a map).
    pub visibility: f32,
    /// `N·L`.
    pub n_dot_l: f32,
    /// `cos φ`: `N·H` (halfway form) or `V·R` (Phong's form).
    pub cos_phi: f32,
    /// `cos^n_s φ` as the frame reads it (by table).
    pub specular_power: f32,
    /// `k_d I_l`.
    pub kd_il: Rgb,
    /// `k_s I_l`.
    pub ks_il: Rgb,
    /// The Fresnel weight on `k_s`, if the material has `specular_fresnel`.
    pub fresnel: Option<FresnelProbe>,
    /// `v f(d) cos^p γ k_d I_l (N·L)` (zero where the light does not light the point).
    pub diffuse: Rgb,
    /// `v f(d) cos^p γ k_s (w(θ)/w(0)) I_l cos^n_s φ` (zero where the light does not light the point).
    pub specular: Rgb,
    /// The light's term of the sum, [`Surface::direct`]: `diffuse + specular`.
    pub term: Rgb,
}

/// The highlight's Fresnel weight at the point ([`HighlightFresnel`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FresnelProbe {
    /// `cos θ`: `L·H` (halfway form) or `N·L` (Phong's form).
    pub cos_theta: f32,
    /// `w(θ)` per channel.
    pub w_theta: Rgb,
    /// `w(0)` per channel.
    pub w_0: Rgb,
    /// `w(θ)/w(0)` per channel: the factor on `k_s`.
    pub weight: Rgb,
}

impl FresnelProbe {
    /// The weight `w` at `cos_theta`, by the model's own law.
    fn new(w: &HighlightFresnel, cos_theta: f32) -> Self {
        FresnelProbe {
            cos_theta,
            w_theta: Rgb::from_array(w.reflectance(cos_theta)),
            w_0: Rgb::from_array(w.w_0),
            weight: w.scale(Rgb::ONE, cos_theta),
        }
    }
}

/// Warn's spot factor at the point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotProbe {
    /// `cos γ`, `γ` the angle between the spot axis and the direction light → point.
    pub cos_gamma: f32,
    /// `p`.
    pub exponent: f32,
    /// `cos^p γ` as the frame reads it (by table); 0 behind the light (`γ ≥ 90°`).
    pub factor: f32,
    /// Whether the point is within the cone (`γ ≤ δ`; true without a cone).
    pub in_cone: bool,
    /// Whether the point is within every flap (true without flaps).
    pub in_flaps: bool,
}

/// What the frame needs to probe its pixels: the scene's triangles in a BVH and the
/// primary rays. Build it once and probe many pixels.
pub struct Inspector<'s> {
    scene: &'s Scene,
    maps: &'s ShadowMaps,
    world: World,
    rays: PrimaryRays,
    /// The mirrors' environment maps, as the frame renders them.
    envs: EnvMaps,
}

impl<'s> Inspector<'s> {
    /// An inspector of `scene` rendered with the shadow maps `maps` (and the mirrors'
    /// environment maps, rendered here as the frame renders them).
    pub fn new(scene: &'s Scene, maps: &'s ShadowMaps) -> Result<Self, InvalidScene> {
        scene.validate()?;
        let (w, h) = (scene.image.width, scene.image.height);
        let rays = PrimaryRays::new(&scene.camera, w, h);
        let envs = environment_maps(scene, maps, PixelPath::Wide)?;
        // The frame draws every object as its triangles; the probe meets those.
        Ok(Inspector { scene, maps, world: World::tessellated(scene), rays, envs })
    }

    /// The terms at pixel `(col, row)`, or `None` where no surface covers its centre.
    pub fn probe(&self, col: u32, row: u32) -> Result<Option<Probe>, InvalidScene> {
        let (ray, t_min, t_max) = self.rays.ray(col as f32 + 0.5, row as f32 + 0.5);
        let Some(hit) = self.world.nearest(&ray, t_min, t_max) else { return Ok(None) };
        let at = Interface::at(self.scene, &self.world, &ray, &hit);
        let scene = self.scene;
        let surface = scene.surface(at.material)?;
        let tabled = TabledSurface::new(&surface);
        let object = &scene.objects[at.object];
        let receives = object.receive_shadows && !tabled.is_constant();
        let visible = |i: usize, p: Vec3| match receives {
            true => self.maps.visibility(i, p, at.n_g),
            false => 1.0,
        };
        let method = object.method(scene.render.shading);
        let (p, n) = (at.p, self.shading_normal(&at, method));
        let v = (scene.camera.eye - p).normalize_or_zero();
        let lights = (0..surface.lights.len())
            .map(|k| light_probe(&tabled, k, (p, n, v), &visible))
            .collect();
        let material = &scene.materials[at.material];
        let schlick = scene.trace.schlick;
        let reflects = self.envs.get(at.object).map(|map| Mirror { map, material, schlick });
        let mirror = reflects.map_or(Rgb::ZERO, |m| m.term(n, v));
        Ok(Some(Probe {
            object: at.object,
            method,
            p,
            n,
            v,
            k_a: material.k_a,
            i_a: scene.illumination.i_a,
            ambient: tabled.unlit(),
            lights,
            mirror,
            sum: tabled.eval_with(p, n, v, visible) + mirror,
        }))
    }

    /// The normal the frame shades the hit with: the ray's barycentric interpolation,
    /// or for Phong and fast Phong with `interpolation = "screen"` the vertex normals
    /// weighted by the point's screen-space barycentric coordinates `β_k = b_k w_k / Σ b_j
    /// w_j` (`b` the ray's, `w` each vertex's clip `w`), as the rasterizer's plane of `N`.
    fn shading_normal(&self, at: &Interface, method: Shading) -> Vec3 {
        let phong = matches!(method, Shading::Phong | Shading::FastPhong);
        if !phong || self.scene.render.interpolation != Interpolation::Screen {
            return at.n;
        }
        let Some(triangle) = at.triangle else { return at.n };
        let mesh = &self.scene.objects[at.object].mesh;
        let corners = mesh.triangles[triangle];
        let image = &self.scene.image;
        let vp = self.scene.camera.view_projection(image.width as f32 / image.height as f32);
        let w = corners.map(|v| (vp * mesh.positions[v as usize].extend(1.0)).w);
        let bw: [f32; 3] = std::array::from_fn(|k| at.barycentric[k] * w[k]);
        let sum = bw[0] + bw[1] + bw[2];
        let n: Vec3 = (0..3).map(|k| bw[k] / sum * mesh.normals[corners[k] as usize]).sum();
        let n = n.normalize_or_zero();
        match n.dot(at.n_g) < 0.0 {
            true => -n,
            false => n,
        }
    }

    /// Where world point `q` projects on the image, in pixels (`None` behind the eye).
    pub fn project(&self, q: Vec3) -> Option<[f32; 2]> {
        let image = &self.scene.image;
        let (w, h) = (image.width as f32, image.height as f32);
        let clip = self.scene.camera.view_projection(w / h) * q.extend(1.0);
        (clip.w > 0.0).then(|| {
            let (x, y) = (clip.x / clip.w, clip.y / clip.w);
            [(x + 1.0) * 0.5 * w, (1.0 - y) * 0.5 * h]
        })
    }
}

/// Light `k`'s factors at `(p, n, v)`, each by the library's own law.
fn light_probe(
    tabled: &TabledSurface,
    k: usize,
    (p, n, v): (Vec3, Vec3, Vec3),
    visible: &impl Fn(usize, Vec3) -> f32,
) -> LightProbe {
    let surface = &tabled.surface;
    let light = &surface.lights[k];
    let arrival = light.arrival(p, |c| crate::lighting::Powers::spot(tabled, k, c));
    let n_dot_l = n.dot(arrival.l);
    let cos_phi = specular::cos_phi(surface.form, n, arrival.l, v);
    let specular_power = tabled.specular_power(cos_phi);
    let visibility = if arrival.reach && n_dot_l > 0.0 { visible(k, p) } else { 1.0 };
    let t = surface.terms[k];
    let lit = arrival.reach && n_dot_l > 0.0;
    let f = if lit { arrival.factor * visibility } else { 0.0 };
    let specular_on = surface.specular && surface.constant.is_none();
    let fresnel = (surface.fresnel.as_ref())
        .map(|w| FresnelProbe::new(w, specular::cos_theta(surface.form, n, arrival.l, v)));
    let ks = t.ks_il * fresnel.map_or(Rgb::ONE, |w| w.weight);
    let term = direct(surface, tabled, k, (p, n, v), visible);
    LightProbe {
        l: arrival.l,
        r: specular::reflect(n, arrival.l),
        h: specular::halfway(arrival.l, v),
        d: arrival.d,
        f_d: light.attenuation().map_or(1.0, |a| a.eval(arrival.d)),
        spot: spot_probe(tabled, k, light, p),
        reaches: arrival.reach,
        visibility,
        n_dot_l,
        cos_phi,
        specular_power,
        kd_il: t.kd_il,
        ks_il: t.ks_il,
        fresnel,
        diffuse: t.kd_il * (n_dot_l * f),
        specular: if specular_on { ks * (specular_power * f) } else { Rgb::ZERO },
        term,
    }
}

/// [`Surface::direct`] for light `k` with the frame's tables and shadows (zero where the
/// light does not light the point, and on a constant-colour surface).
fn direct(
    surface: &Surface,
    tabled: &TabledSurface,
    k: usize,
    pnv: (Vec3, Vec3, Vec3),
    visible: &impl Fn(usize, Vec3) -> f32,
) -> Rgb {
    if surface.constant.is_some() {
        return Rgb::ZERO;
    }
    let term = surface.direct(tabled, k, pnv, true, &|i, p, _| visible(i, p));
    term.unwrap_or(Rgb::ZERO)
}

/// Warn's factor of light `k` at `p`, if it is a spot.
fn spot_probe(tabled: &TabledSurface, k: usize, light: &Light, p: Vec3) -> Option<SpotProbe> {
    let Source::Spot { position, warn, .. } = &light.source else { return None };
    let offset = p - *position;
    let cos_gamma = warn.cos_gamma((-offset).normalize_or_zero());
    let (in_cone, in_flaps) = (warn.in_cone(cos_gamma), warn.in_flaps(offset));
    let pow = |c| crate::lighting::Powers::spot(tabled, k, c);
    let factor = if warn.in_front(cos_gamma) { warn.power(cos_gamma, pow) } else { 0.0 };
    Some(SpotProbe { cos_gamma, exponent: warn.exponent, factor, in_cone, in_flaps })
}
