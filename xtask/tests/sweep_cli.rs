//! `sweep` through the binary: the output directory and its files, failed variants in the
//! table, the base design's controller left alone, and bad sweep files refused with a
//! non-zero exit and no output.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs")
}

/// The MB-PD/H∞ design, its plant, the scenario shortened to 5 s, a stand-in for the base
/// design's controller file, and a sweep file over `parameters`.
fn workspace(dir: &Path, parameters: &str) {
    for f in ["mbpd_hinf.ron", "plant.ron"] {
        std::fs::copy(designs().join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(designs().join("scenario.ron")).unwrap();
    std::fs::write(
        dir.join("scenario.ron"),
        common::replace_once(&text, "duration_s: 60.0,", "duration_s: 5.0,"),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("controllers")).unwrap();
    std::fs::write(dir.join("controllers/mbpd_hinf.controller.ron"), BASE_CONTROLLER).unwrap();
    std::fs::write(
        dir.join("sweep.ron"),
        format!("(base: \"mbpd_hinf.ron\", parameters: [{parameters}])"),
    )
    .unwrap();
}

const BASE_CONTROLLER: &str = "not touched by a sweep\n";

fn json(out: &Output) -> Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn a_small_sweep_writes_its_directory_and_leaves_the_base_controller_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    workspace(
        dir,
        r#"(path: "plant.weights.w_e.weight.gain", values: [300.0, 1000.0, 3000.0])"#,
    );
    let v = json(&common::run(
        &["sweep", "sweep.ron", "--out", "out", "--json", "--quiet"],
        dir,
    ));
    assert_eq!(v["out_dir"], "out");
    assert_eq!(v["variants"], 3);
    assert_eq!(v["evaluated"], 3);
    let results = v["results"].as_array().unwrap();
    let names: Vec<&str> = results.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["mbpd_hinf_sweep_0", "mbpd_hinf_sweep_1", "mbpd_hinf_sweep_2"]
    );
    for (k, r) in results.iter().enumerate() {
        assert_eq!(r["k"], k);
        let e = &r["outcome"]["Evaluated"];
        assert_eq!(e["certificate"]["ok"], true, "{r}");
        assert!(e["gamma"].as_f64().unwrap() > 0.0);
        assert!(e["rms_error_rad"].as_f64().unwrap() <= e["max_error_rad"].as_f64().unwrap());
        assert!(e["rms_torque_nm"].as_f64().unwrap() <= e["peak_torque_nm"].as_f64().unwrap());
    }
    // Variant 1 has the base design's gain: the same numbers, and the base's place says so.
    assert_eq!(v["base_position"]["same_values_as"], serde_json::json!([1]));
    assert_eq!(
        v["base"]["outcome"]["Evaluated"]["rms_error_rad"],
        results[1]["outcome"]["Evaluated"]["rms_error_rad"]
    );
    // More weight on the error tracks better.
    let error = |k: usize| {
        results[k]["outcome"]["Evaluated"]["rms_error_rad"]
            .as_f64()
            .unwrap()
    };
    assert!(error(0) > error(1) && error(1) > error(2));

    let out = dir.join("out");
    for f in ["report.md", "pareto.svg", "results.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    for k in 0..3 {
        assert!(out.join(format!("designs/mbpd_hinf_sweep_{k}.ron")).is_file());
        assert!(
            out.join(format!("controllers/mbpd_hinf_sweep_{k}.controller.ron"))
                .is_file()
        );
    }
    let pareto: Vec<u64> = v["pareto"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_u64().unwrap())
        .collect();
    assert!(!pareto.is_empty());
    let mut written: Vec<String> = std::fs::read_dir(out.join("pareto"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    written.sort();
    let mut expected: Vec<String> = pareto
        .iter()
        .map(|k| format!("mbpd_hinf_sweep_{k}.ron"))
        .collect();
    expected.sort();
    assert_eq!(written, expected);
    let saved: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(saved["variants"], v["results"]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("| 2 | mbpd_hinf_sweep_2 | 3000 |"), "{report}");
    assert!(
        report.contains("The base design mbpd_hinf has RMS error"),
        "{report}"
    );

    // The base design's controller is untouched and nothing else went into controllers/.
    let base = std::fs::read_to_string(dir.join("controllers/mbpd_hinf.controller.ron")).unwrap();
    assert_eq!(base, BASE_CONTROLLER);
    assert_eq!(std::fs::read_dir(dir.join("controllers")).unwrap().count(), 1);
    assert!(!dir.join("reports").exists());

    // A variant's design file resolves its plant from elsewhere and synthesises.
    let synth = common::run(
        &["synth", "out/pareto/mbpd_hinf_sweep_2.ron", "--out", "elsewhere"],
        dir,
    );
    assert!(
        synth.status.success(),
        "{}",
        String::from_utf8_lossy(&synth.stderr)
    );
    assert!(dir.join("elsewhere/mbpd_hinf_sweep_2.controller.ron").is_file());

    // Without --out: the next numbered directory, with the same results one variant after
    // another as in parallel; an occupied --out is refused.
    let args = [
        "sweep",
        "sweep.ron",
        "--reports",
        "reports",
        "--json",
        "--quiet",
        "--sequential",
    ];
    let sequential = json(&common::run(&args, dir));
    assert_eq!(sequential["out_dir"], "reports/sweep-0001");
    assert_eq!(sequential["results"], v["results"]);
    let again = common::run(&["sweep", "sweep.ron", "--out", "out", "--quiet"], dir);
    assert!(!again.status.success());
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(stderr.contains("out exists and is not empty"), "{stderr}");
}

#[test]
fn a_variant_that_fails_synthesis_is_reported_and_the_sweep_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    workspace(
        dir,
        r#"(path: "plant.weights.w_u.weight.pole", values: [50.0, -50.0])"#,
    );
    let out = common::run(&["sweep", "sweep.ron", "--out", "out"], dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("| 1 | mbpd_hinf_sweep_1 | -50 | failed (synthesis) |"),
        "{stdout}"
    );
    assert!(
        stdout.contains("failed       mbpd_hinf_sweep_1 failed at synthesis:"),
        "{stdout}"
    );
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/results.json")).unwrap()).unwrap();
    assert_eq!(results["variants"][1]["outcome"]["Failed"]["stage"], "Synthesis");
    assert_eq!(results["pareto"], serde_json::json!([0]));
    assert!(dir.join("out/designs/mbpd_hinf_sweep_1.ron").is_file());
    assert!(
        !dir.join("out/controllers/mbpd_hinf_sweep_1.controller.ron")
            .exists()
    );
}

#[test]
fn bad_sweep_files_are_refused_naming_the_file_and_the_path_with_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let cases = [
        (
            r#"(path: "plant.weights.w_e.weight.gian", values: [1.0])"#,
            "sweep.ron: parameter `plant.weights.w_e.weight.gian`: plant.weights.w_e.weight (Rational) has no \
             field `gian`; its fields are den, gain, num",
        ),
        (
            r#"(path: "plant.weights.w_e.size", values: [2.5])"#,
            "sweep.ron: parameter `plant.weights.w_e.size`: plant.weights.w_e.size holds an integer (4); 2.5 \
             is not an integer",
        ),
        (
            r#"(path: "plant.weights.w_e.weight.gain", values: [true])"#,
            "holds a number (1000.0); true is not a number",
        ),
        (
            r#"(path: "plant.weights.w_e.weight.gain", valus: [1.0])"#,
            "sweep.ron:1:",
        ),
    ];
    for (parameters, expected) in cases {
        workspace(dir, parameters);
        let out = common::run(&["sweep", "sweep.ron", "--out", "out", "--quiet"], dir);
        assert_eq!(out.status.code(), Some(1), "{parameters}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.starts_with("error: reading the sweep sweep.ron: "),
            "{stderr}"
        );
        assert!(stderr.contains(expected), "{stderr}");
        assert!(!dir.join("out").exists());
        assert!(!dir.join("reports").exists());
    }
    workspace(dir, r#"(path: "plant.weights.w_e.weight.gain", values: [1.0])"#);
    std::fs::remove_file(dir.join("scenario.ron")).unwrap();
    let out = common::run(&["sweep", "sweep.ron", "--out", "out", "--quiet"], dir);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("scenario.ron"));
    assert!(!dir.join("out").exists());
}

#[test]
fn a_design_the_scenario_cannot_run_fails_every_variant_at_simulation() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    workspace(dir, r#"(path: "plant.a.0.1", values: [2.0, 3.0])"#);
    std::fs::write(dir.join("example.ron"), common::EXAMPLE).unwrap();
    let text = std::fs::read_to_string(dir.join("sweep.ron")).unwrap();
    std::fs::write(
        dir.join("sweep.ron"),
        common::replace_once(&text, "mbpd_hinf.ron", "example.ron"),
    )
    .unwrap();
    let v = json(&common::run(
        &["sweep", "sweep.ron", "--out", "out", "--json", "--quiet"],
        dir,
    ));
    assert_eq!(v["evaluated"], 0);
    assert_eq!(v["pareto"], serde_json::json!([]));
    for r in v["results"].as_array().unwrap() {
        assert_eq!(r["outcome"]["Failed"]["stage"], "Simulation", "{r}");
    }
    // Synthesised and certified all the same: the controllers are there.
    assert!(
        dir.join("out/controllers/example_sweep_1.controller.ron")
            .is_file()
    );
    let variant = std::fs::read_to_string(dir.join("out/designs/example_sweep_1.ron")).unwrap();
    assert!(variant.contains("a: [[-1.0, 3.0], [0.0, -3.0]]"), "{variant}");
}

#[test]
fn a_sweep_sharded_three_ways_merges_to_the_single_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    workspace(
        dir,
        r#"(path: "plant.weights.w_e.weight.gain", values: [300.0, 1000.0, 3000.0]), (path: "plant.weights.w_u.weight.pole", values: [20.0, 50.0])"#,
    );
    let single = json(&common::run(
        &["sweep", "sweep.ron", "--out", "single", "--json", "--quiet"],
        dir,
    ));
    for k in 0..3 {
        let shard = format!("{k}/3");
        let v = json(&common::run(
            &[
                "sweep",
                "sweep.ron",
                "--shard",
                &shard,
                "--out",
                "shards",
                "--json",
                "--quiet",
            ],
            dir,
        ));
        assert_eq!(v["shard"], shard);
    }
    assert!(
        dir.join("shards/controllers/mbpd_hinf_sweep_4.controller.ron")
            .exists()
    );
    let merged = json(&common::run(&["merge", "shards", "--json", "--quiet"], dir));
    for key in ["results", "pareto", "base", "base_position", "evaluated"] {
        assert_eq!(merged[key], single[key], "{key}");
    }
    assert!(dir.join("shards/report.md").exists() && dir.join("shards/pareto.svg").exists());
    let pareto = merged["pareto"].as_array().unwrap();
    for k in pareto {
        assert!(
            dir.join(format!("shards/pareto/mbpd_hinf_sweep_{k}.ron"))
                .exists()
        );
    }
    std::fs::remove_file(dir.join("shards/shard-1-of-3.json")).unwrap();
    let out = common::run(&["merge", "shards", "--quiet"], dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("missing shard-1-of-3.json"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("controllers/mbpd_hinf.controller.ron")).unwrap(),
        BASE_CONTROLLER
    );
}
