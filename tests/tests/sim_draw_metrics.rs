//! A Monte Carlo draw's metrics without a record (`Setup::run_metrics`: no step timing, no
//! time series, the criteria accumulated sample by sample) equal those of the full run's record
//! (`Metrics::of`) bit for bit, for each of the study's controllers on a shortened draw.

mod common;

use sim::metrics::Metrics;
use sim::run::RunOptions;

#[test]
fn draw_metrics_equal_the_metrics_of_the_recorded_run() {
    let setup = common::setup();
    let options = RunOptions {
        duration_s: Some(5.0),
        draw: 3,
        ..RunOptions::default()
    };
    for name in ["mbpd", "mbpd_hinf", "lpv_hinf"] {
        let file = common::controller(name);
        let mut recorded = Metrics::of(&setup.run(name, &file, &options).unwrap());
        let mut streamed = setup.run_metrics(name, &file, &options).unwrap();
        assert!(streamed.step_time_median_us.is_nan() && streamed.step_time_p99_us.is_nan());
        assert!(recorded.step_time_median_us > 0.0);
        for m in [&mut recorded, &mut streamed] {
            m.step_time_median_us = 0.0;
            m.step_time_p99_us = 0.0;
        }
        assert_eq!(streamed, recorded, "{name}");
        assert_eq!(streamed.rms_error_per_joint_rad.len(), 2);
    }
}
