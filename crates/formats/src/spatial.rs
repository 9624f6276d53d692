//! The files of a spatial robot's designs: the base-appendages file that sits next to a
//! robot's URDF (e.g. `designs/spart_7dof_appendages.ron`), with the flexible panel and the
//! slosh mass of the spatial full model as [`ffsms::spatial::BaseAppendages`], and the
//! `SpatialMbPd` and `SpatialMbPdHinf` plant specifications of a design file.

use std::path::{Path, PathBuf};

use ffsms::spatial::BaseAppendages;
use serde::{Deserialize, Serialize};

use crate::error::FormatError;
use crate::ron_text::{locate_field, parse_ron};
use crate::specs::{default_bandwidth_ratio, default_model_coriolis, default_zeta};
use crate::weights::HinfWeights;

/// MB-PD for a spatial robot with N joints (payload of the `SpatialMbPd` plant variant): the
/// law (4)–(5) on the robot's reduced model (1), with the gains of the rules (6), (9)–(11)
/// and ω_res from the base's appendages, as in the planar case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialMbPdSpec {
    /// The robot's URDF, relative to the design file.
    pub robot: PathBuf,
    /// The base-appendages file (panel and slosh), relative to the design file: ω_panel and
    /// ω_slosh (11) come from it.
    pub appendages: PathBuf,
    /// `r = ω_res / ω_h` in (9): at least 2 (the paper's choice (44)), ideally 5.
    #[serde(default = "default_bandwidth_ratio")]
    pub bandwidth_ratio: f64,
    /// Damping ratio ζ in (6); the paper takes ζ = 1.
    #[serde(default = "default_zeta")]
    pub zeta: f64,
    /// Whether the law evaluates `ĉ_h`; `false` sets `ĉ_h = 0`, as the paper does for
    /// MB-PD/H∞ (Section IV.2).
    #[serde(default = "default_model_coriolis")]
    pub model_coriolis: bool,
}

/// MB-PD/H∞ for a spatial robot (payload of the `SpatialMbPdHinf` plant variant): the law (12)
/// with the H∞ term designed on the generalized plant (13)–(18) with E of dimension 2N.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialMbPdHinfSpec {
    /// The MB-PD part.
    pub mbpd: SpatialMbPdSpec,
    /// The weights: W_u and W_d N×N, W_e and W_n 2N×2N.
    pub weights: HinfWeights,
}

/// Reads and checks a base-appendages file. A value out of range is reported with its field
/// (`panel.along`) and, where it can be found, its line and column.
pub fn load_base_appendages(path: &Path) -> Result<BaseAppendages, FormatError> {
    let text = std::fs::read_to_string(path).map_err(|source| FormatError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let appendages: BaseAppendages = parse_ron(path, &text)?;
    appendages.validate().map_err(|e| {
        let field = match &e {
            ffsms::ModelError::InvalidParameter { name, .. } => name.clone(),
            _ => "appendages".to_string(),
        };
        let leaf = field.rsplit('.').next().unwrap_or(&field).to_string();
        FormatError::Invalid {
            path: path.to_path_buf(),
            position: locate_field(&text, &leaf),
            field,
            message: e.to_string(),
        }
    })?;
    Ok(appendages)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn designs() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
    }

    #[test]
    fn the_spart_appendages_file_holds_table_ii_and_the_slosh_data() {
        let a = load_base_appendages(&designs().join("spart_7dof_appendages.ron")).unwrap();
        let panel = a.panel.unwrap();
        assert!((panel.material().mass() - 1215.0).abs() < 1e-9);
        assert!((panel.first_mode_frequency() - 3.70).abs() < 0.01);
        assert!((a.slosh.unwrap().frequency() - 0.0906).abs() < 1e-4);
    }

    #[test]
    fn a_bad_value_names_its_field_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.ron");
        let text = std::fs::read_to_string(designs().join("spart_7dof_appendages.ron"))
            .unwrap()
            .replace("along: (0.0, 1.0, 0.0)", "along: (0.0, 2.0, 0.0)");
        std::fs::write(&path, &text).unwrap();
        let err = load_base_appendages(&path).unwrap_err().to_string();
        assert!(
            err.contains("panel.along") && err.contains("unit vector"),
            "{err}"
        );
        let line = text.lines().position(|l| l.contains("along: (0.0, 2.0")).unwrap() + 1;
        assert!(err.contains(&format!(":{line}:")), "{err}");
    }
}
