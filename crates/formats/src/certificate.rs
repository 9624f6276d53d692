//! Certificate records of controller files: what was verified about a delivered controller,
//! with the numbers. The synthesis fills them; they are plain data, so that a change of the
//! algorithms cannot change the file format silently.

use serde::{Deserialize, Serialize};

use crate::options::HinfMethod;

/// How the delivered controller was built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerRoute {
    /// The central controller of the Riccati solutions at the delivered γ (of the
    /// ε-regularised plant for [`HinfMethod::Regularized`]).
    Central,
    /// The H2 (LQG) controller, delivered at its own closed-loop norm because no central
    /// controller passed its certificate.
    H2,
    /// From the LMI solution R, S by the change of variables of Gahinet and Apkarian.
    ChangeOfVariables,
}

/// What `gamma_opt` of a certificate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GammaOptKind {
    /// The optimum, attained: the feasible end of a bracket narrowed to `gamma_rel_tol`.
    Attained,
    /// The infimum approached (a singular problem, whose optimum is usually not attained):
    /// the best level certified on the way, with the bracket `[gamma_lower, gamma_opt]`.
    Infimum,
}

/// The Riccati solutions a central controller was built from (at the delivered γ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RiccatiEvidence {
    /// Relative residual of the X∞ Riccati equation.
    pub x_residual: f64,
    /// Relative residual of the Y∞ Riccati equation.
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

/// How usable a controller is: the spread of its poles and its largest gain. Near the
/// infimum of a singular problem controllers get very fast poles and very high gains;
/// `hinf: (gamma_backoff: …)` trades γ for better values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConditioning {
    /// Smallest pole magnitude `min |λ(A_K)|` (rad/s; 0 for a static controller).
    pub slowest_pole: f64,
    /// Largest pole magnitude `max |λ(A_K)|` (rad/s; 0 for a static controller).
    pub fastest_pole: f64,
    /// Largest real part of the controller's poles (positive: an unstable controller).
    pub pole_abscissa: f64,
    /// `sup_ω σ̄(K(jω))`: the level-set H∞ norm for a stable controller; for an unstable
    /// one the largest σ̄ over a logarithmic grid spanning its poles, and σ̄(D_K).
    pub peak_gain: f64,
}

/// The ε of a regularised plant, relative to the size of the channels each regularises
/// (`max(σ̄(C1), σ̄(D12))` for z, `max(σ̄(B1), σ̄(D21))` for w).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Regularization {
    /// ε_z of the terms appended to the performance output (`None`: z not regularised).
    pub epsilon_z: Option<f64>,
    /// ε_w of the terms appended to the disturbance input (`None`: w not regularised).
    pub epsilon_w: Option<f64>,
}

impl std::fmt::Display for Regularization {
    /// `ε_z = 1e-3, ε_w = 1e-5` (`—` for a side not regularised).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let show = |e: Option<f64>| e.map_or_else(|| "—".to_string(), |e| format!("{e:.0e}"));
        write!(
            f,
            "ε_z = {}, ε_w = {}",
            show(self.epsilon_z),
            show(self.epsilon_w)
        )
    }
}

/// What was verified about a delivered controller, with the numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HinfCertificate {
    /// The delivered γ: the level certified for this controller.
    pub gamma: f64,
    /// γ_opt: the optimum ([`GammaOptKind::Attained`]) or the infimum approached
    /// ([`GammaOptKind::Infimum`]); see [`Self::gamma_opt_kind`].
    pub gamma_opt: f64,
    /// What [`Self::gamma_opt`] is.
    pub gamma_opt_kind: GammaOptKind,
    /// The lower end of the bracket: no γ at or below it is achievable.
    pub gamma_lower: f64,
    /// What proves [`Self::gamma_lower`].
    pub gamma_lower_reason: String,
    /// γ_opt is 0 to working precision: the search stopped at the floor
    /// (`synth::hinf::options::GAMMA_FLOOR_REL` times the plant's scale), which is feasible.
    pub gamma_opt_is_zero: bool,
    /// The method that delivered the controller (never `Auto`).
    pub method: HinfMethod,
    /// Why that method (the automatic choice, or the design file's).
    pub method_reason: String,
    /// For [`HinfMethod::Regularized`]: the ε of the regularised plant the controller was
    /// built for.
    pub regularization: Option<Regularization>,
    /// How the controller was built.
    pub route: ControllerRoute,
    /// The poles and the largest gain of the controller.
    pub conditioning: ControllerConditioning,
    /// `max Re λ` of the closed loop `P ⋆ K` (must be negative).
    pub closed_loop_abscissa: f64,
    /// Decoupled blocks the closed loop was checked in (its norm is the largest block's).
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
    /// The largest σ̄(P ⋆ K) over a dense logarithmic sweep spanning the closed-loop poles
    /// and at their natural frequencies (at most `γ (1 + 1e-6)`): a third route, which
    /// catches a broad peak that rounding hides from the level-set method at extreme pole
    /// spreads.
    pub swept_norm: f64,
    /// The Riccati solutions the controller was built from (`None` for the LMI route).
    pub riccati: Option<RiccatiEvidence>,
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
    /// The γ LMI problem as solved; absent when it was not needed: the centring test just
    /// above the largest vertex Riccati γ_opt (a lower bound) confirmed that level as γ_lmi.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_problem: Option<SdpReport>,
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

impl PolytopicCertificate {
    /// How γ_lmi was found, in words: the γ problem's status and iterations, or that it was
    /// not needed.
    pub fn gamma_problem_summary(&self) -> String {
        match &self.gamma_problem {
            Some(r) => format!("{:?} in {} iterations", r.status, r.iterations),
            None => {
                "not needed: the centring test just above the largest vertex γ_opt confirmed γ_lmi".into()
            }
        }
    }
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
