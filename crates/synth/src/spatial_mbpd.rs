//! MB-PD and MB-PD/H∞ for a spatial robot with N joints: the rules (6), (9)–(11) with ω_res
//! from the base's appendages, and the generalized plant (13)–(18) with E = [e; ė] of
//! dimension 2N.
//!
//! The rules are the planar ones ([`crate::mbpd`]): ω_panel and ω_slosh (11) are properties of
//! the panel and the fuel on the base, not of the arm, so the appendages file gives them,
//! ω_res = min(ω_panel, ω_slosh) (10), ω_h = ω_res / r (9) and (k_p, k_d) = (ω_h², 2 ζ ω_h)
//! (6), the same for every joint. Under the law (12) on the nominal reduced model each joint's
//! error obeys (14), ë + K_D ė + K_P e = u∞, whatever N: the generalized plant is
//! [`crate::mbpd_hinf::generalized_plant`] with N-joint weights. With diagonal weights it
//! splits into N identical blocks after a permutation of its states and signals;
//! [`crate::hinfsyn`] finds that from the zero pattern, solves one block and certifies the
//! assembled controller on the whole plant.

use std::path::Path;

use ffsms::spatial::{BaseAppendages, Robot};
use formats::{FormatError, MbPdDesign, SpatialMbPdSpec};
use thiserror::Error;

use crate::mbpd::{MbPdError, omega_h, omega_res, pd_gains};
use crate::mbpd_hinf::{CheckedWeights, MbPdHinfError, generalized_plant};

/// Errors of a spatial MB-PD or MB-PD/H∞ design.
#[derive(Debug, Error)]
pub enum SpatialMbPdError {
    /// The robot's URDF cannot be read or describes no valid robot.
    #[error("the robot {}", path.display())]
    Robot {
        /// The URDF.
        path: std::path::PathBuf,
        /// Why.
        source: ffsms::spatial::RobotError,
    },
    /// The appendages file cannot be read or is invalid.
    #[error(transparent)]
    Appendages(#[from] FormatError),
    /// The appendages file has neither a panel nor a slosh mass, so (10) has no ω_res.
    #[error(
        "the appendages file has neither a panel nor a slosh mass: (10) takes ω_res from them, so \
         the bandwidth rule (9) has nothing to stay below; add `panel` or `slosh`"
    )]
    NoFlexibleMode,
    /// A design rule rejects the design.
    #[error(transparent)]
    Rules(#[from] MbPdError),
    /// The generalized plant cannot be built (weights and their sizes).
    #[error(transparent)]
    Plant(#[from] MbPdHinfError),
}

/// The robot and appendages a spatial design refers to, read relative to the design file.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialPlant {
    /// The robot from its URDF.
    pub robot: Robot,
    /// The base's panel and slosh.
    pub appendages: BaseAppendages,
}

impl SpatialPlant {
    /// Reads `spec.robot` (URDF) and `spec.appendages`, relative to `design_path`.
    pub fn load(design_path: &Path, spec: &SpatialMbPdSpec) -> Result<Self, SpatialMbPdError> {
        let urdf = formats::physical::resolve_reference(design_path, &spec.robot);
        let robot = Robot::from_urdf_file(&urdf).map_err(|source| SpatialMbPdError::Robot {
            path: urdf.clone(),
            source,
        })?;
        let appendages = formats::spatial::load_base_appendages(&formats::physical::resolve_reference(
            design_path,
            &spec.appendages,
        ))?;
        Ok(Self { robot, appendages })
    }
}

/// Applies (6), (9)–(11) with ω_panel and ω_slosh from the appendages; every joint gets the
/// same ω_h and ζ, as in (44)–(45). An absent appendage has no mode (its frequency is
/// recorded as infinite); with neither, [`SpatialMbPdError::NoFlexibleMode`].
pub fn design(spec: &SpatialMbPdSpec, plant: &SpatialPlant) -> Result<MbPdDesign, SpatialMbPdError> {
    let omega_panel = plant
        .appendages
        .panel
        .as_ref()
        .map_or(f64::INFINITY, |p| p.first_mode_frequency());
    let omega_slosh = plant
        .appendages
        .slosh
        .as_ref()
        .map_or(f64::INFINITY, |s| s.frequency());
    let omega_res = omega_res(omega_panel, omega_slosh);
    if !omega_res.is_finite() {
        return Err(SpatialMbPdError::NoFlexibleMode);
    }
    let omega_h = omega_h(omega_res, spec.bandwidth_ratio)?;
    let (kp, kd) = pd_gains(omega_h, spec.zeta)?;
    let n = plant.robot.dof();
    let limiting = if omega_slosh <= omega_panel {
        "slosh"
    } else {
        "panel"
    };
    let mut notes = vec![
        format!(
            "spatial robot {:?} with N = {n} joints; omega_panel and omega_slosh (11) from the \
             base-appendages file",
            plant.robot.name
        ),
        format!("omega_res (10) is the {limiting} frequency"),
    ];
    if !spec.model_coriolis {
        notes.push("c_h is not modelled: the law uses c_h = 0 (Section IV.2)".to_string());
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
        space: formats::ControlSpace::Joint,
        notes,
    })
}

/// The generalized plant (13)–(18) of a spatial MB-PD/H∞ design: the gains of `design` and
/// the weights checked for N joints (W_u, W_d N×N, W_e, W_n 2N×2N).
pub fn generalized(
    design: &MbPdDesign,
    weights: &formats::HinfWeights,
) -> Result<(CheckedWeights, lti::Partitioned), SpatialMbPdError> {
    let checked = weights.check(design.kp.len()).map_err(MbPdHinfError::from)?;
    let plant = generalized_plant(&design.kp, &design.kd, &checked)?;
    Ok((checked, plant))
}
