//! A spatial controller file → the on-board law it describes.

use ffsms::ModelError;
use ffsms::nalgebra::Vector3;
use formats::{ControllerFile, ControllerKind};
use runtime::{Discretisation, SpatialMbPdHinfLaw, SpatialMbPdLaw, SpatialMeasurement, SpatialReference};

use crate::SimError;
use crate::law::HinfDiscretisation;

/// What a spatial law is built with besides the controller file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialLawSettings {
    /// Control period (s).
    pub period: f64,
    /// h_cm the law assumes (inertial axes, N m s).
    pub h_cm: Vector3<f64>,
    /// Evaluate ĉ_h even where the design omits it (the ideal run: the plant is the law's
    /// model).
    pub force_coriolis: bool,
    /// Discretisation of the H∞ part.
    pub discretisation: HinfDiscretisation,
}

/// The spatial MB-PD (4)–(5) or MB-PD/H∞ (12) law.
// One law per run: the size of the larger variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum SpatialLaw {
    /// MB-PD.
    MbPd(SpatialMbPdLaw),
    /// MB-PD/H∞.
    MbPdHinf(SpatialMbPdHinfLaw),
}

impl SpatialLaw {
    /// The law of a spatial controller file; other kinds are
    /// [`SimError::UnsupportedController`].
    pub fn build(file: &ControllerFile, settings: &SpatialLawSettings) -> Result<Self, SimError> {
        let err = |message: String| SimError::Law {
            name: file.name.clone(),
            message,
        };
        let mbpd = |m: &formats::controller_file::SpatialMbPdController| {
            let d = &m.design;
            SpatialMbPdLaw::new(&m.robot, &d.kp, &d.kd, settings.h_cm)
                .map(|law| law.with_coriolis(d.model_coriolis || settings.force_coriolis))
                .map_err(|e| err(formats::error_chain(&e)))
        };
        match &file.controller {
            ControllerKind::SpatialMbPd(m) => Ok(Self::MbPd(mbpd(m)?)),
            ControllerKind::SpatialMbPdHinf(m) => {
                let k = m
                    .hinf
                    .controller
                    .to_state_space()
                    .map_err(|e| err(formats::error_chain(&e)))?;
                let method = match settings.discretisation {
                    HinfDiscretisation::Tustin => Discretisation::Tustin,
                    HinfDiscretisation::Zoh => Discretisation::Zoh,
                };
                let law = SpatialMbPdHinfLaw::new(mbpd(&m.mbpd)?, &k, settings.period, method)
                    .map_err(|e| err(formats::error_chain(&e)))?;
                Ok(Self::MbPdHinf(law))
            }
            other => Err(SimError::UnsupportedController {
                name: file.name.clone(),
                kind: other.kind_name(),
            }),
        }
    }

    /// N.
    pub fn dof(&self) -> usize {
        match self {
            Self::MbPd(l) => l.dof(),
            Self::MbPdHinf(l) => l.dof(),
        }
    }

    /// The law's kind, as controller files name it ([`ControllerKind::kind_name`]).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::MbPd(_) => "spatial_mbpd",
            Self::MbPdHinf(_) => "spatial_mbpd_hinf",
        }
    }

    /// One sample: the joint torques (N m).
    pub fn step(
        &mut self,
        measurement: &SpatialMeasurement<'_>,
        reference: &SpatialReference<'_>,
    ) -> Result<&[f64], ModelError> {
        match self {
            Self::MbPd(l) => l.step(measurement, reference),
            Self::MbPdHinf(l) => l.step(measurement, reference),
        }
    }
}
