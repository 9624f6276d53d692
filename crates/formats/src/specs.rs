//! The plant specifications of a design file: what an `MbPd`, `MbPdHinf` or `LpvHinf` design
//! asks for, and the MB-PD design result written into controller files.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::options::PsmOptions;
use crate::weights::HinfWeights;

/// The coordinates the MB-PD error is written in.
///
/// In [`ControlSpace::Joint`] the law is (4)–(5) on the joint-space dynamics (1), with
/// `e = q_d − q`. In [`ControlSpace::Cartesian`] it is the same computed-torque law on the
/// Cartesian-space dynamics (2)–(3), with `e = r_d − r_E` the planar end-effector position
/// error (N = 2) and `F = J^{-T} τ` through the generalized Jacobian J* of the free-floating
/// arm. The rules (6), (9)–(11) and the generalized plant (13)–(18) are the same in both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ControlSpace {
    /// Joint angles q, dynamics (1) (the paper's Section IV designs).
    #[default]
    Joint,
    /// End-effector position r_E in the inertial plane, dynamics (2)–(3).
    Cartesian,
}

/// The MB-PD part of a design file (payload of the `MbPd` plant variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MbPdSpec {
    /// The plant description file, relative to the design file.
    pub physical: PathBuf,
    /// `r = ω_res / ω_h` in (9): at least 2 (the paper's choice (44)), ideally 5.
    #[serde(default = "default_bandwidth_ratio")]
    pub bandwidth_ratio: f64,
    /// Damping ratio ζ in (6); the paper takes a critically damped response, ζ = 1.
    #[serde(default = "default_zeta")]
    pub zeta: f64,
    /// Whether the law (4)/(12) evaluates `ĉ_h`; `false` sets `ĉ_h = 0`, as the paper does
    /// for MB-PD/H∞ (Section IV.2).
    #[serde(default = "default_model_coriolis")]
    pub model_coriolis: bool,
    /// The coordinates of the error `e` in (5), (7), (13)–(18); joint space when absent, so
    /// existing design files keep their meaning.
    #[serde(default)]
    pub space: ControlSpace,
}

pub(crate) fn default_bandwidth_ratio() -> f64 {
    2.0
}

pub(crate) fn default_zeta() -> f64 {
    1.0
}

pub(crate) fn default_model_coriolis() -> bool {
    true
}

/// The result of the MB-PD rules: gains (6) and the frequencies of (9)–(11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MbPdDesign {
    /// Diagonal of `K_P`, `k_p,i = ω_h,i²` (6).
    pub kp: Vec<f64>,
    /// Diagonal of `K_D`, `k_d,i = 2 ζ_i ω_h,i` (6).
    pub kd: Vec<f64>,
    /// ω_panel from (11) and Table II, as computed (rad/s).
    pub omega_panel: f64,
    /// ω_slosh from (11) (rad/s).
    pub omega_slosh: f64,
    /// ω_res = min(ω_panel, ω_slosh) (10) (rad/s).
    pub omega_res: f64,
    /// ω_h = ω_res / r (9) (rad/s).
    pub omega_h: f64,
    /// The damping ratio ζ used in (6).
    pub zeta: f64,
    /// The bandwidth ratio r used in (9).
    pub bandwidth_ratio: f64,
    /// Whether the law evaluates `ĉ_h`.
    pub model_coriolis: bool,
    /// The coordinates the gains act in: one `K_P`, `K_D` entry per joint (1), or per
    /// end-effector coordinate (2)–(3). Joint space when absent from a controller file.
    #[serde(default)]
    pub space: ControlSpace,
    /// Remarks for the user, such as the disagreement with (42).
    pub notes: Vec<String>,
}

/// The MB-PD/H∞ part of a design file (payload of the `MbPdHinf` plant variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MbPdHinfSpec {
    /// The MB-PD part: gains by (6), (9)–(11).
    pub mbpd: MbPdSpec,
    /// The weights (46)–(47) or others.
    pub weights: HinfWeights,
}

/// The LPV/H∞ part of a design file (payload of the `LpvHinf` plant variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LpvHinfSpec {
    /// The plant description (Tables I–II, slosh, h_cm), relative to the design file.
    pub physical: PathBuf,
    /// Duration T (s) of the desired trajectory (40)–(41) along which ρ(x) is sampled.
    pub trajectory_duration: f64,
    /// Number of samples of ρ along it (at least 2).
    pub samples: usize,
    /// PSM settings: scaling, m, box margin.
    #[serde(default)]
    pub psm: PsmOptions,
    /// The weights (49).
    pub weights: HinfWeights,
}
