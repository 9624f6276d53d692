//! Helpers shared by the routine tests: deterministic random matrices, character arguments
//! and the comparison tolerance. Each test binary uses a subset of them.
#![allow(dead_code)]

use core::ffi::c_char;

/// Deterministic pseudo-random numbers in (-1, 1).
pub struct Lcg(pub u64);
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    pub fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
}

pub fn ch(c: u8) -> c_char {
    c as c_char
}

/// Column-major `rows × cols` with leading dimension `ld`, padding filled with `pad`.
pub fn mat(rng: &mut Lcg, rows: usize, cols: usize, ld: usize, pad: f64) -> Vec<f64> {
    let mut a = vec![pad; ld * cols.max(1)];
    for j in 0..cols {
        for i in 0..rows {
            a[i + j * ld] = rng.next();
        }
    }
    a
}

/// `op(X)[i, j]` of a column-major array.
pub fn op(x: &[f64], ld: usize, notrans: bool, i: usize, j: usize) -> f64 {
    if notrans { x[i + j * ld] } else { x[j + i * ld] }
}

pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}
