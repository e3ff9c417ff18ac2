//! The normal quantile against values computed to 50 digits, its symmetry, and its round
//! trip through the CDF.

use approx::assert_relative_eq;
use rover_uncertainty::{normal_cdf, normal_quantile};

/// `Phi^-1(p)` for the double nearest each `p`, from mpmath 1.3 at 60 significant digits
/// (`findroot` of `log(erfc(-x/sqrt 2)/2) = log p`), rounded to the nearest double. AS 241
/// claims about 16 digits; it meets 2e-16 relative on all of them, the far tail included.
const REFERENCE: [(f64, f64); 10] = [
    (1e-300, -37.047_096_299_361_2),
    (1e-100, -21.273_453_560_965_326),
    (1e-20, -9.262_340_089_798_407),
    (1e-10, -6.361_340_902_404_057),
    (1e-5, -4.264_890_793_922_825),
    (0.001, -3.090_232_306_167_813_6),
    (0.025, -1.959_963_984_540_054_3),
    (0.3, -0.524_400_512_708_040_8),
    (0.75, 0.674_489_750_196_081_7),
    (0.999_999_999_9, 6.361_340_889_697_422),
];

#[test]
fn quantiles_match_fifty_digit_references() {
    for (p, x) in REFERENCE {
        assert_relative_eq!(normal_quantile(p), x, max_relative = 4e-16);
    }
    // The textbook value (e.g. R's qnorm(0.975) printed to 16 digits): 0.975 as a double is
    // 0.97499999999999997780, whose exact quantile is 1.95996398454005386; the textbook's
    // 1.959963984540054 is 2 ulps away.
    assert_relative_eq!(normal_quantile(0.975), 1.959_963_984_540_054, max_relative = 1e-15);
    assert_bits_eq!(normal_quantile(0.5), 0.0);
}

/// The algorithm computes both tails from `min(p, 1 - p)`, so where `1 - p` is exact
/// (p >= 1/2) the quantile is exactly antisymmetric.
#[test]
fn quantile_is_antisymmetric() {
    for p in [0.6, 0.75, 0.9, 0.975, 0.999, 1.0 - 1e-9, 1.0 - 1e-15] {
        assert_bits_eq!(normal_quantile(p), -normal_quantile(1.0 - p), "p = {p}");
    }
}

#[test]
fn ends_and_nan() {
    assert_bits_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
    assert_bits_eq!(normal_quantile(1.0), f64::INFINITY);
    assert_bits_eq!(normal_quantile(-1.0), f64::NEG_INFINITY);
    assert!(normal_quantile(f64::NAN).is_nan());
    assert_bits_eq!(normal_cdf(f64::NEG_INFINITY), 0.0);
    assert_bits_eq!(normal_cdf(f64::INFINITY), 1.0);
    assert_bits_eq!(normal_cdf(0.0), 0.5);
}

/// Phi(Phi^-1(p)) = p over forty decades: the quantile and the erfc-based CDF agree to a
/// few parts in 10^15 of p, the CDF's own error in the tails included (its argument
/// `x / sqrt 2` carries a relative rounding error that `erfc` amplifies by about `x^2`).
#[test]
fn the_cdf_inverts_the_quantile_in_the_lower_tail() {
    let mut p: f64 = 0.5;
    while p > 1e-40 {
        let x = normal_quantile(p);
        let tolerance = 2e-15 * (1.0 + x * x);
        assert_relative_eq!(normal_cdf(x), p, max_relative = tolerance);
        p *= 0.37;
    }
}

/// `Phi(-8)` = 6.22096057427178e-16 (mpmath, 50 digits): the lower tail keeps its relative
/// accuracy where `1 - Phi(8)` would have none.
#[test]
fn the_cdf_is_accurate_far_in_the_tail() {
    assert_relative_eq!(normal_cdf(-8.0), 6.220_960_574_271_78e-16, max_relative = 1e-13);
    assert_relative_eq!(normal_cdf(-37.0), 5.725_571_222_524_7e-300, max_relative = 1e-12);
}
