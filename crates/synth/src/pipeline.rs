//! From a parsed design to a certified controller file.

use std::time::Instant;

use crate::controller_file::{
    ControllerFile, ControllerKind, FORMAT, HinfController, PartitionedPlant, Realization,
};
use crate::design::{Design, PlantSpec};
use crate::error::SynthError;
use crate::hinf::synthesize;

/// Synthesises the controller a design asks for. Nothing is written here; the result is
/// certified (see [`crate::hinf`]).
pub fn synthesize_design(design: &Design) -> Result<ControllerFile, SynthError> {
    let start = Instant::now();
    let controller = match &design.file.plant {
        PlantSpec::StateSpace(g) => {
            let (plant, nmeas, ncon) = design.generalized_plant(g)?;
            let d =
                synthesize(&plant, nmeas, ncon, &design.file.hinf).map_err(|source| SynthError::Hinf {
                    path: design.path.clone(),
                    source,
                })?;
            ControllerKind::Hinf(HinfController {
                gamma: d.gamma,
                gamma_opt: d.gamma_opt,
                iterations: d.steps.len(),
                controller: Realization::of(&d.controller),
                plant: PartitionedPlant::of(&plant, nmeas, ncon),
                certificate: d.certificate,
            })
        }
    };
    Ok(ControllerFile {
        format: FORMAT.into(),
        name: design.file.name.clone(),
        design_hash: design.hash(),
        toolchain_version: env!("CARGO_PKG_VERSION").into(),
        synthesis_time_s: start.elapsed().as_secs_f64(),
        controller,
    })
}
