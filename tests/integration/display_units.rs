//! The display stage's parts on their own, one module per file of `src/display/` (and
//! `src/output/netpbm.rs`): the transfer curves, the device's levels, the ladder's table,
//! the Bayer recursion, the halftone ranks, the diffusion kernels and the Netpbm reader.
//! `display.rs` tests the stage as a whole.

mod transfer {
    use illum::display::transfer::{srgb_decode, Transfer};

    #[test]
    fn encode_inverts_decode() {
        let curves =
            [Transfer::Linear, Transfer::Gamma(2.2), Transfer::Srgb, Transfer::Levels { i0: 0.02 }];
        for t in curves {
            for k in 0..=100 {
                let c = k as f32 / 100.0;
                let back = t.encode(t.decode(c));
                assert!((back - c).abs() < 1e-4, "{t:?}: c = {c} came back as {back}");
            }
        }
    }

    #[test]
    fn srgb_pieces_meet_at_the_knee() {
        let below = 12.92 * 0.003_130_8_f32;
        let above = 1.055 * 0.003_130_8_f32.powf(1.0 / 2.4) - 0.055;
        assert!((below - above).abs() < 1e-5);
        assert!((srgb_decode(0.040_45) - 0.040_45 / 12.92).abs() < 1e-7);
    }

    #[test]
    fn levels_black_is_i0_and_below_maps_to_code_0() {
        let t = Transfer::Levels { i0: 0.01 };
        assert_eq!(t.decode(0.0), 0.01);
        assert_eq!(t.decode(1.0), 1.0);
        assert_eq!(t.encode(0.005), 0.0);
        assert_eq!(t.encode(0.0), 0.0);
        assert_eq!(t.encode(f32::NAN), 0.0);
    }
}

mod device {
    use illum::display::device::{Brackets, CodeTable, Device};
    use illum::display::transfer::Transfer;

    /// Curves and level counts the tables are checked on: the three kinds of curve, 2 to
    /// 256 levels, and the levels curve with a black level near 1 (several boundaries to a
    /// bucket of the tables).
    const CURVES: [(Transfer, u32); 9] = [
        (Transfer::Linear, 2),
        (Transfer::Linear, 5),
        (Transfer::Linear, 256),
        (Transfer::Gamma(2.2), 256),
        (Transfer::Gamma(0.45), 16),
        (Transfer::Srgb, 256),
        (Transfer::Srgb, 7),
        (Transfer::Levels { i0: 0.02 }, 256),
        (Transfer::Levels { i0: 0.9 }, 256),
    ];

    /// Every 4099th `f32` bit pattern: both signs, every exponent, NaNs, ±∞.
    fn sampled() -> Vec<f32> {
        (0..=u32::MAX).step_by(4099).map(f32::from_bits).collect()
    }

    /// The non-negative floats within `ulps` of `b`.
    fn around(b: f32, ulps: i64) -> impl Iterator<Item = f32> {
        let b = b.to_bits() as i64;
        (b - ulps..=b + ulps).map(|bits| f32::from_bits(bits.max(0) as u32))
    }

    #[test]
    fn bracket_interpolates_between_levels() {
        let d = Device::new(Transfer::Linear, 5);
        let (j, f) = d.bracket(0.3);
        assert_eq!(j, 1);
        assert!((f - 0.2).abs() < 1e-6, "{f}");
        assert_eq!(d.bracket(1.0), (4, 0.0));
        assert_eq!(d.bracket(-1.0), (0, 0.0));
        assert_eq!(d.bracket(f32::NAN), (0, 0.0));
    }

    #[test]
    fn nearest_shown_splits_at_the_midpoint() {
        let d = Device::new(Transfer::Linear, 2);
        assert_eq!(d.nearest_shown(0.49), 0);
        assert_eq!(d.nearest_shown(0.5), 1);
        assert_eq!(d.nearest_shown(-3.0), 0);
        assert_eq!(d.nearest_shown(7.0), 1);
    }

    #[test]
    fn bytes_are_evenly_spaced_codes() {
        let d = Device::new(Transfer::Linear, 3);
        assert_eq!([d.byte(0), d.byte(1), d.byte(2)], [0, 128, 255]);
        let d = Device::new(Transfer::Linear, 256);
        assert!((0..=255u8).all(|j| d.byte(j) == j));
    }

    /// The table gives the formula's level and byte for every value tried: every 4099th
    /// `f32` bit pattern (both signs, every exponent, NaNs, ±∞), and the 129 floats around
    /// each level's boundary D((j − ½)/(L − 1)), where a table and a formula could part;
    /// on the curves and level counts the scene format allows, the levels curve with a
    /// black level near 1 among them (several boundaries to a bucket of the table).
    #[test]
    fn code_table_is_the_formula() {
        let sampled = sampled();
        for (transfer, levels) in CURVES {
            let d = Device::new(transfer, levels);
            let table = CodeTable::new(&d);
            let top = (levels - 1) as f32;
            let near =
                (1..levels).flat_map(|j| around(transfer.decode((j as f32 - 0.5) / top), 64));
            let mut steps = 0;
            for i in sampled.iter().copied().chain(near) {
                let code = d.nearest_code(i);
                assert_eq!(table.code(i), code, "{transfer:?}, {levels}: {i} ({:#x})", i.to_bits());
                assert_eq!(table.byte(i), d.byte(code), "{transfer:?}, {levels}: {i}");
                steps += (d.nearest_code(i.next_up()) != code) as u32;
            }
            assert!(steps >= levels - 1, "{transfer:?}, {levels}: the boundaries were tried");
        }
    }

    /// The spatial methods' table of levels gives [`Device::bracket`]'s (j, f), bit for
    /// bit, at every 4099th `f32` bit pattern and at the 33 floats around each level's
    /// intensity D(j), on [`CURVES`] (the levels curve's D(0) = I_0 > 0 among them, so that
    /// clamping comes first).
    #[test]
    fn brackets_are_the_search() {
        let sampled = sampled();
        for (transfer, levels) in CURVES {
            let d = Device::new(transfer, levels);
            let table = Brackets::new(&d);
            let near = (0..levels).flat_map(|j| around(d.shown(j as u8), 16));
            for i in sampled.iter().copied().chain(near) {
                let (ours, theirs) = (table.of(i), d.bracket(i));
                let same = ours.0 == theirs.0 && ours.1.to_bits() == theirs.1.to_bits();
                assert!(same, "{transfer:?}, {levels}: at {i} {ours:?} against {theirs:?}");
            }
        }
    }

    proptest::proptest! {
        /// The same on curves drawn at random: γ from 1/50 to 50, black levels from 10⁻⁶
        /// to 0.99, any level count, at any floats, at floats in [0, 1] and around four
        /// levels' boundaries.
        #[test]
        fn code_table_is_the_formula_on_any_curve(
            log_gamma in -3.9f32..3.9,
            log_i0 in -13.8f32..-0.01,
            levels in 2u32..=256,
            levels_curve in proptest::bool::ANY,
            values in proptest::collection::vec(
                proptest::prop_oneof![proptest::num::f32::ANY, 0.0f32..=1.0], 64),
        ) {
            let transfer = match levels_curve {
                true => Transfer::Levels { i0: log_i0.exp() },
                false => Transfer::Gamma(log_gamma.exp()),
            };
            let d = Device::new(transfer, levels);
            let table = CodeTable::new(&d);
            // And the floats around four levels' boundaries, where a table could slip.
            let top = (levels - 1) as f32;
            let near = (0..4).flat_map(|k| {
                let j = 1 + (k * (levels - 1)) / 4;
                around(transfer.decode((j as f32 - 0.5) / top), 16)
            });
            for i in values.into_iter().chain(near) {
                proptest::prop_assert_eq!(table.code(i), d.nearest_code(i), "{:?} {} at {}", transfer, levels, i);
            }
        }
    }
}

mod levels {
    use illum::display::levels::write_ladder;
    use illum::display::{levels_ladder, DisplayError};

    #[test]
    fn table_has_a_row_per_level_and_the_ratio() {
        let mut out = Vec::new();
        write_ladder(&mut out, 0.01, 4).unwrap();
        let text = String::from_utf8(out).unwrap();
        let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(rows.len(), 5);
        // r = 100^(1/4) = √10.
        let r: f64 = rows[2].split_whitespace().last().unwrap().parse().unwrap();
        assert!((r - 10f64.sqrt()).abs() < 1e-7, "{}", rows[2]);
        assert!(rows[4].contains("1.00000000"));
    }

    #[test]
    fn bad_ladder_is_an_error_not_a_table() {
        assert!(write_ladder(&mut Vec::new(), 1.5, 4).is_err());
        assert_eq!(levels_ladder(0.0, 4), Err(DisplayError::BlackLevel { value: 0.0 }));
        assert_eq!(levels_ladder(0.01, 0), Err(DisplayError::TooFewLevels { n: 0 }));
    }
}

mod dither {
    use illum::display::dither::bayer;
    use illum::display::DisplayError;

    #[test]
    fn the_recursion_starts_from_0_2_3_1() {
        assert_eq!(bayer(1).unwrap(), vec![0]);
        assert_eq!(bayer(2).unwrap(), vec![0, 2, 3, 1]);
        let m4 = bayer(4).unwrap();
        // The top-left 2 × 2 block of M_4 is 4 M_2, the top-right 4 M_2 + 2.
        assert_eq!([m4[0], m4[1], m4[4], m4[5]], [0, 8, 12, 4]);
        assert_eq!([m4[2], m4[3], m4[6], m4[7]], [2, 10, 14, 6]);
    }

    #[test]
    fn sizes_must_be_powers_of_two_up_to_64() {
        for size in [0, 3, 6, 128] {
            assert_eq!(bayer(size), Err(DisplayError::BayerSize { size }));
        }
        assert_eq!(bayer(64).unwrap().len(), 4096);
    }
}

mod halftone {
    use illum::display::halftone::HalftonePattern;
    use illum::display::DisplayError;

    /// The pattern's rank matrix, row-major: `rank[a · n + b]` for row a, column b.
    fn ranks(p: &HalftonePattern) -> Vec<u32> {
        let n = p.size();
        (0..n * n).map(|i| p.rank(i / n, i % n)).collect()
    }

    #[test]
    fn size_limits() {
        assert_eq!(HalftonePattern::new(0), Err(DisplayError::PatternSize { n: 0 }));
        assert_eq!(HalftonePattern::new(17), Err(DisplayError::PatternSize { n: 17 }));
        assert_eq!(HalftonePattern::new(1).unwrap().cell(1), vec![1]);
    }

    #[test]
    fn two_by_two_is_the_books_d2() {
        let p = HalftonePattern::new(2).unwrap();
        assert_eq!(ranks(&p), vec![3, 1, 0, 2]);
    }

    #[test]
    fn three_by_three_grows_from_the_centre() {
        let p = HalftonePattern::new(3).unwrap();
        assert_eq!(p.rank(1, 1), 0);
        assert_eq!(ranks(&p), vec![8, 1, 5, 2, 0, 7, 3, 6, 4]);
    }

    /// Whether a row of a 3 × 3 rank matrix is entirely on at `level`.
    fn full_row(rank: &[u32], level: u32) -> bool {
        rank.chunks(3).any(|row| row.iter().all(|&r| r < level))
    }

    #[test]
    fn the_books_d3_has_a_row_at_level_5_and_this_order_not() {
        let book_d3 = [7, 2, 6, 4, 0, 1, 3, 8, 5];
        assert!(full_row(&book_d3, 5));
        let ours = ranks(&HalftonePattern::new(3).unwrap());
        assert!((0..=6).all(|level| !full_row(&ours, level)));
    }
}

mod diffusion {
    use illum::display::device::Device;
    use illum::display::diffusion::{diffuse, Kernel};
    use illum::display::transfer::Transfer;

    #[test]
    fn weights_sum_to_the_divisor_and_point_forward() {
        for k in [Kernel::FLOYD_STEINBERG, Kernel::JARVIS_JUDICE_NINKE, Kernel::STUCKI] {
            let sum: u32 = k.taps.iter().map(|t| t.2 as u32).sum();
            assert_eq!(sum, k.divisor as u32, "{}", k.name);
            assert!(k.taps.iter().all(|&(dx, dy, _)| dy > 0 || dx > 0), "{}", k.name);
        }
    }

    #[test]
    fn a_single_pixel_loses_all_its_error() {
        let d = Device::new(Transfer::Linear, 2);
        let out = diffuse(&[0.3], 1, &d, &Kernel::FLOYD_STEINBERG, false);
        assert_eq!(out.levels, vec![0]);
        assert!((out.lost - 0.3).abs() < 1e-7);
    }
}

mod netpbm {
    use illum::output::netpbm::{read, write_ppm};
    use illum::output::Image8;

    #[test]
    fn plain_formats_with_comments() {
        let pbm = read(b"P1\n# a comment\n3 2\n010\n1 1 0\n").unwrap();
        assert_eq!((pbm.width, pbm.height, pbm.channels), (3, 2, 1));
        assert_eq!(pbm.data, vec![255, 0, 255, 0, 0, 255]);
        let pgm = read(b"P2 2 1 # maxval next\n 15\n0 15\n").unwrap();
        assert_eq!(pgm.data, vec![0, 255]);
        let ppm = read(b"P3\n1 1\n65535\n65535 0 32768\n").unwrap();
        assert_eq!(ppm.data, vec![255, 0, 128]);
    }

    #[test]
    fn bad_files_are_errors() {
        assert!(read(b"P7\n1 1\n").is_err());
        assert!(read(b"P5\n2 2\n255\n\x00").is_err());
        assert!(read(b"P2\n1 1\n10\n11\n").is_err());
        assert!(read(b"P6 1 1 255").is_err());
        let bad = Image8 { width: 2, height: 2, channels: 3, data: vec![0; 5] };
        assert!(write_ppm(&mut Vec::new(), &bad).is_err());
    }
}
