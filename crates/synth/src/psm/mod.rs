//! Parameter set mapping (PSM, Kwiatkowski & Werner 2008, the paper's reference \[6\]): the
//! reduction of the quasi-LPV model (28), (30), (48) from l scheduling parameters ρ to m ≪ l
//! new parameters θ before the polytopic design (31)–(38) of Section III.3, where the number
//! of LMIs grows as N_l = 2^(l+1) + 1 (Section IV.3; the paper keeps m = 4 of l = 8).
//!
//! The steps:
//!
//! 1. samples ρ(x(t_k)), k = 1 … N, along representative trajectories (the desired
//!    trajectory (40)–(41), optionally perturbed runs), as the columns of the l × N data
//!    matrix; [`sample_scheduling`] evaluates ffsms's factorisation (48) at given states;
//! 2. normalisation of each component: ñ_ik = (ρ_ik − ρ̄_i) / s_i with the mean ρ̄_i and the
//!    scale s_i of [`Scaling`] (by default the largest deviation max_k |ρ_ik − ρ̄_i|, so that
//!    every normalised component spans at most [−1, 1] and counts by its range, not by its
//!    physical unit). A component that is exactly constant over the data gets s_i = 1 and a
//!    zero row: it carries no direction and stays at ρ̄_i;
//! 3. the thin SVD Ñ = U Σ Vᵀ (faer); the relative reconstruction error of keeping m
//!    directions is e_m = ‖Ñ − U_m U_mᵀ Ñ‖_F / ‖Ñ‖_F = √(Σ_{k>m} σ_k²) / √(Σ_k σ_k²);
//! 4. m given ([`Order::Count`]; the paper: 4) or the smallest m that retains a given
//!    fraction of Σ σ_k² ([`Order::Energy`]);
//! 5. ρ ≈ ρ̄ + S U_m θ with S = diag(s) and θ = U_mᵀ S⁻¹ (ρ − ρ̄), so that (30) becomes
//!    A(θ) = (A₀ + Σᵢ ρ̄ᵢ Aᵢ) + Σⱼ θⱼ (Σᵢ (S U_m)ᵢⱼ Aᵢ) ([`Psm::map_affine`]);
//! 6. a box for θ from the data, widened by a relative margin, and its 2^m vertices Π_i of
//!    (37) with their state matrices ([`MappedAffine::vertices`]).
//!
//! A bound that follows from step 3 alone: for every sample the discarded normalised part
//! has 2-norm at most σ_{m+1}, hence ‖A(ρ) − A(θ(ρ))‖_F ≤ max_i s_i · σ_{m+1} · √(Σᵢ ‖Aᵢ‖_F²).
//!
//! This module holds the option types, the errors and [`Psm::fit`] (steps 2–4 and the data
//! box); `map` the mapping ρ ↔ θ, the mapped affine model and its vertices (steps 5–6);
//! `sampling` the ρ samples of ffsms's model (step 1) and the energy arithmetic of the
//! singular values (steps 3–4).

use faer::Mat;
use thiserror::Error;

mod map;
mod sampling;
pub use map::{MappedAffine, Vertex};
pub use sampling::{energy_order, ffsms_affine_basis, reconstruction_errors, sample_scheduling};

pub use formats::{Order, PsmOptions, Scaling};

/// The largest m for which [`MappedAffine::vertices`] builds the 2^m vertices (2^16 = 65 536).
pub const MAX_VERTEX_ORDER: usize = 16;

/// Errors of the PSM reduction.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PsmError {
    /// No samples, or samples with no component.
    #[error(
        "PSM needs at least one sample with at least one component (got {samples} samples of {components})"
    )]
    Empty {
        /// Number of samples.
        samples: usize,
        /// Number of components of the first sample.
        components: usize,
    },
    /// A sample (or a vector given to a mapping) has the wrong number of components.
    #[error("{what} {index} has {found} components, expected {expected}")]
    Length {
        /// What the vector is (`"sample"`, `"rho"`, `"theta"`).
        what: &'static str,
        /// Its index (0 for a single vector).
        index: usize,
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// A sample component is NaN or infinite.
    #[error("sample {sample}, component {component} is not finite ({value})")]
    NonFinite {
        /// The sample (0-based).
        sample: usize,
        /// The component (0-based, ρ_{component+1}).
        component: usize,
        /// The value.
        value: f64,
    },
    /// An option is out of range.
    #[error("PSM option `{option}` = {value}: {reason}")]
    Option {
        /// The option.
        option: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
    /// The requested number of directions exceeds what the data provide.
    #[error("m = {requested} directions requested, at most {available} available (min(l, N))")]
    Order {
        /// Requested m.
        requested: usize,
        /// min(l, N).
        available: usize,
    },
    /// The SVD of the normalised data matrix did not converge.
    #[error("SVD of the {rows}×{cols} normalised data matrix did not converge")]
    Svd {
        /// l.
        rows: usize,
        /// N.
        cols: usize,
    },
    /// The affine basis does not fit: wrong count, or matrices of different shapes.
    #[error("affine basis: {detail}")]
    Basis {
        /// What is wrong.
        detail: String,
    },
    /// Too many vertices requested.
    #[error("2^{m} vertices requested; at most 2^{MAX_VERTEX_ORDER} are built")]
    TooManyVertices {
        /// m.
        m: usize,
    },
}
/// The PSM reduction of one data set: everything the controller file needs to map ρ to θ
/// and to rebuild the vertices ([`Psm::record`] is its controller-file form).
#[derive(Debug, Clone, PartialEq)]
pub struct Psm {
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

impl Psm {
    /// The controller-file form of this reduction.
    pub fn record(&self) -> formats::PsmRecord {
        formats::PsmRecord {
            samples: self.samples,
            scaling: self.scaling,
            singular_values: self.singular_values.clone(),
            reconstruction_errors: self.reconstruction_errors.clone(),
            order: self.order,
            reconstruction_error: self.reconstruction_error,
            means: self.means.clone(),
            scales: self.scales.clone(),
            constant_components: self.constant_components.clone(),
            directions: self.directions.clone(),
            theta_min: self.theta_min.clone(),
            theta_max: self.theta_max.clone(),
            margin: self.margin,
            lower: self.lower.clone(),
            upper: self.upper.clone(),
        }
    }

    /// The reduction of `samples` (N samples of ρ, each with the same l components; the
    /// columns of the data matrix) with `options`: steps 2–4 and the box of step 6.
    pub fn fit<S: AsRef<[f64]>>(samples: &[S], options: &PsmOptions) -> Result<Self, PsmError> {
        if !(options.margin >= 0.0) || !options.margin.is_finite() {
            return Err(PsmError::Option {
                option: "margin",
                value: options.margin,
                reason: "must be finite and ≥ 0",
            });
        }
        if let Order::Energy(f) = options.order
            && !(f > 0.0 && f <= 1.0)
        {
            return Err(PsmError::Option {
                option: "order.Energy",
                value: f,
                reason: "the retained energy fraction must be in (0, 1]",
            });
        }
        let n = samples.len();
        let l = samples.first().map_or(0, |s| s.as_ref().len());
        if n == 0 || l == 0 {
            return Err(PsmError::Empty {
                samples: n,
                components: l,
            });
        }
        for (k, s) in samples.iter().enumerate() {
            let s = s.as_ref();
            if s.len() != l {
                return Err(PsmError::Length {
                    what: "sample",
                    index: k,
                    expected: l,
                    found: s.len(),
                });
            }
            if let Some((i, &v)) = s.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(PsmError::NonFinite {
                    sample: k,
                    component: i,
                    value: v,
                });
            }
        }
        let available = l.min(n);
        if let Order::Count(m) = options.order
            && m > available
        {
            return Err(PsmError::Order {
                requested: m,
                available,
            });
        }

        // Step 2: means and scales.
        let mut means = vec![0.0; l];
        let mut scales = vec![1.0; l];
        let mut constant_components = Vec::new();
        for i in 0..l {
            let first = samples[0].as_ref()[i];
            if samples.iter().all(|s| s.as_ref()[i] == first) {
                means[i] = first;
                constant_components.push(i);
                continue;
            }
            let mean = samples.iter().map(|s| s.as_ref()[i]).sum::<f64>() / n as f64;
            means[i] = mean;
            scales[i] = match options.scaling {
                Scaling::MaxDeviation => samples
                    .iter()
                    .map(|s| (s.as_ref()[i] - mean).abs())
                    .fold(0.0, f64::max),
                Scaling::StandardDeviation => (samples
                    .iter()
                    .map(|s| (s.as_ref()[i] - mean).powi(2))
                    .sum::<f64>()
                    / n as f64)
                    .sqrt(),
                Scaling::None => 1.0,
            };
            // Not constant, so some deviation is non-zero; guard against underflow anyway.
            if !(scales[i] > 0.0) || !scales[i].is_finite() {
                scales[i] = 1.0;
            }
        }
        let data = Mat::from_fn(l, n, |i, k| {
            if constant_components.contains(&i) {
                0.0
            } else {
                (samples[k].as_ref()[i] - means[i]) / scales[i]
            }
        });
        if let Some((i, k)) = (0..l)
            .flat_map(|i| (0..n).map(move |k| (i, k)))
            .find(|&(i, k)| !data[(i, k)].is_finite())
        {
            // Only reachable with scales so small that the quotient overflows.
            return Err(PsmError::NonFinite {
                sample: k,
                component: i,
                value: data[(i, k)],
            });
        }

        // Step 3: thin SVD.
        let svd = data.thin_svd().map_err(|_| PsmError::Svd { rows: l, cols: n })?;
        let singular_values: Vec<f64> = (0..available).map(|k| svd.S()[k]).collect();
        let reconstruction_errors = reconstruction_errors(&singular_values);

        // Step 4: the order.
        let order = match options.order {
            Order::Count(m) => m,
            Order::Energy(fraction) => energy_order(&singular_values, fraction),
        };
        let u = svd.U();
        // The zero rows of constant components give left singular vectors that vanish there
        // up to rounding; set those entries to exactly 0 so that the mapped model keeps the
        // constant ρᵢ at ρ̄ᵢ exactly.
        let directions: Vec<Vec<f64>> = (0..order)
            .map(|j| {
                (0..l)
                    .map(|i| {
                        if constant_components.contains(&i) {
                            0.0
                        } else {
                            u[(i, j)]
                        }
                    })
                    .collect()
            })
            .collect();

        let mut psm = Self {
            samples: n,
            scaling: options.scaling,
            reconstruction_error: reconstruction_errors[order],
            singular_values,
            reconstruction_errors,
            order,
            means,
            scales,
            constant_components,
            directions,
            theta_min: vec![f64::INFINITY; order],
            theta_max: vec![f64::NEG_INFINITY; order],
            margin: options.margin,
            lower: Vec::new(),
            upper: Vec::new(),
        };

        // Step 6: the box from the data.
        for s in samples {
            let theta = psm.theta(s.as_ref())?;
            for ((t, lo), hi) in theta.iter().zip(&mut psm.theta_min).zip(&mut psm.theta_max) {
                *lo = lo.min(*t);
                *hi = hi.max(*t);
            }
        }
        psm.set_margin(options.margin)?;
        Ok(psm)
    }

    /// Number of original parameters l.
    pub fn components(&self) -> usize {
        self.means.len()
    }

    /// Resets the box margin (see [`PsmOptions::margin`]) and recomputes [`Psm::lower`] and
    /// [`Psm::upper`] from the data range.
    pub fn set_margin(&mut self, margin: f64) -> Result<(), PsmError> {
        if !(margin >= 0.0) || !margin.is_finite() {
            return Err(PsmError::Option {
                option: "margin",
                value: margin,
                reason: "must be finite and ≥ 0",
            });
        }
        self.margin = margin;
        let (lower, upper) = self
            .theta_min
            .iter()
            .zip(&self.theta_max)
            .map(|(&lo, &hi)| {
                // lo − margin·half rather than centre − (1 + margin)·half: with margin 0 the
                // box is the data range exactly, not up to rounding.
                let widen = margin * 0.5 * (hi - lo);
                (lo - widen, hi + widen)
            })
            .unzip();
        self.lower = lower;
        self.upper = upper;
        Ok(())
    }
}
