//! The sharded Monte Carlo through the binary: 4 shards merged give the statistics of one
//! run with the same seeds bit for bit, and a missing shard, a duplicated shard or a shard of
//! another configuration is refused with a clear error.

mod planar;

use std::path::Path;

use serde_json::Value;

const COMMON: [&str; 6] = [
    "--scenario",
    "scenario.ron",
    "--controllers",
    "controllers",
    "--reports",
    "reports",
];

fn evaluate(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["evaluate", "--quiet"];
    args.extend(COMMON);
    args.extend(extra);
    planar::xtask(dir, &args)
}

fn ok(out: &std::process::Output) -> &[u8] {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    &out.stdout
}

fn merge(dir: &Path, shards: &str) -> std::process::Output {
    planar::xtask(
        dir,
        &[
            "merge",
            shards,
            "--controllers",
            "controllers",
            "--json",
            "--quiet",
        ],
    )
}

/// The reproducible numbers of a study's JSON: per controller the nominal metrics without
/// step times and the Monte Carlo statistics, as bits.
fn reproducible(v: &Value) -> Vec<(String, Vec<u64>)> {
    v["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let mut bits: Vec<u64> = [
                "rms_error_rad",
                "max_error_rad",
                "rms_torque_nm",
                "peak_torque_nm",
                "roughness_nm",
            ]
            .iter()
            .map(|k| c[k].as_f64().unwrap().to_bits())
            .collect();
            let mc = &c["monte_carlo"];
            assert_eq!(mc["draws"], 6);
            for metric in [
                "rms_error_rad",
                "max_error_rad",
                "rms_torque_nm",
                "peak_torque_nm",
                "roughness_nm",
            ] {
                for stat in ["mean", "p5", "p95"] {
                    bits.push(mc[metric][stat].as_f64().unwrap().to_bits());
                }
            }
            (c["name"].as_str().unwrap().to_string(), bits)
        })
        .collect()
}

#[test]
fn four_merged_shards_equal_one_run_and_bad_sets_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    planar::planar_workspace(dir, 3.0);
    let single: Value =
        serde_json::from_slice(ok(&evaluate(dir, &["--json", "--monte-carlo", "6"]))).unwrap();

    for k in 0..4 {
        let shard = format!("{k}/4");
        ok(&evaluate(
            dir,
            &["--monte-carlo", "6", "--shard", &shard, "--out", "shards"],
        ));
    }
    let shards = dir.join("shards");
    for k in 0..4 {
        assert!(shards.join(format!("shard-{k}-of-4.json")).exists());
    }
    assert!(shards.join("mbpd_hinf.csv").exists() && shards.join("fig4_errors.svg").exists());
    let shard1: Value =
        serde_json::from_str(&std::fs::read_to_string(shards.join("shard-1-of-4.json")).unwrap()).unwrap();
    assert_eq!(shard1["indices"], serde_json::json!([1, 5]));
    assert!(
        shard1["context"]["nominal"].is_null(),
        "only shard 0 runs the nominal simulation"
    );
    assert!(
        !shard1.to_string().contains("step_time"),
        "no wall-clock figure in a draw shard"
    );

    let merged: Value = serde_json::from_slice(ok(&merge(dir, "shards"))).unwrap();
    assert_eq!(reproducible(&merged), reproducible(&single));
    assert_eq!(merged["monte_carlo"], 6);
    assert_eq!(merged["report_dir"], "shards");
    let report = std::fs::read_to_string(shards.join("report.md")).unwrap();
    assert!(
        report.contains("Monte Carlo"),
        "the merged report has the Monte Carlo section"
    );

    // Sharding by another count gives the same statistics: seeds follow the global draw index.
    for k in 0..3 {
        let shard = format!("{k}/3");
        ok(&evaluate(
            dir,
            &["--monte-carlo", "6", "--shard", &shard, "--out", "by3"],
        ));
    }
    let by3: Value = serde_json::from_slice(ok(&merge(dir, "by3"))).unwrap();
    assert_eq!(reproducible(&by3), reproducible(&single));

    // A missing shard.
    let missing = dir.join("missing");
    std::fs::create_dir(&missing).unwrap();
    for k in [0, 1, 3] {
        let name = format!("shard-{k}-of-4.json");
        std::fs::copy(shards.join(&name), missing.join(&name)).unwrap();
    }
    let out = merge(dir, "missing");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("missing shard-2-of-4.json"),
        "{err}"
    );
    assert!(
        !missing.join("report.md").exists(),
        "a failed merge writes no report"
    );

    // A duplicated shard.
    std::fs::copy(
        shards.join("shard-1-of-4.json"),
        shards.join("shard-1-of-4 (copy).json"),
    )
    .unwrap();
    let out = merge(dir, "shards");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("shard 1/4 is there twice"),
        "{err}"
    );
    std::fs::remove_file(shards.join("shard-1-of-4 (copy).json")).unwrap();

    // A shard of another configuration (another number of draws).
    ok(&evaluate(
        dir,
        &["--monte-carlo", "7", "--shard", "2/4", "--out", "other"],
    ));
    std::fs::copy(
        dir.join("other/shard-2-of-4.json"),
        shards.join("shard-2-of-4.json"),
    )
    .unwrap();
    let out = merge(dir, "shards");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("do not belong to one campaign"),
        "{err}"
    );
    assert!(err.contains("configuration"), "{err}");
}

#[test]
fn bad_shard_options_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    planar::planar_workspace(dir, 1.0);
    for (args, needle) in [
        (
            vec!["--monte-carlo", "4", "--shard", "4/4"],
            "not below the count 4",
        ),
        (vec!["--shard", "0/2"], "--monte-carlo N"),
        (
            vec!["--monte-carlo", "4", "--shard", "auto"],
            "neither SLURM_ARRAY_TASK_ID",
        ),
    ] {
        let out = evaluate(dir, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(needle), "{args:?}: {err}");
    }
    let out = planar::xtask(dir, &["merge", "nowhere", "--quiet"]);
    assert!(!out.status.success());
}
