//! From a parsed design to a certified controller file.

use std::time::Instant;

use formats::controller_file::{
    ControllerFile, ControllerKind, FORMAT, GammaTrace, HinfController, LpvHinfController, MbPdController,
    MbPdHinfController, MixedSensitivityController, PartitionedPlant, PolytopicController, Realization,
    SpatialMbPdController, SpatialMbPdHinfController, Toolchain, VertexEntry,
};
use formats::{Design, FormatError, MixedSensitivitySpec, PlantDescription, PlantSpec};
use lti::Partitioned;

use crate::error::SynthError;
use crate::hinf::Verdict;
use crate::lpv::{PolytopicPlant, synthesize_polytopic_reporting};

/// Synthesises the controller a design asks for, recording `toolchain` as the build that
/// wrote it. Nothing is written here; an H∞ part is certified (see [`crate::hinf`]).
pub fn synthesize_design(design: &Design, toolchain: &Toolchain) -> Result<ControllerFile, SynthError> {
    synthesize_design_reporting(design, toolchain, &|_| {})
}

/// [`synthesize_design`], telling `progress` which step a long (LMI) synthesis is in.
pub fn synthesize_design_reporting(
    design: &Design,
    toolchain: &Toolchain,
    progress: crate::lpv::Progress<'_>,
) -> Result<ControllerFile, SynthError> {
    let start = Instant::now();
    let path = || design.path.clone();
    let controller = match &design.file.plant {
        PlantSpec::StateSpace(g) => ControllerKind::Hinf(hinf_part(design, &design.generalized_plant(g)?)?),
        PlantSpec::MbPd(spec) => {
            let model = load_physical(design, &spec.physical, "MB-PD")?;
            let gains = crate::mbpd::design(spec, &model)
                .map_err(|source| SynthError::MbPd { path: path(), source })?;
            ControllerKind::MbPd(MbPdController { design: gains, model })
        }
        PlantSpec::MbPdHinf(spec) => {
            let model = load_physical(design, &spec.mbpd.physical, "MB-PD/H∞")?;
            let built = crate::mbpd_hinf::design(spec, &model)
                .map_err(|source| SynthError::MbPdHinf { path: path(), source })?;
            let hinf = hinf_part(design, &built.generalized)?;
            ControllerKind::MbPdHinf(Box::new(MbPdHinfController {
                mbpd: MbPdController {
                    design: built.mbpd,
                    model,
                },
                hinf,
                weights: spec.weights.clone(),
            }))
        }
        PlantSpec::MixedSensitivity(spec) => {
            ControllerKind::MixedSensitivity(Box::new(mixed_part(design, spec)?))
        }
        PlantSpec::Polytope(spec) => {
            let vertices = design.polytope_vertices(spec)?;
            ControllerKind::Polytopic(Box::new(polytopic_part(design, &vertices, progress)?))
        }
        PlantSpec::LpvHinf(spec) => {
            let model = load_physical(design, &spec.physical, "LPV/H∞")?;
            let built = crate::lpv_hinf::design(spec, &model)
                .map_err(|source| SynthError::LpvHinf { path: path(), source })?;
            ControllerKind::LpvHinf(Box::new(LpvHinfController {
                model,
                psm: built.psm.record(),
                vertex_theta: built.vertex_theta,
                polytopic: polytopic_part(design, &built.vertices, progress)?,
                weights: spec.weights.clone(),
            }))
        }
        PlantSpec::SpatialMbPd(spec) => {
            ControllerKind::SpatialMbPd(Box::new(spatial_part(design, spec, "spatial MB-PD")?))
        }
        PlantSpec::SpatialMbPdHinf(spec) => {
            let kind = "spatial MB-PD/H∞";
            let mbpd = spatial_part(design, &spec.mbpd, kind)?;
            let (_, plant) =
                crate::spatial_mbpd::generalized(&mbpd.design, &spec.weights).map_err(|source| {
                    SynthError::SpatialMbPd {
                        path: path(),
                        kind,
                        source: Box::new(source),
                    }
                })?;
            ControllerKind::SpatialMbPdHinf(Box::new(SpatialMbPdHinfController {
                mbpd,
                hinf: hinf_part(design, &plant)?,
                weights: spec.weights.clone(),
            }))
        }
    };
    Ok(ControllerFile {
        format: FORMAT.into(),
        name: design.file.name.clone(),
        design_hash: design.hash()?,
        toolchain: toolchain.clone(),
        synthesis_time_s: start.elapsed().as_secs_f64(),
        controller,
    })
}

/// The robot, its appendages and the MB-PD gains of a spatial design.
fn spatial_part(
    design: &Design,
    spec: &formats::SpatialMbPdSpec,
    kind: &'static str,
) -> Result<SpatialMbPdController, SynthError> {
    let error = |source| SynthError::SpatialMbPd {
        path: design.path.clone(),
        kind,
        source: Box::new(source),
    };
    let plant = crate::spatial_mbpd::SpatialPlant::load(&design.path, spec).map_err(error)?;
    let gains = crate::spatial_mbpd::design(spec, &plant).map_err(error)?;
    Ok(SpatialMbPdController {
        design: gains,
        robot: plant.robot,
        appendages: plant.appendages,
    })
}

fn load_physical(
    design: &Design,
    reference: &std::path::Path,
    kind: &'static str,
) -> Result<PlantDescription, SynthError> {
    PlantDescription::load_for_design(&design.path, reference).map_err(|source| SynthError::Physical {
        path: design.path.clone(),
        kind,
        source,
    })
}

fn polytopic_part(
    design: &Design,
    vertices: &[Partitioned],
    progress: crate::lpv::Progress<'_>,
) -> Result<PolytopicController, SynthError> {
    let plant = PolytopicPlant::of(vertices);
    let d = synthesize_polytopic_reporting(&plant, &design.file.lpv, progress).map_err(|source| {
        SynthError::Lpv {
            path: design.path.clone(),
            source,
        }
    })?;
    Ok(PolytopicController {
        gamma: d.gamma,
        gamma_opt: d.certificate.gamma_lmi,
        vertices: vertices
            .iter()
            .zip(&d.controllers)
            .map(|(p, k)| VertexEntry {
                controller: Realization::of(k),
                plant: PartitionedPlant::of(p),
            })
            .collect(),
        certificate: d.certificate,
    })
}

fn mixed_part(
    design: &Design,
    spec: &MixedSensitivitySpec,
) -> Result<MixedSensitivityController, SynthError> {
    let checked = spec.check(design)?;
    let plant = checked.generalized_plant().map_err(|e| FormatError::Invalid {
        path: design.path.clone(),
        position: None,
        field: "plant".into(),
        message: format!("the mixed-sensitivity plant cannot be built: {e}"),
    })?;
    let axis_poles = checked.imaginary_axis_poles();
    let mut hinf = hinf_part(design, &plant).map_err(|e| match e {
        SynthError::Hinf { path, source } if !axis_poles.is_empty() => SynthError::MixedSensitivity {
            path,
            hint: imaginary_axis_hint(&axis_poles),
            source,
        },
        other => other,
    })?;
    if !axis_poles.is_empty() && hinf.certificate.method == formats::HinfMethod::Regularized {
        hinf.certificate.method_reason.push_str(&format!(
            "; G has poles on the imaginary axis ({}), which make A3 or A4 fail (r does not excite them, \
             or no weighted output sees them): the regularisation gives them a path, so γ_opt is approached, \
             not attained; the textbook alternative is to move each to −ε",
            pole_list(&axis_poles)
        ));
    }
    Ok(MixedSensitivityController {
        g: Realization::of(&checked.g),
        ws: spec.ws.clone(),
        wu: spec.wu.clone(),
        wt: spec.wt.clone(),
        hinf,
    })
}

/// What to do when `G` has poles on the imaginary axis and the synthesis fails.
fn imaginary_axis_hint(poles: &[faer::c64]) -> String {
    format!(
        "G has poles on the imaginary axis ({}); the reference r does not excite them, or no \
         weighted output sees them, so the assumptions on P21 (A4) or P12 (A3) fail there: move each to \
         −ε (e.g. s + 1e-4 in place of s), as the textbook mixed-sensitivity examples do",
        pole_list(poles)
    )
}

fn pole_list(poles: &[faer::c64]) -> String {
    poles
        .iter()
        .map(|p| format!("{:.3e}{:+.3e}i", p.re, p.im))
        .collect::<Vec<_>>()
        .join(", ")
}

fn hinf_part(design: &Design, plant: &Partitioned) -> Result<HinfController, SynthError> {
    let d = crate::hinfsyn(plant, &design.file.hinf).map_err(|source| SynthError::Hinf {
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
        plant: PartitionedPlant::of(plant),
        certificate: d.certificate,
    })
}
