//! Generic implementations of the LAPACK routines, the factorizations computed by faer.
//!
//! Argument checks follow the LAPACK reference (`info = -i` for the `i`-th argument);
//! workspace queries (`lwork = -1`, `liwork = -1`) return LAPACK's minimal sizes, which is all
//! this implementation needs (it allocates its own scratch and never reads `work`/`iwork`).

use core::ffi::{c_char, c_int};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltRegularization, cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::{Mat, MatMut, Par, Side};

use crate::util::{Res, Scalar, lower, mat_mut, mat_ref, rd, rd_char, rd_dim, rd_ld, sym_at};

/// Writes a workspace size to `work[0]`.
///
/// # Safety
/// `work` must be null or valid for one write.
unsafe fn put_work<T: Scalar>(work: *mut T, size: usize, pos: c_int) -> Res {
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
unsafe fn put_iwork(iwork: *mut c_int, size: usize, pos: c_int) -> Res {
    if iwork.is_null() {
        return Err(-pos);
    }
    // SAFETY: non-null, valid for one write by the caller's contract.
    unsafe { iwork.write(c_int::try_from(size).unwrap_or(c_int::MAX)) };
    Ok(())
}

/// A workspace length argument: `Ok(None)` for a query (`-1`), else the length.
fn work_len(v: c_int) -> Option<usize> {
    if v == -1 {
        None
    } else {
        Some(usize::try_from(v).unwrap_or(0))
    }
}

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

/// Which part of `U` / `Vᵀ` an SVD driver returns.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// All of it (`'A'`).
    All,
    /// The leading `min(m, n)` vectors into the output array (`'S'`).
    Some,
    /// The leading `min(m, n)` vectors over `A` (`'O'`).
    Over,
    /// None (`'N'`).
    None,
}

fn part(c: u8, pos: c_int) -> Result<Part, c_int> {
    match c {
        b'A' => Ok(Part::All),
        b'S' => Ok(Part::Some),
        b'O' => Ok(Part::Over),
        b'N' => Ok(Part::None),
        _ => Err(-pos),
    }
}

/// Computes the SVD of the `m × n` matrix in `a` and writes `s`, `U` and `Vᵀ` as asked.
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
unsafe fn svd_core<T: Scalar>(
    pu: Part,
    pv: Part,
    m: usize,
    n: usize,
    a: *mut T,
    lda: usize,
    s: *mut T,
    u: *mut T,
    ldu: usize,
    vt: *mut T,
    ldvt: usize,
    pos: [c_int; 4],
) -> Res {
    // SAFETY: (whole body) as in `syevr`.
    unsafe {
        let mn = m.min(n);
        if mn == 0 {
            return Ok(());
        }
        let a_s = mat_mut(a, m, n, lda, pos[0])?;
        let am = Mat::<T>::from_fn(m, n, |i, j| a_s[i + j * lda]);
        let ss = mat_mut(s, mn, 1, mn, pos[1])?;
        if pu == Part::None && pv == Part::None {
            let mut sv = am.as_ref().singular_values().map_err(|_| 1)?;
            sv.sort_by(|x, y| y.partial_cmp(x).unwrap_or(core::cmp::Ordering::Equal));
            ss.copy_from_slice(&sv[..mn]);
            return Ok(());
        }
        let svd = if pu == Part::All || pv == Part::All {
            am.as_ref().svd()
        } else {
            am.as_ref().thin_svd()
        }
        .map_err(|_| 1)?;
        let sd = svd.S().column_vector();
        for (i, v) in ss.iter_mut().enumerate() {
            *v = sd[i];
        }
        let (uf, vf) = (svd.U(), svd.V());
        let ucols = if pu == Part::All { m } else { mn };
        let vrows = if pv == Part::All { n } else { mn };
        match pu {
            Part::None => {}
            Part::Over => {
                for j in 0..ucols {
                    for i in 0..m {
                        a_s[i + j * lda] = uf[(i, j)];
                    }
                }
            }
            _ => {
                let us = mat_mut(u, m, ucols, ldu, pos[2])?;
                for j in 0..ucols {
                    for i in 0..m {
                        us[i + j * ldu] = uf[(i, j)];
                    }
                }
            }
        }
        match pv {
            Part::None => {}
            Part::Over => {
                for j in 0..n {
                    for i in 0..vrows {
                        a_s[i + j * lda] = vf[(j, i)];
                    }
                }
            }
            _ => {
                let vs = mat_mut(vt, vrows, n, ldvt, pos[3])?;
                for j in 0..n {
                    for i in 0..vrows {
                        vs[i + j * ldvt] = vf[(j, i)];
                    }
                }
            }
        }
        Ok(())
    }
}

/// SVD, divide-and-conquer driver interface (`?gesdd`); singular values descending.
/// `jobz` `'A'`, `'S'`, `'O'` (U over `A` if `m ≥ n`, else Vᵀ over `A`) and `'N'`.
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gesdd<T: Scalar>(
    jobz: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    s: *mut T,
    u: *mut T,
    ldu: *const c_int,
    vt: *mut T,
    ldvt: *const c_int,
    work: *mut T,
    lwork: *const c_int,
    _iwork: *mut c_int,
) -> Res {
    // SAFETY: (whole body) as in `syevr`.
    unsafe {
        let job = part(rd_char(jobz, 1)?, 1)?;
        let m = rd_dim(m, 2)?;
        let n = rd_dim(n, 3)?;
        let lda = rd_ld(lda, m, 5)?;
        let (mn, mx) = (m.min(n), m.max(n));
        let wide = m < n;
        let need_u = matches!(job, Part::All | Part::Some) || (job == Part::Over && wide);
        let ldu = rd(ldu, 8)?;
        if ldu < 1 || (need_u && (ldu as i64) < m as i64) {
            return Err(-8);
        }
        let ldvt = rd(ldvt, 10)?;
        let vt_rows = match job {
            Part::All => n,
            Part::Some => mn,
            Part::Over if !wide => n,
            _ => 0,
        };
        if ldvt < 1 || (ldvt as i64) < vt_rows as i64 {
            return Err(-10);
        }
        let minw = if mn == 0 {
            1
        } else {
            match job {
                Part::None => 3 * mn + mx.max(7 * mn),
                Part::Over => 3 * mn + mx.max(5 * mn * mn + 4 * mn),
                Part::Some => 4 * mn * mn + 7 * mn,
                Part::All => 4 * mn * mn + 6 * mn + mx,
            }
        };
        match work_len(rd(lwork, 12)?) {
            None => return put_work(work, minw, 11),
            Some(l) if l < minw => return Err(-12),
            Some(_) => {}
        }
        let (pu, pv) = match job {
            Part::Over if wide => (Part::All, Part::Over),
            Part::Over => (Part::Over, Part::All),
            j => (j, j),
        };
        // For 'O' the non-overwritten factor is square (min(m, n) = its order).
        svd_core(
            pu,
            pv,
            m,
            n,
            a,
            lda,
            s,
            u,
            ldu as usize,
            vt,
            ldvt as usize,
            [4, 6, 7, 9],
        )?;
        put_work(work, minw, 11)
    }
}

/// SVD, QR-iteration driver interface (`?gesvd`); singular values descending.
/// `jobu` / `jobvt` each `'A'`, `'S'`, `'O'` (over `A`) or `'N'`, not both `'O'`.
///
/// # Safety
/// LAPACK contract: every pointer valid for the extents given by the dimension arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gesvd<T: Scalar>(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    s: *mut T,
    u: *mut T,
    ldu: *const c_int,
    vt: *mut T,
    ldvt: *const c_int,
    work: *mut T,
    lwork: *const c_int,
) -> Res {
    // SAFETY: (whole body) as in `syevr`.
    unsafe {
        let pu = part(rd_char(jobu, 1)?, 1)?;
        let pv = part(rd_char(jobvt, 2)?, 2)?;
        if pu == Part::Over && pv == Part::Over {
            return Err(-2);
        }
        let m = rd_dim(m, 3)?;
        let n = rd_dim(n, 4)?;
        let lda = rd_ld(lda, m, 6)?;
        let (mn, mx) = (m.min(n), m.max(n));
        let ldu = rd(ldu, 9)?;
        if ldu < 1 || (matches!(pu, Part::All | Part::Some) && (ldu as i64) < m as i64) {
            return Err(-9);
        }
        let ldvt = rd(ldvt, 11)?;
        let vt_rows = match pv {
            Part::All => n,
            Part::Some => mn,
            _ => 0,
        };
        if ldvt < 1 || (ldvt as i64) < vt_rows as i64 {
            return Err(-11);
        }
        let minw = if mn == 0 { 1 } else { (3 * mn + mx).max(5 * mn) };
        match work_len(rd(lwork, 13)?) {
            None => return put_work(work, minw, 12),
            Some(l) if l < minw => return Err(-13),
            Some(_) => {}
        }
        svd_core(
            pu,
            pv,
            m,
            n,
            a,
            lda,
            s,
            u,
            ldu as usize,
            vt,
            ldvt as usize,
            [5, 7, 8, 10],
        )?;
        put_work(work, minw, 12)
    }
}
