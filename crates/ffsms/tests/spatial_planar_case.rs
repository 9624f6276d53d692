//! The planar model of the paper as a special case of the spatial free-floating robot: the
//! paper's arm written as URDF must give the planar reduced model's H*, bias terms, base rate,
//! joint accelerations, generalized Jacobian, drift and end-effector position.
//!
//! The reference is in `spatial_common`, the shared test helpers in `spatial_identities_common`.

mod spatial_common;
mod spatial_identities_common;

use ffsms::nalgebra::{DVector, UnitQuaternion, Vector2, Vector3};
use ffsms::spatial::{Robot, SpatialReducedModel};
use ffsms::{Parameters, ReducedModel};
use spatial_common::{rel, rng, sym};
use spatial_identities_common::Worst;

/// ‖a − b‖ / max(‖b‖, floor).
fn rel_floor(a: &[f64], b: &[f64], floor: f64) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    let n: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    d / n.max(floor)
}

/// The paper's planar arm as URDF: base, two links about z, joint 1 at r0 on the base x axis,
/// joint 2 at l1 + r1 on link 1's x axis, and a 1 kg tip at l2 + r2 on a fixed joint, taken
/// out of link 2 so that the merged link 2 has Table I's mass, centre of mass and inertia.
fn planar_urdf(p: &Parameters) -> String {
    let [l1, l2] = p.links;
    let (tip_mass, tip_inertia, small) = (1.0, 1e-3, 1e-2);
    let rest = l2.mass - tip_mass;
    let x2 = (l2.mass * l2.l - tip_mass * (l2.l + l2.r)) / rest;
    let i2 = l2.inertia - rest * (x2 - l2.l).powi(2) - tip_mass * l2.r.powi(2) - tip_inertia;
    let inertial = |mass: f64, x: f64, ixx: f64, izz: f64| {
        format!(
            "<inertial><origin xyz=\"{x} 0 0\" rpy=\"0 0 0\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{izz}\" iyz=\"0\" izz=\"{izz}\"/></inertial>"
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64| {
        format!(
            "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{x} 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-10\" upper=\"10\" effort=\"1e9\" velocity=\"1e9\"/></joint>"
        )
    };
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"planar\">\n\
         <link name=\"base\">{}</link>\n<link name=\"link1\">{}</link>\n<link name=\"link2\">{}</link>\n\
         <link name=\"tip\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"{tip_mass}\"/>\
         <inertia ixx=\"{tip_inertia}\" ixy=\"0\" ixz=\"0\" iyy=\"{tip_inertia}\" iyz=\"0\" izz=\"{tip_inertia}\"/>\
         </inertial></link>\n{}\n{}\n\
         <joint name=\"tool\" type=\"fixed\"><parent link=\"link2\"/><child link=\"tip\"/>\
         <origin xyz=\"{} 0 0\" rpy=\"0 0 0\"/></joint>\n</robot>\n",
        inertial(p.base.mass, 0.0, small, p.base.inertia),
        inertial(l1.mass, l1.l, small, l1.inertia),
        inertial(rest, x2, small, i2),
        joint("q1", "base", "link1", p.base.r0),
        joint("q2", "link1", "link2", l1.l + l1.r),
        l2.l + l2.r,
    )
}

#[test]
fn planar_arm_is_a_special_case() {
    let params = Parameters::nominal();
    let planar = ReducedModel::new(&params).unwrap();
    let robot = Robot::from_urdf(&planar_urdf(&params)).unwrap();
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.end_effector_frame().unwrap().name, "tip");
    let link2 = &robot.joints[1].inertia;
    assert!((link2.mass - 50.0).abs() < 1e-12, "{link2:?}");
    assert!(
        (Vector3::from(link2.com) - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-14,
        "{link2:?}"
    );
    assert!((link2.inertia[2][2] - 16.66).abs() < 1e-12, "{link2:?}");
    let mut spatial = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(8);
    let mut states: Vec<([f64; 2], [f64; 2], f64)> = vec![
        ([0.3, -0.8], [0.2, -0.4], 0.0),
        ([0.3, -0.8], [0.2, -0.4], 25.0),
        ([1.1, 2.0], [0.0, 0.0], 25.0),
        ([-2.5, 0.4], [-0.5, 0.3], -25.0),
    ];
    for _ in 0..8 {
        states.push((
            [sym(&mut r, 3.2), sym(&mut r, 3.2)],
            [sym(&mut r, 0.5), sym(&mut r, 0.5)],
            sym(&mut r, 30.0),
        ));
    }
    let mut worst = Worst::default();
    for theta0 in [0.0, 0.7] {
        let att = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta0);
        for &(q, qd, h) in &states {
            let ctx = || format!("theta0 = {theta0}, q = {q:?}, qd = {qd:?}, h = {h}");
            let (qv, qdv) = (Vector2::from(q), Vector2::from(qd));
            let h_cm = Vector3::new(0.0, 0.0, h);
            let want = planar.terms(h, &qv, &qdv);
            let got = spatial.terms(&att, &h_cm, &q, &qd).unwrap().clone();
            worst.record("H*", rel(got.h.as_slice(), want.h.as_slice()), 1e-12, &ctx);
            let c_scale = if qd == [0.0; 2] { 1.0 } else { 0.0 };
            worst.record(
                "c_h",
                rel_floor(got.c_h.as_slice(), want.c_h.as_slice(), c_scale),
                1e-12,
                &ctx,
            );
            let g_scale = if h == 0.0 { 1.0 } else { 0.0 };
            worst.record(
                "g_h",
                rel_floor(got.g_h.as_slice(), want.g_h.as_slice(), g_scale),
                1e-12,
                &ctx,
            );
            let theta0_dot = planar.theta0_dot(h, &qv, &qdv);
            let omega = Vector3::new(0.0, 0.0, theta0_dot);
            worst.record(
                "omega0",
                rel_floor(got.omega0.as_slice(), omega.as_slice(), 1e-3),
                1e-12,
                &ctx,
            );
            assert!(got.v0.z.abs() <= 1e-15, "v0 = {}", got.v0);
            let tau = [sym(&mut r, 5.0), sym(&mut r, 5.0)];
            let mut qdd = [0.0; 2];
            spatial
                .joint_accelerations(&att, &h_cm, &q, &qd, &tau, &mut qdd)
                .unwrap();
            let qdd_planar = planar
                .joint_accelerations(h, &qv, &qdv, &Vector2::from(tau))
                .unwrap();
            worst.record("qdd", rel(&qdd, qdd_planar.as_slice()), 1e-12, &ctx);
            // The end effector: planar J*, drift v_h h_cm and position relative to the
            // centre of mass; its angle θ₀ + q₁ + q₂ turns at θ̇₀ + q̇₁ + q̇₂.
            let j = spatial.generalized_jacobian(&att, &h_cm, &q).unwrap().clone();
            let pj = planar.generalized_jacobian(theta0, &qv);
            let got_j = [
                j.linear[(0, 0)],
                j.linear[(1, 0)],
                j.linear[(0, 1)],
                j.linear[(1, 1)],
            ];
            worst.record(
                "J* (linear, in plane)",
                rel(&got_j, pj.jacobian.as_slice()),
                1e-12,
                &ctx,
            );
            let drift = pj.momentum_drift * h;
            worst.record(
                "drift (linear, in plane)",
                rel_floor(&[j.drift_linear.x, j.drift_linear.y], drift.as_slice(), 1e-3),
                1e-12,
                &ctx,
            );
            let pos = planar.end_effector_position(theta0, &qv);
            worst.record(
                "EE position",
                rel(&[j.position.x, j.position.y], pos.as_slice()),
                1e-12,
                &ctx,
            );
            let w = &j.angular * DVector::from_column_slice(&qd) + j.drift_angular;
            let w_planar = Vector3::new(0.0, 0.0, theta0_dot + qd[0] + qd[1]);
            worst.record(
                "EE angular velocity",
                rel_floor(w.as_slice(), w_planar.as_slice(), 1e-3),
                1e-12,
                &ctx,
            );
            let out_of_plane = [j.linear.row(2).norm(), j.position.z, j.drift_linear.z];
            assert!(out_of_plane.iter().all(|v| v.abs() <= 1e-14), "{out_of_plane:?}");
        }
    }
    worst.print("planar");
}
