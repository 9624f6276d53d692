//! What a run records: every control sample's joint error, torque and step time (for the
//! metrics) and a decimated time series of the whole state (for CSV files and plots).

use std::io::Write;

use ffsms::nalgebra::Vector2;
use ffsms::{FullState, coordinate, full::COORDINATES};

use crate::trajectory::Desired;

/// One recorded instant (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Time (s).
    pub t: f64,
    /// True joint angles (rad).
    pub q: Vector2<f64>,
    /// Desired joint angles q_d (40) (rad).
    pub q_ref: Vector2<f64>,
    /// True joint rates (rad/s).
    pub qd: Vector2<f64>,
    /// Desired joint rates (rad/s).
    pub qd_ref: Vector2<f64>,
    /// Torque commanded at this sample and held to the next (N m).
    pub tau: Vector2<f64>,
    /// Base attitude θ₀ (rad).
    pub theta0: f64,
    /// Base rate θ̇₀ (rad/s).
    pub theta0_dot: f64,
    /// Base centre of mass (m).
    pub base: Vector2<f64>,
    /// Panel modal amplitude η (m); the tip deflects by 2η.
    pub panel_eta: f64,
    /// Slosh displacement s (m).
    pub slosh_s: f64,
    /// Kinetic plus elastic energy (J).
    pub energy: f64,
}

impl Row {
    /// The row for state `x` at time `t`.
    pub fn new(t: f64, x: &FullState, desired: &Desired, tau: &Vector2<f64>, energy: f64) -> Self {
        let v = |i: usize| x[COORDINATES + i];
        Self {
            t,
            q: Vector2::new(x[coordinate::Q1], x[coordinate::Q2]),
            q_ref: desired.q,
            qd: Vector2::new(v(coordinate::Q1), v(coordinate::Q2)),
            qd_ref: desired.qd,
            tau: *tau,
            theta0: x[coordinate::THETA0],
            theta0_dot: v(coordinate::THETA0),
            base: Vector2::new(x[coordinate::X0], x[coordinate::Y0]),
            panel_eta: x[coordinate::ETA],
            slosh_s: x[coordinate::S],
            energy,
        }
    }
}

/// The CSV header of [`Record::write_csv`].
pub const CSV_HEADER: &str = "t,q1,q2,q1_ref,q2_ref,qd1,qd2,qd1_ref,qd2_ref,tau1,tau2,e1,e2,theta0,theta0_dot,\
                              x0,y0,panel_eta,panel_tip,slosh_s,energy";

/// A run's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The controller's name (its design file's stem).
    pub name: String,
    /// The law's kind.
    pub kind: &'static str,
    /// e = q_d − q (true q) at every control sample (rad).
    pub errors: Vec<Vector2<f64>>,
    /// τ at every control sample (N m).
    pub torques: Vec<Vector2<f64>>,
    /// Wall time of every `step` call (µs).
    pub step_times_us: Vec<f64>,
    /// The decimated time series.
    pub rows: Vec<Row>,
    /// The state at the end of the run.
    pub final_state: FullState,
}

impl Record {
    /// An empty record with room for `samples` control samples and `rows` rows.
    pub fn with_capacity(name: &str, kind: &'static str, samples: usize, rows: usize) -> Self {
        Self {
            name: name.into(),
            kind,
            errors: Vec::with_capacity(samples),
            torques: Vec::with_capacity(samples),
            step_times_us: Vec::with_capacity(samples),
            rows: Vec::with_capacity(rows),
            final_state: FullState::zeros(),
        }
    }

    /// Adds one control sample.
    pub fn push_sample(&mut self, error: Vector2<f64>, tau: Vector2<f64>, step_time_us: f64) {
        self.errors.push(error);
        self.torques.push(tau);
        self.step_times_us.push(step_time_us);
    }

    /// Adds one row of the time series.
    pub fn push_row(&mut self, row: Row) {
        self.rows.push(row);
    }

    /// Sets the final state.
    pub fn set_final_state(&mut self, x: FullState) {
        self.final_state = x;
    }

    /// Writes the time series as CSV with the header [`CSV_HEADER`].
    pub fn write_csv(&self, out: &mut impl Write) -> std::io::Result<()> {
        writeln!(out, "{CSV_HEADER}")?;
        for r in &self.rows {
            let e = r.q_ref - r.q;
            let values = [
                r.t,
                r.q[0],
                r.q[1],
                r.q_ref[0],
                r.q_ref[1],
                r.qd[0],
                r.qd[1],
                r.qd_ref[0],
                r.qd_ref[1],
                r.tau[0],
                r.tau[1],
                e[0],
                e[1],
                r.theta0,
                r.theta0_dot,
                r.base[0],
                r.base[1],
                r.panel_eta,
                2.0 * r.panel_eta,
                r.slosh_s,
                r.energy,
            ];
            let line: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
            writeln!(out, "{}", line.join(","))?;
        }
        Ok(())
    }
}
