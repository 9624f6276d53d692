//! Pointer, scalar and argument helpers shared by the BLAS and LAPACK routines.

use core::ffi::{c_char, c_int};
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A real floating-point type the shim is generic over (`f32` and `f64`).
pub(crate) trait Scalar:
    faer::traits::RealField
    + Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + PartialOrd
    + Send
    + Sync
    + 'static
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// A workspace size written to `work[0]` by a workspace query.
    fn from_usize(n: usize) -> Self;
    /// A quiet NaN (returned by `?dot` if it ever fails internally).
    fn nan_() -> Self;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn from_usize(n: usize) -> Self {
        n as f64
    }
    fn nan_() -> Self {
        f64::NAN
    }
}

impl Scalar for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn from_usize(n: usize) -> Self {
        n as f32
    }
    fn nan_() -> Self {
        f32::NAN
    }
}

/// Result of an internal routine: `Err(info)` carries the LAPACK `info` value
/// (negative: the position of the first invalid argument; positive: a numerical failure).
pub(crate) type Res = Result<(), c_int>;

/// Reads a scalar argument passed by pointer; a null pointer is reported as invalid argument `pos`.
///
/// # Safety
/// `p` must be null or valid for reads.
pub(crate) unsafe fn rd<T: Copy>(p: *const T, pos: c_int) -> Result<T, c_int> {
    if p.is_null() {
        Err(-pos)
    } else {
        // SAFETY: non-null and, by the caller's contract, valid for reads.
        Ok(unsafe { p.read() })
    }
}

/// Reads a character argument (upper-cased, as LAPACK's `LSAME` compares case-insensitively).
///
/// # Safety
/// `p` must be null or valid for reads.
pub(crate) unsafe fn rd_char(p: *const c_char, pos: c_int) -> Result<u8, c_int> {
    // SAFETY: forwarded caller contract.
    let c = unsafe { rd(p, pos) }?;
    Ok((c as u8).to_ascii_uppercase())
}

/// Reads a dimension argument (must be ≥ 0).
///
/// # Safety
/// `p` must be null or valid for reads.
pub(crate) unsafe fn rd_dim(p: *const c_int, pos: c_int) -> Result<usize, c_int> {
    // SAFETY: forwarded caller contract.
    let v = unsafe { rd(p, pos) }?;
    usize::try_from(v).map_err(|_| -pos)
}

/// Reads a leading dimension argument, which must be at least `max(1, min_rows)`.
///
/// # Safety
/// `p` must be null or valid for reads.
pub(crate) unsafe fn rd_ld(p: *const c_int, min_rows: usize, pos: c_int) -> Result<usize, c_int> {
    // SAFETY: forwarded caller contract.
    let v = unsafe { rd(p, pos) }?;
    match usize::try_from(v) {
        Ok(ld) if ld >= min_rows.max(1) => Ok(ld),
        _ => Err(-pos),
    }
}

/// Length of a column-major `rows × cols` array with leading dimension `ld`.
pub(crate) fn mat_len(rows: usize, cols: usize, ld: usize) -> usize {
    if rows == 0 || cols == 0 {
        0
    } else {
        ld * (cols - 1) + rows
    }
}

/// A column-major array argument as a slice (empty for an empty matrix).
///
/// # Safety
/// Unless the array is empty, `p` must be valid for reads of `mat_len(rows, cols, ld)` elements
/// that nothing writes to while the slice lives.
pub(crate) unsafe fn mat_ref<'a, T>(
    p: *const T,
    rows: usize,
    cols: usize,
    ld: usize,
    pos: c_int,
) -> Result<&'a [T], c_int> {
    let len = mat_len(rows, cols, ld);
    if len == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(-pos)
    } else {
        // SAFETY: non-null, and valid for `len` reads by the caller's contract.
        Ok(unsafe { core::slice::from_raw_parts(p, len) })
    }
}

/// A column-major array argument as a mutable slice (empty for an empty matrix).
///
/// # Safety
/// Unless the array is empty, `p` must be valid for reads and writes of
/// `mat_len(rows, cols, ld)` elements that nothing else accesses while the slice lives.
pub(crate) unsafe fn mat_mut<'a, T>(
    p: *mut T,
    rows: usize,
    cols: usize,
    ld: usize,
    pos: c_int,
) -> Result<&'a mut [T], c_int> {
    let len = mat_len(rows, cols, ld);
    if len == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(-pos)
    } else {
        // SAFETY: non-null, valid and unaliased for `len` elements by the caller's contract.
        Ok(unsafe { core::slice::from_raw_parts_mut(p, len) })
    }
}

/// Reads a vector increment (must be non-zero, as in the reference BLAS).
///
/// # Safety
/// `p` must be null or valid for reads.
pub(crate) unsafe fn rd_inc(p: *const c_int, pos: c_int) -> Result<isize, c_int> {
    // SAFETY: forwarded caller contract.
    let v = unsafe { rd(p, pos) }?;
    if v == 0 { Err(-pos) } else { Ok(v as isize) }
}

/// Number of elements spanned by a BLAS vector of `n` entries with increment `inc`.
pub(crate) fn vec_len(n: usize, inc: isize) -> usize {
    if n == 0 {
        0
    } else {
        1 + (n - 1) * inc.unsigned_abs()
    }
}

/// Storage index of entry `i` of a BLAS vector of `n` entries with increment `inc`
/// (a negative increment walks the storage backwards, as in the reference BLAS).
pub(crate) fn vec_idx(i: usize, n: usize, inc: isize) -> usize {
    if inc > 0 {
        i * inc as usize
    } else {
        (n - 1 - i) * inc.unsigned_abs()
    }
}

/// `true` for `'N'`, `false` for `'T'` or `'C'`, otherwise invalid argument `pos`.
pub(crate) fn no_trans(c: u8, pos: c_int) -> Result<bool, c_int> {
    match c {
        b'N' => Ok(true),
        b'T' | b'C' => Ok(false),
        _ => Err(-pos),
    }
}

/// `true` for `'L'`, `false` for `'U'`, otherwise invalid argument `pos`.
pub(crate) fn lower(c: u8, pos: c_int) -> Result<bool, c_int> {
    match c {
        b'L' => Ok(true),
        b'U' => Ok(false),
        _ => Err(-pos),
    }
}

/// Entry `(i, j)` of the symmetric matrix whose `lower` (or upper) triangle is stored in `a`.
pub(crate) fn sym_at<T: Copy>(a: &[T], lda: usize, lower: bool, i: usize, j: usize) -> T {
    let (r, c) = if (i >= j) == lower { (i, j) } else { (j, i) };
    a[r + c * lda]
}
