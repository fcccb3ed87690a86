//! The data behind every plot (closed forms, monotonicity, the cone cut) and that every
//! plot renders to a real PNG and SVG.

use approx::assert_abs_diff_eq;
use illum::lighting::attenuation::Attenuation;
use illum::lighting::fresnel::{GOLD, METALS};
use illum::plot::attenuation::{attenuation_figure, attenuation_series};
use illum::plot::cos_power::{cos_power_figure, cos_power_series, DEFAULT_N_S};
use illum::plot::fresnel::{fresnel_figure, fresnel_series, metal, Band, DEFAULT_DIELECTRICS};
use illum::plot::levels::{ladder, levels_figure, levels_series};
use illum::plot::scanline::{derivative, read_row, scanline_figure, Channel, ScanlineView};
use illum::plot::spot::{spot_figure, spot_series};
use illum::plot::{clip_runs, render, render_bytes, Figure, Format, Series, DEFAULT_SIZE};
use std::path::PathBuf;

fn dielectrics() -> Vec<(String, f32)> {
    DEFAULT_DIELECTRICS.iter().map(|(n, e)| (n.to_string(), *e)).collect()
}

fn y(s: &Series, x: f64) -> f64 {
    s.y_near(x).unwrap()
}

#[test]
fn cos_power_values_symmetry_and_narrowing() {
    let series = cos_power_series(&DEFAULT_N_S, 360);
    assert_eq!(series.len(), 6);
    for (s, n) in series.iter().zip(DEFAULT_N_S) {
        assert_eq!(s.label, format!("nₛ = {n}"));
        assert_abs_diff_eq!(y(s, 0.0), 1.0, epsilon = 1e-6);
        assert_abs_diff_eq!(y(s, 60.0), 0.5f64.powf(n), epsilon = 1e-6);
        assert_abs_diff_eq!(y(s, 90.0), 0.0, epsilon = 1e-6);
        for (a, b) in s.points.iter().zip(s.points.iter().rev()) {
            assert_abs_diff_eq!(a.1, b.1, epsilon = 1e-6); // cos is even
        }
        // Falls off monotonically from φ = 0 toward ±90°.
        let right: Vec<f64> = s.points.iter().filter(|p| p.0 >= 0.0).map(|p| p.1).collect();
        assert!(right.windows(2).all(|w| w[1] <= w[0]), "n_s = {n}");
    }
    // A larger n_s gives a narrower highlight at every φ ≠ 0.
    for pair in series.windows(2) {
        for (a, b) in pair[0].points.iter().zip(&pair[1].points) {
            assert!(b.1 <= a.1 + 1e-9);
        }
    }
}

#[test]
fn fresnel_data_matches_closed_forms() {
    let series = fresnel_series(&dielectrics(), &METALS, Band::G, false, 90).unwrap();
    assert_eq!(series.len(), 3 + 4);
    for (s, (_, eta)) in series.iter().zip(DEFAULT_DIELECTRICS) {
        let eta = eta as f64;
        // Normal incidence: ((η − 1)/(η + 1))²; grazing: 1.
        assert_abs_diff_eq!(y(s, 0.0), ((eta - 1.0) / (eta + 1.0)).powi(2), epsilon = 1e-6);
        assert_abs_diff_eq!(y(s, 90.0), 1.0, epsilon = 1e-4);
        assert!(s.points.windows(2).all(|w| w[1].1 >= w[0].1 - 1e-7), "{}", s.label);
    }
    assert_abs_diff_eq!(y(&series[0], 0.0), 0.04, epsilon = 1e-6); // glass: 4 %
    for (s, m) in series[3..].iter().zip(METALS) {
        let (eta, k) = (m.eta[1] as f64, m.k[1] as f64);
        let normal = ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
        assert_abs_diff_eq!(y(s, 0.0), normal, epsilon = 1e-5);
        assert_abs_diff_eq!(y(s, 90.0), 1.0, epsilon = 1e-4);
        assert!(s.label.starts_with(m.name));
    }
    // Metals reflect far more than dielectrics at normal incidence.
    assert!(series[3..].iter().all(|m| y(m, 0.0) > 0.5));
    assert!(series[..3].iter().all(|d| y(d, 0.0) < 0.2));
    // Schlick's curves are dashed and exact at the ends.
    let with = fresnel_series(&dielectrics()[..1], &[], Band::G, true, 90).unwrap();
    assert_eq!(with.len(), 2);
    assert_abs_diff_eq!(y(&with[1], 0.0), 0.04, epsilon = 1e-6);
    assert_eq!(with[1].colour, with[0].colour);
}

#[test]
fn fresnel_rejects_bad_input() {
    let err = metal("tin").unwrap_err();
    assert!(err.0.contains("tin") && err.0.contains("gold"), "{err}");
    assert_eq!(metal("Gold").unwrap(), GOLD);
    let bad = vec![("glass".to_string(), -1.5)];
    assert!(fresnel_series(&bad, &[], Band::R, false, 10).unwrap_err().0.contains("glass"));
}

#[test]
fn attenuation_clamped_unclamped_and_inverse_square() {
    let a = Attenuation { a0: 0.25, a1: 0.1, a2: 0.05, clamp: true };
    let [clamped, free, inverse] =
        <[Series; 3]>::try_from(attenuation_series(a, 10.0, 100).unwrap()).unwrap();
    let f = |d: f64| 1.0 / (0.25 + 0.1 * d + 0.05 * d * d);
    for d in [0.0, 1.0, 3.0, 5.0, 10.0] {
        assert_abs_diff_eq!(y(&free, d), f(d), epsilon = 1e-5);
        assert_abs_diff_eq!(y(&clamped, d), f(d).min(1.0), epsilon = 1e-5);
    }
    assert_abs_diff_eq!(y(&free, 0.0), 4.0, epsilon = 1e-5); // 1/a0
    assert_abs_diff_eq!(y(&clamped, 0.0), 1.0, epsilon = 1e-6);
    assert_abs_diff_eq!(y(&inverse, 2.0), 0.25, epsilon = 1e-12);
    assert_eq!(inverse.points[0].0, 0.1, "1/d² starts after d = 0");
    for s in [&clamped, &free, &inverse] {
        assert!(s.points.windows(2).all(|w| w[1].1 <= w[0].1), "{} falls with d", s.label);
    }
    assert!(clamped.points.iter().all(|p| p.1 <= 1.0));
}

#[test]
fn attenuation_rejects_bad_parameters() {
    let ok = Attenuation { a0: 1.0, a1: 0.0, a2: 0.0, clamp: true };
    let cases = [
        (Attenuation { a1: -0.1, ..ok }, 10.0, "--a1"),
        (Attenuation { a0: 0.0, ..ok }, 10.0, "cannot all be 0"),
        (Attenuation { a2: f32::NAN, ..ok }, 10.0, "--a2"),
        (ok, 0.0, "--d-max"),
    ];
    for (a, d_max, needle) in cases {
        let err = attenuation_series(a, d_max, 10).unwrap_err();
        assert!(err.0.contains(needle), "{err}");
    }
}

#[test]
fn spot_cos_power_and_cone_cut() {
    let series = spot_series(&[1.0, 2.0, 10.0], Some(30.0), 180).unwrap();
    for (s, p) in series.iter().zip([1.0, 2.0, 10.0]) {
        assert_abs_diff_eq!(y(s, 0.0), 1.0, epsilon = 1e-6);
        assert_abs_diff_eq!(y(s, 20.0), 20f64.to_radians().cos().powf(p), epsilon = 1e-5);
        assert_abs_diff_eq!(y(s, -29.0), 29f64.to_radians().cos().powf(p), epsilon = 1e-5);
        // The cone: nothing beyond δ = 30°, on both sides.
        assert!(s.points.iter().filter(|q| q.0.abs() > 30.0 + 1e-9).all(|q| q.1 == 0.0));
        assert!(s.points.iter().filter(|q| q.0.abs() < 30.0 - 1e-9).all(|q| q.1 > 0.0));
    }
    let open = spot_series(&[1.0], None, 180).unwrap();
    assert_abs_diff_eq!(y(&open[0], 60.0), 0.5, epsilon = 1e-6);
    assert_abs_diff_eq!(y(&open[0], 90.0), 0.0, epsilon = 1e-6);
    let fig = spot_figure(&[1.0], Some(30.0)).unwrap();
    let marks: Vec<f64> = fig.panels[0].markers.iter().map(|m| m.x).collect();
    assert_eq!(marks, [-30.0, 30.0]);
    assert!(spot_series(&[1.0], Some(0.0), 10).unwrap_err().0.contains("--cone"));
    assert!(spot_series(&[1.0], Some(91.0), 10).is_err());
    assert!(spot_series(&[-1.0], None, 10).unwrap_err().0.contains("--exponents"));
}

#[test]
fn levels_ladder_formula() {
    let (i0, n) = (0.01f32, 8);
    let l = ladder(i0, n).unwrap();
    assert_eq!(l.len(), 9);
    assert_abs_diff_eq!(l[0], 0.01, epsilon = 1e-6);
    assert_abs_diff_eq!(l[8], 1.0, epsilon = 1e-6);
    let r = (1.0f64 / 0.01).powf(1.0 / 8.0);
    for w in l.windows(2) {
        assert_abs_diff_eq!(w[1] / w[0], r, epsilon = 1e-4);
    }
    let s = levels_series(i0, n).unwrap();
    assert_eq!(s[0].points.len(), 9);
    assert!(s[0].dots);
    assert_abs_diff_eq!(s[1].points[4].1, 0.01 + 0.99 * 0.5, epsilon = 1e-6);
    // The figure's second panel is log₁₀ Iₖ: a straight line from −2 to 0.
    let log = &levels_figure(i0, n).unwrap().panels[1].series[0];
    for (k, p) in log.points.iter().enumerate() {
        assert_abs_diff_eq!(p.1, -2.0 + 2.0 * k as f64 / 8.0, epsilon = 1e-5);
    }
    assert!(ladder(0.0, 8).unwrap_err().0.contains("--i0"));
    assert!(ladder(1.0, 8).unwrap_err().0.contains("--i0"));
    assert!(ladder(0.01, 0).unwrap_err().0.contains("-n"));
}

/// A temporary file path unique to this test process.
fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("illum-plot-{}-{name}", std::process::id()))
}

/// A `width`-pixel PNG row: grey rising linearly to x = 10, then falling more slowly
/// (the piecewise-linear profile Gouraud shading gives across a polygon edge).
fn write_profile_png(path: &PathBuf, colour: png::ColorType) -> Vec<u8> {
    let (w, h) = (20u32, 3u32);
    let grey: Vec<u8> =
        (0..w).map(|x| if x <= 10 { 20 * x } else { 200 - 8 * (x - 10) } as u8).collect();
    let samples = colour.samples();
    let mut data = Vec::new();
    for _ in 0..h {
        for &g in &grey {
            data.extend(std::iter::repeat_n(g, samples.min(3)));
            if samples == 4 {
                data.push(255);
            }
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(colour);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&data).unwrap();
    grey
}

#[test]
fn scanline_reads_rows_and_differentiates() {
    for colour in [png::ColorType::Grayscale, png::ColorType::Rgb, png::ColorType::Rgba] {
        let path = temp(&format!("profile-{colour:?}.png"));
        let grey = write_profile_png(&path, colour);
        let row = read_row(&path, 1, Channel::Luma).unwrap();
        for (v, g) in row.iter().zip(&grey) {
            assert_abs_diff_eq!(*v, *g as f64 / 255.0, epsilon = 1e-9);
        }
        let d = derivative(&row, 1);
        // Piecewise constant slopes: +20/255 before the kink, −8/255 after it.
        assert_abs_diff_eq!(d[5], 20.0 / 255.0, epsilon = 1e-9);
        assert_abs_diff_eq!(d[15], -8.0 / 255.0, epsilon = 1e-9);
        assert_abs_diff_eq!(d[0], 20.0 / 255.0, epsilon = 1e-9); // one-sided at the end
        std::fs::remove_file(&path).unwrap();
    }
    let path = temp("rows.png");
    write_profile_png(&path, png::ColorType::Rgb);
    let err = read_row(&path, 3, Channel::R).unwrap_err();
    assert!(err.0.contains("row 3") && err.0.contains(&path.display().to_string()), "{err}");
    let missing = temp("missing.png");
    assert!(read_row(&missing, 0, Channel::G).unwrap_err().0.contains("missing.png"));
    let profile = vec![("a".to_string(), read_row(&path, 0, Channel::B).unwrap())];
    let view = ScanlineView { row: 0, channel: Channel::B, columns: Some((5, 15)), span: 2 };
    let fig = scanline_figure(&profile, view).unwrap();
    let xs: Vec<f64> = fig.panels[0].series[0].points.iter().map(|p| p.0).collect();
    assert_eq!((xs[0], xs[xs.len() - 1], xs.len()), (5.0, 15.0, 11));
    // Span 2 across the kink at x = 10: (I[12] − I[8]) / 4.
    assert_abs_diff_eq!(
        y(&fig.panels[1].series[0], 10.0),
        (184.0 - 160.0) / 255.0 / 4.0,
        epsilon = 1e-9
    );
    let bad = ScanlineView { columns: Some((15, 25)), ..view };
    assert!(scanline_figure(&profile, bad).unwrap_err().0.contains("columns"));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn clipping_splits_curves_at_the_range() {
    let points = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, f64::INFINITY), (4.0, 0.5)];
    let runs = clip_runs(&points, &(0.0..1.0));
    assert_eq!(runs.len(), 3);
    assert_eq!(runs[0], vec![(0.0, 0.0), (0.5, 1.0)]);
    assert_eq!(runs[1], vec![(1.5, 1.0), (2.0, 0.0)]);
    assert_eq!(runs[2], vec![(4.0, 0.5)]);
}

fn figures() -> Vec<(&'static str, Figure)> {
    let a = Attenuation { a0: 0.25, a1: 0.1, a2: 0.05, clamp: true };
    let profile = vec![("ramp".to_string(), (0..100).map(|x| x as f64 / 100.0).collect())];
    let view = ScanlineView { row: 0, channel: Channel::Luma, columns: None, span: 1 };
    vec![
        ("cos-power", cos_power_figure(&DEFAULT_N_S).unwrap()),
        ("fresnel", fresnel_figure(&dielectrics(), &METALS, Band::G, true).unwrap()),
        ("attenuation", attenuation_figure(a, 10.0).unwrap()),
        ("spot", spot_figure(&[1.0, 10.0], Some(30.0)).unwrap()),
        ("levels", levels_figure(0.01, 16).unwrap()),
        ("scanline", scanline_figure(&profile, view).unwrap()),
    ]
}

#[test]
fn every_plot_renders_png_with_curves() {
    for (name, fig) in figures() {
        let bytes = render_bytes(&fig, Format::Png, DEFAULT_SIZE).unwrap();
        assert!(bytes.len() > 5_000, "{name}: {} bytes", bytes.len());
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), DEFAULT_SIZE, "{name}");
        let pixels: Vec<&[u8]> = buf.chunks(3).collect();
        let white = pixels.iter().filter(|p| p.iter().all(|&c| c == 255)).count();
        assert!(white > pixels.len() / 2, "{name}: a white background");
        // The first palette colour (0, 114, 178) is the first curve's.
        let blue = pixels.iter().filter(|p| p[2] > 150 && p[0] < 40 && p[1] > 90 && p[1] < 140);
        assert!(blue.count() > 100, "{name}: the first curve is drawn");
        let dark = pixels.iter().filter(|p| p.iter().all(|&c| c < 90)).count();
        assert!(dark > 500, "{name}: text and axes are drawn ({dark} dark pixels)");
    }
}

#[test]
fn every_plot_renders_svg_with_text() {
    for (name, fig) in figures() {
        let svg =
            String::from_utf8(render_bytes(&fig, Format::Svg, DEFAULT_SIZE).unwrap()).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{name}");
        assert!(svg.contains("<polyline") || svg.contains("<path"), "{name}: curves");
        let title = fig.title.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        assert!(svg.contains(&title), "{name}: the title is text");
        assert!(svg.contains("sans-serif"));
        assert!(svg.len() > 5_000, "{name}");
    }
}

#[test]
fn render_writes_files_and_checks_names() {
    let fig = cos_power_figure(&[1.0, 10.0]).unwrap();
    for ext in ["png", "svg"] {
        let path = temp(&format!("cos.{ext}"));
        render(&fig, &path, (400, 300)).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 2_000);
        std::fs::remove_file(&path).unwrap();
    }
    let err = render(&fig, &temp("cos.jpg"), (400, 300)).unwrap_err().to_string();
    assert!(err.contains(".png or .svg"), "{err}");
    let err = render_bytes(&fig, Format::Png, (10, 10)).unwrap_err().to_string();
    assert!(err.contains("too small") || err.contains("out of range"), "{err}");
    let dir = temp("no-such-dir").join("cos.png");
    let err = format!("{:#}", render(&fig, &dir, (400, 300)).unwrap_err());
    assert!(err.contains("no-such-dir"), "{err}");
}

/// `--ns` takes what the material key `ns` takes: a number ≥ 0.
#[test]
fn cos_power_refuses_exponents_the_model_does_not_take() {
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let err = cos_power_figure(&[1.0, bad]).unwrap_err();
        assert!(err.to_string().contains("--ns"), "{err}");
    }
    assert!(cos_power_figure(&[0.0]).is_ok());
}
