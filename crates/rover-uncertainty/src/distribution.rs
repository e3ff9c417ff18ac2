//! Input distributions, sampled by inverse CDF from a design's unit coordinates.
//!
//! Mapping a coordinate `u` through the quantile function keeps what the design built: the
//! Latin hypercube's strata and the Sobol net's balance are intervals of `u`, and the
//! quantile maps them to intervals of equal probability. Truncated distributions are
//! inverted on `[F(low), F(high)]` for the same reason, rather than rejecting values
//! outside the bounds (which would break the strata and make run `i`'s value depend on
//! how many draws were rejected).

use serde::{Deserialize, Serialize};

use crate::error::{DistributionError, MIN_MASS, check};
use crate::normal::{normal_cdf, normal_quantile};

/// The distribution of one uncertain input.
///
/// In a configuration file it is written with a `kind` (`uniform`, `normal`, `log-normal`,
/// `choice`) and its parameters; a normal's bounds default to `-inf` and `inf`, a
/// log-normal's to 0 and `inf`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on `[low, high]`: `F^-1(u) = low + u (high - low)`. Needs `low < high`, both
    /// finite: a fixed value is no uncertain input (write it as a one-value `Choice` if it
    /// must stand in a study's list).
    Uniform {
        /// The lower bound.
        low: f64,
        /// The upper bound.
        high: f64,
    },
    /// Normal of mean `mean` and standard deviation `sd`, truncated to `[low, high]` (either
    /// may be infinite): `F^-1(u) = mean + sd Phi^-1(Phi(a) + u (Phi(b) - Phi(a)))`, with
    /// `a`, `b` the bounds in standard deviations from the mean.
    Normal {
        /// The untruncated mean.
        mean: f64,
        /// The untruncated standard deviation, positive.
        sd: f64,
        /// The lower truncation bound, `-inf` for none.
        #[serde(default = "negative_infinity")]
        low: f64,
        /// The upper truncation bound, `inf` for none.
        #[serde(default = "positive_infinity")]
        high: f64,
    },
    /// Log-normal: `ln X` is normal of mean `mu` and standard deviation `sigma`, and `X` is
    /// truncated to `[low, high]`, `0 <= low < high <= inf`: `F^-1(u) = exp(mu + sigma z)`
    /// with `z` the truncated standard normal quantile on `[(ln low - mu)/sigma, (ln high -
    /// mu)/sigma]`. The median of the untruncated distribution is `exp(mu)`.
    LogNormal {
        /// The mean of `ln X`.
        mu: f64,
        /// The standard deviation of `ln X`, positive.
        sigma: f64,
        /// The lower truncation bound of `X`, 0 for none.
        #[serde(default)]
        low: f64,
        /// The upper truncation bound of `X`, `inf` for none.
        #[serde(default = "positive_infinity")]
        high: f64,
    },
    /// One of `values`, each equally likely: `values[floor(u n)]`, which is the inverse CDF
    /// when the values are in ascending order; in another order, each still takes a share
    /// `1/n` of `u`, and a stratified design's strata map to the values in that order.
    Choice {
        /// The values, at least one, in the order their shares of `(0, 1)` follow.
        values: Vec<f64>,
    },
}

fn negative_infinity() -> f64 {
    f64::NEG_INFINITY
}

fn positive_infinity() -> f64 {
    f64::INFINITY
}

impl Distribution {
    /// Checks every parameter's range.
    ///
    /// # Errors
    ///
    /// - [`DistributionError::OutOfRange`] naming the field: `low` and `high` of a uniform
    ///   finite with `low < high` and `high - low` finite; `mean` and `mu` finite; `sd` and
    ///   `sigma` finite and positive; a normal's `low` below `inf` and `high` above `low`
    ///   (either may be infinite, neither NaN); a log-normal's `low` finite and at least 0,
    ///   its `high` above `low`, possibly `inf`.
    /// - [`DistributionError::NoValues`], [`DistributionError::NonFiniteValue`]: a choice
    ///   needs at least one value, each finite.
    /// - [`DistributionError::NegligibleMass`]: a truncation interval must hold a
    ///   probability of at least [`MIN_MASS`] (`1e-12`) of the untruncated distribution.
    pub fn validate(&self) -> Result<(), DistributionError> {
        match *self {
            Distribution::Uniform { low, high } => {
                check("low", low, "finite", f64::is_finite)?;
                check("high", high, "finite, above low, and with high - low finite", |h| {
                    h.is_finite() && h > low && (h - low).is_finite()
                })
            }
            Distribution::Normal { mean, sd, low, high } => {
                check("mean", mean, "finite", f64::is_finite)?;
                check("sd", sd, "finite and positive", |s| s.is_finite() && s > 0.0)?;
                check_bounds(low, high, "below inf (-inf for no lower bound)", |l| l < f64::INFINITY)?;
                let tail = StandardTruncated::new((low - mean) / sd, (high - mean) / sd);
                check_mass(low, high, tail.mass())
            }
            Distribution::LogNormal { mu, sigma, low, high } => {
                check("mu", mu, "finite", f64::is_finite)?;
                check("sigma", sigma, "finite and positive", |s| s.is_finite() && s > 0.0)?;
                check_bounds(low, high, "finite and at least 0 (0 for no lower bound)", |l| l.is_finite() && l >= 0.0)?;
                check_mass(low, high, log_normal_tail(mu, sigma, low, high).mass())
            }
            Distribution::Choice { ref values } => {
                if values.is_empty() {
                    return Err(DistributionError::NoValues);
                }
                match values.iter().position(|v| !v.is_finite()) {
                    Some(index) => Err(DistributionError::NonFiniteValue { index, value: values[index] }),
                    None => Ok(()),
                }
            }
        }
    }

    /// The inverse CDF at `u`, for `u` in `(0, 1)` (a design's coordinate).
    ///
    /// Monotone in `u` (a choice: if its values are in ascending order), and always within
    /// [`Distribution::support`]. `u` is clamped to `[0, 1]`, whose ends give the bounds
    /// exactly (a choice: its first and last value); NaN gives NaN, and so does a choice of
    /// no values. A distribution that [`Distribution::validate`] rejects gives whatever
    /// its formula gives, without panicking. Choice: `values[floor(u n)]`, the index
    /// clamped to `n - 1`, in the order given.
    #[must_use]
    pub fn quantile(&self, u: f64) -> f64 {
        if u.is_nan() {
            return f64::NAN;
        }
        let u = u.clamp(0.0, 1.0);
        if let Distribution::Uniform { low, high }
        | Distribution::Normal { low, high, .. }
        | Distribution::LogNormal { low, high, .. } = *self
        {
            // The bounds themselves, not their round trip through the CDF and back.
            if u <= 0.0 {
                return low;
            }
            if u >= 1.0 {
                return high;
            }
        }
        match *self {
            Distribution::Uniform { low, high } => (low + u * (high - low)).min(high),
            Distribution::Normal { mean, sd, low, high } => {
                let z = StandardTruncated::new((low - mean) / sd, (high - mean) / sd).quantile(u);
                (mean + sd * z).max(low).min(high)
            }
            Distribution::LogNormal { mu, sigma, low, high } => {
                let z = log_normal_tail(mu, sigma, low, high).quantile(u);
                libm::exp(mu + sigma * z).max(low).min(high)
            }
            Distribution::Choice { ref values } => {
                let n = values.len();
                if n == 0 {
                    return f64::NAN;
                }
                // `u * n` is below `n` unless `u` is 1 (or rounds up): clamp the index.
                let index = ((u * n as f64) as usize).min(n - 1);
                values[index]
            }
        }
    }

    /// The smallest and largest value the distribution can produce: the bounds (possibly
    /// infinite for a normal's and a log-normal's upper one), or a choice's smallest and
    /// largest value (NaN, NaN for no values).
    #[must_use]
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { low, high }
            | Distribution::Normal { low, high, .. }
            | Distribution::LogNormal { low, high, .. } => (low, high),
            Distribution::Choice { ref values } if values.is_empty() => (f64::NAN, f64::NAN),
            Distribution::Choice { ref values } => {
                values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)))
            }
        }
    }
}

/// `low` as `low_allowed` says, and `high > low`, not NaN (possibly `inf`).
fn check_bounds(
    low: f64,
    high: f64,
    low_allowed: &'static str,
    low_ok: impl Fn(f64) -> bool,
) -> Result<(), DistributionError> {
    check("low", low, low_allowed, |l| !l.is_nan() && low_ok(l))?;
    check("high", high, "above low (inf for no upper bound)", |h| h > low)
}

fn check_mass(low: f64, high: f64, mass: f64) -> Result<(), DistributionError> {
    // `!(mass >= MIN_MASS)` also rejects a NaN mass.
    if mass >= MIN_MASS { Ok(()) } else { Err(DistributionError::NegligibleMass { low, high, mass }) }
}

/// The standard normal truncation of a log-normal's bounds: `ln 0 = -inf`.
fn log_normal_tail(mu: f64, sigma: f64, low: f64, high: f64) -> StandardTruncated {
    StandardTruncated::new((libm::log(low) - mu) / sigma, (libm::log(high) - mu) / sigma)
}

/// The standard normal truncated to `[a, b]`, with the probabilities below `a` and `b` and
/// above them, each from `erfc` in its own tail so that none is a difference close to 1.
struct StandardTruncated {
    a: f64,
    b: f64,
    /// `Phi(a)`, `Phi(b)`.
    below_a: f64,
    below_b: f64,
    /// `1 - Phi(a) = Phi(-a)`, `1 - Phi(b)`.
    above_a: f64,
    above_b: f64,
}

impl StandardTruncated {
    fn new(a: f64, b: f64) -> Self {
        Self { a, b, below_a: normal_cdf(a), below_b: normal_cdf(b), above_a: normal_cdf(-a), above_b: normal_cdf(-b) }
    }

    /// `Phi(b) - Phi(a)`, from the side where neither term is close to 1.
    fn mass(&self) -> f64 {
        if self.b <= 0.0 {
            self.below_b - self.below_a
        } else if self.a >= 0.0 {
            self.above_a - self.above_b
        } else {
            1.0 - self.below_a - self.above_b
        }
    }

    /// The truncated quantile at `u` in `[0, 1]`. Where the target `p = Phi(a) + u (Phi(b) -
    /// Phi(a))` is below 1/2 it is inverted directly; above, its complement `1 - p = (1 -
    /// Phi(b)) + (1 - u) (Phi(b) - Phi(a))` is formed from the upper-tail probabilities and
    /// inverted by symmetry, `z = -Phi^-1(1 - p)`: both keep their relative accuracy in
    /// their tail, so a truncation at `mean + 7 sd` still gives values spread over its
    /// interval (at a `1 - Phi` near `1e-12`, where `Phi` itself would hold four digits).
    fn quantile(&self, u: f64) -> f64 {
        let p = self.below_a + u * (self.below_b - self.below_a);
        let z = if p <= 0.5 {
            normal_quantile(p)
        } else {
            let complement = self.above_b + (1.0 - u) * (self.above_a - self.above_b);
            -normal_quantile(complement)
        };
        z.max(self.a).min(self.b)
    }
}
