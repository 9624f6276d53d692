//! The MB-PD/H∞ generalized plant against the block diagram of Section III.2 built here
//! from `lti` interconnections, the error dynamics (18) and the sign of (13).

use std::path::Path;

use faer::{Mat, c64};
use formats::physical::PlantDescription;
use formats::weights::{ScalarWeight, WeightBlock, WeightError, WeightErrorKind};
use lti::interconnect::{append, parallel, series};
use lti::{Matrix, StateSpace};
use synth::mbpd_hinf::{HinfWeights, MbPdHinfError, MbPdHinfSpec, error_dynamics, generalized_plant};

const N: usize = 2;
const KP: [f64; N] = [0.00205, 0.003];
const KD: [f64; N] = [0.0906, 0.12];
const FREQUENCIES: [f64; 7] = [0.0, 1e-3, 0.0453, 0.5, 3.0, 40.0, 1e3];

fn paper_weights() -> HinfWeights {
    // (46)–(47).
    HinfWeights {
        w_u: WeightBlock::Repeat {
            size: 2,
            weight: ScalarWeight::FirstOrder {
                gain: 1000.0,
                zero: 5.0,
                pole: 50.0,
            },
        },
        w_e: WeightBlock::Repeat {
            size: 4,
            weight: ScalarWeight::Rational {
                gain: 1000.0,
                num: vec![0.0001, 1.0],
                den: vec![0.5, 1.0],
            },
        },
        w_d: WeightBlock::Repeat {
            size: 2,
            weight: ScalarWeight::Gain(1000.0),
        },
        w_n: WeightBlock::Repeat {
            size: 4,
            weight: ScalarWeight::FirstOrder {
                gain: 1000.0,
                zero: 10.0,
                pole: 100.0,
            },
        },
    }
}

/// Weights with dynamics in every channel and distinct diagonal entries, so that a swapped
/// channel or block shows.
fn distinct_weights() -> HinfWeights {
    let first = |gain, zero, pole| ScalarWeight::FirstOrder { gain, zero, pole };
    HinfWeights {
        w_u: WeightBlock::Diagonal(vec![first(2.0, 5.0, 50.0), first(3.0, 1.0, 20.0)]),
        w_e: WeightBlock::Diagonal(vec![
            ScalarWeight::PerformanceStandard {
                m_s: 2.0,
                omega_b: 0.05,
                eps: 1e-2,
                k: 2,
            },
            first(5.0, 1.0, 0.3),
            ScalarWeight::Rational {
                gain: 1.5,
                num: vec![1.0, 0.2],
                den: vec![1.0, 0.7, 0.1],
            },
            ScalarWeight::Gain(7.0),
        ]),
        w_d: WeightBlock::Diagonal(vec![first(4.0, 2.0, 0.5), ScalarWeight::Gain(6.0)]),
        w_n: WeightBlock::Diagonal(vec![
            first(0.1, 10.0, 100.0),
            first(0.2, 20.0, 90.0),
            ScalarWeight::ControlStandard {
                m_u: 3.0,
                omega_bc: 8.0,
                eps1: 0.1,
                k: 1,
            },
            ScalarWeight::Gain(0.4),
        ]),
    }
}

fn gain(m: Matrix) -> StateSpace {
    StateSpace::gain(m)
}

/// `k×total` selector picking inputs `from..from + k`.
fn select(total: usize, from: usize, k: usize) -> StateSpace {
    gain(Matrix::from_fn(
        k,
        total,
        |i, j| {
            if j == from + i { 1.0 } else { 0.0 }
        },
    ))
}

/// The same input fed to `g1` and `g2`, outputs stacked `[y1; y2]`.
fn stack(g1: &StateSpace, g2: &StateSpace) -> StateSpace {
    let m = g1.ninputs();
    let copy = gain(Matrix::from_fn(
        2 * m,
        m,
        |i, j| {
            if i % m == j { 1.0 } else { 0.0 }
        },
    ));
    series(&copy, &append(g1, g2).unwrap()).unwrap()
}

/// The block diagram (not minimal: the error states appear once per output block):
/// `E = G (u + W_d d)` with (14) as `G(s) = [1; s]/(s² + k_d s + k_p)`
/// per joint (state `[e; ė]`), `z_u = W_u u`, `z_e = W_e E`, `y = E + W_n n`; inputs
/// `[d; n; u]`.
fn block_diagram(weights: &HinfWeights) -> StateSpace {
    let w = weights.check(N).unwrap();
    let nin = 4 * N;
    let (sel_d, sel_n, sel_u) = (select(nin, 0, N), select(nin, N, 2 * N), select(nin, 3 * N, N));
    // G from (18), written out here: A = [0 I; −K_P −K_D], B = [0; I], C = I.
    let a = Matrix::from_fn(2 * N, 2 * N, |i, j| {
        if i < N {
            if j == i + N { 1.0 } else { 0.0 }
        } else if j == i - N {
            -KP[i - N]
        } else if j == i {
            -KD[i - N]
        } else {
            0.0
        }
    });
    let b = Matrix::from_fn(2 * N, N, |i, j| if i == j + N { 1.0 } else { 0.0 });
    let g = StateSpace::new(a, b, Matrix::identity(2 * N, 2 * N), Matrix::zeros(2 * N, N)).unwrap();
    let disturbance = series(&sel_d, w.w_d.realization()).unwrap();
    let plant_input = parallel(&disturbance, &sel_u).unwrap();
    let error = series(&plant_input, &g).unwrap();
    let z_u = series(&sel_u, w.w_u.realization()).unwrap();
    let z_e = series(&error, w.w_e.realization()).unwrap();
    let y = parallel(&error, &series(&sel_n, w.w_n.realization()).unwrap()).unwrap();
    stack(&stack(&z_u, &z_e), &y)
}

fn assert_same_transfer(p: &StateSpace, reference: &StateSpace) {
    assert_eq!(
        (p.ninputs(), p.noutputs()),
        (reference.ninputs(), reference.noutputs())
    );
    for omega in FREQUENCIES {
        let (gp, gr): (Mat<c64>, Mat<c64>) = (
            p.freq_response(omega).unwrap(),
            reference.freq_response(omega).unwrap(),
        );
        let scale = (0..gr.nrows())
            .flat_map(|i| (0..gr.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| gr[(i, j)].norm())
            .fold(0.0, f64::max);
        for i in 0..gr.nrows() {
            for j in 0..gr.ncols() {
                let (x, r) = (gp[(i, j)], gr[(i, j)]);
                if r.norm() == 0.0 {
                    assert!(
                        x.norm() <= 1e-15 * scale,
                        "output {i} input {j} at ω = {omega}: {x} where 0"
                    );
                } else {
                    let e = (x - r).norm() / r.norm();
                    assert!(
                        e < 1e-10,
                        "output {i} input {j} at ω = {omega}: {x} vs {r} (rel {e:e})"
                    );
                }
            }
        }
    }
}

#[test]
fn error_dynamics_are_18_with_state_e_then_e_dot() {
    let g = error_dynamics(&KP, &KD).unwrap();
    let expected_a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [-KP[0], 0.0, -KD[0], 0.0],
        [0.0, -KP[1], 0.0, -KD[1]],
    ];
    let expected_b = [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    assert_eq!(StateSpace::rows(g.a()), expected_a.map(|r| r.to_vec()).to_vec());
    assert_eq!(StateSpace::rows(g.b()), expected_b.map(|r| r.to_vec()).to_vec());
    assert_eq!(g.c(), &Matrix::identity(4, 4));
    assert_eq!(g.d(), &Matrix::zeros(4, 2));
}

#[test]
fn plant_with_paper_weights_equals_the_block_diagram() {
    let weights = paper_weights();
    let p = generalized_plant(&KP, &KD, &weights.check(N).unwrap()).unwrap();
    assert_eq!((p.nmeas(), p.ncon()), (4, 2));
    // 4 error states, W_d static, W_n 4, W_u 2, W_e 4: the 14-state plant.
    assert_eq!(p.sys().nstates(), 14);
    assert_eq!((p.sys().ninputs(), p.sys().noutputs()), (8, 10));
    assert_same_transfer(p.sys(), &block_diagram(&weights));
}

#[test]
fn plant_with_distinct_dynamic_weights_equals_the_block_diagram() {
    let weights = distinct_weights();
    let p = generalized_plant(&KP, &KD, &weights.check(N).unwrap()).unwrap();
    assert_same_transfer(p.sys(), &block_diagram(&weights));
}

#[test]
fn control_enters_with_the_plus_sign_of_13() {
    // With unit weights, the transfer from u∞_1 to e_1 is 1/(s² + k_d s + k_p) (14).
    let unit = |size| WeightBlock::Repeat {
        size,
        weight: ScalarWeight::Gain(1.0),
    };
    let weights = HinfWeights {
        w_u: unit(2),
        w_e: unit(4),
        w_d: unit(2),
        w_n: unit(4),
    };
    let plant = generalized_plant(&KP, &KD, &weights.check(N).unwrap())
        .unwrap()
        .into_sys();
    for omega in FREQUENCIES {
        let s = c64::new(0.0, omega);
        let expected = c64::new(1.0, 0.0) / (s * s + s * KD[0] + KP[0]);
        let g = plant.freq_response(omega).unwrap();
        // Output 2 is z_e's first entry (e_1), output 6 is y's first entry; input 6 is u∞_1.
        for row in [2, 6] {
            assert!(
                (g[(row, 6)] - expected).norm() <= 1e-12 * expected.norm(),
                "row {row} at ω = {omega}"
            );
        }
        // ė_1 = s e_1.
        assert!((g[(4, 6)] - expected * s).norm() <= 1e-12 * expected.norm());
    }
}

#[test]
fn partition_is_the_hinfsyn_one() {
    let p = generalized_plant(&KP, &KD, &paper_weights().check(N).unwrap()).unwrap();
    let parts = lti::interconnect::Partition::of(p.sys(), p.nmeas(), p.ncon()).unwrap();
    assert_eq!((parts.nw(), parts.nz()), (6, 6));
    // D22 = 0, D12 = [W_u(∞); 0] = [1000·I₂; 0], D21 = [0 W_n(∞)] = [0 1000·I₄].
    assert_eq!(parts.d22, Matrix::zeros(4, 2));
    let d12 = Matrix::from_fn(6, 2, |i, j| if i == j { 1000.0 } else { 0.0 });
    let d21 = Matrix::from_fn(4, 6, |i, j| if j == i + 2 { 1000.0 } else { 0.0 });
    for (got, want) in [(&parts.d12, &d12), (&parts.d21, &d21)] {
        assert!((got - want).norm_l2() <= 1e-12 * want.norm_l2());
    }
}

#[test]
fn wrong_weight_sizes_are_errors_naming_the_weight() {
    let mut weights = paper_weights();
    weights.w_e = WeightBlock::Repeat {
        size: 2,
        weight: ScalarWeight::Gain(1.0),
    };
    match weights.check(N) {
        Err(WeightError {
            name,
            reason: WeightErrorKind::Size { expected, found, .. },
        }) => assert_eq!((name.as_str(), expected, found), ("W_e", 4, 2)),
        other => panic!("expected a size error, got {other:?}"),
    }
    let mut weights = paper_weights();
    weights.w_n = WeightBlock::Repeat {
        size: 4,
        weight: ScalarWeight::FirstOrder {
            gain: 1.0,
            zero: 1.0,
            pole: -1.0,
        },
    };
    let err = weights.check(N).unwrap_err();
    assert_eq!(err.name, "W_n", "{err}");
    assert!(matches!(
        generalized_plant(&KP, &KD[..1], &paper_weights().check(N).unwrap()),
        Err(MbPdHinfError::GainLength { kp: 2, kd: 1 })
    ));
}

#[test]
fn spec_from_ron_designs_the_papers_plant() {
    let text = r#"(
        mbpd: (physical: "plant.ron", bandwidth_ratio: 2.0, zeta: 1.0, model_coriolis: false),
        weights: (
            w_u: Repeat(size: 2, weight: FirstOrder(gain: 1000.0, zero: 5.0, pole: 50.0)),
            w_e: Repeat(size: 4, weight: Rational(gain: 1000.0, num: [0.0001, 1.0], den: [0.5, 1.0])),
            w_d: Repeat(size: 2, weight: Gain(1000.0)),
            w_n: Repeat(size: 4, weight: FirstOrder(gain: 1000.0, zero: 10.0, pole: 100.0)),
        ),
    )"#;
    let spec: MbPdHinfSpec = ron::from_str(text).unwrap();
    let design_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/mbpd_hinf.ron");
    let plant: PlantDescription =
        formats::PlantDescription::load_for_design(&design_file, &spec.mbpd.physical).unwrap();
    let d = synth::mbpd_hinf::design(&spec, &plant).unwrap();
    assert!(!d.mbpd.model_coriolis);
    assert_eq!(d.generalized.sys().nstates(), 14);
    let reference = generalized_plant(&d.mbpd.kp, &d.mbpd.kd, &paper_weights().check(N).unwrap()).unwrap();
    assert_eq!(d.generalized, reference);
    let misspelt = text.replace("w_d:", "w_dist:");
    let err = ron::from_str::<MbPdHinfSpec>(&misspelt).unwrap_err();
    assert!(err.to_string().contains("w_dist"), "{err}");
}
