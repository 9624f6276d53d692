//! MB-PD/H∞ (12) for SPART's 7-DOF arm: on the nominal model every joint's error obeys (14),
//! ë + K_D ė + K_P e = u∞, with u∞ from an H∞ controller stepped separately here; without ĉ_h
//! the torque lacks exactly the model's c_h; wrong inputs are errors that leave the
//! controller's state alone.

use ffsms::nalgebra::{DVector, UnitQuaternion, Vector3};
use ffsms::spatial::{Robot, SpatialReducedModel};
use lti::{Matrix, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime::{
    DiscreteController, Discretisation, RuntimeError, SpatialMbPdHinfLaw, SpatialMbPdLaw, SpatialMeasurement,
    SpatialReference,
};

fn spart() -> Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf");
    Robot::from_urdf_file(&path).unwrap()
}

const H_CM: Vector3<f64> = Vector3::new(2.0, -1.5, 3.0);
const N: usize = 7;
const DT: f64 = 1e-3;

/// A stable 3-state controller from [e; ė] (14) to u∞ (7), random.
fn controller(rng: &mut ChaCha8Rng) -> StateSpace {
    let a = Matrix::from_fn(3, 3, |i, j| {
        if i == j {
            -1.0 - i as f64
        } else {
            0.1 * (i as f64 - j as f64)
        }
    });
    let b = Matrix::from_fn(3, 2 * N, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(N, 3, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(N, 2 * N, |_, _| rng.random_range(-0.5..0.5));
    StateSpace::new(a, b, c, d).unwrap()
}

fn random(rng: &mut ChaCha8Rng, s: f64) -> Vec<f64> {
    (0..N).map(|_| rng.random_range(-s..s)).collect()
}

#[test]
fn on_the_nominal_model_the_error_obeys_14_with_the_hinf_term() {
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut plant = SpatialReducedModel::new(&robot).unwrap();
    let kp: Vec<f64> = (0..N).map(|_| rng.random_range(0.1..5.0)).collect();
    let kd: Vec<f64> = (0..N).map(|_| rng.random_range(0.1..5.0)).collect();
    let k = controller(&mut rng);
    let mbpd = SpatialMbPdLaw::new(&robot, &kp, &kd, H_CM).unwrap();
    let mut law = SpatialMbPdHinfLaw::new(mbpd, &k, DT, Discretisation::Tustin).unwrap();
    let mut reference_k = DiscreteController::with_joints(&k, N, DT, Discretisation::Tustin).unwrap();
    for _ in 0..20 {
        let (q, qd, q_ref, qd_ref, qdd_ref) = (
            random(&mut rng, 2.0),
            random(&mut rng, 0.3),
            random(&mut rng, 2.0),
            random(&mut rng, 0.3),
            random(&mut rng, 0.5),
        );
        let attitude = UnitQuaternion::from_euler_angles(0.3, -0.2, rng.random_range(-3.0..3.0));
        let m = SpatialMeasurement {
            q: &q,
            qd: &qd,
            attitude,
        };
        let r = SpatialReference {
            q: &q_ref,
            qd: &qd_ref,
            qdd: &qdd_ref,
        };
        let tau = law.step(&m, &r).unwrap().to_vec();
        let y: Vec<f64> = (0..N)
            .map(|i| q_ref[i] - q[i])
            .chain((0..N).map(|i| qd_ref[i] - qd[i]))
            .collect();
        let u_inf = reference_k.step_slice(&y).unwrap().to_vec();
        let mut qdd = [0.0; N];
        plant
            .joint_accelerations(&attitude, &H_CM, &q, &qd, &tau, &mut qdd)
            .unwrap();
        for i in 0..N {
            let expected = qdd_ref[i] + kd[i] * (qd_ref[i] - qd[i]) + kp[i] * (q_ref[i] - q[i]) - u_inf[i];
            assert!(
                (qdd[i] - expected).abs() <= 1e-9 * (1.0 + expected.abs()),
                "joint {i}: {} vs {expected}",
                qdd[i]
            );
        }
    }
}

/// With ĉ_h = 0 (Section IV.2) the torque lacks exactly c_h, the reduced model's value.
#[test]
fn without_coriolis_the_torque_lacks_exactly_c_h() {
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut plant = SpatialReducedModel::new(&robot).unwrap();
    let (kp, kd) = ([0.5; N], [1.0; N]);
    let mut with = SpatialMbPdLaw::new(&robot, &kp, &kd, H_CM).unwrap();
    let mut without = SpatialMbPdLaw::new(&robot, &kp, &kd, H_CM)
        .unwrap()
        .with_coriolis(false);
    let (q, qd, q_ref, qd_ref, qdd_ref) = (
        random(&mut rng, 2.0),
        random(&mut rng, 0.3),
        random(&mut rng, 2.0),
        random(&mut rng, 0.3),
        random(&mut rng, 0.5),
    );
    let attitude = UnitQuaternion::from_euler_angles(0.1, 0.4, -0.7);
    let m = SpatialMeasurement {
        q: &q,
        qd: &qd,
        attitude,
    };
    let r = SpatialReference {
        q: &q_ref,
        qd: &qd_ref,
        qdd: &qdd_ref,
    };
    let full = DVector::from_column_slice(with.step(&m, &r).unwrap());
    let partial = DVector::from_column_slice(without.step(&m, &r).unwrap());
    let terms = plant.terms(&attitude, &H_CM, &q, &qd).unwrap();
    let difference = &full - &partial;
    let c_h = &terms.c_h;
    assert!(c_h.norm() > 1e-6, "h_cm and q̇ make c_h non-zero");
    assert!(
        (&difference - c_h).norm() <= 1e-12 * (1.0 + c_h.norm()),
        "{difference} vs {c_h}"
    );
}

#[test]
fn wrong_inputs_are_errors_and_leave_the_controller_state_alone() {
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let k = controller(&mut rng);
    let mbpd = SpatialMbPdLaw::new(&robot, &[1.0; N], &[1.0; N], H_CM).unwrap();
    let mut law = SpatialMbPdHinfLaw::new(mbpd, &k, DT, Discretisation::Zoh).unwrap();
    let q = random(&mut rng, 1.0);
    let m = SpatialMeasurement {
        q: &q,
        qd: &[0.0; N],
        attitude: UnitQuaternion::identity(),
    };
    let good = SpatialReference {
        q: &[0.1; N],
        qd: &[0.0; N],
        qdd: &[0.0; N],
    };
    law.step(&m, &good).unwrap();
    let state: Vec<f64> = law.controller().state().iter().copied().collect();
    let short = SpatialReference {
        qdd: &[0.0; 6],
        ..good
    };
    let err = law.step(&m, &short).unwrap_err();
    assert!(err.to_string().contains("q̈_d has 6 values"), "{err}");
    let nan = SpatialReference {
        q: &[f64::NAN; N],
        ..good
    };
    assert!(law.step(&m, &nan).is_err());
    let turned = SpatialMeasurement {
        attitude: UnitQuaternion::new_unchecked(ffsms::nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0)),
        ..m
    };
    assert!(law.step(&turned, &good).is_err(), "a non-finite attitude");
    let after: Vec<f64> = law.controller().state().iter().copied().collect();
    assert_eq!(state, after);
    // A controller of the wrong shape is refused with the shapes.
    let wrong = StateSpace::new(
        Matrix::from_fn(1, 1, |_, _| -1.0),
        Matrix::zeros(1, 4),
        Matrix::zeros(2, 1),
        Matrix::zeros(2, 4),
    )
    .unwrap();
    let mbpd = SpatialMbPdLaw::new(&robot, &[1.0; N], &[1.0; N], H_CM).unwrap();
    let e = SpatialMbPdHinfLaw::new(mbpd, &wrong, DT, Discretisation::Tustin).unwrap_err();
    assert!(
        matches!(
            e,
            RuntimeError::ControllerShape {
                expected_inputs: 14,
                expected_outputs: 7,
                found_inputs: 4,
                found_outputs: 2
            }
        ),
        "{e:?}"
    );
}
