//! The kinematic tree of a free-floating robot: a base and N revolute joints, each moving
//! one rigid link. This is what a URDF reduces to (see [`super::urdf`]), and it is plain
//! data (serde), so that a controller file can carry it and the on-board law never parses
//! URDF.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::algebra::{MassProperties, Transform};
use super::error::RobotError;

/// A revolute joint and the link it moves, with every fixed child of that link merged in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// The URDF name of the link it moves.
    pub link: String,
    /// The body the joint is mounted on: 0 for the base, k for the link of joint k (1-based,
    /// in [`Robot::joints`] order).
    pub parent: usize,
    /// The joint frame's origin in the parent body's frame (m): URDF `origin xyz`.
    pub origin_xyz: [f64; 3],
    /// The joint frame's orientation in the parent body's frame, columns = the joint
    /// frame's axes: URDF `origin rpy` (composed with any fixed joints in between).
    pub origin_rotation: [[f64; 3]; 3],
    /// The rotation axis, a unit vector in the joint (= link) frame.
    pub axis: [f64; 3],
    /// The link's mass properties in its frame.
    pub inertia: MassProperties,
}

/// A frame kept from a fixed joint, such as an end effector.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// The URDF link name.
    pub name: String,
    /// The body it is fixed to: 0 for the base, k for the link of joint k.
    pub body: usize,
    /// Its origin in that body's frame (m).
    pub origin_xyz: [f64; 3],
    /// Its orientation in that body's frame: the composed fixed rotations, as a matrix whose
    /// columns are the frame's axes in body coordinates.
    pub rotation: [[f64; 3]; 3],
}

/// A free-floating robot: the base (root link) and its revolute joints in URDF order, which
/// is the order of q.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// The URDF robot name.
    pub name: String,
    /// The URDF name of the base link.
    pub base_link: String,
    /// The base's mass properties in the base frame.
    pub base: MassProperties,
    /// The joints, in the order of q.
    pub joints: Vec<Joint>,
    /// Frames kept from fixed joints.
    pub frames: Vec<Frame>,
    /// The index into `frames` of the end effector: the last frame whose link has no child.
    pub end_effector: Option<usize>,
}

impl Joint {
    /// The rotation `origin_rotation` as a matrix.
    pub(crate) fn placement(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.origin_rotation[i][j])
    }
}

impl Frame {
    /// The transform from its body's frame to this frame.
    pub fn transform(&self) -> Transform {
        let r = Matrix3::from_fn(|i, j| self.rotation[i][j]);
        Transform::from_placement(&r, &Vector3::from(self.origin_xyz))
    }
}

impl Robot {
    /// N, the number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The total mass of the base and the links (kg).
    pub fn total_mass(&self) -> f64 {
        self.base.mass + self.joints.iter().map(|j| j.inertia.mass).sum::<f64>()
    }

    /// The end-effector frame, if the robot has one.
    pub fn end_effector_frame(&self) -> Option<&Frame> {
        self.end_effector.map(|k| &self.frames[k])
    }

    /// Checks what a hand-written or deserialised description could get wrong: parents that
    /// exist and form a tree (in any order), unit axes, rotations that are rotations, positive
    /// masses, positive definite and physically valid inertia tensors, finite numbers.
    pub fn validate(&self) -> Result<(), RobotError> {
        if self.joints.is_empty() {
            return Err(RobotError::NoJoints {
                robot: self.name.clone(),
            });
        }
        check_mass(&self.base_link, &self.base, true)?;
        for (k, joint) in self.joints.iter().enumerate() {
            if joint.parent > self.joints.len() {
                return Err(RobotError::BadParent {
                    joint: joint.name.clone(),
                    parent: joint.parent,
                    reason: format!("which does not exist (the bodies are 0 to {})", self.joints.len()),
                });
            }
            if joint.parent == k + 1 {
                return Err(RobotError::BadParent {
                    joint: joint.name.clone(),
                    parent: joint.parent,
                    reason: "the link it moves itself: a joint moves its link relative to another body"
                        .into(),
                });
            }
            let finite = joint
                .origin_xyz
                .iter()
                .chain(joint.origin_rotation.iter().flatten())
                .chain(&joint.axis)
                .all(|v| v.is_finite());
            if !finite {
                return Err(RobotError::NonFinite {
                    element: format!("joint {}", joint.name),
                });
            }
            check_rotation(
                &format!("joint {}: origin_rotation", joint.name),
                &joint.origin_rotation,
            )?;
            let norm = Vector3::from(joint.axis).norm();
            if (norm - 1.0).abs() > 1e-9 {
                return Err(RobotError::BadAxis {
                    joint: joint.name.clone(),
                    norm,
                    location: None,
                });
            }
            check_mass(&joint.link, &joint.inertia, true)?;
        }
        self.topological_order()?;
        for frame in &self.frames {
            let finite = frame
                .origin_xyz
                .iter()
                .chain(frame.rotation.iter().flatten())
                .all(|v| v.is_finite());
            if !finite {
                return Err(RobotError::NonFinite {
                    element: format!("frame {}", frame.name),
                });
            }
            check_rotation(&format!("frame {}: rotation", frame.name), &frame.rotation)?;
            if frame.body > self.joints.len() {
                return Err(RobotError::BadParent {
                    joint: frame.name.clone(),
                    parent: frame.body,
                    reason: format!("which does not exist (the bodies are 0 to {})", self.joints.len()),
                });
            }
        }
        if self.end_effector.is_some_and(|k| k >= self.frames.len()) {
            return Err(RobotError::NoSuchFrame {
                index: self.end_effector.unwrap_or_default(),
            });
        }
        Ok(())
    }
}

impl Robot {
    /// The joint indices ordered so that every joint comes after the joint of its parent
    /// body (depth first from the base, children in URDF order), or the cycle that prevents it.
    pub fn topological_order(&self) -> Result<Vec<usize>, RobotError> {
        let n = self.joints.len();
        let mut order = Vec::with_capacity(n);
        let mut stack: Vec<usize> = (0..n).rev().filter(|&k| self.joints[k].parent == 0).collect();
        while let Some(k) = stack.pop() {
            order.push(k);
            stack.extend((0..n).rev().filter(|&c| self.joints[c].parent == k + 1));
            if order.len() > n {
                break;
            }
        }
        if order.len() != n {
            let reached: std::collections::HashSet<usize> = order.iter().copied().collect();
            return Err(RobotError::Cycle {
                links: (0..n)
                    .filter(|k| !reached.contains(k))
                    .map(|k| self.joints[k].link.clone())
                    .collect(),
            });
        }
        Ok(order)
    }
}

/// Mass > 0, finite numbers, a symmetric inertia tensor whose principal moments satisfy the
/// triangle inequalities and are positive (`definite`: a body the model moves) or at least
/// zero (a URDF link before merging, e.g. a point-mass tool on a fixed joint).
pub(crate) fn check_mass(link: &str, m: &MassProperties, definite: bool) -> Result<(), RobotError> {
    let finite = std::iter::once(&m.mass)
        .chain(&m.com)
        .chain(m.inertia.iter().flatten())
        .all(|v| v.is_finite());
    if !finite {
        return Err(RobotError::NonFinite {
            element: format!("the inertial of link {link}"),
        });
    }
    if m.mass <= 0.0 {
        return Err(RobotError::NonPositiveMass {
            link: link.to_string(),
            mass: m.mass,
            location: None,
        });
    }
    let i = m.inertia_matrix();
    let asymmetry = (i - i.transpose()).abs().max();
    if asymmetry > 1e-12 * i.abs().max().max(1.0) {
        return Err(RobotError::BadInertia {
            link: link.to_string(),
            reason: format!("the tensor is not symmetric (by {asymmetry:e})"),
            location: None,
        });
    }
    let mut moments: Vec<f64> = i.symmetric_eigenvalues().iter().copied().collect();
    moments.sort_by(f64::total_cmp);
    let scale = moments[2].abs().max(f64::MIN_POSITIVE);
    let floor = if definite { 1e-12 * scale } else { -1e-12 * scale };
    if moments[0] <= floor || moments[0] + moments[1] < moments[2] * (1.0 - 1e-9) {
        return Err(RobotError::BadInertia {
            link: link.to_string(),
            reason: format!(
                "its principal moments {:.6e}, {:.6e}, {:.6e} kg m² must be {} and each at most the sum of the other two",
                moments[0],
                moments[1],
                moments[2],
                if definite { "positive" } else { "non-negative" }
            ),
            location: None,
        });
    }
    Ok(())
}

/// A rotation matrix: orthonormal to 1e-9 with determinant +1.
fn check_rotation(element: &str, r: &[[f64; 3]; 3]) -> Result<(), RobotError> {
    let m = Matrix3::from_fn(|i, j| r[i][j]);
    let error = (m.transpose() * m - Matrix3::identity()).abs().max();
    if error > 1e-9 || m.determinant() < 0.0 {
        return Err(RobotError::NotARotation {
            element: element.to_string(),
            error,
            determinant: m.determinant(),
        });
    }
    Ok(())
}
