//! Free motion of the full model with panel and slosh on, τ = 0 and no damping: energy and
//! angular momentum, evaluated by an independent route (body velocities and a quadrature
//! along the beam, bending energy from φ″), stay constant over 100 s.

mod common;

use common::energy_and_momentum;
use ffsms::integrate::{DormandPrince, rk4};
use ffsms::{FullModel, FullState, InitialConditions, Parameters};
use nalgebra::Vector2;

fn free_motion_setup() -> (Parameters, FullModel, FullState) {
    let mut p = Parameters::nominal();
    p.slosh.damping = 0.0;
    let model = FullModel::new(&p).unwrap();
    let ic = InitialConditions {
        theta0: 0.2,
        q: Vector2::new(-15f64.to_radians(), 60f64.to_radians()),
        qd: Vector2::new(0.04, -0.03),
        h_cm: 25.0,
        panel: (0.01, -0.02),
        slosh: (0.1, 0.01),
    };
    let x0 = model.consistent_state(&ic).unwrap();
    (p, model, x0)
}

fn invariants(p: &Parameters, x: &FullState) -> (f64, f64) {
    energy_and_momentum(p, &std::array::from_fn(|i| x[i]))
}

fn assert_conserved(p: &Parameters, model: &FullModel, x0: &FullState, x1: &FullState) {
    let (e0, h0) = invariants(p, x0);
    let (e1, h1) = invariants(p, x1);
    assert!(
        (model.energy(x0) / e0 - 1.0).abs() < 1e-12,
        "{} vs {e0}",
        model.energy(x0)
    );
    assert!(
        (model.angular_momentum(x0) / h0 - 1.0).abs() < 1e-12,
        "{} vs {h0}",
        model.angular_momentum(x0)
    );
    assert!((h0 / 25.0 - 1.0).abs() < 1e-12);
    assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} -> {e1}");
    assert!(((h1 - h0) / h0).abs() < 1e-9, "momentum {h0} -> {h1}");
    let p_scale = model.total_mass() * 0.1;
    assert!(model.linear_momentum(x1).norm() < 1e-9 * p_scale);
    // The motion is not trivial: the panel and the slosh mass moved.
    assert!((x1 - x0).norm() > 1e-3);
}

#[test]
fn energy_and_angular_momentum_are_conserved_rk4() {
    let (p, model, x0) = free_motion_setup();
    let tau = Vector2::zeros();
    let mut f = |_t: f64, x: &FullState| model.state_derivative(x, &tau);
    let x1 = rk4(&mut f, 0.0, &x0, 100.0, 200_000).unwrap();
    assert_conserved(&p, &model, &x0, &x1);
}

#[test]
fn energy_and_angular_momentum_are_conserved_dormand_prince() {
    let (p, model, x0) = free_motion_setup();
    let tau = Vector2::zeros();
    let mut f = |_t: f64, x: &FullState| model.state_derivative(x, &tau);
    let (x1, _) = DormandPrince::new(1e-13, 1e-15)
        .integrate(&mut f, 0.0, &x0, 100.0)
        .unwrap();
    assert_conserved(&p, &model, &x0, &x1);
}

#[test]
fn slosh_damping_dissipates_energy_and_keeps_momentum() {
    let (mut p, _, _) = free_motion_setup();
    p.slosh.damping = 5.0;
    let model = FullModel::new(&p).unwrap();
    let ic = InitialConditions {
        theta0: 0.0,
        q: Vector2::new(0.3, 0.9),
        qd: Vector2::zeros(),
        h_cm: 10.0,
        panel: (0.0, 0.0),
        slosh: (0.2, 0.0),
    };
    let x0 = model.consistent_state(&ic).unwrap();
    let tau = Vector2::zeros();
    let mut f = |_t: f64, x: &FullState| model.state_derivative(x, &tau);
    let x1 = rk4(&mut f, 0.0, &x0, 20.0, 20_000).unwrap();
    assert!(model.energy(&x1) < 0.99 * model.energy(&x0));
    assert!((model.angular_momentum(&x1) / 10.0 - 1.0).abs() < 1e-9);
}
