//! Identities of the spatial free-floating robot checked by independent routes: the
//! reference in `spatial_common` (plain rotations, the geometric velocity formula,
//! Newton–Euler balances of the system and its subtrees) against the reduced model.
//!
//! Here: the reference itself by a second route (finite differences of positions), the
//! momentum elimination (energy, linear and angular momentum, H*, base velocity), H* symmetric
//! positive definite, and the invariance of the terms under a common rotation of the attitude
//! and the momentum. Dynamics, the generalized Jacobian, the planar special case and a
//! branched tree are checked in `spatial_dynamics.rs`, `spatial_jacobian.rs`,
//! `spatial_planar_case.rs` and `spatial_branched_tree.rs`.
//!
//! The reference is in `spatial_common`, the shared test helpers in `spatial_identities_common`.

mod spatial_common;
mod spatial_identities_common;

use ffsms::nalgebra::{DVector, Vector3};
use ffsms::spatial::SpatialReducedModel;
use spatial_common::{
    attitude, attitude_matrix, finite_difference_velocities, hat, pose, quaternion_matrix, rel, rel_max, rng,
    spart, syms, vec3,
};
use spatial_identities_common::{N, Worst, case};

#[test]
fn reference_velocities_agree_with_finite_differences_of_positions() {
    // Checks the reference against itself by a second route, and its quaternion formula
    // against nalgebra's, so that the other tests stand on it.
    let robot = spart();
    let mut r = rng(1);
    let mut worst = Worst::default();
    for _ in 0..5 {
        let c = case(&mut r, N);
        let rot = attitude_matrix(&c.attitude);
        let na = c.attitude.to_rotation_matrix().into_inner();
        worst.record("|R(quat) - nalgebra|", (rot - na).abs().max(), 1e-15, &|| {
            format!("{:?}", c.attitude)
        });
        let (w0, v0) = (vec3(&mut r, 0.1), vec3(&mut r, 0.2));
        let p = pose(&robot, &rot, &c.r0, &c.q);
        let geo = p.velocities(&w0, &v0, &c.qd);
        let fd = finite_difference_velocities(&robot, &rot, &c.r0, &c.q, &w0, &v0, &c.qd, 1e-5);
        for b in 0..p.bodies() {
            let scale = geo
                .v
                .iter()
                .chain(&geo.omega)
                .map(|v| v.norm())
                .fold(0.0, f64::max);
            let ctx = || format!("body {b}, q = {:?}", c.q);
            worst.record(
                "geometric vs FD velocity",
                (geo.v[b] - fd.v[b]).norm() / scale,
                1e-8,
                &ctx,
            );
            worst.record(
                "geometric vs FD angular velocity",
                (geo.omega[b] - fd.omega[b]).norm() / scale,
                1e-8,
                &ctx,
            );
        }
        // The quaternion derivative ½ q ⊗ (0, ω_b) turns into Ṙ = [ω₀] R through the written-out
        // matrix (a central difference with a unit step is exact: the matrix is quadratic in q).
        let quat = c.attitude.quaternion();
        let wb = rot.transpose() * w0;
        let rate = quat * ffsms::nalgebra::Quaternion::from_imag(wb) * 0.5;
        let at = |s: f64| {
            quaternion_matrix([
                quat.w + s * rate.w,
                quat.i + s * rate.i,
                quat.j + s * rate.j,
                quat.k + s * rate.k,
            ])
        };
        let r_dot = at(0.5) - at(-0.5);
        worst.record(
            "quaternion rate vs [w0] R",
            (r_dot - hat(&w0) * rot).abs().max() / w0.norm(),
            1e-12,
            &|| String::new(),
        );
    }
    worst.print("reference");
}

#[test]
fn momentum_elimination_gives_the_reference_energy_and_momenta() {
    let robot = spart();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(2);
    let mut worst = Worst::default();
    for _ in 0..20 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let p = pose(&robot, &attitude_matrix(&c.attitude), &c.r0, &c.q);
        let reference = p.reduced(&c.h_cm, &c.qd);
        let reference_zero = p.reduced(&Vector3::zeros(), &c.qd);
        // h_cm = 0: T = ½ q̇ᵀ H* q̇, P = 0, h = 0.
        let t = model
            .terms(&c.attitude, &Vector3::zeros(), &c.q, &c.qd)
            .unwrap()
            .clone();
        let qd = DVector::from_column_slice(&c.qd);
        let half = 0.5 * qd.dot(&(&t.h * &qd));
        let totals = p.totals(&p.velocities(&t.omega0, &t.v0, &c.qd));
        worst.record(
            "T vs 1/2 qd'H*qd (h = 0)",
            (totals.energy - half).abs() / half,
            1e-12,
            &ctx,
        );
        worst.record(
            "|P| (h = 0)",
            totals.linear.norm() / totals.linear_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "|h_cm| (h = 0)",
            totals.angular.norm() / totals.angular_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "H* vs reference",
            rel_max(t.h.as_slice(), reference.h.as_slice()),
            1e-12,
            &ctx,
        );
        let base = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        let base_ref = [reference_zero.omega0.as_slice(), reference_zero.v0.as_slice()].concat();
        worst.record(
            "base velocity vs reference (h = 0)",
            rel(&base, &base_ref),
            1e-12,
            &ctx,
        );
        // h_cm ≠ 0: P = 0, h = h_cm, T = ½ q̇ᵀ H* q̇ + ½ h_cmᵀ I_lock⁻¹ h_cm.
        let t = model.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        let totals = p.totals(&p.velocities(&t.omega0, &t.v0, &c.qd));
        let energy = half + 0.5 * c.h_cm.dot(&(p.locked_inertia().try_inverse().unwrap() * c.h_cm));
        worst.record(
            "T vs 1/2 qd'H*qd + 1/2 h'I^-1 h",
            (totals.energy - energy).abs() / energy,
            1e-12,
            &ctx,
        );
        worst.record(
            "|P| (h != 0)",
            totals.linear.norm() / totals.linear_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "|h - h_cm| (h != 0)",
            (totals.angular - c.h_cm).norm() / (totals.angular_scale + c.h_cm.norm()),
            1e-12,
            &ctx,
        );
        let base = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        let base_ref = [reference.omega0.as_slice(), reference.v0.as_slice()].concat();
        worst.record(
            "base velocity vs reference (h != 0)",
            rel(&base, &base_ref),
            1e-12,
            &ctx,
        );
    }
    worst.print("momentum elimination");
}

#[test]
fn reduced_inertia_is_symmetric_positive_definite() {
    let robot = spart();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(3);
    let mut smallest = f64::INFINITY;
    let mut asymmetry = 0.0f64;
    for _ in 0..20 {
        let q = syms(&mut r, N, std::f64::consts::PI);
        let h = model.reduced_inertia(&q).unwrap().clone();
        let a = (&h - h.transpose()).abs().max() / h.abs().max();
        assert!(a <= 1e-14, "asymmetry {a:e} at q = {q:?}");
        asymmetry = asymmetry.max(a);
        let eig = h.clone().symmetric_eigen().eigenvalues;
        let ratio = eig.min() / eig.max();
        assert!(eig.min() > 0.0 && ratio > 1e-6, "eigenvalues {eig} at q = {q:?}");
        assert!(h.cholesky().is_some());
        smallest = smallest.min(ratio);
    }
    eprintln!("H*: max asymmetry {asymmetry:.3e}, min eigenvalue / max eigenvalue {smallest:.3e}");
}

#[test]
fn terms_are_invariant_under_a_common_rotation_of_attitude_and_momentum() {
    let robot = spart();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(4);
    let mut worst = Worst::default();
    let mut least_dependence = f64::INFINITY;
    for _ in 0..10 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let turn = attitude(&mut r);
        let turned = turn * c.attitude;
        let (r1, r2) = (attitude_matrix(&c.attitude), attitude_matrix(&turned));
        // h_cm = 0: nothing depends on the attitude; the base velocity is the same in base axes.
        let a = model
            .terms(&c.attitude, &Vector3::zeros(), &c.q, &c.qd)
            .unwrap()
            .clone();
        let b = model
            .terms(&turned, &Vector3::zeros(), &c.q, &c.qd)
            .unwrap()
            .clone();
        worst.record(
            "c_h(R) vs c_h(QR), h = 0",
            rel(b.c_h.as_slice(), a.c_h.as_slice()),
            1e-14,
            &ctx,
        );
        assert!(
            a.g_h.iter().chain(b.g_h.iter()).all(|g| *g == 0.0),
            "g_h at h = 0: {}",
            a.g_h
        );
        worst.record(
            "H*(R) vs H*(QR)",
            rel(b.h.as_slice(), a.h.as_slice()),
            1e-15,
            &ctx,
        );
        let body_a = [
            (r1.transpose() * a.omega0).as_slice(),
            (r1.transpose() * a.v0).as_slice(),
        ]
        .concat();
        let body_b = [
            (r2.transpose() * b.omega0).as_slice(),
            (r2.transpose() * b.v0).as_slice(),
        ]
        .concat();
        worst.record(
            "base twist in base axes, h = 0",
            rel(&body_b, &body_a),
            1e-13,
            &ctx,
        );
        // h_cm ≠ 0: (R, h) and (Q R, Q h) are the same state seen from a turned inertial frame.
        let qm = attitude_matrix(&turn);
        let a = model.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        let b = model.terms(&turned, &(qm * c.h_cm), &c.q, &c.qd).unwrap().clone();
        worst.record(
            "c_h(R, h) vs c_h(QR, Qh)",
            rel(b.c_h.as_slice(), a.c_h.as_slice()),
            1e-12,
            &ctx,
        );
        worst.record(
            "g_h(R, h) vs g_h(QR, Qh)",
            rel(b.g_h.as_slice(), a.g_h.as_slice()),
            1e-12,
            &ctx,
        );
        let turned_base = [(qm * a.omega0).as_slice(), (qm * a.v0).as_slice()].concat();
        let base_b = [b.omega0.as_slice(), b.v0.as_slice()].concat();
        worst.record("omega0, v0 turn with Q", rel(&base_b, &turned_base), 1e-12, &ctx);
        // Not vacuous: turning the attitude alone changes g_h.
        let alone = model.terms(&turned, &c.h_cm, &c.q, &c.qd).unwrap();
        let dependence = rel(alone.g_h.as_slice(), a.g_h.as_slice());
        assert!(
            dependence > 1e-3,
            "g_h barely depends on the attitude ({dependence:e})"
        );
        least_dependence = least_dependence.min(dependence);
    }
    worst.print("invariance");
    eprintln!("invariance: g_h(QR, h) vs g_h(R, h) differs by at least {least_dependence:.3e} (relative)");
}
