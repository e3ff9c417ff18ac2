//! The mathematics of Monte Carlo studies, without any model: where each run samples the
//! unit cube, how its coordinates become input values, and what the outputs say.
//!
//! - [`Design`] (`design.rs`): a sampling design of [`Sampling::Random`],
//!   [`Sampling::LatinHypercube`] or [`Sampling::Sobol`] points. Run `i`'s point is a
//!   function of the design and `i` alone, computed in O(dims) time without allocation and
//!   the same bits on every platform, so a study can be split over machines in any way.
//!   Random points are ChaCha8 streams by run (Bernstein 2008; Salmon et al. 2011); Latin
//!   hypercubes (McKay, Beckman and Conover 1979) permute strata with Kensler's keyed hash
//!   (Pixar 2013); Sobol points use Joe and Kuo's direction numbers (2008), Owen's nested
//!   uniform scramble (1995) and Saltelli's `A`, `B`, `AB_k` matrices (2002, 2010).
//! - [`Distribution`] (`distribution.rs`): uniform, truncated normal, truncated
//!   log-normal and discrete choice inputs, sampled by inverse CDF so that strata survive
//!   the mapping; [`normal_quantile`] is Wichura's AS 241 (1988), [`normal_cdf`] is
//!   `erfc`-based (`normal.rs`).
//! - Statistics (`stats.rs`): Wilson's score interval for a proportion ([`wilson`], Wilson
//!   1927), Hyndman and Fan's type-7 sample quantiles ([`quantile`], [`quantiles`], 1996),
//!   Spearman's rank correlation with tied ranks averaged ([`spearman`]).
//! - [`sobol_indices`] (`sobol_indices.rs`): first-order (Saltelli et al. 2010) and total
//!   (Jansen 1999) sensitivity indices with bootstrap percentile intervals.
//!
//! ```
//! use rover_uncertainty::*;
//!
//! // Two inputs, 256 rows of Saltelli's matrices: 256 * (2 + 2) runs.
//! let design = Design::new(Sampling::Sobol, 7, 256, 2).unwrap();
//! let inputs = [
//!     Distribution::Uniform { low: 0.0, high: 1.0 },
//!     Distribution::Normal { mean: 0.0, sd: 1.0, low: -3.0, high: 3.0 },
//! ];
//! inputs.iter().try_for_each(Distribution::validate).unwrap();
//!
//! let (mut y_a, mut y_b, mut y_ab) = (vec![0.0; 256], vec![0.0; 256], vec![vec![0.0; 256]; 2]);
//! let mut u = [0.0; 2];
//! for run in 0..design.runs() {
//!     design.unit_point(run, &mut u);
//!     let x: Vec<f64> = inputs.iter().zip(&u).map(|(d, &u)| d.quantile(u)).collect();
//!     let y = x[0] + 0.1 * x[1]; // the model: here, one formula
//!     match design.role(run) {
//!         Role::Saltelli { row, matrix: Matrix::A } => y_a[row] = y,
//!         Role::Saltelli { row, matrix: Matrix::B } => y_b[row] = y,
//!         Role::Saltelli { row, matrix: Matrix::Ab(k) } => y_ab[k][row] = y,
//!         Role::Base { .. } => unreachable!("a Sobol design has Saltelli roles"),
//!     }
//! }
//! let indices = sobol_indices(&y_a, &y_b, &y_ab, 200, 0.95, 1).unwrap();
//! // Var(x0) = 1/12, Var(0.1 x1) about 0.01 * 0.973: x0 explains about 90 %.
//! assert!((indices[0].first - 0.895).abs() < 0.05);
//!
//! // And the statistics of a pass/fail output:
//! let pass = wilson(45, 50, 0.95).unwrap();
//! assert!(pass.low < 0.9 && 0.9 < pass.high);
//! ```

mod bits;
mod design;
mod distribution;
mod error;
mod normal;
mod sobol_indices;
mod stats;

pub use design::{Design, MAX_BASE_SAMPLES, MAX_SOBOL_DIMS, Matrix, Role, Sampling};
pub use distribution::Distribution;
pub use error::{DesignError, DistributionError, MIN_MASS};
pub use normal::{normal_cdf, normal_quantile};
pub use sobol_indices::{SobolIndex, sobol_indices};
pub use stats::{Interval, quantile, quantiles, spearman, two_sided_z, wilson};
