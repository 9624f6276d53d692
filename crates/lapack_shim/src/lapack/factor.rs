//! The Cholesky factorization and solve (`?potrf`, `?potrs`) and the LU solve (`?gesv`).

use core::ffi::{c_char, c_int};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltRegularization, cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::{Mat, MatMut, Par};

use crate::util::{Res, Scalar, lower, mat_mut, mat_ref, rd_char, rd_dim, rd_ld, sym_at};

/// Cholesky factorization (`?potrf`): `A = L Lᵀ` (`'L'`) or `A = Uᵀ U` (`'U'`), only the `uplo`
/// triangle read and written. If the leading minor of order `k` is not positive definite,
/// `info = k` and `A` is left unchanged.
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
pub(crate) unsafe fn potrf<T: Scalar>(
    uplo: *const c_char,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `syevr`.
    unsafe {
        let lo = lower(rd_char(uplo, 1)?, 1)?;
        let n = rd_dim(n, 2)?;
        let lda = rd_ld(lda, n, 4)?;
        if n == 0 {
            return Ok(());
        }
        let a_s = mat_mut(a, n, n, lda, 3)?;
        let mut l = Mat::<T>::from_fn(n, n, |i, j| {
            if i >= j {
                sym_at(a_s, lda, lo, i, j)
            } else {
                T::ZERO
            }
        });
        let mut buf = MemBuffer::new(cholesky_in_place_scratch::<T>(n, Par::Seq, Default::default()));
        cholesky_in_place(
            l.as_mut(),
            LltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        )
        .map_err(|e| match e {
            faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => index as c_int + 1,
        })?;
        for j in 0..n {
            for i in j..n {
                if lo {
                    a_s[i + j * lda] = l[(i, j)];
                } else {
                    a_s[j + i * lda] = l[(i, j)];
                }
            }
        }
        Ok(())
    }
}

/// Solves `A X = B` with the Cholesky factor from `?potrf` (`?potrs`).
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn potrs<T: Scalar>(
    uplo: *const c_char,
    n: *const c_int,
    nrhs: *const c_int,
    a: *const T,
    lda: *const c_int,
    b: *mut T,
    ldb: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `syevr`.
    unsafe {
        let lo = lower(rd_char(uplo, 1)?, 1)?;
        let n = rd_dim(n, 2)?;
        let nrhs = rd_dim(nrhs, 3)?;
        let lda = rd_ld(lda, n, 5)?;
        let ldb = rd_ld(ldb, n, 7)?;
        if n == 0 || nrhs == 0 {
            return Ok(());
        }
        let a_s = mat_ref(a, n, n, lda, 4)?;
        let b_s = mat_mut(b, n, nrhs, ldb, 6)?;
        // L[i, j] for i ≥ j (L = Uᵀ for 'U').
        let l = |i: usize, j: usize| if lo { a_s[i + j * lda] } else { a_s[j + i * lda] };
        for c in 0..nrhs {
            let x = &mut b_s[c * ldb..c * ldb + n];
            for i in 0..n {
                let (head, tail) = x.split_at_mut(i);
                let mut t = tail[0];
                for (k, &xk) in head.iter().enumerate() {
                    t -= l(i, k) * xk;
                }
                tail[0] = t / l(i, i);
            }
            for i in (0..n).rev() {
                let (head, tail) = x.split_at_mut(i + 1);
                let mut t = head[i];
                for (off, &xk) in tail.iter().enumerate() {
                    t -= l(i + 1 + off, i) * xk;
                }
                head[i] = t / l(i, i);
            }
        }
        Ok(())
    }
}

/// LU factorization with partial pivoting and solve (`?gesv`): `A = P L U`, `ipiv` in LAPACK's
/// sequential-swap form (1-based); `info = i` if `U(i, i)` is exactly zero (then `A` holds the
/// factors but `B` is unchanged).
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gesv<T: Scalar>(
    n: *const c_int,
    nrhs: *const c_int,
    a: *mut T,
    lda: *const c_int,
    ipiv: *mut c_int,
    b: *mut T,
    ldb: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `syevr`.
    unsafe {
        let n = rd_dim(n, 1)?;
        let nrhs = rd_dim(nrhs, 2)?;
        let lda = rd_ld(lda, n, 4)?;
        let ldb = rd_ld(ldb, n, 7)?;
        if n == 0 {
            return Ok(());
        }
        let a_s = mat_mut(a, n, n, lda, 3)?;
        let piv = mat_mut(ipiv, n, 1, n, 5)?;
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        {
            let am = MatMut::from_column_major_slice_with_stride_mut(&mut *a_s, n, n, lda);
            let mut buf = MemBuffer::new(lu_in_place_scratch::<usize, T>(
                n,
                n,
                Par::Seq,
                Default::default(),
            ));
            let _ = lu_in_place(
                am,
                &mut perm,
                &mut perm_inv,
                Par::Seq,
                MemStack::new(&mut buf),
                Default::default(),
            );
        }
        // perm[i] = original row now at position i; rewrite as sequential swaps.
        let mut cur: Vec<usize> = (0..n).collect();
        let mut at: Vec<usize> = (0..n).collect();
        for i in 0..n {
            let j = at[perm[i]];
            piv[i] = (j + 1) as c_int;
            cur.swap(i, j);
            at[cur[i]] = i;
            at[cur[j]] = j;
        }
        if let Some(k) = (0..n).find(|&k| a_s[k + k * lda] == T::ZERO) {
            return Err(k as c_int + 1);
        }
        if nrhs == 0 {
            return Ok(());
        }
        let b_s = mat_mut(b, n, nrhs, ldb, 6)?;
        for c in 0..nrhs {
            let x = &mut b_s[c * ldb..c * ldb + n];
            for (i, &p) in piv.iter().enumerate() {
                x.swap(i, p as usize - 1);
            }
            for i in 0..n {
                let (head, tail) = x.split_at_mut(i);
                for (k, &xk) in head.iter().enumerate() {
                    tail[0] -= a_s[i + k * lda] * xk;
                }
            }
            for i in (0..n).rev() {
                let (head, tail) = x.split_at_mut(i + 1);
                let mut t = head[i];
                for (off, &xk) in tail.iter().enumerate() {
                    t -= a_s[i + (i + 1 + off) * lda] * xk;
                }
                head[i] = t / a_s[i + i * lda];
            }
        }
        Ok(())
    }
}
