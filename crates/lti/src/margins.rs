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
use crate::linalg::{eye, sigma_max_complex, singular_values};
use crate::{LtiError, Matrix, StateSpace};

/// Points per decade of the logarithmic frequency grid.
pub const POINTS_PER_DECADE: f64 = 40.0;
/// The grid extends this factor below the slowest and above the fastest natural frequency.
pub const GRID_EXTENSION: f64 = 100.0;
/// Natural frequencies below this fraction of the fastest one are treated as zero (integrators
/// computed with rounding) and do not set the lower end of the grid.
pub const ZERO_FREQUENCY_TOL: f64 = 1e-8;
/// `L(0)` is taken as infinite when `σ_min(A) ≤ SINGULAR_TOL σ_max(A)`.
pub const SINGULAR_TOL: f64 = 1e-12;
/// Relative width to which the bisection brackets a crossing frequency.
pub const ROOT_TOL: f64 = 1e-13;
/// A root of `Im L` is a phase crossover only if `|Im L| ≤ PHASE_RESIDUAL_TOL |L|` there (a
/// sign change through a pole on the imaginary axis leaves a residual of order 1).
pub const PHASE_RESIDUAL_TOL: f64 = 1e-6;
/// Relative width to which golden-section search brackets a peak frequency.
pub const PEAK_TOL: f64 = 1e-12;
/// Half width of the golden-section search for each log-scaling `x_i` of the μ upper bound.
const SCALING_RANGE: f64 = 30.0;
/// Width to which each log-scaling `x_i` is located.
const SCALING_TOL: f64 = 1e-9;
/// Coordinate-descent sweeps stop when a sweep lowers the μ upper bound by less than this,
/// relative, or after [`MAX_SWEEPS`].
const SWEEP_TOL: f64 = 1e-12;
/// Maximum number of coordinate-descent sweeps over the scalings.
const MAX_SWEEPS: usize = 50;
/// Safety cap on bisection and golden-section steps.
const MAX_STEPS: usize = 200;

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

/// Classical gain and phase margins of a SISO loop `L` (negative feedback).
///
/// **Method.** Crossings found on the frequency grid of the module documentation and refined
/// by bisection; `ω = 0` is a phase crossover when `L(0)` is finite, real and negative.
///
/// **Errors.** [`LtiError::Incompatible`] unless `L` is 1×1; [`LtiError::IllPosed`] when
/// `1 + L(∞) = 0`; a failed eigenvalue or singular value computation.
pub fn classical_margins(l: &StateSpace) -> Result<ClassicalMargins, LtiError> {
    if l.noutputs() != 1 || l.ninputs() != 1 {
        return Err(LtiError::Incompatible {
            what: format!(
                "classical margins need a SISO loop, L is {}×{}",
                l.noutputs(),
                l.ninputs()
            ),
        });
    }
    let closed = ClosedLoop::of(l)?;
    let response = |w: f64| -> Result<c64, LtiError> { Ok(l.freq_response(w)?[(0, 0)]) };
    let samples: Vec<(f64, c64)> = closed
        .grid
        .iter()
        .filter_map(|&w| response(w).ok().map(|v| (w, v)))
        .collect();
    let mut gain_margins: Vec<Crossing> = zero_frequency_crossing(l)?.into_iter().collect();
    gain_margins.extend(
        crossings(&samples, response, |v| v.im)?
            .into_iter()
            .filter(|(_, v)| v.re < 0.0 && v.im.abs() <= PHASE_RESIDUAL_TOL * v.norm())
            .map(|(w, v)| Crossing {
                frequency: w,
                margin: 1.0 / v.norm(),
            }),
    );
    let phase_margins = crossings(&samples, response, |v| v.norm() - 1.0)?
        .into_iter()
        .map(|(w, v)| Crossing {
            frequency: w,
            margin: phase_margin_at(v),
        })
        .collect();
    Ok(ClassicalMargins {
        gain_margins,
        phase_margins,
        closed_loop_stable: closed.stable,
    })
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
struct ClosedLoop {
    sensitivity: StateSpace,
    stable: bool,
    grid: Vec<f64>,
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

/// The logarithmic grid of the module documentation over the natural frequencies of `poles`.
fn frequency_grid(poles: &[c64]) -> Vec<f64> {
    let natural: Vec<f64> = poles.iter().flat_map(|p| [p.norm(), p.im.abs()]).collect();
    let top = natural.iter().copied().fold(0.0, f64::max);
    let natural: Vec<f64> = natural
        .into_iter()
        .filter(|&w| w > ZERO_FREQUENCY_TOL * top)
        .collect();
    let bottom = natural.iter().copied().fold(f64::INFINITY, f64::min);
    let (lo, hi) = if natural.is_empty() {
        (1.0 / GRID_EXTENSION, GRID_EXTENSION)
    } else {
        (bottom / GRID_EXTENSION, top * GRID_EXTENSION)
    };
    let n = (POINTS_PER_DECADE * (hi / lo).log10()).ceil() as usize;
    let mut grid: Vec<f64> = (0..=n)
        .map(|k| lo * (hi / lo).powf(k as f64 / n as f64))
        .chain(natural)
        .collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    grid
}

/// The gain margin at `ω = 0` when `L(0)` is finite, real and negative.
fn zero_frequency_crossing(l: &StateSpace) -> Result<Option<Crossing>, LtiError> {
    if has_integrator(l)? {
        return Ok(None);
    }
    let v = l.freq_response(0.0)?[(0, 0)];
    Ok((v.re < 0.0).then(|| Crossing {
        frequency: 0.0,
        margin: 1.0 / v.norm(),
    }))
}

/// Whether the state matrix is singular to working precision (`L(0)` infinite).
fn has_integrator(l: &StateSpace) -> Result<bool, LtiError> {
    let s = singular_values(l.a().as_ref())?;
    Ok(match (s.first(), s.last()) {
        (Some(&max), Some(&min)) => !(min > SINGULAR_TOL * max),
        _ => false,
    })
}

/// The roots of `g(L(jω))` bracketed by sign changes between consecutive `samples`
/// `(ω, L(jω))`, refined by bisection, with `L` at each root.
fn crossings(
    samples: &[(f64, c64)],
    response: impl Fn(f64) -> Result<c64, LtiError>,
    g: impl Fn(c64) -> f64,
) -> Result<Vec<(f64, c64)>, LtiError> {
    let signed: Vec<(f64, f64)> = samples
        .iter()
        .map(|&(w, v)| (w, g(v)))
        .filter(|&(_, x)| x.is_finite() && x != 0.0)
        .collect();
    signed
        .windows(2)
        .filter(|pair| (pair[0].1 < 0.0) != (pair[1].1 < 0.0))
        .map(|pair| {
            let w = bisect(|w| Ok(g(response(w)?)), pair[0], pair[1].0)?;
            Ok((w, response(w)?))
        })
        .collect()
}

/// Bisection of `f` on `[lo, hi]` (with `f(lo) = f_lo` of the opposite sign to `f(hi)`) down to
/// a relative width of [`ROOT_TOL`].
fn bisect(
    mut f: impl FnMut(f64) -> Result<f64, LtiError>,
    (mut lo, mut f_lo): (f64, f64),
    mut hi: f64,
) -> Result<f64, LtiError> {
    for _ in 0..MAX_STEPS {
        if !(hi - lo > ROOT_TOL * hi) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let f_mid = f(mid)?;
        if f_mid == 0.0 {
            return Ok(mid);
        }
        if (f_mid < 0.0) == (f_lo < 0.0) {
            (lo, f_lo) = (mid, f_mid);
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// `180° + arg v` wrapped to `(−180°, 180°]`.
fn phase_margin_at(v: c64) -> f64 {
    let margin = 180.0 + v.arg().to_degrees();
    if margin > 180.0 { margin - 360.0 } else { margin }
}

/// The first element minimising `key`.
fn smallest_by(crossings: &[Crossing], key: impl Fn(&Crossing) -> f64) -> Option<Crossing> {
    crossings.iter().copied().min_by(|a, b| key(a).total_cmp(&key(b)))
}

/// `(sup f, argmax)` over `grid` (sorted, starting at 0) and `ω = ∞`, where `values` are `f` on
/// `grid`: every local maximum of the samples is refined by golden-section search between its
/// neighbours. Ties keep the point found first (`ω = ∞`, then increasing frequency).
fn supremum(
    grid: &[f64],
    values: &[f64],
    mut f: impl FnMut(f64) -> Result<f64, LtiError>,
) -> Result<(f64, f64), LtiError> {
    let mut best = (f(f64::INFINITY)?, f64::INFINITY);
    let last = grid.len() - 1;
    for k in local_maxima(values) {
        let (lo, hi) = (grid[k.saturating_sub(1)], grid[(k + 1).min(last)]);
        let (w, value) = golden_max(&mut f, lo, hi, PEAK_TOL * hi)?;
        // The refined point replaces the sample only when it is higher by more than rounding,
        // so a peak at a sample (ω = 0 above all) keeps its exact frequency.
        let refined = value > values[k] * (1.0 + 8.0 * f64::EPSILON);
        let (v, w) = if refined { (value, w) } else { (values[k], grid[k]) };
        if v > best.0 {
            best = (v, w);
        }
    }
    Ok(best)
}

/// Indices of the local maxima of `values` (an end counts when it is not below its neighbour).
fn local_maxima(values: &[f64]) -> impl Iterator<Item = usize> + '_ {
    let last = values.len() - 1;
    (0..values.len())
        .filter(move |&k| (k == 0 || values[k] > values[k - 1]) && (k == last || values[k] >= values[k + 1]))
}

/// Golden-section search for a maximum of `f` on `[lo, hi]` down to a width `tol`; returns the
/// better of the two last interior points and its value.
fn golden_max(
    mut f: impl FnMut(f64) -> Result<f64, LtiError>,
    mut lo: f64,
    mut hi: f64,
    tol: f64,
) -> Result<(f64, f64), LtiError> {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - ratio * (hi - lo);
    let mut x2 = lo + ratio * (hi - lo);
    let (mut f1, mut f2) = (f(x1)?, f(x2)?);
    for _ in 0..MAX_STEPS {
        if !(hi - lo > tol) {
            break;
        }
        if f1 > f2 {
            (hi, x2, f2) = (x2, x1, f1);
            x1 = hi - ratio * (hi - lo);
            f1 = f(x1)?;
        } else {
            (lo, x1, f1) = (x1, x2, f2);
            x2 = lo + ratio * (hi - lo);
            f2 = f(x2)?;
        }
    }
    Ok(if f1 > f2 { (x1, f1) } else { (x2, f2) })
}

/// `S − I/2`.
fn centred(s: &Mat<c64>) -> Mat<c64> {
    Mat::from_fn(s.nrows(), s.ncols(), |i, j| {
        if i == j { s[(i, j)] - 0.5 } else { s[(i, j)] }
    })
}

/// Upper and lower bounds of `μ_Δ(M)` for `Δ` diagonal complex.
struct MuBounds {
    upper: f64,
    lower: f64,
}

/// The bounds of the module documentation.
fn mu_bounds(m: &Mat<c64>) -> Result<MuBounds, LtiError> {
    let scaled = scale(m, &optimal_scaling(m)?);
    let svd = scaled.svd().map_err(|_| LtiError::NoConvergence {
        routine: "complex singular value decomposition",
    })?;
    let (u, v) = (svd.U().col(0), svd.V().col(0));
    let phases: Vec<c64> = (0..m.nrows())
        .map(|i| {
            let z = v[i] * u[i].conj();
            if z.norm() > 0.0 {
                z / z.norm()
            } else {
                c64::new(1.0, 0.0)
            }
        })
        .collect();
    let aligned = Mat::from_fn(m.nrows(), m.ncols(), |i, j| phases[i] * m[(i, j)]);
    let spectral_radius = aligned
        .eigenvalues()
        .map_err(|_| LtiError::NoConvergence {
            routine: "complex eigenvalues",
        })?
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    let diagonal = (0..m.nrows()).map(|i| m[(i, i)].norm()).fold(0.0, f64::max);
    Ok(MuBounds {
        upper: svd.S()[0].re,
        lower: spectral_radius.max(diagonal),
    })
}

/// `D M D⁻¹` with `D = diag(e^{x_i})`.
fn scale(m: &Mat<c64>, x: &[f64]) -> Mat<c64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * (x[i] - x[j]).exp())
}

/// The log-scalings `x` (with `x_0 = 0`) minimising `σ̄(e^X M e^{−X})`, by coordinate descent
/// with golden-section line searches.
fn optimal_scaling(m: &Mat<c64>) -> Result<Vec<f64>, LtiError> {
    let sigma = |x: &[f64]| sigma_max_complex(scale(m, x).as_ref());
    let mut x = vec![0.0; m.nrows()];
    let mut best = sigma(&x)?;
    for _ in 0..MAX_SWEEPS {
        let before = best;
        for i in 1..x.len() {
            let mut trial = x.clone();
            let (lo, hi) = (x[i] - SCALING_RANGE, x[i] + SCALING_RANGE);
            let (xi, value) = golden_max(
                |t| {
                    trial[i] = t;
                    Ok(-sigma(&trial)?)
                },
                lo,
                hi,
                SCALING_TOL,
            )?;
            if -value < best {
                (x[i], best) = (xi, -value);
            }
        }
        if !(before - best > SWEEP_TOL * before) {
            break;
        }
    }
    Ok(x)
}
