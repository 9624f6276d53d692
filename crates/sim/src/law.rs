//! The on-board laws of `runtime`, built from controller files: MB-PD (4)–(5) and
//! MB-PD/H∞ (12) with the H∞ controller discretised at the control period.

use ffsms::ReducedModel;
use formats::controller_file::{ControllerFile, ControllerKind, MbPdController};
pub use runtime::{ControlLaw, JointMeasurement, JointReference};
use runtime::{
    CoriolisTerm, Discretisation, LpvHinfLaw, MbPdHinfLaw, MbPdLaw, NominalModel, PdGains, SchedulingMap,
};
use serde::{Deserialize, Serialize};

use crate::{SimError, plant};

/// How the H∞ part of (12) is discretised at the control period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum HinfDiscretisation {
    /// Bilinear (Tustin) transform, the runtime's default.
    #[default]
    Tustin,
    /// Zero-order hold on the controller's input.
    Zoh,
}

/// What the law is built with besides the controller file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawSettings {
    /// Control period (s).
    pub period: f64,
    /// The angular momentum the law assumes, ĥ_cm (N m s).
    pub h_cm: f64,
    /// Evaluate ĉ_h even when the design sets ĉ_h = 0 (the ideal run).
    pub force_coriolis: bool,
    /// Discretisation of the H∞ part.
    pub discretisation: HinfDiscretisation,
}

fn law_error(file: &ControllerFile) -> impl Fn(String) -> SimError + '_ {
    move |message| SimError::Law {
        name: file.name.clone(),
        message,
    }
}

/// The gains of (5) and the nominal model of (4) from the MB-PD part of a controller file.
fn mbpd_parts(
    file: &ControllerFile,
    mbpd: &MbPdController,
    settings: &LawSettings,
) -> Result<(PdGains, NominalModel), SimError> {
    let err = law_error(file);
    let gains = PdGains::new(&mbpd.design.kp, &mbpd.design.kd).map_err(|e| err(formats::error_chain(&e)))?;
    let reduced = ReducedModel::new(&plant::parameters(&mbpd.model)?)?;
    let coriolis = if mbpd.design.model_coriolis || settings.force_coriolis {
        CoriolisTerm::Included
    } else {
        CoriolisTerm::Omitted
    };
    let model =
        NominalModel::new(reduced, settings.h_cm, coriolis).map_err(|e| err(formats::error_chain(&e)))?;
    Ok((gains, model))
}

/// The law a controller file describes.
pub fn build(file: &ControllerFile, settings: &LawSettings) -> Result<Box<dyn ControlLaw>, SimError> {
    let err = law_error(file);
    match &file.controller {
        ControllerKind::MbPd(m) => {
            let (gains, model) = mbpd_parts(file, m, settings)?;
            Ok(Box::new(MbPdLaw::new(gains, model)))
        }
        ControllerKind::MbPdHinf(m) => {
            let (gains, model) = mbpd_parts(file, &m.mbpd, settings)?;
            let k = m
                .hinf
                .controller
                .to_state_space()
                .map_err(|e| err(formats::error_chain(&e)))?;
            let method = match settings.discretisation {
                HinfDiscretisation::Tustin => Discretisation::Tustin,
                HinfDiscretisation::Zoh => Discretisation::Zoh,
            };
            let law = MbPdHinfLaw::new(gains, model, &k, settings.period, method)
                .map_err(|e| err(formats::error_chain(&e)))?;
            Ok(Box::new(law))
        }
        ControllerKind::LpvHinf(l) => {
            let reduced = ReducedModel::new(&plant::parameters(&l.model)?)?;
            let psm = &l.psm;
            let map = SchedulingMap::new(
                &psm.means,
                &psm.scales,
                &psm.constant_components,
                &psm.directions,
                &psm.lower,
                &psm.upper,
            )
            .map_err(|e| err(formats::error_chain(&e)))?;
            let vertices = l
                .polytopic
                .vertices
                .iter()
                .map(|v| v.controller.to_state_space())
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| err(formats::error_chain(&e)))?;
            let law = LpvHinfLaw::new(reduced, settings.h_cm, map, &vertices, settings.period)
                .map_err(|e| err(formats::error_chain(&e)))?;
            Ok(Box::new(law))
        }
        ControllerKind::Hinf(_)
        | ControllerKind::MixedSensitivity(_)
        | ControllerKind::Polytopic(_)
        | ControllerKind::SpatialMbPd(_)
        | ControllerKind::SpatialMbPdHinf(_) => Err(SimError::UnsupportedController {
            name: file.name.clone(),
            kind: file.controller.kind_name(),
        }),
    }
}
