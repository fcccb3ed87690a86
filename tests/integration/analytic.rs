//! Exact primitives in the ray tracer (`[trace] analytic`): the sphere's silhouette, its
//! normals, the ball lens and the critical angle against their closed forms; shadows
//! through exact shapes; the exact cylinder; and the image against a fine tessellation.

use glam::{DMat4, DVec3, Vec3};
use illum::lighting::Rgb;
use illum::output::{save, Image8};
use illum::scene::{parse, Format, Scene};
use illum::trace::camera::PrimaryRays;
use illum::trace::{self, Ray, Tracer};
use std::path::{Path, PathBuf};

/// A scene from TOML text (the tracer renders it).
fn scene(text: &str) -> Scene {
    let text = format!("[render]\nrenderer = \"raytrace\"\n{text}");
    parse(&text, Path::new("analytic.toml"), Format::Toml).unwrap()
}

/// One sphere (a coarse mesh, 8 × 4: only the exact shape can pass these tests) with the
/// transform keys `placement`, material `m`.
fn one_sphere(placement: &str, material: &str) -> String {
    format!(
        "[[objects]]\nprimitive = \"sphere\"\nsegments = 8\nrings = 4\nmaterial = \"m\"\n\
         {placement}\n[materials.m]\n{material}\n"
    )
}

/// `M⁻¹` of object 0 in f64 (of the f32 `M` the scene holds: that is the shape).
fn to_object(s: &Scene) -> DMat4 {
    s.objects[0].analytic.expect("the sphere is exact").to_world.as_dmat4().inverse()
}

/// The distance, in object space, from the unit sphere's centre to the line of `ray`,
/// in f64 from the ray's own f32 origin and direction.
fn line_distance(m_inv: &DMat4, ray: &Ray) -> f64 {
    let o = m_inv.transform_point3(ray.origin.as_dvec3());
    let d = m_inv.transform_vector3(ray.dir.as_dvec3());
    (o - o.dot(d) / d.dot(d) * d).length()
}

/// Rays whose line passes within this of the tangent (relative, in object space: four
/// ULPs of 1) are not classified; every other ray must hit iff the line passes inside.
const TANGENT: f64 = 4.0 * f32::EPSILON as f64;

/// Grazing rays: in object space perpendicular to a radius at distance `1 + δ`, for
/// azimuths around the sphere and `δ` a few ULPs to a few hundred either side; placed in
/// the world by `M`.
fn grazing_rays(m: &glam::Mat4) -> Vec<Ray> {
    let mut rays = Vec::new();
    for k in 0..48 {
        let a = k as f32 * 0.37;
        let radial = Vec3::new(a.cos() * 0.8, a.sin(), (a * 1.7).cos() * 0.6).normalize();
        let across = radial.any_orthogonal_vector().normalize();
        for delta in [-3e-5f32, -6e-6, -1.5e-6, 1.5e-6, 6e-6, 3e-5] {
            let foot = (1.0 + delta) * radial;
            let origin = m.transform_point3(foot - 5.0 * across);
            rays.push(Ray::new(origin, m.transform_vector3(across)));
        }
    }
    rays
}

#[test]
fn sphere_silhouette_and_normals_are_the_closed_forms_to_float_precision() {
    let camera = "[camera]\neye = [0.2, 0.1, 4]\ntarget = [0.3, -0.2, 0.1]\nfov_y = 35\n\
                  [image]\nwidth = 96\nheight = 96\n";
    let placements = [
        "translate = [0.3, -0.2, 0.1]\nscale = 0.7",
        "translate = [0.3, -0.2, 0.1]\nscale = [0.9, 0.5, 0.7]\nrotate = [20, 30, 40]",
        // Mirrored: the normal by M⁻ᵀ still points outward (the ray enters).
        "translate = [0.3, -0.2, 0.1]\nscale = [-0.9, 0.5, 0.7]\nrotate = [20, 30, 40]",
    ];
    for placement in placements {
        let s = scene(&format!("{}{camera}", one_sphere(placement, "kd = 1")));
        let tracer = Tracer::new(&s).unwrap();
        let m_inv = to_object(&s);
        let rays = PrimaryRays::new(&s.camera, 96, 96);
        let pixels = (0..96 * 96).map(|i| rays.ray((i % 96) as f32 + 0.5, (i / 96) as f32 + 0.5).0);
        let m = s.objects[0].analytic.unwrap().to_world;
        let (mut tested, mut hits, mut nearest) = (0, 0, f64::INFINITY);
        for ray in pixels.chain(grazing_rays(&m)) {
            let l = line_distance(&m_inv, &ray);
            if (l - 1.0).abs() < TANGENT {
                continue;
            }
            tested += 1;
            nearest = nearest.min((l - 1.0).abs());
            let at = tracer.interface(&ray);
            assert_eq!(at.is_some(), l < 1.0, "{placement}: line at {l} from the centre");
            let Some(at) = at else { continue };
            hits += 1;
            assert!(at.entering && at.triangle.is_none() && at.p_shadow == at.p);
            // On the surface, with the normal of the quadric's gradient `M⁻ᵀ M⁻¹ (p)`.
            let q = m_inv.transform_point3(at.p.as_dvec3());
            assert!((q.length() - 1.0).abs() < 1e-6, "{placement}: |M⁻¹ p| = {}", q.length());
            let n = m_inv.transpose().transform_vector3(q).normalize();
            let err = (at.n.as_dvec3() - n).length();
            assert!(err < 1e-6 && at.n == at.n_g, "{placement}: normal off by {err}");
        }
        assert!(hits > 1000 && tested - hits > 1000, "{placement}: {hits} of {tested}");
        assert!(nearest < 2e-6, "{placement}: no ray tested near the tangent ({nearest})");
    }
}

#[test]
fn a_round_sphere_has_the_normal_p_minus_c_over_r() {
    let (c, r) = (DVec3::new(-0.4, 0.25, 0.5), 1.3);
    let s = scene(&one_sphere("translate = [-0.4, 0.25, 0.5]\nscale = 1.3", "kd = 1"));
    let tracer = Tracer::new(&s).unwrap();
    for k in 0..200 {
        let a = k as f32 * 0.61;
        let target = c.as_vec3() + 0.9 * Vec3::new(a.cos(), (a * 0.3).sin(), a.sin());
        let origin = Vec3::new(3.0 * (a * 1.3).sin(), 2.0, 4.0);
        let at = tracer.interface(&Ray::new(origin, target - origin)).expect("aimed inside");
        let exact = (at.p.as_dvec3() - c) / r;
        assert!((exact.length() - 1.0).abs() < 1e-6, "|p − c| = {}", exact.length() * r);
        assert!((at.n.as_dvec3() - exact).length() < 1e-6, "{} vs {exact}", at.n);
    }
}

/// A glass sphere of radius `r` and index `eta` at `translate`, and its tracer's scene;
/// `exact` selects `[trace] analytic`.
fn glass_ball(r: f64, eta: f64, translate: [f64; 3], exact: bool) -> Scene {
    let [x, y, z] = translate;
    let placement = format!(
        "translate = [{x}, {y}, {z}]\nscale = {r}\nsegments = 128\nrings = 64\n\
         [trace]\nanalytic = {exact}"
    );
    let text = one_sphere(&placement, &format!("kd = 0\nkt = 1\neta = {eta}"));
    scene(&text.replace("segments = 8\nrings = 4\n", ""))
}

/// A ray parallel to the axis at height `h` through the ball: where it crosses the axis
/// after it (a distance from the centre; its direction is −z), the chord it runs inside,
/// and its deviation from the axis on leaving.
///
/// The rays leave each surface from 256 ULPs off it ([`illum::trace::ray::offset_origin`]),
/// almost along the normal: the exit and entry points are taken back onto the sphere of
/// radius `r` radially, so that the offset does not shift the line (by 3e-6 here).
fn lens_crossing(s: &Scene, centre: DVec3, r: f64, h: f64) -> Lens {
    let tracer = Tracer::new(s).unwrap();
    let start = centre + DVec3::new(0.0, h, 5.0);
    let path = tracer.refraction_path(Ray::new(start.as_vec3(), -Vec3::Z), 4);
    assert_eq!(path.len(), 3, "in, through and out of the ball: {path:?}");
    let (inside, out) = (path[1], path[2]);
    let on_ball = |p: Vec3| (p.as_dvec3() - centre) * r / (p.as_dvec3() - centre).length();
    let (o, d) = (on_ball(out.origin), out.dir.as_dvec3());
    let t = -o.y / d.y;
    Lens {
        crossing: (o + t * d).z.abs(),
        chord: (o - on_ball(inside.origin)).length(),
        deviation: (-d.y).atan2(-d.z),
    }
}

/// What [`lens_crossing`] measures, or [`exact_lens`] gives.
#[derive(Debug)]
struct Lens {
    crossing: f64,
    chord: f64,
    deviation: f64,
}

/// The exact path of a ray at height `h` through a ball of radius `r`, index `eta`: it
/// meets the surface at `θ₁ = asin(h/r)`, runs inside at `θ₂ = asin(sin θ₁ / η)` (a chord
/// of `2 r cos θ₂`), leaves at `θ₁` again, deviated by `δ = 2(θ₁ − θ₂)`, on a line at
/// distance `h` from the centre: it crosses the axis at `h / sin δ`.
fn exact_lens(r: f64, eta: f64, h: f64) -> Lens {
    let theta_1 = (h / r).asin();
    let theta_2 = (theta_1.sin() / eta).asin();
    let deviation = 2.0 * (theta_1 - theta_2);
    Lens { crossing: h / deviation.sin(), chord: 2.0 * r * theta_2.cos(), deviation }
}

/// The tolerance of the exit direction, radians. Its f32 rounding is a few 1e-7 over two
/// refractions; the ray inside starts 256 ULPs of its coordinates inside the surface
/// ([`illum::trace::ray::offset_origin`], 3e-5 of the radius here), which turns the
/// exit normal by up to about 1e-6 (seen: 1.3e-7 to 9e-7).
const ANGLE: f64 = 3e-6;

#[test]
fn ball_lens_focuses_at_the_closed_form_distance() {
    let r = 0.8;
    for eta in [1.5, 1.8] {
        let s = glass_ball(r, eta, [0.0; 3], true);
        for h in [0.05, 0.2, 0.4, 0.6].map(|f| f * r) {
            let (got, exact) = (lens_crossing(&s, DVec3::ZERO, r, h), exact_lens(r, eta, h));
            let angle = (got.deviation - exact.deviation).abs();
            // The crossing's relative error is the angle's over sin δ (δ ≥ 0.03 here).
            let crossing = (got.crossing / exact.crossing - 1.0).abs();
            assert!(angle < ANGLE, "η {eta}, h {h}: {got:?} vs {exact:?}");
            assert!(
                crossing < ANGLE / exact.deviation.sin(),
                "η {eta}, h {h}: {got:?} vs {exact:?}"
            );
            // The chord: seen within 1.0e-6 of 2 r cos θ₂.
            assert!((got.chord - exact.chord).abs() < 5e-6, "η {eta}, h {h}: {got:?}");
        }
        // Paraxial: EFL = η R / (2(η − 1)) from the centre, BFD = EFL − R from the back
        // surface. At h = R/1000 the spherical aberration is under 1e-6 of it; seen within
        // 1e-5, the tolerance 5e-5.
        let efl = eta * r / (2.0 * (eta - 1.0));
        let d = lens_crossing(&s, DVec3::ZERO, r, r / 1000.0).crossing;
        let tolerance = 5e-5;
        assert!((d / efl - 1.0).abs() < tolerance, "η {eta}: EFL {d} vs {efl}");
        let bfd = (d - r, efl - r);
        assert!((bfd.0 / bfd.1 - 1.0).abs() < tolerance * efl / bfd.1, "η {eta}: BFD {bfd:?}");
        // The 128 × 64 tessellation, its normals interpolated, is not within it (seen:
        // 2.7e-5 rad off at η = 1.5).
        let tessellated = glass_ball(r, eta, [0.0; 3], false);
        let got = lens_crossing(&tessellated, DVec3::ZERO, r, 0.2 * r);
        let exact = exact_lens(r, eta, 0.2 * r);
        assert!((got.deviation - exact.deviation).abs() > 3.0 * ANGLE, "{got:?}");
    }
}

#[test]
fn a_ball_far_from_the_origin_is_crossed_to_its_far_side() {
    // Secondary rays start 256 ULPs of their coordinates off the surface: far from the
    // origin that is still far above the intersection's rounding, so the ray inside the
    // ball finds the far side, not the surface it left. (The offset is 2e-3 of the radius
    // here, and it shifts the path: seen, chords within 1e-5 and exit directions within
    // 2e-4 rad; the tolerances are 1e-4 and 1e-3.)
    let (r, eta, centre) = (0.5, 1.5, [60.0, -25.0, 40.0]);
    let s = glass_ball(r, eta, centre, true);
    let c = DVec3::from_array(centre);
    for h in [0.1, 0.3, 0.6].map(|f| f * r) {
        let (got, exact) = (lens_crossing(&s, c, r, h), exact_lens(r, eta, h));
        let angle = (got.deviation - exact.deviation).abs();
        assert!((got.chord / exact.chord - 1.0).abs() < 1e-4, "h {h}: {got:?} vs {exact:?}");
        assert!(angle < 1e-3, "h {h}: {got:?} vs {exact:?}");
    }
}

#[test]
fn total_internal_reflection_begins_at_the_critical_angle() {
    for eta in [1.5f32, 1.8] {
        let s = glass_ball(1.0, eta as f64, [0.0; 3], true);
        let tracer = Tracer::new(&s).unwrap();
        // A ray inside at height `h` from the centre, parallel to z, meets the surface at
        // `sin θ = h`; the critical angle is `asin(1/η)`.
        for (factor, escapes) in [(1.0 - 1e-5, true), (1.0 + 1e-5, false)] {
            let h = factor / eta;
            let path = tracer.refraction_path(Ray::new(Vec3::new(0.0, h, 0.0), Vec3::Z), 2);
            let (p, dir) = (path[1].origin, path[1].dir);
            let n = p.normalize();
            let cos_i = (1.0 - h * h).sqrt();
            if escapes {
                // Snell: sin θ_t = η sin θ, so cos θ_t = √(1 − η² h²), near grazing.
                let cos_t = (1.0 - (eta * h) * (eta * h)).sqrt();
                assert!(dir.dot(n) > 0.0, "η {eta}: below θ_c the ray leaves: {dir}");
                assert!((dir.dot(n) - cos_t).abs() < 2e-4, "η {eta}: cos θ_t {}", dir.dot(n));
            } else {
                let mirror = Vec3::Z - 2.0 * Vec3::Z.dot(n) * n;
                assert!(dir.dot(n) < 0.0, "η {eta}: beyond θ_c it stays inside: {dir}");
                assert!((dir - mirror).length() < 1e-5 && (-dir.dot(n) - cos_i).abs() < 1e-5);
            }
        }
    }
}

/// The floor point under a light at `[4, 5, 0]` whose shadow ray runs through the centre
/// of the sphere `sphere` at `[0, 1, 0]` (radius 0.5), seen by the centre pixel of a 9 × 9
/// image from above; no ambient light.
fn shadowed_floor(sphere: &str, analytic: bool) -> f32 {
    let text = format!(
        "[[objects]]\nprimitive = \"plane\"\nscale = 4\nmaterial = \"floor\"\n{sphere}\n\
         [camera]\neye = [-1, 6, 0]\ntarget = [-1, 0, 0]\nup = [0, 0, 1]\nfov_y = 20\n\
         [image]\nwidth = 9\nheight = 9\n[trace]\nanalytic = {analytic}\n\
         [[lights]]\ntype = \"point\"\nposition = [4, 5, 0]\nshadows = true\n\
         [materials.floor]\nkd = 1\nks = 0\n\
         [materials.glass]\nkd = 0\nkt = 0.9\neta = 1.5\n\
         [materials.matte]\nkd = 0.5\n"
    );
    let s = scene(&text);
    trace::render(&s, false).unwrap()[4 * 9 + 4].x
}

#[test]
fn exact_shapes_cast_shadows_by_the_transparency_rule() {
    let ball = |m: &str| {
        format!("[[objects]]\nprimitive = \"sphere\"\ntranslate = [0, 1, 0]\nscale = 0.5\nrotate = [11, 7, 0]\nmaterial = \"{m}\"")
    };
    let cylinder = |m: &str| {
        format!("[[objects]]\nprimitive = \"cylinder\"\ntranslate = [0, 1, 0]\nscale = 0.5\nrotate = [0, 7, 45]\nmaterial = \"{m}\"")
    };
    let lit = shadowed_floor("", true);
    // N·L = 5/√50 on the floor, k_d = 1, I_l = 1.
    assert!((lit - 5.0 / 50f32.sqrt()).abs() < 1e-6, "unshadowed floor: {lit}");
    for analytic in [true, false] {
        for shape in [ball as fn(&str) -> String, cylinder] {
            assert_eq!(shadowed_floor(&shape("matte"), analytic), 0.0, "an opaque occluder");
            // Two crossings of k_t · mean(t_f) = 0.9 each.
            let through = shadowed_floor(&shape("glass"), analytic) / lit;
            assert!((through - 0.81).abs() < 1e-5, "analytic {analytic}: {through}");
        }
    }
    let off = ball("matte").replace("material", "cast_shadows = false\nmaterial");
    assert_eq!(shadowed_floor(&off, true), lit, "cast_shadows = false");
}

#[test]
fn exact_cylinder_side_and_caps() {
    let placement = "translate = [0.5, 0, 0]\nscale = [0.5, 1.5, 0.5]";
    for capped in [true, false] {
        let text = format!(
            "[[objects]]\nprimitive = \"cylinder\"\nsegments = 6\ncapped = {capped}\n{placement}\n"
        );
        let s = scene(&text);
        let tracer = Tracer::new(&s).unwrap();
        for k in 0..41 {
            let u = -1.05 + 2.1 * k as f32 / 40.0;
            // From the side, along −x: the side (radius 0.5 about x = 0.5), |y| ≤ 1.5.
            let (y, z) = (1.6 * u, 0.5 * u);
            let side = tracer.interface(&Ray::new(Vec3::new(3.0, y, z), -Vec3::X));
            let inside = y.abs() < 1.5 && z.abs() < 0.5;
            assert_eq!(side.is_some(), inside, "capped {capped}, side y {y} z {z}");
            if let Some(at) = side {
                let radial = Vec3::new(at.p.x - 0.5, 0.0, at.p.z);
                assert!((radial.length() - 0.5).abs() < 1e-6, "on the side: {}", at.p);
                assert!((at.n - radial / 0.5).length() < 1e-6, "radial normal: {}", at.n);
            }
            // From above, along −y: the top disc, only if capped; an uncapped tube lets
            // the ray through (parallel to the axis, it never meets the side).
            let x = 0.5 + 0.55 * u;
            let top = tracer.interface(&Ray::new(Vec3::new(x, 4.0, 0.1), -Vec3::Y));
            let on_disc = (x - 0.5).powi(2) + 0.01 < 0.25;
            assert_eq!(top.is_some(), capped && on_disc, "capped {capped}, top at x {x}");
            if let Some(at) = top {
                assert!(
                    at.p.y == 1.5 && (at.n - Vec3::Y).length() < 1e-6,
                    "disc: {} {}",
                    at.p,
                    at.n
                );
            }
        }
        // Over the rim: the line meets the infinite cylinder at y ≈ 1.67, above the side's
        // end, then falls through the top (y = 1.5 at x = 0.75) onto the disc, or inside
        // the open tube onto its far wall (x = 0, y = 1), from inside.
        let ray = Ray::new(Vec3::new(1.5, 2.0, 0.0), Vec3::new(-1.2, -0.8, 0.0));
        let at = tracer.interface(&ray).expect("through the top");
        match capped {
            true => assert!((at.p - Vec3::new(0.75, 1.5, 0.0)).length() < 1e-6, "{}", at.p),
            false => {
                assert!((at.p - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6, "{}", at.p);
                assert!(!at.entering && (at.n - Vec3::X).length() < 1e-6, "{}", at.n);
            }
        }
    }
}

/// The glass-sphere gallery scene at `size`, one sample a pixel, its sphere tessellated
/// `segments × rings` or exact.
fn gallery_glass(size: (u32, u32), mesh: Option<(u32, u32)>) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/glass-sphere.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let (segments, rings) = mesh.unwrap_or((128, 64));
    let text = text
        .replace("segments = 128, rings = 64", &format!("segments = {segments}, rings = {rings}"))
        .replace("samples = 3 ", "samples = 1 ")
        .replace("[trace]\n", &format!("[trace]\nanalytic = {}\n", mesh.is_none()));
    let mut s = parse(&text, &path, Format::Toml).unwrap();
    (s.image.width, s.image.height) = size;
    s
}

fn write_png(name: &str, s: &Scene, pixels: &[Rgb]) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("analytic");
    std::fs::create_dir_all(&dir).unwrap();
    let image = Image8::from_linear(s.image.width, s.image.height, pixels);
    save(&dir.join(name), &image).unwrap();
}

#[test]
fn the_exact_sphere_image_is_the_fine_tessellation_s() {
    // The gallery's glass ball (a lens: it magnifies every error of its normals) exact,
    // and as 512 × 256 quads. Tolerance: 99.9 % of the pixels within 3/255 in every
    // channel, and the mean difference under 0.1/255. The rest are single pixels on the
    // edges of the checkers the lens magnifies, where a ray bent 1e-4 rad more or less
    // (the facets' interpolated normals) lands on the other colour, red for cream
    // (seen: 6 of 19,200 at 160 × 120, at most 103/255).
    let size = (160, 120);
    let exact = gallery_glass(size, None);
    let fine = gallery_glass(size, Some((512, 256)));
    let a = trace::render(&exact, false).unwrap();
    let b = trace::render(&fine, false).unwrap();
    write_png("glass-exact.png", &exact, &a);
    write_png("glass-512x256.png", &fine, &b);
    let level = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round();
    let diff: Vec<f32> = (a.iter().zip(&b))
        .map(|(p, q)| (0..3).map(|c| (level(p[c]) - level(q[c])).abs()).fold(0.0, f32::max))
        .collect();
    let shown: Vec<Rgb> = diff.iter().map(|d| Rgb::splat(d / 32.0)).collect();
    write_png("glass-difference-x8.png", &exact, &shown);
    let within = diff.iter().filter(|&&d| d <= 3.0).count() as f32 / diff.len() as f32;
    let mean = diff.iter().sum::<f32>() / diff.len() as f32;
    let worst = diff.iter().copied().fold(0.0, f32::max);
    let at = diff.iter().position(|&d| d == worst).unwrap();
    let (col, row) = (at % size.0 as usize, at / size.0 as usize);
    let message = format!("{within} within 3/255, worst {worst} at ({col}, {row}), mean {mean}");
    assert!(within >= 0.999 && mean < 0.1, "{message}");
}

/// Six exact shapes: an ellipsoid, a capped cylinder and an open tube alone; a sphere cut
/// by a plane's triangles; two spheres that overlap each other.
const CROWD: &str = r#"
[[objects]]
primitive = "sphere"
scale = [0.5, 0.8, 0.6]
rotate = [20, 30, 0]
translate = [-2, 0, 0]
[[objects]]
primitive = "cylinder"
scale = [0.4, 0.7, 0.4]
rotate = [0, 0, 35]
translate = [2, 0, 0]
[[objects]]
primitive = "cylinder"
capped = false
scale = 0.5
translate = [0, 3, 0]
[[objects]]
primitive = "sphere"
scale = 0.6
translate = [0, -3, 0]
[[objects]]
primitive = "plane"
scale = 2
translate = [0, -3.2, 0]
[[objects]]
primitive = "sphere"
scale = 0.5
translate = [0, 0, 3]
[[objects]]
primitive = "sphere"
scale = 0.5
translate = [0.6, 0, 3]
"#;

/// A secondary ray that heads into an exact shape nothing else comes near is met by the
/// shape's own far side, without the rest of the world being tested
/// (`World::nearest_from`): over rays entering each shape of [`CROWD`] from every side
/// and rays reflected inside, the hit is the whole world's nearest, bit for bit; the lone
/// shapes are found alone (and their rays take the shortcut), the others are not.
#[test]
fn a_ray_into_a_lone_shape_finds_what_the_whole_world_finds() {
    let s = scene(CROWD);
    let tracer = Tracer::new(&s).unwrap();
    let world = &tracer.world;
    let alone = |object: usize| {
        (0..world.shapes.len() as u32)
            .find(|&slot| world.shapes.shape(slot).object as usize == object)
            .map(|slot| world.shapes.is_alone(slot))
            .expect("an exact shape")
    };
    let expected = [(0, true), (1, true), (2, true), (3, false), (5, false), (6, false)];
    for (object, lone) in expected {
        assert_eq!(alone(object), lone, "object {object} alone");
    }
    let mut rng = illum::trace::sampling::Pcg32::new(7, 11);
    let mut unit = || {
        let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - Vec3::ONE;
        v.normalize_or(Vec3::X)
    };
    let (mut checked, mut shortcuts) = (0, 0);
    for (object, lone) in expected {
        let centre = s.objects[object].analytic.unwrap().to_world.transform_point3(Vec3::ZERO);
        for _ in 0..400 {
            // From outside toward the shape's centre region, then into it, then reflected
            // off its inside (a ray that leaves is not one the shortcut takes).
            let from = centre + 3.0 * unit();
            let mut ray = Ray::new(from, (centre + 0.3 * unit() - from).normalize());
            for _ in 0..3 {
                let Some(at) = tracer.interface(&ray) else { break };
                if at.object != object {
                    break;
                }
                let d = unit();
                let inward = if (d.dot(at.n_g) < 0.0) == at.entering { d } else { -d };
                ray = at.spawn(inward);
                let want = world.nearest(&ray, 0.0, f32::INFINITY);
                assert_eq!(world.nearest_from(&at, &ray), want, "object {object}, {ray:?}");
                let slot = at.shape.expect("an exact shape's surface");
                shortcuts += world.shapes.nearest_inside(slot, &ray).is_some() as u32;
                assert!(lone || world.shapes.nearest_inside(slot, &ray).is_none());
                checked += 1;
            }
        }
    }
    assert!(checked > 3000 && shortcuts > 1200, "{checked} rays, {shortcuts} shortcuts");
}
