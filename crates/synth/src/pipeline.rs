//! From a parsed design to a certified controller file.

use std::time::Instant;

use lti::StateSpace;

use crate::controller_file::{
    ControllerFile, ControllerKind, FORMAT, GammaTrace, HinfController, LpvHinfController, MbPdController,
    MbPdHinfController, PartitionedPlant, PolytopicController, Realization, VertexEntry,
};
use crate::design::{Design, PlantSpec};
use crate::error::SynthError;
use crate::hinf::{Verdict, synthesize};
use crate::lpv::{PolytopicPlant, synthesize_polytopic_reporting};
use crate::physical::PlantDescription;

/// Synthesises the controller a design asks for. Nothing is written here; an H∞ part is
/// certified (see [`crate::hinf`]).
pub fn synthesize_design(design: &Design) -> Result<ControllerFile, SynthError> {
    synthesize_design_reporting(design, &|_| {})
}

/// [`synthesize_design`], telling `progress` which step a long (LMI) synthesis is in.
pub fn synthesize_design_reporting(
    design: &Design,
    progress: crate::lpv::Progress<'_>,
) -> Result<ControllerFile, SynthError> {
    // Sequential from the first step (the PSM's SVD too): faer's parallel kernels round
    // differently with the thread count, and the LMI solutions of the paper's LPV design
    // amplify rounding, so the same design file would give other controllers elsewhere.
    lti::linalg::use_sequential_linear_algebra();
    let start = Instant::now();
    let controller = match &design.file.plant {
        PlantSpec::StateSpace(g) => {
            let (plant, nmeas, ncon) = design.generalized_plant(g)?;
            ControllerKind::Hinf(hinf_part(design, &plant, nmeas, ncon)?)
        }
        PlantSpec::MbPd(spec) => {
            let model = load_physical(design, &spec.physical)?;
            let gains = spec.design(&model).map_err(|source| SynthError::MbPd {
                path: design.path.clone(),
                source,
            })?;
            ControllerKind::MbPd(MbPdController { design: gains, model })
        }
        PlantSpec::MbPdHinf(spec) => {
            let model = load_physical(design, &spec.mbpd.physical)?;
            let built = spec.design(&model).map_err(|source| SynthError::MbPdHinf {
                path: design.path.clone(),
                source,
            })?;
            let g = &built.generalized;
            let hinf = hinf_part(design, &g.plant, g.nmeas, g.ncon)?;
            ControllerKind::MbPdHinf(Box::new(MbPdHinfController {
                mbpd: MbPdController {
                    design: built.mbpd,
                    model,
                },
                hinf,
            }))
        }
        PlantSpec::Polytope(spec) => {
            let plant = design.polytopic_plant(spec)?;
            ControllerKind::Polytopic(Box::new(polytopic_part(design, &plant, progress)?))
        }
        PlantSpec::LpvHinf(spec) => {
            let model = load_physical(design, &spec.physical)?;
            let built = spec.design(&model).map_err(|source| SynthError::LpvHinf {
                path: design.path.clone(),
                source,
            })?;
            let plant = PolytopicPlant {
                vertices: built.vertices.iter().map(|v| v.plant.clone()).collect(),
                nmeas: built.vertices[0].nmeas,
                ncon: built.vertices[0].ncon,
            };
            ControllerKind::LpvHinf(Box::new(LpvHinfController {
                model,
                psm: built.psm,
                vertex_theta: built.vertex_theta,
                polytopic: polytopic_part(design, &plant, progress)?,
            }))
        }
    };
    Ok(ControllerFile {
        format: FORMAT.into(),
        name: design.file.name.clone(),
        design_hash: design.hash()?,
        toolchain_version: env!("CARGO_PKG_VERSION").into(),
        synthesis_time_s: start.elapsed().as_secs_f64(),
        controller,
    })
}

fn load_physical(design: &Design, reference: &std::path::Path) -> Result<PlantDescription, SynthError> {
    PlantDescription::load_for_design(&design.path, reference).map_err(|e| SynthError::MbPd {
        path: design.path.clone(),
        source: crate::mbpd::MbPdError::Physical(e),
    })
}

fn polytopic_part(
    design: &Design,
    plant: &PolytopicPlant,
    progress: crate::lpv::Progress<'_>,
) -> Result<PolytopicController, SynthError> {
    let d = synthesize_polytopic_reporting(plant, &design.file.lpv, progress).map_err(|source| {
        SynthError::Lpv {
            path: design.path.clone(),
            source,
        }
    })?;
    Ok(PolytopicController {
        gamma: d.gamma,
        gamma_opt: d.certificate.gamma_lmi,
        vertices: plant
            .vertices
            .iter()
            .zip(&d.controllers)
            .map(|(p, k)| VertexEntry {
                controller: Realization::of(k),
                plant: PartitionedPlant::of(p, plant.nmeas, plant.ncon),
            })
            .collect(),
        certificate: d.certificate,
    })
}

fn hinf_part(
    design: &Design,
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
) -> Result<HinfController, SynthError> {
    let d = synthesize(plant, nmeas, ncon, &design.file.hinf).map_err(|source| SynthError::Hinf {
        path: design.path.clone(),
        source,
    })?;
    Ok(HinfController {
        gamma: d.gamma,
        gamma_opt: d.gamma_opt,
        iterations: d.steps.len(),
        h2_norm: d.h2_norm,
        trace: d
            .steps
            .iter()
            .map(|s| GammaTrace {
                gamma: s.gamma,
                feasible: s.verdict == Verdict::Feasible,
                undecided: s.verdict == Verdict::Undecided,
                bracket: s.bracket,
                block: s.block,
                coupling: s.coupling,
                note: s
                    .infeasible
                    .as_ref()
                    .map(ToString::to_string)
                    .or_else(|| s.rejected.clone()),
            })
            .collect(),
        controller: Realization::of(&d.controller),
        plant: PartitionedPlant::of(plant, nmeas, ncon),
        certificate: d.certificate,
    })
}
