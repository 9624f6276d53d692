//! The spatial scenario file (`designs/spatial_scenario.ron`): the robot and its appendages,
//! the rest-to-rest quintic in joint space, the control rate, the noise on q, q̇ and the base
//! attitude, the parameter spread, h_cm and the appendage switches. The planar scenario
//! format ([`crate::scenario`]) is unchanged; [`is_spatial_scenario`] tells the two apart.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::SimError;
use crate::law::HinfDiscretisation;
use crate::scenario::{
    CriterionWeights, IntegratorSettings, ReferenceAcceleration, Requirements, UncertaintySettings,
    check_ranking, read_ron,
};

/// Standard deviations and seed of the measurement noise of a spatial robot: white Gaussian
/// on every q and q̇ and a small rotation of the measured base attitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialNoiseSettings {
    /// Standard deviation of each joint angle's noise (rad).
    pub q_std_rad: f64,
    /// Standard deviation of each joint rate's noise (rad/s).
    pub qd_std_rad_s: f64,
    /// Standard deviation of each component of the attitude error's rotation vector (rad),
    /// applied in base axes.
    pub attitude_std_rad: f64,
    /// Seed of the generator.
    pub seed: u64,
}

/// A spatial scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialScenarioFile {
    /// The robot's URDF (the true plant's nominal rigid bodies), relative to this file.
    pub robot: PathBuf,
    /// The base-appendages file (panel, slosh), relative to this file.
    pub appendages: PathBuf,
    /// The design files of the study, relative to this file.
    pub designs: Vec<PathBuf>,
    /// q_in of the quintic (40) in joint space (rad), one per joint.
    pub q_in_rad: Vec<f64>,
    /// q_fin (rad), one per joint.
    pub q_fin_rad: Vec<f64>,
    /// T of (41) and the length of a run (s).
    pub duration_s: f64,
    /// Rate of the control law (Hz); torques are held between samples.
    pub control_rate_hz: f64,
    /// The reference acceleration the law gets.
    pub reference_acceleration: ReferenceAcceleration,
    /// Plant integration.
    pub integrator: IntegratorSettings,
    /// Measurement noise on q, q̇ and the attitude.
    pub noise: SpatialNoiseSettings,
    /// Angular momentum about the system centre of mass, inertial axes (N m s); the
    /// controllers assume the same.
    pub h_cm: [f64; 3],
    /// Parameter uncertainty of the true plant.
    pub uncertainty: UncertaintySettings,
    /// Whether the flexible panel is part of the true plant.
    pub panel: bool,
    /// Whether the fuel slosh is part of the true plant.
    pub slosh: bool,
    /// Discretisation of the H∞ part of MB-PD/H∞ at the control period.
    pub hinf_discretisation: HinfDiscretisation,
    /// Rate of the time series written to CSV files and plotted (Hz).
    pub record_rate_hz: f64,
    /// What LPV/H∞ would cost on this arm (the report's LPV section): samples along the
    /// trajectory, the energy fractions of the PSM order, the SDP timing budget and the
    /// weights of the vertex plants.
    pub lpv: formats::spatial_lpv::SpatialLpvSettings,
    /// The SDP cost of LPV/H∞ as `cargo xtask lpv-cost` measured and wrote it, relative to this
    /// file; absent: the report says it was not measured.
    #[serde(default)]
    pub lpv_cost: Option<PathBuf>,
    /// What a controller must achieve to be ranked; none when absent.
    #[serde(default)]
    pub requirements: Requirements,
    /// The weights of the criteria in the ranking's score; all 1 when absent.
    #[serde(default)]
    pub criterion_weights: CriterionWeights,
}

/// Whether the RON text of a scenario file is a spatial one (it names a `robot`), so that the
/// command line reads it with [`SpatialScenario::load`] rather than the planar reader.
pub fn is_spatial_scenario(text: &str) -> bool {
    let options = ron::Options::default().with_default_extension(formats::ron_text::ron_extensions());
    match options.from_str::<ron::Value>(text) {
        Ok(ron::Value::Map(map)) => map
            .keys()
            .any(|k| matches!(k, ron::Value::String(s) if s == "robot")),
        _ => false,
    }
}

/// A loaded spatial scenario with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialScenario {
    /// The file.
    pub path: PathBuf,
    /// Its content.
    pub file: SpatialScenarioFile,
}

impl SpatialScenario {
    /// Reads and checks a spatial scenario file (ranges and lengths; that q_in and q_fin fit
    /// the robot is checked when the robot is read, [`super::SpatialSetup::new`]).
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let scenario = Self {
            path: path.to_path_buf(),
            file: read_ron(path)?,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), SimError> {
        let f = &self.file;
        let invalid = |field: &str, value: f64, reason: &'static str| SimError::Invalid {
            path: self.path.clone(),
            field: field.into(),
            value,
            reason,
        };
        for (field, value) in [
            ("duration_s", f.duration_s),
            ("control_rate_hz", f.control_rate_hz),
            ("integrator.max_step_s", f.integrator.max_step_s),
            ("record_rate_hz", f.record_rate_hz),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(field, value, "must be positive and finite"));
            }
        }
        for (field, value) in [
            ("noise.q_std_rad", f.noise.q_std_rad),
            ("noise.qd_std_rad_s", f.noise.qd_std_rad_s),
            ("noise.attitude_std_rad", f.noise.attitude_std_rad),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(invalid(field, value, "must be finite and not negative"));
            }
        }
        if !(f.uncertainty.spread.is_finite() && (0.0..1.0).contains(&f.uncertainty.spread)) {
            return Err(invalid(
                "uncertainty.spread",
                f.uncertainty.spread,
                "must be in [0, 1): a factor 1 - spread must stay positive",
            ));
        }
        for (k, value) in f.h_cm.iter().enumerate() {
            if !value.is_finite() {
                return Err(invalid(&format!("h_cm[{k}]"), *value, "must be finite (N m s)"));
            }
        }
        for (field, values) in [("q_in_rad", &f.q_in_rad), ("q_fin_rad", &f.q_fin_rad)] {
            if let Some((k, value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(invalid(&format!("{field}[{k}]"), *value, "must be finite (rad)"));
            }
        }
        if f.record_rate_hz > f.control_rate_hz {
            return Err(invalid(
                "record_rate_hz",
                f.record_rate_hz,
                "must not exceed control_rate_hz",
            ));
        }
        check_ranking(&self.path, &f.requirements, &f.criterion_weights)?;
        if f.designs.is_empty() {
            return Err(SimError::Setting {
                path: self.path.clone(),
                field: "designs".into(),
                message: "no designs listed: name at least one design file".into(),
            });
        }
        Ok(())
    }

    /// A path of the scenario, relative to the scenario file.
    pub fn resolve(&self, reference: &Path) -> PathBuf {
        formats::physical::resolve_reference(&self.path, reference)
    }
}
