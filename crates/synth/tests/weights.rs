//! Weighting functions: realizations against their transfer functions written out here,
//! gains at DC / ω / high frequency against the closed forms, and the error cases.

use faer::c64;
use formats::weights::{ScalarWeight, WeightBlock, WeightError, WeightErrorKind};
use lti::RationalError;

const FREQUENCIES: [f64; 8] = [0.0, 1e-4, 0.0453, 0.3, 2.0, 17.0, 300.0, 1e5];

fn jw(omega: f64) -> c64 {
    c64::new(0.0, omega)
}

fn rel(a: c64, b: c64) -> f64 {
    (a - b).norm() / b.norm()
}

/// Every diagonal entry of the block's realization equals `expected` at every frequency,
/// the off-diagonal entries are zero, and the checked weight's own evaluation agrees too.
fn assert_matches(block: &WeightBlock, name: &str, expected: &dyn Fn(c64) -> c64) {
    let w = block.check(name).unwrap();
    let ss = w.realization();
    assert_eq!((ss.ninputs(), ss.noutputs()), (block.size(), block.size()));
    for omega in FREQUENCIES {
        let want = expected(jw(omega));
        let g = ss.freq_response(omega).unwrap();
        for i in 0..block.size() {
            for j in 0..block.size() {
                if i == j {
                    let e = rel(g[(i, j)], want);
                    assert!(
                        e < 1e-12,
                        "{name}[{i}] at ω = {omega}: {} vs {want}, rel {e:e}",
                        g[(i, j)]
                    );
                } else {
                    assert_eq!(
                        g[(i, j)].norm(),
                        0.0,
                        "{name} off-diagonal ({i}, {j}) at ω = {omega}"
                    );
                }
            }
            assert!(rel(w.entries()[i].response(jw(omega)), want) < 1e-13);
        }
    }
}

fn repeat(size: usize, weight: ScalarWeight) -> WeightBlock {
    WeightBlock::Repeat { size, weight }
}

#[test]
fn paper_weights_46_47_match_their_transfer_functions() {
    // (46): W_u = 1000 (s+5)/(s+50) I2, W_e = 1000 (0.0001 s + 1)/(0.5 s + 1) I4.
    let w_u = repeat(
        2,
        ScalarWeight::FirstOrder {
            gain: 1000.0,
            zero: 5.0,
            pole: 50.0,
        },
    );
    assert_matches(&w_u, "W_u", &|s| (s + 5.0) * 1000.0 / (s + 50.0));
    let w_e = repeat(
        4,
        ScalarWeight::Rational {
            gain: 1000.0,
            num: vec![0.0001, 1.0],
            den: vec![0.5, 1.0],
        },
    );
    assert_matches(&w_e, "W_e", &|s| (s * 0.0001 + 1.0) * 1000.0 / (s * 0.5 + 1.0));
    // (47): W_d = 1000 I2, W_n = 1000 (s+10)/(s+100) I4.
    assert_matches(&repeat(2, ScalarWeight::Gain(1000.0)), "W_d", &|_| {
        c64::new(1000.0, 0.0)
    });
    let w_n = repeat(
        4,
        ScalarWeight::FirstOrder {
            gain: 1000.0,
            zero: 10.0,
            pole: 100.0,
        },
    );
    assert_matches(&w_n, "W_n", &|s| (s + 10.0) * 1000.0 / (s + 100.0));
}

#[test]
fn paper_weights_49_match_their_transfer_functions() {
    // (49): W_u = 1e-7 I2, W_e = (2s+1)/(s+0.0001) I4, W_d = 1e3 I2, W_n = 1e6 I4.
    assert_matches(&repeat(2, ScalarWeight::Gain(1e-7)), "W_u", &|_| {
        c64::new(1e-7, 0.0)
    });
    let w_e = repeat(
        4,
        ScalarWeight::Rational {
            gain: 1.0,
            num: vec![2.0, 1.0],
            den: vec![1.0, 0.0001],
        },
    );
    assert_matches(&w_e, "W_e", &|s| (s * 2.0 + 1.0) / (s + 0.0001));
    assert_matches(&repeat(4, ScalarWeight::Gain(1e6)), "W_n", &|_| {
        c64::new(1e6, 0.0)
    });
}

#[test]
fn standard_form_19_matches_for_several_orders() {
    let (m_u, omega_bc, eps1) = (2.0_f64, 10.0_f64, 1e-3_f64);
    for k in 1..=4u32 {
        let kf = f64::from(k);
        let block = repeat(
            2,
            ScalarWeight::ControlStandard {
                m_u,
                omega_bc,
                eps1,
                k,
            },
        );
        let expected = move |s: c64| {
            let section = (s + omega_bc / m_u.powf(1.0 / kf)) / (s * eps1.powf(1.0 / kf) + omega_bc);
            section.powi(k as i32)
        };
        assert_matches(&block, "W_u", &expected);
        let w = block.check("W_u").unwrap();
        assert_eq!(w.realization().nstates(), 2 * k as usize);
        // (19) goes from 1/M_u at DC to 1/ε₁ at high frequency.
        for g in w.dc_gains() {
            assert!((g - 1.0 / m_u).abs() < 1e-14 * (1.0 / m_u));
        }
        for g in w.high_frequency_gains() {
            assert!((g - 1.0 / eps1).abs() < 1e-11 * (1.0 / eps1), "k = {k}: {g}");
        }
    }
}

#[test]
fn standard_form_20_matches_for_several_orders() {
    let (m_s, omega_b, eps) = (1.5_f64, 0.05_f64, 1e-4_f64);
    for k in 1..=4u32 {
        let kf = f64::from(k);
        let block = repeat(4, ScalarWeight::PerformanceStandard { m_s, omega_b, eps, k });
        let expected = move |s: c64| {
            let section = (s / m_s.powf(1.0 / kf) + omega_b) / (s + omega_b * eps.powf(1.0 / kf));
            section.powi(k as i32)
        };
        assert_matches(&block, "W_e", &expected);
        // (20) goes from 1/ε at DC to 1/M_s at high frequency.
        let w = block.check("W_e").unwrap();
        for g in w.dc_gains() {
            assert!((g - 1.0 / eps).abs() < 1e-11 * (1.0 / eps), "k = {k}: {g}");
        }
        for g in w.high_frequency_gains() {
            assert!((g - 1.0 / m_s).abs() < 1e-14);
        }
    }
}

#[test]
fn general_rational_and_mixed_diagonal_blocks() {
    let block = WeightBlock::Diagonal(vec![
        ScalarWeight::Rational {
            gain: -3.0,
            num: vec![1.0, -2.0, 5.0],
            den: vec![2.0, 3.0, 4.0, 1.0],
        },
        ScalarWeight::Gain(0.5),
        ScalarWeight::FirstOrder {
            gain: 2.0,
            zero: -1.0,
            pole: 4.0,
        },
    ]);
    let w = block.check("W").unwrap();
    let expected: [&dyn Fn(c64) -> c64; 3] = [
        &|s| (s * s - s * 2.0 + 5.0) * -3.0 / (s * s * s * 2.0 + s * s * 3.0 + s * 4.0 + 1.0),
        &|_| c64::new(0.5, 0.0),
        &|s| (s - 1.0) * 2.0 / (s + 4.0),
    ];
    for omega in FREQUENCIES {
        let g = w.realization().freq_response(omega).unwrap();
        for (i, f) in expected.iter().enumerate() {
            assert!(rel(g[(i, i)], f(jw(omega))) < 1e-12, "entry {i} at ω = {omega}");
        }
    }
    // Gains: |W(0)|, |W(jω)| and lim |W| for each entry, from the formulas above.
    let dc = w.dc_gains();
    assert!((dc[0] - 15.0).abs() < 1e-13 && (dc[1] - 0.5).abs() < 1e-15 && (dc[2] - 0.5).abs() < 1e-15);
    let at = w.gains_at(2.0);
    for (i, f) in expected.iter().enumerate() {
        assert!((at[i] - f(jw(2.0)).norm()).abs() < 1e-13 * f(jw(2.0)).norm());
    }
    assert_eq!(w.high_frequency_gains(), vec![0.0, 0.5, 2.0]);
}

fn kind(block: &WeightBlock, name: &str) -> WeightErrorKind {
    let WeightError { name: got, reason } = block.check(name).unwrap_err();
    assert_eq!(got, name);
    reason
}

#[test]
fn improper_weight_is_an_error_naming_the_weight() {
    let block = repeat(
        4,
        ScalarWeight::Rational {
            gain: 1.0,
            num: vec![1.0, 0.0, 1.0],
            den: vec![1.0, 1.0],
        },
    );
    assert_eq!(
        kind(&block, "W_e"),
        WeightErrorKind::Rational(RationalError::Improper {
            num_degree: 2,
            den_degree: 1
        })
    );
    let message = block.check("W_e").unwrap_err().to_string();
    assert!(
        message.contains("W_e") && message.contains("improper"),
        "{message}"
    );
}

#[test]
fn unstable_weights_are_errors_naming_the_weight() {
    let pole_at_zero = repeat(
        2,
        ScalarWeight::FirstOrder {
            gain: 1.0,
            zero: 1.0,
            pole: 0.0,
        },
    );
    assert_eq!(
        kind(&pole_at_zero, "W_u"),
        WeightErrorKind::Unstable { re: 0.0, im: 0.0 }
    );
    let right_half_plane = repeat(
        2,
        ScalarWeight::FirstOrder {
            gain: 1.0,
            zero: 1.0,
            pole: -2.0,
        },
    );
    assert!(
        matches!(kind(&right_half_plane, "W_d"), WeightErrorKind::Unstable { re, .. } if (re - 2.0).abs() < 1e-12)
    );
    // s² − 0.2 s + 1: a complex pair with Re = +0.1.
    let complex_pair = repeat(
        1,
        ScalarWeight::Rational {
            gain: 1.0,
            num: vec![1.0],
            den: vec![1.0, -0.2, 1.0],
        },
    );
    match kind(&complex_pair, "W_n") {
        WeightErrorKind::Unstable { re, im } => assert!((re - 0.1).abs() < 1e-12 && im.abs() > 0.9),
        other => panic!("expected Unstable, got {other:?}"),
    }
    // A Diagonal list names the entry.
    let list = WeightBlock::Diagonal(vec![
        ScalarWeight::Gain(1.0),
        ScalarWeight::FirstOrder {
            gain: 1.0,
            zero: 1.0,
            pole: -1.0,
        },
    ]);
    let err = list.check("W_e").unwrap_err();
    assert_eq!(err.name, "W_e[1]");
    assert!(err.to_string().contains("unstable"), "{err}");
}

#[test]
fn order_below_one_is_an_error_naming_the_weight() {
    let w_u = repeat(
        2,
        ScalarWeight::ControlStandard {
            m_u: 2.0,
            omega_bc: 10.0,
            eps1: 1e-3,
            k: 0,
        },
    );
    assert_eq!(kind(&w_u, "W_u"), WeightErrorKind::OrderBelowOne { k: 0 });
    let w_e = repeat(
        4,
        ScalarWeight::PerformanceStandard {
            m_s: 2.0,
            omega_b: 1.0,
            eps: 1e-3,
            k: 0,
        },
    );
    assert_eq!(kind(&w_e, "W_e"), WeightErrorKind::OrderBelowOne { k: 0 });
    assert!(w_e.check("W_e").unwrap_err().to_string().contains("k ≥ 1"));
}

#[test]
fn other_invalid_weights() {
    let k_large = repeat(
        1,
        ScalarWeight::ControlStandard {
            m_u: 2.0,
            omega_bc: 1.0,
            eps1: 0.1,
            k: 33,
        },
    );
    assert_eq!(kind(&k_large, "W_u"), WeightErrorKind::OrderTooLarge { k: 33 });
    let huge = repeat(1 << 40, ScalarWeight::Gain(1.0));
    assert_eq!(
        kind(&huge, "W_d"),
        WeightErrorKind::BlockTooLarge { size: 1 << 40 }
    );
    let eps1_zero = repeat(
        2,
        ScalarWeight::ControlStandard {
            m_u: 2.0,
            omega_bc: 10.0,
            eps1: 0.0,
            k: 1,
        },
    );
    assert_eq!(
        kind(&eps1_zero, "W_u"),
        WeightErrorKind::NonPositive {
            parameter: "eps1",
            value: 0.0
        }
    );
    let eps_negative = repeat(
        4,
        ScalarWeight::PerformanceStandard {
            m_s: 2.0,
            omega_b: 1.0,
            eps: -1.0,
            k: 2,
        },
    );
    assert_eq!(
        kind(&eps_negative, "W_e"),
        WeightErrorKind::NonPositive {
            parameter: "eps",
            value: -1.0
        }
    );
    let zero_lead = repeat(
        1,
        ScalarWeight::Rational {
            gain: 1.0,
            num: vec![1.0],
            den: vec![0.0, 1.0],
        },
    );
    assert_eq!(
        kind(&zero_lead, "W_n"),
        WeightErrorKind::Rational(RationalError::ZeroLeadingDenominator)
    );
    assert_eq!(
        kind(&repeat(0, ScalarWeight::Gain(1.0)), "W_d"),
        WeightErrorKind::EmptyBlock
    );
    assert_eq!(
        kind(&WeightBlock::Diagonal(vec![]), "W_d"),
        WeightErrorKind::EmptyBlock
    );
    assert!(matches!(
        kind(&repeat(1, ScalarWeight::Gain(f64::NAN)), "W_d"),
        WeightErrorKind::Rational(RationalError::NonFinite { .. })
    ));
}

#[test]
fn weights_parse_from_ron_and_reject_unknown_fields() {
    let text = "Repeat(size: 2, weight: FirstOrder(gain: 1000.0, zero: 5.0, pole: 50.0))";
    let block: WeightBlock = ron::from_str(text).unwrap();
    assert_eq!(
        block,
        repeat(
            2,
            ScalarWeight::FirstOrder {
                gain: 1000.0,
                zero: 5.0,
                pole: 50.0
            }
        )
    );
    let list: WeightBlock =
        ron::from_str("Diagonal([Gain(1.0), PerformanceStandard(m_s: 2.0, omega_b: 0.05, eps: 1e-3, k: 2)])")
            .unwrap();
    assert_eq!(list.size(), 2);
    let misspelt = ron::from_str::<WeightBlock>(
        "Repeat(size: 2, weight: FirstOrder(gain: 1.0, zeros: 5.0, pole: 50.0))",
    );
    let message = misspelt.unwrap_err().to_string();
    assert!(message.contains("zeros"), "{message}");
    let extra = ron::from_str::<WeightBlock>("Repeat(size: 2, count: 3, weight: Gain(1.0))");
    assert!(extra.unwrap_err().to_string().contains("count"));
}
