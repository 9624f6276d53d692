//! Tests of the exported BLAS symbols (gemm, gemv, symv, syrk, syr2k, dot) against their
//! definitions.

use core::ffi::c_int;

use lapack_shim::*;

mod common;
use common::*;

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
