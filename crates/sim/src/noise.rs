//! Joint measurement noise: independent zero-mean Gaussian samples on q and q̇ at every
//! control sample, from a seeded ChaCha8 generator (Box–Muller).

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Standard deviations and seed of the joint measurement noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSettings {
    /// Standard deviation of the joint angle noise (rad).
    pub q_std_rad: f64,
    /// Standard deviation of the joint rate noise (rad/s).
    pub qd_std_rad_s: f64,
    /// Seed of the generator.
    pub seed: u64,
}

/// A seeded noise source.
#[derive(Debug, Clone)]
pub struct MeasurementNoise {
    settings: NoiseSettings,
    rng: ChaCha8Rng,
}

impl MeasurementNoise {
    /// A generator seeded with `settings.seed`.
    pub fn new(settings: NoiseSettings) -> Self {
        Self {
            settings,
            rng: ChaCha8Rng::seed_from_u64(settings.seed),
        }
    }

    /// One standard normal sample (Box–Muller, the cosine branch).
    fn standard_normal(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// The noise to add to (q, q̇) at one sample.
    pub fn sample(&mut self) -> (Vector2<f64>, Vector2<f64>) {
        let (sq, sqd) = (self.settings.q_std_rad, self.settings.qd_std_rad_s);
        let q = Vector2::new(self.standard_normal(), self.standard_normal()) * sq;
        let qd = Vector2::new(self.standard_normal(), self.standard_normal()) * sqd;
        (q, qd)
    }
}
