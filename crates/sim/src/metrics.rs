//! The trajectory, torque and computational-effort criteria of Section IV, from a run's
//! record: RMS and maximum joint error, RMS and peak torque, torque roughness and the
//! per-step time of the law.

use ffsms::nalgebra::Vector2;
use serde::Serialize;

use crate::record::Record;

/// The metrics of one run. Per-joint values are `[joint 1, joint 2]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of e = q_d − q over the control samples, per joint (rad).
    pub rms_error_per_joint_rad: [f64; 2],
    /// max |e| per joint (rad).
    pub max_error_per_joint_rad: [f64; 2],
    /// RMS of e over samples and both joints, √(mean(e₁² + e₂²)/2) (rad).
    pub rms_error_rad: f64,
    /// max |eᵢ| over samples and joints (rad).
    pub max_error_rad: f64,
    /// RMS torque per joint (N m).
    pub rms_torque_per_joint_nm: [f64; 2],
    /// RMS torque over samples and both joints (N m).
    pub rms_torque_nm: f64,
    /// max |τᵢ| over samples, per joint (N m).
    pub peak_torque_per_joint_nm: [f64; 2],
    /// max |τᵢ| over samples and joints (N m).
    pub peak_torque_nm: f64,
    /// Torque roughness: RMS of τ_k − τ_{k−1} per joint (N m per sample).
    pub roughness_per_joint_nm: [f64; 2],
    /// Torque roughness over both joints (N m per sample).
    pub roughness_nm: f64,
    /// Median wall time of one `step` call (µs).
    pub step_time_median_us: f64,
    /// 99th percentile of the wall time of one `step` call (µs).
    pub step_time_p99_us: f64,
}

fn rms(values: &mut dyn Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

fn per_joint(series: &[Vector2<f64>], f: fn(&mut dyn Iterator<Item = f64>) -> f64) -> [f64; 2] {
    std::array::from_fn(|j| f(&mut series.iter().map(|v| v[j])))
}

fn max_abs(values: &mut dyn Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |m, v| m.max(v.abs()))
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

/// Combines two per-joint RMS values into the RMS over both joints.
fn joint_rms(per_joint: [f64; 2]) -> f64 {
    ((per_joint[0].powi(2) + per_joint[1].powi(2)) / 2.0).sqrt()
}

impl Metrics {
    /// The metrics of a record.
    pub fn of(record: &Record) -> Self {
        let rms_error = per_joint(&record.errors, rms);
        let max_error = per_joint(&record.errors, max_abs);
        let rms_torque = per_joint(&record.torques, rms);
        let peak = per_joint(&record.torques, max_abs);
        let changes: Vec<Vector2<f64>> = record.torques.windows(2).map(|w| w[1] - w[0]).collect();
        let roughness = per_joint(&changes, rms);
        Self {
            rms_error_per_joint_rad: rms_error,
            max_error_per_joint_rad: max_error,
            rms_error_rad: joint_rms(rms_error),
            max_error_rad: max_error[0].max(max_error[1]),
            rms_torque_per_joint_nm: rms_torque,
            rms_torque_nm: joint_rms(rms_torque),
            peak_torque_per_joint_nm: peak,
            peak_torque_nm: peak[0].max(peak[1]),
            roughness_per_joint_nm: roughness,
            roughness_nm: joint_rms(roughness),
            step_time_median_us: quantile(&record.step_times_us, 0.5),
            step_time_p99_us: quantile(&record.step_times_us, 0.99),
        }
    }
}
