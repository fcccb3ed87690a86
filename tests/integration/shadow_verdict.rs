//! Whole-triangle verdicts (`illum::shadow::verdict`) against the per-point shadow test
//! they stand for: every point of a triangle judged lit (dark) — by the blocks' bounds
//! alone or also texel by texel — is lit (dark) by the test, and frames drawn with
//! verdicts equal frames drawn without, pixel for pixel.

use glam::Vec3;
use illum::scene::{parse, Format, Scene, Shading, DEFAULT_SCENE};
use illum::shade::{render, Request};
use illum::shadow::{Effort, LightMap, ShadowMaps, Verdict};
use std::path::Path;

/// The default scene with a directional light added (so every kind of map is judged:
/// a cube map, a spot's perspective map, an orthographic map), at `width × height`,
/// filter radius `pcf`.
fn scene(pcf: u32, width: u32, height: u32) -> Scene {
    let text = format!(
        "{DEFAULT_SCENE}\n[[lights]]\ntype = \"directional\"\ndirection = [0.3, -1.0, 0.2]\n\
         intensity = 0.5\nshadows = true\nshadow_map_size = 512\n"
    );
    let mut scene = parse(&text, Path::new("verdicts.toml"), Format::Toml).unwrap();
    for light in &mut scene.illumination.lights {
        light.shadow.pcf = pcf;
    }
    (scene.image.width, scene.image.height) = (width, height);
    scene
}

/// A deterministic stream of numbers in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// Points of triangle `t` a shader may shade: its corners, edge midpoints, centroid and
/// random interior points, each moved by up to 2⁻²⁰ of its largest coordinate (more than
/// the interpolation's rounding, at most 7 × 10⁻⁷ measured).
fn points_of(t: [Vec3; 3], rng: &mut Lcg) -> Vec<Vec3> {
    let mut weights = vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::splat(1.0 / 3.0)];
    weights.extend([Vec3::new(0.5, 0.5, 0.0), Vec3::new(0.0, 0.5, 0.5), Vec3::new(0.5, 0.0, 0.5)]);
    for _ in 0..6 {
        let (a, b) = (rng.next(), rng.next());
        let (a, b) = if a + b > 1.0 { (1.0 - a, 1.0 - b) } else { (a, b) };
        weights.push(Vec3::new(1.0 - a - b, a, b));
    }
    let scale = t.iter().map(|p| p.abs().max_element()).fold(0.0, f32::max) / (1 << 20) as f32;
    let jitter = |rng: &mut Lcg| (rng.next() * 2.0 - 1.0) * scale;
    let point = |w: Vec3, rng: &mut Lcg| {
        let p = t[0] * w.x + t[1] * w.y + t[2] * w.z;
        p + Vec3::new(jitter(rng), jitter(rng), jitter(rng))
    };
    weights.into_iter().map(|w| point(w, rng)).collect()
}

/// Per verdict, how many triangles got it; panics at the first point the test disagrees.
fn check_every_receiver(scene: &Scene, map: &LightMap, rng: &mut Lcg) -> [usize; 3] {
    let mut counts = [0; 3];
    for object in scene.objects.iter().filter(|o| o.receive_shadows) {
        let mesh = &object.mesh;
        for (id, tri) in mesh.triangles.iter().enumerate() {
            let t = tri.map(|v| mesh.positions[v as usize]);
            let n_g = (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
            let by_blocks = map.verdict_with(t, n_g, Effort::Blocks);
            let verdict = map.verdict(t, n_g);
            counts[verdict as usize] += 1;
            assert!(
                by_blocks == Verdict::Open || by_blocks == verdict,
                "{by_blocks:?}, {verdict:?}"
            );
            let expected = match verdict {
                Verdict::Lit => 1.0,
                Verdict::Dark => 0.0,
                Verdict::Open => continue,
            };
            for p in points_of(t, rng) {
                let v = map.visibility(p, n_g);
                assert_eq!(
                    v, expected,
                    "{} triangle {id} {t:?}: {verdict:?} (by the blocks {by_blocks:?}), but \
                     the test gives {v} at {p:?} ({:?} map)",
                    object.name, map.kind
                );
            }
        }
    }
    counts
}

#[test]
fn every_point_of_a_judged_triangle_gets_its_verdict_from_the_test() {
    let mut rng = Lcg(7);
    for pcf in [0, 1, 2] {
        let scene = scene(pcf, 400, 300);
        for light in &scene.illumination.lights {
            let map = LightMap::build(&scene, light).expect("every light casts");
            let [open, lit, dark] = check_every_receiver(&scene, &map, &mut rng);
            let all = (open + lit + dark) as f32;
            println!("pcf {pcf}, {:?}: lit {lit}, dark {dark}, open {open}", map.kind);
            // Verdicts that never decide would pass vacuously: most triangles are lit,
            // and some lie in a shadow from every light.
            assert!(lit as f32 > 0.3 * all, "{:?} pcf {pcf}: only {lit} lit", map.kind);
            assert!(dark > 50, "{:?} pcf {pcf}: only {dark} dark", map.kind);
        }
    }
}

/// Triangles of every size and orientation around and far from the scene (partly off
/// the maps, behind the spot, across cube faces, edge-on): what they are judged holds.
#[test]
fn stray_triangles_get_their_verdicts_from_the_test_too() {
    let scene = scene(1, 400, 300);
    let mut rng = Lcg(11);
    let mut decided = 0;
    for light in &scene.illumination.lights {
        let map = LightMap::build(&scene, light).unwrap();
        for k in 0..4000 {
            let size = [0.05, 0.3, 2.0, 12.0][k % 4];
            let mut at = || (rng.next() * 2.0 - 1.0) * 9.0;
            let centre = Vec3::new(at(), at().abs() * 0.5, at());
            let mut corner =
                || centre + Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * size;
            let t = [corner(), corner(), corner()];
            let n_g = (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
            let expected = match map.verdict(t, n_g) {
                Verdict::Lit => 1.0,
                Verdict::Dark => 0.0,
                Verdict::Open => continue,
            };
            decided += 1;
            for p in points_of(t, &mut rng) {
                assert_eq!(map.visibility(p, n_g), expected, "{t:?} at {p:?} ({:?})", map.kind);
            }
        }
    }
    assert!(decided > 1000, "only {decided} stray triangles decided");
}

#[test]
fn frames_drawn_with_verdicts_equal_frames_drawn_without() {
    let scene = scene(1, 400, 300);
    let without = ShadowMaps::build(&scene).without_verdicts();
    for method in [Shading::Phong, Shading::FastPhong, Shading::Gouraud, Shading::Flat] {
        let s = scene.with_shading(method);
        let frame = |maps| render(&s, &Request { maps: Some(maps), ..Request::default() });
        let reference = frame(&without).unwrap().pixels();
        // The first frame with fresh maps judges by the blocks, the second texel by texel.
        let fresh = ShadowMaps::build(&s);
        for pass in ["first", "second"] {
            let drawn = frame(&fresh).unwrap().pixels();
            let differ = drawn.iter().zip(&reference).filter(|(x, y)| x != y).count();
            assert_eq!(differ, 0, "{method:?}, {pass} frame: {differ} pixels differ");
        }
    }
}
