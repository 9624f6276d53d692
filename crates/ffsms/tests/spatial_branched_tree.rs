//! A branched robot, its joints listed out of order and with fixed joints, checked by
//! independent routes: its description (merged mass properties, joint placements, frames)
//! against the URDF numbers by hand, and on it the reduced model, the full model and the
//! generalized Jacobian against the reference in `spatial_common` (plain rotations, the
//! geometric velocity formula, Newton–Euler balances of the system and its subtrees).
//!
//! The reference is in `spatial_common`, the shared test helpers in `spatial_identities_common`.

mod spatial_common;
mod spatial_identities_common;

use ffsms::nalgebra::{Matrix3, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel,
};
use spatial_common::{attitude_matrix, pose, rel, rel_max, rng, rodrigues};
use spatial_identities_common::{Worst, case, record_end_effector};

/// URDF's rpy written out: R_z(yaw) R_y(pitch) R_x(roll).
fn rpy(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    rodrigues(&Vector3::z(), y) * rodrigues(&Vector3::y(), p) * rodrigues(&Vector3::x(), r)
}

/// A symmetric tensor from URDF's six numbers.
fn tensor(i: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5])
}

/// Links of the branched test robot: (name, mass, inertial xyz, inertial rpy, ixx ixy ixz iyy iyz izz).
type Inertial = (&'static str, f64, [f64; 3], [f64; 3], [f64; 6]);
#[rustfmt::skip]
const TREE_LINKS: [Inertial; 7] = [
    ("base", 500.0, [0.1, -0.2, 0.05], [0.1, 0.2, -0.3], [100.0, 5.0, -3.0, 120.0, 2.0, 90.0]),
    ("a1", 20.0, [0.3, 0.05, 0.0], [0.0, 0.0, 0.4], [0.8, 0.01, 0.0, 1.0, 0.02, 0.6]),
    ("a2", 12.0, [0.25, 0.0, 0.02], [0.3, 0.0, 0.0], [0.3, 0.0, 0.01, 0.5, 0.0, 0.4]),
    ("hand", 2.0, [0.02, 0.0, 0.0], [0.0, 0.0, 0.0], [0.01, 0.0, 0.0, 0.012, 0.0, 0.011]),
    ("mount", 5.0, [0.0, 0.0, 0.1], [0.0, 0.0, 0.0], [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]),
    ("c1", 8.0, [0.0, 0.2, 0.0], [0.0, 0.2, 0.0], [0.2, 0.0, 0.0, 0.05, 0.0, 0.2]),
    ("tool", 1.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.001, 0.0, 0.0, 0.001, 0.0, 0.001]),
];
/// Joints in file order: (name, type, parent, child, xyz, rpy, axis). A child's joint comes
/// before its parent's, a joint hangs off a fixed mount, and an axis is not normalised.
type JointRow = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    [f64; 3],
    [f64; 3],
    [f64; 3],
);
#[rustfmt::skip]
const TREE_JOINTS: [JointRow; 6] = [
    ("a2_joint", "revolute", "a1", "a2", [0.5, 0.1, -0.2], [0.3, -0.4, 1.0], [1.0, 1.0, 0.0]),
    ("c1_joint", "continuous", "mount", "c1", [0.0, 0.0, 0.3], [0.0, 0.5, 0.0], [0.0, 1.0, 0.0]),
    ("a1_joint", "revolute", "base", "a1", [1.2, 0.0, 0.3], [0.2, 0.0, 0.1], [0.0, 0.0, 1.0]),
    ("mount_fixed", "fixed", "base", "mount", [-1.0, 0.5, 0.0], [1.0, 0.2, -0.5], [0.0, 0.0, 1.0]),
    ("hand_fixed", "fixed", "a2", "hand", [0.7, 0.0, 0.0], [0.0, 0.0, 0.3], [0.0, 0.0, 1.0]),
    ("tool_fixed", "fixed", "c1", "tool", [0.0, 0.4, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
];

fn tree_urdf() -> String {
    let v = |a: [f64; 3]| format!("{} {} {}", a[0], a[1], a[2]);
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"tree\">\n");
    for (name, mass, xyz, rot, i) in TREE_LINKS {
        s += &format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial></link>\n",
            v(xyz),
            v(rot),
            i[0],
            i[1],
            i[2],
            i[3],
            i[4],
            i[5]
        );
    }
    for (name, kind, parent, child, xyz, rot, axis) in TREE_JOINTS {
        let limit = if kind == "revolute" {
            "<limit lower=\"-4\" upper=\"4\" effort=\"1\" velocity=\"1\"/>"
        } else {
            ""
        };
        s += &format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/>{limit}</joint>\n",
            v(xyz),
            v(rot),
            v(axis)
        );
    }
    s + "</robot>\n"
}

/// Mass, centre of mass and central inertia of links welded into one body, each given by its
/// URDF inertial and the placement (R, o) of its link frame in the body frame.
fn merged(parts: &[(&Inertial, Matrix3<f64>, Vector3<f64>)]) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let mass: f64 = parts.iter().map(|(l, _, _)| l.1).sum();
    let com = parts
        .iter()
        .map(|(l, r, o)| l.1 * (o + r * Vector3::from(l.2)))
        .sum::<Vector3<f64>>()
        / mass;
    let inertia = parts
        .iter()
        .map(|(l, r, o)| {
            let ri = r * rpy(l.3[0], l.3[1], l.3[2]);
            let d = o + r * Vector3::from(l.2) - com;
            ri * tensor(l.4) * ri.transpose()
                + l.1 * (d.norm_squared() * Matrix3::identity() - d * d.transpose())
        })
        .sum();
    (mass, com, inertia)
}

fn assert_properties(
    what: &str,
    got: &ffsms::spatial::MassProperties,
    want: &(f64, Vector3<f64>, Matrix3<f64>),
) {
    assert!(
        (got.mass - want.0).abs() <= 1e-13 * want.0,
        "{what}: mass {} vs {}",
        got.mass,
        want.0
    );
    assert!(
        (Vector3::from(got.com) - want.1).norm() <= 1e-14,
        "{what}: com {:?} vs {}",
        got.com,
        want.1
    );
    let i = spatial_common::matrix(&got.inertia);
    assert!(
        (i - want.2).abs().max() <= 1e-13 * want.2.abs().max(),
        "{what}: inertia {i} vs {}",
        want.2
    );
}

#[test]
fn branched_out_of_order_tree_with_fixed_joints() {
    let robot = Robot::from_urdf(&tree_urdf()).unwrap();
    // The description, from the URDF numbers by hand: bodies numbered by movable joints in
    // file order (a2 = 1, c1 = 2, a1 = 3); mount welded to the base, hand to a2, tool to c1.
    let [base, a1, a2, hand, mount, c1, tool] = &TREE_LINKS;
    let j = &TREE_JOINTS;
    let place = |row: &JointRow| (rpy(row.5[0], row.5[1], row.5[2]), Vector3::from(row.4));
    let (rm, om) = place(&j[3]);
    let id = (Matrix3::identity(), Vector3::zeros());
    assert_eq!(robot.dof(), 3);
    assert_eq!(
        robot.joints.iter().map(|j| j.parent).collect::<Vec<_>>(),
        [3, 0, 0]
    );
    assert_properties(
        "base",
        &robot.base,
        &merged(&[(base, id.0, id.1), (mount, rm, om)]),
    );
    let (rh, oh) = place(&j[4]);
    assert_properties(
        "a2",
        &robot.joints[0].inertia,
        &merged(&[(a2, id.0, id.1), (hand, rh, oh)]),
    );
    let (rt, ot) = place(&j[5]);
    assert_properties(
        "c1",
        &robot.joints[1].inertia,
        &merged(&[(c1, id.0, id.1), (tool, rt, ot)]),
    );
    assert_properties("a1", &robot.joints[2].inertia, &merged(&[(a1, id.0, id.1)]));
    let (r_c1, o_c1) = place(&j[1]);
    let placements = [place(&j[0]), (rm * r_c1, om + rm * o_c1), place(&j[2])];
    for (k, (r, o)) in placements.iter().enumerate() {
        let joint = &robot.joints[k];
        let got_r = spatial_common::matrix(&joint.origin_rotation);
        assert!(
            (got_r - r).abs().max() <= 1e-15,
            "joint {k}: rotation {got_r} vs {r}"
        );
        assert!(
            (Vector3::from(joint.origin_xyz) - o).norm() <= 1e-15,
            "joint {k}: origin"
        );
    }
    let axis = Vector3::from(robot.joints[0].axis);
    assert!(
        (axis - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() <= 1e-15,
        "axis {axis}"
    );
    let ee = robot.end_effector_frame().unwrap().clone();
    assert_eq!((ee.name.as_str(), ee.body), ("tool", 2));
    let hand_frame = robot.frames.iter().position(|f| f.name == "hand").unwrap();
    assert_eq!(robot.frames[hand_frame].body, 1);
    assert!((Vector3::from(robot.frames[hand_frame].origin_xyz) - oh).norm() <= 1e-15);
    assert!(
        (spatial_common::matrix(&robot.frames[hand_frame].rotation) - rh)
            .abs()
            .max()
            <= 1e-15
    );

    // The identities on this tree, for the tool and for the hand as end effector.
    let mut with_hand = robot.clone();
    with_hand.end_effector = Some(hand_frame);
    // Without an end-effector frame, J* is that of the last link's frame origin.
    let mut bare = robot.clone();
    bare.end_effector = None;
    let last_frame = ffsms::spatial::Frame {
        name: "last link".into(),
        body: robot.dof(),
        origin_xyz: [0.0; 3],
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };
    let mut reduced_bare = SpatialReducedModel::new(&bare).unwrap();
    let n = robot.dof();
    let mut reduced = SpatialReducedModel::new(&robot).unwrap();
    let mut reduced_hand = SpatialReducedModel::new(&with_hand).unwrap();
    let mut full = SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    let mut dx = vec![0.0; full.state_len()];
    let mut r = rng(9);
    let mut worst = Worst::default();
    for _ in 0..10 {
        let c = case(&mut r, n);
        let ctx = || {
            format!(
                "q = {:?}, qd = {:?}, h = {:?}, tau = {:?}",
                c.q, c.qd, c.h_cm, c.tau
            )
        };
        let p = pose(&robot, &attitude_matrix(&c.attitude), &c.r0, &c.q);
        let reference = p.reduced(&c.h_cm, &c.qd);
        let t = reduced.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        worst.record(
            "H* vs reference",
            rel_max(t.h.as_slice(), reference.h.as_slice()),
            1e-12,
            &ctx,
        );
        let base = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        let base_ref = [reference.omega0.as_slice(), reference.v0.as_slice()].concat();
        worst.record("base velocity vs reference", rel(&base, &base_ref), 1e-12, &ctx);
        let mut qdd = vec![0.0; n];
        let w_dot = reduced
            .joint_accelerations(&c.attitude, &c.h_cm, &c.q, &c.qd, &c.tau, &mut qdd)
            .unwrap();
        let (w_dot_ref, _, qdd_ref) = p.forward_dynamics(&reference.omega0, &reference.v0, &c.qd, &c.tau);
        worst.record(
            "qdd vs Newton-Euler",
            rel_max(&qdd, qdd_ref.as_slice()),
            1e-10,
            &ctx,
        );
        worst.record(
            "omega0_dot vs Newton-Euler",
            rel(w_dot.as_slice(), w_dot_ref.as_slice()),
            1e-10,
            &ctx,
        );
        let ic = SpatialInitialConditions::at_rest(c.attitude, c.q.clone(), c.qd.clone(), c.h_cm);
        let x = full.consistent_state(&ic).unwrap();
        full.state_derivative(x.as_slice(), &c.tau, &mut dx).unwrap();
        let qd_at = 15 + n;
        worst.record(
            "qdd full vs reduced",
            rel_max(&dx[qd_at..qd_at + n], &qdd),
            1e-10,
            &ctx,
        );
        for (model, frame) in [
            (&mut reduced, &ee),
            (&mut reduced_hand, &with_hand.frames[hand_frame]),
            (&mut reduced_bare, &last_frame),
        ] {
            let jac = model
                .generalized_jacobian(&c.attitude, &c.h_cm, &c.q)
                .unwrap()
                .clone();
            record_end_effector(
                &mut worst,
                &p,
                frame,
                &jac,
                &reference.omega0,
                &reference.v0,
                &c.qd,
                &ctx,
            );
        }
    }
    worst.print("tree");
}
