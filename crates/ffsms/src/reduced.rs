//! The reduced joint-space model (1): H(q) q̈ + c_h(h_cm, q, q̇) + g_h(h_cm, q) = τ.
//!
//! Obtained by Routh reduction: the base translation is eliminated by zero linear momentum,
//! θ₀ is cyclic and its momentum h_cm = D₀ θ̇₀ + D_q q̇ is constant. The Routhian is
//! R = ½ q̇ᵀ H q̇ + h_cm a(q) q̇ − h_cm² / (2 D₀) with a = D_q / D₀, whence
//!
//! * H = D_qq − D_qᵀ D_q / D₀,
//! * c_h = Ḣ q̇ − ½ ∂(q̇ᵀ H q̇)/∂q + h_cm G q̇ with G = ∂a/∂q − (∂a/∂q)ᵀ (gyroscopic),
//! * g_h = ∂/∂q [h_cm² / (2 D₀)] = −h_cm² / (2 D₀²) ∂D₀/∂q,
//! * θ̇₀ = (h_cm − D_q q̇) / D₀.
//!
//! Only bodies 0–2 (Table I) enter: this is the controller's rigid model.

use nalgebra::{Matrix2, Vector2};

use crate::chain::ChainCoefficients;
use crate::inertia::{InertiaBlocks, InertiaBlocksGradient, Trig};
use crate::{ModelError, Parameters};

/// The reduced model of the rigid system of Table I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedModel {
    pub(crate) chain: ChainCoefficients,
}

/// H, c_h and g_h of (1) at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedTerms {
    /// The reduced system inertia matrix H(q) (kg m²).
    pub h: Matrix2<f64>,
    /// Coriolis, centrifugal and gyroscopic terms c_h(h_cm, q, q̇) (N m).
    pub c_h: Vector2<f64>,
    /// The angular-momentum term g_h(h_cm, q) (N m).
    pub g_h: Vector2<f64>,
}

/// H(q) and its partial derivatives ∂H/∂qₖ, with the blocks they come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InertiaWithGradient {
    pub blocks: InertiaBlocks,
    pub gradient: InertiaBlocksGradient,
    pub h: Matrix2<f64>,
    pub dh: [Matrix2<f64>; 2],
}

impl InertiaWithGradient {
    fn new(chain: &ChainCoefficients, q: &Vector2<f64>) -> Self {
        let t = Trig::new(q);
        let blocks = InertiaBlocks::new(chain, &t);
        let gradient = InertiaBlocksGradient::new(chain, &t);
        let (d0, dq) = (blocks.d0, blocks.d_q);
        let outer = dq * dq.transpose();
        let h = blocks.d_qq - outer / d0;
        let dh = std::array::from_fn(|k| {
            let ddq = gradient.d_q.column(k).into_owned();
            let sym = ddq * dq.transpose() + dq * ddq.transpose();
            gradient.d_qq[k] - sym / d0 + outer * (gradient.d0[k] / (d0 * d0))
        });
        Self {
            blocks,
            gradient,
            h,
            dh,
        }
    }

    /// G = ∂a/∂q − (∂a/∂q)ᵀ with a = D_q / D₀ and (∂a/∂q)ᵢₖ = ∂aᵢ/∂qₖ.
    pub(crate) fn gyroscopic(&self) -> Matrix2<f64> {
        let d0 = self.blocks.d0;
        let da = self.gradient.d_q / d0 - self.blocks.d_q * self.gradient.d0.transpose() / (d0 * d0);
        da - da.transpose()
    }
}

impl ReducedModel {
    /// The reduced model of bodies 0–2 of `params` (panel and slosh are ignored).
    pub fn new(params: &Parameters) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self {
            chain: ChainCoefficients::new(params),
        })
    }

    pub(crate) fn inertia_with_gradient(&self, q: &Vector2<f64>) -> InertiaWithGradient {
        InertiaWithGradient::new(&self.chain, q)
    }

    /// D₀(q), D_q(q), D_qq(q): the kinetic energy in (θ̇₀, q̇) at zero linear momentum.
    pub fn inertia_blocks(&self, q: &Vector2<f64>) -> InertiaBlocks {
        InertiaBlocks::new(&self.chain, &Trig::new(q))
    }

    /// ∂D₀/∂q, ∂D_q/∂q, ∂D_qq/∂q in closed form.
    pub fn inertia_blocks_gradient(&self, q: &Vector2<f64>) -> InertiaBlocksGradient {
        InertiaBlocksGradient::new(&self.chain, &Trig::new(q))
    }

    /// The reduced system inertia matrix H(q) = D_qq − D_qᵀ D_q / D₀ of (1).
    pub fn reduced_inertia(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let b = self.inertia_blocks(q);
        b.d_qq - b.d_q * b.d_q.transpose() / b.d0
    }

    /// ∂H/∂qₖ for k = 1, 2, from the closed-form derivatives of the blocks.
    pub fn reduced_inertia_gradient(&self, q: &Vector2<f64>) -> [Matrix2<f64>; 2] {
        self.inertia_with_gradient(q).dh
    }

    /// The Christoffel-form Coriolis matrix C_H(q, q̇) of H: Cᵢⱼ = Σₖ Γᵢⱼₖ q̇ₖ with
    /// Γᵢⱼₖ = ½ (∂Hᵢⱼ/∂qₖ + ∂Hᵢₖ/∂qⱼ − ∂Hⱼₖ/∂qᵢ), so that Ḣ − 2 C_H is skew-symmetric.
    pub fn coriolis_matrix(&self, q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
        christoffel(&self.inertia_with_gradient(q).dh, qd)
    }

    /// The gyroscopic matrix G(q) = ∂a/∂q − (∂a/∂q)ᵀ, a = D_q / D₀ (skew-symmetric); c_h
    /// contains h_cm G q̇.
    pub fn gyroscopic_matrix(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        self.inertia_with_gradient(q).gyroscopic()
    }

    /// H, c_h and g_h of (1) at (h_cm, q, q̇). c_h is evaluated in Lagrange form
    /// Ḣ q̇ − ½ ∂(q̇ᵀ H q̇)/∂q + h_cm G q̇, independently of [`Self::coriolis_matrix`].
    pub fn terms(&self, h_cm: f64, q: &Vector2<f64>, qd: &Vector2<f64>) -> ReducedTerms {
        let m = self.inertia_with_gradient(q);
        let h_dot = m.dh[0] * qd[0] + m.dh[1] * qd[1];
        let quadratic = Vector2::new(qd.dot(&(m.dh[0] * qd)), qd.dot(&(m.dh[1] * qd)));
        let c_h = h_dot * qd - 0.5 * quadratic + h_cm * (m.gyroscopic() * qd);
        let d0 = m.blocks.d0;
        let g_h = -(h_cm * h_cm) / (2.0 * d0 * d0) * m.gradient.d0;
        ReducedTerms { h: m.h, c_h, g_h }
    }

    /// The base angular rate θ̇₀ = (h_cm − D_q q̇) / D₀ implied by the angular momentum.
    pub fn theta0_dot(&self, h_cm: f64, q: &Vector2<f64>, qd: &Vector2<f64>) -> f64 {
        let b = self.inertia_blocks(q);
        (h_cm - b.d_q.dot(qd)) / b.d0
    }

    /// The joint accelerations q̈ = H⁻¹ (τ − c_h − g_h) of (1).
    pub fn joint_accelerations(
        &self,
        h_cm: f64,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        tau: &Vector2<f64>,
    ) -> Result<Vector2<f64>, ModelError> {
        let t = self.terms(h_cm, q, qd);
        let chol =
            t.h.cholesky()
                .ok_or(ModelError::NotPositiveDefinite { which: "reduced" })?;
        Ok(chol.solve(&(tau - t.c_h - t.g_h)))
    }
}

/// Cᵢⱼ = Σₖ ½ (∂ₖHᵢⱼ + ∂ⱼHᵢₖ − ∂ᵢHⱼₖ) q̇ₖ.
pub(crate) fn christoffel(dh: &[Matrix2<f64>; 2], qd: &Vector2<f64>) -> Matrix2<f64> {
    Matrix2::from_fn(|i, j| {
        (0..2)
            .map(|k| 0.5 * (dh[k][(i, j)] + dh[j][(i, k)] - dh[i][(j, k)]) * qd[k])
            .sum()
    })
}
