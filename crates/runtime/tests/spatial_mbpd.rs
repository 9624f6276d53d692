//! MB-PD for SPART's 7-DOF arm: on the nominal model every joint's error obeys (7)
//! exactly, and in an ideal sampled-data run on the full model (no appendages, the law's own
//! parameters and h_cm) the tracking error is first order in the control period.

use ffsms::nalgebra::{UnitQuaternion, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel, SpatialRk4,
};
use ffsms::trajectory::JointTrajectory;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime::{RuntimeError, SpatialMbPdLaw, SpatialMeasurement, SpatialReference};

fn spart() -> Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf");
    Robot::from_urdf_file(&path).unwrap()
}

const H_CM: Vector3<f64> = Vector3::new(2.0, -1.5, 3.0);

#[test]
fn on_the_nominal_model_the_error_obeys_the_pd_dynamics_exactly() {
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut plant = SpatialReducedModel::new(&robot).unwrap();
    for _ in 0..50 {
        let kp: Vec<f64> = (0..7).map(|_| rng.random_range(0.1..10.0)).collect();
        let kd: Vec<f64> = (0..7).map(|_| rng.random_range(0.1..10.0)).collect();
        let mut law = SpatialMbPdLaw::new(&robot, &kp, &kd, H_CM).unwrap();
        let mut v = |s: f64| -> Vec<f64> { (0..7).map(|_| rng.random_range(-s..s)).collect() };
        let (q, qd, q_ref, qd_ref, qdd_ref) = (v(2.0), v(0.3), v(2.0), v(0.3), v(0.5));
        let attitude = UnitQuaternion::from_euler_angles(v(1.0)[0], v(1.0)[0], v(3.0)[0]);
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
        let mut qdd = [0.0; 7];
        plant
            .joint_accelerations(&attitude, &H_CM, &q, &qd, &tau, &mut qdd)
            .unwrap();
        for k in 0..7 {
            let expected = qdd_ref[k] + kd[k] * (qd_ref[k] - qd[k]) + kp[k] * (q_ref[k] - q[k]);
            assert!(
                (qdd[k] - expected).abs() <= 1e-9 * (1.0 + expected.abs()),
                "joint {k}: {} vs {expected}",
                qdd[k]
            );
        }
    }
}

/// The largest joint error of an ideal run with torques held over `period`.
fn ideal_run_error(period: f64) -> f64 {
    let robot = spart();
    let mut plant = SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    let (kp, kd) = ([4.0; 7], [4.0; 7]);
    let mut law = SpatialMbPdLaw::new(&robot, &kp, &kd, H_CM).unwrap();
    let q_in = [0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2];
    let q_fin: Vec<f64> = q_in
        .iter()
        .enumerate()
        .map(|(k, q)| q + (20.0 + 6.0 * k as f64).to_radians())
        .collect();
    let duration = 10.0;
    let trajectory = JointTrajectory::new(&q_in, &q_fin, duration).unwrap();
    let ic = SpatialInitialConditions::at_rest(UnitQuaternion::identity(), q_in.to_vec(), vec![0.0; 7], H_CM);
    let mut x: Vec<f64> = plant.consistent_state(&ic).unwrap().iter().copied().collect();
    let mut rk = SpatialRk4::new(x.len());
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; 7], [0.0; 7], [0.0; 7]);
    let mut worst = 0.0f64;
    let samples = (duration * 1.5 / period).round() as usize;
    let substeps = 4;
    for i in 0..samples {
        let t = i as f64 * period;
        trajectory.desired_into(t, &mut q_d, &mut qd_d, &mut qdd_d);
        let q = plant.joint_angles(&x).unwrap().to_vec();
        let qd = plant.joint_rates(&x).unwrap().to_vec();
        for k in 0..7 {
            worst = worst.max((q_d[k] - q[k]).abs());
        }
        let m = SpatialMeasurement {
            q: &q,
            qd: &qd,
            attitude: plant.attitude(&x).unwrap(),
        };
        let r = SpatialReference {
            q: &q_d,
            qd: &qd_d,
            qdd: &qdd_d,
        };
        let tau = law.step(&m, &r).unwrap().to_vec();
        let mut torque = [0.0; 7];
        for s in 0..substeps {
            let h = period / substeps as f64;
            plant
                .rk4_step(
                    &mut rk,
                    &mut |_, _, out: &mut [f64]| out.copy_from_slice(&tau),
                    &mut torque,
                    t + s as f64 * h,
                    &mut x,
                    h,
                )
                .unwrap();
        }
    }
    worst
}

#[test]
fn an_ideal_run_tracks_with_an_error_first_order_in_the_control_period() {
    let coarse = ideal_run_error(0.02);
    let fine = ideal_run_error(0.01);
    eprintln!(
        "max |e|: {coarse:.3e} rad at 20 ms, {fine:.3e} rad at 10 ms, ratio {:.3}",
        coarse / fine
    );
    assert!(coarse < 1e-2, "{coarse}");
    let ratio = coarse / fine;
    assert!(
        (1.7..2.3).contains(&ratio),
        "halving the period divides the error by {ratio}, not by about 2"
    );
}

#[test]
fn bad_gains_and_inputs_are_errors() {
    let robot = spart();
    let short = SpatialMbPdLaw::new(&robot, &[1.0; 6], &[1.0; 7], H_CM).unwrap_err();
    assert_eq!(
        short,
        RuntimeError::GainCount {
            name: "K_P",
            expected: 7,
            found: 6
        }
    );
    let negative =
        SpatialMbPdLaw::new(&robot, &[1.0; 7], &[1.0, 1.0, -1.0, 1.0, 1.0, 1.0, 1.0], H_CM).unwrap_err();
    assert!(
        matches!(
            negative,
            RuntimeError::Gain {
                name: "K_D",
                index: 2,
                ..
            }
        ),
        "{negative:?}"
    );
    let nan =
        SpatialMbPdLaw::new(&robot, &[1.0; 7], &[1.0; 7], Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err();
    assert!(matches!(nan, RuntimeError::NonFinite { what: "h_cm", .. }));
    let mut law = SpatialMbPdLaw::new(&robot, &[1.0; 7], &[1.0; 7], H_CM).unwrap();
    let m = SpatialMeasurement {
        q: &[0.0; 7],
        qd: &[0.0; 7],
        attitude: UnitQuaternion::identity(),
    };
    let err = law
        .step(
            &m,
            &SpatialReference {
                q: &[0.0; 6],
                qd: &[0.0; 7],
                qdd: &[0.0; 7],
            },
        )
        .unwrap_err();
    assert!(err.to_string().contains("q_d has 6 values"), "{err}");
    let short_q = SpatialMeasurement { q: &[0.0; 5], ..m };
    assert!(
        law.step(
            &short_q,
            &SpatialReference {
                q: &[0.0; 7],
                qd: &[0.0; 7],
                qdd: &[0.0; 7]
            }
        )
        .is_err()
    );
}
