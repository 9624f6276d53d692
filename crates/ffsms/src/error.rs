use thiserror::Error;

/// Errors of the model crate.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter is out of its physical range (non-finite, negative, or zero where a
    /// positive value is needed).
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Which parameter, e.g. `"links[1].mass"`.
        name: String,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// With [`MassAccounting::IncludedInBase`](crate::MassAccounting::IncludedInBase) the
    /// appendages weigh more, or are more inertial about the base centre of mass, than body 0
    /// itself, so no base structure is left.
    #[error(
        "body 0 cannot contain the enabled appendages: the base structure would have {quantity} = {value}"
    )]
    InfeasibleMassAccounting {
        /// `"mass"` (kg) or `"inertia"` (kg m²) of the remaining base structure.
        quantity: &'static str,
        /// The non-positive value it would have.
        value: f64,
    },
    /// A state or input holds NaN or an infinite value.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },
    /// A mass matrix is not positive definite at the given state (only possible for
    /// non-finite or absurd inputs).
    #[error("the {which} mass matrix is not positive definite at this state")]
    NotPositiveDefinite {
        /// `"reduced"` (H) or `"full"` (M).
        which: &'static str,
    },
    /// An input vector has the wrong number of entries.
    #[error("{what} has {got} values; {expected} are needed")]
    WrongLength {
        /// Which input, e.g. `"q"`.
        what: &'static str,
        /// The count the model needs.
        expected: usize,
        /// The count given.
        got: usize,
    },
    /// A base attitude quaternion whose norm differs from 1 by more than 1e-6.
    #[error(
        "the attitude quaternion (w, x, y, z) has norm {norm}, not 1 (within 1e-6): give a unit quaternion"
    )]
    NonUnitQuaternion {
        /// Its norm.
        norm: f64,
    },
    /// A state whose attitude quaternion has collapsed (norm below 0.5, or not finite).
    #[error(
        "the state's attitude quaternion has norm {norm}: it must stay near 1; renormalise the state after each integration step"
    )]
    DegenerateAttitude {
        /// Its norm.
        norm: f64,
    },
}
