//! Base rotation along a joint path at zero angular momentum.
//!
//! With h_cm = 0, θ̇₀ = −D_q(q) q̇ / D₀(q), so a joint motion along a path q(s), s ∈ [0, 1],
//! turns the base by Δθ₀ = ∫ −D_q(q)/D₀(q) dq, whatever the timing (non-holonomic: the
//! result depends on the path, not only on its ends).

use nalgebra::Vector2;

use crate::ReducedModel;
use crate::quadrature::GaussLegendre;

impl ReducedModel {
    /// Δθ₀ = ∫₀¹ −D_q(q(s)) q′(s) / D₀(q(s)) ds for a path given as s ↦ (q(s), q′(s)),
    /// by 16-point Gauss–Legendre on `panels` equal pieces of [0, 1] (at least one).
    pub fn base_rotation_along_path(
        &self,
        panels: usize,
        path: impl Fn(f64) -> (Vector2<f64>, Vector2<f64>),
    ) -> f64 {
        GaussLegendre::new(16).integrate(0.0, 1.0, panels, |s| {
            let (q, dq) = path(s);
            let b = self.inertia_blocks(&q);
            -b.d_q.dot(&dq) / b.d0
        })
    }

    /// Δθ₀ for the straight joint-space path from `q_from` to `q_to`, the shape of (40).
    pub fn base_rotation_straight(&self, q_from: &Vector2<f64>, q_to: &Vector2<f64>) -> f64 {
        let dq = q_to - q_from;
        self.base_rotation_along_path(8, |s| (q_from + s * dq, dq))
    }
}
