//! The settings sections of a design file: `hinf:` (γ-iteration), `lpv:` (polytopic LMI
//! synthesis with its SDP solver settings) and the PSM settings of an `LpvHinf` plant.
//! Their ranges are checked by the algorithms that use them.

use serde::{Deserialize, Serialize};

/// Settings of the γ-iteration (the `hinf:` section of a design file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HinfOptions {
    /// Relative tolerance of the bracket on γ_opt (default 1e-6): the search stops when
    /// `γ_hi/γ_lo − 1 ≤ gamma_rel_tol`.
    pub gamma_rel_tol: f64,
    /// Optional search range `(γ_min, γ_max)`.
    pub gamma_range: Option<(f64, f64)>,
    /// Relative back-off of the delivered controller above γ_opt (default 0.01, as
    /// RobustAndOptimalControl.jl's `γrel = 1.01`): near γ_opt the central controller has
    /// very fast poles and an ill-conditioned `I − γ⁻²Y∞X∞`.
    pub gamma_backoff: f64,
    /// How many times the back-off may be doubled when a certificate fails (default 8).
    pub max_raises: u32,
    /// Relative tolerance of the certificate's H∞ norm (default 1e-9).
    pub norm_rel_tol: f64,
    /// Which synthesis method (default `Auto`: Riccati for a regular plant, the
    /// ε-regularisation for a singular one, the LMIs where that does not deliver).
    pub method: HinfMethod,
}

/// The H∞ synthesis method (`hinf: (method: …)`); every method certifies its controller on
/// the user's plant as it is, unregularised.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum HinfMethod {
    /// Chosen from the plant: [`Self::Riccati`] when D12 has full column rank, D21 full row
    /// rank and A3, A4 hold; otherwise [`Self::Regularized`], and [`Self::Lmi`] when that does
    /// not deliver and the plant has at most 12 states. The choice and its reason are printed
    /// and recorded.
    #[default]
    Auto,
    /// γ-iteration on the Riccati equations of Glover and Doyle (needs D12, D21 of full
    /// rank and A3, A4).
    Riccati,
    /// The Gahinet–Apkarian LMIs solved as SDPs, the controller from the change of
    /// variables: no rank condition, no condition on the imaginary axis.
    Lmi,
    /// ε-terms that make D12 and D21 of full rank (and A3, A4 hold), solved by Riccati, with
    /// ε driven down while the certificate on the original plant holds.
    Regularized,
}

impl HinfMethod {
    /// The name as written in a design file.
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "Auto",
            Self::Riccati => "Riccati",
            Self::Lmi => "Lmi",
            Self::Regularized => "Regularized",
        }
    }
}

impl Default for HinfOptions {
    fn default() -> Self {
        Self {
            gamma_rel_tol: 1e-6,
            gamma_range: None,
            gamma_backoff: 0.01,
            max_raises: 8,
            norm_rel_tol: 1e-9,
            method: HinfMethod::Auto,
        }
    }
}

/// Settings of polytopic synthesis (the `lpv:` section of a design file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LpvOptions {
    /// Relative tolerance of γ_lmi (default 1e-6): after the γ minimisation, bisection on
    /// the centring test between the lower end (see `vertex_lower_bound`) and the confirmed
    /// minimised γ.
    pub gamma_rel_tol: f64,
    /// Relative back-off of the delivered γ above the LMI optimum (default 0.02).
    pub gamma_backoff: f64,
    /// How many times the back-off may be doubled when a certificate fails (default 6).
    pub max_raises: u32,
    /// ε of the objective γ + ε (tr R + tr S) of the γ problem, in the scaled problem
    /// (default 0: the bound on R and S keeps the problem bounded, and any ε > 0 biases γ).
    pub trace_weight: f64,
    /// β of the bounds R ⪯ β I, S ⪯ β I, in the scaled problem (default 1e8).
    pub variable_bound: f64,
    /// Bound on the spectral norm of the vertex controllers' changed variables
    /// `[Â B̂; Ĉ D̂]` in the scaled problem, per unit of (1 + ‖R‖_F)(1 + ‖S‖_F) (default 1e4),
    /// in the SDP that builds a vertex controller when the central solution in closed form
    /// fails in double precision.
    pub controller_bound: f64,
    /// Random interior points of the polytope at which blended closed loops are checked
    /// (default 64).
    pub interior_points: usize,
    /// The performance scale γ₀ of step 1, when given; default: the largest vertex Riccati
    /// γ_opt (1 when the Riccati route fails at every vertex).
    pub gamma_scale: Option<f64>,
    /// Balance the states before the LMI solve (see `balance`; default true).
    pub balance_states: bool,
    /// Narrow γ from the largest vertex Riccati γ_opt, a lower bound to the Riccati
    /// bisection's tolerance of 1e-6 (default true);
    /// with false, from a level the LMI centring tests themselves call infeasible, so that
    /// γ_lmi comes from the LMIs alone (an independent route to compare with the Riccati
    /// γ_opt). Without any vertex γ_opt the LMI tests are used either way.
    pub vertex_lower_bound: bool,
    /// The SDP solver's settings.
    pub sdp: SdpSettings,
}

impl Default for LpvOptions {
    fn default() -> Self {
        Self {
            gamma_rel_tol: 1e-6,
            gamma_backoff: 0.02,
            max_raises: 6,
            trace_weight: 0.0,
            variable_bound: 1e8,
            controller_bound: 1e4,
            interior_points: 64,
            gamma_scale: None,
            balance_states: true,
            vertex_lower_bound: true,
            sdp: SdpSettings::default(),
        }
    }
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SdpSettings {
    /// Iteration limit.
    pub max_iter: u32,
    /// Relative duality-gap and feasibility tolerance.
    pub tolerance: f64,
    /// Print clarabel's own iteration log.
    pub verbose: bool,
    /// Wall-clock limit of one solve in seconds (default none); a solve stopped by it reports
    /// `IterationLimit`, as one stopped by `max_iter` does. Not written when absent, so that
    /// the serialised settings (and the design hashes over them) are as before.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<f64>,
}

impl Default for SdpSettings {
    /// 200 iterations, tolerance 1e-11, quiet, no time limit.
    fn default() -> Self {
        Self {
            max_iter: 200,
            tolerance: 1e-11,
            verbose: false,
            time_limit_s: None,
        }
    }
}

/// The scale s_i of the normalisation (step 2 of the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Scaling {
    /// s_i = max_k |ρ_ik − ρ̄_i|: normalised components in [−1, 1] (default).
    #[default]
    MaxDeviation,
    /// s_i = the (population) standard deviation of ρ_i over the samples.
    StandardDeviation,
    /// s_i = 1: the centred data as they are (components weighted by their physical size).
    None,
}

/// How many directions m to keep (step 4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Order {
    /// Exactly m directions (the paper: m = 4, Section IV.3).
    Count(usize),
    /// The smallest m with Σ_{k≤m} σ_k² ≥ fraction · Σ_k σ_k², fraction in (0, 1].
    Energy(f64),
}

/// Options of the PSM fit (`synth::psm`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PsmOptions {
    /// The normalisation scale.
    pub scaling: Scaling,
    /// The number of directions kept.
    pub order: Order,
    /// Relative margin of the θ box: each half-width (max − min)/2 of the data's θ_j range is
    /// multiplied by (1 + margin) about its centre; ≥ 0.
    pub margin: f64,
}

impl Default for PsmOptions {
    /// Max-deviation scaling, m = 4 as in the paper (Section IV.3), 10 % margin.
    fn default() -> Self {
        Self {
            scaling: Scaling::MaxDeviation,
            order: Order::Count(4),
            margin: 0.1,
        }
    }
}
