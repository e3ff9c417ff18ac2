//! Input distributions: their parameters checked where they enter with errors that name
//! the field, and quantiles that match independent values, stay within the bounds, and
//! keep a design's strata.

use approx::assert_relative_eq;
use rover_uncertainty::{Design, Distribution, DistributionError, Sampling};

const INF: f64 = f64::INFINITY;

fn uniform(low: f64, high: f64) -> Distribution {
    Distribution::Uniform { low, high }
}
fn normal(mean: f64, sd: f64, low: f64, high: f64) -> Distribution {
    Distribution::Normal { mean, sd, low, high }
}
fn log_normal(mu: f64, sigma: f64, low: f64, high: f64) -> Distribution {
    Distribution::LogNormal { mu, sigma, low, high }
}

fn field(d: &Distribution) -> &'static str {
    match d.validate() {
        Err(DistributionError::OutOfRange { field, .. }) => field,
        other => panic!("{d:?}: expected an out-of-range error, got {other:?}"),
    }
}

#[test]
fn parameters_outside_their_ranges_are_errors_naming_the_field() {
    assert_eq!(field(&uniform(f64::NAN, 1.0)), "low");
    assert_eq!(field(&uniform(-INF, 1.0)), "low");
    assert_eq!(field(&uniform(1.0, 1.0)), "high");
    assert_eq!(field(&uniform(0.0, INF)), "high");
    assert_eq!(field(&uniform(-1e308, 1e308)), "high"); // high - low overflows

    assert_eq!(field(&normal(INF, 1.0, -INF, INF)), "mean");
    assert_eq!(field(&normal(0.0, 0.0, -INF, INF)), "sd");
    assert_eq!(field(&normal(0.0, -1.0, -INF, INF)), "sd");
    assert_eq!(field(&normal(0.0, f64::NAN, -INF, INF)), "sd");
    assert_eq!(field(&normal(0.0, 1.0, f64::NAN, INF)), "low");
    assert_eq!(field(&normal(0.0, 1.0, INF, INF)), "low");
    assert_eq!(field(&normal(0.0, 1.0, 1.0, 1.0)), "high");
    assert_eq!(field(&normal(0.0, 1.0, -INF, f64::NAN)), "high");

    assert_eq!(field(&log_normal(f64::NAN, 1.0, 0.0, INF)), "mu");
    assert_eq!(field(&log_normal(0.0, 0.0, 0.0, INF)), "sigma");
    assert_eq!(field(&log_normal(0.0, 1.0, -1.0, INF)), "low");
    assert_eq!(field(&log_normal(0.0, 1.0, 2.0, 2.0)), "high");

    assert_eq!(Distribution::Choice { values: vec![] }.validate(), Err(DistributionError::NoValues));
    let nan_choice = Distribution::Choice { values: vec![1.0, f64::NAN] };
    assert!(matches!(nan_choice.validate(), Err(DistributionError::NonFiniteValue { index: 1, .. })));
    let message = nan_choice.validate().unwrap_err().to_string();
    assert_eq!(message, "values[1]: must be finite, got NaN");
    let message = normal(0.0, 0.0, -INF, INF).validate().unwrap_err().to_string();
    assert_eq!(message, "sd: must be finite and positive, got 0");

    for valid in [
        uniform(-1.0, 1.0),
        normal(0.0, 1.0, -INF, INF),
        normal(5.0, 2.0, 0.0, INF),
        log_normal(0.0, 1.0, 0.0, INF),
        log_normal(0.0, 1.0, 0.5, 3.0),
        Distribution::Choice { values: vec![3.0] },
    ] {
        assert_eq!(valid.validate(), Ok(()), "{valid:?}");
    }
}

/// A truncation interval holding less than 1e-12 of the probability is rejected; one
/// holding a little more is accepted and sampled accurately (next test).
#[test]
fn truncations_with_negligible_mass_are_errors() {
    // Phi(-8) = 6.2e-16, Phi(-7) = 1.28e-12.
    let far = normal(0.0, 1.0, 8.0, INF);
    match far.validate() {
        Err(DistributionError::NegligibleMass { mass, .. }) => assert_relative_eq!(mass, 6.22e-16, max_relative = 1e-3),
        other => panic!("{other:?}"),
    }
    let message = far.validate().unwrap_err().to_string();
    assert!(message.contains("[8, inf]") && message.contains("at least 1e-12"), "{message}");
    assert!(normal(0.0, 1.0, 7.0, INF).validate().is_ok());
    assert!(normal(0.0, 1.0, -INF, -7.0).validate().is_ok());
    assert!(normal(0.0, 1.0, 3.0, 3.0 + 1e-13).validate().is_err());
    assert!(log_normal(0.0, 1.0, 1e6, INF).validate().is_err()); // ln 1e6 = 13.8 sigma
}

/// Reference quantiles from mpmath at 50 digits (the same formula, `Phi` as erfc, the
/// inverse by `findroot`): far in a tail the erfc-based inversion keeps 12 digits.
#[test]
fn truncated_quantiles_match_references() {
    // N(0, 1) on [7, inf): mass 1.2798e-12, median 7.096472655647234.
    assert_relative_eq!(normal(0.0, 1.0, 7.0, INF).quantile(0.5), 7.096_472_655_647_234, max_relative = 1e-12);
    assert_relative_eq!(normal(0.0, 1.0, -INF, -7.0).quantile(0.5), -7.096_472_655_647_234, max_relative = 1e-12);
    // N(10, 2) on [9, 20], at u = 0.25: 9.906735089883899.
    assert_relative_eq!(normal(10.0, 2.0, 9.0, 20.0).quantile(0.25), 9.906_735_089_883_899, max_relative = 1e-14);
    // ln X ~ N(0.5, 0.8) on [1, 10], median 2.136117706585202.
    assert_relative_eq!(log_normal(0.5, 0.8, 1.0, 10.0).quantile(0.5), 2.136_117_706_585_202, max_relative = 1e-14);
}

#[test]
fn medians_of_the_untruncated_distributions() {
    assert_bits_eq!(uniform(2.0, 6.0).quantile(0.5), 4.0);
    assert_bits_eq!(normal(3.0, 2.0, -INF, INF).quantile(0.5), 3.0);
    // The median of a log-normal is exp(mu).
    assert_relative_eq!(log_normal(1.3, 0.4, 0.0, INF).quantile(0.5), 1.3_f64.exp(), max_relative = 1e-15);
    // Symmetric truncation keeps the median.
    assert_relative_eq!(normal(3.0, 2.0, 1.0, 5.0).quantile(0.5), 3.0, max_relative = 1e-15);
    // N(0, 1) at 0.975: the textbook 1.959963984540054.
    assert_relative_eq!(normal(0.0, 1.0, -INF, INF).quantile(0.975), 1.959_963_984_540_054, max_relative = 1e-15);
}

/// Every value lies within the bounds, down to `u` within 2^-53 of 0 or 1, and the ends of
/// `[0, 1]` give the support's ends.
#[test]
fn values_stay_within_the_bounds() {
    let distributions = [
        uniform(-3.0, 5.0),
        normal(0.0, 1.0, -1.0, 2.0),
        normal(0.0, 1.0, 7.0, INF),
        normal(100.0, 1.0, 0.0, 100.5),
        log_normal(0.0, 2.0, 0.1, 50.0),
        log_normal(0.0, 1.0, 0.0, INF),
        Distribution::Choice { values: vec![-1.0, 2.5, 4.0] },
    ];
    let us = [f64::EPSILON / 2.0, 1e-12, 0.1, 0.5, 0.9, 1.0 - 1e-12, 1.0 - f64::EPSILON / 2.0];
    for d in &distributions {
        d.validate().unwrap();
        let (low, high) = d.support();
        for u in us {
            let x = d.quantile(u);
            assert!(x >= low && x <= high, "{d:?} at {u}: {x} outside [{low}, {high}]");
        }
        assert_bits_eq!(d.quantile(0.0), low, "{d:?}");
        assert_bits_eq!(d.quantile(1.0), high, "{d:?}");
        assert!(d.quantile(f64::NAN).is_nan());
    }
    let (low, high) = Distribution::Choice { values: vec![4.0, -1.0, 2.5] }.support();
    assert_bits_eq!(low, -1.0);
    assert_bits_eq!(high, 4.0);
}

#[test]
fn a_choice_gives_each_value_an_equal_share() {
    let choice = Distribution::Choice { values: vec![10.0, 20.0, 30.0, 40.0] };
    assert_bits_eq!(choice.quantile(0.0), 10.0);
    assert_bits_eq!(choice.quantile(0.249), 10.0);
    assert_bits_eq!(choice.quantile(0.25), 20.0);
    assert_bits_eq!(choice.quantile(0.74), 30.0);
    assert_bits_eq!(choice.quantile(0.99), 40.0);
    assert_bits_eq!(choice.quantile(1.0), 40.0);
    // A Latin hypercube of 8 runs picks each value exactly twice.
    let design = Design::new(Sampling::LatinHypercube, 5, 8, 1).unwrap();
    let mut counts = [0; 4];
    for run in 0..8 {
        let x = choice.quantile(design.unit_point_vec(run)[0]);
        counts[(x / 10.0) as usize - 1] += 1;
    }
    assert_eq!(counts, [2, 2, 2, 2]);
}

/// The inverse CDF maps a Latin hypercube's strata of `u` to strata of equal probability
/// of the truncated distribution: the run in stratum `j` lies between the quantiles of
/// `j/n` and `(j+1)/n`, so each such interval holds exactly one run.
#[test]
fn latin_hypercube_strata_survive_truncation() {
    let n = 100;
    let d = normal(1.0, 0.5, 0.2, 3.0);
    let design = Design::new(Sampling::LatinHypercube, 9, n, 1).unwrap();
    let edges: Vec<f64> = (0..=n).map(|j| d.quantile(j as f64 / n as f64)).collect();
    let mut hits = vec![0; n];
    for run in 0..n {
        let x = d.quantile(design.unit_point_vec(run)[0]);
        let j = edges.partition_point(|&e| e <= x) - 1;
        hits[j.min(n - 1)] += 1;
    }
    assert!(hits.iter().all(|&h| h == 1), "{hits:?}");
}

/// Configuration files name the kind and may leave out a normal's and a log-normal's bounds.
#[test]
fn distributions_and_samplings_read_from_configuration() {
    let read = |json: &str| serde_json::from_str::<Distribution>(json).unwrap();
    assert_eq!(read(r#"{"kind": "normal", "mean": 1.0, "sd": 0.1}"#), normal(1.0, 0.1, -INF, INF));
    assert_eq!(read(r#"{"kind": "log-normal", "mu": 0.0, "sigma": 0.5, "high": 9.0}"#), log_normal(0.0, 0.5, 0.0, 9.0));
    assert_eq!(read(r#"{"kind": "uniform", "low": 0.0, "high": 2.0}"#), uniform(0.0, 2.0));
    assert_eq!(read(r#"{"kind": "choice", "values": [1.0, 2.0]}"#), Distribution::Choice { values: vec![1.0, 2.0] });
    assert!(serde_json::from_str::<Distribution>(r#"{"kind": "normal", "mean": 1.0, "sd": 0.1, "sigma": 1}"#).is_err());
    assert_eq!(serde_json::to_string(&Sampling::LatinHypercube).unwrap(), r#""latin-hypercube""#);
    assert_eq!(serde_json::from_str::<Sampling>(r#""sobol""#).unwrap(), Sampling::Sobol);
}
