//! The symmetric eigen-decomposition (`?syevr`).

use core::ffi::{c_char, c_int};

use faer::{Mat, Side};

use crate::util::{Res, Scalar, lower, mat_mut, mat_ref, rd, rd_char, rd_dim, rd_ld, sym_at};

use super::{put_iwork, put_work, work_len};

/// Symmetric eigen-decomposition (`?syevr`), eigenvalues ascending.
///
/// Supports `jobz` `'N'`/`'V'`, `range` `'A'`, `'V'` (eigenvalues in `(vl, vu]`) and `'I'`
/// (the `il`-th to `iu`-th, 1-based); `abstol` is accepted and ignored (faer computes every
/// eigenpair to full accuracy); `isuppz` gets the trivial support `1..n` for every vector.
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn syevr<T: Scalar>(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    vl: *const T,
    vu: *const T,
    il: *const c_int,
    iu: *const c_int,
    _abstol: *const T,
    m: *mut c_int,
    w: *mut T,
    z: *mut T,
    ldz: *const c_int,
    isuppz: *mut c_int,
    work: *mut T,
    lwork: *const c_int,
    iwork: *mut c_int,
    liwork: *const c_int,
) -> Res {
    // SAFETY: (whole body) the pointers are valid by the LAPACK contract forwarded from the
    // caller; extents are computed from the validated dimensions.
    unsafe {
        let wantz = match rd_char(jobz, 1)? {
            b'V' => true,
            b'N' => false,
            _ => return Err(-1),
        };
        let range = rd_char(range, 2)?;
        if !matches!(range, b'A' | b'V' | b'I') {
            return Err(-2);
        }
        let lo = lower(rd_char(uplo, 3)?, 3)?;
        let n = rd_dim(n, 4)?;
        let lda = rd_ld(lda, n, 6)?;
        let (mut vlo, mut vhi) = (T::ZERO, T::ZERO);
        let (mut ilo, mut ihi) = (1usize, n);
        if range == b'V' {
            vlo = rd(vl, 7)?;
            vhi = rd(vu, 8)?;
            if n > 0 && vhi <= vlo {
                return Err(-8);
            }
        } else if range == b'I' {
            let l = rd(il, 9)?;
            let u = rd(iu, 10)?;
            if l < 1 || l as i64 > (n.max(1)) as i64 {
                return Err(-9);
            }
            if (u as i64) < (n as i64).min(l as i64) || u as i64 > n as i64 {
                return Err(-10);
            }
            ilo = l as usize;
            ihi = u as usize;
        }
        let ldz = rd(ldz, 15)?;
        if ldz < 1 || (wantz && (ldz as i64) < n as i64) {
            return Err(-15);
        }
        let ldz = ldz as usize;
        let minw = (26 * n).max(1);
        let miniw = (10 * n).max(1);
        let lw = work_len(rd(lwork, 18)?);
        let liw = work_len(rd(liwork, 20)?);
        if lw.is_none() || liw.is_none() {
            put_work(work, minw, 17)?;
            put_iwork(iwork, miniw, 19)?;
            return Ok(());
        }
        if lw.is_some_and(|l| l < minw) {
            return Err(-18);
        }
        if liw.is_some_and(|l| l < miniw) {
            return Err(-20);
        }
        if m.is_null() {
            return Err(-12);
        }
        if n == 0 {
            m.write(0);
            put_work(work, 1, 17)?;
            put_iwork(iwork, 1, 19)?;
            return Ok(());
        }
        let a_s = mat_ref(a, n, n, lda, 5)?;
        let sym = Mat::<T>::from_fn(n, n, |i, j| sym_at(a_s, lda, lo, i, j));
        let (vals, vecs) = if wantz {
            let evd = sym.as_ref().self_adjoint_eigen(Side::Lower).map_err(|_| 1)?;
            let s = evd.S().column_vector();
            let vals: Vec<T> = (0..n).map(|i| s[i]).collect();
            (vals, Some(evd.U().to_owned()))
        } else {
            let mut vals = sym
                .as_ref()
                .self_adjoint_eigenvalues(Side::Lower)
                .map_err(|_| 1)?;
            vals.sort_by(|x, y| x.partial_cmp(y).unwrap_or(core::cmp::Ordering::Equal));
            (vals, None)
        };
        let sel: Vec<usize> = match range {
            b'A' => (0..n).collect(),
            b'I' => (ilo - 1..ihi).collect(),
            _ => (0..n).filter(|&i| vals[i] > vlo && vals[i] <= vhi).collect(),
        };
        let ws = mat_mut(w, n, 1, n, 13)?;
        for (k, &i) in sel.iter().enumerate() {
            ws[k] = vals[i];
        }
        if let Some(u) = vecs
            && !sel.is_empty()
        {
            let zs = mat_mut(z, n, sel.len(), ldz, 14)?;
            for (k, &i) in sel.iter().enumerate() {
                for r in 0..n {
                    zs[r + k * ldz] = u[(r, i)];
                }
            }
            let sup = mat_mut(isuppz, 2 * sel.len(), 1, 1, 16)?;
            for k in 0..sel.len() {
                sup[2 * k] = 1;
                sup[2 * k + 1] = n as c_int;
            }
        }
        m.write(sel.len() as c_int);
        put_work(work, minw, 17)?;
        put_iwork(iwork, miniw, 19)?;
        Ok(())
    }
}
