//! Tests of the exported eigen-decomposition (syevr) and SVD drivers (gesdd, gesvd) against
//! the LAPACK definitions.

use core::ffi::c_int;

use lapack_shim::*;

mod common;
use common::*;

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
