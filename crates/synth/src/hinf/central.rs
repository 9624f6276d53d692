//! The central H∞ controller (Zhou, Doyle & Glover, *Robust and Optimal Control*, Thm 17.1)
//! for a normalised plant, and its map back to the user's coordinates with `D22 ≠ 0` handled
//! by loop shifting.
//!
//! With `D11` partitioned by the normalisation into `[D1111 D1112; D1121 D1122]`
//! (rows `nz − ncon | ncon`, columns `nw − nmeas | nmeas`):
//!
//! ```text
//! D̂11 = −D1121 D1111ᵀ (γ²I − D1111 D1111ᵀ)⁻¹ D1112 − D1122
//! D̂12 D̂12ᵀ = I − D1121 (γ²I − D1111ᵀ D1111)⁻¹ D1121ᵀ
//! D̂21ᵀ D̂21 = I − D1112ᵀ (γ²I − D1111 D1111ᵀ)⁻¹ D1112
//! Z = (I − γ⁻² Y∞ X∞)⁻¹
//! B̂2 = Z (B2 + L12) D̂12,   Ĉ2 = −D̂21 (C2 + F12)
//! B̂1 = −Z L2 + B̂2 D̂12⁻¹ D̂11,   Ĉ1 = F2 + D̂11 D̂21⁻¹ Ĉ2
//! Â = A + B F + B̂1 D̂21⁻¹ Ĉ2,   K = (Â, B̂1, Ĉ1, D̂11)
//! ```
//!
//! `F = [F11; F12; F2]` (rows `nw − nmeas | nmeas | ncon`), `L = [L11 L12 L2]` (columns
//! `nz − ncon | ncon | nmeas`).

use lti::interconnect::Partition;
use lti::linalg::{eye, hcat, solve};
use lti::{Matrix, StateSpace};

use super::riccati_pair::RiccatiPair;
use super::{HinfError, normalize::Normalized};

/// Central controller of the normalised plant (ignoring `D22`), from `ỹ` to `ũ`.
pub fn central_controller(p: &Partition, pair: &RiccatiPair) -> Result<StateSpace, HinfError> {
    let (nz, nw) = (p.nz(), p.nw());
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let n = p.a.nrows();
    let g2 = pair.gamma * pair.gamma;
    let (r1, c1) = (nz - ncon, nw - nmeas);
    let d = p.d11.as_ref();
    let d1111 = d.submatrix(0, 0, r1, c1);
    let d1112 = d.submatrix(0, c1, r1, nmeas);
    let d1121 = d.submatrix(r1, 0, ncon, c1);
    let d1122 = d.submatrix(r1, c1, ncon, nmeas);
    let numerical = |what: &str| HinfError::Numerical {
        what: format!("central controller: {what}"),
    };

    let inv_rows = solve(
        "γ²I − D1111 D1111ᵀ",
        (eye(r1) * g2 - d1111 * d1111.transpose()).as_ref(),
        eye(r1).as_ref(),
    )
    .map_err(|_| numerical("γ²I − D1111 D1111ᵀ is singular"))?;
    let inv_cols = solve(
        "γ²I − D1111ᵀ D1111",
        (eye(c1) * g2 - d1111.transpose() * d1111).as_ref(),
        eye(c1).as_ref(),
    )
    .map_err(|_| numerical("γ²I − D1111ᵀ D1111 is singular"))?;
    let d_hat11 = -(d1121 * d1111.transpose() * &inv_rows * d1112) - d1122;
    let m12 = eye(ncon) - d1121 * &inv_cols * d1121.transpose();
    let m21 = eye(nmeas) - d1112.transpose() * &inv_rows * d1112;
    let d_hat12 = cholesky_lower(&m12)
        .ok_or_else(|| numerical("I − D1121(γ²I − D1111ᵀD1111)⁻¹D1121ᵀ is not positive definite"))?;
    let d_hat21 = cholesky_lower(&m21)
        .ok_or_else(|| numerical("I − D1112ᵀ(γ²I − D1111D1111ᵀ)⁻¹D1112 is not positive definite"))?
        .transpose()
        .to_owned();

    let f = pair.f.as_ref();
    let l = pair.l.as_ref();
    let f12 = f.submatrix(c1, 0, nmeas, n);
    let f2 = f.submatrix(nw, 0, ncon, n);
    let l12 = l.submatrix(0, r1, n, ncon);
    let l2 = l.submatrix(0, nz, n, nmeas);

    let i_yx = eye(n) - &pair.y.x * &pair.x.x * (1.0 / g2);
    let z = solve("γ⁻² Y∞ X∞", i_yx.as_ref(), eye(n).as_ref())
        .map_err(|_| numerical("I − γ⁻² Y∞X∞ is singular"))?;
    let d_hat12_inv =
        solve("D̂12", d_hat12.as_ref(), eye(ncon).as_ref()).map_err(|_| numerical("D̂12 is singular"))?;
    let d_hat21_inv =
        solve("D̂21", d_hat21.as_ref(), eye(nmeas).as_ref()).map_err(|_| numerical("D̂21 is singular"))?;

    let b_hat2 = &z * (&p.b2 + l12) * &d_hat12;
    let c_hat2 = -(&d_hat21 * (&p.c2 + f12));
    let b_hat1 = -(&z * l2) + &b_hat2 * &d_hat12_inv * &d_hat11;
    let c_hat1 = f2 + &d_hat11 * &d_hat21_inv * &c_hat2;
    let b = hcat(&[p.b1.as_ref(), p.b2.as_ref()]);
    let a_hat = &p.a + &b * f + &b_hat1 * &d_hat21_inv * &c_hat2;
    StateSpace::new(a_hat, b_hat1, c_hat1, d_hat11).map_err(|e| numerical(&e.to_string()))
}

/// Maps a controller `ũ = K̃ ỹ` of the normalised plant without `D22` back to the user's
/// signals: `u = u_map ũ`, `ỹ = y_map y`, and the loop shift `ỹ ← ỹ − D̃22 ũ`.
///
/// With `K̃ = (Â, B̂, Ĉ, D̂)` and `Δ = (I + D̂ D̃22)⁻¹`, the shifted controller is
/// `(Â − B̂ D̃22 Δ Ĉ, B̂ (I − D̃22 Δ D̂), Δ Ĉ, Δ D̂)`.
pub fn to_user_coordinates(k: &StateSpace, normalized: &Normalized) -> Result<StateSpace, HinfError> {
    let d22 = &normalized.plant.d22;
    let ncon = k.noutputs();
    let nmeas = k.ninputs();
    let (a, b, c, d) = (k.a(), k.b(), k.c(), k.d());
    let delta = solve("I + D_K D22", (eye(ncon) + d * d22).as_ref(), eye(ncon).as_ref()).map_err(|_| {
        HinfError::IllPosed {
            detail:
                "I + D_K D22 is singular: the loop with the plant's direct feedthrough D22 is not well posed"
                    .into(),
        }
    })?;
    let a_s = a - b * d22 * &delta * c;
    let b_s = b * (eye(nmeas) - d22 * &delta * d);
    let c_s = &delta * c;
    let d_s = &delta * d;
    let y_map = &normalized.y_map;
    let u_map = &normalized.u_map;
    StateSpace::new(a_s, b_s * y_map, u_map * c_s, u_map * d_s * y_map).map_err(|e| HinfError::Numerical {
        what: format!("controller back-transformation: {e}"),
    })
}

/// Lower Cholesky factor of a symmetric positive definite matrix.
fn cholesky_lower(m: &Matrix) -> Option<Matrix> {
    let n = m.nrows();
    if n == 0 {
        return Some(Matrix::zeros(0, 0));
    }
    let llt = m.as_ref().llt(faer::Side::Lower).ok()?;
    Some(llt.L().to_owned())
}
