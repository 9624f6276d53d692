//! Step 2, the γ search: the centring test just above the vertex bound, which settles γ_lmi
//! when it holds; otherwise the γ LMI problem minimised, its γ confirmed by a centring test,
//! then narrowed by bisection on centring tests, each posed in the coordinates of the last
//! feasible centre.

use lti::interconnect::Partition;

use super::centre::{Centred, MARGIN_FLOOR, centre};
use super::lmi::{self, Coordinates, Gamma, Variables};
use super::{LpvError, LpvOptions, Progress};
use crate::sdp::{Problem, SdpReport, SdpStatus, Solution};

/// Levels above the minimised γ tried when it is not confirmed strictly feasible, each
/// stepping the relative distance up twice as far as the one before.
const CONFIRM_ATTEMPTS: u32 = 20;

/// Halvings of γ the LMI-only narrowing tries below the confirmed γ before it calls the
/// problem badly posed.
const LOWER_HALVINGS: usize = 20;

/// γ_lmi and the γ problem it came from.
pub(crate) struct GammaLmi {
    /// γ_lmi in scaled units (the user's γ_lmi is this times γ₀).
    pub gamma_scaled: f64,
    /// The level below it that the centring tests called infeasible, when the narrowing
    /// found one from the LMIs alone (scaled units; `None` when it started from the vertex
    /// bound or the confirmed level was already there).
    pub infeasible_scaled: Option<f64>,
    /// Number of LMIs of the γ problem, 2^(l+1) + 1 (without the bounds on R and S).
    pub lmi_count: usize,
    /// The γ problem as solved; `None` when the test just above the vertex bound confirmed
    /// that level, so that the minimisation was not needed.
    pub report: Option<SdpReport>,
}

/// Step 2 of the module documentation of [`super`] on the scaled vertex plants `parts`,
/// whose performance channels are scaled by `gamma_scale` (γ₀); `gamma_vertex_max` is the
/// largest vertex Riccati γ_opt in the user's units, a lower bound (0: none).
pub(crate) fn gamma_lmi(
    parts: &[Partition],
    gamma_scale: f64,
    gamma_vertex_max: f64,
    options: &LpvOptions,
    progress: Progress<'_>,
) -> Result<GammaLmi, LpvError> {
    let lmi_count = 2 * parts.len() + 1;
    let vertex_bound = vertex_bound(gamma_scale, gamma_vertex_max, options);
    // Confirmation starts just above the vertex bound unless the minimised γ is above it.
    // When the test there holds, no lower level is feasible (the bound) and the minimisation
    // could only have found a γ at or below it: it is not solved.
    let early = match confirmation_start(gamma_scale, gamma_vertex_max, options) {
        Some(level) => {
            progress("γ: the centring test just above the vertex bound");
            Some((level, centre(parts, level, &Coordinates::identity(), options)?))
        }
        None => None,
    };
    let (first_level, minimised, report) = match early {
        Some((level, ref test)) if test.margin > MARGIN_FLOOR => (level, None, None),
        _ => {
            progress(&format!("γ LMI problem: {lmi_count} LMIs"));
            let Minimised { gamma, solved, .. } = minimise(parts, options)?;
            if !solved.report.status.is_solved() {
                return Err(infeasible(&solved.report, gamma_scale, gamma_vertex_max));
            }
            let minimised = solved.scalar(gamma);
            let first_level = match vertex_bound {
                Some(lower) => minimised.max(lower * (1.0 + options.gamma_rel_tol)),
                None => minimised,
            };
            (first_level, Some(minimised), Some(solved.report))
        }
    };
    let (confirmed_level, confirmed) = confirm(parts, first_level, minimised, gamma_scale, options, early)?;
    // Narrowing from the vertex bound, or from a level the LMI tests call infeasible.
    progress("narrowing γ by centring tests");
    let mut narrowing = Narrowing::new(parts, confirmed, gamma_scale, options);
    let (lower, upper) = match vertex_bound {
        Some(lower) => (lower, confirmed_level),
        None => narrowing.lower_end(confirmed_level)?,
    };
    let (infeasible, gamma_scaled) = if upper > lower {
        narrowing.bisect(lower, upper)?
    } else {
        (lower, confirmed_level)
    };
    Ok(GammaLmi {
        gamma_scaled,
        infeasible_scaled: vertex_bound.is_none().then_some(infeasible),
        lmi_count,
        report,
    })
}

/// The vertex bound in scaled units (1 unless lpv.gamma_scale sets another γ₀), when it is
/// used: no level below it is feasible.
fn vertex_bound(gamma_scale: f64, gamma_vertex_max: f64, options: &LpvOptions) -> Option<f64> {
    (options.vertex_lower_bound && gamma_vertex_max > 0.0).then(|| gamma_vertex_max / gamma_scale)
}

/// The level (scaled) where confirmation starts unless the minimised γ is above it: just
/// above the vertex bound, when it is used. It is also γ_lmi whenever the test there
/// confirms it (the narrowing then has nothing left to narrow), which lets the caller start
/// the delivery's centring at this level's back-off before γ_lmi is known.
pub(crate) fn confirmation_start(
    gamma_scale: f64,
    gamma_vertex_max: f64,
    options: &LpvOptions,
) -> Option<f64> {
    vertex_bound(gamma_scale, gamma_vertex_max, options).map(|lower| lower * (1.0 + options.gamma_rel_tol))
}

/// The γ problem as solved.
pub(super) struct Minimised {
    /// The variable γ.
    gamma: crate::sdp::ScalarVar,
    /// Number of LMIs without the bounds on R and S.
    pub lmi_count: usize,
    /// The solver's answer.
    pub solved: Solution,
}

/// Minimises γ + ε (tr R + tr S) subject to the vertex LMIs, the coupling LMI and
/// R, S ⪯ β I, in the plant's coordinates.
pub(super) fn minimise(parts: &[Partition], options: &LpvOptions) -> Result<Minimised, LpvError> {
    let n = parts[0].a.nrows();
    let mut problem = Problem::new();
    // R, S, then γ: the order of the coordinates is the order the solver sees.
    let (r, s) = (problem.sym(n), problem.sym(n));
    let gamma = problem.scalar();
    let vars = Variables {
        r,
        s,
        gamma: Gamma::Variable(gamma),
        margin: None,
    };
    let plain = Coordinates::identity();
    for (k, p) in parts.iter().enumerate() {
        lmi::add_vertex_lmis(&mut problem, k, p, &plain, &vars)?;
    }
    lmi::add_coupling_lmi(&mut problem, n, &plain, &vars)?;
    let lmi_count = problem.lmi_count();
    lmi::add_bound(&mut problem, "R", vars.r, options.variable_bound)?;
    lmi::add_bound(&mut problem, "S", vars.s, options.variable_bound)?;
    problem.minimize_scalar(gamma, 1.0);
    problem.minimize_trace(vars.r, options.trace_weight);
    problem.minimize_trace(vars.s, options.trace_weight);
    let solved = problem.solve(&options.sdp)?;
    Ok(Minimised {
        gamma,
        lmi_count,
        solved,
    })
}

/// The error of a γ problem the solver did not solve, with what to try.
fn infeasible(report: &SdpReport, gamma_scale: f64, gamma_vertex_max: f64) -> LpvError {
    LpvError::Infeasible {
        status: report.status,
        iterations: report.iterations,
        gamma_scale,
        bound_note: if gamma_vertex_max > 0.0 {
            ""
        } else {
            "; no vertex gave a Riccati γ_opt, so γ₀ is not a bound"
        },
        hint: match report.status {
            SdpStatus::Infeasible => {
                "no single quadratic Lyapunov function covers the polytope; make it smaller (fewer scheduling parameters or a smaller PSM box margin, or vertices closer together) or relax the weights"
            }
            SdpStatus::IterationLimit => "raise lpv.sdp.max_iter",
            _ => {
                "the solver failed numerically; the weights are likely too far apart for double precision (see `inspect DESIGN.ron`), or set lpv.gamma_scale near the expected γ"
            }
        },
    }
}

/// The minimised γ is feasible only to the solver's accuracy: confirms `first_level` (the
/// minimised γ, or the smallest level above the vertex bound when that is higher) or, failing
/// that, the levels above it by the centring test; `early` is a test already run at some
/// level, used if that is the first level tried. Returns the confirmed scaled level and its
/// centre.
fn confirm(
    parts: &[Partition],
    first_level: f64,
    minimised: Option<f64>,
    gamma_scale: f64,
    options: &LpvOptions,
    mut early: Option<(f64, Centred)>,
) -> Result<(f64, Centred), LpvError> {
    let mut level = first_level;
    let mut attempts = 0;
    loop {
        let c = match early.take() {
            Some((tested, c)) if tested == level => c,
            _ => centre(parts, level, &Coordinates::identity(), options)?,
        };
        if c.margin > MARGIN_FLOOR {
            return Ok((level, c));
        }
        attempts += 1;
        if attempts > CONFIRM_ATTEMPTS {
            return Err(LpvError::Unconfirmed {
                first_level: first_level * gamma_scale,
                minimised: minimised.map_or(f64::NAN, |m| m * gamma_scale),
                attempts: CONFIRM_ATTEMPTS,
            });
        }
        level *= 1.0 + options.gamma_rel_tol * f64::from(1u32 << attempts.min(CONFIRM_ATTEMPTS));
    }
}

/// Relative step below the minimised γ where the LMI-only narrowing looks for an
/// infeasible level.
const LOWER_STEP: f64 = 1e-2;

/// Feasibility tests of γ levels by centring, each posed in the [`Coordinates`] of the last
/// feasible centre.
///
/// Near the optimum R and S grow large in some directions (entries of 1e6 beside margins
/// of 1e-6 on the paper's MB-PD/H∞ plant), beyond what the solver resolves in the plant's
/// coordinates: it then calls feasible levels infeasible. In the coordinates of the last
/// feasible centre that centre is R̃ = S̃ = I: the same LMIs, exactly, with well-scaled data.
/// A level counts as infeasible only when it fails in those coordinates and in the plant's
/// own.
struct Narrowing<'a> {
    scaled_parts: &'a [Partition],
    /// γ₀, for messages in the user's units.
    gamma_scale: f64,
    options: &'a LpvOptions,
    around: Option<Coordinates>,
}

impl<'a> Narrowing<'a> {
    fn new(
        scaled_parts: &'a [Partition],
        feasible: Centred,
        gamma_scale: f64,
        options: &'a LpvOptions,
    ) -> Self {
        Self {
            scaled_parts,
            gamma_scale,
            options,
            around: feasible.recentred,
        }
    }

    /// Whether the LMIs hold strictly at the scaled level γ (margin above [`MARGIN_FLOOR`]).
    fn feasible(&mut self, gamma_scaled: f64) -> Result<bool, LpvError> {
        let plain = Coordinates::identity();
        let mut test = centre(
            self.scaled_parts,
            gamma_scaled,
            self.around.as_ref().unwrap_or(&plain),
            self.options,
        )?;
        if !(test.margin > MARGIN_FLOOR) && self.around.is_some() {
            test = centre(self.scaled_parts, gamma_scaled, &plain, self.options)?;
        }
        let feasible = test.margin > MARGIN_FLOOR;
        if feasible && test.recentred.is_some() {
            self.around = test.recentred;
        }
        Ok(feasible)
    }

    /// A level below `upper` (feasible) that the tests call infeasible, from LMI tests alone:
    /// [`LOWER_STEP`] below it, then down by halves ([`LOWER_HALVINGS`] at most). Returns (lower, upper), upper lowered to
    /// any level found feasible on the way.
    fn lower_end(&mut self, upper: f64) -> Result<(f64, f64), LpvError> {
        let mut hi = upper;
        let mut lo = upper * (1.0 - LOWER_STEP);
        for _ in 0..LOWER_HALVINGS {
            if !self.feasible(lo)? {
                return Ok((lo, hi));
            }
            hi = lo;
            lo *= 0.5;
        }
        Err(LpvError::AllFeasible {
            lowest: hi * self.gamma_scale,
            confirmed: upper * self.gamma_scale,
        })
    }

    /// Narrows [lower, upper] (scaled γ, upper feasible) by bisection until
    /// upper/lower − 1 ≤ rel_tol: the γ minimisation alone stops early on near-singular R, S.
    /// Returns the narrowed (lower, upper).
    fn bisect(&mut self, lower: f64, upper: f64) -> Result<(f64, f64), LpvError> {
        let (mut lo, mut hi) = (lower, upper);
        while hi / lo - 1.0 > self.options.gamma_rel_tol {
            let mid = 0.5 * (lo + hi);
            if self.feasible(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok((lo, hi))
    }
}
