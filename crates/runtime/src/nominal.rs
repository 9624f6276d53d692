//! The parts shared by the model-based laws: the PD gains of (5) and the nominal model that
//! evaluates Ĥ, ĉ_h, ĝ_h of (4).

use ffsms::ReducedModel;
use nalgebra::Vector2;

use crate::{JointMeasurement, JointReference, RuntimeError};

/// Number of joints of the arm.
pub(crate) const JOINTS: usize = 2;

/// The diagonal gains K_P, K_D of (5), positive as (6) makes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains {
    kp: Vector2<f64>,
    kd: Vector2<f64>,
}

impl PdGains {
    /// Checks that both diagonals have one positive finite entry per joint.
    pub fn new(kp: &[f64], kd: &[f64]) -> Result<Self, RuntimeError> {
        Ok(Self {
            kp: diagonal("K_P", kp)?,
            kd: diagonal("K_D", kd)?,
        })
    }

    /// Diagonal of K_P (1/s²).
    pub fn kp(&self) -> &Vector2<f64> {
        &self.kp
    }

    /// Diagonal of K_D (1/s).
    pub fn kd(&self) -> &Vector2<f64> {
        &self.kd
    }

    /// The new control input (5): `u = q̈_d + K_D (q̇_d − q̇) + K_P (q_d − q)`.
    pub fn acceleration(&self, measurement: &JointMeasurement, reference: &JointReference) -> Vector2<f64> {
        let (e, e_dot) = reference.error(measurement);
        reference.qdd + self.kd.component_mul(&e_dot) + self.kp.component_mul(&e)
    }
}

fn diagonal(name: &'static str, values: &[f64]) -> Result<Vector2<f64>, RuntimeError> {
    check_diagonal(name, values, JOINTS)?;
    Ok(Vector2::new(values[0], values[1]))
}

/// A gain diagonal with one positive finite entry for each of `joints` joints.
pub(crate) fn check_diagonal(name: &'static str, values: &[f64], joints: usize) -> Result<(), RuntimeError> {
    if values.len() != joints {
        return Err(RuntimeError::GainCount {
            name,
            expected: joints,
            found: values.len(),
        });
    }
    if let Some((index, &value)) = values
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v > 0.0))
    {
        return Err(RuntimeError::Gain { name, index, value });
    }
    Ok(())
}

/// Whether the law evaluates ĉ_h in (4), or sets ĉ_h = 0 to save computation as Section
/// III.1 allows (the neglected term then acts like a parameter error in d_unc (8)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CoriolisTerm {
    /// ĉ_h is evaluated from the nominal model.
    #[default]
    Included,
    /// ĉ_h = 0.
    Omitted,
}

/// The controller's model of the arm: the nominal reduced model (1) at the angular momentum
/// h_cm it assumes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalModel {
    model: ReducedModel,
    h_cm: f64,
    coriolis: CoriolisTerm,
}

impl NominalModel {
    /// The model `model` at angular momentum `h_cm` (N m s), with or without ĉ_h.
    pub fn new(model: ReducedModel, h_cm: f64, coriolis: CoriolisTerm) -> Result<Self, RuntimeError> {
        if !h_cm.is_finite() {
            return Err(RuntimeError::NonFinite {
                what: "h_cm",
                value: h_cm,
            });
        }
        Ok(Self {
            model,
            h_cm,
            coriolis,
        })
    }

    /// The reduced model.
    pub fn model(&self) -> &ReducedModel {
        &self.model
    }

    /// The angular momentum the law assumes (N m s).
    pub fn h_cm(&self) -> f64 {
        self.h_cm
    }

    /// Whether ĉ_h is evaluated.
    pub fn coriolis(&self) -> CoriolisTerm {
        self.coriolis
    }

    /// The computed torque (4), `τ = Ĥ(q) v + ĉ_h + ĝ_h`, for a commanded acceleration `v`.
    pub fn torque(&self, measurement: &JointMeasurement, v: &Vector2<f64>) -> Vector2<f64> {
        let t = self.model.terms(self.h_cm, &measurement.q, &measurement.qd);
        let tau = t.h * v + t.g_h;
        match self.coriolis {
            CoriolisTerm::Included => tau + t.c_h,
            CoriolisTerm::Omitted => tau,
        }
    }
}
