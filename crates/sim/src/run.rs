//! One run set up from a scenario and a controller file, as `xtask simulate` and each
//! controller of `xtask evaluate` do it.

use std::path::PathBuf;

use ffsms::{FullModel, Parameters};
use formats::ControllerFile;
use formats::PlantDescription;

use crate::SimError;
use crate::closed_loop::{self, LoopSettings};
use crate::law::{self, LawSettings};
use crate::noise::NoiseSettings;
use crate::plant::{self, PlantVariation};
use crate::record::Record;
use crate::scenario::{AngularMomentum, Scenario};
use crate::trajectory::Trajectory;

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
    /// RK4 step (s), instead of the scenario's `integrator.max_step_s`.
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

    fn check_option(&self, field: &str, value: f64, ok: bool) -> Result<(), SimError> {
        if ok {
            Ok(())
        } else {
            Err(SimError::Invalid {
                path: PathBuf::from("command line"),
                field: field.into(),
                value,
                reason: if field == "--h-cm" {
                    "must be finite"
                } else {
                    "must be positive and finite"
                },
            })
        }
    }

    /// The loop settings, the true plant and the law's settings of one run of `file`.
    pub fn prepare(
        &self,
        file: &ControllerFile,
        options: &RunOptions,
    ) -> Result<(LoopSettings, FullModel, LawSettings), SimError> {
        let s = &self.scenario.file;
        let duration = options.duration_s.unwrap_or(s.duration_s);
        self.check_option("--duration", duration, duration.is_finite() && duration > 0.0)?;
        let max_step = options.max_step_s.unwrap_or(s.integrator.max_step_s);
        self.check_option("max_step_s", max_step, max_step.is_finite() && max_step > 0.0)?;
        let rate = options.control_rate_hz.unwrap_or(s.control_rate_hz);
        self.check_option("--control-rate", rate, rate.is_finite() && rate > 0.0)?;
        if let Some(h) = options.h_cm {
            self.check_option("--h-cm", h, h.is_finite())?;
        }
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
}
