//! An independent reference for the spatial free-floating robot, written directly from the
//! public fields of [`Robot`] (base and joint mass properties, joint placements and axes,
//! frames) with plain 3×3 rotations in the inertial frame. Nothing here uses the crate's
//! spatial algebra, its tree algorithms or its models:
//!
//! * forward kinematics: R_child = R_parent · origin_rotation · Rot(axis, q) (Rodrigues),
//!   p_child = p_parent + R_parent · origin_xyz;
//! * velocities by the geometric formula ω_i = ω₀ + Σ a_j q̇_j,
//!   v_ci = v₀ + ω₀ × (c_i − r₀) + Σ a_j × (c_i − p_j) q̇_j over the joints on the path to the
//!   base, or by central finite differences of positions along a straight path in time;
//! * kinetic energy, linear momentum and angular momentum about the system centre of mass;
//! * the momentum elimination (H*, base velocity) from the kinetic-energy quadratic form;
//! * forward dynamics from Newton–Euler balances of the whole system and of every subtree
//!   about its joint (absolute accelerations, no recursion).
//!
//! Generalized velocities are u = (ω₀, v₀, q̇): the base angular velocity and the velocity of
//! the base frame's origin, both inertial, then the joint rates.

#![allow(dead_code)]

use ffsms::nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use ffsms::spatial::{Frame, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// [a] with [a] b = a × b.
pub fn hat(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The vector of the skew part of `m`: vee((M − Mᵀ)/2).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// Rotation by `angle` about the unit vector `axis`: I + sin θ [k] + (1 − cos θ) [k]².
pub fn rodrigues(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = hat(axis);
    Matrix3::identity() + angle.sin() * k + (1.0 - angle.cos()) * (k * k)
}

/// The rotation exp([w]) of the rotation vector `w`.
pub fn exp_rotation(w: &Vector3<f64>) -> Matrix3<f64> {
    let angle = w.norm();
    if angle == 0.0 {
        Matrix3::identity()
    } else {
        rodrigues(&(w / angle), angle)
    }
}

/// A row-by-row array as a matrix.
pub fn matrix(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

/// The rotation matrix of the unit quaternion (w, x, y, z), written out (Hamilton product,
/// base-frame vectors to inertial ones).
pub fn quaternion_matrix(wxyz: [f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = wxyz;
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// [`quaternion_matrix`] of a nalgebra unit quaternion's (w, x, y, z).
pub fn attitude_matrix(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    let c = q.quaternion();
    quaternion_matrix([c.w, c.i, c.j, c.k])
}

/// Every body's placement and mass properties in the inertial frame, bodies 0 (base) and
/// k + 1 for joint k.
#[derive(Debug, Clone)]
pub struct Pose {
    pub parent: Vec<usize>,
    /// Body axes in inertial coordinates.
    pub rotation: Vec<Matrix3<f64>>,
    /// Body frame origins (for a link: its joint's position).
    pub origin: Vec<Vector3<f64>>,
    /// Joint axes, inertial (entry 0 unused).
    pub axis: Vec<Vector3<f64>>,
    pub mass: Vec<f64>,
    /// Centres of mass, inertial.
    pub com: Vec<Vector3<f64>>,
    /// Inertia tensors about the centres of mass, inertial axes.
    pub inertia: Vec<Matrix3<f64>>,
    /// For each body, the bodies of the joints between it and the base (itself first).
    pub path: Vec<Vec<usize>>,
}

/// Forward kinematics at base attitude `attitude` (base to inertial), base origin `r0` and
/// joint angles `q`.
pub fn pose(robot: &Robot, attitude: &Matrix3<f64>, r0: &Vector3<f64>, q: &[f64]) -> Pose {
    let n = robot.joints.len();
    assert_eq!(q.len(), n);
    let bodies = n + 1;
    let mut p = Pose {
        parent: vec![0; bodies],
        rotation: vec![Matrix3::identity(); bodies],
        origin: vec![Vector3::zeros(); bodies],
        axis: vec![Vector3::zeros(); bodies],
        mass: vec![0.0; bodies],
        com: vec![Vector3::zeros(); bodies],
        inertia: vec![Matrix3::zeros(); bodies],
        path: vec![Vec::new(); bodies],
    };
    let place = |p: &mut Pose, b: usize, mass: f64, com: [f64; 3], inertia: &[[f64; 3]; 3]| {
        let r = p.rotation[b];
        p.mass[b] = mass;
        p.com[b] = p.origin[b] + r * Vector3::from(com);
        p.inertia[b] = r * matrix(inertia) * r.transpose();
    };
    p.rotation[0] = *attitude;
    p.origin[0] = *r0;
    place(&mut p, 0, robot.base.mass, robot.base.com, &robot.base.inertia);
    let mut done = vec![false; bodies];
    done[0] = true;
    for _pass in 0..bodies {
        for (k, joint) in robot.joints.iter().enumerate() {
            let b = k + 1;
            let parent = joint.parent;
            if done[b] || !done[parent] {
                continue;
            }
            let axis = Vector3::from(joint.axis);
            let rp = p.rotation[parent];
            p.parent[b] = parent;
            p.rotation[b] = rp * matrix(&joint.origin_rotation) * rodrigues(&axis, q[k]);
            p.origin[b] = p.origin[parent] + rp * Vector3::from(joint.origin_xyz);
            p.axis[b] = p.rotation[b] * axis;
            let mut path = vec![b];
            path.extend(p.path[parent].iter().copied());
            p.path[b] = path;
            place(
                &mut p,
                b,
                joint.inertia.mass,
                joint.inertia.com,
                &joint.inertia.inertia,
            );
            done[b] = true;
        }
    }
    assert!(
        done.iter().all(|d| *d),
        "the reference could not place every body"
    );
    p
}

impl Pose {
    pub fn bodies(&self) -> usize {
        self.mass.len()
    }

    pub fn dof(&self) -> usize {
        self.mass.len() - 1
    }

    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// The system centre of mass.
    pub fn centre_of_mass(&self) -> Vector3<f64> {
        self.com
            .iter()
            .zip(&self.mass)
            .map(|(c, m)| c * *m)
            .sum::<Vector3<f64>>()
            / self.total_mass()
    }

    /// The locked (rigid) inertia of the whole system about its centre of mass, inertial.
    pub fn locked_inertia(&self) -> Matrix3<f64> {
        let centre = self.centre_of_mass();
        (0..self.bodies())
            .map(|b| {
                let d = self.com[b] - centre;
                self.inertia[b] + self.mass[b] * (d.norm_squared() * Matrix3::identity() - d * d.transpose())
            })
            .sum()
    }

    /// A frame's origin and axes (inertial).
    pub fn frame(&self, frame: &Frame) -> (Vector3<f64>, Matrix3<f64>) {
        let r = self.rotation[frame.body];
        (
            self.origin[frame.body] + r * Vector3::from(frame.origin_xyz),
            r * matrix(&frame.rotation),
        )
    }

    /// The angular velocity of body `b`.
    pub fn angular_velocity(&self, b: usize, omega0: &Vector3<f64>, qd: &[f64]) -> Vector3<f64> {
        self.path[b]
            .iter()
            .fold(*omega0, |w, &j| w + self.axis[j] * qd[j - 1])
    }

    /// The velocity of the point of body `b` that is at `x` (geometric formula).
    pub fn point_velocity(
        &self,
        b: usize,
        x: &Vector3<f64>,
        omega0: &Vector3<f64>,
        v0: &Vector3<f64>,
        qd: &[f64],
    ) -> Vector3<f64> {
        self.path[b]
            .iter()
            .fold(v0 + omega0.cross(&(x - self.origin[0])), |v, &j| {
                v + self.axis[j].cross(&(x - self.origin[j])) * qd[j - 1]
            })
    }

    /// Every body's centre-of-mass velocity and angular velocity.
    pub fn velocities(&self, omega0: &Vector3<f64>, v0: &Vector3<f64>, qd: &[f64]) -> Velocities {
        Velocities {
            v: (0..self.bodies())
                .map(|b| self.point_velocity(b, &self.com[b], omega0, v0, qd))
                .collect(),
            omega: (0..self.bodies())
                .map(|b| self.angular_velocity(b, omega0, qd))
                .collect(),
        }
    }

    /// The acceleration of the material point of body `b` at `x`, by differentiating the
    /// geometric velocity formula: with ȧ_j = ω_j × a_j and ṗ_j the velocity of joint j's
    /// origin,
    /// a = v̇₀ + ω̇₀ × (x − r₀) + ω₀ × (ẋ − v₀)
    ///     + Σ [(ω_j × a_j) × (x − p_j) q̇_j + a_j × (ẋ − ṗ_j) q̇_j + a_j × (x − p_j) q̈_j].
    pub fn point_acceleration(
        &self,
        b: usize,
        x: &Vector3<f64>,
        base: &BaseMotion,
        qd: &[f64],
        qdd: &[f64],
    ) -> Vector3<f64> {
        let (w0, v0) = (&base.omega0, &base.v0);
        let xd = self.point_velocity(b, x, w0, v0, qd);
        let r0 = self.origin[0];
        let mut a = base.v0_dot + base.omega0_dot.cross(&(x - r0)) + w0.cross(&(xd - v0));
        for &j in &self.path[b] {
            let wj = self.angular_velocity(j, w0, qd);
            let aj = self.axis[j];
            let pj = self.origin[j];
            let pj_dot = self.point_velocity(j, &pj, w0, v0, qd);
            let d = x - pj;
            a += wj.cross(&aj).cross(&d) * qd[j - 1]
                + aj.cross(&(xd - pj_dot)) * qd[j - 1]
                + aj.cross(&d) * qdd[j - 1];
        }
        a
    }

    /// The angular acceleration of body `b`: ω̇₀ + Σ (a_j q̈_j + (ω_j × a_j) q̇_j).
    pub fn angular_acceleration(&self, b: usize, base: &BaseMotion, qd: &[f64], qdd: &[f64]) -> Vector3<f64> {
        self.path[b].iter().fold(base.omega0_dot, |al, &j| {
            let wj = self.angular_velocity(j, &base.omega0, qd);
            al + self.axis[j] * qdd[j - 1] + wj.cross(&self.axis[j]) * qd[j - 1]
        })
    }

    /// Kinetic energy, linear momentum, angular momentum about the system centre of mass,
    /// with the sums of the magnitudes of the terms as scales for the comparisons.
    pub fn totals(&self, vel: &Velocities) -> Totals {
        let centre = self.centre_of_mass();
        let mut t = Totals {
            energy: 0.0,
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
            linear_scale: 0.0,
            angular_scale: 0.0,
        };
        for b in 0..self.bodies() {
            let (m, v, w) = (self.mass[b], vel.v[b], vel.omega[b]);
            let iw = self.inertia[b] * w;
            let arm = (self.com[b] - centre).cross(&(m * v));
            t.energy += 0.5 * m * v.norm_squared() + 0.5 * w.dot(&iw);
            t.linear += m * v;
            t.angular += arm + iw;
            t.linear_scale += m * v.norm();
            t.angular_scale += (self.com[b] - centre).norm() * m * v.norm() + iw.norm();
        }
        t
    }

    /// The kinetic energy's matrix in u = (ω₀, v₀, q̇): T = ½ uᵀ M u, from the velocities at
    /// unit generalized velocities.
    pub fn generalized_mass(&self) -> DMatrix<f64> {
        let n = self.dof();
        let size = 6 + n;
        let unit = |i: usize| {
            let mut u = DVector::zeros(size);
            u[i] = 1.0;
            u
        };
        let columns: Vec<Velocities> = (0..size).map(|i| self.velocities_of(&unit(i))).collect();
        DMatrix::from_fn(size, size, |i, j| {
            (0..self.bodies())
                .map(|b| {
                    let (vi, vj) = (columns[i].v[b], columns[j].v[b]);
                    let (wi, wj) = (columns[i].omega[b], columns[j].omega[b]);
                    self.mass[b] * vi.dot(&vj) + wi.dot(&(self.inertia[b] * wj))
                })
                .sum()
        })
    }

    /// [`Self::velocities`] of a generalized velocity u = (ω₀, v₀, q̇).
    pub fn velocities_of(&self, u: &DVector<f64>) -> Velocities {
        let w0 = Vector3::new(u[0], u[1], u[2]);
        let v0 = Vector3::new(u[3], u[4], u[5]);
        self.velocities(&w0, &v0, &u.as_slice()[6..])
    }

    /// The momentum elimination from the kinetic energy: ∂T/∂(ω₀, v₀) is the angular
    /// momentum about the base origin and the linear momentum, so zero linear momentum and
    /// angular momentum h_cm about the centre of mass mean M_bb (ω₀; v₀) = (h_cm; 0) − M_bq q̇,
    /// and H* = M_qq − M_qb M_bb⁻¹ M_bq.
    pub fn reduced(&self, h_cm: &Vector3<f64>, qd: &[f64]) -> ReducedReference {
        let n = self.dof();
        let m = self.generalized_mass();
        let mbb = m.view((0, 0), (6, 6)).into_owned();
        let mbq = m.view((0, 6), (6, n)).into_owned();
        let mqq = m.view((6, 6), (n, n)).into_owned();
        let lu = mbb.clone().lu();
        let h = &mqq - mbq.transpose() * lu.solve(&mbq).unwrap();
        let mut rhs = DVector::zeros(6);
        rhs.rows_mut(0, 3).copy_from(h_cm);
        rhs -= &mbq * DVector::from_column_slice(qd);
        let base = lu.solve(&rhs).unwrap();
        ReducedReference {
            h,
            omega0: Vector3::new(base[0], base[1], base[2]),
            v0: Vector3::new(base[3], base[4], base[5]),
        }
    }

    /// The Newton–Euler residual at accelerations `acc` = (ω̇₀, v̇₀, q̈): the total force
    /// Σ m a_c, the total moment about the centre of mass Σ (c − C) × m a_c + I α + ω × I ω,
    /// and for each joint k a_k · Σ over its subtree of the same about p_k, minus τ_k.
    fn newton_euler_residual(
        &self,
        omega0: &Vector3<f64>,
        v0: &Vector3<f64>,
        qd: &[f64],
        tau: &[f64],
        acc: &DVector<f64>,
    ) -> DVector<f64> {
        let n = self.dof();
        let base = BaseMotion {
            omega0: *omega0,
            v0: *v0,
            omega0_dot: Vector3::new(acc[0], acc[1], acc[2]),
            v0_dot: Vector3::new(acc[3], acc[4], acc[5]),
        };
        let qdd = &acc.as_slice()[6..];
        let centre = self.centre_of_mass();
        let mut force = Vec::with_capacity(self.bodies());
        let mut moment = Vec::with_capacity(self.bodies());
        for b in 0..self.bodies() {
            let a = self.point_acceleration(b, &self.com[b], &base, qd, qdd);
            let w = self.angular_velocity(b, omega0, qd);
            let al = self.angular_acceleration(b, &base, qd, qdd);
            force.push(self.mass[b] * a);
            moment.push(self.inertia[b] * al + w.cross(&(self.inertia[b] * w)));
        }
        let mut r = DVector::zeros(6 + n);
        let total_force: Vector3<f64> = force.iter().sum();
        let total_moment: Vector3<f64> = (0..self.bodies())
            .map(|b| (self.com[b] - centre).cross(&force[b]) + moment[b])
            .sum();
        r.rows_mut(0, 3).copy_from(&total_force);
        r.rows_mut(3, 3).copy_from(&total_moment);
        for k in 1..=n {
            let about = self.origin[k];
            let m: Vector3<f64> = (1..self.bodies())
                .filter(|&b| self.path[b].contains(&k))
                .map(|b| (self.com[b] - about).cross(&force[b]) + moment[b])
                .sum();
            r[5 + k] = self.axis[k].dot(&m) - tau[k - 1];
        }
        r
    }

    /// Forward dynamics of the free system (no external force) at base velocity (ω₀, v₀),
    /// joint rates `qd` and torques `tau`: (ω̇₀, v̇₀, q̈), from the Newton–Euler residual,
    /// which is affine in the accelerations.
    pub fn forward_dynamics(
        &self,
        omega0: &Vector3<f64>,
        v0: &Vector3<f64>,
        qd: &[f64],
        tau: &[f64],
    ) -> (Vector3<f64>, Vector3<f64>, DVector<f64>) {
        let size = 6 + self.dof();
        let zero = DVector::zeros(size);
        let r0 = self.newton_euler_residual(omega0, v0, qd, tau, &zero);
        let mut a = DMatrix::zeros(size, size);
        for j in 0..size {
            let mut e = DVector::zeros(size);
            e[j] = 1.0;
            let col = self.newton_euler_residual(omega0, v0, qd, tau, &e) - &r0;
            a.set_column(j, &col);
        }
        let acc = a.lu().solve(&(-r0)).unwrap();
        (
            Vector3::new(acc[0], acc[1], acc[2]),
            Vector3::new(acc[3], acc[4], acc[5]),
            acc.rows(6, size - 6).into_owned(),
        )
    }
}

/// Centre-of-mass velocities and angular velocities of bodies 0..=N.
#[derive(Debug, Clone)]
pub struct Velocities {
    pub v: Vec<Vector3<f64>>,
    pub omega: Vec<Vector3<f64>>,
}

/// The base's velocity and acceleration (inertial).
#[derive(Debug, Clone, Copy)]
pub struct BaseMotion {
    pub omega0: Vector3<f64>,
    pub v0: Vector3<f64>,
    pub omega0_dot: Vector3<f64>,
    pub v0_dot: Vector3<f64>,
}

/// Energy and momenta of the system.
#[derive(Debug, Clone, Copy)]
pub struct Totals {
    pub energy: f64,
    pub linear: Vector3<f64>,
    /// About the system centre of mass.
    pub angular: Vector3<f64>,
    /// Σ m |v|.
    pub linear_scale: f64,
    /// Σ |c − C| m |v| + |I ω|.
    pub angular_scale: f64,
}

/// H* and the base velocity of the reference momentum elimination.
#[derive(Debug, Clone)]
pub struct ReducedReference {
    pub h: DMatrix<f64>,
    pub omega0: Vector3<f64>,
    pub v0: Vector3<f64>,
}

/// Velocities by central differences of positions along the straight path
/// R(t) = exp([ω₀] t) R, r₀(t) = r₀ + v₀ t, q(t) = q + q̇ t (step `dt`); angular velocities from
/// the skew part of Ṙ_i R_iᵀ.
#[allow(clippy::too_many_arguments)]
pub fn finite_difference_velocities(
    robot: &Robot,
    attitude: &Matrix3<f64>,
    r0: &Vector3<f64>,
    q: &[f64],
    omega0: &Vector3<f64>,
    v0: &Vector3<f64>,
    qd: &[f64],
    dt: f64,
) -> Velocities {
    let at = |t: f64| {
        let qt: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + b * t).collect();
        pose(
            robot,
            &(exp_rotation(&(omega0 * t)) * attitude),
            &(r0 + v0 * t),
            &qt,
        )
    };
    let (plus, minus, now) = (at(dt), at(-dt), at(0.0));
    let bodies = now.bodies();
    Velocities {
        v: (0..bodies)
            .map(|b| (plus.com[b] - minus.com[b]) / (2.0 * dt))
            .collect(),
        omega: (0..bodies)
            .map(
                |b| vee(&((plus.rotation[b] - minus.rotation[b]) / (2.0 * dt) * now.rotation[b].transpose())),
            )
            .collect(),
    }
}

/// Seeded generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform in [−a, a].
pub fn sym(rng: &mut ChaCha8Rng, a: f64) -> f64 {
    rng.random_range(-a..=a)
}

/// N values uniform in [−a, a].
pub fn syms(rng: &mut ChaCha8Rng, n: usize, a: f64) -> Vec<f64> {
    (0..n).map(|_| sym(rng, a)).collect()
}

/// A vector uniform in [−a, a]³.
pub fn vec3(rng: &mut ChaCha8Rng, a: f64) -> Vector3<f64> {
    Vector3::new(sym(rng, a), sym(rng, a), sym(rng, a))
}

/// A random attitude (uniform in the ball, rejected near zero, normalised).
pub fn attitude(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    loop {
        let v = [sym(rng, 1.0), sym(rng, 1.0), sym(rng, 1.0), sym(rng, 1.0)];
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if (0.1..=1.0).contains(&norm) {
            return UnitQuaternion::from_quaternion(ffsms::nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]));
        }
    }
}

/// ‖a − b‖ / ‖b‖.
pub fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    let n: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    d / n
}

/// max |a − b| / max |b|.
pub fn rel_max(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let n = b.iter().fold(0.0f64, |m, y| m.max(y.abs()));
    d / n
}

/// SPART's 7-DOF arm.
pub fn spart() -> Robot {
    Robot::from_urdf_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf"),
    )
    .unwrap()
}
