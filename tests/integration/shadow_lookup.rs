//! The shadow test's two paths and its shortcuts: the SIMD lookup of `LANES` points
//! against the scalar one, bit for bit; the block bounds that skip the filter against
//! the taps they stand for; and the taps read through a window against clamped reads.

use glam::Vec3;
use illum::scene::{parse, Format, DEFAULT_SCENE};
use illum::shadow::blocks::{Blocks, Bound};
use illum::shadow::lookup::Taps;
use illum::shadow::{LightMap, MapKind};
use illum::simd::{F32s, Grid, Mask, Vec3s, LANES};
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
    fn lanes(&mut self, scale: f32, offset: f32) -> F32s {
        F32s::from_array(std::array::from_fn(|_| self.next() * scale + offset))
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

/// Each block's bounds hold every texel its kernels reach, `least ≤ d − g · (t − m) ≤
/// greatest`, and are tight (within the stated rounding widening, or exact where `g = 0`).
fn check_bounds(depth: &[f32], size: i64, reach: u32, blocks: &Blocks) {
    let side = blocks.side as i64;
    for by in 0..side {
        for bx in 0..side {
            let b = blocks.get((by * side + bx) as usize);
            let (g_u, g_v) = (b.slope.0 as f64, b.slope.1 as f64);
            let m = ((bx * 8 + 4) as f64, (by * 8 + 4) as f64);
            let (mut least, mut greatest, mut off, mut scale) =
                (f64::INFINITY, f64::NEG_INFINITY, false, 0.0f64);
            for r in by * 8 - reach as i64..((by + 1) * 8).min(size) + reach as i64 {
                for c in bx * 8 - reach as i64..((bx + 1) * 8).min(size) + reach as i64 {
                    if r < 0 || c < 0 || r >= size || c >= size {
                        off = true;
                        continue;
                    }
                    let d = depth[(r * size + c) as usize] as f64;
                    let t = (c as f64 + 0.5 - m.0, r as f64 + 0.5 - m.1);
                    let e = if g_u == 0.0 && g_v == 0.0 { d } else { d - g_u * t.0 - g_v * t.1 };
                    (least, greatest) = (least.min(e), greatest.max(e));
                    scale = scale.max(d.abs() + 12.0 * (g_u.abs() + g_v.abs()));
                }
            }
            let at = format!("block ({bx}, {by}) reach {reach}");
            assert!(b.least as f64 <= least, "{at}: least {} above {least}", b.least);
            let top = if off { f64::INFINITY } else { greatest };
            assert!(b.greatest as f64 >= top, "{at}: greatest {} below {top}", b.greatest);
            if b.slope == (0.0, 0.0) {
                assert_eq!(b.least as f64, least, "{at}");
                assert_eq!(b.greatest as f64, top, "{at}");
            } else {
                let widening = scale * 2.0f64.powi(-18);
                assert!(least - b.least as f64 <= widening, "{at}: loose least");
                assert!(off || b.greatest as f64 - greatest <= widening, "{at}: loose greatest");
            }
        }
    }
}

#[test]
fn block_bounds_hold_every_texel_of_each_blocks_kernel_reach() {
    let mut rng = Lcg(3);
    let size = 37; // not a multiple of the block: a ragged last block
    let noise: Vec<f32> = (0..size * size)
        .map(|_| if rng.next() < 0.1 { f32::INFINITY } else { rng.next() * 10.0 })
        .collect();
    // A tilted plane with a step across it (an occluder's edge) and a little noise.
    let plane: Vec<f32> = (0..size * size)
        .map(|i| {
            let (c, r) = ((i % size) as f32, (i / size) as f32);
            let step = if c + 0.3 * r > 20.0 { -2.5 } else { 0.0 };
            7.0 + 0.031 * c - 0.017 * r + step + 1e-4 * rng.next()
        })
        .collect();
    for reach in [0, 1, 2] {
        check_bounds(&noise, size, reach, &Blocks::of(&noise, size as u32, reach));
        check_bounds(&plane, size, reach, &Blocks::of(&plane, size as u32, reach));
    }
}

/// A map's blocks, found without reading the regions its undrawn tiles cover, are the
/// blocks found by reading every texel: on the default scene's cube map (whose faces
/// toward the sky are empty in whole or part), its spot map and a directional map.
#[test]
fn blocks_skipping_undrawn_tiles_are_those_read_texel_by_texel() {
    let mut empty = 0;
    for pcf in [0, 2] {
        for face in maps(pcf).iter().flat_map(|m| &m.faces) {
            let read = Blocks::of(&face.depth, face.size, pcf);
            assert!(face.blocks.as_ref() == Some(&read), "pcf {pcf}: the blocks differ");
            empty += (0..read.bounds.len()).filter(|&b| read.get(b) == Bound::EMPTY).count();
        }
    }
    assert!(empty > 1000, "the faces have empty regions to skip ({empty} blocks)");
}

/// A build takes the depth arrays of dropped maps with their old depths in them: every
/// texel is written again, so a map is the same whatever its arrays held.
#[test]
fn a_map_built_in_a_dropped_maps_arrays_is_the_same() {
    let first = maps(1);
    let copy = first.clone();
    drop(first);
    let mut other = parse(DEFAULT_SCENE, Path::new("default.toml"), Format::Toml).unwrap();
    other.objects.retain(|o| o.name != "teapot"); // other depths, maps of the same sizes
    let lights = &other.illumination.lights;
    drop(lights.iter().filter_map(|l| LightMap::build(&other, l)).collect::<Vec<_>>());
    assert!(maps(1) == copy, "a rebuilt map differs");
}

#[test]
fn on_a_sloped_receiver_the_bounds_follow_its_plane() {
    // The floor as a map sees it: depth rising 0.02 a texel along rows, 0.05 down columns.
    // Bounds of the depths alone would span (8 + 2k) texels of that slope, far more than
    // a bias; about the block's plane they span only the noise.
    let size = 64u32;
    let mut rng = Lcg(5);
    let depth: Vec<f32> = (0..size * size)
        .map(|i| 5.0 + 0.02 * (i % size) as f32 + 0.05 * (i / size) as f32 + 1e-5 * rng.next())
        .collect();
    let blocks = Blocks::of(&depth, size, 1);
    for b in 0..(blocks.side * blocks.side) as usize {
        let bound = blocks.get(b);
        let (bx, by) = (b as u32 % blocks.side, b as u32 / blocks.side);
        let interior = bx > 0 && by > 0 && bx + 1 < blocks.side && by + 1 < blocks.side;
        assert!((bound.slope.0 - 0.02).abs() < 1e-3 && (bound.slope.1 - 0.05).abs() < 1e-3);
        if interior {
            assert!(bound.greatest - bound.least < 1e-3, "block {b}: {bound:?}");
        }
    }
}

/// Wherever every lane's kernel lies on the map, the filter read through the window
/// gives, bit for bit, what the filter with clamped reads and edge tests gives (the
/// reference), in lanes and in the scalar form: random depths (some empty), planes and
/// centres, the kernels at the map's edges having no window.
#[test]
fn the_windowed_filter_gives_what_the_clamped_one_gives() {
    let (size, mut rng) = (32u32, Lcg(3));
    let depth: Vec<f32> = (0..size * size)
        .map(|i| if i % 17 == 0 { f32::INFINITY } else { 5.0 + rng.next() })
        .collect();
    let map = Grid::square(&depth, size as usize).unwrap();
    let (mut windows, mut fractional) = (0, 0);
    // With more lanes fewer groups have every kernel on the map: more groups are drawn.
    let groups = 3000 * LANES.max(8) / 8;
    for reach in 0..=3 {
        for _ in 0..groups {
            let (u, v) = (rng.lanes(size as f32, 0.0), rng.lanes(size as f32, 0.0));
            let grad = (rng.lanes(0.2, -0.1), rng.lanes(0.2, -0.1));
            let taps = Taps {
                d_minus_b: rng.lanes(1.0, 5.0),
                grad_u: grad.0,
                grad_v: grad.1,
                at: (u, v),
                centre: (u.trunc(), v.trunc()),
            };
            let Some(window) = map.window(v.trunc(), u.trunc(), reach as usize) else {
                continue;
            };
            windows += 1;
            let inside = taps.lit_inside(&window, reach as usize).to_array();
            let clamped = taps.lit_clamped(&map, size, reach as usize).to_array();
            assert_eq!(inside.map(f32::to_bits), clamped.map(f32::to_bits), "reach {reach}");
            fractional += inside.iter().filter(|&&x| x > 0.0 && x < 1.0).count();
            let k = (windows * 5) % LANES;
            let one = Taps {
                d_minus_b: taps.d_minus_b.lane(k),
                grad_u: grad.0.lane(k),
                grad_v: grad.1.lane(k),
                at: (u.lane(k), v.lane(k)),
                centre: (u.lane(k).trunc(), v.lane(k).trunc()),
            };
            let w = map.window_one(v.lane(k).trunc(), u.lane(k).trunc(), reach as usize);
            let scalar = one.lit_inside(&w.expect("lane k's kernel is inside"), reach as usize);
            assert_eq!(scalar.to_bits(), inside[k].to_bits(), "reach {reach} lane {k}");
        }
    }
    assert!(windows > 4000 && fractional > 1000, "{windows} windows, {fractional} fractional");
}
