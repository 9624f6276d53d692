//! The generalized Jacobian of the spatial free-floating robot checked by independent routes:
//! J* q̇ + drift against the end-effector velocity of the reference in `spatial_common`
//! (column by column and the drift alone), and against central differences of the
//! end-effector pose along RK4 steps of the full model.
//!
//! The reference is in `spatial_common`, the shared test helpers in `spatial_identities_common`.

mod spatial_common;
mod spatial_identities_common;

use ffsms::nalgebra::{DVector, Vector3};
use ffsms::spatial::{BaseAppendages, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel};
use spatial_common::{attitude_matrix, pose, quaternion_matrix, rel, rng, spart};
use spatial_identities_common::{N, Worst, case, record_end_effector};

#[test]
fn generalized_jacobian_gives_the_reference_end_effector_velocity() {
    let robot = spart();
    let ee = robot.end_effector_frame().unwrap().clone();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(6);
    let mut worst = Worst::default();
    for _ in 0..10 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let p = pose(&robot, &attitude_matrix(&c.attitude), &c.r0, &c.q);
        let j = model
            .generalized_jacobian(&c.attitude, &c.h_cm, &c.q)
            .unwrap()
            .clone();
        let t = model.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        record_end_effector(&mut worst, &p, &ee, &j, &t.omega0, &t.v0, &c.qd, &ctx);
        let (p_e, _) = p.frame(&ee);
        // Column by column (h_cm = 0, unit rates) and the drift alone (q̇ = 0), with the
        // reference's own base velocity.
        for k in 0..N {
            let mut unit = vec![0.0; N];
            unit[k] = 1.0;
            let base = p.reduced(&Vector3::zeros(), &unit);
            let v_k = p.point_velocity(ee.body, &p_e, &base.omega0, &base.v0, &unit);
            let w_k = p.angular_velocity(ee.body, &base.omega0, &unit);
            let col: Vec<f64> = j
                .linear
                .column(k)
                .iter()
                .chain(j.angular.column(k).iter())
                .copied()
                .collect();
            let want = [v_k.as_slice(), w_k.as_slice()].concat();
            worst.record("J* column vs reference", rel(&col, &want), 1e-12, &ctx);
        }
        let base = p.reduced(&c.h_cm, &[0.0; N]);
        let drift_v = p.point_velocity(ee.body, &p_e, &base.omega0, &base.v0, &[0.0; N]);
        let drift = [j.drift_linear.as_slice(), j.drift_angular.as_slice()].concat();
        let want = [drift_v.as_slice(), base.omega0.as_slice()].concat();
        worst.record("drift vs reference", rel(&drift, &want), 1e-12, &ctx);
    }
    worst.print("jacobian");
}

#[test]
fn end_effector_velocity_matches_a_full_model_trajectory() {
    // ṗ_E and ω_E by central differences of the reference end-effector position and
    // orientation along RK4 steps of the full model (Richardson-extrapolated over dt and
    // dt/2) against J* q̇ + drift; the same for the base origin against the base velocity.
    let robot = spart();
    let ee = robot.end_effector_frame().unwrap().clone();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut full = SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    let mut rk = ffsms::spatial::SpatialRk4::new(full.state_len());
    let mut r = rng(7);
    let mut worst = Worst::default();
    for _ in 0..3 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let ic = SpatialInitialConditions::at_rest(c.attitude, c.q.clone(), c.qd.clone(), c.h_cm);
        let x0 = full.consistent_state(&ic).unwrap();
        let mut positions = |full: &mut SpatialFullModel, dt: f64| {
            let mut torque = vec![0.0; N];
            let mut x = x0.as_slice().to_vec();
            let tau = c.tau.clone();
            full.rk4_step(
                &mut rk,
                &mut |_, _, out: &mut [f64]| out.copy_from_slice(&tau),
                &mut torque,
                0.0,
                &mut x,
                dt,
            )
            .unwrap();
            let r0 = full.base_position(&x).unwrap();
            let rot = quaternion_matrix([x[3], x[4], x[5], x[6]]);
            let p = pose(&robot, &rot, &r0, full.joint_angles(&x).unwrap());
            let (p_e, r_e) = p.frame(&ee);
            (p_e, r_e, r0)
        };
        let mut derivative = |full: &mut SpatialFullModel, dt: f64| {
            let (plus, r_plus, b_plus) = positions(full, dt);
            let (minus, r_minus, b_minus) = positions(full, -dt);
            let s = 2.0 * dt;
            ((plus - minus) / s, (r_plus - r_minus) / s, (b_plus - b_minus) / s)
        };
        let (d1, rd1, b1) = derivative(&mut full, 5e-4);
        let (d2, rd2, b2) = derivative(&mut full, 2.5e-4);
        let v_fd = (4.0 * d2 - d1) / 3.0;
        let v0_fd = (4.0 * b2 - b1) / 3.0;
        let (_, r_e, _) = positions(&mut full, 0.0);
        let w_fd = spatial_common::vee(&((4.0 * rd2 - rd1) / 3.0 * r_e.transpose()));
        let j = model
            .generalized_jacobian(&c.attitude, &c.h_cm, &c.q)
            .unwrap()
            .clone();
        let v = &j.linear * DVector::from_column_slice(&c.qd) + j.drift_linear;
        let w = &j.angular * DVector::from_column_slice(&c.qd) + j.drift_angular;
        worst.record(
            "J*_w qd + drift vs FD of the EE rotation",
            rel(w.as_slice(), w_fd.as_slice()),
            1e-9,
            &ctx,
        );
        worst.record(
            "J* qd + drift vs FD along the trajectory",
            rel(v.as_slice(), v_fd.as_slice()),
            1e-9,
            &ctx,
        );
        let (_, v0) = full.base_velocity(x0.as_slice()).unwrap();
        worst.record(
            "v0 vs FD of the base position",
            rel(v0.as_slice(), v0_fd.as_slice()),
            1e-9,
            &ctx,
        );
    }
    worst.print("trajectory");
}
