//! The evaluation scenario (`designs/scenario.ron`): trajectory timing, control rate,
//! integration, noise, angular momentum, uncertainty and appendages, and the requirements and
//! criterion weights of the ranking. Every default is documented in that file; this module
//! reads and checks it.

use std::path::{Path, PathBuf};

use ffsms::MassAccounting;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::SimError;
use crate::error::io;
use crate::law::HinfDiscretisation;
use crate::noise::NoiseSettings;
use crate::trajectory::Trajectory;

/// Where the angular momentum h_cm of the run comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum AngularMomentum {
    /// The `h_cm` of the scenario's plant description file.
    FromPlant,
    /// This value (N m s).
    Value(f64),
}

/// Which reference acceleration the law gets at a control sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReferenceAcceleration {
    /// The mean of q̈_d over the coming hold interval, the acceleration a zero-order-held torque
    /// can realise.
    HoldMean,
    /// q̈_d at the sample instant: the held torque then lags the reference by half a period.
    Sampled,
}

/// The fixed-step integration of the plant between control samples (Ralston's third-order
/// Runge–Kutta method, three stages).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSettings {
    /// Largest integration step (s); each control period is split into ⌈period / max_step⌉ equal steps.
    pub max_step_s: f64,
}

/// The parameter uncertainty of the true plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySettings {
    /// Relative spread of each parameter's factor, uniform in [1 − spread, 1 + spread].
    pub spread: f64,
    /// Seed of the factors.
    pub seed: u64,
}

/// What a controller must achieve on the scenario's run to be ranked. A limit left out of the
/// file is no limit, so scenario files without requirements rank every controller.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Requirements {
    /// Largest allowed joint error max |q_d,i − q_i| over the run, for each joint (rad).
    #[serde(default)]
    pub max_joint_error_rad: Option<f64>,
    /// Largest allowed torque max |τ_i| over the run, for each joint (N m).
    #[serde(default)]
    pub peak_torque_nm: Option<f64>,
}

/// The weights of the four criteria in the ranking's score. Each weight multiplies the
/// criterion's min–max normalised cost and the sum is divided by the sum of the weights, so
/// only their ratios matter. Every weight defaults to 1: the criteria count equally, as the
/// paper's Table IV adds its marks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionWeights {
    /// Design complexity.
    #[serde(default = "unit_weight")]
    pub design_complexity: f64,
    /// Trajectory error (RMS joint error).
    #[serde(default = "unit_weight")]
    pub trajectory_error: f64,
    /// Required torque (RMS torque).
    #[serde(default = "unit_weight")]
    pub required_torque: f64,
    /// Computational effort (median `step` time).
    #[serde(default = "unit_weight")]
    pub computational_effort: f64,
}

fn unit_weight() -> f64 {
    1.0
}

impl Default for CriterionWeights {
    fn default() -> Self {
        Self {
            design_complexity: 1.0,
            trajectory_error: 1.0,
            required_torque: 1.0,
            computational_effort: 1.0,
        }
    }
}

impl CriterionWeights {
    /// The weights in the order of [`crate::report::ranking::CRITERIA`].
    pub fn as_array(&self) -> [f64; 4] {
        [
            self.design_complexity,
            self.trajectory_error,
            self.required_torque,
            self.computational_effort,
        ]
    }
}

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// The plant description of the true plant, relative to the scenario file.
    pub plant: PathBuf,
    /// The design files of the study, relative to the scenario file.
    pub designs: Vec<PathBuf>,
    /// T of (41) and the length of a run (s).
    pub duration_s: f64,
    /// q_in of (40) (degrees).
    pub q_in_deg: [f64; 2],
    /// q_fin of (40) (degrees).
    pub q_fin_deg: [f64; 2],
    /// Rate of the control law (Hz); torques are held between samples.
    pub control_rate_hz: f64,
    /// The reference acceleration the law gets.
    pub reference_acceleration: ReferenceAcceleration,
    /// Plant integration.
    pub integrator: IntegratorSettings,
    /// Joint measurement noise.
    pub noise: NoiseSettings,
    /// Angular momentum about the system centre of mass.
    pub h_cm: AngularMomentum,
    /// Parameter uncertainty of the true plant.
    pub uncertainty: UncertaintySettings,
    /// Whether the flexible panel is part of the true plant.
    pub panel: bool,
    /// Whether the fuel slosh is part of the true plant.
    pub slosh: bool,
    /// Whether the panel's and the fuel's masses are extra bodies the controller's model does
    /// not know, or already counted in body 0.
    pub mass_accounting: MassAccounting,
    /// Discretisation of the H∞ part of MB-PD/H∞ at the control period.
    pub hinf_discretisation: HinfDiscretisation,
    /// Rate of the time series written to CSV files and plotted (Hz); metrics use every
    /// control sample.
    pub record_rate_hz: f64,
    /// What a controller must achieve to be ranked; none when absent.
    #[serde(default)]
    pub requirements: Requirements,
    /// The weights of the criteria in the ranking's score; all 1 when absent.
    #[serde(default)]
    pub criterion_weights: CriterionWeights,
}

/// Checks the ranking settings of a scenario (planar or spatial) at `path`: each requirement
/// positive and finite, each criterion weight non-negative and finite, and one positive.
pub(crate) fn check_ranking(
    path: &Path,
    requirements: &Requirements,
    weights: &CriterionWeights,
) -> Result<(), SimError> {
    let invalid = |field: &str, value: f64, reason: &'static str| SimError::Invalid {
        path: path.to_path_buf(),
        field: field.into(),
        value,
        reason,
    };
    for (field, limit) in [
        (
            "requirements.max_joint_error_rad",
            requirements.max_joint_error_rad,
        ),
        ("requirements.peak_torque_nm", requirements.peak_torque_nm),
    ] {
        if let Some(v) = limit
            && !(v.is_finite() && v > 0.0)
        {
            return Err(invalid(
                field,
                v,
                "must be positive and finite (leave it out for no limit)",
            ));
        }
    }
    for (field, value) in [
        ("criterion_weights.design_complexity", weights.design_complexity),
        ("criterion_weights.trajectory_error", weights.trajectory_error),
        ("criterion_weights.required_torque", weights.required_torque),
        (
            "criterion_weights.computational_effort",
            weights.computational_effort,
        ),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(invalid(field, value, "must be non-negative and finite"));
        }
    }
    if weights.as_array().iter().sum::<f64>() <= 0.0 {
        return Err(invalid(
            "criterion_weights",
            0.0,
            "at least one weight must be positive for the score to mean anything",
        ));
    }
    Ok(())
}

/// Reads and parses a RON file (a scenario), a parse error giving its line and column.
pub(crate) fn read_ron<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, SimError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    ron::Options::default()
        .with_default_extension(formats::ron_text::ron_extensions())
        .from_str(&text)
        .map_err(|e| SimError::Parse {
            path: path.to_path_buf(),
            line: e.span.start.line,
            col: e.span.start.col,
            message: e.code.to_string(),
        })
}

/// A loaded scenario with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The file.
    pub path: PathBuf,
    /// Its content.
    pub file: ScenarioFile,
}

impl Scenario {
    /// Reads and checks a scenario file.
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
        let positive = [
            ("duration_s", f.duration_s),
            ("control_rate_hz", f.control_rate_hz),
            ("integrator.max_step_s", f.integrator.max_step_s),
            ("record_rate_hz", f.record_rate_hz),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(field, value, "must be positive and finite"));
            }
        }
        for (field, value) in [
            ("noise.q_std_rad", f.noise.q_std_rad),
            ("noise.qd_std_rad_s", f.noise.qd_std_rad_s),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(invalid(field, value, "must be non-negative and finite"));
            }
        }
        let spread = f.uncertainty.spread;
        if !(spread.is_finite() && (0.0..1.0).contains(&spread)) {
            return Err(invalid("uncertainty.spread", spread, "must lie in [0, 1)"));
        }
        if f.record_rate_hz > f.control_rate_hz {
            return Err(invalid(
                "record_rate_hz",
                f.record_rate_hz,
                "must not exceed control_rate_hz",
            ));
        }
        for (field, q) in [("q_in_deg", f.q_in_deg), ("q_fin_deg", f.q_fin_deg)] {
            if let Some(&v) = q.iter().find(|v| !v.is_finite()) {
                return Err(invalid(field, v, "must be finite"));
            }
        }
        check_ranking(&self.path, &f.requirements, &f.criterion_weights)?;
        if let AngularMomentum::Value(h) = f.h_cm
            && !h.is_finite()
        {
            return Err(invalid("h_cm", h, "must be finite"));
        }
        Ok(())
    }

    /// The desired trajectory (40)–(41).
    pub fn trajectory(&self) -> Trajectory {
        let rad = |d: [f64; 2]| Vector2::new(d[0].to_radians(), d[1].to_radians());
        Trajectory::new(
            rad(self.file.q_in_deg),
            rad(self.file.q_fin_deg),
            self.file.duration_s,
        )
    }

    /// The design files the scenario lists, resolved.
    pub fn designs(&self) -> Vec<PathBuf> {
        self.file.designs.iter().map(|d| self.resolve(d)).collect()
    }

    /// A path the scenario names, resolved relative to the scenario file.
    pub fn resolve(&self, reference: &Path) -> PathBuf {
        formats::physical::resolve_reference(&self.path, reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The repository's scenario with `edit` applied, loaded from a temporary directory.
    fn load_edited(edit: impl Fn(&str) -> String) -> Result<Scenario, SimError> {
        let designs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
        let text = std::fs::read_to_string(designs.join("scenario.ron")).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scenario.ron");
        std::fs::write(&path, edit(&text)).unwrap();
        Scenario::load(&path)
    }

    const REQUIREMENTS: &str = "    requirements: (max_joint_error_rad: 1.745e-2, peak_torque_nm: 10.0),\n";

    #[test]
    fn the_papers_requirements_and_weights() {
        let s = load_edited(str::to_string).unwrap();
        assert_eq!(
            s.file.requirements,
            Requirements {
                max_joint_error_rad: Some(1.745e-2),
                peak_torque_nm: Some(10.0)
            }
        );
        assert_eq!(s.file.criterion_weights, CriterionWeights::default());
    }

    #[test]
    fn files_without_ranking_fields_get_the_defaults() {
        let s = load_edited(|t| {
            let start = t.find("    // What a controller must achieve").unwrap();
            let end = t.rfind(')').unwrap();
            format!("{}{}", &t[..start], &t[end..])
        })
        .unwrap();
        assert_eq!(s.file.requirements, Requirements::default());
        assert_eq!(s.file.criterion_weights.as_array(), [1.0; 4]);
        let only_torque =
            load_edited(|t| t.replace(REQUIREMENTS, "    requirements: (peak_torque_nm: 5.0),\n")).unwrap();
        assert_eq!(only_torque.file.requirements.max_joint_error_rad, None);
        assert_eq!(only_torque.file.requirements.peak_torque_nm, Some(5.0));
    }

    #[test]
    fn bad_limits_and_weights_are_named() {
        let e = load_edited(|t| t.replace("peak_torque_nm: 10.0", "peak_torque_nm: -1.0")).unwrap_err();
        assert!(e.to_string().contains("requirements.peak_torque_nm = -1"), "{e}");
        let e = load_edited(|t| t.replace("trajectory_error: 1.0", "trajectory_error: NaN")).unwrap_err();
        assert!(
            e.to_string().contains("criterion_weights.trajectory_error = NaN"),
            "{e}"
        );
        let e = load_edited(|t| t.replace(": 1.0,\n", ": 0.0,\n")).unwrap_err();
        assert!(
            e.to_string().contains("at least one weight must be positive"),
            "{e}"
        );
        let e = load_edited(|t| t.replace("peak_torque_nm: 10.0", "peak_torque: 10.0")).unwrap_err();
        assert!(e.to_string().contains("peak_torque"), "{e}");
    }
}
