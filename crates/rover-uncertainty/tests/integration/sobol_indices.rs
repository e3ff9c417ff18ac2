//! Sobol indices on functions whose indices are known in closed form, estimated from a
//! Sobol design exactly as a study would run them.

use rover_uncertainty::{Design, Distribution, Matrix, Role, Sampling, SobolIndex, sobol_indices};
use std::f64::consts::PI;

/// The outputs of `f` over a Sobol design's runs, sorted into `A`, `B` and `AB_k`.
fn saltelli_outputs(
    n: usize,
    inputs: &[Distribution],
    seed: u64,
    f: impl Fn(&[f64]) -> f64,
) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let d = inputs.len();
    let design = Design::new(Sampling::Sobol, seed, n, d).unwrap();
    let (mut y_a, mut y_b, mut y_ab) = (vec![0.0; n], vec![0.0; n], vec![vec![0.0; n]; d]);
    let (mut u, mut x) = (vec![0.0; d], vec![0.0; d]);
    for run in 0..design.runs() {
        design.unit_point(run, &mut u);
        for ((x, u), input) in x.iter_mut().zip(&u).zip(inputs) {
            *x = input.quantile(*u);
        }
        let y = f(&x);
        match design.role(run) {
            Role::Saltelli { row, matrix: Matrix::A } => y_a[row] = y,
            Role::Saltelli { row, matrix: Matrix::B } => y_b[row] = y,
            Role::Saltelli { row, matrix: Matrix::Ab(k) } => y_ab[k][row] = y,
            Role::Base { .. } => unreachable!(),
        }
    }
    (y_a, y_b, y_ab)
}

fn ishigami(x: &[f64]) -> f64 {
    let (a, b) = (7.0, 0.1);
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

/// The Ishigami function (Ishigami and Homma 1990) `sin x1 + a sin^2 x2 + b x3^4 sin x1`,
/// inputs uniform on `[-pi, pi]`, a = 7, b = 0.1. Its variance terms (Sobol' and Levitan
/// 1999; Saltelli et al., "Global sensitivity analysis: the primer", 2008, ch. 4):
/// `V1 = (1 + b pi^4/5)^2 / 2`, `V2 = a^2/8`, `V3 = 0`, `V13 = b^2 pi^8 (1/18 - 1/50)`,
/// `V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2`. So S1 = 4.3459/13.8446 = 0.3139,
/// S2 = 6.125/13.8446 = 0.4424, S3 = 0, ST1 = (V1 + V13)/V = 0.5576, ST2 = S2,
/// ST3 = V13/V = 0.2437.
fn ishigami_indices() -> ([f64; 3], [f64; 3]) {
    let (a, b) = (7.0_f64, 0.1_f64);
    let v1 = 0.5 * (1.0 + b * PI.powi(4) / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * PI.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
    let v = a * a / 8.0 + b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 18.0 + 0.5;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

#[test]
fn the_analytic_ishigami_indices_are_the_literature_values() {
    let (first, total) = ishigami_indices();
    for (got, published) in first.iter().chain(&total).zip([0.3139, 0.4424, 0.0, 0.5576, 0.4424, 0.2437]) {
        assert!((got - published).abs() < 5e-5, "{got} against {published}");
    }
}

/// 4096 rows (20480 runs): every index within 0.02 of its analytic value, and every
/// analytic value inside its 95 % bootstrap interval. The bootstrap treats the rows as
/// independent, while the scrambled Sobol rows are better balanced than independent ones,
/// so its intervals are, if anything, too wide: a miss would mean a biased estimator.
#[test]
fn ishigami_indices_are_recovered() {
    let inputs = vec![Distribution::Uniform { low: -PI, high: PI }; 3];
    let (y_a, y_b, y_ab) = saltelli_outputs(4096, &inputs, 2026, ishigami);
    let indices = sobol_indices(&y_a, &y_b, &y_ab, 500, 0.95, 7).unwrap();
    let (first, total) = ishigami_indices();
    for (i, index) in indices.iter().enumerate() {
        assert!((index.first - first[i]).abs() < 0.02, "S{}: {index:?} against {}", i + 1, first[i]);
        assert!((index.total - total[i]).abs() < 0.02, "ST{}: {index:?} against {}", i + 1, total[i]);
        assert!(index.first_interval.contains(first[i]), "S{}: {index:?} against {}", i + 1, first[i]);
        assert!(index.total_interval.contains(total[i]), "ST{}: {index:?} against {}", i + 1, total[i]);
        assert!(index.first_interval.high - index.first_interval.low < 0.1, "{index:?}");
    }
}

/// A linear function `y = sum a_i x_i` of independent inputs has no interactions: `S_i =
/// S_Ti = a_i^2 Var(x_i) / sum_j a_j^2 Var(x_j)`. Inputs U(0, 1) (variance 1/12) and
/// N(0, 1) truncated to [-2, 2] (variance 1 - 4 phi(2) / (2 Phi(2) - 1) = 0.773741).
#[test]
fn linear_indices_are_the_variance_shares() {
    let a = [1.0, 2.0, 0.5];
    let inputs = vec![
        Distribution::Uniform { low: 0.0, high: 1.0 },
        Distribution::Uniform { low: 0.0, high: 1.0 },
        Distribution::Normal { mean: 0.0, sd: 1.0, low: -2.0, high: 2.0 },
    ];
    let variances = [1.0 / 12.0, 1.0 / 12.0, 0.773_741];
    let shares: Vec<f64> = a.iter().zip(&variances).map(|(a, v)| a * a * v).collect();
    let sum: f64 = shares.iter().sum();
    let (y_a, y_b, y_ab) = saltelli_outputs(1024, &inputs, 3, |x| x.iter().zip(&a).map(|(x, a)| a * x).sum());
    let indices = sobol_indices(&y_a, &y_b, &y_ab, 200, 0.95, 1).unwrap();
    for (index, share) in indices.iter().zip(&shares) {
        let expected = share / sum;
        assert!((index.first - expected).abs() < 0.01, "{index:?} against {expected}");
        assert!((index.total - expected).abs() < 0.01, "{index:?} against {expected}");
    }
}

/// Centring makes the indices blind to the output's offset: an output of 1e6 + y gives
/// y's indices to within rounding.
#[test]
fn indices_do_not_depend_on_the_output_offset() {
    let inputs = vec![Distribution::Uniform { low: -PI, high: PI }; 3];
    let (y_a, y_b, y_ab) = saltelli_outputs(512, &inputs, 5, ishigami);
    let shift = |y: &[f64]| y.iter().map(|v| v + 1e6).collect::<Vec<_>>();
    let plain = sobol_indices(&y_a, &y_b, &y_ab, 50, 0.9, 1).unwrap();
    let shifted_ab: Vec<Vec<f64>> = y_ab.iter().map(|y| shift(y)).collect();
    let shifted = sobol_indices(&shift(&y_a), &shift(&y_b), &shifted_ab, 50, 0.9, 1).unwrap();
    for (p, s) in plain.iter().zip(&shifted) {
        assert!((p.first - s.first).abs() < 1e-6 && (p.total - s.total).abs() < 1e-6, "{p:?} against {s:?}");
    }
}

/// A failed run (a NaN output) removes its whole row: the same as leaving that row out.
#[test]
fn rows_with_failed_runs_are_left_out() {
    let inputs = vec![Distribution::Uniform { low: -PI, high: PI }; 3];
    let (y_a, y_b, mut y_ab) = saltelli_outputs(256, &inputs, 8, ishigami);
    let drop_row = |y: &[f64]| [&y[..17], &y[18..]].concat();
    let without: Vec<Vec<f64>> = y_ab.iter().map(|y| drop_row(y)).collect();
    let expected = sobol_indices(&drop_row(&y_a), &drop_row(&y_b), &without, 0, 0.9, 1).unwrap();
    y_ab[1][17] = f64::NAN;
    let got = sobol_indices(&y_a, &y_b, &y_ab, 0, 0.9, 1).unwrap();
    for (g, e) in got.iter().zip(&expected) {
        assert_eq!((g.first, g.total), (e.first, e.total));
        // No replicates, no intervals.
        assert!(g.first_interval.low.is_nan() && g.total_interval.high.is_nan());
    }
}

#[test]
fn bootstrap_intervals_are_reproducible_from_the_seed() {
    let inputs = vec![Distribution::Uniform { low: -PI, high: PI }; 3];
    let (y_a, y_b, y_ab) = saltelli_outputs(256, &inputs, 8, ishigami);
    let run = |seed| sobol_indices(&y_a, &y_b, &y_ab, 100, 0.9, seed).unwrap();
    let bits = |v: Vec<SobolIndex>| {
        v.iter()
            .flat_map(|i| [i.first_interval.low, i.first_interval.high, i.total_interval.low, i.total_interval.high])
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(run(4)), bits(run(4)));
    assert_ne!(bits(run(4)), bits(run(5)));
    for index in run(4) {
        assert!(index.first_interval.low <= index.first_interval.high);
        assert!(index.total_interval.low <= index.total_interval.high);
    }
}

#[test]
fn degenerate_inputs_give_none() {
    let y = vec![1.0, 2.0, 3.0];
    let ab = vec![vec![1.0, 2.0, 3.0]];
    assert!(sobol_indices(&y, &y, &ab, 10, 0.9, 0).is_some());
    assert!(sobol_indices(&y, &[1.0, 2.0], &ab, 10, 0.9, 0).is_none()); // lengths
    assert!(sobol_indices(&y, &y, &[vec![1.0]], 10, 0.9, 0).is_none());
    assert!(sobol_indices(&y, &y, &[], 10, 0.9, 0).is_none()); // no inputs
    assert!(sobol_indices(&y, &y, &ab, 10, 1.0, 0).is_none()); // confidence
    let constant = vec![2.0; 3];
    assert!(sobol_indices(&constant, &constant, std::slice::from_ref(&constant), 10, 0.9, 0).is_none()); // variance
    assert!(sobol_indices(&[1.0], &[2.0], &[vec![1.0]], 10, 0.9, 0).is_none()); // one row
    assert!(sobol_indices(&[f64::NAN, 1.0, 2.0], &[1.0, f64::INFINITY, 3.0], &ab, 10, 0.9, 0).is_none());
}
