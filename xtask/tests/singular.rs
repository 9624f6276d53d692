//! Singular designs on the command line: the example with D12 = 0, with D21 = 0, and
//! with an unweighted undamped mode (A3 fails) is certified by the automatic choice, which
//! `synth` prints with its reason, ε and the controller's conditioning, and which the
//! controller file records; `method:` in the design overrides the choice, and a misspelt
//! method is an error that names it.

mod common;

use common::{EXAMPLE, replace_once, run};

/// Synthesises `text` into a fresh directory; returns stdout and the controller file.
fn synth(text: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("design.ron"), text).unwrap();
    let out = run(&["synth", "design.ron", "--out", "."], dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "synth failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = std::fs::read_to_string(dir.path().join("example.controller.ron")).unwrap();
    let inspected = run(&["inspect", "example.controller.ron"], dir.path());
    let shown = String::from_utf8_lossy(&inspected.stdout);
    assert!(inspected.status.success(), "inspect failed");
    assert!(shown.contains("method "), "inspect shows the method:\n{shown}");
    (stdout, file)
}

fn assert_has(text: &str, needles: &[&str], what: &str) {
    for n in needles {
        assert!(text.contains(n), "{what}: lacks {n:?}:\n{text}");
    }
}

#[test]
fn singular_examples_are_certified_by_the_regularisation() {
    // D12 = 0: the control is not penalised.
    let d12 = replace_once(
        EXAMPLE,
        "[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]",
        "[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
    );
    // D21 = 0: the measurement is noise-free.
    let d21 = replace_once(
        EXAMPLE,
        "[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]",
        "[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]",
    );
    for (text, matrix) in [(d12, "D12"), (d21, "D21")] {
        let (stdout, file) = synth(&text);
        assert_has(
            &stdout,
            &[
                "method       Regularized: a singular problem",
                matrix,
                "epsilon      ε_z",
                "the infimum approached",
                "delivered: the level certified",
                "conditioning controller poles",
            ],
            matrix,
        );
        assert_has(
            &file,
            &[
                "method: Regularized",
                "gamma_opt_kind: Infimum",
                "epsilon_z:",
                "swept_norm",
            ],
            matrix,
        );
    }
}

#[test]
fn an_assumption_the_riccati_method_needs_sends_auto_to_the_regularisation() {
    // A3: an undamped mode at ω = 2 that z = [0; u] does not weigh.
    let text = replace_once(
        EXAMPLE,
        "a: [[-1.0, 2.0], [0.0, -3.0]]",
        "a: [[0.0, 2.0], [-2.0, 0.0]]",
    );
    let text = replace_once(&text, "c: [[1.0, 0.0], [0.0, 0.0]", "c: [[0.0, 0.0], [0.0, 0.0]");
    let (stdout, file) = synth(&text);
    assert_has(
        &stdout,
        &["method       Regularized", "Riccati did not deliver", "A3"],
        "A3",
    );
    assert_has(&file, &["method: Regularized"], "A3");
}

#[test]
fn the_design_file_overrides_the_method() {
    let lmi = replace_once(EXAMPLE, "\n)\n", "\n    hinf: (method: Lmi),\n)\n");
    let (stdout, file) = synth(&lmi);
    assert_has(
        &stdout,
        &[
            "method       Lmi: method: Lmi in the design's hinf settings",
            "the infimum approached",
        ],
        "Lmi",
    );
    assert_has(&file, &["route: ChangeOfVariables", "riccati: None"], "Lmi");
    let (stdout, _) = synth(EXAMPLE);
    assert_has(
        &stdout,
        &["method       Riccati: D12 has full column rank"],
        "Auto",
    );

    let dir = tempfile::tempdir().unwrap();
    let bogus = replace_once(EXAMPLE, "\n)\n", "\n    hinf: (method: Newton),\n)\n");
    std::fs::write(dir.path().join("design.ron"), bogus).unwrap();
    let out = run(&["synth", "design.ron", "--out", "."], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_has(
        &stderr,
        &["design.ron", "Newton", "Regularized"],
        "misspelt method",
    );
}
