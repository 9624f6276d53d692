//! Step 5 inside the box: the closed loops of blended plants with blended controllers at
//! seeded random interior points, given the same checks as a vertex.
//!
//! At each point t ∈ [0, 1]^m (only when the 2^m vertices form a box, m ≥ 1) the vertex plants and
//! the vertex controllers are blended with the multilinear coordinates (37)–(38) of t, and the
//! closed loop must be stable, its level-set H∞ norm at most γ (1 + 1e-6), the bounded-real
//! Riccati equation at γ (1 + 1e-6) solvable, and the bounded-real LMI with the common X_cl
//! negative definite (on the scaled plant and controllers). An unstable closed loop, an
//! attained norm above γ (1 + 1e-6) or a failed X_cl LMI is a proven violation and fails the
//! certificate. Where the norm or the Riccati equation cannot be computed in double
//! precision (as at γ ≈ 1e10 for the paper's LPV design), the point is recorded as
//! [`UndecidedPoint`] with the check and the reason; it does not fail the certificate.

use faer::Mat;
use lti::interconnect::{Partition, lft_lower};
use lti::{HinfNormOptions, StateSpace};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use super::reconstruct::{self, VertexController};
use super::{LpvError, PolytopicPlant};
use crate::hinf::{ClosedLoopFailure, NormCheck};

/// Seed of the random interior points (fixed, so that a certificate can be reproduced).
const INTERIOR_SEED: u64 = 0x1b5;

pub use formats::{UndecidedCheck, UndecidedPoint};

/// The check a failure that is not a proven violation belongs to.
fn undecided_check(failure: &ClosedLoopFailure) -> UndecidedCheck {
    match failure {
        ClosedLoopFailure::Norm { .. } => UndecidedCheck::HinfNorm,
        ClosedLoopFailure::BoundedReal { .. } => UndecidedCheck::BoundedReal,
        _ => UndecidedCheck::ClosedLoop,
    }
}

/// What the interior points showed (NaN maxima when no point was checked).
pub(super) struct Interior {
    /// Points checked (0 unless the vertices form a box of dimension at least 1).
    pub points: usize,
    /// Largest closed-loop spectral abscissa (negative).
    pub max_abscissa: f64,
    /// Largest eigenvalue of the bounded-real LMI with X_cl (negative).
    pub max_lyapunov_eigenvalue: f64,
    /// Largest norm / γ where the norm was computed.
    pub max_norm_over_gamma: f64,
    /// Largest bounded-real Riccati residual where it was solved.
    pub max_bounded_real_residual: f64,
    /// The points where a check could not be completed.
    pub undecided: Vec<UndecidedPoint>,
}

/// The vertex data blended at the interior points.
pub(super) struct Blends<'a> {
    /// The user's polytopic plant.
    pub plant: &'a PolytopicPlant,
    /// The vertex controllers in the user's signals.
    pub controllers: &'a [StateSpace],
    /// The scaled vertex plants the LMIs were posed for.
    pub scaled_parts: &'a [Partition],
    /// The vertex controllers of the scaled plants.
    pub scaled_controllers: &'a [VertexController],
    /// The common closed-loop Lyapunov matrix.
    pub x_cl: &'a Mat<f64>,
}

/// One interior point's outcome.
struct PointCheck {
    /// The point.
    t: Vec<f64>,
    /// The closed loop's spectral abscissa, when its poles were computed.
    abscissa: Option<f64>,
    /// The norm and bounded-real checks, or why they fail (`Unstable` when the closed loop is).
    norm: Result<NormCheck, ClosedLoopFailure>,
    /// Largest eigenvalue of the bounded-real LMI with X_cl.
    lyapunov_eigenvalue: f64,
}

/// The checks of the module documentation at `count` seeded random points; `Err` on a proven
/// violation (or when the X_cl LMI cannot be evaluated).
pub(super) fn check_interior(
    blends: &Blends<'_>,
    count: usize,
    gamma: f64,
    gamma_scaled: f64,
) -> Result<Interior, LpvError> {
    let vertices = blends.plant.vertices.len();
    if !vertices.is_power_of_two() || vertices < 2 || count == 0 {
        return Ok(Interior {
            points: 0,
            max_abscissa: f64::NAN,
            max_lyapunov_eigenvalue: f64::NAN,
            max_norm_over_gamma: f64::NAN,
            max_bounded_real_residual: f64::NAN,
            undecided: Vec::new(),
        });
    }
    let m = vertices.trailing_zeros() as usize;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(INTERIOR_SEED);
    let points: Vec<Vec<f64>> = (0..count)
        .map(|_| (0..m).map(|_| rng.random::<f64>()).collect())
        .collect();
    let checks = points
        .into_par_iter()
        .map(|t| check_point(blends, t, gamma, gamma_scaled))
        .collect::<Result<Vec<_>, _>>()?;
    let mut interior = Interior {
        points: count,
        max_abscissa: f64::NEG_INFINITY,
        max_lyapunov_eigenvalue: f64::NEG_INFINITY,
        max_norm_over_gamma: f64::NEG_INFINITY,
        max_bounded_real_residual: f64::NEG_INFINITY,
        undecided: Vec::new(),
    };
    for check in checks {
        if let Some(abscissa) = check.abscissa {
            interior.max_abscissa = interior.max_abscissa.max(abscissa);
        }
        interior.max_lyapunov_eigenvalue = interior.max_lyapunov_eigenvalue.max(check.lyapunov_eigenvalue);
        match check.norm {
            Ok(norm) => {
                interior.max_norm_over_gamma = interior.max_norm_over_gamma.max(norm.ratio);
                interior.max_bounded_real_residual =
                    interior.max_bounded_real_residual.max(norm.brl.residual);
            }
            Err(failure) if failure.is_proven_violation() => {
                return Err(LpvError::Interior {
                    t: check.t,
                    source: failure,
                });
            }
            Err(failure) => interior.undecided.push(UndecidedPoint {
                t: check.t,
                check: undecided_check(&failure),
                detail: failure.to_string(),
            }),
        }
    }
    if !(interior.max_lyapunov_eigenvalue < 0.0) {
        return Err(LpvError::InteriorLyapunov {
            largest: interior.max_lyapunov_eigenvalue,
        });
    }
    Ok(interior)
}

/// The blended closed loop at t: its abscissa, the norm and bounded-real checks (when it is
/// stable; `Unstable` otherwise), and the largest eigenvalue of the bounded-real LMI with X_cl.
fn check_point(
    blends: &Blends<'_>,
    t: Vec<f64>,
    gamma: f64,
    gamma_scaled: f64,
) -> Result<PointCheck, LpvError> {
    let a = lti::polytope::multilinear_coordinates(&t);
    let plant = blends.plant;
    let p = blend_system(&a, plant.vertices.iter())?;
    let k = blend_system(&a, blends.controllers.iter())?;
    let (abscissa, norm) = match lft_lower(&p, &k, plant.nmeas, plant.ncon) {
        Err(cause) => (None, Err(ClosedLoopFailure::Interconnection { cause })),
        Ok(closed) => match closed.spectral_abscissa() {
            Err(cause) => (None, Err(ClosedLoopFailure::Poles { cause })),
            Ok(abscissa) if abscissa < 0.0 => (
                Some(abscissa),
                crate::hinf::check_norm(closed, gamma, HinfNormOptions::default()),
            ),
            Ok(abscissa) => (Some(abscissa), Err(ClosedLoopFailure::Unstable { abscissa })),
        },
    };
    let parts = blends.scaled_parts;
    let mut scaled_plant = parts[0].clone();
    scaled_plant.a = blend(&a, parts.iter().map(|p| &p.a));
    scaled_plant.b1 = blend(&a, parts.iter().map(|p| &p.b1));
    scaled_plant.c1 = blend(&a, parts.iter().map(|p| &p.c1));
    scaled_plant.d11 = blend(&a, parts.iter().map(|p| &p.d11));
    let scaled_controller = blend_system(&a, blends.scaled_controllers.iter().map(|v| &v.controller))?;
    let lyapunov =
        reconstruct::bounded_real_margin(&scaled_plant, &scaled_controller, blends.x_cl, gamma_scaled)?;
    Ok(PointCheck {
        t,
        abscissa,
        norm,
        lyapunov_eigenvalue: -lyapunov.min_eigenvalue,
    })
}

/// Σ a_k M_k.
fn blend<'m>(weights: &[f64], mats: impl Iterator<Item = &'m Mat<f64>>) -> Mat<f64> {
    let mut mats = mats.peekable();
    let first = mats.peek().map_or((0, 0), |m| (m.nrows(), m.ncols()));
    let mut out = Mat::zeros(first.0, first.1);
    for (w, m) in weights.iter().zip(mats) {
        out += m * faer::Scale(*w);
    }
    out
}

/// The realization Σ a_k (A_k, B_k, C_k, D_k).
fn blend_system<'s>(
    weights: &[f64],
    systems: impl Iterator<Item = &'s StateSpace> + Clone,
) -> Result<StateSpace, LpvError> {
    StateSpace::new(
        blend(weights, systems.clone().map(StateSpace::a)),
        blend(weights, systems.clone().map(StateSpace::b)),
        blend(weights, systems.clone().map(StateSpace::c)),
        blend(weights, systems.map(StateSpace::d)),
    )
    .map_err(|source| LpvError::Linalg {
        what: "a blended realization",
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Only instability and an attained norm above γ are violations; every other failure is
    /// an undecided check of its own kind.
    #[test]
    fn failures_are_violations_or_undecided_checks() {
        let lti = || lti::LtiError::NoConvergence { routine: "QR" };
        let care = crate::riccati::CareFailure::IllConditionedBasis { condition: 1e17 };
        let cases = [
            (ClosedLoopFailure::Unstable { abscissa: 0.1 }, None),
            (
                ClosedLoopFailure::NormAboveGamma {
                    norm: 2.0,
                    gamma: 1.0,
                    excess: 1.0,
                },
                None,
            ),
            (
                ClosedLoopFailure::Norm { cause: lti() },
                Some(UndecidedCheck::HinfNorm),
            ),
            (
                ClosedLoopFailure::BoundedReal {
                    level: 1.0,
                    cause: care,
                },
                Some(UndecidedCheck::BoundedReal),
            ),
            (
                ClosedLoopFailure::Poles { cause: lti() },
                Some(UndecidedCheck::ClosedLoop),
            ),
            (
                ClosedLoopFailure::Block { cause: lti() },
                Some(UndecidedCheck::ClosedLoop),
            ),
            (ClosedLoopFailure::NoBlocks, Some(UndecidedCheck::ClosedLoop)),
        ];
        for (failure, undecided) in cases {
            assert_eq!(failure.is_proven_violation(), undecided.is_none(), "{failure:?}");
            if let Some(check) = undecided {
                assert_eq!(undecided_check(&failure), check, "{failure:?}");
            }
        }
    }
}
