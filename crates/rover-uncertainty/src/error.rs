use thiserror::Error;

/// A sampling design's size outside its allowed range ([`Design::new`](crate::Design::new)).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A size is outside its allowed range.
    #[error("{field}: must be {allowed}, got {value}")]
    OutOfRange {
        /// The parameter's name: `base_samples` or `dims`.
        field: &'static str,
        /// The allowed range, in words.
        allowed: &'static str,
        /// The value that was given.
        value: usize,
    },
}

/// An input distribution whose parameters are outside their allowed ranges
/// ([`Distribution::validate`](crate::Distribution::validate)).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DistributionError {
    /// A parameter is outside its allowed range.
    #[error("{field}: must be {allowed}, got {value}")]
    OutOfRange {
        /// The parameter's name, as the variant spells it (`low`, `high`, `mean`, `sd`, `mu`, `sigma`).
        field: &'static str,
        /// The allowed range, in words.
        allowed: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// A choice among no values.
    #[error("values: must hold at least one value, got none")]
    NoValues,
    /// One of a choice's values is not a finite number.
    #[error("values[{index}]: must be finite, got {value}")]
    NonFiniteValue {
        /// Its position in `values`, from 0.
        index: usize,
        /// The value that was given.
        value: f64,
    },
    /// The truncation interval holds (almost) none of the distribution's probability.
    #[error(
        "low, high: the truncation interval [{low}, {high}] must hold a probability of at least {MIN_MASS:e}, holds {mass:e}"
    )]
    NegligibleMass {
        /// The interval's lower end.
        low: f64,
        /// The interval's upper end.
        high: f64,
        /// The untruncated distribution's probability of `[low, high]`.
        mass: f64,
    },
}

/// The smallest probability a truncation interval may hold: below it the inverse CDF on
/// `[F(low), F(high)]` has too few distinct values of `F` to resolve the interval (the
/// doubles near `F(low)` are about `1e-16 F(low)` apart), and a distribution so truncated
/// is almost certainly a mistake in the bounds.
pub const MIN_MASS: f64 = 1e-12;

pub(crate) fn check(
    field: &'static str,
    value: f64,
    allowed: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<(), DistributionError> {
    if ok(value) { Ok(()) } else { Err(DistributionError::OutOfRange { field, allowed, value }) }
}
