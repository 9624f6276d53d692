//! The recursive algorithms on the kinematic tree, in body coordinates (Featherstone):
//! forward kinematics, the composite-rigid-body algorithm for the mass matrix of the
//! floating-base system and the recursive Newton–Euler algorithm for its bias forces. All
//! buffers are allocated once, in [`TreeWorkspace::new`].

use nalgebra::{DMatrix, DVector, Dyn, Matrix3, Matrix6, OMatrix, U6, Vector3, Vector6};

use super::algebra::{Force, Motion, SpatialInertia, Transform, skew};
use super::error::RobotError;
use super::robot::Robot;

/// The constant data of the tree, bodies numbered 0 (base) and k + 1 for joint k.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tree {
    /// Bodies 1..=N, parents first.
    pub order: Vec<usize>,
    /// The parent body of each body (entry 0 unused).
    pub parent: Vec<usize>,
    placement: Vec<Matrix3<f64>>,
    origin: Vec<Vector3<f64>>,
    /// Joint axes in their link frames (entry 0 unused).
    pub axis: Vec<Vector3<f64>>,
    /// Each body's spatial inertia in its frame.
    pub inertia: Vec<SpatialInertia>,
}

impl Tree {
    /// The tree of a checked robot.
    pub fn new(robot: &Robot) -> Result<Self, RobotError> {
        robot.validate()?;
        let order = robot.topological_order()?.into_iter().map(|k| k + 1).collect();
        let mut parent = vec![0];
        let mut placement = vec![Matrix3::identity()];
        let mut origin = vec![Vector3::zeros()];
        let mut axis = vec![Vector3::zeros()];
        let mut inertia = vec![robot.base.spatial()];
        for joint in &robot.joints {
            parent.push(joint.parent);
            placement.push(joint.placement());
            origin.push(Vector3::from(joint.origin_xyz));
            axis.push(Vector3::from(joint.axis));
            inertia.push(joint.inertia.spatial());
        }
        Ok(Self {
            order,
            parent,
            placement,
            origin,
            axis,
            inertia,
        })
    }

    /// N.
    pub fn dof(&self) -> usize {
        self.parent.len() - 1
    }

    /// The joint's motion subspace S = (axis, 0) in its link frame.
    pub fn subspace(&self, body: usize) -> Motion {
        Motion::new(self.axis[body], Vector3::zeros())
    }

    /// The transform from body `b`'s parent to body `b` at joint angle `q`.
    fn joint_transform(&self, b: usize, q: f64) -> Transform {
        let rotation = self.placement[b] * super::algebra::axis_angle(&self.axis[b], q);
        Transform::from_placement(&rotation, &self.origin[b])
    }
}

/// The 6×6 matrix of a spatial inertia in (ω, v) order.
pub(crate) fn inertia_matrix(i: &SpatialInertia) -> Matrix6<f64> {
    let h = skew(&i.first_moment);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&i.rotational);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&h);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&h.transpose());
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * i.mass));
    m
}

/// A motion as (ω; v).
pub(crate) fn motion_vector(m: &Motion) -> Vector6<f64> {
    Vector6::new(
        m.angular.x,
        m.angular.y,
        m.angular.z,
        m.linear.x,
        m.linear.y,
        m.linear.z,
    )
}

/// (ω; v) as a motion.
pub(crate) fn motion_of(v: &Vector6<f64>) -> Motion {
    Motion::new(
        v.fixed_rows::<3>(0).into_owned(),
        v.fixed_rows::<3>(3).into_owned(),
    )
}

/// A force as (n; f).
pub(crate) fn force_vector(f: &Force) -> Vector6<f64> {
    Vector6::new(
        f.moment.x, f.moment.y, f.moment.z, f.force.x, f.force.y, f.force.z,
    )
}

/// Buffers of the tree algorithms for one robot.
#[derive(Debug, Clone)]
pub(crate) struct TreeWorkspace {
    /// Parent-to-body transforms at the current q.
    pub x: Vec<Transform>,
    /// Base-to-body transforms at the current q.
    pub from_base: Vec<Transform>,
    /// Body velocities (body coordinates).
    pub v: Vec<Motion>,
    a: Vec<Motion>,
    f: Vec<Force>,
    composite: Vec<SpatialInertia>,
    /// I_C: the whole system's spatial inertia in base coordinates at the base origin.
    pub system_inertia: SpatialInertia,
    /// F: the system momentum per unit joint rate, (n; f) in base coordinates (6 × N).
    pub coupling: OMatrix<f64, U6, Dyn>,
    /// H_mm: the joints' block of the mass matrix (N × N).
    pub joint_inertia: DMatrix<f64>,
    /// The base rows of the last inverse dynamics: the wrench the base would need (base
    /// coordinates).
    pub base_force: Vector6<f64>,
    /// The joint rows of the last inverse dynamics.
    pub joint_force: DVector<f64>,
}

impl TreeWorkspace {
    /// Buffers for `tree`.
    pub fn new(tree: &Tree) -> Self {
        let bodies = tree.parent.len();
        let n = tree.dof();
        Self {
            x: vec![Transform::identity(); bodies],
            from_base: vec![Transform::identity(); bodies],
            v: vec![Motion::default(); bodies],
            a: vec![Motion::default(); bodies],
            f: vec![Force::default(); bodies],
            composite: vec![SpatialInertia::default(); bodies],
            system_inertia: SpatialInertia::default(),
            coupling: OMatrix::<f64, U6, Dyn>::zeros(n),
            joint_inertia: DMatrix::zeros(n, n),
            base_force: Vector6::zeros(),
            joint_force: DVector::zeros(n),
        }
    }

    /// Forward kinematics: `x` and `from_base` at joint angles `q`.
    pub fn kinematics(&mut self, tree: &Tree, q: &[f64]) {
        for &b in &tree.order {
            let p = tree.parent[b];
            self.x[b] = tree.joint_transform(b, q[b - 1]);
            self.from_base[b] = self.x[b].after(&self.from_base[p]);
        }
    }

    /// The composite-rigid-body algorithm at the current kinematics: I_C, F and H_mm.
    pub fn mass_matrix(&mut self, tree: &Tree) {
        self.composite.copy_from_slice(&tree.inertia);
        for &b in tree.order.iter().rev() {
            let moved = self.composite[b].back(&self.x[b]);
            let p = tree.parent[b];
            self.composite[p] = self.composite[p].plus(&moved);
        }
        self.system_inertia = self.composite[0];
        for &b in &tree.order {
            let k = b - 1;
            let mut f = self.composite[b].apply(&tree.subspace(b));
            self.joint_inertia[(k, k)] = tree.subspace(b).dot(&f);
            let mut j = b;
            while tree.parent[j] != 0 {
                f = self.x[j].force_back(&f);
                j = tree.parent[j];
                let h = tree.subspace(j).dot(&f);
                self.joint_inertia[(k, j - 1)] = h;
                self.joint_inertia[(j - 1, k)] = h;
            }
            f = self.x[j].force_back(&f);
            self.coupling.set_column(k, &force_vector(&f));
        }
    }

    /// Recursive Newton–Euler at the current kinematics: the base wrench and joint forces
    /// that produce base twist `base_velocity` and acceleration `base_acceleration` (base
    /// coordinates) with joint rates `qd` and accelerations `qdd` (`None`: zero).
    pub fn inverse_dynamics(
        &mut self,
        tree: &Tree,
        base_velocity: &Motion,
        base_acceleration: &Motion,
        qd: &[f64],
        qdd: Option<&[f64]>,
    ) {
        self.v[0] = *base_velocity;
        self.a[0] = *base_acceleration;
        let i0 = &tree.inertia[0];
        self.f[0] = i0
            .apply(&self.a[0])
            .plus(&self.v[0].cross_force(&i0.apply(&self.v[0])));
        for &b in &tree.order {
            let p = tree.parent[b];
            let s = tree.subspace(b);
            let rate = s.scaled(qd[b - 1]);
            self.v[b] = self.x[b].motion(&self.v[p]).plus(&rate);
            let mut a = self.x[b].motion(&self.a[p]).plus(&self.v[b].cross_motion(&rate));
            if let Some(qdd) = qdd {
                a = a.plus(&s.scaled(qdd[b - 1]));
            }
            self.a[b] = a;
            let i = &tree.inertia[b];
            self.f[b] = i.apply(&a).plus(&self.v[b].cross_force(&i.apply(&self.v[b])));
        }
        for &b in tree.order.iter().rev() {
            self.joint_force[b - 1] = tree.subspace(b).dot(&self.f[b]);
            let back = self.x[b].force_back(&self.f[b]);
            let p = tree.parent[b];
            self.f[p] = self.f[p].plus(&back);
        }
        self.base_force = force_vector(&self.f[0]);
    }

    /// The bias when every body moves with the same twist (q̇ = 0, no accelerations), at the
    /// current kinematics and composite inertias: each subtree's force is v ×* I^c v, so joint
    /// k takes S_kᵀ (v_k ×* I^c_k v_k) with v_k the twist in its frame, and the base
    /// V ×* I_C V. Same result as [`Self::inverse_dynamics`] with q̇ = 0, in one pass.
    pub fn rigid_motion_bias(&mut self, tree: &Tree, twist: &Motion) {
        for &b in &tree.order {
            let v = self.from_base[b].motion(twist);
            let f = v.cross_force(&self.composite[b].apply(&v));
            self.joint_force[b - 1] = tree.subspace(b).dot(&f);
        }
        self.base_force = force_vector(&twist.cross_force(&self.system_inertia.apply(twist)));
    }
}
