//! State balancing of the generalized plant before the Riccati equations (as SLICOT
//! `TB01ID` does): a diagonal similarity `x = T x̃` with `T` made of powers of two, so that
//! the rows and columns of the system matrix `[A B; C 0]`, restricted to the states, have
//! comparable norms. Plants with poles decades apart and weights of very different gains
//! put the entries of `A`, `B` and `C` many decades apart; the Hamiltonians inherit that.
//!
//! Powers of two make the scaling exact in floating point. The controller maps `y` to `u`
//! and does not depend on the plant's state coordinates, so nothing needs undoing on it; the
//! certificate is computed on the user's plant. The inputs and outputs are scaled by the
//! normalisation that follows ([`super::normalize`]: `D12 → [0; I]`, `D21 → [0 I]`); the
//! exogenous inputs and performance outputs only get orthogonal changes there, since any
//! other scaling would change `‖T_zw‖∞`, and the Riccati solver equalises its quadratic and
//! constant terms by a scalar, which is what a γ scaling of `z` would do.

use lti::Matrix;
use lti::interconnect::Partition;

/// Sweeps of the balancing iteration (TB01ID converges in a few; this is a safety bound).
const MAX_SWEEPS: usize = 40;
/// A sweep that changes no row/column sum by more than this factor ends the iteration.
const CONVERGED: f64 = 0.95;
/// Largest scaling exponent (`2^±64`): a state that no input reaches and no output sees is
/// left alone rather than scaled without bound.
const MAX_EXPONENT: i32 = 64;

/// The balanced plant and the scaling `x = diag(t) x̃`.
#[derive(Debug, Clone)]
pub struct Balanced {
    /// `(T⁻¹AT, T⁻¹B, CT, D)` in the same partition.
    pub plant: Partition,
    /// The diagonal of `T` (powers of two).
    pub t: Vec<f64>,
}

/// Balances the states of `p` (see the module documentation).
pub fn balance_states(p: &Partition) -> Balanced {
    let n = p.a.nrows();
    let mut exponent = vec![0i32; n];
    let scale = |e: i32| 2f64.powi(e);
    for _ in 0..MAX_SWEEPS {
        let mut converged = true;
        for i in 0..n {
            let ti = scale(exponent[i]);
            // Column i of [A; C] and row i of [A B], in the current coordinates, without A_ii.
            let mut col = 0.0;
            let mut row = 0.0;
            for (j, &ej) in exponent.iter().enumerate() {
                if j != i {
                    let tj = scale(ej);
                    col += (p.a[(j, i)] * ti / tj).abs();
                    row += (p.a[(i, j)] * tj / ti).abs();
                }
            }
            for k in 0..p.c1.nrows() {
                col += (p.c1[(k, i)] * ti).abs();
            }
            for k in 0..p.c2.nrows() {
                col += (p.c2[(k, i)] * ti).abs();
            }
            for k in 0..p.b1.ncols() {
                row += (p.b1[(i, k)] / ti).abs();
            }
            for k in 0..p.b2.ncols() {
                row += (p.b2[(i, k)] / ti).abs();
            }
            if !(col > 0.0 && row > 0.0 && col.is_finite() && row.is_finite()) {
                continue;
            }
            // Scaling state i by 2^k multiplies col by 2^k and divides row by 2^k.
            let (mut c, mut r, mut k) = (col, row, 0i32);
            while c < r / 2.0 && exponent[i] + k < MAX_EXPONENT {
                c *= 2.0;
                r /= 2.0;
                k += 1;
            }
            while c >= 2.0 * r && exponent[i] + k > -MAX_EXPONENT {
                c /= 2.0;
                r *= 2.0;
                k -= 1;
            }
            if k != 0 && c + r < CONVERGED * (col + row) {
                exponent[i] += k;
                converged = false;
            }
        }
        if converged {
            break;
        }
    }
    let t: Vec<f64> = exponent.iter().map(|&e| scale(e)).collect();
    let rows = |m: &Matrix| Matrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] / t[i]);
    let cols = |m: &Matrix| Matrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * t[j]);
    let plant = Partition {
        a: Matrix::from_fn(n, n, |i, j| p.a[(i, j)] * t[j] / t[i]),
        b1: rows(&p.b1),
        b2: rows(&p.b2),
        c1: cols(&p.c1),
        c2: cols(&p.c2),
        d11: p.d11.clone(),
        d12: p.d12.clone(),
        d21: p.d21.clone(),
        d22: p.d22.clone(),
    };
    Balanced { plant, t }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant(a: Matrix, b: Matrix, c: Matrix) -> Partition {
        let (m, p) = (b.ncols(), c.nrows());
        Partition {
            a,
            b1: b.clone(),
            b2: b,
            c1: c.clone(),
            c2: c,
            d11: Matrix::zeros(p, m),
            d12: Matrix::zeros(p, m),
            d21: Matrix::zeros(p, m),
            d22: Matrix::zeros(p, m),
        }
    }

    #[test]
    fn badly_scaled_chain_is_balanced_exactly() {
        // ẋ1 = −x1 + 1e6 x2, ẋ2 = −1e-3 x2 + u, y = 1e-4 x1.
        let a = Matrix::from_fn(2, 2, |i, j| [[-1.0, 1e6], [0.0, -1e-3]][i][j]);
        let b = Matrix::from_fn(2, 1, |i, _| [0.0, 1.0][i]);
        let c = Matrix::from_fn(1, 2, |_, j| [1e-4, 0.0][j]);
        let p = plant(a, b, c);
        let bal = balance_states(&p);
        for &t in &bal.t {
            assert_eq!(t.log2().fract(), 0.0, "powers of two");
        }
        // The similarity is exact: T · Ã · T⁻¹ reproduces A bit for bit.
        for i in 0..2 {
            for j in 0..2 {
                assert_eq!(bal.plant.a[(i, j)] * bal.t[i] / bal.t[j], p.a[(i, j)]);
            }
        }
        let before = p.a[(0, 1)].abs().max(1.0) / p.c1[(0, 0)].abs();
        let after = bal.plant.a[(0, 1)].abs().max(1.0) / bal.plant.c1[(0, 0)].abs();
        assert!(after < before * 1e-3, "spread {before:.1e} → {after:.1e}");
    }

    #[test]
    fn unreached_state_is_left_alone() {
        let a = Matrix::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 });
        let b = Matrix::from_fn(2, 1, |i, _| [1.0, 0.0][i]);
        let c = Matrix::from_fn(1, 2, |_, j| [1.0, 0.0][j]);
        let bal = balance_states(&plant(a, b, c));
        assert_eq!(bal.t[1], 1.0);
    }
}
