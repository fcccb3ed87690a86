//! Rays traced as packets, one a SIMD lane, against the same rays traced alone: each
//! lane's nearest hit is the single ray's, bit for bit, over hierarchies of one leaf and
//! of many, for coherent and scattered packets, for partial packets and for rays through
//! a grid's shared edges and vertices (where the lanes hand a triangle to the scalar
//! test); and an image traced a block of pixels at a time is the image traced pixel by
//! pixel, with the same rays counted.

use crate::common::arb_vec;
use glam::Vec3;
use illum::lighting::Rgb;
use illum::scene::{self, Scene};
use illum::simd::{F32s, LANES};
use illum::trace::bvh::Bvh;
use illum::trace::camera::PrimaryRays;
use illum::trace::integrator::Ctx;
use illum::trace::packet::RayPacket;
use illum::trace::sampling::Pcg32;
use illum::trace::triangle::{RayShear, Triangle};
use illum::trace::{Ray, Tracer};
use proptest::prelude::*;
use std::path::PathBuf;

/// Checks every lane of the packet of `rays` (if their shears share their axes) against
/// `bvh.nearest` of the lane's ray; returns how many lanes hit, or `None` for no packet.
fn check_packet(bvh: &Bvh, rays: &[(Ray, f32, f32)]) -> Option<usize> {
    let packet = RayPacket::new(rays)?;
    let hits = bvh.nearest_packet(&packet);
    for (k, &(ray, t_min, t_max)) in rays.iter().enumerate() {
        assert_eq!(hits[k], bvh.nearest(&ray, t_min, t_max), "lane {k}: {ray:?}");
    }
    assert!(hits[rays.len()..].iter().all(Option::is_none), "a lane without a ray hit");
    Some(hits.iter().flatten().count())
}

/// `n` random triangles about the origin: a soup whose hierarchy has many leaves.
fn soup(corners: &[(Vec3, Vec3, Vec3)]) -> Bvh {
    let tris: Vec<Triangle> =
        corners.iter().map(|&(a, e1, e2)| Triangle::new(a, a + e1, a + e2)).collect();
    Bvh::build(&tris)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Random soups of 1 to 400 triangles; packets of 1 to LANES rays from one origin in
    /// directions spread about an axis (a block of primary rays), with random ranges.
    #[test]
    fn a_coherent_packet_finds_what_each_ray_finds_alone(
        corners in prop::collection::vec((arb_vec(1.0), arb_vec(0.3), arb_vec(0.3)), 1..400),
        origin in arb_vec(3.0),
        spread in prop::collection::vec((arb_vec(0.3), 0.0f32..0.5, 1.0f32..8.0), 1..=LANES),
    ) {
        let bvh = soup(&corners);
        let axis = (-origin).normalize_or(Vec3::Z);
        let rays: Vec<(Ray, f32, f32)> = spread
            .iter()
            .map(|&(d, t_min, t_max)| (Ray::new(origin, axis + d), t_min, t_max))
            .collect();
        let rays_to_infinity: Vec<_> = rays.iter().map(|&(r, _, _)| (r, 0.0, f32::INFINITY)).collect();
        check_packet(&bvh, &rays);
        check_packet(&bvh, &rays_to_infinity);
    }

    /// Shadow rays through a soup of half-transparent triangles: each lane's product of
    /// the passes of the triangles its ray crosses is the single ray's, bit for bit (the
    /// same crossings, multiplied in the same order, stopping at the first opaque one).
    #[test]
    fn a_packet_of_shadow_rays_lets_through_what_each_ray_does_alone(
        corners in prop::collection::vec((arb_vec(1.0), arb_vec(0.3), arb_vec(0.3), 0..4usize), 1..400),
        origin in arb_vec(3.0),
        spread in prop::collection::vec((arb_vec(0.3), 1.0f32..8.0), 1..=LANES),
    ) {
        let bvh = soup(&corners.iter().map(|&(a, b, c, _)| (a, b, c)).collect::<Vec<_>>());
        let pass: Vec<f32> = corners.iter().map(|c| [0.0, 0.3, 0.71, 1.0][c.3]).collect();
        let axis = (-origin).normalize_or(Vec3::Z);
        let rays: Vec<(Ray, f32, f32)> =
            spread.iter().map(|&(d, t_max)| (Ray::new(origin, axis + d), 0.0, t_max)).collect();
        let Some(packet) = RayPacket::new(&rays) else { return Ok(()) };
        let got = bvh.pass_packet(&packet, &pass);
        for (k, &(ray, t_min, t_max)) in rays.iter().enumerate() {
            let mut want = 1.0f32;
            bvh.for_each_hit(&ray, t_min, t_max, |prim, _| {
                want *= pass[prim as usize];
                want <= 0.0
            });
            prop_assert_eq!(got.lane(k).to_bits(), want.to_bits(), "lane {}", k);
        }
    }

    /// Shadow rays through placed, scaled spheres (some of them ellipsoids) and a
    /// cylinder: each lane's crossings of a sphere are the single ray's, bit for bit, and
    /// the product of the shapes' passes is the single ray's loop's.
    #[test]
    fn a_packet_crosses_exact_shapes_as_each_ray_does_alone(
        shapes in prop::collection::vec((arb_vec(1.5), arb_vec(0.6), 0..4usize, 0..5u8), 1..6),
        origin in arb_vec(3.0),
        spread in prop::collection::vec((arb_vec(0.4), 0.5f32..8.0), 1..=LANES),
    ) {
        use illum::scene::{Analytic, Exact};
        use illum::trace::analytic::{Shape, Shapes};
        let placed: Vec<Shape> = shapes.iter().enumerate().map(|(i, &(at, size, _, kind))| {
            let exact = if kind == 0 { Exact::Cylinder { capped: true } } else { Exact::Sphere };
            let scale = size.abs() + Vec3::splat(0.1);
            let to_world = glam::Mat4::from_scale_rotation_translation(scale, glam::Quat::from_rotation_y(at.x), at);
            Shape::new(&Analytic::new(exact, to_world), i as u32)
        }).collect();
        let pass: Vec<f32> = shapes.iter().map(|s| [0.0, 0.3, 0.71, 1.0][s.2]).collect();
        let axis = (-origin).normalize_or(Vec3::Z);
        let rays: Vec<(Ray, f32, f32)> =
            spread.iter().map(|&(d, t_max)| (Ray::new(origin, axis + d), 0.0, t_max)).collect();
        let Some(packet) = RayPacket::new(&rays) else { return Ok(()) };
        for shape in &placed {
            let Some(c) = shape.crossings_packet(&packet) else { continue };
            for (k, &(ray, t_min, t_max)) in rays.iter().enumerate() {
                if c.scalar >> k & 1 == 1 { continue; }
                let want: Vec<u32> = shape.crossings(&ray, t_min, t_max).iter().flatten().map(|x| x.t.to_bits()).collect();
                let got: Vec<u32> = (0..2).filter(|&j| c.within[j].bits() >> k & 1 == 1).map(|j| c.t[j].lane(k).to_bits()).collect();
                prop_assert_eq!(got, want, "lane {}", k);
            }
        }
        let world = Shapes::new(placed);
        let mut got = F32s::splat(1.0);
        world.pass_packet(&packet, packet.live, &mut got, &pass);
        for (k, &(ray, t_min, t_max)) in rays.iter().enumerate() {
            let mut want = 1.0f32;
            world.for_each_hit(&ray, t_min, t_max, |object, _| {
                want *= pass[object as usize];
                want <= 0.0
            });
            prop_assert_eq!(got.lane(k).to_bits(), want.to_bits(), "lane {}", k);
        }
    }

    /// Scattered packets: each lane its own origin and direction (traced as a packet only
    /// when the shears happen to share their axes).
    #[test]
    fn a_scattered_packet_finds_what_each_ray_finds_alone(
        corners in prop::collection::vec((arb_vec(1.0), arb_vec(0.5), arb_vec(0.5)), 1..200),
        rays in prop::collection::vec((arb_vec(2.0), arb_vec(1.0)), LANES),
    ) {
        let bvh = soup(&corners);
        let rays: Vec<(Ray, f32, f32)> = rays
            .iter()
            .filter(|(_, d)| d.length() > 1e-3)
            .map(|&(o, d)| (Ray::new(o, d), 0.0, f32::INFINITY))
            .collect();
        if !rays.is_empty() {
            check_packet(&bvh, &rays);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The camera's rays made in lanes are [`PrimaryRays::ray`]'s, bit for bit, for random
    /// cameras and image points; a packet's shears are [`RayShear::new`]'s.
    #[test]
    fn primary_rays_and_shears_in_lanes_are_the_scalar_ones(
        eye in arb_vec(5.0),
        target in arb_vec(1.0),
        fov_y in 5.0f32..150.0,
        (width, height) in (1u32..4000, 1u32..3000),
        points in prop::collection::vec((0.0f32..1.0, 0.0f32..1.0), LANES),
    ) {
        prop_assume!((target - eye).length() > 1e-2);
        let camera = illum::scene::Camera { eye, target, up: Vec3::Y, fov_y, near: 0.1, far: 100.0 };
        let rays = PrimaryRays::new(&camera, width, height);
        let lanes = |f: &dyn Fn(usize) -> f32| F32s::from_array(std::array::from_fn(f));
        let x = lanes(&|k| points[k].0 * width as f32);
        let y = lanes(&|k| points[k].1 * height as f32);
        let (dir, (t_min, t_max)) = rays.rays_in_lanes(x, y);
        let mut scalar = Vec::new();
        for k in 0..LANES {
            let (ray, near, far) = rays.ray(x.lane(k), y.lane(k));
            let got = Vec3::new(dir[0].lane(k), dir[1].lane(k), dir[2].lane(k));
            prop_assert_eq!(got.to_array().map(f32::to_bits), ray.dir.to_array().map(f32::to_bits));
            prop_assert_eq!((t_min.lane(k).to_bits(), t_max.lane(k).to_bits()), (near.to_bits(), far.to_bits()));
            prop_assert_eq!(ray.origin, rays.origin());
            scalar.push((ray, near, far));
        }
        for n in [1, LANES / 2, LANES] {
            if let Some(packet) = RayPacket::new(&scalar[..n]) {
                for (k, (ray, _, _)) in scalar[..n].iter().enumerate() {
                    let want = RayShear::new(ray.origin.into(), ray.dir.into());
                    prop_assert_eq!(packet.shear(k), want, "lane {}", k);
                }
            } else {
                let k_of = |(r, _, _): &(Ray, f32, f32)| RayShear::new(r.origin.into(), r.dir.into()).k;
                prop_assert!(scalar[..n].iter().any(|r| k_of(r) != k_of(&scalar[0])), "a packet refused");
            }
        }
    }
}

/// A 4 × 4 grid of unit squares in z = 0, two triangles each, and packets of rays straight
/// down through its vertices, edge midpoints and cell centres: where an edge function is
/// exactly 0 the lanes hand the triangle to the scalar test; every ray hits, as alone.
#[test]
fn rays_through_a_grids_shared_edges_hit_in_a_packet_as_alone() {
    let tris = crate::common::unit_grid(4);
    let bvh = Bvh::build(&tris);
    let down = |k: u32| {
        let (x, y) = ((k % 9) as f32 * 0.5, (k / 9) as f32 * 0.5);
        (Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z), 0.0, f32::INFINITY)
    };
    let rays: Vec<_> = (0..81).map(down).collect();
    let mut hits = 0;
    for chunk in rays.chunks(LANES) {
        hits += check_packet(&bvh, chunk).expect("rays straight down share their shear");
    }
    assert_eq!(hits, 81, "no ray falls through the grid");
    let pass = vec![0.5; tris.len()];
    for chunk in rays.chunks(LANES) {
        let packet = RayPacket::new(chunk).expect("one shear");
        let got = bvh.pass_packet(&packet, &pass);
        for (k, (ray, _, _)) in chunk.iter().enumerate() {
            let mut crossings = 0;
            bvh.for_each_hit(ray, 0.0, f32::INFINITY, |_, _| {
                crossings += 1;
                false
            });
            assert_eq!(got.lane(k), 0.5f32.powi(crossings), "lane {k}: {crossings} crossings");
        }
    }
}

/// Lanes whose directions have different dominant axes make no packet.
#[test]
fn rays_of_different_dominant_axes_make_no_packet() {
    let o = Vec3::ZERO;
    let rays = [(Ray::new(o, Vec3::X), 0.0, 1.0), (Ray::new(o, Vec3::Y), 0.0, 1.0)];
    assert!(RayPacket::new(&rays).is_none());
    let rays = [(Ray::new(o, Vec3::Z), 0.0, 1.0), (Ray::new(o, -Vec3::Z), 0.0, 1.0)];
    assert!(RayPacket::new(&rays).is_none(), "the sign of the dominant axis differs");
    let rays = [(Ray::new(o, Vec3::new(0.1, 0.0, 1.0)), 0.0, 1.0); 3];
    assert!(RayPacket::new(&rays).is_some());
}

/// `scenes/NAME.toml` at 61 × 45 pixels (blocks cut at the right and bottom edges), one
/// sample a pixel, traced.
fn small(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name);
    let mut scene = scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    (scene.image.width, scene.image.height) = (61, 45);
    scene.trace.samples = 1;
    scene
}

/// The image pixel by pixel, each from its own primary ray through its centre, and the
/// rays counted.
fn pixel_by_pixel(scene: &Scene) -> (Vec<Rgb>, u64, u64) {
    let tracer = Tracer::new(scene).expect("a valid scene");
    let (w, h) = (scene.image.width, scene.image.height);
    let camera = PrimaryRays::new(&scene.camera, w, h);
    let (mut image, mut shadow, mut secondary) = (Vec::new(), 0, 0);
    for row in 0..h {
        for col in 0..w {
            let mut ctx = Ctx::new(Pcg32::for_pixel(col, row));
            let (ray, t_min, t_max) = camera.ray(col as f32 + 0.5, row as f32 + 0.5);
            image.push(Rgb::ZERO + tracer.radiance(&ray, t_min, t_max, 0, &mut ctx));
            (shadow, secondary) = (shadow + ctx.shadow.get(), secondary + ctx.secondary);
        }
    }
    (image, shadow, secondary)
}

/// Scenes with mirrors, glass, exact spheres, shadows and a tessellated teapot: the image
/// traced in packets is the image traced pixel by pixel, bit for bit, with the same rays.
#[test]
fn an_image_traced_in_packets_is_the_image_traced_pixel_by_pixel() {
    for name in ["cornell.toml", "teapot.toml", "glass-pair.toml", "shadows.toml", "mirror.toml"] {
        let scene = small(name);
        let (image, counts) = illum::trace::render_counted(&scene, false).expect("a valid scene");
        let (want, shadow, secondary) = pixel_by_pixel(&scene);
        let differing = image.iter().zip(&want).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{name}: pixels that differ");
        assert_eq!(counts.primary, 61 * 45, "{name}: primary rays");
        assert_eq!((counts.shadow, counts.secondary), (shadow, secondary), "{name}: rays");
    }
}

/// The world's packets (triangles in lanes, then the exact spheres for the lanes that come
/// near them) against each ray alone, in the Cornell box with its two exact spheres:
/// packets aimed all over the box, most of them nowhere near the spheres' box, some
/// straddling a sphere's silhouette or the box around both.
#[test]
fn a_worlds_packet_finds_each_rays_own_hit_among_triangles_and_spheres() {
    let scene = small("cornell.toml");
    let tracer = Tracer::new(&scene).expect("a valid scene");
    let world = &tracer.world;
    let mut rng = Pcg32::new(3, 5);
    let mut u = move || rng.next_f32();
    let (mut packets, mut on_spheres, mut beside) = (0, 0, 0);
    for _ in 0..400 {
        let origin = Vec3::new(u() - 0.5, 0.3 + u(), 2.0 + u());
        let target = Vec3::new(2.0 * u() - 1.0, 1.6 * u(), 2.0 * u() - 1.0);
        let spread = 0.002 + 0.05 * u();
        let rays: Vec<(Ray, f32, f32)> = (0..LANES)
            .map(|k| {
                let jitter = Vec3::new(k as f32 % 4.0, (k / 4) as f32, 0.0) * spread;
                (Ray::new(origin, (target + jitter - origin).normalize()), 0.0, f32::INFINITY)
            })
            .collect();
        let Some(packet) = RayPacket::new(&rays) else { continue };
        let hits = world.nearest_packet(&packet);
        let mut shapes = 0;
        for (k, &(ray, t_min, t_max)) in rays.iter().enumerate() {
            let alone = world.nearest(&ray, t_min, t_max);
            assert_eq!(hits[k], alone, "lane {k}: {ray:?}");
            shapes += matches!(alone, Some(illum::trace::world::Hit::Shape(_))) as usize;
        }
        packets += 1;
        on_spheres += (shapes > 0) as usize;
        beside += (shapes > 0 && shapes < LANES) as usize;
    }
    assert!(packets > 300 && on_spheres > 20 && beside > 5, "{packets} {on_spheres} {beside}");
}
