//! The interface every on-board law implements, and its signals.

use nalgebra::Vector2;

/// The joint measurement at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMeasurement {
    /// Joint angles q (rad).
    pub q: Vector2<f64>,
    /// Joint rates q̇ (rad/s).
    pub qd: Vector2<f64>,
}

/// The desired joint motion at one sample: q_d, q̇_d, q̈_d of (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference {
    /// Desired joint angles q_d (rad).
    pub q: Vector2<f64>,
    /// Desired joint rates q̇_d (rad/s).
    pub qd: Vector2<f64>,
    /// Desired joint accelerations q̈_d (rad/s²).
    pub qdd: Vector2<f64>,
}

impl JointReference {
    /// The joint-space error `e = q_d − q` of (7) and its rate `ė = q̇_d − q̇`.
    pub fn error(&self, measurement: &JointMeasurement) -> (Vector2<f64>, Vector2<f64>) {
        (self.q - measurement.q, self.qd - measurement.qd)
    }
}

/// A control law running at a fixed sample period.
///
/// `Send` so that a simulator can run laws on worker threads.
pub trait ControlLaw: Send {
    /// One sample: the joint torques τ (N m) for this measurement and reference. Does not
    /// allocate. Non-finite input gives non-finite torques; it is not checked here.
    fn step(&mut self, measurement: &JointMeasurement, reference: &JointReference) -> Vector2<f64>;

    /// Returns the law to its initial state (zero controller state).
    fn reset(&mut self);

    /// The law's kind, as controller files name it (`"mbpd"`, `"mbpd_hinf"`).
    fn kind(&self) -> &'static str;
}
