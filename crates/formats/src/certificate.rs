//! Certificate records of controller files: what was verified about a delivered controller,
//! with the numbers. The synthesis fills them; they are plain data, so that a change of the
//! algorithms cannot change the file format silently.

use serde::{Deserialize, Serialize};

/// How the delivered controller was built.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerRoute {
    /// The central controller of the Riccati solutions at the delivered γ.
    #[default]
    Central,
    /// The H2 (LQG) controller, delivered at its own closed-loop norm because no central
    /// controller passed its certificate.
    H2,
}

/// What was verified about a delivered controller, with the numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HinfCertificate {
    /// The γ the controller was designed for.
    pub gamma: f64,
    /// γ_opt from the bracket (its feasible end).
    pub gamma_opt: f64,
    /// The infeasible end of the bracket: no γ at or below it is achievable.
    #[serde(default)]
    pub gamma_lower: f64,
    /// What proves [`Self::gamma_lower`].
    #[serde(default)]
    pub gamma_lower_reason: String,
    /// γ_opt is 0 to working precision: the search stopped at the floor
    /// (`synth::hinf::options::GAMMA_FLOOR_REL` times the plant's scale), which is feasible.
    #[serde(default)]
    pub gamma_opt_is_zero: bool,
    /// How the controller was built.
    #[serde(default)]
    pub route: ControllerRoute,
    /// `max Re λ` of the closed loop `P ⋆ K` (must be negative).
    pub closed_loop_abscissa: f64,
    /// Decoupled blocks the closed loop was checked in (its norm is the largest block's).
    #[serde(default)]
    pub closed_loop_blocks: usize,
    /// `‖P ⋆ K‖∞` by the level-set method (an attained value).
    pub closed_loop_hinf_norm: f64,
    /// Upper bound of `‖P ⋆ K‖∞` from the same computation.
    pub closed_loop_hinf_norm_upper: f64,
    /// Frequency (rad/s) of the closed-loop peak (`inf` for the high-frequency limit).
    pub peak_frequency: f64,
    /// `closed_loop_hinf_norm / gamma` (must be at most `1 + 1e-6`).
    pub norm_over_gamma: f64,
    /// Relative residual of the bounded-real Riccati equation of `P ⋆ K` at `γ (1 + 1e-6)`,
    /// whose stabilising solution proves `‖P ⋆ K‖∞ < γ (1 + 1e-6)` independently of the
    /// level-set computation.
    pub bounded_real_residual: f64,
    /// Spectral abscissa of the bounded-real closed-loop matrix (negative).
    pub bounded_real_abscissa: f64,
    /// Relative residual of the X∞ Riccati equation at γ.
    pub x_residual: f64,
    /// Relative residual of the Y∞ Riccati equation at γ.
    pub y_residual: f64,
    /// Condition estimate of the X∞ Riccati equation.
    pub x_condition: f64,
    /// Condition estimate of the Y∞ Riccati equation.
    pub y_condition: f64,
    /// Condition number of the X∞ invariant-subspace basis.
    pub x_basis_condition: f64,
    /// Condition number of the Y∞ invariant-subspace basis.
    pub y_basis_condition: f64,
    /// Smallest eigenvalue of X∞.
    pub x_min_eig: f64,
    /// Smallest eigenvalue of Y∞.
    pub y_min_eig: f64,
    /// `ρ(X∞Y∞)/γ²`.
    pub rho_xy_over_gamma2: f64,
}

/// What was verified at one vertex.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VertexCertificate {
    /// `max Re λ` of the vertex closed loop (negative).
    pub closed_loop_abscissa: f64,
    /// Its H∞ norm by the level-set method.
    pub closed_loop_hinf_norm: f64,
    /// Frequency of the peak (rad/s).
    pub peak_frequency: f64,
    /// norm / γ (at most 1 + 1e-6).
    pub norm_over_gamma: f64,
    /// Relative residual of the bounded-real Riccati equation at γ (1 + 1e-6).
    pub bounded_real_residual: f64,
    /// The bounded-real LMI with the common X_cl at this vertex (min eigenvalue of its
    /// negative, > 0 when it holds), computed from the realizations.
    pub common_lyapunov: LmiMargin,
    /// Riccati γ_opt of this vertex alone (a lower bound of γ; NaN where the Riccati route
    /// failed).
    pub vertex_gamma_opt: f64,
}

/// What was verified about a set of vertex controllers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolytopicCertificate {
    /// The delivered γ.
    pub gamma: f64,
    /// The LMI optimum γ_lmi (unscaled).
    pub gamma_lmi: f64,
    /// max over vertices of the Riccati γ_opt: γ_lmi ≥ this (0 when the Riccati route failed at
    /// every vertex).
    pub gamma_vertex_max: f64,
    /// The performance scale γ₀ of step 1.
    pub gamma_scale: f64,
    /// Number of LMIs in the γ problem, 2^(l+1) + 1 (plus the two bounds on R and S).
    pub lmi_count: usize,
    /// The γ LMI problem as solved.
    pub gamma_problem: SdpReport,
    /// The centring problem at the delivered γ.
    pub centring_problem: SdpReport,
    /// Condition number of the common X_cl.
    pub lyapunov_condition: f64,
    /// Per vertex.
    pub vertices: Vec<VertexCertificate>,
    /// Seeded random interior points of the box checked (see `synth::lpv`; 0 when the
    /// vertices do not form a box of dimension at least 1).
    pub interior_points: usize,
    /// Largest closed-loop spectral abscissa over them (negative).
    pub interior_max_abscissa: f64,
    /// Largest bounded-real LMI eigenvalue with X_cl over them (negative).
    pub interior_max_lyapunov_eigenvalue: f64,
    /// Largest closed-loop H∞ norm / γ (level-set method) over the interior points where it
    /// was computed (at most 1 + 1e-6; NaN when no point was checked).
    pub interior_max_norm_over_gamma: f64,
    /// Largest relative residual of the bounded-real Riccati equation at γ (1 + 1e-6) over
    /// the interior points where it was solved (NaN when no point was checked).
    pub interior_max_bounded_real_residual: f64,
    /// The interior points where the H∞-norm or bounded-real check could not be completed
    /// in double precision, and why (stability and the X_cl LMI hold at them all).
    pub interior_undecided: Vec<UndecidedPoint>,
}

/// A seeded interior point where a check could not be completed in double precision.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UndecidedPoint {
    /// Its position t ∈ [0, 1]^m in the box (θ_j = lower_j + t_j (upper_j − lower_j)).
    pub t: Vec<f64>,
    /// The check that could not be completed.
    pub check: UndecidedCheck,
    /// What the computation reported.
    pub detail: String,
}

/// The check at an interior point that could not be completed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum UndecidedCheck {
    /// The blended closed loop, its poles or its decoupled blocks could not be computed.
    ClosedLoop,
    /// The level-set H∞ norm could not be computed.
    HinfNorm,
    /// The bounded-real Riccati equation at γ (1 + 1e-6) has no stabilising solution to
    /// accuracy, although the attained level-set norm is within γ (1 + 1e-6).
    BoundedReal,
}

/// The solver's outcome, in words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SdpStatus {
    /// Solved to the requested tolerance.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// A certificate of infeasibility was found.
    Infeasible,
    /// The objective is unbounded below (dual infeasible).
    Unbounded,
    /// Iteration or time limit.
    IterationLimit,
    /// Numerical failure or lack of progress.
    NumericalFailure,
}

impl SdpStatus {
    /// Whether the returned point is a solution (to full or reduced accuracy).
    pub fn is_solved(self) -> bool {
        matches!(self, Self::Solved | Self::AlmostSolved)
    }
}

/// What the solver did, and how well each LMI holds at its answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SdpReport {
    /// Outcome.
    pub status: SdpStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Primal residual (of the scaled problem).
    pub primal_residual: f64,
    /// Dual residual (of the scaled problem).
    pub dual_residual: f64,
    /// Primal objective.
    pub primal_objective: f64,
    /// Dual objective.
    pub dual_objective: f64,
    /// Number of decision coordinates.
    pub variables: usize,
    /// Each LMI with the minimum eigenvalue of its (unscaled) matrix at the answer.
    pub lmis: Vec<LmiMargin>,
    /// Solve time (s).
    pub solve_time_s: f64,
}

/// One LMI at the solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LmiMargin {
    /// Its name.
    pub name: String,
    /// Its dimension.
    pub dim: usize,
    /// λ_min(F(x)) (≥ 0 when the LMI F ⪰ 0 holds).
    pub min_eigenvalue: f64,
    /// λ_min(F(x)) / max(1, ‖F(x)‖₂): the margin relative to the matrix's size.
    pub relative_margin: f64,
}
