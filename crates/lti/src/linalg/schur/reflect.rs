//! Householder reflections and plane rotations on column-major buffers (dlarfg, dlartg),
//! shared by the QR sweeps and the block swaps.

use std::ops::Range;

use super::*;

/// Householder vector as LAPACK's dlarfg: on return `alpha` holds `β` and `x` the tail of
/// `v = [1; x]` with `(I − τ v vᵀ) [alpha; x] = [β; 0]`; returns `τ`.
pub(super) fn householder(alpha: &mut f64, x: &mut [f64]) -> f64 {
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    let xnorm = scale * x.iter().map(|v| (v / scale) * (v / scale)).sum::<f64>().sqrt();
    let beta = -sign(alpha.hypot(xnorm), *alpha);
    let tau = (beta - *alpha) / beta;
    let inv = 1.0 / (*alpha - beta);
    for v in x.iter_mut() {
        *v *= inv;
    }
    *alpha = beta;
    tau
}

/// Applies `I − τ u uᵀ` from the left to rows `r..r+N` of the columns `cols` of the
/// column-major buffer `a` with leading dimension `ld`.
pub(super) fn reflect_rows<const N: usize>(
    a: &mut [f64],
    ld: usize,
    r: usize,
    cols: Range<usize>,
    u: [f64; N],
    tau: f64,
) {
    for col in a[cols.start * ld..cols.end * ld].chunks_exact_mut(ld) {
        if let Ok(seg) = <&mut [f64; N]>::try_from(&mut col[r..r + N]) {
            let s = tau * seg.iter().zip(&u).map(|(x, ui)| x * ui).sum::<f64>();
            for (x, ui) in seg.iter_mut().zip(&u) {
                *x -= s * ui;
            }
        }
    }
}

/// Applies `I − τ u uᵀ` from the right to columns `c..c+3` of the rows `rows`.
pub(super) fn reflect_cols3(a: &mut [f64], ld: usize, c: usize, rows: Range<usize>, u: [f64; 3], tau: f64) {
    let (x, rest) = a[c * ld..(c + 3) * ld].split_at_mut(ld);
    let (y, z) = rest.split_at_mut(ld);
    let (x, y, z) = (&mut x[rows.clone()], &mut y[rows.clone()], &mut z[rows]);
    for ((p, q), r) in x.iter_mut().zip(y.iter_mut()).zip(z.iter_mut()) {
        let s = tau * (u[0] * *p + u[1] * *q + u[2] * *r);
        *p -= s * u[0];
        *q -= s * u[1];
        *r -= s * u[2];
    }
}

/// Applies `I − τ u uᵀ` from the right to columns `c, c+1` of the rows `rows`.
pub(super) fn reflect_cols2(a: &mut [f64], ld: usize, c: usize, rows: Range<usize>, u: [f64; 2], tau: f64) {
    let (x, y) = a[c * ld..(c + 2) * ld].split_at_mut(ld);
    for (p, q) in x[rows.clone()].iter_mut().zip(y[rows].iter_mut()) {
        let s = tau * (u[0] * *p + u[1] * *q);
        *p -= s * u[0];
        *q -= s * u[1];
    }
}

/// Plane rotation of rows `r, r+1` over the columns `cols`: `x ← c x + s y`, `y ← c y − s x`.
pub(super) fn rotate_rows(a: &mut [f64], ld: usize, r: usize, cols: Range<usize>, c: f64, s: f64) {
    for col in a[cols.start * ld..cols.end * ld].chunks_exact_mut(ld) {
        if let [x, y] = &mut col[r..r + 2] {
            let (u, v) = (*x, *y);
            *x = c * u + s * v;
            *y = c * v - s * u;
        }
    }
}

/// Plane rotation of columns `k, k+1` over the rows `rows`: `x ← c x + s y`, `y ← c y − s x`.
pub(super) fn rotate_cols(a: &mut [f64], ld: usize, k: usize, rows: Range<usize>, c: f64, s: f64) {
    let (x, y) = a[k * ld..(k + 2) * ld].split_at_mut(ld);
    for (p, q) in x[rows.clone()].iter_mut().zip(y[rows].iter_mut()) {
        let (u, v) = (*p, *q);
        *p = c * u + s * v;
        *q = c * v - s * u;
    }
}

/// Givens rotation as dlartg: `(c, s)` with `[c s; −s c] [f; g] = [r; 0]`.
pub(super) fn givens(f: f64, g: f64) -> (f64, f64) {
    if g == 0.0 {
        (1.0, 0.0)
    } else if f == 0.0 {
        (0.0, sign(1.0, g))
    } else {
        let d = f.hypot(g);
        let r = sign(d, f);
        (f.abs() / d, g / r)
    }
}
