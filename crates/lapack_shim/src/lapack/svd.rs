//! The SVD drivers (`?gesdd`, `?gesvd`) over one faer SVD.

use core::ffi::{c_char, c_int};

use faer::Mat;

use crate::util::{Res, Scalar, mat_mut, rd, rd_char, rd_dim, rd_ld};

use super::{put_work, work_len};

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
