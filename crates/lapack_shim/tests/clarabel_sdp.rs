//! Smoke test: clarabel's SDP path runs on the LAPACK/BLAS symbols of `lapack_shim`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, PSDTriangleConeT, SolverStatus, ZeroConeT};
// Keeps the shim (and so its `#[no_mangle]` symbols) in the link.
use lapack_shim as _;

/// clarabel's `svec` of a symmetric `n × n` matrix: upper triangle by columns, off-diagonal
/// entries scaled by √2.
fn svec(a: &[Vec<f64>]) -> Vec<f64> {
    let n = a.len();
    let mut v = Vec::new();
    for j in 0..n {
        for (i, row) in a.iter().enumerate().take(j + 1) {
            v.push(if i == j {
                row[j]
            } else {
                std::f64::consts::SQRT_2 * row[j]
            });
        }
    }
    v
}

/// `diag(svec scaling)`: the map from the `X` entries (upper triangle by columns) to `svec(X)`.
fn svec_scaling(n: usize) -> Vec<f64> {
    let mut d = Vec::new();
    for j in 0..n {
        for i in 0..=j {
            d.push(if i == j { 1.0 } else { std::f64::consts::SQRT_2 });
        }
    }
    d
}

fn quiet() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    }
}

/// min tr X  s.t.  X ⪰ 0, X ⪰ A: the optimum is the sum of A's positive eigenvalues.
#[test]
fn trace_above_a_matrix_is_sum_of_positive_eigenvalues() {
    // Eigenvalues 3, -1 (block [[1, 2], [2, 1]]) and -3, rotated by a Givens rotation in the
    // (2, 3) plane so that the matrix is dense.
    let (c, s) = (0.6_f64, 0.8_f64);
    let d = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, -3.0]];
    let g = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
    let mut a = vec![vec![0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                for l in 0..3 {
                    a[i][j] += g[i][k] * d[k][l] * g[j][l];
                }
            }
        }
    }
    let n = 3;
    let nv = n * (n + 1) / 2;
    let scale = svec_scaling(n);
    // x = entries of X (upper triangle by columns); s1 = svec(X), s2 = svec(X) − svec(A).
    let mut rows = vec![vec![0.0; nv]; 2 * nv];
    for k in 0..nv {
        rows[k][k] = -scale[k];
        rows[nv + k][k] = -scale[k];
    }
    let amat = CscMatrix::from(&rows);
    let mut b = vec![0.0; nv];
    b.extend(svec(&a).iter().map(|v| -v));
    let q: Vec<f64> = (0..n)
        .flat_map(|j| (0..=j).map(move |i| if i == j { 1.0 } else { 0.0 }))
        .collect();
    let p = CscMatrix::zeros((nv, nv));
    let cones = [PSDTriangleConeT(n), PSDTriangleConeT(n)];
    let mut solver = DefaultSolver::new(&p, &q, &amat, &b, &cones, quiet()).expect("valid problem");
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    assert!(
        (solver.solution.obj_val - 3.0).abs() < 1e-6,
        "objective {}",
        solver.solution.obj_val
    );
}

/// min t  s.t.  t I − A ⪰ 0 (plus a redundant equality): the optimum is λ_max(A).
#[test]
fn max_eigenvalue_as_sdp() {
    // Second-difference matrix: eigenvalues 2 − √2, 2, 2 + √2.
    let a = vec![vec![2.0, -1.0, 0.0], vec![-1.0, 2.0, -1.0], vec![0.0, -1.0, 2.0]];
    let n = 3;
    let eye = svec(&[vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0], vec![0.0, 0.0, 1.0]]);
    // Variables (t, u) with the equality u = 1 so that a zero cone is exercised too.
    let mut rows: Vec<Vec<f64>> = eye.iter().map(|&e| vec![-e, 0.0]).collect();
    rows.push(vec![0.0, 1.0]);
    let amat = CscMatrix::from(&rows);
    let mut b: Vec<f64> = svec(&a).iter().map(|v| -v).collect();
    b.push(1.0);
    let p = CscMatrix::zeros((2, 2));
    let q = [1.0, 0.0];
    let cones = [PSDTriangleConeT(n), ZeroConeT(1)];
    let mut solver = DefaultSolver::new(&p, &q, &amat, &b, &cones, quiet()).expect("valid problem");
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    let want = 2.0 + std::f64::consts::SQRT_2;
    assert!(
        (solver.solution.obj_val - want).abs() < 1e-6,
        "objective {}",
        solver.solution.obj_val
    );
    assert!((solver.solution.x[0] - want).abs() < 1e-6);
}
