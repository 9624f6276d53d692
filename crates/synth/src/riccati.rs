//! Stabilising solution of the algebraic Riccati equations of H∞ synthesis.
//!
//! For the Hamiltonian `H = [A, R; −Q, −Aᵀ]` with symmetric `R` and `Q` (R indefinite in
//! H∞ problems), `X = Ric(H)` solves
//!
//! ```text
//! Aᵀ X + X A + X R X + Q = 0,    A + R X stable.
//! ```
//!
//! The stable invariant subspace is found with the matrix sign function (Newton iteration
//! with determinant scaling, Roberts 1971 / Byers 1987), after a symplectic diagonal
//! scaling `diag(D, D⁻¹)` that balances `A` and gives the quadratic and constant terms equal
//! norms (weighted plants put them decades apart). `X` is then the least-squares solution of
//! `[S₁₂; S₂₂ + I] X = −[S₁₁ + I; S₂₁]` for `S = sign(H)`. The result is checked, not
//! assumed: the relative residual, the closed-loop matrix `A + R X` (it must be stable), and,
//! when something fails, the Hamiltonian's eigenvalues, to say why `H ∉ dom(Ric)`.

use faer::MatRef;
use faer::linalg::solvers::{DenseSolveCore, SolveLstsqCore};
use lti::Matrix;
use lti::linalg::{balancing_scale, eigenvalues, eye, hcat, norm_fro, symmetric_part, vcat};

/// A stabilising Riccati solution with the numbers that qualify it.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// The solution `X` (symmetric).
    pub x: Matrix,
    /// Relative residual `‖AᵀX + XA + XRX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖R‖_F‖X‖²_F)`.
    pub residual: f64,
    /// Condition estimate of the basis `[S₁₂; S₂₂ + I]` of the least-squares step: the ratio
    /// of the largest to the smallest diagonal entry of its QR factor `R` (a lower bound of
    /// the 2-norm condition number, at no extra cost).
    pub basis_condition: f64,
    /// Condition estimate `(‖Q‖_F + ‖R‖_F ‖X‖²_F) / (‖X‖_F sep)`, with `sep` estimated by
    /// `2 min |Re λ(A + RX)|` (an upper bound of `sep(A_clᵀ, −A_cl)`, so this is optimistic
    /// for non-normal closed loops).
    pub condition: f64,
    /// Spectral abscissa of the closed-loop matrix `A + R X` (negative).
    pub closed_loop_abscissa: f64,
    /// Newton steps of the sign iteration.
    pub sign_iterations: usize,
}

/// Why a Hamiltonian has no stabilising Riccati solution in double precision.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CareFailure {
    /// The Hamiltonian has eigenvalues on or near the imaginary axis.
    #[error(
        "Hamiltonian has an eigenvalue at {re:.3e} {im:+.3e}j, on or near the imaginary axis (|Re λ|/|λ| = {relative:.1e}), so it is not in dom(Ric)"
    )]
    ImaginaryAxisEigenvalue {
        /// Real part of the eigenvalue nearest the axis.
        re: f64,
        /// Imaginary part (the frequency, rad/s).
        im: f64,
        /// `|Re λ| / max(|λ|, ‖H‖ eps)`.
        relative: f64,
    },
    /// The stable subspace is not a graph `[I; X]`: its basis is numerically singular.
    #[error(
        "the stable invariant subspace is not complementary to [0; I] (basis condition {condition:.1e}), so the Hamiltonian is not in dom(Ric)"
    )]
    IllConditionedBasis {
        /// Condition number of the basis.
        condition: f64,
    },
    /// The sign iteration did not converge.
    #[error(
        "matrix sign iteration did not converge in {iterations} steps (eigenvalues close to the imaginary axis)"
    )]
    NoConvergence {
        /// Steps taken.
        iterations: usize,
    },
    /// The computed `X` does not make `A + R X` stable or leaves a large residual.
    #[error(
        "the computed solution is not stabilising (abscissa of A + RX = {abscissa:.3e}) or inaccurate (relative residual {residual:.1e})"
    )]
    NotStabilising {
        /// Spectral abscissa of `A + R X`.
        abscissa: f64,
        /// Relative residual.
        residual: f64,
    },
}

const MAX_SIGN_ITERATIONS: usize = 60;
const RESIDUAL_LIMIT: f64 = 1e-8;
/// Relative distance `|Re λ|/|λ|` of a closed-loop eigenvalue of `A + RX` from the imaginary
/// axis below which the split of the Hamiltonian's spectrum is not trusted. Where γ_opt is set
/// by Hamiltonian eigenvalues reaching the axis, they leave it like `√(γ − γ_opt)`, so this
/// moves γ_opt by about `AXIS_MARGIN²` relative: nothing.
const AXIS_MARGIN: f64 = 1e-8;

/// Solves `AᵀX + XA + XRX + Q = 0` for the stabilising `X` (see the module documentation).
pub fn care(a: MatRef<'_, f64>, r: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<CareSolution, CareFailure> {
    let n = a.nrows();
    if n == 0 {
        return Ok(CareSolution {
            x: Matrix::zeros(0, 0),
            residual: 0.0,
            basis_condition: 1.0,
            condition: 0.0,
            closed_loop_abscissa: f64::NEG_INFINITY,
            sign_iterations: 0,
        });
    }
    // Diagonal balancing of A, times the scalar that gives R̃ and Q̃ equal norms.
    let (rn, qn) = (norm_fro(r), norm_fro(q));
    let equalise = if rn > 0.0 && qn > 0.0 {
        (rn / qn).sqrt().sqrt()
    } else {
        1.0
    };
    let d: Vec<f64> = balancing_scale(a).into_iter().map(|v| v * equalise).collect();
    // Scaled problem: Ã = D⁻¹ A D, R̃ = D⁻¹ R D⁻¹, Q̃ = D Q D, X = D⁻¹ X̃ D⁻¹.
    let a_s = Matrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
    let r_s = Matrix::from_fn(n, n, |i, j| r[(i, j)] / (d[i] * d[j]));
    let q_s = Matrix::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j]);
    let ham = vcat(&[
        hcat(&[a_s.as_ref(), r_s.as_ref()]).as_ref(),
        hcat(&[(-&q_s).as_ref(), (-a_s.transpose()).as_ref()]).as_ref(),
    ]);
    let diagnose = |fallback: CareFailure| imaginary_axis_diagnosis(ham.as_ref()).unwrap_or(fallback);
    let (sign, iterations) = matrix_sign(ham.as_ref()).ok_or_else(|| {
        diagnose(CareFailure::NoConvergence {
            iterations: MAX_SIGN_ITERATIONS,
        })
    })?;

    let s11 = sign.as_ref().submatrix(0, 0, n, n);
    let s12 = sign.as_ref().submatrix(0, n, n, n);
    let s21 = sign.as_ref().submatrix(n, 0, n, n);
    let s22 = sign.as_ref().submatrix(n, n, n, n);
    let lhs = vcat(&[s12, (s22 + eye(n)).as_ref()]);
    let rhs = -vcat(&[(s11 + eye(n)).as_ref(), s21]);
    let qr = lhs.as_ref().qr();
    let r_diag: Vec<f64> = (0..n).map(|i| qr.R()[(i, i)].abs()).collect();
    let basis_condition =
        r_diag.iter().fold(0.0f64, |a, &v| a.max(v)) / r_diag.iter().fold(f64::INFINITY, |a, &v| a.min(v));
    if !(basis_condition < 1e14) {
        return Err(diagnose(CareFailure::IllConditionedBasis {
            condition: basis_condition,
        }));
    }
    let mut sol = rhs;
    qr.solve_lstsq_in_place_with_conj(faer::Conj::No, sol.as_mut());
    let x_s = symmetric_part(sol.as_ref().subrows(0, n));
    let x = Matrix::from_fn(n, n, |i, j| x_s[(i, j)] / (d[i] * d[j]));

    let residual = relative_residual(a, r, q, x.as_ref());
    let a_cl = a + r * &x;
    let cl = eigenvalues(a_cl.as_ref()).map_err(|_| CareFailure::NotStabilising {
        abscissa: f64::NAN,
        residual,
    })?;
    let closed_loop_abscissa = cl.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    if !(closed_loop_abscissa < 0.0) || !(residual < RESIDUAL_LIMIT) {
        return Err(diagnose(CareFailure::NotStabilising {
            abscissa: closed_loop_abscissa,
            residual,
        }));
    }
    // A closed-loop eigenvalue within rounding distance of the imaginary axis means the
    // stable/unstable split is not decidable in double precision: H ∉ dom(Ric) numerically.
    // The distance is that of the matrix whose eigenvalues these are, A + RX: the Hamiltonian's
    // norm can be far larger (R = B2B2ᵀ of a nearly free control reaches 1e14 while the
    // closed loop's fastest mode is 2e7), and would flag well-separated slow modes. This is
    // a heuristic floor, not an error bound (forming RX can lose ε‖R‖‖X‖); the certificate's
    // level-set norm and bounded-real lemma judge the controller independently.
    let floor = 10.0 * f64::EPSILON * norm_fro(a_cl.as_ref());
    if let Some(l) = cl.iter().find(|l| l.re.abs() <= AXIS_MARGIN * l.norm() + floor) {
        return Err(CareFailure::ImaginaryAxisEigenvalue {
            re: l.re,
            im: l.im,
            relative: l.re.abs() / l.norm().max(floor),
        });
    }
    let sep = 2.0 * cl.iter().map(|l| l.re.abs()).fold(f64::INFINITY, f64::min);
    let xn = norm_fro(x.as_ref());
    let condition = if xn > 0.0 {
        (norm_fro(q) + norm_fro(r) * xn * xn) / (xn * sep)
    } else {
        0.0
    };
    Ok(CareSolution {
        x,
        residual,
        basis_condition,
        condition,
        closed_loop_abscissa,
        sign_iterations: iterations,
    })
}

/// Relative residual of the Riccati equation (see [`CareSolution::residual`]).
pub fn relative_residual(
    a: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> f64 {
    let res = a.transpose() * x + x * a + x * r * x + q;
    let xn = norm_fro(x);
    let scale = norm_fro(q) + 2.0 * norm_fro(a) * xn + norm_fro(r) * xn * xn;
    if scale == 0.0 {
        0.0
    } else {
        norm_fro(res.as_ref()) / scale
    }
}

/// Scaled Newton iteration for `sign(H)`; `None` when it does not converge.
///
/// It stops when the relative change falls below `1e-13 √m`, or when the change is already
/// small (below 1e-6) and has stopped shrinking quadratically: then rounding, amplified by
/// the conditioning of the sign function, is what is left, and the Riccati residual and the
/// closed-loop check downstream judge the result.
fn matrix_sign(h: MatRef<'_, f64>) -> Option<(Matrix, usize)> {
    let m = h.nrows();
    let mut z = h.to_owned();
    let mut previous = f64::INFINITY;
    for it in 1..=MAX_SIGN_ITERATIONS {
        let lu = z.as_ref().partial_piv_lu();
        let log_det: f64 = (0..m).map(|i| lu.U()[(i, i)].abs().ln()).sum();
        if !log_det.is_finite() {
            return None;
        }
        let inv = lu.inverse();
        // Determinant scaling while far from convergence; plain Newton near the end.
        let c = if previous > 1e-2 {
            (-log_det / m as f64).exp()
        } else {
            1.0
        };
        let (mut diff2, mut size2) = (0.0, 0.0);
        for j in 0..m {
            let (zj, ij) = (z.col_as_slice_mut(j), inv.col_as_slice(j));
            for (zv, &iv) in zj.iter_mut().zip(ij) {
                let next = 0.5 * (c * *zv + iv / c);
                diff2 += (next - *zv) * (next - *zv);
                size2 += next * next;
                *zv = next;
            }
        }
        let size = size2.sqrt();
        let change = diff2.sqrt() / size;
        if !size.is_finite() {
            return None;
        }
        if change <= 1e-13 * (m as f64).sqrt() || (change <= 1e-6 && change > 0.5 * previous) {
            return Some((z, it));
        }
        if it >= 24 && change > 1e-2 && change > 0.9 * previous {
            // Scaled Newton reaches the quadratic phase in about log₂(1/δ) steps for
            // eigenvalues at relative distance δ from the axis; still wandering (not shrinking)
            // after 24 means eigenvalues on (or within 1e-7 of) the imaginary axis. Steady
            // shrinking is the slow phase of very small eigenvalues: let it run.
            return None;
        }
        previous = change;
    }
    None
}

/// The eigenvalue of `H` nearest the imaginary axis, when it is near enough to explain a
/// failure.
fn imaginary_axis_diagnosis(h: MatRef<'_, f64>) -> Option<CareFailure> {
    let eig = eigenvalues(h).ok()?;
    let floor = norm_fro(h) * f64::EPSILON;
    let nearest = eig.iter().min_by(|x, y| {
        let rx = x.re.abs() / x.norm().max(floor);
        let ry = y.re.abs() / y.norm().max(floor);
        rx.total_cmp(&ry)
    })?;
    let relative = nearest.re.abs() / nearest.norm().max(floor);
    (relative < 1e-6).then_some(CareFailure::ImaginaryAxisEigenvalue {
        re: nearest.re,
        im: nearest.im,
        relative,
    })
}

/// Bounded-real lemma: for a stable `G = (A, B, C, D)` with `σ̄(D) < γ`, `‖G‖∞ < γ` exactly
/// when
///
/// ```text
/// AᵀX + XA + (XB + CᵀD)(γ²I − DᵀD)⁻¹(BᵀX + DᵀC) + CᵀC = 0
/// ```
///
/// has a stabilising solution `X ≥ 0`. Returns that solution, or why there is none: a proof
/// of an upper bound of the H∞ norm by a route independent of the level-set method.
pub fn bounded_real(g: &lti::StateSpace, gamma: f64) -> Result<CareSolution, CareFailure> {
    let (a, b, c, d) = (g.a(), g.b(), g.c(), g.d());
    let m = g.ninputs();
    let r = eye(m) * (gamma * gamma) - d.transpose() * d;
    let not_above_d = || CareFailure::NotStabilising {
        abscissa: f64::NAN,
        residual: f64::INFINITY,
    };
    let r_inv = lti::linalg::solve("γ²I − DᵀD", r.as_ref(), eye(m).as_ref()).map_err(|_| not_above_d())?;
    if lti::linalg::symmetric_eigenvalues(r.as_ref())
        .map_err(|_| not_above_d())?
        .first()
        .is_some_and(|&e| e <= 0.0)
    {
        return Err(not_above_d());
    }
    let a_r = a + b * &r_inv * d.transpose() * c;
    let r_r = symmetric_part((b * &r_inv * b.transpose()).as_ref());
    let q_r = symmetric_part((c.transpose() * (eye(g.noutputs()) + d * &r_inv * d.transpose()) * c).as_ref());
    care(a_r.as_ref(), r_r.as_ref(), q_r.as_ref())
}
