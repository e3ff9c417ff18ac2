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
    fn reports_singular_matrices() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!factor(&mut a, 2, &mut [0; 2]));
    }
}
