//! A small semidefinite-programming layer over clarabel: matrix variables, LMIs assembled
//! from affine blocks, scaling before the solve, and a report of what the solver did.
//!
//! Every decision variable is a coordinate of one vector x: a scalar takes one, a symmetric
//! n×n matrix n(n+1)/2 (its upper triangle), a general r×c matrix r·c. An [`Affine`] is a
//! matrix-valued affine function F(x) = F₀ + Σₖ xₖ Fₖ, built from variables and constants by
//! products with constant matrices, sums, transposes and block assembly. An LMI is F(x) ⪰ 0
//! for a symmetric F; a strict LMI F(x) ≻ 0 is written F(x) ⪰ δ I with a margin δ > 0 that
//! is itself a variable or a constant.
//!
//! **Scaling.** Before the solve, each LMI is replaced by the congruent D F D with D
//! diagonal, D_ii = 1/√(max over F₀, Fₖ of |F_ii|) (1 where that is 0): the feasible set is
//! unchanged and the diagonal entries the solver sees are of order 1. clarabel then
//! equilibrates the whole problem (Ruiz) on top.
//!
//! **Report.** [`SdpReport`] gives the solver status, the iterations, the primal and dual
//! residuals and costs, and the minimum eigenvalue of every LMI at the returned point,
//! computed from the unscaled F(x) by our own symmetric eigen solver.

use lapack_shim as _;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, PSDTriangleConeT, SolverStatus,
    SupportedConeT,
};
use faer::Mat;
use thiserror::Error;

/// Errors of building or solving an SDP.
#[derive(Debug, Error)]
pub enum SdpError {
    /// Two affine expressions of different shapes were combined.
    #[error("{what}: shapes {left:?} and {right:?} do not fit")]
    Shape {
        /// The operation.
        what: &'static str,
        /// Shape of the left operand.
        left: (usize, usize),
        /// Shape of the right operand.
        right: (usize, usize),
    },
    /// An LMI's matrix is not symmetric.
    #[error(
        "LMI {name:?} is not symmetric (largest asymmetry {asymmetry:.3e} against entries up to {size:.3e})"
    )]
    NotSymmetric {
        /// The LMI.
        name: String,
        /// max |F − Fᵀ|.
        asymmetry: f64,
        /// max |F|.
        size: f64,
    },
    /// Data with NaN or infinity.
    #[error("LMI {name:?} has a non-finite coefficient")]
    NonFinite {
        /// The LMI.
        name: String,
    },
    /// clarabel refused the problem.
    #[error("the SDP solver refused the problem: {0}")]
    Setup(String),
    /// The eigenvalues of an LMI at the solution could not be computed.
    #[error("eigenvalues of LMI {name:?} at the solution: {message}")]
    Eigen {
        /// The LMI.
        name: String,
        /// Why.
        message: String,
    },
}

/// A scalar decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScalarVar {
    index: usize,
}

/// A symmetric matrix decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SymVar {
    offset: usize,
    dim: usize,
}

/// A general (rectangular) matrix decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MatVar {
    offset: usize,
    rows: usize,
    cols: usize,
}

impl SymVar {
    /// Its dimension n.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Coordinate of entry (i, j), i ≤ j.
    fn coordinate(&self, i: usize, j: usize) -> usize {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        self.offset + j * (j + 1) / 2 + i
    }
}

/// A matrix-valued affine function F(x) = F₀ + Σₖ xₖ Fₖ of the decision variables.
#[derive(Debug, Clone)]
pub struct Affine {
    rows: usize,
    cols: usize,
    constant: Mat<f64>,
    /// (coordinate k, Fₖ), sorted by k, each k once.
    terms: Vec<(usize, Mat<f64>)>,
}

impl Affine {
    /// The zero r×c matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self::constant(Mat::zeros(rows, cols))
    }

    /// A constant matrix.
    pub fn constant(m: Mat<f64>) -> Self {
        Self {
            rows: m.nrows(),
            cols: m.ncols(),
            constant: m,
            terms: Vec::new(),
        }
    }

    /// c·I (n×n).
    pub fn identity(n: usize, c: f64) -> Self {
        Self::constant(Mat::from_fn(n, n, |i, j| if i == j { c } else { 0.0 }))
    }

    /// The symmetric matrix variable X itself.
    pub fn sym(x: SymVar) -> Self {
        let n = x.dim;
        let mut terms = Vec::with_capacity(n * (n + 1) / 2);
        for j in 0..n {
            for i in 0..=j {
                let mut e = Mat::zeros(n, n);
                e[(i, j)] = 1.0;
                e[(j, i)] = 1.0;
                terms.push((x.coordinate(i, j), e));
            }
        }
        Self {
            rows: n,
            cols: n,
            constant: Mat::zeros(n, n),
            terms,
        }
    }

    /// The general matrix variable itself.
    pub fn mat(x: MatVar) -> Self {
        let mut terms = Vec::with_capacity(x.rows * x.cols);
        for i in 0..x.rows {
            for j in 0..x.cols {
                let mut e = Mat::zeros(x.rows, x.cols);
                e[(i, j)] = 1.0;
                terms.push((x.offset + i * x.cols + j, e));
            }
        }
        Self {
            rows: x.rows,
            cols: x.cols,
            constant: Mat::zeros(x.rows, x.cols),
            terms,
        }
    }

    /// t·M for a scalar variable t and a constant M.
    pub fn scalar(t: ScalarVar, m: Mat<f64>) -> Self {
        Self {
            rows: m.nrows(),
            cols: m.ncols(),
            constant: Mat::zeros(m.nrows(), m.ncols()),
            terms: vec![(t.index, m)],
        }
    }

    /// Shape (rows, columns).
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    fn map(&self, f: impl Fn(&Mat<f64>) -> Mat<f64>) -> Self {
        let constant = f(&self.constant);
        Self {
            rows: constant.nrows(),
            cols: constant.ncols(),
            terms: self.terms.iter().map(|(k, m)| (*k, f(m))).collect(),
            constant,
        }
    }

    /// L·F.
    pub fn left(&self, l: &Mat<f64>) -> Result<Self, SdpError> {
        if l.ncols() != self.rows {
            return Err(SdpError::Shape {
                what: "left product",
                left: (l.nrows(), l.ncols()),
                right: self.shape(),
            });
        }
        Ok(self.map(|m| l * m))
    }

    /// F·R.
    pub fn right(&self, r: &Mat<f64>) -> Result<Self, SdpError> {
        if r.nrows() != self.cols {
            return Err(SdpError::Shape {
                what: "right product",
                left: self.shape(),
                right: (r.nrows(), r.ncols()),
            });
        }
        Ok(self.map(|m| m * r))
    }

    /// Fᵀ.
    pub fn transpose(&self) -> Self {
        self.map(|m| m.transpose().to_owned())
    }

    /// c·F.
    pub fn scale(&self, c: f64) -> Self {
        self.map(|m| m * faer::Scale(c))
    }

    /// F + G.
    pub fn add(&self, other: &Self) -> Result<Self, SdpError> {
        if self.shape() != other.shape() {
            return Err(SdpError::Shape {
                what: "sum",
                left: self.shape(),
                right: other.shape(),
            });
        }
        let mut terms: Vec<(usize, Mat<f64>)> = Vec::with_capacity(self.terms.len() + other.terms.len());
        let (mut i, mut j) = (0, 0);
        while i < self.terms.len() || j < other.terms.len() {
            let a = self.terms.get(i);
            let b = other.terms.get(j);
            match (a, b) {
                (Some((ka, ma)), Some((kb, mb))) if ka == kb => {
                    terms.push((*ka, ma + mb));
                    i += 1;
                    j += 1;
                }
                (Some((ka, ma)), Some((kb, _))) if ka < kb => {
                    terms.push((*ka, ma.clone()));
                    i += 1;
                }
                (Some((ka, ma)), None) => {
                    terms.push((*ka, ma.clone()));
                    i += 1;
                }
                (_, Some((kb, mb))) => {
                    terms.push((*kb, mb.clone()));
                    j += 1;
                }
                (None, None) => unreachable!("loop condition"),
            }
        }
        Ok(Self {
            rows: self.rows,
            cols: self.cols,
            constant: &self.constant + &other.constant,
            terms,
        })
    }

    /// F + Fᵀ (square F).
    pub fn herm(&self) -> Result<Self, SdpError> {
        self.add(&self.transpose())
    }

    /// Block matrix from rows of blocks; every block in a block row has the same number of
    /// rows, every block in a block column the same number of columns.
    pub fn block(rows: &[Vec<Self>]) -> Result<Self, SdpError> {
        let ncols_blocks = rows.first().map_or(0, Vec::len);
        let heights: Vec<usize> = rows.iter().map(|r| r.first().map_or(0, |b| b.rows)).collect();
        let widths: Vec<usize> = rows
            .first()
            .map_or_else(Vec::new, |r| r.iter().map(|b| b.cols).collect());
        for row in rows {
            if row.len() != ncols_blocks {
                return Err(SdpError::Shape {
                    what: "block row length",
                    left: (row.len(), 0),
                    right: (ncols_blocks, 0),
                });
            }
        }
        let total_rows: usize = heights.iter().sum();
        let total_cols: usize = widths.iter().sum();
        let mut result = Self::zeros(total_rows, total_cols);
        let mut r0 = 0;
        for (bi, row) in rows.iter().enumerate() {
            let mut c0 = 0;
            for (bj, block) in row.iter().enumerate() {
                if block.shape() != (heights[bi], widths[bj]) {
                    return Err(SdpError::Shape {
                        what: "block",
                        left: block.shape(),
                        right: (heights[bi], widths[bj]),
                    });
                }
                let place = |m: &Mat<f64>| {
                    let mut big = Mat::zeros(total_rows, total_cols);
                    big.as_mut()
                        .submatrix_mut(r0, c0, heights[bi], widths[bj])
                        .copy_from(m);
                    big
                };
                let placed = block.map(place);
                result = result.add(&placed)?;
                c0 += widths[bj];
            }
            r0 += heights[bi];
        }
        Ok(result)
    }

    /// F(x) at a point.
    pub fn value(&self, x: &[f64]) -> Mat<f64> {
        let mut v = self.constant.clone();
        for (k, m) in &self.terms {
            v += m * faer::Scale(x[*k]);
        }
        v
    }
}

pub use formats::SdpSettings;

pub use formats::{LmiMargin, SdpReport, SdpStatus};

/// The outcome of clarabel's status, in words.
fn status_of(status: SolverStatus) -> SdpStatus {
    match status {
        SolverStatus::Solved => SdpStatus::Solved,
        SolverStatus::AlmostSolved => SdpStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => SdpStatus::Infeasible,
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => SdpStatus::Unbounded,
        SolverStatus::MaxIterations | SolverStatus::MaxTime => SdpStatus::IterationLimit,
        _ => SdpStatus::NumericalFailure,
    }
}

/// An SDP: minimise cᵀx subject to LMIs F_i(x) ⪰ 0 and scalar bounds.
#[derive(Debug, Clone, Default)]
pub struct Problem {
    coordinates: usize,
    objective: Vec<f64>,
    lmis: Vec<(String, Affine)>,
    /// (coordinate, upper bound): x_k ≤ bound.
    upper_bounds: Vec<(usize, f64)>,
}

/// The answer: the point and the report.
#[derive(Debug, Clone)]
pub struct Solution {
    x: Vec<f64>,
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
        if asymmetry > 1e-9 * size.max(f64::MIN_POSITIVE) {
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

    /// Solves the problem with clarabel.
    pub fn solve(&self, settings: &SdpSettings) -> Result<Solution, SdpError> {
        let n = self.coordinates;
        // Rows of A (as column lists) and b, cone by cone: A x + s = b, s ∈ K.
        let mut columns: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        let mut b: Vec<f64> = Vec::new();
        let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
        let bound_rows = self.upper_bounds.len();
        if bound_rows > 0 {
            for &(k, bound) in &self.upper_bounds {
                columns[k].push((b.len(), 1.0));
                b.push(bound);
            }
            cones.push(NonnegativeConeT(bound_rows));
        }
        let sqrt2 = std::f64::consts::SQRT_2;
        for (_, f) in &self.lmis {
            let d = diagonal_scaling(f);
            let dim = f.rows;
            let base = b.len();
            let row = |i: usize, j: usize| base + j * (j + 1) / 2 + i;
            for j in 0..dim {
                for i in 0..=j {
                    let w = d[i] * d[j] * if i == j { 1.0 } else { sqrt2 };
                    b.push(w * f.constant[(i, j)]);
                }
            }
            for (k, m) in &f.terms {
                for j in 0..dim {
                    for i in 0..=j {
                        let v = m[(i, j)];
                        if v != 0.0 {
                            let w = d[i] * d[j] * if i == j { 1.0 } else { sqrt2 };
                            columns[*k].push((row(i, j), -w * v));
                        }
                    }
                }
            }
            cones.push(PSDTriangleConeT(dim));
        }
        let m = b.len();
        let mut colptr = Vec::with_capacity(n + 1);
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        colptr.push(0);
        for col in &mut columns {
            col.sort_by_key(|(r, _)| *r);
            for &(r, v) in col.iter() {
                rowval.push(r);
                nzval.push(v);
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(m, n, colptr, rowval, nzval);
        let p = CscMatrix::<f64>::zeros((n, n));
        let clarabel_settings = DefaultSettings::<f64> {
            verbose: settings.verbose,
            max_iter: settings.max_iter,
            tol_gap_abs: settings.tolerance,
            tol_gap_rel: settings.tolerance,
            tol_feas: settings.tolerance,
            presolve_enable: false,
            chordal_decomposition_enable: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &self.objective, &a, &b, &cones, clarabel_settings)
            .map_err(|e| SdpError::Setup(e.to_string()))?;
        solver.solve();
        let x = solver.solution.x.clone();
        let info = &solver.info;
        let lmis = self
            .lmis
            .iter()
            .map(|(name, f)| {
                let value = f.value(&x);
                let eig =
                    lti::linalg::symmetric_eigenvalues(value.as_ref()).map_err(|e| SdpError::Eigen {
                        name: name.clone(),
                        message: e.to_string(),
                    })?;
                let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
                let norm = eig.iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
                Ok(LmiMargin {
                    name: name.clone(),
                    dim: f.rows,
                    min_eigenvalue: min,
                    relative_margin: min / norm.max(1.0),
                })
            })
            .collect::<Result<Vec<_>, SdpError>>()?;
        let report = SdpReport {
            status: status_of(solver.solution.status),
            iterations: solver.solution.iterations,
            primal_residual: info.res_primal,
            dual_residual: info.res_dual,
            primal_objective: info.cost_primal,
            dual_objective: info.cost_dual,
            variables: n,
            lmis,
            solve_time_s: solver.solution.solve_time,
        };
        Ok(Solution { x, report })
    }
}

/// D_ii = 1/√(max over F₀ and the Fₖ of |F_ii|), 1 where that is 0 (see the module docs).
fn diagonal_scaling(f: &Affine) -> Vec<f64> {
    (0..f.rows)
        .map(|i| {
            let size = std::iter::once(&f.constant)
                .chain(f.terms.iter().map(|(_, m)| m))
                .fold(0.0_f64, |acc, m| acc.max(m[(i, i)].abs()));
            if size > 0.0 { 1.0 / size.sqrt() } else { 1.0 }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ‖G‖∞ of G = 1/(s+1) (= 1) by the bounded-real LMI: min γ s.t. P ⪰ 0 and
    /// [2(−1)P, P, 1; P, −γ, 0; 1, 0, −γ] ⪯ 0.
    #[test]
    fn bounded_real_lmi_of_first_order_system() {
        let mut problem = Problem::new();
        let p = problem.sym(1);
        let g = problem.scalar();
        let a = Mat::from_fn(1, 1, |_, _| -1.0);
        let one = Mat::from_fn(1, 1, |_, _| 1.0);
        let pa = Affine::sym(p).right(&a).unwrap().herm().unwrap();
        let m = Affine::block(&[
            vec![pa, Affine::sym(p), Affine::constant(one.clone())],
            vec![
                Affine::sym(p),
                Affine::scalar(g, one.clone()).scale(-1.0),
                Affine::zeros(1, 1),
            ],
            vec![
                Affine::constant(one.clone()),
                Affine::zeros(1, 1),
                Affine::scalar(g, one.clone()).scale(-1.0),
            ],
        ])
        .unwrap();
        problem.lmi("brl", m.scale(-1.0)).unwrap();
        problem.lmi("P", Affine::sym(p)).unwrap();
        problem.minimize_scalar(g, 1.0);
        let s = problem.solve(&SdpSettings::default()).unwrap();
        assert!(s.report.status.is_solved(), "{:?}", s.report);
        assert!((s.scalar(g) - 1.0).abs() < 1e-6, "γ = {}", s.scalar(g));
    }
}
