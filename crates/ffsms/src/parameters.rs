//! Physical parameters of the planar system (Tables I and II, the slosh data of Section IV)
//! and their perturbation for a "true" plant.
//!
//! # Defaults
//!
//! * Body 0 is the spacecraft base; joint 1 sits on the base x-axis at `r0` from the base
//!   centre of mass. Links 1 and 2 are 2 m rods with the centre of mass in the middle.
//! * The solar panel (Table II) is clamped to the base at the base-frame point
//!   `(0, 1.3) m` (the face of a 2.6 m cube whose mass and inertia are those of body 0) and
//!   points along the base +y axis, i.e. at right angles to the arm. It bends in the plane
//!   of motion (width W out of the plane, thickness H in it, so I = W H³/12).
//! * The fuel slosh mass moves along the base x-axis through the base centre of mass
//!   (mount point `(0, 0)`, direction angle 0).
//! * Mass accounting: [`MassAccounting::ExtraBodies`]. Table II describes a 1215 kg
//!   aluminium plate; its inertia about the base centre of mass (at least σL³/12 ≈ 5700
//!   kg m² even if mounted at its middle) exceeds body 0's 2250 kg m², so it cannot be part of
//!   body 0. The panel and the 50 kg of fuel are therefore extra bodies that the controller's
//!   rigid model (Table I only) does not know. [`MassAccounting::IncludedInBase`] is
//!   available for lighter appendages.
//! * Mount points and directions are geometry choices, not table entries: they are not
//!   perturbed.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::ModelError;

/// The spacecraft base, body 0 of Table I.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseParameters {
    /// m_0 (kg).
    pub mass: f64,
    /// I_0 about the base centre of mass (kg m²).
    pub inertia: f64,
    /// r_0: distance from the base centre of mass to joint 1 along the base x-axis (m).
    pub r0: f64,
}

/// One link of the arm, bodies 1 and 2 of Table I.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkParameters {
    /// m_i (kg).
    pub mass: f64,
    /// I_i about the link centre of mass (kg m²).
    pub inertia: f64,
    /// l_i: from joint i to the link centre of mass (m).
    pub l: f64,
    /// r_i: from the link centre of mass to the next joint or the end effector (m).
    pub r: f64,
}

/// Where an appendage is fixed to the base, in base-frame coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mount {
    /// Mount point relative to the base centre of mass, base frame (m).
    pub point: [f64; 2],
    /// Direction of the appendage axis in the base frame, from the base x-axis (rad). For the
    /// panel it is the beam axis (the deflection is at +90° to it); for the slosh mass it is
    /// the line along which the fuel moves.
    pub angle: f64,
}

/// The solar panel of Table II: a cantilever Euler–Bernoulli beam clamped to the base.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelParameters {
    /// Whether the panel is part of the plant. Off: it is absent
    /// ([`MassAccounting::ExtraBodies`]) or rigidly lumped into body 0
    /// ([`MassAccounting::IncludedInBase`]); either way its coordinate stays at zero.
    pub enabled: bool,
    /// Young's modulus E (N/m²).
    pub youngs_modulus: f64,
    /// Material density ρ (kg/m³).
    pub density: f64,
    /// Length L (m).
    pub length: f64,
    /// Width W (m), out of the plane of motion.
    pub width: f64,
    /// Thickness H (m), in the plane of motion.
    pub thickness: f64,
    /// Root of the beam and its axis.
    pub mount: Mount,
}

impl PanelParameters {
    /// Mass per length σ = ρ W H (kg/m), as used in (11).
    pub fn mass_per_length(&self) -> f64 {
        self.density * self.width * self.thickness
    }

    /// Cross-sectional area moment I = W H³ / 12 (m⁴), as used in (11).
    pub fn area_moment(&self) -> f64 {
        self.width * self.thickness.powi(3) / 12.0
    }

    /// Total mass σ L (kg).
    pub fn mass(&self) -> f64 {
        self.mass_per_length() * self.length
    }

    /// First clamped bending frequency ω_panel = (βL)² √(EI / (σ L⁴)) (rad/s), which is (11)
    /// with the exact (βL)² = 3.5160… in place of the paper's rounded 3.516.
    ///
    /// With Table II this is about 3.70 rad/s, not the 0.0917 rad/s printed in (42).
    pub fn first_mode_frequency(&self) -> f64 {
        let beta_l = crate::panel::first_cantilever_eigenvalue();
        beta_l
            * beta_l
            * (self.youngs_modulus * self.area_moment() / (self.mass_per_length() * self.length.powi(4)))
                .sqrt()
    }
}

/// The fuel slosh model of Section IV: a point mass on a spring and damper moving along a
/// line fixed in the base.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SloshParameters {
    /// Whether the slosh mass is part of the plant (off: as for the panel).
    pub enabled: bool,
    /// m_slosh (kg).
    pub mass: f64,
    /// k_slosh (N/m).
    pub stiffness: f64,
    /// c_slosh (N s/m).
    pub damping: f64,
    /// Rest point of the mass and the line it moves along.
    pub mount: Mount,
}

impl SloshParameters {
    /// ω_slosh = √(k_slosh / m_slosh) (rad/s), (11).
    pub fn frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }
}

/// Whether the panel's and the fuel's masses are extra bodies or already counted in body 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MassAccounting {
    /// The enabled appendages come on top of bodies 0–2 (default): the controller's rigid
    /// model, built from Table I, does not know them.
    ExtraBodies,
    /// Body 0's mass, centre of mass and inertia (Table I) describe the base together with the
    /// enabled appendages at rest; the base structure is what remains. An error if nothing
    /// positive remains.
    IncludedInBase,
}

/// All parameters of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    /// Body 0.
    pub base: BaseParameters,
    /// Bodies 1 and 2.
    pub links: [LinkParameters; 2],
    /// The flexible solar panel.
    pub panel: PanelParameters,
    /// The fuel slosh mass.
    pub slosh: SloshParameters,
    /// How the appendages' masses are counted.
    pub mass_accounting: MassAccounting,
}

/// Number of perturbable parameters, see [`Parameters::PERTURBABLE`].
pub const PERTURBABLE_COUNT: usize = 19;

/// A perturbed parameter set together with the factors that produced it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// The scaled parameters (the true plant).
    pub parameters: Parameters,
    /// The factor applied to each entry of [`Parameters::PERTURBABLE`], in that order.
    pub factors: [f64; PERTURBABLE_COUNT],
}

impl Parameters {
    /// Names of the parameters that [`Parameters::scaled`] scales, in the order of its
    /// factors: every entry of Tables I and II and of the slosh data.
    pub const PERTURBABLE: [&'static str; PERTURBABLE_COUNT] = [
        "base.mass",
        "base.inertia",
        "base.r0",
        "links[0].mass",
        "links[0].inertia",
        "links[0].l",
        "links[0].r",
        "links[1].mass",
        "links[1].inertia",
        "links[1].l",
        "links[1].r",
        "panel.youngs_modulus",
        "panel.density",
        "panel.length",
        "panel.width",
        "panel.thickness",
        "slosh.mass",
        "slosh.stiffness",
        "slosh.damping",
    ];

    /// The paper's plant: Table I, Table II, m_slosh = 50 kg, k_slosh = 0.41 N/m,
    /// c_slosh = 0.02 N s/m, the default mounts and [`MassAccounting::ExtraBodies`] (see the
    /// module documentation); panel and slosh enabled.
    pub fn nominal() -> Self {
        let link = LinkParameters {
            mass: 50.0,
            inertia: 16.66,
            l: 1.0,
            r: 1.0,
        };
        Self {
            base: BaseParameters {
                mass: 2000.0,
                inertia: 2250.0,
                r0: 1.5,
            },
            links: [link, link],
            panel: PanelParameters {
                enabled: true,
                youngs_modulus: 71e9,
                density: 2700.0,
                length: 7.5,
                width: 1.5,
                thickness: 0.04,
                mount: Mount {
                    point: [0.0, 1.3],
                    angle: std::f64::consts::FRAC_PI_2,
                },
            },
            slosh: SloshParameters {
                enabled: true,
                mass: 50.0,
                stiffness: 0.41,
                damping: 0.02,
                mount: Mount {
                    point: [0.0, 0.0],
                    angle: 0.0,
                },
            },
            mass_accounting: MassAccounting::ExtraBodies,
        }
    }

    /// The same parameters with panel and slosh switched off: the rigid plant of Table I.
    pub fn rigid(&self) -> Self {
        let mut p = *self;
        p.panel.enabled = false;
        p.slosh.enabled = false;
        p
    }

    /// The perturbable parameters in the order of [`Parameters::PERTURBABLE`].
    pub fn perturbable_values(&self) -> [f64; PERTURBABLE_COUNT] {
        let [l1, l2] = &self.links;
        [
            self.base.mass,
            self.base.inertia,
            self.base.r0,
            l1.mass,
            l1.inertia,
            l1.l,
            l1.r,
            l2.mass,
            l2.inertia,
            l2.l,
            l2.r,
            self.panel.youngs_modulus,
            self.panel.density,
            self.panel.length,
            self.panel.width,
            self.panel.thickness,
            self.slosh.mass,
            self.slosh.stiffness,
            self.slosh.damping,
        ]
    }

    /// Every perturbable parameter multiplied by its own factor (order of
    /// [`Parameters::PERTURBABLE`]); mounts, switches and mass accounting are kept. Factors
    /// must be finite and positive; the result is validated.
    pub fn scaled(&self, factors: &[f64; PERTURBABLE_COUNT]) -> Result<Self, ModelError> {
        for (name, &f) in Self::PERTURBABLE.iter().zip(factors) {
            if !(f.is_finite() && f > 0.0) {
                return Err(ModelError::InvalidParameter {
                    name: format!("factor of {name}"),
                    value: f,
                    reason: "a scale factor must be finite and positive",
                });
            }
        }
        let v = self.perturbable_values();
        let s = |i: usize| v[i] * factors[i];
        let mut p = *self;
        p.base = BaseParameters {
            mass: s(0),
            inertia: s(1),
            r0: s(2),
        };
        for (k, link) in p.links.iter_mut().enumerate() {
            let o = 3 + 4 * k;
            *link = LinkParameters {
                mass: s(o),
                inertia: s(o + 1),
                l: s(o + 2),
                r: s(o + 3),
            };
        }
        p.panel.youngs_modulus = s(11);
        p.panel.density = s(12);
        p.panel.length = s(13);
        p.panel.width = s(14);
        p.panel.thickness = s(15);
        p.slosh.mass = s(16);
        p.slosh.stiffness = s(17);
        p.slosh.damping = s(18);
        p.validate()?;
        Ok(p)
    }

    /// A true plant: every perturbable parameter scaled by its own factor drawn uniformly
    /// from [1 − spread, 1 + spread] (the paper: spread = 0.2) by a ChaCha8 generator seeded
    /// with `seed`. The nominal parameters (`self`) stay what the controller uses.
    pub fn perturbed(&self, seed: u64, spread: f64) -> Result<Perturbation, ModelError> {
        if !(spread.is_finite() && (0.0..1.0).contains(&spread)) {
            return Err(ModelError::InvalidParameter {
                name: "spread".into(),
                value: spread,
                reason: "the relative spread must lie in [0, 1)",
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let factors: [f64; PERTURBABLE_COUNT] =
            std::array::from_fn(|_| 1.0 + spread * rng.random_range(-1.0..=1.0));
        Ok(Perturbation {
            parameters: self.scaled(&factors)?,
            factors,
        })
    }

    /// Checks every parameter's range: masses, inertias and the panel's material and sizes
    /// positive, lengths and slosh stiffness and damping non-negative, everything finite.
    /// Feasibility of [`MassAccounting::IncludedInBase`] is checked when a full model is
    /// built.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = [0, 1, 3, 4, 7, 8, 11, 12, 13, 14, 15, 16];
        let v = self.perturbable_values();
        for (i, (name, &value)) in Self::PERTURBABLE.iter().zip(&v).enumerate() {
            let (ok, reason) = if positive.contains(&i) {
                (value.is_finite() && value > 0.0, "must be finite and positive")
            } else {
                (
                    value.is_finite() && value >= 0.0,
                    "must be finite and non-negative",
                )
            };
            if !ok {
                return Err(ModelError::InvalidParameter {
                    name: (*name).into(),
                    value,
                    reason,
                });
            }
        }
        let mounts = [
            ("panel.mount", &self.panel.mount),
            ("slosh.mount", &self.slosh.mount),
        ];
        for (name, mount) in mounts {
            for &value in mount.point.iter().chain([&mount.angle]) {
                if !value.is_finite() {
                    return Err(ModelError::InvalidParameter {
                        name: name.into(),
                        value,
                        reason: "mount point and angle must be finite",
                    });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_matches_the_tables() {
        let p = Parameters::nominal();
        p.validate().unwrap();
        assert!((p.panel.mass() - 1215.0).abs() < 1e-9);
        assert!((p.slosh.frequency() - 0.0906).abs() < 5e-5);
        // (11) with Table II: 3.516 sqrt(71e9 * 8e-6 / (162 * 7.5^4)).
        let by_hand = 3.516 * (71e9 * 8e-6 / (162.0 * 7.5f64.powi(4))).sqrt();
        assert!((p.panel.first_mode_frequency() / by_hand - 1.0).abs() < 1e-4);
    }

    #[test]
    fn scaling_applies_each_factor_to_its_own_parameter() {
        let p = Parameters::nominal();
        for i in 0..PERTURBABLE_COUNT {
            let mut f = [1.0; PERTURBABLE_COUNT];
            f[i] = 1.1;
            let s = p.scaled(&f).unwrap().perturbable_values();
            let v = p.perturbable_values();
            for j in 0..PERTURBABLE_COUNT {
                let expected = if i == j { 1.1 * v[j] } else { v[j] };
                assert_eq!(s[j], expected, "{}", Parameters::PERTURBABLE[j]);
            }
        }
    }

    #[test]
    fn perturbation_is_seeded_and_bounded() {
        let p = Parameters::nominal();
        let a = p.perturbed(7, 0.2).unwrap();
        let b = p.perturbed(7, 0.2).unwrap();
        let c = p.perturbed(8, 0.2).unwrap();
        assert_eq!(a, b);
        assert_ne!(a.factors, c.factors);
        assert!(a.factors.iter().all(|f| (0.8..=1.2).contains(f)));
        let distinct = a.factors.iter().filter(|&&f| f != a.factors[0]).count();
        assert_eq!(distinct, PERTURBABLE_COUNT - 1);
        assert_eq!(p.perturbed(1, 0.0).unwrap().parameters, p);
    }

    #[test]
    fn bad_values_are_typed_errors() {
        let p = Parameters::nominal();
        let mut f = [1.0; PERTURBABLE_COUNT];
        f[4] = -1.0;
        assert!(matches!(p.scaled(&f), Err(ModelError::InvalidParameter { .. })));
        assert!(p.perturbed(0, 1.5).is_err());
        assert!(p.perturbed(0, f64::NAN).is_err());
        let mut q = p;
        q.links[1].mass = 0.0;
        let err = q.validate().unwrap_err().to_string();
        assert!(err.contains("links[1].mass"), "{err}");
        let mut q = p;
        q.slosh.mount.angle = f64::INFINITY;
        assert!(q.validate().is_err());
    }
}
