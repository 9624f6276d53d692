//! Hessenberg reduction and the Francis double-shift QR sweeps (dlahqr), with the dlanv2
//! standardisation of 2×2 blocks.

use super::reflect::{householder, reflect_cols2, reflect_cols3, reflect_rows, rotate_cols, rotate_rows};
use super::*;

/// Reduces `h` (column-major `n×n`) to upper Hessenberg form in place by Householder
/// reflections, accumulating them into `q`. `v` and `w` are workspaces of length `n`.
pub(super) fn hessenberg(h: &mut [f64], q: &mut [f64], n: usize, v: &mut [f64], w: &mut [f64]) {
    for k in 0..n.saturating_sub(2) {
        let m = n - k - 1;
        let v = &mut v[..m];
        v.copy_from_slice(&h[k * n + k + 1..(k + 1) * n]);
        let Some((alpha, tail)) = v.split_first_mut() else {
            continue;
        };
        let tau = householder(alpha, tail);
        let beta = *alpha;
        *alpha = 1.0;
        if tau != 0.0 {
            for col in h[(k + 1) * n..].chunks_exact_mut(n) {
                let seg = &mut col[k + 1..];
                let s = tau * seg.iter().zip(v.iter()).map(|(a, b)| a * b).sum::<f64>();
                for (x, &vi) in seg.iter_mut().zip(v.iter()) {
                    *x -= s * vi;
                }
            }
            reflect_right(h, n, k + 1, v, tau, w);
            reflect_right(q, n, k + 1, v, tau, w);
        }
        h[k * n + k + 1] = beta;
        h[k * n + k + 2..(k + 1) * n].fill(0.0);
    }
}

/// `A[:, j0..] ← A[:, j0..] (I − τ v vᵀ)` for a column-major `n×n` buffer; `w` is a
/// workspace of length `n`.
pub(super) fn reflect_right(a: &mut [f64], n: usize, j0: usize, v: &[f64], tau: f64, w: &mut [f64]) {
    w.fill(0.0);
    for (col, &vi) in a[j0 * n..].chunks_exact(n).zip(v) {
        for (wi, &x) in w.iter_mut().zip(col) {
            *wi += vi * x;
        }
    }
    for (col, &vi) in a[j0 * n..].chunks_exact_mut(n).zip(v) {
        let f = tau * vi;
        for (x, &wi) in col.iter_mut().zip(w.iter()) {
            *x -= f * wi;
        }
    }
}

/// Francis double-shift QR on the Hessenberg `h` (dlahqr with the full Schur form and `Z`
/// wanted): on success `h` is the standardised quasi-triangular `T` and `q` is updated.
pub(super) fn francis(h: &mut [f64], q: &mut [f64], n: usize) -> Result<(), LtiError> {
    if n <= 1 {
        return Ok(());
    }
    for j in 0..n.saturating_sub(3) {
        h[j + 2 + j * n] = 0.0;
        h[j + 3 + j * n] = 0.0;
    }
    if n >= 3 {
        h[n - 1 + (n - 3) * n] = 0.0;
    }
    let at = |h: &[f64], i: usize, j: usize| h[i + j * n];
    // Subdiagonal entries below this are negligible whatever their neighbours (dlahqr).
    let small = SAFE_MIN * (n as f64 / ULP);
    let max_sweeps = SWEEPS_PER_ROW * n.max(10);
    // Active block rows l..=i; everything below i has converged.
    let mut i = n - 1;
    loop {
        let mut l = 0;
        let mut since_deflation = 0;
        let mut converged = false;
        for _ in 0..=max_sweeps {
            // Look for a negligible subdiagonal entry (Ahues & Tisseur's test).
            let mut k = i;
            while k > l {
                let sub = at(h, k, k - 1).abs();
                if sub <= small {
                    break;
                }
                let mut tst = at(h, k - 1, k - 1).abs() + at(h, k, k).abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += at(h, k - 1, k - 2).abs();
                    }
                    if k + 1 < n {
                        tst += at(h, k + 1, k).abs();
                    }
                }
                if sub <= ULP * tst {
                    let sup = at(h, k - 1, k).abs();
                    let (ab, ba) = (sub.max(sup), sub.min(sup));
                    let diff = (at(h, k - 1, k - 1) - at(h, k, k)).abs();
                    let hkk = at(h, k, k).abs();
                    let (aa, bb) = (hkk.max(diff), hkk.min(diff));
                    let s = aa + ab;
                    if ba * (ab / s) <= small.max(ULP * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[l + (l - 1) * n] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            since_deflation += 1;
            let (h11, h12, h21, h22) = if since_deflation % (2 * EXCEPTIONAL_PERIOD) == 0 {
                let s = at(h, i, i - 1).abs() + at(h, i - 1, i - 2).abs();
                let d = EXCEPTIONAL_DIAG * s + at(h, i, i);
                (d, EXCEPTIONAL_OFF * s, s, d)
            } else if since_deflation % EXCEPTIONAL_PERIOD == 0 {
                let s = at(h, l + 1, l).abs() + at(h, l + 2, l + 1).abs();
                let d = EXCEPTIONAL_DIAG * s + at(h, l, l);
                (d, EXCEPTIONAL_OFF * s, s, d)
            } else {
                (at(h, i - 1, i - 1), at(h, i - 1, i), at(h, i, i - 1), at(h, i, i))
            };
            let (rt1r, rt1i, rt2r, rt2i) = shifts(h11, h12, h21, h22);
            // Look for two consecutive small subdiagonals to start the bulge.
            let mut m = i - 2;
            let mut v;
            loop {
                let h21s = at(h, m + 1, m);
                let hmm = at(h, m, m);
                let s = (hmm - rt2r).abs() + rt2i.abs() + h21s.abs();
                let h21s = h21s / s;
                v = [
                    h21s * at(h, m, m + 1) + (hmm - rt1r) * ((hmm - rt2r) / s) - rt1i * (rt2i / s),
                    h21s * (hmm + at(h, m + 1, m + 1) - rt1r - rt2r),
                    h21s * at(h, m + 2, m + 1),
                ];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                for x in v.iter_mut() {
                    *x /= s;
                }
                if m == l {
                    break;
                }
                let h00 = at(h, m, m - 1).abs() * (v[1].abs() + v[2].abs());
                let h11 =
                    ULP * v[0].abs() * (at(h, m - 1, m - 1).abs() + hmm.abs() + at(h, m + 1, m + 1).abs());
                if h00 <= h11 {
                    break;
                }
                m -= 1;
            }
            // Chase the bulge down the active block.
            for k in m..i {
                let nr = (i - k + 1).min(3);
                if k > m {
                    for (r, x) in v.iter_mut().enumerate().take(nr) {
                        *x = at(h, k + r, k - 1);
                    }
                }
                let (alpha, tail) = v.split_at_mut(1);
                let t1 = householder(&mut alpha[0], &mut tail[..nr - 1]);
                if k > m {
                    h[k + (k - 1) * n] = v[0];
                    h[k + 1 + (k - 1) * n] = 0.0;
                    if k + 1 < i {
                        h[k + 2 + (k - 1) * n] = 0.0;
                    }
                } else if m > l {
                    // (1 − τ) h rather than −h: correct when v₂ and v₃ underflow (dlahqr).
                    h[k + (k - 1) * n] *= 1.0 - t1;
                }
                if nr == 3 {
                    let u = [1.0, v[1], v[2]];
                    reflect_rows(h, n, k, k..n, u, t1);
                    reflect_cols3(h, n, k, 0..(k + 4).min(i + 1), u, t1);
                    reflect_cols3(q, n, k, 0..n, u, t1);
                } else {
                    let u = [1.0, v[1]];
                    reflect_rows(h, n, k, k..n, u, t1);
                    reflect_cols2(h, n, k, 0..i + 1, u, t1);
                    reflect_cols2(q, n, k, 0..n, u, t1);
                }
            }
        }
        if !converged {
            return Err(LtiError::NoConvergence {
                routine: "real Schur",
            });
        }
        if l + 1 == i {
            standardise(h, q, n, i - 1);
        }
        if l == 0 {
            return Ok(());
        }
        i = l - 1;
        if i == 0 {
            return Ok(());
        }
    }
}

/// The two shifts of a Francis step from the trailing 2×2 `[h11 h12; h21 h22]` (dlahqr):
/// a complex pair `rt1r ± i rt1i`, or a double real shift (the eigenvalue nearer `h22`).
pub(super) fn shifts(h11: f64, h12: f64, h21: f64, h22: f64) -> (f64, f64, f64, f64) {
    let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
    if s == 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = 0.5 * (h11 + h22);
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        (tr * s, rtdisc * s, tr * s, -rtdisc * s)
    } else {
        let (a, b) = (tr + rtdisc, tr - rtdisc);
        let r = if (a - h22).abs() <= (b - h22).abs() { a } else { b } * s;
        (r, 0.0, r, 0.0)
    }
}

/// Standardises the 2×2 diagonal block at `k` of the quasi-triangular `t` with dlanv2's
/// rotation, applying it to the rest of `t` and to `q`.
pub(super) fn standardise(t: &mut [f64], q: &mut [f64], n: usize, k: usize) {
    let (blk, c, s) = dlanv2(
        t[k + k * n],
        t[k + (k + 1) * n],
        t[k + 1 + k * n],
        t[k + 1 + (k + 1) * n],
    );
    t[k + k * n] = blk[0];
    t[k + (k + 1) * n] = blk[1];
    t[k + 1 + k * n] = blk[2];
    t[k + 1 + (k + 1) * n] = blk[3];
    if k + 2 < n {
        rotate_rows(t, n, k, k + 2..n, c, s);
    }
    rotate_cols(t, n, k, 0..k, c, s);
    rotate_cols(q, n, k, 0..n, c, s);
}

/// Schur factorisation of a real 2×2 `[a b; c d]` in standard form (LAPACK dlanv2):
/// returns the new `[a, b, c, d]` and the rotation `(cs, sn)` with
/// `[a b; c d] = [cs −sn; sn cs] [a' b'; c' d'] [cs sn; −sn cs]`.
pub(super) fn dlanv2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> ([f64; 4], f64, f64) {
    // Powers of two that keep the rescaled entries clear of overflow and underflow
    // (dlanv2's SAFMN2 = 2^⌊log₂(safmin/ε)/2⌋ and its inverse).
    let safmn2 = 2f64.powi(-485);
    let safmx2 = 1.0 / safmn2;
    let (cs, sn);
    if c == 0.0 {
        (cs, sn) = (1.0, 0.0);
    } else if b == 0.0 {
        (cs, sn) = (0.0, 1.0);
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && sign(1.0, b) != sign(1.0, c) {
        (cs, sn) = (1.0, 0.0);
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * sign(1.0, b) * sign(1.0, c);
        let scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= DISCRIMINANT_MULTIPLE * ULP {
            // Real eigenvalues: compute a and d.
            z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or nearly equal real eigenvalues: make the diagonal entries equal.
            let mut sigma = b + c;
            let mut temp = temp;
            for _ in 0..=20 {
                let scale = temp.abs().max(sigma.abs());
                if scale >= safmx2 {
                    sigma *= safmn2;
                    temp *= safmn2;
                } else if scale <= safmn2 {
                    sigma *= safmx2;
                    temp *= safmx2;
                } else {
                    break;
                }
            }
            p = 0.5 * temp;
            let tau = sigma.hypot(temp);
            let mut c0 = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            let mut s0 = -(p / (tau * c0)) * sign(1.0, sigma);
            let aa = a * c0 + b * s0;
            let bb = -a * s0 + b * c0;
            let cc = c * c0 + d * s0;
            let dd = -c * s0 + d * c0;
            a = aa * c0 + cc * s0;
            b = bb * c0 + dd * s0;
            c = -aa * s0 + cc * c0;
            d = -bb * s0 + dd * c0;
            let temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if sign(1.0, b) == sign(1.0, c) {
                        // Real eigenvalues: reduce to upper triangular form.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        let p = sign(sab * sac, c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = c0 * cs1 - s0 * sn1;
                        s0 = c0 * sn1 + s0 * cs1;
                        c0 = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = c0;
                    c0 = -s0;
                    s0 = t;
                }
            }
            cs = c0;
            sn = s0;
        }
    }
    ([a, b, c, d], cs, sn)
}
