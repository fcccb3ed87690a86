//! Scene builders for the ray-tracer tests: meshes filled field by field, materials,
//! objects, cameras, and image helpers.

use glam::Vec3;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::colour::SurfaceColour;
use illum::lighting::{Illumination, Light, Material, ReflectionModel, Rgb, ShadowSettings};
use illum::mesh::{Mesh, Polygon};
use illum::output::{save, Image8};
use illum::scene::{Camera, ImageSettings, Object, Scene};
use std::path::PathBuf;

/// A mesh of separate triangles (each its own polygon).
pub fn mesh(positions: Vec<Vec3>, normals: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    let mut m = Mesh {
        positions,
        normals,
        corners: triangles.iter().flatten().copied().collect(),
        polygons: (0..triangles.len() as u32).map(|i| Polygon { first: 3 * i, count: 3 }).collect(),
        triangle_polygon: (0..triangles.len() as u32).collect(),
        triangles,
        ..Default::default()
    };
    m.refresh_polygons();
    m
}

/// A UV sphere with analytic vertex normals, counter-clockwise from outside.
pub fn sphere(centre: Vec3, r: f32, segments: u32, rings: u32) -> Mesh {
    let mut normals = Vec::new();
    for i in 0..=rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            normals.push(Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()));
        }
    }
    let row = segments + 1;
    let mut tris = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let (a, b) = (i * row + j, (i + 1) * row + j);
            if i > 0 {
                tris.push([a, b, a + 1]);
            }
            if i + 1 < rings {
                tris.push([a + 1, b, b + 1]);
            }
        }
    }
    let positions = normals.iter().map(|n| centre + r * *n).collect();
    mesh(positions, normals, tris)
}

/// A quad `a, b, c, d` (counter-clockwise from the front) with its flat normal.
pub fn quad(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Mesh {
    let n = (b - a).cross(c - a).normalize();
    mesh(vec![a, b, c, d], vec![n; 4], vec![[0, 1, 2], [0, 2, 3]])
}

/// A closed axis-aligned box, faces wound outward, flat normals.
pub fn cuboid(min: Vec3, max: Vec3) -> Mesh {
    let (mut pos, mut nor, mut tris) = (Vec::new(), Vec::new(), Vec::new());
    for axis in 0..3 {
        for positive in [false, true] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut n = Vec3::ZERO;
            n[axis] = if positive { 1.0 } else { -1.0 };
            let corner = |su: bool, sv: bool| {
                let mut p = if positive { max } else { min };
                p[u] = if su { max[u] } else { min[u] };
                p[v] = if sv { max[v] } else { min[v] };
                p
            };
            let mut q = [
                corner(false, false),
                corner(true, false),
                corner(true, true),
                corner(false, true),
            ];
            if !positive {
                q.reverse();
            }
            let base = pos.len() as u32;
            pos.extend(q);
            nor.extend([n; 4]);
            tris.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
        }
    }
    mesh(pos, nor, tris)
}

pub fn matte(name: &str, k_d: Rgb, k_a: Rgb) -> Material {
    let colour = SurfaceColour::PerChannel { k_a, k_d, k_s: Rgb::ZERO };
    Material { model: ReflectionModel::AmbientDiffuse, ..Material::new(name, colour, 1.0) }
}

pub fn glass(eta: f32, roughness: f32) -> Material {
    let colour = SurfaceColour::PerChannel { k_a: Rgb::ZERO, k_d: Rgb::ZERO, k_s: Rgb::ZERO };
    Material { k_t: 1.0, eta, roughness, ..Material::new("glass", colour, 1.0) }
}

pub fn object(name: &str, mesh: Mesh, material: usize) -> Object {
    Object::new(name, mesh, material)
}

pub fn scene(
    size: (u32, u32),
    camera: Camera,
    lights: Vec<Light>,
    parts: Vec<(Object, Material)>,
) -> Scene {
    let (objects, materials) = parts
        .into_iter()
        .enumerate()
        .map(|(i, (mut o, m))| {
            o.material = i;
            (o, m)
        })
        .unzip();
    Scene {
        image: ImageSettings { width: size.0, height: size.1, background: Rgb::ZERO },
        camera,
        illumination: Illumination { i_a: Rgb::splat(1.0), lights, ..Default::default() },
        materials,
        objects,
        ..Default::default()
    }
}

pub fn look(eye: Vec3, target: Vec3, fov_y: f32) -> Camera {
    Camera { eye, target, up: Vec3::Y, fov_y, near: 0.1, far: 100.0 }
}

/// A point light of intensity `i` casting shadows (shadow rays, in the tracer).
pub fn point_light(position: Vec3, i: f32) -> Light {
    Light::point(position, Rgb::splat(i), Attenuation::NONE).with_shadow(ShadowSettings::on())
}

pub fn write_png(name: &str, s: &Scene, pixels: &[Rgb]) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trace");
    std::fs::create_dir_all(&dir).unwrap();
    let image = Image8::from_linear(s.image.width, s.image.height, pixels);
    save(&dir.join(name), &image).unwrap();
}

pub fn px(s: &Scene, img: &[Rgb], col: u32, row: u32) -> Rgb {
    img[(row * s.image.width + col) as usize]
}

pub fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol
}
/// Squares of side `size` over `[-half, half]²` in the plane z = `z`, split by parity into
/// two meshes; offset so that no pixel-centre ray lands on an edge by symmetry.
pub fn checkerboard(z: f32, half: f32, size: f32) -> [Mesh; 2] {
    let mut cells: [Vec<Mesh>; 2] = [Vec::new(), Vec::new()];
    let n = (2.0 * half / size) as i32;
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (-half + 0.123 + i as f32 * size, -half + 0.071 + j as f32 * size);
            let q = quad(
                Vec3::new(x, y, z),
                Vec3::new(x + size, y, z),
                Vec3::new(x + size, y + size, z),
                Vec3::new(x, y + size, z),
            );
            cells[((i + j) % 2) as usize].push(q);
        }
    }
    cells.map(|parts| {
        let mut all = (Vec::new(), Vec::new(), Vec::new());
        for q in parts {
            let base = all.0.len() as u32;
            all.0.extend(q.positions);
            all.1.extend(q.normals);
            all.2.extend(q.triangles.iter().map(|t| t.map(|i| i + base)));
        }
        mesh(all.0, all.1, all.2)
    })
}
