//! The base-appendages file that sits next to a robot's URDF (e.g.
//! `designs/spart_7dof_appendages.ron`): the flexible panel and the slosh mass of the spatial
//! full model, as [`ffsms::spatial::BaseAppendages`].

use std::path::Path;

use ffsms::spatial::BaseAppendages;

use crate::error::FormatError;
use crate::ron_text::{locate_field, parse_ron};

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
