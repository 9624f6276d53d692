//! Errors of constructing a control law.

use lti::LtiError;
use lti::discretize::DiscretizeError;
use thiserror::Error;

/// Why a control law could not be built from its data.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RuntimeError {
    /// The robot description of a spatial law is invalid.
    #[error("the robot description is invalid")]
    Robot(#[from] ffsms::spatial::RobotError),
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
    #[error("discretisation")]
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
    /// The scheduling map's data of the LPV/H∞ law has the wrong number of entries.
    #[error("{what} has {found} entries, expected {expected}")]
    SchedulingLength {
        /// `"means"`, `"scales"`, `"lower"` or `"upper"`.
        what: &'static str,
        /// Required entries: 8 (one per ρᵢ of (48)) or m (one per θⱼ).
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// A direction of the scheduling map does not have one entry per ρᵢ of (48).
    #[error("scheduling direction {direction} has {found} entries, expected {expected}")]
    DirectionLength {
        /// Which direction (0-based, the θ it defines).
        direction: usize,
        /// Required entries, 8.
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// The number m of reduced scheduling parameters θ is not between 1 and the number of ρᵢ.
    #[error("the scheduling map has {found} directions; m must be between 1 and {max}")]
    SchedulingOrder {
        /// Directions given.
        found: usize,
        /// The number of scheduling parameters ρᵢ of (48), 8.
        max: usize,
    },
    /// A component marked constant is not one of ρ₁…ρ₈.
    #[error("constant component index {index} is not below {count}")]
    ConstantIndex {
        /// The rejected 0-based index.
        index: usize,
        /// The number of scheduling parameters ρᵢ of (48), 8.
        count: usize,
    },
    /// A non-constant scheduling parameter has a scale that is not positive.
    #[error("scales[{index}] = {value} of a non-constant scheduling parameter must be positive")]
    SchedulingScale {
        /// Which ρᵢ (0-based).
        index: usize,
        /// The rejected scale.
        value: f64,
    },
    /// A side of the box of θ, whose corners are the vertices Π of (37), is empty or a point.
    #[error("the box of θ[{index}] is [{lower}, {upper}]; it needs lower < upper")]
    SchedulingBox {
        /// Which θⱼ (0-based).
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// The number of vertex controllers of (36) is not 2^m.
    #[error("{found} vertex controllers given, but m = {order} scheduling parameters need 2^m = {expected}")]
    VertexCount {
        /// m, the number of reduced scheduling parameters θ.
        order: usize,
        /// Required vertices, 2^m.
        expected: usize,
        /// Vertices given.
        found: usize,
    },
    /// A vertex controller of (36) does not map the error `e = x_d − x` to `u_K`.
    #[error(
        "vertex controller {vertex} has {found_inputs} inputs and {found_outputs} outputs; it must take \
         e = x_d − x ({expected_inputs}) and give u_K ({expected_outputs})"
    )]
    VertexShape {
        /// Which vertex (0-based).
        vertex: usize,
        /// Required inputs, 2N.
        expected_inputs: usize,
        /// Required outputs, N.
        expected_outputs: usize,
        /// Inputs of the given controller.
        found_inputs: usize,
        /// Outputs of the given controller.
        found_outputs: usize,
    },
    /// The vertex controllers of (36) do not all have the same order, so they cannot share
    /// one state.
    #[error("vertex controller {vertex} has order {found}, but vertex 0 has order {expected}")]
    VertexOrder {
        /// Which vertex (0-based).
        vertex: usize,
        /// The order of vertex 0.
        expected: usize,
        /// The order of this vertex.
        found: usize,
    },
    /// The poles of the controller could not be computed.
    #[error(transparent)]
    Lti(#[from] LtiError),
}
