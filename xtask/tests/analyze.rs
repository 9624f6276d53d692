//! `cargo xtask analyze` and mixed-sensitivity designs on the command line: the README's
//! example end to end (synth, inspect, analyze with its figures and JSON), the errors of a file
//! without an H∞ part and of bad options (no file written), and the errors a mixed-sensitivity
//! design gets for a weight of the wrong size, an integrator in a weight and an integrator of G
//! under `method: Riccati`.

mod common;

use std::path::Path;

use common::{EXAMPLE, replace_once, run};

const MIXSYN: &str = include_str!("../../designs/mixsyn_example.ron");

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Writes `text` as `design.ron` in `dir` and synthesises it there.
fn synth(dir: &Path, text: &str) -> std::process::Output {
    std::fs::write(dir.join("design.ron"), text).unwrap();
    run(&["synth", "design.ron", "--out", "."], dir)
}

fn files_in(dir: &Path) -> Vec<String> {
    match std::fs::read_dir(dir) {
        Ok(entries) => entries
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect(),
        Err(_) => Vec::new(),
    }
}

#[test]
fn the_mixed_sensitivity_example_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let out = synth(dir.path(), MIXSYN);
    assert!(out.status.success(), "synth failed: {}", stderr(&out));
    assert!(stdout(&out).contains("mixed_sensitivity"), "{}", stdout(&out));
    let file = "mixsyn_example.controller.ron";
    let shown = run(&["inspect", file], dir.path());
    assert!(shown.status.success());
    for needle in ["G            1×1, 3 states", "W_S", "W_U", "W_T          none"] {
        assert!(
            stdout(&shown).contains(needle),
            "inspect lacks {needle:?}:\n{}",
            stdout(&shown)
        );
    }
    let analysed = run(&["analyze", file, "--out", "figures", "--json"], dir.path());
    assert!(analysed.status.success(), "analyze failed: {}", stderr(&analysed));
    let json: serde_json::Value =
        serde_json::from_str(&stdout(&analysed)).expect("analyze --json prints JSON");
    let gamma = json["gamma"].as_f64().unwrap();
    assert!((gamma / 1.3659252693690367 - 1.0).abs() < 0.02, "γ {gamma}");
    for name in ["S", "KS"] {
        let over = json["functions"][name]["weighted_peak_over_gamma"]
            .as_f64()
            .unwrap();
        assert!(over <= 1.0 + 1e-6 && over > 0.5, "{name}: {over}");
    }
    assert!(
        json["functions"]["T"]["weighted_peak_over_gamma"].is_null(),
        "no W_T"
    );
    let margins = &json["margins"][0]["loop_at_a_time"][0];
    let alpha = margins["disk"]["alpha"].as_f64().unwrap();
    assert!(alpha > 0.5 && alpha < 2.0, "disk margin α {alpha}");
    assert!(margins["classical"]["phase_margin"]["degrees"].as_f64().unwrap() > 30.0);
    let mut figures = files_in(&dir.path().join("figures"));
    figures.sort();
    assert_eq!(
        figures,
        [
            "mixsyn_example_sigma.svg",
            "mixsyn_example_specification.svg",
            "mixsyn_example_weights.svg"
        ]
    );
    let svg = std::fs::read_to_string(dir.path().join("figures/mixsyn_example_specification.svg")).unwrap();
    for label in [
        "σ̄(S)",
        "σ̄(KS)",
        "σ̄(T)",
        "γ/|W_S|",
        "γ/|W_U|",
        "ω (rad/s)",
        "magnitude (dB)",
    ] {
        assert!(svg.contains(label), "the specification plot lacks {label:?}");
    }
}

#[test]
fn a_file_without_an_hinf_part_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for f in ["mbpd.ron", "plant.ron"] {
        std::fs::copy(root.join("designs").join(f), dir.path().join(f)).unwrap();
    }
    let out = run(&["synth", "mbpd.ron", "--out", "."], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let analysed = run(
        &["analyze", "mbpd.controller.ron", "--out", "figures"],
        dir.path(),
    );
    assert_eq!(analysed.status.code(), Some(1));
    let message = stderr(&analysed);
    for needle in ["no H∞ part", "cargo xtask inspect", "cargo xtask evaluate"] {
        assert!(message.contains(needle), "the error lacks {needle:?}: {message}");
    }
    assert!(
        files_in(&dir.path().join("figures")).is_empty(),
        "a refused analysis writes nothing"
    );
}

#[test]
fn bad_options_are_refused_with_their_name() {
    let dir = tempfile::tempdir().unwrap();
    assert!(synth(dir.path(), EXAMPLE).status.success());
    for (range, needle) in [
        ("10,1", "0 < LO < HI"),
        ("0,1", "0 < LO < HI"),
        ("1", "LO,HI"),
        ("a,2", "not a number"),
        ("1,inf", "finite"),
        ("1e-300,1e300", "decades"),
    ] {
        let out = run(
            &[
                "analyze",
                "example.controller.ron",
                "--out",
                "figures",
                "--frequency-range",
                range,
            ],
            dir.path(),
        );
        assert_eq!(out.status.code(), Some(2), "{range}");
        assert!(stderr(&out).contains(needle), "{range}: {}", stderr(&out));
        assert!(stderr(&out).contains("--frequency-range"), "{}", stderr(&out));
    }
    let out = run(
        &[
            "analyze",
            "example.controller.ron",
            "--out",
            "figures",
            "--vertex",
            "3",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("--vertex applies to polytopic"),
        "{}",
        stderr(&out)
    );
    assert!(files_in(&dir.path().join("figures")).is_empty());
    // A generalized plant is analysed with its loop broken at u, sign convention stated.
    let out = run(
        &["analyze", "example.controller.ron", "--out", "figures"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("u = K y (positive feedback"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn mixed_sensitivity_design_errors_name_the_field_and_the_way_out() {
    let dir = tempfile::tempdir().unwrap();
    let wrong_size = replace_once(MIXSYN, "ws: Repeat(size: 1,", "ws: Repeat(size: 2,");
    let out = synth(dir.path(), &wrong_size);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("field `plant.ws`: W_S has 2 diagonal entries")
            && stderr(&out).contains("must be 1×1 for a 1×1 G"),
        "{}",
        stderr(&out)
    );
    let only_wu = replace_once(
        MIXSYN,
        "ws: Repeat(size: 1, weight: Rational(gain: 1.0, num: [0.6666666666666666, 10.0], den: [1.0, 0.001])),",
        "",
    );
    let out = synth(dir.path(), &only_wu);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("only W_U is given"), "{}", stderr(&out));
    let integrator_in_ws = replace_once(MIXSYN, "den: [1.0, 0.001]", "den: [1.0, 0.0]");
    let out = synth(dir.path(), &integrator_in_ws);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("move it to −ε"), "{}", stderr(&out));
    // An integrator of G: the Riccati route fails A4 and says what to do; Auto regularises.
    let integrator_in_g = replace_once(
        MIXSYN,
        "g: Transfer([[Rational(gain: 200.0, num: [1.0], den: [0.025, 1.0025, 10.1, 1.0])]])",
        "g: Transfer([[Rational(gain: 1.0, num: [1.0], den: [1.0, 1.0, 0.0])]])",
    );
    let riccati = replace_once(
        &integrator_in_g,
        "hinf: (gamma_rel_tol: 1e-8)",
        "hinf: (method: Riccati)",
    );
    let out = synth(dir.path(), &riccati);
    assert_eq!(out.status.code(), Some(1));
    for needle in [
        "G has poles on the imaginary axis",
        "move each to −ε",
        "assumption A4 fails",
    ] {
        assert!(
            stderr(&out).contains(needle),
            "lacks {needle:?}: {}",
            stderr(&out)
        );
    }
    assert!(!dir.path().join("mixsyn_example.controller.ron").exists());
    let out = synth(dir.path(), &integrator_in_g);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("G has poles on the imaginary axis"),
        "{}",
        stdout(&out)
    );
    // A state-space G with an unstable mode the control cannot reach: A1, named, no file.
    std::fs::remove_file(dir.path().join("mixsyn_example.controller.ron")).unwrap();
    let hidden = replace_once(
        MIXSYN,
        "g: Transfer([[Rational(gain: 200.0, num: [1.0], den: [0.025, 1.0025, 10.1, 1.0])]])",
        "g: StateSpace(a: [[-1.0, 0.0], [0.0, 1.0]], b: [[1.0], [0.0]], c: [[1.0, 1.0]], d: [[0.0]])",
    );
    let out = synth(dir.path(), &hidden);
    assert_eq!(out.status.code(), Some(1));
    for needle in ["field `plant.g`", "λ = 1.000000e0", "assumption A1 fails"] {
        assert!(
            stderr(&out).contains(needle),
            "lacks {needle:?}: {}",
            stderr(&out)
        );
    }
    assert!(!dir.path().join("mixsyn_example.controller.ron").exists());
}
