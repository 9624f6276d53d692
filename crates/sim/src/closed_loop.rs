//! The sampled-data loop: the law runs at the control period on noisy joint measurements,
//! its torque is held (zero-order hold) while the true plant is integrated to the next sample
//! by fixed steps of Ralston's third-order Runge–Kutta method (three stages).

use std::time::Instant;

use ffsms::integrate::rk3;
use ffsms::nalgebra::Vector2;
use ffsms::{FullModel, FullState, InitialConditions, ModelError, coordinate};

use crate::SimError;
use crate::law::{ControlLaw, JointMeasurement, JointReference};
use crate::metrics::{Metrics, SampleAccumulator};
use crate::noise::{MeasurementNoise, NoiseSettings};
use crate::record::{Record, Row};
use crate::scenario::ReferenceAcceleration;
use crate::trajectory::{Desired, Trajectory};

/// Joints of the planar arm.
const JOINTS: usize = 2;

/// How one run is set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSettings {
    /// The desired trajectory; the run lasts its duration.
    pub trajectory: Trajectory,
    /// Control period (s).
    pub period: f64,
    /// Integration steps per control period (at least 1).
    pub substeps: usize,
    /// The reference acceleration given to the law.
    pub reference_acceleration: ReferenceAcceleration,
    /// Joint measurement noise; `None`: exact measurements.
    pub noise: Option<NoiseSettings>,
    /// Angular momentum about the system centre of mass (N m s).
    pub h_cm: f64,
    /// Record every this many control samples in [`Record::rows`] (at least 1); the last
    /// sample is always recorded.
    pub record_every: usize,
}

impl LoopSettings {
    /// Number of control periods in the run, T / period rounded to the nearest integer.
    pub fn periods(&self) -> usize {
        (self.trajectory.duration() / self.period).round().max(1.0) as usize
    }
}

/// The initial state of a run: on the trajectory's start q_in at rest, θ₀ = 0, the system
/// centre of mass at the origin, zero linear momentum, the base rate that `h_cm` implies,
/// panel and slosh at rest.
pub fn initial_state(plant: &FullModel, settings: &LoopSettings) -> Result<FullState, SimError> {
    let ic = InitialConditions::at_rest(0.0, settings.trajectory.start(), Vector2::zeros(), settings.h_cm);
    Ok(plant.consistent_state(&ic)?)
}

/// What the loop hands out at each control sample k.
struct Sample<'a> {
    k: usize,
    t: f64,
    x: &'a FullState,
    desired: &'a Desired,
    tau: Vector2<f64>,
    /// e = q_d − q (true q).
    error: Vector2<f64>,
    /// Wall time of the law's `step` (µs); NaN when not timed.
    step_time_us: f64,
}

/// Runs `law` (reset first) on `plant` from [`initial_state`], handing every control sample to
/// `observe`, and returns the final state; `timed`: measure each `step` call's wall time.
fn simulate(
    name: &str,
    law: &mut dyn ControlLaw,
    plant: &FullModel,
    settings: &LoopSettings,
    timed: bool,
    mut observe: impl FnMut(&Sample<'_>),
) -> Result<FullState, SimError> {
    law.reset();
    let n = settings.periods();
    let h = settings.period;
    let mut noise = settings.noise.map(MeasurementNoise::new);
    let mut x = initial_state(plant, settings)?;
    for k in 0..=n {
        let t = k as f64 * h;
        let q = Vector2::new(x[coordinate::Q1], x[coordinate::Q2]);
        let qd = Vector2::new(
            x[ffsms::full::COORDINATES + coordinate::Q1],
            x[ffsms::full::COORDINATES + coordinate::Q2],
        );
        let (nq, nqd) = noise
            .as_mut()
            .map_or((Vector2::zeros(), Vector2::zeros()), |g| g.sample());
        let measurement = JointMeasurement {
            q: q + nq,
            qd: qd + nqd,
        };
        let desired = settings.trajectory.desired(t);
        let qdd = match settings.reference_acceleration {
            ReferenceAcceleration::HoldMean => settings.trajectory.mean_acceleration(t, h),
            ReferenceAcceleration::Sampled => desired.qdd,
        };
        let reference = JointReference {
            q: desired.q,
            qd: desired.qd,
            qdd,
        };
        let start = timed.then(Instant::now);
        let tau = law.step(&measurement, &reference);
        let step_time_us = start.map_or(f64::NAN, |s| s.elapsed().as_secs_f64() * 1e6);
        if !(tau.iter().all(|v| v.is_finite()) && x.iter().all(|v| v.is_finite())) {
            return Err(SimError::Diverged { name: name.into(), t });
        }
        observe(&Sample {
            k,
            t,
            x: &x,
            desired: &desired,
            tau,
            error: desired.q - q,
            step_time_us,
        });
        if k < n {
            let mut f =
                |_t: f64, s: &FullState| -> Result<FullState, ModelError> { plant.state_derivative(s, &tau) };
            x = rk3(&mut f, t, &x, t + h, settings.substeps.max(1))?;
        }
    }
    Ok(x)
}

/// Runs `law` (reset first) on `plant` from [`initial_state`]; `name` labels errors and the
/// record.
pub fn run(
    name: &str,
    law: &mut dyn ControlLaw,
    plant: &FullModel,
    settings: &LoopSettings,
) -> Result<Record, SimError> {
    let n = settings.periods();
    let every = settings.record_every.max(1);
    let mut record = Record::with_capacity(name, law.kind(), n + 1, n / every + 2);
    let x = simulate(name, law, plant, settings, true, |s| {
        record.push_sample(s.error, s.tau, s.step_time_us);
        if s.k % every == 0 || s.k == n {
            record.push_row(Row::new(s.t, s.x, s.desired, &s.tau, plant.energy(s.x)));
        }
    })?;
    record.set_final_state(x);
    Ok(record)
}

/// The metrics of the run [`run`] makes, without its record: no step is timed (the step-time
/// figures are NaN) and no time series is kept, as a Monte Carlo draw needs. The metrics are
/// those of [`Metrics::of`] on [`run`]'s record, bit for bit.
pub fn run_metrics(
    name: &str,
    law: &mut dyn ControlLaw,
    plant: &FullModel,
    settings: &LoopSettings,
) -> Result<Metrics, SimError> {
    let mut samples = SampleAccumulator::new(JOINTS);
    simulate(name, law, plant, settings, false, |s| {
        samples.push(s.error.as_slice(), s.tau.as_slice());
    })?;
    Ok(samples.metrics(&[]))
}
