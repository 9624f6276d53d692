//! The planar study's files for the command-line tests that run it.

use std::path::Path;
use std::process::{Command, Output};

/// The repository's planar designs, plant and scenario in `dir`, the scenario shortened to
/// `duration_s` seconds.
pub fn planar_workspace(dir: &Path, duration_s: f64) {
    let designs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs");
    for f in ["mbpd.ron", "mbpd_hinf.ron", "lpv_hinf.ron", "plant.ron"] {
        std::fs::copy(designs.join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(designs.join("scenario.ron")).unwrap();
    std::fs::write(
        dir.join("scenario.ron"),
        text.replace("duration_s: 60.0,", &format!("duration_s: {duration_s:?},")),
    )
    .unwrap();
}

/// Runs the binary of this package's integration tests in `dir`.
pub fn xtask(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}
