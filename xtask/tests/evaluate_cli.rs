//! `evaluate` and `simulate` through the binary: the JSON contract, atomic outputs, clear
//! errors with a non-zero exit and no partial files on bad input.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod planar;

/// The repository's designs in `dir`, the scenario shortened to 5 s.
fn workspace(dir: &Path) {
    planar::planar_workspace(dir, 5.0);
}

fn xtask(dir: &Path, args: &[&str]) -> Output {
    planar::xtask(dir, args)
}

const EVALUATE: [&str; 9] = [
    "evaluate",
    "--json",
    "--scenario",
    "scenario.ron",
    "--controllers",
    "controllers",
    "--reports",
    "reports",
    "--quiet",
];

#[test]
fn evaluate_json_and_simulate_csv() {
    let tmp = tempfile::tempdir().unwrap();
    workspace(tmp.path());
    let out = xtask(tmp.path(), &EVALUATE);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let dir = PathBuf::from(v["report_dir"].as_str().unwrap());
    assert!(tmp.path().join(&dir).join("report.md").exists());
    let names: Vec<&str> = v["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["mbpd", "mbpd_hinf", "lpv_hinf"]);
    for c in v["controllers"].as_array().unwrap() {
        for key in [
            "kind",
            "rms_error_rad",
            "max_error_rad",
            "rms_torque_nm",
            "peak_torque_nm",
            "step_time_us",
        ] {
            assert!(!c[key].is_null(), "{key}");
        }
        assert!(c["rms_error_rad"].as_f64().unwrap() <= c["max_error_rad"].as_f64().unwrap());
    }

    let out = xtask(
        tmp.path(),
        &[
            "simulate",
            "controllers/mbpd.controller.ron",
            "--scenario",
            "scenario.ron",
            "--ideal",
            "--csv",
            "ideal.csv",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(tmp.path().join("ideal.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,q1,q2,q1_ref,q2_ref,"), "{header}");
    assert!(header.contains("theta0") && header.contains("panel_eta") && header.contains("slosh_s"));
}

#[test]
fn bad_input_fails_cleanly_without_partial_files() {
    let tmp = tempfile::tempdir().unwrap();
    workspace(tmp.path());
    let path = tmp.path().join("scenario.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replace("control_rate_hz:", "control_rate:")).unwrap();
    let out = xtask(tmp.path(), &EVALUATE);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("scenario.ron") && err.contains("control_rate"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    assert!(!tmp.path().join("reports").exists());

    let out = xtask(
        tmp.path(),
        &["simulate", "missing.controller.ron", "--csv", "out.csv"],
    );
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.controller.ron"));
    assert!(!tmp.path().join("out.csv").exists());

    std::fs::write(&path, text.replace("duration_s: 5.0,", "duration_s: -1.0,")).unwrap();
    let out = xtask(tmp.path(), &EVALUATE);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("duration_s"));
    assert!(!tmp.path().join("reports").exists());
}
