//! The reduction of the quasi-LPV model along the trajectory: its size, the PSM singular
//! values and the order m each retained energy fraction needs (measured live by
//! `cargo xtask evaluate`).

use serde::{Deserialize, Serialize};

/// The order m PSM needs for one retained energy fraction, and the design it implies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergyOrder {
    /// The retained fraction of Σ σ_k².
    pub fraction: f64,
    /// The smallest m that retains it.
    pub m: usize,
    /// The relative reconstruction error e_m at that m.
    pub reconstruction_error: f64,
    /// 2^m vertices (37); `None` when it does not fit in 64 bits.
    pub vertices: Option<u64>,
    /// 2^(m+1) + 1 LMIs (Section IV.3); `None` when it does not fit in 64 bits.
    pub lmis: Option<u64>,
    /// log₁₀ of the LMI count (finite for every m).
    pub log10_lmis: f64,
}

/// The reduction: the quasi-LPV model's size, the PSM singular values and the m each energy
/// fraction needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialLpvMeasurement {
    /// N, the joints.
    pub joints: usize,
    /// States of the quasi-LPV model (28), 2N.
    pub states: usize,
    /// Scheduling parameters l = N · 2N.
    pub parameters: usize,
    /// How many of them are identically zero along the trajectory.
    pub zero_parameters: usize,
    /// How many are constant (zero included) along the trajectory.
    pub constant_parameters: usize,
    /// Samples along the trajectory.
    pub samples: usize,
    /// Largest relative residual of the factorisation over the samples (its exactness check).
    pub factorisation_residual: f64,
    /// Singular values of the normalised data matrix, descending.
    pub singular_values: Vec<f64>,
    /// Relative reconstruction errors e_m, m = 0 … min(l, samples).
    pub reconstruction_errors: Vec<f64>,
    /// m for each energy fraction.
    pub energy_orders: Vec<EnergyOrder>,
    /// Wall-clock seconds the reduction took.
    pub seconds: f64,
    /// The factorisation, in words.
    pub factorisation: String,
}
