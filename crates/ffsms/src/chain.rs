//! Barycentric coefficients of the rigid chain of Table I.
//!
//! Every point of interest (the bodies' centres of mass, the end effector) lies at
//! r = R₀ + Σⱼ aⱼ e(φⱼ) with constant aⱼ and e(φ) = (cos φ, sin φ). The system centre of mass
//! is R₀ + Σⱼ bⱼ e(φⱼ) with bⱼ = Σᵢ mᵢ aᵢⱼ / M, so relative to it the point is at
//! Σⱼ (aⱼ − bⱼ) e(φⱼ), independent of the base position.

use crate::Parameters;

/// Constant coefficients of the rigid chain relative to the system centre of mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ChainCoefficients {
    /// Wⱼₖ = Σᵢ mᵢ cᵢⱼ cᵢₖ + δⱼₖ Iⱼ, cᵢⱼ = aᵢⱼ − bⱼ: T = ½ Σⱼₖ Wⱼₖ cos(φⱼ − φₖ) φ̇ⱼ φ̇ₖ.
    pub w: [[f64; 3]; 3],
    /// The end effector's coefficients aⱼ − bⱼ.
    pub end_effector: [f64; 3],
}

impl ChainCoefficients {
    /// The coefficients of bodies 0–2 of `params` (appendages are not part of the chain).
    pub fn new(params: &Parameters) -> Self {
        let [l1, l2] = params.links;
        let r0 = params.base.r0;
        let masses = [params.base.mass, l1.mass, l2.mass];
        let inertias = [params.base.inertia, l1.inertia, l2.inertia];
        let a = [[0.0, 0.0, 0.0], [r0, l1.l, 0.0], [r0, l1.l + l1.r, l2.l]];
        let total: f64 = masses.iter().sum();
        let b: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| masses[i] * a[i][j]).sum::<f64>() / total);
        let w = std::array::from_fn(|j| {
            std::array::from_fn(|k| {
                let translational: f64 = (0..3)
                    .map(|i| masses[i] * (a[i][j] - b[j]) * (a[i][k] - b[k]))
                    .sum();
                translational + if j == k { inertias[j] } else { 0.0 }
            })
        });
        let ee = [r0, l1.l + l1.r, l2.l + l2.r];
        Self {
            w,
            end_effector: std::array::from_fn(|j| ee[j] - b[j]),
        }
    }
}
