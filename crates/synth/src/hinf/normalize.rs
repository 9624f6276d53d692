//! SVD normalisation of `D12` and `D21` (as SLICOT `SB10FD` does): orthogonal changes of the
//! performance outputs and exogenous inputs, which leave `‖T_zw‖∞` unchanged, and invertible
//! changes of the controls and measurements, which the controller absorbs, so that
//! `D12 = [0; I]` and `D21 = [0 I]`.

use faer::MatRef;
use lti::Matrix;
use lti::interconnect::Partition;

use super::HinfError;

/// The plant in normalised coordinates and the maps back to the user's signals.
#[derive(Debug, Clone)]
pub struct Normalized {
    /// Normalised plant: `D12 = [0; I]`, `D21 = [0 I]` (`D22` transformed, not removed).
    pub plant: Partition,
    /// `u = u_map ũ` (ncon × ncon).
    pub u_map: Matrix,
    /// `ỹ = y_map y` (nmeas × nmeas).
    pub y_map: Matrix,
}

/// Smallest admissible ratio `σ_min/σ_max` of `D12` and `D21` (`√eps`, as `SB10FD`).
pub(crate) const RANK_TOL: f64 = 1.5e-8;

/// Normalises `D12` and `D21`; fails with assumption A2 when either is rank deficient.
pub fn normalize(p: &Partition) -> Result<Normalized, HinfError> {
    let (nz, nw) = (p.nz(), p.nw());
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    if nz < ncon {
        return Err(HinfError::Assumption {
            assumption: "A2",
            detail: format!(
                "D12 is {nz}×{ncon}: there are fewer performance outputs than controls, so it cannot have full column rank"
            ),
        });
    }
    if nw < nmeas {
        return Err(HinfError::Assumption {
            assumption: "A2",
            detail: format!(
                "D21 is {nmeas}×{nw}: there are fewer exogenous inputs than measurements, so it cannot have full row rank"
            ),
        });
    }
    let (u12, s12, v12) = svd(p.d12.as_ref(), "D12")?;
    check_rank(&s12, "D12", "column")?;
    let (u21, s21, v21) = svd(p.d21.as_ref(), "D21")?;
    check_rank(&s21, "D21", "row")?;

    // z̃ = Θ_z z with Θ_z = [U⊥ᵀ; U₁ᵀ]: the last ncon rows carry D12.
    let theta_z = Matrix::from_fn(nz, nz, |i, j| {
        if i < nz - ncon {
            u12[(j, ncon + i)]
        } else {
            u12[(j, i - (nz - ncon))]
        }
    });
    // w = Θ_w w̃ with Θ_w = [V⊥ V₁]: the last nmeas columns carry D21.
    let theta_w = Matrix::from_fn(nw, nw, |i, j| {
        if j < nw - nmeas {
            v21[(i, nmeas + j)]
        } else {
            v21[(i, j - (nw - nmeas))]
        }
    });
    // u = V₁₂ Σ₁₂⁻¹ ũ;  ỹ = Σ₂₁⁻¹ U₂₁ᵀ y.
    let u_map = Matrix::from_fn(ncon, ncon, |i, j| v12[(i, j)] / s12[j]);
    let y_map = Matrix::from_fn(nmeas, nmeas, |i, j| u21[(j, i)] / s21[i]);

    let d12 = &theta_z * &p.d12 * &u_map;
    let d21 = &y_map * &p.d21 * &theta_w;
    let plant = Partition {
        a: p.a.clone(),
        b1: &p.b1 * &theta_w,
        b2: &p.b2 * &u_map,
        c1: &theta_z * &p.c1,
        c2: &y_map * &p.c2,
        d11: &theta_z * &p.d11 * &theta_w,
        d12: exact_selector(d12.as_ref(), nz - ncon),
        d21: exact_selector(d21.as_ref().transpose(), nw - nmeas)
            .transpose()
            .to_owned(),
        d22: &y_map * &p.d22 * &u_map,
    };
    Ok(Normalized { plant, u_map, y_map })
}

/// `[0; I]` with `zeros` zero rows, replacing a matrix equal to it up to rounding.
fn exact_selector(m: MatRef<'_, f64>, zeros: usize) -> Matrix {
    Matrix::from_fn(m.nrows(), m.ncols(), |i, j| {
        if i >= zeros && i - zeros == j { 1.0 } else { 0.0 }
    })
}

pub(crate) type Svd = (Matrix, Vec<f64>, Matrix);

/// The SVD `(U, σ, V)` of `m`.
pub(crate) fn svd(m: MatRef<'_, f64>, name: &'static str) -> Result<Svd, HinfError> {
    let s = m.svd().map_err(|_| HinfError::Numerical {
        what: format!("SVD of {name} did not converge"),
    })?;
    let k = m.nrows().min(m.ncols());
    let sv = (0..k).map(|i| s.S()[i]).collect();
    Ok((s.U().to_owned(), sv, s.V().to_owned()))
}

/// Fails with A2 unless `σ_min > RANK_TOL σ_max` for the singular values `s` of `name`.
pub(crate) fn check_rank(s: &[f64], name: &'static str, kind: &str) -> Result<(), HinfError> {
    let max = s.first().copied().unwrap_or(0.0);
    let min = s.last().copied().unwrap_or(0.0);
    if !(min > RANK_TOL * max) || max == 0.0 {
        return Err(HinfError::Assumption {
            assumption: "A2",
            detail: format!(
                "{name} does not have full {kind} rank: singular values {}, smallest/largest = {:.1e} below {RANK_TOL:.1e}: the Riccati method needs it; use hinf: (method: Auto), which solves singular problems, or add a control penalty or sensor noise channel",
                s.iter()
                    .map(|v| format!("{v:.3e}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                if max > 0.0 { min / max } else { 0.0 }
            ),
        });
    }
    Ok(())
}
