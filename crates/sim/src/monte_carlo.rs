//! Monte Carlo statistics over uncertainty and noise draws: mean, 5th and 95th percentiles of
//! each metric.

use serde::{Deserialize, Serialize};

use crate::metrics::{Metrics, quantile};

/// The most draws per controller a study may ask for: each draw is a full run (about half a
/// second for the scenario's), so this bounds both the job list and the computing time.
pub const MAX_DRAWS: usize = 10_000;

/// Mean and the 5th and 95th percentiles of one metric over the draws.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl Spread {
    /// The statistics of `values` (NaN for none).
    pub fn of(values: &[f64]) -> Self {
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        Self {
            mean,
            p5: quantile(values, 0.05),
            p95: quantile(values, 0.95),
        }
    }
}

/// The statistics of one controller over the draws.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloStats {
    /// Number of draws.
    pub draws: usize,
    /// RMS joint error (rad).
    pub rms_error_rad: Spread,
    /// Maximum joint error (rad).
    pub max_error_rad: Spread,
    /// RMS torque (N m).
    pub rms_torque_nm: Spread,
    /// Peak torque (N m).
    pub peak_torque_nm: Spread,
    /// Torque roughness (N m per sample).
    pub roughness_nm: Spread,
}

impl MonteCarloStats {
    /// The statistics of the metrics of the draws.
    pub fn of(metrics: &[Metrics]) -> Self {
        let s = |f: fn(&Metrics) -> f64| Spread::of(&metrics.iter().map(f).collect::<Vec<_>>());
        Self {
            draws: metrics.len(),
            rms_error_rad: s(|m| m.rms_error_rad),
            max_error_rad: s(|m| m.max_error_rad),
            rms_torque_nm: s(|m| m.rms_torque_nm),
            peak_torque_nm: s(|m| m.peak_torque_nm),
            roughness_nm: s(|m| m.roughness_nm),
        }
    }
}
