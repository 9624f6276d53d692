//! Gaussian elimination with partial pivoting on a square matrix stored row by row, in place
//! and without allocating: the LPV/H∞ law's backward-Euler solve at every sample. Rows are
//! contiguous, so each row update is one pass over a slice.

/// Solves `m x = b` in place for the `n × n` matrix `m` stored row-major (`m.len()` must be
/// `n²` and `b.len()` `n`, otherwise false): the upper triangle of `m` is overwritten by U, `b`
/// by x. Returns false (b then undefined) when a pivot is zero or not finite, or the result is
/// not finite.
pub(crate) fn solve_in_place(m: &mut [f64], b: &mut [f64]) -> bool {
    let n = b.len();
    if m.len() != n * n {
        return false;
    }
    for col in 0..n {
        let pivot = (col..n).fold(col, |best, r| {
            if m[r * n + col].abs() > m[best * n + col].abs() {
                r
            } else {
                best
            }
        });
        let size = m[pivot * n + col].abs();
        if size == 0.0 || !size.is_finite() {
            return false;
        }
        if pivot != col {
            let (upper, lower) = m.split_at_mut(pivot * n);
            upper[col * n..(col + 1) * n].swap_with_slice(&mut lower[..n]);
            b.swap(pivot, col);
        }
        let (upper, lower) = m.split_at_mut((col + 1) * n);
        let pivot_row = &upper[col * n..];
        let (b_upper, b_lower) = b.split_at_mut(col + 1);
        let b_pivot = b_upper[col];
        for (row, b_row) in lower.chunks_exact_mut(n).zip(b_lower.iter_mut()) {
            let factor = row[col] / pivot_row[col];
            if factor != 0.0 {
                for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= factor * p;
                }
                *b_row -= factor * b_pivot;
            }
        }
    }
    for row in (0..n).rev() {
        let mut sum = b[row];
        for (c, x) in m[row * n + row + 1..(row + 1) * n].iter().zip(&b[row + 1..]) {
            sum -= c * x;
        }
        b[row] = sum / m[row * n + row];
    }
    b.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn agrees_with_nalgebra_lu_on_random_matrices() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for n in 1..=10 {
            for _ in 0..50 {
                let a = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
                let rhs = DVector::from_fn(n, |_, _| rng.random_range(-1.0..1.0));
                let Some(reference) = a.clone().lu().solve(&rhs) else {
                    continue;
                };
                let mut rows: Vec<f64> = (0..n * n).map(|k| a[(k / n, k % n)]).collect();
                let mut x = rhs.as_slice().to_vec();
                assert!(solve_in_place(&mut rows, &mut x));
                let cond = a.norm() * a.clone().try_inverse().unwrap().norm();
                let err = (DVector::from_vec(x) - &reference).norm();
                assert!(err <= 1e-12 * cond * reference.norm().max(1.0), "n = {n}: {err}");
            }
        }
    }

    #[test]
    fn singular_or_mis_sized_systems_are_refused() {
        let mut singular = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!solve_in_place(&mut singular, &mut [1.0, 1.0]));
        let mut nan = vec![f64::NAN, 0.0, 0.0, 1.0];
        assert!(!solve_in_place(&mut nan, &mut [1.0, 1.0]));
        let mut short = vec![1.0, 0.0, 0.0];
        assert!(!solve_in_place(&mut short, &mut [1.0, 1.0]));
        let mut identity = vec![1.0, 0.0, 0.0, 1.0];
        let mut b = [3.0, -2.0];
        assert!(solve_in_place(&mut identity, &mut b));
        assert_eq!(b, [3.0, -2.0]);
    }
}
