//! The explicit inverse of a small stage matrix, so that each stage solve is one
//! matrix-vector product.
//!
//! A triangular solve is a chain: every unknown waits for the one before it (a load, a
//! division, a broadcast, a multiply and a subtract), some 60 cycles per unknown for the
//! rover's 15 states, whatever the vector width. A product with the inverse has no such
//! chain: its columns are summed in independent lanes. The Rosenbrock methods solve
//! three to four times per factorisation, so forming the inverse (from the LU factors, by
//! row operations on whole rows) pays for itself at once. Its rounding error is of order
//! `cond(W) eps`, far below any integration tolerance; `W = I - h gamma J` is close to the
//! identity where the steps are short and well conditioned where they are long (its
//! eigenvalues `1 - h gamma lambda` have positive real parts for the stable rover).

use super::lu::SMALL;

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
    /// Forms the inverse from the row-major LU factors of [`super::lu::factor`] (`n <=
    /// SMALL`, `pivots[i]` the row swapped into row `i`).
    pub(crate) fn set(&mut self, factors: &[f64], n: usize, pivots: &[usize]) {
        debug_assert!(n <= SMALL);
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return self.set_avx512(factors, n, pivots);
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return self.set_avx2(factors, n, pivots);
            }
        }
        self.set_portable(factors, n, pivots);
    }

    /// Solves `W x = b` in place (`b` of length `n`), with the widest vectors the CPU has.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return self.solve_avx512(b);
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return self.solve_avx2(b);
            }
        }
        self.solve_portable(b);
    }

    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn set_avx512(&mut self, factors: &[f64], n: usize, pivots: &[usize]) {
        #[target_feature(enable = "avx512f")]
        fn kernel(inverse: &mut SmallInverse, factors: &[f64], n: usize, pivots: &[usize]) {
            inverse.set_portable(factors, n, pivots);
        }
        // SAFETY: the caller checked at run time that the CPU has AVX-512F, the only
        // feature the kernel is compiled for.
        unsafe { kernel(self, factors, n, pivots) }
    }

    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn set_avx2(&mut self, factors: &[f64], n: usize, pivots: &[usize]) {
        #[target_feature(enable = "avx2")]
        fn kernel(inverse: &mut SmallInverse, factors: &[f64], n: usize, pivots: &[usize]) {
            inverse.set_portable(factors, n, pivots);
        }
        // SAFETY: the caller checked at run time that the CPU has AVX2, the only feature
        // the kernel is compiled for.
        unsafe { kernel(self, factors, n, pivots) }
    }

    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn solve_avx512(&self, b: &mut [f64]) {
        #[target_feature(enable = "avx512f")]
        fn kernel(inverse: &SmallInverse, b: &mut [f64]) {
            inverse.solve_portable(b);
        }
        // SAFETY: the caller checked at run time that the CPU has AVX-512F, the only
        // feature the kernel is compiled for.
        unsafe { kernel(self, b) }
    }

    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn solve_avx2(&self, b: &mut [f64]) {
        #[target_feature(enable = "avx2")]
        fn kernel(inverse: &SmallInverse, b: &mut [f64]) {
            inverse.solve_portable(b);
        }
        // SAFETY: the caller checked at run time that the CPU has AVX2, the only feature
        // the kernel is compiled for.
        unsafe { kernel(self, b) }
    }

    /// `W^-1 = U^-1 L^-1 P` for `P W = L U`: the rows of `P` (the identity with the
    /// pivots' swaps) reduced by the forward pass of `L` (unit lower) and then the
    /// backward pass of `U`, a whole row of `SMALL` lanes per operation. The same IEEE operations in the same
    /// order on every path (no fused multiply-add), so every vector width gives the same
    /// bits.
    #[inline(always)]
    fn set_portable(&mut self, factors: &[f64], n: usize, pivots: &[usize]) {
        let a = &factors[..n * n];
        let mut order: [usize; SMALL] = std::array::from_fn(|i| i);
        for (i, &p) in pivots[..n].iter().enumerate() {
            order.swap(i, p);
        }
        let mut rows = [[0.0; SMALL]; SMALL];
        for (row, &k) in rows.iter_mut().zip(&order[..n]) {
            row[k] = 1.0;
        }
        for j in 0..n {
            let (done, rest) = rows.split_at_mut(j + 1);
            let pivot_row = &done[j];
            for (i, row) in (j + 1..n).zip(rest.iter_mut()) {
                let l = a[i * n + j];
                for (x, &p) in row.iter_mut().zip(pivot_row) {
                    *x -= l * p;
                }
            }
        }
        // The reciprocals first: independent of each other, their divisions overlap,
        // where inside the backward pass each would wait on the last.
        let mut reciprocal = [0.0; SMALL];
        for (r, j) in reciprocal.iter_mut().zip(0..n) {
            *r = 1.0 / a[j * n + j];
        }
        for j in (0..n).rev() {
            let d = reciprocal[j];
            for x in &mut rows[j] {
                *x *= d;
            }
            // A copy, so that the compiler sees that the row does not alias the others.
            let pivot_row = rows[j];
            for (i, row) in rows[..j].iter_mut().enumerate() {
                let u = a[i * n + j];
                for (x, &p) in row.iter_mut().zip(&pivot_row) {
                    *x -= u * p;
                }
            }
        }
        // Rows beyond `n` stayed zero, so every padded entry of the columns is zero.
        for (k, column) in self.columns.iter_mut().enumerate() {
            for (c, row) in column.iter_mut().zip(&rows) {
                *c = row[k];
            }
        }
        self.n = n;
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
        let (mut factors, mut pivots) = (a.to_vec(), vec![0; n]);
        assert!(lu::factor(&mut factors, n, &mut pivots));
        let mut inverse = SmallInverse::default();
        inverse.set(&factors, n, &pivots);
        inverse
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
    fn solves_a_stiff_stage_matrix_as_the_lu_solve_does() {
        // W = I - h gamma J with stiff modes to -3.5e4 1/s at h gamma = 3e-3, as the rover's.
        let n = 15;
        let j = matrix(n, -3.5e4, 31);
        let scale = 3e-3;
        let w: Vec<f64> =
            j.iter().enumerate().map(|(k, &v)| if k % (n + 1) == 0 { 1.0 } else { 0.0 } - scale * v).collect();
        let (mut factors, mut pivots) = (w.clone(), vec![0; n]);
        assert!(lu::factor(&mut factors, n, &mut pivots));
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos() * 10f64.powi(i as i32 % 4 - 2)).collect();
        let mut by_lu = b.clone();
        lu::solve(&factors, n, &pivots, &mut by_lu);
        let mut by_inverse = b;
        inverse_of(&w, n).solve(&mut by_inverse);
        let size = by_lu.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, d) in by_inverse.iter().zip(&by_lu) {
            assert!((i - d).abs() <= 1e-13 * size, "{i} vs {d}");
        }
    }

    #[test]
    fn a_reused_inverse_keeps_nothing_of_the_last_matrix() {
        let mut reused = SmallInverse::default();
        for (n, seed) in [(15, 31), (15, 7), (6, 13), (15, 31), (16, 3), (1, 5)] {
            let a = matrix(n, 0.25, seed);
            let (mut factors, mut pivots) = (a, vec![0; n]);
            assert!(lu::factor(&mut factors, n, &mut pivots));
            reused.set(&factors, n, &pivots);
            let mut fresh = SmallInverse::default();
            fresh.set(&factors, n, &pivots);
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
        let (mut factors, mut pivots) = (a, vec![0; n]);
        assert!(lu::factor(&mut factors, n, &mut pivots));
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let columns =
            |inverse: &SmallInverse| inverse.columns.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut portable = SmallInverse::default();
        portable.set_portable(&factors, n, &pivots);
        let mut x_portable = b.clone();
        portable.solve_portable(&mut x_portable);
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut avx2 = SmallInverse::default();
            avx2.set_avx2(&factors, n, &pivots);
            assert_eq!(columns(&avx2), columns(&portable));
            let mut x = b.clone();
            avx2.solve_avx2(&mut x);
            assert_eq!(bits(&x), bits(&x_portable));
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            let mut avx512 = SmallInverse::default();
            avx512.set_avx512(&factors, n, &pivots);
            assert_eq!(columns(&avx512), columns(&portable));
            let mut x = b.clone();
            avx512.solve_avx512(&mut x);
            assert_eq!(bits(&x), bits(&x_portable));
        }
    }
}
