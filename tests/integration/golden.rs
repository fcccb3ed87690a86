//! Golden images: the embedded default scene rendered by each method at 200×150, compared
//! with the PNGs in `tests/golden/`. Tolerance: a pixel channel may differ by at most
//! 1/255 (rounding of the last bit), except on at most 0.5% of the pixels (silhouette and
//! shadow edges, where a last-bit change of a coordinate moves a pixel across an edge); the
//! mean difference must stay below 0.2/255. On failure a diff image (|difference| × 16) is
//! written to `target/golden-diff/`. `ILLUM_UPDATE_GOLDEN=1 cargo test --test integration golden::`
//! rewrites the goldens (look at them before committing).

use crate::common;
use illum::output::{save, Image8};
use illum::scene::default_scene;
use illum::scene::Shading;
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (200, 150);

fn render(method: Shading) -> Image8 {
    let mut scene = default_scene();
    (scene.image.width, scene.image.height) = SIZE;
    let frame = common::frame_as(&scene, method);
    Image8::from_linear(frame.width, frame.height, &frame.pixels())
}

fn read_png(path: &Path) -> Image8 {
    let file = std::fs::File::open(path).expect("golden file");
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut data = vec![0; reader.output_buffer_size().expect("a size that fits in memory")];
    let info = reader.next_frame(&mut data).expect("PNG data");
    data.truncate(info.buffer_size());
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}: RGB expected", path.display());
    Image8 { width: info.width, height: info.height, channels: 3, data }
}

fn compare(name: &str, got: &Image8, want: &Image8) -> Result<(), String> {
    if (got.width, got.height) != (want.width, want.height) {
        return Err(format!(
            "{name}: size {}x{} vs {}x{}",
            got.width, got.height, want.width, want.height
        ));
    }
    let diffs: Vec<u8> = got.data.iter().zip(&want.data).map(|(a, b)| a.abs_diff(*b)).collect();
    let pixels = diffs.chunks(3).filter(|c| c.iter().any(|&d| d > 1)).count();
    let share = pixels as f64 / (got.width * got.height) as f64;
    let mean = diffs.iter().map(|&d| d as f64).sum::<f64>() / diffs.len() as f64;
    if share <= 0.005 && mean <= 0.2 {
        return Ok(());
    }
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/golden-diff");
    std::fs::create_dir_all(&dir).expect("diff dir");
    let amplified = diffs.iter().map(|&d| d.saturating_mul(16)).collect();
    let diff = Image8 { width: got.width, height: got.height, channels: 3, data: amplified };
    save(&dir.join(format!("{name}-diff.png")), &diff).expect("diff image");
    save(&dir.join(format!("{name}-got.png")), got).expect("rendered image");
    Err(format!(
        "{name}: {:.2}% of pixels differ by more than 1/255 (mean {mean:.3}/255); see {}",
        share * 100.0,
        dir.display()
    ))
}

#[test]
fn default_scene_matches_golden_images() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let update = std::env::var_os("ILLUM_UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    for method in Shading::ALL {
        let name = format!("default-{}", method.name());
        let path = dir.join(format!("{name}.png"));
        let got = render(method);
        if update {
            save(&path, &got).expect("golden written");
            continue;
        }
        if let Err(e) = compare(&name, &got, &read_png(&path)) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The comparison itself fails on a real change (so the golden test is not vacuous).
#[test]
fn comparison_detects_a_change() {
    let a = render(Shading::Phong);
    let mut b = a.clone();
    for v in b.data.iter_mut().step_by(7) {
        *v = v.wrapping_add(9);
    }
    assert!(compare("self-check", &a, &a).is_ok());
    assert!(compare("self-check", &a, &b).is_err());
}
