//! The spatial study over the scenario's designs: run each controller (read with
//! [`crate::study::load_controllers`], up to date with its design) on the scenario, optionally
//! over Monte Carlo draws.

use super::record::SpatialRecord;
use super::run::{SpatialRunOptions, SpatialSetup};
use crate::SimError;
use crate::metrics::Metrics;
use crate::monte_carlo::MonteCarloStats;
use crate::study::{ControllerSummary, StudyController, monte_carlo};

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
        let run = |c: usize, draw: u64| {
            let ctl: &StudyController = &outcomes[c].controller;
            let options = SpatialRunOptions {
                draw,
                ..SpatialRunOptions::default()
            };
            Ok(setup.run(&ctl.name, &ctl.file, &options)?.metrics())
        };
        let stats = monte_carlo(outcomes.len(), draws, &run, progress)?;
        for (outcome, stats) in outcomes.iter_mut().zip(stats) {
            outcome.monte_carlo = Some(stats);
        }
    }
    Ok(SpatialStudy { setup, outcomes })
}
