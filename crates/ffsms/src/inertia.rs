//! The blocks D₀, D_q, D_qq of the kinetic energy after eliminating the base translation:
//! T = ½ [θ̇₀ q̇ᵀ] [[D₀, D_q], [D_qᵀ, D_qq]] [θ̇₀; q̇].
//!
//! In closed form, with cᵢ = cos qᵢ, c₁₂ = cos(q₁ + q₂) and the chain coefficients Wⱼₖ:
//! D₀ = W₀₀ + W₁₁ + W₂₂ + 2W₀₁c₁ + 2W₁₂c₂ + 2W₀₂c₁₂,
//! D_q = [W₁₁ + W₂₂ + W₀₁c₁ + 2W₁₂c₂ + W₀₂c₁₂, W₂₂ + W₁₂c₂ + W₀₂c₁₂],
//! D_qq = [[W₁₁ + W₂₂ + 2W₁₂c₂, W₂₂ + W₁₂c₂], [W₂₂ + W₁₂c₂, W₂₂]].

use nalgebra::{Matrix2, Vector2};

use crate::chain::ChainCoefficients;

/// D₀(q), D_q(q) (as a column) and D_qq(q).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaBlocks {
    /// D₀ (kg m²): the system's inertia about its centre of mass for a rigid rotation.
    pub d0: f64,
    /// D_qᵀ (kg m²): coupling between base rotation and joint rates.
    pub d_q: Vector2<f64>,
    /// D_qq (kg m²).
    pub d_qq: Matrix2<f64>,
}

/// Partial derivatives of [`InertiaBlocks`] with respect to q.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaBlocksGradient {
    /// ∂D₀/∂q.
    pub d0: Vector2<f64>,
    /// Entry (i, k) is ∂(D_q)ᵢ/∂qₖ.
    pub d_q: Matrix2<f64>,
    /// ∂D_qq/∂qₖ for k = 1, 2.
    pub d_qq: [Matrix2<f64>; 2],
}

/// Sines and cosines of q₁, q₂ and q₁ + q₂.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trig {
    pub s1: f64,
    pub c1: f64,
    pub s2: f64,
    pub c2: f64,
    pub s12: f64,
    pub c12: f64,
}

impl Trig {
    pub fn new(q: &Vector2<f64>) -> Self {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        Self {
            s1,
            c1,
            s2,
            c2,
            s12: s1 * c2 + c1 * s2,
            c12: c1 * c2 - s1 * s2,
        }
    }
}

impl InertiaBlocks {
    pub(crate) fn new(k: &ChainCoefficients, t: &Trig) -> Self {
        let w = &k.w;
        let (w01, w02, w12) = (w[0][1], w[0][2], w[1][2]);
        let d22 = w[2][2];
        let d12 = d22 + w12 * t.c2;
        let d11 = w[1][1] + d22 + 2.0 * w12 * t.c2;
        Self {
            d0: w[0][0] + w[1][1] + d22 + 2.0 * (w01 * t.c1 + w12 * t.c2 + w02 * t.c12),
            d_q: Vector2::new(d11 + w01 * t.c1 + w02 * t.c12, d12 + w02 * t.c12),
            d_qq: Matrix2::new(d11, d12, d12, d22),
        }
    }
}

impl InertiaBlocksGradient {
    pub(crate) fn new(k: &ChainCoefficients, t: &Trig) -> Self {
        let w = &k.w;
        let (a, b, c) = (w[0][1] * t.s1, w[1][2] * t.s2, w[0][2] * t.s12);
        Self {
            d0: Vector2::new(-2.0 * (a + c), -2.0 * (b + c)),
            d_q: Matrix2::new(-a - c, -2.0 * b - c, -c, -b - c),
            d_qq: [Matrix2::zeros(), Matrix2::new(-2.0 * b, -b, -b, 0.0)],
        }
    }
}
