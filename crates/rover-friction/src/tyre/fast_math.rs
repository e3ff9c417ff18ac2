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
//!
//! The coefficients of both approximations were fitted for these ranges with
//! `scripts/fit-fast-math.py` (mpmath; least squares on Chebyshev nodes, reweighted
//! towards the minimax fit), which prints them and their error in exact arithmetic.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use super::simd::Real;

/// `tan(pi / 8)`.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
/// `tan(3 pi / 8)`.
const TAN_3PI_8: f64 = 2.414_213_562_373_095;
/// The rounding error of `FRAC_PI_2`: `pi / 2 = FRAC_PI_2 + MORE_BITS`.
const MORE_BITS: f64 = 6.123_233_995_736_766e-17;

/// Arctangent: [`atan_of_non_negative`] of `|x|`, with the sign of `x`.
#[inline(always)]
pub(crate) fn atan<T: Real>(x: T) -> T {
    atan_of_non_negative(x.abs()).copysign(x)
}

/// Arctangent of `a >= 0` (or NaN). The range reduction is that of Cephes' `atan`
/// (S. L. Moshier, Cephes Mathematical Library; also Go's `math.Atan`) with its three
/// cases merged into one division and selects, `t = -1/a`, `(a - 1)/(a + 1)` or `a`,
/// here with the lower threshold at `tan(pi/8)` so that `|t| <= tan(pi/8)` in every
/// case. On that range `atan(t) = t + t z P(z) / Q(z)`, `z = t^2`, with a minimax
/// rational of degree (3, 4) (relative error 2.9e-18 in exact arithmetic; Cephes needs
/// degree (4, 5) for its wider range `|t| <= 0.66`).
///
/// The magic formulas are odd in the slip, so they take the arctangents and the sine
/// of magnitudes and apply the sign once: that saves a sign mask and a copysign per
/// function. A negative `a` gives a wrong value (not undefined behaviour).
#[inline(always)]
pub(crate) fn atan_of_non_negative<T: Real>(a: T) -> T {
    // P(z) and the monic Q(z), highest power first.
    const P: [f64; 4] =
        [-8.409_721_829_174_639e-1, -8.837_692_401_407_22, -2.184_399_207_500_591e1, -1.482_758_506_941_600_8e1];
    const Q: [f64; 4] =
        [1.549_615_618_249_803e1, 6.278_201_687_139_572e1, 9.222_162_934_991_483e1, 4.448_275_520_824_828e1];
    let k = T::splat;
    let big = a.gt(TAN_3PI_8);
    let mid = a.gt(TAN_PI_8);
    let numerator = T::select(big, k(-1.0), T::select(mid, a - k(1.0), a));
    let denominator = T::select(big, a, T::select(mid, a + k(1.0), k(1.0)));
    let offset = T::select(big, k(FRAC_PI_2), T::select(mid, k(FRAC_PI_4), k(0.0)));
    // The rounding error of the offset (pi/2 or pi/4), to within its own rounding.
    let extra = offset * k(MORE_BITS / FRAC_PI_2);
    let t = numerator / denominator;
    let z = t * t;
    // Estrin's scheme (pairs of terms combined with z^2) rather than Horner's: the same
    // polynomials with five dependent operations in a row instead of seven, which the
    // slip model's short batches wait on. (The sine keeps Horner's: split the same way,
    // it needed more registers and ran 10 % slower in long batches.)
    let z2 = z * z;
    let p = (k(P[0]) * z + k(P[1])) * z2 + (k(P[2]) * z + k(P[3]));
    let q = ((z + k(Q[0])) * z + k(Q[1])) * z2 + (k(Q[2]) * z + k(Q[3]));
    offset + (t * (z * p / q) + t + extra)
}

/// Sine for `|theta| <= pi`: [`sin_of_non_negative`] of `|theta|`, with the sign of `theta`.
#[cfg(test)]
fn sin_within_pi(theta: f64) -> f64 {
    sin_of_non_negative(theta.abs()).copysign(theta)
}

/// Sine for `0 <= a <= pi` (or NaN): reflected onto [0, pi/2] with `sin(pi - a) =
/// sin(a)` (pi in two parts), then `a + a z S(z)`, `z = a^2`, with the minimax
/// polynomial `S` of degree 7 for that range (relative error 2.8e-19 in exact
/// arithmetic; the Taylor series needs degree 9). Outside that domain the result is
/// not a sine.
#[inline(always)]
pub(crate) fn sin_of_non_negative<T: Real>(a: T) -> T {
    /// `pi - PI`, the part of pi below `PI`'s last bit.
    const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
    // S(z), lowest power first: near -1/6, 1/120, -1/5040, ... (the Taylor terms).
    const S: [f64; 8] = [
        -1.666_666_666_666_666_6e-1,
        8.333_333_333_333_194e-3,
        -1.984_126_984_120_921_5e-4,
        2.755_731_921_113_658e-6,
        -2.505_210_687_274_655e-8,
        1.605_893_970_339_188_2e-10,
        -7.642_991_430_104_608e-13,
        2.721_174_389_795_187_6e-15,
    ];
    let a = T::select(a.gt(FRAC_PI_2), (T::splat(PI) - a) + T::splat(PI_LO), a);
    let z = a * a;
    let mut s = T::splat(S[7]);
    for &c in S[..7].iter().rev() {
        s = s * z + T::splat(c);
    }
    a + a * z * s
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
        let joins = [TAN_PI_8, TAN_3PI_8].into_iter().flat_map(|j| (-50..=50).map(move |k| j + f64::from(k) * 1e-15));
        let (error, at) = worst_ulps(dense.chain(wide).chain(joins), atan, f64::atan);
        assert!(error <= 2.0, "{error} ulps at {at}");
        assert!(
            (atan(f64::INFINITY) - FRAC_PI_2).abs() <= 1e-16 && (atan(f64::NEG_INFINITY) + FRAC_PI_2).abs() <= 1e-16
        );
        assert!(atan(f64::NAN).is_nan());
        assert!(atan(0.0).to_bits() == 0 && atan(-0.0).to_bits() == (-0.0f64).to_bits());
    }

    #[test]
    fn sin_is_within_a_few_ulps_of_libm_on_its_domain() {
        let dense = (-1_000_000..=1_000_000).map(|k| f64::from(k) * PI / 1e6);
        let small = (-3000..=0).map(|k| 10f64.powf(f64::from(k) / 10.0));
        let (error, at) = worst_ulps(dense.chain(small), sin_within_pi, f64::sin);
        // Near pi the sine is small and the reflection's rounding dominates: allow a
        // few ulps of it, still about 1e-16 of the largest value.
        assert!(error <= 4.0, "{error} ulps at {at}");
        assert!(sin_within_pi(0.0).abs() < f64::MIN_POSITIVE);
    }
}
