//! Multilinear polytopic coordinates (37)–(38) of a point of a box, the weights with which
//! the 2^m corners of the box combine to that point.
//!
//! Convention: corner k (k = 0 … 2^m − 1) has coordinate j at the upper end of the box
//! exactly when bit j of k is set. With t ∈ [0, 1]^m the position of the point in the box,
//! corner k weighs a_k = Π_j (t_j if bit j of k is set, else 1 − t_j); then a_k ≥ 0,
//! Σ a_k = 1 (38) and Σ a_k Π_k is the point (37).
//!
//! The functions writing into a slice do not allocate (they run in on-board control laws).

/// Fills `out` (2^m entries, m = `t.len()`) with the multilinear coordinates of
/// t ∈ [0, 1]^m (module documentation). With another length `out` is filled with NaN; a NaN
/// in t gives NaN weights. Does not allocate.
pub fn multilinear_coordinates_into(t: &[f64], out: &mut [f64]) {
    fill(t.len(), |j| t[j], out);
}

/// [`multilinear_coordinates_into`] into a new vector of 2^m entries.
pub fn multilinear_coordinates(t: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; 1usize << t.len()];
    multilinear_coordinates_into(t, &mut out);
    out
}

/// The polytopic coordinates a_k (37)–(38) of θ in the box `[lower, upper]`: θ is clamped to
/// the box, t_j = (θ_j − lower_j)/(upper_j − lower_j), then [`multilinear_coordinates_into`].
///
/// `lower` and `upper` must have m = `theta.len()` entries with lower < upper, and `a` 2^m
/// entries; with other lengths `a` is filled with NaN. A NaN in θ gives NaN weights. Does not
/// allocate.
pub fn polytopic_coordinates(theta: &[f64], lower: &[f64], upper: &[f64], a: &mut [f64]) {
    let m = theta.len();
    if lower.len() != m || upper.len() != m {
        a.fill(f64::NAN);
        return;
    }
    fill(
        m,
        |j| (clamp(theta[j], lower[j], upper[j]) - lower[j]) / (upper[j] - lower[j]),
        a,
    );
}

/// Clamps every θ_j to `[lower_j, upper_j]` in place (NaN stays NaN); entries beyond the
/// shorter of the three slices are left alone.
pub fn clamp_to_box(theta: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((t, &lo), &hi) in theta.iter_mut().zip(lower).zip(upper) {
        *t = clamp(*t, lo, hi);
    }
}

/// `value` limited to `[lower, upper]`; NaN stays NaN, and nothing panics for an empty box.
fn clamp(value: f64, lower: f64, upper: f64) -> f64 {
    if value < lower {
        lower
    } else if value > upper {
        upper
    } else {
        value
    }
}

/// The multilinear coordinates of the point with position `t(j)` along dimension j < m,
/// built dimension by dimension: after dimension j, `out[..2^(j+1)]` holds the products over
/// dimensions 0..=j (so every weight is the product of its factors in the order j = 0, 1, …).
fn fill(m: usize, t: impl Fn(usize) -> f64, out: &mut [f64]) {
    let corners = u32::try_from(m).ok().and_then(|m| 1usize.checked_shl(m));
    if corners != Some(out.len()) {
        out.fill(f64::NAN);
        return;
    }
    out[0] = 1.0;
    for j in 0..m {
        let tj = t(j);
        let (clear, set) = out[..2 << j].split_at_mut(1 << j);
        for (c, s) in clear.iter_mut().zip(set) {
            *s = *c * tj;
            *c *= 1.0 - tj;
        }
    }
}
