//! The planar free-floating space manipulator of the paper (Section IV, Tables I and II).
//!
//! * [`Parameters`]: Tables I, II and the slosh data, the appendages' mounts and mass
//!   accounting (documented defaults in [`parameters`]), perturbation for a true plant.
//! * [`ReducedModel`]: the joint-space model (1) `H(q) q̈ + c_h + g_h = τ` of the rigid
//!   system at angular momentum h_cm, the base rate θ̇₀, the end effector's generalized
//!   Jacobian and the base rotation along a joint path at h_cm = 0.
//! * [`QuasiLpv`]: the factorisation (27)–(30), (48) with scheduling parameters ρ₁…ρ₈.
//! * [`FullModel`]: the simulation model in (x₀, y₀, θ₀, q₁, q₂, η, s) with the flexible
//!   panel and the fuel slosh, and consistent initial states.
//! * [`integrate`]: RK4, Ralston's RK3 and adaptive Dormand–Prince integrators.
//! * [`trajectory`]: the desired joint trajectory (40)–(41).
//! * [`spatial`]: the spatial free-floating robot with N joints from URDF: reduced model,
//!   generalized Jacobian, full model with panel and slosh.
//!
//! Units are SI and radians throughout.

#![warn(missing_docs)]

mod appendage;
mod chain;
mod error;
pub mod full;
mod inertia;
pub mod integrate;
mod jacobian;
mod ldl;
pub mod lpv;
pub mod panel;
pub mod parameters;
mod path;
pub mod quadrature;
mod reduced;
pub mod spatial;
pub mod trajectory;

/// The linear-algebra crate of this API (fixed-size vectors and matrices), re-exported so that
/// callers use the same version.
pub use nalgebra;

pub use error::ModelError;
pub use full::{Coordinates, FullModel, FullState, InitialConditions, coordinate};
pub use inertia::{InertiaBlocks, InertiaBlocksGradient};
pub use jacobian::GeneralizedJacobian;
pub use lpv::{QuasiLpv, SchedulingParameters};
pub use parameters::{
    BaseParameters, LinkParameters, MassAccounting, Mount, PanelParameters, Parameters, Perturbation,
    SloshParameters,
};
pub use reduced::{ReducedModel, ReducedTerms};
