//! The physical description of the space manipulator shared by every design: Table I
//! (bodies), Table II (solar panel), the slosh data of Section IV and the angular momentum
//! `h_cm`. It lives in one RON file (`designs/plant.ron`); design files refer to it by a
//! path relative to themselves.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Errors of loading or checking a plant description.
#[derive(Debug, Error)]
pub enum PhysicalError {
    /// The file cannot be read.
    #[error("cannot read plant description {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a valid plant description (RON syntax, a missing or unknown field).
    #[error("plant description {}:{error}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The RON error, with line and column (shown in the message, so not a source).
        error: Box<ron::error::SpannedError>,
    },
    /// The description has another number of bodies than the paper's base and two links.
    #[error(
        "plant description: {found} bodies given; the model is the paper's base and two links (3 bodies)"
    )]
    BodyCount {
        /// Bodies given.
        found: usize,
    },
    /// The free-floating model rejects the parameters.
    #[error("plant description")]
    Model(#[from] ffsms::ModelError),
    /// A parameter is out of its physical range.
    #[error("plant description: {field} = {value} is invalid: {reason}")]
    Invalid {
        /// Which parameter (e.g. `"panel.rho"`, `"bodies[1].l"`).
        field: String,
        /// The offending value (NaN when the value is missing).
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
}

/// One rigid body of Table I: body 0 is the spacecraft base, bodies 1…N the links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Mass `m_i` (kg).
    pub m: f64,
    /// `r_i` (m): distance from the body's centre of mass to joint `i + 1`.
    pub r: f64,
    /// `l_i` (m): distance from joint `i` to the body's centre of mass; `None` for the base.
    pub l: Option<f64>,
    /// Moment of inertia `I_i` about the centre of mass (kg m²).
    pub inertia: f64,
}

/// The solar panel of Table II, a cantilever beam for (11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Panel {
    /// Young's modulus `E` (N/m²).
    pub e: f64,
    /// Material density `ρ` (kg/m³).
    pub rho: f64,
    /// Length `L` (m).
    pub l: f64,
    /// Width `W` (m).
    pub w: f64,
    /// Thickness `H` (m).
    pub h: f64,
}

/// The spring–damper fuel slosh model of Section IV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slosh {
    /// Slosh mass `m_slosh` (kg).
    pub m: f64,
    /// Equivalent spring constant `k_slosh` (N/m).
    pub k: f64,
    /// Equivalent damping `c_slosh` (N s/m).
    pub c: f64,
}

/// The whole plant description (`designs/plant.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantDescription {
    /// Table I: the base (body 0) and the links 1…N; N is the number of joints.
    pub bodies: Vec<Body>,
    /// Table II.
    pub panel: Panel,
    /// Slosh data of Section IV.
    pub slosh: Slosh,
    /// Angular momentum about the system centre of mass, `h_cm` in (1) (N m s, planar: the
    /// component normal to the plane). Not given by the paper.
    pub h_cm: f64,
}

impl PlantDescription {
    /// Reads and checks a plant description file (RON with the extensions of design files,
    /// `unwrap_variant_newtypes` and `implicit_some`: `l: 1.0` and `l: Some(1.0)` both work).
    pub fn load(path: &Path) -> Result<Self, PhysicalError> {
        let text = std::fs::read_to_string(path).map_err(|source| PhysicalError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let plant: Self = ron::Options::default()
            .with_default_extension(crate::ron_text::ron_extensions())
            .from_str(&text)
            .map_err(|error| PhysicalError::Parse {
                path: path.to_path_buf(),
                error: Box::new(error),
            })?;
        plant.validate()?;
        Ok(plant)
    }

    /// Reads the plant description that `design_file` refers to as `reference` (a path
    /// relative to the design file's directory, or absolute).
    pub fn load_for_design(design_file: &Path, reference: &Path) -> Result<Self, PhysicalError> {
        Self::load(&resolve_reference(design_file, reference))
    }

    /// ffsms parameters for this description: Table I bodies, Table II panel and the slosh
    /// data. What the description does not say (the panel and slosh mounts) keeps ffsms's
    /// defaults ([`ffsms::Parameters::nominal`]); panel and slosh are enabled and counted as
    /// [`ffsms::MassAccounting::ExtraBodies`]. Only the two-link arm of the paper is supported.
    pub fn parameters(&self) -> Result<ffsms::Parameters, PhysicalError> {
        self.validate()?;
        let [base, l1, l2] = self.bodies.as_slice() else {
            return Err(PhysicalError::BodyCount {
                found: self.bodies.len(),
            });
        };
        let mut p = ffsms::Parameters::nominal();
        p.base.mass = base.m;
        p.base.inertia = base.inertia;
        p.base.r0 = base.r;
        for (link, body) in p.links.iter_mut().zip([l1, l2]) {
            link.mass = body.m;
            link.inertia = body.inertia;
            link.l = body.l.unwrap_or(0.0);
            link.r = body.r;
        }
        p.panel.youngs_modulus = self.panel.e;
        p.panel.density = self.panel.rho;
        p.panel.length = self.panel.l;
        p.panel.width = self.panel.w;
        p.panel.thickness = self.panel.h;
        p.slosh.mass = self.slosh.m;
        p.slosh.stiffness = self.slosh.k;
        p.slosh.damping = self.slosh.c;
        p.validate()?;
        Ok(p)
    }

    /// Number of joints `N` (bodies other than the base).
    pub fn joints(&self) -> usize {
        self.bodies.len().saturating_sub(1)
    }

    /// Checks that there is a base and at least one link, that every parameter is positive
    /// and finite (`h_cm`: finite), and that every link has an `l`.
    pub fn validate(&self) -> Result<(), PhysicalError> {
        if self.bodies.len() < 2 {
            return Err(invalid(
                "bodies".to_string(),
                self.bodies.len() as f64,
                "needs the base (body 0) and at least one link",
            ));
        }
        for (i, body) in self.bodies.iter().enumerate() {
            positive(format!("bodies[{i}].m"), body.m)?;
            positive(format!("bodies[{i}].r"), body.r)?;
            positive(format!("bodies[{i}].inertia"), body.inertia)?;
            match (i, body.l) {
                (_, Some(l)) => positive(format!("bodies[{i}].l"), l)?,
                (0, None) => {}
                (_, None) => {
                    return Err(invalid(format!("bodies[{i}].l"), f64::NAN, "a link needs l"));
                }
            }
        }
        let p = &self.panel;
        for (name, value) in [("e", p.e), ("rho", p.rho), ("l", p.l), ("w", p.w), ("h", p.h)] {
            positive(format!("panel.{name}"), value)?;
        }
        let s = &self.slosh;
        for (name, value) in [("m", s.m), ("k", s.k), ("c", s.c)] {
            positive(format!("slosh.{name}"), value)?;
        }
        if !self.h_cm.is_finite() {
            return Err(invalid("h_cm".to_string(), self.h_cm, "must be finite"));
        }
        Ok(())
    }
}

/// The path of a file referred to from `design_file`: relative references are taken from
/// the design file's directory.
pub fn resolve_reference(design_file: &Path, reference: &Path) -> PathBuf {
    match design_file.parent() {
        Some(dir) if reference.is_relative() => dir.join(reference),
        _ => reference.to_path_buf(),
    }
}

fn invalid(field: String, value: f64, reason: &'static str) -> PhysicalError {
    PhysicalError::Invalid { field, value, reason }
}

fn positive(field: String, value: f64) -> Result<(), PhysicalError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, value, "must be positive and finite"))
    }
}
