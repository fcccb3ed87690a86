//! The spectral colour form: CIE data, conversions, named spectra, errors, and the exact
//! reduction of the per-wavelength model to per-(material, light) RGB products.

use approx::assert_abs_diff_eq;
use glam::{DVec3, Vec3};
use illum::lighting::attenuation::Attenuation;
use illum::lighting::colour::SurfaceColour;
use illum::lighting::{Illumination, Light, Material};
use illum::spectral::cmf::{cmf, CIE1931_2DEG};
use illum::spectral::named::{d65, planck};
use illum::spectral::xyz::{chromaticity, srgb_to_xyz_matrix, xyz_to_linear_srgb};
use illum::spectral::{
    surface, Sampling, SpectralError, SpectralLights, SpectralMaterial, Spectrum, SpectrumSpec,
};

fn grid() -> Sampling {
    Sampling::new(Sampling::DEFAULT_SAMPLES).unwrap()
}

fn light_rgb(spec: &SpectrumSpec, reflector: &SpectrumSpec) -> DVec3 {
    let s = grid();
    let i = Spectrum::light(spec, &s).unwrap();
    let r = Spectrum::reflectance(reflector, &s).unwrap();
    xyz_to_linear_srgb(s.xyz_of_product(&r, &i))
}

/// CIE 1960 UCS `(u, v)` from `(x, y)`.
fn uv((x, y): (f64, f64)) -> (f64, f64) {
    let d = -2.0 * x + 12.0 * y + 3.0;
    (4.0 * x / d, 6.0 * y / d)
}

#[test]
fn cmf_table_known_values_and_sums() {
    assert_eq!(cmf(555.0).y, 1.0, "ȳ peaks at 1 at 555 nm");
    assert_abs_diff_eq!(cmf(600.0).x, 1.0622, epsilon = 1e-12);
    // Halfway between rows the interpolation is the mean of the rows.
    assert_abs_diff_eq!(cmf(557.5).y, (1.0 + 0.995) / 2.0, epsilon = 1e-12);
    assert_eq!(cmf(379.0), DVec3::ZERO);
    // Σ ȳ Δλ over the 5 nm table: the CIE's 106.857 (the normalising constant of illuminant E).
    let sum: DVec3 = CIE1931_2DEG.iter().map(|r| DVec3::from_array(*r) * 5.0).sum();
    assert_abs_diff_eq!(sum.y, 106.857, epsilon = 0.002);
    // The three functions have equal areas, so the equal-energy spectrum is at x = y = 1/3.
    let (x, y) = chromaticity(sum);
    assert_abs_diff_eq!(x, 1.0 / 3.0, epsilon = 2e-5);
    assert_abs_diff_eq!(y, 1.0 / 3.0, epsilon = 2e-5);
}

#[test]
fn srgb_matrix_matches_iec_61966_2_1() {
    let m = srgb_to_xyz_matrix();
    let published = [[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]];
    for (row, expected) in published.iter().enumerate() {
        for (col, e) in expected.iter().enumerate() {
            assert_abs_diff_eq!(m.row(row)[col], *e, epsilon = 1e-4);
        }
    }
    let white = m * DVec3::ONE;
    assert_abs_diff_eq!(white.y, 1.0, epsilon = 1e-12);
    let (x, y) = chromaticity(white);
    assert_abs_diff_eq!(x, 0.3127, epsilon = 1e-12);
    assert_abs_diff_eq!(y, 0.3290, epsilon = 1e-12);
}

#[test]
fn d65_tristimulus_matches_cie() {
    assert_eq!(d65(560.0), 100.0);
    assert_abs_diff_eq!(d65(562.5), (100.0 + 98.1671) / 2.0, epsilon = 1e-9);
    let s = grid();
    let i = Spectrum::light(&SpectrumSpec::D65, &s).unwrap();
    let xyz = i.xyz(&s);
    // CIE 15: D65, 2° observer: X = 95.04, Y = 100, Z = 108.88 (5 nm summation).
    assert_abs_diff_eq!(xyz.y, 1.0, epsilon = 1e-12);
    assert_abs_diff_eq!(xyz.x, 0.9504, epsilon = 1e-4);
    assert_abs_diff_eq!(xyz.z, 1.0888, epsilon = 1e-4);
}

#[test]
fn equal_energy_reflector_under_d65_is_srgb_white() {
    // Tolerance 0.001 per channel: the CIE 5 nm D65 white is (0.31272, 0.32903), sRGB's
    // (0.3127, 0.3290); measured difference ≈ 2e-4.
    for samples in [81, 401] {
        let s = Sampling::new(samples).unwrap();
        let i = Spectrum::light(&SpectrumSpec::D65, &s).unwrap();
        let r = Spectrum::reflectance(&SpectrumSpec::EqualEnergy, &s).unwrap();
        let rgb = xyz_to_linear_srgb(s.xyz_of_product(&r, &i));
        for c in rgb.to_array() {
            assert_abs_diff_eq!(c, 1.0, epsilon = 1e-3);
        }
    }
}

#[test]
fn line_at_700nm_is_saturated_red() {
    let rgb = light_rgb(&SpectrumSpec::Line(700.0), &SpectrumSpec::EqualEnergy);
    // Outside the sRGB gamut: green and blue come out negative and output clips them to 0.
    assert!(rgb.y < 0.0 && rgb.z < 0.0, "{rgb}");
    let clipped = rgb.max(DVec3::ZERO);
    assert!(clipped.x > 1.0, "{rgb}");
    assert!(clipped.x > 100.0 * clipped.y.max(clipped.z), "{rgb}");
    // Its chromaticity is the spectrum locus at 700 nm (0.7347, 0.2653).
    let s = grid();
    let xyz = Spectrum::light(&SpectrumSpec::Line(700.0), &s).unwrap().xyz(&s);
    let (x, y) = chromaticity(xyz);
    assert_abs_diff_eq!(x, 0.7347, epsilon = 1e-4);
    assert_abs_diff_eq!(y, 0.2653, epsilon = 1e-4);
}

#[test]
fn line_between_samples_takes_interpolated_cmf() {
    let s = Sampling::new(41).unwrap(); // 10 nm spacing
    let xyz = Spectrum::light(&SpectrumSpec::Line(587.0), &s).unwrap().xyz(&s);
    let expected = cmf(580.0) * 0.3 + cmf(590.0) * 0.7;
    let (x, y) = chromaticity(xyz);
    let (ex, ey) = chromaticity(expected);
    assert_abs_diff_eq!(x, ex, epsilon = 1e-12);
    assert_abs_diff_eq!(y, ey, epsilon = 1e-12);
}

#[test]
fn blackbody_at_6504k_is_near_d65() {
    let s = grid();
    let bb = chromaticity(Spectrum::light(&SpectrumSpec::Blackbody(6504.0), &s).unwrap().xyz(&s));
    let d = chromaticity(Spectrum::light(&SpectrumSpec::D65, &s).unwrap().xyz(&s));
    // The Planckian locus at 6504 K is at (0.3135, 0.3236); D65 lies off it, 0.0032 above in
    // CIE 1960 (u, v) (its Duv), so xy differ by (−0.0008, +0.0054): tolerances 0.001, 0.006.
    assert_abs_diff_eq!(bb.0, 0.3135, epsilon = 2e-4);
    assert_abs_diff_eq!(bb.1, 0.3236, epsilon = 2e-4);
    assert_abs_diff_eq!(bb.0, d.0, epsilon = 0.001);
    assert_abs_diff_eq!(bb.1, d.1, epsilon = 0.006);
    let ((ub, vb), (ud, vd)) = (uv(bb), uv(d));
    let duv = (ud - ub).hypot(vd - vb);
    assert_abs_diff_eq!(duv, 0.0032, epsilon = 3e-4);
}

#[test]
fn planck_obeys_wien_displacement() {
    // λ_max T = 2.897 771 955 × 10⁶ nm·K.
    for t in [3000.0, 5000.0, 6504.0] {
        let peak = (3000..=20000)
            .map(|k| k as f64 * 0.1)
            .max_by(|a, b| planck(*a, t).total_cmp(&planck(*b, t)))
            .unwrap();
        assert_abs_diff_eq!(peak, 2.897_771_955e6 / t, epsilon = 0.1);
    }
    // A hotter body is bluer: the ratio B(450)/B(650) rises with T.
    let ratio = |t| planck(450.0, t) / planck(650.0, t);
    assert!(ratio(3000.0) < ratio(6000.0) && ratio(6000.0) < ratio(10000.0));
}

#[test]
fn light_normalised_to_luminance_scale() {
    let s = grid();
    let spec = SpectrumSpec::Scaled(Box::new(SpectrumSpec::Blackbody(3000.0)), 2.5);
    let i = Spectrum::light(&spec, &s).unwrap();
    assert_abs_diff_eq!(i.xyz(&s).y, 2.5, epsilon = 1e-12);
    // An incandescent light is orange: R > G > B.
    let rgb = light_rgb(&SpectrumSpec::Blackbody(3000.0), &SpectrumSpec::EqualEnergy);
    assert!(rgb.x > rgb.y && rgb.y > rgb.z, "{rgb}");
}

#[test]
fn sampled_reflectance_interpolates_and_holds_ends() {
    let s = grid();
    let spec = SpectrumSpec::Sampled(vec![(400.0, 0.2), (600.0, 0.6)]);
    let r = Spectrum::reflectance(&spec, &s).unwrap();
    let at = |l: f64| r.values()[((l - 380.0) / 5.0) as usize];
    assert_abs_diff_eq!(at(380.0), 0.2, epsilon = 1e-12);
    assert_abs_diff_eq!(at(500.0), 0.4, epsilon = 1e-12);
    assert_abs_diff_eq!(at(780.0), 0.6, epsilon = 1e-12);
    // Named spectra as reflectances peak at 1 (times scale).
    let d = Spectrum::reflectance(&SpectrumSpec::D65, &s).unwrap();
    assert_abs_diff_eq!(d.values().iter().copied().fold(0.0, f64::max), 1.0, epsilon = 1e-12);
}

#[test]
fn resample_keeps_a_linear_spectrum() {
    let (coarse, fine) = (Sampling::new(11).unwrap(), Sampling::new(401).unwrap());
    let spec = SpectrumSpec::Sampled(vec![(380.0, 0.0), (780.0, 1.0)]);
    let r = Spectrum::reflectance(&spec, &coarse).unwrap().resample(&coarse, &fine);
    let direct = Spectrum::reflectance(&spec, &fine).unwrap();
    for (a, b) in r.values().iter().zip(direct.values()) {
        assert_abs_diff_eq!(a, b, epsilon = 1e-12);
    }
}

/// The model of the lecture's third form, evaluated per wavelength sample and converted to
/// sRGB, equals the reduced RGB [`illum::lighting::Surface`] at a sample point.
#[test]
fn spectral_surface_equals_per_wavelength_model() {
    let attenuation = Attenuation { a0: 1.0, a1: 0.1, a2: 0.05, clamp: true };
    let point = Vec3::new(2.0, 3.0, 4.0);
    let direction = Vec3::new(0.3, -1.0, -0.4).normalize();
    let illum = Illumination {
        i_a: Vec3::splat(0.1),
        lights: vec![
            Light::point(point, Vec3::ONE, attenuation),
            Light::directional(direction, Vec3::ONE),
        ],
        ..Default::default()
    };
    let colour = SurfaceColour::PerChannel { k_a: Vec3::ONE, k_d: Vec3::ONE, k_s: Vec3::ONE };
    let material = Material::new("spectral", colour, 20.0);
    let specs =
        [SpectrumSpec::Scaled(Box::new(SpectrumSpec::Blackbody(3000.0)), 2.0), SpectrumSpec::D65];
    let ambient = SpectrumSpec::Scaled(Box::new(SpectrumSpec::EqualEnergy), 0.2);
    let sl = SpectralLights::new(81, &ambient, &specs).unwrap();
    let s_d = SpectrumSpec::Sampled(vec![(400.0, 0.1), (500.0, 0.7), (600.0, 0.3), (700.0, 0.8)]);
    let s_s = SpectrumSpec::Sampled(vec![(400.0, 0.9), (700.0, 0.4)]);
    let (k_a, k_d, k_s) = (0.3, 0.6, 0.4);
    let sm = SpectralMaterial::new((k_a, k_d, k_s), &s_d, &s_s, &sl.sampling).unwrap();
    let reduced = surface(&illum, &material, &sm, &sl).unwrap();

    let (p, n) = (Vec3::ZERO, Vec3::new(0.2, 1.0, 0.3).normalize());
    let v = Vec3::new(-0.5, 1.0, 1.0).normalize();
    let got = reduced.eval(p, n, v).as_dvec3();

    // Brute force: I_λ = k_a S_dλ I_aλ + Σ f(d_i) I_lλi [k_d S_dλ (N·L_i) + k_s S_sλ (N·H_i)^n_s].
    let (p, n, v) = (p.as_dvec3(), n.as_dvec3(), v.as_dvec3());
    let to_light = point.as_dvec3() - p;
    let d = to_light.length();
    let f_d = (1.0 / (1.0 + 0.1 * d + 0.05 * d * d)).min(1.0);
    let geometry = [(to_light / d, f_d), (-direction.as_dvec3(), 1.0)];
    let mut xyz = DVec3::ZERO;
    for j in 0..sl.sampling.len() {
        let (sd, ss) = (sm.s_d.values()[j], sm.s_s.values()[j]);
        let mut i_lambda = k_a * sd * sl.ambient.values()[j];
        for (i, (l, f)) in geometry.iter().enumerate() {
            let n_dot_l = n.dot(*l);
            assert!(n_dot_l > 0.0);
            let n_dot_h = n.dot((*l + v).normalize()).max(0.0);
            let i_l = sl.lights[i].values()[j];
            i_lambda += f * i_l * (k_d * sd * n_dot_l + k_s * ss * n_dot_h.powf(20.0));
        }
        xyz += sl.sampling.weights()[j] * i_lambda;
    }
    let expected = xyz_to_linear_srgb(xyz);
    assert!(expected.min_element() > 0.05, "a meaningful colour: {expected}");
    for (g, e) in got.to_array().iter().zip(expected.to_array()) {
        assert_abs_diff_eq!(*g, e, epsilon = 1e-5 * e.abs().max(1.0));
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let s = grid();
    assert_eq!(Sampling::new(0), Err(SpectralError::Samples(0)));
    assert_eq!(Sampling::new(1), Err(SpectralError::Samples(1)));
    assert!(
        matches!("D66".parse::<SpectrumSpec>(), Err(SpectralError::UnknownName(n)) if n == "D66")
    );
    let cases = [
        (vec![(500.0, 1.0)], "at least 2"),
        (vec![(500.0, 1.0), (450.0, 1.0)], "must increase"),
        (vec![(500.0, 1.0), (500.0, 1.0)], "must increase"),
        (vec![(400.0, 1.0), (500.0, -0.1)], "negative"),
        (vec![(400.0, f64::NAN), (500.0, 0.1)], "not finite"),
    ];
    for (pairs, needle) in cases {
        let err = Spectrum::reflectance(&SpectrumSpec::Sampled(pairs), &s).unwrap_err();
        assert!(err.to_string().contains(needle), "{err}");
    }
    let err = Spectrum::light(&SpectrumSpec::Line(900.0), &s).unwrap_err();
    assert!(matches!(err, SpectralError::NoLuminance(_)), "{err}");
    let err = Spectrum::reflectance(&SpectrumSpec::Line(600.0), &s).unwrap_err();
    assert_eq!(err, SpectralError::LineReflectance);
    let err = Spectrum::light(&SpectrumSpec::Blackbody(-5.0), &s).unwrap_err();
    assert!(err.to_string().contains("positive"), "{err}");
    let sl = SpectralLights::new(81, &SpectrumSpec::D65, &[SpectrumSpec::D65]).unwrap();
    let sm =
        SpectralMaterial::new((1.0, 1.0, 1.0), &SpectrumSpec::D65, &SpectrumSpec::D65, &s).unwrap();
    let err = surface(&Illumination::default(), &Material::default(), &sm, &sl).unwrap_err();
    assert!(err.to_string().contains("1 light spectra"), "{err}");
}

#[derive(serde::Deserialize, Debug)]
struct Scene {
    light: SpectrumSpec,
}

#[test]
fn scene_syntax_parses_every_form() {
    let parse = |text: &str| toml::from_str::<Scene>(text).map(|s| s.light);
    assert_eq!(parse(r#"light = "D65""#).unwrap(), SpectrumSpec::D65);
    assert_eq!(parse(r#"light = "equal-energy""#).unwrap(), SpectrumSpec::EqualEnergy);
    assert_eq!(parse("light = { blackbody = 3200 }").unwrap(), SpectrumSpec::Blackbody(3200.0));
    assert_eq!(parse("light = { line = 589.0 }").unwrap(), SpectrumSpec::Line(589.0));
    assert_eq!(
        parse("light = [[400, 0.5], [700.0, 1]]").unwrap(),
        SpectrumSpec::Sampled(vec![(400.0, 0.5), (700.0, 1.0)])
    );
    assert_eq!(
        parse(r#"light = { spectrum = "D65", scale = 2 }"#).unwrap(),
        SpectrumSpec::Scaled(Box::new(SpectrumSpec::D65), 2.0)
    );
    assert_eq!(
        parse("light = { blackbody = 5000, scale = 0.5 }").unwrap(),
        SpectrumSpec::Scaled(Box::new(SpectrumSpec::Blackbody(5000.0)), 0.5)
    );
}

#[test]
fn scene_syntax_errors_name_line_and_problem() {
    let err = |text: &str| toml::from_str::<Scene>(text).unwrap_err().to_string();
    let e = err("# lights\nlight = \"D66\"\n");
    assert!(e.contains("line 2") && e.contains("unknown spectrum name `D66`"), "{e}");
    let e = err("light = [[500, 1.0], [450, 1.0]]");
    assert!(e.contains("must increase"), "{e}");
    let e = err("light = { blackbdy = 3000 }");
    assert!(e.contains("blackbdy") && e.contains("blackbody"), "{e}");
    let e = err("light = { scale = 2 }");
    assert!(e.contains("needs one of"), "{e}");
    let e = err("light = { line = 500, blackbody = 3000 }");
    assert!(e.contains("only one of"), "{e}");
}

#[test]
fn json_scenes_use_the_same_syntax() {
    let parse = |text: &str| serde_json::from_str::<SpectrumSpec>(text);
    assert_eq!(parse(r#""D65""#).unwrap(), SpectrumSpec::D65);
    assert_eq!(
        parse(r#"{"blackbody": 3000, "scale": 2}"#).unwrap(),
        SpectrumSpec::Scaled(Box::new(SpectrumSpec::Blackbody(3000.0)), 2.0)
    );
    assert_eq!(
        parse("[[400, 0.5], [700, 1.0]]").unwrap(),
        SpectrumSpec::Sampled(vec![(400.0, 0.5), (700.0, 1.0)])
    );
    let e = parse(r#"{"line": 500, "scale": -1}"#).unwrap_err().to_string();
    assert!(e.contains("scale must be"), "{e}");
}

/// A sample with three numbers is an error in TOML (it was silently cut to a pair).
#[test]
fn a_sample_of_three_numbers_is_rejected() {
    #[derive(serde::Deserialize)]
    struct T {
        #[allow(dead_code)]
        s: illum::spectral::SpectrumSpec,
    }
    let err = toml::from_str::<T>("s = [[400, 0.5, 1], [500, 1]]").err().expect("an error");
    assert!(err.to_string().contains("pair [λ, v], got 3 numbers"), "{err}");
    assert!(toml::from_str::<T>("s = [[400, 0.5], [500, 1]]").is_ok());
}
