//! γ_opt to 1e-6 plus a certified controller for the paper's 14-state MB-PD/H∞ plant
//! (target: 2 ms on the 2-core reference machine, 20× SLICOT SB10AD's 45.7 ms with its
//! bisection from γ = 1e8; 11–14 ms measured on 2026-12-16).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use formats::design::{Design, PlantSpec};
use synth::hinf::{HinfOptions, synthesize};
use synth::riccati::care;

fn paper_plant() -> (lti::StateSpace, usize, usize) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/mbpd_hinf.ron");
    let design = Design::load(&path).expect("designs/mbpd_hinf.ron loads");
    let PlantSpec::MbPdHinf(spec) = &design.file.plant else {
        panic!("designs/mbpd_hinf.ron is an MbPdHinf design")
    };
    let model =
        formats::physical::PlantDescription::load_for_design(&path, &spec.mbpd.physical).expect("plant.ron");
    let built = synth::mbpd_hinf::design(spec, &model).expect("generalized plant");
    let g = built.generalized;
    (g.sys().clone(), g.nmeas(), g.ncon())
}

fn bench(c: &mut Criterion) {
    let (plant, nmeas, ncon) = paper_plant();
    assert_eq!(plant.nstates(), 14);
    let options = HinfOptions::default();
    c.bench_function("hinf_synthesize_paper_14_states", |b| {
        b.iter(|| synthesize(&plant, nmeas, ncon, &options).expect("certified"))
    });
    let a = plant.a().clone();
    let r = -(plant.b() * plant.b().transpose());
    let q = plant.c().transpose() * plant.c();
    c.bench_function("care_14_states", |b| {
        b.iter(|| care(a.as_ref(), r.as_ref(), q.as_ref()))
    });
    let design = synthesize(&plant, nmeas, ncon, &options).expect("certified");
    let closed = lti::interconnect::lft_lower(&plant, &design.controller, nmeas, ncon).expect("closed loop");
    c.bench_function("hinf_norm_closed_loop_28_states", |b| {
        b.iter(|| lti::hinf_norm(&closed, Default::default()).expect("stable"))
    });
    c.bench_function("bounded_real_28_states", |b| {
        b.iter(|| synth::riccati::bounded_real(&closed, design.gamma * (1.0 + 1e-6)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
