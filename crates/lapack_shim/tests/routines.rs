//! Routine-by-routine tests of the exported symbols against the BLAS/LAPACK definitions.

use core::ffi::{c_char, c_int};

use lapack_shim::*;

/// Deterministic pseudo-random numbers in (-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
}

fn ch(c: u8) -> c_char {
    c as c_char
}

/// Column-major `rows × cols` with leading dimension `ld`, padding filled with `pad`.
fn mat(rng: &mut Lcg, rows: usize, cols: usize, ld: usize, pad: f64) -> Vec<f64> {
    let mut a = vec![pad; ld * cols.max(1)];
    for j in 0..cols {
        for i in 0..rows {
            a[i + j * ld] = rng.next();
        }
    }
    a
}

/// `op(X)[i, j]` of a column-major array.
fn op(x: &[f64], ld: usize, notrans: bool, i: usize, j: usize) -> f64 {
    if notrans { x[i + j * ld] } else { x[j + i * ld] }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn gemm_matches_naive_for_every_variant() {
    let mut rng = Lcg(1);
    for &(m, n, k) in &[
        (3usize, 4usize, 5usize),
        (1, 1, 1),
        (4, 2, 0),
        (0, 3, 2),
        (6, 5, 7),
    ] {
        for &ta in b"NTCn" {
            for &tb in b"NTt" {
                for &(alpha, beta) in &[(1.0, 0.0), (1.5, -0.5), (0.0, 2.0), (-2.0, 1.0)] {
                    let (na, nb) = (ta.eq_ignore_ascii_case(&b'N'), tb.eq_ignore_ascii_case(&b'N'));
                    let (ar, ac) = if na { (m, k) } else { (k, m) };
                    let (br, bc) = if nb { (k, n) } else { (n, k) };
                    let (lda, ldb, ldc) = (ar.max(1) + 2, br.max(1) + 1, m.max(1) + 3);
                    let a = mat(&mut rng, ar, ac, lda, f64::NAN);
                    let b = mat(&mut rng, br, bc, ldb, f64::NAN);
                    let fill = if beta == 0.0 { f64::NAN } else { 0.0 };
                    let mut c = mat(&mut rng, m, n, ldc, -7.0);
                    if beta == 0.0 {
                        for j in 0..n {
                            for i in 0..m {
                                c[i + j * ldc] = fill;
                            }
                        }
                    }
                    let c0 = c.clone();
                    let (mi, ni, ki) = (m as c_int, n as c_int, k as c_int);
                    let (lai, lbi, lci) = (lda as c_int, ldb as c_int, ldc as c_int);
                    // SAFETY: arrays sized for the dimensions passed.
                    unsafe {
                        dgemm_(
                            &ch(ta),
                            &ch(tb),
                            &mi,
                            &ni,
                            &ki,
                            &alpha,
                            a.as_ptr(),
                            &lai,
                            b.as_ptr(),
                            &lbi,
                            &beta,
                            c.as_mut_ptr(),
                            &lci,
                        )
                    };
                    for j in 0..n {
                        for i in 0..m {
                            let mut t = 0.0;
                            for l in 0..k {
                                t += op(&a, lda, na, i, l) * op(&b, ldb, nb, l, j);
                            }
                            let old = if beta == 0.0 { 0.0 } else { beta * c0[i + j * ldc] };
                            let want = if k == 0 || alpha == 0.0 {
                                old
                            } else {
                                old + alpha * t
                            };
                            assert!(
                                close(c[i + j * ldc], want, 1e-13),
                                "{m} {n} {k} {ta} {tb} {alpha} {beta}"
                            );
                        }
                        for i in m..ldc {
                            assert_eq!(c[i + j * ldc], -7.0, "padding touched");
                        }
                    }
                }
            }
        }
    }
}

/// Reads entry `i` of a BLAS vector.
fn vat(x: &[f64], i: usize, n: usize, inc: i32) -> f64 {
    if inc > 0 {
        x[i * inc as usize]
    } else {
        x[(n - 1 - i) * (-inc) as usize]
    }
}

#[test]
fn gemv_and_symv_match_naive() {
    let mut rng = Lcg(2);
    let (m, n) = (5usize, 4usize);
    let lda = 7;
    let a = mat(&mut rng, m, n, lda, f64::NAN);
    for &t in b"NT" {
        for &(incx, incy) in &[(1i32, 1i32), (2, -1), (-3, 2)] {
            for &(alpha, beta) in &[(1.0, 0.0), (0.7, -1.3), (0.0, 0.5)] {
                let nt = t == b'N';
                let (lx, ly) = if nt { (n, m) } else { (m, n) };
                let x = rng.vec(1 + (lx - 1) * incx.unsigned_abs() as usize);
                let mut y = rng.vec(1 + (ly - 1) * incy.unsigned_abs() as usize);
                let y0 = y.clone();
                let (mi, ni, li) = (m as c_int, n as c_int, lda as c_int);
                // SAFETY: arrays sized for the dimensions passed.
                unsafe {
                    dgemv_(
                        &ch(t),
                        &mi,
                        &ni,
                        &alpha,
                        a.as_ptr(),
                        &li,
                        x.as_ptr(),
                        &incx,
                        &beta,
                        y.as_mut_ptr(),
                        &incy,
                    )
                };
                for i in 0..ly {
                    let mut s = 0.0;
                    for j in 0..lx {
                        s += op(&a, lda, nt, i, j) * vat(&x, j, lx, incx);
                    }
                    let want = alpha * s + beta * vat(&y0, i, ly, incy);
                    assert!(close(vat(&y, i, ly, incy), want, 1e-13));
                }
            }
        }
    }
    // symv: the unreferenced triangle holds NaN.
    let n = 5usize;
    let full = {
        let r = mat(&mut rng, n, n, n, 0.0);
        let mut s = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                s[i + j * n] = r[i + j * n] + r[j + i * n];
            }
        }
        s
    };
    for &u in b"LUl" {
        let lo = u.eq_ignore_ascii_case(&b'L');
        let lda = n + 1;
        let mut a = vec![f64::NAN; lda * n];
        for j in 0..n {
            for i in 0..n {
                if (i >= j) == lo || i == j {
                    a[i + j * lda] = full[i + j * n];
                }
            }
        }
        for &(incx, incy) in &[(1i32, 1i32), (-2, 3)] {
            let x = rng.vec(1 + (n - 1) * incx.unsigned_abs() as usize);
            let mut y = rng.vec(1 + (n - 1) * incy.unsigned_abs() as usize);
            let y0 = y.clone();
            let (alpha, beta) = (1.25, -0.5);
            let (ni, li) = (n as c_int, lda as c_int);
            // SAFETY: arrays sized for the dimensions passed.
            unsafe {
                dsymv_(
                    &ch(u),
                    &ni,
                    &alpha,
                    a.as_ptr(),
                    &li,
                    x.as_ptr(),
                    &incx,
                    &beta,
                    y.as_mut_ptr(),
                    &incy,
                )
            };
            for i in 0..n {
                let s: f64 = (0..n).map(|j| full[i + j * n] * vat(&x, j, n, incx)).sum();
                assert!(close(
                    vat(&y, i, n, incy),
                    alpha * s + beta * vat(&y0, i, n, incy),
                    1e-13
                ));
            }
        }
    }
}

#[test]
fn syrk_and_syr2k_update_one_triangle() {
    let mut rng = Lcg(3);
    for &(n, k) in &[(4usize, 3usize), (1, 5), (5, 1), (3, 0)] {
        for &u in b"LU" {
            for &t in b"NTC" {
                for &(alpha, beta) in &[(1.0, 0.0), (-0.5, 2.0), (0.0, 0.25)] {
                    let lo = u == b'L';
                    let nt = t == b'N';
                    let (ar, ac) = if nt { (n, k) } else { (k, n) };
                    let lda = ar.max(1) + 1;
                    let a = mat(&mut rng, ar, ac, lda, f64::NAN);
                    let b = mat(&mut rng, ar, ac, lda, f64::NAN);
                    let ldc = n + 2;
                    for two in [false, true] {
                        let mut c = mat(&mut rng, n, n, ldc, -9.0);
                        for j in 0..n {
                            for i in 0..n {
                                let inside = if lo { i >= j } else { i <= j };
                                if !inside {
                                    c[i + j * ldc] = 42.0;
                                } else if beta == 0.0 {
                                    c[i + j * ldc] = f64::NAN;
                                }
                            }
                        }
                        let c0 = c.clone();
                        let (ni, ki, lai, lci) = (n as c_int, k as c_int, lda as c_int, ldc as c_int);
                        // SAFETY: arrays sized for the dimensions passed.
                        unsafe {
                            if two {
                                dsyr2k_(
                                    &ch(u),
                                    &ch(t),
                                    &ni,
                                    &ki,
                                    &alpha,
                                    a.as_ptr(),
                                    &lai,
                                    b.as_ptr(),
                                    &lai,
                                    &beta,
                                    c.as_mut_ptr(),
                                    &lci,
                                )
                            } else {
                                dsyrk_(
                                    &ch(u),
                                    &ch(t),
                                    &ni,
                                    &ki,
                                    &alpha,
                                    a.as_ptr(),
                                    &lai,
                                    &beta,
                                    c.as_mut_ptr(),
                                    &lci,
                                )
                            }
                        };
                        for j in 0..n {
                            for i in 0..n {
                                let inside = if lo { i >= j } else { i <= j };
                                if !inside {
                                    assert_eq!(c[i + j * ldc], 42.0);
                                    continue;
                                }
                                let mut s = 0.0;
                                for l in 0..k {
                                    s += if two {
                                        op(&a, lda, nt, i, l) * op(&b, lda, nt, j, l)
                                            + op(&b, lda, nt, i, l) * op(&a, lda, nt, j, l)
                                    } else {
                                        op(&a, lda, nt, i, l) * op(&a, lda, nt, j, l)
                                    };
                                }
                                let old = if beta == 0.0 { 0.0 } else { beta * c0[i + j * ldc] };
                                assert!(
                                    close(c[i + j * ldc], old + alpha * s, 1e-13),
                                    "{n} {k} {u} {t} {two}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn dot_with_increments() {
    let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let y = [0.5, -1.0, 2.0, 0.0, 1.0, 3.0];
    let (n3, n6, n0) = (3, 6, 0);
    // SAFETY: arrays sized for the dimensions passed.
    unsafe {
        assert_eq!(
            ddot_(&n6, x.as_ptr(), &1, y.as_ptr(), &1),
            0.5 - 2.0 + 6.0 + 0.0 + 5.0 + 18.0
        );
        // x[0], x[2], x[4] with y backwards (y[4], y[2], y[0]).
        assert_eq!(
            ddot_(&n3, x.as_ptr(), &2, y.as_ptr(), &-2),
            1.0 + 3.0 * 2.0 + 5.0 * 0.5
        );
        assert_eq!(
            ddot_(&n3, x.as_ptr(), &0, y.as_ptr(), &1),
            1.0 * (0.5 - 1.0 + 2.0)
        );
        assert_eq!(ddot_(&n0, x.as_ptr(), &1, y.as_ptr(), &1), 0.0);
        let xf = [1.0f32, 2.0];
        assert_eq!(sdot_(&2, xf.as_ptr(), &1, xf.as_ptr(), &1), 5.0);
    }
}

/// A random symmetric positive definite matrix (column-major, `n × n`).
fn spd(rng: &mut Lcg, n: usize) -> Vec<f64> {
    let r = mat(rng, n, n, n, 0.0);
    let mut a = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            a[i + j * n] =
                (0..n).map(|l| r[i + l * n] * r[j + l * n]).sum::<f64>() + if i == j { 0.5 } else { 0.0 };
        }
    }
    a
}

#[test]
fn potrf_reconstructs_and_potrs_solves() {
    let mut rng = Lcg(4);
    let n = 6usize;
    let full = spd(&mut rng, n);
    for &u in b"LU" {
        let lo = u == b'L';
        let lda = n + 1;
        let mut a = vec![f64::NAN; lda * n];
        for j in 0..n {
            for i in 0..n {
                if (i >= j) == lo || i == j {
                    a[i + j * lda] = full[i + j * n];
                } else {
                    a[i + j * lda] = 77.0;
                }
            }
        }
        let (ni, li) = (n as c_int, lda as c_int);
        let mut info = -1;
        // SAFETY: arrays sized for the dimensions passed.
        unsafe { dpotrf_(&ch(u), &ni, a.as_mut_ptr(), &li, &mut info) };
        assert_eq!(info, 0);
        // L[i, j] (i ≥ j): the factor with A = L Lᵀ.
        let l = |i: usize, j: usize| if lo { a[i + j * lda] } else { a[j + i * lda] };
        for j in 0..n {
            for i in 0..n {
                let s: f64 = (0..=i.min(j)).map(|k| l(i, k) * l(j, k)).sum();
                assert!(close(s, full[i + j * n], 1e-12));
                if (i >= j) != lo && i != j {
                    assert_eq!(a[i + j * lda], 77.0, "other triangle touched");
                }
            }
            assert!(l(j, j) > 0.0);
        }
        let nrhs = 3usize;
        let ldb = n + 2;
        let b0 = mat(&mut rng, n, nrhs, ldb, 5.0);
        let mut x = b0.clone();
        let (nr, lb) = (nrhs as c_int, ldb as c_int);
        // SAFETY: arrays sized for the dimensions passed.
        unsafe { dpotrs_(&ch(u), &ni, &nr, a.as_ptr(), &li, x.as_mut_ptr(), &lb, &mut info) };
        assert_eq!(info, 0);
        for c in 0..nrhs {
            for i in 0..n {
                let s: f64 = (0..n).map(|j| full[i + j * n] * x[j + c * ldb]).sum();
                assert!(close(s, b0[i + c * ldb], 1e-10));
            }
        }
    }
    // Not positive definite at order 3.
    let mut a = vec![4.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0];
    let mut info = 0;
    // SAFETY: a 3 × 3 array.
    unsafe { dpotrf_(&ch(b'L'), &3, a.as_mut_ptr(), &3, &mut info) };
    assert_eq!(info, 3);
    // Invalid uplo and lda.
    // SAFETY: as above.
    unsafe { dpotrf_(&ch(b'X'), &3, a.as_mut_ptr(), &3, &mut info) };
    assert_eq!(info, -1);
    // SAFETY: as above.
    unsafe { dpotrf_(&ch(b'L'), &3, a.as_mut_ptr(), &2, &mut info) };
    assert_eq!(info, -4);
}

#[allow(clippy::too_many_arguments)]
fn syevr(
    jobz: u8,
    range: u8,
    uplo: u8,
    n: usize,
    a: &mut [f64],
    lda: usize,
    vl: f64,
    vu: f64,
    il: i32,
    iu: i32,
) -> (i32, usize, Vec<f64>, Vec<f64>) {
    let (mut m, mut info): (c_int, c_int) = (0, 0);
    // Fresh outputs hold 0, so untouched outputs compare as zeros.
    let mut w = vec![0.0; n.max(1)];
    let mut z = vec![0.0; n.max(1) * n.max(1)];
    let mut isuppz = vec![0; 2 * n.max(1)];
    let (ni, li, ldz) = (n as c_int, lda as c_int, n.max(1) as c_int);
    let (mut wq, mut iwq) = (0.0, 0);
    // SAFETY: arrays sized for the dimensions passed (workspace query first).
    unsafe {
        dsyevr_(
            &ch(jobz),
            &ch(range),
            &ch(uplo),
            &ni,
            a.as_mut_ptr(),
            &li,
            &vl,
            &vu,
            &il,
            &iu,
            &0.0,
            &mut m,
            w.as_mut_ptr(),
            z.as_mut_ptr(),
            &ldz,
            isuppz.as_mut_ptr(),
            &mut wq,
            &-1,
            &mut iwq,
            &-1,
            &mut info,
        );
        if info != 0 {
            return (info, 0, w, z);
        }
        assert_eq!(wq, (26 * n).max(1) as f64);
        assert_eq!(iwq, (10 * n).max(1) as c_int);
        let mut work = vec![0.0; wq as usize];
        let mut iwork = vec![0; iwq as usize];
        dsyevr_(
            &ch(jobz),
            &ch(range),
            &ch(uplo),
            &ni,
            a.as_mut_ptr(),
            &li,
            &vl,
            &vu,
            &il,
            &iu,
            &0.0,
            &mut m,
            w.as_mut_ptr(),
            z.as_mut_ptr(),
            &ldz,
            isuppz.as_mut_ptr(),
            work.as_mut_ptr(),
            &(work.len() as c_int),
            iwork.as_mut_ptr(),
            &(iwork.len() as c_int),
            &mut info,
        );
    }
    (info, m as usize, w, z)
}

#[test]
fn syevr_eigenpairs_ascending_and_orthonormal() {
    let mut rng = Lcg(5);
    let n = 7usize;
    let r = mat(&mut rng, n, n, n, 0.0);
    let full: Vec<f64> = (0..n * n).map(|k| r[k] + r[(k % n) * n + k / n]).collect();
    for &u in b"LU" {
        let lo = u == b'L';
        let lda = n + 1;
        let mk = || {
            let mut a = vec![f64::NAN; lda * n];
            for j in 0..n {
                for i in 0..n {
                    if (i >= j) == lo || i == j {
                        a[i + j * lda] = full[i + j * n];
                    }
                }
            }
            a
        };
        let (info, m, w, z) = syevr(b'V', b'A', u, n, &mut mk(), lda, 0.0, 0.0, 0, 0);
        assert_eq!((info, m), (0, n));
        assert!(w.windows(2).all(|p| p[0] <= p[1]), "ascending");
        for k in 0..n {
            for i in 0..n {
                let av: f64 = (0..n).map(|j| full[i + j * n] * z[j + k * n]).sum();
                assert!((av - w[k] * z[i + k * n]).abs() < 1e-12);
            }
            for l in 0..n {
                let d: f64 = (0..n).map(|i| z[i + k * n] * z[i + l * n]).sum();
                assert!((d - if k == l { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        let (info, m, wn, _) = syevr(b'N', b'A', u, n, &mut mk(), lda, 0.0, 0.0, 0, 0);
        assert_eq!((info, m), (0, n));
        for k in 0..n {
            assert!((wn[k] - w[k]).abs() < 1e-12);
        }
        // Index range 2..=4 (1-based).
        let (info, m, wi, zi) = syevr(b'V', b'I', u, n, &mut mk(), lda, 0.0, 0.0, 2, 4);
        assert_eq!((info, m), (0, 3));
        for k in 0..3 {
            assert!((wi[k] - w[k + 1]).abs() < 1e-12);
            let dotp: f64 = (0..n).map(|i| zi[i + k * n] * z[i + (k + 1) * n]).sum();
            assert!((dotp.abs() - 1.0).abs() < 1e-10);
        }
        // Value range (w[1], w[4]] holds w[2], w[3], w[4].
        let (info, m, wv, _) = syevr(
            b'N',
            b'V',
            u,
            n,
            &mut mk(),
            lda,
            0.5 * (w[1] + w[2]),
            w[4] + 1e-9,
            0,
            0,
        );
        assert_eq!((info, m), (0, 3));
        assert!((wv[0] - w[2]).abs() < 1e-12 && (wv[2] - w[4]).abs() < 1e-12);
    }
    // Invalid arguments.
    let mut a = vec![1.0; 4];
    assert_eq!(syevr(b'X', b'A', b'L', 2, &mut a, 2, 0.0, 0.0, 0, 0).0, -1);
    assert_eq!(syevr(b'V', b'A', b'L', 2, &mut a, 1, 0.0, 0.0, 0, 0).0, -6);
    assert_eq!(syevr(b'V', b'I', b'L', 2, &mut a, 2, 0.0, 0.0, 2, 1).0, -10);
    assert_eq!(
        syevr(b'V', b'A', b'L', 0, &mut a, 1, 0.0, 0.0, 0, 0),
        (0, 0, vec![0.0], vec![0.0])
    );
}

/// Checks `A = U Σ Vᵀ` with `k` columns/rows used, orthonormality and descending order.
#[allow(clippy::too_many_arguments)]
fn check_svd(
    a: &[f64],
    lda: usize,
    m: usize,
    n: usize,
    s: &[f64],
    u: &[f64],
    ldu: usize,
    vt: &[f64],
    ldvt: usize,
) {
    let mn = m.min(n);
    assert!(
        s.windows(2).all(|p| p[0] >= p[1]) && s[mn - 1] >= 0.0,
        "descending"
    );
    for j in 0..n {
        for i in 0..m {
            let r: f64 = (0..mn).map(|k| u[i + k * ldu] * s[k] * vt[k + j * ldvt]).sum();
            assert!((r - a[i + j * lda]).abs() < 1e-12, "reconstruction");
        }
    }
    for k in 0..mn {
        for l in 0..mn {
            let du: f64 = (0..m).map(|i| u[i + k * ldu] * u[i + l * ldu]).sum();
            let dv: f64 = (0..n).map(|j| vt[k + j * ldvt] * vt[l + j * ldvt]).sum();
            let e = if k == l { 1.0 } else { 0.0 };
            assert!((du - e).abs() < 1e-12 && (dv - e).abs() < 1e-12, "orthonormal");
        }
    }
}

#[test]
fn gesdd_and_gesvd_reconstruct() {
    let mut rng = Lcg(6);
    for &(m, n) in &[(5usize, 3usize), (3, 5), (4, 4), (1, 3)] {
        let mn = m.min(n);
        let lda = m + 1;
        let a0 = mat(&mut rng, m, n, lda, 0.0);
        // (jobu, jobvt) pairs; gesdd uses equal pairs.
        for &(ju, jv, dd) in &[
            (b'A', b'A', true),
            (b'S', b'S', true),
            (b'O', b'O', true),
            (b'N', b'N', true),
            (b'A', b'A', false),
            (b'S', b'S', false),
            (b'O', b'S', false),
            (b'S', b'O', false),
            (b'A', b'N', false),
            (b'N', b'A', false),
            (b'N', b'N', false),
        ] {
            let mut a = a0.clone();
            let (ldu, ldvt) = (m + 2, n + 1);
            let mut s = vec![0.0; mn];
            let mut u = vec![f64::NAN; ldu * m];
            let mut vt = vec![f64::NAN; ldvt * n];
            let (mi, ni, li, lui, lvi) = (m as c_int, n as c_int, lda as c_int, ldu as c_int, ldvt as c_int);
            let mut info = -1;
            let mut wq = 0.0;
            let mut iwork = vec![0; 8 * mn];
            // SAFETY: arrays sized for the dimensions passed (query first).
            unsafe {
                if dd {
                    dgesdd_(
                        &ch(ju),
                        &mi,
                        &ni,
                        a.as_mut_ptr(),
                        &li,
                        s.as_mut_ptr(),
                        u.as_mut_ptr(),
                        &lui,
                        vt.as_mut_ptr(),
                        &lvi,
                        &mut wq,
                        &-1,
                        iwork.as_mut_ptr(),
                        &mut info,
                    );
                } else {
                    dgesvd_(
                        &ch(ju),
                        &ch(jv),
                        &mi,
                        &ni,
                        a.as_mut_ptr(),
                        &li,
                        s.as_mut_ptr(),
                        u.as_mut_ptr(),
                        &lui,
                        vt.as_mut_ptr(),
                        &lvi,
                        &mut wq,
                        &-1,
                        &mut info,
                    );
                }
                assert_eq!(info, 0);
                assert!(wq >= 1.0);
                let mut work = vec![0.0; wq as usize];
                let lw = work.len() as c_int;
                if dd {
                    dgesdd_(
                        &ch(ju),
                        &mi,
                        &ni,
                        a.as_mut_ptr(),
                        &li,
                        s.as_mut_ptr(),
                        u.as_mut_ptr(),
                        &lui,
                        vt.as_mut_ptr(),
                        &lvi,
                        work.as_mut_ptr(),
                        &lw,
                        iwork.as_mut_ptr(),
                        &mut info,
                    );
                } else {
                    dgesvd_(
                        &ch(ju),
                        &ch(jv),
                        &mi,
                        &ni,
                        a.as_mut_ptr(),
                        &li,
                        s.as_mut_ptr(),
                        u.as_mut_ptr(),
                        &lui,
                        vt.as_mut_ptr(),
                        &lvi,
                        work.as_mut_ptr(),
                        &lw,
                        &mut info,
                    );
                }
            }
            assert_eq!(info, 0);
            // Where each factor ended up ('O' in gesdd: U over A if m ≥ n, else Vᵀ over A).
            let (u_in_a, vt_in_a) = if dd && ju == b'O' {
                (m >= n, m < n)
            } else {
                (ju == b'O', jv == b'O')
            };
            if ju == b'N' {
                if jv == b'A' {
                    // Only Vᵀ (all of it): orthonormal rows, ‖A v_k‖ = σ_k.
                    for k in 0..n {
                        for l in 0..n {
                            let d: f64 = (0..n).map(|j| vt[k + j * ldvt] * vt[l + j * ldvt]).sum();
                            assert!((d - if k == l { 1.0 } else { 0.0 }).abs() < 1e-12, "full Vt");
                        }
                    }
                    for k in 0..mn {
                        let nrm = (0..m)
                            .map(|i| {
                                (0..n)
                                    .map(|j| a0[i + j * lda] * vt[k + j * ldvt])
                                    .sum::<f64>()
                                    .powi(2)
                            })
                            .sum::<f64>()
                            .sqrt();
                        assert!((nrm - s[k]).abs() < 1e-12);
                    }
                }
                // The singular values agree with a run that also computes the vectors.
                let mut s2 = vec![0.0; mn];
                let mut a2 = a0.clone();
                let mut w = vec![0.0; 64];
                // SAFETY: as above.
                unsafe {
                    dgesvd_(
                        &ch(b'S'),
                        &ch(b'S'),
                        &mi,
                        &ni,
                        a2.as_mut_ptr(),
                        &li,
                        s2.as_mut_ptr(),
                        u.as_mut_ptr(),
                        &lui,
                        vt.as_mut_ptr(),
                        &lvi,
                        w.as_mut_ptr(),
                        &64,
                        &mut info,
                    );
                }
                assert_eq!(info, 0);
                for k in 0..mn {
                    assert!((s[k] - s2[k]).abs() < 1e-12);
                }
                continue;
            }
            let (uu, ldu_eff) = if u_in_a { (&a, lda) } else { (&u, ldu) };
            if jv == b'N' {
                // Only U: check Uᵀ A = Σ Vᵀ has orthogonal rows of norms σ.
                for k in 0..mn {
                    let row: Vec<f64> = (0..n)
                        .map(|j| (0..m).map(|i| uu[i + k * ldu_eff] * a0[i + j * lda]).sum())
                        .collect();
                    let nrm = row.iter().map(|v| v * v).sum::<f64>().sqrt();
                    assert!((nrm - s[k]).abs() < 1e-12);
                }
                continue;
            }
            let (vv, ldvt_eff) = if vt_in_a { (&a, lda) } else { (&vt, ldvt) };
            check_svd(&a0, lda, m, n, &s, uu, ldu_eff, vv, ldvt_eff);
            if ju == b'A' {
                for k in 0..m {
                    for l in 0..m {
                        let d: f64 = (0..m).map(|i| u[i + k * ldu] * u[i + l * ldu]).sum();
                        assert!((d - if k == l { 1.0 } else { 0.0 }).abs() < 1e-12, "full U");
                    }
                }
            }
            if jv == b'A' {
                for k in 0..n {
                    for l in 0..n {
                        let d: f64 = (0..n).map(|j| vt[k + j * ldvt] * vt[l + j * ldvt]).sum();
                        assert!((d - if k == l { 1.0 } else { 0.0 }).abs() < 1e-12, "full Vt");
                    }
                }
            }
        }
    }
    // Invalid: both 'O' in gesvd; lwork too small.
    let mut a = vec![1.0; 4];
    let (mut s, mut u, mut vt, mut w) = (vec![0.0; 2], vec![0.0; 4], vec![0.0; 4], vec![0.0; 1]);
    let mut info = 0;
    // SAFETY: 2 × 2 arrays.
    unsafe {
        dgesvd_(
            &ch(b'O'),
            &ch(b'O'),
            &2,
            &2,
            a.as_mut_ptr(),
            &2,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &2,
            vt.as_mut_ptr(),
            &2,
            w.as_mut_ptr(),
            &1,
            &mut info,
        );
        assert_eq!(info, -2);
        dgesvd_(
            &ch(b'A'),
            &ch(b'A'),
            &2,
            &2,
            a.as_mut_ptr(),
            &2,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &2,
            vt.as_mut_ptr(),
            &2,
            w.as_mut_ptr(),
            &1,
            &mut info,
        );
        assert_eq!(info, -13);
    }
}

#[test]
fn gesv_solves_with_valid_pivots() {
    let mut rng = Lcg(7);
    let n = 6usize;
    let lda = n + 1;
    let a0 = mat(&mut rng, n, n, lda, 0.0);
    let nrhs = 2usize;
    let ldb = n + 3;
    let b0 = mat(&mut rng, n, nrhs, ldb, 0.0);
    let (mut a, mut x) = (a0.clone(), b0.clone());
    let mut ipiv = vec![0; n];
    let mut info = -1;
    let (ni, nr, li, lb) = (n as c_int, nrhs as c_int, lda as c_int, ldb as c_int);
    // SAFETY: arrays sized for the dimensions passed.
    unsafe {
        dgesv_(
            &ni,
            &nr,
            a.as_mut_ptr(),
            &li,
            ipiv.as_mut_ptr(),
            x.as_mut_ptr(),
            &lb,
            &mut info,
        )
    };
    assert_eq!(info, 0);
    for (i, &p) in ipiv.iter().enumerate() {
        assert!(p as usize > i && p as usize <= n, "ipiv[{i}] = {p}");
    }
    for c in 0..nrhs {
        for i in 0..n {
            let s: f64 = (0..n).map(|j| a0[i + j * lda] * x[j + c * ldb]).sum();
            assert!(close(s, b0[i + c * ldb], 1e-11));
        }
    }
    // P A = L U with the row swaps of ipiv applied in order; |L| ≤ 1 (partial pivoting).
    let mut pa = a0.clone();
    for (i, &p) in ipiv.iter().enumerate() {
        for j in 0..n {
            pa.swap(i + j * lda, p as usize - 1 + j * lda);
        }
    }
    for j in 0..n {
        for i in 0..n {
            let s: f64 = (0..=i.min(j))
                .map(|k| if k == i { 1.0 } else { a[i + k * lda] } * a[k + j * lda])
                .sum();
            assert!(close(s, pa[i + j * lda], 1e-12));
            if i > j {
                assert!(a[i + j * lda].abs() <= 1.0 + 1e-15);
            }
        }
    }
    // Exactly singular: second column zero.
    let mut a = vec![1.0, 2.0, 0.0, 0.0];
    let mut b = vec![1.0, 1.0];
    let mut ipiv = vec![0; 2];
    // SAFETY: 2 × 2 arrays.
    unsafe {
        dgesv_(
            &2,
            &1,
            a.as_mut_ptr(),
            &2,
            ipiv.as_mut_ptr(),
            b.as_mut_ptr(),
            &2,
            &mut info,
        )
    };
    assert_eq!(info, 2);
    assert_eq!(b, vec![1.0, 1.0]);
}

#[test]
fn single_precision_twins() {
    let a = [4.0f32, 1.0, 1.0, 3.0];
    let mut c = [0.0f32; 4];
    // SAFETY: 2 × 2 arrays, workspaces sized by the queries.
    unsafe {
        sgemm_(
            &ch(b'N'),
            &ch(b'T'),
            &2,
            &2,
            &2,
            &1.0,
            a.as_ptr(),
            &2,
            a.as_ptr(),
            &2,
            &0.0,
            c.as_mut_ptr(),
            &2,
        );
        assert_eq!(c, [17.0, 7.0, 7.0, 10.0]);
        let mut l = a;
        let mut info = -1;
        spotrf_(&ch(b'L'), &2, l.as_mut_ptr(), &2, &mut info);
        assert_eq!(info, 0);
        assert!((l[0] - 2.0).abs() < 1e-6 && (l[1] - 0.5).abs() < 1e-6);
        let mut e = a;
        let (mut m, mut w, mut z, mut sup) = (0, [0.0f32; 2], [0.0f32; 4], [0; 4]);
        let mut work = [0.0f32; 52];
        let mut iwork = [0; 20];
        ssyevr_(
            &ch(b'V'),
            &ch(b'A'),
            &ch(b'U'),
            &2,
            e.as_mut_ptr(),
            &2,
            &0.0,
            &0.0,
            &0,
            &0,
            &0.0,
            &mut m,
            w.as_mut_ptr(),
            z.as_mut_ptr(),
            &2,
            sup.as_mut_ptr(),
            work.as_mut_ptr(),
            &52,
            iwork.as_mut_ptr(),
            &20,
            &mut info,
        );
        assert_eq!((info, m), (0, 2));
        let r = (1.25f32).sqrt();
        assert!((w[0] - (3.5 - r)).abs() < 1e-5 && (w[1] - (3.5 + r)).abs() < 1e-5);
        let mut g = a;
        let (mut s, mut u, mut vt) = ([0.0f32; 2], [0.0f32; 4], [0.0f32; 4]);
        let mut wq = 0.0f32;
        sgesdd_(
            &ch(b'A'),
            &2,
            &2,
            g.as_mut_ptr(),
            &2,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &2,
            vt.as_mut_ptr(),
            &2,
            &mut wq,
            &-1,
            iwork.as_mut_ptr(),
            &mut info,
        );
        let mut work = vec![0.0f32; wq as usize];
        sgesdd_(
            &ch(b'A'),
            &2,
            &2,
            g.as_mut_ptr(),
            &2,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &2,
            vt.as_mut_ptr(),
            &2,
            work.as_mut_ptr(),
            &(work.len() as c_int),
            iwork.as_mut_ptr(),
            &mut info,
        );
        assert_eq!(info, 0);
        assert!((s[0] - (3.5 + r)).abs() < 1e-5 && (s[1] - (3.5 - r)).abs() < 1e-5);
    }
}
