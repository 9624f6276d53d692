//! Design files to certified controllers.
//!
//! The entry points are [`hinfsyn`] (H∞ synthesis of a generalized plant) and [`hinfgs`]
//! (polytopic H∞ synthesis); [`pipeline`] turns a design file into a controller file. File
//! formats (design files, controller files, certificate records) are in the `formats` crate;
//! this crate fills them.
//!
//! - [`riccati`]: stabilising solutions of the H∞ Riccati equations;
//! - [`hinf`]: γ-iteration and the certified central controller;
//! - [`compleib`]: the COMPleib H∞ benchmark plants, their expected classes and verdicts;
//! - [`pipeline`]: design → controller file;
//! - [`psm`]: parameter set mapping, the reduction of the quasi-LPV model (30), (48);
//! - [`sdp`]: semidefinite programs over clarabel (LMIs from blocks, scaling, report);
//! - [`lpv`]: polytopic H∞ synthesis as `hinfgs` does it, with per-vertex certificates;
//! - [`lpv_hinf`]: the paper's LPV/H∞ vertex plants (PSM along the trajectory, weights (49));
//! - [`spatial_mbpd`]: MB-PD and MB-PD/H∞ for a spatial robot with N joints.

#![warn(missing_docs)]
// Checks are written `!(x < limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod compleib;
mod error;
pub mod hinf;
pub mod lpv;
pub mod lpv_hinf;
pub mod mbpd;
pub mod mbpd_hinf;
pub mod pipeline;
pub mod psm;
pub mod riccati;
pub mod sdp;
pub mod spatial_lpv;
pub mod spatial_mbpd;

pub use error::SynthError;

use formats::{HinfOptions, LpvOptions};
use lti::Partitioned;

/// H∞ synthesis of a generalized plant, like MATLAB's `hinfsyn(P, nmeas, ncon)`: the
/// optimal level γ_opt and a certified central controller `u = K y`.
///
/// **Purpose.** Find the smallest γ for which a stabilising `K` with `‖P ⋆ K‖∞ < γ` exists
/// (to `options.gamma_rel_tol`), and deliver `K` at `γ_opt (1 + gamma_backoff)`.
///
/// **Method.** Glover–Doyle γ-iteration on the two H∞ Riccati equations (X∞, Y∞) and the
/// coupling `ρ(X∞Y∞) < γ²`, each solved by the ordered real Schur form of its Hamiltonian
/// with Newton refinement ([`riccati::care`]); the plant is first balanced and its `D12`,
/// `D21` normalised; the γ bracket starts at the H2 controller's closed-loop norm and is
/// narrowed by certified levels ([`hinf`] documents the steps).
///
/// **Numerical aspects.** A level whose Riccati equations cannot be solved to accuracy is
/// *undecided* and moves neither end of the bracket. The delivered controller is certified on
/// the user's plant by routes independent of the synthesis: closed-loop poles, the level-set
/// H∞ norm and the bounded-real Riccati equation ([`formats::HinfCertificate`]).
///
/// **Errors.** [`hinf::HinfError`]: an assumption A1–A4 fails (with the offending mode or
/// frequency), an option is out of range, or no certified controller was found.
///
/// ```
/// use lti::{Matrix, Partitioned, StateSpace};
///
/// // ẋ = −x + w + u, z = [x; u], y = x + w: γ_opt is well below 1.
/// let sys = StateSpace::from_rows(
///     &[vec![-1.0]],
///     &[vec![1.0, 1.0]],
///     &[vec![1.0], vec![0.0], vec![1.0]],
///     &[vec![0.0, 0.0], vec![0.0, 1.0], vec![1.0, 0.0]],
/// )?;
/// let plant = Partitioned::new(sys, 1, 1)?;
/// let design = synth::hinfsyn(&plant, &synth::hinf::HinfOptions::default())?;
/// assert!(design.gamma_opt < 1.0);
/// assert!(design.certificate.closed_loop_hinf_norm <= design.gamma * (1.0 + 1e-6));
/// assert!(design.certificate.closed_loop_abscissa < 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn hinfsyn(plant: &Partitioned, options: &HinfOptions) -> Result<hinf::HinfDesign, hinf::HinfError> {
    hinf::synthesize(plant.sys(), plant.nmeas(), plant.ncon(), options)
}

/// Polytopic (gain-scheduled) H∞ synthesis, like MATLAB's `hinfgs(pdP)`: vertex controllers
/// `K_k` with one common closed-loop Lyapunov matrix, so that every blend (36) of plant and
/// controllers has H∞ performance γ.
///
/// **Purpose.** Minimise the quadratic H∞ performance γ over the polytope of vertex plants Π_k
/// (31)–(33) and deliver certified vertex controllers at `γ_lmi (1 + gamma_backoff)`.
///
/// **Method.** The Gahinet–Apkarian vertex LMIs in R, S (one pair for the whole polytope),
/// solved as SDPs by clarabel after scaling by the largest vertex Riccati γ_opt; γ narrowed
/// by centring tests; the controllers reconstructed from R, S through the common X_cl
/// ([`lpv`] documents the five steps).
///
/// **Numerical aspects.** Each LMI is scaled by a diagonal congruence before the solve and its
/// minimum eigenvalue re-evaluated on the unscaled matrices at the solution. B2, C2, D12, D21
/// must be the same at every vertex and D22 = 0, as `hinfgs` requires.
///
/// **Errors.** [`lpv::LpvError`]: the polytope is malformed (naming the vertex and matrix),
/// the LMIs are infeasible or the solver fails, or a certificate does not hold.
///
/// ```
/// use lti::{Partitioned, StateSpace};
///
/// // ẋ = a x + w + u with a ∈ [−2, −1], z = [x; u], y = x + w.
/// let vertex = |a: f64| {
///     let sys = StateSpace::from_rows(
///         &[vec![a]],
///         &[vec![1.0, 1.0]],
///         &[vec![1.0], vec![0.0], vec![1.0]],
///         &[vec![0.0, 0.0], vec![0.0, 1.0], vec![1.0, 0.0]],
///     )?;
///     Partitioned::new(sys, 1, 1)
/// };
/// let plant = synth::lpv::PolytopicPlant::of(&[vertex(-1.0)?, vertex(-2.0)?]);
/// let design = synth::hinfgs(&plant, &synth::lpv::LpvOptions::default())?;
/// assert_eq!(design.controllers.len(), 2);
/// for v in &design.certificate.vertices {
///     assert!(v.closed_loop_abscissa < 0.0 && v.norm_over_gamma <= 1.0 + 1e-6);
///     assert!(v.common_lyapunov.min_eigenvalue > 0.0);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn hinfgs(
    plant: &lpv::PolytopicPlant,
    options: &LpvOptions,
) -> Result<lpv::PolytopicDesign, lpv::LpvError> {
    lpv::synthesize_polytopic(plant, options)
}
