//! The sampled-data loop: the law runs at the control period on noisy joint measurements,
//! its torque is held (zero-order hold) while the true plant is integrated to the next sample
//! by fixed-step RK4.

use std::time::Instant;

use ffsms::integrate::rk4;
use ffsms::nalgebra::Vector2;
use ffsms::{FullModel, FullState, InitialConditions, ModelError, coordinate};

use crate::SimError;
use crate::law::{ControlLaw, JointMeasurement, JointReference};
use crate::noise::{MeasurementNoise, NoiseSettings};
use crate::record::{Record, Row};
use crate::scenario::ReferenceAcceleration;
use crate::trajectory::Trajectory;

/// How one run is set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSettings {
    /// The desired trajectory; the run lasts its duration.
    pub trajectory: Trajectory,
    /// Control period (s).
    pub period: f64,
    /// RK4 steps per control period (at least 1).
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

/// Runs `law` (reset first) on `plant` from [`initial_state`]; `name` labels errors and the
/// record.
pub fn run(
    name: &str,
    law: &mut dyn ControlLaw,
    plant: &FullModel,
    settings: &LoopSettings,
) -> Result<Record, SimError> {
    law.reset();
    let n = settings.periods();
    let h = settings.period;
    let mut noise = settings.noise.map(MeasurementNoise::new);
    let mut record = Record::with_capacity(name, law.kind(), n + 1, n / settings.record_every.max(1) + 2);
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
        let start = Instant::now();
        let tau = law.step(&measurement, &reference);
        let elapsed = start.elapsed();
        if !(tau.iter().all(|v| v.is_finite()) && x.iter().all(|v| v.is_finite())) {
            return Err(SimError::Diverged { name: name.into(), t });
        }
        record.push_sample(desired.q - q, tau, elapsed.as_secs_f64() * 1e6);
        if k % settings.record_every.max(1) == 0 || k == n {
            record.push_row(Row::new(t, &x, &desired, &tau, plant.energy(&x)));
        }
        if k < n {
            let mut f =
                |_t: f64, s: &FullState| -> Result<FullState, ModelError> { plant.state_derivative(s, &tau) };
            x = rk4(&mut f, t, &x, t + h, settings.substeps.max(1))?;
        }
    }
    record.set_final_state(x);
    Ok(record)
}
