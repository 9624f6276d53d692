//! The quasi-LPV factorisation (27)–(30) of the spatial reduced model, the extension of (48)
//! to N joints.
//!
//! With x = [q; q̇] (25) and the attitude R and h_cm fixed for the evaluation,
//! −H⁻¹ (c_h + g_h) = [Ρ_pos Ρ_vel] x + r exactly, where
//!
//! * **velocity block** Ρ_vel = −H⁻¹ C(q, q̇). The base twist is affine in q̇ and the
//!   Newton–Euler bias quadratic in the velocities, so c_h(q̇) = L q̇ + Q(q̇, q̇) with L
//!   linear in h_cm (the gyroscopic part) and Q a symmetric bilinear form (c_h vanishes at
//!   q̇ = 0; g_h is the part at q̇ = 0). The choice here is column j of C = Q(q̇, e_j) + L e_j,
//!   so that C q̇ = Q(q̇, q̇) + L q̇ = c_h. By polarisation it is exact from three evaluations:
//!   Q(q̇, e_j) + L e_j = (c_h(q̇ + e_j) − c_h(q̇) − c_h(−e_j)) / 2 (e_j in rad/s).
//! * **position block** Ρ_pos = −H⁻¹ K with the telescoping secant K: with p₀ = 0 and
//!   p_j = (q₁, …, q_j, 0, …, 0), column j of K = (g_h(p_j) − g_h(p_{j−1})) / q_j, so that
//!   K q = g_h(q) − g_h(0) exactly. Where |q_j| < [`SECANT_FLOOR`] the quotient would lose
//!   its digits to cancellation and is replaced by the central difference of g_h in q_j at
//!   p_{j−1} + (q_j / 2) e_j, its midpoint value (an O(q_j³) defect in K q).
//! * **remainder** r = −H⁻¹ g_h(0): the angular-momentum term at q = 0 (same R, h_cm), which
//!   no factor of x can carry; a controller feeds it forward as it does q̈_d in (39).
//!
//! The ρ of (30) are the entries of the lower block row [Ρ_pos Ρ_vel], row by row as in (48):
//! ρ_{2N·i + j} is entry (i, j) (0-based), so l = N·2N. They depend on x and, through
//! Rᵀ h_cm, on the base attitude: a scheduling signal the controller must measure. With
//! h_cm = 0, g_h = 0: the position block and r vanish and L = 0.
//!
//! The choice is not unique: C may be changed by any S(q, q̇) with S q̇ = 0 (the
//! Christoffel form of the planar model, ffsms::lpv, is another), K by any matrix that
//! annihilates q (the joint order of the telescoping is one such choice), and part of the
//! remainder could be moved into K where g_h(0) lies in its range.

use ffsms::ModelError;
use ffsms::nalgebra::{Cholesky, DMatrix, DVector, UnitQuaternion, Vector3};
use ffsms::spatial::{Robot, RobotError, SpatialReducedModel};

/// Below this |q_j| (rad) column j of K is the midpoint derivative instead of the secant.
pub const SECANT_FLOOR: f64 = 1e-4;

/// The step (rad) of the central difference that replaces the secant near q_j = 0.
const DERIVATIVE_STEP: f64 = 1e-5;

/// The factorisation at one state: H and the blocks of the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct Factorisation {
    /// H*(q).
    pub h: DMatrix<f64>,
    /// Ρ_pos = −H⁻¹ K (N × N).
    pub position: DMatrix<f64>,
    /// Ρ_vel = −H⁻¹ C (N × N).
    pub velocity: DMatrix<f64>,
    /// r = −H⁻¹ g_h(0) (N).
    pub remainder: DVector<f64>,
}

impl Factorisation {
    /// ρ of (30): the rows of [Ρ_pos Ρ_vel] one after the other (N·2N values).
    pub fn rho(&self) -> Vec<f64> {
        let n = self.h.nrows();
        (0..n)
            .flat_map(|i| {
                (0..2 * n).map(move |j| {
                    if j < n {
                        self.position[(i, j)]
                    } else {
                        self.velocity[(i, j - n)]
                    }
                })
            })
            .collect()
    }

    /// [Ρ_pos Ρ_vel] x + r, the q̈ of (26) without the input, at x = [q; q̇].
    pub fn drift(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        let q = DVector::from_column_slice(q);
        let qd = DVector::from_column_slice(qd);
        &self.position * q + &self.velocity * qd + &self.remainder
    }
}

/// The quasi-LPV form (28) of a spatial robot at a fixed angular momentum h_cm.
#[derive(Debug, Clone)]
pub struct SpatialQuasiLpv {
    model: SpatialReducedModel,
    h_cm: Vector3<f64>,
}

impl SpatialQuasiLpv {
    /// The factorisation of `robot`'s reduced model (1) at `h_cm` (N m s, inertial axes).
    pub fn new(robot: &Robot, h_cm: Vector3<f64>) -> Result<Self, RobotError> {
        Ok(Self {
            model: SpatialReducedModel::new(robot)?,
            h_cm,
        })
    }

    /// N.
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// h_cm.
    pub fn h_cm(&self) -> Vector3<f64> {
        self.h_cm
    }

    /// The reduced model, for evaluations of its own.
    pub fn model_mut(&mut self) -> &mut SpatialReducedModel {
        &mut self.model
    }

    fn c_h(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        q: &[f64],
        qd: &[f64],
    ) -> Result<DVector<f64>, ModelError> {
        Ok(self.model.terms(attitude, &self.h_cm, q, qd)?.c_h.clone())
    }

    fn g_h(&mut self, attitude: &UnitQuaternion<f64>, q: &[f64]) -> Result<DVector<f64>, ModelError> {
        let zero = vec![0.0; self.dof()];
        Ok(self.model.terms(attitude, &self.h_cm, q, &zero)?.g_h.clone())
    }

    /// C(q, q̇) with C q̇ = c_h (the polarisation of the module documentation).
    pub fn coriolis_matrix(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        q: &[f64],
        qd: &[f64],
    ) -> Result<DMatrix<f64>, ModelError> {
        let n = self.dof();
        check_length("q̇", qd, n)?;
        let at = self.c_h(attitude, q, qd)?;
        let mut c = DMatrix::zeros(n, n);
        let mut shifted = qd.to_vec();
        let mut unit = vec![0.0; n];
        for j in 0..n {
            shifted[j] += 1.0;
            unit[j] = -1.0;
            let column = (self.c_h(attitude, q, &shifted)? - &at - self.c_h(attitude, q, &unit)?) * 0.5;
            c.set_column(j, &column);
            shifted[j] = qd[j];
            unit[j] = 0.0;
        }
        Ok(c)
    }

    /// K(q) with K q = g_h(q) − g_h(0) (the telescoping secant of the module
    /// documentation), and g_h(0).
    pub fn secant_matrix(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        q: &[f64],
    ) -> Result<(DMatrix<f64>, DVector<f64>), ModelError> {
        let n = self.dof();
        check_length("q", q, n)?;
        let mut k = DMatrix::zeros(n, n);
        let mut p = vec![0.0; n];
        let g0 = self.g_h(attitude, &p)?;
        let mut previous = g0.clone();
        for j in 0..n {
            if q[j].abs() >= SECANT_FLOOR {
                p[j] = q[j];
                let next = self.g_h(attitude, &p)?;
                k.set_column(j, &((&next - &previous) / q[j]));
                previous = next;
            } else {
                p[j] = 0.5 * q[j] + DERIVATIVE_STEP;
                let plus = self.g_h(attitude, &p)?;
                p[j] = 0.5 * q[j] - DERIVATIVE_STEP;
                let minus = self.g_h(attitude, &p)?;
                k.set_column(j, &((plus - minus) / (2.0 * DERIVATIVE_STEP)));
                p[j] = q[j];
                previous = if q[j] == 0.0 {
                    previous
                } else {
                    self.g_h(attitude, &p)?
                };
            }
        }
        Ok((k, g0))
    }

    /// The factorisation at attitude `attitude`, joint angles `q` and rates `qd`.
    pub fn factorise(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        q: &[f64],
        qd: &[f64],
    ) -> Result<Factorisation, ModelError> {
        let h = self.model.terms(attitude, &self.h_cm, q, qd)?.h.clone();
        let c = self.coriolis_matrix(attitude, q, qd)?;
        let (k, g0) = self.secant_matrix(attitude, q)?;
        let chol = Cholesky::new(h.clone()).ok_or(ModelError::NotPositiveDefinite { which: "reduced" })?;
        let factorisation = Factorisation {
            position: -chol.solve(&k),
            velocity: -chol.solve(&c),
            remainder: -chol.solve(&g0),
            h,
        };
        let finite = factorisation
            .position
            .iter()
            .chain(factorisation.velocity.iter())
            .chain(factorisation.remainder.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::NonFinite {
                what: "the quasi-LPV factorisation at this state",
            });
        }
        Ok(factorisation)
    }
}

/// An error unless `values` has `expected` entries.
fn check_length(what: &'static str, values: &[f64], expected: usize) -> Result<(), ModelError> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(ModelError::WrongLength {
            what,
            expected,
            got: values.len(),
        })
    }
}

/// The constant matrices of (30) for N joints: A(ρ) = A₀ + Σᵢ ρᵢ Aᵢ with A₀ = [[0, I], [0, 0]]
/// (2N × 2N) and Aᵢ the unit matrix at row N + i / 2N, column i mod 2N (0-based), the order
/// of [`Factorisation::rho`].
pub fn affine_basis(n: usize) -> (DMatrix<f64>, Vec<DMatrix<f64>>) {
    let a0 = DMatrix::from_fn(2 * n, 2 * n, |i, j| if i < n && j == i + n { 1.0 } else { 0.0 });
    let basis = (0..2 * n * n)
        .map(|k| {
            let mut a = DMatrix::zeros(2 * n, 2 * n);
            a[(n + k / (2 * n), k % (2 * n))] = 1.0;
            a
        })
        .collect();
    (a0, basis)
}

/// B = [0_{N×N} I_N]ᵀ of (29).
pub fn input_matrix(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(2 * n, n, |i, j| if i == j + n { 1.0 } else { 0.0 })
}
