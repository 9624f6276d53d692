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
//!
//! The Hessenberg reduction and QR sweeps are in `qr`, the block swaps and their stability
//! tests in `swap`, the Householder reflections and plane rotations they share in `reflect`,
//! and the Bartels–Stewart Lyapunov solve in `lyapunov`.

use faer::{MatRef, c64};

use crate::{LtiError, Matrix};

mod lyapunov;
mod qr;
mod reflect;
mod swap;
pub use lyapunov::lyapunov;
use qr::{francis, hessenberg, standardise};
use swap::move_up;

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
