//! γ_opt of the paper's MB-PD/H∞ plant does not depend on how the same design is written:
//! states reordered, weights spelled with the gain moved between factor and polynomials,
//! and the control and measurement channels rescaled (which the controller absorbs). Each
//! variant is synthesised from scratch; all delivered controllers are certified.

use std::path::Path;

use formats::design::{Design, PlantSpec};
use formats::physical::PlantDescription;
use lti::{Matrix, StateSpace};
use synth::hinf::{HinfOptions, synthesize};
use synth::mbpd_hinf::MbPdHinfSpec;

fn paper_design() -> (Design, Box<MbPdHinfSpec>, PlantDescription) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/mbpd_hinf.ron");
    let design = Design::load(&path).unwrap();
    let PlantSpec::MbPdHinf(spec) = design.file.plant.clone() else {
        panic!("not an MbPdHinf design")
    };
    let model = PlantDescription::load_for_design(&path, &spec.mbpd.physical).unwrap();
    (design, spec, model)
}

fn gamma_opt(plant: &StateSpace, nmeas: usize, ncon: usize) -> f64 {
    let options = HinfOptions {
        gamma_rel_tol: 1e-10,
        ..Default::default()
    };
    let d = synthesize(plant, nmeas, ncon, &options).unwrap();
    assert!(d.certificate.closed_loop_abscissa < 0.0);
    assert!(d.certificate.norm_over_gamma <= 1.0 + 1e-6);
    d.gamma_opt
}

fn assert_same(reference: f64, other: f64, what: &str) {
    let rel = (other / reference - 1.0).abs();
    assert!(
        rel <= 1e-8,
        "{what}: γ_opt {other} vs {reference} (relative {rel:.2e})"
    );
}

#[test]
fn paper_plant_gamma_opt_is_invariant() {
    let (_, spec, model) = paper_design();
    let g = synth::mbpd_hinf::design(&spec, &model).unwrap().generalized;
    let reference = gamma_opt(g.sys(), g.nmeas(), g.ncon());
    assert!(reference > 1e5 && reference < 1e6, "γ_opt = {reference}");

    // States reversed and interleaved: x = T x̃ with T a permutation.
    let n = g.sys().nstates();
    let perm: Vec<usize> = (0..n).map(|k| (k * 5 + 3) % n).collect();
    let mut sorted = perm.clone();
    sorted.sort_unstable();
    assert_eq!(
        sorted,
        (0..n).collect::<Vec<_>>(),
        "14 and 5 are coprime: a permutation"
    );
    let t = Matrix::from_fn(n, n, |i, j| if perm[j] == i { 1.0 } else { 0.0 });
    assert_same(
        reference,
        gamma_opt(&g.sys().similarity(&t).unwrap(), g.nmeas(), g.ncon()),
        "states permuted",
    );

    // Controls scaled by 7, measurements by 1/3 (u = 7 ũ, ỹ = y/3): the controller absorbs both.
    let (nin, nout) = (g.sys().ninputs(), g.sys().noutputs());
    let input = Matrix::from_fn(nin, nin, |i, j| {
        if i != j {
            0.0
        } else if i >= nin - g.ncon() {
            7.0
        } else {
            1.0
        }
    });
    let output = Matrix::from_fn(nout, nout, |i, j| {
        if i != j {
            0.0
        } else if i >= nout - g.nmeas() {
            1.0 / 3.0
        } else {
            1.0
        }
    });
    let scaled = StateSpace::new(
        g.sys().a().clone(),
        g.sys().b() * &input,
        &output * g.sys().c(),
        &output * g.sys().d() * &input,
    )
    .unwrap();
    assert_same(
        reference,
        gamma_opt(&scaled, g.nmeas(), g.ncon()),
        "channels scaled",
    );
}

#[test]
fn weights_written_differently_give_the_same_gamma_opt() {
    let (design, _, model) = paper_design();
    let reference = {
        let PlantSpec::MbPdHinf(spec) = &design.file.plant else {
            unreachable!()
        };
        let g = synth::mbpd_hinf::design(spec, &model).unwrap().generalized;
        gamma_opt(g.sys(), g.nmeas(), g.ncon())
    };
    // The same transfer functions, gains moved between the factor and the polynomials:
    // 1000 (0.0001 s + 1)/(0.5 s + 1) = 0.2 (s + 10000)/(s + 2);
    // 1000 (s + 5)/(s + 50) = (1000 s + 5000)/(s + 50);  1000 (s + 10)/(s + 100) = 100 (0.1 s + 1)/(0.01 s + 1).
    let rewritten = design
        .source
        .replace(
            "Rational(gain: 1000.0, num: [0.0001, 1.0], den: [0.5, 1.0])",
            "FirstOrder(gain: 0.2, zero: 10000.0, pole: 2.0)",
        )
        .replace(
            "FirstOrder(gain: 1000.0, zero: 5.0, pole: 50.0)",
            "Rational(gain: 1.0, num: [1000.0, 5000.0], den: [1.0, 50.0])",
        )
        .replace(
            "FirstOrder(gain: 1000.0, zero: 10.0, pole: 100.0)",
            "Rational(gain: 100.0, num: [0.1, 1.0], den: [0.01, 1.0])",
        );
    assert_ne!(rewritten, design.source, "the weights were rewritten");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mbpd_hinf.ron");
    std::fs::write(&path, rewritten).unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/plant.ron"),
        dir.path().join("plant.ron"),
    )
    .unwrap();
    let other = Design::load(&path).unwrap();
    let PlantSpec::MbPdHinf(spec) = &other.file.plant else {
        unreachable!()
    };
    let g = synth::mbpd_hinf::design(spec, &model).unwrap().generalized;
    assert_same(
        reference,
        gamma_opt(g.sys(), g.nmeas(), g.ncon()),
        "weights rewritten",
    );
}
