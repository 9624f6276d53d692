//! The flexible panel and the slosh mass on the spatial base, and the file that describes
//! them next to the URDF.
//!
//! As in the planar model, each has one coordinate ξ and its material points sit at
//! b(p) = b₀(p) + ψ(p) ξ in the base frame: the panel's first cantilever mode
//! (b₀ = r + x u + y w + z n over the plate's length, width and thickness, ψ = φ(x) n,
//! [`crate::panel`]) and the slosh line (b₀ = p, ψ = d). Their
//! kinetic energy and inertia forces need only mass-weighted integrals of b₀ and ψ. Both are
//! extra bodies on top of the URDF's base: the controller's rigid model does not know them.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::algebra::{Force, Motion, SpatialInertia};
use crate::panel::{ModalIntegrals, modal_stiffness};
use crate::{ModelError, Mount, PanelParameters};

/// The panel: a uniform cantilever plate clamped to the base.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialPanel {
    /// Young's modulus E (N/m²).
    pub youngs_modulus: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Length L (m), along `along`.
    pub length: f64,
    /// Width W (m), along `along` × `deflection`.
    pub width: f64,
    /// Thickness H (m), along `deflection`: I = W H³ / 12.
    pub thickness: f64,
    /// The root of the beam (the clamped edge's midpoint), base frame (m).
    pub root: [f64; 3],
    /// The beam's axis, a unit vector in the base frame.
    pub along: [f64; 3],
    /// The direction of the tip's deflection, a unit vector at right angles to `along`.
    pub deflection: [f64; 3],
}

/// The slosh mass: a point mass on a spring and damper along a line fixed in the base.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialSlosh {
    /// m_s (kg).
    pub mass: f64,
    /// k_s (N/m).
    pub stiffness: f64,
    /// c_s (N s/m).
    pub damping: f64,
    /// The rest position, base frame (m).
    pub point: [f64; 3],
    /// The line's direction, a unit vector in the base frame.
    pub direction: [f64; 3],
}

/// The appendages on the base; either may be absent.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseAppendages {
    /// The flexible panel.
    pub panel: Option<SpatialPanel>,
    /// The fuel slosh.
    pub slosh: Option<SpatialSlosh>,
}

fn invalid(name: &str, value: f64, reason: &'static str) -> ModelError {
    ModelError::InvalidParameter {
        name: name.to_string(),
        value,
        reason,
    }
}

fn positive(name: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and positive"))
    }
}

fn unit(name: &str, v: &[f64; 3]) -> Result<Vector3<f64>, ModelError> {
    let v = Vector3::from(*v);
    let norm = v.norm();
    if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
        return Err(invalid(name, norm, "must be a unit vector (its norm is given)"));
    }
    Ok(v)
}

fn finite_point(name: &str, p: &[f64; 3]) -> Result<Vector3<f64>, ModelError> {
    match p.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(invalid(name, v, "must be finite")),
        None => Ok(Vector3::from(*p)),
    }
}

impl BaseAppendages {
    /// Checks every value (positive sizes and masses, unit and orthogonal directions, finite
    /// points); the error names the field, e.g. `panel.along`.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.panel.as_ref().map(BaseMode::panel).transpose()?;
        self.slosh.as_ref().map(BaseMode::slosh).transpose()?;
        Ok(())
    }
}

impl SpatialPanel {
    /// The planar model's panel parameters with the same material and size (the mount is not
    /// used).
    pub fn material(&self) -> PanelParameters {
        PanelParameters {
            enabled: true,
            youngs_modulus: self.youngs_modulus,
            density: self.density,
            length: self.length,
            width: self.width,
            thickness: self.thickness,
            mount: Mount {
                point: [0.0, 0.0],
                angle: 0.0,
            },
        }
    }

    /// The first clamped bending frequency (11) (rad/s).
    pub fn first_mode_frequency(&self) -> f64 {
        self.material().first_mode_frequency()
    }
}

impl SpatialSlosh {
    /// ω_slosh = √(k_s / m_s) (rad/s).
    pub fn frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }
}

/// The mass-weighted integrals of one appendage, base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BaseMode {
    /// ∫dm.
    mass: f64,
    /// ∫b₀ dm.
    first: Vector3<f64>,
    /// ∫b₀ b₀ᵀ dm.
    second: Matrix3<f64>,
    /// ∫ψ dm.
    psi: Vector3<f64>,
    /// ∫b₀ ψᵀ dm.
    b0_psi: Matrix3<f64>,
    /// ∫ψ ψᵀ dm.
    psi_psi: Matrix3<f64>,
    /// ∫b₀ × ψ dm.
    b0_cross_psi: Vector3<f64>,
    stiffness: f64,
    damping: f64,
}

impl BaseMode {
    /// The panel's integrals (b₀ = r + x u, ψ = φ(x) n).
    pub fn panel(panel: &SpatialPanel) -> Result<Self, ModelError> {
        for (name, v) in [
            ("panel.youngs_modulus", panel.youngs_modulus),
            ("panel.density", panel.density),
            ("panel.length", panel.length),
            ("panel.width", panel.width),
            ("panel.thickness", panel.thickness),
        ] {
            positive(name, v)?;
        }
        let r = finite_point("panel.root", &panel.root)?;
        let u = unit("panel.along", &panel.along)?;
        let n = unit("panel.deflection", &panel.deflection)?;
        if u.dot(&n).abs() > 1e-9 {
            return Err(invalid(
                "panel.deflection",
                u.dot(&n),
                "must be at right angles to panel.along (their dot product is given)",
            ));
        }
        let material = panel.material();
        let m = ModalIntegrals::of(&material);
        // The plate's cross-section: width W along w = u × n, thickness H along n, both
        // centred on the beam's axis (their first moments vanish).
        let w = u.cross(&n);
        let section = m.mass / 12.0
            * (panel.width.powi(2) * w * w.transpose() + panel.thickness.powi(2) * n * n.transpose());
        Ok(Self {
            mass: m.mass,
            first: m.mass * r + m.first_moment * u,
            second: m.mass * r * r.transpose()
                + m.first_moment * (r * u.transpose() + u * r.transpose())
                + m.second_moment * u * u.transpose()
                + section,
            psi: m.shape * n,
            b0_psi: (m.shape * r + m.moment_shape * u) * n.transpose(),
            psi_psi: m.shape_squared * n * n.transpose(),
            b0_cross_psi: m.shape * r.cross(&n) + m.moment_shape * u.cross(&n),
            stiffness: modal_stiffness(&material, &m),
            damping: 0.0,
        })
    }

    /// The slosh mass's integrals (b₀ = p, ψ = d).
    pub fn slosh(slosh: &SpatialSlosh) -> Result<Self, ModelError> {
        positive("slosh.mass", slosh.mass)?;
        for (name, v) in [
            ("slosh.stiffness", slosh.stiffness),
            ("slosh.damping", slosh.damping),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(name, v, "must be finite and non-negative"));
            }
        }
        let p = finite_point("slosh.point", &slosh.point)?;
        let d = unit("slosh.direction", &slosh.direction)?;
        let m = slosh.mass;
        Ok(Self {
            mass: m,
            first: m * p,
            second: m * p * p.transpose(),
            psi: m * d,
            b0_psi: m * p * d.transpose(),
            psi_psi: m * d * d.transpose(),
            b0_cross_psi: m * p.cross(&d),
            stiffness: slosh.stiffness,
            damping: slosh.damping,
        })
    }

    /// ∫(b₀ + ψξ) dm.
    fn first_moment(&self, xi: f64) -> Vector3<f64> {
        self.first + xi * self.psi
    }

    /// ∫b ψᵀ dm at ξ.
    fn b_psi(&self, xi: f64) -> Matrix3<f64> {
        self.b0_psi + xi * self.psi_psi
    }

    /// The spatial inertia of the deformed appendage at the base origin, base axes.
    pub fn inertia(&self, xi: f64) -> SpatialInertia {
        let q = self.second + xi * (self.b0_psi + self.b0_psi.transpose()) + xi * xi * self.psi_psi;
        SpatialInertia {
            mass: self.mass,
            first_moment: self.first_moment(xi),
            rotational: Matrix3::identity() * q.trace() - q,
        }
    }

    /// The momentum per unit ξ̇, (∫b × ψ dm; ∫ψ dm) at the base origin.
    pub fn coupling(&self) -> Force {
        Force {
            moment: self.b0_cross_psi,
            force: self.psi,
        }
    }

    /// The generalized mass on ξ, ∫|ψ|² dm.
    pub fn modal_mass(&self) -> f64 {
        self.psi_psi.trace()
    }

    /// The velocity-product inertia forces ∫Jᵀ a_v dm at base twist `twist` (base axes) and
    /// ξ̇: the base wrench and the force on ξ. a_v = ω × v + ω × (ω × b) + 2 ξ̇ ω × ψ is a
    /// point's acceleration at zero generalized accelerations.
    pub fn velocity_terms(&self, twist: &Motion, xi: f64, xi_dot: f64) -> (Force, f64) {
        let (w, v) = (&twist.angular, &twist.linear);
        let s = self.first_moment(xi);
        let wv = w.cross(v);
        let j = self.inertia(xi).rotational;
        let bp = self.b_psi(xi);
        let base = Force {
            moment: s.cross(&wv) + w.cross(&(j * w)) + 2.0 * xi_dot * (w * bp.trace() - bp.transpose() * w),
            force: self.mass * wv + w.cross(&w.cross(&s)) + 2.0 * xi_dot * w.cross(&self.psi),
        };
        let modal = self.psi.dot(&wv) + w.dot(&(bp * w)) - w.norm_squared() * bp.trace();
        (base, modal)
    }

    /// The spring and damper force on ξ.
    pub fn elastic_force(&self, xi: f64, xi_dot: f64) -> f64 {
        -self.stiffness * xi - self.damping * xi_dot
    }

    /// ½ k ξ².
    pub fn potential_energy(&self, xi: f64) -> f64 {
        0.5 * self.stiffness * xi * xi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_panel_has_the_inertia_of_a_plate() {
        let panel = SpatialPanel {
            youngs_modulus: 71e9,
            density: 2700.0,
            length: 7.5,
            width: 1.5,
            thickness: 0.04,
            root: [0.0, 0.0, 0.0],
            along: [0.0, 1.0, 0.0],
            deflection: [1.0, 0.0, 0.0],
        };
        let i = BaseMode::panel(&panel).unwrap().inertia(0.0);
        let m = i.mass;
        let central = i.central_rotational();
        // A cuboid L × W × H (along y, z, x): I_x = m (L² + W²)/12, I_y = m (W² + H²)/12,
        // I_z = m (L² + H²)/12 about its centre.
        let (l, w, h) = (7.5f64, 1.5f64, 0.04f64);
        let expected = [
            m * (l * l + w * w) / 12.0,
            m * (w * w + h * h) / 12.0,
            m * (l * l + h * h) / 12.0,
        ];
        for (k, e) in expected.iter().enumerate() {
            assert!(
                (central[(k, k)] / e - 1.0).abs() < 1e-12,
                "{k}: {} vs {e}",
                central[(k, k)]
            );
        }
        assert!((m - 1215.0).abs() < 1e-9);
    }
}
