//! `illum plot` and `illum levels` on the command line, by running the binary: each kind of
//! plot is parsed with its defaults and options (read back from the SVG it writes: its
//! size, its legend), and bad values exit with code 2 naming the flag, writing nothing.

use crate::common::illum_in;
use std::path::{Path, PathBuf};

/// A fresh, empty directory for one test.
fn test_dir(test: &str) -> PathBuf {
    crate::common::test_dir("cli_plot", test)
}

/// `illum plot ARGS -o NAME` in `dir`: the SVG it wrote, after checking it exited 0.
fn svg(dir: &Path, name: &str, args: &str) -> String {
    let mut all: Vec<&str> = vec!["plot"];
    all.extend(args.split_whitespace());
    all.extend(["-o", name]);
    let out = illum_in(dir, &all);
    assert_eq!(out.status.code(), Some(0), "{args}: {}", String::from_utf8_lossy(&out.stderr));
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{args}: {e}"))
}

/// The SVG's declared size.
fn svg_size(svg: &str) -> (u32, u32) {
    let attribute = |name: &str| -> u32 {
        let at =
            svg.find(&format!("{name}=\"")).unwrap_or_else(|| panic!("no {name}")) + name.len() + 2;
        svg[at..].split('"').next().unwrap().parse().unwrap()
    };
    (attribute("width"), attribute("height"))
}

/// The SVG's texts (title, axis labels, tick labels, legend), trimmed.
fn texts(svg: &str) -> Vec<&str> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split("</text>").next()?.trim()))
        .collect()
}

/// Exits with 2, says `needle` on stderr and leaves `output` (if any) unwritten.
fn refused(dir: &Path, args: &[&str], needle: &str, output: Option<&str>) {
    let out = illum_in(dir, args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err:?} does not say {needle:?}");
    if let Some(name) = output {
        assert!(!dir.join(name).exists(), "{args:?} wrote {name}");
    }
}

#[test]
fn every_kind_parses_with_its_defaults() {
    let dir = test_dir("defaults");
    let out = illum_in(&dir, &["plot", "cos-power"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("cos-power.png").is_file(), "the default output is KIND.png");
    let cos = svg(&dir, "cos.svg", "cos-power");
    assert_eq!(svg_size(&cos), (640, 400), "the default size");
    let legend: Vec<&str> = texts(&cos).into_iter().filter(|t| t.starts_with("nₛ = ")).collect();
    assert_eq!(legend, ["nₛ = 1", "nₛ = 5", "nₛ = 10", "nₛ = 27", "nₛ = 100", "nₛ = 200"]);
    for kind in ["fresnel", "attenuation", "spot", "levels"] {
        let text = svg(&dir, &format!("{kind}.svg"), kind);
        assert!(text.contains("<polyline") || text.contains("<path"), "{kind} draws a curve");
    }
}

#[test]
fn the_options_reach_the_figure() {
    let dir = test_dir("options");
    let cos = svg(&dir, "cos.svg", "cos-power --ns 2,8 --size 800x500");
    assert_eq!(svg_size(&cos), (800, 500));
    let legend: Vec<&str> = texts(&cos).into_iter().filter(|t| t.starts_with("nₛ = ")).collect();
    assert_eq!(legend, ["nₛ = 2", "nₛ = 8"]);
    let fresnel = svg(&dir, "fresnel.svg", "fresnel --dielectrics glass=1.5,1.8 --metals none");
    assert!(texts(&fresnel).contains(&"glass, η = 1.5"), "a named dielectric");
    assert!(texts(&fresnel).contains(&"dielectric, η = 1.8"), "an unnamed one");
    assert!(!fresnel.contains("gold"), "--metals none draws no metal");
    let attenuation = svg(&dir, "att.svg", "attenuation --a0 0.5");
    assert!(attenuation.contains("a₀ = 0.5"), "the title names the parameters");
    refused(&dir, &["plot", "spot", "--no-cone", "--cone", "20"], "--cone", None);
    refused(&dir, &["plot", "scanline", "a.png"], "--row", None);
    refused(&dir, &["plot", "scanline", "a.png", "--row", "1", "--from", "3"], "--from", None);
}

#[test]
fn bad_plot_values_exit_2_and_write_nothing() {
    let dir = test_dir("bad");
    for (args, says) in [
        ("levels --i0 1.5", "1.5"),
        ("attenuation --a1 -1", "a1"),
        ("spot --cone 120", "120"),
        ("fresnel --metals tin", "tin"),
    ] {
        let mut all: Vec<&str> = vec!["plot"];
        all.extend(args.split_whitespace());
        all.extend(["-o", "never.png"]);
        refused(&dir, &all, says, Some("never.png"));
    }
    refused(&dir, &["plot", "cos-power", "-o", "plot.jpg"], ".png or .svg", Some("plot.jpg"));
    let out = illum_in(&dir, &["plot", "scanline", "illum-no-such-image.png", "--row", "0"]);
    assert_ne!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("illum-no-such-image.png"));
}

#[test]
fn bad_levels_flags_are_bad_input_naming_the_flag() {
    let dir = test_dir("levels");
    refused(&dir, &["levels", "--i0", "1.5"], "--i0 1.5", None);
    refused(&dir, &["levels", "--i0", "0.01", "-n", "0"], "-n 0", None);
}
