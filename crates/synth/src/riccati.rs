//! Stabilising solution of the algebraic Riccati equations of H∞ synthesis.
//!
//! For the Hamiltonian `H = [A, R; −Q, −Aᵀ]` with symmetric `R` and `Q` (R indefinite in
//! H∞ problems), `X = Ric(H)` solves
//!
//! ```text
//! Aᵀ X + X A + X R X + Q = 0,    A + R X stable.
//! ```
//!
//! The stable invariant subspace is found from the real Schur form of the Hamiltonian
//! ([`lti::linalg::schur`]), after a symplectic diagonal scaling `diag(D, D⁻¹)` that balances
//! `A` and gives the quadratic and constant terms equal norms (weighted plants put them
//! decades apart): the eigenvalues with `Re λ < 0` are reordered to the leading block, whose
//! Schur vectors `[U₁₁; U₂₁]` span that subspace, and `X = U₂₁ U₁₁⁻¹`. While the residual is
//! above rounding level, Newton (Kleinman) steps refine `X`: each solves the Lyapunov
//! equation `(A + RX)ᵀ Δ + Δ (A + RX) + Res(X) = 0` on the real Schur form of `A + RX`, and
//! is kept only if it lowers the residual. The result is checked, not assumed: the relative
//! residual, the closed-loop matrix `A + R X` (it must be stable), and, when something fails,
//! the Hamiltonian's eigenvalues, to say why `H ∉ dom(Ric)`.
//!
//! When the Schur route's `X` fails those checks, the stable subspace is computed a second
//! way, by the matrix sign function (scaled Newton iteration, Roberts 1971 / Byers 1987),
//! and its `X` goes through the same refinement and checks. Measured on the paper's
//! MB-PD/H∞ plant near γ_opt, where `Y∞` has condition 5e6 and the Hamiltonian clusters of
//! near-integrator weights: the Schur route's `X` there can come out not stabilising, while
//! the sign function's passes; everywhere else the Schur route is faster and at least as
//! accurate ([`CareSolution::method`] says which route gave the solution).

use faer::linalg::solvers::{DenseSolveCore, Solve, SolveLstsqCore};
use faer::{MatRef, c64};
use lti::linalg::schur::{lyapunov, real_schur, reorder};
use lti::linalg::{balancing_scale, eigenvalues, eye, hcat, norm_fro, singular_values, symmetric_part, vcat};
use lti::{LtiError, Matrix};

/// A stabilising Riccati solution with the numbers that qualify it.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// The solution `X` (symmetric).
    pub x: Matrix,
    /// Relative residual `‖AᵀX + XA + XRX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖R‖_F‖X‖²_F)`.
    pub residual: f64,
    /// 2-norm condition number `σ_max/σ_min` of `U₁₁`, the top block of the orthonormal
    /// basis `[U₁₁; U₂₁]` of the stable subspace (of the scaled Hamiltonian) that `X = U₂₁ U₁₁⁻¹`
    /// inverts.
    pub basis_condition: f64,
    /// Condition estimate `(‖Q‖_F + ‖R‖_F ‖X‖²_F) / (‖X‖_F sep)`, with `sep` estimated by
    /// `2 min |Re λ(A + RX)|` (an upper bound of `sep(A_clᵀ, −A_cl)`, so this is optimistic
    /// for non-normal closed loops).
    pub condition: f64,
    /// Spectral abscissa of the closed-loop matrix `A + R X` (negative).
    pub closed_loop_abscissa: f64,
    /// Newton refinement steps taken and kept (each lowered the residual).
    pub newton_steps: usize,
    /// Which route gave the stable subspace.
    pub method: CareMethod,
}

/// How the stable invariant subspace of the Hamiltonian was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareMethod {
    /// Ordered real Schur form.
    Schur,
    /// Matrix sign function (after the Schur route's solution failed its checks).
    Sign,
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
    /// The real Schur form of the Hamiltonian could not be computed or reordered.
    #[error("real Schur form of the Hamiltonian: {0}")]
    Schur(LtiError),
    /// The computed spectrum of the Hamiltonian does not split n/n although no eigenvalue is
    /// near the imaginary axis: rounding (a badly scaled Hamiltonian), not a verdict.
    #[error(
        "the computed spectrum of the Hamiltonian has {stable} eigenvalues in the open left half-plane, not {n}, though none is within {UNSPLIT_AXIS_REL:.0e} of the imaginary axis (nearest: |Re λ|/|λ| = {relative:.1e}): rounding in a badly scaled Hamiltonian"
    )]
    UnsplitSpectrum {
        /// Eigenvalues computed in the open left half-plane.
        stable: usize,
        /// The order n (half the Hamiltonian's).
        n: usize,
        /// `|Re λ|/|λ|` of the eigenvalue nearest the axis.
        relative: f64,
    },
    /// The computed `X` does not make `A + R X` stable or leaves a large residual.
    #[error(
        "the computed solution is not stabilising (abscissa of A + RX = {abscissa:.3e}) or inaccurate (relative residual {residual:.1e}, stable-subspace basis condition {basis_condition:.1e})"
    )]
    NotStabilising {
        /// Spectral abscissa of `A + R X`.
        abscissa: f64,
        /// Relative residual.
        residual: f64,
        /// Condition number of the stable-subspace basis that `X` was formed from (a large
        /// one makes `X` inaccurate whatever the residual says).
        basis_condition: f64,
    },
}

/// Relative distance `|Re λ|/|λ|` of the eigenvalue nearest the imaginary axis at or above
/// which a spectrum that does not split n/n is put down to rounding
/// ([`CareFailure::UnsplitSpectrum`]) rather than to eigenvalues on the axis: an eigenvalue
/// that rounding moves across the axis lies within about `ε ‖H‖ κ` of it, far below this.
pub const UNSPLIT_AXIS_REL: f64 = 1e-3;

/// Relative residual above which the solution is refused.
const RESIDUAL_LIMIT: f64 = 1e-8;
/// Relative residual above which Newton steps are tried: below it the residual is at
/// rounding level and a step cannot improve it.
const REFINE_ABOVE: f64 = 1e-12;
/// Condition number of `U₁₁` above which the stable subspace is not taken for a graph
/// `[I; X]`: `X` would lose all accuracy (`κ ε ≳ 1e-2`).
const BASIS_LIMIT: f64 = 1e14;
/// Most Newton steps: from an `X` accurate to `κ ε`, quadratic convergence reaches rounding in
/// two or three; more means the steps have stopped helping.
const MAX_NEWTON_STEPS: usize = 4;
/// Steps of the sign iteration before it is declared not converging.
const MAX_SIGN_ITERATIONS: usize = 60;
/// Relative distance `|Re λ|/|λ|` of a closed-loop eigenvalue of `A + RX` from the imaginary
/// axis below which the split of the Hamiltonian's spectrum is not trusted. Where γ_opt is set
/// by Hamiltonian eigenvalues reaching the axis, they leave it like `√(γ − γ_opt)`, so this
/// moves γ_opt by about `AXIS_MARGIN²` relative: nothing.
const AXIS_MARGIN: f64 = 1e-8;

/// Solves `AᵀX + XA + XRX + Q = 0` for the stabilising `X` (see the module documentation).
///
/// **Purpose.** The stabilising solution of an algebraic Riccati equation with symmetric `R`
/// and `Q` (the X∞, Y∞, H2 and bounded-real equations of the H∞ synthesis).
///
/// **Method.** The stable invariant subspace `[U₁₁; U₂₁]` of the Hamiltonian
/// `[A R; −Q −Aᵀ]` by an ordered real Schur form, `X = U₂₁ U₁₁⁻¹`, then at most
/// `MAX_NEWTON_STEPS` Newton (Kleinman) steps while they lower the residual; the matrix sign
/// function when the Schur route's `X` fails its checks.
///
/// **Numerical aspects.** Refused when a Hamiltonian eigenvalue lies within `AXIS_MARGIN` of
/// the imaginary axis, when `U₁₁` is too ill-conditioned for `X` to carry any accuracy, or
/// when the residual or the closed-loop abscissa of `A + R X` says `X` is not the stabilising
/// solution; the solution records its residual, basis condition and route.
///
/// **Errors.** [`CareFailure`], with the numbers that decided it.
pub fn care(a: MatRef<'_, f64>, r: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<CareSolution, CareFailure> {
    let n = a.nrows();
    if n == 0 {
        return Ok(CareSolution {
            x: Matrix::zeros(0, 0),
            residual: 0.0,
            basis_condition: 1.0,
            condition: 0.0,
            closed_loop_abscissa: f64::NEG_INFINITY,
            newton_steps: 0,
            method: CareMethod::Schur,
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
    let scaled = Scaled {
        a: a_s.as_ref(),
        r: r_s.as_ref(),
        q: q_s.as_ref(),
        d: &d,
    };
    let schur = schur_subspace(ham.as_ref(), n)
        .map_err(diagnose)
        .and_then(|(x_s, basis)| finish(a, r, q, &scaled, x_s, basis, CareMethod::Schur).map_err(diagnose));
    match schur {
        Ok(solution) => Ok(solution),
        Err(schur_failure) => sign_subspace(ham.as_ref(), n)
            .and_then(|(x_s, basis)| finish(a, r, q, &scaled, x_s, basis, CareMethod::Sign))
            .map_err(|_| schur_failure),
    }
}

/// The scaled problem `Ã = D⁻¹ A D`, `R̃ = D⁻¹ R D⁻¹`, `Q̃ = D Q D` and the scaling `D`.
struct Scaled<'a> {
    a: MatRef<'a, f64>,
    r: MatRef<'a, f64>,
    q: MatRef<'a, f64>,
    d: &'a [f64],
}

/// `X̃` of the scaled problem from the ordered real Schur form of its Hamiltonian, with the
/// condition number of `U₁₁`.
fn schur_subspace(ham: MatRef<'_, f64>, n: usize) -> Result<(Matrix, f64), CareFailure> {
    let mut schur = real_schur(ham).map_err(CareFailure::Schur)?;
    let spectrum = schur.eigenvalues();
    let stable = spectrum.iter().filter(|l| l.re < 0.0).count();
    if stable != n {
        return Err(match nearest_to_axis(&spectrum, norm_fro(ham)) {
            CareFailure::ImaginaryAxisEigenvalue { relative, .. } if relative >= UNSPLIT_AXIS_REL => {
                CareFailure::UnsplitSpectrum { stable, n, relative }
            }
            on_axis => on_axis,
        });
    }
    reorder(&mut schur, |l| l.re < 0.0).map_err(CareFailure::Schur)?;
    let u11 = schur.q.as_ref().submatrix(0, 0, n, n);
    let u21 = schur.q.as_ref().submatrix(n, 0, n, n);
    let sv = singular_values(u11).map_err(CareFailure::Schur)?;
    let basis_condition = sv[0] / sv[n - 1];
    if !(basis_condition < BASIS_LIMIT) {
        return Err(CareFailure::IllConditionedBasis {
            condition: basis_condition,
        });
    }
    // X U₁₁ = U₂₁ with X symmetric: U₁₁ᵀ X = U₂₁ᵀ.
    let x_s = symmetric_part(u11.transpose().partial_piv_lu().solve(u21.transpose()).as_ref());
    Ok((x_s, basis_condition))
}

/// `X̃` of the scaled problem from `S = sign(H)`: the least-squares solution of
/// `[S₁₂; S₂₂ + I] X = −[S₁₁ + I; S₂₁]`, with the condition estimate of that basis (the ratio
/// of the extreme diagonal entries of its QR factor).
fn sign_subspace(ham: MatRef<'_, f64>, n: usize) -> Result<(Matrix, f64), CareFailure> {
    let sign = matrix_sign(ham).ok_or(CareFailure::Schur(LtiError::NoConvergence {
        routine: "matrix sign function",
    }))?;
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
    if !(basis_condition < BASIS_LIMIT) {
        return Err(CareFailure::IllConditionedBasis {
            condition: basis_condition,
        });
    }
    let mut sol = rhs;
    qr.solve_lstsq_in_place_with_conj(faer::Conj::No, sol.as_mut());
    Ok((symmetric_part(sol.as_ref().subrows(0, n)), basis_condition))
}

/// Refines `X̃` by Newton steps, undoes the scaling and checks the solution on the user's
/// `(A, R, Q)`: residual, stability of `A + RX` and its distance from the imaginary axis.
fn finish(
    a: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    scaled: &Scaled<'_>,
    mut x_s: Matrix,
    basis_condition: f64,
    method: CareMethod,
) -> Result<CareSolution, CareFailure> {
    let n = a.nrows();
    let d = scaled.d;
    let unscale = |x_s: &Matrix| Matrix::from_fn(n, n, |i, j| x_s[(i, j)] / (d[i] * d[j]));
    let mut x = unscale(&x_s);
    let mut residual = relative_residual(a, r, q, x.as_ref());
    let mut newton_steps = 0;
    while newton_steps < MAX_NEWTON_STEPS && !(residual <= REFINE_ABOVE) {
        let Some(next_s) = newton_step(scaled.a, scaled.r, scaled.q, x_s.as_ref()) else {
            break;
        };
        let next = unscale(&next_s);
        let next_residual = relative_residual(a, r, q, next.as_ref());
        if !(next_residual < residual) {
            break;
        }
        (x_s, x, residual) = (next_s, next, next_residual);
        newton_steps += 1;
    }
    let a_cl = a + r * &x;
    let cl = eigenvalues(a_cl.as_ref()).map_err(|_| CareFailure::NotStabilising {
        abscissa: f64::NAN,
        residual,
        basis_condition,
    })?;
    let closed_loop_abscissa = cl.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    if !(closed_loop_abscissa < 0.0) || !(residual < RESIDUAL_LIMIT) {
        return Err(CareFailure::NotStabilising {
            abscissa: closed_loop_abscissa,
            residual,
            basis_condition,
        });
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
        newton_steps,
        method,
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

/// One Newton (Kleinman) step from `X`: solves `(A + RX)ᵀ Δ + Δ (A + RX) + Res(X) = 0` and
/// returns `X + Δ` (symmetrised); `None` when the Schur form of `A + RX` fails.
fn newton_step(
    a: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> Option<Matrix> {
    let a_cl = a + r * x;
    let res = a.transpose() * x + x * a + x * r * x + q;
    let schur = real_schur(a_cl.as_ref()).ok()?;
    let delta = lyapunov(&schur, symmetric_part(res.as_ref()).as_ref()).ok()?;
    Some(symmetric_part((x + delta).as_ref()))
}

/// Scaled Newton iteration for `sign(H)`; `None` when it does not converge.
///
/// It stops when the relative change falls below `1e-13 √m`, or when the change is already
/// small (below 1e-6) and has stopped shrinking quadratically: then rounding, amplified by
/// the conditioning of the sign function, is what is left, and the Riccati residual and the
/// closed-loop check downstream judge the result.
fn matrix_sign(h: MatRef<'_, f64>) -> Option<Matrix> {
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
            return Some(z);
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

/// Why a Hamiltonian whose spectrum `eig` does not split `n`/`n` across the imaginary axis
/// is not in `dom(Ric)`: its eigenvalue nearest the axis (relative to `max(|λ|, ‖H‖ ε)`).
fn nearest_to_axis(eig: &[c64], h_norm: f64) -> CareFailure {
    let floor = h_norm * f64::EPSILON;
    let relative = |l: &c64| l.re.abs() / l.norm().max(floor);
    let nearest = eig
        .iter()
        .min_by(|x, y| relative(x).total_cmp(&relative(y)))
        .copied()
        .unwrap_or(c64::new(0.0, 0.0));
    CareFailure::ImaginaryAxisEigenvalue {
        re: nearest.re,
        im: nearest.im,
        relative: relative(&nearest),
    }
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
        basis_condition: f64::NAN,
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
