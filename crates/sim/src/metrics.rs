//! The trajectory, torque and computational-effort criteria of Section IV, from a run's
//! record: RMS and maximum joint error, RMS and peak torque, torque roughness and the
//! per-step time of the law.

use ffsms::nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::record::Record;

/// The metrics of one run. Per-joint values are in joint order (joint 1 first), one entry
/// per joint: 2 for the planar arm, N for a spatial robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// RMS of e = q_d − q over the control samples, per joint (rad).
    pub rms_error_per_joint_rad: Vec<f64>,
    /// max |e| per joint (rad).
    pub max_error_per_joint_rad: Vec<f64>,
    /// RMS of e over samples and joints, √(mean(Σᵢ eᵢ²)/N) (rad).
    pub rms_error_rad: f64,
    /// max |eᵢ| over samples and joints (rad).
    pub max_error_rad: f64,
    /// RMS torque per joint (N m).
    pub rms_torque_per_joint_nm: Vec<f64>,
    /// RMS torque over samples and joints (N m).
    pub rms_torque_nm: f64,
    /// max |τᵢ| over samples, per joint (N m).
    pub peak_torque_per_joint_nm: Vec<f64>,
    /// max |τᵢ| over samples and joints (N m).
    pub peak_torque_nm: f64,
    /// Torque roughness: RMS of τ_k − τ_{k−1} per joint (N m per sample).
    pub roughness_per_joint_nm: Vec<f64>,
    /// Torque roughness over the joints (N m per sample).
    pub roughness_nm: f64,
    /// Median wall time of one `step` call (µs).
    pub step_time_median_us: f64,
    /// 99th percentile of the wall time of one `step` call (µs).
    pub step_time_p99_us: f64,
}

/// The `p`-quantile (0 ≤ p ≤ 1) of `values` by linear interpolation between order statistics;
/// NaN for an empty slice.
pub fn quantile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let pos = p.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The worst joint of per-joint values, `(index from 0, value)`: the largest, the first of
/// equals, a NaN anywhere the worst; `(0, NaN)` for no joints, so that a requirement checked on
/// it fails (a run without values has not shown that it meets a limit).
pub fn worst_joint(per_joint: &[f64]) -> (usize, f64) {
    per_joint
        .iter()
        .copied()
        .enumerate()
        .reduce(|best, next| {
            if next.1 > best.1 || next.1.is_nan() && !best.1.is_nan() {
                next
            } else {
                best
            }
        })
        .unwrap_or((0, f64::NAN))
}

/// Combines per-joint RMS values into the RMS over the joints.
fn joint_rms(per_joint: &[f64]) -> f64 {
    if per_joint.is_empty() {
        return 0.0;
    }
    (per_joint.iter().map(|v| v * v).sum::<f64>() / per_joint.len() as f64).sqrt()
}

fn largest(per_joint: &[f64]) -> f64 {
    per_joint.iter().fold(0.0, |m, v| m.max(*v))
}

impl Metrics {
    /// The metrics of a planar record.
    pub fn of(record: &Record) -> Self {
        let pairs = |v: &[Vector2<f64>]| v.iter().map(|x| [x[0], x[1]]).collect::<Vec<_>>();
        Self::of_samples(
            &pairs(&record.errors),
            &pairs(&record.torques),
            &record.step_times_us,
        )
    }

    /// The metrics of one run's control samples, for any number of joints: the error e and
    /// the torque τ at each sample (one value per joint, as many as the first sample's error
    /// has), and the wall time of each `step`.
    pub fn of_samples<S: AsRef<[f64]>>(errors: &[S], torques: &[S], step_times_us: &[f64]) -> Self {
        let joints = errors.first().map_or(0, |e| e.as_ref().len());
        let mut samples = SampleAccumulator::new(joints);
        for (e, t) in errors.iter().zip(torques) {
            samples.push(e.as_ref(), t.as_ref());
        }
        samples.metrics(step_times_us)
    }
}

/// Running sums and maxima of the criteria over a run's control samples, per joint: the
/// metrics without keeping the samples. Each sum is accumulated in sample order, as a fold
/// over the stored samples would, so the metrics do not depend on which route computed them.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleAccumulator {
    samples: usize,
    error_squares: Vec<f64>,
    max_error: Vec<f64>,
    torque_squares: Vec<f64>,
    peak_torque: Vec<f64>,
    change_squares: Vec<f64>,
    last_torque: Vec<f64>,
}

impl SampleAccumulator {
    /// No samples yet, for `joints` joints.
    pub fn new(joints: usize) -> Self {
        Self {
            samples: 0,
            error_squares: vec![0.0; joints],
            max_error: vec![0.0; joints],
            torque_squares: vec![0.0; joints],
            peak_torque: vec![0.0; joints],
            change_squares: vec![0.0; joints],
            last_torque: vec![0.0; joints],
        }
    }

    /// Adds one control sample: the error e and the torque τ, one value per joint (values
    /// beyond the accumulator's joints are ignored).
    pub fn push(&mut self, error: &[f64], torque: &[f64]) {
        for (j, &e) in error.iter().enumerate().take(self.error_squares.len()) {
            self.error_squares[j] += e * e;
            self.max_error[j] = self.max_error[j].max(e.abs());
        }
        for (j, &t) in torque.iter().enumerate().take(self.torque_squares.len()) {
            self.torque_squares[j] += t * t;
            self.peak_torque[j] = self.peak_torque[j].max(t.abs());
            if self.samples > 0 {
                let change = t - self.last_torque[j];
                self.change_squares[j] += change * change;
            }
            self.last_torque[j] = t;
        }
        self.samples += 1;
    }

    /// The metrics of the samples so far, with the wall time of each `step` (any number; none
    /// gives NaN step-time figures). The roughness needs two samples: with fewer it has no
    /// per-joint values.
    pub fn metrics(&self, step_times_us: &[f64]) -> Metrics {
        let rms = |sums: &[f64], n: usize| -> Vec<f64> {
            sums.iter()
                .map(|s| if n == 0 { 0.0 } else { (s / n as f64).sqrt() })
                .collect()
        };
        let rms_error = rms(&self.error_squares, self.samples);
        let rms_torque = rms(&self.torque_squares, self.samples);
        let roughness = if self.samples < 2 {
            Vec::new()
        } else {
            rms(&self.change_squares, self.samples - 1)
        };
        Metrics {
            rms_error_rad: joint_rms(&rms_error),
            max_error_rad: largest(&self.max_error),
            rms_torque_nm: joint_rms(&rms_torque),
            peak_torque_nm: largest(&self.peak_torque),
            roughness_nm: joint_rms(&roughness),
            rms_error_per_joint_rad: rms_error,
            max_error_per_joint_rad: self.max_error.clone(),
            rms_torque_per_joint_nm: rms_torque,
            peak_torque_per_joint_nm: self.peak_torque.clone(),
            roughness_per_joint_nm: roughness,
            step_time_median_us: quantile(step_times_us, 0.5),
            step_time_p99_us: quantile(step_times_us, 0.99),
        }
    }
}
