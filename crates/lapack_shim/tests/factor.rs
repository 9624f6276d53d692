//! Tests of the exported factorizations and solves (potrf, potrs, gesv) against the LAPACK
//! definitions.

use core::ffi::c_int;

use lapack_shim::*;

mod common;
use common::*;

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
