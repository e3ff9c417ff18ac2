//! Each sampling's points are uniform on the unit cube, and the stratified ones are
//! stratified: a Latin hypercube puts exactly one run in each of the `n` strata of each
//! input, and a scrambled Sobol sequence's first `2^m` points form a `(t, m, s)`-net.

use rover_uncertainty::{Design, Sampling};

/// Coordinate `k` of runs `0..n` of a design's base matrix (for Sobol, `A` and `B`
/// columns: generator dimensions `0..2d`).
fn columns(design: &Design) -> Vec<Vec<f64>> {
    let d = design.dims();
    let mut columns = vec![Vec::new(); 2 * d];
    let mut x = vec![0.0; d];
    for row in 0..design.base_samples() {
        match design.sampling() {
            Sampling::Sobol => {
                design.unit_point(row * (d + 2), &mut x);
                (0..d).for_each(|k| columns[k].push(x[k]));
                design.unit_point(row * (d + 2) + 1, &mut x);
                (0..d).for_each(|k| columns[d + k].push(x[k]));
            }
            _ => {
                design.unit_point(row, &mut x);
                (0..d).for_each(|k| columns[k].push(x[k]));
            }
        }
    }
    columns.retain(|c| !c.is_empty());
    columns
}

/// The Kolmogorov-Smirnov distance of a sample from U(0, 1).
fn ks_distance(sample: &[f64]) -> f64 {
    let mut sorted = sample.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    sorted.iter().enumerate().fold(0.0_f64, |d, (i, &x)| d.max(x - i as f64 / n).max((i + 1) as f64 / n - x))
}

#[test]
fn every_coordinate_is_strictly_inside_the_unit_interval() {
    for sampling in [Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol] {
        for n in [1, 2, 3, 1000] {
            let design = Design::new(sampling, 11, n, 3).unwrap();
            let mut x = [0.0; 3];
            for run in 0..design.runs() {
                design.unit_point(run, &mut x);
                assert!(x.iter().all(|&c| c > 0.0 && c < 1.0), "{sampling:?}, n {n}, run {run}: {x:?}");
            }
        }
    }
}

/// Independent uniform points: the mean of 4096 is within 0.02 of 1/2 (4.4 of its standard
/// errors, `sqrt(1/12 / 4096) = 0.0045`), and the Kolmogorov-Smirnov distance is below
/// `1.95 / sqrt(n)`, the asymptotic critical value at the 0.1 % level. With a fixed seed the
/// test is deterministic; the thresholds say how unlikely a failure would be for a correct
/// generator under another seed.
#[test]
fn random_points_are_uniform() {
    let n = 4096;
    let design = Design::new(Sampling::Random, 2026, n, 4).unwrap();
    for column in columns(&design) {
        let mean = column.iter().sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
        let d = ks_distance(&column);
        assert!(d < 1.95 / (n as f64).sqrt(), "KS distance {d}");
    }
}

/// Pairs of coordinates of random points fill a 10 x 10 grid evenly: Pearson's chi-square
/// over its 100 cells (99 degrees of freedom) is below 148.2, the 0.1 % critical value. A
/// generator whose coordinates were correlated (one stream's words shared between inputs,
/// neighbouring runs' streams related) would fail this.
#[test]
fn random_points_fill_the_square_evenly() {
    let n = 10_000;
    let design = Design::new(Sampling::Random, 7, n, 2).unwrap();
    let mut cells = [0u32; 100];
    let mut x = [0.0; 2];
    for run in 0..n {
        design.unit_point(run, &mut x);
        cells[(x[0] * 10.0) as usize * 10 + (x[1] * 10.0) as usize] += 1;
    }
    let expected = n as f64 / 100.0;
    let chi2: f64 = cells.iter().map(|&c| (f64::from(c) - expected).powi(2) / expected).sum();
    assert!(chi2 < 148.2, "chi-square {chi2}");
    // Neighbouring runs are independent too: run i's first coordinate against run i+1's.
    let mut cells = [0u32; 100];
    let mut previous = design.unit_point_vec(0)[0];
    for run in 1..=n {
        let next = design.unit_point_vec(run)[0];
        cells[(previous * 10.0) as usize * 10 + (next * 10.0) as usize] += 1;
        previous = next;
    }
    let chi2: f64 = cells.iter().map(|&c| (f64::from(c) - expected).powi(2) / expected).sum();
    assert!(chi2 < 148.2, "chi-square of neighbours {chi2}");
}

/// The Latin hypercube's defining property, for sizes from 1 to 1000 (7 and 100 not
/// powers of two, where the permutation walks cycles): each stratum `[j/n, (j+1)/n)` of
/// each input holds exactly one run.
#[test]
fn latin_hypercube_hits_every_stratum_once() {
    for n in [1, 2, 7, 100, 1000, 1024, 1025] {
        for seed in [0, 1, u64::MAX] {
            let design = Design::new(Sampling::LatinHypercube, seed, n, 5).unwrap();
            for (k, column) in columns(&design).iter().enumerate() {
                let mut hits = vec![0u32; n];
                for &x in column {
                    hits[(x * n as f64) as usize] += 1;
                }
                assert!(hits.iter().all(|&h| h == 1), "n {n}, seed {seed}, input {k}: {hits:?}");
            }
        }
    }
}

/// A stratified sample is far more even than an independent one: the KS distance of a
/// Latin hypercube's or a 2^m Sobol net's projection is at most `1/n` (each stratum of
/// width `1/n` holds one point), against about `0.87 / sqrt(n)` for random points; its
/// mean is within `1/(2n)`-ish of 1/2.
#[test]
fn stratified_samples_are_uniform_to_within_one_stratum() {
    let n = 4096;
    for sampling in [Sampling::LatinHypercube, Sampling::Sobol] {
        let design = Design::new(sampling, 31, n, 3).unwrap();
        for column in columns(&design) {
            let d = ks_distance(&column);
            assert!(d <= 1.0 / n as f64 + 1e-12, "{sampling:?}: KS distance {d}");
            let mean = column.iter().sum::<f64>() / n as f64;
            assert!((mean - 0.5).abs() < 1e-3, "{sampling:?}: mean {mean}");
        }
    }
}

/// The first two Sobol dimensions' first `2^m` points form a `(0, m, 2)`-net, and Owen's
/// scramble keeps it one: every elementary box `[i/2^a, (i+1)/2^a) x [j/2^(m-a),
/// (j+1)/2^(m-a))` holds exactly one point, for each `a` from 0 to `m`. Every single
/// dimension's points are a `(0, m, 1)`-net: one in each `[i/2^m, (i+1)/2^m)`. This checks
/// the direction numbers, the index arithmetic and the scramble together.
#[test]
fn scrambled_sobol_points_form_a_net() {
    let m = 10;
    let n = 1usize << m;
    for seed in [0, 12345] {
        let design = Design::new(Sampling::Sobol, seed, n, 3).unwrap();
        let columns = columns(&design);
        for a in 0..=m {
            let mut boxes = vec![0u32; n];
            for (&x, &y) in columns[0].iter().zip(&columns[1]) {
                let i = (x * (1usize << a) as f64) as usize;
                let j = (y * (1usize << (m - a)) as f64) as usize;
                boxes[(i << (m - a)) | j] += 1;
            }
            assert!(boxes.iter().all(|&b| b == 1), "seed {seed}, boxes 2^-{a} x 2^-{}", m - a);
        }
        for (k, column) in columns.iter().enumerate() {
            let mut hits = vec![0u32; n];
            for &x in column {
                hits[(x * n as f64) as usize] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "seed {seed}, generator dimension {k}");
        }
    }
}

/// Owen's scramble makes every point uniform on the cube over the seeds: run 0's point,
/// the origin before scrambling, under 2000 seeds has a Kolmogorov-Smirnov distance from
/// U(0, 1) below the 0.1 % critical value `1.95 / sqrt(2000)`, in each coordinate. (Two
/// scrambles of the same points are not independent point by point: the first digit's
/// flip alone makes the same run's coordinates under two seeds strongly correlated or
/// anticorrelated. Independence holds over the scrambles, which is what the estimators
/// need.)
#[test]
fn the_scramble_makes_each_point_uniform_over_seeds() {
    let seeds = 2000;
    let mut coordinates = vec![Vec::new(); 3];
    for seed in 0..seeds {
        let point = Design::new(Sampling::Sobol, seed, 16, 3).unwrap().unit_point_vec(0);
        point.iter().zip(&mut coordinates).for_each(|(&x, c)| c.push(x));
    }
    for c in &coordinates {
        let d = ks_distance(c);
        assert!(d < 1.95 / (seeds as f64).sqrt(), "KS distance {d}");
    }
}
