//! The ideal run (true plant = the controller's model, no noise, rigid, ĉ_h included):
//! computed torque tracks the trajectory, and at h_cm = 0 the base turns by the model's path
//! integral ∫ −D_q/D₀ dq (ffsms), which the simulator does not use.

mod common;

use ffsms::ReducedModel;
use sim::metrics::Metrics;
use sim::run::RunOptions;

/// Below 1e-6 rad the zero-order hold must be fine enough: at the scenario's 1 kHz the held
/// torque leaves an O(T_s) error of about 2e-5 rad (see `zoh_error_is_first_order`); at
/// 25 kHz it is 25 times smaller.
#[test]
fn ideal_mbpd_tracks_below_a_microradian() {
    let setup = common::setup();
    let file = common::controller("mbpd");
    let options = RunOptions {
        ideal: true,
        control_rate_hz: Some(25_000.0),
        ..RunOptions::default()
    };
    let m = Metrics::of(&setup.run("mbpd", &file, &options).unwrap());
    assert!(m.max_error_rad < 1e-6, "max error {:e}", m.max_error_rad);
}

/// The ideal run's residual error is the sample-and-hold effect: first order in the period.
#[test]
fn zoh_error_is_first_order() {
    let setup = common::setup();
    let file = common::controller("mbpd");
    let error = |rate: f64| {
        let options = RunOptions {
            ideal: true,
            control_rate_hz: Some(rate),
            ..RunOptions::default()
        };
        Metrics::of(&setup.run("mbpd", &file, &options).unwrap()).max_error_rad
    };
    let ratio = error(1000.0) / error(2000.0);
    assert!((ratio - 2.0).abs() < 0.1, "ratio {ratio}");
}

#[test]
fn base_turns_by_the_path_integral_at_zero_momentum() {
    let setup = common::setup();
    let file = common::controller("mbpd");
    let options = RunOptions {
        ideal: true,
        h_cm: Some(0.0),
        control_rate_hz: Some(10_000.0),
        ..RunOptions::default()
    };
    let record = setup.run("mbpd", &file, &options).unwrap();
    let params = sim::plant::parameters(&file.controller.mbpd().unwrap().model).unwrap();
    let trajectory = setup.scenario.trajectory();
    let expected = ReducedModel::new(&params)
        .unwrap()
        .base_rotation_straight(&trajectory.start(), &trajectory.end());
    let theta0 = record.final_state[ffsms::coordinate::THETA0];
    assert!((theta0 - expected).abs() < 1e-6, "{theta0} vs {expected}");
    assert!(expected.abs() > 0.1);
}
