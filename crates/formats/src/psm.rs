//! The PSM record of an LPV/H∞ controller file.

use serde::{Deserialize, Serialize};

use crate::options::Scaling;

/// The PSM reduction of the scheduling parameters (48) as a controller file records it: the
/// map ρ → θ (normalise ρ by ρ̄ and s, project on U_m) with its box, and the singular values and
/// reconstruction errors that justify the order m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PsmRecord {
    /// Number of samples N.
    pub samples: usize,
    /// The normalisation used.
    pub scaling: Scaling,
    /// Singular values σ₁ ≥ … ≥ σ_min(l,N) of the normalised l × N data matrix.
    pub singular_values: Vec<f64>,
    /// Relative reconstruction errors e_m (step 3) for m = 0 … min(l, N): e_0 = 1 (0 for
    /// all-constant data), decreasing to 0.
    pub reconstruction_errors: Vec<f64>,
    /// The number m of new parameters θ.
    pub order: usize,
    /// e_m for the chosen m.
    pub reconstruction_error: f64,
    /// ρ̄, the component means (l).
    pub means: Vec<f64>,
    /// s, the component scales (l); 1 for constant components.
    pub scales: Vec<f64>,
    /// Indices of the components that are exactly constant over the data.
    pub constant_components: Vec<usize>,
    /// U_m: the m leading left singular vectors (each of length l), in the normalised
    /// coordinates.
    pub directions: Vec<Vec<f64>>,
    /// Componentwise minimum of θ over the samples (m).
    pub theta_min: Vec<f64>,
    /// Componentwise maximum of θ over the samples (m).
    pub theta_max: Vec<f64>,
    /// The margin applied to the box.
    pub margin: f64,
    /// Lower corner of the θ box (m), with the margin.
    pub lower: Vec<f64>,
    /// Upper corner of the θ box (m), with the margin.
    pub upper: Vec<f64>,
}
