//! Reordering by direct swapping of adjacent 1×1/2×2 diagonal blocks (Bai–Demmel, dlaexc)
//! with the weak and the strong stability test, driven like dtrexc.

use super::lyapunov::solve_small_sylvester;
use super::reflect::{givens, householder, reflect_cols3, reflect_rows, rotate_cols, rotate_rows};
use super::*;

/// Moves the diagonal block starting at row `from` up to start at row `to < from` by
/// adjacent swaps (the upward branch of dtrexc). `Err(row)` names the swap that was
/// rejected.
pub(super) fn move_up(t: &mut [f64], q: &mut [f64], n: usize, from: usize, to: usize) -> Result<(), usize> {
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
