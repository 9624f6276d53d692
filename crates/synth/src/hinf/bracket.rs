//! The γ bracket as a small state machine: it proposes the next level to test, takes the
//! outcome of the test there, and stops when `γ_hi/γ_lo − 1 ≤ rel_tol`.
//!
//! The lower end is always something that proves infeasibility: a rigorous bound (the D11
//! (Parrott) bound, a coupling bound `√ρ(X∞Y∞)`, the floor below which γ_opt counts as 0),
//! a level whose test failed for a reason that is not numerical, or the user's
//! `gamma_range`. The upper end is a level whose Riccati test passed. A level whose Riccati
//! equations could not be solved to accuracy is *undecided*: it moves neither end, and the
//! search looks below it (it becomes the ceiling of the next bisection steps).
//!
//! Narrowing: where an infeasible level with a coupling margin `f(γ) = ln(ρ(X∞Y∞)/γ²)` and the
//! feasible end are known, γ_opt is where `f` crosses zero, a smooth function nearly linear
//! in `log γ`: the next level is the regula-falsi point in `log γ` (Illinois variant, so both
//! ends move), kept `rel_tol/2` inside the bracket. Otherwise, or after
//! [`MAX_SLOW_STEPS`] steps in a row that did not halve the bracket, it is the geometric
//! midpoint. Every feasible level also raises the lower end without a test: `X∞` and `Y∞`
//! do not increase with γ, so no `γ' ≤ √ρ(X∞(γ)Y∞(γ))` passes the coupling test.

use std::fmt;

use super::options::{BOUND_INSET, MAX_SLOW_STEPS, UPWARD_SEARCH_SPAN, UPWARD_STEP};

/// What the Riccati test at one level said.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Every condition holds; `margin = ln(ρ(X∞Y∞)/γ²) < 0`.
    Feasible {
        /// The coupling margin.
        margin: f64,
    },
    /// The level is not achievable; `margin` when only the coupling condition failed.
    Infeasible {
        /// The coupling margin `ln(ρ(X∞Y∞)/γ²) ≥ 0`, when both Riccati equations were solved.
        margin: Option<f64>,
    },
    /// The Riccati equations could not be solved to accuracy at this level.
    Undecided,
}

/// What proves the lower end of the bracket.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LowerReason {
    /// Nothing yet: the lower end is 0.
    Zero,
    /// The D11 (Parrott) bound `max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ])`.
    D11Bound,
    /// `√ρ(X∞Y∞)` of the Riccati solutions at a feasible level (or of the H2 solutions).
    Coupling,
    /// The test at the lower end itself failed.
    Tested,
    /// The lower end of the user's `gamma_range` (an assumption, not a proof).
    Range,
    /// The floor below which γ_opt counts as 0.
    Floor,
}

impl fmt::Display for LowerReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Zero => "no positive lower bound",
            Self::D11Bound => "the D11 (Parrott) bound",
            Self::Coupling => "the coupling bound √ρ(X∞Y∞) of a feasible level",
            Self::Tested => "the Riccati test fails there",
            Self::Range => "the lower end of gamma_range",
            Self::Floor => "the floor below which γ_opt counts as 0",
        })
    }
}

/// Where the search stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Next {
    /// Test this level.
    Test(f64),
    /// The bracket is narrow enough.
    Converged(Converged),
    /// No feasible level was found in the span searched upwards from the first level.
    NoFeasibleLevel {
        /// The highest level tested.
        highest: f64,
    },
}

/// The result of a converged search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Converged {
    /// γ_opt: the lowest feasible level found.
    pub gamma_opt: f64,
    /// The lower end: no level at or below it is achievable (or, for [`LowerReason::Range`],
    /// none was looked for).
    pub lower: f64,
    /// What proves `lower`.
    pub reason: LowerReason,
    /// The floor was found feasible: γ_opt is 0 to working precision.
    pub at_floor: bool,
    /// The lowest undecided level when undecided levels kept the bracket from narrowing to
    /// `rel_tol` between `lower` and it.
    pub undecided_gap: Option<f64>,
}

/// The state of the search (see the module documentation).
#[derive(Debug, Clone)]
pub struct Bracket {
    rel_tol: f64,
    floor_rel: f64,
    floor: Option<f64>,
    floor_tested: bool,
    lo: f64,
    lo_reason: LowerReason,
    lo_tested: bool,
    hi: Option<(f64, f64)>,
    below: Option<(f64, f64)>,
    undecided: Vec<f64>,
    start: f64,
    highest_tested: f64,
    upward_limit: f64,
    last_moved_hi: Option<bool>,
    halving_width: f64,
    slow_steps: u32,
}

impl Bracket {
    /// A bracket that will test `start` first, with lower end `lower` proven by `reason`.
    /// `floor_scale`, when known, fixes the floor at `floor_rel · floor_scale`; otherwise
    /// the first feasible level sets the scale. `can_go_up = false` (a user range) stops the
    /// search at `start` if it is not feasible.
    pub fn new(
        rel_tol: f64,
        floor_rel: f64,
        floor_scale: Option<f64>,
        (lower, reason): (f64, LowerReason),
        start: f64,
        can_go_up: bool,
    ) -> Self {
        Self {
            rel_tol,
            floor_rel,
            floor: floor_scale.map(|s| s * floor_rel),
            floor_tested: false,
            lo: lower,
            lo_reason: reason,
            lo_tested: false,
            hi: None,
            below: None,
            undecided: Vec::new(),
            start: start.max(lower * (1.0 + BOUND_INSET)),
            highest_tested: 0.0,
            upward_limit: if can_go_up {
                start * UPWARD_SEARCH_SPAN
            } else {
                start
            },
            last_moved_hi: None,
            halving_width: f64::INFINITY,
            slow_steps: 0,
        }
    }

    /// The current ends `(lower, upper)`; `upper` is infinite before a feasible level.
    pub fn ends(&self) -> (f64, f64) {
        (self.lo, self.hi.map_or(f64::INFINITY, |(g, _)| g))
    }

    /// The next step.
    pub fn next(&self) -> Next {
        let Some((hi, f_hi)) = self.hi else {
            let level = if self.highest_tested == 0.0 {
                self.start
            } else {
                self.highest_tested * UPWARD_STEP
            };
            return if level > self.upward_limit * (1.0 + BOUND_INSET) {
                Next::NoFeasibleLevel {
                    highest: self.highest_tested,
                }
            } else {
                Next::Test(level)
            };
        };
        let done = |undecided_gap| {
            Next::Converged(Converged {
                gamma_opt: hi,
                lower: self.lo,
                reason: self.lo_reason,
                at_floor: false,
                undecided_gap,
            })
        };
        if hi / self.lo - 1.0 <= self.rel_tol || self.floor.is_some_and(|f| hi <= f) {
            return done(None);
        }
        if let Some(floor) = self.floor
            && self.lo < floor
            && !self.floor_tested
            && floor < hi
        {
            return Next::Test(floor);
        }
        let lo = self.lo.max(self.floor.unwrap_or(0.0));
        // Undecided levels inside the bracket: first look below the lowest of them, then
        // between the highest of them and the feasible end.
        let inside = self.undecided.iter().copied().filter(|&u| u > lo && u < hi);
        let (ceiling, top) = inside.fold((f64::INFINITY, 0.0f64), |(c, t), u| (c.min(u), t.max(u)));
        if ceiling.is_finite() {
            return if ceiling / lo - 1.0 > self.rel_tol {
                Next::Test((lo * ceiling).sqrt())
            } else if hi / top - 1.0 > self.rel_tol {
                Next::Test((top * hi).sqrt())
            } else {
                done(Some(top))
            };
        }
        let inset = 0.5 * self.rel_tol;
        let next = match self.below {
            Some((gl, fl)) if self.slow_steps < MAX_SLOW_STEPS && fl > 0.0 && f_hi < 0.0 => {
                let t = fl / (fl - f_hi);
                (gl.ln() + t * (hi / gl).ln())
                    .exp()
                    .clamp(lo * (1.0 + inset), hi * (1.0 - inset))
            }
            // A lower end from a coupling bound is worth testing when there is nothing to
            // interpolate with: below a coupling-limited optimum it yields a margin.
            None if self.lo_reason == LowerReason::Coupling && !self.lo_tested => self.lo,
            _ => (lo * hi).sqrt(),
        };
        Next::Test(next)
    }

    /// Takes the outcome of the test at `gamma`.
    pub fn record(&mut self, gamma: f64, outcome: Outcome) {
        self.highest_tested = self.highest_tested.max(gamma);
        if Some(gamma) == self.floor {
            self.floor_tested = true;
        }
        if gamma == self.lo {
            self.lo_tested = true;
        }
        let before = self.ends();
        match outcome {
            Outcome::Feasible { margin } => {
                if self.hi.is_none() && self.floor.is_none() {
                    self.floor = Some(gamma * self.floor_rel);
                }
                if self.hi.is_none_or(|(hi, _)| gamma < hi) {
                    self.hi = Some((gamma, margin));
                    if self.last_moved_hi == Some(true) {
                        self.below = self.below.map(|(g, f)| (g, 0.5 * f));
                    }
                    self.last_moved_hi = Some(true);
                }
                let coupling = gamma * (0.5 * margin).exp() * (1.0 - BOUND_INSET);
                if coupling > self.lo && coupling < gamma {
                    self.raise_lower(coupling, LowerReason::Coupling);
                }
            }
            // An infeasible level above a feasible one contradicts the monotonicity of the
            // problem: rounding decided one of them, so this one is not used.
            Outcome::Infeasible { .. } if self.hi.is_some_and(|(hi, _)| gamma >= hi) => {}
            Outcome::Infeasible { margin } => {
                if gamma >= self.lo {
                    self.raise_lower(
                        gamma,
                        if Some(gamma) == self.floor {
                            LowerReason::Floor
                        } else {
                            LowerReason::Tested
                        },
                    );
                    self.lo_tested = true;
                    self.below = margin.map(|f| (gamma, f));
                    if self.last_moved_hi == Some(false) {
                        self.hi = self.hi.map(|(g, f)| (g, 0.5 * f));
                    }
                    self.last_moved_hi = Some(false);
                }
            }
            Outcome::Undecided => self.undecided.push(gamma),
        }
        let after = self.ends();
        if after.1.is_finite() {
            let width = (after.1 / after.0).ln();
            if before.1.is_infinite() || width <= 0.5 * self.halving_width {
                self.halving_width = width;
                self.slow_steps = 0;
            } else {
                self.slow_steps += 1;
            }
        }
    }

    /// The floor, once known, and whether it was found feasible.
    pub fn at_floor(&self) -> bool {
        self.floor_tested && self.hi.is_some_and(|(g, _)| Some(g) == self.floor)
    }

    fn raise_lower(&mut self, gamma: f64, reason: LowerReason) {
        if gamma >= self.lo {
            self.lo = gamma;
            self.lo_reason = reason;
            self.lo_tested = false;
        }
    }
}

/// Runs the bracket to the end with `test` as the oracle, stopping after `max_steps` tests.
/// Returns the final step ([`Next::Converged`] or [`Next::NoFeasibleLevel`]) with the floor
/// flag set, or `None` when `max_steps` ran out.
pub fn run(
    mut bracket: Bracket,
    max_steps: usize,
    mut test: impl FnMut(f64, (f64, f64)) -> Outcome,
) -> Option<Next> {
    for _ in 0..max_steps {
        match bracket.next() {
            Next::Test(gamma) => {
                let outcome = test(gamma, bracket.ends());
                bracket.record(gamma, outcome);
            }
            Next::Converged(mut c) => {
                c.at_floor = bracket.at_floor();
                return Some(Next::Converged(c));
            }
            stop @ Next::NoFeasibleLevel { .. } => return Some(stop),
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A coupling-limited problem: feasible above `opt`, margin `2 ln(opt/γ)` plus a slow
    /// drift, as `ρ(X∞Y∞)` varies slowly with γ.
    fn coupling_oracle(opt: f64) -> impl Fn(f64) -> Outcome {
        move |g: f64| {
            let margin = 2.0 * (opt / g).ln() * (1.0 + 0.1 * (g / opt).ln().tanh());
            if margin < 0.0 {
                Outcome::Feasible { margin }
            } else {
                Outcome::Infeasible { margin: Some(margin) }
            }
        }
    }

    /// A Hamiltonian-limited problem: no margin below the optimum, and a coupling bound
    /// `√ρ = opt e^(−1/2)` above it.
    fn edge_oracle(opt: f64) -> impl Fn(f64) -> Outcome {
        move |g: f64| {
            if g > opt {
                Outcome::Feasible {
                    margin: 2.0 * (opt / g).ln() - 1.0,
                }
            } else {
                Outcome::Infeasible { margin: None }
            }
        }
    }

    fn converge(bracket: Bracket, oracle: impl Fn(f64) -> Outcome) -> (Converged, usize) {
        let mut count = 0;
        let end = run(bracket, 500, |g, _| {
            count += 1;
            oracle(g)
        });
        match end {
            Some(Next::Converged(c)) => (c, count),
            other => panic!("did not converge: {other:?}"),
        }
    }

    fn plain(start: f64) -> Bracket {
        Bracket::new(1e-6, 1e-8, None, (0.0, LowerReason::Zero), start, true)
    }

    #[test]
    fn coupling_limited_optimum_converges_fast_and_brackets_it() {
        for opt in [1e-3, 0.95, 3.0, 2.3e5] {
            let (c, count) = converge(plain(opt * 50.0), coupling_oracle(opt));
            assert!(c.lower <= opt && opt <= c.gamma_opt, "{c:?}");
            assert!(c.gamma_opt / c.lower - 1.0 <= 1e-6);
            assert!(count <= 14, "{count} tests for {opt}");
        }
    }

    #[test]
    fn edge_limited_optimum_bisects() {
        let (c, count) = converge(plain(1e3), edge_oracle(7.0));
        assert!(c.lower <= 7.0 && 7.0 <= c.gamma_opt && c.gamma_opt / c.lower - 1.0 <= 1e-6);
        assert!(count <= 40, "{count}");
        assert_eq!(c.reason, LowerReason::Tested);
    }

    #[test]
    fn infeasible_start_goes_up_by_steps() {
        let (c, _) = converge(plain(1e-2), edge_oracle(30.0));
        assert!(c.lower <= 30.0 && 30.0 <= c.gamma_opt);
    }

    #[test]
    fn zero_optimum_stops_at_the_floor() {
        let scale = 4.0;
        let b = Bracket::new(1e-6, 1e-8, Some(scale), (0.0, LowerReason::Zero), scale, true);
        let (c, count) = converge(b, |_| Outcome::Feasible {
            margin: f64::NEG_INFINITY,
        });
        assert!(c.at_floor);
        assert_eq!(c.gamma_opt, scale * 1e-8);
        assert_eq!(count, 2);
    }

    #[test]
    fn optimum_just_above_the_floor_is_found() {
        let opt = 4e-8 * 1.5;
        let b = Bracket::new(1e-6, 1e-8, Some(4.0), (0.0, LowerReason::Zero), 4.0, true);
        let (c, _) = converge(b, edge_oracle(opt));
        assert!(!c.at_floor);
        assert!(c.lower <= opt && opt <= c.gamma_opt && c.gamma_opt / c.lower - 1.0 <= 1e-6);
    }

    #[test]
    fn undecided_levels_move_neither_end() {
        // Undecided in [5, 8): the search must still find the optimum at 2.
        let oracle = |g: f64| {
            if (5.0..8.0).contains(&g) {
                Outcome::Undecided
            } else {
                edge_oracle(2.0)(g)
            }
        };
        let (c, _) = converge(plain(100.0), oracle);
        assert!(
            c.lower <= 2.0 && 2.0 <= c.gamma_opt && c.gamma_opt / c.lower - 1.0 <= 1e-6,
            "{c:?}"
        );
        assert!(c.undecided_gap.is_none());
    }

    #[test]
    fn undecided_band_above_the_optimum_is_reported_as_a_gap() {
        // Everything below 8 is undecided: γ_opt stays at the lowest feasible level found.
        let oracle = |g: f64| {
            if g < 8.0 {
                Outcome::Undecided
            } else {
                edge_oracle(2.0)(g)
            }
        };
        let b = Bracket::new(1e-6, 1e-8, None, (1.0, LowerReason::D11Bound), 100.0, true);
        let (c, _) = converge(b, oracle);
        assert!(c.gamma_opt >= 8.0 && c.gamma_opt < 8.0 * (1.0 + 1e-5), "{c:?}");
        assert!(c.lower <= 2.0 && c.lower >= 1.0, "{c:?}");
        assert!(
            c.undecided_gap
                .is_some_and(|g| g < 8.0 && g > c.gamma_opt / (1.0 + 1e-5))
        );
    }

    #[test]
    fn nothing_feasible_ends_the_upward_search() {
        let end = run(plain(1.0), 100, |_, _| Outcome::Undecided);
        assert!(matches!(end, Some(Next::NoFeasibleLevel { highest }) if highest >= 1e23));
        let fixed = Bracket::new(1e-6, 1e-8, None, (0.5, LowerReason::Range), 2.0, false);
        let end = run(fixed, 100, |_, _| Outcome::Infeasible { margin: None });
        assert!(matches!(end, Some(Next::NoFeasibleLevel { highest }) if highest == 2.0));
    }

    #[test]
    fn lower_end_never_passes_the_upper_end() {
        let mut b = plain(10.0);
        b.record(10.0, Outcome::Feasible { margin: -0.5 });
        let (lo, hi) = b.ends();
        assert!(lo < hi && (lo / (10.0 * (-0.25f64).exp()) - 1.0).abs() < 1e-8);
        b.record(lo * 1.5, Outcome::Infeasible { margin: None });
        assert_eq!(b.ends(), (lo, 10.0));
    }
}
