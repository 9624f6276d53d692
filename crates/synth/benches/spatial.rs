//! The spatial MB-PD/H∞ synthesis of designs/spatial_mbpd_hinf.ron (SPART, N = 7: a 49-state
//! generalized plant), γ_opt to 1e-6 plus the certified controller, by the two routes:
//! `blocks`, the plant as designed, which splits into 7 identical decoupled blocks that the
//! synthesis finds from the zero pattern (target 100 ms); `dense`, the same plant in state
//! coordinates scrambled by a well-conditioned T, which hides the structure (target 1 s).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use formats::design::{Design, PlantSpec};
use lti::{Matrix, Partitioned};

fn spatial_plant() -> Partitioned {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spatial_mbpd_hinf.ron");
    let design = Design::load(&path).expect("designs/spatial_mbpd_hinf.ron loads");
    let PlantSpec::SpatialMbPdHinf(spec) = &design.file.plant else {
        panic!("designs/spatial_mbpd_hinf.ron is a SpatialMbPdHinf design")
    };
    let plant = synth::spatial_mbpd::SpatialPlant::load(&path, &spec.mbpd).expect("robot and appendages");
    let gains = synth::spatial_mbpd::design(&spec.mbpd, &plant).expect("gains");
    synth::spatial_mbpd::generalized(&gains, &spec.weights)
        .expect("generalized plant")
        .1
}

fn bench(c: &mut Criterion) {
    let plant = spatial_plant();
    let n = plant.sys().nstates();
    assert_eq!(n, 49);
    let options = formats::HinfOptions::default();
    c.bench_function("spatial_mbpd_hinf_synthesis_49_states_blocks", |b| {
        b.iter(|| synth::hinfsyn(&plant, &options).expect("certified"))
    });
    // T = I + 0.2 (a deterministic pattern in [−0.5, 0.5)), well conditioned, no zeros.
    let t = Matrix::from_fn(n, n, |i, j| {
        f64::from(u8::from(i == j)) + 0.2 * (((i * 31 + j * 17) % 101) as f64 / 101.0 - 0.5)
    });
    let scrambled =
        Partitioned::new(plant.sys().similarity(&t).expect("T invertible"), 14, 7).expect("partition");
    assert!(lti::blocks::plant_blocks(scrambled.sys(), 14, 7).is_none());
    c.bench_function("spatial_mbpd_hinf_synthesis_49_states_dense", |b| {
        b.iter(|| synth::hinfsyn(&scrambled, &options).expect("certified"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(5));
    targets = bench
}
criterion_main!(benches);
