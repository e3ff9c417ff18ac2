//! The standard normal distribution's CDF and its inverse, to near double precision.
//!
//! Both use the `libm` crate's `erfc`, `log` and `sqrt` (ports of musl's, the same Rust code
//! on every platform), so a quantile is the same bits everywhere; `std`'s `ln` and `exp`
//! come from the platform's maths library and may differ in the last bit.

use std::f64::consts::FRAC_1_SQRT_2;

/// The standard normal CDF `Phi(x) = erfc(-x / sqrt 2) / 2`.
///
/// Through the complementary error function, the lower tail keeps its relative accuracy
/// however far out (`Phi(-8) = 6.2e-16`, `Phi(-37) = 5.7e-300`); for the upper tail use
/// `1 - Phi(x) = Phi(-x)`, which the subtraction would lose.
#[must_use]
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x * FRAC_1_SQRT_2)
}

/// The standard normal quantile `Phi^-1(p)`: Wichura's algorithm AS 241, PPND16 ("The
/// percentage points of the normal distribution", Applied Statistics 37:477, 1988), rational
/// approximations of degree 7 in three regions, accurate to about 1 part in `10^16`.
///
/// `p <= 0` gives negative infinity, `p >= 1` positive infinity, NaN gives NaN. Tails are
/// computed from `min(p, 1 - p)`, exact for `p >= 1/2`, so the lower tail keeps its relative
/// accuracy down to the smallest `p`; the upper tail's resolution is that of `1 - p`.
#[must_use]
pub fn normal_quantile(p: f64) -> f64 {
    if p.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        // The central region, |p - 1/2| <= 0.425: a rational function of r = 0.425^2 - q^2.
        let r = 0.180625 - q * q;
        return q * polynomial(&A, r) / polynomial(&B, r);
    }
    // The tails: a rational function of r = sqrt(-ln(min(p, 1 - p))).
    let tail = if q < 0.0 { p } else { 1.0 - p };
    let r = libm::sqrt(-libm::log(tail));
    let x = if r <= 5.0 {
        let r = r - 1.6;
        polynomial(&C, r) / polynomial(&D, r)
    } else {
        let r = r - 5.0;
        polynomial(&E, r) / polynomial(&F, r)
    };
    if q < 0.0 { -x } else { x }
}

/// `c[0] + c[1] x + ... + c[7] x^7` by Horner's rule.
fn polynomial(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

// Wichura (1988), PPND16's coefficients, lowest degree first; the `b`, `d` and `f` series
// begin with the constant 1 of the algorithm's denominators. They keep all the printed
// digits (more than an f64 holds: the excessive-precision lint is allowed for them), so
// that they read as the paper prints them; its "hash sums" are checked in the tests.

/// Central region, numerator.
#[allow(clippy::excessive_precision)]
pub(crate) const A: [f64; 8] = [
    3.387_132_872_796_366_608,
    1.331_416_678_917_843_774_5e2,
    1.971_590_950_306_551_442_7e3,
    1.373_169_376_550_946_112_5e4,
    4.592_195_393_154_987_145_7e4,
    6.726_577_092_700_870_085_3e4,
    3.343_057_558_358_812_810_5e4,
    2.509_080_928_730_122_672_7e3,
];
/// Central region, denominator.
#[allow(clippy::excessive_precision)]
pub(crate) const B: [f64; 8] = [
    1.0,
    4.231_333_070_160_091_125_2e1,
    6.871_870_074_920_579_083e2,
    5.394_196_021_424_751_107_7e3,
    2.121_379_430_158_659_586_7e4,
    3.930_789_580_009_271_061e4,
    2.872_908_573_572_194_267_4e4,
    5.226_495_278_852_854_561e3,
];
/// Intermediate tail, `r <= 5`, numerator.
#[allow(clippy::excessive_precision)]
pub(crate) const C: [f64; 8] = [
    1.423_437_110_749_683_577_34,
    4.630_337_846_156_545_295_9,
    5.769_497_221_460_691_405_5,
    3.647_848_324_763_204_605_04,
    1.270_458_252_452_368_382_58,
    2.417_807_251_774_506_117_7e-1,
    2.272_384_498_926_918_458_33e-2,
    7.745_450_142_783_414_076_4e-4,
];
/// Intermediate tail, denominator.
#[allow(clippy::excessive_precision)]
pub(crate) const D: [f64; 8] = [
    1.0,
    2.053_191_626_637_758_821_87,
    1.676_384_830_183_803_849_4,
    6.897_673_349_851_000_045_5e-1,
    1.481_039_764_274_800_745_9e-1,
    1.519_866_656_361_645_719_66e-2,
    5.475_938_084_995_344_946e-4,
    1.050_750_071_644_416_843_24e-9,
];
/// Far tail, `r > 5`, numerator.
#[allow(clippy::excessive_precision)]
pub(crate) const E: [f64; 8] = [
    6.657_904_643_501_103_777_2,
    5.463_784_911_164_114_369_9,
    1.784_826_539_917_291_335_8,
    2.965_605_718_285_048_912_3e-1,
    2.653_218_952_657_612_309_3e-2,
    1.242_660_947_388_078_438_6e-3,
    2.711_555_568_743_487_578_15e-5,
    2.010_334_399_292_288_132_65e-7,
];
/// Far tail, denominator.
#[allow(clippy::excessive_precision)]
pub(crate) const F: [f64; 8] = [
    1.0,
    5.998_322_065_558_879_376_9e-1,
    1.369_298_809_227_358_053_1e-1,
    1.487_536_129_085_061_485_25e-2,
    7.868_691_311_456_132_591e-4,
    1.846_318_317_510_054_681_8e-5,
    1.421_511_758_316_445_888_7e-7,
    2.044_263_103_389_939_785_64e-15,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The hash sums printed with the algorithm (Wichura 1988, PPND16): for each region, the
    /// sum of its coefficients' significands (each written as `d.ddd... x 10^e`), the
    /// denominators' constant 1 left out. They catch a mistyped digit down to the 13th.
    #[test]
    #[allow(clippy::excessive_precision)] // the sums as printed
    fn coefficients_match_the_published_hash_sums() {
        let significand = |c: f64| c / 10f64.powi(c.log10().floor() as i32);
        let sum = |a: &[f64; 8], b: &[f64; 8]| a.iter().chain(&b[1..]).map(|&c| significand(c)).sum::<f64>();
        assert!((sum(&A, &B) - 55.883_192_880_614_901_443_9).abs() < 1e-12);
        assert!((sum(&C, &D) - 49.332_065_033_016_102_890_36).abs() < 1e-12);
        assert!((sum(&E, &F) - 47.525_833_175_492_896_716_29).abs() < 1e-12);
    }
}
