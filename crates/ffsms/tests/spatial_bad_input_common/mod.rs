//! Helpers shared by the bad-input tests of `ffsms::spatial` (`spatial_bad_urdf.rs`,
//! `spatial_bad_inputs.rs`, `spatial_bad_description.rs`): SPART's URDF and the joint state
//! used throughout, a small URDF robot assembled from text pieces, and checks of error
//! messages and locations.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use ffsms::nalgebra::{UnitQuaternion, Vector3};
use ffsms::spatial::{Location, Robot, RobotError};

pub fn spart_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf")
}

pub fn spart_text() -> String {
    std::fs::read_to_string(spart_path()).expect("designs/spart_7dof.urdf is readable")
}

pub fn spart() -> Robot {
    Robot::from_urdf_file(&spart_path()).expect("SPART's URDF is valid")
}

/// SPART's joint angles and rates used throughout (rad, rad/s).
pub const Q: [f64; 7] = [0.3, -0.7, 1.1, 0.4, -1.3, 0.8, 0.2];
pub const QD: [f64; 7] = [0.05, -0.02, 0.03, 0.01, -0.04, 0.02, 0.06];

/// The 1-based line and column (in characters) where `needle` first occurs in `text`.
pub fn location_of(text: &str, needle: &str) -> Location {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} is not in the text"));
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Location { line, column }
}

/// `text` with its only occurrence of `from` replaced by `to`.
pub fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from} must occur exactly once");
    text.replacen(from, to, 1)
}

/// SPART's URDF with the `<inertial>` block of `link` removed.
pub fn spart_without_inertial(link: &str) -> String {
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
pub fn inertial(mass: &str, diagonal: [&str; 3]) -> String {
    format!(
        "    <inertial>\n      <origin rpy=\"0.1 0 0.2\" xyz=\"0.05 0.1 0.2\"/>\n      <mass value=\"{mass}\"/>\n      \
         <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>\n    </inertial>\n",
        diagonal[0], diagonal[1], diagonal[2]
    )
}

/// A link with a valid inertial.
pub fn link(name: &str) -> String {
    link_with(name, &inertial("4", ["0.3", "0.4", "0.5"]))
}

/// A link with the given body (inertial or nothing).
pub fn link_with(name: &str, body: &str) -> String {
    format!("  <link name=\"{name}\">\n{body}  </link>\n")
}

/// A joint with the given type, parent, child and axis.
pub fn joint(name: &str, kind: &str, parent: &str, child: &str, axis: &str) -> String {
    format!(
        "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    \
         <origin rpy=\"0.2 -0.3 0.1\" xyz=\"0.4 0.1 -0.2\"/>\n    <axis xyz=\"{axis}\"/>\n  </joint>\n"
    )
}

pub fn revolute(name: &str, parent: &str, child: &str) -> String {
    joint(name, "revolute", parent, child, "0 0 1")
}

/// A URDF document of the given elements.
pub fn robot(elements: &[String]) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"small\">\n{}</robot>\n",
        elements.concat()
    )
}

/// The small valid robot: base → L1 → L2 on revolute joints j1, j2.
pub fn small() -> Vec<String> {
    vec![
        link_with("base", &inertial("100", ["10", "12", "14"])),
        link("L1"),
        link("L2"),
        revolute("j1", "base", "L1"),
        revolute("j2", "L1", "L2"),
    ]
}

/// The error `Robot::from_urdf` gives for `text` (a test failure if it accepts it).
pub fn urdf_error(text: &str) -> RobotError {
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
pub fn assert_message(error: &impl std::fmt::Display, parts: &[&str]) {
    let message = error.to_string();
    for part in parts {
        assert!(
            message.contains(part),
            "the message {message:?} does not contain {part:?}"
        );
    }
}

pub fn identity() -> UnitQuaternion<f64> {
    UnitQuaternion::identity()
}

pub fn h_cm() -> Vector3<f64> {
    Vector3::new(0.4, -0.2, 0.3)
}
