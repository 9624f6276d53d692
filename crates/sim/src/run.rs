//! One run set up from a scenario and a controller file, as `xtask simulate` and each
//! controller of `xtask evaluate` do it.

use std::path::PathBuf;

use ffsms::{FullModel, Parameters};
use formats::ControllerFile;
use formats::PlantDescription;

use crate::SimError;
use crate::closed_loop::{self, LoopSettings};
use crate::law::{self, LawSettings};
use crate::metrics::Metrics;
use crate::noise::NoiseSettings;
use crate::plant::{self, PlantVariation};
use crate::record::Record;
use crate::scenario::{AngularMomentum, Scenario};
use crate::trajectory::Trajectory;

/// The most control samples a run may have: its record keeps each one's error, torque and
/// step time (40 bytes), so this bounds the record at 400 MB (2.8 hours at 1 kHz).
pub const MAX_SAMPLES: usize = 10_000_000;

/// The most integration steps a run may take, a bound on its computing time: one step of the
/// planar full model takes about 1 µs on one core (a spatial robot's RK4 step several times
/// more), so this is a few minutes for a planar run (the scenario's run takes 60 000 steps).
pub const MAX_INTEGRATION_STEPS: usize = 100_000_000;

/// Changes to the scenario for one run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunOptions {
    /// T of the trajectory and the run (s), instead of the scenario's.
    pub duration_s: Option<f64>,
    /// h_cm (N m s) of the plant and the law, instead of the scenario's.
    pub h_cm: Option<f64>,
    /// The true plant equals the controller's model: no uncertainty, no noise, no panel, no
    /// slosh, and the law evaluates ĉ_h.
    pub ideal: bool,
    /// Uncertainty and noise draw: the seeds are the scenario's plus `draw` (draw 0 is the
    /// scenario as written; Monte Carlo draw i is draw i).
    pub draw: u64,
    /// Integration step (s), instead of the scenario's `integrator.max_step_s`.
    pub max_step_s: Option<f64>,
    /// Control rate (Hz), instead of the scenario's `control_rate_hz`.
    pub control_rate_hz: Option<f64>,
}

/// A scenario ready to run controllers on: the true plant's nominal parameters and h_cm.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The scenario.
    pub scenario: Scenario,
    /// The scenario's plant description (before perturbation).
    pub description: PlantDescription,
    /// Its ffsms parameters.
    pub nominal: Parameters,
}

impl Setup {
    /// Loads the scenario's plant description.
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        let path = scenario.resolve(&scenario.file.plant);
        let description = PlantDescription::load(&path)?;
        let nominal = plant::parameters(&description)?;
        Ok(Self {
            scenario,
            description,
            nominal,
        })
    }

    /// Where a setting came from: the command line when `overridden`, else the scenario file.
    fn origin(&self, overridden: bool) -> PathBuf {
        if overridden {
            PathBuf::from("command line")
        } else {
            self.scenario.path.clone()
        }
    }

    /// A positive, finite setting, or the error naming it and where it came from.
    fn positive(&self, value: Option<f64>, default: f64, option: &str, field: &str) -> Result<f64, SimError> {
        let v = value.unwrap_or(default);
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(SimError::Invalid {
                path: self.origin(value.is_some()),
                field: if value.is_some() { option } else { field }.into(),
                value: v,
                reason: "must be positive and finite",
            })
        }
    }

    /// Checks that a run of `duration` s at `rate` Hz with integration steps of at most `max_step` s
    /// has at least one control period and fits [`MAX_SAMPLES`] and [`MAX_INTEGRATION_STEPS`].
    fn check_size(
        &self,
        options: &RunOptions,
        duration: f64,
        rate: f64,
        max_step: f64,
    ) -> Result<(), SimError> {
        let from_command_line = options.duration_s.is_some() || options.control_rate_hz.is_some();
        let origin = || self.origin(from_command_line).display().to_string();
        let samples = duration * rate;
        if samples < 1.0 {
            return Err(SimError::Invalid {
                path: self.origin(from_command_line),
                field: "duration × control rate".into(),
                value: samples,
                reason: "must be at least 1: the run must last at least one control period",
            });
        }
        if samples > MAX_SAMPLES as f64 {
            return Err(SimError::TooManySamples {
                origin: origin(),
                duration_s: duration,
                rate_hz: rate,
                samples,
                limit: MAX_SAMPLES,
            });
        }
        let steps = samples.round() * (1.0 / rate / max_step).ceil().max(1.0);
        if steps > MAX_INTEGRATION_STEPS as f64 {
            return Err(SimError::TooManySteps {
                origin: origin(),
                duration_s: duration,
                rate_hz: rate,
                max_step_s: max_step,
                steps,
                limit: MAX_INTEGRATION_STEPS,
            });
        }
        Ok(())
    }

    /// The loop settings, the true plant and the law's settings of one run of `file`.
    pub fn prepare(
        &self,
        file: &ControllerFile,
        options: &RunOptions,
    ) -> Result<(LoopSettings, FullModel, LawSettings), SimError> {
        let s = &self.scenario.file;
        let duration = self.positive(options.duration_s, s.duration_s, "--duration", "duration_s")?;
        let max_step = self.positive(
            options.max_step_s,
            s.integrator.max_step_s,
            "max_step_s",
            "integrator.max_step_s",
        )?;
        let rate = self.positive(
            options.control_rate_hz,
            s.control_rate_hz,
            "--control-rate",
            "control_rate_hz",
        )?;
        if let Some(h) = options.h_cm
            && !h.is_finite()
        {
            return Err(SimError::Invalid {
                path: self.origin(true),
                field: "--h-cm".into(),
                value: h,
                reason: "must be finite",
            });
        }
        self.check_size(options, duration, rate, max_step)?;
        let period = 1.0 / rate;
        let base = self.scenario.trajectory();
        let trajectory = Trajectory::new(base.start(), base.end(), duration);
        let model_description = file
            .controller
            .model()
            .ok_or_else(|| SimError::UnsupportedController {
                name: file.name.clone(),
                kind: file.controller.kind_name(),
            })?;
        let (params, h_from_plant, noise) = if options.ideal {
            (
                plant::parameters(model_description)?.rigid(),
                model_description.h_cm,
                None,
            )
        } else {
            let variation = PlantVariation {
                spread: s.uncertainty.spread,
                seed: s.uncertainty.seed.wrapping_add(options.draw),
                panel: s.panel,
                slosh: s.slosh,
                mass_accounting: s.mass_accounting,
            };
            let noise = NoiseSettings {
                seed: s.noise.seed.wrapping_add(options.draw),
                ..s.noise
            };
            (
                plant::true_parameters(&self.nominal, &variation)?,
                self.description.h_cm,
                Some(noise),
            )
        };
        let h_cm = options.h_cm.unwrap_or(match s.h_cm {
            AngularMomentum::FromPlant => h_from_plant,
            AngularMomentum::Value(h) => h,
        });
        let settings = LoopSettings {
            trajectory,
            period,
            substeps: (period / max_step).ceil().max(1.0) as usize,
            reference_acceleration: s.reference_acceleration,
            noise,
            h_cm,
            record_every: (rate / s.record_rate_hz).round().max(1.0) as usize,
        };
        let law = LawSettings {
            period,
            h_cm,
            force_coriolis: options.ideal,
            discretisation: s.hinf_discretisation,
        };
        Ok((settings, FullModel::new(&params)?, law))
    }

    /// Runs `file`'s law once; `name` labels the record.
    pub fn run(&self, name: &str, file: &ControllerFile, options: &RunOptions) -> Result<Record, SimError> {
        let (settings, plant, law_settings) = self.prepare(file, options)?;
        let mut law = law::build(file, &law_settings)?;
        closed_loop::run(name, law.as_mut(), &plant, &settings)
    }

    /// The metrics of the run [`Setup::run`] makes, without timing the law's steps or keeping
    /// a record ([`closed_loop::run_metrics`]): what a Monte Carlo draw needs. The step-time
    /// figures are NaN; the others equal those of [`Metrics::of`] on [`Setup::run`]'s record.
    pub fn run_metrics(
        &self,
        name: &str,
        file: &ControllerFile,
        options: &RunOptions,
    ) -> Result<Metrics, SimError> {
        let (settings, plant, law_settings) = self.prepare(file, options)?;
        let mut law = law::build(file, &law_settings)?;
        closed_loop::run_metrics(name, law.as_mut(), &plant, &settings)
    }
}
