//! Each shading method checked at sample pixels against the lecture's formulas evaluated
//! independently here: at the exact surface point under the pixel centre (Phong), at the
//! polygon centroid with its face normal (flat), from interpolated vertex intensities
//! (Gouraud, perspective-correct and the lecture's screen-space recurrences); and fast
//! Phong against exact Phong with stated tolerances.

use crate::common;
use common::ray;
use glam::{Vec2, Vec3};
use illum::lighting::attenuation::Attenuation;
use illum::lighting::spot::{LightFrame, WarnSpot};
use illum::lighting::{Illumination, Light, Material, Rgb, Source};
use illum::mesh::{Mesh, NormalMode};
use illum::scene::{Camera, ImageSettings, Object, RenderSettings, Scene};
use illum::scene::{Interpolation, Shading};
use illum::shade::fast_phong::{FastPhongCounts, MIN_AREA};
use illum::shade::{render_into, FastPhongPath, ObjectStats, Request};

const TOL: f32 = 1.0 / 255.0;

/// The lecture's model, written out independently of the library:
/// `I = k_a I_a + Σ f(d_i) I_li [k_d (N·L_i) + k_s (N·H_i)^n_s]`, with Warn's `cos^p γ`.
fn formula(scene: &Scene, m: &Material, p: Vec3, n: Vec3) -> Rgb {
    let v = (scene.camera.eye - p).normalize();
    let mut i = m.k_a * scene.illumination.i_a;
    for light in &scene.illumination.lights {
        let i_l = light.intensity;
        let (l, f) = match &light.source {
            Source::Directional { direction } => (-*direction, 1.0),
            Source::Point { position, attenuation: a } => {
                let d = (*position - p).length();
                let f: f32 = (1.0 / (a.a0 + a.a1 * d + a.a2 * d * d)).min(1.0);
                ((*position - p) / d, f)
            }
            Source::Spot { position, attenuation: a, warn } => {
                let d = (*position - p).length();
                let f: f32 = (1.0 / (a.a0 + a.a1 * d + a.a2 * d * d)).min(1.0);
                // Warn's cos^p γ, defined in front of the light only (γ < 90°).
                let cos_gamma = (p - *position).normalize().dot(warn.frame.z);
                let spot = if cos_gamma > 0.0 { cos_gamma.powf(warn.exponent) } else { 0.0 };
                ((*position - p) / d, f * spot)
            }
        };
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 {
            continue;
        }
        let h = (l + v).normalize();
        i += f * i_l * (m.k_d * n_dot_l + m.k_s * n.dot(h).max(0.0).powf(m.n_s));
    }
    i
}

fn lights() -> Vec<Light> {
    vec![
        Light::point(
            Vec3::new(1.5, 2.0, 3.0),
            Rgb::new(0.9, 0.8, 0.7),
            Attenuation { a0: 1.0, a1: 0.05, a2: 0.02, clamp: true },
        ),
        Light::directional(Vec3::new(0.3, -0.2, -1.0).normalize(), Rgb::new(0.2, 0.3, 0.4)),
        Light::spot(
            Vec3::new(-2.0, 1.0, 2.5),
            Rgb::new(0.3, 0.3, 0.2),
            Attenuation { a0: 1.0, a1: 0.0, a2: 0.05, clamp: true },
            WarnSpot {
                frame: LightFrame::new(Vec3::new(2.0, -1.0, -2.5)),
                exponent: 6.0,
                cos_cone: None,
                flaps: None,
            },
        ),
    ]
}

fn scene_with(mesh: Mesh, width: u32, height: u32, eye: Vec3) -> Scene {
    let material = Material { k_s: Rgb::splat(0.5), n_s: 20.0, ..Material::default() };
    Scene {
        image: ImageSettings { width, height, background: Rgb::ZERO },
        camera: Camera { eye, target: Vec3::ZERO, ..Camera::default() },
        render: RenderSettings { fast_phong_max_angle: 30.0, ..RenderSettings::default() },
        illumination: Illumination {
            i_a: Rgb::splat(0.2),
            lights: lights(),
            form: Default::default(),
        },
        materials: vec![material],
        objects: vec![Object {
            cast_shadows: false,
            receive_shadows: false,
            ..Object::new("test", mesh, 0)
        }],
        ..Scene::default()
    }
}

/// A quad in the z = 0 plane with tilted vertex normals, so the methods differ.
fn quad() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let normals = [
        Vec3::new(-0.5, -0.4, 1.0),
        Vec3::new(0.6, -0.3, 1.0),
        Vec3::new(0.4, 0.5, 1.0),
        Vec3::new(-0.3, 0.6, 1.0),
    ]
    .map(|n| n.normalize())
    .to_vec();
    Mesh::from_polygons(positions, &[vec![0, 1, 2, 3]], Some(normals), NormalMode::Auto, false)
        .unwrap()
}

/// The nearest triangle hit: (triangle, barycentric weights, point).
fn hit(mesh: &Mesh, o: Vec3, d: Vec3) -> Option<(usize, Vec3, Vec3)> {
    let mut best: Option<(f32, usize, Vec3)> = None;
    for (k, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let dist = e2.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 || dist <= 0.0 {
            continue;
        }
        if best.is_none_or(|(bd, _, _)| dist < bd) {
            best = Some((dist, k, Vec3::new(1.0 - u - v, u, v)));
        }
    }
    best.map(|(dist, k, bary)| (k, bary, o + d * dist))
}

/// Sample pixels well inside a triangle (all weights ≥ `margin`).
fn samples(scene: &Scene, step: usize, margin: f32) -> Vec<(u32, u32, usize, Vec3, Vec3)> {
    let mesh = &scene.objects[0].mesh;
    let mut out = Vec::new();
    for row in (step / 2..scene.image.height as usize).step_by(step) {
        for col in (step / 2..scene.image.width as usize).step_by(step) {
            let (o, d) = ray(scene, col as u32, row as u32);
            if let Some((k, bary, p)) = hit(mesh, o, d) {
                if bary.min_element() >= margin {
                    out.push((col as u32, row as u32, k, bary, p));
                }
            }
        }
    }
    out
}

fn assert_close(got: Rgb, want: Rgb, what: &str) {
    let err = (got - want).abs().max_element();
    assert!(err <= TOL, "{what}: got {got}, want {want} (error {:.2}/255)", err * 255.0);
}

fn vertex_values<T: Copy>(mesh: &Mesh, k: usize, f: impl Fn(u32) -> T) -> [T; 3] {
    mesh.triangles[k].map(f)
}

#[test]
fn phong_matches_formula_at_exact_surface_point() {
    for (mesh, eye) in
        [(quad(), Vec3::new(0.3, 0.4, 3.2)), (sphere(24, 12), Vec3::new(0.5, 0.8, 3.5))]
    {
        let scene = scene_with(mesh, 120, 90, eye);
        let frame = common::frame_as(&scene, Shading::Phong);
        let (mesh, m) = (&scene.objects[0].mesh, &scene.materials[0]);
        let pts = samples(&scene, 5, 0.02);
        assert!(pts.len() > 40, "enough samples: {}", pts.len());
        for (col, row, k, bary, p) in pts {
            let n = vertex_values(mesh, k, |v| mesh.normals[v as usize]);
            let n = (n[0] * bary.x + n[1] * bary.y + n[2] * bary.z).normalize();
            assert_close(
                frame.at(col, row),
                formula(&scene, m, p, n),
                &format!("Phong at ({col}, {row})"),
            );
        }
    }
}

#[test]
fn gouraud_matches_interpolated_vertex_intensities() {
    for (mesh, eye) in
        [(quad(), Vec3::new(0.3, 0.4, 3.2)), (sphere(24, 12), Vec3::new(0.5, 0.8, 3.5))]
    {
        let scene = scene_with(mesh, 120, 90, eye);
        let frame = common::frame_as(&scene, Shading::Gouraud);
        let (mesh, m) = (&scene.objects[0].mesh, &scene.materials[0]);
        for (col, row, k, bary, _) in samples(&scene, 5, 0.02) {
            let i = vertex_values(mesh, k, |v| {
                formula(&scene, m, mesh.positions[v as usize], mesh.normals[v as usize])
            });
            // Perspective-correct interpolation = world-space barycentric weights.
            let want = i[0] * bary.x + i[1] * bary.y + i[2] * bary.z;
            assert_close(frame.at(col, row), want, &format!("Gouraud at ({col}, {row})"));
        }
    }
}

/// The lecture's two-step form over a convex polygon `p` with vertex values `i`: values
/// along the edges at the scanline, then along it.
fn scanline_gouraud<const N: usize>(p: [Vec2; N], i: [Rgb; N], x: f32, y: f32) -> Option<Rgb> {
    let mut hits = Vec::new();
    for (a, b) in (0..N).map(|k| (k, (k + 1) % N)) {
        let (y1, y2) = (p[a].y, p[b].y);
        if (y - y1) * (y - y2) > 0.0 || y1 == y2 {
            continue;
        }
        // I_4 = (y_4 − y_2)/(y_1 − y_2) I_1 + (y_1 − y_4)/(y_1 − y_2) I_2
        let i4 = i[a] * ((y - y2) / (y1 - y2)) + i[b] * ((y1 - y) / (y1 - y2));
        let x4 = p[a].x * ((y - y2) / (y1 - y2)) + p[b].x * ((y1 - y) / (y1 - y2));
        hits.push((x4, i4));
    }
    hits.sort_by(|a, b| a.0.total_cmp(&b.0));
    let ((x4, i4), (x5, i5)) = (*hits.first()?, *hits.last()?);
    if x < x4 || x > x5 || x5 == x4 {
        return None;
    }
    // I_p = (x_5 − x_p)/(x_5 − x_4) I_4 + (x_p − x_4)/(x_5 − x_4) I_5
    Some(i4 * ((x5 - x) / (x5 - x4)) + i5 * ((x - x4) / (x5 - x4)))
}

/// Screen-space Gouraud on a quad scans the whole polygon: the lecture's recurrences
/// along its four edges and the scan lines, not along each of its two triangles.
#[test]
fn screen_space_gouraud_matches_the_lectures_recurrences() {
    let mut scene = scene_with(quad(), 120, 90, Vec3::new(0.6, 0.9, 2.4));
    scene.render.interpolation = Interpolation::Screen;
    let frame = common::frame_as(&scene, Shading::Gouraud);
    let (mesh, m) = (&scene.objects[0].mesh, &scene.materials[0]);
    let vp = scene.camera.view_projection(120.0 / 90.0);
    let screen = |p: Vec3| {
        let c = vp * p.extend(1.0);
        Vec2::new((c.x / c.w * 0.5 + 0.5) * 120.0, (0.5 - c.y / c.w * 0.5) * 90.0)
    };
    let corners: [u32; 4] = mesh.polygon(0).try_into().unwrap();
    let p = corners.map(|v| screen(mesh.positions[v as usize]));
    let i =
        corners.map(|v| formula(&scene, m, mesh.positions[v as usize], mesh.normals[v as usize]));
    let mut checked = 0;
    for (col, row, _, _, _) in samples(&scene, 4, 0.03) {
        if let Some(want) = scanline_gouraud(p, i, col as f32 + 0.5, row as f32 + 0.5) {
            assert_close(frame.at(col, row), want, &format!("screen Gouraud at ({col}, {row})"));
            checked += 1;
        }
    }
    assert!(checked > 100, "checked {checked} pixels");
    // And it is not the perspective-correct result (the test would be vacuous otherwise).
    scene.render.interpolation = Interpolation::Perspective;
    let persp = common::frame_as(&scene, Shading::Gouraud);
    let diff = frame
        .pixels()
        .iter()
        .zip(persp.pixels())
        .map(|(a, b)| (*a - b).abs().max_element())
        .fold(0.0, f32::max);
    assert!(diff > 2.0 * TOL, "perspective and screen interpolation differ ({diff})");
    // Cut along the other diagonal, the quad shows the same scan (the triangles' own
    // planes differ by 2.5/255 here).
    let mut other = scene.clone();
    other.objects[0].mesh = quad_cut_the_other_way();
    other.render.interpolation = Interpolation::Screen;
    let frame_other = common::frame_as(&other, Shading::Gouraud);
    let diff = (frame.pixels().iter().zip(frame_other.pixels()))
        .map(|(a, b)| (*a - b).abs().max_element())
        .fold(0.0, f32::max);
    assert!(diff < 1e-5, "the two cuts of the quad differ by {diff}");
}

/// [`quad`] with its corners listed from the second, so that it is cut into triangles
/// along the other diagonal.
fn quad_cut_the_other_way() -> Mesh {
    let q = quad();
    let normals = Some(q.normals.clone());
    Mesh::from_polygons(q.positions.clone(), &[vec![1, 2, 3, 0]], normals, NormalMode::Auto, false)
        .unwrap()
}

/// Screen-space Phong (`interpolation = "screen"`): the normal interpolated by the
/// lecture's recurrences — along the edges at the scan line, then along it — renormalised,
/// and the model evaluated at the pixel's surface point (where its ray meets the
/// triangle). Phong's wide path and fast Phong's fallbacks use the same planes.
#[test]
fn screen_space_phong_interpolates_normals_by_the_lectures_recurrences() {
    for (mesh, eye) in
        [(quad(), Vec3::new(0.6, 0.9, 2.4)), (sphere(12, 6), Vec3::new(0.5, 0.8, 2.6))]
    {
        let mut scene = scene_with(mesh, 120, 90, eye);
        scene.render.interpolation = Interpolation::Screen;
        let frame = common::frame_as(&scene, Shading::Phong);
        let (mesh, m) = (&scene.objects[0].mesh, &scene.materials[0]);
        let vp = scene.camera.view_projection(120.0 / 90.0);
        let screen = |p: Vec3| {
            let c = vp * p.extend(1.0);
            Vec2::new((c.x / c.w * 0.5 + 0.5) * 120.0, (0.5 - c.y / c.w * 0.5) * 90.0)
        };
        let mut checked = 0;
        for (col, row, k, _, p) in samples(&scene, 4, 0.03) {
            let corners = vertex_values(mesh, k, |v| screen(mesh.positions[v as usize]));
            let normals = vertex_values(mesh, k, |v| mesh.normals[v as usize]);
            let (x, y) = (col as f32 + 0.5, row as f32 + 0.5);
            if let Some(n) = scanline_gouraud(corners, normals, x, y) {
                let want = formula(&scene, m, p, n.normalize());
                assert_close(frame.at(col, row), want, &format!("screen Phong at ({col}, {row})"));
                checked += 1;
            }
        }
        assert!(checked > 60, "checked {checked} pixels");
        // Not the perspective-correct result, or the test would be vacuous.
        scene.render.interpolation = Interpolation::Perspective;
        let persp = common::frame_as(&scene, Shading::Phong);
        let diff = (frame.pixels().iter().zip(persp.pixels()))
            .map(|(a, b)| (*a - b).abs().max_element())
            .fold(0.0, f32::max);
        assert!(diff > 2.0 * TOL, "perspective and screen Phong differ ({diff})");
    }
}

/// Fast Phong expands the same screen-space normal: against exact screen-space Phong it
/// keeps its stated accuracy (the coarsest sphere's row of
/// [`fast_phong_is_close_to_exact_phong`]), with most triangles on the Taylor path.
#[test]
fn screen_space_fast_phong_is_close_to_screen_space_phong() {
    let mut scene = scene_with(sphere(32, 16), 480, 360, Vec3::new(0.4, 0.6, 3.0));
    scene.render.interpolation = Interpolation::Screen;
    let exact = common::frame_as(&scene, Shading::Phong);
    let (fast, counts) = fast_phong_counted(&scene.with_shading(Shading::FastPhong));
    let covered = exact.depths().into_iter().map(f32::is_finite);
    let exact_pixels = exact.pixels();
    let errs = (exact_pixels.iter().zip(fast.pixels()).zip(covered))
        .filter(|(_, covered)| *covered)
        .map(|((a, b), _)| (*a - b).abs().max_element());
    let max = errs.fold(0.0, f32::max);
    assert!(counts.taylor * 2 >= counts.total(), "{counts:?}");
    assert!(max * 255.0 <= 1.0, "max error {:.2}/255", max * 255.0);
}

#[test]
fn flat_is_one_intensity_per_polygon_at_its_centroid() {
    for (mesh, eye) in
        [(quad(), Vec3::new(0.3, 0.4, 3.2)), (sphere(16, 8), Vec3::new(0.5, 0.8, 3.5))]
    {
        let scene = scene_with(mesh, 120, 90, eye);
        let frame = common::frame_as(&scene, Shading::Flat);
        let (mesh, m) = (&scene.objects[0].mesh, &scene.materials[0]);
        for (col, row, k, _, _) in samples(&scene, 5, 0.02) {
            let poly = mesh.triangle_polygon[k] as usize;
            let corners: Vec<Vec3> =
                mesh.polygon(poly).iter().map(|&v| mesh.positions[v as usize]).collect();
            let centroid = corners.iter().sum::<Vec3>() / corners.len() as f32;
            let n = newell(&corners);
            assert_close(
                frame.at(col, row),
                formula(&scene, m, centroid, n),
                &format!("flat at ({col}, {row})"),
            );
        }
    }
}

/// Newell's normal, written out: `N_x = Σ (y_i − y_j)(z_i + z_j)` etc.
fn newell(p: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        n += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    n.normalize()
}

fn sphere(segments: u32, rings: u32) -> Mesh {
    illum::mesh::primitives::uv_sphere(segments, rings)
}

/// Max and mean error of fast Phong against exact Phong over the covered pixels, and the
/// share of the triangles set up that took the Taylor path (counted by the renderer).
fn fast_phong_error(segments: u32, rings: u32, n_s: f32, width: u32) -> (f32, f32, f32) {
    let height = width * 3 / 4;
    let mut scene = scene_with(sphere(segments, rings), width, height, Vec3::new(0.4, 0.6, 3.0));
    scene.materials[0].n_s = n_s;
    let exact = common::frame_as(&scene, Shading::Phong);
    let (fast, counts) = fast_phong_counted(&scene.with_shading(Shading::FastPhong));
    let depths = exact.depths();
    let errs: Vec<f32> = exact
        .pixels()
        .iter()
        .zip(fast.pixels())
        .zip(depths)
        .filter(|(_, d)| d.is_finite())
        .map(|((a, b), _)| (*a - b).abs().max_element())
        .collect();
    let max = errs.iter().copied().fold(0.0, f32::max);
    let share = counts.taylor as f32 / counts.total() as f32;
    (max, errs.iter().sum::<f32>() / errs.len() as f32, share)
}

/// The frame of a one-object fast Phong scene and its triangles' paths.
fn fast_phong_counted(scene: &Scene) -> (illum::raster::Frame, FastPhongCounts) {
    let mut frame = illum::raster::Frame::new(1, 1, Rgb::ZERO);
    let request = Request { stats: true, ..Request::default() };
    let stats = render_into(&mut frame, scene, &request).unwrap();
    match stats.objects[..] {
        [ObjectStats { fast_phong: Some(FastPhongPath::Counted(counts)), .. }] => (frame, counts),
        _ => panic!("one object by fast Phong: {stats:?}"),
    }
}

/// The renderer's count of Taylor triangles against the geometry: on the sphere at 320
/// pixels, the front triangles of at least `MIN_AREA` pixels whose normals are within the
/// angle limit and no light's switch cuts (here: no spot, no clamp) take the Taylor path.
#[test]
fn fast_phong_counts_the_triangles_on_each_path() {
    let scene = scene_with(sphere(16, 8), 320, 240, Vec3::new(0.4, 0.6, 3.0));
    let (_, c) = fast_phong_counted(&scene.with_shading(Shading::FastPhong));
    let (large, small) = front_areas(&scene);
    assert_eq!(c.small, small, "{c:?}");
    assert_eq!(c.taylor + c.diverging_normals, large, "{c:?}");
    assert!(c.taylor > 0 && c.spot_edge == 0 && c.clamp_edge == 0, "{c:?}");
    // An angle limit below the facets' normals' spread sends every triangle to exact
    // Phong (the normals are tested first), and the image becomes exact Phong's exactly.
    let mut tight = scene.with_shading(Shading::FastPhong);
    tight.render.fast_phong_max_angle = 1.0;
    let (frame, c) = fast_phong_counted(&tight);
    assert_eq!((c.taylor, c.diverging_normals, c.small), (0, large + small, 0), "{c:?}");
    assert_eq!(frame.pixels(), common::frame_as(&scene, Shading::Phong).pixels());
}

/// The front-facing triangles of the scene's one object with at least `MIN_AREA` pixels
/// and with fewer.
fn front_areas(scene: &Scene) -> (u64, u64) {
    let (w, h) = (scene.image.width as f32, scene.image.height as f32);
    let vp = scene.camera.view_projection(w / h);
    let mesh = &scene.objects[0].mesh;
    let screen = |p: Vec3| {
        let c = vp * p.extend(1.0);
        Vec2::new((c.x / c.w * 0.5 + 0.5) * w, (0.5 - c.y / c.w * 0.5) * h)
    };
    let areas: Vec<f32> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| screen(mesh.positions[v as usize])))
        .map(|[a, b, c]| -0.5 * (b - a).perp_dot(c - a))
        .filter(|&a| a > 0.0)
        .collect();
    let large = areas.iter().filter(|&&a| a >= MIN_AREA).count() as u64;
    (large, areas.len() as u64 - large)
}

/// Fast Phong's stated accuracy (in 1/255 steps of linear intensity), measured here on a
/// UV sphere at several tessellations and exponents, at sizes where most triangles take
/// the Taylor path (counted by the renderer, so the comparison is not vacuous). On the
/// coarsest sphere the Taylor path must also differ from exact Phong by at least the
/// stated amount: a fast Phong that silently fell back everywhere would not.
#[test]
fn fast_phong_is_close_to_exact_phong() {
    for (segments, rings, n_s, width, max_tol, mean_tol, min_max) in [
        (16, 8, 10.0, 320, 3.0, 0.1, 1.0),
        (32, 16, 10.0, 480, 1.0, 0.05, 0.0),
        (32, 16, 50.0, 480, 1.5, 0.05, 0.0),
        (64, 32, 50.0, 960, 0.5, 0.02, 0.0),
        (64, 32, 200.0, 960, 0.8, 0.02, 0.0),
    ] {
        let (max, mean, share) = fast_phong_error(segments, rings, n_s, width);
        eprintln!(
            "fast Phong vs Phong, sphere {segments}x{rings}, n_s {n_s}, {width} px wide: \
             max {:.2}/255, mean {:.3}/255, {:.0}% of triangles on the Taylor path",
            max * 255.0,
            mean * 255.0,
            share * 100.0
        );
        assert!(share >= 0.5, "too few triangles on the Taylor path ({share})");
        assert!(max * 255.0 <= max_tol, "max error {:.2}/255 > {max_tol}", max * 255.0);
        assert!(max * 255.0 >= min_max, "max error {:.2}/255 < {min_max}", max * 255.0);
        assert!(mean * 255.0 <= mean_tol, "mean error {:.3}/255 > {mean_tol}", mean * 255.0);
    }
}

/// A triangle and its reversed duplicate (as the Stanford bunny has): the vertex normals'
/// sum cancels at every corner. Seen from either side (the copy facing away is culled,
/// the mesh being closed), each method shows the copy facing the eye exactly as that
/// triangle alone — lit, not ambient only as when its corners took the other copy's
/// normal.
#[test]
fn a_triangle_and_its_reversed_copy_shade_as_the_one_facing_the_eye() {
    let positions = vec![Vec3::new(-1.5, -1.0, 0.0), Vec3::new(1.5, -1.0, 0.0), Vec3::Y];
    let mesh = |polys: &[Vec<u32>]| {
        Mesh::from_polygons(positions.clone(), polys, None, NormalMode::Average, false).unwrap()
    };
    let pair = mesh(&[vec![0, 1, 2], vec![0, 2, 1]]);
    assert!(pair.closed);
    for (eye, alone) in [(4.0 * Vec3::Z, vec![0, 1, 2]), (-4.0 * Vec3::Z, vec![0, 2, 1])] {
        let with = |mesh: Mesh| {
            let mut scene = scene_with(mesh, 48, 36, eye);
            let light = Light::point(eye + Vec3::new(1.0, 2.0, 0.0), Rgb::ONE, Attenuation::NONE);
            scene.illumination.lights = vec![light];
            scene
        };
        let (both, one) = (with(pair.clone()), with(mesh(&[alone])));
        let ambient = Rgb::splat(0.2) * Material::default().k_a;
        for method in [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong] {
            let got = common::frame_as(&both, method).pixels().to_vec();
            let want = common::frame_as(&one, method).pixels().to_vec();
            let centre = want[18 * 48 + 24];
            assert!(centre.min_element() > ambient.max_element() + 0.1, "{method:?}: {centre}");
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                let what = format!("eye {eye}, {method:?}, pixel ({}, {})", k % 48, k / 48);
                assert!((*g - *w).abs().max_element() < 1e-6, "{what}: {g}, alone {w}");
            }
        }
    }
}

/// With back faces culled, flat shading lights only the polygons it draws and Gouraud
/// only the vertices of triangles that may face the eye. Seen through a culled sphere's
/// silhouette, no pixel may then fall below the ambient floor `k_a I_a` (a vertex left
/// unlit would pull its triangles to black), and each method's image equals its image
/// with the sphere drawn two-sided, whose every vertex and polygon is lit, inside the
/// silhouette.
#[test]
fn culled_back_faces_leave_no_drawn_pixel_unlit() {
    let dir = crate::common::test_dir("shading", "culled_back_faces");
    let file = dir.join("sphere.toml");
    let scene_text = |rule: &str| {
        format!(
            "[image]\nwidth = 96\nheight = 96\n[camera]\neye = [0.3, 0.4, 3]\ntarget = [0, 0, 0]\n\
             fov_y = 50\n[render]\nback_faces = \"{rule}\"\n[ambient]\nintensity = 0.2\n\
             [[lights]]\ntype = \"point\"\nposition = [-2, 1, 1]\nintensity = 1\n\
             [materials.m]\nka = 0.5\nkd = 0.7\nks = 0.3\nns = 20\n\
             [[objects]]\nprimitive = \"sphere\"\nsegments = 24\nrings = 12\nmaterial = \"m\"\n"
        )
    };
    let load = |rule: &str| {
        std::fs::write(&file, scene_text(rule)).unwrap();
        illum::scene::load(&file).expect("the test scene loads")
    };
    let (culled, two_sided) = (load("cull"), load("two-sided"));
    let floor = 0.5 * 0.2 - 1e-6;
    for method in [Shading::Flat, Shading::Gouraud] {
        let (a, b) = (common::frame_as(&culled, method), common::frame_as(&two_sided, method));
        let (mut inside, mut differing) = (0, 0);
        for row in 0..96 {
            for col in 0..96 {
                if a.depth_at(col, row).is_infinite() {
                    continue;
                }
                let p = a.at(col, row);
                assert!(p.min_element() >= floor, "{method:?} ({col}, {row}): {p} below k_a I_a");
                inside += 1;
                differing += usize::from(a.at(col, row) != b.at(col, row));
            }
        }
        assert!(inside > 2000, "{method:?}: the sphere covers {inside} pixels");
        // Two-sided, a back triangle may take a pixel exactly on the silhouette.
        assert!(differing * 200 < inside, "{method:?}: {differing} of {inside} differ");
    }
}

/// Gouraud's vertex intensities are kept in the frame from one draw to the next
/// (`Gouraud::reusing`): a frame that drew another mesh first (with more vertices, fewer or
/// as many) and other lights shows exactly what a fresh frame does, in both interpolations.
#[test]
fn gouraud_in_a_reused_frame_matches_a_fresh_one() {
    let scene = |mesh: Mesh, k: f32, interpolation: Interpolation| {
        let mut s = scene_with(mesh, 96, 72, Vec3::new(0.4, 0.6, 3.0));
        s.illumination.lights.iter_mut().for_each(|l| l.intensity *= k);
        s.render.interpolation = interpolation;
        s.with_shading(Shading::Gouraud)
    };
    for interpolation in [Interpolation::Perspective, Interpolation::Screen] {
        for (first, then) in [((24, 12), (16, 8)), ((16, 8), (24, 12)), ((16, 8), (16, 8))] {
            let first = scene(sphere(first.0, first.1), 1.0, interpolation);
            let then = scene(sphere(then.0, then.1), 0.5, interpolation);
            let mut frame = common::frame(&first);
            render_into(&mut frame, &then, &Request::default()).unwrap();
            assert_eq!(frame.pixels(), common::frame(&then).pixels(), "{interpolation:?}");
        }
    }
}
