//! The trade-off sweep (`cargo xtask sweep`): every variant of a sweep file
//! ([`formats::sweep`]) synthesised, certified and run on the scenario, the Pareto front of
//! RMS joint error against RMS torque, the report and its plot.
//!
//! The work is split so that it can be sharded: [`evaluate_variant`] is a function of the
//! plan (the sweep file and its scenario) and k alone, returning a [`VariantRun`] whose
//! [`VariantResult`] is plain serde data; [`report`] computes the front and the base design's
//! place from the results in k order; [`write`] puts the files of a set of runs and the report
//! into a directory.
//!
//! * [`result`] — the per-variant result.
//! * [`evaluate`] — one variant (or the base design): synthesis, certificate, runs.
//! * [`pareto`] — the Pareto front of a set of points.
//! * [`summary`] — the front, the base design's place, the table.
//! * [`plot`] — the Pareto plot.
//! * [`output`] — the output directory.

pub mod evaluate;
mod markdown;
pub mod output;
pub mod pareto;
pub mod plot;
pub mod result;
pub mod summary;

use std::path::Path;

use formats::sweep::Sweep;

pub use evaluate::{Synthesize, VariantRun, evaluate_base, evaluate_variant, evaluate_variants};
pub use output::{Destination, write};
pub use result::{CertificateCheck, Evaluation, Failure, Outcome, Stage, VariantResult};
pub use summary::{SweepReport, report};

use crate::SimError;
use crate::run::Setup;
use crate::scenario::Scenario;

/// A sweep ready to evaluate: the sweep file (checked, with its base design) and its scenario.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The sweep file.
    pub sweep: Sweep,
    /// The scenario every variant runs on.
    pub setup: Setup,
}

impl SweepPlan {
    /// Reads the sweep file, its base design and its scenario, and checks them (every path
    /// and value of the sweep, the number of Monte Carlo draws).
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let sweep = Sweep::load(path)?;
        if sweep.file.monte_carlo > crate::monte_carlo::MAX_DRAWS {
            return Err(SimError::Invalid {
                path: path.to_path_buf(),
                field: "monte_carlo".into(),
                value: sweep.file.monte_carlo as f64,
                reason: "is more than the limit of 10 000 draws per variant (each draw is a full run)",
            });
        }
        let scenario = Scenario::load(&sweep.scenario_path())?;
        let setup = Setup::new(scenario)?;
        Ok(Self { sweep, setup })
    }

    /// The swept parameters' paths, in the sweep file's order (the report's columns).
    pub fn parameter_paths(&self) -> Vec<String> {
        self.sweep
            .file
            .parameters
            .iter()
            .map(|p| p.path.clone())
            .collect()
    }
}
