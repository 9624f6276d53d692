//! The full spatial model for simulation: the base's 6 degrees of freedom, the N joints, and
//! the panel and slosh coordinates η and s on the base.
//!
//! The base translation is carried by the system centre of mass r_cm and its velocity
//! v_cm: with no external force v̇_cm = 0 exactly, so the linear momentum M v_cm keeps its
//! initial value (zero from [`SpatialFullModel::consistent_state`]); the base origin is
//! r₀ = r_cm − R c(q, η, s). The generalized speeds are u = (ω_b, v_b, q̇, η̇, ṡ) with the base
//! twist in base axes; v_b follows from v_cm. The equations of motion M(q, η, s) u̇ + b = f
//! come from the composite-rigid-body algorithm and Newton–Euler on the tree, plus the
//! appendages' integrals on the base (Kane's form), solved by Cholesky.
//!
//! State x ∈ ℝ^(17+2N): [r_cm (3); attitude w, x, y, z (4); q (N); η; s; v_cm (3); ω_b (3,
//! base axes); q̇ (N); η̇; ṡ]. An absent appendage's coordinate and rate stay where they are.

use nalgebra::{Cholesky, DMatrix, DVector, Quaternion, UnitQuaternion, Vector3};

use super::algebra::{Force, Motion, SpatialInertia};
use super::appendage::{BaseAppendages, BaseMode};
use super::error::RobotError;
use super::reduced::{SpatialReducedModel, check_input};
use super::robot::Robot;
use super::tree::{force_vector, inertia_matrix};
use crate::ModelError;

/// A state of the full model, laid out as in the module documentation.
pub type SpatialState = DVector<f64>;

/// Inputs of [`SpatialFullModel::consistent_state`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialInitialConditions {
    /// The base attitude.
    pub attitude: UnitQuaternion<f64>,
    /// Joint angles (rad), URDF order.
    pub q: Vec<f64>,
    /// Joint rates (rad/s).
    pub qd: Vec<f64>,
    /// The angular momentum about the system centre of mass, inertial axes (N m s).
    pub h_cm: Vector3<f64>,
    /// Panel modal amplitude and rate (η, η̇).
    pub panel: (f64, f64),
    /// Slosh displacement and rate (s, ṡ).
    pub slosh: (f64, f64),
    /// Where the system centre of mass is (m).
    pub centre_of_mass: Vector3<f64>,
}

impl SpatialInitialConditions {
    /// The rigid state with the appendages at rest and the centre of mass at the origin.
    pub fn at_rest(attitude: UnitQuaternion<f64>, q: Vec<f64>, qd: Vec<f64>, h_cm: Vector3<f64>) -> Self {
        Self {
            attitude,
            q,
            qd,
            h_cm,
            panel: (0.0, 0.0),
            slosh: (0.0, 0.0),
            centre_of_mass: Vector3::zeros(),
        }
    }
}

/// Offsets of the blocks of a state for N joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Layout {
    n: usize,
}

impl Layout {
    const ATTITUDE: usize = 3;
    const Q: usize = 7;
    fn eta(&self) -> usize {
        7 + self.n
    }
    fn velocities(&self) -> usize {
        9 + self.n
    }
    fn omega(&self) -> usize {
        self.velocities() + 3
    }
    fn qd(&self) -> usize {
        self.velocities() + 6
    }
    fn eta_dot(&self) -> usize {
        self.qd() + self.n
    }
    fn len(&self) -> usize {
        17 + 2 * self.n
    }
    /// Generalized speeds u = (ω_b, v_b, q̇, η̇, ṡ).
    fn speeds(&self) -> usize {
        8 + self.n
    }
}

/// The full model of a robot with its base appendages, with its evaluation buffers.
#[derive(Debug, Clone)]
pub struct SpatialFullModel {
    rigid: SpatialReducedModel,
    appendages: [Option<BaseMode>; 2],
    layout: Layout,
    total_mass: f64,
    mass: DMatrix<f64>,
    speeds: DVector<f64>,
    rhs: DVector<f64>,
}

/// What [`SpatialFullModel::assemble`] leaves for the caller.
struct Assembled {
    attitude: UnitQuaternion<f64>,
    /// The whole system's spatial inertia at the base origin, base axes.
    system: SpatialInertia,
}

impl SpatialFullModel {
    /// The model of `robot` with `appendages` on its base.
    pub fn new(robot: &Robot, appendages: &BaseAppendages) -> Result<Self, RobotError> {
        let rigid = SpatialReducedModel::new(robot)?;
        let panel = appendages.panel.as_ref().map(BaseMode::panel).transpose()?;
        let slosh = appendages.slosh.as_ref().map(BaseMode::slosh).transpose()?;
        let layout = Layout { n: rigid.dof() };
        let extra: f64 = [&panel, &slosh]
            .iter()
            .filter_map(|a| a.as_ref())
            .map(|a| a.inertia(0.0).mass)
            .sum();
        let speeds = layout.speeds();
        Ok(Self {
            total_mass: robot.total_mass() + extra,
            rigid,
            appendages: [panel, slosh],
            layout,
            mass: DMatrix::zeros(speeds, speeds),
            speeds: DVector::zeros(speeds),
            rhs: DVector::zeros(speeds),
        })
    }

    /// N, the number of joints.
    pub fn dof(&self) -> usize {
        self.layout.n
    }

    /// The length of a state, 17 + 2N.
    pub fn state_len(&self) -> usize {
        self.layout.len()
    }

    /// The total mass of the base, the links and the appendages (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    fn check_state(&self, x: &[f64]) -> Result<(), ModelError> {
        check_input("the state", x, self.layout.len())
    }

    /// The joint angles of a state.
    pub fn joint_angles<'a>(&self, x: &'a [f64]) -> Result<&'a [f64], ModelError> {
        self.check_state(x)?;
        Ok(&x[Layout::Q..Layout::Q + self.layout.n])
    }

    /// The joint rates of a state.
    pub fn joint_rates<'a>(&self, x: &'a [f64]) -> Result<&'a [f64], ModelError> {
        self.check_state(x)?;
        Ok(&x[self.layout.qd()..self.layout.qd() + self.layout.n])
    }

    /// (η, s) of a state.
    pub fn appendage_coordinates(&self, x: &[f64]) -> Result<[f64; 2], ModelError> {
        self.check_state(x)?;
        Ok([x[self.layout.eta()], x[self.layout.eta() + 1]])
    }

    /// The base attitude of a state, normalised (integration drifts the quaternion's norm; a
    /// norm below 0.5 is an error).
    pub fn attitude(&self, x: &[f64]) -> Result<UnitQuaternion<f64>, ModelError> {
        self.check_state(x)?;
        let a = &x[Layout::ATTITUDE..Layout::ATTITUDE + 4];
        let q = Quaternion::new(a[0], a[1], a[2], a[3]);
        if q.norm().is_nan() || q.norm() <= 0.5 {
            return Err(ModelError::DegenerateAttitude { norm: q.norm() });
        }
        Ok(UnitQuaternion::from_quaternion(q))
    }

    /// Rescales the attitude quaternion of `x` to unit norm (after an integration step).
    pub fn renormalize(&self, x: &mut [f64]) -> Result<(), ModelError> {
        self.attitude(x)?;
        let a = &mut x[Layout::ATTITUDE..Layout::ATTITUDE + 4];
        let norm = a.iter().map(|v| v * v).sum::<f64>().sqrt();
        a.iter_mut().for_each(|v| *v /= norm);
        Ok(())
    }

    /// The mass matrix in u = (ω_b, v_b, q̇, η̇, ṡ) and the speeds u at `x`; an absent
    /// appendage's row and column are the identity's (its acceleration comes out zero).
    fn assemble(&mut self, x: &[f64]) -> Result<Assembled, ModelError> {
        let attitude = self.attitude(x)?;
        let n = self.layout.n;
        let q = &x[Layout::Q..Layout::Q + n];
        self.rigid.ws.kinematics(&self.rigid.tree, q);
        self.rigid.ws.mass_matrix(&self.rigid.tree);
        let ws = &self.rigid.ws;
        let mut system = ws.system_inertia;
        self.mass.fill(0.0);
        let eta = self.layout.eta();
        for (a, mode) in self.appendages.iter().enumerate() {
            let row = 6 + n + a;
            match mode {
                Some(mode) => {
                    system = system.plus(&mode.inertia(x[eta + a]));
                    let g = force_vector(&mode.coupling());
                    for i in 0..6 {
                        self.mass[(i, row)] = g[i];
                        self.mass[(row, i)] = g[i];
                    }
                    self.mass[(row, row)] = mode.modal_mass();
                }
                None => self.mass[(row, row)] = 1.0,
            }
        }
        self.mass
            .fixed_view_mut::<6, 6>(0, 0)
            .copy_from(&inertia_matrix(&system));
        self.mass.view_mut((0, 6), (6, n)).copy_from(&ws.coupling);
        ws.coupling.transpose_to(&mut self.mass.view_mut((6, 0), (n, 6)));
        self.mass.view_mut((6, 6), (n, n)).copy_from(&ws.joint_inertia);
        // u = (ω_b, v_b, q̇, ξ̇): v_b from the linear momentum M v_cm.
        let v = self.layout.velocities();
        let omega = Vector3::new(x[v + 3], x[v + 4], x[v + 5]);
        let mut momentum =
            attitude.inverse_transform_vector(&Vector3::new(x[v], x[v + 1], x[v + 2])) * system.mass;
        momentum += system.first_moment.cross(&omega);
        for k in 0..n {
            momentum -= ws.coupling.fixed_view::<3, 1>(3, k) * x[self.layout.qd() + k];
        }
        for (a, mode) in self.appendages.iter().enumerate() {
            if let Some(mode) = mode {
                momentum -= mode.coupling().force * x[self.layout.eta_dot() + a];
            }
        }
        let v_b = momentum / system.mass;
        self.speeds.fixed_rows_mut::<3>(0).copy_from(&omega);
        self.speeds.fixed_rows_mut::<3>(3).copy_from(&v_b);
        self.speeds
            .rows_mut(6, n + 2)
            .copy_from_slice(&x[self.layout.qd()..self.layout.qd() + n + 2]);
        for (a, mode) in self.appendages.iter().enumerate() {
            if mode.is_none() {
                self.speeds[6 + n + a] = 0.0;
            }
        }
        Ok(Assembled { attitude, system })
    }

    /// The state derivative ẋ = f(x, τ) into `dx`, for joint torques `tau`.
    pub fn state_derivative(&mut self, x: &[f64], tau: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        let n = self.layout.n;
        check_input("τ", tau, n)?;
        if dx.len() != self.layout.len() {
            return Err(ModelError::WrongLength {
                what: "the state derivative",
                expected: self.layout.len(),
                got: dx.len(),
            });
        }
        self.assemble(x)?;
        let twist = Motion::new(
            self.speeds.fixed_rows::<3>(0).into_owned(),
            self.speeds.fixed_rows::<3>(3).into_owned(),
        );
        let qd = &x[self.layout.qd()..self.layout.qd() + n];
        self.rigid
            .ws
            .inverse_dynamics(&self.rigid.tree, &twist, &Motion::default(), qd, None);
        let ws = &self.rigid.ws;
        let mut base = Force {
            moment: -ws.base_force.fixed_rows::<3>(0).into_owned(),
            force: -ws.base_force.fixed_rows::<3>(3).into_owned(),
        };
        for (k, (t, b)) in tau.iter().zip(ws.joint_force.iter()).enumerate() {
            self.rhs[6 + k] = t - b;
        }
        let (eta, eta_dot) = (self.layout.eta(), self.layout.eta_dot());
        for (a, mode) in self.appendages.iter().enumerate() {
            self.rhs[6 + n + a] = match mode {
                Some(mode) => {
                    let (wrench, modal) = mode.velocity_terms(&twist, x[eta + a], x[eta_dot + a]);
                    base.moment -= wrench.moment;
                    base.force -= wrench.force;
                    mode.elastic_force(x[eta + a], x[eta_dot + a]) - modal
                }
                None => 0.0,
            };
        }
        self.rhs.fixed_rows_mut::<6>(0).copy_from(&force_vector(&base));
        let factor = std::mem::replace(&mut self.mass, DMatrix::zeros(0, 0));
        let Some(chol) = Cholesky::new(factor) else {
            let speeds = self.layout.speeds();
            self.mass = DMatrix::zeros(speeds, speeds);
            return Err(ModelError::NotPositiveDefinite { which: "full" });
        };
        chol.solve_mut(&mut self.rhs);
        self.mass = chol.unpack();
        // ẋ: positions.
        let v = self.layout.velocities();
        dx[..3].copy_from_slice(&x[v..v + 3]);
        let omega = Quaternion::from_imag(twist.angular);
        let a = &x[Layout::ATTITUDE..Layout::ATTITUDE + 4];
        let rate = Quaternion::new(a[0], a[1], a[2], a[3]) * omega * 0.5;
        dx[Layout::ATTITUDE] = rate.w;
        dx[Layout::ATTITUDE + 1] = rate.i;
        dx[Layout::ATTITUDE + 2] = rate.j;
        dx[Layout::ATTITUDE + 3] = rate.k;
        dx[Layout::Q..Layout::Q + n + 2].copy_from_slice(&x[self.layout.qd()..self.layout.qd() + n + 2]);
        for (a, mode) in self.appendages.iter().enumerate() {
            if mode.is_none() {
                dx[eta + a] = 0.0;
            }
        }
        // ẋ: velocities.
        dx[v..v + 3].fill(0.0);
        dx[v + 3..v + 6].copy_from_slice(self.rhs.fixed_rows::<3>(0).as_slice());
        dx[self.layout.qd()..self.layout.qd() + n + 2].copy_from_slice(&self.rhs.as_slice()[6..]);
        if dx.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::NonFinite {
                what: "the state derivative (rates or momentum too large)",
            });
        }
        Ok(())
    }

    /// The base angular velocity and the velocity of the base origin, inertial axes.
    pub fn base_velocity(&mut self, x: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>), ModelError> {
        let assembled = self.assemble(x)?;
        let r = &assembled.attitude;
        Ok((
            r.transform_vector(&self.speeds.fixed_rows::<3>(0).into_owned()),
            r.transform_vector(&self.speeds.fixed_rows::<3>(3).into_owned()),
        ))
    }

    /// The base origin r₀ = r_cm − R c, inertial frame (m).
    pub fn base_position(&mut self, x: &[f64]) -> Result<Vector3<f64>, ModelError> {
        let assembled = self.assemble(x)?;
        let c = assembled.system.first_moment / assembled.system.mass;
        Ok(Vector3::new(x[0], x[1], x[2]) - assembled.attitude.transform_vector(&c))
    }

    /// The total energy ½ uᵀ M u + ½ k η² + ½ k_s s² (J).
    pub fn energy(&mut self, x: &[f64]) -> Result<f64, ModelError> {
        self.assemble(x)?;
        self.rhs.gemv(1.0, &self.mass, &self.speeds, 0.0);
        let kinetic = 0.5 * self.speeds.dot(&self.rhs);
        let eta = self.layout.eta();
        let potential: f64 = self
            .appendages
            .iter()
            .enumerate()
            .filter_map(|(a, m)| m.as_ref().map(|m| m.potential_energy(x[eta + a])))
            .sum();
        let energy = kinetic + potential;
        if !energy.is_finite() {
            return Err(ModelError::NonFinite {
                what: "the energy (rates or momentum too large)",
            });
        }
        Ok(energy)
    }

    /// The total linear momentum and the angular momentum about the system centre of mass,
    /// inertial axes.
    pub fn momentum(&mut self, x: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>), ModelError> {
        let assembled = self.assemble(x)?;
        self.rhs.gemv(1.0, &self.mass, &self.speeds, 0.0);
        let h = &self.rhs;
        let angular = Vector3::new(h[0], h[1], h[2]);
        let linear = Vector3::new(h[3], h[4], h[5]);
        let c = assembled.system.first_moment / assembled.system.mass;
        let r = &assembled.attitude;
        Ok((
            r.transform_vector(&linear),
            r.transform_vector(&(angular - c.cross(&linear))),
        ))
    }

    /// A state at the given attitude, joint state, appendage state and angular momentum, with
    /// zero linear momentum.
    pub fn consistent_state(&mut self, ic: &SpatialInitialConditions) -> Result<SpatialState, ModelError> {
        let n = self.layout.n;
        check_input("q", &ic.q, n)?;
        check_input("q̇", &ic.qd, n)?;
        check_input("h_cm", ic.h_cm.as_slice(), 3)?;
        check_input(
            "the appendage state",
            &[ic.panel.0, ic.panel.1, ic.slosh.0, ic.slosh.1],
            4,
        )?;
        check_input("the centre of mass", ic.centre_of_mass.as_slice(), 3)?;
        let mut x = DVector::zeros(self.layout.len());
        x.fixed_rows_mut::<3>(0).copy_from(&ic.centre_of_mass);
        let a = ic.attitude.quaternion();
        x.fixed_rows_mut::<4>(Layout::ATTITUDE)
            .copy_from(&nalgebra::Vector4::new(a.w, a.i, a.j, a.k));
        x.rows_mut(Layout::Q, n).copy_from_slice(&ic.q);
        let (eta, eta_dot) = (self.layout.eta(), self.layout.eta_dot());
        x.rows_mut(self.layout.qd(), n).copy_from_slice(&ic.qd);
        // An absent appendage stays at zero whatever the conditions say.
        for (a, (xi, xi_dot)) in [ic.panel, ic.slosh].into_iter().enumerate() {
            if self.appendages[a].is_some() {
                x[eta + a] = xi;
                x[eta_dot + a] = xi_dot;
            }
        }
        self.assemble(x.as_slice())?;
        // (I_sys) (ω_b; v_b) = (Rᵀ h_cm; 0) − M_{0r} u_r.
        let hb = ic.attitude.inverse_transform_vector(&ic.h_cm);
        let mut target = nalgebra::Vector6::new(hb.x, hb.y, hb.z, 0.0, 0.0, 0.0);
        target -= self.mass.view((0, 6), (6, n + 2)) * self.speeds.rows(6, n + 2);
        let base = self.mass.fixed_view::<6, 6>(0, 0).into_owned();
        let twist = base
            .cholesky()
            .ok_or(ModelError::NotPositiveDefinite { which: "full" })?
            .solve(&target);
        x.fixed_rows_mut::<3>(self.layout.omega())
            .copy_from(&twist.fixed_rows::<3>(0));
        Ok(x)
    }
}
