//! Errors of constructing a control law.

use lti::LtiError;
use lti::discretize::DiscretizeError;
use thiserror::Error;

/// Why a control law could not be built from its data.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RuntimeError {
    /// A gain diagonal has the wrong number of entries.
    #[error("{name} has {found} diagonal entries, but the arm has {expected} joints")]
    GainCount {
        /// `"K_P"` or `"K_D"`.
        name: &'static str,
        /// Number of joints.
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// A gain is not a positive finite number (the paper's K_P, K_D are positive definite).
    #[error("{name}[{index}] = {value} must be positive and finite")]
    Gain {
        /// `"K_P"` or `"K_D"`.
        name: &'static str,
        /// Entry (0-based).
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// A scalar input is NaN or infinite.
    #[error("{what} = {value} is not finite")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The singularity threshold on |det J*| of a Cartesian law is not positive and finite.
    #[error("the singularity threshold min_det = {value} m^2 on |det J*| must be positive and finite")]
    SingularityThreshold {
        /// The rejected value.
        value: f64,
    },
    /// The H∞ controller does not map the error `E = [e; ė]` to `u∞`.
    #[error(
        "the H∞ controller has {found_inputs} inputs and {found_outputs} outputs; it must take E = [e; ė] \
         ({expected_inputs}) and give u∞ ({expected_outputs})"
    )]
    ControllerShape {
        /// Required inputs, 2N.
        expected_inputs: usize,
        /// Required outputs, N.
        expected_outputs: usize,
        /// Inputs of the given controller.
        found_inputs: usize,
        /// Outputs of the given controller.
        found_outputs: usize,
    },
    /// The sample period is invalid, or the discretisation failed.
    #[error("discretisation: {0}")]
    Discretisation(#[from] DiscretizeError),
    /// The continuous controller is stable, but its discretisation is not.
    #[error(
        "the discretised H∞ controller is not stable (spectral radius {spectral_radius}) although the \
         continuous one is (spectral abscissa {abscissa:e})"
    )]
    UnstableDiscretisation {
        /// Largest pole magnitude of the discrete controller.
        spectral_radius: f64,
        /// Largest real part of the continuous controller's poles.
        abscissa: f64,
    },
    /// The poles of the controller could not be computed.
    #[error(transparent)]
    Lti(#[from] LtiError),
}
