//! One spatial run: the scenario's robot as the true plant (perturbed, with its appendages),
//! the law at the control rate with zero-order-held torques, RK4 between samples, noise on q,
//! q̇ and the base attitude, and the record of what happened.

use std::time::Instant;

use ffsms::nalgebra::{UnitQuaternion, Vector3};
use ffsms::spatial::{BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialRk4};
use ffsms::trajectory::JointTrajectory;
use formats::ControllerFile;
use runtime::{SpatialMeasurement, SpatialReference};

use super::law::{SpatialLaw, SpatialLawSettings};
use super::noise::SpatialNoise;
use super::plant::{SpatialVariation, true_plant};
use super::record::{SpatialRecord, SpatialRow};
use super::scenario::SpatialScenario;
use crate::SimError;
use crate::run::{MAX_INTEGRATION_STEPS, MAX_SAMPLES};
use crate::scenario::ReferenceAcceleration;

/// Changes to the spatial scenario for one run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpatialRunOptions {
    /// q_in (rad), instead of the scenario's.
    pub q_in: Option<Vec<f64>>,
    /// q_fin (rad), instead of the scenario's.
    pub q_fin: Option<Vec<f64>>,
    /// T of the trajectory and the run (s), instead of the scenario's.
    pub duration_s: Option<f64>,
    /// h_cm (N m s, inertial axes) of the plant and the law, instead of the scenario's.
    pub h_cm: Option<[f64; 3]>,
    /// The true plant is the controller's model: nominal robot, no appendages, no noise, and
    /// the law evaluates ĉ_h.
    pub ideal: bool,
    /// Uncertainty and noise draw: the seeds are the scenario's plus `draw`.
    pub draw: u64,
}

/// A spatial scenario ready to run controllers on: its nominal robot and appendages.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialSetup {
    /// The scenario.
    pub scenario: SpatialScenario,
    /// The robot read from the scenario's URDF.
    pub robot: Robot,
    /// The scenario's appendages file.
    pub appendages: BaseAppendages,
}

impl SpatialSetup {
    /// Reads the scenario's robot and appendages and checks that q_in and q_fin have one
    /// value per joint.
    pub fn new(scenario: SpatialScenario) -> Result<Self, SimError> {
        let urdf = scenario.resolve(&scenario.file.robot);
        let robot = Robot::from_urdf_file(&urdf).map_err(|source| SimError::Robot { path: urdf, source })?;
        let appendages =
            formats::spatial::load_base_appendages(&scenario.resolve(&scenario.file.appendages))?;
        let setup = Self {
            scenario,
            robot,
            appendages,
        };
        let f = &setup.scenario.file;
        setup.check_joints(
            &setup.scenario.path.display().to_string(),
            "q_in_rad",
            &f.q_in_rad,
        )?;
        setup.check_joints(
            &setup.scenario.path.display().to_string(),
            "q_fin_rad",
            &f.q_fin_rad,
        )?;
        Ok(setup)
    }

    fn check_joints(&self, origin: &str, field: &str, values: &[f64]) -> Result<(), SimError> {
        let n = self.robot.dof();
        if values.len() == n {
            return Ok(());
        }
        Err(SimError::Setting {
            path: origin.into(),
            field: field.into(),
            message: format!(
                "{} values given, but the robot {:?} has N = {n} joints: give one angle (rad) per joint, \
                 in URDF order",
                values.len(),
                self.robot.name
            ),
        })
    }

    /// Runs controller `file` once (named `name` in the record).
    pub fn run(
        &self,
        name: &str,
        file: &ControllerFile,
        options: &SpatialRunOptions,
    ) -> Result<SpatialRecord, SimError> {
        let f = &self.scenario.file;
        let n = self.robot.dof();
        let q_in = options.q_in.clone().unwrap_or_else(|| f.q_in_rad.clone());
        let q_fin = options.q_fin.clone().unwrap_or_else(|| f.q_fin_rad.clone());
        self.check_joints("command line", "--q-in", &q_in)?;
        self.check_joints("command line", "--q-fin", &q_fin)?;
        let duration = options.duration_s.unwrap_or(f.duration_s);
        let h_cm = Vector3::from(options.h_cm.unwrap_or(f.h_cm));
        let origin = |overridden: bool| {
            if overridden {
                "command line".to_string()
            } else {
                self.scenario.path.display().to_string()
            }
        };
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SimError::Invalid {
                path: origin(options.duration_s.is_some()).into(),
                field: "duration".into(),
                value: duration,
                reason: "must be positive and finite (s)",
            });
        }
        if let Some(value) = h_cm.iter().find(|v| !v.is_finite()) {
            return Err(SimError::Invalid {
                path: origin(options.h_cm.is_some()).into(),
                field: "h_cm".into(),
                value: *value,
                reason: "every component must be finite (N m s)",
            });
        }
        let origin = origin(options.duration_s.is_some());
        let period = 1.0 / f.control_rate_hz;
        // At least one control period, as the planar run.
        let samples = (duration / period).round().max(1.0);
        let substeps = (period / f.integrator.max_step_s).ceil().max(1.0);
        if samples > MAX_SAMPLES as f64 {
            return Err(SimError::TooManySamples {
                origin,
                duration_s: duration,
                rate_hz: f.control_rate_hz,
                samples,
                limit: MAX_SAMPLES,
            });
        }
        if samples * substeps > MAX_INTEGRATION_STEPS as f64 {
            return Err(SimError::TooManySteps {
                origin,
                duration_s: duration,
                rate_hz: f.control_rate_hz,
                max_step_s: f.integrator.max_step_s,
                steps: samples * substeps,
                limit: MAX_INTEGRATION_STEPS,
            });
        }
        let (samples, substeps) = (samples as usize, substeps as usize);
        let trajectory = JointTrajectory::new(&q_in, &q_fin, duration)?;
        let settings = SpatialLawSettings {
            period,
            h_cm,
            force_coriolis: options.ideal,
            discretisation: f.hinf_discretisation,
        };
        let mut law = SpatialLaw::build(file, &settings)?;
        if law.dof() != n {
            return Err(SimError::Law {
                name: name.into(),
                message: format!(
                    "the controller is for {} joints, the scenario's robot {:?} has {n}",
                    law.dof(),
                    self.robot.name
                ),
            });
        }
        let (robot, appendages) = if options.ideal {
            // The controller's own model: its robot, no appendages.
            let robot = file
                .controller
                .spatial_mbpd()
                .map_or_else(|| self.robot.clone(), |m| m.robot.clone());
            (robot, BaseAppendages::default())
        } else {
            let variation = SpatialVariation {
                spread: f.uncertainty.spread,
                seed: f.uncertainty.seed.wrapping_add(options.draw),
                panel: f.panel,
                slosh: f.slosh,
            };
            true_plant(&self.robot, &self.appendages, &variation)
        };
        let mut plant = SpatialFullModel::new(&robot, &appendages).map_err(|e| SimError::Law {
            name: name.into(),
            message: formats::error_chain(&e),
        })?;
        let mut noise = (!options.ideal).then(|| SpatialNoise::new(&f.noise, options.draw));
        let ic =
            SpatialInitialConditions::at_rest(UnitQuaternion::identity(), q_in.clone(), vec![0.0; n], h_cm);
        let mut x: Vec<f64> = plant.consistent_state(&ic)?.iter().copied().collect();
        let mut rk = SpatialRk4::new(x.len());
        let record_every = ((f.control_rate_hz / f.record_rate_hz).round() as usize).max(1);
        let mut record =
            SpatialRecord::with_capacity(name, law.kind(), n, samples, samples / record_every + 2);
        let (mut q_d, mut qd_d, mut qdd_d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut q_next, mut qd_next, mut qdd_next) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut q_meas, mut qd_meas) = (vec![0.0; n], vec![0.0; n]);
        let mut torque = vec![0.0; n];
        let mut held = vec![0.0; n];
        for k in 0..=samples {
            let t = k as f64 * period;
            trajectory.desired_into(t, &mut q_d, &mut qd_d, &mut qdd_d);
            if f.reference_acceleration == ReferenceAcceleration::HoldMean {
                trajectory.desired_into(t + period, &mut q_next, &mut qd_next, &mut qdd_next);
                for j in 0..n {
                    qdd_d[j] = (qd_next[j] - qd_d[j]) / period;
                }
            }
            let q = plant.joint_angles(&x)?;
            let qd = plant.joint_rates(&x)?;
            q_meas.copy_from_slice(q);
            qd_meas.copy_from_slice(qd);
            let mut attitude = plant.attitude(&x)?;
            if let Some(noise) = noise.as_mut() {
                attitude = noise.perturb(&mut q_meas, &mut qd_meas, &attitude);
            }
            let measurement = SpatialMeasurement {
                q: &q_meas,
                qd: &qd_meas,
                attitude,
            };
            let reference = SpatialReference {
                q: &q_d,
                qd: &qd_d,
                qdd: &qdd_d,
            };
            let start = Instant::now();
            let tau = law.step(&measurement, &reference);
            let elapsed = start.elapsed().as_secs_f64() * 1e6;
            let tau = tau.map_err(|_| SimError::Diverged { name: name.into(), t })?;
            held.copy_from_slice(tau);
            let q = plant.joint_angles(&x)?;
            record.push_sample(q.iter().zip(&q_d).map(|(q, qd)| qd - q), &held, elapsed);
            if k % record_every == 0 || k == samples {
                record.push_row(self.row(&mut plant, &x, t, &q_d, &held)?);
            }
            // The sample at T is measured and recorded, not integrated beyond.
            if k == samples {
                break;
            }
            let h = period / substeps as f64;
            for s in 0..substeps {
                // A model error here (a mass matrix no longer positive definite, a non-finite
                // state) means the loop has diverged.
                plant
                    .rk4_step(
                        &mut rk,
                        &mut |_, _, out: &mut [f64]| out.copy_from_slice(&held),
                        &mut torque,
                        t + s as f64 * h,
                        &mut x,
                        h,
                    )
                    .map_err(|_| SimError::Diverged { name: name.into(), t })?;
            }
            if x.iter().any(|v| !v.is_finite()) {
                return Err(SimError::Diverged { name: name.into(), t });
            }
        }
        record.final_state = x;
        Ok(record)
    }

    /// The recorded row of state `x` at `t` with the torque held from `t`.
    fn row(
        &self,
        plant: &mut SpatialFullModel,
        x: &[f64],
        t: f64,
        q_d: &[f64],
        tau: &[f64],
    ) -> Result<SpatialRow, SimError> {
        let base = plant.base_position(x)?;
        let [eta, slosh] = plant.appendage_coordinates(x)?;
        Ok(SpatialRow::new(
            t,
            plant.joint_angles(x)?,
            q_d,
            tau,
            &plant.attitude(x)?,
            &base,
            eta,
            slosh,
        ))
    }
}
