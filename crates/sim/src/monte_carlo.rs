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
    /// The statistics of the draws' metrics, reduced in the order given (draw order: a
    /// campaign merged from shards gives the same numbers bit for bit).
    pub fn of(draws: &[DrawMetrics]) -> Self {
        let s = |f: fn(&DrawMetrics) -> f64| Spread::of(&draws.iter().map(f).collect::<Vec<_>>());
        Self {
            draws: draws.len(),
            rms_error_rad: s(|m| m.rms_error_rad),
            max_error_rad: s(|m| m.max_error_rad),
            rms_torque_nm: s(|m| m.rms_torque_nm),
            peak_torque_nm: s(|m| m.peak_torque_nm),
            roughness_nm: s(|m| m.roughness_nm),
        }
    }
}

/// What one draw measured for one controller: the metrics the statistics are taken of, and
/// no wall-clock figure (step times are not reproducible, draws must be).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DrawMetrics {
    /// RMS joint error (rad).
    pub rms_error_rad: f64,
    /// Maximum joint error (rad).
    pub max_error_rad: f64,
    /// RMS torque (N m).
    pub rms_torque_nm: f64,
    /// Peak torque (N m).
    pub peak_torque_nm: f64,
    /// Torque roughness (N m per sample).
    pub roughness_nm: f64,
}

impl DrawMetrics {
    /// The reproducible part of a run's metrics.
    pub fn of(m: &Metrics) -> Self {
        Self {
            rms_error_rad: m.rms_error_rad,
            max_error_rad: m.max_error_rad,
            rms_torque_nm: m.rms_torque_nm,
            peak_torque_nm: m.peak_torque_nm,
            roughness_nm: m.roughness_nm,
        }
    }
}
