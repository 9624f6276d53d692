//! Mixed-sensitivity designs: γ_opt of the plant `lti::mixsyn::augmented_plant` writes
//! directly equals γ_opt of the same generalized plant assembled from `lti` interconnections
//! (series, append, static gains), SISO and MIMO, with and without W_T, stable and unstable G;
//! and a design file gives the γ_opt of the plant it describes, whether G is written as a
//! transfer matrix or as a state-space system.
//!
//! Reference value: python-control 0.10 `mixsyn(G, w1, w2)` (SLICOT SB10AD) on Skogestad and
//! Postlethwaite's Example 2.11 gives γ = 1.3659252693690367 (its controller attains
//! 1.365925309808617), measured once on 2026-12-19.

use formats::{Design, HinfOptions};
use lti::interconnect::{append, series};
use lti::mixsyn::{MixedWeights, augmented_plant};
use lti::{Matrix, Partitioned, Rational, StateSpace};

fn tf(gain: f64, num: &[f64], den: &[f64]) -> StateSpace {
    Rational::new(gain, num.to_vec(), den.to_vec())
        .and_then(|r| r.to_state_space())
        .expect("test transfer function")
}

fn gain(m: Matrix) -> StateSpace {
    StateSpace::gain(m)
}

fn identity(n: usize) -> Matrix {
    Matrix::identity(n, n)
}

/// A square diagonal system from scalar entries.
fn diagonal(entries: &[StateSpace]) -> StateSpace {
    entries
        .iter()
        .skip(1)
        .fold(entries[0].clone(), |acc, e| append(&acc, e).expect("append"))
}

/// A transfer matrix realised entry by entry through a fan-out and a sum.
fn transfer_matrix(rows: &[Vec<StateSpace>]) -> StateSpace {
    let (ny, nu) = (rows.len(), rows[0].len());
    let all: Vec<StateSpace> = rows.iter().flatten().cloned().collect();
    let fan_out = Matrix::from_fn(ny * nu, nu, |k, j| f64::from(u8::from(k % nu == j)));
    let sum = Matrix::from_fn(ny, ny * nu, |i, k| f64::from(u8::from(k / nu == i)));
    series(
        &series(&gain(fan_out), &diagonal(&all)).expect("fan out"),
        &gain(sum),
    )
    .expect("sum")
}

/// The generalized plant by interconnection: `[r; u] → [r; y; u] → [e; u; y; e] → [W_S e; W_U u;
/// W_T y; e]`, with the rows of absent weights left out.
fn by_hand(
    g: &StateSpace,
    ws: Option<&StateSpace>,
    wu: Option<&StateSpace>,
    wt: Option<&StateSpace>,
) -> Partitioned {
    let (ny, nu) = (g.noutputs(), g.ninputs());
    let copy_u = gain(Matrix::from_fn(2 * nu, nu, |i, j| {
        f64::from(u8::from(i % nu == j))
    }));
    let y_and_u = series(&copy_u, &append(g, &gain(identity(nu))).expect("append")).expect("series");
    let signals = append(&gain(identity(ny)), &y_and_u).expect("append"); // [r; y; u]
    // Rows of the selection: e = r − y, u, y, e again (the measurement).
    let e_row = |i: usize| {
        let mut row = vec![0.0; 2 * ny + nu];
        row[i] = 1.0;
        row[ny + i] = -1.0;
        row
    };
    let pick = |offset: usize| {
        move |i: usize| {
            let mut row = vec![0.0; 2 * ny + nu];
            row[offset + i] = 1.0;
            row
        }
    };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut weights: Vec<StateSpace> = Vec::new();
    if let Some(w) = ws {
        rows.extend((0..ny).map(e_row));
        weights.push(w.clone());
    }
    if let Some(w) = wu {
        rows.extend((0..nu).map(pick(2 * ny)));
        weights.push(w.clone());
    }
    if let Some(w) = wt {
        rows.extend((0..ny).map(pick(ny)));
        weights.push(w.clone());
    }
    rows.extend((0..ny).map(e_row));
    weights.push(gain(identity(ny)));
    let select = gain(Matrix::from_fn(rows.len(), 2 * ny + nu, |i, j| rows[i][j]));
    let routed = series(&signals, &select).expect("select");
    let p = series(&routed, &diagonal(&weights)).expect("weights");
    Partitioned::new(p, ny, nu).expect("partition")
}

fn gamma_opt(p: &Partitioned) -> f64 {
    let options = HinfOptions {
        gamma_rel_tol: 1e-10,
        ..HinfOptions::default()
    };
    synth::hinfsyn(p, &options).expect("synthesis").gamma_opt
}

fn assert_same_gamma(
    g: &StateSpace,
    ws: Option<&StateSpace>,
    wu: Option<&StateSpace>,
    wt: Option<&StateSpace>,
) -> f64 {
    let direct = augmented_plant(g, MixedWeights { ws, wu, wt }).expect("augmented plant");
    let hand = by_hand(g, ws, wu, wt);
    let (a, b) = (gamma_opt(&direct), gamma_opt(&hand));
    eprintln!(
        "γ_opt {a:.12e} (augmented_plant), {b:.12e} (interconnections): relative {:.1e}",
        ((a - b) / b).abs()
    );
    assert!(
        ((a - b) / b).abs() <= 1e-8,
        "γ_opt {a:.12e} (augmented_plant) against {b:.12e} (interconnections)"
    );
    a
}

/// Skogestad & Postlethwaite, Example 2.11.
fn skogestad() -> (StateSpace, StateSpace, StateSpace) {
    let g = tf(200.0, &[1.0], &[0.025, 1.0025, 10.1, 1.0]);
    let ws = tf(1.0, &[1.0 / 1.5, 10.0], &[1.0, 1e-3]);
    let wu = gain(identity(1));
    (g, ws, wu)
}

#[test]
fn siso_without_and_with_wt() {
    let (g, ws, wu) = skogestad();
    let without = assert_same_gamma(&g, Some(&ws), Some(&wu), None);
    // Within 1e-6, not 1e-10: near γ_opt X∞ grows without bound (min eig −3e8 at 1.36592518), so
    // the sign test of the last levels depends on the realisation to a few 1e-7 (measured: 4.6e-7
    // with this realisation, 5e-9 with the design file's minimal one).
    assert!(
        ((without - 1.3659252693690367) / 1.3659252693690367).abs() < 1e-6,
        "γ_opt {without} against python-control's 1.3659252693690367"
    );
    let wt = tf(1.0, &[1.0, 0.5], &[0.01, 1.0]);
    let with = assert_same_gamma(&g, Some(&ws), Some(&wu), Some(&wt));
    assert!(
        with >= without * (1.0 - 1e-9),
        "a further output cannot lower γ_opt: {with} < {without}"
    );
}

fn mimo_plant() -> StateSpace {
    transfer_matrix(&[
        vec![tf(1.0, &[1.0], &[1.0, 1.0]), tf(0.5, &[1.0], &[1.0, 2.0])],
        vec![
            tf(0.2, &[1.0], &[1.0, 1.0]),
            tf(1.0, &[1.0, 1.0], &[1.0, 3.0, 2.0]),
        ],
    ])
}

#[test]
fn mimo_without_and_with_wt() {
    let g = mimo_plant();
    let ws = diagonal(&[
        tf(0.5, &[1.0, 2.0], &[1.0, 1e-3]),
        tf(0.5, &[1.0, 1.0], &[1.0, 1e-3]),
    ]);
    let wu = gain(identity(2) * 0.1);
    let wt = diagonal(&[
        tf(1.0, &[1.0, 1.0], &[0.05, 1.0]),
        tf(1.0, &[1.0, 1.0], &[0.05, 1.0]),
    ]);
    let without = assert_same_gamma(&g, Some(&ws), Some(&wu), None);
    let with = assert_same_gamma(&g, Some(&ws), Some(&wu), Some(&wt));
    assert!(with >= without * (1.0 - 1e-9));
}

#[test]
fn unstable_plants() {
    // SISO: (s + 2)/((s − 1)(s + 3)), one unstable pole.
    let g = tf(1.0, &[1.0, 2.0], &[1.0, 2.0, -3.0]);
    let ws = tf(0.5, &[1.0, 1.0], &[1.0, 1e-3]);
    let wu = gain(identity(1) * 0.1);
    let wt = tf(1.0, &[1.0, 1.0], &[0.05, 1.0]);
    assert_same_gamma(&g, Some(&ws), Some(&wu), None);
    assert_same_gamma(&g, Some(&ws), Some(&wu), Some(&wt));
    // MIMO: an unstable mode in one entry.
    let g = transfer_matrix(&[
        vec![tf(1.0, &[1.0], &[1.0, -0.5]), tf(0.3, &[1.0], &[1.0, 2.0])],
        vec![tf(0.2, &[1.0], &[1.0, 1.0]), tf(1.0, &[1.0], &[1.0, 3.0])],
    ]);
    let minimal = lti::minreal::minimal_realization(&g, Default::default()).expect("minimal");
    let ws = diagonal(&[ws.clone(), ws]);
    let wu = gain(identity(2) * 0.1);
    assert_same_gamma(&minimal.sys, Some(&ws), Some(&wu), None);
}

const TRANSFER_DESIGN: &str = r#"(
    name: "tank",
    plant: MixedSensitivity(
        g: Transfer([[Rational(gain: 1.0, num: [1.0, 2.0], den: [1.0, 2.0, -3.0])]]),
        ws: Repeat(size: 1, weight: Rational(gain: 0.5, num: [1.0, 1.0], den: [1.0, 0.001])),
        wu: Repeat(size: 1, weight: Gain(0.1)),
    ),
    hinf: (gamma_rel_tol: 1e-10),
)"#;

/// The design file's plant, from the file's text.
fn design_plant(text: &str) -> (Partitioned, usize) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("design.ron");
    std::fs::write(&path, text).expect("write design");
    let design = Design::load(&path).expect("design parses");
    let formats::PlantSpec::MixedSensitivity(spec) = &design.file.plant else {
        panic!("not a mixed-sensitivity design");
    };
    let checked = spec.check(&design).expect("design checks");
    (
        checked.generalized_plant().expect("plant"),
        checked.g_states_removed,
    )
}

#[test]
fn design_file_transfer_and_state_space_agree() {
    let (from_transfer, _) = design_plant(TRANSFER_DESIGN);
    // The same G as a controllable canonical form: s² + 2s − 3, numerator s + 2.
    let state_space = TRANSFER_DESIGN.replace(
        "Transfer([[Rational(gain: 1.0, num: [1.0, 2.0], den: [1.0, 2.0, -3.0])]])",
        "StateSpace(a: [[-2.0, 3.0], [1.0, 0.0]], b: [[1.0], [0.0]], c: [[1.0, 2.0]], d: [[0.0]])",
    );
    let (from_state_space, _) = design_plant(&state_space);
    let (a, b) = (gamma_opt(&from_transfer), gamma_opt(&from_state_space));
    assert!(((a - b) / b).abs() <= 1e-8, "{a} against {b}");
    let g = tf(1.0, &[1.0, 2.0], &[1.0, 2.0, -3.0]);
    let reference = by_hand(
        &g,
        Some(&tf(0.5, &[1.0, 1.0], &[1.0, 1e-3])),
        Some(&gain(identity(1) * 0.1)),
        None,
    );
    let c = gamma_opt(&reference);
    assert!(((a - c) / c).abs() <= 1e-8, "{a} against {c}");
}

#[test]
fn a_non_minimal_transfer_matrix_is_reduced() {
    // [1/(s−1), 1/(s−1)] realised entry by entry has two unstable states, only one reachable
    // from the inputs' combination: non-minimal, not stabilisable as given.
    let text = TRANSFER_DESIGN
        .replace(
            "g: Transfer([[Rational(gain: 1.0, num: [1.0, 2.0], den: [1.0, 2.0, -3.0])]])",
            "g: Transfer([[Rational(gain: 1.0, num: [1.0], den: [1.0, -1.0])], [Rational(gain: 2.0, num: [1.0], den: [1.0, -1.0])]])",
        )
        .replace("ws: Repeat(size: 1,", "ws: Repeat(size: 2,");
    let (plant, removed) = design_plant(&text);
    assert_eq!(
        removed, 1,
        "a 2×1 transfer with one common pole has McMillan degree 1"
    );
    assert!(gamma_opt(&plant).is_finite());
}
