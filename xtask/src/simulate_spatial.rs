//! `cargo xtask simulate CONTROLLER.ron --scenario designs/spatial_scenario.ron [--ideal]
//! [--q-in Q1,…] [--q-fin Q1,…] [--duration S] [--h-cm HX,HY,HZ] [--seed N] --csv FILE`: one
//! run of a spatial controller. The CSV is written to a temporary file renamed into place.

use std::path::PathBuf;

use anyhow::Context;
use formats::ControllerFile;
use sim::spatial::{SpatialRunOptions, SpatialScenario, SpatialSetup};

use crate::simulate::{Args, tempfile_in};

/// Runs the spatial controller `file` (read from `args.controller`) once and writes the CSV
/// (atomically).
pub fn run(args: &Args, file: &ControllerFile) -> anyhow::Result<()> {
    if args.control_rate.is_some() {
        anyhow::bail!(
            "--control-rate is not available with a spatial scenario: set control_rate_hz in {}",
            args.scenario.display()
        );
    }
    let scenario = SpatialScenario::load(&args.scenario)?;
    let setup =
        SpatialSetup::new(scenario).with_context(|| format!("setting up {}", args.scenario.display()))?;
    let n = setup.robot.dof();
    let per_joint = format!(
        "one angle in rad per joint: the scenario's robot {:?} has N = {n} joints",
        setup.robot.name
    );
    let h_cm = match &args.h_cm {
        Some(h) => {
            let v = h.exactly(3, "--h-cm", "HX,HY,HZ in N m s, inertial axes")?;
            Some([v[0], v[1], v[2]])
        }
        None => None,
    };
    let options = SpatialRunOptions {
        q_in: args
            .q_in
            .as_ref()
            .map(|q| q.exactly(n, "--q-in", &per_joint).map(<[f64]>::to_vec))
            .transpose()?,
        q_fin: args
            .q_fin
            .as_ref()
            .map(|q| q.exactly(n, "--q-fin", &per_joint).map(<[f64]>::to_vec))
            .transpose()?,
        duration_s: args.duration,
        h_cm,
        ideal: args.ideal,
        draw: args.seed,
    };
    let record = setup
        .run(&file.name, file, &options)
        .with_context(|| format!("simulating {}", args.controller.display()))?;
    let dir = match args.csv.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut tmp = tempfile_in(&dir)?;
    {
        let mut out = std::io::BufWriter::new(tmp.as_file_mut());
        record
            .write_csv(&mut out)
            .with_context(|| format!("writing {}", args.csv.display()))?;
    }
    tmp.persist(&args.csv)
        .with_context(|| format!("writing {}", args.csv.display()))?;
    let m = record.metrics();
    let last = record.rows.last();
    if args.json {
        let value = serde_json::json!({
            "name": file.name,
            "kind": record.kind,
            "csv": args.csv,
            "joints": n,
            "rms_error_rad": m.rms_error_rad,
            "max_error_rad": m.max_error_rad,
            "rms_torque_nm": m.rms_torque_nm,
            "peak_torque_nm": m.peak_torque_nm,
            "step_time_us": m.step_time_median_us,
            "final_attitude_wxyz": last.map(|r| r.quat),
            "final_base_position_m": last.map(|r| r.base),
            "metrics": m,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!("controller   {} ({}, N = {n})", file.name, record.kind);
        println!(
            "error        RMS {:.4e} rad, max {:.4e} rad (worst joint {})",
            m.rms_error_rad,
            m.max_error_rad,
            sim::metrics::worst_joint(&m.max_error_per_joint_rad).0 + 1
        );
        println!(
            "torque       RMS {:.4} N m, peak {:.4} N m, roughness {:.3e} N m/sample",
            m.rms_torque_nm, m.peak_torque_nm, m.roughness_nm
        );
        println!(
            "step         median {:.3} µs, p99 {:.3} µs",
            m.step_time_median_us, m.step_time_p99_us
        );
        if let Some(r) = last {
            let [roll, pitch, yaw] = r.roll_pitch_yaw().map(f64::to_degrees);
            println!("base         final roll {roll:.4}°, pitch {pitch:.4}°, yaw {yaw:.4}°");
        }
        println!("written      {}", args.csv.display());
    }
    Ok(())
}
