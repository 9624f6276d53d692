//! Spatial vector algebra (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2): motion
//! vectors (ω, v) and force vectors (n, f) in Plücker coordinates of a frame, the coordinate
//! transforms between frames and the spatial inertia of a rigid body.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The skew matrix [a] with [a] b = a × b.
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The rotation by `angle` about the unit axis `axis` (Rodrigues' formula), mapping vectors of
/// the rotated frame into the fixed one.
pub fn axis_angle(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = skew(axis);
    Matrix3::identity() + s * k + (1.0 - c) * (k * k)
}

/// The rotation of URDF's `rpy` (roll about x, then pitch about y, then yaw about z, all in
/// fixed axes): R = R_z(yaw) R_y(pitch) R_x(roll), mapping child-frame vectors into the
/// parent frame.
pub fn rpy_rotation(rpy: &[f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// A spatial motion vector: angular velocity ω and the velocity v of the point at the
/// frame's origin, both in the frame's axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// ω (rad/s).
    pub angular: Vector3<f64>,
    /// v at the origin (m/s).
    pub linear: Vector3<f64>,
}

/// A spatial force vector: the moment n about the frame's origin and the force f.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// n about the origin (N m, or N m s for momenta).
    pub moment: Vector3<f64>,
    /// f (N, or N s for momenta).
    pub force: Vector3<f64>,
}

impl Motion {
    /// The motion (ω, v).
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }

    /// The motion cross product self ×ₘ m.
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular.cross(&m.angular),
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        }
    }

    /// The force cross product self ×* f.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            moment: self.angular.cross(&f.moment) + self.linear.cross(&f.force),
            force: self.angular.cross(&f.force),
        }
    }

    /// The power pairing f · m.
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.moment) + self.linear.dot(&f.force)
    }

    /// self · s.
    pub fn scaled(&self, s: f64) -> Motion {
        Motion {
            angular: self.angular * s,
            linear: self.linear * s,
        }
    }

    /// self + m.
    pub fn plus(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular + m.angular,
            linear: self.linear + m.linear,
        }
    }
}

impl Force {
    /// self + f.
    pub fn plus(&self, f: &Force) -> Force {
        Force {
            moment: self.moment + f.moment,
            force: self.force + f.force,
        }
    }
}

/// The Plücker transform from a frame A to a frame B: B's axes are E times A's
/// (v_B = E v_A for a free vector) and B's origin sits at r in A's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// E: A-coordinates to B-coordinates.
    pub rotation: Matrix3<f64>,
    /// r: B's origin in A-coordinates.
    pub translation: Vector3<f64>,
}

impl Default for Transform {
    fn default() -> Self {
        Self::identity()
    }
}

impl Transform {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// The transform to a child frame placed at `origin` in the parent with its axes given by
    /// `orientation` (child axes as parent-frame columns).
    pub fn from_placement(orientation: &Matrix3<f64>, origin: &Vector3<f64>) -> Self {
        Self {
            rotation: orientation.transpose(),
            translation: *origin,
        }
    }

    /// A motion in A-coordinates expressed in B: (E ω, E (v − r × ω)).
    pub fn motion(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.rotation * m.angular,
            linear: self.rotation * (m.linear - self.translation.cross(&m.angular)),
        }
    }

    /// A motion in B-coordinates expressed in A (the inverse of [`Self::motion`]).
    pub fn motion_back(&self, m: &Motion) -> Motion {
        let angular = self.rotation.tr_mul(&m.angular);
        Motion {
            angular,
            linear: self.rotation.tr_mul(&m.linear) + self.translation.cross(&angular),
        }
    }

    /// A force in B-coordinates expressed in A (the transpose Xᵀ of the motion transform).
    pub fn force_back(&self, f: &Force) -> Force {
        let force = self.rotation.tr_mul(&f.force);
        Force {
            moment: self.rotation.tr_mul(&f.moment) + self.translation.cross(&force),
            force,
        }
    }

    /// The composition "A to B, then B to C" as one transform A to C, with `self` = B to C
    /// and `first` = A to B.
    pub fn after(&self, first: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * first.rotation,
            translation: first.translation + first.rotation.tr_mul(&self.translation),
        }
    }

    /// A point given in B-coordinates, in A-coordinates.
    pub fn point_back(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.translation + self.rotation.tr_mul(p)
    }
}

/// The mass properties of a rigid body: mass, centre of mass and the inertia tensor about
/// the centre of mass, in the axes of the body's frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// m (kg).
    pub mass: f64,
    /// The centre of mass in the body frame (m).
    pub com: [f64; 3],
    /// The inertia tensor about the centre of mass, body axes (kg m²), row by row.
    pub inertia: [[f64; 3]; 3],
}

impl MassProperties {
    /// The centre of mass as a vector.
    pub fn com_vector(&self) -> Vector3<f64> {
        Vector3::from(self.com)
    }

    /// The inertia tensor about the centre of mass as a matrix.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.inertia[i][j])
    }

    /// The spatial inertia about the body frame's origin.
    pub fn spatial(&self) -> SpatialInertia {
        SpatialInertia::from_com(self.mass, &self.com_vector(), &self.inertia_matrix())
    }
}

/// The spatial inertia of a body in some frame: mass m, first moment h = m c and the
/// rotational inertia Ī about the frame's origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpatialInertia {
    /// m (kg).
    pub mass: f64,
    /// h = m c (kg m).
    pub first_moment: Vector3<f64>,
    /// Ī about the origin (kg m²).
    pub rotational: Matrix3<f64>,
}

impl SpatialInertia {
    /// The inertia of mass `mass` with its centre at `com` and inertia `inertia_com` about
    /// it: Ī = I_c + m [c]ᵀ[c] (parallel axes).
    pub fn from_com(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let c = skew(com);
        Self {
            mass,
            first_moment: mass * com,
            rotational: inertia_com - mass * c * c,
        }
    }

    /// The momentum I m of a motion.
    pub fn apply(&self, m: &Motion) -> Force {
        Force {
            moment: self.rotational * m.angular + self.first_moment.cross(&m.linear),
            force: self.mass * m.linear - self.first_moment.cross(&m.angular),
        }
    }

    /// self + other (bodies in the same frame).
    pub fn plus(&self, other: &SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + other.mass,
            first_moment: self.first_moment + other.first_moment,
            rotational: self.rotational + other.rotational,
        }
    }

    /// The inertia given in B-coordinates of `x` (A to B) expressed in A: Xᵀ I X, i.e.
    /// m, Eᵀh + m r and EᵀĪE − [r][Eᵀh] − [Eᵀh + m r][r] (Featherstone (2.66)).
    pub fn back(&self, x: &Transform) -> SpatialInertia {
        let h = x.rotation.tr_mul(&self.first_moment);
        let r = &x.translation;
        let moved = h + self.mass * r;
        // −[r][h] − [h + m r][r], with [a][b] = b aᵀ − (a·b) I.
        let shift =
            Matrix3::identity() * (r.dot(&h) + moved.dot(r)) - h * r.transpose() - r * moved.transpose();
        SpatialInertia {
            mass: self.mass,
            first_moment: moved,
            rotational: x.rotation.tr_mul(&(self.rotational * x.rotation)) + shift,
        }
    }

    /// The kinetic energy ½ mᵀ I m.
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.apply(m))
    }

    /// The inertia tensor about the centre of mass (needs m > 0): Ī + m [c][c], with
    /// [c][c] = c cᵀ − |c|² I.
    pub fn central_rotational(&self) -> Matrix3<f64> {
        let c = self.first_moment / self.mass;
        self.rotational + self.mass * (c * c.transpose() - Matrix3::identity() * c.norm_squared())
    }
}

/// The inverse of a spatial inertia, for solving I (ω; v) = (n; f): with the centre of mass
/// c = h / m and the central inertia I_c = Ī + m [c][c], ω = I_c⁻¹ (n − c × f) and
/// v = f / m + c × ω (block elimination of the 6×6 matrix: two 3×3 solves instead of one 6×6).
#[derive(Debug, Clone, Copy)]
pub struct InertiaSolver {
    mass: f64,
    com: Vector3<f64>,
    central: nalgebra::Cholesky<f64, nalgebra::U3>,
}

impl InertiaSolver {
    /// The solver of `inertia`, or `None` if it is not positive definite.
    pub fn new(inertia: &SpatialInertia) -> Option<Self> {
        if !(inertia.mass > 0.0 && inertia.mass.is_finite()) {
            return None;
        }
        let com = inertia.first_moment / inertia.mass;
        let central = inertia.central_rotational();
        Some(Self {
            mass: inertia.mass,
            com,
            central: nalgebra::Cholesky::new((central + central.transpose()) * 0.5)?,
        })
    }

    /// The motion (ω; v) with I (ω; v) = (n; f), both as (angular; linear) 6-vectors.
    pub fn solve(&self, moment: &Vector3<f64>, force: &Vector3<f64>) -> Motion {
        let angular = self.central.solve(&(moment - self.com.cross(force)));
        Motion {
            angular,
            linear: force / self.mass + self.com.cross(&angular),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_transform() -> Transform {
        Transform::from_placement(&rpy_rotation(&[0.3, -1.1, 2.0]), &Vector3::new(0.5, -0.2, 1.3))
    }

    #[test]
    fn the_inertia_solver_inverts_the_spatial_inertia() {
        let i = SpatialInertia::from_com(
            4.0,
            &Vector3::new(0.1, 0.2, -0.3),
            &Matrix3::new(2.0, 0.1, -0.2, 0.1, 3.0, 0.05, -0.2, 0.05, 1.5),
        );
        let m = Motion::new(Vector3::new(0.1, -0.4, 0.7), Vector3::new(1.0, 2.0, -0.5));
        let f = i.apply(&m);
        let back = InertiaSolver::new(&i).unwrap().solve(&f.moment, &f.force);
        assert!((back.angular - m.angular).norm() + (back.linear - m.linear).norm() < 1e-14);
    }

    #[test]
    fn rpy_composes_fixed_axis_rotations() {
        let rpy = [0.3, -1.1, 2.0];
        let expected = axis_angle(&Vector3::z(), rpy[2])
            * axis_angle(&Vector3::y(), rpy[1])
            * axis_angle(&Vector3::x(), rpy[0]);
        assert!((rpy_rotation(&rpy) - expected).norm() < 1e-15);
    }

    #[test]
    fn transforms_preserve_power_and_invert() {
        let x = sample_transform();
        let m = Motion::new(Vector3::new(0.1, -0.4, 0.7), Vector3::new(1.0, 2.0, -0.5));
        let f = Force {
            moment: Vector3::new(-0.3, 0.2, 0.9),
            force: Vector3::new(0.4, -1.2, 0.6),
        };
        let back = x.motion_back(&x.motion(&m));
        assert!((back.angular - m.angular).norm() + (back.linear - m.linear).norm() < 1e-14);
        // Power is frame-independent: (Xᵀ f) · m_A = f · (X m_A).
        assert!((x.force_back(&f).dot_motion(&m) - x.motion(&m).dot(&f)).abs() < 1e-14);
    }

    #[test]
    fn inertia_transform_matches_the_parallel_axis_theorem() {
        let x = sample_transform();
        let com = Vector3::new(0.1, 0.2, -0.3);
        let ic = Matrix3::new(2.0, 0.1, -0.2, 0.1, 3.0, 0.05, -0.2, 0.05, 1.5);
        let child = SpatialInertia::from_com(4.0, &com, &ic);
        let parent = child.back(&x);
        let com_parent = x.point_back(&com);
        let direct = SpatialInertia::from_com(4.0, &com_parent, &(x.rotation.transpose() * ic * x.rotation));
        assert!((parent.first_moment - direct.first_moment).norm() < 1e-14);
        assert!((parent.rotational - direct.rotational).norm() < 1e-13);
        // The kinetic energy of a motion is the same in both frames.
        let m = Motion::new(Vector3::new(0.1, -0.4, 0.7), Vector3::new(1.0, 2.0, -0.5));
        assert!((parent.kinetic_energy(&m) - child.kinetic_energy(&x.motion(&m))).abs() < 1e-13);
    }

    impl Force {
        fn dot_motion(&self, m: &Motion) -> f64 {
            m.dot(self)
        }
    }
}
