//! Controller files of another format version: `inspect` and `simulate` refuse them with a
//! message that says to re-synthesise, and `evaluate` re-synthesises them by itself. The
//! version-1 file in `tests/data/` was written by the toolchain before the format bump, from
//! the repository's `designs/mbpd.ron`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("running xtask")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn version_1_file() -> PathBuf {
    repo().join("xtask/tests/data/mbpd.controller.v1.ron")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn a_version_1_file_is_refused_with_a_resynthesise_message() {
    let dir = tempfile::tempdir().unwrap();
    let file = version_1_file();
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(
        text.contains("\"ffsms-controller/1\""),
        "the fixture is a version-1 file"
    );
    let csv = dir.path().join("run.csv");
    for args in [
        vec!["inspect", file.to_str().unwrap()],
        vec!["simulate", file.to_str().unwrap(), "--csv", csv.to_str().unwrap()],
    ] {
        let out = run(&args, &repo());
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        for needle in [
            "ffsms-controller/1",
            formats::FORMAT,
            "re-synthesise",
            "mbpd.controller.v1.ron",
        ] {
            assert!(err.contains(needle), "{args:?}: {needle:?} missing from {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!csv.exists(), "no partial CSV");
}

#[test]
fn evaluate_resynthesises_a_version_1_file_and_then_reuses_it() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["mbpd.ron", "plant.ron"] {
        std::fs::copy(repo().join("designs").join(f), dir.path().join(f)).unwrap();
    }
    let scenario = std::fs::read_to_string(repo().join("designs/scenario.ron")).unwrap();
    let scenario = scenario
        .replace(
            r#"designs: ["mbpd.ron", "mbpd_hinf.ron", "lpv_hinf.ron"],"#,
            r#"designs: ["mbpd.ron"],"#,
        )
        .replace("duration_s: 60.0,", "duration_s: 2.0,");
    assert!(scenario.contains(r#"designs: ["mbpd.ron"],"#) && scenario.contains("duration_s: 2.0,"));
    std::fs::write(dir.path().join("scenario.ron"), scenario).unwrap();
    let controllers = dir.path().join("controllers");
    std::fs::create_dir(&controllers).unwrap();
    let controller = controllers.join("mbpd.controller.ron");
    std::fs::copy(version_1_file(), &controller).unwrap();

    let evaluate = || {
        let out = run(
            &[
                "evaluate",
                "--scenario",
                "scenario.ron",
                "--controllers",
                "controllers",
                "--reports",
                "reports",
                "--json",
                "--quiet",
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{}", stderr(&out));
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v["controllers"][0]["synthesised"].as_bool().unwrap()
    };
    assert!(evaluate(), "the version-1 file is re-synthesised");
    let text = std::fs::read_to_string(&controller).unwrap();
    assert!(text.contains(&format!("\"{}\"", formats::FORMAT)), "{text}");
    assert!(!evaluate(), "an up-to-date file is reused");
    let inspect = run(&["inspect", controller.to_str().unwrap(), "--json"], dir.path());
    assert!(inspect.status.success(), "{}", stderr(&inspect));
    let v: Value = serde_json::from_slice(&inspect.stdout).unwrap();
    assert_eq!(v["toolchain"]["version"], env!("CARGO_PKG_VERSION"));
}
