//! The lecture's `w(θ)` in the specular term (`specular_fresnel`): the weight
//! `w(θ)/w(0)` against hand-computed Fresnel values, and a rendered pixel under every
//! shading method and the ray tracer against the formula evaluated here, at grazing
//! incidence where the weight is about 9 (so a renderer ignoring it fails by ~9×).

use crate::common;
use glam::Vec3;
use illum::lighting::fresnel::{HighlightFresnel, HighlightIndex, GOLD};
use illum::lighting::specular;
use illum::lighting::SpecularForm;
use illum::scene::{parse, Format, Scene, Shading};
use std::path::Path;

/// `(θ in degrees, w(θ))` for glass (`η = 1.5`) and gold's three channels, computed with
/// complex arithmetic (`r_s = (cos θ − √(n² − sin²θ))/(cos θ + √(…))`,
/// `r_p = (n² cos θ − √(…))/(n² cos θ + √(…))`, `w = (|r_s|² + |r_p|²)/2`, in Python's
/// `cmath`), independently of the library's real `a, b` form.
const GLASS: [(f32, f32); 3] = [(0.0, 0.040000), (60.0, 0.089187), (85.0, 0.612800)];
const GOLD_W: [(f32, [f32; 3]); 3] = [
    (0.0, [0.852057, 0.743819, 0.351469]),
    (60.0, [0.841359, 0.741779, 0.379136]),
    (85.0, [0.917902, 0.891342, 0.713435]),
];

#[test]
fn the_weight_is_w_theta_over_w_0_for_glass_and_gold_at_three_angles() {
    let glass = HighlightFresnel::new(HighlightIndex::Dielectric { eta: 1.5 }).unwrap();
    for (deg, w) in GLASS {
        let c = deg.to_radians().cos();
        let got = glass.weight(c);
        let want = w / GLASS[0].1;
        assert!(
            got.iter().all(|g| (g - want).abs() < 1e-4 * want),
            "glass {deg}°: {got:?} vs {want}"
        );
        assert!((glass.reflectance(c)[0] - w).abs() < 2e-6, "glass w({deg}°)");
    }
    let gold = HighlightFresnel::new(HighlightIndex::Conductor(GOLD)).unwrap();
    for (deg, w) in GOLD_W {
        let got = gold.weight(deg.to_radians().cos());
        for c in 0..3 {
            let want = w[c] / GOLD_W[0].1[c];
            assert!(
                (got[c] - want).abs() < 1e-4 * want,
                "gold {deg}° channel {c}: {} vs {want}",
                got[c]
            );
        }
    }
    // 15.3 at 85° for glass: the grazing brightening the option exists for.
    assert!(glass.weight(85f32.to_radians().cos())[0] > 15.0);
}

#[test]
fn equal_indices_have_no_weight() {
    assert_eq!(HighlightFresnel::new(HighlightIndex::Dielectric { eta: 1.0 }), None);
}

/// `θ` is the angle of incidence on the reflecting facet: `cos θ = L·H` for the halfway
/// form, `N·L` for Phong's, which differ away from the mirror direction.
#[test]
fn theta_is_l_dot_h_for_the_halfway_form_and_n_dot_l_for_phongs() {
    let n = Vec3::Y;
    let l = Vec3::new(0.0, 0.3, -1.0).normalize();
    let v = Vec3::new(0.4, 0.5, 1.0).normalize();
    let h = (l + v).normalize();
    let blinn = specular::cos_theta(SpecularForm::Blinn, n, l, v);
    let phong = specular::cos_theta(SpecularForm::Phong, n, l, v);
    assert!((blinn - l.dot(h)).abs() < 1e-6 && (phong - n.dot(l)).abs() < 1e-6);
    assert!((blinn - phong).abs() > 0.1, "{blinn} {phong}: the test tells them apart");
}

/// A large glass-like floor (`η = 1.5`, `k_s` = 0.1, `n_s` = 4, `k_d` = 0.02, no ambient)
/// seen from (0, 1, 6), lit by a directional light from far behind it at 10° elevation,
/// so the highlight is at `θ ≈ 80°`, under `form`.
fn grazing_floor(form: &str, fresnel: &str) -> Scene {
    let text = format!(
        r#"
[image]
width = 160
height = 120
[camera]
eye = [0, 1, 6]
target = [0, 0, -4]
fov_y = 40
[render]
specular = "{form}"
[ambient]
intensity = 0
[trace]
samples = 1
[[lights]]
type = "directional"
direction = [0, -0.1763, 1]
intensity = 1
[materials.m]
kd = 0.02
ks = 0.1
ns = 4
eta = 1.5
specular_fresnel = "{fresnel}"
[[objects]]
primitive = "plane"
subdivisions = 64
scale = 20
material = "m"
"#
    );
    parse(&text, Path::new("t.toml"), Format::Toml).expect("a valid scene")
}

/// The exact unpolarised reflectance of glass from air in the Cook–Torrance form,
/// `g = √(η² − 1 + c²)`, `F = ½ ((g − c)/(g + c))² (1 + ((c(g + c) − 1)/(c(g − c) + 1))²)`,
/// written here apart from the library's `r_s, r_p` form.
fn glass_w(c: f32) -> f32 {
    let g = (1.5f32 * 1.5 - 1.0 + c * c).sqrt();
    let a = (g - c) / (g + c);
    let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    0.5 * a * a * (1.0 + b * b)
}

/// The floor's point under pixel `(col, row)`.
fn floor_point(scene: &Scene, col: u32, row: u32) -> Vec3 {
    let (eye, dir) = common::ray(scene, col, row);
    eye + dir * (-eye.y / dir.y)
}

/// The model at floor point `p` seen from the eye, with and without the weight, and the
/// weight: `k_d (N·L) + k_s (w(θ)/w(0)) cos^n_s φ`.
fn formula(scene: &Scene, p: Vec3) -> (f32, f32, f32) {
    let (n, v) = (Vec3::Y, (scene.camera.eye - p).normalize());
    let l = Vec3::new(0.0, 0.1763, -1.0).normalize();
    let h = (l + v).normalize();
    let (cos_phi, cos_theta) = match scene.illumination.form {
        SpecularForm::Blinn => (n.dot(h), l.dot(h)),
        SpecularForm::Phong => ((2.0 * n.dot(l) * n - l).dot(v), n.dot(l)),
    };
    let weight = glass_w(cos_theta) / glass_w(1.0);
    let spec = 0.1 * cos_phi.max(0.0).powf(4.0);
    (0.02 * n.dot(l) + weight * spec, 0.02 * n.dot(l) + spec, weight)
}

/// The floor's quads: `SUBDIVISIONS` a side over `[-20, 20]²`.
const SUBDIVISIONS: f32 = 64.0;
const CELL: f32 = 40.0 / SUBDIVISIONS;

/// What `method` makes of the model at `p`: the model at the point (Phong, fast Phong,
/// the ray tracer), at the centroid of `p`'s quad (flat), or the quad's corner values
/// interpolated over its triangle (Gouraud; each quad is fanned from its first corner
/// `(x0, z0)`, the diagonal to `(x1, z1)`).
fn expected(scene: &Scene, method: Option<Shading>, p: Vec3) -> f32 {
    let (i, k) = (((p.x + 20.0) / CELL).floor(), ((p.z + 20.0) / CELL).floor());
    let corner = |di: f32, dk: f32| Vec3::new((i + di) * CELL - 20.0, 0.0, (k + dk) * CELL - 20.0);
    let at = |q: Vec3| formula(scene, q).0;
    match method {
        Some(Shading::Flat) => at(corner(0.5, 0.5)),
        Some(Shading::Gouraud) => {
            let (u, w) = ((p.x + 20.0) / CELL - i, (p.z + 20.0) / CELL - k);
            let (a, b, c, d) = (
                at(corner(0.0, 0.0)),
                at(corner(0.0, 1.0)),
                at(corner(1.0, 1.0)),
                at(corner(1.0, 0.0)),
            );
            if w >= u {
                a + w * (b - a) + u * (c - b)
            } else {
                a + u * (d - a) + w * (c - d)
            }
        }
        _ => at(p),
    }
}

/// Within 0.1% of the formula (measured: at most 2·10⁻⁵), fast Phong within 1% (its
/// Taylor expansions; measured 0.7%); without the weight (7.4 and 9.7 here) every method
/// would be off by a factor of several.
#[test]
fn every_method_and_the_ray_tracer_render_the_weighted_highlight() {
    let mut failures = vec![];
    for form in ["blinn", "phong"] {
        let scene = grazing_floor(form, "dielectric");
        // The sample pixel: the centre column, on the highlight, the floor 4.6 away.
        let (col, row) = (80, 90);
        let p = floor_point(&scene, col, row);
        let (want, unweighted, weight) = formula(&scene, p);
        assert!(weight > 5.0 && want > 4.0 * unweighted, "{form}: θ grazing enough ({weight})");
        let methods = [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong];
        let mut got: Vec<(Option<Shading>, f32)> = methods
            .iter()
            .map(|&m| (Some(m), common::frame_as(&scene, m).at(col, row).x))
            .collect();
        let traced = common::traced(&scene)[(row * scene.image.width + col) as usize];
        got.push((None, traced.x));
        for (method, got) in got {
            let want = expected(&scene, method, p);
            let error = (got - want).abs() / want;
            eprintln!(
                "{form} {method:?} at ({col}, {row}): {got} vs {want} ({error:e}; weight {weight})"
            );
            let tolerance = if method == Some(Shading::FastPhong) { 0.01 } else { 1e-3 };
            if error > tolerance {
                failures.push(format!("{form} {method:?} (None: ray tracer): {got} vs {want}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn off_renders_the_unweighted_highlight() {
    let scene = grazing_floor("blinn", "off");
    let (col, row) = (80, 90);
    let (_, want, _) = formula(&scene, floor_point(&scene, col, row));
    let got = common::frame_as(&scene, Shading::Phong).at(col, row).x;
    assert!((got - want).abs() <= 0.01 * want, "{got} vs {want}");
}
