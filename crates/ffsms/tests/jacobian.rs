//! The generalized Jacobian against finite differences of the full model's end-effector
//! position along a momentum-consistent motion (panel and slosh off).

mod common;

use common::{rng, sym};
use ffsms::{FullModel, InitialConditions, Parameters, ReducedModel, coordinate};
use nalgebra::Vector2;

#[test]
fn end_effector_velocity_matches_finite_differences() {
    let mut r = rng(40);
    let nominal = Parameters::nominal();
    for p in [nominal, nominal.perturbed(2, 0.2).unwrap().parameters] {
        let reduced = ReducedModel::new(&p).unwrap();
        let full = FullModel::new(&p.rigid()).unwrap();
        for _ in 0..200 {
            let q = Vector2::new(sym(&mut r, 3.0), sym(&mut r, 3.0));
            let qd = Vector2::new(sym(&mut r, 0.5), sym(&mut r, 0.5));
            let h_cm = sym(&mut r, 100.0);
            let theta0 = sym(&mut r, 3.0);
            let x = full
                .consistent_state(&InitialConditions::at_rest(theta0, q, qd, h_cm))
                .unwrap();
            let coords = x.fixed_rows::<7>(0).into_owned();
            let rates = x.fixed_rows::<7>(7).into_owned();
            let eps = 1e-5;
            let fd = (full.end_effector_position(&(coords + eps * rates))
                - full.end_effector_position(&(coords - eps * rates)))
                / (2.0 * eps);
            let j = reduced.generalized_jacobian(theta0, &q);
            let v = j.jacobian * qd + j.momentum_drift * h_cm;
            assert!((v - fd).norm() < 1e-8 * (1.0 + fd.norm()), "{v:?} vs {fd:?}");
            assert_eq!(coords[coordinate::THETA0], theta0);
        }
    }
}

#[test]
fn momentum_drift_is_present_and_jacobian_regular() {
    let reduced = ReducedModel::new(&Parameters::nominal()).unwrap();
    let q = Vector2::new(0.3, 1.2);
    let j = reduced.generalized_jacobian(0.1, &q);
    assert!(j.momentum_drift.norm() > 0.0);
    // Far from singular at a generic configuration.
    assert!(j.jacobian.determinant().abs() > 0.1);
}

#[test]
fn end_effector_acceleration_matches_second_differences_of_the_full_model() {
    let mut r = rng(41);
    let p = Parameters::nominal();
    let reduced = ReducedModel::new(&p).unwrap();
    let full = FullModel::new(&p.rigid()).unwrap();
    for _ in 0..200 {
        let q = Vector2::new(sym(&mut r, 3.0), sym(&mut r, 3.0));
        let qd = Vector2::new(sym(&mut r, 0.5), sym(&mut r, 0.5));
        let h_cm = sym(&mut r, 100.0);
        let theta0 = sym(&mut r, 3.0);
        let tau = Vector2::new(sym(&mut r, 10.0), sym(&mut r, 10.0));
        let x = full
            .consistent_state(&InitialConditions::at_rest(theta0, q, qd, h_cm))
            .unwrap();
        let coords = x.fixed_rows::<7>(0).into_owned();
        let rates = x.fixed_rows::<7>(7).into_owned();
        let acc = full.accelerations(&coords, &rates, &tau).unwrap();
        // r(Q(t ± ε)) = r(Q ± ε Q̇ + ½ ε² Q̈) + O(ε³).
        let eps = 1e-4;
        let at =
            |sign: f64| full.end_effector_position(&(coords + sign * eps * rates + 0.5 * eps * eps * acc));
        let fd = (at(1.0) - 2.0 * full.end_effector_position(&coords) + at(-1.0)) / (eps * eps);
        let qdd = Vector2::new(acc[coordinate::Q1], acc[coordinate::Q2]);
        let j = reduced.generalized_jacobian(theta0, &q);
        let model = j.jacobian * qdd + reduced.end_effector_bias_acceleration(theta0, &q, &qd, h_cm);
        assert!(
            (model - fd).norm() < 1e-6 * (1.0 + fd.norm()),
            "{model:?} vs {fd:?}"
        );
    }
}
