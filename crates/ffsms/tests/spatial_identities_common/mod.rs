//! Helpers shared by the identity tests of the spatial robot (`spatial_identities.rs`,
//! `spatial_dynamics.rs`, `spatial_jacobian.rs`, `spatial_planar_case.rs`,
//! `spatial_branched_tree.rs`): a random state of the arm and the running maximum of the
//! errors checked. They draw on the reference in `spatial_common`, which every file that
//! includes this module must include too (`mod spatial_common;`).

#![allow(dead_code)]

use ffsms::nalgebra::{UnitQuaternion, Vector3};

use crate::spatial_common::{attitude, syms, vec3};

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
