//! Robot descriptions given to `ffsms::spatial` other than as a URDF listed in order.
//!
//! Hand-edited (deserialised, RON) robots that are not a valid free-floating robot must be
//! refused, by `Robot::validate` and by the models alike, with an error that names the fault,
//! never a panic or a silent non-finite result.
//!
//! Also: joints listed child before parent are a valid tree and must give the same H* as the
//! same robot listed in order, and a RON round trip of SPART's robot must change nothing.
//!
//! The helpers are in `spatial_bad_input_common`.

mod spatial_bad_input_common;

use ffsms::nalgebra::{DMatrix, UnitQuaternion};
use ffsms::spatial::{BaseAppendages, Robot, RobotError, SpatialFullModel, SpatialReducedModel};
use spatial_bad_input_common::{Q, assert_message, h_cm, replace_once, robot, spart};

// ---------------------------------------------------------------------------------------------
// URDF: joints listed child before parent.

const ORDERED_LINKS: [&str; 5] = [
    r#"  <link name="base">
    <inertial>
      <origin rpy="0.1 -0.2 0.3" xyz="0.02 -0.01 0.03"/>
      <mass value="120"/>
      <inertia ixx="20" ixy="0.5" ixz="-0.3" iyy="25" iyz="0.2" izz="30"/>
    </inertial>
  </link>
"#,
    r#"  <link name="L1">
    <inertial>
      <origin rpy="0 0.4 0" xyz="0.1 0.05 0.3"/>
      <mass value="6"/>
      <inertia ixx="0.5" ixy="0.01" ixz="0" iyy="0.45" iyz="0.02" izz="0.1"/>
    </inertial>
  </link>
"#,
    r#"  <link name="L2">
    <inertial>
      <origin rpy="0.3 0 -0.2" xyz="0.4 0 0.05"/>
      <mass value="4"/>
      <inertia ixx="0.05" ixy="0" ixz="0.01" iyy="0.6" iyz="0" izz="0.6"/>
    </inertial>
  </link>
"#,
    r#"  <link name="L3">
    <inertial>
      <origin rpy="0 0 0.5" xyz="0 0.2 0.1"/>
      <mass value="3"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.2"/>
    </inertial>
  </link>
"#,
    r#"  <link name="tool">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.02"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.003"/>
    </inertial>
  </link>
"#,
];

/// j1 base → L1, j2 L1 → L2, j3 L2 → L3, and the fixed tool on L3, in that order.
const ORDERED_JOINTS: [&str; 4] = [
    r#"  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="L1"/>
    <origin rpy="0.3 0 0.2" xyz="0.8 0.1 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
"#,
    r#"  <joint name="j2" type="continuous">
    <parent link="L1"/>
    <child link="L2"/>
    <origin rpy="-1.2 0.1 0" xyz="0 0.2 0.4"/>
    <axis xyz="0 1 0"/>
  </joint>
"#,
    r#"  <joint name="j3" type="revolute">
    <parent link="L2"/>
    <child link="L3"/>
    <origin rpy="0 0.7 0" xyz="0.6 0 0.1"/>
    <axis xyz="0.6 0 0.8"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
"#,
    r#"  <joint name="tool_mount" type="fixed">
    <parent link="L3"/>
    <child link="tool"/>
    <origin rpy="0 0 0.3" xyz="0.3 0 0"/>
  </joint>
"#,
];

/// The three-joint robot with its joint elements in `order` (indices into ORDERED_JOINTS).
fn three_joints(order: [usize; 4]) -> String {
    let elements: Vec<String> = ORDERED_LINKS
        .iter()
        .map(|s| s.to_string())
        .chain(order.iter().map(|&k| ORDERED_JOINTS[k].to_string()))
        .collect();
    robot(&elements)
}

/// The reversed listing: tool_mount, j3, j2, j1 (every joint before its parent's joint).
const REVERSED: [usize; 4] = [3, 2, 1, 0];

#[test]
fn joints_listed_child_before_parent_are_accepted() {
    let ordered = Robot::from_urdf(&three_joints([0, 1, 2, 3])).expect("the ordered robot is valid");
    let reversed = Robot::from_urdf(&three_joints(REVERSED)).expect("the reversed listing is a valid tree");
    let names = |r: &Robot| r.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&ordered), ["j1", "j2", "j3"]);
    // q is in URDF order.
    assert_eq!(names(&reversed), ["j3", "j2", "j1"]);
    assert!((ordered.total_mass() - reversed.total_mass()).abs() < 1e-12);
    assert_eq!(
        reversed.end_effector_frame().map(|f| f.name.as_str()),
        Some("tool")
    );
}

/// Joint k of the reversed robot is joint `PERMUTATION[k]` of the ordered one.
const PERMUTATION: [usize; 3] = [2, 1, 0];

fn assert_matrix_permuted(what: &str, ordered: &DMatrix<f64>, reversed: &DMatrix<f64>) {
    let scale = ordered.abs().max();
    for i in 0..3 {
        for j in 0..3 {
            let (a, b) = (reversed[(i, j)], ordered[(PERMUTATION[i], PERMUTATION[j])]);
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "{what}[{i}][{j}]: reversed {a} vs ordered {b}"
            );
        }
    }
}

#[test]
fn joints_listed_child_before_parent_give_the_same_reduced_inertia() {
    let ordered = Robot::from_urdf(&three_joints([0, 1, 2, 3])).expect("valid");
    let reversed = Robot::from_urdf(&three_joints(REVERSED)).expect("valid");
    let mut mo = SpatialReducedModel::new(&ordered).expect("model");
    let mut mr = SpatialReducedModel::new(&reversed).expect("model");
    for q in [[0.0, 0.0, 0.0], [0.4, -1.1, 0.7], [2.5, 0.3, -2.0]] {
        let q_reversed: Vec<f64> = PERMUTATION.iter().map(|&k| q[k]).collect();
        let h_ordered = mo.reduced_inertia(&q).expect("H*").clone();
        let h_reversed = mr.reduced_inertia(&q_reversed).expect("H*").clone();
        assert!(h_ordered.abs().max() > 0.1, "H* is not trivial");
        assert_matrix_permuted("H*", &h_ordered, &h_reversed);
    }
}

#[test]
fn joints_listed_child_before_parent_give_the_same_bias_and_jacobian() {
    let ordered = Robot::from_urdf(&three_joints([0, 1, 2, 3])).expect("valid");
    let reversed = Robot::from_urdf(&three_joints(REVERSED)).expect("valid");
    let mut mo = SpatialReducedModel::new(&ordered).expect("model");
    let mut mr = SpatialReducedModel::new(&reversed).expect("model");
    let attitude = UnitQuaternion::from_euler_angles(0.2, -0.4, 0.9);
    let q = [0.4, -1.1, 0.7];
    let qd = [0.3, -0.2, 0.5];
    let perm = |v: &[f64; 3]| PERMUTATION.iter().map(|&k| v[k]).collect::<Vec<f64>>();
    let to = mo.terms(&attitude, &h_cm(), &q, &qd).expect("terms").clone();
    let tr = mr
        .terms(&attitude, &h_cm(), &perm(&q), &perm(&qd))
        .expect("terms")
        .clone();
    for (k, &o) in PERMUTATION.iter().enumerate() {
        assert!((tr.c_h[k] - to.c_h[o]).abs() < 1e-12, "c_h[{k}]");
        assert!((tr.g_h[k] - to.g_h[o]).abs() < 1e-12, "g_h[{k}]");
    }
    assert!((tr.omega0 - to.omega0).norm() < 1e-12);
    assert!((tr.v0 - to.v0).norm() < 1e-12);
    let jo = mo
        .generalized_jacobian(&attitude, &h_cm(), &q)
        .expect("J*")
        .clone();
    let jr = mr
        .generalized_jacobian(&attitude, &h_cm(), &perm(&q))
        .expect("J*")
        .clone();
    assert!((jo.position - jr.position).norm() < 1e-12);
    for (k, &o) in PERMUTATION.iter().enumerate() {
        assert!(
            (jr.linear.column(k) - jo.linear.column(o)).norm() < 1e-12,
            "J* linear column {k}"
        );
        assert!(
            (jr.angular.column(k) - jo.angular.column(o)).norm() < 1e-12,
            "J* angular column {k}"
        );
    }
    assert!((jo.drift_linear - jr.drift_linear).norm() < 1e-12);
    assert!((jo.drift_angular - jr.drift_angular).norm() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Robots from a controller file (RON).

fn spart_via_ron() -> Robot {
    let text = ron::to_string(&spart()).expect("serialises");
    ron::from_str(&text).expect("deserialises")
}

/// `robot` must be refused, by `validate` and by the models, with the same error.
fn refused(robot: &Robot) -> RobotError {
    let error = robot.validate().expect_err("validate refuses it");
    let reduced = SpatialReducedModel::new(robot)
        .map(|_| ())
        .expect_err("the reduced model refuses it");
    assert_eq!(reduced, error);
    let full = SpatialFullModel::new(robot, &BaseAppendages::default())
        .map(|_| ())
        .expect_err("the full model refuses it");
    assert_eq!(full, error);
    error
}

#[test]
fn ron_robot_with_parents_forming_a_cycle() {
    let mut robot = spart_via_ron();
    // Joint_1 mounted on Link_7: 1 → 2 → … → 7 → 1, nothing reaches the base.
    robot.joints[0].parent = 7;
    let error = refused(&robot);
    let RobotError::Cycle { links } = &error else {
        panic!("expected Cycle, got {error:?}: {error}");
    };
    assert_eq!(links.len(), 7, "{links:?}");
    assert_message(&error, &["cycle", "Link_1", "Link_7"]);
}

#[test]
fn ron_robot_with_a_two_joint_cycle() {
    let mut robot = spart_via_ron();
    // Joint_2 on Link_3 and Joint_3 on Link_2.
    robot.joints[1].parent = 3;
    robot.joints[2].parent = 2;
    let error = refused(&robot);
    let RobotError::Cycle { links } = &error else {
        panic!("expected Cycle, got {error:?}: {error}");
    };
    assert!(links.contains(&"Link_2".to_string()) && links.contains(&"Link_3".to_string()));
    assert!(!links.contains(&"Link_1".to_string()), "{links:?}");
    assert_message(&error, &["cycle", "Link_2", "Link_3"]);
}

#[test]
fn ron_robot_with_a_joint_mounted_on_its_own_link() {
    let mut robot = spart_via_ron();
    robot.joints[3].parent = 4;
    let error = refused(&robot);
    assert_message(&error, &["Joint_4"]);
    // Joint_4 moves body 4 itself: a loop, not a question of order (parents listed after
    // their children are accepted).
    let message = error.to_string();
    assert!(
        !message.contains("before it"),
        "misleading message for a joint mounted on its own link: {message:?}"
    );
}

#[test]
fn ron_robot_with_a_parent_index_out_of_range() {
    let mut robot = spart_via_ron();
    robot.joints[2].parent = 99;
    let error = refused(&robot);
    assert!(
        matches!(&error, RobotError::BadParent { joint, parent: 99, .. } if joint == "Joint_3"),
        "{error:?}"
    );
    assert_message(&error, &["Joint_3", "99"]);
    // Body 99 does not exist (the robot has bodies 0 to 7), and `validate` accepts parents
    // listed after their children, so the message must not blame the order.
    let message = error.to_string();
    assert!(
        !message.contains("before it"),
        "misleading message for a parent index that does not exist: {message:?}"
    );
}

#[test]
fn ron_robot_with_the_first_parent_index_past_the_last_body() {
    let mut robot = spart_via_ron();
    robot.joints[6].parent = 8;
    let error = refused(&robot);
    assert!(
        matches!(&error, RobotError::BadParent { joint, parent: 8, .. } if joint == "Joint_7"),
        "{error:?}"
    );
}

#[test]
fn ron_robot_with_a_non_unit_axis() {
    let mut robot = spart_via_ron();
    robot.joints[4].axis = [0.0, 0.0, 2.0];
    let error = refused(&robot);
    assert_eq!(
        error,
        RobotError::BadAxis {
            joint: "Joint_5".to_string(),
            norm: 2.0,
            location: None,
        }
    );
    assert_message(&error, &["joint Joint_5", "norm 2"]);
}

#[test]
fn ron_robot_with_non_positive_masses() {
    for mass in [0.0, -10.0] {
        let mut robot = spart_via_ron();
        robot.joints[1].inertia.mass = mass;
        let error = refused(&robot);
        assert_eq!(
            error,
            RobotError::NonPositiveMass {
                link: "Link_2".to_string(),
                mass,
                location: None,
            }
        );
        assert_message(&error, &["link Link_2"]);
    }
    let mut robot = spart_via_ron();
    robot.base.mass = 0.0;
    let error = refused(&robot);
    assert!(
        matches!(&error, RobotError::NonPositiveMass { link, .. } if link == "Chaser_Base"),
        "{error:?}"
    );
}

#[test]
fn ron_robot_with_a_nan_in_the_text() {
    let text = ron::to_string(&spart()).expect("serialises");
    // The first joint's origin x (1.5 in the URDF) becomes NaN in the controller file.
    let text = replace_once(&text, "origin_xyz:(1.5,", "origin_xyz:(NaN,");
    let robot: Robot = ron::from_str(&text).expect("RON reads NaN");
    let error = refused(&robot);
    assert_eq!(
        error,
        RobotError::NonFinite {
            element: "joint Joint_1".to_string()
        }
    );
}

#[test]
fn ron_robot_with_an_end_effector_past_the_frames() {
    let mut robot = spart_via_ron();
    robot.end_effector = Some(robot.frames.len());
    let error = refused(&robot);
    assert_eq!(error, RobotError::NoSuchFrame { index: 1 });
}

#[test]
fn ron_round_trip_of_spart_changes_nothing() {
    let robot = spart();
    let text = ron::ser::to_string(&robot).expect("serialises");
    let back: Robot = ron::from_str(&text).expect("deserialises");
    assert_eq!(back, robot);
    let mut a = SpatialReducedModel::new(&robot).expect("model");
    let mut b = SpatialReducedModel::new(&back).expect("model");
    let ha = a.reduced_inertia(&Q).expect("H*").clone();
    let hb = b.reduced_inertia(&Q).expect("H*").clone();
    assert_eq!(ha, hb);
    // Pretty RON too (what a hand-edited controller file would hold).
    let pretty = ron::ser::to_string_pretty(&robot, ron::ser::PrettyConfig::default()).expect("serialises");
    let back: Robot = ron::from_str(&pretty).expect("deserialises");
    assert_eq!(back, robot);
}

#[test]
fn ron_robot_with_a_joint_rotation_that_is_not_a_rotation() {
    let mut robot = spart_via_ron();
    robot.joints[2].origin_rotation = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.3]];
    let error = refused(&robot);
    assert!(matches!(error, RobotError::NotARotation { .. }), "{error:?}");
    assert_message(&error, &["joint Joint_3: origin_rotation", "not a rotation"]);
    let mut mirrored = spart_via_ron();
    mirrored.joints[0].origin_rotation = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_message(&refused(&mirrored), &["det = -1"]);
}

#[test]
fn ron_robot_with_a_bad_frame() {
    let mut robot = spart_via_ron();
    robot.frames[0].origin_xyz[1] = f64::NAN;
    assert_message(&refused(&robot), &["frame Link_EE", "not a finite number"]);
    let mut skewed = spart_via_ron();
    skewed.frames[0].rotation[0][1] = 0.5;
    assert_message(&refused(&skewed), &["frame Link_EE: rotation", "not a rotation"]);
}
