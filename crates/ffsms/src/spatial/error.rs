//! Errors in a robot description: each names the element at fault and, for URDF text, the
//! line and column where that element starts when the error concerns one element.

use thiserror::Error;

/// Where an element starts in the URDF text (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line.
    pub line: usize,
    /// Column.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// `" (line L, column C)"`, or nothing when the element was not found in the text.
fn at(location: &Option<Location>) -> String {
    location.map(|l| format!(" ({l})")).unwrap_or_default()
}

/// A robot description that cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RobotError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The URDF is not well-formed XML or misses a required element or attribute.
    #[error("the URDF cannot be parsed: {message}")]
    Xml {
        /// The parser's message.
        message: String,
    },
    /// A link has no `<inertial>` element.
    #[error(
        "link {link}{} has no <inertial>: every link needs a mass, a centre of mass and an inertia tensor; add <inertial> with <origin>, <mass> and <inertia>",
        at(.location)
    )]
    MissingInertial {
        /// The link.
        link: String,
        /// Where the link starts.
        location: Option<Location>,
    },
    /// A mass that is zero, negative or not finite.
    #[error("link {link}{}: mass {mass} kg is not positive; give the link its physical mass", at(.location))]
    NonPositiveMass {
        /// The link.
        link: String,
        /// The mass as written.
        mass: f64,
        /// Where the link starts, for URDF text.
        location: Option<Location>,
    },
    /// An inertia tensor that no rigid body has.
    #[error("link {link}{}: the inertia tensor is not physical: {reason}", at(.location))]
    BadInertia {
        /// The link.
        link: String,
        /// What is wrong with it.
        reason: String,
        /// Where the link starts, for URDF text.
        location: Option<Location>,
    },
    /// A NaN or infinite number.
    #[error("{element} holds a value that is not a finite number")]
    NonFinite {
        /// The element, e.g. `"joint Joint_3"`.
        element: String,
    },
    /// A joint type other than revolute, continuous or fixed.
    #[error(
        "joint {joint}{} is {kind}: only revolute and continuous joints (the degrees of freedom) and fixed joints are supported",
        at(.location)
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type as written.
        kind: String,
        /// Where the joint starts.
        location: Option<Location>,
    },
    /// A joint refers to a link that the file does not define.
    #[error("joint {joint}{} names {role} link {link}, which is not defined", at(.location))]
    UnknownLink {
        /// The joint.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link.
        link: String,
        /// Where the joint starts.
        location: Option<Location>,
    },
    /// Two links or two joints share a name.
    #[error("two {kind}s are named {name}: names must be unique")]
    DuplicateName {
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A link is the child of two joints.
    #[error("link {link} is the child of two joints ({first} and {second}): a URDF describes a tree")]
    TwoParents {
        /// The link.
        link: String,
        /// One joint.
        first: String,
        /// The other.
        second: String,
    },
    /// More than one link is nobody's child.
    #[error(
        "the URDF has {} root links ({}): a free-floating robot has exactly one, its base; connect the others with joints",
        .roots.len(),
        .roots.join(", ")
    )]
    SeveralRoots {
        /// The root links.
        roots: Vec<String>,
    },
    /// The joints close a loop: no root, or links unreachable from it.
    #[error("the joints form a cycle through link(s) {}: a URDF describes a tree", .links.join(", "))]
    Cycle {
        /// Links on or behind the loop.
        links: Vec<String>,
    },
    /// A joint's axis is zero or not finite (URDF), or not a unit vector (a description).
    #[error("joint {joint}{}: the axis has norm {norm}; give a unit (or at least nonzero) axis", at(.location))]
    BadAxis {
        /// The joint.
        joint: String,
        /// Its norm.
        norm: f64,
        /// Where the joint starts, for URDF text.
        location: Option<Location>,
    },
    /// The robot has no revolute or continuous joint.
    #[error("robot {robot} has no revolute or continuous joint: there is nothing to control")]
    NoJoints {
        /// The robot.
        robot: String,
    },
    /// A description mounts a joint or frame on a body that does not exist, or a joint on
    /// the link it moves.
    #[error("{joint} is mounted on body {parent}, {reason}")]
    BadParent {
        /// The joint or frame.
        joint: String,
        /// The parent index as given.
        parent: usize,
        /// Why that cannot be.
        reason: String,
    },
    /// An end-effector index past the frames.
    #[error("the end effector is frame {index}, which does not exist")]
    NoSuchFrame {
        /// The index as given.
        index: usize,
    },
    /// The appendages attached to the base are invalid.
    #[error("the base appendages: {0}")]
    Appendage(#[from] crate::ModelError),
    /// A matrix that should be a rotation is not one.
    #[error(
        "{element} is not a rotation (|RᵀR − I| = {error:e}, det = {determinant}): give an orthonormal matrix with determinant +1"
    )]
    NotARotation {
        /// Which matrix.
        element: String,
        /// The largest entry of RᵀR − I.
        error: f64,
        /// Its determinant.
        determinant: f64,
    },
}
