//! What a spatial run records: every control sample's joint errors, torques and step time
//! (for the metrics) and a decimated time series (for CSV files and plots).

use std::io::Write;

use ffsms::nalgebra::{UnitQuaternion, Vector3};

use crate::metrics::Metrics;

/// One recorded instant (SI units, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialRow {
    /// Time (s).
    pub t: f64,
    /// True joint angles (rad).
    pub q: Vec<f64>,
    /// Desired joint angles (rad).
    pub q_ref: Vec<f64>,
    /// Torque commanded at this sample and held to the next (N m).
    pub tau: Vec<f64>,
    /// Base attitude quaternion (w, x, y, z), base → inertial.
    pub quat: [f64; 4],
    /// Base origin in inertial axes (m).
    pub base: [f64; 3],
    /// Panel modal amplitude η.
    pub panel_eta: f64,
    /// Slosh displacement s (m).
    pub slosh_s: f64,
}

impl SpatialRow {
    /// The row at time `t`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        t: f64,
        q: &[f64],
        q_ref: &[f64],
        tau: &[f64],
        attitude: &UnitQuaternion<f64>,
        base: &Vector3<f64>,
        panel_eta: f64,
        slosh_s: f64,
    ) -> Self {
        let a = attitude.quaternion();
        Self {
            t,
            q: q.to_vec(),
            q_ref: q_ref.to_vec(),
            tau: tau.to_vec(),
            quat: [a.w, a.i, a.j, a.k],
            base: [base.x, base.y, base.z],
            panel_eta,
            slosh_s,
        }
    }

    /// Roll, pitch and yaw of the base attitude (rad, the x-y-z Euler angles of nalgebra's
    /// `euler_angles`).
    pub fn roll_pitch_yaw(&self) -> [f64; 3] {
        let [w, x, y, z] = self.quat;
        let (r, p, yaw) =
            UnitQuaternion::from_quaternion(ffsms::nalgebra::Quaternion::new(w, x, y, z)).euler_angles();
        [r, p, yaw]
    }
}

/// The record of one spatial run.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialRecord {
    /// The controller's name.
    pub name: String,
    /// The law's kind.
    pub kind: &'static str,
    /// N.
    pub joints: usize,
    /// e = q_d − q at every control sample, N values per sample, sample after sample.
    pub errors: Vec<f64>,
    /// τ at every control sample, laid out as `errors`.
    pub torques: Vec<f64>,
    /// Wall time of each `step` (µs).
    pub step_times_us: Vec<f64>,
    /// The decimated time series.
    pub rows: Vec<SpatialRow>,
    /// The final state of the full model.
    pub final_state: Vec<f64>,
}

impl SpatialRecord {
    /// An empty record for `samples` control samples and `rows` recorded instants.
    pub fn with_capacity(name: &str, kind: &'static str, joints: usize, samples: usize, rows: usize) -> Self {
        Self {
            name: name.into(),
            kind,
            joints,
            errors: Vec::with_capacity(samples * joints),
            torques: Vec::with_capacity(samples * joints),
            step_times_us: Vec::with_capacity(samples),
            rows: Vec::with_capacity(rows),
            final_state: Vec::new(),
        }
    }

    /// One control sample.
    pub fn push_sample(&mut self, error: impl Iterator<Item = f64>, tau: &[f64], step_time_us: f64) {
        self.errors.extend(error);
        self.torques.extend_from_slice(tau);
        self.step_times_us.push(step_time_us);
    }

    /// One recorded instant.
    pub fn push_row(&mut self, row: SpatialRow) {
        self.rows.push(row);
    }

    /// The metrics of the run (the planar study's, over N joints).
    pub fn metrics(&self) -> Metrics {
        let n = self.joints.max(1);
        let errors: Vec<&[f64]> = self.errors.chunks(n).collect();
        let torques: Vec<&[f64]> = self.torques.chunks(n).collect();
        Metrics::of_samples(&errors, &torques, &self.step_times_us)
    }

    /// The CSV header: `t, q1..qN, q1_ref..qN_ref, tau1..tauN, quat_w, quat_x, quat_y, quat_z,
    /// x0, y0, z0`, then `e1..eN, panel_eta, slosh_s`.
    pub fn csv_header(&self) -> String {
        let n = self.joints;
        let mut names = vec!["t".to_string()];
        names.extend((1..=n).map(|k| format!("q{k}")));
        names.extend((1..=n).map(|k| format!("q{k}_ref")));
        names.extend((1..=n).map(|k| format!("tau{k}")));
        names.extend(["quat_w", "quat_x", "quat_y", "quat_z", "x0", "y0", "z0"].map(String::from));
        names.extend((1..=n).map(|k| format!("e{k}")));
        names.extend(["panel_eta", "slosh_s"].map(String::from));
        names.join(",")
    }

    /// Writes the time series as CSV with [`SpatialRecord::csv_header`].
    pub fn write_csv(&self, out: &mut impl Write) -> std::io::Result<()> {
        writeln!(out, "{}", self.csv_header())?;
        for r in &self.rows {
            let mut values = vec![r.t];
            values.extend(&r.q);
            values.extend(&r.q_ref);
            values.extend(&r.tau);
            values.extend(r.quat);
            values.extend(r.base);
            values.extend(r.q_ref.iter().zip(&r.q).map(|(d, q)| d - q));
            values.extend([r.panel_eta, r.slosh_s]);
            let line: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
            writeln!(out, "{}", line.join(","))?;
        }
        Ok(())
    }
}
