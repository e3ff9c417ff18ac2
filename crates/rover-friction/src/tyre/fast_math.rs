//! Branch-free `atan` and `sin` for the magic formulas, generic over [`Real`] so that
//! one definition serves the scalar `mu` and the lane packs of the batch paths.
//!
//! `f64::atan` and `f64::sin` call the platform's libm one value at a time; these
//! kernels use only arithmetic, `copysign`, comparisons and selects, so that the
//! compiler can vectorise them. Both are within a few ulps of the libm results (the
//! tests below bound the error). The magic formulas use them in `mu` as well as in
//! `mu_batch`, and since every path performs the same IEEE operations on each value
//! (no contraction into fused multiply-adds, which Rust never does by itself), the
//! two agree bit for bit.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use super::simd::Real;

/// `tan(3 pi / 8)`.
const TAN_3PI_8: f64 = 2.414_213_562_373_095;
/// The rounding error of `FRAC_PI_2`: `pi / 2 = FRAC_PI_2 + MORE_BITS`.
const MORE_BITS: f64 = 6.123_233_995_736_766e-17;

/// Arctangent, with the range reduction and the rational approximation of Cephes'
/// `atan` (S. L. Moshier, Cephes Mathematical Library; also Go's `math.Atan`), the
/// three cases of the reduction merged into one division and selects.
#[inline(always)]
pub(crate) fn atan<T: Real>(x: T) -> T {
    const P: [f64; 5] = [
        -8.750_608_600_031_904e-1,
        -1.615_753_718_733_365e1,
        -7.500_855_792_314_705e1,
        -1.228_866_684_490_136e2,
        -6.485_021_904_942_025e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306e1,
        1.650_270_098_316_988_5e2,
        4.328_810_604_912_903e2,
        4.853_903_996_359_137e2,
        1.945_506_571_482_614e2,
    ];
    let k = T::splat;
    let a = x.abs();
    let big = a.gt(TAN_3PI_8);
    let mid = a.gt(0.66);
    // Reduce to |t| <= 0.66: t = -1/a (big), (a - 1)/(a + 1) (mid), or a.
    let numerator = T::select(big, k(-1.0), T::select(mid, a - k(1.0), a));
    let denominator = T::select(big, a, T::select(mid, a + k(1.0), k(1.0)));
    let offset = T::select(big, k(FRAC_PI_2), T::select(mid, k(FRAC_PI_4), k(0.0)));
    let extra = T::select(big, k(MORE_BITS), T::select(mid, k(0.5 * MORE_BITS), k(0.0)));
    let t = numerator / denominator;
    let z = t * t;
    let p = (((k(P[0]) * z + k(P[1])) * z + k(P[2])) * z + k(P[3])) * z + k(P[4]);
    let q = ((((z + k(Q[0])) * z + k(Q[1])) * z + k(Q[2])) * z + k(Q[3])) * z + k(Q[4]);
    let y = offset + (t * (z * p / q) + t + extra);
    y.copysign(x)
}

/// Sine for `|theta| <= pi`: reflected onto [0, pi/2] with `sin(pi - a) = sin(a)`
/// (pi in two parts) and summed as the Taylor series to the `a^23` term, whose
/// remainder there is below 1e-18. Outside that domain the result is not a sine.
#[inline(always)]
pub(crate) fn sin_within_pi<T: Real>(theta: T) -> T {
    /// `pi - PI`, the part of pi below `PI`'s last bit.
    const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
    // 1 / (2k + 1)! for k = 1..=11, with alternating signs.
    const C: [f64; 11] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
        -1.0 / 121_645_100_408_832_000.0,
        1.0 / 51_090_942_171_709_440_000.0,
        -1.0 / 25_852_016_738_884_976_640_000.0,
    ];
    let a = theta.abs();
    let a = T::select(a.gt(FRAC_PI_2), (T::splat(PI) - a) + T::splat(PI_LO), a);
    let z = a * a;
    let mut s = T::splat(C[10]);
    for &c in C[..10].iter().rev() {
        s = s * z + T::splat(c);
    }
    (a + a * z * s).copysign(theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest error in ulps of the libm value, over `points`.
    fn worst_ulps(points: impl Iterator<Item = f64>, ours: fn(f64) -> f64, libm: fn(f64) -> f64) -> (f64, f64) {
        let mut worst = (0.0, 0.0);
        for x in points {
            let (a, b) = (ours(x), libm(x));
            let ulp = b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON;
            let error = (a - b).abs() / ulp;
            if error > worst.0 {
                worst = (error, x);
            }
        }
        worst
    }

    #[test]
    fn atan_is_within_a_few_ulps_of_libm() {
        // Dense through the three ranges of the reduction and their joins, then out to
        // huge arguments and the infinities.
        let dense = (0..=400_000).map(|k| f64::from(k) * 1e-5 - 2.0);
        let wide = (-3000..=3000).map(|k| 10f64.powf(f64::from(k) / 10.0));
        let joins = [0.66, TAN_3PI_8].into_iter().flat_map(|j| (-50..=50).map(move |k| j + f64::from(k) * 1e-15));
        let (error, at) = worst_ulps(dense.chain(wide).chain(joins), atan::<f64>, f64::atan);
        assert!(error <= 2.0, "{error} ulps at {at}");
        assert!(
            (atan(f64::INFINITY) - FRAC_PI_2).abs() <= 1e-16 && (atan(f64::NEG_INFINITY) + FRAC_PI_2).abs() <= 1e-16
        );
        assert!(atan(f64::NAN).is_nan());
        assert!(atan(0.0).abs() < f64::MIN_POSITIVE);
    }

    #[test]
    fn sin_is_within_a_few_ulps_of_libm_on_its_domain() {
        let dense = (-1_000_000..=1_000_000).map(|k| f64::from(k) * PI / 1e6);
        let small = (-3000..=0).map(|k| 10f64.powf(f64::from(k) / 10.0));
        let (error, at) = worst_ulps(dense.chain(small), sin_within_pi::<f64>, f64::sin);
        // Near pi the sine is small and the reflection's rounding dominates: allow a
        // few ulps of it, still about 1e-16 of the largest value.
        assert!(error <= 4.0, "{error} ulps at {at}");
        assert!(sin_within_pi(0.0).abs() < f64::MIN_POSITIVE);
    }
}
