//! The solar panel's first cantilever bending mode (assumed-modes method).
//!
//! Deflection w(x, t) = φ(x) η(t) with φ(x) = cosh βx − cos βx − s (sinh βx − sin βx),
//! s = (cosh βL + cos βL) / (sinh βL + sin βL) and βL the first root of cos z cosh z = −1.
//! With this normalisation φ(L) = 2 and ∫₀ᴸ φ² dx = L. The modal stiffness is
//! k = ω₁² σ ∫φ², with ω₁ the clamped frequency (11).

use crate::PanelParameters;
use crate::quadrature::GaussLegendre;

/// βL = 1.8751040687…, the first root of cos z cosh z + 1 = 0 (clamped–free beam), by
/// Newton's method.
pub fn first_cantilever_eigenvalue() -> f64 {
    let mut z: f64 = 1.875;
    for _ in 0..8 {
        let f = z.cos() * z.cosh() + 1.0;
        let df = z.cos() * z.sinh() - z.sin() * z.cosh();
        z -= f / df;
    }
    z
}

/// The first cantilever mode of a beam of length L, evaluated in physical coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CantileverMode {
    beta: f64,
    s: f64,
}

impl CantileverMode {
    /// The mode of a beam of length `length` (m).
    pub fn new(length: f64) -> Self {
        let bl = first_cantilever_eigenvalue();
        Self {
            beta: bl / length,
            s: (bl.cosh() + bl.cos()) / (bl.sinh() + bl.sin()),
        }
    }

    /// φ(x), the mode shape at distance x from the root (dimensionless; φ(L) = 2).
    pub fn shape(&self, x: f64) -> f64 {
        let b = self.beta * x;
        b.cosh() - b.cos() - self.s * (b.sinh() - b.sin())
    }
}

/// Mass-weighted integrals of the panel along its length, computed by quadrature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalIntegrals {
    /// ∫σ dx = σ L (kg).
    pub mass: f64,
    /// ∫σ x dx (kg m).
    pub first_moment: f64,
    /// ∫σ x² dx (kg m²).
    pub second_moment: f64,
    /// ∫σ φ dx (kg).
    pub shape: f64,
    /// ∫σ x φ dx (kg m).
    pub moment_shape: f64,
    /// ∫σ φ² dx (kg), the modal mass.
    pub shape_squared: f64,
}

impl ModalIntegrals {
    /// The integrals for a uniform panel (composite 10-point Gauss–Legendre on 8 panels).
    pub fn of(panel: &PanelParameters) -> Self {
        let sigma = panel.mass_per_length();
        let length = panel.length;
        let mode = CantileverMode::new(length);
        let rule = GaussLegendre::new(10);
        let int = |f: &dyn Fn(f64) -> f64| sigma * rule.integrate(0.0, length, 8, f);
        Self {
            mass: sigma * length,
            first_moment: sigma * length * length / 2.0,
            second_moment: sigma * length.powi(3) / 3.0,
            shape: int(&|x| mode.shape(x)),
            moment_shape: int(&|x| x * mode.shape(x)),
            shape_squared: int(&|x| mode.shape(x).powi(2)),
        }
    }
}

/// Modal stiffness k = ω₁² ∫σφ² (N/m per unit η), so that the clamped panel oscillates at
/// the frequency of (11).
pub fn modal_stiffness(panel: &PanelParameters, integrals: &ModalIntegrals) -> f64 {
    panel.first_mode_frequency().powi(2) * integrals.shape_squared
}
