//! `output::push_number` (zmij's digits, laid out as Rust lays them out) against the
//! standard library's formatting it replaced, byte for byte. The written files must not
//! change with the formatter: their readers, the `--resume` of sweeps and the comparisons
//! of outputs across commits (docs/performance.md) rely on the same bytes. Both algorithms
//! claim the shortest digits that round-trip, the closest to the value of those; these
//! tests confirm it rather than assume it.

use std::fmt::Write as _;

use proptest::prelude::*;
use rover_scenarios::output::{TimeseriesColumns, push_number};
use rover_scenarios::{FrictionKind, builtin, run, run_to_dir};

/// The formatter `push_number` had before zmij: `{value}` (`Display`) where plain decimal
/// is short, `{value:e}` (`LowerExp`) elsewhere.
fn std_formatted(value: f64) -> String {
    let mut out = String::new();
    if value == 0.0 || (1e-5..1e15).contains(&value.abs()) {
        write!(out, "{value}").unwrap();
    } else {
        write!(out, "{value:e}").unwrap();
    }
    out
}

fn formatted(value: f64) -> String {
    let mut out = String::new();
    push_number(&mut out, value);
    out
}

fn assert_same(value: f64) {
    assert_eq!(formatted(value), std_formatted(value), "bits {:#018x}", value.to_bits());
}

#[test]
fn the_layout_is_rusts() {
    for (value, text) in [
        (0.0, "0"),
        (-0.0, "-0"),
        (1.0, "1"),
        (-12.0, "-12"),
        (0.1, "0.1"),
        (123.25, "123.25"),
        (1e-5, "0.00001"),
        (9.999999999999999e-6, "9.999999999999999e-6"),
        (1.5e-7, "1.5e-7"),
        (1e-7, "1e-7"),
        (999_999_999_999_999.9, "999999999999999.9"),
        (1e15, "1e15"),
        (-1.234e15, "-1.234e15"),
        (1_000_000_000_000_000.1, "1.0000000000000001e15"),
        (1e16, "1e16"),
        // Exactly halfway between two shortest candidates: Rust takes the upper one, zmij
        // the even one (...312e-8, ...4062), and push_number Rust's.
        (2f64.powi(-25), "2.9802322387695313e-8"),
        (18_795_442_295_245.0 / 32.0, "587357571726.4063"), // exactly 587357571726.40625
        (-2e20, "-2e20"),
        (5e-324, "5e-324"),
        (f64::MAX, "1.7976931348623157e308"),
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
        (f64::NEG_INFINITY, "-inf"),
    ] {
        assert_eq!(formatted(value), text);
        assert_same(value);
    }
}

#[test]
fn edge_cases_are_written_as_the_standard_library_writes_them() {
    let mut values = vec![
        0.0,
        -0.0,
        f64::from_bits(1),
        f64::from_bits(2),
        f64::from_bits(0x000f_ffff_ffff_ffff), // the largest subnormal
        f64::from_bits(0x0008_0000_0000_0000),
        1e-310,
        1.234e-320,
        f64::MIN_POSITIVE,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        f64::NAN,
        -f64::NAN,
        f64::from_bits(0x7ff0_0000_0000_0001), // a signalling NaN
        f64::INFINITY,
        f64::NEG_INFINITY,
        // 17 significant digits, and halfway cases of the shortest digits.
        0.1 + 0.2,
        1.0000000000000002,
        0.30000000000000004,
        123_456_789_012_345.67,
        2.2250738585072014e-308,
        9_007_199_254_740_994.0,
        5.444310685350916e14,
        2.9802322387695312e-8,
        -4.932096661796888e-226,
        3.439070283483335e35,
        1.7976931348623157e308,
        5.267970000000001,
    ];
    // Powers of ten and of two across the range, and the thresholds of the plain layout.
    values.extend((-324..=308).map(|e| format!("1e{e}").parse::<f64>().unwrap()));
    values.extend((-1074..=1023).map(|e| 2f64.powi(e)));
    values.extend([1e-5, 1e15, 1e16, 1e17, 1e-6, 1e-4, 1e14, 0.5, 2.0, 10.0]);
    let mut neighbours = Vec::new();
    for &v in &values {
        let (mut down, mut up) = (v, v);
        for _ in 0..3 {
            down = down.next_down();
            up = up.next_up();
            neighbours.extend([down, up]);
        }
    }
    values.extend(neighbours);
    for v in values {
        assert_same(v);
        assert_same(-v);
    }
}

#[test]
fn every_binary_exponent_is_written_as_the_standard_library_writes_it() {
    // Each of the 2 048 exponents (subnormals, the irregular powers of two, infinities and
    // NaNs among them) with the mantissas at its ends and a few from a fixed generator.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    for exponent in 0..2048_u64 {
        let mut mantissas = vec![0, 1, 2, 3, (1 << 51) - 1, 1 << 51, (1 << 52) - 2, (1 << 52) - 1];
        for _ in 0..8 {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            mantissas.push(state >> 12);
        }
        for mantissa in mantissas {
            let bits = (exponent << 52) | mantissa;
            assert_same(f64::from_bits(bits));
            assert_same(f64::from_bits(bits | (1 << 63)));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200_000))]

    #[test]
    fn any_bit_pattern_is_written_as_the_standard_library_writes_it(value in any::<u64>().prop_map(f64::from_bits)) {
        prop_assert_eq!(formatted(value), std_formatted(value));
    }

    /// Uniform bit patterns fall in the plain range (about 1e-5 to 1e15) a tenth of the
    /// time: this one draws its exponent there and a little beyond.
    #[test]
    fn any_bit_pattern_near_the_plain_range_is_written_as_the_standard_library_writes_it(
        sign in 0..2_u64,
        exponent in 0x3e8..0x436_u64,
        mantissa in 0..(1_u64 << 52),
    ) {
        let value = f64::from_bits((sign << 63) | (exponent << 52) | mantissa);
        prop_assert_eq!(formatted(value), std_formatted(value));
    }

    /// Short decimals (what a time series mostly holds: 0.01, 5.26797, 10), whose digits
    /// the two algorithms must both find shorter than 17, and their neighbours, whose
    /// rounding intervals may end on the short decimal.
    #[test]
    fn short_decimals_are_written_as_the_standard_library_writes_them(
        digits in 1..100_000_000_u64,
        exponent in -30..30_i32,
        negative in proptest::bool::ANY,
    ) {
        let value: f64 = format!("{}{digits}e{exponent}", if negative { "-" } else { "" }).parse().unwrap();
        for v in [value, value.next_down(), value.next_up()] {
            prop_assert_eq!(formatted(v), std_formatted(v));
        }
    }

    /// Values with a short exact decimal expansion, m 2^j, among them the ties (a value
    /// exactly halfway between its two closest shortest candidates, where zmij and Rust
    /// round differently and push_number must take Rust's).
    #[test]
    fn values_with_short_exact_expansions_are_written_as_the_standard_library_writes_them(
        m in 1..(1_u64 << 53),
        j in -80..80_i32,
        negative in proptest::bool::ANY,
    ) {
        #[allow(clippy::cast_precision_loss)] // m < 2^53: exact, and so is the product
        let value = m as f64 * 2f64.powi(j) * if negative { -1.0 } else { 1.0 };
        prop_assert_eq!(formatted(value), std_formatted(value));
    }
}

#[test]
fn round_decimals_and_their_neighbours_are_written_as_the_standard_library_writes_them() {
    for a in 1..1000_u32 {
        for s in -25..=25 {
            let value: f64 = format!("{a}e{s}").parse().unwrap();
            for v in [value, value.next_down(), value.next_up()] {
                assert_same(v);
                assert_same(-v);
            }
        }
    }
}

#[test]
fn a_runs_timeseries_is_the_standard_librarys_byte_for_byte() {
    // The file as `rover run` writes it, against the same run's values (bit for bit the
    // file's, `columns.rs`) laid out with the standard library's formatting.
    for kind in [FrictionKind::Slip, FrictionKind::Torque] {
        let mut scenario = builtin("straight-line").unwrap();
        scenario.duration = 5.0;
        let dir = std::env::temp_dir().join(format!("rover-number-format-{}-{kind}", std::process::id()));
        run_to_dir(&scenario, kind, &dir).unwrap();
        let written = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut columns = TimeseriesColumns::default();
        run(&scenario, kind, &mut columns).unwrap();
        let mut expected = columns.names.join(",");
        expected.push('\n');
        for i in 0..columns.values[0].len() {
            let row: Vec<String> = columns.values.iter().map(|column| std_formatted(column[i])).collect();
            expected.push_str(&row.join(","));
            expected.push('\n');
        }
        assert!(columns.values[0].len() > 400, "{kind}: {} rows", columns.values[0].len());
        if let Some((line, (a, b))) = written.lines().zip(expected.lines()).enumerate().find(|(_, (a, b))| a != b) {
            panic!("{kind}: line {line} differs:\n{a}\n{b}");
        }
        assert!(written == expected, "{kind}: {} bytes written, {} expected", written.len(), expected.len());
    }
}
