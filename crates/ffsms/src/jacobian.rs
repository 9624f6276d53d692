//! The end effector of the free-floating arm and its generalized Jacobian.
//!
//! With the system centre of mass at the origin, r_E = Σⱼ cⱼ e(φⱼ) (see the chain
//! coefficients), so ṙ_E = P(φ) [θ̇₀; q̇] with P's columns Σ_{j≥k} cⱼ e⊥(φⱼ). Eliminating
//! θ̇₀ = (h_cm − D_q q̇) / D₀ gives ṙ_E = J*(θ₀, q) q̇ + v_h(θ₀, q) h_cm with the generalized
//! Jacobian J* = P_q − P_θ D_q / D₀ and the drift v_h = P_θ / D₀.

use nalgebra::{Matrix2, Vector2};

use crate::ReducedModel;

/// J*(θ₀, q) and v_h(θ₀, q): ṙ_E = J* q̇ + v_h h_cm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralizedJacobian {
    /// The generalized Jacobian J* (m/rad).
    pub jacobian: Matrix2<f64>,
    /// End-effector velocity per unit angular momentum (m/s per N m s).
    pub momentum_drift: Vector2<f64>,
}

impl ReducedModel {
    /// End-effector position (m) relative to the system centre of mass, inertial frame.
    pub fn end_effector_position(&self, theta0: f64, q: &Vector2<f64>) -> Vector2<f64> {
        let c = &self.chain.end_effector;
        absolute_angles(theta0, q)
            .iter()
            .zip(c)
            .fold(Vector2::zeros(), |acc, (phi, cj)| {
                acc + *cj * Vector2::new(phi.cos(), phi.sin())
            })
    }

    /// The generalized Jacobian of the end-effector position and its momentum drift.
    pub fn generalized_jacobian(&self, theta0: f64, q: &Vector2<f64>) -> GeneralizedJacobian {
        let c = &self.chain.end_effector;
        let phi = absolute_angles(theta0, q);
        let perp: [Vector2<f64>; 3] =
            std::array::from_fn(|j| c[j] * Vector2::new(-phi[j].sin(), phi[j].cos()));
        let p_theta = perp[0] + perp[1] + perp[2];
        let p_q = Matrix2::from_columns(&[perp[1] + perp[2], perp[2]]);
        let b = self.inertia_blocks(q);
        GeneralizedJacobian {
            jacobian: p_q - p_theta * b.d_q.transpose() / b.d0,
            momentum_drift: p_theta / b.d0,
        }
    }
}

/// φ₀ = θ₀, φ₁ = θ₀ + q₁, φ₂ = θ₀ + q₁ + q₂.
pub(crate) fn absolute_angles(theta0: f64, q: &Vector2<f64>) -> [f64; 3] {
    [theta0, theta0 + q[0], theta0 + q[0] + q[1]]
}
