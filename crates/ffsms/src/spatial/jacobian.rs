//! The end effector's generalized Jacobian J* and its momentum drift: with the base twist
//! V_b = I_C⁻¹ ((Rᵀ h_cm; 0) − F q̇) eliminated, the end effector's angular velocity and the
//! velocity of its origin are (ω_E; v_E) = J*(R, q) q̇ + d(R, q, h_cm). Joint k on the path to
//! the end effector contributes (a_k; a_k × (p_E − p_k)), the base twist (ω_b; v_b + ω_b × p_E).

use nalgebra::{Dyn, OMatrix, U3, UnitQuaternion, Vector3};

use super::reduced::{SpatialReducedModel, check_input};
use crate::ModelError;

/// J* and the momentum drift of the end effector, inertial axes.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialJacobian {
    /// The end-effector origin relative to the system centre of mass, inertial axes (m).
    pub position: Vector3<f64>,
    /// The linear rows of J*: the velocity of the end-effector origin per unit joint rate
    /// (3 × N, m/rad).
    pub linear: OMatrix<f64, U3, Dyn>,
    /// The angular rows of J* (3 × N).
    pub angular: OMatrix<f64, U3, Dyn>,
    /// The velocity of the end-effector origin at q̇ = 0, due to h_cm (m/s).
    pub drift_linear: Vector3<f64>,
    /// The end effector's angular velocity at q̇ = 0, due to h_cm (rad/s).
    pub drift_angular: Vector3<f64>,
}

impl SpatialJacobian {
    pub(crate) fn zeros(n: usize) -> Self {
        Self {
            position: Vector3::zeros(),
            linear: OMatrix::<f64, U3, Dyn>::zeros(n),
            angular: OMatrix::<f64, U3, Dyn>::zeros(n),
            drift_linear: Vector3::zeros(),
            drift_angular: Vector3::zeros(),
        }
    }
}

impl SpatialReducedModel {
    /// J*, the drift and the end-effector position at attitude `attitude`, angular momentum
    /// `h_cm` (inertial) and joint angles `q`. The end effector is the robot's end-effector
    /// frame, or the last link's frame if it has none.
    pub fn generalized_jacobian(
        &mut self,
        attitude: &UnitQuaternion<f64>,
        h_cm: &Vector3<f64>,
        q: &[f64],
    ) -> Result<&SpatialJacobian, ModelError> {
        check_input("h_cm", h_cm.as_slice(), 3)?;
        self.inertia_at(q)?;
        let (body, frame) = self.end_effector;
        let p_e = self.ws.from_base[body].point_back(&frame.translation);
        let system = &self.ws.system_inertia;
        let centre = system.first_moment / system.mass;
        let j = &mut self.jacobian;
        j.position = attitude.transform_vector(&(p_e - centre));
        for k in 0..self.tree.dof() {
            let w_angular = self.w.fixed_view::<3, 1>(0, k).into_owned();
            let w_linear = self.w.fixed_view::<3, 1>(3, k).into_owned();
            j.angular.set_column(k, &(-w_angular));
            j.linear.set_column(k, &(-w_linear - w_angular.cross(&p_e)));
        }
        let mut b = body;
        while b != 0 {
            let to = &self.ws.from_base[b];
            let axis = to.rotation.tr_mul(&self.tree.axis[b]);
            let k = b - 1;
            let angular = j.angular.column(k) + axis;
            let linear = j.linear.column(k) + axis.cross(&(p_e - to.translation));
            j.angular.set_column(k, &angular);
            j.linear.set_column(k, &linear);
            b = self.tree.parent[b];
        }
        for k in 0..self.tree.dof() {
            let angular = attitude.transform_vector(&j.angular.column(k).into_owned());
            let linear = attitude.transform_vector(&j.linear.column(k).into_owned());
            j.angular.set_column(k, &angular);
            j.linear.set_column(k, &linear);
        }
        let drift = self.momentum_twist(attitude, h_cm);
        let j = &mut self.jacobian;
        let omega = drift.fixed_rows::<3>(0).into_owned();
        let v = drift.fixed_rows::<3>(3).into_owned();
        j.drift_angular = attitude.transform_vector(&omega);
        j.drift_linear = attitude.transform_vector(&(v + omega.cross(&p_e)));
        Ok(&self.jacobian)
    }
}
