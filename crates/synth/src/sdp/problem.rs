//! An SDP as a problem to build: variables, objective, LMIs and scalar bounds; the solver's
//! settings, and the report of what it did.

use faer::Mat;

use super::SdpError;
use super::affine::{Affine, MatVar, ScalarVar, SymVar};

/// Largest asymmetry max |F − Fᵀ|, relative to the largest entry, of an LMI's data.
const ASYMMETRY_TOL: f64 = 1e-9;

pub use formats::{LmiMargin, SdpReport, SdpSettings, SdpStatus};

/// An SDP: minimise cᵀx subject to LMIs F_i(x) ⪰ 0 and scalar bounds.
#[derive(Debug, Clone, Default)]
pub struct Problem {
    /// Number of decision coordinates.
    pub(super) coordinates: usize,
    /// c.
    pub(super) objective: Vec<f64>,
    /// The LMIs F_i(x) ⪰ 0 with their names (each F_i symmetric).
    pub(super) lmis: Vec<(String, Affine)>,
    /// (coordinate, upper bound): x_k ≤ bound.
    pub(super) upper_bounds: Vec<(usize, f64)>,
}

/// The answer: the point and the report.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The point x.
    pub(super) x: Vec<f64>,
    /// What the solver did.
    pub report: SdpReport,
}

impl Solution {
    /// The value of a scalar variable.
    pub fn scalar(&self, t: ScalarVar) -> f64 {
        self.x[t.index]
    }

    /// The value of a symmetric variable.
    pub fn sym(&self, v: SymVar) -> Mat<f64> {
        Mat::from_fn(v.dim, v.dim, |i, j| self.x[v.coordinate(i, j)])
    }

    /// The value of a general matrix variable.
    pub fn mat(&self, v: MatVar) -> Mat<f64> {
        Mat::from_fn(v.rows, v.cols, |i, j| self.x[v.offset + i * v.cols + j])
    }
}

impl Problem {
    /// An empty problem.
    pub fn new() -> Self {
        Self::default()
    }

    fn grow(&mut self, count: usize) -> usize {
        let offset = self.coordinates;
        self.coordinates += count;
        self.objective.resize(self.coordinates, 0.0);
        offset
    }

    /// A new scalar variable.
    pub fn scalar(&mut self) -> ScalarVar {
        ScalarVar { index: self.grow(1) }
    }

    /// A new symmetric n×n variable.
    pub fn sym(&mut self, n: usize) -> SymVar {
        SymVar {
            offset: self.grow(n * (n + 1) / 2),
            dim: n,
        }
    }

    /// A new r×c variable.
    pub fn mat(&mut self, rows: usize, cols: usize) -> MatVar {
        MatVar {
            offset: self.grow(rows * cols),
            rows,
            cols,
        }
    }

    /// Adds w·t to the objective.
    pub fn minimize_scalar(&mut self, t: ScalarVar, w: f64) {
        self.objective[t.index] += w;
    }

    /// Adds w·tr X to the objective.
    pub fn minimize_trace(&mut self, x: SymVar, w: f64) {
        for i in 0..x.dim {
            self.objective[x.coordinate(i, i)] += w;
        }
    }

    /// t ≤ bound.
    pub fn upper_bound(&mut self, t: ScalarVar, bound: f64) {
        self.upper_bounds.push((t.index, bound));
    }

    /// The LMI F(x) ⪰ 0, named for the report. F must be symmetric.
    pub fn lmi(&mut self, name: impl Into<String>, f: Affine) -> Result<(), SdpError> {
        let name = name.into();
        if f.rows != f.cols {
            return Err(SdpError::Shape {
                what: "LMI (must be square)",
                left: f.shape(),
                right: f.shape(),
            });
        }
        let mut asymmetry: f64 = 0.0;
        let mut size: f64 = 0.0;
        for m in std::iter::once(&f.constant).chain(f.terms.iter().map(|(_, m)| m)) {
            for j in 0..m.ncols() {
                for i in 0..m.nrows() {
                    if !m[(i, j)].is_finite() {
                        return Err(SdpError::NonFinite { name });
                    }
                    asymmetry = asymmetry.max((m[(i, j)] - m[(j, i)]).abs());
                    size = size.max(m[(i, j)].abs());
                }
            }
        }
        if asymmetry > ASYMMETRY_TOL * size.max(f64::MIN_POSITIVE) {
            return Err(SdpError::NotSymmetric {
                name,
                asymmetry,
                size,
            });
        }
        // Products Nᵀ M N are symmetric only up to rounding: keep the symmetric part.
        let f = f.add(&f.transpose())?.scale(0.5);
        self.lmis.push((name, f));
        Ok(())
    }

    /// Number of LMIs.
    pub fn lmi_count(&self) -> usize {
        self.lmis.len()
    }

    /// The LMIs F_i(x) ⪰ 0 as added (symmetrised), with their names.
    pub fn lmis(&self) -> &[(String, Affine)] {
        &self.lmis
    }
}
