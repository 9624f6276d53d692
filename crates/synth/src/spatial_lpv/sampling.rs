//! Step 1 of PSM on the spatial arm: ρ along the desired trajectory (40)–(41).
//!
//! The ideal closed loop tracks q_d exactly, so the attitude it sees is the one the
//! momentum imposes along q_d: Ṙ = [ω₀]× R with ω₀(R, h_cm, q_d, q̇_d) from the reduced
//! model (inertial axes), integrated from the identity by RK4 on the quaternion,
//! q̇uat = ½ (0, ω₀) ⊗ quat, renormalised after each step of at most [`MAX_ATTITUDE_STEP`].

use ffsms::ModelError;
use ffsms::nalgebra::{Quaternion, UnitQuaternion, Vector3};
use ffsms::trajectory::JointTrajectory;

use super::factorisation::{Factorisation, SpatialQuasiLpv};

/// The largest RK4 step (s) of the attitude integration.
pub const MAX_ATTITUDE_STEP: f64 = 0.05;

/// A component whose spread over the samples is at most this, relative to the largest |ρ|
/// of its block (position or velocity) over the samples, is rounding noise about a constant.
pub const CONSTANT_TOLERANCE: f64 = 1e-10;

/// The samples of the factorisation along a trajectory.
#[derive(Debug, Clone)]
pub struct TrajectorySamples {
    /// The sample times t_k = T k / (samples − 1).
    pub times: Vec<f64>,
    /// The base attitude at each sample.
    pub attitudes: Vec<UnitQuaternion<f64>>,
    /// ρ at each sample ([`Factorisation::rho`]), with rounding noise about a constant
    /// replaced by the constant ([`CONSTANT_TOLERANCE`]).
    pub rho: Vec<Vec<f64>>,
    /// The largest relative residual of the factorisation over the samples:
    /// |[Ρ_pos Ρ_vel] x + r + H⁻¹ (c_h + g_h)| / max(|H⁻¹ (c_h + g_h)|, |r|).
    pub residual: f64,
    /// Components identically zero over the samples.
    pub zero: Vec<usize>,
    /// Components constant over the samples (the zero ones included).
    pub constant: Vec<usize>,
}

/// ω₀ at `attitude` on the desired state at t.
fn omega(
    lpv: &mut SpatialQuasiLpv,
    trajectory: &JointTrajectory,
    attitude: &UnitQuaternion<f64>,
    t: f64,
    buffers: &mut [Vec<f64>; 3],
) -> Result<Vector3<f64>, ModelError> {
    let h_cm = lpv.h_cm();
    let [q, qd, qdd] = buffers;
    trajectory.desired_into(t, q, qd, qdd);
    Ok(lpv.model_mut().terms(attitude, &h_cm, q, qd)?.omega0)
}

/// The quaternion rate ½ (0, ω) ⊗ quat.
fn rate(omega: &Vector3<f64>, quat: &Quaternion<f64>) -> Quaternion<f64> {
    Quaternion::from_imag(*omega) * quat * 0.5
}

/// One RK4 step of the attitude from t to t + h along the trajectory.
fn attitude_step(
    lpv: &mut SpatialQuasiLpv,
    trajectory: &JointTrajectory,
    attitude: &UnitQuaternion<f64>,
    t: f64,
    h: f64,
    buffers: &mut [Vec<f64>; 3],
) -> Result<UnitQuaternion<f64>, ModelError> {
    let normal = |q: Quaternion<f64>| UnitQuaternion::from_quaternion(q);
    let y = attitude.into_inner();
    let d1 = rate(&omega(lpv, trajectory, attitude, t, buffers)?, &y);
    let y2 = y + d1 * (0.5 * h);
    let d2 = rate(&omega(lpv, trajectory, &normal(y2), t + 0.5 * h, buffers)?, &y2);
    let y3 = y + d2 * (0.5 * h);
    let d3 = rate(&omega(lpv, trajectory, &normal(y3), t + 0.5 * h, buffers)?, &y3);
    let y4 = y + d3 * h;
    let d4 = rate(&omega(lpv, trajectory, &normal(y4), t + h, buffers)?, &y4);
    Ok(normal(y + (d1 + d2 * 2.0 + d3 * 2.0 + d4) * (h / 6.0)))
}

/// The base attitude at `times` (ascending, from 0), from the identity at t = 0.
pub fn attitudes(
    lpv: &mut SpatialQuasiLpv,
    trajectory: &JointTrajectory,
    times: &[f64],
) -> Result<Vec<UnitQuaternion<f64>>, ModelError> {
    let n = lpv.dof();
    let mut buffers = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut attitude = UnitQuaternion::identity();
    let mut t = 0.0;
    let mut out = Vec::with_capacity(times.len());
    for &target in times {
        let span = target - t;
        if span > 0.0 {
            let steps = (span / MAX_ATTITUDE_STEP).ceil().max(1.0) as usize;
            let h = span / steps as f64;
            for k in 0..steps {
                attitude = attitude_step(lpv, trajectory, &attitude, t + k as f64 * h, h, &mut buffers)?;
            }
            t = target;
        }
        out.push(attitude);
    }
    Ok(out)
}

/// The relative residual of `f` against the model's own −H⁻¹ (c_h + g_h) at the state.
fn residual(
    lpv: &mut SpatialQuasiLpv,
    f: &Factorisation,
    attitude: &UnitQuaternion<f64>,
    q: &[f64],
    qd: &[f64],
) -> Result<f64, ModelError> {
    let h_cm = lpv.h_cm();
    let terms = lpv.model_mut().terms(attitude, &h_cm, q, qd)?;
    let bias = &terms.c_h + &terms.g_h;
    let direct = f.h.clone().cholesky().map_or_else(
        || Err(ModelError::NotPositiveDefinite { which: "reduced" }),
        |c| Ok(-c.solve(&bias)),
    )?;
    let scale = direct.norm().max(f.remainder.norm()).max(f64::MIN_POSITIVE);
    Ok((f.drift(q, qd) - direct).norm() / scale)
}

/// ρ at `samples` instants over [0, T] of `trajectory` (x = [q_d; q̇_d], the attitude of the
/// module documentation), with the residual check and the constant components.
pub fn sample_trajectory(
    lpv: &mut SpatialQuasiLpv,
    trajectory: &JointTrajectory,
    samples: usize,
) -> Result<TrajectorySamples, ModelError> {
    let n = lpv.dof();
    let last = samples.saturating_sub(1).max(1) as f64;
    let times: Vec<f64> = (0..samples)
        .map(|k| trajectory.duration() * k as f64 / last)
        .collect();
    let attitudes = attitudes(lpv, trajectory, &times)?;
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut rho = Vec::with_capacity(samples);
    let mut worst = 0.0_f64;
    for (&t, attitude) in times.iter().zip(&attitudes) {
        trajectory.desired_into(t, &mut q, &mut qd, &mut qdd);
        let f = lpv.factorise(attitude, &q, &qd)?;
        worst = worst.max(residual(lpv, &f, attitude, &q, &qd)?);
        rho.push(f.rho());
    }
    let (zero, constant) = snap_constants(&mut rho, n);
    Ok(TrajectorySamples {
        times,
        attitudes,
        rho,
        residual: worst,
        zero,
        constant,
    })
}

/// Replaces each component whose spread is rounding noise ([`CONSTANT_TOLERANCE`]) by its
/// mean (by 0 when that is within the tolerance too); returns the zero and the constant
/// components. Column j of a row of 2N belongs to the position block for j < N.
fn snap_constants(rho: &mut [Vec<f64>], n: usize) -> (Vec<usize>, Vec<usize>) {
    let l = rho.first().map_or(0, Vec::len);
    let in_position = |i: usize| i % (2 * n) < n;
    let block_scale = |position: bool| {
        rho.iter()
            .flat_map(|r| r.iter().enumerate())
            .filter(|(i, _)| in_position(*i) == position)
            .fold(0.0_f64, |acc, (_, v)| acc.max(v.abs()))
    };
    let scales = [block_scale(false), block_scale(true)];
    let (mut zero, mut constant) = (Vec::new(), Vec::new());
    for i in 0..l {
        let tolerance = CONSTANT_TOLERANCE * scales[usize::from(in_position(i))];
        let (lo, hi) = rho
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                (lo.min(r[i]), hi.max(r[i]))
            });
        if hi - lo > tolerance {
            continue;
        }
        let mean = rho.iter().map(|r| r[i]).sum::<f64>() / rho.len() as f64;
        let value = if mean.abs() <= tolerance { 0.0 } else { mean };
        rho.iter_mut().for_each(|r| r[i] = value);
        if value == 0.0 {
            zero.push(i);
        }
        constant.push(i);
    }
    (zero, constant)
}
