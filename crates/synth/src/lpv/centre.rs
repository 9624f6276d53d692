//! Centring: the point furthest inside the feasible set of the LMIs at a fixed γ, and the
//! feasibility test it gives.

use faer::Mat;
use lti::interconnect::Partition;

use super::lmi::{self, Coordinates, Gamma, Variables};
use super::{LpvError, LpvOptions};
use crate::sdp::{Problem, SdpReport};

/// The LMIs added after the synthesis LMIs: the bounds on R and S.
const BOUND_LMIS: usize = 2;

/// The cap t ≤ 1 on the margin, which keeps the centring problem bounded.
const MARGIN_CAP: f64 = 1.0;

/// Smallest centring margin (scaled problem) that counts as strict feasibility.
pub(crate) const MARGIN_FLOOR: f64 = 1e-9;

/// R, S at the centre of the feasible set at one level, and the margin t.
pub(crate) struct Centred {
    /// R in the plant's coordinates.
    pub r: Mat<f64>,
    /// S in the plant's coordinates.
    pub s: Mat<f64>,
    /// The coordinates in which this centre is R̃ = S̃ = I (`None` unless R̃, S̃ ≻ 0).
    pub recentred: Option<Coordinates>,
    /// The margin achieved (NaN unless the solver returned a solution).
    pub margin: f64,
    /// What the solver did.
    pub report: SdpReport,
}

/// Maximises the margin t with which every LMI, posed in `coordinates`, holds at a fixed
/// scaled γ (t ≤ 1; R̃, S̃ bounded): the point furthest inside the feasible set, and a
/// feasibility test (t > 0). R and S are returned in the plant's coordinates.
pub(crate) fn centre(
    scaled_parts: &[Partition],
    gamma_scaled: f64,
    coordinates: &Coordinates,
    options: &LpvOptions,
) -> Result<Centred, LpvError> {
    let n = scaled_parts[0].a.nrows();
    let mut problem = Problem::new();
    let t = problem.scalar();
    let vars = Variables {
        r: problem.sym(n),
        s: problem.sym(n),
        gamma: Gamma::Fixed(gamma_scaled),
        margin: Some(t),
    };
    for (k, p) in scaled_parts.iter().enumerate() {
        lmi::add_vertex_lmis(&mut problem, k, p, coordinates, &vars)?;
    }
    lmi::add_coupling_lmi(&mut problem, n, coordinates, &vars)?;
    let bound = if coordinates.is_identity() {
        options.variable_bound
    } else {
        COORDINATE_BOUND
    };
    lmi::add_bound(&mut problem, "R", vars.r, bound)?;
    lmi::add_bound(&mut problem, "S", vars.s, bound)?;
    problem.upper_bound(t, MARGIN_CAP);
    problem.minimize_scalar(t, -1.0);
    problem.minimize_trace(vars.r, options.trace_weight);
    problem.minimize_trace(vars.s, options.trace_weight);
    let solved = problem.solve(&options.sdp)?;
    // The margin actually achieved: the smallest eigenvalue over the LMIs without t.
    let stated = solved.scalar(t);
    let actual = solved
        .report
        .lmis
        .iter()
        .take(problem.lmi_count() - BOUND_LMIS)
        .map(|l| l.min_eigenvalue + stated)
        .fold(f64::INFINITY, f64::min);
    let (r_tilde, s_tilde) = (solved.sym(vars.r), solved.sym(vars.s));
    let recentred = coordinates.recentred(&r_tilde, &s_tilde);
    let (r, s) = coordinates.original(r_tilde, s_tilde);
    Ok(Centred {
        r,
        s,
        recentred,
        margin: if solved.report.status.is_solved() {
            actual
        } else {
            f64::NAN
        },
        report: solved.report,
    })
}

/// β of R̃, S̃ ⪯ β I in the coordinates of an earlier centre (where that centre is
/// R̃ = S̃ = I): each narrowing step may grow R and S a hundredfold along any direction, and
/// no more, which keeps the data the solver sees well scaled.
const COORDINATE_BOUND: f64 = 1e2;
