//! The MB-PD law with an H∞ term (12).

use lti::StateSpace;
use nalgebra::{Vector2, Vector4};

use crate::{
    ControlLaw, DiscreteController, Discretisation, JointMeasurement, JointReference, NominalModel, PdGains,
    RuntimeError,
};

/// MB-PD/H∞: `τ = Ĥ u + ĉ_h + ĝ_h − Ĥ u∞` (12), with `u` from (5) and `u∞ = K(y)` the
/// discretised H∞ controller's output for the measured error `y = E = [e; ė]`,
/// `e = q_d − q`. On the nominal model the error obeys `ë + K_D ė + K_P e = u∞` (14), the
/// sign the generalized plant of (15)–(18) is built with.
#[derive(Debug, Clone, PartialEq)]
pub struct MbPdHinfLaw {
    gains: PdGains,
    model: NominalModel,
    controller: DiscreteController,
}

impl MbPdHinfLaw {
    /// The law with these gains and nominal model, and the continuous H∞ controller
    /// `controller` (inputs `[e; ė]`, outputs `u∞`) discretised at the control period `dt`
    /// (s) by `method`. See [`DiscreteController::new`] for the checks.
    pub fn new(
        gains: PdGains,
        model: NominalModel,
        controller: &StateSpace,
        dt: f64,
        method: Discretisation,
    ) -> Result<Self, RuntimeError> {
        Ok(Self {
            gains,
            model,
            controller: DiscreteController::new(controller, dt, method)?,
        })
    }

    /// The gains of (5).
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }

    /// The nominal model of (12).
    pub fn model(&self) -> &NominalModel {
        &self.model
    }

    /// The discretised H∞ controller.
    pub fn controller(&self) -> &DiscreteController {
        &self.controller
    }
}

impl ControlLaw for MbPdHinfLaw {
    fn step(&mut self, measurement: &JointMeasurement, reference: &JointReference) -> Vector2<f64> {
        let (e, e_dot) = reference.error(measurement);
        let u_inf = self
            .controller
            .step(&Vector4::new(e[0], e[1], e_dot[0], e_dot[1]));
        let u = self.gains.acceleration(measurement, reference);
        self.model.torque(measurement, &(u - u_inf))
    }

    /// Zeroes the H∞ controller's state.
    fn reset(&mut self) {
        self.controller.reset();
    }

    fn kind(&self) -> &'static str {
        "mbpd_hinf"
    }
}
