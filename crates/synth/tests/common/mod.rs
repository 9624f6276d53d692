//! Helpers shared by the hard-plant H∞ tests: matrices from row-major entries, the dense
//! closed-loop frequency sweep, and the design-and-check and γ_opt assertions.

use faer::Mat;
use lti::interconnect::lft_lower;
use lti::{Matrix, StateSpace};
use synth::hinf::{HinfDesign, HinfOptions, synthesize};

/// A `rows × cols` matrix from its entries in row-major order.
pub fn mat(rows: usize, cols: usize, entries: &[f64]) -> Matrix {
    assert_eq!(entries.len(), rows * cols);
    Mat::from_fn(rows, cols, |i, j| entries[i * cols + j])
}

/// Largest σ̄ of `g` over ω = 0 and a logarithmic grid spanning the plants' time scales
/// (poles from −2e-7 to −1e3): a lower bound of ‖g‖∞ computed without the level-set method.
pub fn sweep(g: &StateSpace) -> (f64, f64) {
    lti::hinf_norm::grid_lower_bound(g, 1e-9, 1e6, 6000).unwrap()
}

/// Synthesises with the default options and checks what every plant must satisfy whatever
/// its γ_opt: a certified controller, a stable closed loop, and a sweep within the delivered γ.
pub fn design_and_check(name: &str, plant: &StateSpace, nmeas: usize, ncon: usize) -> HinfDesign {
    let design = synthesize(plant, nmeas, ncon, &HinfOptions::default())
        .unwrap_or_else(|e| panic!("{name}: synthesis failed: {e}"));
    let c = &design.certificate;
    assert!(
        c.closed_loop_abscissa < 0.0 && c.norm_over_gamma <= 1.0 + 1e-6,
        "{name}: certificate does not hold: {c:?}"
    );
    let closed = lft_lower(plant, &design.controller, nmeas, ncon).unwrap();
    let abscissa = closed.spectral_abscissa().unwrap();
    assert!(
        abscissa < 0.0,
        "{name}: closed loop unstable (abscissa {abscissa:e})"
    );
    let (swept, at) = sweep(&closed);
    assert!(
        swept <= design.gamma * (1.0 + 1e-6),
        "{name}: sweep {swept:.9e} at ω = {at:e} exceeds the delivered γ = {:.9e}",
        design.gamma
    );
    design
}

/// `|γ_opt / γ_ref − 1| ≤ 1e-4`.
pub fn assert_gamma_opt(name: &str, design: &HinfDesign, reference: f64) {
    let rel = (design.gamma_opt / reference - 1.0).abs();
    assert!(
        rel <= 1e-4,
        "{name}: γ_opt = {:.12e}, reference {reference:.12e} (relative error {rel:.3e})",
        design.gamma_opt
    );
}
