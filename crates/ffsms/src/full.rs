//! The full planar model for simulation: base translation and rotation, the two joints, the
//! panel's first bending mode and the fuel slosh mass.
//!
//! Generalized coordinates Q = (x₀, y₀, θ₀, q₁, q₂, η, s) (see [`coordinate`]), state
//! x = [Q; Q̇] ∈ ℝ¹⁴. Each body's velocity is v = J(Q) Q̇ with J from its kinematics, so the
//! kinetic energy is ½ Q̇ᵀ M(Q) Q̇ with M = Σ m JᵀJ + Σ I jᵀj (panel: ∫σ JᵀJ dx through modal
//! integrals), and the equations of motion are M Q̈ + b(Q, Q̇) = f with b = Σ m Jᵀ (J̇ Q̇)
//! (Kane's form of Lagrange's equations) and f the joint torques on q₁, q₂, the panel's
//! modal stiffness on η and the slosh spring and damper on s. No gravity, no external
//! force. A switched-off appendage's coordinate and rate are held where they are and do not
//! enter the dynamics.

use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};

use crate::appendage::{Appendage, cross, perp, rotation};
use crate::jacobian::absolute_angles;
use crate::ldl::ldl_solve;
use crate::{MassAccounting, ModelError, Parameters};

/// Number of generalized coordinates of the full model.
pub const COORDINATES: usize = 7;

/// Indices of the generalized coordinates in [`Coordinates`] (and of their rates in the
/// second half of [`FullState`], offset by [`COORDINATES`]).
pub mod coordinate {
    /// x₀: base centre of mass, inertial x (m).
    pub const X0: usize = 0;
    /// y₀: base centre of mass, inertial y (m).
    pub const Y0: usize = 1;
    /// θ₀: base attitude (rad).
    pub const THETA0: usize = 2;
    /// q₁: joint 1 (rad).
    pub const Q1: usize = 3;
    /// q₂: joint 2 (rad).
    pub const Q2: usize = 4;
    /// η: panel modal amplitude (m); the tip deflects by φ(L) η = 2 η.
    pub const ETA: usize = 5;
    /// s: slosh displacement along its line (m).
    pub const S: usize = 6;
}

/// Generalized coordinates Q.
pub type Coordinates = SVector<f64, COORDINATES>;

/// Full state x = [Q; Q̇].
pub type FullState = SVector<f64, 14>;

type Mass = SMatrix<f64, COORDINATES, COORDINATES>;

/// A rigid body of the chain: body i (0 the base, 1 and 2 the links) has its centre of mass at
/// R₀ + Σ_{j≤i} Rot(φⱼ) armⱼ and rotates with φᵢ.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RigidBody {
    mass: f64,
    inertia: f64,
    arms: [Vector2<f64>; 3],
}

impl RigidBody {
    /// Adds this body's m JᵀJ + I jᵀj to `m` and m Jᵀ (J̇ Q̇) to `b`, for the body with
    /// `FRAMES` = i + 1 frames; with `LOWER`, only the lower triangle of `m`.
    ///
    /// J = [I₂ turned arms] is zero beyond its first 2 + `FRAMES` columns, so only that block
    /// is formed (the same products in the same order as the full ones).
    #[inline(always)]
    fn add_inertia_terms<const FRAMES: usize, const LOWER: bool>(
        &self,
        frames: &Frames,
        phi_dot: &[f64; 3],
        m: &mut Mass,
        b: &mut Coordinates,
    ) {
        let cols = coordinate::THETA0 + FRAMES;
        let mut jac = [[1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0, 0.0]];
        let mut accel = Vector2::zeros();
        let links = frames.rot.iter().zip(&self.arms).zip(phi_dot);
        for (j, ((rot, arm), rate)) in links.take(FRAMES).enumerate() {
            let w = rot * arm;
            let turn = perp(&w);
            for col in 0..=j {
                jac[0][coordinate::THETA0 + col] += turn.x;
                jac[1][coordinate::THETA0 + col] += turn.y;
            }
            accel -= rate * rate * w;
        }
        for i in 0..cols {
            let (ax, ay) = (self.mass * jac[0][i], self.mass * jac[1][i]);
            let last = if LOWER { i + 1 } else { cols };
            for j in 0..last {
                m[(i, j)] += ax * jac[0][j] + ay * jac[1][j];
            }
            b[i] += ax * accel.x + ay * accel.y;
        }
        for i in 0..FRAMES {
            let last = if LOWER { i + 1 } else { FRAMES };
            for j in 0..last {
                m[(coordinate::THETA0 + i, coordinate::THETA0 + j)] += self.inertia;
            }
        }
    }
}

/// Inputs of [`FullModel::consistent_state`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialConditions {
    /// Base attitude θ₀ (rad).
    pub theta0: f64,
    /// Joint angles (rad).
    pub q: Vector2<f64>,
    /// Joint rates (rad/s).
    pub qd: Vector2<f64>,
    /// Total angular momentum about the system centre of mass (N m s).
    pub h_cm: f64,
    /// Panel modal amplitude and rate (η, η̇).
    pub panel: (f64, f64),
    /// Slosh displacement and rate (s, ṡ).
    pub slosh: (f64, f64),
}

impl InitialConditions {
    /// The given rigid state with panel and slosh at rest.
    pub fn at_rest(theta0: f64, q: Vector2<f64>, qd: Vector2<f64>, h_cm: f64) -> Self {
        Self {
            theta0,
            q,
            qd,
            h_cm,
            panel: (0.0, 0.0),
            slosh: (0.0, 0.0),
        }
    }
}

/// The full model of the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullModel {
    bodies: [RigidBody; 3],
    end_effector: [Vector2<f64>; 3],
    panel: Option<Appendage>,
    slosh: Option<Appendage>,
    total_mass: f64,
}

/// Cos/sin of the absolute angles φ₀, φ₁, φ₂ and the rotations they define.
struct Frames {
    rot: [Matrix2<f64>; 3],
}

impl Frames {
    fn new(q: &Coordinates) -> Self {
        let phi = absolute_angles(
            q[coordinate::THETA0],
            &Vector2::new(q[coordinate::Q1], q[coordinate::Q2]),
        );
        Self {
            rot: phi.map(|p| {
                let (s, c) = p.sin_cos();
                rotation(c, s)
            }),
        }
    }
}

impl FullModel {
    /// The plant described by `params` (validated), with the mass accounting it names.
    pub fn new(params: &Parameters) -> Result<Self, ModelError> {
        params.validate()?;
        let panel = params
            .panel
            .enabled
            .then(|| Appendage::panel(&params.panel, coordinate::ETA));
        let slosh = params
            .slosh
            .enabled
            .then(|| Appendage::slosh(&params.slosh, coordinate::S));
        let appendages = || panel.iter().chain(slosh.iter());
        let (mut m0, mut i0, mut c0) = (params.base.mass, params.base.inertia, Vector2::zeros());
        if params.mass_accounting == MassAccounting::IncludedInBase {
            m0 -= appendages().map(|a| a.mass).sum::<f64>();
            if m0 <= 0.0 {
                return Err(ModelError::InfeasibleMassAccounting {
                    quantity: "mass",
                    value: m0,
                });
            }
            c0 = -appendages().map(|a| a.b0).sum::<Vector2<f64>>() / m0;
            i0 -= appendages().map(|a| a.b0_b0).sum::<f64>() + m0 * c0.norm_squared();
            if i0 <= 0.0 {
                return Err(ModelError::InfeasibleMassAccounting {
                    quantity: "inertia",
                    value: i0,
                });
            }
        }
        let [l1, l2] = params.links;
        let x = |v: f64| Vector2::new(v, 0.0);
        let joint1 = x(params.base.r0);
        let bodies = [
            RigidBody {
                mass: m0,
                inertia: i0,
                arms: [c0, Vector2::zeros(), Vector2::zeros()],
            },
            RigidBody {
                mass: l1.mass,
                inertia: l1.inertia,
                arms: [joint1, x(l1.l), Vector2::zeros()],
            },
            RigidBody {
                mass: l2.mass,
                inertia: l2.inertia,
                arms: [joint1, x(l1.l + l1.r), x(l2.l)],
            },
        ];
        let total_mass =
            bodies.iter().map(|b| b.mass).sum::<f64>() + appendages().map(|a| a.mass).sum::<f64>();
        Ok(Self {
            bodies,
            end_effector: [joint1, x(l1.l + l1.r), x(l2.l + l2.r)],
            panel,
            slosh,
            total_mass,
        })
    }

    fn appendages(&self) -> impl Iterator<Item = &Appendage> {
        self.panel.iter().chain(self.slosh.iter())
    }

    /// Total mass of the plant (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// M(Q) and b(Q, Q̇): the generalized inertia forces are M Q̈ + b. With `LOWER`, only the
    /// lower triangle of M is formed (the upper one stays zero), all that [`ldl_solve`] reads.
    fn inertia_terms<const LOWER: bool>(&self, q: &Coordinates, qd: &Coordinates) -> (Mass, Coordinates) {
        let frames = Frames::new(q);
        let phi_dot = [
            qd[coordinate::THETA0],
            qd[coordinate::THETA0] + qd[coordinate::Q1],
            qd[coordinate::THETA0] + qd[coordinate::Q1] + qd[coordinate::Q2],
        ];
        let mut m = Mass::zeros();
        let mut b = Coordinates::zeros();
        let [b0, b1, b2] = &self.bodies;
        b0.add_inertia_terms::<1, LOWER>(&frames, &phi_dot, &mut m, &mut b);
        b1.add_inertia_terms::<2, LOWER>(&frames, &phi_dot, &mut m, &mut b);
        b2.add_inertia_terms::<3, LOWER>(&frames, &phi_dot, &mut m, &mut b);
        let rot0 = &frames.rot[0];
        for a in self.appendages() {
            a.add_mass_matrix(&mut m, rot0, q[a.index]);
            a.add_velocity_terms(&mut b, rot0, qd[coordinate::THETA0], q[a.index], qd[a.index]);
        }
        for e in self.frozen() {
            m[(e, e)] = 1.0;
        }
        (m, b)
    }

    /// Indices of switched-off appendage coordinates.
    fn frozen(&self) -> impl Iterator<Item = usize> {
        [
            (self.panel.is_none(), coordinate::ETA),
            (self.slosh.is_none(), coordinate::S),
        ]
        .into_iter()
        .filter_map(|(off, e)| off.then_some(e))
    }

    /// Rates with the switched-off coordinates' rates set to zero.
    fn active_rates(&self, qd: &Coordinates) -> Coordinates {
        let mut qd = *qd;
        for e in self.frozen() {
            qd[e] = 0.0;
        }
        qd
    }

    /// The mass matrix M(Q) (kinetic energy ½ Q̇ᵀ M Q̇); a switched-off coordinate has a unit
    /// diagonal entry and no coupling.
    pub fn mass_matrix(&self, q: &Coordinates) -> SMatrix<f64, COORDINATES, COORDINATES> {
        self.inertia_terms::<false>(q, &Coordinates::zeros()).0
    }

    /// Applied generalized forces f: τ on q₁, q₂, spring and damper forces on η and s.
    pub fn generalized_forces(&self, q: &Coordinates, qd: &Coordinates, tau: &Vector2<f64>) -> Coordinates {
        let mut f = Coordinates::zeros();
        f[coordinate::Q1] = tau[0];
        f[coordinate::Q2] = tau[1];
        for a in self.appendages() {
            f[a.index] = a.elastic_force(q[a.index], qd[a.index]);
        }
        f
    }

    /// Q̈ from M Q̈ = f − b(Q, Q̇); zero for switched-off coordinates.
    pub fn accelerations(
        &self,
        q: &Coordinates,
        qd: &Coordinates,
        tau: &Vector2<f64>,
    ) -> Result<Coordinates, ModelError> {
        let qd = self.active_rates(qd);
        let (m, b) = self.inertia_terms::<true>(q, &qd);
        let rhs = self.generalized_forces(q, &qd, tau) - b;
        ldl_solve(&m, &rhs).ok_or(ModelError::NotPositiveDefinite { which: "full" })
    }

    /// ẋ = [Q̇; Q̈] for joint torques τ (N m).
    pub fn state_derivative(&self, x: &FullState, tau: &Vector2<f64>) -> Result<FullState, ModelError> {
        let q: Coordinates = x.fixed_rows::<COORDINATES>(0).into_owned();
        let qd = self.active_rates(&x.fixed_rows::<COORDINATES>(COORDINATES).into_owned());
        let qdd = self.accelerations(&q, &qd, tau)?;
        let mut dx = FullState::zeros();
        dx.fixed_rows_mut::<COORDINATES>(0).copy_from(&qd);
        dx.fixed_rows_mut::<COORDINATES>(COORDINATES).copy_from(&qdd);
        Ok(dx)
    }

    /// Kinetic plus elastic energy (J).
    pub fn energy(&self, x: &FullState) -> f64 {
        let (q, qd) = self.split(x);
        let m = self.mass_matrix(&q);
        let potential: f64 = self.appendages().map(|a| a.potential_energy(q[a.index])).sum();
        0.5 * qd.dot(&(m * qd)) + potential
    }

    /// Total linear momentum (kg m/s).
    pub fn linear_momentum(&self, x: &FullState) -> Vector2<f64> {
        let (q, qd) = self.split(x);
        (self.mass_matrix(&q) * qd).fixed_rows::<2>(0).into_owned()
    }

    /// Total angular momentum about the inertial origin (N m s): ∂T/∂θ̇₀ (the momentum about
    /// the base centre of mass) plus R₀ × p.
    pub fn angular_momentum(&self, x: &FullState) -> f64 {
        let (q, qd) = self.split(x);
        let p = self.mass_matrix(&q) * qd;
        let r0 = Vector2::new(q[coordinate::X0], q[coordinate::Y0]);
        p[coordinate::THETA0] + cross(&r0, &Vector2::new(p[0], p[1]))
    }

    /// Position of the system centre of mass (m).
    pub fn centre_of_mass(&self, q: &Coordinates) -> Vector2<f64> {
        let frames = Frames::new(q);
        let r0 = Vector2::new(q[coordinate::X0], q[coordinate::Y0]);
        let bodies = self.bodies.iter().enumerate().map(|(i, body)| {
            body.mass
                * (0..=i)
                    .map(|j| frames.rot[j] * body.arms[j])
                    .sum::<Vector2<f64>>()
        });
        let appendages = self
            .appendages()
            .map(|a| a.first_moment(&frames.rot[0], q[a.index]));
        r0 + bodies.chain(appendages).sum::<Vector2<f64>>() / self.total_mass
    }

    /// End-effector position in the inertial frame (m).
    pub fn end_effector_position(&self, q: &Coordinates) -> Vector2<f64> {
        let frames = Frames::new(q);
        let r0 = Vector2::new(q[coordinate::X0], q[coordinate::Y0]);
        r0 + (0..3)
            .map(|j| frames.rot[j] * self.end_effector[j])
            .sum::<Vector2<f64>>()
    }

    /// A state with the given joint angles and rates, base attitude and appendage states, the
    /// system centre of mass at the origin, zero linear momentum and angular momentum h_cm
    /// about the origin: x₀, y₀ and the base rates ẋ₀, ẏ₀, θ̇₀ are solved for.
    pub fn consistent_state(&self, ic: &InitialConditions) -> Result<FullState, ModelError> {
        let values = [
            ic.theta0, ic.q[0], ic.q[1], ic.qd[0], ic.qd[1], ic.h_cm, ic.panel.0, ic.panel.1, ic.slosh.0,
            ic.slosh.1,
        ];
        if values.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::NonFinite {
                what: "initial condition",
            });
        }
        let mut q = Coordinates::zeros();
        q[coordinate::THETA0] = ic.theta0;
        q[coordinate::Q1] = ic.q[0];
        q[coordinate::Q2] = ic.q[1];
        let mut qd = Coordinates::zeros();
        qd[coordinate::Q1] = ic.qd[0];
        qd[coordinate::Q2] = ic.qd[1];
        if self.panel.is_some() {
            (q[coordinate::ETA], qd[coordinate::ETA]) = ic.panel;
        }
        if self.slosh.is_some() {
            (q[coordinate::S], qd[coordinate::S]) = ic.slosh;
        }
        let com = self.centre_of_mass(&q);
        q[coordinate::X0] = -com.x;
        q[coordinate::Y0] = -com.y;
        let m = self.mass_matrix(&q);
        let base: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
        let coupling = m.fixed_view::<3, 4>(0, 3) * qd.fixed_rows::<4>(3);
        let rhs = Vector3::new(0.0, 0.0, ic.h_cm) - coupling;
        let v = base
            .cholesky()
            .ok_or(ModelError::NotPositiveDefinite { which: "full" })?
            .solve(&rhs);
        qd.fixed_rows_mut::<3>(0).copy_from(&v);
        let mut x = FullState::zeros();
        x.fixed_rows_mut::<COORDINATES>(0).copy_from(&q);
        x.fixed_rows_mut::<COORDINATES>(COORDINATES).copy_from(&qd);
        Ok(x)
    }

    fn split(&self, x: &FullState) -> (Coordinates, Coordinates) {
        let q = x.fixed_rows::<COORDINATES>(0).into_owned();
        let qd = self.active_rates(&x.fixed_rows::<COORDINATES>(COORDINATES).into_owned());
        (q, qd)
    }
}
