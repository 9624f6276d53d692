//! The model-based PD law (4)–(5).

use nalgebra::Vector2;

use crate::{ControlLaw, JointMeasurement, JointReference, NominalModel, PdGains};

/// MB-PD: `τ = Ĥ(q) u + ĉ_h + ĝ_h` (4) with `u = q̈_d + K_D (q̇_d − q̇) + K_P (q_d − q)` (5).
/// On the nominal model the error obeys `ë + K_D ė + K_P e = 0`, (7) without disturbances.
#[derive(Debug, Clone, PartialEq)]
pub struct MbPdLaw {
    gains: PdGains,
    model: NominalModel,
}

impl MbPdLaw {
    /// The law with these gains and this nominal model.
    pub fn new(gains: PdGains, model: NominalModel) -> Self {
        Self { gains, model }
    }

    /// The gains of (5).
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }

    /// The nominal model of (4).
    pub fn model(&self) -> &NominalModel {
        &self.model
    }
}

impl ControlLaw for MbPdLaw {
    fn step(&mut self, measurement: &JointMeasurement, reference: &JointReference) -> Vector2<f64> {
        let u = self.gains.acceleration(measurement, reference);
        self.model.torque(measurement, &u)
    }

    /// Stateless: nothing to reset.
    fn reset(&mut self) {}

    fn kind(&self) -> &'static str {
        "mbpd"
    }
}
