//! Reading a free-floating robot from URDF (the convention of SPART, Pinocchio and ROS), with
//! `urdf-rs`.
//!
//! * The root link is the free-floating base.
//! * Revolute and continuous joints are the degrees of freedom, in URDF order. Joint limits
//!   are not used.
//! * A fixed joint merges its child's mass properties into the parent body and keeps the
//!   child's frame as a [`Frame`]; the end effector is the last such frame whose link has no
//!   child. Any other joint type is an error naming the joint.
//! * Inertial origins carry xyz and rpy; the inertia tensor is rotated into the link frame.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};
use quick_xml::events::Event;

use super::algebra::{MassProperties, SpatialInertia, rpy_rotation};
use super::error::{Location, RobotError};
use super::robot::{Frame, Joint, Robot};

impl Robot {
    /// Reads and checks the URDF file at `path`.
    pub fn from_urdf_file(path: &std::path::Path) -> Result<Self, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|e| RobotError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_urdf(&text)
    }

    /// Reads and checks a URDF document.
    pub fn from_urdf(text: &str) -> Result<Self, RobotError> {
        let outline = Outline::scan(text)?;
        let urdf = urdf_rs::read_from_string(text).map_err(|e| RobotError::Xml {
            message: format!(
                "{e}: an element or attribute URDF requires is missing or malformed; check each <link> \
                 and <joint> against the URDF format (e.g. <mass value=\"…\"/>, <inertia ixx=\"…\" … izz=\"…\"/>, \
                 <parent link=\"…\"/>, <child link=\"…\"/>)"
            ),
        })?;
        Builder::new(&urdf, &outline)?.build()
    }
}

/// What the URDF structs do not tell: where each element starts and whether a link has an
/// `<inertial>` (urdf-rs fills a missing one with zeros).
#[derive(Debug, Default)]
struct Outline {
    links: HashMap<String, (Location, bool)>,
    joints: HashMap<String, Location>,
}

impl Outline {
    /// Scans the element tree: `<robot>` must be the root; its `<link>` and `<joint>`
    /// children are recorded (not the `<joint>` inside a `<transmission>`), with whether each
    /// link holds an `<inertial>`. A document that ends inside an element is an error here,
    /// where the parser would report something vaguer.
    fn scan(text: &str) -> Result<Self, RobotError> {
        let mut reader = quick_xml::Reader::from_str(text);
        let mut outline = Outline::default();
        let mut open: Vec<(String, Location)> = Vec::new();
        let mut seen_root = false;
        loop {
            let start = reader.buffer_position() as usize;
            let event = reader.read_event().map_err(|e| RobotError::Xml {
                message: format!("{e} (at {})", location(text, reader.error_position() as usize)),
            })?;
            let (element, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    open.pop();
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let here = location(text, start);
            let tag = String::from_utf8_lossy(element.name().as_ref()).into_owned();
            if open.is_empty() {
                if seen_root || tag != "robot" {
                    return Err(RobotError::Xml {
                        message: format!(
                            "the document's root element is <{tag}> ({here}): a URDF is one <robot> element"
                        ),
                    });
                }
                seen_root = true;
            }
            let parent: Vec<&str> = open.iter().map(|(t, _)| t.as_str()).collect();
            match (tag.as_str(), parent.as_slice()) {
                ("link", ["robot"]) => {
                    outline.links.insert(name_attribute(element), (here, false));
                }
                ("joint", ["robot"]) => {
                    outline.joints.insert(name_attribute(element), here);
                }
                ("inertial", ["robot", "link"]) => {
                    let link = open.last().map(|(_, l)| *l);
                    if let Some(entry) = outline.links.values_mut().find(|(at, _)| Some(*at) == link) {
                        entry.1 = true;
                    }
                }
                _ => {}
            }
            if !empty {
                open.push((tag, here));
            }
        }
        if let Some((tag, at)) = open.last() {
            return Err(RobotError::Xml {
                message: format!("the document ends inside <{tag}>, opened at {at}: close it"),
            });
        }
        if !seen_root {
            return Err(RobotError::Xml {
                message: "the document has no <robot> element".into(),
            });
        }
        Ok(outline)
    }
}

fn name_attribute(element: &quick_xml::events::BytesStart<'_>) -> String {
    element
        .attributes()
        .flatten()
        .find(|a| a.key.as_ref() == b"name")
        .map(|a| String::from_utf8_lossy(&a.value).into_owned())
        .unwrap_or_default()
}

/// The 1-based line and column of byte `offset`.
fn location(text: &str, offset: usize) -> Location {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Location { line, column }
}

/// A link's frame relative to the body it is welded to.
#[derive(Debug, Clone, Copy)]
struct Placement {
    body: usize,
    /// Reached through a fixed joint, so a frame rather than a body of its own.
    welded: bool,
    rotation: Matrix3<f64>,
    origin: Vector3<f64>,
}

/// The mass properties of the links welded into one body, about the body frame's origin.
fn properties(body: &SpatialInertia) -> MassProperties {
    let central = body.central_rotational();
    let central = (central + central.transpose()) / 2.0;
    MassProperties {
        mass: body.mass,
        com: (body.first_moment / body.mass).into(),
        inertia: std::array::from_fn(|i| std::array::from_fn(|j| central[(i, j)])),
    }
}

struct Builder<'a> {
    urdf: &'a urdf_rs::Robot,
    outline: &'a Outline,
    links: HashMap<&'a str, &'a urdf_rs::Link>,
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
    root: &'a str,
}

impl<'a> Builder<'a> {
    fn new(urdf: &'a urdf_rs::Robot, outline: &'a Outline) -> Result<Self, RobotError> {
        let mut links = HashMap::new();
        for link in &urdf.links {
            if links.insert(link.name.as_str(), link).is_some() {
                return Err(RobotError::DuplicateName {
                    kind: "link",
                    name: link.name.clone(),
                });
            }
        }
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        let mut joint_names = std::collections::HashSet::new();
        for joint in &urdf.joints {
            let located = outline.joints.get(&joint.name).copied();
            if !joint_names.insert(joint.name.as_str()) {
                return Err(RobotError::DuplicateName {
                    kind: "joint",
                    name: joint.name.clone(),
                });
            }
            for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !links.contains_key(link.as_str()) {
                    return Err(RobotError::UnknownLink {
                        joint: joint.name.clone(),
                        role,
                        link: link.clone(),
                        location: located,
                    });
                }
            }
            use urdf_rs::JointType;
            if !matches!(
                joint.joint_type,
                JointType::Revolute | JointType::Continuous | JointType::Fixed
            ) {
                return Err(RobotError::UnsupportedJoint {
                    joint: joint.name.clone(),
                    kind: format!("{:?}", joint.joint_type).to_lowercase(),
                    location: located,
                });
            }
            if let Some(first) = parent_joint.insert(joint.child.link.as_str(), joint) {
                return Err(RobotError::TwoParents {
                    link: joint.child.link.clone(),
                    first: first.name.clone(),
                    second: joint.name.clone(),
                });
            }
            children
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(joint);
        }
        let roots: Vec<&str> = urdf
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !parent_joint.contains_key(l))
            .collect();
        let root = match roots[..] {
            [root] => root,
            [] if urdf.links.is_empty() => {
                return Err(RobotError::Xml {
                    message: format!(
                        "robot {} has no <link>: a free-floating robot needs a base link",
                        urdf.name
                    ),
                });
            }
            [] => {
                return Err(RobotError::Cycle {
                    links: urdf.links.iter().map(|l| l.name.clone()).collect(),
                });
            }
            _ => {
                return Err(RobotError::SeveralRoots {
                    roots: roots.iter().map(|r| r.to_string()).collect(),
                });
            }
        };
        Ok(Self {
            urdf,
            outline,
            links,
            children,
            root,
        })
    }

    /// The link's mass properties in its own frame, or why it has none.
    fn inertial(&self, name: &str) -> Result<(f64, Vector3<f64>, Matrix3<f64>), RobotError> {
        let (location, present) = self
            .outline
            .links
            .get(name)
            .copied()
            .map_or((None, true), |(l, p)| (Some(l), p));
        if !present {
            return Err(RobotError::MissingInertial {
                link: name.to_string(),
                location,
            });
        }
        let inertial = &self.links[name].inertial;
        let i = &inertial.inertia;
        let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        let r = rpy_rotation(&inertial.origin.rpy.0);
        let props = MassProperties {
            mass: inertial.mass.value,
            com: inertial.origin.xyz.0,
            inertia: std::array::from_fn(|a| std::array::from_fn(|b| tensor[(a, b)])),
        };
        super::robot::check_mass(name, &props, false).map_err(|e| match e {
            RobotError::NonPositiveMass { link, mass, .. } => {
                RobotError::NonPositiveMass { link, mass, location }
            }
            RobotError::BadInertia { link, reason, .. } => RobotError::BadInertia {
                link,
                reason,
                location,
            },
            other => other,
        })?;
        Ok((
            inertial.mass.value,
            Vector3::from(inertial.origin.xyz.0),
            r * tensor * r.transpose(),
        ))
    }

    fn build(self) -> Result<Robot, RobotError> {
        let movable: Vec<&urdf_rs::Joint> = self
            .urdf
            .joints
            .iter()
            .filter(|j| !matches!(j.joint_type, urdf_rs::JointType::Fixed))
            .collect();
        let body_of_joint: HashMap<&str, usize> = movable
            .iter()
            .enumerate()
            .map(|(k, j)| (j.name.as_str(), k + 1))
            .collect();
        let mut bodies = vec![SpatialInertia::default(); movable.len() + 1];
        let mut joints: Vec<Option<Joint>> = vec![None; movable.len()];
        let mut frames = Vec::new();
        let mut leaf_frame = None;
        let mut visited = std::collections::HashSet::new();
        let mut stack = vec![(
            self.root,
            Placement {
                body: 0,
                welded: false,
                rotation: Matrix3::identity(),
                origin: Vector3::zeros(),
            },
        )];
        while let Some((link, at)) = stack.pop() {
            visited.insert(link);
            let (mass, com, inertia) = self.inertial(link)?;
            bodies[at.body] = bodies[at.body].plus(&SpatialInertia::from_com(
                mass,
                &(at.origin + at.rotation * com),
                &(at.rotation * inertia * at.rotation.transpose()),
            ));
            let children = self.children.get(link).map(Vec::as_slice).unwrap_or_default();
            if at.welded {
                frames.push(Frame {
                    name: link.to_string(),
                    body: at.body,
                    origin_xyz: at.origin.into(),
                    rotation: std::array::from_fn(|i| std::array::from_fn(|j| at.rotation[(i, j)])),
                });
                if children.is_empty() {
                    leaf_frame = Some(frames.len() - 1);
                }
            }
            for joint in children.iter().rev() {
                let origin = at.origin + at.rotation * Vector3::from(joint.origin.xyz.0);
                let rotation = at.rotation * rpy_rotation(&joint.origin.rpy.0);
                let child = joint.child.link.as_str();
                match body_of_joint.get(joint.name.as_str()) {
                    None => stack.push((
                        child,
                        Placement {
                            body: at.body,
                            welded: true,
                            rotation,
                            origin,
                        },
                    )),
                    Some(&body) => {
                        let axis = Vector3::from(joint.axis.xyz.0);
                        let norm = axis.norm();
                        if !(norm.is_finite() && norm > 1e-12) {
                            return Err(RobotError::BadAxis {
                                joint: joint.name.clone(),
                                norm,
                                location: self.outline.joints.get(&joint.name).copied(),
                            });
                        }
                        joints[body - 1] = Some(Joint {
                            name: joint.name.clone(),
                            link: child.to_string(),
                            parent: at.body,
                            origin_xyz: origin.into(),
                            origin_rotation: std::array::from_fn(|i| {
                                std::array::from_fn(|j| rotation[(i, j)])
                            }),
                            axis: (axis / norm).into(),
                            inertia: properties(&bodies[0]),
                        });
                        stack.push((
                            child,
                            Placement {
                                body,
                                welded: false,
                                rotation: Matrix3::identity(),
                                origin: Vector3::zeros(),
                            },
                        ));
                    }
                }
            }
        }
        let unreached: Vec<String> = self
            .urdf
            .links
            .iter()
            .filter(|l| !visited.contains(l.name.as_str()))
            .map(|l| l.name.clone())
            .collect();
        if !unreached.is_empty() {
            return Err(RobotError::Cycle { links: unreached });
        }
        let joints = joints
            .into_iter()
            .zip(&bodies[1..])
            .map(|(j, body)| {
                j.map(|mut joint| {
                    joint.inertia = properties(body);
                    joint
                })
            })
            .collect::<Option<Vec<Joint>>>()
            .ok_or_else(|| RobotError::Cycle {
                links: movable.iter().map(|j| j.child.link.clone()).collect(),
            })?;
        let robot = Robot {
            name: self.urdf.name.clone(),
            base_link: self.root.to_string(),
            base: properties(&bodies[0]),
            joints,
            frames,
            end_effector: leaf_frame,
        };
        robot.validate()?;
        Ok(robot)
    }
}
