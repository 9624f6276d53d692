//! A deformable appendage of the base with one generalized coordinate ξ: the panel (ξ = η,
//! modal amplitude) or the slosh mass (ξ = s, displacement along its line).
//!
//! A material point sits at b(p) = b₀(p) + ψ(p) ξ in the base frame, i.e. at
//! R₀ + Rot(θ₀) b in the inertial frame. Its kinetic energy and inertia forces need only the
//! mass-weighted integrals below (with the panel's cantilever mode ψ = φ(x) n and the slosh
//! line ψ = d).

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use crate::panel::{ModalIntegrals, modal_stiffness};
use crate::{Mount, PanelParameters, SloshParameters};

/// 2-D cross product a × b = a_x b_y − a_y b_x.
pub(crate) fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// ẑ × a, the vector a turned by +90°.
pub(crate) fn perp(a: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-a.y, a.x)
}

/// Rotation by θ given (cos θ, sin θ).
pub(crate) fn rotation(c: f64, s: f64) -> Matrix2<f64> {
    Matrix2::new(c, -s, s, c)
}

fn unit(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

fn point(mount: &Mount) -> Vector2<f64> {
    Vector2::new(mount.point[0], mount.point[1])
}

/// Mass-weighted integrals of an appendage over its material points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Appendage {
    /// Index of ξ among the full model's coordinates.
    pub index: usize,
    /// ∫dm (kg).
    pub mass: f64,
    /// ∫b₀ dm (kg m), base frame.
    pub b0: Vector2<f64>,
    /// ∫|b₀|² dm (kg m²): the rigid inertia about the base centre of mass at rest.
    pub b0_b0: f64,
    /// ∫ψ dm, base frame.
    pub psi: Vector2<f64>,
    /// ∫b₀·ψ dm.
    pub b0_psi: f64,
    /// ∫b₀ × ψ dm.
    pub b0_cross_psi: f64,
    /// ∫|ψ|² dm.
    pub psi_psi: f64,
    /// Stiffness on ξ.
    pub stiffness: f64,
    /// Viscous damping on ξ̇.
    pub damping: f64,
}

impl Appendage {
    /// The cantilever panel: b₀ = p + x u, ψ = φ(x) n with n = ẑ × u.
    pub fn panel(panel: &PanelParameters, index: usize) -> Self {
        let m = ModalIntegrals::of(panel);
        let p = point(&panel.mount);
        let u = unit(panel.mount.angle);
        let n = perp(&u);
        Self {
            index,
            mass: m.mass,
            b0: m.mass * p + m.first_moment * u,
            b0_b0: m.mass * p.norm_squared() + 2.0 * m.first_moment * p.dot(&u) + m.second_moment,
            psi: m.shape * n,
            b0_psi: m.shape * p.dot(&n),
            b0_cross_psi: m.shape * cross(&p, &n) + m.moment_shape,
            psi_psi: m.shape_squared,
            stiffness: modal_stiffness(panel, &m),
            damping: 0.0,
        }
    }

    /// The slosh point mass: b₀ = p, ψ = d.
    pub fn slosh(slosh: &SloshParameters, index: usize) -> Self {
        let m = slosh.mass;
        let p = point(&slosh.mount);
        let d = unit(slosh.mount.angle);
        Self {
            index,
            mass: m,
            b0: m * p,
            b0_b0: m * p.norm_squared(),
            psi: m * d,
            b0_psi: m * p.dot(&d),
            b0_cross_psi: m * cross(&p, &d),
            psi_psi: m,
            stiffness: slosh.stiffness,
            damping: slosh.damping,
        }
    }

    /// ∫(r − R₀) dm in the inertial frame: Rot(θ₀) (∫b₀ dm + ξ ∫ψ dm).
    pub fn first_moment(&self, rot: &Matrix2<f64>, xi: f64) -> Vector2<f64> {
        rot * (self.b0 + xi * self.psi)
    }

    /// Adds ∫JᵀJ dm to the mass matrix, J = ∂v/∂Q̇ over (x₀, y₀, θ₀, ξ).
    pub fn add_mass_matrix<const N: usize>(&self, m: &mut SMatrix<f64, N, N>, rot: &Matrix2<f64>, xi: f64) {
        let e = self.index;
        let turn = perp(&self.first_moment(rot, xi));
        let psi = rot * self.psi;
        m[(0, 0)] += self.mass;
        m[(1, 1)] += self.mass;
        for a in 0..2 {
            m[(a, 2)] += turn[a];
            m[(2, a)] += turn[a];
            m[(a, e)] += psi[a];
            m[(e, a)] += psi[a];
        }
        m[(2, 2)] += self.b0_b0 + xi * (2.0 * self.b0_psi + xi * self.psi_psi);
        m[(2, e)] += self.b0_cross_psi;
        m[(e, 2)] += self.b0_cross_psi;
        m[(e, e)] += self.psi_psi;
    }

    /// Adds ∫Jᵀ a_v dm, a_v = −θ̇₀² Rot b + 2 θ̇₀ ξ̇ Rot (ẑ × ψ) being the acceleration at
    /// zero generalized accelerations.
    pub fn add_velocity_terms<const N: usize>(
        &self,
        b: &mut SVector<f64, N>,
        rot: &Matrix2<f64>,
        theta0_dot: f64,
        xi: f64,
        xi_dot: f64,
    ) {
        let e = self.index;
        let w2 = theta0_dot * theta0_dot;
        let translational =
            -w2 * self.first_moment(rot, xi) + 2.0 * theta0_dot * xi_dot * perp(&(rot * self.psi));
        b[0] += translational[0];
        b[1] += translational[1];
        let along = self.b0_psi + xi * self.psi_psi;
        b[2] += 2.0 * theta0_dot * xi_dot * along;
        b[e] -= w2 * along;
    }

    /// Generalized spring and damper force on ξ.
    pub fn elastic_force(&self, xi: f64, xi_dot: f64) -> f64 {
        -self.stiffness * xi - self.damping * xi_dot
    }

    /// Spring energy ½ k ξ².
    pub fn potential_energy(&self, xi: f64) -> f64 {
        0.5 * self.stiffness * xi * xi
    }
}
