//! The spatial study: the paper's comparison on a spatial robot with N joints from URDF
//! (SPART's 7-DOF arm in `designs/spatial_scenario.ron`). The true plant is the spatial full
//! model ([`ffsms::spatial::SpatialFullModel`]: 6-DOF base with a quaternion attitude, panel
//! and slosh) with every mass property and appendage parameter off by up to ±spread; the laws
//! are the runtime's spatial MB-PD and MB-PD/H∞; the metrics are the planar study's over N
//! joints.
//!
//! * [`scenario`] — `designs/spatial_scenario.ron`.
//! * [`plant`] — the perturbed true plant; [`noise`] — on q, q̇ and the attitude.
//! * [`law`] — controller file → runtime law.
//! * [`run`] — one closed-loop run ([`SpatialSetup::run`]); [`record`] — what it records.
//! * [`study`] — the study over the scenario's designs, with Monte Carlo.
//! * [`report`], [`plot`] — `reports/<run>/` of the spatial study.

pub mod law;
pub mod noise;
pub mod plant;
pub mod plot;
pub mod record;
pub mod report;
pub mod run;
pub mod scenario;
pub mod study;

pub use record::{SpatialRecord, SpatialRow};
pub use run::{SpatialRunOptions, SpatialSetup};
pub use scenario::{SpatialScenario, is_spatial_scenario};
pub use study::{SpatialOutcome, SpatialStudy};
