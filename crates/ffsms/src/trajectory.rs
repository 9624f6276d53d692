//! The desired joint trajectory of Section IV, (40)–(41): a straight line in joint space from
//! `q_in` to `q_fin`, timed by the quintic s(t) with s(0) = 0, s(T) = 1 and zero velocity and
//! acceleration at both ends.

use nalgebra::Vector2;

/// The desired joint angles, rates and accelerations at one instant (rad, rad/s, rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desired {
    /// q_d (rad).
    pub q: Vector2<f64>,
    /// q̇_d (rad/s).
    pub qd: Vector2<f64>,
    /// q̈_d (rad/s²).
    pub qdd: Vector2<f64>,
}

/// The trajectory (40) with the time law (41).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trajectory {
    q_in: Vector2<f64>,
    q_fin: Vector2<f64>,
    duration: f64,
}

impl Trajectory {
    /// The paper's path, q_in = [−15°, 60°] to q_fin = [80°, 100°] (Section IV), over `duration`
    /// seconds.
    pub fn paper(duration: f64) -> Self {
        Self::new(
            Vector2::new(-15f64.to_radians(), 60f64.to_radians()),
            Vector2::new(80f64.to_radians(), 100f64.to_radians()),
            duration,
        )
    }

    /// From `q_in` to `q_fin` (rad) over `duration` (s, positive).
    pub fn new(q_in: Vector2<f64>, q_fin: Vector2<f64>, duration: f64) -> Self {
        Self {
            q_in,
            q_fin,
            duration,
        }
    }

    /// T (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// q_in (rad).
    pub fn start(&self) -> Vector2<f64> {
        self.q_in
    }

    /// q_fin (rad).
    pub fn end(&self) -> Vector2<f64> {
        self.q_fin
    }

    /// The coefficients a₀ … a₅ of (41), see [`quintic_coefficients`].
    pub fn coefficients(&self) -> [f64; 6] {
        quintic_coefficients(self.duration)
    }

    /// (s, ṡ, s̈) of (41) at time t, see [`quintic_path_parameter`].
    pub fn path_parameter(&self, t: f64) -> (f64, f64, f64) {
        quintic_path_parameter(self.duration, t)
    }

    /// q_d, q̇_d, q̈_d of (40) at time t.
    pub fn desired(&self, t: f64) -> Desired {
        let (s, sd, sdd) = self.path_parameter(t);
        let dq = self.q_fin - self.q_in;
        Desired {
            q: self.q_in + s * dq,
            qd: sd * dq,
            qdd: sdd * dq,
        }
    }

    /// The mean of q̈_d over the hold interval [t, t + h]: (q̇_d(t + h) − q̇_d(t)) / h, the
    /// constant acceleration a zero-order-held torque can realise over the interval.
    pub fn mean_acceleration(&self, t: f64, h: f64) -> Vector2<f64> {
        (self.desired(t + h).qd - self.desired(t).qd) / h
    }
}

/// The coefficients a₀ … a₅ of (41) for a duration T: s(0) = 0, s(T) = 1, ṡ = s̈ = 0 at both
/// ends give a₀ = a₁ = a₂ = 0, a₃ = 10/T³, a₄ = −15/T⁴, a₅ = 6/T⁵.
pub fn quintic_coefficients(duration: f64) -> [f64; 6] {
    let t = duration;
    [
        0.0,
        0.0,
        0.0,
        10.0 / t.powi(3),
        -15.0 / t.powi(4),
        6.0 / t.powi(5),
    ]
}

/// (s, ṡ, s̈) of (41) at time t for a duration T; held at (0, 0, 0) before 0 and (1, 0, 0)
/// after T.
pub fn quintic_path_parameter(duration: f64, t: f64) -> (f64, f64, f64) {
    if t <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if t >= duration {
        return (1.0, 0.0, 0.0);
    }
    let a = quintic_coefficients(duration);
    let s = a[3] * t.powi(3) + a[4] * t.powi(4) + a[5] * t.powi(5);
    let sd = 3.0 * a[3] * t * t + 4.0 * a[4] * t.powi(3) + 5.0 * a[5] * t.powi(4);
    let sdd = 6.0 * a[3] * t + 12.0 * a[4] * t * t + 20.0 * a[5] * t.powi(3);
    (s, sd, sdd)
}

/// The trajectory (40)–(41) for N joints: a straight line in joint space from `q_in` to
/// `q_fin` timed by the quintic, for the spatial robots of [`crate::spatial`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    q_in: Vec<f64>,
    q_fin: Vec<f64>,
    duration: f64,
}

impl JointTrajectory {
    /// From `q_in` to `q_fin` (rad, the same length) over `duration` (s, positive).
    pub fn new(q_in: &[f64], q_fin: &[f64], duration: f64) -> Result<Self, crate::ModelError> {
        if q_fin.len() != q_in.len() {
            return Err(crate::ModelError::WrongLength {
                what: "q_fin",
                expected: q_in.len(),
                got: q_fin.len(),
            });
        }
        if q_in.iter().chain(q_fin).any(|v| !v.is_finite()) {
            return Err(crate::ModelError::NonFinite {
                what: "q_in or q_fin",
            });
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(crate::ModelError::InvalidParameter {
                name: "duration".into(),
                value: duration,
                reason: "must be finite and positive",
            });
        }
        Ok(Self {
            q_in: q_in.to_vec(),
            q_fin: q_fin.to_vec(),
            duration,
        })
    }

    /// N.
    pub fn dof(&self) -> usize {
        self.q_in.len()
    }

    /// T (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// q_d, q̇_d, q̈_d at time t into the three slices (each of length N; extra entries are
    /// left alone).
    pub fn desired_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let (s, sd, sdd) = quintic_path_parameter(self.duration, t);
        for k in 0..self.dof().min(q.len()).min(qd.len()).min(qdd.len()) {
            let dq = self.q_fin[k] - self.q_in[k];
            q[k] = self.q_in[k] + s * dq;
            qd[k] = sd * dq;
            qdd[k] = sdd * dq;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_joint_trajectory_is_the_planar_one_joint_by_joint() {
        let planar = Trajectory::paper(20.0);
        let (q_in, q_fin) = (planar.start(), planar.end());
        let joints = JointTrajectory::new(q_in.as_slice(), q_fin.as_slice(), 20.0).unwrap();
        let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        for t in [-1.0, 0.0, 3.3, 10.0, 19.9, 25.0] {
            joints.desired_into(t, &mut q, &mut qd, &mut qdd);
            let d = planar.desired(t);
            assert_eq!((q, qd, qdd), (d.q.into(), d.qd.into(), d.qdd.into()));
        }
    }

    #[test]
    fn bad_joint_trajectories_are_errors() {
        assert!(JointTrajectory::new(&[0.0; 3], &[0.0; 2], 1.0).is_err());
        assert!(JointTrajectory::new(&[0.0, f64::NAN], &[0.0; 2], 1.0).is_err());
        assert!(JointTrajectory::new(&[0.0; 2], &[0.0; 2], 0.0).is_err());
    }
}
