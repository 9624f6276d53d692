//! Model-based PD design rules of Section III.1: the lowest flexible frequencies (11), the
//! lowest resonance (10), the bandwidth rule (9) and the gains (6).
//!
//! (11) with Table II gives ω_panel ≈ 3.70 rad/s, not the 0.0917 rad/s printed in (42); the
//! design carries the computed value and a note. ω_res (43) is the slosh frequency either way.
//!
//! The rules hold in either [`ControlSpace`]: Sections III.1–III.2 state that the Cartesian
//! design "is similar to that of the Joint Space control considering the Cartesian Space
//! dynamics, i.e., (2), instead of Joint Space dynamics, i.e., (1)". The frequencies (9)–(11)
//! are properties of the flexible appendages, not of the coordinates, so (6) gives the same
//! `K_P`, `K_D` with one entry per controlled coordinate; in Cartesian space those are the
//! N = 2 components of the planar end-effector position, and the error of (7), (13)–(18) is
//! `e = r_d − r_E`.

use formats::physical::{Panel, Slosh};
use formats::{PhysicalError, PlantDescription};
use thiserror::Error;

/// The value of ω_panel printed in (42) (rad/s), which (11) with Table II does not give.
pub const PAPER_OMEGA_PANEL: f64 = 0.0917;

/// First cantilever-mode coefficient of (11), `(1.8751)² ≈ 3.516`.
pub const CANTILEVER_COEFFICIENT: f64 = 3.516;

/// Errors of the MB-PD design rules.
#[derive(Debug, Error)]
pub enum MbPdError {
    /// The bandwidth ratio `r = ω_res / ω_h` is below 2 (or not finite).
    #[error(
        "bandwidth ratio r = {r} violates (9): the closed-loop bandwidth must be at least two times below ω_res (r ≥ 2, ideally 5)"
    )]
    BandwidthRatio {
        /// The given ratio.
        r: f64,
    },
    /// The damping ratio ζ in (6) is not positive and finite, so `K_D` would not be
    /// positive definite.
    #[error("damping ratio zeta = {zeta} must be positive and finite for K_D in (6) to be positive definite")]
    Damping {
        /// The given ζ.
        zeta: f64,
    },
    /// A Cartesian design needs as many joints as end-effector coordinates (two), so that the
    /// generalized Jacobian J* of `F = J^{-T} τ` (3) is square.
    #[error(
        "a Cartesian design controls the 2-D end-effector position through F = J^-T tau (3), which needs \
         a square generalized Jacobian, i.e. 2 joints; the plant has {joints}"
    )]
    CartesianJoints {
        /// Number of joints of the plant.
        joints: usize,
    },
    /// The plant description is invalid or cannot be read.
    #[error(transparent)]
    Physical(#[from] PhysicalError),
}

/// Number of end-effector coordinates a Cartesian design controls: the planar position.
pub const CARTESIAN_COORDINATES: usize = 2;

pub use formats::{ControlSpace, MbPdDesign, MbPdSpec};

/// Cross-sectional area moment of inertia of the panel, `I = W H³ / 12` (m⁴).
pub fn panel_area_moment(panel: &Panel) -> f64 {
    panel.w * panel.h.powi(3) / 12.0
}

/// Mass per unit length of the panel, `σ = ρ W H` (kg/m).
pub fn panel_mass_per_length(panel: &Panel) -> f64 {
    panel.rho * panel.w * panel.h
}

/// Lowest panel frequency (11), `ω_panel = 3.516 √(E I / (σ L⁴))` (rad/s).
pub fn omega_panel(panel: &Panel) -> f64 {
    CANTILEVER_COEFFICIENT
        * (panel.e * panel_area_moment(panel) / (panel_mass_per_length(panel) * panel.l.powi(4))).sqrt()
}

/// Lowest slosh frequency (11), `ω_slosh = √(k_slosh / m_slosh)` (rad/s).
pub fn omega_slosh(slosh: &Slosh) -> f64 {
    (slosh.k / slosh.m).sqrt()
}

/// Lowest resonance of the flexible dynamics (10), `ω_res = min(ω_panel, ω_slosh)`.
pub fn omega_res(omega_panel: f64, omega_slosh: f64) -> f64 {
    omega_panel.min(omega_slosh)
}

/// Closed-loop bandwidth by (9), `ω_h = ω_res / r` with `r ≥ 2`.
pub fn omega_h(omega_res: f64, bandwidth_ratio: f64) -> Result<f64, MbPdError> {
    if !(bandwidth_ratio.is_finite() && bandwidth_ratio >= 2.0) {
        return Err(MbPdError::BandwidthRatio { r: bandwidth_ratio });
    }
    Ok(omega_res / bandwidth_ratio)
}

/// Gains (6): `(k_p, k_d) = (ω_h², 2 ζ ω_h)`.
pub fn pd_gains(omega_h: f64, zeta: f64) -> Result<(f64, f64), MbPdError> {
    if !(zeta.is_finite() && zeta > 0.0) {
        return Err(MbPdError::Damping { zeta });
    }
    Ok((omega_h * omega_h, 2.0 * zeta * omega_h))
}

/// Applies (6), (9)–(11) to the plant description (which is validated first); every joint
/// (or, in Cartesian space, every end-effector coordinate) gets the same ω_h and ζ, as in
/// (44)–(45). A Cartesian design of a plant without exactly two joints is
/// [`MbPdError::CartesianJoints`].
pub fn design(spec: &MbPdSpec, plant: &PlantDescription) -> Result<MbPdDesign, MbPdError> {
    plant.validate()?;
    let joints = plant.joints();
    let n = match spec.space {
        ControlSpace::Joint => joints,
        ControlSpace::Cartesian if joints == CARTESIAN_COORDINATES => CARTESIAN_COORDINATES,
        ControlSpace::Cartesian => return Err(MbPdError::CartesianJoints { joints }),
    };
    let omega_panel = omega_panel(&plant.panel);
    let omega_slosh = omega_slosh(&plant.slosh);
    let omega_res = omega_res(omega_panel, omega_slosh);
    let omega_h = omega_h(omega_res, spec.bandwidth_ratio)?;
    let (kp, kd) = pd_gains(omega_h, spec.zeta)?;
    let mut notes = vec![format!(
        "omega_panel = {omega_panel:.6} rad/s is computed from (11) with Table II \
         (I = W H^3/12, sigma = rho W H); the paper prints {PAPER_OMEGA_PANEL} rad/s in (42), \
         which (11) with Table II does not give"
    )];
    let limiting = if omega_slosh <= omega_panel {
        "slosh"
    } else {
        "panel"
    };
    notes.push(format!("omega_res (10) is the {limiting} frequency"));
    if !spec.model_coriolis {
        notes.push("c_h is not modelled: the law uses c_h = 0 (Section IV.2)".to_string());
    }
    if spec.space == ControlSpace::Cartesian {
        notes.push(
            "Cartesian space: K_P, K_D act on the end-effector position error e = r_d - r_E \
             (x, y in the inertial plane); the law is the computed torque on (2)-(3) through \
             the generalized Jacobian J*, and (6), (9)-(11) and the generalized plant (13)-(18) \
             are the same as in joint space (Sections III.1-III.2)"
                .to_string(),
        );
    }
    Ok(MbPdDesign {
        kp: vec![kp; n],
        kd: vec![kd; n],
        omega_panel,
        omega_slosh,
        omega_res,
        omega_h,
        zeta: spec.zeta,
        bandwidth_ratio: spec.bandwidth_ratio,
        model_coriolis: spec.model_coriolis,
        space: spec.space,
        notes,
    })
}
