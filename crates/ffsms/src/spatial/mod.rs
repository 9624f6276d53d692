//! The spatial free-floating manipulator: a base with a unit-quaternion attitude and N
//! revolute joints read from URDF, with recursive (Featherstone) algorithms.
//!
//! * [`Robot`]: the kinematic tree and mass properties, from URDF ([`Robot::from_urdf`]) or
//!   from a controller file (serde).
//! * [`SpatialReducedModel`]: the reduced joint-space model (1) at a conserved angular
//!   momentum h_cm, the base velocity implied by the momentum, and the end effector's
//!   generalized Jacobian J* with its momentum drift.
//! * [`SpatialFullModel`]: the simulation model (base 6 DOF, joints, and optionally a flexible
//!   panel and a slosh mass on the base).
//!
//! Conventions: the attitude (w, x, y, z) rotates base-frame vectors into the inertial frame;
//! q is in URDF order; total linear momentum is zero (the system centre of mass stays fixed)
//! and h_cm is the angular momentum about the system centre of mass in inertial axes.

pub mod algebra;
mod appendage;
mod error;
mod full;
mod integrate;
mod jacobian;
mod reduced;
mod robot;
mod tree;
#[cfg(feature = "urdf")]
mod urdf;

pub use algebra::{Force, MassProperties, Motion, SpatialInertia, Transform};
pub use appendage::{BaseAppendages, SpatialPanel, SpatialSlosh};
pub use error::{Location, RobotError};
pub use full::{SpatialFullModel, SpatialInitialConditions, SpatialState};
pub use integrate::SpatialRk4;
pub use jacobian::SpatialJacobian;
pub use reduced::{SpatialReducedModel, SpatialTerms, attitude_from_wxyz};
pub use robot::{Frame, Joint, Robot};
