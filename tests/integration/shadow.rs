//! Shadow maps checked against the geometry: for each kind of light a floor point whose
//! ray to the light passes through an occluder is dark — ambient `k_a I_a` only, in the
//! image and in the map's visibility — and a point whose ray is clear is lit as the
//! unshadowed model says; a plane lit at grazing angles shows no acne (every pixel equals
//! the render without shadows); a cube standing on a floor casts a shadow that starts at
//! its base, with no gap wider than one texel (peter-panning), measured in the image; the
//! four shading methods all show the shadow; bad geometry does not panic.

use crate::common;
use common::ray;
use glam::{Mat4, Vec3};
use illum::lighting::attenuation::Attenuation;
use illum::lighting::spot::{LightFrame, WarnSpot};
use illum::lighting::ShadowSettings;
use illum::lighting::{Illumination, Light, Material, Rgb};
use illum::mesh::primitives::{cube, plane};
use illum::mesh::Mesh;
use illum::raster::Frame;
use illum::scene::{Camera, ImageSettings, Object, Scene, Shading};
use illum::shade::PixelPath;
use illum::shadow::{MapKind, ShadowMaps};

const LEVEL: f32 = 1.0 / 255.0;
const I_A: f32 = 0.2;

fn material() -> Material {
    Material {
        k_a: Rgb::splat(0.5),
        k_d: Rgb::splat(0.7),
        k_s: Rgb::splat(0.3),
        ..Material::default()
    }
}

fn object(name: &str, mesh: Mesh) -> Object {
    Object::new(name, mesh, 0)
}

/// The floor `[−4, 4]²` at `y = 0` with `subdivisions²` quads.
fn floor(subdivisions: u32) -> Object {
    let mut mesh = plane(subdivisions);
    mesh.transform(Mat4::from_scale(Vec3::splat(4.0)));
    object("floor", mesh)
}

/// An axis-aligned box of half-size `half` centred at `centre`.
fn block(centre: Vec3, half: f32) -> Object {
    let mut mesh = cube();
    mesh.transform(Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(half)));
    object("block", mesh)
}

fn spot(position: Vec3, axis: Vec3, cone_deg: f32) -> Light {
    Light::spot(
        position,
        Rgb::splat(0.8),
        Attenuation::NONE,
        WarnSpot {
            frame: LightFrame::new(axis),
            exponent: 0.0,
            cos_cone: Some(cone_deg.to_radians().cos()),
            flaps: None,
        },
    )
}

fn point(position: Vec3) -> Light {
    Light::point(position, Rgb::splat(0.8), Attenuation::NONE)
}

fn directional(direction: Vec3) -> Light {
    Light::directional(direction.normalize(), Rgb::splat(0.8))
}

/// A top-down view of the floor (`size²` pixels), one light with shadows `settings`.
fn scene(light: Light, settings: ShadowSettings, objects: Vec<Object>, size: u32) -> Scene {
    Scene {
        image: ImageSettings { width: size, height: size, background: Rgb::ZERO },
        camera: Camera {
            eye: Vec3::new(0.0, 9.0, 0.001),
            target: Vec3::ZERO,
            up: -Vec3::Z,
            fov_y: 50.0,
            near: 0.5,
            far: 30.0,
        },
        illumination: Illumination {
            i_a: Rgb::splat(I_A),
            lights: vec![light.with_shadow(settings)],
            form: Default::default(),
        },
        materials: vec![material()],
        objects,
        ..Scene::default()
    }
}

fn shadows_on() -> ShadowSettings {
    ShadowSettings::on()
}

/// Where pixel `(col, row)`'s centre ray meets the floor `y = 0`.
fn floor_point(scene: &Scene, col: u32, row: u32) -> Vec3 {
    let (o, d) = ray(scene, col, row);
    o + d * (-o.y / d.y)
}

/// The pixel showing world point `p`.
fn pixel_of(scene: &Scene, p: Vec3) -> (u32, u32) {
    let (w, h) = (scene.image.width as f32, scene.image.height as f32);
    let c = scene.camera.view_projection(w / h) * p.extend(1.0);
    let (x, y) = (c.x / c.w, c.y / c.w);
    (((x * 0.5 + 0.5) * w) as u32, ((0.5 - y * 0.5) * h) as u32)
}

/// The reference model without shadows at a floor point (normal +Y).
fn unshadowed(scene: &Scene, p: Vec3) -> Rgb {
    let v = (scene.camera.eye - p).normalize();
    scene.illumination.eval(&scene.materials[0], p, Vec3::Y, v)
}

/// `k_a I_a`: what a shadowed point shows.
fn ambient(scene: &Scene) -> Rgb {
    scene.materials[0].k_a * scene.illumination.i_a
}

fn close(a: Rgb, b: Rgb, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol
}

/// Checks the floor pixels nearest `occluded` (dark) and `lit` (lit), in the map's
/// visibility and in the image of `method`.
fn check_points(s: &Scene, method: Shading, occluded: &[Vec3], lit: &[Vec3]) {
    let maps = ShadowMaps::build(s);
    let frame = common::frame_with(&s.with_shading(method), &maps, PixelPath::Wide);
    for (points, dark) in [(occluded, true), (lit, false)] {
        for &p in points {
            let (col, row) = pixel_of(s, p);
            let q = floor_point(s, col, row);
            let v = maps.visibility(0, q, Vec3::Y);
            let expected = if dark { ambient(s) } else { unshadowed(s, q) };
            assert!(expected != ambient(s) || dark, "{q}: the light must reach the lit point");
            assert_eq!(v, if dark { 0.0 } else { 1.0 }, "{method:?} {q}: visibility {v}");
            let got = frame.at(col, row);
            assert!(close(got, expected, 2.0 * LEVEL), "{method:?} {q}: {got} vs {expected}");
        }
    }
}

/// A block floating at height 1.5 (half-size 0.25) over the floor; the top-down camera
/// sees the floor around it beyond `|x| ≈ 0.31`.
fn floating_block() -> Vec<Object> {
    vec![floor(8), block(Vec3::new(0.0, 1.5, 0.0), 0.25)]
}

#[test]
fn spot_light_occluded_point_is_dark_and_clear_point_is_lit() {
    // A spot at (−2, 4, 0) aimed at the origin: the ray to (1.2, 0, 0) passes the block's
    // centre; those to (−0.6, 0, 0) and (2.2, 0, 0.8) pass beside it.
    let light = spot(Vec3::new(-2.0, 4.0, 0.0), Vec3::new(2.0, -4.0, 0.0), 35.0);
    let s = scene(light, shadows_on(), floating_block(), 200);
    assert_eq!(ShadowMaps::build(&s).get(0).map(|m| m.kind), Some(MapKind::Perspective));
    let occluded = [Vec3::new(1.2, 0.0, 0.0), Vec3::new(1.1, 0.0, 0.1)];
    let lit = [Vec3::new(2.2, 0.0, 0.8), Vec3::new(-0.6, 0.0, 0.0)];
    check_points(&s, Shading::Phong, &occluded, &lit);
}

#[test]
fn point_light_cube_map_shadows_in_every_side_face() {
    // A point light at height 2 and four blocks around it, each in another cube face's
    // sector. The ray from the light through the top centre of the block at (1.5, 0.25, 0)
    // meets the floor at x = 2 (the shadow spans x ∈ [1.75, 2.33]); the floor at x = 1
    // and x = 3 sees the light past the block.
    let blocks = [Vec3::X, -Vec3::X, Vec3::Z, -Vec3::Z];
    let mut objects = vec![floor(8)];
    objects.extend(blocks.map(|d| block(d * 1.5 + Vec3::Y * 0.25, 0.25)));
    let s = scene(point(Vec3::new(0.0, 2.0, 0.0)), shadows_on(), objects, 240);
    let maps = ShadowMaps::build(&s);
    assert_eq!(maps.get(0).map(|m| (m.kind, m.faces.len())), Some((MapKind::Cube, 6)));
    let occluded = blocks.map(|d| d * 2.0);
    let mut lit = blocks.map(|d| d * 1.0).to_vec();
    lit.extend(blocks.map(|d| d * 3.0));
    lit.push(Vec3::new(0.05, 0.0, 0.05)); // straight down: the −Y face
    check_points(&s, Shading::Phong, &occluded, &lit);
}

#[test]
fn a_distant_point_light_still_casts_its_shadow() {
    // 1000 units away along (−1, 2, 0): nearly parallel rays through the block's centre
    // meet the floor at x ≈ 0.75. The constant bias scales with the scene, not with the
    // map's depth range (here hundreds of units), so the shadow stays.
    let light = point(Vec3::new(-1.0, 2.0, 0.0).normalize() * 1000.0);
    let s = scene(light, shadows_on(), floating_block(), 200);
    let occluded = [Vec3::new(0.75, 0.0, 0.0), Vec3::new(0.7, 0.0, 0.1)];
    let lit = [Vec3::new(-0.6, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.8)];
    check_points(&s, Shading::Phong, &occluded, &lit);
}

#[test]
fn directional_light_occluded_point_is_dark_and_clear_point_is_lit() {
    // Light travelling along (0.6, −1, 0.2): the block's centre shadows (0.9, 0, 0.3).
    let light = directional(Vec3::new(0.6, -1.0, 0.2));
    let s = scene(light, shadows_on(), floating_block(), 200);
    assert_eq!(ShadowMaps::build(&s).get(0).map(|m| m.kind), Some(MapKind::Directional));
    let occluded = [Vec3::new(0.9, 0.0, 0.3), Vec3::new(1.0, 0.0, 0.2)];
    let lit = [Vec3::new(-0.6, 0.0, 0.0), Vec3::new(2.0, 0.0, 2.0)];
    check_points(&s, Shading::Phong, &occluded, &lit);
}

#[test]
fn every_shading_method_shows_the_shadow() {
    // Floor quads of 0.25: a flat polygon's centroid lies within 0.18 of any of its
    // points, so the polygons around the shadow's centre (1.2, 0, 0) are wholly in the
    // shadow of the block (half-size 0.35 here, a shadow about 1.1 wide). Gouraud's
    // vertices there are all shadowed too, but it tests the shadow per pixel anyway.
    let light = spot(Vec3::new(-2.0, 4.0, 0.0), Vec3::new(2.0, -4.0, 0.0), 35.0);
    let objects = vec![floor(32), block(Vec3::new(0.0, 1.5, 0.0), 0.35)];
    let s = scene(light, shadows_on(), objects, 200);
    for method in Shading::ALL {
        let frame = common::frame_as(&s, method);
        let (col, row) = pixel_of(&s, Vec3::new(1.2, 0.0, 0.01));
        let dark = frame.at(col, row);
        assert!(close(dark, ambient(&s), 2.0 * LEVEL), "{method:?}: {dark} not dark");
        // Lit: as the same method renders it without shadows.
        let unshadowed =
            common::frame_with(&s.with_shading(method), &ShadowMaps::none(), PixelPath::Wide);
        let (col, row) = pixel_of(&s, Vec3::new(-0.8, 0.0, 0.6));
        let (got, lit) = (frame.at(col, row), unshadowed.at(col, row));
        assert!(close(got, lit, LEVEL) && lit.x > 0.3, "{method:?}: {got} not lit ({lit})");
    }
}

/// The lights of the acne tests: about 80° off the floor's normal at its centre.
fn grazing_lights() -> [Light; 3] {
    [
        spot(Vec3::new(-6.0, 1.0, 0.0), Vec3::new(6.0, -1.0, 0.0), 40.0),
        point(Vec3::new(-5.0, 0.9, 0.5)),
        directional(Vec3::new(1.0, -0.17, 0.3)),
    ]
}

/// How many pixels of the floor lit by `light` differ from the unshadowed render by
/// more than one level, and the largest difference.
fn acne(light: &Light, settings: ShadowSettings) -> (usize, f32) {
    let s = scene(light.clone(), settings, vec![floor(16)], 160);
    let with = common::frame_as(&s, Shading::Phong);
    let without =
        common::frame_with(&s.with_shading(Shading::Phong), &ShadowMaps::none(), PixelPath::Wide);
    let d: Vec<f32> = (with.pixels().iter().zip(without.pixels()))
        .map(|(a, b)| (*a - b).abs().max_element())
        .collect();
    (d.iter().filter(|&&d| d > LEVEL).count(), d.iter().copied().fold(0.0, f32::max))
}

#[test]
fn without_any_bias_the_plane_shows_acne_and_a_tenth_of_the_default_suffices() {
    // The acne test can fail: with no bias at all, rounding alone shadows thousands of
    // pixels. With the receiver-plane depth a tenth of the default constant bias, or half
    // a texel of slope bias, is already enough.
    for light in grazing_lights() {
        let none = ShadowSettings { bias: 0.0, slope_bias: 0.0, ..shadows_on() };
        assert!(acne(&light, none).0 > 1000, "{light:?}: {:?}", acne(&light, none));
        for (bias, slope_bias) in [(0.0002, 0.0), (0.0, 0.5)] {
            let small = ShadowSettings { bias, slope_bias, ..shadows_on() };
            assert_eq!(acne(&light, small).0, 0, "{light:?}: bias {bias}, {slope_bias}");
        }
    }
}

#[test]
fn no_acne_on_a_plane_lit_at_grazing_angles() {
    // Nothing but the floor, lit from about 80° off its normal and more toward the far
    // side; it shadows itself only through acne. Every pixel must equal the unshadowed
    // render, for every kind of light and filter size.
    for light in grazing_lights() {
        for pcf in [0, 1, 3, 7] {
            let (pixels, worst) = acne(&light, ShadowSettings { pcf, ..shadows_on() });
            assert_eq!(pixels, 0, "{light:?} pcf {pcf}: {pixels} pixels differ, up to {worst}");
        }
    }
}

/// The world size of one texel of light 0's (single-face) map on the floor, along the
/// light's direction of incidence `cos θ`: `s / cos θ`.
fn texel_on_floor(maps: &ShadowMaps, at: Vec3, cos_theta: f32) -> f32 {
    let face = &maps.get(0).unwrap().faces[0];
    let d = face.view.eye(at).z;
    face.view.texel_size(d, face.size) / cos_theta
}

/// The camera moved over `x = 1`, looking straight down: every ray to the floor beyond
/// `x = 0.5` stays at `x > 0.5`, clear of the cube `[−0.5, 0.5]³ + (0, 0.5, 0)`.
fn beside(mut s: Scene) -> Scene {
    s.camera.eye = Vec3::new(1.0, 9.0, 0.001);
    s.camera.target = Vec3::new(1.0, 0.0, 0.0);
    s
}

/// Walks the image row through `z = 0` from the cube's base edge at `x = 0.5` outward and
/// returns the floor distance from that edge to the first pixel that is dark (below the
/// midpoint of ambient and lit), if any.
fn shadow_gap(s: &Scene, frame: &Frame) -> Option<f32> {
    let (_, row) = pixel_of(s, Vec3::new(0.5, 0.0, 0.0));
    let (start, _) = pixel_of(s, Vec3::new(0.5, 0.0, 0.0));
    for col in start..s.image.width {
        let q = floor_point(s, col, row);
        if q.x <= 0.5 {
            continue; // the cube's own side face
        }
        let lit = unshadowed(s, q);
        let mid = 0.5 * (lit + ambient(s));
        if frame.at(col, row).max_element() < mid.max_element() {
            return Some(q.x - 0.5);
        }
    }
    None
}

#[test]
fn a_cube_on_the_floor_shadows_it_from_its_base_no_peter_panning() {
    // A unit cube standing on the floor, light from the −x side 45° up (and a spot from
    // the same direction): its shadow lies on x ∈ [0.5, 1.5] and must start at its base
    // edge x = 0.5 — no lit gap wider than one texel (its footprint on the floor).
    let cube_on_floor = || vec![floor(4), block(Vec3::new(0.0, 0.5, 0.0), 0.5)];
    let down = Vec3::new(1.0, -1.0, 0.0);
    let lights = [directional(down), spot(Vec3::new(-3.0, 3.5, 0.0), down, 30.0)];
    for light in lights {
        for pcf in [0, 1, 2] {
            let settings = ShadowSettings { map_size: 256, pcf, ..shadows_on() };
            let s = beside(scene(light.clone(), settings, cube_on_floor(), 640));
            let maps = ShadowMaps::build(&s);
            let frame = common::frame_with(&s.with_shading(Shading::Phong), &maps, PixelPath::Wide);
            let texel = texel_on_floor(&maps, Vec3::new(0.5, 0.0, 0.0), down.normalize().y.abs());
            let gap = shadow_gap(&s, &frame).expect("no shadow found beside the cube");
            assert!(gap <= texel, "{light:?} pcf {pcf}: gap {gap} wider than a texel {texel}");
        }
    }
}

#[test]
fn the_gap_measure_sees_peter_panning_from_an_excessive_bias() {
    // The same measure must catch a detached shadow: a constant bias of 30% of the depth
    // range lifts the shadow off the base by far more than a texel.
    let down = Vec3::new(1.0, -1.0, 0.0);
    let settings = ShadowSettings { map_size: 256, bias: 0.3, ..shadows_on() };
    let objects = vec![floor(4), block(Vec3::new(0.0, 0.5, 0.0), 0.5)];
    let s = beside(scene(directional(down), settings, objects, 400));
    let maps = ShadowMaps::build(&s);
    let frame = common::frame_with(&s.with_shading(Shading::Phong), &maps, PixelPath::Wide);
    let texel = texel_on_floor(&maps, Vec3::new(0.5, 0.0, 0.0), down.normalize().y.abs());
    assert!(shadow_gap(&s, &frame).is_none_or(|gap| gap > 4.0 * texel));
}

#[test]
fn objects_that_do_not_cast_or_receive_are_left_out() {
    let light = spot(Vec3::new(0.0, 4.0, 0.0), -Vec3::Y, 35.0);
    let objects = || vec![floor(8), block(Vec3::new(0.0, 0.5, 0.0), 0.25)];
    let mut s = scene(light, shadows_on(), objects(), 200);
    let (col, row) = pixel_of(&s, Vec3::ZERO);
    let lit = unshadowed(&s, floor_point(&s, col, row));
    s.objects[1].cast_shadows = false;
    assert!(close(common::frame(&s).at(col, row), lit, 2.0 * LEVEL), "non-caster casts");
    s.objects[1].cast_shadows = true;
    s.objects[0].receive_shadows = false;
    assert!(close(common::frame(&s).at(col, row), lit, 2.0 * LEVEL), "non-receiver dark");
    s.objects[0].receive_shadows = true;
    s.illumination.lights[0].shadow.enabled = false;
    assert!(ShadowMaps::build(&s).is_empty());
    assert!(close(common::frame(&s).at(col, row), lit, 2.0 * LEVEL), "disabled light");
}

#[test]
fn pcf_gives_fractional_visibility_across_the_shadow_edge() {
    // Across the edge of the floating block's shadow the filtered visibility falls from
    // 1 to 0 through intermediate values, monotonically; one tap gives only 0 or 1.
    let light = directional(-Vec3::Y);
    for pcf in [0, 2] {
        let settings = ShadowSettings { map_size: 128, pcf, ..shadows_on() };
        let s = scene(light.clone(), settings, vec![floor(8), block(Vec3::Y, 1.0)], 100);
        let maps = ShadowMaps::build(&s);
        let v: Vec<f32> = (0..400)
            .map(|k| maps.visibility(0, Vec3::new(1.4 - k as f32 * 0.002, 0.0, 0.0), Vec3::Y))
            .collect();
        assert_eq!((v[0], v[399]), (1.0, 0.0));
        assert!(v.windows(2).all(|w| w[1] <= w[0]), "not monotonic: {v:?}");
        let partial = v.iter().filter(|&&x| x > 0.0 && x < 1.0).count();
        assert_eq!(partial > 0, pcf > 0, "pcf {pcf}: {partial} fractional values");
    }
}

#[test]
fn lights_at_or_among_the_geometry_do_not_panic() {
    // A point light exactly at a floor vertex, a spot inside a block, a light far away,
    // and a directional light over a single degenerate triangle: maps build, lookups and
    // renders finish, and every intensity is finite.
    let cases = [
        (point(Vec3::new(1.0, 0.0, 1.0)), vec![floor(4), block(Vec3::Y, 0.3)]),
        (spot(Vec3::Y, -Vec3::Y, 30.0), vec![floor(4), block(Vec3::Y, 0.3)]),
        (point(Vec3::new(0.0, 1e5, 0.0)), vec![floor(4)]),
        (directional(Vec3::new(0.0, -1.0, 1e-4)), vec![floor(1)]),
        (point(Vec3::ZERO), vec![]),
    ];
    for (light, objects) in cases {
        let s = scene(light.clone(), ShadowSettings { pcf: 2, ..shadows_on() }, objects, 64);
        let maps = ShadowMaps::build(&s);
        for p in [Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0), Vec3::splat(f32::NAN)] {
            let v = maps.visibility(0, p, Vec3::Y);
            assert!((0.0..=1.0).contains(&v), "{light:?} at {p}: {v}");
            assert!((0.0..=1.0).contains(&maps.visibility(0, p, Vec3::ZERO)));
        }
        let frame = common::frame_with(&s, &maps, PixelPath::Wide);
        assert!(frame.pixels().iter().all(|p| p.is_finite()), "{light:?}");
    }
    let degenerate = Mesh {
        positions: vec![Vec3::ZERO; 3],
        normals: vec![Vec3::Y; 3],
        triangles: vec![[0, 1, 2]],
        ..Mesh::default()
    };
    let s = scene(directional(-Vec3::Y), shadows_on(), vec![object("dot", degenerate)], 32);
    assert!(common::frame(&s).pixels().iter().all(|p| p.is_finite()));
}

#[test]
fn shadow_maps_are_dumped_as_png_files() {
    // A spot (one face) and a point light (six faces): seven greyscale PNGs of the maps'
    // size, named after the light and face; the nearest caster is white.
    let mut s = scene(
        spot(Vec3::new(-2.0, 4.0, 0.0), Vec3::new(2.0, -4.0, 0.0), 35.0),
        ShadowSettings { map_size: 64, ..shadows_on() },
        floating_block(),
        32,
    );
    let second = point(Vec3::new(0.0, 3.0, 0.0));
    s.illumination.lights.push(second.with_shadow(ShadowSettings { map_size: 32, ..shadows_on() }));
    let dir = std::env::temp_dir().join(format!("illum-shadow-dump-{}", std::process::id()));
    illum::shadow::dump::dump(&ShadowMaps::build(&s), &dir).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let cube = ["+x", "+y", "+z", "-x", "-y", "-z"].map(|f| format!("light1-cube-{f}.png"));
    let mut expected = vec!["light0-perspective.png".to_string()];
    expected.extend(cube);
    assert_eq!(names, expected);
    let maps = ShadowMaps::build(&s);
    let image = illum::shadow::dump::image(&maps.get(0).unwrap().faces[0]);
    assert_eq!((image.width, image.height, image.channels), (64, 64, 1));
    assert_eq!(image.data.iter().max(), Some(&255));
    let bytes = std::fs::read(dir.join("light0-perspective.png")).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    std::fs::remove_dir_all(&dir).unwrap();
    // An unwritable directory is an error naming it, not a panic.
    let blocked = std::env::temp_dir().join(format!("illum-shadow-file-{}", std::process::id()));
    std::fs::write(&blocked, b"a file").unwrap();
    let e = illum::shadow::dump::dump(&ShadowMaps::build(&s), &blocked.join("maps"));
    let e = e.unwrap_err().to_string();
    assert!(e.contains("illum-shadow-file"), "{e}");
    std::fs::remove_file(&blocked).unwrap();
}

/// Where the teapot of the default scene touches the floor (issue 10 §4: a sliver of
/// floor showed lit at pixel (320, 372) inside the spot's shadow). For every floor pixel of
/// the window whose 3 × 3 neighbourhood is wholly in a light's shadow by the geometry (a
/// ray from the surface point to the light, through the ray tracer's own world), the shadow
/// map must let at most one of its nine PCF taps through (a tap can reach past the edge
/// of the shadow, whose texels are larger than pixels here). Returns the pixels where
/// more comes through.
fn contact_leaks(scene: &Scene) -> Vec<(u32, u32, usize, f32)> {
    use illum::shade::inspect::Inspector;
    use illum::trace::ray::{offset_origin, Ray};
    let maps = ShadowMaps::build(scene);
    let inspector = Inspector::new(scene, &maps).unwrap();
    let world = illum::trace::world::World::new(scene);
    let floor = scene.objects.iter().position(|o| o.name == "floor").unwrap();
    let (cols, rows) = (285..356u32, 350..392u32);
    let blocked = |col: u32, row: u32, k: usize| -> Option<bool> {
        let probe = inspector.probe(col, row).unwrap()?;
        let to = scene.illumination.lights[k].position().unwrap() - probe.p;
        let ray = Ray::new(offset_origin(probe.p, probe.n), to.normalize());
        (probe.object == floor).then(|| world.nearest(&ray, 0.0, to.length() * 0.999).is_some())
    };
    let mut leaks = Vec::new();
    for (row, col) in rows.flat_map(|r| cols.clone().map(move |c| (r, c))) {
        let Some(probe) = inspector.probe(col, row).unwrap() else { continue };
        for (k, light) in probe.lights.iter().enumerate() {
            let around = (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)));
            let mut around = around.map(|(dx, dy)| {
                blocked(col.wrapping_add_signed(dx), row.wrapping_add_signed(dy), k)
            });
            if around.all(|b| b == Some(true)) && light.visibility > 1.5 / 9.0 {
                leaks.push((col, row, k, light.visibility));
            }
        }
    }
    leaks
}

#[test]
fn the_default_scenes_contact_shadow_is_dark() {
    let scene = illum::scene::default_scene();
    assert_eq!(contact_leaks(&scene), vec![]);
    // The check has teeth: with the spot's bias at the default 0.002 (the scene sets
    // 0.0005), light leaks in under the teapot's base.
    let mut biased = scene.clone();
    biased.illumination.lights[1].shadow.bias = 0.002;
    let leaks = contact_leaks(&biased);
    assert!(leaks.iter().any(|&(_, _, k, v)| k == 1 && v == 1.0), "{leaks:?}");
}

/// Every depth of every face of every light's map in `maps`, copied (into fresh memory).
fn depths(maps: &ShadowMaps) -> Vec<Vec<f32>> {
    let lights = maps.shadowed_lights().into_iter().filter_map(|i| maps.get(i));
    lights.flat_map(|m| m.faces.iter()).map(|f| f.depth.clone()).collect()
}

/// How many texels of the faces `a` and `b` differ in their bits.
fn differing(a: &[Vec<f32>], b: &[Vec<f32>]) -> usize {
    let texels = a.iter().zip(b).flat_map(|(x, y)| x.iter().zip(y));
    texels.filter(|(x, y)| x.to_bits() != y.to_bits()).count()
}

/// Maps are built in the buffers of maps dropped before ([`illum::shadow::spare`]): built
/// again after other maps used (and dirtied) those buffers, a scene's cube map is the same
/// bit for bit as the first time.
#[test]
fn maps_built_in_reused_buffers_equal_maps_built_in_fresh_ones() {
    let settings = shadows_on();
    let first = scene(point(Vec3::new(0.3, 2.0, -0.2)), settings, floating_block(), 64);
    let fresh = depths(&ShadowMaps::build(&first));
    assert_eq!(fresh.len(), 6, "a cube map");
    let other = scene(point(Vec3::new(-1.0, 3.0, 1.5)), settings, floating_block(), 64);
    let dirtied = depths(&ShadowMaps::build(&other));
    assert!(differing(&dirtied, &fresh) > 1000, "the other light's map must differ");
    let again = depths(&ShadowMaps::build(&first));
    assert_eq!(again.len(), fresh.len());
    assert_eq!(differing(&again, &fresh), 0, "texels differing from the first build");
}

/// A scene whose lights' maps have two sizes draws them in two kept frames (one a size,
/// [`illum::shadow::spare`]): built again after another scene's maps of the same two sizes
/// used them, its maps are the same bit for bit as the first time.
#[test]
fn maps_of_two_sizes_built_in_reused_frames_equal_the_first_build() {
    let two_sizes = |spot_at: Vec3, point_at: Vec3| {
        let big = ShadowSettings { map_size: 96, ..shadows_on() };
        let small = ShadowSettings { map_size: 48, ..shadows_on() };
        let mut s = scene(spot(spot_at, -spot_at, 35.0), big, floating_block(), 64);
        s.illumination.lights.push(point(point_at).with_shadow(small));
        s
    };
    let first = two_sizes(Vec3::new(-2.0, 4.0, 0.0), Vec3::new(0.3, 2.0, -0.2));
    let other = two_sizes(Vec3::new(1.5, 3.0, 1.0), Vec3::new(-1.0, 3.0, 1.5));
    let fresh = depths(&ShadowMaps::build(&first));
    assert_eq!(
        fresh.iter().map(Vec::len).collect::<Vec<_>>(),
        [vec![96 * 96], vec![48 * 48; 6]].concat()
    );
    let dirtied = depths(&ShadowMaps::build(&other));
    assert!(differing(&dirtied, &fresh) > 1000, "the other scene's maps must differ");
    for _ in 0..2 {
        let again = depths(&ShadowMaps::build(&first));
        assert_eq!(again.len(), fresh.len());
        assert_eq!(differing(&again, &fresh), 0, "texels differing from the first build");
    }
}
