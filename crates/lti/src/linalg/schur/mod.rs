//! Real Schur form `A = Q T Qᵀ` with eigenvalue reordering, and a Lyapunov solver on it.
//!
//! faer has no public real Schur form, nalgebra has one without reordering. This module
//! follows LAPACK's small-matrix path:
//!
//! - Householder reduction to Hessenberg form, accumulating `Q` (dgehd2/dorghr);
//! - Francis implicit double-shift QR with the Ahues–Tisseur deflation test and exceptional
//!   shifts (dlahqr), 2×2 blocks standardised by dlanv2: equal diagonal entries and
//!   `b·c < 0`, so a 2×2 block always holds a complex-conjugate pair;
//! - reordering by direct swapping of adjacent 1×1/2×2 blocks (Bai–Demmel, dlaexc) with both
//!   the weak and the strong stability test, driven like dtrexc/dtrsen.
//!
//! All sweeps work on column-major `Vec<f64>` buffers through contiguous column slices and
//! allocate nothing. The target sizes are tens of rows (Hamiltonians of order ≤ 120).

use std::ops::Range;

use faer::{MatRef, c64};

use crate::{LtiError, Matrix};

mod qr;
use qr::{francis, hessenberg, standardise};

/// Relative machine precision as LAPACK's `dlamch('P')` (the spacing of doubles at 1).
const ULP: f64 = f64::EPSILON;
/// Smallest positive normal double (LAPACK's safe minimum).
const SAFE_MIN: f64 = f64::MIN_POSITIVE;
/// QR sweeps allowed per active block, times `max(10, n)` (dlahqr's `ITMAX = 30 max(10, NH)`).
const SWEEPS_PER_ROW: usize = 30;
/// Sweeps without deflation after which an exceptional shift replaces the Francis shifts
/// (dlahqr's `KEXSH`: at 10 from the top of the active block, at 20 from its bottom).
const EXCEPTIONAL_PERIOD: usize = 10;
/// Weights of the exceptional shift `diag = DIAG s + h`, `off = OFF s` (dlahqr's DAT1, DAT2).
const EXCEPTIONAL_DIAG: f64 = 0.75;
/// See [`EXCEPTIONAL_DIAG`].
const EXCEPTIONAL_OFF: f64 = -0.4375;
/// A swap of diagonal blocks is accepted when both the entries it should annihilate and the
/// backward error of the swapped block are below this multiple of `ε ‖block‖_max` (dlaexc's
/// `THRESH = 10 ε ‖D‖`).
const SWAP_TOLERANCE: f64 = 10.0;
/// Below `z = 4ε` dlanv2 treats the discriminant of a 2×2 block as zero or negative: it
/// rotates to equal diagonal entries instead of splitting the block (dlanv2's `MULTPL`).
const DISCRIMINANT_MULTIPLE: f64 = 4.0;

/// A real Schur decomposition `A = Q T Qᵀ`.
#[derive(Debug, Clone)]
pub struct RealSchur {
    /// Quasi-upper-triangular factor in standard form: 1×1 blocks hold real eigenvalues,
    /// 2×2 blocks `[a b; c a]` with `b c < 0` hold the pairs `a ± i √(−b c)`.
    pub t: Matrix,
    /// Orthogonal factor.
    pub q: Matrix,
}

impl RealSchur {
    /// Eigenvalues read from the diagonal blocks of `T`, in their order along the diagonal;
    /// a pair is listed with the positive imaginary part first.
    pub fn eigenvalues(&self) -> Vec<c64> {
        let n = self.t.nrows();
        let t = self.t.as_ref();
        let mut out = Vec::with_capacity(n);
        let mut k = 0;
        while k < n {
            if k + 1 < n && t[(k + 1, k)] != 0.0 {
                let (re, im) = block_eigenvalue(t[(k, k)], t[(k, k + 1)], t[(k + 1, k)], t[(k + 1, k + 1)]);
                out.push(c64::new(re, im));
                out.push(c64::new(re, -im));
                k += 2;
            } else {
                out.push(c64::new(t[(k, k)], 0.0));
                k += 1;
            }
        }
        out
    }
}

/// Real Schur decomposition of a square matrix.
///
/// Errors: [`LtiError::Shape`] for a non-square matrix, [`LtiError::NonFinite`] for NaN or
/// infinite entries, [`LtiError::NoConvergence`] when the QR iteration exhausts its sweeps.
pub fn real_schur(a: MatRef<'_, f64>) -> Result<RealSchur, LtiError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LtiError::Shape {
            matrix: "real Schur input".to_string(),
            expected_rows: n,
            expected_cols: n,
            found_rows: n,
            found_cols: a.ncols(),
        });
    }
    crate::linalg::check_finite("real Schur input", a)?;
    let mut h = vec![0.0; n * n];
    for (j, col) in h.chunks_exact_mut(n.max(1)).take(n).enumerate() {
        for (i, v) in col.iter_mut().enumerate() {
            *v = a[(i, j)];
        }
    }
    let mut q = identity(n);
    let mut work = vec![0.0; 2 * n];
    let (v, w) = work.split_at_mut(n);
    hessenberg(&mut h, &mut q, n, v, w);
    francis(&mut h, &mut q, n)?;
    Ok(RealSchur {
        t: to_matrix(&h, n),
        q: to_matrix(&q, n),
    })
}

/// Reorders `schur` so that the selected eigenvalues come first, and returns their number.
///
/// A real eigenvalue `λ` is selected when `select(λ)`; a complex pair when `select` holds
/// for its member with positive imaginary part (pairs move together). The blocks keep their
/// relative order within the selected and within the unselected part; `A = Q T Qᵀ` is kept
/// up to rounding.
///
/// Errors: [`LtiError::SchurSwapRejected`] when two adjacent blocks cannot be swapped
/// backward stably (their eigenvalues are too close). `schur` is then a valid, partially
/// reordered decomposition.
pub fn reorder(schur: &mut RealSchur, select: impl Fn(c64) -> bool) -> Result<usize, LtiError> {
    let n = schur.t.nrows();
    let mut t = from_matrix(schur.t.as_ref());
    let mut q = from_matrix(schur.q.as_ref());
    let mut selected = 0;
    let mut k = 0;
    let mut outcome = Ok(());
    while k < n {
        let pair = k + 1 < n && t[k + 1 + k * n] != 0.0;
        let lambda = if pair {
            let (re, im) = block_eigenvalue(
                t[k + k * n],
                t[k + (k + 1) * n],
                t[k + 1 + k * n],
                t[k + 1 + (k + 1) * n],
            );
            c64::new(re, im)
        } else {
            c64::new(t[k + k * n], 0.0)
        };
        let size = if pair { 2 } else { 1 };
        if select(lambda) {
            if k != selected
                && let Err(row) = move_up(&mut t, &mut q, n, k, selected)
            {
                outcome = Err(LtiError::SchurSwapRejected { row });
                break;
            }
            selected += size;
        }
        k += size;
    }
    schur.t = to_matrix(&t, n);
    schur.q = to_matrix(&q, n);
    outcome.map(|()| selected)
}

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

/// The `size×size` diagonal block at `k`, column-major in a 2×2 array.
fn block(t: &[f64], n: usize, k: usize, size: usize) -> [f64; 4] {
    let mut b = [0.0; 4];
    for c in 0..size {
        for r in 0..size {
            b[r + 2 * c] = t[k + r + (k + c) * n];
        }
    }
    b
}

/// Solves `Lᵀ X + X R = G` for `X` of shape `p×q` (`p, q ≤ 2`; `L`, `R`, `G`, `X`
/// column-major with leading dimension 2) by Gaussian elimination with complete pivoting on
/// the Kronecker form, with a pivot floor as dlasy2.
fn solve_small_sylvester(l: &[f64; 4], p: usize, r: &[f64; 4], q: usize, g: [f64; 4]) -> [f64; 4] {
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

/// Column-major `n×n` identity.
fn identity(n: usize) -> Vec<f64> {
    let mut q = vec![0.0; n * n];
    for i in 0..n {
        q[i + i * n] = 1.0;
    }
    q
}

/// Copies a column-major `n×n` buffer into a matrix.
fn to_matrix(buf: &[f64], n: usize) -> Matrix {
    Matrix::from_fn(n, n, |i, j| buf[i + j * n])
}

/// Column-major copy of a matrix.
fn from_matrix(m: MatRef<'_, f64>) -> Vec<f64> {
    let (r, c) = (m.nrows(), m.ncols());
    let mut buf = vec![0.0; r * c];
    for j in 0..c {
        for i in 0..r {
            buf[i + j * r] = m[(i, j)];
        }
    }
    buf
}

/// Eigenvalue `re + i im` (`im ≥ 0`) of a standardised 2×2 block `[a b; c d]`.
fn block_eigenvalue(a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
    (0.5 * (a + d), b.abs().sqrt() * c.abs().sqrt())
}

/// Fortran's `SIGN(a, b)`: `|a|` with the sign of `b` (`+` for `b = ±0`).
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

/// Householder vector as LAPACK's dlarfg: on return `alpha` holds `β` and `x` the tail of
/// `v = [1; x]` with `(I − τ v vᵀ) [alpha; x] = [β; 0]`; returns `τ`.
fn householder(alpha: &mut f64, x: &mut [f64]) -> f64 {
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    let xnorm = scale * x.iter().map(|v| (v / scale) * (v / scale)).sum::<f64>().sqrt();
    let beta = -sign(alpha.hypot(xnorm), *alpha);
    let tau = (beta - *alpha) / beta;
    let inv = 1.0 / (*alpha - beta);
    for v in x.iter_mut() {
        *v *= inv;
    }
    *alpha = beta;
    tau
}

/// Applies `I − τ u uᵀ` from the left to rows `r..r+N` of the columns `cols` of the
/// column-major buffer `a` with leading dimension `ld`.
fn reflect_rows<const N: usize>(
    a: &mut [f64],
    ld: usize,
    r: usize,
    cols: Range<usize>,
    u: [f64; N],
    tau: f64,
) {
    for col in a[cols.start * ld..cols.end * ld].chunks_exact_mut(ld) {
        if let Ok(seg) = <&mut [f64; N]>::try_from(&mut col[r..r + N]) {
            let s = tau * seg.iter().zip(&u).map(|(x, ui)| x * ui).sum::<f64>();
            for (x, ui) in seg.iter_mut().zip(&u) {
                *x -= s * ui;
            }
        }
    }
}

/// Applies `I − τ u uᵀ` from the right to columns `c..c+3` of the rows `rows`.
fn reflect_cols3(a: &mut [f64], ld: usize, c: usize, rows: Range<usize>, u: [f64; 3], tau: f64) {
    let (x, rest) = a[c * ld..(c + 3) * ld].split_at_mut(ld);
    let (y, z) = rest.split_at_mut(ld);
    let (x, y, z) = (&mut x[rows.clone()], &mut y[rows.clone()], &mut z[rows]);
    for ((p, q), r) in x.iter_mut().zip(y.iter_mut()).zip(z.iter_mut()) {
        let s = tau * (u[0] * *p + u[1] * *q + u[2] * *r);
        *p -= s * u[0];
        *q -= s * u[1];
        *r -= s * u[2];
    }
}

/// Applies `I − τ u uᵀ` from the right to columns `c, c+1` of the rows `rows`.
fn reflect_cols2(a: &mut [f64], ld: usize, c: usize, rows: Range<usize>, u: [f64; 2], tau: f64) {
    let (x, y) = a[c * ld..(c + 2) * ld].split_at_mut(ld);
    for (p, q) in x[rows.clone()].iter_mut().zip(y[rows].iter_mut()) {
        let s = tau * (u[0] * *p + u[1] * *q);
        *p -= s * u[0];
        *q -= s * u[1];
    }
}

/// Plane rotation of rows `r, r+1` over the columns `cols`: `x ← c x + s y`, `y ← c y − s x`.
fn rotate_rows(a: &mut [f64], ld: usize, r: usize, cols: Range<usize>, c: f64, s: f64) {
    for col in a[cols.start * ld..cols.end * ld].chunks_exact_mut(ld) {
        if let [x, y] = &mut col[r..r + 2] {
            let (u, v) = (*x, *y);
            *x = c * u + s * v;
            *y = c * v - s * u;
        }
    }
}

/// Plane rotation of columns `k, k+1` over the rows `rows`: `x ← c x + s y`, `y ← c y − s x`.
fn rotate_cols(a: &mut [f64], ld: usize, k: usize, rows: Range<usize>, c: f64, s: f64) {
    let (x, y) = a[k * ld..(k + 2) * ld].split_at_mut(ld);
    for (p, q) in x[rows.clone()].iter_mut().zip(y[rows].iter_mut()) {
        let (u, v) = (*p, *q);
        *p = c * u + s * v;
        *q = c * v - s * u;
    }
}

/// Givens rotation as dlartg: `(c, s)` with `[c s; −s c] [f; g] = [r; 0]`.
fn givens(f: f64, g: f64) -> (f64, f64) {
    if g == 0.0 {
        (1.0, 0.0)
    } else if f == 0.0 {
        (0.0, sign(1.0, g))
    } else {
        let d = f.hypot(g);
        let r = sign(d, f);
        (f.abs() / d, g / r)
    }
}

/// Moves the diagonal block starting at row `from` up to start at row `to < from` by
/// adjacent swaps (the upward branch of dtrexc). `Err(row)` names the swap that was
/// rejected.
fn move_up(t: &mut [f64], q: &mut [f64], n: usize, from: usize, to: usize) -> Result<(), usize> {
    let sub = |t: &[f64], i: usize| t[i + 1 + i * n] != 0.0;
    // Size of the moving block; 3 stands for a 2×2 block that split into two 1×1 blocks.
    let mut nbf = if from + 1 < n && sub(t, from) { 2 } else { 1 };
    let mut here = from;
    while here > to {
        let mut nbnext = if here >= 2 && sub(t, here - 2) { 2 } else { 1 };
        if nbf != 3 {
            swap(t, q, n, here - nbnext, nbnext, nbf)?;
            here -= nbnext;
            if nbf == 2 && !sub(t, here) {
                nbf = 3;
            }
        } else {
            swap(t, q, n, here - nbnext, nbnext, 1)?;
            if nbnext == 1 {
                swap(t, q, n, here, 1, 1)?;
                here -= 1;
            } else {
                if !sub(t, here - 1) {
                    nbnext = 1;
                }
                if nbnext == 2 {
                    swap(t, q, n, here - 1, 2, 1)?;
                } else {
                    swap(t, q, n, here, 1, 1)?;
                    swap(t, q, n, here - 1, 1, 1)?;
                }
                here -= 2;
            }
        }
    }
    Ok(())
}

/// Swaps the adjacent diagonal blocks of sizes `n1` (at row `j1`) and `n2` of the
/// quasi-triangular `t`, updating `q` (Bai–Demmel direct swap, LAPACK dlaexc). `Err(j1)`
/// when the swap fails the weak or the strong stability test; `t` and `q` are then unchanged.
fn swap(t: &mut [f64], q: &mut [f64], n: usize, j1: usize, n1: usize, n2: usize) -> Result<(), usize> {
    let (j2, j3) = (j1 + 1, j1 + 2);
    if n1 == 1 && n2 == 1 {
        let (t11, t22) = (t[j1 + j1 * n], t[j2 + j2 * n]);
        let (c, s) = givens(t[j1 + j2 * n], t22 - t11);
        if j3 < n {
            rotate_rows(t, n, j1, j3..n, c, s);
        }
        rotate_cols(t, n, j1, 0..j1, c, s);
        t[j1 + j1 * n] = t22;
        t[j2 + j2 * n] = t11;
        rotate_cols(q, n, j1, 0..n, c, s);
        return Ok(());
    }
    let nd = n1 + n2;
    // The nd×nd block, column-major with leading dimension 4.
    let mut d = [0.0f64; 16];
    let mut dnorm = 0.0f64;
    for c in 0..nd {
        for r in 0..nd {
            let v = t[j1 + r + (j1 + c) * n];
            d[r + 4 * c] = v;
            dnorm = dnorm.max(v.abs());
        }
    }
    let original = d;
    let thresh = (SWAP_TOLERANCE * ULP * dnorm).max(SAFE_MIN / ULP);
    let tl = block(&d, 4, 0, n1);
    let tr = block(&d, 4, n1, n2);
    let mut rhs = [0.0f64; 4];
    for c in 0..n2 {
        for r in 0..n1 {
            rhs[r + 2 * c] = d[r + 4 * (n1 + c)];
        }
    }
    // X solves T11 X − X T22 = T12: as Lᵀ X + X R = G with L = T11ᵀ, R = −T22.
    let l = [tl[0], tl[2], tl[1], tl[3]];
    let x = solve_small_sylvester(&l, n1, &tr.map(|v| -v), n2, rhs);
    if x.iter().any(|v| !v.is_finite()) {
        return Err(j1);
    }
    let max_abs = |d: &[f64; 16], entries: &[(usize, usize)]| {
        entries
            .iter()
            .fold(0.0f64, |m, &(r, c)| m.max(d[r + 4 * c].abs()))
    };
    // Backward error of the swapped block: ‖D − U D' Uᵀ‖_max (Bai–Demmel's strong test).
    let strong = |swapped: &[f64; 16], undo: &dyn Fn(&mut [f64; 16])| {
        let mut e = *swapped;
        undo(&mut e);
        (0..16).fold(0.0f64, |m, k| m.max((e[k] - original[k]).abs()))
    };
    match (n1, n2) {
        (1, 2) => {
            let mut u = [1.0, x[0], x[2]];
            let (tail, alpha) = u.split_at_mut(2);
            let tau = householder(&mut alpha[0], tail);
            u[2] = 1.0;
            let t11 = t[j1 + j1 * n];
            reflect_rows(&mut d, 4, 0, 0..3, u, tau);
            reflect_cols3(&mut d, 4, 0, 0..3, u, tau);
            if max_abs(&d, &[(2, 0), (2, 1)]).max((d[2 + 8] - t11).abs()) > thresh {
                return Err(j1);
            }
            (d[2], d[6], d[10]) = (0.0, 0.0, t11);
            let undo = |e: &mut [f64; 16]| {
                reflect_rows(e, 4, 0, 0..3, u, tau);
                reflect_cols3(e, 4, 0, 0..3, u, tau);
            };
            if strong(&d, &undo) > thresh {
                return Err(j1);
            }
            reflect_rows(t, n, j1, j1..n, u, tau);
            reflect_cols3(t, n, j1, 0..j2 + 1, u, tau);
            t[j3 + j1 * n] = 0.0;
            t[j3 + j2 * n] = 0.0;
            t[j3 + j3 * n] = t11;
            reflect_cols3(q, n, j1, 0..n, u, tau);
        }
        (2, 1) => {
            let mut u = [-x[0], -x[1], 1.0];
            let (alpha, tail) = u.split_at_mut(1);
            let tau = householder(&mut alpha[0], tail);
            u[0] = 1.0;
            let t33 = t[j3 + j3 * n];
            reflect_rows(&mut d, 4, 0, 0..3, u, tau);
            reflect_cols3(&mut d, 4, 0, 0..3, u, tau);
            if max_abs(&d, &[(1, 0), (2, 0)]).max((d[0] - t33).abs()) > thresh {
                return Err(j1);
            }
            (d[0], d[1], d[2]) = (t33, 0.0, 0.0);
            let undo = |e: &mut [f64; 16]| {
                reflect_rows(e, 4, 0, 0..3, u, tau);
                reflect_cols3(e, 4, 0, 0..3, u, tau);
            };
            if strong(&d, &undo) > thresh {
                return Err(j1);
            }
            reflect_cols3(t, n, j1, 0..j3 + 1, u, tau);
            reflect_rows(t, n, j1, j2..n, u, tau);
            t[j1 + j1 * n] = t33;
            t[j2 + j1 * n] = 0.0;
            t[j3 + j1 * n] = 0.0;
            reflect_cols3(q, n, j1, 0..n, u, tau);
        }
        _ => {
            let mut u1 = [-x[0], -x[1], 1.0];
            let (alpha, tail) = u1.split_at_mut(1);
            let tau1 = householder(&mut alpha[0], tail);
            u1[0] = 1.0;
            let temp = -tau1 * (x[2] + u1[1] * x[3]);
            let mut u2 = [-temp * u1[1] - x[3], -temp * u1[2], 1.0];
            let (alpha, tail) = u2.split_at_mut(1);
            let tau2 = householder(&mut alpha[0], tail);
            u2[0] = 1.0;
            reflect_rows(&mut d, 4, 0, 0..4, u1, tau1);
            reflect_cols3(&mut d, 4, 0, 0..4, u1, tau1);
            reflect_rows(&mut d, 4, 1, 0..4, u2, tau2);
            reflect_cols3(&mut d, 4, 1, 0..4, u2, tau2);
            if max_abs(&d, &[(2, 0), (2, 1), (3, 0), (3, 1)]) > thresh {
                return Err(j1);
            }
            (d[2], d[3], d[6], d[7]) = (0.0, 0.0, 0.0, 0.0);
            let undo = |e: &mut [f64; 16]| {
                reflect_rows(e, 4, 1, 0..4, u2, tau2);
                reflect_cols3(e, 4, 1, 0..4, u2, tau2);
                reflect_rows(e, 4, 0, 0..4, u1, tau1);
                reflect_cols3(e, 4, 0, 0..4, u1, tau1);
            };
            if strong(&d, &undo) > thresh {
                return Err(j1);
            }
            let j4 = j1 + 3;
            reflect_rows(t, n, j1, j1..n, u1, tau1);
            reflect_cols3(t, n, j1, 0..j4 + 1, u1, tau1);
            reflect_rows(t, n, j2, j1..n, u2, tau2);
            reflect_cols3(t, n, j2, 0..j4 + 1, u2, tau2);
            t[j3 + j1 * n] = 0.0;
            t[j3 + j2 * n] = 0.0;
            t[j1 + 3 + j1 * n] = 0.0;
            t[j1 + 3 + j2 * n] = 0.0;
            reflect_cols3(q, n, j1, 0..n, u1, tau1);
            reflect_cols3(q, n, j2, 0..n, u2, tau2);
        }
    }
    if n2 == 2 {
        standardise(t, q, n, j1);
    }
    if n1 == 2 {
        standardise(t, q, n, j1 + n2);
    }
    Ok(())
}
