//! The control laws as they would run on board, for the planar two-joint arm of the paper and
//! (MB-PD) for spatial robots with N joints.
//!
//! * [`MbPdLaw`]: the model-based PD (computed-torque) law (4)–(5).
//! * [`MbPdHinfLaw`]: the MB-PD law with the H∞ term (12), the continuous H∞ controller
//!   discretised at the control period ([`Discretisation`], Tustin by default).
//! * [`CartesianMbPdLaw`], [`CartesianMbPdHinfLaw`]: the same laws with the error in
//!   end-effector coordinates, through the Cartesian form (2)–(3) and the generalized
//!   Jacobian; their own `step` returns [`SingularJacobian`] near singularities.
//! * [`SpatialMbPdLaw`]: MB-PD for a spatial robot with N joints ([`ffsms::spatial`]), with the
//!   measured base attitude as an input.
//! * [`LpvHinfLaw`]: the LPV/H∞ law (34)–(39), vertex H∞ controllers blended at every sample
//!   by the [`polytopic_coordinates`] (37)–(38) of the reduced scheduling parameters θ that a
//!   [`SchedulingMap`] computes from ρ₁…ρ₈ of (48), the blend discretised by backward Euler.
//!
//! Each law implements [`ControlLaw`]: at every sample, [`ControlLaw::step`] turns the joint
//! measurement and the reference into joint torques without allocating. Construction checks
//! its input and reports problems as [`RuntimeError`]; nothing reachable from input panics.
//!
//! The laws take their data as plain numbers (gains, realizations, the nominal
//! [`ffsms::ReducedModel`]), not as controller files: reading those belongs to the caller,
//! since this crate must not depend on `synth`. Each law lives in its own module.

#![warn(missing_docs)]

mod cartesian;
mod controller;
mod elimination;
mod error;
mod law;
mod lpv_hinf;
mod mbpd;
mod mbpd_hinf;
mod nominal;
mod spatial_mbpd;

pub use cartesian::{
    CartesianMbPdHinfLaw, CartesianMbPdLaw, CartesianMeasurement, CartesianReference, SingularJacobian,
};
pub use controller::{DiscreteController, Discretisation};
pub use error::RuntimeError;
pub use law::{ControlLaw, JointMeasurement, JointReference};
pub use lpv_hinf::{LpvHinfLaw, SchedulingMap};
/// The polytopic coordinates (37)–(38) the LPV/H∞ law blends its vertex controllers with.
pub use lti::polytope::polytopic_coordinates;
pub use mbpd::MbPdLaw;
pub use mbpd_hinf::MbPdHinfLaw;
pub use nominal::{CoriolisTerm, NominalModel, PdGains};
pub use spatial_mbpd::{SpatialMbPdHinfLaw, SpatialMbPdLaw, SpatialMeasurement, SpatialReference};
