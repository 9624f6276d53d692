//! `cargo xtask simulate CONTROLLER.ron [--scenario FILE] [--duration S] [--h-cm H] [--ideal]
//! [--seed N] [--control-rate HZ] --csv FILE`, and with a spatial scenario (one that names a
//! robot) `[--q-in Q1,…] [--q-fin Q1,…] [--h-cm HX,HY,HZ]` ([`crate::simulate_spatial`]). The
//! duration and the rate are checked (positive, finite, at most `sim::run::MAX_SAMPLES`
//! control samples) before anything is allocated, and the CSV is written to a temporary file
//! renamed into place, so a failed run leaves no CSV.

use std::path::PathBuf;

use anyhow::Context;
use formats::ControllerFile;
use sim::metrics::Metrics;
use sim::run::{RunOptions, Setup};
use sim::scenario::Scenario;

use crate::model::Numbers;

/// Arguments of `simulate`.
#[derive(clap::Args)]
pub struct Args {
    /// The controller file.
    pub(crate) controller: PathBuf,
    /// The scenario file.
    #[arg(long, default_value = "designs/scenario.ron")]
    pub(crate) scenario: PathBuf,
    /// T of the trajectory and the run (s), instead of the scenario's.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
    /// Angular momentum h_cm (N m s) of the plant and the law, instead of the scenario's: one
    /// value (planar, normal to the plane) or HX,HY,HZ in inertial axes (spatial scenario).
    #[arg(long = "h-cm", value_name = "H", allow_hyphen_values = true)]
    pub(crate) h_cm: Option<Numbers>,
    /// Spatial scenario: q_in of the quintic (rad, one per joint), instead of the scenario's.
    #[arg(long = "q-in", value_name = "Q1,…,QN", allow_hyphen_values = true)]
    pub(crate) q_in: Option<Numbers>,
    /// Spatial scenario: q_fin (rad, one per joint), instead of the scenario's.
    #[arg(long = "q-fin", value_name = "Q1,…,QN", allow_hyphen_values = true)]
    pub(crate) q_fin: Option<Numbers>,
    /// The true plant is the controller's model: no uncertainty, no noise, no panel, no slosh,
    /// ĉ_h included.
    #[arg(long)]
    pub(crate) ideal: bool,
    /// Uncertainty and noise draw: the scenario's seeds plus N (0: the scenario as written).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Control rate (Hz), instead of the scenario's.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) control_rate: Option<f64>,
    /// Where to write the time series (CSV, SI units and radians).
    #[arg(long)]
    pub(crate) csv: PathBuf,
    /// Print the metrics as JSON.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Runs the controller once and writes the CSV (atomically).
pub fn run(args: &Args) -> anyhow::Result<()> {
    let file = ControllerFile::load(&args.controller)?;
    let text = std::fs::read_to_string(&args.scenario)
        .with_context(|| format!("reading the scenario {}", args.scenario.display()))?;
    if sim::spatial::is_spatial_scenario(&text) {
        return crate::simulate_spatial::run(args, &file);
    }
    if args.q_in.is_some() || args.q_fin.is_some() {
        anyhow::bail!(
            "--q-in and --q-fin set the joint-space quintic of a spatial scenario; {} is planar, whose \
             path is (40) with the scenario's q_in_deg and q_fin_deg",
            args.scenario.display()
        );
    }
    let h_cm = match &args.h_cm {
        Some(h) => Some(
            h.exactly(
                1,
                "--h-cm",
                "a planar scenario's h_cm is one value, normal to the plane",
            )?[0],
        ),
        None => None,
    };
    let scenario = Scenario::load(&args.scenario)?;
    let setup = Setup::new(scenario).with_context(|| format!("setting up {}", args.scenario.display()))?;
    let options = RunOptions {
        duration_s: args.duration,
        h_cm,
        ideal: args.ideal,
        draw: args.seed,
        control_rate_hz: args.control_rate,
        ..RunOptions::default()
    };
    let record = setup
        .run(&file.name, &file, &options)
        .with_context(|| format!("simulating {}", args.controller.display()))?;
    let dir = match args.csv.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp = tempfile_in(&dir)?;
    sim::report::write_csv(tmp.path(), &record)?;
    tmp.persist(&args.csv)
        .with_context(|| format!("writing {}", args.csv.display()))?;
    let m = Metrics::of(&record);
    if args.json {
        let theta0 = record.final_state[ffsms::coordinate::THETA0];
        let value = serde_json::json!({
            "name": file.name,
            "kind": record.kind,
            "csv": args.csv,
            "rms_error_rad": m.rms_error_rad,
            "max_error_rad": m.max_error_rad,
            "rms_torque_nm": m.rms_torque_nm,
            "peak_torque_nm": m.peak_torque_nm,
            "step_time_us": m.step_time_median_us,
            "final_theta0_rad": theta0,
            "metrics": m,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!("controller   {} ({})", file.name, record.kind);
        println!(
            "error        RMS {:.4e} rad, max {:.4e} rad (joints {:.3e}, {:.3e})",
            m.rms_error_rad, m.max_error_rad, m.max_error_per_joint_rad[0], m.max_error_per_joint_rad[1]
        );
        println!(
            "torque       RMS {:.4} N m, peak {:.4} N m, roughness {:.3e} N m/sample",
            m.rms_torque_nm, m.peak_torque_nm, m.roughness_nm
        );
        println!(
            "step         median {:.3} µs, p99 {:.3} µs",
            m.step_time_median_us, m.step_time_p99_us
        );
        println!("written      {}", args.csv.display());
    }
    Ok(())
}

pub(crate) fn tempfile_in(dir: &std::path::Path) -> anyhow::Result<tempfile::NamedTempFile> {
    tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("creating a temporary file in {}", dir.display()))
}
