//! Bartels–Stewart solve of the Lyapunov equation on a real Schur form, and the small
//! Sylvester systems of its diagonal blocks (shared with the block swaps).

use super::*;

/// Solves the Lyapunov equation `Aᵀ X + X A + C = 0` given the real Schur form of `A`
/// (Bartels–Stewart). For symmetric `C` the solution is symmetric, and returned symmetrised.
///
/// Pairs of eigenvalues with `λᵢ + λⱼ ≈ 0` make the equation singular; the small block
/// systems then use a pivot floor of `ε ‖block‖` (as LAPACK's dlasy2) and return a finite
/// but inaccurate solution, which callers check by its residual.
///
/// Errors: [`LtiError::Shape`] when `C` is not of the order of `A`.
pub fn lyapunov(schur: &RealSchur, c: MatRef<'_, f64>) -> Result<Matrix, LtiError> {
    let n = schur.t.nrows();
    if c.nrows() != n || c.ncols() != n {
        return Err(LtiError::Shape {
            matrix: "Lyapunov constant term".to_string(),
            expected_rows: n,
            expected_cols: n,
            found_rows: c.nrows(),
            found_cols: c.ncols(),
        });
    }
    let q = schur.q.as_ref();
    let f = -(q.transpose() * c * q);
    let t = from_matrix(schur.t.as_ref());
    let mut y = from_matrix(f.as_ref());
    let starts = block_starts(&t, n);
    for (bj, &j0) in starts.iter().enumerate() {
        let qn = starts.get(bj + 1).copied().unwrap_or(n) - j0;
        for (bi, &i0) in starts.iter().enumerate() {
            let pn = starts.get(bi + 1).copied().unwrap_or(n) - i0;
            let mut g = [0.0; 4];
            for c in 0..qn {
                for r in 0..pn {
                    let (row, col) = (i0 + r, j0 + c);
                    let t_col_row = &t[row * n..row * n + i0];
                    let y_col = &y[col * n..col * n + i0];
                    let upper: f64 = t_col_row.iter().zip(y_col).map(|(a, b)| a * b).sum();
                    let t_col = &t[col * n..col * n + j0];
                    let left: f64 = t_col
                        .iter()
                        .zip(y[row..].iter().step_by(n))
                        .map(|(a, b)| a * b)
                        .sum();
                    g[r + 2 * c] = y[row + col * n] - upper - left;
                }
            }
            let tii = block(&t, n, i0, pn);
            let tjj = block(&t, n, j0, qn);
            let x = solve_small_sylvester(&tii, pn, &tjj, qn, g);
            for c in 0..qn {
                for r in 0..pn {
                    y[i0 + r + (j0 + c) * n] = x[r + 2 * c];
                }
            }
        }
    }
    let y = to_matrix(&y, n);
    let x = q * &y * q.transpose();
    Ok(Matrix::from_fn(n, n, |i, j| 0.5 * (x[(i, j)] + x[(j, i)])))
}

/// First rows of the diagonal blocks of a quasi-triangular `t`.
fn block_starts(t: &[f64], n: usize) -> Vec<usize> {
    let mut starts = Vec::with_capacity(n);
    let mut k = 0;
    while k < n {
        starts.push(k);
        k += if k + 1 < n && t[k + 1 + k * n] != 0.0 {
            2
        } else {
            1
        };
    }
    starts
}
/// Solves `Lᵀ X + X R = G` for `X` of shape `p×q` (`p, q ≤ 2`; `L`, `R`, `G`, `X`
/// column-major with leading dimension 2) by Gaussian elimination with complete pivoting on
/// the Kronecker form, with a pivot floor as dlasy2.
pub(super) fn solve_small_sylvester(l: &[f64; 4], p: usize, r: &[f64; 4], q: usize, g: [f64; 4]) -> [f64; 4] {
    let m = p * q;
    // Unknown index u = i + p j for X[i, j]; equation (i, j):
    // Σ_k L[k, i] X[k, j] + Σ_k X[i, k] R[k, j] = G[i, j].
    let mut k = [[0.0f64; 4]; 4];
    let mut rhs = [0.0f64; 4];
    let mut scale = 0.0f64;
    for j in 0..q {
        for i in 0..p {
            let e = i + p * j;
            rhs[e] = g[i + 2 * j];
            for kk in 0..p {
                k[e][kk + p * j] += l[kk + 2 * i];
            }
            for kk in 0..q {
                k[e][i + p * kk] += r[kk + 2 * j];
            }
        }
    }
    for row in k.iter().take(m) {
        for v in row.iter().take(m) {
            scale = scale.max(v.abs());
        }
    }
    let floor = (ULP * scale).max(SAFE_MIN);
    let mut perm = [0usize, 1, 2, 3];
    for s in 0..m {
        let (mut pr, mut pc, mut best) = (s, s, -1.0);
        for (i, row) in k.iter().enumerate().take(m).skip(s) {
            for (j, v) in row.iter().enumerate().take(m).skip(s) {
                if v.abs() > best {
                    (pr, pc, best) = (i, j, v.abs());
                }
            }
        }
        k.swap(s, pr);
        rhs.swap(s, pr);
        if pc != s {
            for row in k.iter_mut() {
                row.swap(s, pc);
            }
            perm.swap(s, pc);
        }
        if k[s][s].abs() < floor {
            k[s][s] = floor;
        }
        let (pivot_row, pivot_rhs) = (k[s], rhs[s]);
        for (row, b) in k.iter_mut().zip(rhs.iter_mut()).take(m).skip(s + 1) {
            let f = row[s] / pivot_row[s];
            for (x, p) in row.iter_mut().zip(&pivot_row).take(m).skip(s) {
                *x -= f * p;
            }
            *b -= f * pivot_rhs;
        }
    }
    let mut z = [0.0f64; 4];
    for s in (0..m).rev() {
        let tail: f64 = (s + 1..m).map(|j| k[s][j] * z[j]).sum();
        z[s] = (rhs[s] - tail) / k[s][s];
    }
    let mut x = [0.0f64; 4];
    for (&u, &zs) in perm.iter().zip(&z).take(m) {
        x[u % p + 2 * (u / p)] = zs;
    }
    x
}
