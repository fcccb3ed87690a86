//! The intensity along a ray: the local model with shadow rays, mirror reflection and
//! refraction, recursively (Whitted's ray tracer with the lecture's transparency model).
//!
//! At a hit with material `m`, unit view vector `V = −D` and normal `N`:
//!
//! - `I_local`: the core renderer's model ([`Surface::eval_with`]), each light's direct
//!   term scaled by its visibility along a shadow ray (emission is part of it); with
//!   `m.specular_fresnel` its `k_s` is weighted by `w(θ)/w(0)` there, as in every shading
//!   method (always the exact [`fresnel::dielectric`](crate::lighting::fresnel::dielectric) seen from air, `[trace] schlick`
//!   being the mirror term's).
//! - `I_refl = I_local + k_r w(θ_i) I(R)`, `R = 2(N·V)N − V` — the lecture's reflecting
//!   light sources ([`crate::lighting::mirror`], the law the rasterizer's environment maps
//!   share): what the mirror direction sees lights the surface. `w = 1` unless
//!   `m.fresnel`; then `w` is the Fresnel reflectance of the interface `(η_i, η_t)`
//!   ([`fresnel::dielectric`](crate::lighting::fresnel::dielectric), or [`fresnel::schlick`](crate::lighting::fresnel::schlick) with `[trace] schlick`). A
//!   Fresnel material with `η = 1` defines no dielectric interface (it would reflect
//!   nothing); its mirror weight is Schlick's curve through `k_r` at normal incidence,
//!   `k_r + (1 − k_r)(1 − cos θ_i)^5` — the MTL specification's `Fr(N·V, Ks)` for illum 5.
//! - `I = (1 − k_t) I_refl + k_t I_trans` with `I_trans = t_f I(T)`, `T` the lecture's
//!   transmission vector ([`refract::transmit`]). With `m.fresnel` the light crossing the
//!   interface is split by the same `F`: `I_trans = F I(R) + (1 − F) t_f I(T)`. Under total
//!   internal reflection `I_trans = I(R)`.
//! - Frosted glass (`m.roughness > 0`): `I(T)` is the mean over `frosted_samples`
//!   directions spread uniformly over the cone of half-angle `roughness` around `T`
//!   ([`frosted::cone_sample`]). Only the first frosted surface along a path branches;
//!   deeper ones take one jittered direction each, which keeps the cost linear in depth.
//! - Entering or leaving by the sign of `D · N_geometric`: `(η_i, η_t) = (1, η)` entering,
//!   `(η, 1)` leaving (the outside is always `η = 1`; nested media are not tracked).
//! - Depth: a ray at depth `max_depth` is shaded with `I = (1 − k_t) I_local`; no
//!   reflected or transmitted rays leave it.
//! - Adaptive depth control (`[trace] adc_bailout`, after POV-Ray's): gathered, the terms
//!   are `I = (1 − k_t) I_local + W_R I(R) + W_T I(T)` ([`branch_weights`]); a ray's
//!   weight is the product of the largest channel of each `W` along its path, and a ray
//!   whose weight times `B` falls below `adc_bailout` is a leaf: shaded with the local
//!   model only, as at `max_depth` (POV-Ray leaves it black; its local term keeps the
//!   error an order smaller).
//!   `B` ([`local_bound`]) bounds what one surface can show, so that in a scene brighter
//!   than 1 (a highlight of `k_s = 4`, a lamp with `a0 < 1`) the cut's error stays near
//!   `adc_bailout`. The ray tree,
//!   which doubles at every interface a ray both reflects and refracts at, is then cut
//!   where its branches no longer show: at the default 1/255, beyond about two Fresnel
//!   reflections off glass (`F ≈ 0.04`).
//!
//! Shadow rays go straight to the light (no refraction, so no caustics), from the hit
//! point lifted onto the smooth surface of the vertex normals ([`Interface::p_shadow`]). An occluder with
//! `k_t = 0` blocks the light; a transparent one passes the fraction `k_t · mean(t_f)` at
//! each crossing (a closed glass object is crossed twice). The visibility is a scalar
//! because [`Surface::eval_with`] takes one; objects with `cast_shadows = false` are
//! ignored by shadow rays and objects with `receive_shadows = false` see every light.

use super::bvh::BoxRay;
use super::frosted;
use super::packet::RayPacket;
use super::ray::Ray;
use super::refract;
use super::sampling::{stratified, Pcg32};
use super::world::{Hit, Interface, World};
use crate::lighting::{mirror, specular, Light, Material, Rgb, Surface};
use crate::scene::{Scene, TraceSettings};
use crate::simd::{F32s, LANES};
use crate::spectral::SpectralError;
use glam::Vec3;
use std::cell::Cell;

/// Shadow rays stop this fraction short of a positional light, so that a light placed on
/// a surface (a lamp's own emitting quad) does not shadow itself.
const SHADOW_SHORTEN: f32 = 1e-4;

/// Per-pixel tracing state: the random stream and the ray counters.
#[derive(Debug)]
pub struct Ctx {
    /// The pixel's random numbers.
    pub rng: Pcg32,
    /// Primary rays traced.
    pub primary: u64,
    /// Shadow rays traced (a `Cell`: counted inside the model's visibility callback).
    pub shadow: Cell<u64>,
    /// Reflected and transmitted rays traced.
    pub secondary: u64,
    /// Reflected and transmitted rays made leaves by adaptive depth control.
    pub bailed: u64,
    /// Whether the ray being traced is such a leaf (it spawns no rays).
    leaf: bool,
    /// Whether a frosted surface already branched on this path.
    branched: bool,
    /// The product of the weights along the path so far (1 for a primary ray).
    weight: f32,
}

impl Ctx {
    /// Fresh state with the given random stream.
    pub fn new(rng: Pcg32) -> Self {
        let shadow = Cell::new(0);
        Ctx {
            rng,
            primary: 0,
            shadow,
            secondary: 0,
            bailed: 0,
            leaf: false,
            branched: false,
            weight: 1.0,
        }
    }
}

/// A scene prepared for tracing: the BVH and each material's [`Surface`].
pub struct Tracer<'s> {
    /// The scene.
    pub scene: &'s Scene,
    /// Its triangles.
    pub world: World,
    surfaces: Vec<Surface<'s>>,
    /// Per BVH primitive: the fraction of light a shadow ray keeps crossing it
    /// ([`shadow_pass`]).
    shadow_pass: Vec<f32>,
    /// Per object, the same (what exact shapes read).
    object_pass: Vec<f32>,
    settings: TraceSettings,
    /// `B`, what one surface can show at most ([`local_bound`]): adaptive depth control
    /// weighs a ray by it.
    bound: f32,
    /// Whether some light is an area light's sample (then jittered per shading point).
    area: bool,
}

impl<'s> Tracer<'s> {
    /// Prepares an already validated scene ([`Scene::validate`]) with its `[trace]`
    /// settings.
    pub fn new(scene: &'s Scene) -> Result<Self, SpectralError> {
        let world = World::new(scene);
        let object_pass: Vec<f32> = scene.objects.iter().map(|o| shadow_pass(scene, o)).collect();
        let shadow_pass = world.refs.iter().map(|r| object_pass[r.object as usize]).collect();
        let surfaces =
            (0..scene.materials.len()).map(|m| scene.surface(m)).collect::<Result<_, _>>()?;
        let bound = local_bound(scene);
        let area = scene.illumination.lights.iter().any(|l| l.area.is_some());
        let settings = scene.trace;
        Ok(Tracer { scene, world, surfaces, shadow_pass, object_pass, settings, bound, area })
    }

    /// `n` of the `n × n` samples per pixel.
    pub fn samples(&self) -> u32 {
        self.settings.samples
    }

    /// The intensity arriving along `ray` from hits with `t_min < t < t_max`.
    pub fn radiance(&self, ray: &Ray, t_min: f32, t_max: f32, depth: u32, ctx: &mut Ctx) -> Rgb {
        self.radiance_of(ray, self.world.nearest(ray, t_min, t_max), depth, ctx)
    }

    /// The intensity arriving along `ray`, whose nearest hit `hit` is already found
    /// (a packet's lane, [`World::nearest_packet`]): [`Tracer::radiance`] from there on.
    pub fn radiance_of(&self, ray: &Ray, hit: Option<Hit>, depth: u32, ctx: &mut Ctx) -> Rgb {
        match hit {
            Some(hit) => self.shade(ray, &hit, depth, ctx),
            None => self.scene.image.background,
        }
    }

    /// The surface hit by `ray`, if any.
    pub fn interface(&self, ray: &Ray) -> Option<Interface> {
        let hit = self.world.nearest(ray, 0.0, f32::INFINITY)?;
        Some(Interface::at(self.scene, &self.world, ray, &hit))
    }

    /// [`Tracer::radiance`] over `(0, ∞)` along `ray`, a secondary ray spawned at the
    /// surface `s` ([`World::nearest_from`]).
    #[inline]
    fn radiance_from(&self, s: &Interface, ray: &Ray, depth: u32, ctx: &mut Ctx) -> Rgb {
        self.radiance_of(ray, self.world.nearest_from(s, ray), depth, ctx)
    }

    fn shade(&self, ray: &Ray, hit: &Hit, depth: u32, ctx: &mut Ctx) -> Rgb {
        self.shade_at(ray, &Interface::at(self.scene, &self.world, ray, hit), depth, ctx, None)
    }

    /// The intensity along `ray` from its hit on the surface `s`: [`Tracer::radiance`]
    /// from there on, the shadow rays of the hit itself already traced if `known` holds
    /// their visibilities ([`Tracer::primary_visibility`]).
    pub fn shade_at(
        &self,
        ray: &Ray,
        s: &Interface,
        depth: u32,
        ctx: &mut Ctx,
        known: Option<&Known>,
    ) -> Rgb {
        let s = *s;
        let m = &self.scene.materials[s.material];
        let v = -ray.dir;
        let local = (1.0 - m.k_t) * self.local(&s, v, ctx, known);
        if depth >= self.settings.max_depth || ctx.leaf {
            return local;
        }
        // Silhouettes: an interpolated normal facing away cannot reflect or refract V.
        let n = if s.n.dot(v) > 0.0 { s.n } else { s.n_g };
        let cos_i = n.dot(v).min(1.0);
        let (eta_i, eta_t) = s.etas(m.eta);
        // Only a Fresnel material reads `F` (its mirror weight and its split of the light).
        let f = if m.fresnel { self.fresnel(cos_i, eta_i, eta_t) } else { 0.0 };
        let t = (m.k_t > 0.0).then(|| refract::transmit(n, v, eta_i, eta_t));
        let (w_r, w_t) = branch_weights(m, mirror::weight(m, cos_i, f), f, t.map(|t| t.is_some()));
        let mut i = local;
        if w_r != Rgb::ZERO {
            i += w_r * self.reflected(&s, n, v, depth, ctx, w_r.max_element());
        }
        if let (Some(Some(t)), true) = (t, w_t != Rgb::ZERO) {
            // A frosted surface's directions are taken or left together.
            let through = |ctx: &mut Ctx| self.transmitted(&s, t, m.roughness, depth, ctx);
            i += w_t * self.weighted(ctx, w_t.max_element(), through);
        }
        i
    }

    /// `w(θ_i)` of the interface: exact Fresnel, or Schlick's approximation if asked.
    #[inline]
    fn fresnel(&self, cos_i: f32, eta_i: f32, eta_t: f32) -> f32 {
        mirror::reflectance(cos_i, eta_i, eta_t, self.settings.schlick)
    }

    /// The local model at the hit with shadow rays as the visibility, for the lights whose
    /// shadows are on ([`crate::lighting::ShadowSettings::enabled`], as in the rasterizer).
    /// An area light's samples are first jittered within their cells, so that each
    /// shading point takes its own stratified sample of the light ([`crate::lighting::area`]).
    fn local(&self, s: &Interface, v: Vec3, ctx: &mut Ctx, known: Option<&Known>) -> Rgb {
        let surface = &self.surfaces[s.material];
        if !self.area {
            return self.local_with(surface, s, v, ctx, known);
        }
        let mut jitter = |l: &Light| match l.area {
            Some(_) => l.jittered(ctx.rng.next_f32(), ctx.rng.next_f32()),
            None => l.clone(),
        };
        let lights: Vec<Light> = surface.lights.iter().map(&mut jitter).collect();
        self.local_with(&Surface { lights: &lights, ..surface.clone() }, s, v, ctx, None)
    }

    /// [`Tracer::local`] with the lights of `surface` where they are; each light's
    /// visibility read from `known` if it holds it, else traced.
    fn local_with(
        &self,
        surface: &Surface,
        s: &Interface,
        v: Vec3,
        ctx: &Ctx,
        known: Option<&Known>,
    ) -> Rgb {
        let receives = self.scene.objects[s.object].receive_shadows;
        let lights = surface.lights;
        surface.eval_with(s.p, s.n, v, |i, _| {
            if !receives || !lights[i].shadow.enabled {
                return 1.0;
            }
            ctx.shadow.set(ctx.shadow.get() + 1);
            match known {
                Some(known) => known[i],
                None => self.visibility(&lights[i], s.p_shadow, s.n_g),
            }
        })
    }

    /// The fraction of `light` reaching `p` (geometric normal `n_g`) along a shadow ray.
    fn visibility(&self, light: &Light, p: Vec3, n_g: Vec3) -> f32 {
        let (ray, t_max) = shadow_ray(light, p, n_g);
        self.pass_along(&ray, t_max)
    }

    /// What a shadow ray lets through up to `t_max`: the product of the pass of every
    /// surface it crosses, the triangles first in the order the hierarchy meets them,
    /// stopping at 0.
    fn pass_along(&self, ray: &Ray, t_max: f32) -> f32 {
        let r = BoxRay::new(ray);
        let mut pass = 1.0f32;
        self.world.bvh.for_each_hit_boxed(&r, 0.0, t_max, |prim, _| {
            pass *= self.shadow_pass[prim as usize];
            pass <= 0.0
        });
        self.shapes_pass(ray, &r, t_max, pass)
    }

    /// `pass` times what the exact shapes let through along a shadow ray (nothing to
    /// take if `pass` is already 0: an opaque triangle stopped it).
    #[inline]
    fn shapes_pass(&self, ray: &Ray, r: &BoxRay, t_max: f32, mut pass: f32) -> f32 {
        if pass > 0.0 {
            self.world.shapes.for_each_hit_boxed(ray, r, 0.0, t_max, |object, _| {
                pass *= self.object_pass[object as usize];
                pass <= 0.0
            });
        }
        pass
    }

    /// Each lane's visibility of each light from its primary hit `hits[k]` (its surface),
    /// the shadow rays of a block traced as packets ([`Bvh::pass_packet`](super::bvh::Bvh::pass_packet)), the
    /// same floats as a shadow ray traced alone gives; `None` (shade ray by ray)
    /// for a scene with area lights, whose samples are jittered per shading point, or
    /// with more than [`KNOWN`] lights. A lane without a hit, or on an object that
    /// receives no shadows, keeps 1.
    pub fn primary_visibility(&self, hits: &[Option<Interface>; LANES]) -> Option<[Known; LANES]> {
        let lights = &self.scene.illumination.lights;
        if self.area || lights.len() > KNOWN {
            return None;
        }
        let mut known = [[1.0; KNOWN]; LANES];
        for (i, _) in lights.iter().enumerate() {
            let mut rays = [(Ray { origin: Vec3::ZERO, dir: Vec3::Z }, 0.0, 0.0); LANES];
            let (mut lanes, mut m) = ([0; LANES], 0);
            for (k, s) in hits.iter().enumerate() {
                let Some(s) = s.filter(|s| self.scene.objects[s.object].receive_shadows) else {
                    continue;
                };
                let light = &self.surfaces[s.material].lights[i];
                if light.shadow.enabled {
                    let (ray, t_max) = shadow_ray(light, s.p_shadow, s.n_g);
                    (rays[m], lanes[m], m) = ((ray, 0.0, t_max), k, m + 1);
                }
            }
            if m > 0 {
                let pass = self.pass_packet(&rays[..m]);
                (0..m).for_each(|j| known[lanes[j]][i] = pass[j]);
            }
        }
        Some(known)
    }

    /// What each shadow ray of `rays` lets through, traced as one packet (ray by ray if
    /// their shears do not share their axes).
    fn pass_packet(&self, rays: &[(Ray, f32, f32)]) -> [f32; LANES] {
        let Some(p) = RayPacket::new(rays) else {
            let pass_along = |(ray, _, t_max): &(Ray, f32, f32)| self.pass_along(ray, *t_max);
            return std::array::from_fn(|j| rays.get(j).map_or(1.0, pass_along));
        };
        let mut pass = self.world.bvh.pass_packet(&p, &self.shadow_pass);
        let open = pass.gt(F32s::splat(0.0)).bits() & p.live;
        self.world.shapes.pass_packet(&p, open, &mut pass, &self.object_pass);
        let pass = pass.to_array();
        std::array::from_fn(|j| if j < rays.len() { pass[j] } else { 1.0 })
    }

    /// `I(R)`, traced once per hit for the mirror, Fresnel and TIR terms together (their
    /// summed weight `weight`).
    fn reflected(
        &self,
        s: &Interface,
        n: Vec3,
        v: Vec3,
        depth: u32,
        ctx: &mut Ctx,
        weight: f32,
    ) -> Rgb {
        let mut r = specular::reflect(n, v);
        if r.dot(s.n_g) <= 0.0 {
            r = specular::reflect(s.n_g, v); // a shading normal must not send R into the surface
        }
        self.weighted(ctx, weight, |ctx| {
            ctx.secondary += 1;
            self.radiance_from(s, &s.spawn(r), depth + 1, ctx)
        })
    }

    /// `trace(ctx)` with the path's weight multiplied by `weight`; where that weight
    /// times `B` falls below `adc_bailout` (adaptive depth control), the ray is a leaf:
    /// shaded with the local model only, as at `max_depth`.
    fn weighted(&self, ctx: &mut Ctx, weight: f32, trace: impl FnOnce(&mut Ctx) -> Rgb) -> Rgb {
        let path = ctx.weight * weight;
        if path * self.bound < self.settings.adc_bailout {
            ctx.bailed += 1;
            ctx.leaf = true;
        }
        let outer = std::mem::replace(&mut ctx.weight, path);
        let i = trace(ctx);
        (ctx.weight, ctx.leaf) = (outer, false);
        i
    }

    /// `I(T)`, or its mean over a cone of half-angle `roughness` around `T` (frosted glass).
    fn transmitted(
        &self,
        s: &Interface,
        t: Vec3,
        roughness: f32,
        depth: u32,
        ctx: &mut Ctx,
    ) -> Rgb {
        let t = if t.dot(s.n_g) < 0.0 { t } else { frosted::keep_below(t, s.n_g) };
        if roughness <= 0.0 {
            ctx.secondary += 1;
            return self.radiance_from(s, &s.spawn(t), depth + 1, ctx);
        }
        let n = if ctx.branched { 1 } else { self.settings.frosted_samples.max(1) };
        let was_branched = std::mem::replace(&mut ctx.branched, true);
        let mut sum = Rgb::ZERO;
        for k in 0..n {
            let u1 = stratified(k, n, ctx.rng.next_f32());
            let u2 = ctx.rng.next_f32();
            let dir = frosted::keep_below(frosted::cone_sample(t, roughness, u1, u2), s.n_g);
            ctx.secondary += 1;
            sum += self.radiance(&s.spawn(dir), 0.0, f32::INFINITY, depth + 1, ctx);
        }
        ctx.branched = was_branched;
        sum / n as f32
    }

    /// The path of a ray that always refracts (or, under total internal reflection,
    /// reflects) at every surface it meets, ignoring the other branches: the segments
    /// from `ray` on, at most `max_segments`. The same interface and refraction code as
    /// [`Tracer::radiance`]; for lens tests and diagnostics.
    pub fn refraction_path(&self, ray: Ray, max_segments: usize) -> Vec<Ray> {
        let mut path = vec![ray];
        let mut ray = ray;
        while path.len() < max_segments {
            let Some(s) = self.interface(&ray) else { break };
            let m = &self.scene.materials[s.material];
            let v = -ray.dir;
            let n = if s.n.dot(v) > 0.0 { s.n } else { s.n_g };
            let (eta_i, eta_t) = s.etas(m.eta);
            let dir =
                refract::transmit(n, v, eta_i, eta_t).unwrap_or_else(|| specular::reflect(n, v));
            ray = s.spawn(dir);
            path.push(ray);
        }
        path
    }
}

/// At most this many lights' shadow rays are traced for a block of primary hits at once
/// ([`Tracer::primary_visibility`]); a scene with more shades its hits ray by ray.
pub const KNOWN: usize = 4;

/// Each light's visibility from one primary hit, traced with its block's.
pub type Known = [f32; KNOWN];

/// The shadow ray from `p` (geometric normal `n_g`) toward `light`, and its `t_max`: from
/// `p` moved off the surface to the side the light is on ([`super::ray::offset_origin`]),
/// to the light's position less a ten-thousandth of the way, or to infinity for a
/// directional light.
#[inline]
pub fn shadow_ray(light: &Light, p: Vec3, n_g: Vec3) -> (Ray, f32) {
    // Asked only where the light reaches `p` ([`Surface::sum`]): the side of the surface
    // it comes from is all the ray's origin needs, not its power there.
    let toward = light.toward(p);
    let side = if toward.dot(n_g) >= 0.0 { n_g } else { -n_g };
    let origin = super::ray::offset_origin(p, side);
    match light.position() {
        Some(at) => {
            let to_light = at - origin;
            let d = to_light.length();
            (Ray { origin, dir: to_light / d }, d * (1.0 - SHADOW_SHORTEN))
        }
        None => (Ray { origin, dir: toward }, f32::INFINITY),
    }
}

/// The fraction of light a shadow ray keeps at each crossing of `object`'s surface: 0
/// opaque, `k_t · mean(t_f)` transparent, 1 if the object casts no shadow.
fn shadow_pass(scene: &Scene, object: &crate::scene::Object) -> f32 {
    let m = &scene.materials[object.material];
    if object.cast_shadows {
        m.k_t * (m.t_f.x + m.t_f.y + m.t_f.z) / 3.0
    } else {
        1.0
    }
}

/// `B`, an upper bound of the local model's intensity at any surface of `scene`, at least
/// 1: the largest channel, over the materials, of `e + k_a I_a + Σ_l f_l I_l (k_d + k_s)`
/// with `f_l` the most light `l`'s attenuation gives (`1/a0`; 1 with the `min(1, ·)` form
/// or for a directional light; at most 1000).
pub fn local_bound(scene: &Scene) -> f32 {
    let lights = &scene.illumination.lights;
    let arriving: f32 = lights.iter().map(|l| l.intensity.max_element() * f_max(l)).sum();
    let i_a = scene.illumination.i_a;
    let surface = |m: &Material| {
        let direct = arriving * (m.k_d + m.k_s).max_element();
        (m.emission + m.k_a * i_a).max_element() + direct
    };
    let brightest = scene.materials.iter().map(surface).fold(0.0, f32::max);
    let background = scene.image.background.max_element();
    brightest.max(background).clamp(1.0, 1000.0)
}

/// The largest `f(d)` light `light` has over `d ≥ 0`.
fn f_max(light: &crate::lighting::Light) -> f32 {
    match light.attenuation() {
        None => 1.0, // directional
        Some(a) if a.clamp => 1.0,
        Some(a) if a.a0 > 0.0 => (1.0 / a.a0).min(1000.0),
        Some(_) => 1000.0,
    }
}

/// The weights `(W_R, W_T)` of `I(R)` and `I(T)` in
/// `I = (1 − k_t) I_local + W_R I(R) + W_T I(T)` (the module notes' terms gathered):
/// `W_R = (1 − k_t) m_w + k_t F'` and `W_T = k_t t_f (1 − F')`, `m_w` the mirror weight
/// and `F' = F` for a Fresnel material with `F > 0`, else 0; under total internal
/// reflection (`refracts = Some(false)`) `W_R = (1 − k_t) m_w + k_t` and `W_T = 0`; an
/// opaque material (`refracts = None`) has `W_R = m_w`, `W_T = 0`.
pub fn branch_weights(m: &Material, mirror: Rgb, f: f32, refracts: Option<bool>) -> (Rgb, Rgb) {
    let split = if m.fresnel && f > 0.0 { f } else { 0.0 };
    let kept = (1.0 - m.k_t) * mirror;
    match refracts {
        None => (mirror, Rgb::ZERO),
        Some(false) => (kept + Rgb::splat(m.k_t), Rgb::ZERO),
        Some(true) => (kept + Rgb::splat(m.k_t * split), m.k_t * (1.0 - split) * m.t_f),
    }
}
