//! The standing assumptions of H∞ output-feedback synthesis, as SLICOT `SB10AD` lists them:
//!
//! - (A1) `(A, B2)` stabilisable and `(C2, A)` detectable;
//! - (A2) `D12` full column rank and `D21` full row rank (checked in [`super::normalize`]);
//! - (A3) `[A − jωI, B2; C1, D12]` full column rank for all ω;
//! - (A4) `[A − jωI, B1; C2, D21]` full row rank for all ω.
//!
//! A1 is a Hautus test at every eigenvalue of `A` with `Re λ ≥ 0`. A3 and A4 are tested on
//! the normalised plant: with `D12 = [0; I]`, A3 fails exactly at the imaginary-axis
//! eigenvalues of `A − B2 C12` that are unobservable from `C11` (the rows of `C1` that `D12`
//! does not reach); A4 is the dual statement with `A − B12 C2` and `B11`.

use faer::{Mat, MatRef, c64};
use lti::interconnect::Partition;
use lti::linalg::{eigenvalues, norm_fro};

use super::HinfError;

/// Relative size of `|Re λ|` below which an eigenvalue counts as on the imaginary axis.
const AXIS_TOL: f64 = 1e-9;
/// Relative smallest singular value below which a Hautus matrix is rank deficient.
const RANK_TOL: f64 = 1e-10;

/// Checks A1 on the plant (any coordinates).
pub fn check_a1(p: &Partition) -> Result<(), HinfError> {
    let scale = norm_fro(p.a.as_ref()).max(1.0);
    for lambda in eigenvalues(p.a.as_ref()).map_err(numerical)? {
        if lambda.re < -AXIS_TOL * scale || lambda.im < 0.0 {
            continue;
        }
        if hautus_deficient(p.a.as_ref(), p.b2.as_ref(), lambda, false) {
            return Err(HinfError::Assumption {
                assumption: "A1",
                detail: format!(
                    "(A, B2) is not stabilisable: the mode λ = {} is not reachable from the controls",
                    show(lambda)
                ),
            });
        }
        if hautus_deficient(p.a.as_ref(), p.c2.as_ref(), lambda, true) {
            return Err(HinfError::Assumption {
                assumption: "A1",
                detail: format!(
                    "(C2, A) is not detectable: the mode λ = {} is not seen by the measurements",
                    show(lambda)
                ),
            });
        }
    }
    Ok(())
}

/// Checks A3 and A4 on the normalised plant (`D12 = [0; I]`, `D21 = [0 I]`).
pub fn check_a3_a4(p: &Partition) -> Result<(), HinfError> {
    let (nz, nw) = (p.nz(), p.nw());
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let c11 = p.c1.as_ref().subrows(0, nz - ncon);
    let c12 = p.c1.as_ref().subrows(nz - ncon, ncon);
    let a3 = &p.a - &p.b2 * c12;
    if let Some(lambda) = axis_mode_hidden(a3.as_ref(), c11, true)? {
        return Err(HinfError::Assumption {
            assumption: "A3",
            detail: format!(
                "[A − jωI, B2; C1, D12] loses column rank at ω = {:.3e} rad/s: the plant from u to z has an invariant zero at λ = {} on the imaginary axis (often an integrator or undamped mode that the performance output does not weigh)",
                lambda.im,
                show(lambda)
            ),
        });
    }
    let b11 = p.b1.as_ref().subcols(0, nw - nmeas);
    let b12 = p.b1.as_ref().subcols(nw - nmeas, nmeas);
    let a4 = &p.a - b12 * &p.c2;
    if let Some(lambda) = axis_mode_hidden(a4.as_ref(), b11, false)? {
        return Err(HinfError::Assumption {
            assumption: "A4",
            detail: format!(
                "[A − jωI, B1; C2, D21] loses row rank at ω = {:.3e} rad/s: the plant from w to y has an invariant zero at λ = {} on the imaginary axis (often a mode that no disturbance excites or an undamped sensor channel)",
                lambda.im,
                show(lambda)
            ),
        });
    }
    Ok(())
}

/// The first imaginary-axis eigenvalue of `a` that is unobservable from `c` (or, with
/// `observe = false`, unreachable from the columns `c`).
fn axis_mode_hidden(a: MatRef<'_, f64>, c: MatRef<'_, f64>, observe: bool) -> Result<Option<c64>, HinfError> {
    let scale = norm_fro(a).max(1.0);
    for lambda in eigenvalues(a).map_err(numerical)? {
        if lambda.re.abs() > AXIS_TOL * scale.max(lambda.norm()) || lambda.im < 0.0 {
            continue;
        }
        let on_axis = c64::new(0.0, lambda.im);
        let empty = if observe { c.nrows() == 0 } else { c.ncols() == 0 };
        if empty || hautus_deficient(a, c, on_axis, observe) {
            return Ok(Some(lambda));
        }
    }
    Ok(None)
}

/// Whether `[A − λI, B]` (or, with `observe`, `[A − λI; C]`) is rank deficient.
fn hautus_deficient(a: MatRef<'_, f64>, bc: MatRef<'_, f64>, lambda: c64, observe: bool) -> bool {
    let n = a.nrows();
    let k = if observe { bc.nrows() } else { bc.ncols() };
    let entry = |i: usize, j: usize| -> c64 {
        let v = a[(i, j)];
        if i == j {
            c64::new(v, 0.0) - lambda
        } else {
            c64::new(v, 0.0)
        }
    };
    let m: Mat<c64> = if observe {
        Mat::from_fn(n + k, n, |i, j| {
            if i < n {
                entry(i, j)
            } else {
                c64::new(bc[(i - n, j)], 0.0)
            }
        })
    } else {
        Mat::from_fn(n, n + k, |i, j| {
            if j < n {
                entry(i, j)
            } else {
                c64::new(bc[(i, j - n)], 0.0)
            }
        })
    };
    let Ok(sv) = m.singular_values() else { return true };
    let smin = sv.get(n - 1).copied().unwrap_or(0.0);
    let size = norm_fro(a) + norm_fro(bc) + lambda.norm();
    smin <= RANK_TOL * size.max(f64::MIN_POSITIVE)
}

fn show(l: c64) -> String {
    format!("{:.3e} {:+.3e}j", l.re, l.im)
}

fn numerical(e: lti::LtiError) -> HinfError {
    HinfError::Numerical { what: e.to_string() }
}
