//! Halving the integration step changes the metrics by at most 1e-6 relative in the full
//! scenario (uncertainty, noise, panel and slosh) for each of the study's controllers: the
//! plant's integration error is far below anything the metrics resolve. The relative changes
//! are printed (`--nocapture`).

mod common;

use sim::metrics::Metrics;
use sim::run::RunOptions;

#[test]
fn halving_the_step_changes_the_metrics_by_at_most_1e_6_relative() {
    let setup = common::setup();
    let step = setup.scenario.file.integrator.max_step_s;
    for name in ["mbpd", "mbpd_hinf", "lpv_hinf"] {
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
            ("rms torque", a.rms_torque_nm, b.rms_torque_nm),
            ("peak torque", a.peak_torque_nm, b.peak_torque_nm),
            ("roughness", a.roughness_nm, b.roughness_nm),
        ] {
            let change = ((x - y) / x).abs();
            eprintln!("{name} {what}: {x:e} at h, {y:e} at h/2, relative change {change:.2e}");
            assert!(x > 0.0 && change <= 1e-6, "{name} {what}: {x} vs {y}");
        }
    }
}
