//! Wilson intervals, type-7 quantiles and Spearman's correlation against published and
//! hand-computed values.

use approx::assert_relative_eq;
use rover_uncertainty::{Interval, quantile, quantiles, spearman, two_sided_z, wilson};

/// Newcombe (Stat. Med. 17:857, 1998), table I, method 3 (the Wilson score interval
/// without continuity correction), 95 %, to the table's four decimals. By hand for 81/263:
/// p = 0.30798, z^2/n = 0.014606, centre = (0.30798 + 0.007303) / 1.014606 = 0.31075,
/// half-width = 1.96 sqrt(0.30798 * 0.69202 / 263 + 1.9208 / 263^2) / 1.014606 = 0.05546,
/// so 0.2553 to 0.3662.
#[test]
fn wilson_matches_newcombe_table_one() {
    let cases = [
        ((81, 263), (0.2553, 0.3662)),
        ((15, 148), (0.0624, 0.1605)),
        ((0, 20), (0.0, 0.1611)),
        ((1, 29), (0.0061, 0.1718)),
    ];
    for ((successes, trials), (low, high)) in cases {
        let interval = wilson(successes, trials, 0.95).unwrap();
        assert!((interval.low - low).abs() < 5e-5, "{successes}/{trials}: {interval:?}");
        assert!((interval.high - high).abs() < 5e-5, "{successes}/{trials}: {interval:?}");
    }
}

#[test]
fn wilson_reaches_the_ends_exactly_and_rejects_nonsense() {
    assert_bits_eq!(wilson(0, 10, 0.95).unwrap().low, 0.0);
    assert_bits_eq!(wilson(10, 10, 0.95).unwrap().high, 1.0);
    // The two are mirror images: 10 of 10 is 0 of 10 reflected.
    let (none, all) = (wilson(0, 10, 0.95).unwrap(), wilson(10, 10, 0.95).unwrap());
    assert_relative_eq!(all.low, 1.0 - none.high, max_relative = 1e-15);
    assert_eq!(wilson(0, 0, 0.95), None);
    assert_eq!(wilson(3, 2, 0.95), None);
    assert_eq!(wilson(1, 2, 1.0), None);
    assert_eq!(wilson(1, 2, 0.0), None);
    assert_eq!(wilson(1, 2, f64::NAN), None);
    // Higher confidence, wider interval.
    let (narrow, wide) = (wilson(30, 100, 0.9).unwrap(), wilson(30, 100, 0.99).unwrap());
    assert!(wide.low < narrow.low && narrow.high < wide.high);
    assert_relative_eq!(two_sided_z(0.95).unwrap(), 1.959_963_984_540_054, max_relative = 1e-15);
    assert!(Interval { low: 0.1, high: 0.2 }.contains(0.2));
}

/// Type 7: `h = (n - 1) p`. numpy's documentation of `percentile` gives 3.5 for the median
/// of [10, 7, 4, 3, 2, 1]; R's `quantile(1:10, 0.1)` is 1.9; numpy's `percentile([1, 2, 3,
/// 4], 25)` is 1.75.
#[test]
fn type_seven_quantiles() {
    let ps = [0.5];
    assert_bits_eq!(quantiles(&[10.0, 7.0, 4.0, 3.0, 2.0, 1.0], &ps)[0].unwrap(), 3.5);
    let one_to_ten: Vec<f64> = (1..=10).map(f64::from).collect();
    assert_relative_eq!(quantile(&one_to_ten, 0.1).unwrap(), 1.9, max_relative = 1e-15);
    assert_bits_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.25).unwrap(), 1.75);
    assert_bits_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.0).unwrap(), 1.0);
    assert_bits_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 1.0).unwrap(), 4.0);
    assert_bits_eq!(quantile(&[5.0], 0.3).unwrap(), 5.0);
    assert_eq!(quantile(&[], 0.5), None);
    assert_eq!(quantile(&[1.0], 1.5), None);
    assert_eq!(quantile(&[1.0], f64::NAN), None);
    // NaN left out; the ends can be infinite; an overflowing difference still interpolates.
    let with_nan = quantiles(&[f64::NAN, 3.0, 1.0, f64::NAN], &[0.5, -0.1]);
    assert_bits_eq!(with_nan[0].unwrap(), 2.0);
    assert_eq!(with_nan[1], None);
    assert_eq!(quantiles(&[f64::NAN], &[0.5]), vec![None]);
    assert_bits_eq!(quantile(&[f64::NEG_INFINITY, 1.0], 0.5).unwrap(), f64::NEG_INFINITY);
    assert_bits_eq!(quantile(&[-1e308, 1e308], 0.5).unwrap(), 0.0);
}

/// Spearman's correlation, two published or hand-computed values:
/// - the ten pairs of IQ and hours of television per week of Wikipedia's article
///   "Spearman's rank correlation coefficient" (no ties): `1 - 6 * 194 / (10 * 99) = -29/165`;
/// - with ties, x = (1, 2, 2, 3), y = (1, 2, 3, 4): ranks of x (1, 2.5, 2.5, 4), deviations
///   (-1.5, 0, 0, 1.5) and (-1.5, -0.5, 0.5, 1.5), so r = 4.5 / sqrt(4.5 * 5) = 3 / sqrt 10.
#[test]
fn spearman_matches_worked_examples() {
    let iq = [106.0, 100.0, 86.0, 101.0, 99.0, 103.0, 97.0, 113.0, 112.0, 110.0];
    let tv = [7.0, 27.0, 2.0, 50.0, 28.0, 29.0, 20.0, 12.0, 6.0, 17.0];
    assert_relative_eq!(spearman(&iq, &tv).unwrap(), -29.0 / 165.0, max_relative = 1e-14);
    let r = spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 2.0, 3.0, 4.0]).unwrap();
    assert_relative_eq!(r, 3.0 / 10f64.sqrt(), max_relative = 1e-15);
    // Perfect monotone relations, either way.
    assert_relative_eq!(spearman(&[1.0, 5.0, 9.0], &[0.1, 0.2, 30.0]).unwrap(), 1.0);
    assert_relative_eq!(spearman(&[1.0, 5.0, 9.0], &[3.0, 2.0, 1.0]).unwrap(), -1.0);
    // -0 and 0 tie.
    assert_relative_eq!(
        spearman(&[-0.0, 0.0, 1.0, 2.0], &[1.0, 2.0, 3.0, 4.0]).unwrap(),
        spearman(&[0.0, 0.0, 1.0, 2.0], &[1.0, 2.0, 3.0, 4.0]).unwrap()
    );
}

#[test]
fn spearman_drops_nan_pairs_and_refuses_degenerate_data() {
    let with_nan = spearman(&[1.0, f64::NAN, 2.0, 3.0, 4.0], &[2.0, 1.0, 1.0, 4.0, f64::NAN]).unwrap();
    assert_relative_eq!(with_nan, spearman(&[1.0, 2.0, 3.0], &[2.0, 1.0, 4.0]).unwrap());
    assert_eq!(spearman(&[1.0, 2.0], &[1.0, 2.0]), None);
    assert_eq!(spearman(&[1.0, 2.0, 3.0], &[1.0, 2.0]), None);
    assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    assert_eq!(spearman(&[1.0, 2.0, f64::NAN], &[1.0, 2.0, 3.0]), None);
}
