//! State balancing of the LMI variables: a state transform common to all vertices under
//! which the expected R and S have the same spectrum.
//!
//! R and S of the LMIs are, at a single vertex, close to γX∞⁻¹ and γY∞⁻¹. When X∞ and Y∞
//! are of very different sizes (one large where the other is small), so are R and S, and the
//! interior-point solver stalls on the badly scaled pair. With x̃ = T x, X̃ = T⁻ᵀ X T⁻¹ and
//! Ỹ = T Y Tᵀ; T is chosen so that both equal one diagonal Σ (the transform of balanced
//! truncation, with X∞, Y∞ in the roles of the Gramians): from Y = L Lᵀ and
//! Lᵀ X L = U Λ Uᵀ, T = Λ^¼ Uᵀ L⁻¹ gives Σ = Λ^½.

use faer::{Mat, Side};
use lti::interconnect::Partition;

/// Added to the diagonals of X and Y, relative to their Frobenius norms, before factorising.
const REGULARISATION: f64 = 1e-10;

/// The smallest entry of Λ relative to the largest (the spread of Λ is at most 1e12).
const SPREAD_LIMIT: f64 = 1e-12;

/// T of the module docs for X, Y ⪰ 0 (regularised by [`REGULARISATION`] of their norms, the
/// spread of Λ limited by [`SPREAD_LIMIT`]), or `None` when a factorisation fails.
pub fn balancing_transform(x: &Mat<f64>, y: &Mat<f64>) -> Option<(Mat<f64>, Mat<f64>)> {
    let n = x.nrows();
    let reg = |m: &Mat<f64>| {
        let size = lti::linalg::norm_fro(m.as_ref()).max(f64::MIN_POSITIVE);
        let mut r = lti::linalg::symmetric_part(m.as_ref());
        for i in 0..n {
            r[(i, i)] += REGULARISATION * size;
        }
        r
    };
    let (xr, yr) = (reg(x), reg(y));
    let l = yr.as_ref().llt(Side::Lower).ok()?.L().to_owned();
    let inner = lti::linalg::symmetric_part((l.transpose() * &xr * &l).as_ref());
    let evd = inner.as_ref().self_adjoint_eigen(Side::Lower).ok()?;
    let u = evd.U().to_owned();
    let s = evd.S().column_vector();
    // Directions where X∞ or Y∞ is (nearly) singular are not stretched beyond 1e12 of the
    // largest: the transform must stay well conditioned itself.
    let largest = (0..n).map(|i| s[i]).fold(0.0_f64, f64::max);
    if !(largest > 0.0) || !largest.is_finite() {
        return None;
    }
    let lambda: Vec<f64> = (0..n).map(|i| s[i].max(SPREAD_LIMIT * largest)).collect();
    let l_inv = lti::linalg::inverse("L", l.as_ref()).ok()?;
    let t = Mat::from_fn(n, n, |i, j| lambda[i].powf(0.25) * u[(j, i)]) * &l_inv;
    let t_inv = &l * Mat::from_fn(n, n, |i, j| u[(i, j)] / lambda[j].powf(0.25));
    Some((t, t_inv))
}

/// The partition in the coordinates x̃ = T x.
pub fn transform(p: &Partition, t: &Mat<f64>, t_inv: &Mat<f64>) -> Partition {
    let mut q = p.clone();
    q.a = t * &p.a * t_inv;
    q.b1 = t * &p.b1;
    q.b2 = t * &p.b2;
    q.c1 = &p.c1 * t_inv;
    q.c2 = &p.c2 * t_inv;
    q
}
