//! The searches of the margins: the frequency grid, sign changes refined by bisection, and
//! suprema refined by golden section.

use faer::c64;

use crate::LtiError;

/// Points per decade of the logarithmic frequency grid.
pub const POINTS_PER_DECADE: f64 = 40.0;

/// The grid extends this factor below the slowest and above the fastest natural frequency.
pub const GRID_EXTENSION: f64 = 100.0;

/// Natural frequencies below this fraction of the fastest one are treated as zero (integrators
/// computed with rounding) and do not set the lower end of the grid.
pub const ZERO_FREQUENCY_TOL: f64 = 1e-8;

/// Relative width to which the bisection brackets a crossing frequency.
pub const ROOT_TOL: f64 = 1e-13;

/// Relative width to which golden-section search brackets a peak frequency.
pub const PEAK_TOL: f64 = 1e-12;

/// Safety cap on bisection and golden-section steps.
pub(super) const MAX_STEPS: usize = 200;

/// The logarithmic grid of the module documentation over the natural frequencies of `poles`.
pub(super) fn frequency_grid(poles: &[c64]) -> Vec<f64> {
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

/// The roots of `g(L(jω))` bracketed by sign changes between consecutive `samples`
/// `(ω, L(jω))`, refined by bisection, with `L` at each root.
pub(super) fn crossings(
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

/// `(sup f, argmax)` over `grid` (sorted, starting at 0) and `ω = ∞`, where `values` are `f` on
/// `grid`: every local maximum of the samples is refined by golden-section search between its
/// neighbours. Ties keep the point found first (`ω = ∞`, then increasing frequency).
pub(super) fn supremum(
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
pub(super) fn golden_max(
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
