//! Bad URDF given to `ffsms::spatial`: documents that no free-floating robot can come from
//! (missing or unphysical mass properties, unsupported or dangling joints, a tree that is not
//! one, duplicate names, text that is not a URDF document, a file that does not exist). Each
//! must give an error that names the fault (and, where the error carries a location, the right
//! line), never a panic.
//!
//! The helpers are in `spatial_bad_input_common`; bad model inputs and appendages are checked
//! in `spatial_bad_inputs.rs`, hand-edited robots in `spatial_bad_description.rs`.

mod spatial_bad_input_common;

use std::path::Path;

use ffsms::spatial::{Location, Robot, RobotError};
use spatial_bad_input_common::{
    assert_message, inertial, joint, link, link_with, location_of, revolute, robot, small, spart,
    spart_without_inertial, urdf_error,
};

// ---------------------------------------------------------------------------------------------
// The baseline: the helpers' robot is valid (so every error below is due to the one change).

#[test]
fn the_small_robot_and_spart_are_valid() {
    let small = Robot::from_urdf(&robot(&small())).expect("the small robot is valid");
    assert_eq!(small.dof(), 2);
    let spart = spart();
    assert_eq!(spart.dof(), 7);
    assert!(spart.validate().is_ok());
}

// ---------------------------------------------------------------------------------------------
// URDF: mass properties.

#[test]
fn urdf_movable_link_without_inertial() {
    let text = spart_without_inertial("Link_3");
    let error = urdf_error(&text);
    let RobotError::MissingInertial { link, location } = &error else {
        panic!("expected MissingInertial, got {error:?}: {error}");
    };
    assert_eq!(link, "Link_3");
    // designs/spart_7dof.urdf: `  <link name="Link_3">` is line 155.
    assert_eq!(*location, Some(Location { line: 155, column: 3 }));
    assert_eq!(*location, Some(location_of(&text, "<link name=\"Link_3\">")));
    assert_message(&error, &["Link_3", "line 155", "<inertial>"]);
}

#[test]
fn urdf_fixed_joint_child_without_inertial() {
    let text = spart_without_inertial("Link_EE");
    let error = urdf_error(&text);
    let RobotError::MissingInertial { link, location } = &error else {
        panic!("expected MissingInertial, got {error:?}: {error}");
    };
    assert_eq!(link, "Link_EE");
    assert_eq!(*location, Some(Location { line: 372, column: 3 }));
    assert_message(&error, &["Link_EE", "line 372"]);
}

#[test]
fn urdf_self_closing_link_without_inertial() {
    let mut elements = small();
    elements[2] = "  <link name=\"L2\"/>\n".to_string();
    let text = robot(&elements);
    let error = urdf_error(&text);
    let RobotError::MissingInertial { link, location } = &error else {
        panic!("expected MissingInertial, got {error:?}: {error}");
    };
    assert_eq!(link, "L2");
    assert_eq!(*location, Some(location_of(&text, "<link name=\"L2\"/>")));
    assert_message(
        &error,
        &[
            "L2",
            &format!("line {}", location_of(&text, "<link name=\"L2\"").line),
        ],
    );
}

fn mass_error(mass: &str) -> RobotError {
    let mut elements = small();
    elements[1] = link_with("L1", &inertial(mass, ["0.3", "0.4", "0.5"]));
    urdf_error(&robot(&elements))
}

#[test]
fn urdf_zero_mass() {
    let error = mass_error("0");
    let RobotError::NonPositiveMass { link, mass, .. } = &error else {
        panic!("expected NonPositiveMass, got {error:?}: {error}");
    };
    assert_eq!((link.as_str(), *mass), ("L1", 0.0));
    assert_message(&error, &["L1", "mass 0"]);
}

#[test]
fn urdf_negative_mass() {
    let error = mass_error("-2.5");
    let RobotError::NonPositiveMass { link, mass, .. } = &error else {
        panic!("expected NonPositiveMass, got {error:?}: {error}");
    };
    assert_eq!((link.as_str(), *mass), ("L1", -2.5));
    assert_message(&error, &["L1", "-2.5"]);
}

#[test]
fn urdf_nan_inertia_entry() {
    let mut elements = small();
    elements[2] = link_with("L2", &inertial("4", ["0.3", "nan", "0.5"]));
    let error = urdf_error(&robot(&elements));
    // urdf-rs parses "nan" (f64::from_str), so ffsms sees the NaN.
    let RobotError::NonFinite { element } = &error else {
        panic!("expected NonFinite, got {error:?}: {error}");
    };
    assert!(element.contains("L2"), "{element}");
    assert_message(&error, &["link L2", "not a finite number"]);
}

#[test]
fn urdf_nan_mass() {
    let error = mass_error("NaN");
    assert!(
        matches!(&error, RobotError::NonFinite { element } if element.contains("L1")),
        "{error:?}"
    );
    assert_message(&error, &["L1"]);
}

#[test]
fn urdf_inertia_violating_the_triangle_inequality() {
    let mut elements = small();
    elements[1] = link_with("L1", &inertial("4", ["0.1", "0.1", "1.0"]));
    let error = urdf_error(&robot(&elements));
    let RobotError::BadInertia { link, reason, .. } = &error else {
        panic!("expected BadInertia, got {error:?}: {error}");
    };
    assert_eq!(link, "L1");
    assert!(reason.contains("sum of the other two"), "{reason}");
    assert_message(&error, &["link L1", "not physical"]);
}

#[test]
fn urdf_inertia_with_a_negative_diagonal() {
    let mut elements = small();
    elements[2] = link_with("L2", &inertial("4", ["-0.1", "1.0", "1.0"]));
    let error = urdf_error(&robot(&elements));
    let RobotError::BadInertia { link, reason, .. } = &error else {
        panic!("expected BadInertia, got {error:?}: {error}");
    };
    assert_eq!(link, "L2");
    assert!(reason.contains("non-negative"), "{reason}");
    assert_message(&error, &["link L2", "not physical"]);
}

#[test]
fn urdf_base_with_zero_mass() {
    let mut elements = small();
    elements[0] = link_with("base", &inertial("0", ["10", "12", "14"]));
    let error = urdf_error(&robot(&elements));
    assert!(
        matches!(&error, RobotError::NonPositiveMass { link, .. } if link == "base"),
        "{error:?}"
    );
    assert_message(&error, &["link base"]);
}

// ---------------------------------------------------------------------------------------------
// URDF: joints.

fn assert_unsupported(kind: &str) {
    let mut elements = small();
    elements[4] = joint("j2", kind, "L1", "L2", "1 0 0");
    let text = robot(&elements);
    let error = urdf_error(&text);
    let RobotError::UnsupportedJoint {
        joint,
        kind: got,
        location,
    } = &error
    else {
        panic!("expected UnsupportedJoint for a {kind} joint, got {error:?}: {error}");
    };
    assert_eq!((joint.as_str(), got.as_str()), ("j2", kind));
    let expected = location_of(&text, "<joint name=\"j2\"");
    assert_eq!(*location, Some(expected));
    assert_message(&error, &["joint j2", kind, &format!("line {}", expected.line)]);
}

#[test]
fn urdf_prismatic_joint() {
    assert_unsupported("prismatic");
}

#[test]
fn urdf_floating_joint() {
    assert_unsupported("floating");
}

#[test]
fn urdf_planar_joint() {
    assert_unsupported("planar");
}

/// A `<transmission>` names its joint with a `<joint name=...>` child element; the location of
/// an error must still be the robot's `<joint>` element, not the transmission's.
#[test]
fn urdf_location_of_a_joint_that_a_transmission_also_names() {
    let mut elements = small();
    elements[4] = joint("j2", "prismatic", "L1", "L2", "1 0 0");
    elements.push(
        "  <transmission name=\"t2\">\n    <type>transmission_interface/SimpleTransmission</type>\n    \
         <joint name=\"j2\">\n      <hardwareInterface>EffortJointInterface</hardwareInterface>\n    </joint>\n    \
         <actuator name=\"m2\">\n      <mechanicalReduction>1</mechanicalReduction>\n    </actuator>\n  \
         </transmission>\n"
            .to_string(),
    );
    let text = robot(&elements);
    let error = urdf_error(&text);
    let RobotError::UnsupportedJoint { joint, location, .. } = &error else {
        panic!("expected UnsupportedJoint, got {error:?}: {error}");
    };
    assert_eq!(joint, "j2");
    let expected = location_of(&text, "<joint name=\"j2\" type=\"prismatic\"");
    assert_eq!(
        *location,
        Some(expected),
        "the location must be the <joint> element of the robot (line {}), not the transmission's",
        expected.line
    );
}

fn assert_unknown_link(role: &str, elements: Vec<String>) {
    let text = robot(&elements);
    let error = urdf_error(&text);
    let RobotError::UnknownLink {
        joint,
        role: got,
        link,
        location,
    } = &error
    else {
        panic!("expected UnknownLink, got {error:?}: {error}");
    };
    assert_eq!((joint.as_str(), *got, link.as_str()), ("j2", role, "Ghost"));
    let expected = location_of(&text, "<joint name=\"j2\"");
    assert_eq!(*location, Some(expected));
    assert_message(
        &error,
        &["joint j2", role, "Ghost", &format!("line {}", expected.line)],
    );
}

#[test]
fn urdf_joint_naming_an_unknown_child_link() {
    let mut elements = small();
    elements[4] = revolute("j2", "L1", "Ghost");
    elements.remove(2);
    assert_unknown_link("child", elements);
}

#[test]
fn urdf_joint_naming_an_unknown_parent_link() {
    let mut elements = small();
    elements[4] = revolute("j2", "Ghost", "L2");
    assert_unknown_link("parent", elements);
}

#[test]
fn urdf_zero_axis() {
    let mut elements = small();
    elements[4] = joint("j2", "revolute", "L1", "L2", "0 0 0");
    let error = urdf_error(&robot(&elements));
    let RobotError::BadAxis { joint, norm, .. } = &error else {
        panic!("expected BadAxis, got {error:?}: {error}");
    };
    assert_eq!((joint.as_str(), *norm), ("j2", 0.0));
    assert_message(&error, &["joint j2", "norm 0"]);
}

#[test]
fn urdf_no_movable_joint() {
    let text = robot(&[
        link_with("base", &inertial("100", ["10", "12", "14"])),
        link("L1"),
        joint("weld", "fixed", "base", "L1", "1 0 0"),
    ]);
    let error = urdf_error(&text);
    assert_eq!(
        error,
        RobotError::NoJoints {
            robot: "small".to_string()
        }
    );
    assert_message(&error, &["small", "no revolute or continuous joint"]);
}

#[test]
fn urdf_single_link_and_no_joint() {
    let error = urdf_error(&robot(&[link("lonely")]));
    assert!(
        matches!(&error, RobotError::NoJoints { robot } if robot == "small"),
        "{error:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// URDF: the tree.

#[test]
fn urdf_cycle_behind_a_root() {
    // base → L1 is fine; A and B are each the other's child.
    let text = robot(&[
        link_with("base", &inertial("100", ["10", "12", "14"])),
        link("L1"),
        link("A"),
        link("B"),
        revolute("j1", "base", "L1"),
        revolute("jab", "A", "B"),
        revolute("jba", "B", "A"),
    ]);
    let error = urdf_error(&text);
    let RobotError::Cycle { links } = &error else {
        panic!("expected Cycle, got {error:?}: {error}");
    };
    assert_eq!(links, &["A".to_string(), "B".to_string()]);
    assert_message(&error, &["cycle", "A, B"]);
}

#[test]
fn urdf_cycle_with_no_root() {
    let mut elements = small();
    elements.push(revolute("j3", "L2", "base"));
    let error = urdf_error(&robot(&elements));
    let RobotError::Cycle { links } = &error else {
        panic!("expected Cycle, got {error:?}: {error}");
    };
    assert_eq!(links.len(), 3, "{links:?}");
    assert_message(&error, &["cycle", "base", "L1", "L2"]);
}

#[test]
fn urdf_two_roots() {
    let mut elements = small();
    elements.push(link("Stray"));
    let error = urdf_error(&robot(&elements));
    let RobotError::SeveralRoots { roots } = &error else {
        panic!("expected SeveralRoots, got {error:?}: {error}");
    };
    assert_eq!(roots, &["base".to_string(), "Stray".to_string()]);
    assert_message(&error, &["2 root links", "base, Stray"]);
}

#[test]
fn urdf_link_child_of_two_joints() {
    let mut elements = small();
    elements.push(revolute("j3", "base", "L2"));
    let error = urdf_error(&robot(&elements));
    assert_eq!(
        error,
        RobotError::TwoParents {
            link: "L2".to_string(),
            first: "j2".to_string(),
            second: "j3".to_string()
        }
    );
    assert_message(&error, &["link L2", "j2", "j3"]);
}

#[test]
fn urdf_duplicate_link_names() {
    let mut elements = small();
    elements.insert(3, link("L2"));
    let error = urdf_error(&robot(&elements));
    assert_eq!(
        error,
        RobotError::DuplicateName {
            kind: "link",
            name: "L2".to_string()
        }
    );
    assert_message(&error, &["two links are named L2"]);
}

#[test]
fn urdf_duplicate_joint_names() {
    let mut elements = small();
    elements[4] = revolute("j1", "L1", "L2");
    let error = urdf_error(&robot(&elements));
    assert_eq!(
        error,
        RobotError::DuplicateName {
            kind: "joint",
            name: "j1".to_string()
        }
    );
    assert_message(&error, &["two joints are named j1"]);
}

// ---------------------------------------------------------------------------------------------
// URDF: not a document.

#[test]
fn urdf_unclosed_tag() {
    // L1's <link> is never closed: the document ends inside it.
    let mut elements = small();
    elements[1] = elements[1].replace("  </link>\n", "");
    let text = robot(&elements);
    let error = urdf_error(&text);
    let RobotError::Xml { message } = &error else {
        panic!("expected Xml, got {error:?}: {error}");
    };
    assert!(
        message.contains("link"),
        "the message {message:?} does not name the unclosed <link>"
    );
    assert_message(&error, &["cannot be parsed"]);
}

#[test]
fn urdf_unclosed_tag_at_end_of_document() {
    let text = "<?xml version=\"1.0\"?>\n<robot name=\"small\">\n  <link name=\"base\">\n";
    let error = urdf_error(text);
    let RobotError::Xml { message } = &error else {
        panic!("expected Xml, got {error:?}: {error}");
    };
    assert!(
        message.contains("robot") || message.contains("link"),
        "the message {message:?} does not name the unclosed element"
    );
}

#[test]
fn urdf_truncated_inside_a_tag_with_non_ascii_names() {
    // The scan's location must not slice through a multi-byte character.
    let text = "<?xml version=\"1.0\"?>\n<robot name=\"bras\">\n  <link name=\"épaule\">\n  <joint name=\"coude\u{301}";
    let error = urdf_error(text);
    assert!(matches!(error, RobotError::Xml { .. }), "{error:?}");
}

#[test]
fn urdf_empty_string() {
    let error = urdf_error("");
    let RobotError::Xml { message } = &error else {
        panic!("expected Xml, got {error:?}: {error}");
    };
    assert!(!message.trim().is_empty(), "empty message");
    assert_message(&error, &["cannot be parsed"]);
}

/// A `<robot>` with no link at all has no cycle: the error must not claim one.
#[test]
fn urdf_robot_with_no_links() {
    let error = urdf_error("<?xml version=\"1.0\"?>\n<robot name=\"small\">\n</robot>\n");
    assert!(
        !matches!(error, RobotError::Cycle { .. }),
        "a robot with no links is reported as a cycle: {error:?}: {error}"
    );
    assert!(!error.to_string().contains("cycle"), "{error}");
}

/// A document whose root element is not `<robot>` is not a URDF.
#[test]
fn urdf_document_that_is_not_a_robot() {
    let error =
        urdf_error("<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n  <model name=\"arm\"/>\n</sdf>\n");
    assert!(
        matches!(error, RobotError::Xml { .. }),
        "a document without <robot> must be an Xml error naming <robot>, got {error:?}: {error}"
    );
    assert_message(&error, &["robot"]);
}

#[test]
fn urdf_file_that_does_not_exist() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("no/such/robot.urdf");
    let error = Robot::from_urdf_file(&path).expect_err("a missing file is an error");
    let RobotError::Io { path: got, message } = &error else {
        panic!("expected Io, got {error:?}: {error}");
    };
    assert_eq!(got, &path.display().to_string());
    assert!(!message.is_empty());
    assert_message(&error, &[&path.display().to_string(), "cannot read"]);
}

/// A point-mass tool on a fixed joint (zero inertia tensor, as in many ROS descriptions) is
/// a valid link: only the merged bodies must have a positive definite inertia.
#[test]
fn urdf_point_mass_tool_on_a_fixed_joint_is_accepted() {
    let mut elements = small();
    elements.push(link_with("tool", &inertial("0.5", ["0", "0", "0"])));
    elements.push(joint("tool_joint", "fixed", "L2", "tool", "0 0 1"));
    let parsed = Robot::from_urdf(&robot(&elements)).expect("a point-mass tool is accepted");
    assert_eq!(parsed.dof(), 2);
    assert!((parsed.joints[1].inertia.mass - 4.5).abs() < 1e-12);
    assert_eq!(parsed.end_effector_frame().map(|f| f.name.as_str()), Some("tool"));
    // A moving link that is a point mass alone is still refused: its body has no inertia.
    let mut point = small();
    point[2] = link_with("L2", &inertial("4", ["0", "0", "0"]));
    let error = urdf_error(&robot(&point));
    assert!(matches!(error, RobotError::BadInertia { .. }), "{error:?}");
}
