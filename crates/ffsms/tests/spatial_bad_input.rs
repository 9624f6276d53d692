//! Bad inputs to `ffsms::spatial`: URDF that no free-floating robot can come from, model
//! inputs of the wrong length or with non-finite values, invalid base appendages and
//! hand-edited (deserialised) robots. Each must give an error that names the fault (and, where
//! the error carries a location, the right line), never a panic or a silent non-finite result.
//!
//! Also: joints listed child before parent are a valid tree and must give the same H* as the
//! same robot listed in order, and a RON round trip of SPART's robot must change nothing.

use std::path::{Path, PathBuf};

use ffsms::ModelError;
use ffsms::nalgebra::{DMatrix, UnitQuaternion, Vector3};
use ffsms::spatial::{
    BaseAppendages, Location, Robot, RobotError, SpatialFullModel, SpatialInitialConditions, SpatialPanel,
    SpatialReducedModel, SpatialSlosh, attitude_from_wxyz,
};

// ---------------------------------------------------------------------------------------------
// Helpers.

fn spart_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf")
}

fn spart_text() -> String {
    std::fs::read_to_string(spart_path()).expect("designs/spart_7dof.urdf is readable")
}

fn spart() -> Robot {
    Robot::from_urdf_file(&spart_path()).expect("SPART's URDF is valid")
}

/// SPART's joint angles and rates used throughout (rad, rad/s).
const Q: [f64; 7] = [0.3, -0.7, 1.1, 0.4, -1.3, 0.8, 0.2];
const QD: [f64; 7] = [0.05, -0.02, 0.03, 0.01, -0.04, 0.02, 0.06];

/// The 1-based line and column (in characters) where `needle` first occurs in `text`.
fn location_of(text: &str, needle: &str) -> Location {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} is not in the text"));
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Location { line, column }
}

/// `text` with its only occurrence of `from` replaced by `to`.
fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from} must occur exactly once");
    text.replacen(from, to, 1)
}

/// SPART's URDF with the `<inertial>` block of `link` removed.
fn spart_without_inertial(link: &str) -> String {
    let text = spart_text();
    let start = text
        .find(&format!("<link name=\"{link}\">"))
        .expect("the link exists");
    let open = start
        + text[start..]
            .find("<inertial>")
            .expect("the link has an inertial");
    let close = open + text[open..].find("</inertial>").expect("closed") + "</inertial>".len();
    assert!(
        !text[start..open].contains("</link>"),
        "the inertial found belongs to {link}"
    );
    format!("{}{}", &text[..open], &text[close..])
}

/// An `<inertial>` block.
fn inertial(mass: &str, diagonal: [&str; 3]) -> String {
    format!(
        "    <inertial>\n      <origin rpy=\"0.1 0 0.2\" xyz=\"0.05 0.1 0.2\"/>\n      <mass value=\"{mass}\"/>\n      \
         <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>\n    </inertial>\n",
        diagonal[0], diagonal[1], diagonal[2]
    )
}

/// A link with a valid inertial.
fn link(name: &str) -> String {
    link_with(name, &inertial("4", ["0.3", "0.4", "0.5"]))
}

/// A link with the given body (inertial or nothing).
fn link_with(name: &str, body: &str) -> String {
    format!("  <link name=\"{name}\">\n{body}  </link>\n")
}

/// A joint with the given type, parent, child and axis.
fn joint(name: &str, kind: &str, parent: &str, child: &str, axis: &str) -> String {
    format!(
        "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    \
         <origin rpy=\"0.2 -0.3 0.1\" xyz=\"0.4 0.1 -0.2\"/>\n    <axis xyz=\"{axis}\"/>\n  </joint>\n"
    )
}

fn revolute(name: &str, parent: &str, child: &str) -> String {
    joint(name, "revolute", parent, child, "0 0 1")
}

/// A URDF document of the given elements.
fn robot(elements: &[String]) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"small\">\n{}</robot>\n",
        elements.concat()
    )
}

/// The small valid robot: base → L1 → L2 on revolute joints j1, j2.
fn small() -> Vec<String> {
    vec![
        link_with("base", &inertial("100", ["10", "12", "14"])),
        link("L1"),
        link("L2"),
        revolute("j1", "base", "L1"),
        revolute("j2", "L1", "L2"),
    ]
}

/// The error `Robot::from_urdf` gives for `text` (a test failure if it accepts it).
fn urdf_error(text: &str) -> RobotError {
    match Robot::from_urdf(text) {
        Ok(robot) => panic!(
            "accepted: robot {} with {} joints from\n{text}",
            robot.name,
            robot.dof()
        ),
        Err(e) => e,
    }
}

/// Asserts that `error`'s message contains each of `parts`.
fn assert_message(error: &impl std::fmt::Display, parts: &[&str]) {
    let message = error.to_string();
    for part in parts {
        assert!(
            message.contains(part),
            "the message {message:?} does not contain {part:?}"
        );
    }
}

fn identity() -> UnitQuaternion<f64> {
    UnitQuaternion::identity()
}

fn h_cm() -> Vector3<f64> {
    Vector3::new(0.4, -0.2, 0.3)
}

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
    assert!(reason.contains("positive"), "{reason}");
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
// Model inputs: the attitude.

#[test]
fn attitude_with_norm_off_by_2e_6_is_refused() {
    let s = 1.0 + 2e-6;
    let wxyz = [0.5 * s, 0.5 * s, -0.5 * s, 0.5 * s];
    let error = attitude_from_wxyz(&wxyz).expect_err("norm 1 + 2e-6 is refused");
    let ModelError::NonUnitQuaternion { norm } = error else {
        panic!("expected NonUnitQuaternion, got {error:?}: {error}");
    };
    assert!((norm - s).abs() < 1e-12, "{norm}");
    assert_message(&error, &[&format!("norm {norm}"), "1.000002"]);
}

#[test]
fn attitude_with_norm_off_by_5e_7_is_normalised() {
    let s = 1.0 + 5e-7;
    let wxyz = [0.5 * s, 0.5 * s, -0.5 * s, 0.5 * s];
    let q = attitude_from_wxyz(&wxyz).expect("norm 1 + 5e-7 is accepted");
    assert!((q.quaternion().norm() - 1.0).abs() < 1e-15);
    assert!((q.w - 0.5).abs() < 1e-15 && (q.j + 0.5).abs() < 1e-15);
    // Also just below 1.
    let s = 1.0 - 5e-7;
    assert!(attitude_from_wxyz(&[s, 0.0, 0.0, 0.0]).is_ok());
    assert!(attitude_from_wxyz(&[1.0 - 2e-6, 0.0, 0.0, 0.0]).is_err());
}

#[test]
fn attitude_with_nan_or_infinity_is_refused() {
    for bad in [f64::NAN, f64::INFINITY] {
        let error = attitude_from_wxyz(&[1.0, bad, 0.0, 0.0]).expect_err("refused");
        assert_eq!(
            error,
            ModelError::NonFinite {
                what: "the attitude quaternion"
            }
        );
        assert_message(&error, &["the attitude quaternion is not finite"]);
    }
    let error = attitude_from_wxyz(&[0.0; 4]).expect_err("the zero quaternion is refused");
    assert!(
        matches!(error, ModelError::NonUnitQuaternion { norm } if norm == 0.0),
        "{error:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Model inputs: lengths.

fn assert_wrong_length<T: std::fmt::Debug>(
    result: Result<T, ModelError>,
    what: &str,
    expected: usize,
    got: usize,
) {
    match result {
        Err(ModelError::WrongLength {
            what: w,
            expected: e,
            got: g,
        }) => {
            assert_eq!((w, e, g), (what, expected, got));
            let error = ModelError::WrongLength {
                what: w,
                expected: e,
                got: g,
            };
            assert_message(
                &error,
                &[what, &format!("{got} values"), &format!("has {expected}")],
            );
        }
        other => panic!("expected WrongLength for {what} ({got} instead of {expected}), got {other:?}"),
    }
}

/// N − 1 and N + 1 values, the first entries SPART's.
fn wrong_lengths(v: &[f64; 7]) -> [Vec<f64>; 2] {
    [v[..6].to_vec(), v.iter().copied().chain([0.1]).collect()]
}

#[test]
fn terms_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    for q in wrong_lengths(&Q) {
        let r = model.terms(&identity(), &h_cm(), &q, &QD).cloned();
        assert_wrong_length(r, "q", 7, q.len());
    }
    for qd in wrong_lengths(&QD) {
        let r = model.terms(&identity(), &h_cm(), &Q, &qd).cloned();
        assert_wrong_length(r, "q̇", 7, qd.len());
    }
    // The model still works afterwards.
    assert!(model.terms(&identity(), &h_cm(), &Q, &QD).is_ok());
}

#[test]
fn reduced_inertia_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    for q in wrong_lengths(&Q) {
        let r = model.reduced_inertia(&q).cloned();
        assert_wrong_length(r, "q", 7, q.len());
    }
    assert_wrong_length(model.reduced_inertia(&[]).cloned(), "q", 7, 0);
}

#[test]
fn joint_accelerations_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let tau = [0.1; 7];
    let mut qdd = [0.0; 7];
    for q in wrong_lengths(&Q) {
        let r = model.joint_accelerations(&identity(), &h_cm(), &q, &QD, &tau, &mut qdd);
        assert_wrong_length(r, "q", 7, q.len());
    }
    for qd in wrong_lengths(&QD) {
        let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &qd, &tau, &mut qdd);
        assert_wrong_length(r, "q̇", 7, qd.len());
    }
    for tau in wrong_lengths(&tau) {
        let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd);
        assert_wrong_length(r, "τ", 7, tau.len());
    }
    for mut qdd in wrong_lengths(&qdd) {
        let len = qdd.len();
        let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd);
        assert_wrong_length(r, "q̈", 7, len);
    }
    assert!(
        model
            .joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd)
            .is_ok()
    );
}

#[test]
fn generalized_jacobian_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    for q in wrong_lengths(&Q) {
        let r = model.generalized_jacobian(&identity(), &h_cm(), &q).cloned();
        assert_wrong_length(r, "q", 7, q.len());
    }
}

fn spart_full(appendages: &BaseAppendages) -> SpatialFullModel {
    SpatialFullModel::new(&spart(), appendages).expect("full model")
}

fn spart_state(model: &mut SpatialFullModel) -> Vec<f64> {
    let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), QD.to_vec(), h_cm());
    model.consistent_state(&ic).expect("state").as_slice().to_vec()
}

#[test]
fn state_derivative_with_wrong_lengths() {
    let mut model = spart_full(&BaseAppendages::default());
    let x = spart_state(&mut model);
    let len = model.state_len();
    assert_eq!(len, 31);
    let tau = [0.1; 7];
    let mut dx = vec![0.0; len];
    // The state.
    for bad in [len - 1, len + 1] {
        let mut y = x.clone();
        y.resize(bad, 0.0);
        assert_wrong_length(model.state_derivative(&y, &tau, &mut dx), "the state", len, bad);
    }
    // τ.
    for tau in wrong_lengths(&tau) {
        assert_wrong_length(model.state_derivative(&x, &tau, &mut dx), "τ", 7, tau.len());
    }
    // ẋ.
    for bad in [len - 1, len + 1] {
        let mut dx = vec![0.0; bad];
        assert_wrong_length(
            model.state_derivative(&x, &tau, &mut dx),
            "the state derivative",
            len,
            bad,
        );
    }
    assert!(model.state_derivative(&x, &tau, &mut dx).is_ok());
    assert!(dx.iter().all(|v| v.is_finite()));
}

#[test]
fn consistent_state_with_wrong_q_length() {
    let mut model = spart_full(&BaseAppendages::default());
    for q in wrong_lengths(&Q) {
        let ic = SpatialInitialConditions::at_rest(identity(), q.clone(), QD.to_vec(), h_cm());
        assert_wrong_length(model.consistent_state(&ic), "q", 7, q.len());
    }
    for qd in wrong_lengths(&QD) {
        let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), qd.clone(), h_cm());
        assert_wrong_length(model.consistent_state(&ic), "q̇", 7, qd.len());
    }
}

// ---------------------------------------------------------------------------------------------
// Model inputs: non-finite and huge values.

fn assert_non_finite<T: std::fmt::Debug>(result: Result<T, ModelError>, what: &str) {
    match result {
        Err(error @ ModelError::NonFinite { what: got }) => {
            assert_eq!(got, what);
            assert_message(&error, &[what, "not finite"]);
        }
        other => panic!("expected NonFinite for {what}, got {other:?}"),
    }
}

#[test]
fn nan_in_q() {
    let mut q = Q;
    q[3] = f64::NAN;
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    assert_non_finite(model.reduced_inertia(&q).cloned(), "q");
    assert_non_finite(model.terms(&identity(), &h_cm(), &q, &QD).cloned(), "q");
    let mut qdd = [0.0; 7];
    assert_non_finite(
        model.joint_accelerations(&identity(), &h_cm(), &q, &QD, &[0.0; 7], &mut qdd),
        "q",
    );
    assert_non_finite(model.generalized_jacobian(&identity(), &h_cm(), &q).cloned(), "q");
    let mut qd = QD;
    qd[0] = f64::INFINITY;
    assert_non_finite(model.terms(&identity(), &h_cm(), &Q, &qd).cloned(), "q̇");
    let mut full = spart_full(&BaseAppendages::default());
    let ic = SpatialInitialConditions::at_rest(identity(), q.to_vec(), QD.to_vec(), h_cm());
    assert_non_finite(full.consistent_state(&ic), "q");
    let mut x = spart_state(&mut full);
    x[7 + 3] = f64::NAN;
    let mut dx = vec![0.0; full.state_len()];
    assert_non_finite(full.state_derivative(&x, &[0.0; 7], &mut dx), "the state");
    assert_non_finite(full.energy(&x), "the state");
}

#[test]
fn nan_in_h_cm_and_tau() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let h = Vector3::new(f64::NAN, 0.0, 0.0);
    assert_non_finite(model.terms(&identity(), &h, &Q, &QD).cloned(), "h_cm");
    assert_non_finite(model.generalized_jacobian(&identity(), &h, &Q).cloned(), "h_cm");
    let mut qdd = [0.0; 7];
    let mut tau = [0.0; 7];
    tau[6] = f64::NAN;
    assert_non_finite(
        model.joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd),
        "τ",
    );
    let mut full = spart_full(&BaseAppendages::default());
    let x = spart_state(&mut full);
    let mut dx = vec![0.0; full.state_len()];
    assert_non_finite(full.state_derivative(&x, &tau, &mut dx), "τ");
}

const HUGE: f64 = 1e300;

#[test]
fn huge_rates_in_terms_are_an_error() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let qd = [HUGE; 7];
    match model.terms(&identity(), &h_cm(), &Q, &qd) {
        Err(ModelError::NonFinite { what }) => assert!(what.contains("too large"), "{what}"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let huge_h = Vector3::new(HUGE, 0.0, 0.0);
    assert!(
        matches!(
            model.terms(&identity(), &huge_h, &Q, &QD),
            Err(ModelError::NonFinite { .. })
        ),
        "a huge h_cm must be an error"
    );
}

#[test]
fn huge_rates_in_joint_accelerations_are_an_error() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let mut qdd = [0.0; 7];
    let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &[HUGE; 7], &[0.0; 7], &mut qdd);
    assert!(
        matches!(r, Err(ModelError::NonFinite { .. })),
        "{r:?}, q̈ = {qdd:?}"
    );
}

/// SPART's consistent state with every joint rate (and the base rate) replaced by 1e300.
fn huge_state(model: &mut SpatialFullModel) -> Vec<f64> {
    let mut x = spart_state(model);
    let n = 7;
    let velocities = 9 + n;
    for v in &mut x[velocities + 3..velocities + 6 + n] {
        *v = HUGE;
    }
    x
}

#[test]
fn huge_rates_in_state_derivative_are_an_error() {
    let mut model = spart_full(&BaseAppendages::default());
    let x = huge_state(&mut model);
    let mut dx = vec![0.0; model.state_len()];
    let r = model.state_derivative(&x, &[0.0; 7], &mut dx);
    let non_finite = dx.iter().filter(|v| !v.is_finite()).count();
    assert!(
        r.is_err(),
        "state_derivative with rates of 1e300 returned {r:?} with {non_finite} of {} entries of ẋ not finite: {dx:?}",
        dx.len()
    );
}

#[test]
fn huge_joint_rates_only_in_state_derivative_are_an_error() {
    let mut model = spart_full(&BaseAppendages::default());
    let mut x = spart_state(&mut model);
    for v in &mut x[9 + 7 + 6..9 + 7 + 6 + 7] {
        *v = HUGE;
    }
    let mut dx = vec![0.0; model.state_len()];
    let r = model.state_derivative(&x, &[0.0; 7], &mut dx);
    let non_finite = dx.iter().filter(|v| !v.is_finite()).count();
    assert!(
        r.is_err(),
        "state_derivative with q̇ = 1e300 returned {r:?} with {non_finite} of {} entries of ẋ not finite",
        dx.len()
    );
}

#[test]
fn huge_rates_in_energy_are_an_error() {
    let mut model = spart_full(&BaseAppendages::default());
    let x = huge_state(&mut model);
    let r = model.energy(&x);
    assert!(r.is_err(), "energy with rates of 1e300 returned {r:?}");
}

#[test]
fn huge_rates_in_consistent_state_are_an_error_or_finite() {
    let mut model = spart_full(&BaseAppendages::default());
    let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), vec![HUGE; 7], h_cm());
    match model.consistent_state(&ic) {
        Err(_) => {}
        Ok(x) => {
            let bad: Vec<usize> = (0..x.len()).filter(|&i| !x[i].is_finite()).collect();
            assert!(
                bad.is_empty(),
                "consistent_state returned non-finite entries {bad:?}: {x:?}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Base appendages.

fn panel() -> SpatialPanel {
    SpatialPanel {
        youngs_modulus: 70e9,
        density: 2700.0,
        length: 2.0,
        width: 1.0,
        thickness: 0.01,
        root: [0.0, 0.9, 0.0],
        along: [0.0, 1.0, 0.0],
        deflection: [1.0, 0.0, 0.0],
    }
}

fn slosh() -> SpatialSlosh {
    SpatialSlosh {
        mass: 50.0,
        stiffness: 200.0,
        damping: 5.0,
        point: [0.2, 0.0, 0.0],
        direction: [0.0, 0.0, 1.0],
    }
}

#[test]
fn valid_appendages_are_accepted() {
    let appendages = BaseAppendages {
        panel: Some(panel()),
        slosh: Some(slosh()),
    };
    let mut model = spart_full(&appendages);
    assert!(model.total_mass() > spart().total_mass() + 50.0);
    let x = spart_state(&mut model);
    let mut dx = vec![0.0; model.state_len()];
    model.state_derivative(&x, &[0.0; 7], &mut dx).expect("ẋ");
    assert!(dx.iter().all(|v| v.is_finite()));
}

fn assert_appendage_error(appendages: BaseAppendages, name: &str) -> f64 {
    let error = match SpatialFullModel::new(&spart(), &appendages) {
        Ok(_) => panic!("accepted {appendages:?}"),
        Err(e) => e,
    };
    let RobotError::Appendage(ModelError::InvalidParameter { name: got, value, .. }) = &error else {
        panic!("expected Appendage(InvalidParameter) for {name}, got {error:?}: {error}");
    };
    assert_eq!(got, name);
    assert_message(&error, &["appendages", name]);
    *value
}

fn with_panel(f: impl FnOnce(&mut SpatialPanel)) -> BaseAppendages {
    let mut p = panel();
    f(&mut p);
    BaseAppendages {
        panel: Some(p),
        slosh: Some(slosh()),
    }
}

fn with_slosh(f: impl FnOnce(&mut SpatialSlosh)) -> BaseAppendages {
    let mut s = slosh();
    f(&mut s);
    BaseAppendages {
        panel: Some(panel()),
        slosh: Some(s),
    }
}

#[test]
fn panel_with_negative_length() {
    let value = assert_appendage_error(with_panel(|p| p.length = -2.0), "panel.length");
    assert_eq!(value, -2.0);
}

#[test]
fn panel_with_zero_density() {
    let value = assert_appendage_error(with_panel(|p| p.density = 0.0), "panel.density");
    assert_eq!(value, 0.0);
}

#[test]
fn panel_with_non_unit_along() {
    let value = assert_appendage_error(with_panel(|p| p.along = [0.0, 2.0, 0.0]), "panel.along");
    assert_eq!(value, 2.0);
}

#[test]
fn panel_with_deflection_not_orthogonal_to_along() {
    let s = 0.5f64.sqrt();
    let value = assert_appendage_error(with_panel(|p| p.deflection = [s, s, 0.0]), "panel.deflection");
    assert!((value - s).abs() < 1e-12, "the dot product {value}");
}

#[test]
fn panel_with_nan_root() {
    let value = assert_appendage_error(with_panel(|p| p.root = [0.0, f64::NAN, 0.0]), "panel.root");
    assert!(value.is_nan());
}

#[test]
fn slosh_with_zero_mass() {
    let value = assert_appendage_error(with_slosh(|s| s.mass = 0.0), "slosh.mass");
    assert_eq!(value, 0.0);
}

#[test]
fn slosh_with_negative_damping() {
    let value = assert_appendage_error(with_slosh(|s| s.damping = -1.0), "slosh.damping");
    assert_eq!(value, -1.0);
}

#[test]
fn slosh_with_non_unit_direction() {
    let value = assert_appendage_error(with_slosh(|s| s.direction = [0.0, 0.6, 0.6]), "slosh.direction");
    assert!((value - 0.72f64.sqrt()).abs() < 1e-12);
}

#[test]
fn slosh_alone_with_bad_direction_and_no_panel() {
    let appendages = BaseAppendages {
        panel: None,
        slosh: Some(SpatialSlosh {
            direction: [0.0, 0.0, 0.0],
            ..slosh()
        }),
    };
    assert_appendage_error(appendages, "slosh.direction");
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
