//! In-place LU factorisation with partial pivoting for the small dense stage matrices
//! of the Rosenbrock method (row-major `n x n` in a caller's buffer: no allocation).

/// Factorises `a` in place; `pivots[i]` records the row swapped into row `i`.
/// Returns false if the matrix is singular to working precision.
///
/// Rows are handled as slices (no per-element bounds checks); the arithmetic and its
/// order are those of the textbook triple loop.
pub(crate) fn factor(a: &mut [f64], n: usize, pivots: &mut [usize]) -> bool {
    let a = &mut a[..n * n];
    for col in 0..n {
        let (mut best, mut best_abs) = (col, a[col * n + col].abs());
        for (row, values) in a.chunks_exact(n).enumerate().skip(col + 1) {
            let v = values[col].abs();
            if v > best_abs {
                best = row;
                best_abs = v;
            }
        }
        if best_abs == 0.0 || !best_abs.is_finite() {
            return false;
        }
        pivots[col] = best;
        if best != col {
            let (top, bottom) = a.split_at_mut(best * n);
            top[col * n..(col + 1) * n].swap_with_slice(&mut bottom[..n]);
        }
        let (upper, lower) = a.split_at_mut((col + 1) * n);
        let pivot_row = &upper[col * n + col..];
        let inv = 1.0 / pivot_row[0];
        for row in lower.chunks_exact_mut(n) {
            let row = &mut row[col..];
            let factor = row[0] * inv;
            row[0] = factor;
            if factor != 0.0 {
                for (x, &p) in row[1..].iter_mut().zip(&pivot_row[1..]) {
                    *x -= factor * p;
                }
            }
        }
    }
    true
}

/// Solves `A x = b` in place using the factors from [`factor`].
#[cfg(test)]
pub(crate) fn solve(a: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    let mut columns = vec![0.0; n * n];
    transpose(a, n, &mut columns);
    solve_by_columns(&columns, n, pivots, b);
}

/// Copies the row-major factors into column-major order for [`solve_by_columns`].
pub(crate) fn transpose(a: &[f64], n: usize, columns: &mut [f64]) {
    for (i, row) in a[..n * n].chunks_exact(n).enumerate() {
        for (j, &v) in row.iter().enumerate() {
            columns[j * n + i] = v;
        }
    }
}

/// Solves `A x = b` in place with the factors in column-major order (`columns[j * n + i]`
/// is entry `(i, j)`): each solved unknown is subtracted from the rest of `b` along a
/// contiguous column, a loop without a carried dependency that the compiler vectorises.
/// The forward pass does each row's subtractions in the same order as the row form.
pub(crate) fn solve_by_columns(columns: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    let b = &mut b[..n];
    for (i, &p) in pivots[..n].iter().enumerate() {
        b.swap(i, p);
    }
    for (j, column) in columns[..n * n].chunks_exact(n).enumerate() {
        let (done, rest) = b.split_at_mut(j + 1);
        let x = done[j];
        for (bi, &l) in rest.iter_mut().zip(&column[j + 1..]) {
            *bi -= l * x;
        }
    }
    for (j, column) in columns[..n * n].chunks_exact(n).enumerate().rev() {
        let (head, _) = b.split_at_mut(j + 1);
        let x = head[j] / column[j];
        head[j] = x;
        for (bi, &u) in head[..j].iter_mut().zip(&column[..j]) {
            *bi -= u * x;
        }
    }
}

/// The largest system [`SmallFactors`] takes.
pub(crate) const SMALL: usize = 16;

/// LU factors of a system of at most [`SMALL`] unknowns, padded to that size with the
/// identity and stored by columns with explicit zeros outside each triangle, so that a
/// solve is two fixed-length loops without bounds or branches, which the compiler
/// unrolls and vectorises with the right-hand side in registers. The forward pass does
/// each row's subtractions in the order of the textbook row form; the added products
/// are `0 * x`, which leave a finite sum unchanged.
#[derive(Debug, Clone)]
pub(crate) struct SmallFactors {
    n: usize,
    /// Row `i` of the permuted right-hand side is row `order[i]` of the given one: the
    /// pivots' swaps, applied in order, as one gather.
    order: [usize; SMALL],
    /// `lower[j][i]` is `L(i, j)` below the diagonal, else 0.
    lower: [[f64; SMALL]; SMALL],
    /// `upper[j][i]` is `U(i, j)` above the diagonal, else 0.
    upper: [[f64; SMALL]; SMALL],
    diagonal: [f64; SMALL],
}

impl Default for SmallFactors {
    fn default() -> Self {
        Self {
            n: 0,
            order: std::array::from_fn(|i| i),
            lower: [[0.0; SMALL]; SMALL],
            upper: [[0.0; SMALL]; SMALL],
            diagonal: [1.0; SMALL],
        }
    }
}

impl SmallFactors {
    /// Takes the factors from [`factor`] (`n <= SMALL`).
    pub(crate) fn set(&mut self, a: &[f64], n: usize, pivots: &[usize]) {
        debug_assert!(n <= SMALL);
        // The padding beyond `n` is the identity and the entries outside each triangle
        // are zero; both are written only when `n` changes, and every entry inside the
        // triangles is overwritten below.
        if n != self.n {
            *self = Self { n, ..Self::default() };
        }
        self.order = std::array::from_fn(|i| i);
        for (i, &p) in pivots[..n].iter().enumerate() {
            self.order.swap(i, p);
        }
        for (i, row) in a[..n * n].chunks_exact(n).enumerate() {
            for (column, &v) in self.lower.iter_mut().zip(&row[..i]) {
                column[i] = v;
            }
            self.diagonal[i] = row[i];
            for (column, &v) in self.upper.iter_mut().zip(row).skip(i + 1) {
                column[i] = v;
            }
        }
    }

    /// Solves `A x = b` in place (`b` of length `n`), with the widest vectors the CPU has.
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

    /// [`SmallFactors::solve_portable`] compiled for AVX-512 (eight lanes: a column is two
    /// vectors, where the default x86-64 target, SSE2, needs eight).
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn solve_avx512(&self, b: &mut [f64]) {
        #[target_feature(enable = "avx512f")]
        fn kernel(factors: &SmallFactors, b: &mut [f64]) {
            factors.solve_portable(b);
        }
        // SAFETY: the caller checked at run time that the CPU has AVX-512F, the only
        // feature the kernel is compiled for.
        unsafe { kernel(self, b) }
    }

    /// [`SmallFactors::solve_portable`] compiled for AVX2 (four lanes).
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn solve_avx2(&self, b: &mut [f64]) {
        #[target_feature(enable = "avx2")]
        fn kernel(factors: &SmallFactors, b: &mut [f64]) {
            factors.solve_portable(b);
        }
        // SAFETY: the caller checked at run time that the CPU has AVX2, the only feature
        // the kernel is compiled for.
        unsafe { kernel(self, b) }
    }

    /// The solve for the build's own target. The same IEEE operations in the same order
    /// on every path (no fused multiply-add: Rust never contracts `a * b - c` by itself),
    /// so every vector width gives the same bits.
    #[inline(always)]
    fn solve_portable(&self, b: &mut [f64]) {
        // Columns from `n` on are the padding: their unknowns stay 0 and subtract nothing.
        let n = self.n;
        let b = &mut b[..n];
        let mut x = [0.0; SMALL];
        for (xi, &row) in x.iter_mut().zip(&self.order[..n]) {
            *xi = b[row];
        }
        for (j, column) in self.lower[..n].iter().enumerate() {
            let xj = x[j];
            for (xi, &l) in x.iter_mut().zip(column) {
                *xi -= l * xj;
            }
        }
        for j in (0..n).rev() {
            let xj = x[j] / self.diagonal[j];
            x[j] = xj;
            for (xi, &u) in x.iter_mut().zip(&self.upper[j]) {
                *xi -= u * xj;
            }
        }
        b.copy_from_slice(&x[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system() {
        // A zero leading entry forces a row swap.
        let mut a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let original = a.clone();
        let mut pivots = [0; 3];
        assert!(factor(&mut a, 3, &mut pivots));
        let x_true = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| original[i * 3 + j] * x_true[j]).sum()).collect();
        solve(&a, 3, &pivots, &mut b);
        for (x, t) in b.iter().zip(x_true) {
            assert!((x - t).abs() < 1e-12);
        }
    }

    #[test]
    fn solves_a_rover_sized_system() {
        // 15 x 15, the rover's state size, with entries spread over orders of magnitude
        // and zeros on the diagonal, so that pivoting is exercised on every column.
        let n = 15;
        let a: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == j { 0.0 } else { ((k * 7919 % 211) as f64 - 105.0) * 10f64.powi((k % 5) as i32 - 2) }
            })
            .collect();
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 - 7.0) / 3.0).collect();
        let mut b: Vec<f64> = (0..n).map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum()).collect();
        let (mut factors, mut pivots) = (a.clone(), vec![0; n]);
        assert!(factor(&mut factors, n, &mut pivots));
        solve(&factors, n, &pivots, &mut b);
        for (x, t) in b.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-9, "{x} vs {t}");
        }
    }

    #[test]
    fn small_factors_solve_as_the_dense_form() {
        let n = 13;
        let a: Vec<f64> =
            (0..n * n).map(|k| if k % (n + 1) == 0 { 0.5 } else { ((k * 37 % 19) as f64 - 9.0) / 7.0 }).collect();
        let x_true: Vec<f64> = (0..n).map(|i| 1.0 - i as f64 / 4.0).collect();
        let b: Vec<f64> = (0..n).map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum()).collect();
        let (mut factors, mut pivots) = (a.clone(), vec![0; n]);
        assert!(factor(&mut factors, n, &mut pivots));
        let mut small = SmallFactors::default();
        small.set(&factors, n, &pivots);
        let (mut x_small, mut x_dense) = (b.clone(), b);
        small.solve(&mut x_small);
        solve(&factors, n, &pivots, &mut x_dense);
        for ((s, d), t) in x_small.iter().zip(&x_dense).zip(&x_true) {
            assert!((s - t).abs() < 1e-10 && (s - d).abs() <= 1e-14 * (1.0 + d.abs()), "{s} {d} {t}");
        }
    }

    #[test]
    fn reused_small_factors_keep_nothing_of_the_last_matrix() {
        // `set` overwrites in place: a second matrix of the same size, or of another size,
        // must solve exactly as with fresh factors.
        let matrix = |n: usize, seed: usize| -> (Vec<f64>, Vec<usize>) {
            let mut a: Vec<f64> = (0..n * n)
                .map(|k| if k % (n + 1) == 0 { 0.25 } else { ((k * seed % 23) as f64 - 11.0) / 5.0 })
                .collect();
            let mut pivots = vec![0; n];
            assert!(factor(&mut a, n, &mut pivots));
            (a, pivots)
        };
        let mut reused = SmallFactors::default();
        for (n, seed) in [(15, 31), (15, 7), (6, 13), (15, 31), (16, 3)] {
            let (a, pivots) = matrix(n, seed);
            reused.set(&a, n, &pivots);
            let mut fresh = SmallFactors::default();
            fresh.set(&a, n, &pivots);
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
    fn every_vector_width_solves_to_the_same_bits() {
        let n = 15;
        let a: Vec<f64> =
            (0..n * n).map(|k| if k % (n + 1) == 0 { 2.0 } else { ((k * 31 % 17) as f64 - 8.0) / 9.0 }).collect();
        let (mut factors, mut pivots) = (a, vec![0; n]);
        assert!(factor(&mut factors, n, &mut pivots));
        let mut small = SmallFactors::default();
        small.set(&factors, n, &pivots);
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut portable = b.clone();
        small.solve_portable(&mut portable);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut avx2 = b.clone();
            small.solve_avx2(&mut avx2);
            assert_eq!(bits(&avx2), bits(&portable));
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            let mut avx512 = b.clone();
            small.solve_avx512(&mut avx512);
            assert_eq!(bits(&avx512), bits(&portable));
        }
    }

    #[test]
    fn reports_singular_matrices() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!factor(&mut a, 2, &mut [0; 2]));
    }
}
