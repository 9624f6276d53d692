//! The ε-regularisation route for singular problems (D12 or D21 rank deficient, A3 or A4
//! failing), as MATLAB's `hinfsyn` offers it: ε-terms make the problem regular, the Riccati
//! γ-iteration solves it, and ε is driven down while the certificate on the original plant
//! holds.
//!
//! **The regularised plant.** The outputs `ε_z s_z u` (where D12 is rank deficient) and
//! `ε_z s_z x` (where A3 fails) are appended to z; the inputs `ε_w s_w` on every measurement
//! (where D21 is rank deficient) and on every state (where A4 fails) are appended to w
//! (`s_z = max(σ̄(C1), σ̄(D12))`, `s_w = max(σ̄(B1), σ̄(D21))`, so that ε is relative). The
//! regularised D12 has full column rank, D21 full row rank, and the identity blocks make A3
//! and A4 hold. Its closed loop contains the original one: for every controller
//! `‖P ⋆ K‖∞ ≤ ‖P_ε ⋆ K‖∞`, so every level feasible for `P_ε` is achievable on `P`, and
//! γ_opt(ε) falls towards the original infimum as ε → 0.
//!
//! **The infimum.** A descent on the grid `ε_z, ε_w ∈ {1e-2, …, 1e-10}` from (1e-2, 1e-2):
//! at each step one side ten times smaller, both, or one a hundred and the other ten times
//! (how fast each side must shrink differs between plants: on COMPleib's PAS ε_z must fall
//! much faster than ε_w), whichever gives the lowest γ_opt(ε); until γ_opt(ε) falls by less
//! than 10 · `gamma_rel_tol` relative, reaches the floor, or the Riccati equations can no
//! longer be solved. γ_opt, the infimum approached, is the lowest claim γ_opt(ε) that a
//! controller confirms ([`Target::confirm`]): the central controllers at γ_opt(ε) (1 + δ),
//! δ = 1e-4, 1e-3, 1e-2, are certified on the original plant; a claim that one of them
//! refutes (unstable, or well above the claim: the Riccati solutions behind it were inaccurate) is
//! dropped for the next; one whose certificates merely cannot be completed stands. Where
//! every claim tried is refuted, γ_opt is the delivered controller's level.
//!
//! **Delivery.** At `γ = γ_opt (1 + gamma_backoff)` (doubled back-off after failures, as in
//! the regular route), the central controller of the *largest* ε on the descent whose
//! γ_opt(ε) is below γ, certified on the original plant; if that fails, the next. A larger
//! back-off therefore allows a larger ε and a controller further above its own plant's
//! optimum: slower controller poles and lower gains, the trade-off of MATLAB's `gamTry`.
//! Where γ_opt(ε) keeps falling with ε (an infimum of 0), each ε is then tried at its own
//! γ_opt(ε). A certified controller whose closed-loop norm is well below γ is certified
//! again at that norm ([`certificate::tighten`]).

use std::cell::OnceCell;

use faer::Mat;
use lti::StateSpace;
use lti::interconnect::Partition;

use super::*;
use certificate::{Rejection, judge};
use formats::Regularization;

/// The ε tried on each side, relative to the size of the channels they regularise (where
/// D12 or D21 is only partly deficient, an ε below about 1e-8 fails the rank test of the
/// Riccati route, `√eps`, and ends the descent on that side).
const EPSILONS: [f64; 9] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];

/// γ_opt(ε) has stopped falling when it falls by less than this times `gamma_rel_tol`,
/// relatively, from one ε to the next (tenfold smaller).
const STALL_FACTOR: f64 = 10.0;

/// Which ε-terms the regularised plant has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Sides {
    /// ε_z u appended to z (D12 rank deficient).
    control: bool,
    /// ε_z x appended to z (A3 fails).
    performance_states: bool,
    /// ε_w on every measurement appended to w (D21 rank deficient).
    measurement: bool,
    /// ε_w on every state appended to w (A4 fails).
    disturbance_states: bool,
}

impl Sides {
    /// Whether z is regularised (ε_z matters).
    fn performance(self) -> bool {
        self.control || self.performance_states
    }

    /// Whether w is regularised (ε_w matters).
    fn disturbance(self) -> bool {
        self.measurement || self.disturbance_states
    }
}

/// The ε of the grid point `(i, j)` on the sides that are regularised.
fn epsilon_at(sides: Sides, (i, j): (usize, usize)) -> Regularization {
    Regularization {
        epsilon_z: sides.performance().then_some(EPSILONS[i]),
        epsilon_w: sides.disturbance().then_some(EPSILONS[j]),
    }
}

/// One ε tried, with its plant prepared for the search and the search's γ_opt.
struct Level<'a> {
    at: (usize, usize),
    epsilon: Regularization,
    prepared: Prepared<'a>,
    gamma_opt: f64,
    at_floor: bool,
}

/// The regularised plants on the grid `(ε_z, ε_w) = (EPSILONS[i], EPSILONS[j])`, each built
/// when first visited.
struct Grid<'p> {
    plant: &'p Partition,
    sides: Sides,
    cells: Vec<OnceCell<Result<StateSpace, HinfError>>>,
}

impl<'p> Grid<'p> {
    fn new(plant: &'p Partition, sides: Sides) -> Self {
        Self {
            plant,
            sides,
            cells: (0..EPSILONS.len() * EPSILONS.len())
                .map(|_| OnceCell::new())
                .collect(),
        }
    }

    fn at(&self, (i, j): (usize, usize)) -> Result<&StateSpace, String> {
        self.cells[i * EPSILONS.len() + j]
            .get_or_init(|| regularized(self.plant, self.sides, EPSILONS[i], EPSILONS[j]))
            .as_ref()
            .map_err(ToString::to_string)
    }
}

/// Synthesis by ε-regularisation (see the module documentation).
pub(super) fn synthesize(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    options: &HinfOptions,
) -> Result<HinfDesign, HinfError> {
    let p = partition(plant, nmeas, ncon)?;
    let sides = sides_needed(&p, nmeas, ncon)?;
    let grid = Grid::new(&p, sides);
    let mut descent = Descent {
        grid: &grid,
        nmeas,
        ncon,
        options,
        levels: Vec::new(),
        steps: Vec::new(),
        last_error: String::new(),
    };
    // Descent on the grid: from the current point, ε_z, ε_w or both ten times smaller, or
    // one of them a hundred times and the other ten times (the balance between the two
    // sides that approaches the infimum differs between plants), whichever gives the lowest
    // γ_opt(ε), while γ_opt(ε) falls by more than the stall tolerance. The path taken is
    // `path`, largest ε first.
    let mut path = Vec::new();
    let mut current = descent.evaluate((0, 0));
    while let Some(c) = current {
        path.push(c);
        let (i, j) = descent.levels[c].at;
        if descent.levels[c].at_floor {
            break;
        }
        let (z, w, both) = (
            sides.performance(),
            sides.disturbance(),
            sides.performance() && sides.disturbance(),
        );
        let moves = [
            (z, (i + 1, j)),
            (w, (i, j + 1)),
            (both, (i + 1, j + 1)),
            (both, (i + 2, j + 1)),
            (both, (i + 1, j + 2)),
        ];
        let mut best: Option<usize> = None;
        for (allowed, at) in moves {
            if !allowed || at.0 >= EPSILONS.len() || at.1 >= EPSILONS.len() {
                continue;
            }
            if let Some(k) = descent.evaluate(at)
                && best.is_none_or(|b| descent.levels[k].gamma_opt < descent.levels[b].gamma_opt)
            {
                best = Some(k);
            }
        }
        current = best.filter(|&b| {
            let (g, g_new) = (descent.levels[c].gamma_opt, descent.levels[b].gamma_opt);
            g - g_new > STALL_FACTOR * options.gamma_rel_tol * g_new
        });
    }
    let Descent {
        levels,
        mut steps,
        last_error,
        ..
    } = descent;
    let Some((gamma_opt, at_floor)) = levels
        .iter()
        .min_by(|a, b| a.gamma_opt.total_cmp(&b.gamma_opt))
        .map(|l| (l.gamma_opt, l.at_floor))
    else {
        return Err(HinfError::Infeasible {
            gamma_max: steps.iter().map(|s| s.gamma).fold(0.0, f64::max),
            reason: format!("the regularised problem could not be solved ({last_error})"),
            exhausted: true,
        });
    };
    let (gamma_lower, gamma_lower_reason) = d11_bound(&p);
    let bracket_at = |gamma_opt: f64, at_floor: bool| Bracketed {
        gamma_opt,
        gamma_lower,
        gamma_lower_reason: gamma_lower_reason.clone(),
        gamma_opt_is_zero: at_floor,
    };
    // γ_opt is the best level a controller is certified at, not only what a regularised
    // plant's Riccati test claims: the claims are confirmed, lowest first.
    let claimed = bracket_at(gamma_opt, at_floor);
    let confirmed = Target {
        plant,
        nmeas,
        ncon,
        bracketed: &claimed,
        options,
    }
    .confirm(&levels, &mut steps);
    let gamma_opt = confirmed.unwrap_or(gamma_opt);
    let bracketed = bracket_at(gamma_opt, at_floor && confirmed.is_some());
    let epsilon_path: Vec<(Regularization, f64)> = path
        .iter()
        .map(|&k| (levels[k].epsilon, levels[k].gamma_opt))
        .collect();
    let target = Target {
        plant,
        nmeas,
        ncon,
        bracketed: &bracketed,
        options,
    };
    let design = |(controller, mut certificate): (StateSpace, HinfCertificate), steps: Vec<GammaStep>| {
        if confirmed.is_none() {
            // No claim was confirmed: the delivered controller's level is the best certified.
            certificate.gamma_opt = certificate.gamma;
        }
        HinfDesign {
            controller,
            gamma: certificate.gamma,
            gamma_opt: certificate.gamma_opt,
            h2_norm: None,
            steps,
            epsilon_path: epsilon_path.clone(),
            certificate,
        }
    };
    // Every level solved, in the order of the descent (largest ε first), then the rest.
    let mut order = path.clone();
    order.extend((0..levels.len()).filter(|k| !path.contains(k)));
    let mut last = String::new();
    for k in 0..=options.max_raises {
        let gamma = delivery_level(gamma_opt, options, k);
        // Largest ε first: the best-conditioned controller that reaches γ.
        for level in order.iter().map(|&i| &levels[i]).filter(|l| l.gamma_opt < gamma) {
            match target.deliver(level, gamma, &mut steps) {
                Ok(delivered) => return Ok(design(delivered, steps)),
                Err(reason) => last = format!("{}: {reason}", level.epsilon),
            }
        }
    }
    // Where γ_opt(ε) keeps falling with ε (an infimum of 0, or near it), the smallest ε
    // may not certify at all: each ε on the path at its own γ_opt(ε) (1 + back-off),
    // smallest first.
    for level in path.iter().rev().skip(1).map(|&i| &levels[i]) {
        for k in 0..=FALLBACK_RAISES.min(options.max_raises) {
            match target.deliver(level, delivery_level(level.gamma_opt, options, k), &mut steps) {
                Ok(delivered) => return Ok(design(delivered, steps)),
                Err(reason) => last = format!("{}: {reason}", level.epsilon),
            }
        }
    }
    Err(HinfError::Certificate {
        gamma_opt,
        gamma: delivery_level(gamma_opt, options, options.max_raises),
        reason: last,
    })
}

/// Raises of the back-off tried at each ε's own γ_opt(ε) in the last resort of delivery.
const FALLBACK_RAISES: u32 = 2;

/// The descent in ε: the levels solved so far and the search steps.
struct Descent<'g> {
    grid: &'g Grid<'g>,
    nmeas: usize,
    ncon: usize,
    options: &'g HinfOptions,
    levels: Vec<Level<'g>>,
    steps: Vec<GammaStep>,
    last_error: String,
}

impl<'g> Descent<'g> {
    /// Solves the grid point `at`; the index of its level, or `None` (the reason kept).
    fn evaluate(&mut self, at: (usize, usize)) -> Option<usize> {
        let index = self.levels.len();
        let searched = self
            .grid
            .at(at)
            .and_then(|aug| search_level(aug, self.nmeas, self.ncon, index, self.options, &mut self.steps));
        let epsilon = epsilon_at(self.grid.sides, at);
        match searched {
            Ok((prepared, bracketed)) => {
                self.levels.push(Level {
                    at,
                    epsilon,
                    prepared,
                    gamma_opt: bracketed.gamma_opt,
                    at_floor: bracketed.gamma_opt_is_zero,
                });
                Some(index)
            }
            Err(why) => {
                self.last_error = format!("{epsilon}: {why}");
                None
            }
        }
    }
}

/// What a delivered controller is certified against.
struct Target<'a> {
    plant: &'a StateSpace,
    nmeas: usize,
    ncon: usize,
    bracketed: &'a Bracketed,
    options: &'a HinfOptions,
}

/// Levels (lowest γ_opt(ε) first) whose claim [`Target::confirm`] tries to certify.
const CONFIRM_LEVELS: usize = 8;

/// Whether a controller built at `claim (1 + delta)` that failed its certificate with `r`
/// refutes the claim: it is unstable, or attains a σ̄ above `claim (1 + 2 delta)`. Just
/// above the claim (within twice the margin) the miss is the central controller's own
/// rounding near its optimum, not evidence against the claim.
fn refutes(r: &Rejection, claim: f64, delta: f64) -> bool {
    match r.attained {
        Some(norm) => norm > claim * (1.0 + 2.0 * delta),
        None => r.proven,
    }
}

/// Relative margins above a claimed γ_opt(ε) at which its central controller is certified.
const CONFIRM_MARGINS: [f64; 3] = [1e-4, 1e-3, 1e-2];

impl Target<'_> {
    /// γ_opt from the claims γ_opt(ε) of the [`CONFIRM_LEVELS`] lowest levels, lowest
    /// first, each tested by its central controllers at γ_opt(ε) (1 + δ), δ in
    /// [`CONFIRM_MARGINS`], certified on the user's plant. A claim is refuted when one of them
    /// is unstable or misses the claim by more than twice its margin ([`refutes`]: the
    /// Riccati solutions behind the claim were inaccurate); then
    /// the next controller certified above it gives a level. A claim nothing refutes stands,
    /// confirmed by a controller certified just above it or, when the certificates only could
    /// not be completed (the bounded-real equation of a high-gain closed loop, say), on the
    /// regularised plant's Riccati test alone. γ_opt is the lowest level so found (the claims
    /// are tried until the next one is above it); `None` when every claim tried is refuted
    /// and no controller certified.
    fn confirm(&self, levels: &[Level<'_>], steps: &mut Vec<GammaStep>) -> Option<f64> {
        let mut ranked: Vec<&Level<'_>> = levels.iter().collect();
        ranked.sort_by(|a, b| a.gamma_opt.total_cmp(&b.gamma_opt));
        let mut best: Option<f64> = None;
        for level in ranked.into_iter().take(CONFIRM_LEVELS) {
            // Claims only rise from here: none below the best level found can come.
            if best.is_some_and(|b| b <= level.gamma_opt) {
                break;
            }
            let mut refuted = false;
            let mut found = None;
            for delta in CONFIRM_MARGINS {
                match self.attempt(level, level.gamma_opt * (1.0 + delta), steps) {
                    // Certified just above a claim nothing refuted: the claim stands (or the
                    // tightened level, if lower); above a refuted one, the certified level.
                    Ok((_, c)) => {
                        found = Some(if refuted {
                            c.gamma
                        } else {
                            c.gamma.min(level.gamma_opt)
                        });
                        break;
                    }
                    Err(r) => refuted |= refutes(&r, level.gamma_opt, delta),
                }
            }
            if found.is_none() && !refuted {
                found = Some(level.gamma_opt);
            }
            if let Some(g) = found {
                best = Some(best.map_or(g, |b: f64| b.min(g)));
            }
        }
        best
    }

    /// The central controller of `level`'s regularised plant at γ, certified on the user's
    /// plant and tightened; `Err` says why not (and is recorded on the last step).
    fn deliver(
        &self,
        level: &Level<'_>,
        gamma: f64,
        steps: &mut Vec<GammaStep>,
    ) -> Result<(StateSpace, HinfCertificate), String> {
        self.attempt(level, gamma, steps).map_err(|r| r.reason)
    }

    /// [`Self::deliver`], saying whether a failure proves the controller misses γ.
    fn attempt(
        &self,
        level: &Level<'_>,
        gamma: f64,
        steps: &mut Vec<GammaStep>,
    ) -> Result<(StateSpace, HinfCertificate), Rejection> {
        let delivered = level
            .prepared
            .central_at(gamma, steps)
            .map_err(|reason| Rejection {
                reason,
                proven: false,
                attained: None,
            })
            .and_then(|(k, pair)| {
                let provenance = Provenance {
                    method: HinfMethod::Regularized,
                    route: ControllerRoute::Central,
                    pair: Some(&pair),
                    regularization: Some(level.epsilon),
                    gamma_opt_kind: GammaOptKind::Infimum,
                };
                let (plant, nmeas, ncon) = (self.plant, self.nmeas, self.ncon);
                let certificate = judge(
                    plant,
                    nmeas,
                    ncon,
                    &k,
                    gamma,
                    &provenance,
                    self.bracketed,
                    self.options.norm_rel_tol,
                )?;
                let certificate = tighten(
                    plant,
                    nmeas,
                    ncon,
                    &k,
                    certificate,
                    &provenance,
                    self.bracketed,
                    self.options,
                );
                Ok((k, certificate))
            });
        if let (Err(r), Some(step)) = (&delivered, steps.last_mut()) {
            step.rejected = Some(r.reason.clone());
        }
        delivered
    }
}

/// The γ search on the regularised plant of the `index`-th ε, in balanced coordinates and,
/// where it fails there, in the plant's own (as the regular route does); `Err` says why
/// neither delivered.
fn search_level<'a>(
    aug: &'a StateSpace,
    nmeas: usize,
    ncon: usize,
    index: usize,
    options: &HinfOptions,
    steps: &mut Vec<GammaStep>,
) -> Result<(Prepared<'a>, Bracketed), String> {
    let mut why = String::new();
    for balance in [true, false] {
        let mut prepared = match Prepared::with_a1(aug, nmeas, ncon, balance, false) {
            Ok(p) => p,
            Err(e) => {
                why = e.to_string();
                continue;
            }
        };
        prepared.block = index;
        match prepared.search(options, steps) {
            Ok(Ok(bracketed)) => return Ok((prepared, bracketed)),
            Ok(Err(reason)) => why = reason,
            Err(e) => why = e.to_string(),
        }
    }
    Err(why)
}

/// The ε-terms needed: on the controls where D12 is rank deficient, on the measurements
/// where D21 is, and on the states where the regularised plant at the largest ε still fails
/// A3 or A4.
fn sides_needed(p: &Partition, nmeas: usize, ncon: usize) -> Result<Sides, HinfError> {
    let mut sides = Sides {
        control: route::rank_deficiency(p, true).is_some(),
        performance_states: false,
        measurement: route::rank_deficiency(p, false).is_some(),
        disturbance_states: false,
    };
    for _ in 0..2 {
        let aug = regularized(p, sides, EPSILONS[0], EPSILONS[0])?;
        match Prepared::with_a1(&aug, nmeas, ncon, true, false) {
            Err(HinfError::Assumption { assumption: "A3", .. }) if !sides.performance_states => {
                sides.performance_states = true;
            }
            Err(HinfError::Assumption { assumption: "A4", .. }) if !sides.disturbance_states => {
                sides.disturbance_states = true;
            }
            _ => break,
        }
    }
    Ok(sides)
}

/// The plant with the ε-terms of `sides` appended (see the module documentation).
fn regularized(p: &Partition, sides: Sides, epsilon_z: f64, epsilon_w: f64) -> Result<StateSpace, HinfError> {
    let n = p.a.nrows();
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let size = |a: &Mat<f64>, b: &Mat<f64>| {
        let s = lti::linalg::sigma_max(a.as_ref())
            .unwrap_or(0.0)
            .max(lti::linalg::sigma_max(b.as_ref()).unwrap_or(0.0));
        if s > 0.0 && s.is_finite() { s } else { 1.0 }
    };
    let mut q = p.clone();
    let eye = |k: usize, e: f64| lti::linalg::eye(k) * faer::Scale(e);
    let e_z = epsilon_z * size(&p.c1, &p.d12);
    let e_w = epsilon_w * size(&p.b1, &p.d21);
    let append_rows = |q: &mut Partition, c: Mat<f64>, d: Mat<f64>| {
        let rows = c.nrows();
        q.c1 = lti::linalg::vcat(&[q.c1.as_ref(), c.as_ref()]);
        q.d12 = lti::linalg::vcat(&[q.d12.as_ref(), d.as_ref()]);
        q.d11 = lti::linalg::vcat(&[q.d11.as_ref(), Mat::zeros(rows, q.d11.ncols()).as_ref()]);
    };
    let append_cols = |q: &mut Partition, b: Mat<f64>, d: Mat<f64>| {
        let cols = b.ncols();
        q.b1 = lti::linalg::hcat(&[q.b1.as_ref(), b.as_ref()]);
        q.d21 = lti::linalg::hcat(&[q.d21.as_ref(), d.as_ref()]);
        q.d11 = lti::linalg::hcat(&[q.d11.as_ref(), Mat::zeros(q.d11.nrows(), cols).as_ref()]);
    };
    if sides.performance_states {
        append_rows(&mut q, eye(n, e_z), Mat::zeros(n, ncon));
    }
    if sides.control {
        append_rows(&mut q, Mat::zeros(ncon, n), eye(ncon, e_z));
    }
    if sides.disturbance_states {
        append_cols(&mut q, eye(n, e_w), Mat::zeros(nmeas, n));
    }
    if sides.measurement {
        append_cols(&mut q, Mat::zeros(n, nmeas), eye(nmeas, e_w));
    }
    q.to_state_space().map_err(|e| HinfError::Numerical {
        what: format!("the regularised plant: {e}"),
    })
}

/// A lower bound of γ for any controller: `‖D11 + D12 D_K D21‖ ≥ max(σ̄(U⊥ᵀ D11),
/// σ̄(D11 V⊥))` with U⊥ a basis of the complement of range(D12) and V⊥ of null(D21) (the
/// parts of D11 that no feedthrough of the controller reaches), and what it is.
pub(super) fn d11_bound(p: &Partition) -> (f64, String) {
    let part = |m: Option<Mat<f64>>, left: bool| -> f64 {
        m.filter(|b| b.ncols() > 0)
            .and_then(|b| {
                let x = if left { b.transpose() * &p.d11 } else { &p.d11 * &b };
                lti::linalg::sigma_max(x.as_ref()).ok()
            })
            .unwrap_or(0.0)
    };
    let u_perp = crate::lpv::lmi::null_space(p.d12.transpose()).ok();
    let v_perp = crate::lpv::lmi::null_space(p.d21.as_ref()).ok();
    let bound = part(u_perp, true).max(part(v_perp, false));
    if bound > 0.0 {
        (
            bound * (1.0 - BOUND_INSET),
            "the D11 bound max(σ̄(U⊥ᵀD11), σ̄(D11V⊥)) of the channels no controller feedthrough reaches".into(),
        )
    } else {
        (0.0, LowerReason::Zero.to_string())
    }
}
