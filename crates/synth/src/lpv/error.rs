//! Errors of polytopic synthesis. A variant with a `source` names only its own step; the
//! caller prints the chain of sources after it.

use thiserror::Error;

use crate::hinf::{ClosedLoopFailure, HinfError};
use crate::sdp::{SdpError, SdpStatus};

/// Errors of polytopic synthesis.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LpvError {
    /// Fewer than one vertex, or vertices of different sizes.
    #[error("polytope: {detail}")]
    Polytope {
        /// What is wrong.
        detail: String,
    },
    /// A vertex plant cannot be partitioned with the given numbers of measurements and controls.
    #[error("polytope: vertex {vertex} cannot be partitioned")]
    Partition {
        /// The vertex.
        vertex: usize,
        /// Why.
        source: lti::LtiError,
    },
    /// A matrix that must be the same at every vertex differs.
    #[error(
        "{matrix} differs between vertex 0 and vertex {vertex} (largest difference {difference:.3e}): B2, C2, D12, D21 must not depend on the scheduling parameters, as hinfgs requires; filter the control input or the measurement so that the dependence moves into A, B1, C1, D11"
    )]
    VertexDependent {
        /// `"B2"`, `"C2"`, `"D12"`, `"D21"`.
        matrix: &'static str,
        /// The first vertex where it differs.
        vertex: usize,
        /// max |M_vertex − M_0|.
        difference: f64,
    },
    /// D22 ≠ 0.
    #[error(
        "D22 is not zero at vertex {vertex} (largest entry {largest:.3e}): polytopic synthesis needs D22 = 0, as hinfgs; move the feedthrough into the plant's states"
    )]
    D22 {
        /// The vertex.
        vertex: usize,
        /// max |D22|.
        largest: f64,
    },
    /// An option is out of range.
    #[error("option {name} = {value} is invalid: {why}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        why: &'static str,
    },
    /// The H∞ core failed on a vertex (assumptions, normalisation).
    #[error("vertex {vertex}")]
    Vertex {
        /// The vertex.
        vertex: usize,
        /// What failed.
        source: HinfError,
    },
    /// The γ LMI problem has no solution.
    #[error(
        "the vertex LMIs have no common solution R, S (solver status {status:?} after {iterations} iterations, performance scale γ₀ = {gamma_scale:.3e}{bound_note}): {hint}"
    )]
    Infeasible {
        /// Solver status.
        status: SdpStatus,
        /// Iterations.
        iterations: u32,
        /// The scale γ₀ the LMIs were solved with.
        gamma_scale: f64,
        /// Whether any vertex gave a Riccati γ_opt.
        bound_note: &'static str,
        /// What to try.
        hint: &'static str,
    },
    /// The SDP layer failed.
    #[error("SDP")]
    Sdp(#[from] SdpError),
    /// No controller satisfies the bounded-real LMI at a vertex with the common R, S.
    #[error(
        "vertex controller: no controller satisfies the bounded-real LMI at this vertex with the common R, S (best margin {margin:.3e}, solver {status:?})"
    )]
    NoVertexController {
        /// The largest margin found (not positive).
        margin: f64,
        /// The solver's status.
        status: SdpStatus,
    },
    /// A step failed at one vertex.
    #[error("vertex {vertex}")]
    AtVertex {
        /// The vertex.
        vertex: usize,
        /// What failed.
        source: Box<LpvError>,
    },
    /// The closed loop of a vertex fails its certificate.
    #[error("vertex {vertex}: certificate")]
    VertexCertificate {
        /// The vertex.
        vertex: usize,
        /// What fails.
        source: ClosedLoopFailure,
    },
    /// The bounded-real LMI with the common X_cl does not hold at a vertex.
    #[error(
        "vertex {vertex}: the bounded-real LMI with the common X_cl fails (largest eigenvalue {largest:.3e}): no quadratic performance guarantee"
    )]
    CommonLyapunov {
        /// The vertex.
        vertex: usize,
        /// Its largest eigenvalue (not negative).
        largest: f64,
    },
    /// The centring problem at the delivered γ has no strictly feasible point.
    #[error(
        "centring at γ = {gamma:.6e} found no strictly feasible point (margin {margin:.3e}, solver {status:?})"
    )]
    NotCentred {
        /// The delivered γ tried.
        gamma: f64,
        /// The margin found.
        margin: f64,
        /// The solver's status.
        status: SdpStatus,
    },
    /// X_cl is not positive definite.
    #[error("X_cl is not positive definite (λ_min = {min_eigenvalue:.3e})")]
    LyapunovIndefinite {
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The blended closed loop at an interior point of the box is not stable, or its attained
    /// H∞ norm exceeds γ: a proven violation.
    #[error("the blended closed loop at interior point t = {t:?}")]
    Interior {
        /// The point's position in the box.
        t: Vec<f64>,
        /// What fails.
        source: ClosedLoopFailure,
    },
    /// The bounded-real LMI with X_cl does not hold at an interior point.
    #[error("the bounded-real LMI with X_cl fails at an interior point (largest eigenvalue {largest:.3e})")]
    InteriorLyapunov {
        /// The largest eigenvalue over the points (not negative).
        largest: f64,
    },
    /// No set of controllers passed its certificate.
    #[error(
        "no set of vertex controllers passed its certificate (γ_lmi = {gamma_lmi:.6e}; last try at γ = {gamma:.6e}; a larger gamma_backoff may help)"
    )]
    Certificate {
        /// The LMI optimum.
        gamma_lmi: f64,
        /// Last γ tried.
        gamma: f64,
        /// Why the last try failed.
        source: Box<LpvError>,
    },
    /// Synthesis failed in the balanced coordinates and in the plant's own.
    #[error(
        "in balanced state coordinates: {}; in the plant's own coordinates: {}",
        formats::error_chain(balanced),
        formats::error_chain(unbalanced)
    )]
    BothCoordinates {
        /// The failure with balancing.
        balanced: Box<LpvError>,
        /// The failure without.
        unbalanced: Box<LpvError>,
    },
    /// An SVD did not converge.
    #[error("SVD of {of} did not converge")]
    Svd {
        /// The matrix.
        of: &'static str,
    },
    /// I − S R is singular: X_cl cannot be built from R and S.
    #[error(
        "I − S R is singular (σ_min = {sigma_min:.3e}): the coupling [R I; I S] ⪰ 0 is tight; increase the back-off"
    )]
    CouplingSingular {
        /// Its smallest singular value.
        sigma_min: f64,
    },
    /// A dense linear-algebra step failed.
    #[error("numerical failure: {what}")]
    Linalg {
        /// The step.
        what: &'static str,
        /// Why.
        source: lti::LtiError,
    },
    /// The LMI-only narrowing found every level feasible far below the confirmed γ.
    #[error(
        "the centring test calls every γ feasible down to {lowest:.3e}, far below the confirmed γ {confirmed:.6e}: the LMI problem is badly posed; set lpv.gamma_scale near the expected γ"
    )]
    AllFeasible {
        /// The lowest level tried (user's units).
        lowest: f64,
        /// The confirmed γ (user's units).
        confirmed: f64,
    },
    /// Neither the minimised γ nor any level tried above it is strictly feasible.
    #[error(
        "γ = {first_level:.6e} (the minimised γ {minimised:.6e}, or just above the vertex bound) could not be confirmed strictly feasible, nor {attempts} levels above it; tighten lpv.sdp.tolerance or raise lpv.sdp.max_iter"
    )]
    Unconfirmed {
        /// The first level tested (user's units).
        first_level: f64,
        /// The minimised γ (user's units).
        minimised: f64,
        /// Levels tried above it.
        attempts: u32,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    fn lti_error() -> lti::LtiError {
        lti::LtiError::NoConvergence { routine: "QR" }
    }

    /// Each variant with a source names its own step only; [`chain`] prints the source once.
    #[test]
    fn messages_do_not_repeat_their_source() {
        let inner = LpvError::Linalg {
            what: "the test step",
            source: lti_error(),
        };
        let errors = [
            LpvError::Partition {
                vertex: 2,
                source: lti_error(),
            },
            LpvError::Sdp(SdpError::NonFinite { name: "F".into() }),
            LpvError::AtVertex {
                vertex: 1,
                source: Box::new(inner.clone()),
            },
            LpvError::VertexCertificate {
                vertex: 0,
                source: ClosedLoopFailure::Unstable { abscissa: 1.0 },
            },
            LpvError::Interior {
                t: vec![0.5],
                source: ClosedLoopFailure::Norm { cause: lti_error() },
            },
            LpvError::Certificate {
                gamma_lmi: 1.0,
                gamma: 1.02,
                source: Box::new(inner.clone()),
            },
            inner,
        ];
        for e in &errors {
            let source = e.source().expect("every listed variant has a source").to_string();
            let text = e.to_string();
            assert!(!text.contains(&source), "{text:?} repeats {source:?}");
            let full = formats::error_chain(e);
            assert_eq!(full.matches(&source).count(), 1, "{full:?}");
        }
    }
}
