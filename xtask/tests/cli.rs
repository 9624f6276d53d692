//! The command line end to end: every error class of a design file gives a clear message on
//! stderr, a non-zero exit without a panic, and leaves no controller file (nor a temporary one)
//! in the output directory; the issue's example design goes through `synth` and `inspect`.

use std::path::Path;

use serde_json::Value;

mod common;

use common::{EXAMPLE, replace_once, run};

struct Failure {
    stderr: String,
}

/// Writes `text` to `dir/<file>`, runs `synth` into an existing empty `dir/out` and checks the
/// failure: non-zero exit (not a panic's 101), no panic text, a message on stderr, and
/// `dir/out` still empty.
fn synth_fails(text: &str, file: &str) -> Failure {
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join(file);
    std::fs::write(&design, text).unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let out = run(
        &[
            "synth",
            design.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let code = out.status.code();
    assert!(
        !out.status.success(),
        "{file}: synth succeeded:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_ne!(code, Some(101), "{file}: exit code 101 (a panic):\n{stderr}");
    assert!(code.is_some(), "{file}: killed by a signal:\n{stderr}");
    assert!(!stderr.contains("panicked"), "{file}: panic:\n{stderr}");
    assert!(
        stderr.trim_start().starts_with("error"),
        "{file}: stderr:\n{stderr}"
    );
    let left: Vec<_> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "{file}: files left in --out: {left:?}");
    assert!(
        !dir.path().join("controllers").exists(),
        "{file}: a default controllers/ was created"
    );
    // The message names the design file.
    assert!(
        stderr.contains(file),
        "{file}: message does not name the file:\n{stderr}"
    );
    // The chain of causes is not printed twice: the end of the message occurs once.
    let first_line = stderr.lines().next().unwrap_or("");
    let chars: Vec<char> = first_line.chars().collect();
    let tail: String = chars[chars.len().saturating_sub(50)..].iter().collect();
    assert_eq!(
        first_line.matches(tail.as_str()).count(),
        1,
        "{file}: message repeats itself:\n{stderr}"
    );
    Failure { stderr }
}

fn assert_contains(f: &Failure, needles: &[&str], what: &str) {
    for n in needles {
        assert!(f.stderr.contains(n), "{what}: stderr lacks {n:?}:\n{}", f.stderr);
    }
}

/// `line:col` (1-based) of the first occurrence of `needle` in `text`.
fn position_of(text: &str, needle: &str) -> (usize, usize) {
    for (i, line) in text.lines().enumerate() {
        if let Some(at) = line.find(needle) {
            return (i + 1, line[..at].chars().count() + 1);
        }
    }
    panic!("{needle:?} not in the text");
}

#[test]
fn malformed_ron_gives_file_line_column() {
    // A missing comma between two matrix entries: the parser stops at the second entry.
    let text = replace_once(EXAMPLE, "[[-1.0, 2.0]", "[[-1.0 2.0]");
    let (line, col) = position_of(&text, " 2.0]");
    let f = synth_fails(&text, "malformed.ron");
    assert_contains(
        &f,
        &[&format!("malformed.ron:{line}:{}", col + 1)],
        "malformed RON",
    );
    // An unclosed structure: at least file:line:col.
    let text = EXAMPLE.trim_end().trim_end_matches(')').to_string();
    let f = synth_fails(&text, "unclosed.ron");
    let re_ok = f.stderr.split("unclosed.ron:").nth(1).is_some_and(|rest| {
        let mut parts = rest.splitn(3, ':');
        parts.next().is_some_and(|l| l.parse::<usize>().is_ok())
            && parts.next().is_some_and(|c| c.parse::<usize>().is_ok())
    });
    assert!(re_ok, "no file:line:col in:\n{}", f.stderr);
}

#[test]
fn unknown_field_is_named() {
    let text = replace_once(EXAMPLE, "nmeas: 1,", "nmeas: 1,\n        nmaes: 2,");
    let (line, _) = position_of(&text, "nmaes");
    let f = synth_fails(&text, "unknown.ron");
    assert_contains(&f, &["nmaes", &format!("unknown.ron:{line}:")], "unknown field");
    // At the top level too.
    let text = replace_once(
        EXAMPLE,
        "    name: \"example\",",
        "    name: \"example\",\n    gama: 1.0,",
    );
    let f = synth_fails(&text, "unknown_top.ron");
    assert_contains(&f, &["gama"], "unknown top-level field");
    // And in the hinf settings.
    let text = replace_once(EXAMPLE, "\n)\n", "\n    hinf: (gamma_rel_tl: 1e-6),\n)\n");
    let f = synth_fails(&text, "unknown_hinf.ron");
    assert_contains(&f, &["gamma_rel_tl"], "unknown hinf field");
}

#[test]
fn missing_field_is_named() {
    let text = replace_once(EXAMPLE, "        ncon: 1,\n", "");
    let f = synth_fails(&text, "missing.ron");
    assert_contains(&f, &["ncon", "missing"], "missing field");
    let text = replace_once(EXAMPLE, "    name: \"example\",\n", "");
    let f = synth_fails(&text, "missing_name.ron");
    assert_contains(&f, &["name"], "missing name");
}

fn mentions_shape(text: &str, rows: usize, cols: usize) -> bool {
    [
        format!("{rows}×{cols}"),
        format!("{rows}x{cols}"),
        format!("({rows}, {cols})"),
    ]
    .iter()
    .any(|s| text.contains(s.as_str()))
}

#[test]
fn wrong_matrix_shape_names_matrix_and_shapes() {
    // B with a third row: found 3×3, expected 2×3 (two states).
    let text = replace_once(
        EXAMPLE,
        "b: [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]",
        "b: [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]]",
    );
    let f = synth_fails(&text, "shape_b.ron");
    assert!(
        f.stderr.contains("plant.b") || f.stderr.contains("matrix B"),
        "{}",
        f.stderr
    );
    assert!(
        mentions_shape(&f.stderr, 3, 3) && mentions_shape(&f.stderr, 2, 3),
        "{}",
        f.stderr
    );
    // D with a missing column: found 3×2, expected 3×3.
    let text = replace_once(
        EXAMPLE,
        "d: [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]",
        "d: [[0.0, 0.0], [0.0, 0.0], [0.0, 1.0]]",
    );
    let f = synth_fails(&text, "shape_d.ron");
    assert!(
        f.stderr.contains("plant.d") || f.stderr.contains("matrix D"),
        "{}",
        f.stderr
    );
    assert!(
        mentions_shape(&f.stderr, 3, 2) && mentions_shape(&f.stderr, 3, 3),
        "{}",
        f.stderr
    );
    // C with three columns: found 3×3, expected 3×2.
    let text = replace_once(
        EXAMPLE,
        "c: [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]]",
        "c: [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
    );
    let f = synth_fails(&text, "shape_c.ron");
    assert!(
        f.stderr.contains("plant.c") || f.stderr.contains("matrix C"),
        "{}",
        f.stderr
    );
    assert!(
        mentions_shape(&f.stderr, 3, 3) && mentions_shape(&f.stderr, 3, 2),
        "{}",
        f.stderr
    );
    // A not square.
    let text = replace_once(
        EXAMPLE,
        "a: [[-1.0, 2.0], [0.0, -3.0]]",
        "a: [[-1.0, 2.0, 0.0], [0.0, -3.0, 0.0]]",
    );
    let f = synth_fails(&text, "shape_a.ron");
    assert!(
        f.stderr.contains("plant.a") || f.stderr.contains("matrix A"),
        "{}",
        f.stderr
    );
    // nmeas too large for the outputs.
    let text = replace_once(EXAMPLE, "nmeas: 1,", "nmeas: 3,");
    let f = synth_fails(&text, "nmeas.ron");
    assert_contains(&f, &["nmeas"], "nmeas out of range");
}

#[test]
fn ragged_matrix_is_rejected_with_position() {
    let text = replace_once(EXAMPLE, "c: [[1.0, 0.0], [0.0, 0.0]", "c: [[1.0, 0.0], [0.0]");
    let (line, _) = position_of(&text, "c: [[1.0");
    let f = synth_fails(&text, "ragged.ron");
    assert_contains(&f, &[&format!("ragged.ron:{line}:")], "ragged matrix");
    assert!(
        f.stderr.contains("different lengths") || f.stderr.contains("ragged"),
        "{}",
        f.stderr
    );
}

#[test]
fn non_finite_numbers_are_rejected() {
    for (value, file) in [("inf", "inf.ron"), ("NaN", "nan.ron"), ("-inf", "neginf.ron")] {
        let text = replace_once(EXAMPLE, "[[-1.0, 2.0]", &format!("[[-1.0, {value}]"));
        let (line, _) = position_of(&text, "a: [[");
        let f = synth_fails(&text, file);
        assert_contains(&f, &[&format!("{file}:{line}:"), "finite"], file);
    }
    // A number too large for f64 parses as infinity: rejected the same way.
    let text = replace_once(EXAMPLE, "[[-1.0, 2.0]", "[[-1.0, 1e999]");
    let f = synth_fails(&text, "overflow.ron");
    assert_contains(&f, &["finite"], "1e999");
}

/// The example with `hinf: (method: Riccati)`: the Riccati method alone, which refuses what
/// its assumptions exclude (`Auto` solves those plants by another route, see `singular.rs`).
fn riccati_only(text: &str) -> String {
    replace_once(text, "\n)\n", "\n    hinf: (method: Riccati),\n)\n")
}

#[test]
fn failed_assumptions_are_named() {
    // A2: D12 = 0 (the control does not appear in z), with the way out named.
    let text = replace_once(
        EXAMPLE,
        "[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]",
        "[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
    );
    let f = synth_fails(&riccati_only(&text), "a2.ron");
    assert_contains(&f, &["A2", "D12", "method: Auto"], "A2 (D12 = 0)");
    // A2: D21 = 0 (no sensor noise).
    let text = replace_once(
        EXAMPLE,
        "[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]",
        "[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]",
    );
    let f = synth_fails(&riccati_only(&text), "a2_d21.ron");
    assert_contains(&f, &["A2", "D21"], "A2 (D21 = 0)");
    // A1: an unstable mode at λ = 1 that y = x2 + w2 does not see (A diagonal).
    let text = replace_once(
        EXAMPLE,
        "a: [[-1.0, 2.0], [0.0, -3.0]]",
        "a: [[1.0, 0.0], [0.0, -3.0]]",
    );
    let f = synth_fails(&text, "a1.ron");
    assert_contains(&f, &["A1"], "A1 under Auto");
    let f = synth_fails(&riccati_only(&text), "a1_riccati.ron");
    assert_contains(&f, &["A1"], "A1");
    assert!(
        f.stderr.contains("detectable") || f.stderr.contains("observ"),
        "{}",
        f.stderr
    );
    // A3: an undamped mode at ω = 2 that z = [0; u] does not weigh (C1 = 0).
    let text = replace_once(
        EXAMPLE,
        "a: [[-1.0, 2.0], [0.0, -3.0]]",
        "a: [[0.0, 2.0], [-2.0, 0.0]]",
    );
    let text = replace_once(&text, "c: [[1.0, 0.0], [0.0, 0.0]", "c: [[0.0, 0.0], [0.0, 0.0]");
    let f = synth_fails(&riccati_only(&text), "a3.ron");
    assert_contains(&f, &["A3"], "A3");
    assert!(
        f.stderr.contains("2.000e0") || f.stderr.contains("ω = 2"),
        "A3 frequency:\n{}",
        f.stderr
    );
    // A4: the same mode, not excited by w and y = x2 + w2 with B1 = 0.
    let text = replace_once(
        EXAMPLE,
        "a: [[-1.0, 2.0], [0.0, -3.0]]",
        "a: [[0.0, 2.0], [-2.0, 0.0]]",
    );
    let text = replace_once(
        &text,
        "b: [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]",
        "b: [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]",
    );
    let f = synth_fails(&riccati_only(&text), "a4.ron");
    assert_contains(&f, &["A4"], "A4");
    assert!(
        f.stderr.contains("2.000e0") || f.stderr.contains("ω = 2"),
        "A4 frequency:\n{}",
        f.stderr
    );
}

#[test]
fn infeasible_gamma_range_fails() {
    // γ_opt of the example is 1 (crates/synth/tests/hinf_analytic.rs, second route): a range
    // entirely below it is infeasible.
    let text = replace_once(EXAMPLE, "\n)\n", "\n    hinf: (gamma_range: (0.1, 0.5)),\n)\n");
    let f = synth_fails(&text, "infeasible.ron");
    assert!(
        f.stderr.contains("gamma_range")
            || f.stderr.contains("achievable")
            || f.stderr.contains("infeasible"),
        "{}",
        f.stderr
    );
    assert!(
        f.stderr.contains("5.000e-1") || f.stderr.contains("0.5"),
        "{}",
        f.stderr
    );
    // An invalid range is an error too.
    let text = replace_once(EXAMPLE, "\n)\n", "\n    hinf: (gamma_range: (2.0, 1.0)),\n)\n");
    let f = synth_fails(&text, "bad_range.ron");
    assert_contains(&f, &["gamma_range"], "reversed range");
}

#[test]
fn example_design_synthesises_and_inspects() {
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("example.ron");
    std::fs::write(&design, EXAMPLE).unwrap();
    let out_dir = dir.path().join("controllers_out");
    let out = run(
        &[
            "synth",
            design.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ],
        dir.path(),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "synth failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("gamma_opt") || stdout.contains("γ_opt"),
        "{stdout}"
    );
    let file = out_dir.join("example.controller.ron");
    assert!(file.is_file(), "no controller file");
    let entries: Vec<_> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(entries.len(), 1, "extra files in --out: {entries:?}");
    let file_s = file.to_str().unwrap();

    // inspect --json.
    let out = run(&["inspect", file_s, "--json"], dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("inspect --json prints JSON");
    for key in [
        "name",
        "kind",
        "gamma",
        "gamma_opt",
        "controller",
        "plant",
        "certificate",
    ] {
        assert!(v.get(key).is_some(), "inspect --json lacks {key}: {v}");
    }
    assert_eq!(v["name"], "example");
    for key in ["a", "b", "c", "d"] {
        assert!(v["controller"][key].is_array(), "controller.{key}");
        assert!(v["plant"][key].is_array(), "plant.{key}");
    }
    assert_eq!(v["plant"]["nmeas"], 1);
    assert_eq!(v["plant"]["ncon"], 1);
    // The plant is the design's, row-major.
    let rows = |x: &Value| -> Vec<Vec<f64>> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|e| e.as_f64().unwrap())
                    .collect()
            })
            .collect()
    };
    assert_eq!(rows(&v["plant"]["a"]), vec![vec![-1.0, 2.0], vec![0.0, -3.0]]);
    assert_eq!(
        rows(&v["plant"]["b"]),
        vec![vec![1.0, 0.0, 1.0], vec![0.0, 1.0, 1.0]]
    );
    assert_eq!(
        rows(&v["plant"]["c"]),
        vec![vec![1.0, 0.0], vec![0.0, 0.0], vec![0.0, 1.0]]
    );
    assert_eq!(
        rows(&v["plant"]["d"]),
        vec![vec![0.0, 0.0, 0.0], vec![0.0, 0.0, 1.0], vec![0.0, 1.0, 0.0]]
    );
    // Controller shapes: order n_K, one measurement, one control.
    let (ka, kb, kc, kd) = (
        rows(&v["controller"]["a"]),
        rows(&v["controller"]["b"]),
        rows(&v["controller"]["c"]),
        rows(&v["controller"]["d"]),
    );
    let nk = ka.len();
    assert!(ka.iter().all(|r| r.len() == nk));
    assert!(kb.len() == nk && kb.iter().all(|r| r.len() == 1));
    assert!(kc.len() == 1 && kc[0].len() == nk);
    assert!(kd.len() == 1 && kd[0].len() == 1);
    // γ_opt = 1 (second route in crates/synth/tests/hinf_analytic.rs); γ above it; certificate.
    let gamma = v["gamma"].as_f64().unwrap();
    let gamma_opt = v["gamma_opt"].as_f64().unwrap();
    assert!((gamma_opt - 1.0).abs() <= 1e-6, "γ_opt {gamma_opt}");
    assert!(gamma > gamma_opt && gamma < 1.2, "γ {gamma}");
    let cert = &v["certificate"];
    assert!(cert["closed_loop_abscissa"].as_f64().unwrap() < 0.0, "{cert}");
    let norm = cert["closed_loop_hinf_norm"].as_f64().unwrap();
    assert!(
        norm <= gamma * (1.0 + 1e-6) && norm >= gamma_opt * (1.0 - 1e-6),
        "{cert}"
    );

    // Human-readable inspect works too.
    let out = run(&["inspect", file_s], dir.path());
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("example"));

    // --export m with an explicit output path, and with the default one.
    let m_path = dir.path().join("K.m");
    let out = run(
        &[
            "inspect",
            file_s,
            "--export",
            "m",
            "--output",
            m_path.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let script = std::fs::read_to_string(&m_path).unwrap();
    assert!(script.contains("K = ss(A, B, C, D)"), "{script}");
    for name in ["A = ", "B = ", "C = ", "D = "] {
        assert!(script.contains(name), "{name} missing from the script:\n{script}");
    }
    let out = run(&["inspect", file_s, "--export", "m"], dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let default_m = out_dir.join("example.controller.m");
    assert!(
        default_m.is_file(),
        "default export path: {}",
        String::from_utf8_lossy(&out.stdout)
    );

    // --export json: plain {a, b, c, d}, equal to the controller in --json.
    let j_path = dir.path().join("K.json");
    let out = run(
        &[
            "inspect",
            file_s,
            "--export",
            "json",
            "--output",
            j_path.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let k: Value = serde_json::from_str(&std::fs::read_to_string(&j_path).unwrap()).expect("valid JSON");
    for key in ["a", "b", "c", "d"] {
        assert_eq!(rows(&k[key]), rows(&v["controller"][key]), "export json {key}");
    }
}

#[test]
fn inspect_errors_are_clean() {
    let dir = tempfile::tempdir().unwrap();
    let check = |args: &[&str], what: &str| {
        let out = run(args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{what}: succeeded");
        assert_ne!(out.status.code(), Some(101), "{what}: panic");
        assert!(!stderr.contains("panicked"), "{what}: {stderr}");
        assert!(!stderr.trim().is_empty(), "{what}: no message");
        stderr.into_owned()
    };
    let missing = dir.path().join("nope.controller.ron");
    let s = check(&["inspect", missing.to_str().unwrap()], "missing file");
    assert!(s.contains("nope.controller.ron"), "{s}");
    let bad = dir.path().join("bad.controller.ron");
    std::fs::write(&bad, "(format: \"ffsms-controller/1\", name: )").unwrap();
    let s = check(
        &["inspect", bad.to_str().unwrap(), "--json"],
        "malformed controller file",
    );
    assert!(s.contains("bad.controller.ron:1:"), "{s}");
    // RON that is neither a controller file nor a design file (inspect reads both).
    let other = dir.path().join("other.ron");
    std::fs::write(&other, "(colour: \"blue\")").unwrap();
    let s = check(
        &["inspect", other.to_str().unwrap()],
        "unrelated RON given to inspect",
    );
    assert!(s.contains("other.ron"), "{s}");
}

/// The issue's polytopic example, verbatim.
const POLYTOPE: &str = r#"(
    name: "poly_example",
    plant: Polytope(
        vertices: [
            (a: [[-1.0]], b: [[1.0, 1.0]], c: [[1.0], [0.0], [1.0]],
             d: [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]),
            (a: [[-2.0]], b: [[1.0, 1.0]], c: [[1.0], [0.0], [1.0]],
             d: [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]),
        ],
        nmeas: 1,
        ncon: 1,
    ),
)
"#;

#[test]
fn polytope_errors_name_the_vertex_and_matrix() {
    // B2 differs at vertex 1.
    let text = POLYTOPE
        .replacen("b: [[1.0, 1.0]], c", "b: [[1.0, 2.0]], c", 2)
        .replacen("b: [[1.0, 2.0]], c", "b: [[1.0, 1.0]], c", 1);
    let f = synth_fails(&text, "poly.ron");
    assert_contains(&f, &["B2", "vertex 1", "hinfgs"], "vertex-dependent B2");
    // D22 ≠ 0 at vertex 0.
    let text = POLYTOPE.replacen("[1.0, 0.0]]),", "[1.0, 0.5]]),", 1);
    let f = synth_fails(&text, "poly.ron");
    assert_contains(&f, &["D22", "vertex 0"], "non-zero D22");
    // A shape error in vertex 1 points at vertex 1's field.
    let text = POLYTOPE.replacen(
        "(a: [[-2.0]], b: [[1.0, 1.0]]",
        "(a: [[-2.0]], b: [[1.0, 1.0, 3.0]]",
        1,
    );
    let f = synth_fails(&text, "poly.ron");
    assert_contains(&f, &["plant.vertices[1].d", "3×2"], "shape");
    let line = 1 + text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("d: [[0.0, 0.0]"))
        .nth(1)
        .unwrap()
        .0;
    assert!(
        f.stderr.contains(&format!(":{line}:")),
        "{} should point at line {line}",
        f.stderr
    );
}

/// The issue's polytope synthesised in `dir` as `poly_example.controller.ron` (from
/// `poly.ron`), and its `inspect --json`.
fn synthesised_polytope(dir: &Path) -> Value {
    std::fs::write(dir.join("poly.ron"), POLYTOPE).unwrap();
    let out = run(&["synth", "poly.ron", "--out", "."], dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = run(&["inspect", "poly_example.controller.ron", "--json"], dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn polytope_example_synthesises_and_inspects_with_vertices() {
    let dir = tempfile::tempdir().unwrap();
    let v = synthesised_polytope(dir.path());
    assert_eq!(v["kind"], "polytopic_hinf");
    let vertices = v["vertices"].as_array().unwrap();
    assert_eq!(vertices.len(), 2);
    for vertex in vertices {
        for key in ["a", "b", "c", "d"] {
            assert!(vertex["controller"][key].is_array(), "controller.{key}");
            assert!(vertex["plant"][key].is_array(), "plant.{key}");
        }
        assert_eq!(vertex["plant"]["nmeas"], 1);
        assert_eq!(vertex["plant"]["ncon"], 1);
    }
    let gamma = v["gamma"].as_f64().unwrap();
    // γ is at least the harder vertex's own optimum 1/√2 and close to it.
    assert!(
        (std::f64::consts::FRAC_1_SQRT_2..0.75).contains(&gamma),
        "γ = {gamma}"
    );
    assert_eq!(v["lmi_count"], 5);
}

#[test]
fn polytopic_export_writes_every_vertex_or_the_one_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let v = synthesised_polytope(dir.path());
    let file = "poly_example.controller.ron";

    // All vertices, as JSON and as an Octave script with K{1}, K{2}.
    let out = run(&["inspect", file, "--export", "json"], dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let all: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("poly_example.controller.json")).unwrap(),
    )
    .unwrap();
    let exported = all["vertices"].as_array().unwrap();
    assert_eq!(exported.len(), 2);
    for (k, e) in exported.iter().enumerate() {
        for key in ["a", "b", "c", "d"] {
            assert_eq!(e[key], v["vertices"][k]["controller"][key], "vertex {k} {key}");
        }
    }
    let out = run(&["inspect", file, "--export", "m"], dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let script = std::fs::read_to_string(dir.path().join("poly_example.controller.m")).unwrap();
    assert!(script.contains("K{1} = ss(A, B, C, D)") && script.contains("K{2} = ss(A, B, C, D)"));

    // One vertex.
    let out = run(
        &["inspect", file, "--export", "json", "--vertex", "1"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let one: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("poly_example.controller.vertex1.json")).unwrap(),
    )
    .unwrap();
    for key in ["a", "b", "c", "d"] {
        assert_eq!(one[key], v["vertices"][1]["controller"][key], "{key}");
    }

    // Out of range: a clean error that gives the range.
    let out = run(&["inspect", file, "--export", "m", "--vertex", "2"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && out.status.code() != Some(101),
        "{stderr}"
    );
    assert!(
        stderr.contains("--vertex 2") && stderr.contains("0 to 1"),
        "{stderr}"
    );

    // A design file has nothing to export.
    let out = run(&["inspect", "poly.ron", "--export", "m"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && out.status.code() != Some(101),
        "{stderr}"
    );
    assert!(stderr.contains("is a design file"), "{stderr}");
}

/// `bench-hinf` runs from the workspace root, where its default data path points.
fn workspace_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
}

#[test]
fn bench_hinf_json_has_rows_and_summary() {
    let out = run(&["bench-hinf", "--only", "REA4,AC4", "--json"], workspace_root());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_ne!(out.status.code(), Some(101), "panic:\n{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}):\n{}\n{stderr}",
            String::from_utf8_lossy(&out.stdout)
        )
    });
    let rows = v["rows"].as_array().expect("rows array");
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["AC4", "REA4"], "in the data's order");
    for row in rows {
        for key in [
            "name",
            "nx",
            "nmeas",
            "ncon",
            "class",
            "gamma_opt",
            "gamma",
            "norm_over_gamma",
            "refused",
            "error",
            "time_ms",
            "gamma_ref",
            "gamma_sb10ad",
            "sb10ad_notes",
            "verdict",
            "reason",
        ] {
            assert!(row.get(key).is_some(), "row {} lacks {key}", row["name"]);
        }
    }
    let (ac4, rea4) = (&rows[0], &rows[1]);
    assert_eq!(rea4["class"], "uncontrollable");
    assert_eq!(rea4["verdict"], "pass", "{rea4}");
    assert_eq!(rea4["refused"], "A1");
    assert!(
        rea4["error"].as_str().unwrap().contains("not stabilisable"),
        "{rea4}"
    );
    assert_eq!(ac4["class"], "regular");
    assert!(ac4["gamma_ref"].as_f64().unwrap() > 0.0);
    let summary = &v["summary"];
    assert_eq!(summary["uncontrollable"]["passed"], 1);
    assert_eq!(summary["regular"]["total"], 1);
    assert_eq!(summary["singular"]["total"], 0);
    assert!(
        summary["line"].as_str().unwrap().contains("REA4 refused (A1)"),
        "{summary}"
    );
    // The exit status follows the verdicts.
    assert_eq!(out.status.success(), ac4["verdict"] == "pass", "{stderr}");
}

#[test]
fn bench_hinf_rejects_malformed_data_and_unknown_names() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("bad.json");
    // B2 of a one-state plant given as 1×2 for one control.
    std::fs::write(
        &data,
        r#"{"BAD1": {
            "plant": {"A": [[-1.0]], "B1": [[1.0]], "B2": [[1.0, 2.0]], "C1": [[1.0]],
                      "C2": [[1.0]], "D11": [[0.0]], "D12": [[1.0]], "D21": [[1.0]], "D22": [[0.0]]},
            "nx": 1, "nmeas": 1, "ncon": 1, "regular": true,
            "flags": {"d12_full_col_rank": true, "d21_full_row_rank": true, "stabilizable": true,
                      "detectable": true, "a3_imag_axis_ok": true, "a3_min_rel_sv": 1.0,
                      "a4_imag_axis_ok": true, "a4_min_rel_sv": 1.0, "d11_zero": true,
                      "a_stable": true},
            "gamma_ref": 1.0, "ref_basis": null, "gamma_sb10ad": null,
            "sb10ad_controller_norm": null, "gamma_lmi": null, "lmi_status": null,
            "gamma_regularized": null, "gamma_singular_est": null}}"#,
    )
    .unwrap();
    let check = |args: &[&str], what: &str| {
        let out = run(args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(!out.status.success(), "{what}: succeeded");
        assert_ne!(out.status.code(), Some(101), "{what}: panic:\n{stderr}");
        assert!(!stderr.contains("panicked"), "{what}: {stderr}");
        assert!(stderr.trim_start().starts_with("error"), "{what}: {stderr}");
        assert!(out.stdout.is_empty(), "{what}: printed a result");
        stderr
    };
    let s = check(&["bench-hinf", "--data", data.to_str().unwrap()], "bad shape");
    for needle in ["bad.json", "plant BAD1", "matrix B2", "1×2", "expected 1×1"] {
        assert!(s.contains(needle), "bad shape: stderr lacks {needle:?}:\n{s}");
    }
    let s = check(
        &["bench-hinf", "--data", data.to_str().unwrap(), "--only", "BAD1"],
        "bad shape with --only",
    );
    assert!(s.contains("matrix B2"), "{s}");
    let s = check(
        &["bench-hinf", "--only", "NOPE"],
        "missing default data outside the workspace root",
    );
    assert!(s.contains("compleib.json"), "{s}");
    let s = check(
        &[
            "bench-hinf",
            "--data",
            workspace_root()
                .join("crates/synth/data/compleib/compleib.json")
                .to_str()
                .unwrap(),
            "--only",
            "AC4,NOPE",
        ],
        "unknown plant",
    );
    assert!(s.contains("NOPE") && s.contains("AC4"), "{s}");
}

/// A directory with the repository's scenario, plant and MB-PD design, and the MB-PD
/// controller synthesised into `controllers/`.
fn mbpd_workspace() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let designs = workspace_root().join("designs");
    for f in ["scenario.ron", "plant.ron", "mbpd.ron"] {
        std::fs::copy(designs.join(f), dir.path().join(f)).unwrap();
    }
    let out = run(&["synth", "mbpd.ron", "--out", "controllers"], dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    dir
}

/// Runs `simulate` on the MB-PD controller with `extra` options and checks the failure: a
/// non-zero exit without a panic or an abort, an error message containing every one of
/// `needles`, and no CSV nor temporary file left behind.
fn simulate_fails(dir: &Path, extra: &[&str], needles: &[&str]) {
    let mut args = vec![
        "simulate",
        "controllers/mbpd.controller.ron",
        "--scenario",
        "scenario.ron",
        "--csv",
        "out.csv",
    ];
    args.extend_from_slice(extra);
    let before: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    let out = run(&args, dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let code = out.status.code();
    assert!(!out.status.success(), "{extra:?}: simulate succeeded");
    assert!(
        code.is_some(),
        "{extra:?}: killed by a signal (an abort?):\n{stderr}"
    );
    assert_ne!(code, Some(101), "{extra:?}: a panic:\n{stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("memory allocation"),
        "{stderr}"
    );
    assert!(
        stderr.trim_start().starts_with("error"),
        "{extra:?}: stderr:\n{stderr}"
    );
    for n in needles {
        assert!(stderr.contains(n), "{extra:?}: stderr lacks {n:?}:\n{stderr}");
    }
    let after: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(before, after, "{extra:?}: files left behind");
    assert!(!dir.join("out.csv").exists());
}

#[test]
fn simulate_rejects_runs_too_long_to_record() {
    let dir = mbpd_workspace();
    let limit = "limit of 10000000";
    simulate_fails(
        dir.path(),
        &["--duration", "1e9"],
        &["1000000000 s", "control samples", limit, "shorten the duration"],
    );
    simulate_fails(
        dir.path(),
        &["--control-rate", "1e12"],
        &[
            "1000000000000 Hz",
            "control samples",
            limit,
            "lower the control rate",
        ],
    );
}

#[test]
fn simulate_rejects_non_positive_and_nan_durations_and_rates() {
    let dir = mbpd_workspace();
    for value in ["-1", "0", "NaN", "inf"] {
        simulate_fails(
            dir.path(),
            &["--duration", value],
            &["command line", "--duration", "must be positive and finite"],
        );
        simulate_fails(
            dir.path(),
            &["--control-rate", value],
            &["command line", "--control-rate", "must be positive and finite"],
        );
    }
    // A rate so low that the run is shorter than one control period.
    simulate_fails(
        dir.path(),
        &["--control-rate", "0.001"],
        &["duration × control rate", "at least one control period"],
    );
    // A seed is a non-negative integer.
    let out = run(
        &[
            "simulate",
            "controllers/mbpd.controller.ron",
            "--csv",
            "out.csv",
            "--seed",
            "-1",
        ],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!dir.path().join("out.csv").exists());
}

#[test]
fn simulate_rejects_runs_too_long_to_integrate() {
    let dir = mbpd_workspace();
    // 1e5 control samples of 1000 integration steps each (integrator.max_step_s = 1e-3).
    simulate_fails(
        dir.path(),
        &["--duration", "100001", "--control-rate", "1"],
        &["integration steps", "limit of 100000000", "shorten the duration"],
    );
}

#[test]
fn evaluate_rejects_too_many_monte_carlo_draws() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        &["evaluate", "--monte-carlo", "100000000000", "--quiet"],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--monte-carlo 100000000000") && stderr.contains("limit of 10000 draws"),
        "{stderr}"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
}
