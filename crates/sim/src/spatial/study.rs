//! The spatial study over the scenario's designs: read every controller file (up to date
//! with its design), run each controller on the scenario, optionally over Monte Carlo draws.

use std::path::Path;

use formats::cache::current_controller;
use formats::{Design, Toolchain};
use rayon::prelude::*;

use super::record::SpatialRecord;
use super::run::{SpatialRunOptions, SpatialSetup};
use crate::SimError;
use crate::complexity::Complexity;
use crate::metrics::Metrics;
use crate::monte_carlo::MonteCarloStats;
use crate::study::{ControllerSummary, StudyController};

/// The controllers of the spatial scenario's designs, read from `controllers_dir`; each must
/// be up to date with its design for `toolchain`, else [`SimError::StaleController`].
pub fn controllers(
    setup: &SpatialSetup,
    controllers_dir: &Path,
    toolchain: &Toolchain,
) -> Result<Vec<StudyController>, SimError> {
    setup
        .scenario
        .file
        .designs
        .iter()
        .map(|reference| {
            let design_path = setup.scenario.resolve(reference);
            let design = Design::load(&design_path)?;
            let (controller_path, found) = current_controller(&design, controllers_dir, toolchain)?;
            let file = found.map_err(|stale| SimError::StaleController {
                design: design_path.clone(),
                controller: controller_path.clone(),
                reason: stale.to_string(),
            })?;
            let name = design_path
                .file_stem()
                .map_or_else(|| design.file.name.clone(), |s| s.to_string_lossy().into_owned());
            Ok(StudyController {
                name,
                complexity: Complexity::of(&design, &file),
                design_path,
                design,
                controller_path,
                synthesised: false,
                file,
            })
        })
        .collect()
}

/// The outcome for one controller.
#[derive(Debug, Clone)]
pub struct SpatialOutcome {
    /// The controller.
    pub controller: StudyController,
    /// The scenario run (draw 0).
    pub record: SpatialRecord,
    /// Its metrics.
    pub metrics: Metrics,
    /// Monte Carlo statistics, when asked for.
    pub monte_carlo: Option<MonteCarloStats>,
}

impl SpatialOutcome {
    /// The summary of this outcome: the `controllers` entries of `evaluate --json`, with the
    /// planar study's keys.
    pub fn summary(&self) -> ControllerSummary {
        let m = &self.metrics;
        ControllerSummary {
            name: self.controller.name.clone(),
            kind: self.record.kind,
            rms_error_rad: m.rms_error_rad,
            max_error_rad: m.max_error_rad,
            rms_torque_nm: m.rms_torque_nm,
            peak_torque_nm: m.peak_torque_nm,
            step_time_us: m.step_time_median_us,
            step_time_p99_us: m.step_time_p99_us,
            roughness_nm: m.roughness_nm,
            metrics: m.clone(),
            synthesis_time_s: self.controller.file.synthesis_time_s,
            synthesised: self.controller.synthesised,
            complexity: self.controller.complexity,
            monte_carlo: self.monte_carlo,
        }
    }
}

/// The spatial study's result.
#[derive(Debug, Clone)]
pub struct SpatialStudy {
    /// The scenario, robot and appendages.
    pub setup: SpatialSetup,
    /// One outcome per design, in the scenario's order.
    pub outcomes: Vec<SpatialOutcome>,
}

impl SpatialStudy {
    /// Whether MB-PD/H∞ tracks better than MB-PD at similar RMS torque (within
    /// [`crate::report::SIMILAR_TORQUE`]), as the planar study judges it, with the error and
    /// torque ratios; `None` without both controllers.
    pub fn hinf_tracks_better(&self) -> Option<(bool, f64, f64)> {
        let (error, torque) = self.hinf_over_mbpd()?;
        let better = error < 1.0 && (torque - 1.0).abs() <= crate::report::SIMILAR_TORQUE;
        Some((better, error, torque))
    }

    /// The ranking of the study's controllers on the scenario's requirements and criterion
    /// weights ([`crate::report::ranking::rank`]).
    pub fn ranking(&self) -> Vec<crate::report::ranking::Ranked> {
        let candidates: Vec<_> = self
            .outcomes
            .iter()
            .map(|o| crate::report::ranking::Candidate {
                name: &o.controller.name,
                complexity: o.controller.complexity,
                metrics: &o.metrics,
            })
            .collect();
        let f = &self.setup.scenario.file;
        crate::report::ranking::rank(&candidates, &f.requirements, &f.criterion_weights)
    }

    /// MB-PD/H∞'s RMS error and RMS torque as multiples of MB-PD's, when the study has both
    /// kinds: `(error ratio, torque ratio)`.
    pub fn hinf_over_mbpd(&self) -> Option<(f64, f64)> {
        let find = |kind: &str| self.outcomes.iter().find(|o| o.record.kind == kind);
        let (pd, hinf) = (find("spatial_mbpd")?, find("spatial_mbpd_hinf")?);
        Some((
            hinf.metrics.rms_error_rad / pd.metrics.rms_error_rad,
            hinf.metrics.rms_torque_nm / pd.metrics.rms_torque_nm,
        ))
    }
}

/// Runs the study: every controller on the scenario (draw 0, one after the other so that step
/// times are not disturbed), then, if `draws > 0`, every controller on draws 0 … draws−1 in
/// parallel, calling `progress` after each finished run.
pub fn run(
    setup: SpatialSetup,
    controllers: Vec<StudyController>,
    draws: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<SpatialStudy, SimError> {
    let mut outcomes = Vec::with_capacity(controllers.len());
    for c in controllers {
        let record = setup.run(&c.name, &c.file, &SpatialRunOptions::default())?;
        let metrics = record.metrics();
        outcomes.push(SpatialOutcome {
            controller: c,
            record,
            metrics,
            monte_carlo: None,
        });
    }
    if draws > 0 {
        let jobs: Vec<(usize, u64)> = (0..outcomes.len())
            .flat_map(|c| (0..draws as u64).map(move |d| (c, d)))
            .collect();
        let results: Vec<(usize, Metrics)> = jobs
            .par_iter()
            .map(|&(c, draw)| {
                let ctl = &outcomes[c].controller;
                let options = SpatialRunOptions {
                    draw,
                    ..SpatialRunOptions::default()
                };
                let m = setup.run(&ctl.name, &ctl.file, &options)?.metrics();
                progress();
                Ok((c, m))
            })
            .collect::<Result<_, SimError>>()?;
        for (c, outcome) in outcomes.iter_mut().enumerate() {
            let metrics: Vec<Metrics> = results
                .iter()
                .filter(|(i, _)| *i == c)
                .map(|(_, m)| m.clone())
                .collect();
            outcome.monte_carlo = Some(MonteCarloStats::of(&metrics));
        }
    }
    Ok(SpatialStudy { setup, outcomes })
}
