//! The end effector of the free-floating arm and its generalized Jacobian.
//!
//! With the system centre of mass at the origin, r_E = Σⱼ cⱼ e(φⱼ) (see the chain
//! coefficients), so ṙ_E = P(φ) [θ̇₀; q̇] with P's columns Σ_{j≥k} cⱼ e⊥(φⱼ). Eliminating
//! θ̇₀ = (h_cm − D_q q̇) / D₀ gives ṙ_E = J*(θ₀, q) q̇ + v_h(θ₀, q) h_cm with the generalized
//! Jacobian J* = P_q − P_θ D_q / D₀ and the drift v_h = P_θ / D₀. Differentiating once more,
//! r̈_E = J* q̈ + a_E with the bias acceleration a_E = Σⱼ cⱼ (θ̈₀⁰ e⊥(φⱼ) − φ̇ⱼ² e(φⱼ)), where
//! θ̈₀⁰ = −(Ḋ_q q̇ + θ̇₀ Ḋ₀) / D₀ is the base's angular acceleration at q̈ = 0.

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

    /// The bias acceleration a_E(θ₀, q, q̇, h_cm) with r̈_E = J* q̈ + a_E (m/s²), for
    /// Cartesian-space laws built on (2)–(3).
    pub fn end_effector_bias_acceleration(
        &self,
        theta0: f64,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        h_cm: f64,
    ) -> Vector2<f64> {
        let b = self.inertia_blocks(q);
        let g = self.inertia_blocks_gradient(q);
        let theta0_dot = (h_cm - b.d_q.dot(qd)) / b.d0;
        let theta0_ddot = -((g.d_q * qd).dot(qd) + theta0_dot * g.d0.dot(qd)) / b.d0;
        let rates = [theta0_dot, theta0_dot + qd[0], theta0_dot + qd[0] + qd[1]];
        let c = &self.chain.end_effector;
        absolute_angles(theta0, q).iter().zip(c).zip(rates).fold(
            Vector2::zeros(),
            |acc, ((phi, cj), rate)| {
                let (s, co) = phi.sin_cos();
                acc + *cj * (theta0_ddot * Vector2::new(-s, co) - rate * rate * Vector2::new(co, s))
            },
        )
    }
}

/// φ₀ = θ₀, φ₁ = θ₀ + q₁, φ₂ = θ₀ + q₁ + q₂.
pub(crate) fn absolute_angles(theta0: f64, q: &Vector2<f64>) -> [f64; 3] {
    [theta0, theta0 + q[0], theta0 + q[0] + q[1]]
}
