//! Sampling designs whose every run is computed from its index alone.
//!
//! A study of `n` runs over `d` uncertain inputs needs, for each run, a point of the unit
//! cube `(0, 1)^d`, which the inputs' [`Distribution`](crate::Distribution)s map to values
//! by inverse CDF. [`Design::unit_point`] computes run `i`'s point from `(sampling, seed,
//! base_samples, dims, i)` alone, in O(d) time and O(1) memory, with integer arithmetic,
//! exact conversions and (for the Latin hypercube) one correctly rounded IEEE division: any
//! subset of the runs can be computed on any machine, in any order, and gives the same bits
//! on every platform. No table of samples and no sequential state exist; the one table, the
//! Sobol generator's direction numbers, is read once per process.
//!
//! - [`Sampling::Random`]: independent uniform points (`design/random.rs`);
//! - [`Sampling::LatinHypercube`]: each of the `n` equal strata of each input holds exactly
//!   one run (`design/latin_hypercube.rs`);
//! - [`Sampling::Sobol`]: an Owen-scrambled Sobol sequence (`design/sobol.rs`) in Saltelli's layout
//!   for variance-based sensitivity analysis (Saltelli, Comput. Phys. Commun. 145:280, 2002;
//!   Saltelli et al., Comput. Phys. Commun. 181:259, 2010): matrices `A` and `B` of `n` rows
//!   each, and for each input `k` the matrix `AB_k`, which is `A` with column `k` taken from
//!   `B`; `n (d + 2)` runs, row by row: run `row (d + 2) + j` is row `row` of `A` (`j = 0`),
//!   of `B` (`j = 1`), or of `AB_{j-2}`. [`sobol_indices`](crate::sobol_indices) turns their
//!   outputs into first-order and total indices.

mod latin_hypercube;
mod random;
mod sobol;

use serde::{Deserialize, Serialize};

use crate::error::DesignError;

/// The largest number of base samples (rows) of a design, `2^31`: within the 32-bit index
/// of the Latin hypercube's permutation and of the Sobol generator.
pub const MAX_BASE_SAMPLES: usize = 1 << 31;

/// The largest number of inputs of a [`Sampling::Sobol`] design: `A` and `B` take two
/// dimensions of the generator per input, and it has 1000 (Joe and Kuo's `new-joe-kuo-6.1000`).
pub const MAX_SOBOL_DIMS: usize = sobol::GENERATOR_DIMS / 2;

/// How a design places its points in the unit cube.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Independent uniform points: coordinate `k` of run `i` is the `k`-th 64-bit word of
    /// ChaCha8 stream `i` under a key made from the seed, its top 52 bits taken as the
    /// midpoint of one of `2^52` equal cells of `(0, 1)`.
    Random,
    /// Latin hypercube sampling (McKay, Beckman and Conover 1979): coordinate `k` of run `i`
    /// of `n` is `(pi_k(i) + u) / n`, `pi_k` a keyed pseudo-random permutation of `0..n`
    /// (Kensler 2013) and `u` a uniform jitter in `(0, 1)`, so each stratum
    /// `[j/n, (j+1)/n)` of each input holds exactly one run.
    LatinHypercube,
    /// An Owen-scrambled Sobol sequence (Joe-Kuo direction numbers, 32 digits, 20 further
    /// random digits), in Saltelli's `A`, `B`, `AB_k` layout: `n (d + 2)` runs. Its balance
    /// is best for `n` a power of two, whose prefix of the sequence is a `(t, m, s)`-net.
    Sobol,
}

/// A sampling design: which point of the unit cube each run of a study takes.
///
/// ```
/// use rover_uncertainty::{Design, Matrix, Role, Sampling};
///
/// let design = Design::new(Sampling::Sobol, 42, 1024, 3).unwrap();
/// assert_eq!(design.runs(), 1024 * 5);
/// assert_eq!(design.role(6), Role::Saltelli { row: 1, matrix: Matrix::B });
/// assert_eq!(design.role(7), Role::Saltelli { row: 1, matrix: Matrix::Ab(0) });
///
/// // Any run, alone: the same point on any machine and in any order.
/// let mut x = [0.0; 3];
/// design.unit_point(4000, &mut x);
/// assert!(x.iter().all(|&c| c > 0.0 && c < 1.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Design {
    sampling: Sampling,
    seed: u64,
    base_samples: usize,
    dims: usize,
}

/// Which row of which matrix a run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// Row `row` of the design's one matrix ([`Sampling::Random`], [`Sampling::LatinHypercube`]).
    Base {
        /// The row, `0..base_samples`.
        row: usize,
    },
    /// Row `row` of one of Saltelli's matrices ([`Sampling::Sobol`]).
    Saltelli {
        /// The row, `0..base_samples`: the same base point in `A`, `B` and every `AB_k`.
        row: usize,
        /// The matrix.
        matrix: Matrix,
    },
}

impl Role {
    /// The run's row, whatever its matrix.
    #[must_use]
    pub const fn row(&self) -> usize {
        match *self {
            Role::Base { row } | Role::Saltelli { row, .. } => row,
        }
    }
}

/// One of Saltelli's matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Matrix {
    /// Dimensions `0..d` of the Sobol point of the row.
    A,
    /// Dimensions `d..2d` of the Sobol point of the row.
    B,
    /// `AB_k`: `A` with column `k` (from 0) taken from `B`.
    Ab(usize),
}

impl Design {
    /// A design of `base_samples` rows over `dims` inputs, its randomness from `seed`
    /// (the random points, the Latin hypercube's permutations and jitter, the Sobol scramble).
    ///
    /// # Errors
    ///
    /// [`DesignError::OutOfRange`] naming `base_samples` unless it is between 1 and
    /// [`MAX_BASE_SAMPLES`] (and, for Sobol sampling, small enough that the `base_samples *
    /// (dims + 2)` runs fit a `usize`), or `dims` unless it is at least 1 (for Sobol
    /// sampling, between 1 and [`MAX_SOBOL_DIMS`]).
    pub fn new(sampling: Sampling, seed: u64, base_samples: usize, dims: usize) -> Result<Design, DesignError> {
        let out_of_range = |field, allowed, value| Err(DesignError::OutOfRange { field, allowed, value });
        if !(1..=MAX_BASE_SAMPLES).contains(&base_samples) {
            return out_of_range("base_samples", "between 1 and 2^31 = 2147483648", base_samples);
        }
        match sampling {
            Sampling::Random | Sampling::LatinHypercube if dims == 0 => {
                return out_of_range("dims", "at least 1", dims);
            }
            Sampling::Sobol if !(1..=MAX_SOBOL_DIMS).contains(&dims) => {
                return out_of_range(
                    "dims",
                    "between 1 and 500 for Sobol sampling (A and B take two of the generator's 1000 dimensions per input)",
                    dims,
                );
            }
            Sampling::Sobol if base_samples.checked_mul(dims + 2).is_none() => {
                return out_of_range(
                    "base_samples",
                    "small enough that base_samples * (dims + 2) Sobol runs fit this platform's usize",
                    base_samples,
                );
            }
            Sampling::Sobol => {
                // Read the direction numbers now, so that `unit_point` never allocates.
                sobol::directions();
            }
            Sampling::Random | Sampling::LatinHypercube => {}
        }
        Ok(Design { sampling, seed, base_samples, dims })
    }

    /// The sampling.
    #[must_use]
    pub const fn sampling(&self) -> Sampling {
        self.sampling
    }

    /// The seed.
    #[must_use]
    pub const fn seed(&self) -> u64 {
        self.seed
    }

    /// The number of base samples: rows of the one matrix, or of each of Saltelli's.
    #[must_use]
    pub const fn base_samples(&self) -> usize {
        self.base_samples
    }

    /// The number of inputs, the length of each point.
    #[must_use]
    pub const fn dims(&self) -> usize {
        self.dims
    }

    /// The number of runs: `base_samples` for random and Latin-hypercube sampling,
    /// `base_samples * (dims + 2)` for Sobol sampling (`A`, `B` and `AB_1..AB_d`).
    #[must_use]
    pub const fn runs(&self) -> usize {
        match self.sampling {
            Sampling::Random | Sampling::LatinHypercube => self.base_samples,
            // Cannot overflow: `new` checked it.
            Sampling::Sobol => self.base_samples * (self.dims + 2),
        }
    }

    /// Which row of which matrix run `run` is. For Sobol sampling, run
    /// `row * (dims + 2) + j` is row `row` of `A` (`j = 0`), `B` (`j = 1`) or `AB_{j-2}`.
    ///
    /// Runs past [`Design::runs`] continue the pattern (rows past `base_samples`); they are
    /// not part of the design.
    #[must_use]
    pub const fn role(&self, run: usize) -> Role {
        match self.sampling {
            Sampling::Random | Sampling::LatinHypercube => Role::Base { row: run },
            Sampling::Sobol => {
                let (row, matrix) = self.saltelli(run);
                Role::Saltelli { row, matrix }
            }
        }
    }

    /// Run `run`'s row and matrix in Saltelli's layout.
    const fn saltelli(&self, run: usize) -> (usize, Matrix) {
        let row = run / (self.dims + 2);
        let matrix = match run % (self.dims + 2) {
            0 => Matrix::A,
            1 => Matrix::B,
            j => Matrix::Ab(j - 2),
        };
        (row, matrix)
    }

    /// Run `run`'s point of the unit cube, written to `out`: each coordinate strictly
    /// inside `(0, 1)`, a function of the design and `run` alone. O(`dims`) time, no
    /// allocation.
    ///
    /// `out` should hold [`Design::dims`] values: a shorter slice receives the point's first
    /// `out.len()` coordinates (each coordinate is computed on its own), a longer one keeps
    /// its extra values. Runs past [`Design::runs`] give valid points that are not part of
    /// the design: a Latin hypercube's repeat its strata (run `i` takes the strata of run
    /// `i mod base_samples`, with jitter of its own).
    pub fn unit_point(&self, run: usize, out: &mut [f64]) {
        let n = out.len().min(self.dims);
        let out = &mut out[..n];
        match self.sampling {
            Sampling::Random => random::point(self.seed, run as u64, out),
            Sampling::LatinHypercube => {
                // `base_samples <= 2^31`, so both fit a `u32`.
                let stratum_run = (run % self.base_samples) as u32;
                latin_hypercube::point(self.seed, self.base_samples as u32, stratum_run, run as u64, out);
            }
            Sampling::Sobol => {
                let table = sobol::directions();
                let (row, matrix) = self.saltelli(run);
                // Rows past 2^32 (runs far past the design) wrap around the sequence.
                let index = row as u32;
                for (c, x) in out.iter_mut().enumerate() {
                    let from_b = match matrix {
                        Matrix::A => false,
                        Matrix::B => true,
                        Matrix::Ab(k) => c == k,
                    };
                    let dim = if from_b { self.dims + c } else { c };
                    *x = sobol::coordinate(table, self.seed, index, dim);
                }
            }
        }
    }

    /// Run `run`'s point, allocated: [`Design::unit_point`] into a new vector of
    /// [`Design::dims`] values.
    #[must_use]
    pub fn unit_point_vec(&self, run: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.dims];
        self.unit_point(run, &mut out);
        out
    }
}
