//! Per-call cost of the spatial model on SPART's 7-DOF arm: the reduced model (H*, c_h, g_h,
//! base velocity) and the full model's state derivative with the panel and the slosh.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use ffsms::nalgebra::{UnitQuaternion, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel,
};

fn designs() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

fn spart() -> Robot {
    Robot::from_urdf_file(&designs().join("spart_7dof.urdf")).unwrap()
}

const Q: [f64; 7] = [0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2];
const QD: [f64; 7] = [0.05, -0.04, 0.03, 0.06, -0.02, 0.07, -0.05];

fn reduced(c: &mut Criterion) {
    let mut model = SpatialReducedModel::new(&spart()).unwrap();
    let attitude = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let h_cm = Vector3::new(2.0, -1.5, 3.0);
    c.bench_function("spatial_reduced_terms_n7", |b| {
        b.iter(|| {
            model
                .terms(
                    black_box(&attitude),
                    black_box(&h_cm),
                    black_box(&Q),
                    black_box(&QD),
                )
                .map(|t| t.c_h[0])
        })
    });
}

fn full(c: &mut Criterion) {
    let text = std::fs::read_to_string(designs().join("spart_7dof_appendages.ron")).unwrap();
    let appendages: BaseAppendages = ron::from_str(&text).unwrap();
    let mut model = SpatialFullModel::new(&spart(), &appendages).unwrap();
    let mut ic = SpatialInitialConditions::at_rest(
        UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
        Q.to_vec(),
        QD.to_vec(),
        Vector3::new(2.0, -1.5, 3.0),
    );
    ic.panel = (0.01, 0.0);
    ic.slosh = (0.05, 0.0);
    let x = model.consistent_state(&ic).unwrap();
    let tau = [0.1, -0.05, 0.02, 0.0, 0.01, -0.01, 0.001];
    let mut dx = vec![0.0; model.state_len()];
    c.bench_function("spatial_full_state_derivative_n7", |b| {
        b.iter(|| model.state_derivative(black_box(x.as_slice()), black_box(&tau), black_box(&mut dx)))
    });
}

criterion_group!(benches, reduced, full);
criterion_main!(benches);
