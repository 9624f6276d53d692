//! Halving the RK4 step changes the errors (and torques) by less than 1 % in the full
//! scenario: uncertainty, noise, panel and slosh, for both laws.

mod common;

use sim::metrics::Metrics;
use sim::run::RunOptions;

#[test]
fn halving_the_step_changes_the_metrics_by_less_than_a_percent() {
    let setup = common::setup();
    let step = setup.scenario.file.integrator.max_step_s;
    for name in ["mbpd", "mbpd_hinf"] {
        let file = common::controller(name);
        let run = |max_step_s: f64| {
            let options = RunOptions {
                max_step_s: Some(max_step_s),
                ..RunOptions::default()
            };
            Metrics::of(&setup.run(name, &file, &options).unwrap())
        };
        let (a, b) = (run(step), run(step / 2.0));
        for (what, x, y) in [
            ("rms error", a.rms_error_rad, b.rms_error_rad),
            ("max error", a.max_error_rad, b.max_error_rad),
            (
                "rms error j1",
                a.rms_error_per_joint_rad[0],
                b.rms_error_per_joint_rad[0],
            ),
            (
                "rms error j2",
                a.rms_error_per_joint_rad[1],
                b.rms_error_per_joint_rad[1],
            ),
            ("rms torque", a.rms_torque_nm, b.rms_torque_nm),
        ] {
            assert!(x > 0.0 && ((x - y) / x).abs() < 0.01, "{name} {what}: {x} vs {y}");
        }
    }
}
