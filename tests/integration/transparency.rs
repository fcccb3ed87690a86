//! The rasterizer's transparency against the lecture's formula
//! `I = (1 − k_t) I_refl + k_t I_trans`, applied surface after surface from the farthest:
//! two and three overlapping transparent surfaces in every submission order, a
//! transparent surface behind an opaque one (invisible), a closed transparent object
//! (two-sided: its back wall shows through its front), `k_t = 1` (invisible), and a lit
//! transparent surface whose `I_refl` is the illumination model.

use crate::common;
use glam::{Mat4, Vec3};
use illum::lighting::attenuation::Attenuation;
use illum::lighting::{Illumination, Light, Material, ReflectionModel, Rgb};
use illum::mesh::primitives::{cube, plane};
use illum::mesh::Mesh;
use illum::scene::Shading;
use illum::scene::{Camera, ImageSettings, Object, Scene};

const SIZE: u32 = 64;
const BACKGROUND: Rgb = Rgb::new(0.1, 0.2, 0.3);

/// A square of half-size `half` facing +Z (toward the camera) at depth `z`.
fn quad(z: f32, half: f32) -> Mesh {
    let mut mesh = plane(1);
    let m = Mat4::from_translation(Vec3::new(0.0, 0.0, z))
        * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2)
        * Mat4::from_scale(Vec3::splat(half));
    mesh.transform(m);
    mesh
}

/// An unlit material of colour `c` (MTL `illum 0`: `I_refl = c` exactly).
fn constant(c: Rgb, k_t: f32) -> Material {
    Material { k_d: c, model: ReflectionModel::Constant, k_t, ..Material::default() }
}

fn object(mesh: Mesh, material: usize) -> Object {
    let name = format!("object {material}");
    Object { cast_shadows: false, receive_shadows: false, ..Object::new(&name, mesh, material) }
}

/// The camera at z = 5 looking down −Z; `items` are (mesh, material) in submission order.
fn scene(items: Vec<(Mesh, Material)>) -> Scene {
    let (meshes, materials): (Vec<Mesh>, Vec<Material>) = items.into_iter().unzip();
    Scene {
        image: ImageSettings { width: SIZE, height: SIZE, background: BACKGROUND },
        camera: Camera { eye: Vec3::new(0.0, 0.0, 5.0), target: Vec3::ZERO, ..Camera::default() },
        illumination: Illumination {
            i_a: Rgb::splat(0.3),
            lights: vec![Light::point(
                Vec3::new(2.0, 3.0, 6.0),
                Rgb::splat(0.8),
                Attenuation::NONE,
            )],
            form: Default::default(),
        },
        materials,
        objects: meshes.into_iter().enumerate().map(|(k, m)| object(m, k)).collect(),
        ..Scene::default()
    }
}

/// The centre pixel, rendered with every shading method (all agree for unlit materials,
/// up to Gouraud's rounding in interpolating a constant).
fn centre(scene: &Scene) -> Rgb {
    let values: Vec<Rgb> =
        Shading::ALL.iter().map(|&m| common::frame_as(scene, m).at(SIZE / 2, SIZE / 2)).collect();
    let agree = values.windows(2).all(|w| (w[0] - w[1]).abs().max_element() < 1e-6);
    assert!(agree, "methods differ: {values:?}");
    values[0]
}

/// The formula, surfaces `(I_refl, k_t)` from the farthest to the nearest over `behind`.
fn blend(behind: Rgb, far_to_near: &[(Rgb, f32)]) -> Rgb {
    far_to_near.iter().fold(behind, |i_trans, &(i_refl, k_t)| (1.0 - k_t) * i_refl + k_t * i_trans)
}

fn assert_close(a: Rgb, b: Rgb) {
    assert!((a - b).abs().max_element() < 1e-5, "{a} vs {b}");
}

/// All orderings of `0..n` (n ≤ 3).
fn permutations(n: usize) -> Vec<Vec<usize>> {
    match n {
        0 => vec![vec![]],
        _ => permutations(n - 1)
            .into_iter()
            .flat_map(|p| {
                (0..n).map(move |k| {
                    let mut q = p.clone();
                    q.insert(k, n - 1);
                    q
                })
            })
            .collect(),
    }
}

#[test]
fn two_overlapping_transparent_surfaces_blend_by_the_formula_in_both_orders() {
    let near = (Rgb::new(0.9, 0.1, 0.1), 0.6);
    let far = (Rgb::new(0.1, 0.8, 0.2), 0.3);
    let wall = Rgb::new(0.5, 0.5, 0.0);
    let expected = blend(wall, &[far, near]);
    let items = [
        (quad(0.5, 1.0), constant(near.0, near.1)),
        (quad(-0.5, 1.0), constant(far.0, far.1)),
        (quad(-2.0, 3.0), constant(wall, 0.0)),
    ];
    for order in [[0, 1, 2], [1, 0, 2], [2, 1, 0], [0, 2, 1]] {
        let s = scene(order.iter().map(|&k| items[k].clone()).collect());
        assert_close(centre(&s), expected);
    }
    // Over the background where no opaque surface lies behind.
    let s = scene(vec![items[1].clone(), items[0].clone()]);
    assert_close(centre(&s), blend(BACKGROUND, &[far, near]));
}

#[test]
fn three_transparent_surfaces_blend_in_depth_order_whatever_the_submission_order() {
    let layers = [
        (Rgb::new(0.9, 0.2, 0.1), 0.5),
        (Rgb::new(0.1, 0.9, 0.3), 0.25),
        (Rgb::new(0.2, 0.3, 0.9), 0.7),
    ];
    let depths = [1.0, 0.0, -1.0]; // layer 0 nearest
    let wall = Rgb::new(0.6, 0.6, 0.6);
    let expected = blend(wall, &[layers[2], layers[1], layers[0]]);
    for order in permutations(3) {
        let mut items: Vec<(Mesh, Material)> = order
            .iter()
            .map(|&k| (quad(depths[k], 1.0), constant(layers[k].0, layers[k].1)))
            .collect();
        items.push((quad(-3.0, 4.0), constant(wall, 0.0)));
        assert_close(centre(&scene(items)), expected);
    }
}

#[test]
fn a_transparent_surface_behind_an_opaque_one_is_invisible() {
    let wall = Rgb::new(0.3, 0.7, 0.2);
    let hidden = (quad(-1.0, 1.0), constant(Rgb::new(1.0, 0.0, 1.0), 0.5));
    let opaque = (quad(0.0, 2.0), constant(wall, 0.0));
    for items in [vec![hidden.clone(), opaque.clone()], vec![opaque.clone(), hidden.clone()]] {
        assert_close(centre(&scene(items)), wall);
    }
    // A transparent surface submitted before the opaque one it lies in front of still
    // blends over it: transparent objects are drawn after every opaque one.
    let front = (quad(1.0, 1.0), constant(Rgb::new(1.0, 0.0, 1.0), 0.5));
    let expected = blend(wall, &[(Rgb::new(1.0, 0.0, 1.0), 0.5)]);
    assert_close(centre(&scene(vec![front, opaque])), expected);
}

#[test]
fn a_closed_transparent_object_is_two_sided_its_back_wall_shows_through() {
    // A cube's front face (facing the camera) and back face (facing away, not culled)
    // both blend over the background.
    let c = (Rgb::new(0.8, 0.6, 0.2), 0.4);
    let mut mesh = cube();
    mesh.transform(Mat4::from_scale(Vec3::splat(0.5)));
    assert!(mesh.closed);
    let s = scene(vec![(mesh, constant(c.0, c.1))]);
    assert_close(centre(&s), blend(BACKGROUND, &[c, c]));
}

#[test]
fn a_fully_transparent_surface_is_invisible() {
    let s = scene(vec![(quad(0.0, 1.0), constant(Rgb::ONE, 1.0))]);
    assert_close(centre(&s), BACKGROUND);
}

#[test]
fn a_lit_transparent_surface_reflects_by_the_model() {
    // I_refl is the illumination model at the surface point (here the quad's centre,
    // which the centre pixel's ray meets up to half a pixel).
    let m = Material { k_t: 0.35, n_s: 10.0, ..Material::default() };
    let s = scene(vec![(quad(0.0, 1.0), m.clone())]);
    let p = Vec3::ZERO;
    let v = (s.camera.eye - p).normalize();
    let i_refl = s.illumination.eval(&m, p, Vec3::Z, v);
    let got = common::frame_as(&s, Shading::Phong).at(SIZE / 2, SIZE / 2);
    let expected = blend(BACKGROUND, &[(i_refl, m.k_t)]);
    assert!((got - expected).abs().max_element() < 2e-3, "{got} vs {expected}");
}
