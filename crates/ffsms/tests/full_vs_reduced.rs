//! The full model with panel and slosh off against the reduced model (1).

mod common;

use common::{rel, rng, sym};
use ffsms::{FullModel, InitialConditions, Parameters, ReducedModel, coordinate};
use nalgebra::Vector2;

#[test]
fn joint_accelerations_agree_at_random_consistent_states() {
    let mut r = rng(10);
    let nominal = Parameters::nominal();
    for p in [nominal, nominal.perturbed(5, 0.2).unwrap().parameters] {
        let reduced = ReducedModel::new(&p).unwrap();
        let full = FullModel::new(&p.rigid()).unwrap();
        for _ in 0..500 {
            let q = Vector2::new(sym(&mut r, 3.2), sym(&mut r, 3.2));
            let qd = Vector2::new(sym(&mut r, 0.5), sym(&mut r, 0.5));
            let h_cm = sym(&mut r, 100.0);
            let tau = Vector2::new(sym(&mut r, 10.0), sym(&mut r, 10.0));
            let ic = InitialConditions::at_rest(sym(&mut r, 3.0), q, qd, h_cm);
            let x = full.consistent_state(&ic).unwrap();
            let coords = x.fixed_rows::<7>(0).into_owned();
            let rates = x.fixed_rows::<7>(7).into_owned();
            let a_full = full.accelerations(&coords, &rates, &tau).unwrap();
            let a_red = reduced.joint_accelerations(h_cm, &q, &qd, &tau).unwrap();
            let got = [a_full[coordinate::Q1], a_full[coordinate::Q2]];
            assert!(
                rel(&got, a_red.as_slice()) < 1e-9,
                "q = {q:?}, qd = {qd:?}, h = {h_cm}: {got:?} vs {a_red:?}"
            );
            let theta0_dot = reduced.theta0_dot(h_cm, &q, &qd);
            assert!((rates[coordinate::THETA0] - theta0_dot).abs() < 1e-12 * (1.0 + theta0_dot.abs()));
        }
    }
}

#[test]
fn consistent_state_has_the_requested_momenta_and_centre_of_mass() {
    let mut r = rng(11);
    let p = Parameters::nominal();
    for params in [p, p.rigid()] {
        let full = FullModel::new(&params).unwrap();
        let reduced = ReducedModel::new(&params).unwrap();
        for _ in 0..50 {
            let q = Vector2::new(sym(&mut r, 3.0), sym(&mut r, 3.0));
            let qd = Vector2::new(sym(&mut r, 0.5), sym(&mut r, 0.5));
            let h_cm = sym(&mut r, 50.0);
            let theta0 = sym(&mut r, 3.0);
            let x = full
                .consistent_state(&InitialConditions::at_rest(theta0, q, qd, h_cm))
                .unwrap();
            let coords = x.fixed_rows::<7>(0).into_owned();
            assert!(full.centre_of_mass(&coords).norm() < 1e-12);
            assert!(full.linear_momentum(&x).norm() < 1e-9 * full.total_mass());
            assert!((full.angular_momentum(&x) - h_cm).abs() < 1e-9);
            assert_eq!(x[coordinate::THETA0], theta0);
            assert_eq!([x[coordinate::ETA], x[7 + coordinate::S]], [0.0, 0.0]);
            if !params.panel.enabled {
                let ee = full.end_effector_position(&coords);
                let ee_red = reduced.end_effector_position(theta0, &q);
                assert!((ee - ee_red).norm() < 1e-12);
            }
        }
    }
}

#[test]
fn bad_initial_conditions_are_errors() {
    let full = FullModel::new(&Parameters::nominal()).unwrap();
    let ic = InitialConditions::at_rest(0.0, Vector2::new(f64::NAN, 0.0), Vector2::zeros(), 0.0);
    assert!(full.consistent_state(&ic).is_err());
}
