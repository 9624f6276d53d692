//! The spatial study through the binary: `evaluate --scenario spatial_scenario.ron --json`
//! (the planar study's JSON keys, the claim: MB-PD/H∞'s RMS error below a tenth of MB-PD's),
//! `simulate` with a spatial scenario (the CSV columns, `--q-in`/`--q-fin` and their errors),
//! and clear errors with a non-zero exit and no partial file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs")
}

/// The spatial designs and scenario in `dir`, the scenario shortened to `duration` s.
fn workspace(dir: &Path, duration: f64) {
    for f in [
        "spatial_mbpd.ron",
        "spatial_mbpd_hinf.ron",
        "spart_7dof.urdf",
        "spart_7dof_appendages.ron",
        "spatial_lpv_cost.ron",
    ] {
        std::fs::copy(designs().join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(designs().join("spatial_scenario.ron")).unwrap();
    std::fs::write(
        dir.join("spatial_scenario.ron"),
        text.replace("duration_s: 60.0,", &format!("duration_s: {duration:?},")),
    )
    .unwrap();
}

fn xtask(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_spatial_study_holds_the_claim_with_the_planar_json_keys() {
    let tmp = tempfile::tempdir().unwrap();
    workspace(tmp.path(), 60.0);
    let out = xtask(
        tmp.path(),
        &[
            "evaluate",
            "--json",
            "--scenario",
            "spatial_scenario.ron",
            "--controllers",
            "controllers",
            "--reports",
            "reports",
            "--quiet",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "report_dir",
        "scenario",
        "monte_carlo",
        "hinf_tracks_better",
        "ranking",
        "controllers",
    ] {
        assert!(v.get(key).is_some(), "{key} missing");
    }
    let dir = tmp.path().join(v["report_dir"].as_str().unwrap());
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains("The paper's claim on the spatial arm"),
        "{report}"
    );
    for figure in [
        "spatial_errors.svg",
        "spatial_torques.svg",
        "spatial_base_attitude.svg",
    ] {
        assert!(dir.join(figure).exists(), "{figure}");
    }
    let controllers = v["controllers"].as_array().unwrap();
    let names: Vec<&str> = controllers.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["spatial_mbpd", "spatial_mbpd_hinf"]);
    for c in controllers {
        for key in [
            "kind",
            "rms_error_rad",
            "max_error_rad",
            "rms_torque_nm",
            "step_time_us",
            "metrics",
        ] {
            assert!(c.get(key).is_some(), "{key} missing in {c}");
        }
        assert_eq!(
            c["metrics"]["max_error_per_joint_rad"].as_array().unwrap().len(),
            7
        );
    }
    let rms = |k: usize| controllers[k]["rms_error_rad"].as_f64().unwrap();
    assert!(rms(1) < 0.1 * rms(0), "MB-PD/H∞ {} vs MB-PD {}", rms(1), rms(0));
    assert_eq!(v["hinf_error_below_a_tenth"], Value::Bool(true));
}

#[test]
fn simulate_with_a_spatial_scenario_writes_the_contract_csv() {
    let tmp = tempfile::tempdir().unwrap();
    workspace(tmp.path(), 2.0);
    let out = xtask(
        tmp.path(),
        &[
            "synth",
            "spatial_mbpd_hinf.ron",
            "--out",
            "controllers",
            "--quiet",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let controller = "controllers/spatial_mbpd_hinf.controller.ron";
    let out = xtask(
        tmp.path(),
        &[
            "simulate",
            controller,
            "--scenario",
            "spatial_scenario.ron",
            "--q-fin",
            "0.1,-0.1,0.1,-0.1,0.1,-0.1,0.1",
            "--h-cm",
            "0,0,-0.5",
            "--csv",
            "run.csv",
            "--json",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["joints"], 7);
    let csv = std::fs::read_to_string(tmp.path().join("run.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,q1,q2,q3,q4,q5,q6,q7,q1_ref,")
            && header.contains(",quat_w,quat_x,quat_y,quat_z,x0,y0,z0"),
        "{header}"
    );
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        (last[8] - 0.1).abs() < 1e-12 && (last[9] + 0.1).abs() < 1e-12,
        "q_ref at T is q_fin"
    );

    // The ideal plant (the law's model, no noise): the H∞ term rejects the sampling error of the
    // held torque, which a wrong order of [e; ė] at its input would not (MB-PD alone: 2.5e-4 rad
    // RMS on this 20 s run).
    let ideal = xtask(
        tmp.path(),
        &[
            "simulate",
            controller,
            "--scenario",
            "spatial_scenario.ron",
            "--ideal",
            "--duration",
            "20",
            "--csv",
            "ideal.csv",
            "--json",
        ],
    );
    assert!(
        ideal.status.success(),
        "{}",
        String::from_utf8_lossy(&ideal.stderr)
    );
    let v: Value = serde_json::from_slice(&ideal.stdout).unwrap();
    let rms = v["rms_error_rad"].as_f64().unwrap();
    assert!(rms < 1e-5, "ideal MB-PD/H∞ RMS error {rms}");

    let bad = xtask(
        tmp.path(),
        &[
            "simulate",
            controller,
            "--scenario",
            "spatial_scenario.ron",
            "--q-in",
            "0,0",
            "--csv",
            "bad.csv",
        ],
    );
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--q-in takes 7 values") && err.contains("N = 7"),
        "{err}"
    );
    assert!(!tmp.path().join("bad.csv").exists());

    let planar = xtask(
        tmp.path(),
        &[
            "simulate",
            controller,
            "--scenario",
            &designs().join("scenario.ron").display().to_string(),
            "--csv",
            "p.csv",
        ],
    );
    assert!(!planar.status.success());
    let err = String::from_utf8_lossy(&planar.stderr);
    assert!(
        err.contains("spatial_mbpd_hinf") && err.contains("spatial scenario"),
        "{err}"
    );
    assert!(!tmp.path().join("p.csv").exists());
}
