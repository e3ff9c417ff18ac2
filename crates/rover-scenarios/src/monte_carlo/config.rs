//! The `[monte_carlo]` table of a scenario file: how many samples, how they are drawn, and
//! which fields vary with which distribution (`docs/monte-carlo.md`).

use serde::{Deserialize, Serialize};

pub use rover_uncertainty::Sampling;

/// A Monte Carlo study of the scenario: `samples` runs (for `sampling = "sobol"`, that many
/// base rows of Saltelli's scheme, so `samples * (vary + 2)` runs), each with the fields of
/// `vary` drawn from their distributions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloConfig {
    /// Samples (>= 1); for Sobol sampling, base rows.
    pub samples: usize,
    /// Seed of the design: sample `i`'s values depend only on the seed, `i` and this table.
    pub seed: u64,
    /// How the unit points are drawn: random, latin-hypercube or sobol (with Sobol indices).
    #[serde(default = "random")]
    pub sampling: Sampling,
    /// Bootstrap resamples for the Sobol indices' intervals (sobol sampling), >= 1.
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    /// The fields that vary, each with its distribution.
    pub vary: Vec<VaryConfig>,
}

fn random() -> Sampling {
    Sampling::Random
}

fn default_bootstrap() -> usize {
    1000
}

/// One varied field: a key path (`rover.mass`, `rover.wheels[*].tyre.mu_max`, `[*]` for
/// every element of an array) and its distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "distribution", rename_all = "kebab-case", deny_unknown_fields)]
pub enum VaryConfig {
    /// Uniform on `[low, high]`; both ends must be valid values of the field.
    Uniform {
        /// Key path.
        path: String,
        /// Smallest value.
        low: f64,
        /// Largest value.
        high: f64,
    },
    /// Normal, truncated to the field's valid range (and to `low`, `high` if given).
    Normal {
        /// Key path.
        path: String,
        /// Mean, a valid value of the field.
        mean: f64,
        /// Standard deviation, > 0.
        sd: f64,
        /// Optional lower truncation.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        low: Option<f64>,
        /// Optional upper truncation.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        high: Option<f64>,
    },
    /// Log-normal: `ln(value)` normal with mean `mu` and standard deviation `sigma`,
    /// truncated to the field's valid range (and to `low`, `high` if given).
    Lognormal {
        /// Key path.
        path: String,
        /// Mean of `ln(value)`; `exp(mu)` is the median.
        mu: f64,
        /// Standard deviation of `ln(value)`, > 0.
        sigma: f64,
        /// Optional lower truncation.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        low: Option<f64>,
        /// Optional upper truncation.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        high: Option<f64>,
    },
    /// One of `values`, equally likely; each must be a valid value of the field.
    Choice {
        /// Key path.
        path: String,
        /// The values.
        values: Vec<f64>,
    },
}

impl VaryConfig {
    /// The key path as written.
    #[must_use]
    pub fn path(&self) -> &str {
        match self {
            Self::Uniform { path, .. }
            | Self::Normal { path, .. }
            | Self::Lognormal { path, .. }
            | Self::Choice { path, .. } => path,
        }
    }
}
