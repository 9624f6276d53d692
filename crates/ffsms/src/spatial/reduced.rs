//! The reduced joint-space model (1) of the spatial free-floating robot:
//! H*(q) q̈ + c_h(h_cm, R, q, q̇) + g_h(h_cm, R, q) = τ.
//!
//! With the composite-rigid-body blocks I_C(q) (the whole system's spatial inertia at the
//! base origin, base axes), F(q) (the system momentum per unit joint rate) and H_mm(q), the
//! system's spatial momentum in base coordinates is I_C V_b + F q̇. Zero linear momentum and
//! the angular momentum h_cm about the centre of mass (inertial axes) make it (Rᵀ h_cm; 0),
//! whence the base twist V_b = I_C⁻¹ ((Rᵀ h_cm; 0) − F q̇). Eliminating the base
//! accelerations from the floating-base equations of motion gives
//!
//! * H* = H_mm − Fᵀ I_C⁻¹ F (independent of the attitude R and of the base position),
//! * c_h + g_h = C_m − Fᵀ I_C⁻¹ C_0 with (C_0; C_m) the Newton–Euler bias at (V_b, q̇),
//! * g_h: the same at q̇ = 0 (quadratic in h_cm, zero with it), c_h the rest.
//!
//! With h_cm ≠ 0, c_h and g_h depend on the attitude through Rᵀ h_cm.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn, OMatrix, U6, UnitQuaternion, Vector3, Vector6};

use super::algebra::{InertiaSolver, Motion};
use super::error::RobotError;
use super::robot::Robot;
use super::tree::{Tree, TreeWorkspace, motion_of, motion_vector};
use crate::ModelError;

/// H*, c_h, g_h of (1) and the base velocity at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialTerms {
    /// The reduced inertia H*(q) (N × N, kg m²).
    pub h: DMatrix<f64>,
    /// Coriolis, centrifugal and gyroscopic terms c_h (N m).
    pub c_h: DVector<f64>,
    /// The angular-momentum term g_h (N m).
    pub g_h: DVector<f64>,
    /// The base angular velocity ω₀, inertial axes (rad/s).
    pub omega0: Vector3<f64>,
    /// The velocity of the base frame's origin, inertial axes (m/s).
    pub v0: Vector3<f64>,
}

/// The reduced model of a robot's rigid tree, with its evaluation buffers.
#[derive(Debug, Clone)]
pub struct SpatialReducedModel {
    pub(crate) tree: Tree,
    pub(crate) ws: TreeWorkspace,
    /// I_C⁻¹ F (6 × N).
    pub(crate) w: OMatrix<f64, U6, Dyn>,
    /// The factor of I_C.
    pub(crate) system: Option<InertiaSolver>,
    /// The base twist of the last evaluation, base coordinates.
    pub(crate) base_twist: Motion,
    /// The end effector: its body and the transform from that body's frame to its frame.
    pub(crate) end_effector: (usize, super::algebra::Transform),
    pub(crate) jacobian: super::jacobian::SpatialJacobian,
    /// The base rows of the bias at the full velocity.
    bias_base: Vector6<f64>,
    factor: DMatrix<f64>,
    terms: SpatialTerms,
}

/// Checks a vector input's length and values.
pub(crate) fn check_input(what: &'static str, values: &[f64], expected: usize) -> Result<(), ModelError> {
    if values.len() != expected {
        return Err(ModelError::WrongLength {
            what,
            expected,
            got: values.len(),
        });
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::NonFinite { what });
    }
    Ok(())
}

/// The unit quaternion of (w, x, y, z): an error if its norm differs from 1 by more than
/// 1e-6, normalised otherwise.
pub fn attitude_from_wxyz(wxyz: &[f64; 4]) -> Result<UnitQuaternion<f64>, ModelError> {
    check_input("the attitude quaternion", wxyz, 4)?;
    let q = nalgebra::Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    let norm = q.norm();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(ModelError::NonUnitQuaternion { norm });
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

impl SpatialReducedModel {
    /// The reduced model of `robot` (its base and links; appendages are not part of it).
    pub fn new(robot: &Robot) -> Result<Self, RobotError> {
        let tree = Tree::new(robot)?;
        let n = tree.dof();
        let end_effector = robot
            .end_effector_frame()
            .map_or((n, super::algebra::Transform::identity()), |f| {
                (f.body, f.transform())
            });
        Ok(Self {
            end_effector,
            jacobian: super::jacobian::SpatialJacobian::zeros(n),
            ws: TreeWorkspace::new(&tree),
            tree,
            w: OMatrix::<f64, U6, Dyn>::zeros(n),
            system: None,
            base_twist: Motion::default(),
            bias_base: Vector6::zeros(),
            factor: DMatrix::zeros(n, n),
            terms: SpatialTerms {
                h: DMatrix::zeros(n, n),
                c_h: DVector::zeros(n),
                g_h: DVector::zeros(n),
                omega0: Vector3::zeros(),
                v0: Vector3::zeros(),
            },
        })
    }

    /// N, the number of joints.
    pub fn dof(&self) -> usize {
        self.tree.dof()
    }

    /// Kinematics, the composite-rigid-body blocks, the factor of I_C, W = I_C⁻¹ F and H*.
    pub(crate) fn inertia_at(&mut self, q: &[f64]) -> Result<(), ModelError> {
        check_input("q", q, self.dof())?;
        self.ws.kinematics(&self.tree, q);
        self.ws.mass_matrix(&self.tree);
        let system = InertiaSolver::new(&self.ws.system_inertia).ok_or(ModelError::NotPositiveDefinite {
            which: "system (I_C)",
        })?;
        for k in 0..self.tree.dof() {
            let column = self.ws.coupling.column(k);
            let twist = system.solve(
                &column.fixed_rows::<3>(0).into_owned(),
                &column.fixed_rows::<3>(3).into_owned(),
            );
            self.w.set_column(k, &motion_vector(&twist));
        }
        self.system = Some(system);
        self.terms.h.copy_from(&self.ws.joint_inertia);
        self.terms.h.gemm_tr(-1.0, &self.ws.coupling, &self.w, 1.0);
        Ok(())
    }

    /// I_C⁻¹ (n; f) as (ω; v), after [`Self::inertia_at`].
    fn solve_system(&self, moment: &Vector3<f64>, force: &Vector3<f64>) -> Vector6<f64> {
        self.system
            .as_ref()
            .map_or_else(Vector6::zeros, |s| motion_vector(&s.solve(moment, force)))
    }

    /// The reduced inertia H*(q) = H_mm − Fᵀ I_C⁻¹ F.
    pub fn reduced_inertia(&mut self, q: &[f64]) -> Result<&DMatrix<f64>, ModelError> {
        self.inertia_at(q)?;
        Ok(&self.terms.h)
    }

    /// The base twist per unit momentum: I_C⁻¹ (Rᵀ h_cm; 0), base coordinates.
    pub(crate) fn momentum_twist(&self, attitude: &UnitQuaternion<f64>, h_cm: &Vector3<f64>) -> Vector6<f64> {
        let hb = attitude.inverse_transform_vector(h_cm);
        self.solve_system(&hb, &Vector3::zeros())
    }

    /// Joint forces C_m − Wᵀ C_0 of the bias the last tree pass left, into c_h or g_h.
    fn reduce_bias(&mut self, into_g: bool) {
        let target = if into_g {
            &mut self.terms.g_h
        } else {
            &mut self.terms.c_h
        };
        target.copy_from(&self.ws.joint_force);
        target.gemv_tr(-1.0, &self.w, &self.ws.base_force, 1.0);
    }

    /// H*, c_h, g_h of (1) and the base velocity at attitude `attitude`, angular momentum
    /// `h_cm` (inertial axes, about the system centre of mass), joint angles `q` and rates
    /// `qd` (URDF order).
    pub fn terms(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        h_cm: &Vector3<f64>,
        q: &[f64],
        qd: &[f64],
    ) -> Result<&SpatialTerms, ModelError> {
        check_input("q̇", qd, self.dof())?;
        check_input("h_cm", h_cm.as_slice(), 3)?;
        self.inertia_at(q)?;
        let momentum = self.momentum_twist(attitude, h_cm);
        let mut twist = momentum;
        twist.gemv(
            -1.0,
            &self.w,
            &nalgebra::DVectorView::from_slice(qd, qd.len()),
            1.0,
        );
        self.base_twist = motion_of(&twist);
        self.ws
            .inverse_dynamics(&self.tree, &self.base_twist, &Motion::default(), qd, None);
        self.reduce_bias(false);
        self.bias_base = self.ws.base_force;
        self.ws.rigid_motion_bias(&self.tree, &motion_of(&momentum));
        self.reduce_bias(true);
        self.terms.c_h -= &self.terms.g_h;
        self.terms.omega0 = attitude.transform_vector(&self.base_twist.angular);
        self.terms.v0 = attitude.transform_vector(&self.base_twist.linear);
        let finite = self
            .terms
            .h
            .iter()
            .chain(self.terms.c_h.iter())
            .chain(self.terms.g_h.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::NonFinite {
                what: "the model at this state (rates or momentum too large)",
            });
        }
        Ok(&self.terms)
    }

    /// The joint accelerations q̈ = H*⁻¹ (τ − c_h − g_h) into `qdd`, and the base angular
    /// acceleration ω̇₀ (inertial axes) that goes with them (evaluates [`Self::terms`] first).
    pub fn joint_accelerations(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        h_cm: &Vector3<f64>,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<Vector3<f64>, ModelError> {
        check_input("τ", tau, self.dof())?;
        if qdd.len() != self.dof() {
            return Err(ModelError::WrongLength {
                what: "the q̈ buffer",
                expected: self.dof(),
                got: qdd.len(),
            });
        }
        self.terms(attitude, h_cm, q, qd)?;
        self.factor.copy_from(&self.terms.h);
        let n = self.tree.dof();
        let factor = std::mem::replace(&mut self.factor, DMatrix::zeros(0, 0));
        let Some(chol) = Cholesky::new(factor) else {
            self.factor = DMatrix::zeros(n, n);
            return Err(ModelError::NotPositiveDefinite { which: "reduced" });
        };
        for (k, out) in qdd.iter_mut().enumerate() {
            *out = tau[k] - self.terms.c_h[k] - self.terms.g_h[k];
        }
        let mut rhs = nalgebra::DVectorViewMut::from_slice(qdd, self.tree.dof());
        chol.solve_mut(&mut rhs);
        self.factor = chol.unpack();
        let mut base = self.solve_system(
            &self.bias_base.fixed_rows::<3>(0).into_owned(),
            &self.bias_base.fixed_rows::<3>(3).into_owned(),
        );
        base.gemv(
            1.0,
            &self.w,
            &nalgebra::DVectorView::from_slice(qdd, self.tree.dof()),
            1.0,
        );
        Ok(attitude.transform_vector(&(-base.fixed_rows::<3>(0).into_owned())))
    }
}
