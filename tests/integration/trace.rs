//! The ray tracer and the Fresnel `w(θ)`: each formula against its closed form, the BVH
//! against brute force, and traced images against the local model evaluated here.

#[path = "trace/builders.rs"]
mod builders;

use crate::common::arb_vec;
use builders::*;
use glam::{Vec3, Vec3A};
use illum::lighting::attenuation::Attenuation;
use illum::lighting::colour::SurfaceColour;
use illum::lighting::fresnel;
use illum::lighting::spot::{LightFrame, WarnSpot};
use illum::lighting::{Light, Material, ReflectionModel, Rgb, ShadowSettings};
use illum::scene::{Camera, Object, Scene, TraceSettings};
use illum::trace::bvh::Bvh;
use illum::trace::refract::{critical_angle, snell, transmit};
use illum::trace::triangle::Triangle;
use illum::trace::{self, Ray, Tracer};
use proptest::prelude::*;

/// One 8-bit output level.
const ONE_LEVEL: f32 = 1.0 / 255.0;

// ---------------------------------------------------------------- Snell and T

/// `N = +y`, `L` at `θ_i` from `N` in the x–y plane; the closed-form `T` continues to −x.
fn incident(theta_i: f32) -> (Vec3, Vec3) {
    (Vec3::Y, Vec3::new(theta_i.sin(), theta_i.cos(), 0.0))
}

#[test]
fn transmission_vector_matches_snell_closed_form() {
    for (eta_i, eta_r) in [(1.0, 1.5), (1.5, 1.0), (1.0, 1.33), (2.5, 1.0)] {
        for deg in [0.0f32, 15.0, 30.0, 37.0] {
            let theta_i = deg.to_radians();
            let (n, l) = incident(theta_i);
            let Some(sin_r) = snell(theta_i.sin(), eta_i, eta_r) else { continue };
            assert!((sin_r - eta_i / eta_r * theta_i.sin()).abs() < 1e-7);
            let theta_r = sin_r.asin();
            let expected = Vec3::new(-theta_r.sin(), -theta_r.cos(), 0.0);
            let t = transmit(n, l, eta_i, eta_r).expect("no TIR below the critical angle");
            assert!(close(t, expected, 1e-6), "θi {deg}° {eta_i}->{eta_r}: {t} vs {expected}");
            assert!((t.length() - 1.0).abs() < 1e-6);
        }
    }
    // Normal incidence passes straight through.
    assert!(close(transmit(Vec3::Y, Vec3::Y, 1.0, 1.5).unwrap(), -Vec3::Y, 1e-7));
}

#[test]
fn critical_angle_and_total_internal_reflection() {
    let (eta_i, eta_r) = (1.5f32, 1.0f32);
    let theta_c = critical_angle(eta_i, eta_r).unwrap();
    assert!((theta_c - (1.0f32 / 1.5).asin()).abs() < 1e-7);
    assert!(critical_angle(1.0, 1.5).is_none());
    // At the critical angle T grazes the surface (θ_r = 90°).
    let (n, l) = incident(theta_c);
    let t = transmit(n, l, eta_i, eta_r).expect("grazing at the critical angle");
    assert!(t.dot(n).abs() < 2e-3 && (t.length() - 1.0).abs() < 1e-3, "{t}");
    // Just below it transmits, just above it is totally reflected.
    assert!(transmit(n, incident(theta_c - 1e-3).1, eta_i, eta_r).is_some());
    assert!(transmit(n, incident(theta_c + 1e-3).1, eta_i, eta_r).is_none());
    assert!(snell((theta_c + 1e-3).sin(), eta_i, eta_r).is_none());
    assert!(transmit(n, incident(1.2).1, eta_i, eta_r).is_none());
    assert_eq!(fresnel::dielectric(incident(theta_c + 1e-3).1.y, eta_i, eta_r), 1.0);
}

// ---------------------------------------------------------------- Fresnel w(θ)

#[test]
fn fresnel_normal_incidence_brewster_and_grazing() {
    for eta in [1.33f32, 1.5, 2.5] {
        let r0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
        assert!((fresnel::dielectric(1.0, 1.0, eta) - r0).abs() < 1e-7);
        assert!((fresnel::dielectric(1.0, eta, 1.0) - r0).abs() < 1e-7);
        // Brewster's angle: r_p = 0, so F = r_s²/2 = ½((η²−1)/(η²+1))².
        let brewster = eta.atan().cos();
        let f_b = 0.5 * ((eta * eta - 1.0) / (eta * eta + 1.0)).powi(2);
        assert!((fresnel::dielectric(brewster, 1.0, eta) - f_b).abs() < 1e-6);
        // w(θ) grows toward grazing and reaches 1.
        let w: Vec<f32> = [1.0f32, 0.5, 0.2, 0.05, 0.01, 1e-4]
            .iter()
            .map(|&c| fresnel::dielectric(c, 1.0, eta))
            .collect();
        assert!(w.windows(2).skip(1).all(|p| p[1] > p[0]), "{w:?}");
        assert!(w[5] > 0.99 && fresnel::dielectric(0.0, 1.0, eta) == 1.0);
    }
    assert_eq!(fresnel::dielectric(0.3, 1.5, 1.5), 0.0);
}

#[test]
fn schlick_agrees_at_zero_and_ninety_degrees() {
    for (eta_i, eta_t) in [(1.0f32, 1.5f32), (1.5, 1.0), (1.0, 2.5)] {
        let exact_0 = fresnel::dielectric(1.0, eta_i, eta_t);
        assert!((fresnel::schlick(1.0, eta_i, eta_t) - exact_0).abs() < 1e-7);
        assert_eq!(fresnel::schlick(0.0, eta_i, eta_t), 1.0);
        assert_eq!(fresnel::dielectric(0.0, eta_i, eta_t), 1.0);
    }
    // In between it is an approximation: within 0.04 for glass (worst near 84°).
    for c in [0.9f32, 0.6, 0.3, 0.1, 0.05] {
        assert!((fresnel::schlick(c, 1.0, 1.5) - fresnel::dielectric(c, 1.0, 1.5)).abs() < 0.04);
    }
}

#[test]
fn conductor_fresnel_closed_forms() {
    for (eta, k) in [(0.27f32, 4.18f32), (1.29, 7.28), (0.49, 3.31)] {
        let r0 = ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
        assert!((fresnel::conductor(1.0, eta, k) - r0).abs() < 1e-6);
        assert_eq!(fresnel::conductor(0.0, eta, k), 1.0);
        assert!(fresnel::conductor(1e-3, eta, k) > 0.99);
    }
    // κ = 0 is a dielectric seen from air.
    for c in [1.0f32, 0.8, 0.5, 0.2, 0.05] {
        let (a, b) = (fresnel::conductor(c, 1.5, 0.0), fresnel::dielectric(c, 1.0, 1.5));
        assert!((a - b).abs() < 1e-6, "cos {c}: {a} vs {b}");
    }
    // Gold reflects red more than blue; silver and aluminium reflect strongly throughout.
    let gold = fresnel::GOLD.reflectance(1.0);
    assert!(gold[0] > gold[1] && gold[1] > gold[2], "{gold:?}");
    for metal in [fresnel::SILVER, fresnel::ALUMINIUM] {
        assert!(metal.reflectance(1.0).iter().all(|&r| r > 0.85), "{}", metal.name);
    }
}

// ---------------------------------------------------------------- lenses

/// `t · sin(θ_i − θ_r) / cos θ_r`, the lateral shift through a slab of thickness `t`.
fn slab_shift(t: f32, theta_i: f32, eta: f32) -> f32 {
    let theta_r = (theta_i.sin() / eta).asin();
    t * (theta_i - theta_r).sin() / theta_r.cos()
}

#[test]
fn glass_slab_shifts_a_ray_parallel_to_itself() {
    let (thickness, eta) = (0.5f32, 1.5f32);
    let s = scene(
        (4, 4),
        Camera::default(),
        vec![],
        vec![(
            object(
                "slab",
                cuboid(Vec3::new(-50.0, -thickness, -50.0), Vec3::new(50.0, 0.0, 50.0)),
                0,
            ),
            glass(eta, 0.0),
        )],
    );
    let tracer = Tracer::new(&s).unwrap();
    for deg in [0.0f32, 20.0, 45.0, 70.0] {
        let theta = deg.to_radians();
        let dir = Vec3::new(theta.sin(), -theta.cos(), 0.0);
        let ray = Ray::new(Vec3::new(0.0, 1.0, 0.0) - dir, dir);
        let path = tracer.refraction_path(ray, 4);
        assert_eq!(path.len(), 3, "in, through, out");
        let out = path[2];
        assert!(close(out.dir, dir, 1e-5), "{deg}°: leaves along {}", out.dir);
        // Perpendicular distance between the incident line and the exit line.
        let offset = out.origin - ray.origin;
        let shift = (offset - offset.dot(dir) * dir).length();
        let expected = slab_shift(thickness, theta, eta);
        assert!((shift - expected).abs() < 1e-4, "{deg}°: shift {shift} vs {expected}");
    }
}

/// The `z` where a ray comes closest to the `z` axis (crosses it, for a meridional ray).
fn axis_crossing(r: &Ray) -> f32 {
    let (o, d) = (r.origin.truncate(), r.dir.truncate());
    r.origin.z + r.dir.z * (-o.dot(d) / d.length_squared())
}

#[test]
fn ball_lens_paraxial_focus() {
    let (radius, eta) = (1.0f32, 1.5f32);
    let efl = eta * 2.0 * radius / (4.0 * (eta - 1.0));
    // Closed form with the analytic sphere: refract in, cross, refract out.
    let h = 0.01f32;
    let dir = -Vec3::Z;
    let p1 = Vec3::new(h, 0.0, (radius * radius - h * h).sqrt());
    let t1 = transmit(p1 / radius, -dir, 1.0, eta).unwrap();
    let p2 = p1 + t1 * (-2.0 * p1.dot(t1));
    let t2 = transmit(-p2 / radius, -t1, eta, 1.0).unwrap();
    let focus = -axis_crossing(&Ray { origin: p2, dir: t2 });
    assert!((focus - efl).abs() / efl < 1e-3, "analytic focus {focus} vs EFL {efl}");
    // The tracer on a tessellated sphere with interpolated normals.
    let s = scene(
        (4, 4),
        Camera::default(),
        vec![],
        vec![(object("ball", sphere(Vec3::ZERO, radius, 256, 128), 0), glass(eta, 0.0))],
    );
    let tracer = Tracer::new(&s).unwrap();
    for h in [0.02f32, 0.05] {
        // Off the mesh's meridians and equator, so not along triangle edges.
        let start = Vec3::new(h * 0.3f32.cos(), h * 0.3f32.sin(), 5.0);
        let path = tracer.refraction_path(Ray::new(start, dir), 4);
        assert_eq!(path.len(), 3);
        let focus = -axis_crossing(&path[2]);
        assert!((focus - efl).abs() / efl < 0.01, "h {h}: traced focus {focus} vs EFL {efl}");
    }
}

#[test]
fn total_internal_reflection_inside_a_slab() {
    let s = scene(
        (4, 4),
        Camera::default(),
        vec![],
        vec![(
            object("slab", cuboid(Vec3::splat(-10.0), Vec3::new(10.0, 0.0, 10.0)), 0),
            glass(1.5, 0.0),
        )],
    );
    let tracer = Tracer::new(&s).unwrap();
    let dir = Vec3::new(60f32.to_radians().sin(), 60f32.to_radians().cos(), 0.0); // 60° > θ_c ≈ 41.8°
    let path = tracer.refraction_path(Ray::new(Vec3::new(0.0, -1.0, 0.0), dir), 2);
    assert!(close(path[1].dir, Vec3::new(dir.x, -dir.y, 0.0), 1e-5), "{}", path[1].dir);
    assert!(path[1].origin.y < 0.0, "stays inside");
}

// ---------------------------------------------------------------- BVH

fn brute_nearest(tris: &[Triangle], ray: &Ray) -> Option<f32> {
    let (o, d) = (Vec3A::from(ray.origin), Vec3A::from(ray.dir));
    tris.iter().filter_map(|t| t.intersect(o, d, 0.0, f32::INFINITY)).map(|h| h.t).reduce(f32::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn bvh_nearest_hit_equals_brute_force(
        corners in prop::collection::vec((arb_vec(1.0), arb_vec(0.3), arb_vec(0.3)), 1..300),
        rays in prop::collection::vec((arb_vec(2.0), arb_vec(1.0)), 64),
    ) {
        let tris: Vec<Triangle> = corners.iter().map(|&(a, e1, e2)| Triangle::new(a, a + e1, a + e2)).collect();
        let bvh = Bvh::build(&tris);
        prop_assert_eq!(bvh.len(), tris.len());
        for &(origin, dir) in &rays {
            if dir.length() < 1e-3 { continue; }
            let ray = Ray::new(origin, dir);
            let got = bvh.nearest(&ray, 0.0, f32::INFINITY);
            prop_assert_eq!(got.map(|h| h.tri.t), brute_nearest(&tris, &ray));
            if let Some(h) = got {
                let t = &tris[h.prim as usize];
                prop_assert_eq!(t.intersect(origin.into(), ray.dir.into(), 0.0, f32::INFINITY).map(|x| x.t), Some(h.tri.t));
            }
            let mut count = 0;
            bvh.for_each_hit(&ray, 0.0, f32::INFINITY, |_, _| { count += 1; false });
            let (o, d) = (origin.into(), ray.dir.into());
            prop_assert_eq!(count, tris.iter().filter(|t| t.intersect(o, d, 0.0, f32::INFINITY).is_some()).count());
        }
    }
}

/// A soup large enough for every part of the build: planes chosen from a sample of a
/// large node's boxes (over 4096), children built in parallel and spliced (over 16384),
/// serial SAH below. Nearest hits and all-hit counts equal brute force for rays in every
/// direction, and the hierarchy keeps under 56 bytes a triangle (36 of them the
/// triangles' coordinates, 4 the leaf order, the nodes the rest; the world adds 8 for
/// each triangle's reference: under 64 in all, against the goal of 100).
#[test]
fn a_large_bvh_built_in_parallel_finds_what_brute_force_finds() {
    let mut rng = trace::sampling::Pcg32::new(7, 11);
    let mut unit = || rng.next_f32() * 2.0 - 1.0;
    let tris: Vec<Triangle> = (0..40_000)
        .map(|_| {
            let a = Vec3::new(unit(), unit(), unit()) * 4.0;
            let e1 = Vec3::new(unit(), unit(), unit()) * 0.2;
            let e2 = Vec3::new(unit(), unit(), unit()) * 0.2;
            Triangle::new(a, a + e1, a + e2)
        })
        .collect();
    let bvh = Bvh::build(&tris);
    assert_eq!(bvh.len(), tris.len());
    assert!(bvh.bytes() < 56 * tris.len(), "{} bytes a triangle", bvh.bytes() / tris.len());
    let mut hits = 0;
    for k in 0..96 {
        let origin = Vec3::new(unit(), unit(), unit()) * 5.0;
        // Every third ray aims into the soup's middle, so most rays cross many boxes.
        let dir = if k % 3 == 0 { -origin } else { Vec3::new(unit(), unit(), unit()) };
        if dir.length() < 1e-3 {
            continue;
        }
        let ray = Ray::new(origin, dir);
        let got = bvh.nearest(&ray, 0.0, f32::INFINITY);
        assert_eq!(got.map(|h| h.tri.t), brute_nearest(&tris, &ray), "ray {k}");
        if let Some(h) = got {
            assert_eq!(bvh.triangle(h.slot), tris[h.prim as usize], "slot and prim agree");
            hits += 1;
        }
        let mut count = 0;
        bvh.for_each_hit(&ray, 0.0, f32::INFINITY, |_, _| {
            count += 1;
            false
        });
        let (o, d) = (origin.into(), ray.dir.into());
        let brute = tris.iter().filter(|t| t.intersect(o, d, 0.0, f32::INFINITY).is_some());
        assert_eq!(count, brute.count(), "ray {k}");
    }
    assert!(hits > 20, "only {hits} rays hit: the test would prove little");
}

// ---------------------------------------------------------------- images

/// The primary ray through pixel (col, row), computed independently of the tracer by
/// unprojecting the pixel centre at the near and far planes.
fn pixel_ray(s: &Scene, col: u32, row: u32) -> Ray {
    let (w, h) = (s.image.width as f32, s.image.height as f32);
    let inv = s.camera.view_projection(w / h).inverse();
    let ndc =
        glam::Vec2::new(2.0 * (col as f32 + 0.5) / w - 1.0, 1.0 - 2.0 * (row as f32 + 0.5) / h);
    let near = inv.project_point3(ndc.extend(-1.0));
    let far = inv.project_point3(ndc.extend(1.0));
    Ray::new(s.camera.eye, far - near)
}

fn hit_sphere(ray: &Ray, centre: Vec3, r: f32) -> Option<Vec3> {
    let oc = ray.origin - centre;
    let b = oc.dot(ray.dir);
    let disc = b * b - (oc.length_squared() - r * r);
    (disc >= 0.0).then(|| ray.at(-b - disc.sqrt()))
}

#[test]
fn diffuse_sphere_matches_the_local_model() {
    let light = point_light(Vec3::new(3.0, 4.0, 5.0), 0.9).with_shadow(ShadowSettings::default());
    let colour = SurfaceColour::PerChannel {
        k_a: Rgb::new(0.1, 0.05, 0.05),
        k_d: Rgb::new(0.7, 0.4, 0.2),
        k_s: Rgb::splat(0.3),
    };
    let m = Material::new("plastic", colour, 20.0);
    let s = scene(
        (96, 72),
        look(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO, 40.0),
        vec![light],
        vec![(object("ball", sphere(Vec3::ZERO, 1.0, 128, 64), 0), m.clone())],
    );
    let img = trace::render(&s, false).unwrap();
    write_png("diffuse-sphere.png", &s, &img);
    let mut checked = 0;
    for row in (2..72).step_by(5) {
        for col in (2..96).step_by(5) {
            let ray = pixel_ray(&s, col, row);
            let got = px(&s, &img, col, row);
            let Some(p) = hit_sphere(&ray, Vec3::ZERO, 1.0) else {
                // Off the silhouette (with a pixel's margin for the tessellation): background.
                if hit_sphere(&ray, Vec3::ZERO, 1.03).is_none() {
                    assert_eq!(got, Rgb::ZERO, "pixel {col},{row}");
                }
                continue;
            };
            let n = p.normalize();
            let n_dot_l = n.dot((Vec3::new(3.0, 4.0, 5.0) - p).normalize());
            if n_dot_l.abs() < 0.1 || n.dot(-ray.dir) < 0.2 {
                continue; // terminator and silhouette: the tessellation decides
            }
            let expected = s.illumination.eval(&m, p, n, -ray.dir);
            assert!(close(got, expected, ONE_LEVEL), "pixel {col},{row}: {got} vs {expected}");
            checked += 1;
        }
    }
    assert!(checked > 40, "only {checked} pixels checked");
}

/// A unit sphere at height 1.5 over a floor at y = 0, lit from straight above.
fn shadow_scene(light: Light) -> Scene {
    let floor = quad(
        Vec3::new(-6.0, 0.0, 6.0),
        Vec3::new(6.0, 0.0, 6.0),
        Vec3::new(6.0, 0.0, -6.0),
        Vec3::new(-6.0, 0.0, -6.0),
    );
    let grey = matte("floor", Rgb::splat(0.6), Rgb::splat(0.1));
    scene(
        (80, 60),
        look(Vec3::new(0.0, 6.0, 7.0), Vec3::new(0.0, 0.5, 0.0), 50.0),
        vec![light],
        vec![
            (object("floor", floor, 0), grey),
            (
                object("ball", sphere(Vec3::new(0.0, 1.5, 0.0), 0.5, 32, 16), 0),
                matte("ball", Rgb::splat(0.5), Rgb::ZERO),
            ),
        ],
    )
}

/// The pixel whose centre ray meets the floor nearest `target`, and that hit point.
fn floor_pixel(s: &Scene, target: Vec3) -> (u32, u32, Vec3) {
    let clip = s
        .camera
        .view_projection(s.image.width as f32 / s.image.height as f32)
        .project_point3(target);
    let col = ((clip.x + 1.0) * 0.5 * s.image.width as f32) as u32;
    let row = ((1.0 - clip.y) * 0.5 * s.image.height as f32) as u32;
    let ray = pixel_ray(s, col, row);
    (col, row, ray.at(-ray.origin.y / ray.dir.y))
}

#[test]
fn shadowed_point_is_dark_and_lit_point_is_lit_for_each_light_kind() {
    let above = Vec3::new(0.0, 5.0, 0.0);
    let spot = WarnSpot {
        frame: LightFrame::new(-Vec3::Y),
        exponent: 2.0,
        cos_cone: Some(0.5),
        flaps: None,
    };
    let lights = [
        point_light(above, 0.8),
        Light::directional(-Vec3::Y, Rgb::splat(0.8)),
        Light::spot(above, Rgb::splat(0.8), Attenuation::NONE, spot),
    ];
    for light in lights {
        let s = shadow_scene(light.clone().with_shadow(ShadowSettings::on()));
        let img = trace::render(&s, false).unwrap();
        let floor = &s.materials[0];
        let (col, row, p) = floor_pixel(&s, Vec3::ZERO);
        let ambient = floor.k_a * s.illumination.i_a;
        assert!(close(px(&s, &img, col, row), ambient, ONE_LEVEL), "{light:?}: shadowed {p}");
        let (col, row, p) = floor_pixel(&s, Vec3::new(1.8, 0.0, 1.0));
        let lit = s.illumination.eval(floor, p, Vec3::Y, (s.camera.eye - p).normalize());
        assert!(lit.x > ambient.x + 0.3);
        assert!(close(px(&s, &img, col, row), lit, ONE_LEVEL), "{light:?}: lit {p}");
    }
}

/// A backdrop at z = −4: red above y = 0, blue below (two materials), and a glass ball.
fn lens_scene(eta: f32) -> Scene {
    let emissive =
        |name: &str, e: Rgb| Material { emission: e, ..matte(name, Rgb::ZERO, Rgb::ZERO) };
    let z = -4.0;
    let top = quad(
        Vec3::new(-8.0, 0.0, z),
        Vec3::new(8.0, 0.0, z),
        Vec3::new(8.0, 8.0, z),
        Vec3::new(-8.0, 8.0, z),
    );
    let bottom = quad(
        Vec3::new(-8.0, -8.0, z),
        Vec3::new(8.0, -8.0, z),
        Vec3::new(8.0, 0.0, z),
        Vec3::new(-8.0, 0.0, z),
    );
    scene(
        (64, 64),
        look(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, 30.0),
        vec![],
        vec![
            (object("top", top, 0), emissive("red", Rgb::new(1.0, 0.0, 0.0))),
            (object("bottom", bottom, 0), emissive("blue", Rgb::new(0.0, 0.0, 1.0))),
            (object("ball", sphere(Vec3::ZERO, 1.0, 96, 48), 0), glass(eta, 0.0)),
        ],
    )
}

#[test]
fn glass_sphere_inverts_the_background() {
    let s = lens_scene(1.5);
    let img = trace::render(&s, false).unwrap();
    write_png("glass-sphere-inverts.png", &s, &img);
    let (above, below) = (px(&s, &img, 32, 26), px(&s, &img, 32, 37));
    // Outside the ball the backdrop is upright; through it, inverted.
    assert_eq!(px(&s, &img, 32, 2), Rgb::new(1.0, 0.0, 0.0));
    assert_eq!(px(&s, &img, 32, 61), Rgb::new(0.0, 0.0, 1.0));
    assert!(above.z > 0.5 && above.x < 0.1, "above the centre sees blue: {above}");
    assert!(below.x > 0.5 && below.z < 0.1, "below the centre sees red: {below}");
    // Without the lens (η = 1) the view through the ball is upright.
    let s = lens_scene(1.0);
    let img = trace::render(&s, false).unwrap();
    assert!(px(&s, &img, 32, 26).x > 0.5 && px(&s, &img, 32, 37).z > 0.5);
}

/// An emissive checkerboard (white/dark) at z = `z` with a glass pane or ball in front.
fn checker_scene(z: f32, glass_part: (Object, Material)) -> Scene {
    let emissive = |name: &str, e: f32| Material {
        emission: Rgb::splat(e),
        ..matte(name, Rgb::ZERO, Rgb::ZERO)
    };
    let [white, dark] = checkerboard(z, 0.5 - 2.0 * z, 0.2 - 0.1 * z);
    scene(
        (96, 64),
        look(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, 30.0),
        vec![],
        vec![
            (object("white", white, 0), emissive("white", 0.9)),
            (object("dark", dark, 0), emissive("dark", 0.1)),
            glass_part,
        ],
    )
}

fn pane(roughness: f32) -> (Object, Material) {
    (
        object("pane", cuboid(Vec3::new(-1.0, -0.8, 0.0), Vec3::new(1.0, 0.8, 0.1)), 0),
        glass(1.5, roughness),
    )
}

/// Variance of the red channel over pixels `cols × rows`.
fn variance(s: &Scene, img: &[Rgb], cols: std::ops::Range<u32>, rows: std::ops::Range<u32>) -> f32 {
    let values: Vec<f32> = rows
        .flat_map(|r| cols.clone().map(move |c| (c, r)))
        .map(|(c, r)| px(s, img, c, r).x)
        .collect();
    let mean = values.iter().sum::<f32>() / values.len() as f32;
    values.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / values.len() as f32
}

#[test]
fn frosted_glass_with_zero_roughness_equals_clear_glass() {
    let frosted = |s: &Scene, frosted_samples| {
        let mut s = s.clone();
        s.trace.frosted_samples = frosted_samples;
        trace::render(&s, false).unwrap()
    };
    let s = checker_scene(-2.0, pane(0.0));
    let clear = frosted(&s, 1);
    write_png("pane-clear.png", &s, &clear);
    assert_eq!(frosted(&s, 16), clear);
    // The cone sampler itself converges to the clear direction.
    let s_tiny = checker_scene(-2.0, pane(1e-6));
    let tiny = frosted(&s_tiny, 8);
    let worst =
        tiny.iter().zip(&clear).map(|(a, b)| (*a - *b).abs().max_element()).fold(0.0, f32::max);
    assert!(worst <= ONE_LEVEL, "roughness 1e-6 differs from clear by {worst}");
    // A real roughness blurs the checkerboard behind the pane, and only there.
    let s_rough = checker_scene(-2.0, pane(0.25));
    let frosted = frosted(&s_rough, 32);
    write_png("pane-frosted.png", &s_rough, &frosted);
    let (v_clear, v_frosted) =
        (variance(&s, &clear, 36..60, 24..40), variance(&s, &frosted, 36..60, 24..40));
    assert!(v_frosted < 0.25 * v_clear, "variance behind the pane {v_frosted} vs clear {v_clear}");
    assert_eq!(px(&s, &frosted, 3, 3), px(&s, &clear, 3, 3), "outside the pane nothing changes");
}

#[test]
fn glass_sphere_in_front_of_a_checkerboard() {
    let ball = |eta| (object("ball", sphere(Vec3::ZERO, 1.0, 96, 48), 0), glass(eta, 0.0));
    let supersampled = |mut s: Scene| {
        s.trace.samples = 3;
        let img = trace::render(&s, false).unwrap();
        (s, img)
    };
    let (s, img) = supersampled(checker_scene(-8.0, ball(1.5)));
    write_png("glass-sphere-checkerboard.png", &s, &img);
    let (_, plain) = supersampled(checker_scene(-8.0, ball(1.0)));
    // Away from the ball the two images agree; through it the lens changes the view but
    // still shows both colours of the (shrunken, inverted) board.
    assert_eq!(px(&s, &img, 4, 4), px(&s, &plain, 4, 4));
    assert!(variance(&s, &img, 40..56, 24..40) > 0.01);
    let through: Vec<f32> = (40..56).map(|c| px(&s, &img, c, 32).x).collect();
    let straight: Vec<f32> = (40..56).map(|c| px(&s, &plain, c, 32).x).collect();
    assert_ne!(through, straight);
}

/// The tracer writing the default display stage's file codes as it goes (what `illum
/// render` does) gives the image the display stage makes of its intensities, byte for
/// byte; any other stage (gamma, a dither, halftoning) is left to the display stage.
#[test]
fn pixels_written_as_file_codes_are_the_display_stages_image() {
    let ball = (object("ball", sphere(Vec3::ZERO, 1.0, 48, 24), 0), glass(1.5, 0.0));
    let mut s = checker_scene(-8.0, ball);
    s.trace.samples = 2;
    let (w, h) = (s.image.width, s.image.height);
    let codes = illum::display::plain_codes(&s.display, w, h).unwrap().expect("default stage");
    let (coded, rays) = trace::render_piloted_as(&s, false, |_| {}, codes).unwrap();
    let (traced, rays_again) = trace::render_counted(&s, false).unwrap();
    let want = illum::display::apply(&s.display, w, h, &traced).unwrap();
    assert_eq!(coded.into_flattened(), want.data);
    assert_eq!(rays, rays_again);
    assert!(want.data.iter().any(|&c| c > 0) && want.data.iter().any(|&c| c < 255));
    for change in
        ["transfer = \"gamma\"\ngamma = 2.2", "method = \"ordered\"", "method = \"halftone\""]
    {
        let mut other = s.clone();
        other.display = toml::from_str(change).unwrap();
        let codes = illum::display::plain_codes(&other.display, w, h).unwrap();
        assert!(codes.is_none(), "{change}: not the default stage");
    }
}

/// A mirror quad at z = 0 facing the camera; an emissive wall behind the camera.
fn mirror_scene(mirror: Material, emission: f32) -> Scene {
    let wall = quad(
        Vec3::new(-50.0, -50.0, 10.0),
        Vec3::new(-50.0, 50.0, 10.0),
        Vec3::new(50.0, 50.0, 10.0),
        Vec3::new(50.0, -50.0, 10.0),
    );
    let glass = quad(
        Vec3::new(-9.0, -9.0, 0.0),
        Vec3::new(9.0, -9.0, 0.0),
        Vec3::new(9.0, 9.0, 0.0),
        Vec3::new(-9.0, 9.0, 0.0),
    );
    let light = Material { emission: Rgb::splat(emission), ..matte("wall", Rgb::ZERO, Rgb::ZERO) };
    scene(
        (48, 32),
        look(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 90.0),
        vec![],
        vec![(object("wall", wall, 0), light), (object("mirror", glass, 0), mirror)],
    )
}

#[test]
fn mirror_reflection_weighted_by_fresnel() {
    let black = SurfaceColour::PerChannel { k_a: Rgb::ZERO, k_d: Rgb::ZERO, k_s: Rgb::ZERO };
    let mirror = |k_r: f32, fresnel: bool, eta: f32| Material {
        k_r: Rgb::splat(k_r),
        fresnel,
        eta,
        ..Material::new("mirror", black, 1.0)
    };
    let e = 5.0;
    for (m, w) in [
        (mirror(0.5, false, 1.0), (|_| 0.5) as fn(f32) -> f32),
        (mirror(1.0, true, 1.5), |c| fresnel::dielectric(c, 1.0, 1.5)),
        (mirror(0.9, true, 1.0), |c| 0.9 + 0.1 * (1.0 - c).powi(5)),
    ] {
        let s = mirror_scene(m, e);
        let img = trace::render(&s, false).unwrap();
        for (col, row) in [(24, 16), (40, 8), (2, 30), (0, 0)] {
            let cos = pixel_ray(&s, col, row).dir.dot(-Vec3::Z);
            let (got, expected) = (px(&s, &img, col, row).x, w(cos) * e);
            assert!((got - expected).abs() < 1e-4 * e, "pixel {col},{row}: {got} vs {expected}");
        }
        // Reflection grows toward grazing (the corner pixel is the most oblique).
        assert!(px(&s, &img, 0, 0).x >= px(&s, &img, 24, 16).x);
        let mut local = s.clone();
        local.trace.max_depth = 0;
        let local_only = trace::render(&local, false).unwrap();
        assert_eq!(px(&s, &local_only, 24, 16), Rgb::ZERO);
    }
}

#[test]
fn transparency_blend_and_transparent_shadows() {
    // One crossing of a k_t = 0.6 sheet (η = 1) in front of an emissive wall.
    let sheet_colour =
        SurfaceColour::PerChannel { k_a: Rgb::splat(0.2), k_d: Rgb::ZERO, k_s: Rgb::ZERO };
    let t_f = Rgb::new(1.0, 0.5, 0.0);
    let sheet = Material {
        k_t: 0.6,
        t_f,
        model: ReflectionModel::AmbientDiffuse,
        ..Material::new("sheet", sheet_colour, 1.0)
    };
    let mut s = mirror_scene(sheet.clone(), 2.0);
    s.objects[0].mesh.transform(glam::Mat4::from_translation(Vec3::new(0.0, 0.0, -20.0)));
    let img = trace::render(&s, false).unwrap();
    let expected = 0.4 * Rgb::splat(0.2) + 0.6 * t_f * 2.0;
    assert!(close(px(&s, &img, 24, 16), expected, 1e-5), "{} vs {expected}", px(&s, &img, 24, 16));
    // The same sheet between a light and the floor passes k_t · mean(t_f) of the light.
    let mut s = shadow_scene(point_light(Vec3::new(0.0, 5.0, 0.0), 0.8));
    s.objects[1].mesh = quad(
        Vec3::new(-1.0, 1.5, 1.0),
        Vec3::new(1.0, 1.5, 1.0),
        Vec3::new(1.0, 1.5, -1.0),
        Vec3::new(-1.0, 1.5, -1.0),
    );
    s.materials[1] = sheet;
    let img = trace::render(&s, false).unwrap();
    let (col, row, p) = floor_pixel(&s, Vec3::new(0.2, 0.0, 0.1));
    let floor = &s.materials[0];
    let (ambient, direct) = (
        floor.k_a * s.illumination.i_a,
        s.illumination.eval(floor, p, Vec3::Y, Vec3::Y) - floor.k_a,
    );
    let expected = ambient + 0.6 * 0.5 * direct;
    assert!(
        close(px(&s, &img, col, row), expected, ONE_LEVEL),
        "{} vs {expected}",
        px(&s, &img, col, row)
    );
}

#[test]
fn rays_are_counted() {
    let floor = quad(
        Vec3::new(-50.0, 0.0, 50.0),
        Vec3::new(50.0, 0.0, 50.0),
        Vec3::new(50.0, 0.0, -50.0),
        Vec3::new(-50.0, 0.0, -50.0),
    );
    let s = scene(
        (20, 10),
        look(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 0.0, -1.0), 40.0),
        vec![point_light(Vec3::new(0.0, 3.0, 0.0), 1.0)],
        vec![(object("floor", floor, 0), matte("f", Rgb::ONE, Rgb::ZERO))],
    );
    for n in [1u32, 3] {
        let mut s = s.clone();
        s.trace.samples = n;
        let (img, counts) = trace::render_counted(&s, false).unwrap();
        assert_eq!(img.len(), 200);
        assert_eq!(counts.primary, 200 * (n * n) as u64);
        assert_eq!(counts.shadow, counts.primary, "every sample hits the lit floor");
        assert_eq!(counts.secondary, 0);
    }
    let mut s = s.clone();
    (s.image.width, s.image.height) = (40, 30);
    let bench = trace::bench_rays(&s).unwrap();
    assert_eq!((bench.rays.primary, bench.rays.shadow), (1200, 1200));
    assert!(bench.seconds > 0.0 && bench.primary_shadow_per_second() > 0.0);
}

#[test]
fn bad_values_are_clear_errors() {
    let base = shadow_scene(point_light(Vec3::Y, 1.0));
    let err = |s: &Scene| trace::render(s, false).unwrap_err().to_string();
    let mut s = base.clone();
    s.materials[1].eta = 0.0;
    assert_eq!(err(&s), "material 'ball': eta: must be in (0, inf), got 0");
    s.materials[1].eta = -1.5;
    assert!(err(&s).contains("eta: must be in (0, inf), got -1.5"), "{}", err(&s));
    let mut s = base.clone();
    s.materials[0].k_t = 1.5;
    assert_eq!(err(&s), "material 'floor': kt: must be in [0, 1], got 1.5");
    s.materials[0].k_t = -0.1;
    assert!(err(&s).contains("got -0.1"));
    let mut deep = base.clone();
    deep.trace.max_depth = TraceSettings::MAX_DEPTHS.end() + 1;
    assert_eq!(err(&deep), "trace.max_depth: must be in 0..=64, got 65");
    deep.trace.max_depth = *TraceSettings::MAX_DEPTHS.end();
    assert!(trace::render(&deep, false).is_ok());
    for samples in [0, 17] {
        let mut s = base.clone();
        s.trace.samples = samples;
        assert_eq!(err(&s), format!("trace.samples: must be in 1..=16, got {samples}"));
    }
    let mut s = base.clone();
    s.objects[0].material = 7;
    assert!(err(&s).contains("object 'floor': material index 7 out of range"));
}

#[test]
fn tracer_agrees_with_the_rasterizer_pixel_for_pixel() {
    // One lit sphere, nothing to cast shadows: both renderers evaluate the same model with
    // Phong-interpolated normals at the same pixel centres.
    let light = point_light(Vec3::new(3.0, 4.0, 5.0), 0.9).with_shadow(ShadowSettings::default());
    let colour = SurfaceColour::PerChannel {
        k_a: Rgb::new(0.1, 0.05, 0.05),
        k_d: Rgb::new(0.7, 0.4, 0.2),
        k_s: Rgb::splat(0.3),
    };
    let ball = object("ball", sphere(Vec3::new(0.2, 0.1, 0.0), 1.0, 64, 32), 0);
    let s = scene(
        (120, 90),
        look(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO, 40.0),
        vec![light],
        vec![(ball, Material::new("plastic", colour, 20.0))],
    );
    let traced = trace::render(&s, false).unwrap();
    let raster = crate::common::frame(&s);
    let (mut inside, mut edge_mismatch) = (0, 0);
    for row in 0..90 {
        for col in 0..120 {
            let ray = pixel_ray(&s, col, row);
            let (a, b) = (px(&s, &traced, col, row), raster.at(col, row));
            let centre = Vec3::new(0.2, 0.1, 0.0);
            if hit_sphere(&ray, centre, 0.97).is_some() {
                assert!(close(a, b, 2.0 * ONE_LEVEL), "pixel {col},{row}: traced {a} raster {b}");
                inside += 1;
            } else if hit_sphere(&ray, centre, 1.03).is_none() {
                assert_eq!((a, b), (Rgb::ZERO, Rgb::ZERO), "pixel {col},{row}: background");
            } else if !close(a, b, 2.0 * ONE_LEVEL) {
                edge_mismatch += 1;
            }
        }
    }
    assert!(inside > 1500, "{inside}");
    assert!(edge_mismatch < inside / 10, "{edge_mismatch} silhouette pixels differ");
}

#[test]
fn shadow_origin_is_lifted_onto_the_smooth_sphere() {
    use illum::trace::world::lift_to_smooth;
    // Off the facet, toward the sphere the vertex normals describe: closer to it than the
    // facet, and outward (the facet lies inside the sphere).
    for (segments, rings) in [(12, 6), (64, 32)] {
        let m = sphere(Vec3::ZERO, 1.0, segments, rings);
        for (k, tri) in m.triangles.iter().enumerate() {
            let corners = tri.map(|i| m.positions[i as usize]);
            let normals = tri.map(|i| m.normals[i as usize]);
            let b = [0.2 + 0.01 * (k % 7) as f32, 0.5, 0.3 - 0.01 * (k % 7) as f32];
            let p = b[0] * corners[0] + b[1] * corners[1] + b[2] * corners[2];
            let lifted = lift_to_smooth(p, corners, normals, b);
            let (sag, err) = (1.0 - p.length(), (lifted.length() - 1.0).abs());
            assert!(sag > 0.0 && lifted.length() > p.length(), "{p} -> {lifted}");
            assert!(err < sag, "{segments}x{rings}: {p} -> {lifted}");
        }
    }
    // A flat patch (equal normals) is not moved.
    let flat = [Vec3::ZERO, Vec3::X, Vec3::Z];
    let p = Vec3::new(0.2, 0.0, 0.3);
    assert_eq!(lift_to_smooth(p, flat, [Vec3::Y; 3], [0.5, 0.2, 0.3]), p);
}

// ---------------------------------------------------------------- watertight triangles

/// The triangles of a mesh, as the tracer stores them.
fn triangles_of(m: &illum::mesh::Mesh) -> Vec<Triangle> {
    m.triangles
        .iter()
        .map(|t| t.map(|i| m.positions[i as usize]))
        .map(|[a, b, c]| Triangle::new(a, b, c))
        .collect()
}

/// How deep the ray's line passes inside the origin-centred sphere of radius `r` (closed
/// form: `r` minus the distance from the centre to the line); negative if it misses.
fn sphere_margin(ray: &Ray, r: f32) -> f32 {
    let b = ray.origin.dot(ray.dir);
    let nearest = (ray.origin.length_squared() - b * b).max(0.0).sqrt();
    r - nearest
}

/// The new user's scene (issue 10 §3): a UV sphere of 1024 × 512 segments, eye at
/// (0, 0, 5), fov 30°. The centre row and column of an odd-sized image pass exactly
/// through the meridians' shared edges and the poles' shared vertex; with
/// Möller–Trumbore and a 1e-6 barycentric slack 64 of those pixels fell through the
/// cracks. Every camera ray that hits the analytic sphere by more than the tessellation's
/// sagitta must hit the mesh.
#[test]
fn uv_sphere_has_no_cracks_along_shared_edges() {
    let (segments, rings) = (1024, 512);
    let mesh = illum::mesh::primitives::uv_sphere(segments, rings);
    let bvh = Bvh::build(&triangles_of(&mesh));
    let s = scene((201, 201), look(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 30.0), vec![], vec![]);
    let camera = trace::camera::PrimaryRays::new(&s.camera, 201, 201);
    // The mesh lies inside the sphere by at most 1 − cos(π/rings) (the rings' chord) plus
    // as much between meridians: 1e-4 is far above both (≈ 2e-5 each).
    let margin = 1e-4;
    let (mut inside, mut misses) = (0, Vec::new());
    for row in 0..201 {
        for col in 0..201 {
            let (ray, t_min, t_max) = camera.ray(col as f32 + 0.5, row as f32 + 0.5);
            if sphere_margin(&ray, 1.0) <= margin {
                continue;
            }
            inside += 1;
            if bvh.nearest(&ray, t_min, t_max).is_none() {
                misses.push((col, row));
            }
        }
    }
    assert!(inside > 5000, "{inside}");
    assert!(misses.is_empty(), "{} of {inside} rays missed: {misses:?}", misses.len());
}

/// Rays exactly through a shared vertex or a point of a shared edge of a closed mesh.
fn edge_and_vertex_points(m: &illum::mesh::Mesh) -> Vec<(Vec3, Vec3)> {
    let mut out = Vec::new();
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        out.extend([(a, b), (b, c), (c, a)]);
    }
    out
}

/// A mesh's triangles, BVH and [`edge_and_vertex_points`].
type ClosedMesh = (Vec<Triangle>, Bvh, Vec<(Vec3, Vec3)>);

/// The closed meshes of the property test, built once: an icosphere, a cube, and a fine UV
/// sphere whose triangles are small enough (≈ 0.006) that a barycentric slack of 1e-6 is
/// below the rounding of coordinates near 1.
fn closed_meshes() -> &'static [ClosedMesh] {
    static MESHES: std::sync::OnceLock<Vec<ClosedMesh>> = std::sync::OnceLock::new();
    MESHES.get_or_init(|| {
        use illum::mesh::primitives::{cube, icosphere, uv_sphere};
        [icosphere(3), cube(), uv_sphere(512, 256)]
            .into_iter()
            .map(|m| {
                let tris = triangles_of(&m);
                let bvh = Bvh::build(&tris);
                (tris, bvh, edge_and_vertex_points(&m))
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    /// Rays from a random point inside a closed mesh (an icosphere, a cube, a UV sphere) in
    /// a random direction always hit it, also when aimed exactly at a shared vertex or at
    /// a point of a shared edge.
    #[test]
    fn rays_from_inside_a_closed_mesh_never_miss(
        which in 0usize..3,
        rays in prop::collection::vec(
            (arb_vec(0.5), arb_vec(1.0), any::<prop::sample::Index>(), 0.0f32..=1.0, 0usize..3),
            32,
        ),
    ) {
        let (tris, bvh, edges) = &closed_meshes()[which];
        for (inside, dir, edge, along, aim) in rays {
            let (p, q) = edges[edge.index(edges.len())];
            // Inside: |x| < 0.45 on each axis, so |x| < 0.78 (the cube is [-1, 1]³, the
            // spheres have radius 1).
            let origin = inside * 0.9;
            let targets = [dir, p - origin, p + along * (q - p) - origin];
            let d = targets[aim];
            if d.length() < 1e-3 { continue; }
            let ray = Ray::new(origin, d);
            prop_assert!(bvh.nearest(&ray, 0.0, f32::INFINITY).is_some(), "mesh {} ray {:?} missed", which, ray);
            // The triangle test alone, without the BVH (too slow on the fine sphere).
            if tris.len() < 10_000 {
                let (o, d) = (origin.into(), ray.dir.into());
                prop_assert!(tris.iter().any(|t| t.intersect(o, d, 0.0, f32::INFINITY).is_some()));
            }
        }
    }
}

/// The pilot that estimates a ray-traced image's time traces one pixel of every 16 × 16
/// block (partial blocks at the edges count), is reported once before the image, and
/// leaves the image as the plain render makes it.
#[test]
fn the_pilot_samples_one_pixel_a_block_and_leaves_the_image_alone() {
    let colour = SurfaceColour::PerChannel {
        k_a: Rgb::splat(0.1),
        k_d: Rgb::splat(0.7),
        k_s: Rgb::splat(0.2),
    };
    let m = Material::new("grey", colour, 20.0);
    let s = scene(
        (50, 33),
        look(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO, 40.0),
        vec![point_light(Vec3::new(3.0, 4.0, 5.0), 0.9)],
        vec![(object("ball", sphere(Vec3::ZERO, 1.0, 32, 16), 0), m)],
    );
    let mut pilots = Vec::new();
    let (img, _) = trace::render_piloted(&s, false, |p| pilots.push(p)).unwrap();
    assert_eq!(pilots.len(), 1);
    let p = pilots[0];
    assert_eq!((p.pixels, p.of), (4 * 3, 50 * 33));
    assert!(p.seconds > 0.0);
    assert_eq!(p.estimate_seconds(), p.seconds * (50.0 * 33.0) / 12.0);
    assert_eq!(img, trace::render(&s, false).unwrap());
}
