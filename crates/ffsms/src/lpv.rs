//! The quasi-LPV factorisation (27)–(30) of the reduced model, in the form (48).
//!
//! With x = [q; q̇] (25), −H⁻¹ (c_h + g_h) = [ρ₁ ρ₂ ρ₃ ρ₄; ρ₅ ρ₆ ρ₇ ρ₈] x exactly, where
//!
//! * velocity columns: c_h = (C_H(q, q̇) + h_cm G(q)) q̇ with C_H the Christoffel-form
//!   Coriolis matrix and G the gyroscopic matrix, so [ρ₃ ρ₄; ρ₇ ρ₈] = −H⁻¹ (C_H + h_cm G);
//! * position columns: g_h = (h_cm² / D₀²) [W₀₁ sin q₁ + W₀₂ sin(q₁+q₂); W₁₂ sin q₂ +
//!   W₀₂ sin(q₁+q₂)] contains only sines; writing sin z = sinc(z) z gives g_h = K(q) q with
//!   K = (h_cm² / D₀²) [[W₀₁ sinc q₁ + W₀₂ sinc(q₁+q₂), W₀₂ sinc(q₁+q₂)], [W₀₂ sinc(q₁+q₂),
//!   W₁₂ sinc q₂ + W₀₂ sinc(q₁+q₂)]] and [ρ₁ ρ₂; ρ₅ ρ₆] = −H⁻¹ K.
//!
//! sinc is smooth and equal to 1 at 0, so every ρᵢ is smooth and finite everywhere, g_h(0) = 0
//! leaves no affine remainder, and with h_cm = 0 the position columns vanish. The choice is
//! not unique: the sin(q₁+q₂) terms could be split differently between the two columns, and
//! C_H could be replaced by any C with C q̇ = c_h − h_cm G q̇; the Christoffel form is the one
//! with Ḣ − 2 C_H skew-symmetric.
//!
//! (30) is then A(ρ) = A₀ + Σᵢ ρᵢ Aᵢ with A₀ the constant integrator block.

use nalgebra::{Matrix2, Matrix4, Matrix4x2, SVector, Vector2, Vector4};

use crate::reduced::christoffel;
use crate::{ModelError, ReducedModel};

/// The scheduling parameters ρ₁ … ρ₈ of (48).
pub type SchedulingParameters = SVector<f64, 8>;

/// sinc z = sin z / z, continued by 1 at z = 0 (Taylor series near 0).
pub fn sinc(z: f64) -> f64 {
    if z.abs() < 1e-3 {
        let z2 = z * z;
        1.0 - z2 / 6.0 * (1.0 - z2 / 20.0)
    } else {
        z.sin() / z
    }
}

/// The quasi-LPV form (28) of the reduced model at a fixed angular momentum h_cm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiLpv {
    model: ReducedModel,
    h_cm: f64,
}

impl QuasiLpv {
    /// The factorisation of `model` at angular momentum `h_cm` (N m s).
    pub fn new(model: ReducedModel, h_cm: f64) -> Self {
        Self { model, h_cm }
    }

    /// K(q) with g_h(h_cm, q) = K(q) q (see the module documentation).
    pub fn g_h_factor(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let w = &self.model.chain.w;
        let d0 = self.model.inertia_blocks(q).d0;
        let scale = self.h_cm * self.h_cm / (d0 * d0);
        let s12 = w[0][2] * sinc(q[0] + q[1]);
        scale * Matrix2::new(w[0][1] * sinc(q[0]) + s12, s12, s12, w[1][2] * sinc(q[1]) + s12)
    }

    /// ρ(x) = (ρ₁, …, ρ₈) of (48) at x = [q₁, q₂, q̇₁, q̇₂] (25).
    pub fn scheduling_parameters(&self, x: &Vector4<f64>) -> Result<SchedulingParameters, ModelError> {
        let q = Vector2::new(x[0], x[1]);
        let qd = Vector2::new(x[2], x[3]);
        let m = self.model.inertia_with_gradient(&q);
        let velocity = christoffel(&m.dh, &qd) + self.h_cm * m.gyroscopic();
        let h_inv =
            m.h.try_inverse()
                .ok_or(ModelError::NotPositiveDefinite { which: "reduced" })?;
        let position = -h_inv * self.g_h_factor(&q);
        let velocity = -h_inv * velocity;
        Ok(SchedulingParameters::from_column_slice(&[
            position[(0, 0)],
            position[(0, 1)],
            velocity[(0, 0)],
            velocity[(0, 1)],
            position[(1, 0)],
            position[(1, 1)],
            velocity[(1, 0)],
            velocity[(1, 1)],
        ]))
    }

    /// A(ρ(x)) of (48), so that ẋ = A(ρ(x)) x + B u (28) reproduces (26).
    pub fn state_matrix(&self, x: &Vector4<f64>) -> Result<Matrix4<f64>, ModelError> {
        Ok(state_matrix(&self.scheduling_parameters(x)?))
    }
}

/// A(ρ) of (48): [[0, I], [ρ₁ ρ₂ ρ₃ ρ₄], [ρ₅ ρ₆ ρ₇ ρ₈]].
pub fn state_matrix(rho: &SchedulingParameters) -> Matrix4<f64> {
    let (a0, basis) = affine_basis();
    basis
        .iter()
        .zip(rho.iter())
        .fold(a0, |acc, (ai, r)| acc + ai * *r)
}

/// B = [0₂ₓ₂ I₂]ᵀ of (29).
pub fn input_matrix() -> Matrix4x2<f64> {
    Matrix4x2::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0)
}

/// The constant matrices of (30): A(ρ) = A₀ + Σᵢ ρᵢ Aᵢ, with A₀ the block [[0, I], [0, 0]]
/// and Aᵢ the unit matrix at row 3 + (i − 1) / 4, column (i − 1) mod 4 (1-based rows).
pub fn affine_basis() -> (Matrix4<f64>, [Matrix4<f64>; 8]) {
    let mut a0 = Matrix4::zeros();
    a0[(0, 2)] = 1.0;
    a0[(1, 3)] = 1.0;
    let basis = std::array::from_fn(|i| {
        let mut a = Matrix4::zeros();
        a[(2 + i / 4, i % 4)] = 1.0;
        a
    });
    (a0, basis)
}
