//! Continuous-time H∞ output-feedback synthesis by γ-iteration on the Riccati equations,
//! delivering a certified central controller.
//!
//! Steps, each in its own module:
//! 1. partition `P` as `hinfsyn(P, nmeas, ncon)` does and test assumption A1
//!    ([`assumptions`]);
//! 2. balance the states ([`scaling`]), normalise `D12`, `D21` by SVD (A2, [`normalize`]),
//!    and test A3, A4;
//! 3. solve the H2 problem ([`h2`]): its controller's closed-loop norm is a certified upper
//!    bound of γ_opt and the first level tried, `√ρ(X₂Y₂)` and the D11 bound are lower
//!    bounds;
//! 4. narrow the bracket ([`bracket`]) with the full test of [`riccati_pair()`] at every level
//!    (X∞ ≥ 0, Y∞ ≥ 0, ρ(X∞Y∞) < γ², not only the closed-loop poles) until
//!    `γ_hi/γ_lo − 1 ≤ gamma_rel_tol`; a level whose Riccati equations cannot be solved to
//!    accuracy is undecided and moves neither end;
//! 5. deliver the central controller ([`central`]) at `γ = γ_opt (1 + gamma_backoff)` and, if
//!    its certificate fails, at `γ_opt (1 + gamma_backoff · 2ᵏ)`, k = 1, 2, …, up to
//!    `max_raises` times (near γ_opt the central controller degenerates); if none passes, or
//!    no level could be decided, the H2 controller at its own closed-loop norm;
//! 6. certify on the user's plant ([`certificate`]).
//!
//! A plant whose optimum is 0 (or below [`GAMMA_FLOOR_REL`] times the plant's scale, see
//! [`plant_scale`]) gets its controller at that floor, with
//! [`HinfCertificate::gamma_opt_is_zero`] set.

mod assumptions;
pub mod bracket;
pub(crate) mod central;
pub mod certificate;
pub mod conditioning;
mod error;
pub mod h2;
mod lmi_route;
pub(crate) mod normalize;
pub mod options;
mod regularize;
pub mod riccati_pair;
pub mod route;
pub mod scaling;
mod search;
pub use search::plant_scale;
use search::{search_gamma_opt, test_level};

use lti::interconnect::{Partition, lft_lower};
use lti::{HinfNormOptions, StateSpace, hinf_norm};

use bracket::{Bracket, LowerReason, Next, Outcome};
pub use certificate::ClosedLoopFailure;
use certificate::{Bracketed, Provenance, certify, tighten};
pub(crate) use certificate::{ClosedLoopCheck, NormCheck, check_closed_loop, check_norm};
pub use certificate::{ControllerRoute, GammaOptKind, HinfCertificate, HinfMethod};
pub use error::HinfError;
use normalize::Normalized;
use options::{BOUND_INSET, validate};
pub use options::{CERTIFICATE_SLACK, GAMMA_FLOOR_REL, HinfOptions};
pub use riccati_pair::{Infeasible, RiccatiPair, riccati_pair};

/// How one level was judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Every Riccati condition holds.
    Feasible,
    /// A condition fails: the level is not achievable.
    Infeasible,
    /// A Riccati equation could not be solved to accuracy: neither.
    Undecided,
}

/// One γ tried by the iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct GammaStep {
    /// The level.
    pub gamma: f64,
    /// How it was judged.
    pub verdict: Verdict,
    /// Why it is not feasible, when it is not.
    pub infeasible: Option<Infeasible>,
    /// `ρ(X∞Y∞)/γ²` when both Riccati equations were solved (below 1 when feasible).
    pub coupling: Option<f64>,
    /// The bracket `(lower, upper)` after this step (`upper` infinite before a feasible
    /// level; for delivery steps, the final bracket).
    pub bracket: (f64, f64),
    /// For the delivery steps: why the controller at this γ was rejected, if it was.
    pub rejected: Option<String>,
    /// The decoupled block this level was tested on (0 when the plant is solved whole).
    pub block: usize,
}

/// A certified H∞ controller.
#[derive(Debug, Clone)]
pub struct HinfDesign {
    /// The controller `u = K y` in the user's signals.
    pub controller: StateSpace,
    /// The delivered γ: the level certified for [`Self::controller`].
    pub gamma: f64,
    /// γ_opt to `gamma_rel_tol` or, for a singular problem, the infimum approached (see
    /// [`HinfCertificate::gamma_opt_kind`]).
    pub gamma_opt: f64,
    /// The closed-loop H∞ norm of the H2 controller (an upper bound of γ_opt), when the H2
    /// problem could be solved.
    pub h2_norm: Option<f64>,
    /// Every γ tested, in order (search, then delivery; for the regularisation, the index of
    /// the ε in [`GammaStep::block`]).
    pub steps: Vec<GammaStep>,
    /// For the regularisation: `(ε, γ_opt(ε))` along the descent in ε, largest ε first.
    pub epsilon_path: Vec<(formats::Regularization, f64)>,
    /// The certificate.
    pub certificate: HinfCertificate,
}

/// Most levels one search may test (a bisection over 24 decades to 1e-14 needs about 60).
const MAX_LEVELS: usize = 200;

/// Relative margin above the H2 controller's certified norm at which the search starts: a
/// level strictly above a norm that a controller attains is feasible.
const H2_START_MARGIN: f64 = 1e-6;

/// Relative tolerance of the H2 controller's closed-loop norm: only its upper bound is used
/// (as the first level and as a level proven feasible), so it need not be tight.
const H2_NORM_REL_TOL: f64 = 1e-3;

/// First level without an H2 bound or a `gamma_range`, as a multiple of
/// `max(D11 bound, 0.1)`; the search goes up from there.
const FALLBACK_START: f64 = 10.0;

/// Synthesises a certified H∞ controller for `P` with `nmeas` measurements and `ncon`
/// controls (the last ones), like `hinfsyn(P, nmeas, ncon)`.
///
/// The method is `options.method`; `Auto` chooses it from the plant ([`route::choose`]):
/// the Riccati γ-iteration for a regular plant, the ε-regularisation ([`regularize`]) for a
/// singular one (D12 or D21 rank deficient, or A3/A4 failing), and the LMIs
/// ([`lmi_route`]) when that does not deliver (up to [`route::LMI_FALLBACK_MAX_STATES`]
/// states). Every route certifies its controller on `P` itself. A plant that fails A1 is
/// refused by every route, naming the mode. When every method `Auto` tries fails, the error
/// is the first one's (the method the plant called for).
pub fn synthesize(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    options: &HinfOptions,
) -> Result<HinfDesign, HinfError> {
    validate(options)?;
    let partition = partition(plant, nmeas, ncon)?;
    assumptions::check_a1(&scaling::balance_states(&partition).plant)?;
    let choice = route::choose(&partition, options.method);
    let run = |method: HinfMethod| match method {
        HinfMethod::Lmi => lmi_route::synthesize(plant, nmeas, ncon, options),
        HinfMethod::Regularized => regularize::synthesize(plant, nmeas, ncon, options),
        HinfMethod::Riccati | HinfMethod::Auto => synthesize_riccati(plant, nmeas, ncon, options),
    };
    let mut reason = choice.reason;
    let mut method = choice.method;
    let mut outcome = run(method);
    let mut first_error = None;
    if options.method == HinfMethod::Auto {
        while let Err(e) = &outcome
            && let Some(next) = route::fallback(method, e, plant.nstates())
        {
            reason = format!(
                "{reason}; {} did not deliver ({e}), so {}",
                method.name(),
                next.name()
            );
            first_error.get_or_insert_with(|| e.clone());
            method = next;
            outcome = run(method);
        }
    }
    let outcome = match (outcome, first_error) {
        (Err(_), Some(first)) => Err(first),
        (outcome, _) => outcome,
    };
    outcome.map(|mut design| {
        design.certificate.method_reason = reason;
        design
    })
}

/// `P` split as `hinfsyn(P, nmeas, ncon)` does.
fn partition(plant: &StateSpace, nmeas: usize, ncon: usize) -> Result<Partition, HinfError> {
    Partition::of(plant, nmeas, ncon).map_err(|e| HinfError::Partition {
        detail: e.to_string(),
    })
}

/// The H∞ synthesis by γ-iteration on the Riccati equations (the regular case).
///
/// A plant that is exactly the direct sum of decoupled generalized plants
/// ([`lti::blocks::plant_blocks`], found from the zero pattern, e.g. two identical joints
/// with diagonal weights) is solved block by block, identical blocks once: γ_opt is the
/// largest of the blocks' and the controller is block diagonal. The certificate is computed
/// on the whole plant all the same. Where the block route does not deliver, the whole plant
/// is solved.
fn synthesize_riccati(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    options: &HinfOptions,
) -> Result<HinfDesign, HinfError> {
    if let Some(blocks) = lti::blocks::plant_blocks(plant, nmeas, ncon)
        && let Some(design) = synthesize_blocks(plant, nmeas, ncon, &blocks, options)?
    {
        return Ok(design);
    }
    // Balanced coordinates first; the user's own where they do not deliver (measured: on the
    // vertex plants of the paper's LPV weights (49), balancing moves the near-integrator
    // clusters of the Hamiltonians so that 9 of 16 vertex syntheses fail, against 5 without).
    let balanced = synthesize_whole(&Prepared::new(plant, nmeas, ncon, true)?, options);
    match balanced {
        Ok(design) => Ok(design),
        Err(
            e @ (HinfError::Infeasible { .. } | HinfError::Certificate { .. } | HinfError::Numerical { .. }),
        ) => synthesize_whole(&Prepared::new(plant, nmeas, ncon, false)?, options).map_err(|_| e),
        Err(e) => Err(e),
    }
}

/// A generalized plant made ready for the γ search: partitioned, balanced, normalised, with
/// its assumptions checked, its H2 solution and its scale.
struct Prepared<'a> {
    plant: &'a StateSpace,
    nmeas: usize,
    ncon: usize,
    normalized: Normalized,
    /// The H2 solution and its controller's closed-loop norm.
    h2: Option<(h2::H2, lti::HinfNorm)>,
    scale: Option<f64>,
    /// Which decoupled block this is (0 for a whole plant).
    block: usize,
}

impl<'a> Prepared<'a> {
    /// Prepares `plant`, in balanced state coordinates or (`balance = false`) in the user's.
    /// A1 is always tested on the balanced plant, where the Hautus tests are best scaled.
    fn new(plant: &'a StateSpace, nmeas: usize, ncon: usize, balance: bool) -> Result<Self, HinfError> {
        Self::with_a1(plant, nmeas, ncon, balance, true)
    }

    /// [`Self::new`], with `check_a1 = false` for a plant whose A, B2, C2 are those of a
    /// plant that passed A1 already (the regularised plants: the Hautus tests at a
    /// near-integrator depend on the balancing, which the ε-terms change).
    fn with_a1(
        plant: &'a StateSpace,
        nmeas: usize,
        ncon: usize,
        balance: bool,
        check_a1: bool,
    ) -> Result<Self, HinfError> {
        let partition = partition(plant, nmeas, ncon)?;
        let balanced = scaling::balance_states(&partition);
        if check_a1 {
            assumptions::check_a1(&balanced.plant)?;
        }
        let coordinates = if balance { &balanced.plant } else { &partition };
        let normalized = normalize::normalize(coordinates)?;
        assumptions::check_a3_a4(&normalized.plant)?;
        let mut prepared = Self {
            plant,
            nmeas,
            ncon,
            normalized,
            h2: None,
            scale: None,
            block: 0,
        };
        prepared.h2 = h2::h2(&prepared.normalized.plant).ok().and_then(|h| {
            let norm = prepared.norm_of(&h.controller)?;
            Some((h, norm))
        });
        prepared.scale = plant_scale(&partition, prepared.h2_norm());
        Ok(prepared)
    }

    /// The H2 controller's certified closed-loop norm.
    fn h2_norm(&self) -> Option<f64> {
        self.h2.as_ref().map(|(_, n)| n.upper)
    }

    /// `‖P ⋆ K‖∞` of a controller of the normalised plant, when it stabilises `P`.
    fn norm_of(&self, k: &StateSpace) -> Option<lti::HinfNorm> {
        let k = central::to_user_coordinates(k, &self.normalized).ok()?;
        let closed = lft_lower(self.plant, &k, self.nmeas, self.ncon).ok()?;
        let options = HinfNormOptions {
            rel_tol: H2_NORM_REL_TOL,
            ..Default::default()
        };
        hinf_norm(&closed, options).ok()
    }

    /// The γ search on this plant, its levels recorded with this block's index.
    fn search(
        &self,
        options: &HinfOptions,
        steps: &mut Vec<GammaStep>,
    ) -> Result<Result<Bracketed, String>, HinfError> {
        let first = steps.len();
        let search = search_gamma_opt(
            &self.normalized.plant,
            options,
            self.h2.as_ref().map(|(h, n)| (&h.pair, n.upper)),
            self.scale,
            steps,
        );
        for s in &mut steps[first..] {
            s.block = self.block;
        }
        search
    }

    /// The central controller at γ in the user's signals, with the Riccati pair it was built
    /// from; `Err` says why there is none.
    fn central_at(
        &self,
        gamma: f64,
        steps: &mut Vec<GammaStep>,
    ) -> Result<(StateSpace, RiccatiPair), String> {
        let pair = test_level(&self.normalized.plant, gamma, self.h2_norm(), steps);
        if let Some(s) = steps.last_mut() {
            s.block = self.block;
        }
        let pair = pair.map_err(|e| e.to_string())?;
        central::central_controller(&self.normalized.plant, &pair)
            .and_then(|k| central::to_user_coordinates(&k, &self.normalized))
            .map(|k| (k, pair))
            .map_err(|e| e.to_string())
    }
}

/// The γ of the `k`-th delivery attempt: `γ_opt (1 + backoff · 2ᵏ)`.
fn delivery_level(gamma_opt: f64, options: &HinfOptions, k: u32) -> f64 {
    gamma_opt * (1.0 + options.gamma_backoff * f64::from(1u32 << k.min(30)))
}

/// Synthesis on the whole plant (see [`synthesize`]).
fn synthesize_whole(p: &Prepared<'_>, options: &HinfOptions) -> Result<HinfDesign, HinfError> {
    let (plant, nmeas, ncon) = (p.plant, p.nmeas, p.ncon);
    let h2_norm = p.h2_norm();
    let mut steps = Vec::new();
    let search = p.search(options, &mut steps)?;

    let mut last = match &search {
        Ok(_) => String::new(),
        Err(why) => why.clone(),
    };
    if let Ok(bracketed) = &search {
        let gamma_opt = bracketed.gamma_opt;
        for k in 0..=options.max_raises {
            let gamma = delivery_level(gamma_opt, options, k);
            let checked = p.central_at(gamma, &mut steps).and_then(|(k, pair)| {
                certify(
                    plant,
                    nmeas,
                    ncon,
                    &k,
                    gamma,
                    &Provenance::riccati(ControllerRoute::Central, &pair),
                    bracketed,
                    options.norm_rel_tol,
                )
                .map(|c| (k, c))
            });
            match checked {
                Ok((controller, certificate)) => {
                    return Ok(HinfDesign {
                        controller,
                        gamma,
                        gamma_opt,
                        h2_norm,
                        steps,
                        epsilon_path: Vec::new(),
                        certificate,
                    });
                }
                Err(reason) => {
                    if let Some(step) = steps.last_mut() {
                        step.rejected = Some(reason.clone());
                    }
                    last = reason;
                }
            }
        }
    }
    // No central controller: the H2 controller, certified at its own norm.
    if let Some((h, norm)) = &p.h2
        && let Ok(k) = central::to_user_coordinates(&h.controller, &p.normalized)
    {
        let floor = p.scale.map_or(0.0, |s| s * GAMMA_FLOOR_REL);
        let gamma = norm.value.max(floor) * (1.0 + options.gamma_backoff);
        let fallback = Bracketed {
            gamma_opt: search.as_ref().map_or(gamma, |b| b.gamma_opt),
            gamma_lower: search.as_ref().map_or(0.0, |b| b.gamma_lower),
            gamma_lower_reason: search.as_ref().map_or_else(
                |_| LowerReason::Zero.to_string(),
                |b| b.gamma_lower_reason.clone(),
            ),
            gamma_opt_is_zero: false,
        };
        match certify(
            plant,
            nmeas,
            ncon,
            &k,
            gamma,
            &Provenance::riccati(ControllerRoute::H2, &h.pair),
            &fallback,
            options.norm_rel_tol,
        ) {
            Ok(certificate) => {
                return Ok(HinfDesign {
                    controller: k,
                    gamma,
                    gamma_opt: fallback.gamma_opt,
                    h2_norm,
                    steps,
                    epsilon_path: Vec::new(),
                    certificate,
                });
            }
            Err(reason) => last = format!("{last}; the H2 controller at γ = {gamma:.3e}: {reason}"),
        }
    }
    match search {
        Ok(b) => Err(HinfError::Certificate {
            gamma_opt: b.gamma_opt,
            gamma: steps.last().map_or(b.gamma_opt, |s| s.gamma),
            reason: last,
        }),
        Err(reason) => Err(HinfError::Infeasible {
            gamma_max: steps.iter().map(|s| s.gamma).fold(0.0, f64::max),
            reason,
            exhausted: true,
        }),
    }
}

/// Synthesis block by block (see [`synthesize`]); `Ok(None)` when the block route does not
/// deliver (or a block fails an assumption) and the whole plant should be solved instead.
fn synthesize_blocks(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    blocks: &[lti::blocks::PlantBlock],
    options: &HinfOptions,
) -> Result<Option<HinfDesign>, HinfError> {
    // One representative per class of identical blocks.
    let mut representative: Vec<usize> = Vec::with_capacity(blocks.len());
    for (i, b) in blocks.iter().enumerate() {
        let same = (0..i).find(|&j| {
            representative[j] == j
                && blocks[j].nmeas == b.nmeas
                && blocks[j].ncon == b.ncon
                && lti::blocks::identical(&blocks[j].plant, &b.plant)
        });
        representative.push(same.unwrap_or(i));
    }
    let mut prepared = Vec::new();
    for (i, b) in blocks.iter().enumerate() {
        if representative[i] == i {
            // A block that fails an assumption: the whole plant says which, in its own signals.
            let Ok(mut p) = Prepared::new(&b.plant, b.nmeas, b.ncon, true) else {
                return Ok(None);
            };
            p.block = i;
            prepared.push(p);
        }
    }
    let mut steps = Vec::new();
    let mut searched = Vec::with_capacity(prepared.len());
    for p in &prepared {
        match p.search(options, &mut steps)? {
            Ok(b) => searched.push(b),
            Err(_) => return Ok(None),
        }
    }
    // γ_opt of a direct sum is the largest of its blocks'; so is the best lower bound.
    let argmax = |key: &dyn Fn(&Bracketed) -> f64| {
        (0..searched.len())
            .max_by(|&i, &j| key(&searched[i]).total_cmp(&key(&searched[j])))
            .unwrap_or(0)
    };
    let worst = argmax(&|b| b.gamma_opt);
    let lower = argmax(&|b| b.gamma_lower);
    let bracketed = Bracketed {
        gamma_opt: searched[worst].gamma_opt,
        gamma_lower: searched[lower].gamma_lower,
        gamma_lower_reason: format!(
            "{} (decoupled block {} of {})",
            searched[lower].gamma_lower_reason,
            prepared[lower].block + 1,
            blocks.len()
        ),
        gamma_opt_is_zero: searched.iter().all(|b| b.gamma_opt_is_zero),
    };
    let h2_norm = prepared
        .iter()
        .map(Prepared::h2_norm)
        .try_fold(0.0f64, |m, n| n.map(|n| m.max(n)));
    let gamma_opt = bracketed.gamma_opt;
    for k in 0..=options.max_raises {
        let gamma = delivery_level(gamma_opt, options, k);
        let mut controllers = Vec::with_capacity(prepared.len());
        for p in &prepared {
            match p.central_at(gamma, &mut steps) {
                Ok(c) => controllers.push(c),
                Err(_) => break,
            }
        }
        if controllers.len() < prepared.len() {
            continue;
        }
        let per_block: Vec<StateSpace> = representative
            .iter()
            .map(|&r| {
                let d = prepared.iter().position(|p| p.block == r).unwrap_or(0);
                controllers[d].0.clone()
            })
            .collect();
        let Ok(controller) = lti::blocks::assemble_controller(blocks, &per_block, nmeas, ncon) else {
            return Ok(None);
        };
        match certify(
            plant,
            nmeas,
            ncon,
            &controller,
            gamma,
            &Provenance::riccati(ControllerRoute::Central, &controllers[worst].1),
            &bracketed,
            options.norm_rel_tol,
        ) {
            Ok(certificate) => {
                return Ok(Some(HinfDesign {
                    controller,
                    gamma,
                    gamma_opt,
                    h2_norm,
                    steps,
                    epsilon_path: Vec::new(),
                    certificate,
                }));
            }
            Err(reason) => {
                if let Some(step) = steps.last_mut() {
                    step.rejected = Some(reason);
                }
            }
        }
    }
    Ok(None)
}
