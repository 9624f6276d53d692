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
//! 4. The γ SDP of that design for m = 0, 1, … within a time budget, and the fit
//!    t ≈ a · L^b that extrapolates it to the m of step 3 ([`cost`]).
//!
//! [`measure`] runs the four steps into a [`SpatialLpvMeasurement`], whose
//! [`SpatialLpvMeasurement::markdown`] is the report section.

pub mod cost;
pub mod factorisation;
pub mod sampling;

use ffsms::ModelError;
use ffsms::nalgebra::Vector3;
use ffsms::spatial::{Robot, RobotError};
use ffsms::trajectory::JointTrajectory;
use formats::spatial_lpv::{EnergyOrder, SpatialLpvMeasurement, SpatialLpvSettings};
use thiserror::Error;

use crate::lpv::LpvError;
use crate::mbpd_hinf::MbPdHinfError;
use crate::psm::{MAX_VERTEX_ORDER, Psm, PsmError, energy_order};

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
const TIMED_PROBLEM: &str = "Timed: one SDP per m, the γ problem of the polytopic synthesis \
    (synth::lpv, as hinfgs: minimise γ over R, S subject to the 2^(m+1) vertex LMIs and the \
    coupling LMI, R, S ⪯ βI), on the vertex plants normalised and scaled by the largest vertex \
    Riccati γ_opt (the preparation). A full synthesis solves several SDPs of this size \
    (confirmation, bisection, centring) and one smaller SDP per vertex, so this is a lower bound \
    on its cost.";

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
    match settings
        .energy_fractions
        .iter()
        .find(|f| !(**f > 0.0 && **f <= 1.0))
    {
        Some(&f) => invalid("energy_fractions", f, "each fraction must be in (0, 1]"),
        None => Ok(()),
    }
}

/// The measurement of the module documentation for `robot` at angular momentum `h_cm`
/// (N m s, inertial axes) along `trajectory`, telling `progress` what it does.
pub fn measure(
    robot: &Robot,
    h_cm: Vector3<f64>,
    trajectory: &JointTrajectory,
    settings: &SpatialLpvSettings,
    progress: &dyn Fn(&str),
) -> Result<SpatialLpvMeasurement, SpatialLpvError> {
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
    let orders: Vec<usize> = settings
        .energy_fractions
        .iter()
        .map(|&f| energy_order(&psm.singular_values, f))
        .collect();
    let timings = cost::time_orders(
        &samples.rho,
        n,
        &weights,
        settings.sdp_budget_s,
        MAX_VERTEX_ORDER,
        progress,
    )?;
    let fit = cost::fit(&timings);
    let energy_orders = settings
        .energy_fractions
        .iter()
        .zip(orders)
        .map(|(&fraction, m)| {
            let log10_lmis = cost::lmi_count(m).log10();
            let exact = |shift: usize| 1u64.checked_shl((m + shift) as u32).filter(|_| m + shift < 64);
            EnergyOrder {
                fraction,
                m,
                reconstruction_error: psm.reconstruction_errors[m],
                vertices: exact(0),
                lmis: exact(1).map(|v| v + 1),
                log10_lmis,
                extrapolated_s: fit.map(|f| f.predict_log10(log10_lmis)),
            }
        })
        .collect();
    Ok(SpatialLpvMeasurement {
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
        timings,
        fit,
        sdp_budget_s: settings.sdp_budget_s,
        factorisation: FACTORISATION.to_string(),
        timed_problem: TIMED_PROBLEM.to_string(),
    })
}
