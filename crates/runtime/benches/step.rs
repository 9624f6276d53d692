//! Per-sample cost of `ControlLaw::step` for MB-PD, for MB-PD/H∞ with a random stable
//! 14-state controller (the paper's order), discretised at 1 kHz, and for LPV/H∞ with m = 4
//! (16 random stable vertex controllers of order 8, every vertex blended).

use criterion::{Criterion, criterion_group, criterion_main};
use ffsms::{Parameters, QuasiLpv, ReducedModel};
use lti::{Matrix, StateSpace};
use nalgebra::{Vector2, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime::{
    ControlLaw, CoriolisTerm, Discretisation, JointMeasurement, JointReference, LpvHinfLaw, MbPdHinfLaw,
    MbPdLaw, NominalModel, PdGains, SchedulingMap,
};
use std::hint::black_box;

/// Upper triangular A with poles spread from −0.05 to −216 rad/s, random B, C, D.
fn random_controller(n: usize, seed: u64) -> StateSpace {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pole = |i: usize| -0.05 * (216.0f64 / 0.05).powf(i as f64 / (n - 1) as f64);
    let a = Matrix::from_fn(n, n, |i, j| match i.cmp(&j) {
        std::cmp::Ordering::Equal => pole(i),
        std::cmp::Ordering::Less => rng.random_range(-1.0..1.0),
        std::cmp::Ordering::Greater => 0.0,
    });
    let b = Matrix::from_fn(n, 4, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(2, n, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(2, 4, |_, _| rng.random_range(-0.1..0.1));
    StateSpace::new(a, b, c, d).unwrap()
}

fn signals() -> (JointMeasurement, JointReference) {
    let m = JointMeasurement {
        q: Vector2::new(-0.26, 1.05),
        qd: Vector2::new(0.01, -0.02),
    };
    let r = JointReference {
        q: Vector2::new(-0.25, 1.06),
        qd: Vector2::new(0.012, -0.018),
        qdd: Vector2::new(1e-4, 2e-4),
    };
    (m, r)
}

fn step(c: &mut Criterion) {
    let reduced = ReducedModel::new(&Parameters::nominal()).unwrap();
    let gains = PdGains::new(&[0.002, 0.002], &[0.0906, 0.0906]).unwrap();
    let (m, r) = signals();

    let mut mbpd = MbPdLaw::new(
        gains,
        NominalModel::new(reduced, 25.0, CoriolisTerm::Included).unwrap(),
    );
    c.bench_function("mbpd_step", |b| {
        b.iter(|| mbpd.step(black_box(&m), black_box(&r)))
    });

    let omitted = NominalModel::new(reduced, 25.0, CoriolisTerm::Omitted).unwrap();
    let k = random_controller(14, 14);
    let mut hinf = MbPdHinfLaw::new(gains, omitted, &k, 1e-3, Discretisation::Tustin).unwrap();
    c.bench_function("mbpd_hinf_step_14_states", |b| {
        b.iter(|| hinf.step(black_box(&m), black_box(&r)))
    });

    // θ = 0 at the benchmark's state, the centre of the box: all 16 weights are 1/16.
    let x = Vector4::new(m.q[0], m.q[1], m.qd[0], m.qd[1]);
    let rho = QuasiLpv::new(reduced, 25.0).scheduling_parameters(&x).unwrap();
    let scales: Vec<f64> = rho.iter().map(|r| 0.1 * r.abs().max(1e-9)).collect();
    let directions: Vec<Vec<f64>> = (0..4)
        .map(|j| (0..8).map(|i| if i == 2 * j { 1.0 } else { 0.0 }).collect())
        .collect();
    let map = SchedulingMap::new(rho.as_slice(), &scales, &[], &directions, &[-1.0; 4], &[1.0; 4]).unwrap();
    let vertices: Vec<StateSpace> = (0..16).map(|k| random_controller(8, 100 + k)).collect();
    let mut lpv = LpvHinfLaw::new(reduced, 25.0, map, &vertices, 1e-3).unwrap();
    c.bench_function("lpv_hinf_16_vertices_order_8", |b| {
        b.iter(|| lpv.step(black_box(&m), black_box(&r)))
    });
}

/// MB-PD for SPART's 7-DOF arm (the spatial reduced model inside).
fn spatial_step(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf");
    let robot = ffsms::spatial::Robot::from_urdf_file(&path).unwrap();
    let mut law = runtime::SpatialMbPdLaw::new(
        &robot,
        &[4.0; 7],
        &[4.0; 7],
        nalgebra::Vector3::new(2.0, -1.5, 3.0),
    )
    .unwrap();
    let (q, qd) = (
        [0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2],
        [0.05, -0.04, 0.03, 0.06, -0.02, 0.07, -0.05],
    );
    let m = runtime::SpatialMeasurement {
        q: &q,
        qd: &qd,
        attitude: nalgebra::UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
    };
    let (q_d, qd_d, qdd_d) = ([0.31; 7], [0.0; 7], [0.01; 7]);
    let r = runtime::SpatialReference {
        q: &q_d,
        qd: &qd_d,
        qdd: &qdd_d,
    };
    c.bench_function("spatial_mbpd_step_n7", |b| {
        b.iter(|| law.step(black_box(&m), black_box(&r)).map(|t| t[0]))
    });
    // MB-PD/H∞ with a controller of the size designs/spatial_mbpd_hinf.ron gives (49 states,
    // 14 inputs, 7 outputs), dense: the step multiplies by the whole [A B; C D].
    let order = 49;
    let controller = lti::StateSpace::new(
        lti::Matrix::from_fn(order, order, |i, j| {
            if i == j {
                -1.0 - i as f64
            } else {
                0.01 * ((i * 7 + j * 3) % 11) as f64
            }
        }),
        lti::Matrix::from_fn(order, 14, |i, j| 0.1 * ((i + 2 * j) % 5) as f64),
        lti::Matrix::from_fn(7, order, |i, j| 0.1 * ((3 * i + j) % 7) as f64),
        lti::Matrix::from_fn(7, 14, |i, j| 0.01 * ((i + j) % 3) as f64),
    )
    .unwrap();
    let mbpd = runtime::SpatialMbPdLaw::new(
        &robot,
        &[4.0; 7],
        &[4.0; 7],
        nalgebra::Vector3::new(2.0, -1.5, 3.0),
    )
    .unwrap()
    .with_coriolis(false);
    let mut law =
        runtime::SpatialMbPdHinfLaw::new(mbpd, &controller, 1e-3, runtime::Discretisation::Tustin).unwrap();
    c.bench_function("spatial_mbpd_hinf_step_n7", |b| {
        b.iter(|| law.step(black_box(&m), black_box(&r)).map(|t| t[0]))
    });
}

criterion_group!(benches, step, spatial_step);
criterion_main!(benches);
