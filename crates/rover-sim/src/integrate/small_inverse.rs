//! The explicit inverse of a small stage matrix, so that each stage solve is one
//! matrix-vector product.
//!
//! A triangular solve is a chain: every unknown waits for the one before it (a load, a
//! division, a broadcast, a multiply and a subtract), some 60 cycles per unknown for the
//! rover's 15 states, whatever the vector width. A product with the inverse has no such
//! chain: its columns are summed in independent lanes. The Rosenbrock methods solve
//! several times per factorisation, and Gauss-Jordan elimination on whole padded rows
//! forms the inverse in about the time of an LU factorisation by scalar rows, so it pays
//! for itself at once. Its rounding error is of order `cond(W) eps`, far below any
//! integration tolerance; `W = I - h gamma J` is close to the identity where the steps
//! are short and well conditioned where they are long (its eigenvalues
//! `1 - h gamma lambda` have positive real parts for the stable rover).

/// The largest system inverted here; the stage matrix of a larger one keeps its LU
/// factors (`super::lu`).
pub(crate) const SMALL: usize = 16;

/// `fn $name(args) -> ret`: `SmallInverse::$portable(args)` compiled with the target
/// feature `$feature` enabled (by `multiversion`, with a copy for the build's own target
/// that the callers, which check the feature first, never take).
macro_rules! compiled_with {
    ($feature:literal, $name:ident = $portable:ident($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        #[cfg(target_arch = "x86_64")]
        #[multiversion::multiversion(targets($feature))]
        fn $name($($arg: $ty),*) -> $ret {
            SmallInverse::$portable($($arg),*)
        }
    };
}

/// `W^-1` of a system of at most [`SMALL`] unknowns, by columns, padded with zeros.
#[derive(Debug, Clone)]
pub(crate) struct SmallInverse {
    n: usize,
    /// `columns[k][i]` is entry `(i, k)` of the inverse; zero for `i` or `k >= n`.
    columns: [[f64; SMALL]; SMALL],
}

impl Default for SmallInverse {
    fn default() -> Self {
        Self { n: 0, columns: [[0.0; SMALL]; SMALL] }
    }
}

impl SmallInverse {
    /// Inverts the row-major `n x n` matrix `a` (`n <= SMALL`) by Gauss-Jordan elimination
    /// with partial pivoting. Returns false, leaving the inverse unusable, if `a` is
    /// singular to working precision.
    pub(crate) fn invert(&mut self, a: &[f64], n: usize) -> bool {
        debug_assert!(n <= SMALL);
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Self::invert_avx512(self, a, n);
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Self::invert_avx2(self, a, n);
            }
        }
        self.invert_portable(a, n)
    }

    /// Solves `W x = b` in place (`b` of length `n`), with the widest vectors the CPU has.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Self::solve_avx512(self, b);
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Self::solve_avx2(self, b);
            }
        }
        self.solve_portable(b);
    }

    compiled_with!("x86_64+avx512f", invert_avx512 = invert_portable(this: &mut SmallInverse, a: &[f64], n: usize) -> bool);
    compiled_with!("x86_64+avx2", invert_avx2 = invert_portable(this: &mut SmallInverse, a: &[f64], n: usize) -> bool);
    compiled_with!("x86_64+avx512f", solve_avx512 = solve_portable(this: &SmallInverse, b: &mut [f64]) -> ());
    compiled_with!("x86_64+avx2", solve_avx2 = solve_portable(this: &SmallInverse, b: &mut [f64]) -> ());

    /// Gauss-Jordan in place on rows padded to `SMALL` lanes, a whole row per operation:
    /// at column `k`, the row with the largest entry there is swapped into row `k`, the
    /// pivot row is divided by its pivot and subtracted from every other row, and column
    /// `k` takes the corresponding entries of the inverse (the pivot's reciprocal, minus
    /// the multipliers over the pivot). The rows so reduced are the inverse of the
    /// row-swapped matrix, `(P A)^-1 = A^-1 P^-1`; undoing the swaps on the columns, last
    /// first, gives `A^-1`. The same IEEE operations in the same order on every path (no
    /// fused multiply-add), so every vector width gives the same bits.
    #[inline(always)]
    fn invert_portable(&mut self, a: &[f64], n: usize) -> bool {
        // A NaN or infinity would be skipped over by the unit-column test below.
        if !a[..n * n].iter().all(|v| v.is_finite()) {
            return false;
        }
        let mut rows = [[0.0; SMALL]; SMALL];
        for (row, values) in rows.iter_mut().zip(a[..n * n].chunks_exact(n)) {
            row[..n].copy_from_slice(values);
        }
        let mut swaps = [0; SMALL];
        for k in 0..n {
            swaps[k] = k;
            // A column that is still the unit vector e_k (a state nothing depends on, such
            // as a position or an energy integral) would pivot on 1 with zero multipliers:
            // the step would change nothing, so it is skipped.
            let unit = |i: usize| if i == k { 1.0_f64 } else { 0.0 };
            if rows.iter().take(n).enumerate().all(|(i, row)| row[k].to_bits() == unit(i).to_bits()) {
                continue;
            }
            let (mut best, mut best_abs) = (k, rows[k][k].abs());
            for (i, row) in rows.iter().enumerate().take(n).skip(k + 1) {
                if row[k].abs() > best_abs {
                    (best, best_abs) = (i, row[k].abs());
                }
            }
            if best_abs == 0.0 || !best_abs.is_finite() {
                return false;
            }
            swaps[k] = best;
            rows.swap(k, best);
            let reciprocal = 1.0 / rows[k][k];
            // Entry `k` of every row is replaced rather than stored to: a scalar store
            // into a row that is then read as vectors stalls the load. `keep` is 0 in
            // lane `k`, 1 elsewhere (multiplying by 1 or adding 0 is exact).
            let keep: [f64; SMALL] = std::array::from_fn(|j| if j == k { 0.0 } else { 1.0 });
            let mut pivot_row = [0.0; SMALL];
            for ((p, &x), &keep) in pivot_row.iter_mut().zip(&rows[k]).zip(&keep) {
                *p = (x * keep + (1.0 - keep)) * reciprocal;
            }
            for (i, row) in rows.iter_mut().enumerate().take(n) {
                if i == k {
                    *row = pivot_row;
                } else {
                    let multiplier = row[k];
                    for ((x, &p), &keep) in row.iter_mut().zip(&pivot_row).zip(&keep) {
                        *x = *x * keep - multiplier * p;
                    }
                }
            }
        }
        // Column `c` of the inverse is column `source[c]` of the reduced rows.
        let mut source: [usize; SMALL] = std::array::from_fn(|c| c);
        for k in (0..n).rev() {
            source.swap(k, swaps[k]);
        }
        // Rows and columns beyond `n` stayed zero, so the padding of the columns is zero.
        for (column, &from) in self.columns.iter_mut().zip(&source) {
            for (c, row) in column.iter_mut().zip(&rows) {
                *c = row[from];
            }
        }
        self.n = n;
        true
    }

    /// `x = W^-1 b` as a sum of the inverse's columns in two interleaved accumulators,
    /// so that consecutive additions do not wait on each other.
    #[inline(always)]
    fn solve_portable(&self, b: &mut [f64]) {
        let n = self.n;
        let b = &mut b[..n];
        let (mut even, mut odd) = ([0.0; SMALL], [0.0; SMALL]);
        let mut pairs = self.columns[..n].chunks_exact(2);
        for (pair, values) in pairs.by_ref().zip(b.chunks_exact(2)) {
            let (c0, c1, b0, b1) = (&pair[0], &pair[1], values[0], values[1]);
            for i in 0..SMALL {
                even[i] += c0[i] * b0;
                odd[i] += c1[i] * b1;
            }
        }
        if let [last] = pairs.remainder() {
            let bn = b[n - 1];
            for (e, &c) in even.iter_mut().zip(last) {
                *e += c * bn;
            }
        }
        for (bi, (&e, &o)) in b.iter_mut().zip(even.iter().zip(&odd)) {
            *bi = e + o;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::lu;
    use super::*;

    /// A test matrix of size `n` whose diagonal is `diagonal` and whose other entries
    /// spread over orders of magnitude.
    fn matrix(n: usize, diagonal: f64, seed: usize) -> Vec<f64> {
        (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == j {
                    diagonal
                } else {
                    ((k * seed % 211) as f64 - 105.0) / 50.0 * 10f64.powi((k % 3) as i32 - 1)
                }
            })
            .collect()
    }

    fn inverse_of(a: &[f64], n: usize) -> SmallInverse {
        let mut inverse = SmallInverse::default();
        assert!(inverse.invert(a, n));
        inverse
    }

    /// The solve of `w x = b` by the inverse is the LU solve's to within `tolerance` of
    /// the largest unknown.
    fn assert_solves_as_lu(w: &[f64], n: usize, b: &[f64], tolerance: f64) {
        let (mut factors, mut pivots) = (w.to_vec(), vec![0; n]);
        assert!(lu::factor(&mut factors, n, &mut pivots));
        let mut by_lu = b.to_vec();
        lu::solve(&factors, n, &pivots, &mut by_lu);
        let mut by_inverse = b.to_vec();
        inverse_of(w, n).solve(&mut by_inverse);
        let size = by_lu.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, d) in by_inverse.iter().zip(&by_lu) {
            assert!((i - d).abs() <= tolerance * size, "{i} vs {d}");
        }
    }

    #[test]
    fn solves_systems_of_every_size_that_need_pivoting() {
        // Zeros on the diagonal force a row swap on every column.
        for n in 1..=SMALL {
            let a = matrix(n, if n == 1 { 2.0 } else { 0.0 }, 7919);
            let x_true: Vec<f64> = (0..n).map(|i| (i as f64 - 7.0) / 3.0).collect();
            let mut x: Vec<f64> = (0..n).map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum()).collect();
            inverse_of(&a, n).solve(&mut x);
            for (x, t) in x.iter().zip(&x_true) {
                assert!((x - t).abs() < 1e-10, "n {n}: {x} vs {t}");
            }
        }
    }

    #[test]
    fn undoes_the_row_swaps_on_the_columns() {
        // A permutation matrix is its own test: its inverse is its transpose, exactly.
        let n = 5;
        let image = [3, 0, 4, 1, 2];
        let mut a = vec![0.0; n * n];
        for (i, &j) in image.iter().enumerate() {
            a[i * n + j] = 1.0;
        }
        let inverse = inverse_of(&a, n);
        for (i, &j) in image.iter().enumerate() {
            for k in 0..n {
                let expected: f64 = if k == j { 1.0 } else { 0.0 };
                assert_eq!(inverse.columns[i][k].to_bits(), expected.to_bits(), "entry ({k}, {i})");
            }
        }
    }

    #[test]
    fn solves_a_stiff_stage_matrix_as_the_lu_solve_does() {
        // W = I - h gamma J with stiff modes to -3.5e4 1/s at h gamma = 3e-3, as the rover's.
        let n = 15;
        let j = matrix(n, -3.5e4, 31);
        let scale = 3e-3;
        let w: Vec<f64> =
            j.iter().enumerate().map(|(k, &v)| if k % (n + 1) == 0 { 1.0 } else { 0.0 } - scale * v).collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos() * 10f64.powi(i as i32 % 4 - 2)).collect();
        assert_solves_as_lu(&w, n, &b, 1e-13);
    }

    #[test]
    fn skips_unit_columns_exactly() {
        // The rover's x, y and energy columns of W are unit vectors; their elimination
        // steps are skipped. The solve must still match the LU solve.
        let n = 15;
        let mut w = matrix(n, 3.0, 53);
        for k in [0, 1, 6] {
            for i in 0..n {
                w[i * n + k] = if i == k { 1.0 } else { 0.0 };
            }
        }
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i as f64 * 1.3).sin()).collect();
        assert_solves_as_lu(&w, n, &b, 1e-12);
    }

    #[test]
    fn reports_singular_matrices() {
        let mut inverse = SmallInverse::default();
        assert!(!inverse.invert(&[1.0, 2.0, 2.0, 4.0], 2));
        assert!(!inverse.invert(&[1.0, f64::NAN, 0.0, 1.0], 2));
        assert!(!inverse.invert(&[0.0; 9], 3));
    }

    #[test]
    fn a_reused_inverse_keeps_nothing_of_the_last_matrix() {
        let mut reused = SmallInverse::default();
        for (n, seed) in [(15, 31), (15, 7), (6, 13), (15, 31), (16, 3), (1, 5)] {
            let a = matrix(n, 0.25, seed);
            assert!(reused.invert(&a, n));
            let fresh = inverse_of(&a, n);
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
            let (mut x_reused, mut x_fresh) = (b.clone(), b);
            reused.solve(&mut x_reused);
            fresh.solve(&mut x_fresh);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&x_reused), bits(&x_fresh), "n {n}, seed {seed}");
        }
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn every_vector_width_gives_the_same_bits() {
        let n = 15;
        let a = matrix(n, 2.0, 17);
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let columns =
            |inverse: &SmallInverse| inverse.columns.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut portable = SmallInverse::default();
        assert!(portable.invert_portable(&a, n));
        let mut x_portable = b.clone();
        portable.solve_portable(&mut x_portable);
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut avx2 = SmallInverse::default();
            assert!(SmallInverse::invert_avx2(&mut avx2, &a, n));
            assert_eq!(columns(&avx2), columns(&portable));
            let mut x = b.clone();
            SmallInverse::solve_avx2(&avx2, &mut x);
            assert_eq!(bits(&x), bits(&x_portable));
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            let mut avx512 = SmallInverse::default();
            assert!(SmallInverse::invert_avx512(&mut avx512, &a, n));
            assert_eq!(columns(&avx512), columns(&portable));
            let mut x = b.clone();
            SmallInverse::solve_avx512(&avx512, &mut x);
            assert_eq!(bits(&x), bits(&x_portable));
        }
    }
}
