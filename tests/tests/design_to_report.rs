//! End to end through the libraries: the repository's designs → controller files → the study
//! on a short scenario → `reports/<run>/`, with the metrics checked against expectations
//! computed here independently: the torque the nominal rigid model needs along the
//! trajectory (from ffsms alone), and the errors recomputed from the written CSV files.

use std::path::{Path, PathBuf};

use ffsms::nalgebra::Vector2;
use ffsms::{Parameters, ReducedModel};
use sim::metrics::Metrics;
use sim::run::{RunOptions, Setup};
use sim::scenario::Scenario;

const DURATION: f64 = 10.0;

fn repo_designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs")
}

/// The repository's scenario and designs in `dir`, the scenario shortened to 10 s.
fn workspace(dir: &Path) -> PathBuf {
    for f in ["mbpd.ron", "mbpd_hinf.ron", "lpv_hinf.ron", "plant.ron"] {
        std::fs::copy(repo_designs().join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(repo_designs().join("scenario.ron")).unwrap();
    assert!(text.contains("duration_s: 60.0,"));
    let path = dir.join("scenario.ron");
    std::fs::write(
        &path,
        text.replace("duration_s: 60.0,", &format!("duration_s: {DURATION},")),
    )
    .unwrap();
    path
}

/// RMS over both joints of τ_d = H(q_d) q̈_d + c_h + g_h along (40)–(41), the paper's nominal
/// model at h_cm = 0.5 N m s, sampled at 1 kHz.
fn nominal_rms_torque() -> f64 {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let (q_in, q_fin) = (
        Vector2::new(-15f64.to_radians(), 60f64.to_radians()),
        Vector2::new(80f64.to_radians(), 100f64.to_radians()),
    );
    let n = (DURATION * 1000.0) as usize;
    let sum: f64 = (0..=n)
        .map(|k| {
            let x = k as f64 / n as f64;
            let (s, sd, sdd) = (
                10.0 * x.powi(3) - 15.0 * x.powi(4) + 6.0 * x.powi(5),
                (30.0 * x * x - 60.0 * x.powi(3) + 30.0 * x.powi(4)) / DURATION,
                (60.0 * x - 180.0 * x * x + 120.0 * x.powi(3)) / DURATION.powi(2),
            );
            let (q, qd, qdd) = (
                q_in + s * (q_fin - q_in),
                sd * (q_fin - q_in),
                sdd * (q_fin - q_in),
            );
            let t = model.terms(0.5, &q, &qd);
            (t.h * qdd + t.c_h + t.g_h).norm_squared()
        })
        .sum();
    (sum / (2.0 * (n + 1) as f64)).sqrt()
}

/// RMS over both joints and max |e| of the e1, e2 columns of a CSV file.
fn csv_errors(path: &Path) -> (f64, f64, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "t",
        "q1",
        "q2",
        "q1_ref",
        "q2_ref",
        "tau1",
        "tau2",
        "theta0",
        "x0",
        "y0",
        "panel_eta",
        "slosh_s",
    ] {
        assert!(header.contains(&col), "{col} missing from {header:?}");
    }
    let idx = |c: &str| header.iter().position(|h| *h == c).unwrap();
    let (e1, e2, q1, r1) = (idx("e1"), idx("e2"), idx("q1"), idx("q1_ref"));
    let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0);
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!((v[r1] - v[q1] - v[e1]).abs() < 1e-12);
        sum += v[e1] * v[e1] + v[e2] * v[e2];
        max = max.max(v[e1].abs()).max(v[e2].abs());
        n += 1;
    }
    ((sum / (2 * n) as f64).sqrt(), max, n)
}

#[test]
fn designs_to_controllers_to_report() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = workspace(tmp.path());
    let controllers_dir = tmp.path().join("controllers");
    let reports = tmp.path().join("reports");
    let setup = Setup::new(Scenario::load(&scenario).unwrap()).unwrap();

    // The study reads controller files; it does not synthesise missing ones.
    let err =
        sim::study::controllers(&setup, &controllers_dir, &formats::Toolchain::new("", "")).unwrap_err();
    assert!(err.to_string().contains("no controller file"), "{err}");
    for reference in &setup.scenario.file.designs {
        let design = formats::Design::load(&setup.scenario.resolve(reference)).unwrap();
        let file = synth::pipeline::synthesize_design(&design, &formats::Toolchain::new("", "")).unwrap();
        file.write(&controllers_dir).unwrap();
    }
    let controllers =
        sim::study::controllers(&setup, &controllers_dir, &formats::Toolchain::new("", "")).unwrap();
    assert!(controllers.iter().all(|c| c.controller_path.exists()));
    let names: Vec<&str> = controllers.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["mbpd", "mbpd_hinf", "lpv_hinf"]);

    // The ideal MB-PD run needs exactly the nominal torque and tracks but for the hold error
    // (about 2e-5 rad at 20 kHz on this fast 10 s motion).
    let ideal = Metrics::of(
        &setup
            .run(
                "mbpd",
                &controllers[0].file,
                &RunOptions {
                    ideal: true,
                    control_rate_hz: Some(20_000.0),
                    ..RunOptions::default()
                },
            )
            .unwrap(),
    );
    let expected_torque = nominal_rms_torque();
    assert!(
        (ideal.rms_torque_nm / expected_torque - 1.0).abs() < 1e-3,
        "{} vs {expected_torque}",
        ideal.rms_torque_nm
    );
    assert!(ideal.max_error_rad < 1e-4, "{}", ideal.max_error_rad);

    let study = sim::study::run(setup, controllers, 0, &|| {}).unwrap();
    let dir = sim::report::write(&study, &reports).unwrap();
    assert_eq!(dir, reports.join("run-0001"));
    let leftovers = std::fs::read_dir(&reports).unwrap().count();
    assert_eq!(leftovers, 1, "only the finished run is in reports/");
    for f in [
        "report.md",
        "mbpd.csv",
        "mbpd_hinf.csv",
        "lpv_hinf.csv",
        "fig3a_joint_angles.svg",
        "fig3b_torques.svg",
        "fig4_errors.svg",
        "base_attitude.svg",
        "appendages.svg",
    ] {
        assert!(dir.join(f).metadata().unwrap().len() > 0, "{f}");
    }
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("Table III") && report.contains("7.25") && report.contains("Table IV"));
    assert!(
        report.contains("PSM") && report.contains("33 LMIs"),
        "the LPV section is missing"
    );

    for o in &study.outcomes {
        let m = &o.metrics;
        // The CSV (50 Hz) sees the same errors as the metrics (1 kHz).
        let (rms, max, rows) = csv_errors(&dir.join(format!("{}.csv", o.controller.name)));
        assert_eq!(rows, (DURATION * 50.0) as usize + 1);
        assert!(
            (rms / m.rms_error_rad - 1.0).abs() < 0.05,
            "{}: {rms} vs {}",
            o.controller.name,
            m.rms_error_rad
        );
        assert!(max <= m.max_error_rad * (1.0 + 1e-12) && max > 0.9 * m.max_error_rad);
        if o.controller.file.controller.kind_name() == "lpv_hinf" {
            // Certified for the nominal quasi-LPV model inside its θ box (designed along the
            // 60 s motion); on this 6× faster motion ρ leaves the box, and with ±20 % parameters,
            // panel and slosh the loop is not robust: only finite metrics are asserted.
            assert!(m.rms_torque_nm.is_finite() && m.rms_error_rad.is_finite());
            continue;
        }
        // Under ±20 % parameters, the unknown panel and fuel, the torque stays near what the
        // nominal motion needs, and a real arm is never tracked exactly.
        assert!(
            (m.rms_torque_nm / expected_torque - 1.0).abs() < 0.5,
            "{}",
            m.rms_torque_nm
        );
        assert!(m.rms_error_rad > 10.0 * ideal.rms_error_rad);
        assert!(m.step_time_median_us > 0.0 && m.step_time_p99_us >= m.step_time_median_us);
    }
}
