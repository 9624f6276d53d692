//! Small dense linear-algebra helpers over faer shared by the LTI and synthesis code.

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, MatRef, c64};

use crate::{LtiError, Matrix};

pub mod schur;

/// Checks that every entry of `m` is finite.
pub fn check_finite(name: &str, m: MatRef<'_, f64>) -> Result<(), LtiError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(LtiError::NonFinite {
                    matrix: name.to_string(),
                    row: i,
                    col: j,
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Builds an `rows×cols` matrix from row-major nested slices, checking the shape.
///
/// An empty list stands for a matrix with zero rows (or zero columns, when `cols` is 0).
pub fn from_rows(name: &str, data: &[Vec<f64>], rows: usize, cols: usize) -> Result<Matrix, LtiError> {
    let shape_err = |found_rows: usize, found_cols: usize| LtiError::Shape {
        matrix: name.to_string(),
        expected_rows: rows,
        expected_cols: cols,
        found_rows,
        found_cols,
    };
    if data.is_empty() && (rows == 0 || cols == 0) {
        return Ok(Matrix::zeros(rows, cols));
    }
    if data.len() != rows {
        return Err(shape_err(data.len(), data.first().map_or(0, Vec::len)));
    }
    if let Some(bad) = data.iter().find(|r| r.len() != cols) {
        return Err(shape_err(rows, bad.len()));
    }
    let m = Matrix::from_fn(rows, cols, |i, j| data[i][j]);
    check_finite(name, m.as_ref())?;
    Ok(m)
}

/// Row-major copy of a matrix.
pub fn to_rows(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Eigenvalues of a real square matrix, computed after a diagonal balancing similarity
/// ([`balancing_scale`]), which leaves them unchanged in exact arithmetic and makes them
/// much more accurate for badly scaled matrices such as Hamiltonians of weighted plants.
pub fn eigenvalues(a: MatRef<'_, f64>) -> Result<Vec<c64>, LtiError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let d = balancing_scale(a);
    let balanced = Matrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
    balanced.eigenvalues().map_err(|_| LtiError::NoConvergence {
        routine: "eigenvalues",
    })
}

/// Eigenvalues of a real symmetric matrix (the symmetric part is used), ascending.
pub fn symmetric_eigenvalues(a: MatRef<'_, f64>) -> Result<Vec<f64>, LtiError> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    let s = symmetric_part(a);
    s.self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|_| LtiError::NoConvergence {
            routine: "symmetric eigenvalues",
        })
}

/// `(A + Aᵀ)/2`.
pub fn symmetric_part(a: MatRef<'_, f64>) -> Matrix {
    Matrix::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}

/// Singular values, descending.
pub fn singular_values(a: MatRef<'_, f64>) -> Result<Vec<f64>, LtiError> {
    if a.nrows() == 0 || a.ncols() == 0 {
        return Ok(Vec::new());
    }
    a.singular_values().map_err(|_| LtiError::NoConvergence {
        routine: "singular values",
    })
}

/// Largest singular value (0 for an empty matrix).
pub fn sigma_max(a: MatRef<'_, f64>) -> Result<f64, LtiError> {
    Ok(singular_values(a)?.first().copied().unwrap_or(0.0))
}

/// Largest singular value of a complex matrix (0 for an empty matrix).
pub fn sigma_max_complex(a: MatRef<'_, c64>) -> Result<f64, LtiError> {
    if a.nrows() == 0 || a.ncols() == 0 {
        return Ok(0.0);
    }
    let s = a.singular_values().map_err(|_| LtiError::NoConvergence {
        routine: "complex singular values",
    })?;
    Ok(s.first().copied().unwrap_or(0.0))
}

/// Frobenius norm.
pub fn norm_fro(a: MatRef<'_, f64>) -> f64 {
    a.norm_l2()
}

/// Reciprocal-condition-aware inverse: fails when the matrix is numerically singular.
pub fn inverse(name: &str, a: MatRef<'_, f64>) -> Result<Matrix, LtiError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Matrix::zeros(0, 0));
    }
    let lu = a.full_piv_lu();
    let inv = lu.inverse();
    let ok = (0..n).all(|j| (0..n).all(|i| inv[(i, j)].is_finite()));
    let scale = norm_fro(a) * norm_fro(inv.as_ref());
    if !ok || !(scale < 1e15 * n as f64) {
        return Err(LtiError::IllPosed {
            what: name.to_string(),
        });
    }
    Ok(inv)
}

/// Solves `A X = B` for square `A` by LU with full pivoting; fails when `A` is numerically
/// singular (non-finite result or a relative residual above 1e-8).
pub fn solve(name: &str, a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Matrix, LtiError> {
    if a.nrows() == 0 {
        return Ok(Matrix::zeros(0, b.ncols()));
    }
    let x = a.full_piv_lu().solve(b);
    let ill = || LtiError::IllPosed {
        what: name.to_string(),
    };
    check_finite(name, x.as_ref()).map_err(|_| ill())?;
    let residual = norm_fro((a * &x - b).as_ref());
    let scale = norm_fro(a) * norm_fro(x.as_ref()) + norm_fro(b);
    if residual > 1e-8 * scale {
        return Err(ill());
    }
    Ok(x)
}

/// `C (sI − A)⁻¹ B + D` at a complex point.
pub fn transfer_at(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    s: c64,
) -> Result<Mat<c64>, LtiError> {
    let n = a.nrows();
    let dc = Mat::<c64>::from_fn(d.nrows(), d.ncols(), |i, j| c64::new(d[(i, j)], 0.0));
    if n == 0 {
        return Ok(dc);
    }
    let m = Mat::<c64>::from_fn(n, n, |i, j| {
        let v = -a[(i, j)];
        if i == j {
            c64::new(v + s.re, s.im)
        } else {
            c64::new(v, 0.0)
        }
    });
    let bc = Mat::<c64>::from_fn(n, b.ncols(), |i, j| c64::new(b[(i, j)], 0.0));
    let cc = Mat::<c64>::from_fn(c.nrows(), n, |i, j| c64::new(c[(i, j)], 0.0));
    let x = m.partial_piv_lu().solve(&bc);
    if x.as_ref().norm_l2().is_nan() || !x.as_ref().norm_l2().is_finite() {
        return Err(LtiError::IllPosed {
            what: "sI − A (s is a pole)".to_string(),
        });
    }
    Ok(&cc * &x + dc)
}

/// Horizontal concatenation `[A B …]`; all blocks must have the same number of rows.
pub fn hcat(blocks: &[MatRef<'_, f64>]) -> Matrix {
    let rows = blocks.first().map_or(0, |b| b.nrows());
    let cols = blocks.iter().map(|b| b.ncols()).sum();
    let mut out = Matrix::zeros(rows, cols);
    let mut j0 = 0;
    for b in blocks {
        assert_eq!(b.nrows(), rows, "hcat: row mismatch");
        out.as_mut().submatrix_mut(0, j0, rows, b.ncols()).copy_from(*b);
        j0 += b.ncols();
    }
    out
}

/// Vertical concatenation `[A; B; …]`; all blocks must have the same number of columns.
pub fn vcat(blocks: &[MatRef<'_, f64>]) -> Matrix {
    let cols = blocks.first().map_or(0, |b| b.ncols());
    let rows = blocks.iter().map(|b| b.nrows()).sum();
    let mut out = Matrix::zeros(rows, cols);
    let mut i0 = 0;
    for b in blocks {
        assert_eq!(b.ncols(), cols, "vcat: column mismatch");
        out.as_mut().submatrix_mut(i0, 0, b.nrows(), cols).copy_from(*b);
        i0 += b.nrows();
    }
    out
}

/// Block diagonal `diag(A, B, …)`.
pub fn block_diag(blocks: &[MatRef<'_, f64>]) -> Matrix {
    let rows = blocks.iter().map(|b| b.nrows()).sum();
    let cols = blocks.iter().map(|b| b.ncols()).sum();
    let mut out = Matrix::zeros(rows, cols);
    let (mut i0, mut j0) = (0, 0);
    for b in blocks {
        out.as_mut()
            .submatrix_mut(i0, j0, b.nrows(), b.ncols())
            .copy_from(*b);
        i0 += b.nrows();
        j0 += b.ncols();
    }
    out
}

/// Identity matrix of size `n`.
pub fn eye(n: usize) -> Matrix {
    Matrix::identity(n, n)
}

/// Diagonal scaling `D` (powers of two) that balances the rows and columns of `A`
/// (Parlett–Reinsch without permutations).
pub fn balancing_scale(a: MatRef<'_, f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    for _ in 0..20 {
        let mut converged = true;
        for i in 0..n {
            let (mut col, mut row) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    col += (a[(j, i)] * d[i] / d[j]).abs();
                    row += (a[(i, j)] * d[j] / d[i]).abs();
                }
            }
            if col == 0.0 || row == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = col + row;
            let (mut c, mut r) = (col, row);
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if (c + r) < 0.95 * s {
                converged = false;
                d[i] *= f;
            }
        }
        if converged {
            break;
        }
    }
    d
}
