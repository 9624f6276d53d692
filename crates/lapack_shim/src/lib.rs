//! Pure-Rust LAPACK/BLAS symbols for clarabel's SDP path, computed by faer.
//!
//! clarabel 0.11 (feature `sdp`) calls LAPACK and BLAS through the `lapack`/`blas` crates, which
//! declare the Fortran symbols `dsyevr_`, `dpotrf_`, … as plain `extern "C"` functions with every
//! argument by pointer and no hidden string lengths. With clarabel's `blas-src`/`lapack-src`
//! features on and no backend selected, nothing provides them; this crate does, so the build
//! needs no system BLAS, gfortran or cmake.
//!
//! Provided (each in `d` and `s` precision; the `s` routines run the same generic code in `f32`):
//!
//! | routine | what | supported |
//! | --- | --- | --- |
//! | `?syevr` | symmetric eigen-decomposition, eigenvalues ascending | `jobz` N/V; `range` A, V, I; `abstol` ignored; `isuppz` = `1..n` |
//! | `?potrf` | Cholesky | `uplo` L/U; on `info > 0` `A` is unchanged |
//! | `?potrs` | solve with the Cholesky factor | `uplo` L/U |
//! | `?gesdd` | SVD, singular values descending | `jobz` A, S, O, N; `iwork` unused |
//! | `?gesvd` | SVD, singular values descending | `jobu`/`jobvt` A, S, O, N |
//! | `?gesv` | LU with partial pivoting and solve | LAPACK `ipiv` |
//! | `?gemm`, `?gemv`, `?symv`, `?syrk`, `?syr2k`, `?dot` | BLAS 1–3 | all `trans`/`uplo`, any `ld`, negative increments |
//!
//! Conventions: column-major arrays with leading dimensions; character arguments compared
//! case-insensitively; invalid arguments give `info = -i` (BLAS routines, which have no `info`,
//! then return without touching their outputs, where the reference BLAS would call `XERBLA`);
//! workspace queries (`lwork = -1`, and `liwork = -1` for `?syevr`) write LAPACK's minimal
//! sizes to `work[0]` / `iwork[0]` (the implementation allocates its own scratch and never
//! reads `work`). A panic inside the shim never crosses the FFI boundary: it is caught and
//! reported as `info =` [`PANIC_INFO`].
//!
//! The crate that links clarabel must reference this crate (`use lapack_shim as _;`), or the
//! linker drops it and the symbols are missing.

#![deny(missing_docs)]

use core::ffi::{c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

mod blas;
mod lapack;
mod util;

/// `info` value reported when a Rust panic was caught inside a routine (an internal bug).
pub const PANIC_INFO: c_int = -9999;

/// Runs an internal routine, catching panics, and returns its LAPACK `info`.
fn guard(f: impl FnOnce() -> util::Res) -> c_int {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => 0,
        Ok(Err(info)) => info,
        Err(_) => PANIC_INFO,
    }
}

/// Writes `info` through a possibly null pointer.
///
/// # Safety
/// `info` must be null or valid for one write.
unsafe fn set_info(info: *mut c_int, v: c_int) {
    if !info.is_null() {
        // SAFETY: non-null and valid for one write by the caller's contract.
        unsafe { info.write(v) };
    }
}

macro_rules! export_syevr {
    ($name:ident, $t:ty) => {
        /// LAPACK `?syevr`: eigenvalues (ascending) and optionally eigenvectors of a symmetric
        /// matrix; see the crate documentation for the supported options.
        ///
        /// # Safety
        /// LAPACK's contract: every pointer valid for the extents implied by the dimension
        /// arguments, output arrays not aliasing inputs.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            jobz: *const c_char,
            range: *const c_char,
            uplo: *const c_char,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            vl: *const $t,
            vu: *const $t,
            il: *const c_int,
            iu: *const c_int,
            abstol: *const $t,
            m: *mut c_int,
            w: *mut $t,
            z: *mut $t,
            ldz: *const c_int,
            isuppz: *mut c_int,
            work: *mut $t,
            lwork: *const c_int,
            iwork: *mut c_int,
            liwork: *const c_int,
            info: *mut c_int,
        ) {
            // SAFETY: the caller's LAPACK contract is forwarded unchanged.
            let r = guard(|| unsafe {
                lapack::syevr::<$t>(
                    jobz, range, uplo, n, a, lda, vl, vu, il, iu, abstol, m, w, z, ldz, isuppz, work, lwork,
                    iwork, liwork,
                )
            });
            // SAFETY: `info` is valid for a write by the caller's contract.
            unsafe { set_info(info, r) };
        }
    };
}
export_syevr!(dsyevr_, f64);
export_syevr!(ssyevr_, f32);

macro_rules! export_potrf {
    ($name:ident, $t:ty) => {
        /// LAPACK `?potrf`: Cholesky factorization of a symmetric positive definite matrix.
        ///
        /// # Safety
        /// LAPACK's contract: every pointer valid for the extents implied by the dimension
        /// arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            uplo: *const c_char,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            info: *mut c_int,
        ) {
            // SAFETY: the caller's LAPACK contract is forwarded unchanged.
            let r = guard(|| unsafe { lapack::potrf::<$t>(uplo, n, a, lda) });
            // SAFETY: `info` is valid for a write by the caller's contract.
            unsafe { set_info(info, r) };
        }
    };
}
export_potrf!(dpotrf_, f64);
export_potrf!(spotrf_, f32);

macro_rules! export_potrs {
    ($name:ident, $t:ty) => {
        /// LAPACK `?potrs`: solves `A X = B` with the factor computed by `?potrf`.
        ///
        /// # Safety
        /// LAPACK's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `B` not aliasing `A`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            uplo: *const c_char,
            n: *const c_int,
            nrhs: *const c_int,
            a: *const $t,
            lda: *const c_int,
            b: *mut $t,
            ldb: *const c_int,
            info: *mut c_int,
        ) {
            // SAFETY: the caller's LAPACK contract is forwarded unchanged.
            let r = guard(|| unsafe { lapack::potrs::<$t>(uplo, n, nrhs, a, lda, b, ldb) });
            // SAFETY: `info` is valid for a write by the caller's contract.
            unsafe { set_info(info, r) };
        }
    };
}
export_potrs!(dpotrs_, f64);
export_potrs!(spotrs_, f32);

macro_rules! export_gesdd {
    ($name:ident, $t:ty) => {
        /// LAPACK `?gesdd`: singular value decomposition (singular values descending).
        ///
        /// # Safety
        /// LAPACK's contract: every pointer valid for the extents implied by the dimension
        /// arguments, output arrays not aliasing each other or `A`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            jobz: *const c_char,
            m: *const c_int,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            s: *mut $t,
            u: *mut $t,
            ldu: *const c_int,
            vt: *mut $t,
            ldvt: *const c_int,
            work: *mut $t,
            lwork: *const c_int,
            iwork: *mut c_int,
            info: *mut c_int,
        ) {
            // SAFETY: the caller's LAPACK contract is forwarded unchanged.
            let r = guard(|| unsafe {
                lapack::gesdd::<$t>(jobz, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork, iwork)
            });
            // SAFETY: `info` is valid for a write by the caller's contract.
            unsafe { set_info(info, r) };
        }
    };
}
export_gesdd!(dgesdd_, f64);
export_gesdd!(sgesdd_, f32);

macro_rules! export_gesvd {
    ($name:ident, $t:ty) => {
        /// LAPACK `?gesvd`: singular value decomposition (singular values descending).
        ///
        /// # Safety
        /// LAPACK's contract: every pointer valid for the extents implied by the dimension
        /// arguments, output arrays not aliasing each other or `A`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            jobu: *const c_char,
            jobvt: *const c_char,
            m: *const c_int,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            s: *mut $t,
            u: *mut $t,
            ldu: *const c_int,
            vt: *mut $t,
            ldvt: *const c_int,
            work: *mut $t,
            lwork: *const c_int,
            info: *mut c_int,
        ) {
            // SAFETY: the caller's LAPACK contract is forwarded unchanged.
            let r = guard(|| unsafe {
                lapack::gesvd::<$t>(jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork)
            });
            // SAFETY: `info` is valid for a write by the caller's contract.
            unsafe { set_info(info, r) };
        }
    };
}
export_gesvd!(dgesvd_, f64);
export_gesvd!(sgesvd_, f32);

macro_rules! export_gesv {
    ($name:ident, $t:ty) => {
        /// LAPACK `?gesv`: solves `A X = B` by LU factorization with partial pivoting.
        ///
        /// # Safety
        /// LAPACK's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `B` and `ipiv` not aliasing `A`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            n: *const c_int,
            nrhs: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            ipiv: *mut c_int,
            b: *mut $t,
            ldb: *const c_int,
            info: *mut c_int,
        ) {
            // SAFETY: the caller's LAPACK contract is forwarded unchanged.
            let r = guard(|| unsafe { lapack::gesv::<$t>(n, nrhs, a, lda, ipiv, b, ldb) });
            // SAFETY: `info` is valid for a write by the caller's contract.
            unsafe { set_info(info, r) };
        }
    };
}
export_gesv!(dgesv_, f64);
export_gesv!(sgesv_, f32);

macro_rules! export_gemm {
    ($name:ident, $t:ty) => {
        /// BLAS `?gemm`: `C ← α op(A) op(B) + β C`.
        ///
        /// # Safety
        /// BLAS's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `C` not aliasing `A` or `B`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            transa: *const c_char,
            transb: *const c_char,
            m: *const c_int,
            n: *const c_int,
            k: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            b: *const $t,
            ldb: *const c_int,
            beta: *const $t,
            c: *mut $t,
            ldc: *const c_int,
        ) {
            // SAFETY: the caller's BLAS contract is forwarded unchanged.
            let _ = guard(|| unsafe {
                blas::gemm::<$t>(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc)
            });
        }
    };
}
export_gemm!(dgemm_, f64);
export_gemm!(sgemm_, f32);

macro_rules! export_gemv {
    ($name:ident, $t:ty) => {
        /// BLAS `?gemv`: `y ← α op(A) x + β y`.
        ///
        /// # Safety
        /// BLAS's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `y` not aliasing `A` or `x`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            trans: *const c_char,
            m: *const c_int,
            n: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            x: *const $t,
            incx: *const c_int,
            beta: *const $t,
            y: *mut $t,
            incy: *const c_int,
        ) {
            // SAFETY: the caller's BLAS contract is forwarded unchanged.
            let _ = guard(|| unsafe { blas::gemv::<$t>(trans, m, n, alpha, a, lda, x, incx, beta, y, incy) });
        }
    };
}
export_gemv!(dgemv_, f64);
export_gemv!(sgemv_, f32);

macro_rules! export_symv {
    ($name:ident, $t:ty) => {
        /// BLAS `?symv`: `y ← α A x + β y`, `A` symmetric (the `uplo` triangle referenced).
        ///
        /// # Safety
        /// BLAS's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `y` not aliasing `A` or `x`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            uplo: *const c_char,
            n: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            x: *const $t,
            incx: *const c_int,
            beta: *const $t,
            y: *mut $t,
            incy: *const c_int,
        ) {
            // SAFETY: the caller's BLAS contract is forwarded unchanged.
            let _ = guard(|| unsafe { blas::symv::<$t>(uplo, n, alpha, a, lda, x, incx, beta, y, incy) });
        }
    };
}
export_symv!(dsymv_, f64);
export_symv!(ssymv_, f32);

macro_rules! export_syrk {
    ($name:ident, $t:ty) => {
        /// BLAS `?syrk`: `C ← α op(A) op(A)ᵀ + β C` on the `uplo` triangle.
        ///
        /// # Safety
        /// BLAS's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `C` not aliasing `A`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            uplo: *const c_char,
            trans: *const c_char,
            n: *const c_int,
            k: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            beta: *const $t,
            c: *mut $t,
            ldc: *const c_int,
        ) {
            // SAFETY: the caller's BLAS contract is forwarded unchanged.
            let _ = guard(|| unsafe { blas::syrk::<$t>(uplo, trans, n, k, alpha, a, lda, beta, c, ldc) });
        }
    };
}
export_syrk!(dsyrk_, f64);
export_syrk!(ssyrk_, f32);

macro_rules! export_syr2k {
    ($name:ident, $t:ty) => {
        /// BLAS `?syr2k`: `C ← α (op(A) op(B)ᵀ + op(B) op(A)ᵀ) + β C` on the `uplo` triangle.
        ///
        /// # Safety
        /// BLAS's contract: every pointer valid for the extents implied by the dimension
        /// arguments, `C` not aliasing `A` or `B`.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            uplo: *const c_char,
            trans: *const c_char,
            n: *const c_int,
            k: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            b: *const $t,
            ldb: *const c_int,
            beta: *const $t,
            c: *mut $t,
            ldc: *const c_int,
        ) {
            // SAFETY: the caller's BLAS contract is forwarded unchanged.
            let _ = guard(|| unsafe {
                blas::syr2k::<$t>(uplo, trans, n, k, alpha, a, lda, b, ldb, beta, c, ldc)
            });
        }
    };
}
export_syr2k!(dsyr2k_, f64);
export_syr2k!(ssyr2k_, f32);

macro_rules! export_dot {
    ($name:ident, $t:ty) => {
        /// BLAS `?dot`: `xᵀ y` (0 for `n ≤ 0`; NaN if an argument pointer is null).
        ///
        /// # Safety
        /// BLAS's contract: every pointer valid for the extents implied by `n` and the
        /// increments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            n: *const c_int,
            x: *const $t,
            incx: *const c_int,
            y: *const $t,
            incy: *const c_int,
        ) -> $t {
            // SAFETY: the caller's BLAS contract is forwarded unchanged.
            match catch_unwind(AssertUnwindSafe(|| unsafe {
                blas::dot::<$t>(n, x, incx, y, incy)
            })) {
                Ok(Ok(v)) => v,
                _ => <$t as util::Scalar>::nan_(),
            }
        }
    };
}
export_dot!(ddot_, f64);
export_dot!(sdot_, f32);
