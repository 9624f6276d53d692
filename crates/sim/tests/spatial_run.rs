//! One spatial run (`sim::spatial`): the ideal MB-PD run tracks with an error first order in
//! the control period; the true plant keeps the angular momentum the run starts with (the
//! full model's own balance, a different route from the run's bookkeeping); the CSV has the
//! contract's columns; the perturbation stays within the spread; bad scenarios say what is
//! wrong.

use std::path::{Path, PathBuf};

use ffsms::nalgebra::Vector3;
use ffsms::spatial::{Robot, SpatialFullModel};
use formats::controller_file::SpatialMbPdController;
use formats::{ControlSpace, ControllerFile, ControllerKind, FORMAT, MbPdDesign, Toolchain};
use sim::spatial::plant::{SpatialVariation, true_plant};
use sim::spatial::{SpatialRunOptions, SpatialScenario, SpatialSetup, is_spatial_scenario};

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

/// The spatial scenario in `dir` with `edit` applied, its robot and appendages referred to
/// by absolute paths.
fn scenario_in(dir: &Path, edit: &dyn Fn(String) -> String) -> PathBuf {
    let d = designs();
    let text = std::fs::read_to_string(d.join("spatial_scenario.ron"))
        .unwrap()
        .replace(
            "\"spart_7dof.urdf\"",
            &format!("{:?}", d.join("spart_7dof.urdf").display().to_string()),
        )
        .replace(
            "\"spart_7dof_appendages.ron\"",
            &format!("{:?}", d.join("spart_7dof_appendages.ron").display().to_string()),
        );
    let path = dir.join("scenario.ron");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn setup(path: &Path) -> SpatialSetup {
    SpatialSetup::new(SpatialScenario::load(path).unwrap()).unwrap()
}

/// An MB-PD controller file for `robot` with K_P = K_D = 4 I (a fast loop, so that the
/// sampling error dominates).
fn mbpd_file(robot: &Robot) -> ControllerFile {
    let n = robot.dof();
    ControllerFile {
        format: FORMAT.into(),
        name: "pd".into(),
        design_hash: String::new(),
        toolchain: Toolchain::new("", "test"),
        synthesis_time_s: 0.0,
        controller: ControllerKind::SpatialMbPd(Box::new(SpatialMbPdController {
            design: MbPdDesign {
                kp: vec![4.0; n],
                kd: vec![4.0; n],
                omega_panel: 1.0,
                omega_slosh: 1.0,
                omega_res: 1.0,
                omega_h: 0.5,
                zeta: 1.0,
                bandwidth_ratio: 2.0,
                model_coriolis: true,
                space: ControlSpace::Joint,
                notes: Vec::new(),
            },
            robot: robot.clone(),
            appendages: Default::default(),
        })),
    }
}

fn ideal_max_error(rate_hz: f64) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario_in(dir.path(), &|t| {
        t.replace(
            "control_rate_hz: 1000.0",
            &format!("control_rate_hz: {rate_hz:?}"),
        )
        .replace("max_step_s: 0.001", &format!("max_step_s: {:?}", 0.25 / rate_hz))
    });
    let setup = setup(&path);
    let options = SpatialRunOptions {
        ideal: true,
        duration_s: Some(10.0),
        ..SpatialRunOptions::default()
    };
    let record = setup.run("pd", &mbpd_file(&setup.robot), &options).unwrap();
    record.metrics().max_error_rad
}

#[test]
fn an_ideal_mbpd_run_tracks_with_an_error_first_order_in_the_control_period() {
    let coarse = ideal_max_error(50.0);
    let fine = ideal_max_error(100.0);
    let ratio = coarse / fine;
    println!("ideal MB-PD: max error {coarse:.3e} rad at 50 Hz, {fine:.3e} rad at 100 Hz, ratio {ratio:.3}");
    assert!(fine < 1e-3, "{fine}");
    assert!((1.7..2.3).contains(&ratio), "{coarse} / {fine} = {ratio}");
}

#[test]
fn the_true_plant_keeps_the_angular_momentum_the_run_starts_with() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario_in(dir.path(), &|t| t);
    let setup = setup(&path);
    let options = SpatialRunOptions {
        duration_s: Some(5.0),
        draw: 3,
        ..SpatialRunOptions::default()
    };
    let record = setup.run("pd", &mbpd_file(&setup.robot), &options).unwrap();
    let f = &setup.scenario.file;
    let variation = SpatialVariation {
        spread: f.uncertainty.spread,
        seed: f.uncertainty.seed + 3,
        panel: f.panel,
        slosh: f.slosh,
    };
    let (robot, appendages) = true_plant(&setup.robot, &setup.appendages, &variation);
    let mut plant = SpatialFullModel::new(&robot, &appendages).unwrap();
    let (_, angular) = plant.momentum(&record.final_state).unwrap();
    let h = Vector3::from(f.h_cm);
    assert!((angular - h).norm() < 1e-8 * (1.0 + h.norm()), "{angular} vs {h}");
}

#[test]
fn the_csv_has_the_contract_columns_and_unit_quaternions() {
    let dir = tempfile::tempdir().unwrap();
    let setup = setup(&scenario_in(dir.path(), &|t| t));
    let options = SpatialRunOptions {
        duration_s: Some(1.0),
        ..SpatialRunOptions::default()
    };
    let record = setup.run("pd", &mbpd_file(&setup.robot), &options).unwrap();
    let mut csv = Vec::new();
    record.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut expected = vec!["t".to_string()];
    for group in ["q{}", "q{}_ref", "tau{}"] {
        expected.extend((1..=7).map(|k| group.replace("{}", &k.to_string())));
    }
    expected.extend(["quat_w", "quat_x", "quat_y", "quat_z", "x0", "y0", "z0"].map(String::from));
    assert_eq!(
        &header[..expected.len()],
        expected.iter().map(String::as_str).collect::<Vec<_>>()
    );
    let mut rows = 0;
    for line in lines {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), header.len());
        let quat = &values[22..26];
        let norm = quat.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-12, "{norm}");
        rows += 1;
    }
    assert_eq!(rows, 51, "1 s at 50 Hz, both ends");
}

#[test]
fn the_perturbation_stays_within_the_spread() {
    let dir = tempfile::tempdir().unwrap();
    let setup = setup(&scenario_in(dir.path(), &|t| t));
    let vary = |spread: f64, seed: u64, panel: bool| {
        true_plant(
            &setup.robot,
            &setup.appendages,
            &SpatialVariation {
                spread,
                seed,
                panel,
                slosh: true,
            },
        )
    };
    let (same, same_appendages) = vary(0.0, 1, true);
    assert_eq!(same, setup.robot);
    assert_eq!(same_appendages, setup.appendages);
    let (a, appendages) = vary(0.2, 1, false);
    assert!(appendages.panel.is_none() && appendages.slosh.is_some());
    let within = |value: f64, nominal: f64| {
        let ratio = value / nominal;
        assert!((0.8..=1.2).contains(&ratio), "{value} / {nominal} = {ratio}");
        ratio
    };
    let mut ratios = Vec::new();
    let bodies = std::iter::once((&a.base, &setup.robot.base)).chain(
        a.joints
            .iter()
            .zip(&setup.robot.joints)
            .map(|(t, n)| (&t.inertia, &n.inertia)),
    );
    for (body, nominal) in bodies {
        ratios.push(within(body.mass, nominal.mass));
        // The inertia tensor is scaled as a whole: every entry by one factor.
        let factor = within(body.inertia[0][0], nominal.inertia[0][0]);
        for (row, nominal_row) in body.inertia.iter().zip(&nominal.inertia) {
            for (v, n) in row.iter().zip(nominal_row) {
                assert!(
                    (v - factor * n).abs() <= 1e-12 * n.abs().max(1e-12),
                    "{v} vs {factor} × {n}"
                );
            }
        }
        ratios.push(factor);
        if let Some(k) = (0..3).find(|&k| nominal.com[k] != 0.0) {
            ratios.push(within(body.com[k], nominal.com[k]));
        }
    }
    let (slosh, nominal_slosh) = (appendages.slosh.unwrap(), setup.appendages.slosh.unwrap());
    ratios.push(within(slosh.mass, nominal_slosh.mass));
    ratios.push(within(slosh.stiffness, nominal_slosh.stiffness));
    // Independent factors: they spread over the interval rather than repeat one value.
    let (lo, hi) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), r| (l.min(*r), h.max(*r)));
    assert!(hi - lo > 0.2, "{ratios:?}");
    let (b, _) = vary(0.2, 2, false);
    assert_ne!(a, b, "another seed, another plant");
}

#[test]
fn bad_spatial_scenarios_say_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let short = scenario_in(dir.path(), &|t| {
        t.replace(
            "q_in_rad: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
            "q_in_rad: [0.0, 0.0]",
        )
    });
    let e = SpatialSetup::new(SpatialScenario::load(&short).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("q_in_rad") && e.contains("N = 7"), "{e}");
    let noisy = scenario_in(dir.path(), &|t| {
        t.replace("attitude_std_rad: 5e-5", "attitude_std_rad: -1.0")
    });
    let e = SpatialScenario::load(&noisy).unwrap_err().to_string();
    assert!(e.contains("noise.attitude_std_rad"), "{e}");
    let planar = std::fs::read_to_string(designs().join("scenario.ron")).unwrap();
    assert!(!is_spatial_scenario(&planar));
    let spatial = std::fs::read_to_string(designs().join("spatial_scenario.ron")).unwrap();
    assert!(is_spatial_scenario(&spatial));
}
