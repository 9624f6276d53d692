//! The clarabel backend: an SDP in clarabel's cone form (A x + s = b, s in the nonnegative
//! cone for the scalar bounds and in PSD triangle cones for the LMIs, each LMI scaled as the
//! module documentation of [`super`] says), the solve, and the mapping of its status.

use lapack_shim as _;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, PSDTriangleConeT, SolverStatus,
    SupportedConeT,
};

use super::SdpError;
use super::affine::Affine;
use super::problem::{LmiMargin, Problem, SdpReport, SdpSettings, SdpStatus, Solution};

impl Problem {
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
        for (_, f) in self.lmis() {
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
            direct_solve_method: "faer".into(),
            time_limit: settings.time_limit_s.unwrap_or(f64::INFINITY),
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &self.objective, &a, &b, &cones, clarabel_settings)
            .map_err(|e| SdpError::Setup(e.to_string()))?;
        solver.solve();
        let x = solver.solution.x.clone();
        let info = &solver.info;
        let lmis = self
            .lmis()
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
            status: status(solver.solution.status),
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

/// The solver's status in words.
fn status(status: SolverStatus) -> SdpStatus {
    match status {
        SolverStatus::Solved => SdpStatus::Solved,
        SolverStatus::AlmostSolved => SdpStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => SdpStatus::Infeasible,
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => SdpStatus::Unbounded,
        SolverStatus::MaxIterations | SolverStatus::MaxTime => SdpStatus::IterationLimit,
        _ => SdpStatus::NumericalFailure,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sdp::Affine;
    use faer::Mat;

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
