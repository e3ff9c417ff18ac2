//! Invariants over random inputs: designs give points inside the open cube, quantile
//! functions are monotone and within their support, and the statistics keep their ranges.

use proptest::prelude::*;
use rover_uncertainty::{Design, Distribution, Sampling, normal_cdf, normal_quantile, quantile, spearman, wilson};

fn sampling() -> impl Strategy<Value = Sampling> {
    prop_oneof![Just(Sampling::Random), Just(Sampling::LatinHypercube), Just(Sampling::Sobol)]
}

/// Valid distributions of every kind: untruncated, truncated on one side or both, the
/// bounds within 4 standard deviations of the centre and from 0.05 to 8 apart.
fn distribution() -> impl Strategy<Value = Distribution> {
    prop_oneof![
        (-1e3..1e3_f64, 1e-3..1e3_f64).prop_map(|(low, width)| Distribution::Uniform { low, high: low + width }),
        (-10.0..10.0_f64, 0.01..5.0_f64, -4.0..4.0_f64, 0.05..8.0_f64, 0..4_u8).prop_map(
            |(mean, sd, a, width, sides)| {
                // `sides` picks: untruncated, below only, above only, both.
                let low = if sides & 1 == 1 { mean + a * sd } else { f64::NEG_INFINITY };
                let high = if sides & 2 == 2 { mean + (a + width) * sd } else { f64::INFINITY };
                Distribution::Normal { mean, sd, low, high }
            }
        ),
        (-3.0..3.0_f64, 0.05..2.0_f64, -4.0..4.0_f64, 0.05..8.0_f64, 0..4_u8).prop_map(
            |(mu, sigma, a, width, sides)| {
                let low = if sides & 1 == 1 { (mu + a * sigma).exp() } else { 0.0 };
                let high = if sides & 2 == 2 { (mu + (a + width) * sigma).exp() } else { f64::INFINITY };
                Distribution::LogNormal { mu, sigma, low, high }
            }
        ),
        prop::collection::vec(-1e6..1e6_f64, 1..20).prop_map(|mut values| {
            values.sort_by(f64::total_cmp);
            Distribution::Choice { values }
        }),
    ]
}

proptest! {
    #[test]
    fn design_points_are_inside_the_open_cube(
        sampling in sampling(),
        seed in any::<u64>(),
        base_samples in 1..5000_usize,
        dims in 1..12_usize,
        run_fraction in 0.0..1.0_f64,
    ) {
        let design = Design::new(sampling, seed, base_samples, dims).unwrap();
        let run = ((design.runs() as f64 * run_fraction) as usize).min(design.runs() - 1);
        let mut x = vec![0.0; dims];
        design.unit_point(run, &mut x);
        prop_assert!(x.iter().all(|&c| c > 0.0 && c < 1.0), "{:?}", x);
        prop_assert_eq!(design.role(run).row() < base_samples, true);
    }

    /// An inverse CDF is non-decreasing, and stays within the support. The truncated
    /// normal switches between two algebraically equal formulas at `p = 1/2`, which may
    /// differ in the last bits: allowed, 1e-12 of the scale.
    #[test]
    fn quantiles_are_monotone_and_within_the_support(
        d in distribution(),
        u in 0.0..1.0_f64,
        v in 0.0..1.0_f64,
    ) {
        prop_assert!(d.validate().is_ok(), "{:?}: {:?}", d, d.validate());
        let (lo, hi) = (u.min(v), u.max(v));
        let (x, y) = (d.quantile(lo), d.quantile(hi));
        let scale = 1.0 + x.abs().max(y.abs());
        prop_assert!(x <= y + 1e-12 * scale, "{:?}: F^-1({}) = {} > F^-1({}) = {}", d, lo, x, hi, y);
        let (low, high) = d.support();
        prop_assert!(x >= low && y <= high, "{:?}: {} {} outside [{}, {}]", d, x, y, low, high);
    }

    #[test]
    fn the_normal_cdf_inverts_the_quantile(p in 1e-300..1.0_f64) {
        let x = normal_quantile(p);
        let back = normal_cdf(x);
        // A few ulps of p in the lower half; in the upper half, of 1 - p.
        let tolerance = 4e-15 * (1.0 + x * x) * p.min(1.0 - p).max(1e-300);
        prop_assert!((back - p).abs() <= tolerance.max(4e-16), "p {} x {} back {}", p, x, back);
    }

    #[test]
    fn sample_quantiles_are_monotone_in_p(
        mut values in prop::collection::vec(-1e300..1e300_f64, 1..50),
        p in 0.0..=1.0_f64,
        q in 0.0..=1.0_f64,
    ) {
        values.sort_by(f64::total_cmp);
        let (lo, hi) = (p.min(q), p.max(q));
        let (a, b) = (quantile(&values, lo).unwrap(), quantile(&values, hi).unwrap());
        prop_assert!(a <= b, "{} at {} above {} at {}", a, lo, b, hi);
        prop_assert!(values[0] <= a && b <= values[values.len() - 1]);
    }

    #[test]
    fn wilson_intervals_hold_the_observed_proportion(
        trials in 1..100_000_usize,
        fraction in 0.0..=1.0_f64,
        confidence in 0.5..0.9999_f64,
    ) {
        let successes = ((trials as f64 * fraction) as usize).min(trials);
        let interval = wilson(successes, trials, confidence).unwrap();
        let p = successes as f64 / trials as f64;
        prop_assert!(0.0 <= interval.low && interval.low <= p && p <= interval.high && interval.high <= 1.0,
            "{}/{}: {:?}", successes, trials, interval);
    }

    /// Ranks see only the order: a strictly increasing transform of either variable
    /// (here x^3 + x, exact on these integers) leaves the correlation unchanged, a
    /// decreasing one flips its sign.
    #[test]
    fn spearman_is_bounded_and_sees_only_ranks(
        pairs in prop::collection::vec((-1000..1000_i32, -1000..1000_i32), 3..60),
    ) {
        let x: Vec<f64> = pairs.iter().map(|&(a, _)| f64::from(a)).collect();
        let y: Vec<f64> = pairs.iter().map(|&(_, b)| f64::from(b)).collect();
        if let Some(r) = spearman(&x, &y) {
            prop_assert!((-1.0..=1.0).contains(&r));
            let cubed: Vec<f64> = x.iter().map(|v| v * v * v + v).collect();
            let negated: Vec<f64> = y.iter().map(|v| -2.0 * v).collect();
            prop_assert!((spearman(&cubed, &y).unwrap() - r).abs() < 1e-12);
            prop_assert!((spearman(&x, &negated).unwrap() + r).abs() < 1e-12);
        } else {
            let constant = |v: &[f64]| v.iter().all(|&a| a.to_bits() == v[0].to_bits());
            prop_assert!(constant(&x) || constant(&y));
        }
    }
}
