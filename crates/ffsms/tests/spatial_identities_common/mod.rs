//! Helpers shared by the identity tests of the spatial robot (`spatial_identities.rs`,
//! `spatial_dynamics.rs`, `spatial_jacobian.rs`, `spatial_planar_case.rs`,
//! `spatial_branched_tree.rs`): a random state of the arm and the running maximum of the
//! errors checked. They draw on the reference in `spatial_common`, which every file that
//! includes this module must include too (`mod spatial_common;`).

#![allow(dead_code)]

use ffsms::nalgebra::{DVector, UnitQuaternion, Vector3};
use ffsms::spatial::{Frame, SpatialJacobian};

use crate::spatial_common::{Pose, attitude, rel, syms, vec3};

/// A random state of SPART's arm.
pub struct Case {
    pub attitude: UnitQuaternion<f64>,
    pub r0: Vector3<f64>,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub h_cm: Vector3<f64>,
    pub tau: Vec<f64>,
}

pub fn case(r: &mut rand_chacha::ChaCha8Rng, n: usize) -> Case {
    Case {
        attitude: attitude(r),
        r0: vec3(r, 3.0),
        q: syms(r, n, std::f64::consts::PI),
        qd: syms(r, n, 0.5),
        h_cm: vec3(r, 20.0),
        tau: syms(r, n, 5.0),
    }
}

/// The running maximum of an error, with its name, printed once per test.
#[derive(Default)]
pub struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    pub fn record(&mut self, what: &'static str, err: f64, tol: f64, context: &dyn Fn() -> String) {
        assert!(err <= tol, "{what}: {err:e} > {tol:e} at {}", context());
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, e)) => *e = e.max(err),
            None => self.0.push((what, err)),
        }
    }

    pub fn print(&self, test: &str) {
        for (what, err) in &self.0 {
            eprintln!("{test}: max {what} = {err:.3e}");
        }
    }
}

pub const N: usize = 7;

/// Records J* q̇ + drift against the reference's velocity and angular velocity of `frame`
/// (with the base moving at ω₀, v₀), and J*'s position against p_E − C.
#[allow(clippy::too_many_arguments)]
pub fn record_end_effector(
    worst: &mut Worst,
    p: &Pose,
    frame: &Frame,
    jac: &SpatialJacobian,
    omega0: &Vector3<f64>,
    v0: &Vector3<f64>,
    qd: &[f64],
    ctx: &dyn Fn() -> String,
) {
    let (p_e, _) = p.frame(frame);
    let rates = DVector::from_column_slice(qd);
    let v = &jac.linear * &rates + jac.drift_linear;
    let w = &jac.angular * &rates + jac.drift_angular;
    let v_ref = p.point_velocity(frame.body, &p_e, omega0, v0, qd);
    let w_ref = p.angular_velocity(frame.body, omega0, qd);
    worst.record(
        "J* qd + drift vs v_E",
        rel(v.as_slice(), v_ref.as_slice()),
        1e-12,
        ctx,
    );
    worst.record(
        "J*_w qd + drift vs omega_E",
        rel(w.as_slice(), w_ref.as_slice()),
        1e-12,
        ctx,
    );
    let position = p_e - p.centre_of_mass();
    worst.record(
        "EE position vs p_E - C",
        rel(jac.position.as_slice(), position.as_slice()),
        1e-13,
        ctx,
    );
}
