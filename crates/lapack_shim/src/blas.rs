//! Generic implementations of the BLAS routines (reference-BLAS semantics).
//!
//! Each function takes the raw FFI arguments; on an invalid argument it returns
//! `Err(-position)` and leaves every output untouched (the reference BLAS would call `XERBLA`).

use core::ffi::{c_char, c_int};

use faer::{Accum, MatMut, MatRef, Par};

use crate::util::{
    Res, Scalar, lower, mat_mut, mat_ref, no_trans, rd, rd_char, rd_dim, rd_inc, rd_ld, sym_at, vec_idx,
    vec_len,
};

/// Scales a column-major `rows × cols` block by `beta` (`beta = 0` overwrites with zeros, so
/// NaNs in the output are not propagated, as in the reference BLAS).
fn scale<T: Scalar>(c: &mut [T], rows: usize, cols: usize, ld: usize, beta: T) {
    if beta == T::ONE {
        return;
    }
    for j in 0..cols {
        for v in &mut c[j * ld..j * ld + rows] {
            *v = if beta == T::ZERO { T::ZERO } else { beta * *v };
        }
    }
}

/// Scales the `len` entries of a strided vector by `beta`, with [`scale`]'s `beta = 0` rule.
fn scale_vector<T: Scalar>(y: &mut [T], len: usize, inc: isize, beta: T) {
    for i in 0..len {
        let v = &mut y[vec_idx(i, len, inc)];
        *v = if beta == T::ZERO { T::ZERO } else { beta * *v };
    }
}

/// `C ← α op(A) op(B) + β C` (`?gemm`), the product computed by faer.
///
/// # Safety
/// BLAS contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gemm<T: Scalar>(
    transa: *const c_char,
    transb: *const c_char,
    m: *const c_int,
    n: *const c_int,
    k: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    b: *const T,
    ldb: *const c_int,
    beta: *const T,
    c: *mut T,
    ldc: *const c_int,
) -> Res {
    // SAFETY: (whole body) the scalar and array pointers are valid by the BLAS contract
    // forwarded from the caller; extents are computed from the validated dimensions.
    unsafe {
        let na = no_trans(rd_char(transa, 1)?, 1)?;
        let nb = no_trans(rd_char(transb, 2)?, 2)?;
        let m = rd_dim(m, 3)?;
        let n = rd_dim(n, 4)?;
        let k = rd_dim(k, 5)?;
        let alpha = rd(alpha, 6)?;
        let (ar, ac) = if na { (m, k) } else { (k, m) };
        let (br, bc) = if nb { (k, n) } else { (n, k) };
        let lda = rd_ld(lda, ar, 8)?;
        let ldb = rd_ld(ldb, br, 10)?;
        let beta = rd(beta, 11)?;
        let ldc = rd_ld(ldc, m, 13)?;
        if m == 0 || n == 0 {
            return Ok(());
        }
        let cs = mat_mut(c, m, n, ldc, 12)?;
        scale(cs, m, n, ldc, beta);
        if k == 0 || alpha == T::ZERO {
            return Ok(());
        }
        let a_s = mat_ref(a, ar, ac, lda, 7)?;
        let b_s = mat_ref(b, br, bc, ldb, 9)?;
        let am = MatRef::from_column_major_slice_with_stride(a_s, ar, ac, lda);
        let bm = MatRef::from_column_major_slice_with_stride(b_s, br, bc, ldb);
        let am = if na { am } else { am.transpose() };
        let bm = if nb { bm } else { bm.transpose() };
        let cm = MatMut::from_column_major_slice_with_stride_mut(cs, m, n, ldc);
        faer::linalg::matmul::matmul(cm, Accum::Add, am, bm, alpha, Par::Seq);
        Ok(())
    }
}

/// `y ← α op(A) x + β y` (`?gemv`).
///
/// # Safety
/// BLAS contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gemv<T: Scalar>(
    trans: *const c_char,
    m: *const c_int,
    n: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    x: *const T,
    incx: *const c_int,
    beta: *const T,
    y: *mut T,
    incy: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `gemm`.
    unsafe {
        let nt = no_trans(rd_char(trans, 1)?, 1)?;
        let m = rd_dim(m, 2)?;
        let n = rd_dim(n, 3)?;
        let alpha = rd(alpha, 4)?;
        let lda = rd_ld(lda, m, 6)?;
        let incx = rd_inc(incx, 8)?;
        let beta = rd(beta, 9)?;
        let incy = rd_inc(incy, 11)?;
        let (lx, ly) = if nt { (n, m) } else { (m, n) };
        if m == 0 || n == 0 || (alpha == T::ZERO && beta == T::ONE) {
            return Ok(());
        }
        let ys = mat_mut(y, vec_len(ly, incy), 1, 1, 10)?;
        scale_vector(ys, ly, incy, beta);
        if alpha == T::ZERO {
            return Ok(());
        }
        let a_s = mat_ref(a, m, n, lda, 5)?;
        let xs = mat_ref(x, vec_len(lx, incx), 1, 1, 7)?;
        if nt {
            for j in 0..n {
                let t = alpha * xs[vec_idx(j, n, incx)];
                let col = &a_s[j * lda..j * lda + m];
                for (i, &aij) in col.iter().enumerate() {
                    ys[vec_idx(i, m, incy)] += t * aij;
                }
            }
        } else {
            for j in 0..n {
                let col = &a_s[j * lda..j * lda + m];
                let mut t = T::ZERO;
                for (i, &aij) in col.iter().enumerate() {
                    t += aij * xs[vec_idx(i, m, incx)];
                }
                ys[vec_idx(j, n, incy)] += alpha * t;
            }
        }
        Ok(())
    }
}

/// `y ← α A x + β y` with `A` symmetric, one triangle referenced (`?symv`).
///
/// # Safety
/// BLAS contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn symv<T: Scalar>(
    uplo: *const c_char,
    n: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    x: *const T,
    incx: *const c_int,
    beta: *const T,
    y: *mut T,
    incy: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `gemm`.
    unsafe {
        let lo = lower(rd_char(uplo, 1)?, 1)?;
        let n = rd_dim(n, 2)?;
        let alpha = rd(alpha, 3)?;
        let lda = rd_ld(lda, n, 5)?;
        let incx = rd_inc(incx, 7)?;
        let beta = rd(beta, 8)?;
        let incy = rd_inc(incy, 10)?;
        if n == 0 || (alpha == T::ZERO && beta == T::ONE) {
            return Ok(());
        }
        let ys = mat_mut(y, vec_len(n, incy), 1, 1, 9)?;
        scale_vector(ys, n, incy, beta);
        if alpha == T::ZERO {
            return Ok(());
        }
        let a_s = mat_ref(a, n, n, lda, 4)?;
        let xs = mat_ref(x, vec_len(n, incx), 1, 1, 6)?;
        for i in 0..n {
            let mut t = T::ZERO;
            for j in 0..n {
                t += sym_at(a_s, lda, lo, i, j) * xs[vec_idx(j, n, incx)];
            }
            ys[vec_idx(i, n, incy)] += alpha * t;
        }
        Ok(())
    }
}

/// Shared body of `?syrk` / `?syr2k`: `C ← α (op(A) op(B)ᵀ [+ op(B) op(A)ᵀ]) + β C` on one triangle.
#[allow(clippy::too_many_arguments)]
fn rank_k_update<T: Scalar>(
    lo: bool,
    nt: bool,
    n: usize,
    k: usize,
    alpha: T,
    a: &[T],
    lda: usize,
    b: Option<(&[T], usize)>,
    beta: T,
    c: &mut [T],
    ldc: usize,
) {
    // op(X)[i, l]: X is n × k when `nt`, else k × n.
    let at = |x: &[T], ld: usize, i: usize, l: usize| if nt { x[i + l * ld] } else { x[l + i * ld] };
    for j in 0..n {
        let rows = if lo { j..n } else { 0..j + 1 };
        for i in rows {
            let mut t = T::ZERO;
            if alpha != T::ZERO {
                for l in 0..k {
                    t += match b {
                        None => at(a, lda, i, l) * at(a, lda, j, l),
                        Some((b, ldb)) => {
                            at(a, lda, i, l) * at(b, ldb, j, l) + at(b, ldb, i, l) * at(a, lda, j, l)
                        }
                    };
                }
            }
            let v = &mut c[i + j * ldc];
            let old = if beta == T::ZERO { T::ZERO } else { beta * *v };
            *v = old + alpha * t;
        }
    }
}

/// `C ← α op(A) op(A)ᵀ + β C` on the `uplo` triangle of `C` (`?syrk`).
///
/// # Safety
/// BLAS contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn syrk<T: Scalar>(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    beta: *const T,
    c: *mut T,
    ldc: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `gemm`.
    unsafe {
        let lo = lower(rd_char(uplo, 1)?, 1)?;
        let nt = no_trans(rd_char(trans, 2)?, 2)?;
        let n = rd_dim(n, 3)?;
        let k = rd_dim(k, 4)?;
        let alpha = rd(alpha, 5)?;
        let (ar, ac) = if nt { (n, k) } else { (k, n) };
        let lda = rd_ld(lda, ar, 7)?;
        let beta = rd(beta, 8)?;
        let ldc = rd_ld(ldc, n, 10)?;
        if n == 0 || ((alpha == T::ZERO || k == 0) && beta == T::ONE) {
            return Ok(());
        }
        let a_s = mat_ref(a, ar, ac, lda, 6)?;
        let cs = mat_mut(c, n, n, ldc, 9)?;
        let alpha = if k == 0 { T::ZERO } else { alpha };
        rank_k_update(lo, nt, n, k, alpha, a_s, lda, None, beta, cs, ldc);
        Ok(())
    }
}

/// `C ← α (op(A) op(B)ᵀ + op(B) op(A)ᵀ) + β C` on the `uplo` triangle of `C` (`?syr2k`).
///
/// # Safety
/// BLAS contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn syr2k<T: Scalar>(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    b: *const T,
    ldb: *const c_int,
    beta: *const T,
    c: *mut T,
    ldc: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `gemm`.
    unsafe {
        let lo = lower(rd_char(uplo, 1)?, 1)?;
        let nt = no_trans(rd_char(trans, 2)?, 2)?;
        let n = rd_dim(n, 3)?;
        let k = rd_dim(k, 4)?;
        let alpha = rd(alpha, 5)?;
        let (ar, ac) = if nt { (n, k) } else { (k, n) };
        let lda = rd_ld(lda, ar, 7)?;
        let ldb = rd_ld(ldb, ar, 9)?;
        let beta = rd(beta, 10)?;
        let ldc = rd_ld(ldc, n, 12)?;
        if n == 0 || ((alpha == T::ZERO || k == 0) && beta == T::ONE) {
            return Ok(());
        }
        let a_s = mat_ref(a, ar, ac, lda, 6)?;
        let b_s = mat_ref(b, ar, ac, ldb, 8)?;
        let cs = mat_mut(c, n, n, ldc, 11)?;
        let alpha = if k == 0 { T::ZERO } else { alpha };
        rank_k_update(lo, nt, n, k, alpha, a_s, lda, Some((b_s, ldb)), beta, cs, ldc);
        Ok(())
    }
}

/// `xᵀ y` (`?dot`); `n ≤ 0` gives 0.
///
/// # Safety
/// BLAS contract: every pointer valid for the extents given by the dimension arguments.
pub(crate) unsafe fn dot<T: Scalar>(
    n: *const c_int,
    x: *const T,
    incx: *const c_int,
    y: *const T,
    incy: *const c_int,
) -> Result<T, c_int> {
    // SAFETY: (whole body) as in `gemm`.
    unsafe {
        let n = usize::try_from(rd(n, 1)?).unwrap_or(0);
        if n == 0 {
            return Ok(T::ZERO);
        }
        // The reference `?dot` accepts any increment, 0 included.
        let incx = rd(incx, 3)? as isize;
        let incy = rd(incy, 5)? as isize;
        let xs = mat_ref(x, vec_len(n, incx), 1, 1, 2)?;
        let ys = mat_ref(y, vec_len(n, incy), 1, 1, 4)?;
        let mut t = T::ZERO;
        for i in 0..n {
            t += xs[vec_idx(i, n, incx)] * ys[vec_idx(i, n, incy)];
        }
        Ok(t)
    }
}
