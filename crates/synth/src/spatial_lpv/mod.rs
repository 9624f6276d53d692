//! What LPV/H∞ (Section III.3, IV.3) would cost on a spatial arm with N joints.
//!
//! 1. The quasi-LPV form (28)–(30) of the spatial reduced model, the extension of (48) to N
//!    joints ([`factorisation`]): 2N states and l = N·2N scheduling parameters (98 for
//!    N = 7, against the planar arm's 8).
//! 2. ρ along the desired trajectory (40)–(41), with the base attitude the momentum imposes
//!    along it ([`sampling`]).
//! 3. PSM of the samples ([`crate::psm`], max-deviation scaling): the singular values and the
//!    m that retains each requested energy fraction; the polytopic design would then have
//!    2^m vertices and 2^(m+1) + 1 LMIs (Section IV.3).
//! 4. The cost of one γ SDP of that design ([`cost`]): a full solve at m = 0 for the iteration
//!    count, a few timed iterations at m = 0, 1, … within a budget, the fit t_it ≈ a · L^b of
//!    the seconds per iteration, and the extrapolation iterations × t_it(L) to the m of step 3.
//!    It is the cost of one SDP; a full synthesis (confirmation, bisection, centring,
//!    per-vertex reconstruction) solves several.
//!
//! [`measure_reduction`] runs steps 1–3 into a [`SpatialLpvMeasurement`] (fast: a fraction of
//! a second in release for 601 samples, so that `cargo xtask evaluate` runs it live);
//! [`measure_sdp_cost`] runs them again and step 4 into a [`SpatialLpvCost`] (slow: up to
//! `full_solve_limit_s + sdp_budget_s`, for `cargo xtask lpv-cost`).
//! [`SpatialLpvMeasurement::markdown`] renders both as the report section.

pub mod cost;
pub mod factorisation;
pub mod sampling;

use ffsms::ModelError;
use ffsms::nalgebra::Vector3;
use ffsms::spatial::{Robot, RobotError};
use ffsms::trajectory::JointTrajectory;
use std::time::Instant;

use formats::CheckedWeights;
use formats::spatial_lpv::{
    EnergyOrder, Provenance, SpatialLpvCost, SpatialLpvMeasurement, SpatialLpvSettings,
};
use thiserror::Error;

use crate::lpv::LpvError;
use crate::mbpd_hinf::MbPdHinfError;
use crate::psm::{Psm, PsmError, energy_order};

pub use factorisation::{Factorisation, SpatialQuasiLpv};

/// Errors of the LPV/H∞ cost measurement.
#[derive(Debug, Error)]
pub enum SpatialLpvError {
    /// The robot's model could not be built.
    #[error("robot model")]
    Robot(#[from] RobotError),
    /// The model or the factorisation failed along the trajectory.
    #[error("quasi-LPV model along the trajectory")]
    Model(#[from] ModelError),
    /// PSM failed.
    #[error("PSM")]
    Psm(#[from] PsmError),
    /// The weights are invalid or do not fit the arm.
    #[error(transparent)]
    Weights(#[from] MbPdHinfError),
    /// A vertex realization could not be built.
    #[error("vertex realization")]
    Lti(#[from] lti::LtiError),
    /// The polytopic γ problem failed before its solve.
    #[error("polytopic γ problem at m = {m}")]
    Lpv {
        /// The number of PSM directions.
        m: usize,
        /// Why.
        source: LpvError,
    },
    /// The trajectory's joint count is not the robot's.
    #[error("the trajectory has {trajectory} joints, the robot {robot}")]
    Joints {
        /// N of the trajectory.
        trajectory: usize,
        /// N of the robot.
        robot: usize,
    },
    /// A setting is out of range.
    #[error("lpv.{field} = {value} is invalid: {reason}")]
    Invalid {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
}

/// The factorisation in words, for the report.
const FACTORISATION: &str = "Factorisation (extension of (48) to N joints): x = [q; q̇], \
    −H⁻¹(c_h + g_h) = [Ρ_pos Ρ_vel] x + r. Ρ_vel = −H⁻¹ C with column j of C equal to \
    (c_h(q̇ + e_j) − c_h(q̇) − c_h(−e_j))/2, the polarisation of c_h (quadratic plus linear in q̇), \
    so that C q̇ = c_h exactly; Ρ_pos = −H⁻¹ K with the telescoping secant K (column j = \
    (g_h(p_j) − g_h(p_{j−1}))/q_j, p_j = (q_1, …, q_j, 0, …)), so that K q = g_h(q) − g_h(0); \
    r = −H⁻¹ g_h(0) is fed forward. The ρ depend on x and, through Rᵀh_cm, on the base attitude. \
    The choice is not unique (C up to S with S q̇ = 0, K up to matrices annihilating q).";

/// The timed SDP in words, for the report.
const TIMED_PROBLEM: &str = "Timed: the γ problem of the polytopic synthesis (synth::lpv, as \
    hinfgs: minimise γ over R, S subject to the 2^(m+1) vertex LMIs and the coupling LMI, \
    R, S ⪯ βI) on the 2^m vertex plants, normalised and scaled by the largest vertex Riccati \
    γ_opt (the preparation), solved by clarabel. The figures below are the cost of one SDP of \
    the synthesis: a full synthesis solves several of this size (confirmation, bisection, \
    centring) and one smaller SDP per vertex (reconstruction), so they are a lower bound on \
    its cost.";

fn check_settings(settings: &SpatialLpvSettings) -> Result<(), SpatialLpvError> {
    let invalid = |field, value, reason| Err(SpatialLpvError::Invalid { field, value, reason });
    if settings.samples < 2 {
        return invalid(
            "samples",
            settings.samples as f64,
            "at least 2 samples are needed",
        );
    }
    if !(settings.sdp_budget_s > 0.0 && settings.sdp_budget_s.is_finite()) {
        return invalid(
            "sdp_budget_s",
            settings.sdp_budget_s,
            "must be positive and finite (s)",
        );
    }
    if settings.timing_iterations == 0 {
        return invalid("timing_iterations", 0.0, "at least one iteration is needed");
    }
    if !(settings.full_solve_limit_s > 0.0 && settings.full_solve_limit_s.is_finite()) {
        return invalid(
            "full_solve_limit_s",
            settings.full_solve_limit_s,
            "must be positive and finite (s)",
        );
    }
    match settings
        .energy_fractions
        .iter()
        .find(|f| !(**f > 0.0 && **f <= 1.0))
    {
        Some(&f) => invalid("energy_fractions", f, "each fraction must be in (0, 1]"),
        None => Ok(()),
    }
}

/// Steps 1–3 with what step 4 needs of them.
struct Reduction {
    measurement: SpatialLpvMeasurement,
    rho: Vec<Vec<f64>>,
    weights: CheckedWeights,
}

fn reduce(
    robot: &Robot,
    h_cm: Vector3<f64>,
    trajectory: &JointTrajectory,
    settings: &SpatialLpvSettings,
    progress: &dyn Fn(&str),
) -> Result<Reduction, SpatialLpvError> {
    let start = Instant::now();
    check_settings(settings)?;
    let mut lpv = SpatialQuasiLpv::new(robot, h_cm)?;
    let n = lpv.dof();
    if trajectory.dof() != n {
        return Err(SpatialLpvError::Joints {
            trajectory: trajectory.dof(),
            robot: n,
        });
    }
    let weights = settings.weights.check(n).map_err(MbPdHinfError::from)?;
    progress(&format!(
        "ρ at {} samples along the trajectory ({} parameters)",
        settings.samples,
        2 * n * n
    ));
    let samples = sampling::sample_trajectory(&mut lpv, trajectory, settings.samples)?;
    let psm = Psm::fit(&samples.rho, &cost::psm_options(0))?;
    let energy_orders = settings
        .energy_fractions
        .iter()
        .map(|&fraction| {
            let m = energy_order(&psm.singular_values, fraction);
            let exact = |shift: usize| 1u64.checked_shl((m + shift) as u32).filter(|_| m + shift < 64);
            EnergyOrder {
                fraction,
                m,
                reconstruction_error: psm.reconstruction_errors[m],
                vertices: exact(0),
                lmis: exact(1).map(|v| v + 1),
                log10_lmis: cost::lmi_count(m).log10(),
            }
        })
        .collect();
    let measurement = SpatialLpvMeasurement {
        joints: n,
        states: 2 * n,
        parameters: 2 * n * n,
        zero_parameters: samples.zero.len(),
        constant_parameters: samples.constant.len(),
        samples: settings.samples,
        factorisation_residual: samples.residual,
        singular_values: psm.singular_values,
        reconstruction_errors: psm.reconstruction_errors,
        energy_orders,
        seconds: start.elapsed().as_secs_f64(),
        factorisation: FACTORISATION.to_string(),
    };
    Ok(Reduction {
        measurement,
        rho: samples.rho,
        weights,
    })
}

/// Steps 1–3 of the module documentation for `robot` at angular momentum `h_cm` (N m s,
/// inertial axes) along `trajectory`: the factorisation, ρ along the trajectory, PSM and the
/// m of each energy fraction (no SDP), telling `progress` what it does.
pub fn measure_reduction(
    robot: &Robot,
    h_cm: Vector3<f64>,
    trajectory: &JointTrajectory,
    settings: &SpatialLpvSettings,
    progress: &dyn Fn(&str),
) -> Result<SpatialLpvMeasurement, SpatialLpvError> {
    Ok(reduce(robot, h_cm, trajectory, settings, progress)?.measurement)
}

/// Step 4 of the module documentation (after steps 1–3, which it needs for the samples and
/// the orders): the cost of one γ SDP of the LPV/H∞ design at the m of each energy fraction,
/// measured here (`provenance` says where and when). Slow: the full solve runs for up to
/// `settings.full_solve_limit_s`, the per-iteration timing for up to `settings.sdp_budget_s`.
pub fn measure_sdp_cost(
    robot: &Robot,
    h_cm: Vector3<f64>,
    trajectory: &JointTrajectory,
    settings: &SpatialLpvSettings,
    provenance: Provenance,
    progress: &dyn Fn(&str),
) -> Result<SpatialLpvCost, SpatialLpvError> {
    let Reduction {
        measurement,
        rho,
        weights,
    } = reduce(robot, h_cm, trajectory, settings, progress)?;
    let n = measurement.joints;
    progress(&format!(
        "m = 0: the full γ SDP (limit {} s)",
        settings.full_solve_limit_s
    ));
    let (full, plant_states) = cost::full_solve(&rho, n, &weights, settings.full_solve_limit_s)?;
    progress(&format!(
        "m = 0: {} after {} iterations in {:.1} s",
        full.status, full.iterations, full.seconds
    ));
    let points = cost::time_iterations(
        &rho,
        n,
        &weights,
        settings.timing_iterations,
        settings.sdp_budget_s,
        progress,
    )?;
    let fit = cost::fit(&points);
    let extrapolations = cost::extrapolate(fit.as_ref(), &full, &measurement.energy_orders);
    Ok(SpatialLpvCost {
        weights: settings.weights_summary(),
        robot: robot.name.clone(),
        joints: n,
        plant_states,
        full_solve: full,
        timing_iterations: settings.timing_iterations,
        sdp_budget_s: settings.sdp_budget_s,
        points,
        fit,
        extrapolations,
        timed_problem: TIMED_PROBLEM.to_string(),
        provenance,
    })
}
