//! Per-call cost of the reduced model (H, c_h, g_h) and of the full model's state derivative.

use criterion::{Criterion, criterion_group, criterion_main};
use ffsms::{FullModel, InitialConditions, Parameters, ReducedModel};
use nalgebra::Vector2;
use std::hint::black_box;

fn reduced(c: &mut Criterion) {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let q = Vector2::new(-0.26, 1.05);
    let qd = Vector2::new(0.01, -0.02);
    c.bench_function("reduced_terms", |b| {
        b.iter(|| black_box(&model).terms(black_box(25.0), black_box(&q), black_box(&qd)))
    });
}

fn full(c: &mut Criterion) {
    let model = FullModel::new(&Parameters::nominal()).unwrap();
    let ic = InitialConditions {
        panel: (0.01, 0.0),
        slosh: (0.05, 0.0),
        ..InitialConditions::at_rest(0.1, Vector2::new(-0.26, 1.05), Vector2::new(0.01, -0.02), 25.0)
    };
    let x = model.consistent_state(&ic).unwrap();
    let tau = Vector2::new(0.1, -0.05);
    c.bench_function("full_state_derivative", |b| {
        b.iter(|| black_box(&model).state_derivative(black_box(&x), black_box(&tau)))
    });
}

criterion_group!(benches, reduced, full);
criterion_main!(benches);
