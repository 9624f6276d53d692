//! Cartesian-space variants of the model-based laws: the error is the planar end-effector
//! position error `e = r_d − r_E` (inertial frame, N = 2), as Sections III.1–III.2 allow
//! ("the design procedure is similar … considering the Cartesian Space dynamics, i.e., (2)").
//!
//! The free-floating arm's end effector moves with `ṙ_E = J* q̇ + v_h h_cm` and
//! `r̈_E = J* q̈ + a_E`, J* the generalized Jacobian (see [`ffsms::GeneralizedJacobian`]).
//! The operational-space computed torque commands the Cartesian acceleration
//!
//! `r̈_cmd = r̈_d + K_D (ṙ_d − ṙ_E) + K_P (r_d − r_E)` — (5) in Cartesian coordinates,
//!
//! maps it to joints by `q̈_cmd = J*⁻¹ (r̈_cmd − a_E)` and applies (4),
//! `τ = Ĥ q̈_cmd + ĉ_h + ĝ_h`. This is the Cartesian form (2)–(3): with
//! `H_x = J*^{-T} Ĥ J*⁻¹` and `F = J*^{-T} τ` (3), (2) reads `F = H_x r̈_cmd + c_{h,x} + g_{h,x}`.
//! On the nominal model the end-effector error then obeys `ë + K_D ė + K_P e = 0`, (7)
//! without disturbances, and with the H∞ term `ë + K_D ė + K_P e = u∞`, (14), so the gains
//! (6), (9)–(11) and the generalized plant (13)–(18) carry over unchanged.
//!
//! # Singularities
//!
//! J*⁻¹ does not exist where `det J* = 0`. The free-floating arm's singular set is not the
//! fixed-base one: the stretched arm `q₂ = 0` is singular only when the base's joint-1 mount
//! is collinear with the links too (for example `q = (0, 0)`, where every column of J* is
//! normal to the one line the system lies on); for other `q₁` the base's reaction rotation
//! keeps J* regular. Near a singularity any computed torque grows without bound, and a
//! saturated or damped inverse would silently stop tracking `r_d`. So `step` returns
//! [`SingularJacobian`] when `|det J*|` is below the threshold given at construction (or is
//! not a number), and leaves the decision (hold, switch to joint space, abort) to the caller.

use lti::StateSpace;
use nalgebra::{Matrix2, Vector2, Vector4};
use thiserror::Error;

use crate::{DiscreteController, Discretisation, JointMeasurement, NominalModel, PdGains, RuntimeError};

/// The measurement a Cartesian law needs at one sample: the joint state and the base
/// attitude θ₀, which the ADCS sensors measure even while its actuators are off (Section II).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianMeasurement {
    /// Base attitude θ₀ (rad), inertial frame.
    pub theta0: f64,
    /// Joint angles q (rad).
    pub q: Vector2<f64>,
    /// Joint rates q̇ (rad/s).
    pub qd: Vector2<f64>,
}

/// The desired end-effector motion at one sample, relative to the system centre of mass in
/// the inertial frame: `r_d`, `ṙ_d`, `r̈_d` of (5) written in Cartesian coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianReference {
    /// Desired end-effector position r_d (m).
    pub r: Vector2<f64>,
    /// Desired end-effector velocity ṙ_d (m/s).
    pub rd: Vector2<f64>,
    /// Desired end-effector acceleration r̈_d (m/s²).
    pub rdd: Vector2<f64>,
}

/// `step` of a Cartesian law could not map the commanded acceleration through J*⁻¹:
/// the generalized Jacobian is (nearly) singular at this configuration.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
#[error(
    "the generalized Jacobian J* is singular at q = {q:?} rad: |det J*| = {det:e} m^2 is below the \
     threshold {min_det:e} m^2, so the Cartesian law (2)-(3) cannot invert it"
)]
pub struct SingularJacobian {
    /// The joint angles q (rad) of the measurement.
    pub q: [f64; 2],
    /// det J* there (m²; NaN for non-finite input).
    pub det: f64,
    /// The law's threshold on |det J*| (m²).
    pub min_det: f64,
}

/// The parts both Cartesian laws share: gains, nominal model, singularity threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CartesianCore {
    gains: PdGains,
    model: NominalModel,
    min_det: f64,
}

impl CartesianCore {
    fn new(gains: PdGains, model: NominalModel, min_det: f64) -> Result<Self, RuntimeError> {
        if !(min_det.is_finite() && min_det > 0.0) {
            return Err(RuntimeError::SingularityThreshold { value: min_det });
        }
        Ok(Self {
            gains,
            model,
            min_det,
        })
    }

    /// The end-effector error `E = [e; ė]` of (17)–(18) in Cartesian coordinates, with
    /// `r_E` and `ṙ_E = J* q̇ + v_h h_cm` from the nominal model, and J* itself.
    fn error(&self, m: &CartesianMeasurement, r: &CartesianReference) -> (Vector4<f64>, Matrix2<f64>) {
        let arm = self.model.model();
        let r_e = arm.end_effector_position(m.theta0, &m.q);
        let g = arm.generalized_jacobian(m.theta0, &m.q);
        let rd_e = g.jacobian * m.qd + g.momentum_drift * self.model.h_cm();
        let (e, e_dot) = (r.r - r_e, r.rd - rd_e);
        (Vector4::new(e[0], e[1], e_dot[0], e_dot[1]), g.jacobian)
    }

    /// The torque (4) realising the Cartesian acceleration `a`: `q̈_cmd = J*⁻¹ (a − a_E)`,
    /// `τ = Ĥ q̈_cmd + ĉ_h + ĝ_h`, or [`SingularJacobian`] if `|det J*| < min_det`.
    fn torque(
        &self,
        m: &CartesianMeasurement,
        jacobian: &Matrix2<f64>,
        a: &Vector2<f64>,
    ) -> Result<Vector2<f64>, SingularJacobian> {
        let det = jacobian.determinant();
        // NaN (non-finite input) is reported too, rather than turned into NaN torques.
        if det.is_nan() || det.abs() < self.min_det {
            return Err(SingularJacobian {
                q: [m.q[0], m.q[1]],
                det,
                min_det: self.min_det,
            });
        }
        let adjugate = Matrix2::new(
            jacobian[(1, 1)],
            -jacobian[(0, 1)],
            -jacobian[(1, 0)],
            jacobian[(0, 0)],
        );
        let a_e = self
            .model
            .model()
            .end_effector_bias_acceleration(m.theta0, &m.q, &m.qd, self.model.h_cm());
        let qdd_cmd = adjugate * (a - a_e) / det;
        let joints = JointMeasurement { q: m.q, qd: m.qd };
        Ok(self.model.torque(&joints, &qdd_cmd))
    }

    /// `r̈_d + K_D ė + K_P e`, (5) in Cartesian coordinates, for `E = [e; ė]`.
    fn pd_acceleration(&self, r: &CartesianReference, error: &Vector4<f64>) -> Vector2<f64> {
        let (e, e_dot) = (error.fixed_rows::<2>(0), error.fixed_rows::<2>(2));
        r.rdd + self.gains.kd().component_mul(&e_dot) + self.gains.kp().component_mul(&e)
    }
}

/// Cartesian MB-PD: `r̈_cmd = r̈_d + K_D (ṙ_d − ṙ_E) + K_P (r_d − r_E)`, (5) on the end
/// effector, realised by (4) through J*⁻¹ as in (2)–(3) (see the module docs of `runtime::cartesian`). On the
/// nominal model the end-effector error obeys `ë + K_D ė + K_P e = 0`, (7) without
/// disturbances. With [`crate::CoriolisTerm::Omitted`] only ĉ_h of (4) is dropped; the
/// kinematic bias `a_E` is always compensated.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianMbPdLaw {
    core: CartesianCore,
}

impl CartesianMbPdLaw {
    /// The law with gains (6) on the two end-effector coordinates, this nominal model, and
    /// the singularity threshold `min_det` on |det J*| (m², positive and finite, else
    /// [`RuntimeError::SingularityThreshold`]).
    pub fn new(gains: PdGains, model: NominalModel, min_det: f64) -> Result<Self, RuntimeError> {
        Ok(Self {
            core: CartesianCore::new(gains, model, min_det)?,
        })
    }

    /// One sample: the joint torques τ (N m) for this measurement and end-effector
    /// reference, or [`SingularJacobian`] near a singularity. Does not allocate.
    pub fn step(
        &mut self,
        measurement: &CartesianMeasurement,
        reference: &CartesianReference,
    ) -> Result<Vector2<f64>, SingularJacobian> {
        let (error, jacobian) = self.core.error(measurement, reference);
        let a = self.core.pd_acceleration(reference, &error);
        self.core.torque(measurement, &jacobian, &a)
    }
}

/// Cartesian MB-PD/H∞: (12) on the end effector, `r̈_cmd = u − u∞` with `u` the Cartesian
/// (5) and `u∞` the discretised H∞ controller's output for the measured end-effector error
/// `y = E = [e; ė]`, `e = r_d − r_E`; realised by (4) through J*⁻¹. On the nominal model the
/// error obeys `ë + K_D ė + K_P e = u∞` (14), the sign of the generalized plant (15)–(18).
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianMbPdHinfLaw {
    core: CartesianCore,
    controller: DiscreteController,
}

impl CartesianMbPdHinfLaw {
    /// The law with gains (6), nominal model and singularity threshold as in
    /// [`CartesianMbPdLaw::new`], and the continuous H∞ controller `controller` (inputs
    /// `[e; ė]`, outputs `u∞`, both in end-effector coordinates) discretised at the control
    /// period `dt` (s) by `method`; see [`DiscreteController::new`] for its checks.
    pub fn new(
        gains: PdGains,
        model: NominalModel,
        min_det: f64,
        controller: &StateSpace,
        dt: f64,
        method: Discretisation,
    ) -> Result<Self, RuntimeError> {
        Ok(Self {
            core: CartesianCore::new(gains, model, min_det)?,
            controller: DiscreteController::new(controller, dt, method)?,
        })
    }

    /// The discretised H∞ controller.
    pub fn controller(&self) -> &DiscreteController {
        &self.controller
    }

    /// One sample: the joint torques τ (N m), or [`SingularJacobian`] near a singularity.
    /// The H∞ controller advances by one sample either way, since it has seen `E`. Does not
    /// allocate.
    pub fn step(
        &mut self,
        measurement: &CartesianMeasurement,
        reference: &CartesianReference,
    ) -> Result<Vector2<f64>, SingularJacobian> {
        let (error, jacobian) = self.core.error(measurement, reference);
        let u_inf = self.controller.step(&error);
        let a = self.core.pd_acceleration(reference, &error) - u_inf;
        self.core.torque(measurement, &jacobian, &a)
    }

    /// Zeroes the H∞ controller's state.
    pub fn reset(&mut self) {
        self.controller.reset();
    }
}
