//! The statistics of a study's results: a proportion's confidence interval, sample
//! quantiles, and rank correlation.

use serde::{Deserialize, Serialize};

use crate::normal::normal_quantile;

/// A closed interval `[low, high]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// The lower end.
    pub low: f64,
    /// The upper end.
    pub high: f64,
}

impl Interval {
    /// Whether `x` lies in `[low, high]`.
    #[must_use]
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }
}

/// The two-sided standard normal quantile of `confidence`, `z = Phi^-1((1 + c) / 2)`, for
/// `confidence` in `(0, 1)`: 1.959963984540054 for 0.95.
#[must_use]
pub fn two_sided_z(confidence: f64) -> Option<f64> {
    (confidence > 0.0 && confidence < 1.0).then(|| normal_quantile(0.5 + 0.5 * confidence))
}

/// Wilson's score interval for a proportion (Wilson, "Probable inference, the law of
/// succession, and statistical inference", JASA 22:209, 1927): the `p` for which the
/// observed `p_hat = successes / trials` lies within `z` standard errors `sqrt(p (1 - p) /
/// n)`, solved for `p`:
///
/// `(p_hat + z^2/(2n) -+ z sqrt(p_hat (1 - p_hat)/n + z^2/(4n^2))) / (1 + z^2/n)`,
///
/// with `z` the two-sided normal quantile of `confidence`. Unlike the Wald interval it stays
/// within `[0, 1]` and is not empty at 0 or `n` successes, where it reaches exactly 0 or 1
/// (Newcombe's method 3, Stat. Med. 17:857, 1998, which compares seven such intervals).
///
/// `None` for no trials, more successes than trials, or a `confidence` outside `(0, 1)`.
#[must_use]
pub fn wilson(successes: usize, trials: usize, confidence: f64) -> Option<Interval> {
    if trials == 0 || successes > trials {
        return None;
    }
    let z = two_sided_z(confidence)?;
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // At p_hat = 0 (or 1) the lower (upper) end is 0 (1) exactly: centre = half there.
    let low = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if successes == trials { 1.0 } else { (centre + half).min(1.0) };
    Some(Interval { low, high })
}

/// The sample quantile of `sorted` at probability `p` in `[0, 1]`: Hyndman and Fan's type
/// 7 ("Sample quantiles in statistical packages", Am. Stat. 50:361, 1996), the default of R
/// and numpy, `x[j] + g (x[j+1] - x[j])` with `h = (n - 1) p`, `j = floor(h)`, `g = h - j`
/// (0-based), so the minimum at `p = 0` and the maximum at `p = 1`.
///
/// `sorted` must be in ascending order without NaN (see [`quantiles`] for raw data); the
/// result is then monotone in `p` and between the two order statistics it interpolates.
/// `None` for no values or a `p` outside `[0, 1]`.
#[must_use]
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=1.0).contains(&p) {
        return None;
    }
    let h = (sorted.len() - 1) as f64 * p;
    let j = (h.floor() as usize).min(sorted.len() - 1);
    let g = h - j as f64;
    if g <= 0.0 || j + 1 == sorted.len() {
        return Some(sorted[j]);
    }
    Some(interpolate(sorted[j], sorted[j + 1], g))
}

/// `a + g (b - a)` for `0 < g < 1`, kept within `[a, b]` (rounding could step past `b` by
/// an ulp) and defined where `b - a` overflows or an end is infinite.
fn interpolate(a: f64, b: f64, g: f64) -> f64 {
    let d = b - a;
    let x = if d.is_finite() {
        a + g * d
    } else if a.is_finite() && b.is_finite() {
        // b - a overflowed: the weighted sum of two finite values does not.
        (1.0 - g) * a + g * b
    } else if a.is_infinite() {
        a
    } else {
        b
    };
    x.max(a).min(b)
}

/// The type-7 [`quantile`]s of `values` at each of `ps`: sorts a copy, NaN left out.
/// An entry is `None` where its `p` is outside `[0, 1]` or no value is left.
#[must_use]
pub fn quantiles(values: &[f64], ps: &[f64]) -> Vec<Option<f64>> {
    let mut sorted: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
    sorted.sort_by(f64::total_cmp);
    ps.iter().map(|&p| quantile(&sorted, p)).collect()
}

/// Spearman's rank correlation (Spearman, Am. J. Psychol. 15:72, 1904): Pearson's
/// correlation of the ranks, ties given the average of the ranks they span, so that it is
/// exact with ties (the `1 - 6 sum d^2 / (n (n^2 - 1))` shortcut is not).
///
/// Pairs where either value is NaN are left out. `None` if `x` and `y` differ in length,
/// fewer than 3 pairs are left, or either variable is constant over them. The result is in
/// `[-1, 1]` and unchanged by any strictly increasing transform of either variable.
#[must_use]
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() {
        return None;
    }
    let (xs, ys): (Vec<f64>, Vec<f64>) = x.iter().zip(y).filter(|(a, b)| !a.is_nan() && !b.is_nan()).unzip();
    if xs.len() < 3 {
        return None;
    }
    pearson(&ranks(&xs), &ranks(&ys))
}

/// The ranks of `values` (NaN-free), 1 to n, ties averaged.
fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        // The run of equal values (total_cmp tells -0 from 0; the ranks should not).
        let mut end = start + 1;
        while end < order.len() && values[order[end]] <= values[order[start]] {
            end += 1;
        }
        // Ranks start + 1 ..= end, averaged.
        let average = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = average;
        }
        start = end;
    }
    ranks
}

/// Pearson's correlation, `None` if either variable is constant.
fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let mean_x = x.iter().sum::<f64>() / n;
    let mean_y = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (&a, &b) in x.iter().zip(y) {
        let (dx, dy) = (a - mean_x, b - mean_y);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return None;
    }
    Some((sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}
