//! Measurement noise of a spatial robot: independent zero-mean Gaussian samples on every q
//! and q̇, and a rotation of the measured base attitude by a Gaussian rotation vector (base
//! axes), from a seeded ChaCha8 generator (Box–Muller).

use ffsms::nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::scenario::SpatialNoiseSettings;

/// A seeded noise source for N joints.
#[derive(Debug, Clone)]
pub struct SpatialNoise {
    settings: SpatialNoiseSettings,
    rng: ChaCha8Rng,
}

impl SpatialNoise {
    /// A generator seeded with `settings.seed + draw`.
    pub fn new(settings: &SpatialNoiseSettings, draw: u64) -> Self {
        Self {
            settings: *settings,
            rng: ChaCha8Rng::seed_from_u64(settings.seed.wrapping_add(draw)),
        }
    }

    /// One standard normal sample (Box–Muller, the cosine branch).
    fn standard_normal(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Adds one sample of noise to the measured q and q̇ in place and returns the measured
    /// attitude, `attitude · exp(ν)` with ν the rotation-vector noise in base axes.
    pub fn perturb(
        &mut self,
        q: &mut [f64],
        qd: &mut [f64],
        attitude: &UnitQuaternion<f64>,
    ) -> UnitQuaternion<f64> {
        let s = self.settings;
        for v in q.iter_mut() {
            *v += s.q_std_rad * self.standard_normal();
        }
        for v in qd.iter_mut() {
            *v += s.qd_std_rad_s * self.standard_normal();
        }
        let nu = Vector3::new(
            self.standard_normal(),
            self.standard_normal(),
            self.standard_normal(),
        ) * s.attitude_std_rad;
        attitude * UnitQuaternion::from_scaled_axis(nu)
    }
}
