//! Variance-based sensitivity indices from Saltelli's matrices.
//!
//! For `Y = f(X_1, ..., X_d)` with independent inputs, the first-order index `S_i =
//! V(E[Y | X_i]) / V(Y)` is the share of the output's variance that `X_i` explains alone,
//! and the total index `S_Ti = E[V(Y | X_~i)] / V(Y)` its share with all its interactions
//! (Sobol', Math. Comput. Simul. 55:271, 2001). With `f(A)`, `f(B)` and `f(AB_i)` the
//! outputs of the runs of a [`Sampling::Sobol`](crate::Sampling::Sobol) design (`AB_i` is
//! `A` with column `i` from `B`), over its `n` rows:
//!
//! - first order, Saltelli et al. 2010 (Comput. Phys. Commun. 181:259, table 2, estimator
//!   (b)): `S_i = mean(f(B) (f(AB_i) - f(A))) / V`;
//! - total, Jansen 1999 (Comput. Phys. Commun. 117:35; Saltelli et al. 2010, table 2 (f)):
//!   `S_Ti = mean((f(A) - f(AB_i))^2) / (2 V)`;
//! - `V`: the variance of the `2n` outputs `f(A)` and `f(B)` together, `1/(2n)` normalised.
//!
//! These are the estimators of SALib's `sobol.analyze`. One departure: the outputs are
//! first centred on the mean of `f(A)` and `f(B)`. The total index does not change, and the
//! first-order estimator's expectation only by O(1/n), but its variance no longer grows with
//! the output's mean squared: an output of `1000 + small` is as well estimated as `small`.
//!
//! Confidence intervals are bootstrap percentile intervals (Efron and Tibshirani, "An
//! introduction to the bootstrap", 1993, ch. 13): the rows are resampled with replacement
//! (each row's `A`, `B` and `AB_i` outputs together), the indices recomputed, and the
//! `(1 - c)/2` and `(1 + c)/2` quantiles of the replicates taken. Resampling treats the rows
//! as independent; a scrambled Sobol design's rows are better balanced than that, so its
//! intervals err on the wide side.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng as _};
use serde::{Deserialize, Serialize};

use crate::bits::chacha_key;
use crate::stats::{Interval, quantile};

/// Keeps the bootstrap's stream apart from the designs' of the same seed.
const BOOTSTRAP: u64 = 0x626f_6f74_7374_7261; // "bootstra"

/// One input's sensitivity indices and their bootstrap confidence intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SobolIndex {
    /// The first-order index `S_i`: the output variance's share explained by the input alone.
    pub first: f64,
    /// The total index `S_Ti`: the share with all the input's interactions.
    pub total: f64,
    /// The bootstrap percentile interval of `first` (NaN, NaN without bootstrap replicates).
    pub first_interval: Interval,
    /// The bootstrap percentile interval of `total`.
    pub total_interval: Interval,
}

/// The first-order and total Sobol indices of each input, from the outputs of Saltelli's
/// matrices: `y_a[r]`, `y_b[r]` and `y_ab[i][r]` are row `r`'s outputs of `A`, `B` and
/// `AB_i`, for `d = y_ab.len()` inputs. The intervals come from `bootstrap` replicates at
/// `confidence`, the resampling drawn from `seed` (ChaCha8), so the same inputs give the
/// same intervals.
///
/// Rows with a non-finite output in any matrix (a failed run) are left out of everything.
/// `None` if the lengths disagree, there are no inputs, `confidence` is outside `(0, 1)`,
/// fewer than 2 rows are left, or the outputs of `A` and `B` have no variance.
///
/// Estimates are not clamped: with few rows a first-order index can come out a little
/// below 0 or a total index above 1.
#[must_use]
pub fn sobol_indices(
    y_a: &[f64],
    y_b: &[f64],
    y_ab: &[Vec<f64>],
    bootstrap: usize,
    confidence: f64,
    seed: u64,
) -> Option<Vec<SobolIndex>> {
    let n = y_a.len();
    if y_ab.is_empty() || y_b.len() != n || y_ab.iter().any(|y| y.len() != n) {
        return None;
    }
    if !(confidence > 0.0 && confidence < 1.0) {
        return None;
    }
    let outputs = Outputs { a: y_a, b: y_b, ab: y_ab };
    let rows: Vec<usize> =
        (0..n).filter(|&r| y_a[r].is_finite() && y_b[r].is_finite() && y_ab.iter().all(|y| y[r].is_finite())).collect();
    if rows.len() < 2 {
        return None;
    }
    let d = y_ab.len();
    let mut estimate = vec![(0.0, 0.0); d];
    outputs.estimate(&rows, &mut estimate)?;

    // Replicates, input by input: firsts[i][b], totals[i][b].
    let mut firsts = vec![Vec::with_capacity(bootstrap); d];
    let mut totals = vec![Vec::with_capacity(bootstrap); d];
    let mut rng = ChaCha8Rng::from_seed(chacha_key(seed, BOOTSTRAP));
    let mut resampled = vec![0; rows.len()];
    let mut replicate = vec![(0.0, 0.0); d];
    for _ in 0..bootstrap {
        for r in &mut resampled {
            *r = rows[below(&mut rng, rows.len())];
        }
        // A replicate without variance (every row drawn the same) has no indices.
        if outputs.estimate(&resampled, &mut replicate).is_none() {
            replicate.fill((f64::NAN, f64::NAN));
        }
        for (i, &(first, total)) in replicate.iter().enumerate() {
            firsts[i].push(first);
            totals[i].push(total);
        }
    }
    let interval = |replicates: &mut Vec<f64>| {
        replicates.retain(|v| !v.is_nan());
        replicates.sort_by(f64::total_cmp);
        let low = quantile(replicates, 0.5 - 0.5 * confidence).unwrap_or(f64::NAN);
        let high = quantile(replicates, 0.5 + 0.5 * confidence).unwrap_or(f64::NAN);
        Interval { low, high }
    };
    Some(
        estimate
            .iter()
            .enumerate()
            .map(|(i, &(first, total))| SobolIndex {
                first,
                total,
                first_interval: interval(&mut firsts[i]),
                total_interval: interval(&mut totals[i]),
            })
            .collect(),
    )
}

/// The outputs of the matrices' rows.
struct Outputs<'a> {
    a: &'a [f64],
    b: &'a [f64],
    ab: &'a [Vec<f64>],
}

impl Outputs<'_> {
    /// `(S_i, S_Ti)` of each input over `rows` (repetitions count), into `out`; `None` if
    /// the outputs of `A` and `B` have no variance there.
    fn estimate(&self, rows: &[usize], out: &mut [(f64, f64)]) -> Option<()> {
        let n = rows.len() as f64;
        let mean = rows.iter().map(|&r| self.a[r] + self.b[r]).sum::<f64>() / (2.0 * n);
        let variance =
            rows.iter().map(|&r| (self.a[r] - mean).powi(2) + (self.b[r] - mean).powi(2)).sum::<f64>() / (2.0 * n);
        if !(variance > 0.0 && variance.is_finite()) {
            return None;
        }
        for (ab, slot) in self.ab.iter().zip(out.iter_mut()) {
            let (mut first, mut total) = (0.0, 0.0);
            for &r in rows {
                let step = ab[r] - self.a[r];
                first += (self.b[r] - mean) * step;
                total += step * step;
            }
            *slot = (first / n / variance, total / n / (2.0 * variance));
        }
        Some(())
    }
}

/// A uniform index in `0..n` by Lemire's multiply-shift ("Fast random integer generation in
/// an interval", ACM TOMACS 29:3, 2019) without its rejection step: a bias below `n / 2^64`.
fn below(rng: &mut impl RngCore, n: usize) -> usize {
    ((u128::from(rng.next_u64()) * n as u128) >> 64) as usize
}
