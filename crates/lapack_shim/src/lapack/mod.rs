//! Generic implementations of the LAPACK routines, the factorizations computed by faer.
//!
//! Argument checks follow the LAPACK reference (`info = -i` for the `i`-th argument);
//! workspace queries (`lwork = -1`, `liwork = -1`) return LAPACK's minimal sizes, which is all
//! this implementation needs (it allocates its own scratch and never reads `work`/`iwork`).
//!
//! The routines by family: the symmetric eigen-decomposition in `eigen`, the Cholesky and LU
//! factorizations with their solves in `factor`, the SVD drivers in `svd`; this module holds
//! the workspace-argument helpers they share.

use core::ffi::c_int;

use crate::util::{Res, Scalar};

mod eigen;
mod factor;
mod svd;
pub(crate) use eigen::syevr;
pub(crate) use factor::{gesv, potrf, potrs};
pub(crate) use svd::{gesdd, gesvd};

/// Writes a workspace size to `work[0]`.
///
/// # Safety
/// `work` must be null or valid for one write.
pub(super) unsafe fn put_work<T: Scalar>(work: *mut T, size: usize, pos: c_int) -> Res {
    if work.is_null() {
        return Err(-pos);
    }
    // SAFETY: non-null, valid for one write by the caller's contract.
    unsafe { work.write(T::from_usize(size)) };
    Ok(())
}

/// Writes an integer workspace size to `iwork[0]`.
///
/// # Safety
/// `iwork` must be null or valid for one write.
pub(super) unsafe fn put_iwork(iwork: *mut c_int, size: usize, pos: c_int) -> Res {
    if iwork.is_null() {
        return Err(-pos);
    }
    // SAFETY: non-null, valid for one write by the caller's contract.
    unsafe { iwork.write(c_int::try_from(size).unwrap_or(c_int::MAX)) };
    Ok(())
}

/// A workspace length argument: `Ok(None)` for a query (`-1`), else the length.
pub(super) fn work_len(v: c_int) -> Option<usize> {
    if v == -1 {
        None
    } else {
        Some(usize::try_from(v).unwrap_or(0))
    }
}
