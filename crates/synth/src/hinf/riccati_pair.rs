//! The feasibility test at one level γ (Glover–Doyle 1988; Zhou, Doyle & Glover, *Robust and
//! Optimal Control*, Thm 17.1), for a normalised plant (`D12 = [0; I]`, `D21 = [0 I]`) with
//! `D22` set aside:
//!
//! ```text
//! γ > max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]),
//! X∞ = Ric(H∞) ≥ 0,  Y∞ = Ric(J∞) ≥ 0,  ρ(X∞ Y∞) < γ²,
//! H∞ = [A 0; −C1ᵀC1 −Aᵀ] − [B; −C1ᵀD1•] R⁻¹ [D1•ᵀC1 Bᵀ],   R = D1•ᵀD1• − diag(γ²I, 0),
//! J∞ = [Aᵀ 0; −B1B1ᵀ −A] − [Cᵀ; −B1D•1ᵀ] R̃⁻¹ [D•1B1ᵀ C],   R̃ = D•1D•1ᵀ − diag(γ²I, 0),
//! ```
//!
//! with `D1• = [D11 D12]`, `D•1 = [D11; D21]`, `B = [B1 B2]`, `C = [C1; C2]`.

use faer::MatRef;
use lti::Matrix;
use lti::interconnect::Partition;
use lti::linalg::{eye, hcat, sigma_max, solve, symmetric_eigenvalues, vcat};

use crate::riccati::{CareFailure, CareSolution, care};

/// Both Riccati solutions at one γ, with the quantities of the feasibility test.
#[derive(Debug, Clone)]
pub struct RiccatiPair {
    /// The level.
    pub gamma: f64,
    /// `X∞` with its residual and condition.
    pub x: CareSolution,
    /// `Y∞` with its residual and condition.
    pub y: CareSolution,
    /// Smallest eigenvalue of `X∞`.
    pub x_min_eig: f64,
    /// Smallest eigenvalue of `Y∞`.
    pub y_min_eig: f64,
    /// Spectral radius `ρ(X∞ Y∞)`.
    pub rho_xy: f64,
    /// `F = −R⁻¹[D1•ᵀC1 + BᵀX∞]` ((nw + ncon) × n).
    pub f: Matrix,
    /// `L = −[B1D•1ᵀ + Y∞Cᵀ] R̃⁻¹` (n × (nz + nmeas)).
    pub l: Matrix,
}

/// Why a level γ is not achievable (or not decidable in double precision).
#[derive(Debug, Clone, PartialEq)]
pub enum Infeasible {
    /// γ is not above the `D11` bound.
    BelowD11Bound {
        /// `max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ])`.
        bound: f64,
    },
    /// `H∞ ∉ dom(Ric)`.
    XRiccati(CareFailure),
    /// `J∞ ∉ dom(Ric)`.
    YRiccati(CareFailure),
    /// `X∞` is not positive semidefinite.
    XIndefinite {
        /// Smallest eigenvalue.
        min_eig: f64,
    },
    /// `Y∞` is not positive semidefinite.
    YIndefinite {
        /// Smallest eigenvalue.
        min_eig: f64,
    },
    /// The coupling condition fails.
    Coupling {
        /// `ρ(X∞Y∞)/γ²` (must be below 1).
        ratio: f64,
    },
}

impl std::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BelowD11Bound { bound } => write!(f, "γ is not above the D11 bound {bound:.3e}"),
            Self::XRiccati(e) => write!(f, "X∞ Riccati: {e}"),
            Self::YRiccati(e) => write!(f, "Y∞ Riccati: {e}"),
            Self::XIndefinite { min_eig } => {
                write!(f, "X∞ is not positive semidefinite (min eig {min_eig:.3e})")
            }
            Self::YIndefinite { min_eig } => {
                write!(f, "Y∞ is not positive semidefinite (min eig {min_eig:.3e})")
            }
            Self::Coupling { ratio } => write!(
                f,
                "coupling condition fails: ρ(X∞Y∞)/γ² = {}",
                super::error::show_ratio(*ratio)
            ),
        }
    }
}

impl Infeasible {
    /// Whether the level is undecided rather than infeasible: a Riccati equation could not
    /// be solved to accuracy (residual, basis condition or convergence), which says nothing
    /// about the level itself. Eigenvalues on the imaginary axis, indefinite solutions, the
    /// coupling condition and the D11 bound are verdicts.
    pub fn is_numerical(&self) -> bool {
        match self {
            Self::XRiccati(e) | Self::YRiccati(e) => {
                !matches!(e, CareFailure::ImaginaryAxisEigenvalue { .. })
            }
            _ => false,
        }
    }
}

/// `max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ])`: no γ at or below it is achievable.
pub fn d11_bound(p: &Partition) -> f64 {
    let (nz, nw) = (p.nz(), p.nw());
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let rows = p.d11.as_ref().subrows(0, nz - ncon);
    let cols = p.d11.as_ref().subcols(0, nw - nmeas);
    let s1 = sigma_max(rows).unwrap_or(f64::INFINITY);
    let s2 = sigma_max(cols).unwrap_or(f64::INFINITY);
    s1.max(s2)
}

/// Relative tolerance on the semidefiniteness of `X∞`, `Y∞`.
const PSD_TOL: f64 = 1e-9;
/// Relative margin above the D11 bound below which a level counts as not above it: `R` and
/// `R̃` are singular there to rounding.
const D11_MARGIN: f64 = 1e-12;

/// Runs the feasibility test at γ on the normalised plant.
pub fn riccati_pair(p: &Partition, gamma: f64) -> Result<RiccatiPair, Infeasible> {
    let bound = d11_bound(p);
    if !(gamma > bound * (1.0 + D11_MARGIN)) {
        return Err(Infeasible::BelowD11Bound { bound });
    }
    let (nz, nw) = (p.nz(), p.nw());
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let g2 = gamma * gamma;
    let b = hcat(&[p.b1.as_ref(), p.b2.as_ref()]);
    let c = vcat(&[p.c1.as_ref(), p.c2.as_ref()]);
    let d1dot = hcat(&[p.d11.as_ref(), p.d12.as_ref()]);
    let ddot1 = vcat(&[p.d11.as_ref(), p.d21.as_ref()]);

    let r = d1dot.transpose() * &d1dot - selector(nw + ncon, nw) * g2;
    let rt = &ddot1 * ddot1.transpose() - selector(nz + nmeas, nz) * g2;
    let singular = |_| Infeasible::BelowD11Bound { bound };
    let r_inv = solve("R", r.as_ref(), eye(nw + ncon).as_ref()).map_err(singular)?;
    let rt_inv = solve("R̃", rt.as_ref(), eye(nz + nmeas).as_ref()).map_err(singular)?;

    // X∞: A_x = A − B R⁻¹ D1•ᵀ C1, R_x = −B R⁻¹ Bᵀ, Q_x = C1ᵀ (I − D1• R⁻¹ D1•ᵀ) C1.
    let ax = &p.a - &b * &r_inv * d1dot.transpose() * &p.c1;
    let rx = sym(-(&b * &r_inv * b.transpose()));
    let qx = sym(p.c1.transpose() * (eye(nz) - &d1dot * &r_inv * d1dot.transpose()) * &p.c1);
    // Y∞: A_y = Aᵀ − Cᵀ R̃⁻¹ D•1 B1ᵀ, R_y = −Cᵀ R̃⁻¹ C, Q_y = B1 (I − D•1ᵀ R̃⁻¹ D•1) B1ᵀ.
    let ay = p.a.transpose() - c.transpose() * &rt_inv * &ddot1 * p.b1.transpose();
    let ry = sym(-(c.transpose() * &rt_inv * &c));
    let qy = sym(&p.b1 * (eye(nw) - ddot1.transpose() * &rt_inv * &ddot1) * p.b1.transpose());
    // The two equations are independent: solve them on two threads.
    let (x, y) = rayon::join(
        || care(ax.as_ref(), rx.as_ref(), qx.as_ref()),
        || care(ay.as_ref(), ry.as_ref(), qy.as_ref()),
    );
    let x = x.map_err(Infeasible::XRiccati)?;
    let x_min_eig = min_eig_checked(x.x.as_ref()).map_err(|min_eig| Infeasible::XIndefinite { min_eig })?;
    let y = y.map_err(Infeasible::YRiccati)?;
    let y_min_eig = min_eig_checked(y.x.as_ref()).map_err(|min_eig| Infeasible::YIndefinite { min_eig })?;
    let rho_xy = spectral_radius((&x.x * &y.x).as_ref());
    if !(rho_xy < g2) {
        return Err(Infeasible::Coupling { ratio: rho_xy / g2 });
    }
    let f = -(&r_inv * (d1dot.transpose() * &p.c1 + b.transpose() * &x.x));
    let l = -((&p.b1 * ddot1.transpose() + &y.x * c.transpose()) * &rt_inv);
    Ok(RiccatiPair {
        gamma,
        x,
        y,
        x_min_eig,
        y_min_eig,
        rho_xy,
        f,
        l,
    })
}

/// `diag(I_k, 0)` of size `n`.
fn selector(n: usize, k: usize) -> Matrix {
    Matrix::from_fn(n, n, |i, j| if i == j && i < k { 1.0 } else { 0.0 })
}

fn sym(m: Matrix) -> Matrix {
    lti::linalg::symmetric_part(m.as_ref())
}

/// The smallest eigenvalue of a symmetric matrix, or `Err(it)` when it is negative beyond
/// [`PSD_TOL`] relative to the largest magnitude (or the eigenvalues cannot be computed).
pub(crate) fn min_eig_checked(m: MatRef<'_, f64>) -> Result<f64, f64> {
    let eig = symmetric_eigenvalues(m).map_err(|_| f64::NAN)?;
    let Some(&min) = eig.first() else { return Ok(0.0) };
    let largest = eig.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if min < -PSD_TOL * largest.max(f64::MIN_POSITIVE) {
        Err(min)
    } else {
        Ok(min)
    }
}

/// `ρ(M)`; for `M = X Y` with `X, Y ≥ 0` the eigenvalues are real and non-negative.
pub(crate) fn spectral_radius(m: MatRef<'_, f64>) -> f64 {
    lti::linalg::eigenvalues(m)
        .map(|e| e.iter().map(|l| l.norm()).fold(0.0, f64::max))
        .unwrap_or(f64::INFINITY)
}
