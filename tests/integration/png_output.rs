//! PNG encoding in strips on every core (`illum::output::strips`): the file decodes, by
//! the png crate with the Adler-32 checked, to exactly the input bytes; its filtered rows
//! are the png crate's own (the same adaptive filter choice); its size is within 2% of
//! the single-stream encoding of a rendered image; and the Adler-32 of the strips is
//! combined as the closed form says.

use crate::common;
use illum::output::{self, strips, Image8};
use std::io::Read;

/// A test image: smooth gradients (where Sub, Up, Average and Paeth each win some rows)
/// with a band of noise and a flat band, so every filter and a zero-cost row occur.
fn image(width: u32, height: u32, channels: u8) -> Image8 {
    let mut state = 0x2545_f491_u32 ^ width.wrapping_mul(31) ^ height;
    let mut noise = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as u8
    };
    let mut data = Vec::new();
    for y in 0..height {
        for x in 0..width {
            for ch in 0..u32::from(channels) {
                data.push(match y % 9 {
                    0..=2 => (x * (ch + 1) + y * 3) as u8,
                    3 | 4 => ((x * x + y * y) / 7 + ch * 40) as u8,
                    5 => noise(),
                    6 => 200,
                    _ => ((x / 3) ^ (y / 2) ^ ch) as u8,
                });
            }
        }
    }
    Image8 { width, height, channels, data }
}

/// A smooth image, quick to deflate (long matches) where `image` is slow at the tests'
/// unoptimised deflate: a large image in a few tens of milliseconds.
fn gradient(width: u32, height: u32, channels: u8) -> Image8 {
    let data = (0..height)
        .flat_map(|y| (0..width * u32::from(channels)).map(move |i| ((i / 8 + y / 4) % 256) as u8))
        .collect();
    Image8 { width, height, channels, data }
}

/// `bytes` decoded by the png crate with the Adler-32 checked (it ignores it by default).
fn decode(bytes: &[u8]) -> Result<Image8, png::DecodingError> {
    let mut options = png::DecodeOptions::default();
    options.set_ignore_adler32(false);
    let mut reader =
        png::Decoder::new_with_options(std::io::Cursor::new(bytes), options).read_info()?;
    let mut data = vec![0; reader.output_buffer_size().expect("a size that fits")];
    let info = reader.next_frame(&mut data)?;
    data.truncate(info.buffer_size());
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::Rgb => 3,
        other => panic!("colour type {other:?}"),
    };
    Ok(Image8 { width: info.width, height: info.height, channels, data })
}

/// The zlib stream of a PNG file: its IDAT chunks' data, concatenated.
fn zlib_stream(png_bytes: &[u8]) -> Vec<u8> {
    let mut stream = Vec::new();
    let mut at = 8; // past the signature
    while at < png_bytes.len() {
        let len = u32::from_be_bytes(png_bytes[at..at + 4].try_into().unwrap()) as usize;
        if &png_bytes[at + 4..at + 8] == b"IDAT" {
            stream.extend_from_slice(&png_bytes[at + 8..at + 8 + len]);
        }
        at += 12 + len;
    }
    stream
}

/// The filtered rows a PNG file holds: its zlib stream inflated, the Adler-32 checked.
fn filtered_rows(png_bytes: &[u8]) -> Vec<u8> {
    let mut rows = Vec::new();
    let stream = zlib_stream(png_bytes);
    let mut inflater = flate2::read::ZlibDecoder::new(&stream[..]);
    inflater.read_to_end(&mut rows).expect("a whole zlib stream with its Adler-32");
    rows
}

fn encode_strips(image: &Image8, rows: usize) -> Vec<u8> {
    let mut bytes = Vec::new();
    strips::write_png_strips(&mut bytes, image, rows).expect("encodes");
    bytes
}

fn encode_single(image: &Image8) -> Vec<u8> {
    let mut bytes = Vec::new();
    output::write_png_single(&mut bytes, image).expect("encodes");
    bytes
}

#[test]
fn strips_decode_to_the_input_bytes() {
    for channels in [1, 3] {
        // 1×1; odd widths; heights that strips of 4 or 5 rows do not divide; one strip; and
        // one large enough for every filter and Paeth's ties.
        for (width, height) in [(1, 1), (1, 9), (7, 5), (33, 17), (64, 1), (5, 31), (101, 45)] {
            let input = image(width, height, channels);
            for rows in [1, 2, 4, 5, 64] {
                let bytes = encode_strips(&input, rows);
                let decoded = decode(&bytes).unwrap_or_else(|e| {
                    panic!("{width}×{height}×{channels} in strips of {rows}: {e}")
                });
                assert_eq!(decoded, input, "{width}×{height}×{channels} in strips of {rows}");
            }
        }
    }
}

/// Strips of no rows, an image of no rows or of the wrong byte count: an error, not a
/// panic.
#[test]
fn strips_refuse_what_they_cannot_encode() {
    let input = image(7, 5, 3);
    let short = Image8 { data: input.data[1..].to_vec(), ..input.clone() };
    let empty = Image8 { height: 0, data: Vec::new(), ..input.clone() };
    for (what, image, rows) in [("0 rows", &input, 0), ("short", &short, 2), ("empty", &empty, 2)] {
        let result = strips::write_png_strips(&mut Vec::new(), image, rows);
        let message = format!("{:#}", result.expect_err(what));
        assert!(message.contains("PNG strips"), "{what}: {message}");
    }
}

#[test]
fn strips_filter_each_row_as_the_png_crate_does() {
    for channels in [1, 3] {
        let input = image(101, 45, channels);
        let single = filtered_rows(&encode_single(&input));
        let filters: Vec<u8> = single.chunks(101 * channels as usize + 1).map(|r| r[0]).collect();
        for filter in 1..=4 {
            assert!(filters.contains(&filter), "filter {filter} unused: {filters:?}");
        }
        for rows in [1, 7, 45] {
            assert!(single == filtered_rows(&encode_strips(&input, rows)), "strips of {rows} rows");
        }
    }
}

/// An image of 4 strips or more goes through the strips on every core, a smaller one
/// through the single stream; both through `save`'s atomic write decode to the input.
/// (592 × 592 RGB makes strips of 148 rows: 4 strips exactly.)
#[test]
fn write_png_takes_the_strips_from_four_strips_on() {
    let dir = common::test_dir("png_output", "write_png");
    for height in [592, 591] {
        let input = gradient(592, height, 3);
        let rows = strips::strip_rows(&input);
        assert_eq!(rows, 148);
        let path = dir.join(format!("592x{height}.png"));
        output::save(&path, &input).expect("saved");
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(decode(&bytes).expect("decodes"), input, "592×{height}");
        let want = if height == 592 { encode_strips(&input, rows) } else { encode_single(&input) };
        assert!(
            bytes == want,
            "592×{height}: the strips {}",
            if height == 592 { "expected" } else { "not expected" }
        );
    }
}

/// On the default scene rendered at 640 × 480 (3.5 strips of the real size), the strips
/// cost under 2% over one stream.
#[test]
fn strips_stay_within_two_percent_of_one_stream() {
    let mut scene = illum::scene::default_scene();
    (scene.image.width, scene.image.height) = (640, 480);
    let frame = common::frame(&scene);
    let rendered = Image8::from_linear(frame.width, frame.height, &frame.pixels());
    let single = encode_single(&rendered).len() as f64;
    let rows = strips::strip_rows(&rendered);
    let parallel = encode_strips(&rendered, rows).len() as f64;
    assert!(parallel <= single * 1.02, "strips of {rows} rows: {parallel} bytes against {single}");
}

/// Adler-32 by its definition (RFC 1950): `s₁ = 1 + Σ dᵢ`, `s₂ = Σ` of the running `s₁`,
/// both mod 65521, the checksum `s₂ · 2¹⁶ + s₁`.
fn adler32(bytes: &[u8]) -> u32 {
    let (mut s1, mut s2) = (1u32, 0u32);
    for &d in bytes {
        s1 = (s1 + u32::from(d)) % 65521;
        s2 = (s2 + s1) % 65521;
    }
    (s2 << 16) | s1
}

#[test]
fn adler32_combine_gives_the_checksum_of_the_concatenation() {
    let data = image(400, 500, 1).data; // 200,000 bytes: sums wrap the modulus many times
    assert_eq!(adler32(&[]), 1);
    assert_eq!(adler32(b"Wikipedia"), 0x11E6_0398); // the worked example of Wikipedia's article
    for split in [0, 1, 65520, 65521, 65522, 131_043, 199_999, 200_000] {
        let (a, b) = data.split_at(split);
        let combined = strips::adler32_combine(adler32(a), adler32(b), b.len());
        assert_eq!(combined, adler32(&data), "split at {split}");
    }
    let ones = vec![255u8; 65521 * 3 + 7];
    let (a, b) = ones.split_at(70_000);
    assert_eq!(strips::adler32_combine(adler32(a), adler32(b), b.len()), adler32(&ones));
}
