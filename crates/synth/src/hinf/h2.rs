//! The H2 (LQG) solutions of the normalised plant (`D12 = [0; I]`, `D21 = [0 I]`, `D22` set
//! aside): the γ → ∞ limits of the X∞ and Y∞ equations,
//!
//! ```text
//! X₂ = Ric([A − B2C12, −B2B2ᵀ; −C11ᵀC11, −(A − B2C12)ᵀ]),
//! Y₂ = Ric([(A − B12C2)ᵀ, −C2ᵀC2; −B11B11ᵀ, −(A − B12C2)]),
//! ```
//!
//! which exist under A1–A4, and the observer-based controller they give,
//! `u = F₂x̂ + D_K(y − C2x̂)`, `x̂' = Ax̂ + B2u − L₂(y − C2x̂)` with `F₂ = −(B2ᵀX₂ + C12)`,
//! `L₂ = −(Y₂C2ᵀ + B12)` and `D_K = −D1122` (which removes the part of `D11` a static gain
//! can cancel). Its closed loop has the poles of `A + B2F₂` and `A + L₂C2`, so it stabilises
//! the plant: its closed-loop H∞ norm is a certified upper bound of γ_opt, and
//! `√ρ(X₂Y₂)` a lower bound (`X∞(γ) ≥ X₂` and `Y∞(γ) ≥ Y₂` at every feasible γ).

use lti::interconnect::Partition;
use lti::{Matrix, StateSpace};

use super::riccati_pair::{Infeasible, RiccatiPair, min_eig_checked, spectral_radius};
use crate::riccati::care;

/// The H2 solutions and controller of a normalised plant.
#[derive(Debug, Clone)]
pub struct H2 {
    /// `X₂` and `Y₂` with the quantities of the H∞ test at γ = ∞ (`gamma` is infinite).
    pub pair: RiccatiPair,
    /// The controller `ũ = K₂ ỹ` of the normalised plant without `D22`.
    pub controller: StateSpace,
}

/// Solves the H2 Riccati equations and builds the controller; fails saying which equation
/// could not be solved and why.
pub fn h2(p: &Partition) -> Result<H2, String> {
    let (nz, nw) = (p.nz(), p.nw());
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let c11 = p.c1.as_ref().subrows(0, nz - ncon);
    let c12 = p.c1.as_ref().subrows(nz - ncon, ncon);
    let b11 = p.b1.as_ref().subcols(0, nw - nmeas);
    let b12 = p.b1.as_ref().subcols(nw - nmeas, nmeas);
    let sym = |m: Matrix| lti::linalg::symmetric_part(m.as_ref());

    let ax = &p.a - &p.b2 * c12;
    let rx = sym(-(&p.b2 * p.b2.transpose()));
    let qx = sym(c11.transpose() * c11);
    let ay = p.a.transpose() - p.c2.transpose() * b12.transpose();
    let ry = sym(-(p.c2.transpose() * &p.c2));
    let qy = sym(b11 * b11.transpose());
    let (x, y) = rayon::join(
        || care(ax.as_ref(), rx.as_ref(), qx.as_ref()),
        || care(ay.as_ref(), ry.as_ref(), qy.as_ref()),
    );
    let fail = |e: Infeasible| format!("H2 {e}");
    let x = x.map_err(|e| fail(Infeasible::XRiccati(e)))?;
    let y = y.map_err(|e| fail(Infeasible::YRiccati(e)))?;
    let x_min_eig =
        min_eig_checked(x.x.as_ref()).map_err(|min_eig| fail(Infeasible::XIndefinite { min_eig }))?;
    let y_min_eig =
        min_eig_checked(y.x.as_ref()).map_err(|min_eig| fail(Infeasible::YIndefinite { min_eig }))?;
    let rho_xy = spectral_radius((&x.x * &y.x).as_ref());

    let f2 = -(p.b2.transpose() * &x.x + c12);
    let l2 = -(&y.x * p.c2.transpose() + b12);
    let d_k = -p.d11.as_ref().submatrix(nz - ncon, nw - nmeas, ncon, nmeas);
    let b2_dk = &p.b2 * &d_k;
    let a_k = &p.a + &p.b2 * &f2 + &l2 * &p.c2 - &b2_dk * &p.c2;
    let b_k = &b2_dk - &l2;
    let c_k = &f2 - &d_k * &p.c2;
    let controller =
        StateSpace::new(a_k, b_k, c_k, d_k.to_owned()).map_err(|e| format!("H2 controller: {e}"))?;
    let n = p.a.nrows();
    // F and L in the layout of the H∞ test (rows nw + ncon, columns nz + nmeas): at γ = ∞
    // the disturbance parts vanish.
    let f = Matrix::from_fn(nw + ncon, n, |i, j| if i >= nw { f2[(i - nw, j)] } else { 0.0 });
    let l = Matrix::from_fn(n, nz + nmeas, |i, j| if j >= nz { l2[(i, j - nz)] } else { 0.0 });
    Ok(H2 {
        pair: RiccatiPair {
            gamma: f64::INFINITY,
            x,
            y,
            x_min_eig,
            y_min_eig,
            rho_xy,
            f,
            l,
        },
        controller,
    })
}
