//! The shadow test's two paths and its shortcut: the SIMD lookup of `LANES` points
//! against the scalar one, bit for bit, and the block bounds that skip the filter
//! against the taps they stand for.

use glam::Vec3;
use illum::scene::{parse, Format, DEFAULT_SCENE};
use illum::shadow::blocks::Blocks;
use illum::shadow::{LightMap, MapKind};
use illum::simd::{Mask, Vec3s, LANES};
use std::path::Path;

/// A directional light over the default scene's objects, with `pcf`.
fn directional_scene(pcf: u32) -> illum::scene::Scene {
    let text = format!(
        "{DEFAULT_SCENE}\n[[lights]]\ntype = \"directional\"\ndirection = [0.3, -1.0, 0.2]\n\
         intensity = 0.5\nshadows = true\npcf = {pcf}\nshadow_map_size = 256\n"
    );
    parse(&text, Path::new("directional.toml"), Format::Toml).unwrap()
}

/// Every shadowed light of the default scene (a cube map and a spot map) and of the
/// directional variant, with filter radius `pcf`.
fn maps(pcf: u32) -> Vec<LightMap> {
    let mut scene = parse(DEFAULT_SCENE, Path::new("default.toml"), Format::Toml).unwrap();
    let directional = directional_scene(pcf);
    scene.illumination.lights.extend(directional.illumination.lights.last().cloned());
    for light in &mut scene.illumination.lights {
        light.shadow.pcf = pcf;
    }
    let lights = &scene.illumination.lights;
    lights.iter().filter_map(|l| LightMap::build(&scene, l)).collect()
}

/// A deterministic stream of numbers in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn in_box(&mut self, half: Vec3, centre: Vec3) -> Vec3 {
        centre
            + half
                * Vec3::new(
                    self.next() * 2.0 - 1.0,
                    self.next() * 2.0 - 1.0,
                    self.next() * 2.0 - 1.0,
                )
    }
}

/// Groups of `LANES` points: runs along floor rows (as a span of pixels gives them) and
/// scattered points over and around the objects (lanes on different cube faces).
fn groups(rng: &mut Lcg) -> Vec<[Vec3; LANES]> {
    let mut out = Vec::new();
    for row in 0..60 {
        let z = -5.0 + row as f32 * 0.17;
        for start in 0..40 {
            let x0 = -6.0 + start as f32 * 0.3;
            out.push(std::array::from_fn(|k| Vec3::new(x0 + k as f32 * 0.013, 0.0, z)));
        }
    }
    for _ in 0..1500 {
        out.push(std::array::from_fn(|_| {
            rng.in_box(Vec3::new(3.0, 1.2, 3.0), Vec3::new(0.0, 1.0, 0.5))
        }));
    }
    out
}

/// Normals: up (the floor), random, and nearly edge-on to the light (the slope clamp).
fn normal(rng: &mut Lcg, k: usize) -> Vec3 {
    match k % 3 {
        0 => Vec3::Y,
        1 => rng.in_box(Vec3::ONE, Vec3::ZERO).normalize_or_zero(),
        _ => Vec3::new(1.0, 0.02 * rng.next(), 0.0).normalize(),
    }
}

#[test]
fn the_wide_lookup_gives_each_lane_exactly_the_scalar_visibility() {
    let mut rng = Lcg(7);
    let mut partial = 0;
    for pcf in [0, 1, 2] {
        for map in maps(pcf) {
            for (k, g) in groups(&mut rng).iter().enumerate() {
                let n = normal(&mut rng, k);
                let wanted = Mask::from_bits(((k * 37) as u32 % (1 << LANES)).max(1));
                let wide = map.visibility_wide(Vec3s::from_lanes(*g), n, wanted).to_array();
                for lane in (0..LANES).filter(|&l| wanted.test(l)) {
                    let scalar = map.visibility(g[lane], n);
                    assert_eq!(
                        wide[lane].to_bits(),
                        scalar.to_bits(),
                        "{:?} lane {lane}",
                        map.kind
                    );
                    partial += usize::from(scalar > 0.0 && scalar < 1.0);
                }
            }
        }
    }
    assert!(partial > 100, "the points should cross shadow edges: {partial} fractional");
}

#[test]
fn the_block_bounds_decide_lookups_as_their_taps_would() {
    let mut rng = Lcg(11);
    let kinds: Vec<MapKind> = maps(1).iter().map(|m| m.kind).collect();
    assert_eq!(kinds, [MapKind::Cube, MapKind::Perspective, MapKind::Directional]);
    for pcf in [0, 1, 3] {
        for map in maps(pcf) {
            let mut taps_only = map.clone();
            taps_only.faces.iter_mut().for_each(|f| f.blocks = None);
            assert!(map.faces.iter().all(|f| f.blocks.as_ref().is_some_and(|b| b.reach == pcf)));
            for (k, g) in groups(&mut rng).iter().enumerate() {
                let n = normal(&mut rng, k);
                for &p in g {
                    let (with, without) = (map.visibility(p, n), taps_only.visibility(p, n));
                    assert_eq!(
                        with.to_bits(),
                        without.to_bits(),
                        "{:?} pcf {pcf} at {p}",
                        map.kind
                    );
                }
            }
        }
    }
}

#[test]
fn block_bounds_are_the_extremes_over_each_blocks_kernel_reach() {
    let mut rng = Lcg(3);
    let size = 37; // not a multiple of the block: a ragged last block
    let depth: Vec<f32> = (0..size * size)
        .map(|_| if rng.next() < 0.1 { f32::INFINITY } else { rng.next() * 10.0 })
        .collect();
    for reach in [0, 1, 2] {
        let blocks = Blocks::of(&depth, size as u32, reach);
        let side = blocks.side as i64;
        assert_eq!(side, 5);
        for by in 0..side {
            for bx in 0..side {
                let (mut least, mut greatest, mut off) = (f32::INFINITY, f32::NEG_INFINITY, false);
                for r in by * 8 - reach as i64..((by + 1) * 8).min(size) + reach as i64 {
                    for c in bx * 8 - reach as i64..((bx + 1) * 8).min(size) + reach as i64 {
                        if r < 0 || c < 0 || r >= size || c >= size {
                            off = true;
                            continue;
                        }
                        let d = depth[(r * size + c) as usize];
                        (least, greatest) = (least.min(d), greatest.max(d));
                    }
                }
                let b = (by * side + bx) as usize;
                assert_eq!(blocks.least[b], least, "block ({bx}, {by}) reach {reach}");
                let top = if off { f32::INFINITY } else { greatest };
                assert_eq!(blocks.greatest[b], top, "block ({bx}, {by}) reach {reach}");
            }
        }
    }
}
