//! `illum figures`: every figure of the lecture is written, decodes, and is not blank;
//! the diagrams show the laws they name (checked against the closed forms, not the
//! functions that drew them); bad `-o` and `--scale` fail cleanly.

use glam::{Vec2, Vec3};
use illum::figures::{interpolation, vectors, ENTRIES};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The figures drawn as plots or diagrams, which are also written as SVG.
const WITH_SVG: [&str; 10] = [
    "vectors",
    "cos-power",
    "fresnel",
    "attenuation",
    "warn-curves",
    "snell",
    "levels",
    "gouraud-scanline",
    "mach-profile",
    "phong-normals",
];

fn test_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figures").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn illum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum")).args(args).output().expect("illum runs")
}

/// The RGB(A) pixels of a PNG file, as `[r, g, b]`.
fn pixels(path: &Path) -> Vec<[u8; 3]> {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let samples = info.color_type.samples();
    buf[..info.buffer_size()].chunks(samples).map(|p| [p[0], p[1], p[2]]).collect()
}

/// Distinct colours, and the fraction of pixels unlike the commonest (the background).
fn content(pixels: &[[u8; 3]]) -> (usize, f64) {
    let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
    pixels.iter().for_each(|p| *counts.entry(*p).or_default() += 1);
    let background = counts.values().copied().max().unwrap_or(0);
    (counts.len(), 1.0 - background as f64 / pixels.len() as f64)
}

#[test]
fn every_figure_is_written_with_content_and_indexed() {
    let dir = test_dir("all");
    let out = illum(&["figures", "-o", dir.to_str().unwrap(), "--scale", "0.25"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let index = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for entry in &ENTRIES {
        let png = dir.join(format!("{}.png", entry.name));
        let (colours, drawn) = content(&pixels(&png));
        assert!(colours >= 16, "{}: only {colours} colours", entry.name);
        assert!(drawn >= 0.02, "{}: only {:.1} % of pixels drawn", entry.name, drawn * 100.0);
        let svg = dir.join(format!("{}.svg", entry.name));
        assert_eq!(svg.exists(), WITH_SVG.contains(&entry.name), "{}", svg.display());
        if svg.exists() {
            let text = std::fs::read_to_string(&svg).unwrap();
            let shapes = text.matches("<path").count() + text.matches("<polyline").count();
            assert!(
                text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
                "{}",
                entry.name
            );
            assert!(shapes >= 5 && text.contains("<text"), "{}: {shapes} shapes", entry.name);
        }
        assert!(index.contains(&format!("## {}", entry.name)), "index lacks {}", entry.name);
        assert!(index.contains(entry.caption) && index.contains(entry.section), "{}", entry.name);
    }
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), ENTRIES.len() + WITH_SVG.len() + 1, "{names:?}");
}

#[test]
fn bad_output_and_scale_fail_cleanly() {
    let dir = test_dir("bad");
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let out = illum(&["figures", "-o", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a directory"));
    // A folder that cannot be made (under a file) is an I/O failure, not bad input.
    let under = file.join("sub");
    let out = illum(&["figures", "-o", under.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let out = illum(&["figures", "-o", dir.to_str().unwrap(), "--scale", "3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--scale"));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "nothing written beside the file");
}

fn v3((from, to): ((f64, f64), (f64, f64))) -> Vec3 {
    Vec3::new((to.0 - from.0) as f32, (to.1 - from.1) as f32, 0.0)
}

fn degrees(a: Vec3, b: Vec3) -> f32 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

#[test]
fn vector_diagram_shows_r_mirrored_and_h_bisecting() {
    let d = vectors::specular_vectors();
    let arrow = |name| v3(d.arrow(name).unwrap_or_else(|| panic!("no arrow {name}")));
    let (n, l, r, v, h) = (arrow("N"), arrow("L"), arrow("R"), arrow("V"), arrow("H"));
    assert!((n - Vec3::Y).length() < 1e-6);
    // With N = +y, the mirror of L about N negates its x and keeps its y.
    assert!((r - Vec3::new(-l.x, l.y, 0.0)).length() < 1e-5, "R = {r}, L = {l}");
    // H is the unit bisector: along L + V, at equal angles from both.
    assert!((h.length() - 1.0).abs() < 1e-5);
    assert!(h.perp_dot_2d(l + v).abs() < 1e-5, "H not along L + V");
    assert!((degrees(h, l) - degrees(h, v)).abs() < 1e-3);
    // V coplanar with L and R: α = φ/2.
    let (phi, alpha) = (degrees(v, r), degrees(n, h));
    assert!((alpha - phi / 2.0).abs() < 1e-3, "α = {alpha}, φ = {phi}");
    assert!((degrees(n, l) - vectors::THETA).abs() < 1e-3);
}

/// `a.x b.y − a.y b.x` of two vectors in the xy plane.
trait PerpDot {
    fn perp_dot_2d(self, b: Vec3) -> f32;
}

impl PerpDot for Vec3 {
    fn perp_dot_2d(self, b: Vec3) -> f32 {
        self.x * b.y - self.y * b.x
    }
}

#[test]
fn snell_diagram_obeys_snells_law() {
    let d = vectors::snell();
    let (n, l, t) =
        (v3(d.arrow("N").unwrap()), v3(d.arrow("L").unwrap()), v3(d.arrow("T").unwrap()));
    let (eta_i, eta_r) = vectors::ETAS;
    let (theta_i, theta_r) = (degrees(n, l).to_radians(), degrees(-n, t).to_radians());
    assert!((theta_r.sin() - eta_i / eta_r * theta_i.sin()).abs() < 1e-5);
    assert!((t.length() - 1.0).abs() < 1e-5 && t.y < 0.0, "T = {t}");
    // T goes on across the normal, on the far side from L.
    assert!(t.x * l.x < 0.0);
}

#[test]
fn gouraud_construction_has_the_lectures_values() {
    let [p1, p2, p3] = interpolation::VERTICES;
    let [i1, i2, i3] = interpolation::INTENSITIES;
    let y = interpolation::SCAN_Y;
    // The lecture's formulas, with the edge 1–3 taking 3 for 2.
    let edge = |(pa, ia): (Vec2, f32), (pb, ib): (Vec2, f32)| {
        let x = pb.x + (y - pb.y) / (pa.y - pb.y) * (pa.x - pb.x);
        (x, (y - pb.y) / (pa.y - pb.y) * ia + (pa.y - y) / (pa.y - pb.y) * ib)
    };
    let ((x4, i4), (x5, i5)) = (edge((p1, i1), (p2, i2)), edge((p1, i1), (p3, i3)));
    let xp = x4 + interpolation::P_FRACTION * (x5 - x4);
    let ip = (x5 - xp) / (x5 - x4) * i4 + (xp - x4) / (x5 - x4) * i5;
    let (g4, g5, gp) = interpolation::gouraud_values();
    assert!((g4 - i4).abs() < 1e-5 && (g5 - i5).abs() < 1e-5 && (gp - ip).abs() < 1e-5);
    let [(q4, _), (q5, _)] = interpolation::edge_points();
    assert!((q4.x - x4).abs() < 1e-5 && (q5.x - x5).abs() < 1e-5);
}

#[test]
fn phong_normals_follow_the_lectures_interpolation() {
    let [p1, p2, _] = interpolation::VERTICES;
    let [n1, n2, _] = interpolation::vertex_normals();
    let y = 0.7;
    let lecture = ((y - p2.y) / (p1.y - p2.y) * n1 + (p1.y - y) / (p1.y - p2.y) * n2).normalize();
    let t = (y - p1.y) / (p2.y - p1.y);
    assert!((interpolation::normal_at(n1, n2, t) - lecture).length() < 1e-5);
    // Every arrow drawn is a unit normal scaled to the same length.
    let d = interpolation::phong_normals();
    let lengths: Vec<f32> = d
        .shapes
        .iter()
        .filter_map(|s| match s {
            illum::figures::diagram::Shape::Arrow { from, to, .. } => {
                Some(v3((*from, *to)).length())
            }
            _ => None,
        })
        .collect();
    assert!(lengths.len() >= 8 && lengths.iter().all(|&l| (l - lengths[0]).abs() < 1e-5));
}
