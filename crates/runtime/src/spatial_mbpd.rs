//! The model-based PD law (4)–(5) and the MB-PD/H∞ law (12) for a spatial free-floating
//! robot with N joints.
//!
//! Both evaluate the nominal reduced model at the measured base attitude: with h_cm ≠ 0 the
//! base twist that the momentum fixes, and with it c_h and g_h, depend on the attitude
//! through Rᵀ h_cm. The base's angular rate is not an input: on the model it follows from
//! h_cm, q and q̇ (the momentum balance), which is what the law's c_h is computed from.

use ffsms::ModelError;
use ffsms::nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};
use ffsms::spatial::{Robot, SpatialReducedModel};

use crate::nominal::check_diagonal;
use crate::{DiscreteController, Discretisation, RuntimeError};

/// One sample of a spatial robot's measurement: joint angles and rates (URDF order) and the
/// base attitude (base → inertial), which c_h and g_h need when h_cm ≠ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialMeasurement<'a> {
    /// q (rad).
    pub q: &'a [f64],
    /// q̇ (rad/s).
    pub qd: &'a [f64],
    /// The measured base attitude.
    pub attitude: UnitQuaternion<f64>,
}

/// The desired joint motion at one sample, q_d, q̇_d, q̈_d of (5), N entries each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialReference<'a> {
    /// q_d (rad).
    pub q: &'a [f64],
    /// q̇_d (rad/s).
    pub qd: &'a [f64],
    /// q̈_d (rad/s²).
    pub qdd: &'a [f64],
}

/// MB-PD for N joints: τ = Ĥ*(q) u + ĉ_h + ĝ_h (4) with u = q̈_d + K_D (q̇_d − q̇) + K_P (q_d − q)
/// (5), on the nominal spatial model at the angular momentum h_cm the law is given. On that
/// model each joint's error obeys ë + K_D ė + K_P e = 0. Nothing in `step` allocates.
#[derive(Debug, Clone)]
pub struct SpatialMbPdLaw {
    kp: Vec<f64>,
    kd: Vec<f64>,
    h_cm: Vector3<f64>,
    model_coriolis: bool,
    model: SpatialReducedModel,
    u: DVector<f64>,
    tau: DVector<f64>,
    /// Ĥ* at the last sample, for the H∞ term of (12).
    h: DMatrix<f64>,
}

impl SpatialMbPdLaw {
    /// The law for `robot` (its nominal parameters), with the diagonals of K_P and K_D (one
    /// positive entry per joint) and the angular momentum h_cm (inertial axes, N m s).
    pub fn new(robot: &Robot, kp: &[f64], kd: &[f64], h_cm: Vector3<f64>) -> Result<Self, RuntimeError> {
        let model = SpatialReducedModel::new(robot)?;
        let n = model.dof();
        check_diagonal("K_P", kp, n)?;
        check_diagonal("K_D", kd, n)?;
        if let Some(&value) = h_cm.iter().find(|v| !v.is_finite()) {
            return Err(RuntimeError::NonFinite { what: "h_cm", value });
        }
        Ok(Self {
            kp: kp.to_vec(),
            kd: kd.to_vec(),
            h_cm,
            model_coriolis: true,
            model,
            u: DVector::zeros(n),
            tau: DVector::zeros(n),
            h: DMatrix::zeros(n, n),
        })
    }

    /// The same law with `ĉ_h = 0` when `model_coriolis` is false (the paper's MB-PD/H∞,
    /// Section IV.2); ĝ_h is kept.
    pub fn with_coriolis(mut self, model_coriolis: bool) -> Self {
        self.model_coriolis = model_coriolis;
        self
    }

    /// N.
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// The joint torques τ (N m) for this sample. Wrong lengths and non-finite values are
    /// errors (the model's), not panics.
    pub fn step(
        &mut self,
        measurement: &SpatialMeasurement<'_>,
        reference: &SpatialReference<'_>,
    ) -> Result<&[f64], ModelError> {
        check_lengths(self.dof(), measurement, reference)?;
        self.torque(measurement, reference)?;
        Ok(self.tau.as_slice())
    }

    /// τ = Ĥ* u + ĉ_h + ĝ_h into `self.tau` (lengths checked by the caller), keeping Ĥ* in
    /// `self.h`; non-finite torques are an error.
    fn torque(
        &mut self,
        measurement: &SpatialMeasurement<'_>,
        reference: &SpatialReference<'_>,
    ) -> Result<(), ModelError> {
        let terms = self
            .model
            .terms(&measurement.attitude, &self.h_cm, measurement.q, measurement.qd)?;
        for k in 0..self.u.len() {
            let e = reference.q[k] - measurement.q[k];
            let e_dot = reference.qd[k] - measurement.qd[k];
            self.u[k] = reference.qdd[k] + self.kd[k] * e_dot + self.kp[k] * e;
        }
        if self.model_coriolis {
            self.tau.copy_from(&terms.c_h);
            self.tau += &terms.g_h;
        } else {
            self.tau.copy_from(&terms.g_h);
        }
        self.tau.gemv(1.0, &terms.h, &self.u, 1.0);
        self.h.copy_from(&terms.h);
        finite_torques(&self.tau)
    }
}

fn finite_torques(tau: &DVector<f64>) -> Result<(), ModelError> {
    if tau.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::NonFinite { what: "the torques" });
    }
    Ok(())
}

/// MB-PD/H∞ for N joints: τ = Ĥ* u + ĉ_h + ĝ_h − Ĥ* u∞ (12), with u from (5) and u∞ = K(y) the
/// discretised H∞ controller's output for the measured error y = E = [e; ė] (2N), e = q_d − q.
/// On the nominal model each joint's error obeys ë + K_D ė + K_P e = u∞ (14). Nothing in
/// `step` allocates.
#[derive(Debug, Clone)]
pub struct SpatialMbPdHinfLaw {
    mbpd: SpatialMbPdLaw,
    controller: DiscreteController,
    measured_error: Vec<f64>,
    u_inf: DVector<f64>,
}

impl SpatialMbPdHinfLaw {
    /// The law from its MB-PD part and the continuous H∞ controller `controller` (inputs
    /// [e; ė], 2N; outputs u∞, N) discretised at the control period `dt` (s) by `method`.
    pub fn new(
        mbpd: SpatialMbPdLaw,
        controller: &lti::StateSpace,
        dt: f64,
        method: Discretisation,
    ) -> Result<Self, RuntimeError> {
        let n = mbpd.dof();
        Ok(Self {
            controller: DiscreteController::with_joints(controller, n, dt, method)?,
            mbpd,
            measured_error: vec![0.0; 2 * n],
            u_inf: DVector::zeros(n),
        })
    }

    /// N.
    pub fn dof(&self) -> usize {
        self.mbpd.dof()
    }

    /// The discretised H∞ controller.
    pub fn controller(&self) -> &DiscreteController {
        &self.controller
    }

    /// The joint torques τ (N m) for this sample, advancing the H∞ controller's state. Wrong
    /// lengths, non-finite inputs and a model that cannot be evaluated are errors, not panics,
    /// and leave the controller's state as it was (the model part is evaluated first).
    pub fn step(
        &mut self,
        measurement: &SpatialMeasurement<'_>,
        reference: &SpatialReference<'_>,
    ) -> Result<&[f64], ModelError> {
        let n = self.dof();
        check_lengths(n, measurement, reference)?;
        for k in 0..n {
            self.measured_error[k] = reference.q[k] - measurement.q[k];
            self.measured_error[n + k] = reference.qd[k] - measurement.qd[k];
        }
        if self.measured_error.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::NonFinite {
                what: "the measured error",
            });
        }
        self.mbpd.torque(measurement, reference)?;
        let u_inf = self.controller.step_slice(&self.measured_error)?;
        self.u_inf.copy_from_slice(u_inf);
        self.mbpd.tau.gemv(-1.0, &self.mbpd.h, &self.u_inf, 1.0);
        finite_torques(&self.mbpd.tau)?;
        Ok(self.mbpd.tau.as_slice())
    }

    /// Sets the H∞ controller's state to zero.
    pub fn reset(&mut self) {
        self.controller.reset();
    }
}

/// Every signal of a sample has one value per joint, or [`ModelError::WrongLength`] names the
/// first that has not.
fn check_lengths(
    n: usize,
    measurement: &SpatialMeasurement<'_>,
    reference: &SpatialReference<'_>,
) -> Result<(), ModelError> {
    for (what, values) in [
        ("q", measurement.q),
        ("q̇", measurement.qd),
        ("q_d", reference.q),
        ("q̇_d", reference.qd),
        ("q̈_d", reference.qdd),
    ] {
        if values.len() != n {
            return Err(ModelError::WrongLength {
                what,
                expected: n,
                got: values.len(),
            });
        }
    }
    Ok(())
}
