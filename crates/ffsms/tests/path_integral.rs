//! With h_cm = 0 the base turns by ∫ −D_q/D₀ dq along the joint path. The model's quadrature
//! (closed-form D) against an independent one: Simpson's rule with D₀, D_q from the bodies'
//! positions (exact derivatives by dual numbers).

mod common;

use common::{Dual, rigid_points, simpson};
use ffsms::{Parameters, ReducedModel};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// −D_q q′ / D₀ from the bodies' positions relative to the system centre of mass.
fn integrand(p: &Parameters, q: Vector2<f64>, dq: Vector2<f64>) -> f64 {
    // Derivatives along θ₀ (slot 0) and along the path direction q′ (slot 1).
    let th = Dual::<2>::variable(0.0, 0);
    let q1 = Dual::with_derivatives(q[0], [0.0, dq[0]]);
    let q2 = Dual::with_derivatives(q[1], [0.0, dq[1]]);
    let zero = Dual::constant(0.0);
    let pts = rigid_points(p, zero, zero, th, q1, q2);
    let masses = [p.base.mass, p.links[0].mass, p.links[1].mass];
    let inertias = [p.base.inertia, p.links[0].inertia, p.links[1].inertia];
    let total: f64 = masses.iter().sum();
    let com = |a: usize, k: usize| (0..3).map(|i| masses[i] * pts[i][a].d[k]).sum::<f64>() / total;
    let (mut d0, mut dq_dot) = (0.0, 0.0);
    let rotation_rates = [[1.0, 0.0], [1.0, dq[0]], [1.0, dq[0] + dq[1]]];
    for i in 0..3 {
        let v = |a: usize, k: usize| pts[i][a].d[k] - com(a, k);
        d0 += masses[i] * (v(0, 0).powi(2) + v(1, 0).powi(2)) + inertias[i];
        dq_dot += masses[i] * (v(0, 0) * v(0, 1) + v(1, 0) * v(1, 1)) + inertias[i] * rotation_rates[i][1];
    }
    -dq_dot / d0
}

#[test]
fn straight_path_of_the_paper() {
    for p in [
        Parameters::nominal(),
        Parameters::nominal().perturbed(9, 0.2).unwrap().parameters,
    ] {
        let model = ReducedModel::new(&p).unwrap();
        let (a, b) = (
            Vector2::new(-15f64.to_radians(), 60f64.to_radians()),
            Vector2::new(80f64.to_radians(), 100f64.to_radians()),
        );
        let got = model.base_rotation_straight(&a, &b);
        let reference = simpson(0.0, 1.0, 2000, |s| integrand(&p, a + s * (b - a), b - a));
        assert!((got - reference).abs() < 1e-8, "{got} vs {reference}");
        assert!(got.abs() > 1e-3);
        // Reversing the motion undoes the rotation.
        assert!((model.base_rotation_straight(&b, &a) + got).abs() < 1e-14);
    }
}

#[test]
fn closed_loop_turns_the_base() {
    let p = Parameters::nominal();
    let model = ReducedModel::new(&p).unwrap();
    let path = |s: f64| {
        let w = 2.0 * PI * s;
        (
            Vector2::new(0.5 + 0.8 * w.cos(), 1.0 + 0.8 * w.sin()),
            Vector2::new(-0.8 * 2.0 * PI * w.sin(), 0.8 * 2.0 * PI * w.cos()),
        )
    };
    let got = model.base_rotation_along_path(16, path);
    let reference = simpson(0.0, 1.0, 4000, |s| {
        let (q, dq) = path(s);
        integrand(&p, q, dq)
    });
    assert!((got - reference).abs() < 1e-8, "{got} vs {reference}");
    // Non-holonomic: the joints return, the base does not (a loop about q = 0 would give
    // zero by symmetry, this one is off-centre).
    assert!(got.abs() > 1e-4, "{got}");
}
