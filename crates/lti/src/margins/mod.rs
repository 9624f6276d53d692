//! Stability margins of a loop transfer `L` (square, `p×p`) in negative feedback: the classical
//! gain and phase margins of a scalar loop (as MATLAB's `allmargin`), the balanced disk margins
//! loop at a time and the multi-loop disk margin (as `diskmargin` with skew `σ = 0`).
//!
//! The caller forms the loop (`L = G K` at the plant output, `K G` at the input). The
//! sensitivity is `S = (I + L)⁻¹` and `T = L S`.
//!
//! # Disk margins
//!
//! A balanced disk margin `α` means that the loop stays stable for every multiplicative
//! variation `f ∈ D(α) = {(1 + δ/2)/(1 − δ/2) : |δ| < α}`, a disk symmetric in gain
//! (`[(2 − α)/(2 + α), (2 + α)/(2 − α)]`) containing the phases up to `±2 atan(α/2)`. Closing
//! the loop through `f` gives `1 + L f = (1 + L)(1 − δ (S − 1/2))(1 − δ/2)⁻¹`, so
//! `α = 1/sup_ω |S(jω) − 1/2|`. With independent `δ_i` in every loop the condition becomes
//! `det(I − (S − I/2) Δ) ≠ 0` for `Δ = diag(δ_i)`, and `α = 1/sup_ω μ_Δ(S − I/2)`.
//!
//! When the nominal closed loop is unstable the margins are meaningless: the classical margins
//! are still reported with `closed_loop_stable = false`, and every disk margin is `α = 0` with
//! an undefined (NaN) frequency.
//!
//! # Method
//!
//! The frequency grid is logarithmic, [`POINTS_PER_DECADE`] points per decade from a hundredth
//! of the slowest nonzero natural frequency to a hundred times the fastest, over the poles of
//! `L` and of the closed loop, with the natural and damped frequencies of those poles added.
//! It starts above 0, so integrators (poles at `s = 0`, where `L(j0)` is infinite) need no
//! special care; a grid point that hits a pole on the imaginary axis is skipped.
//!
//! * Crossings. Every sign change of `Im L` (phase crossover) or `|L| − 1` (gain crossover)
//!   between grid points is refined by bisection to a relative width of [`ROOT_TOL`]. A sign
//!   change of `Im L` through a pole on the imaginary axis is recognised by the residual
//!   `|Im L|/|L|` left at the end of the bisection and discarded, as are the roots where
//!   `Re L > 0` (phase 0, not 180°). `ω = 0` is a phase crossover when `L(0)` is finite, real
//!   and negative; `L(0)` is taken as infinite when the state matrix of `L` is singular
//!   (`σ_min(A) ≤` [`SINGULAR_TOL`] `σ_max(A)`).
//! * Peaks. The disk-margin functions are sampled on the grid, `ω = 0` and `ω = ∞`
//!   (`S(j∞) = D_S`), and every local maximum is refined by golden-section search between its
//!   neighbours to a relative width of [`PEAK_TOL`]: the peak value is accurate to rounding,
//!   its frequency only to about `√ε` relative (the maximum is flat).
//! * Structured singular value. The upper bound `inf_D σ̄(D M D⁻¹)` over positive diagonal
//!   `D = diag(e^{x_i})` is minimised by coordinate descent with golden-section line searches
//!   in the `x_i` (`σ̄(e^X M e^{−X})` is convex in `X`, Sezginer and Overton 1990). For two
//!   loops this is a one-dimensional convex search and the bound is exactly `μ`; for more it is
//!   a valid, possibly conservative bound. The lower bound is `ρ(Q M)` for the diagonal unitary
//!   `Q` that aligns the singular vectors `u`, `v` of the scaled matrix (`q_i = v_i ū_i/|v_i u_i|`,
//!   which makes `v` an eigenvector of `Q D M D⁻¹` when the scaling is optimal and `σ̄` simple),
//!   and at least `max_i |M_ii|` (a perturbation of one loop alone).

use faer::{Mat, c64};

use crate::interconnect::feedback;
use crate::linalg::eye;
use crate::{LtiError, Matrix, StateSpace};

mod classical;
mod mu;
mod search;

pub use classical::{PHASE_RESIDUAL_TOL, SINGULAR_TOL, classical_margins};
pub use search::{GRID_EXTENSION, PEAK_TOL, POINTS_PER_DECADE, ROOT_TOL, ZERO_FREQUENCY_TOL};

use mu::{centred, mu_bounds};
use search::{frequency_grid, supremum};

/// One crossing of a SISO loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Frequency (rad/s).
    pub frequency: f64,
    /// The margin there: a gain factor for a gain margin, degrees for a phase margin.
    pub margin: f64,
}

/// Classical margins of one SISO loop (as MATLAB's `allmargin`).
#[derive(Debug, Clone, PartialEq)]
pub struct ClassicalMargins {
    /// At each phase crossover (`L(jω)` real and negative, including `ω = 0` when `L(0)` is
    /// real, negative and finite): the margin `1/|L(jω)|` as a factor (the loop gain can be
    /// multiplied by it before the closed loop reaches the stability boundary; below 1 it is
    /// a gain reduction margin). Sorted by frequency.
    pub gain_margins: Vec<Crossing>,
    /// At each gain crossover `|L(jω)| = 1`: the margin in degrees, `180° + arg L(jω)` wrapped
    /// to `(−180°, 180°]`. Sorted by frequency.
    pub phase_margins: Vec<Crossing>,
    /// Whether the nominal closed loop `1/(1 + L)` is stable (from the poles of the
    /// closed-loop realization). When it is not, the margins are meaningless.
    pub closed_loop_stable: bool,
}

impl ClassicalMargins {
    /// The gain margin closest to 1 in `|log|` (the binding one); `None` when there is no
    /// phase crossover (an infinite gain margin).
    pub fn gain_margin(&self) -> Option<Crossing> {
        smallest_by(&self.gain_margins, |c| c.margin.ln().abs())
    }

    /// The phase margin of smallest magnitude; `None` when `|L|` never crosses 1.
    pub fn phase_margin(&self) -> Option<Crossing> {
        smallest_by(&self.phase_margins, |c| c.margin.abs())
    }
}

/// A balanced disk margin (skew `σ = 0`, MATLAB `diskmargin`'s default): the loop tolerates
/// simultaneous gain and phase variations `f ∈ D(α) = {(1 + δ/2)/(1 − δ/2) : |δ| < α}`.
///
/// For an unstable nominal closed loop `alpha` is 0 and `frequency` is NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskMargin {
    /// `α = 1/sup_ω |S(jω) − 1/2|` (SISO), `f64::INFINITY` when the supremum is 0.
    pub alpha: f64,
    /// Frequency (rad/s) where the supremum is attained (`f64::INFINITY` when it is the limit
    /// at infinite frequency).
    pub frequency: f64,
    /// The gain variations tolerated, `((2 − α)/(2 + α), (2 + α)/(2 − α))`, or `(0, ∞)` for
    /// `α ≥ 2`.
    pub gain_interval: (f64, f64),
    /// The phase variation tolerated, `2 atan(α/2)` in degrees.
    pub phase_margin_deg: f64,
}

impl DiskMargin {
    /// The disk margin of size `alpha` attained at `frequency`.
    pub fn from_alpha(alpha: f64, frequency: f64) -> Self {
        let gain_interval = if alpha >= 2.0 {
            (0.0, f64::INFINITY)
        } else {
            ((2.0 - alpha) / (2.0 + alpha), (2.0 + alpha) / (2.0 - alpha))
        };
        Self {
            alpha,
            frequency,
            gain_interval,
            phase_margin_deg: 2.0 * (alpha / 2.0).atan().to_degrees(),
        }
    }

    /// The gain interval in decibels, `20 log₁₀` of each end (`(−∞, ∞)` for `α ≥ 2`).
    pub fn gain_interval_db(&self) -> (f64, f64) {
        let db = |g: f64| 20.0 * g.log10();
        (db(self.gain_interval.0), db(self.gain_interval.1))
    }

    /// The margin reported for an unstable nominal closed loop.
    fn unstable() -> Self {
        Self::from_alpha(0.0, f64::NAN)
    }
}

/// The margins of loop `channel` broken with all the other loops closed (loop at a time):
/// the scalar loop `l_i = 1/(S)_ii − 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMargins {
    /// The loop (0-based).
    pub channel: usize,
    /// Classical margins of `l_i`.
    pub classical: ClassicalMargins,
    /// Disk margin of `l_i`: `α_i = 1/sup_ω |(S − I/2)_ii|`.
    pub disk: DiskMargin,
}

/// Simultaneous (multi-loop) balanced disk margin: independent complex `δ_i` in every loop,
/// `α = 1/sup_ω μ_Δ(S − I/2)` with `Δ` diagonal complex.
///
/// The true `α` lies in `[guaranteed.alpha, alpha_upper]`. For an unstable nominal closed loop
/// both are 0 and the frequencies are NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultiloopDiskMargin {
    /// The margin from the μ upper bound (D-scaling, `inf_D σ̄(D M D⁻¹)` over positive diagonal
    /// `D`): a guaranteed margin, with the frequency where the bound peaks.
    pub guaranteed: DiskMargin,
    /// `1/sup_ω` of a μ lower bound (`ρ(Q M)` for a diagonal unitary `Q`, at least
    /// `max_i |M_ii|`): the true `α` is at most this.
    pub alpha_upper: f64,
    /// Frequency (rad/s) where the μ lower bound peaks: a perturbation of size `alpha_upper`
    /// destabilises the loop there.
    pub frequency: f64,
}

/// Loop-at-a-time margins of a square loop `L`: for each loop `i`, the classical and disk
/// margins of `l_i = 1/(S)_ii − 1`, the loop seen at channel `i` with all the other loops
/// closed. A SISO `L` gives one entry, the margins of `L` itself.
///
/// **Errors.** [`LtiError::Incompatible`] unless `L` is square and nonempty;
/// [`LtiError::IllPosed`] when `I + L(∞)` is singular; [`LtiError::ImproperLoop`] when
/// `(S)_ii(∞) = 0`; a failed eigenvalue or singular value computation.
pub fn loop_at_a_time(l: &StateSpace) -> Result<Vec<LoopMargins>, LtiError> {
    require_square(l)?;
    let s = sensitivity(l)?;
    (0..l.noutputs())
        .map(|channel| {
            let li = broken_loop(&s, channel)?;
            Ok(LoopMargins {
                channel,
                classical: classical_margins(&li)?,
                disk: disk_margin(&li)?,
            })
        })
        .collect()
}

/// Multi-loop balanced disk margin of a square loop `L`: the largest `α` such that the loop
/// stays stable for independent variations `f_i ∈ D(α)` in all loops at once, bracketed by the
/// μ upper and lower bounds of the module documentation.
///
/// **Errors.** [`LtiError::Incompatible`] unless `L` is square and nonempty;
/// [`LtiError::IllPosed`] when `I + L(∞)` is singular; a failed eigenvalue or singular value
/// computation.
pub fn multiloop_disk_margin(l: &StateSpace) -> Result<MultiloopDiskMargin, LtiError> {
    require_square(l)?;
    let closed = ClosedLoop::of(l)?;
    if !closed.stable {
        return Ok(MultiloopDiskMargin {
            guaranteed: DiskMargin::unstable(),
            alpha_upper: 0.0,
            frequency: f64::NAN,
        });
    }
    let grid = closed.grid_from_zero();
    let bounds = |w: f64| mu_bounds(&centred(&closed.sensitivity_at(w)?));
    let sampled = grid.iter().map(|&w| bounds(w)).collect::<Result<Vec<_>, _>>()?;
    let lower_values: Vec<f64> = sampled.iter().map(|b| b.lower).collect();
    let upper_values: Vec<f64> = sampled.iter().map(|b| b.upper).collect();
    let lower = |w: f64| Ok(bounds(w)?.lower);
    let upper = |w: f64| Ok(bounds(w)?.upper);
    let (mu_lower, w_lower) = supremum(&grid, &lower_values, lower)?;
    let (mut mu_upper, mut w_upper) = supremum(&grid, &upper_values, upper)?;
    // The upper bound dominates the lower one pointwise; make the suprema found agree.
    let at_lower_peak = upper(w_lower)?;
    if at_lower_peak > mu_upper {
        (mu_upper, w_upper) = (at_lower_peak, w_lower);
    }
    Ok(MultiloopDiskMargin {
        guaranteed: DiskMargin::from_alpha(1.0 / mu_upper, w_upper),
        alpha_upper: 1.0 / mu_lower,
        frequency: w_lower,
    })
}

/// The closed loop of a loop transfer: its sensitivity realization, stability and the
/// analysis grid (positive frequencies).
pub(super) struct ClosedLoop {
    pub(super) sensitivity: StateSpace,
    pub(super) stable: bool,
    pub(super) grid: Vec<f64>,
}

impl ClosedLoop {
    fn of(l: &StateSpace) -> Result<Self, LtiError> {
        let sensitivity = sensitivity(l)?;
        let closed_poles = sensitivity.poles()?;
        let stable = closed_poles.iter().all(|p| p.re < 0.0);
        let mut poles = l.poles()?;
        poles.extend(closed_poles);
        Ok(Self {
            sensitivity,
            stable,
            grid: frequency_grid(&poles),
        })
    }

    /// `0` followed by the grid.
    fn grid_from_zero(&self) -> Vec<f64> {
        std::iter::once(0.0).chain(self.grid.iter().copied()).collect()
    }

    /// `S(jω)`, with `S(j∞) = D_S`.
    fn sensitivity_at(&self, w: f64) -> Result<Mat<c64>, LtiError> {
        if w.is_infinite() {
            let d = self.sensitivity.d();
            Ok(Mat::from_fn(d.nrows(), d.ncols(), |i, j| {
                c64::new(d[(i, j)], 0.0)
            }))
        } else {
            self.sensitivity.freq_response(w)
        }
    }
}

/// Disk margin of a SISO loop.
fn disk_margin(l: &StateSpace) -> Result<DiskMargin, LtiError> {
    let closed = ClosedLoop::of(l)?;
    if !closed.stable {
        return Ok(DiskMargin::unstable());
    }
    let grid = closed.grid_from_zero();
    let distance = |w: f64| Ok((closed.sensitivity_at(w)?[(0, 0)] - 0.5).norm());
    let values = grid.iter().map(|&w| distance(w)).collect::<Result<Vec<_>, _>>()?;
    let (peak, w) = supremum(&grid, &values, distance)?;
    Ok(DiskMargin::from_alpha(1.0 / peak, w))
}

fn require_square(l: &StateSpace) -> Result<(), LtiError> {
    if l.noutputs() == l.ninputs() && l.noutputs() > 0 {
        return Ok(());
    }
    Err(LtiError::Incompatible {
        what: format!(
            "loop margins need a square nonempty loop, L is {}×{}",
            l.noutputs(),
            l.ninputs()
        ),
    })
}

/// `S = (I + L)⁻¹ = I − T` with `T = L (I + L)⁻¹` from [`feedback`] through the identity; the
/// state matrix `A − B (I + D)⁻¹ C` is that of the closed loop.
fn sensitivity(l: &StateSpace) -> Result<StateSpace, LtiError> {
    let p = l.noutputs();
    let t = feedback(l, &StateSpace::gain(eye(p)))?;
    StateSpace::new(t.a().clone(), t.b().clone(), -t.c(), eye(p) - t.d())
}

/// `l_i = 1/s_ii − 1` for `s_ii = (A, b, c, d)`, the `(i, i)` entry of `S`:
/// `(A − b c/d, b/d, −c/d, 1/d − 1)`.
fn broken_loop(s: &StateSpace, i: usize) -> Result<StateSpace, LtiError> {
    let d = s.d()[(i, i)];
    if d == 0.0 {
        return Err(LtiError::ImproperLoop { channel: i });
    }
    let n = s.nstates();
    let b = Matrix::from_fn(n, 1, |r, _| s.b()[(r, i)] / d);
    let c = Matrix::from_fn(1, n, |_, k| s.c()[(i, k)]);
    let a = s.a() - &b * &c;
    let c = Matrix::from_fn(1, n, |_, k| -c[(0, k)] / d);
    StateSpace::new(a, b, c, Matrix::from_fn(1, 1, |_, _| 1.0 / d - 1.0))
}

/// The first element minimising `key`.
fn smallest_by(crossings: &[Crossing], key: impl Fn(&Crossing) -> f64) -> Option<Crossing> {
    crossings.iter().copied().min_by(|a, b| key(a).total_cmp(&key(b)))
}
