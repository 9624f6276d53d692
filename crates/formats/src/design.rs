//! Design files (`designs/*.ron`): what to synthesise.
//!
//! ```ron
//! (
//!     name: "example",
//!     plant: StateSpace(
//!         a: [[-1.0, 2.0], [0.0, -3.0]],
//!         b: [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]],
//!         c: [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]],
//!         d: [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
//!         nmeas: 1,
//!         ncon: 1,
//!     ),
//!     hinf: (gamma_rel_tol: 1e-6),
//! )
//! ```
//!
//! `StateSpace` gives the generalized plant directly, in the `hinfsyn(P, nmeas, ncon)`
//! partition: the last `ncon` inputs are controls, the last `nmeas` outputs measurements.

use std::path::{Path, PathBuf};

use lti::{Partitioned, StateSpace};
use serde::{Deserialize, Serialize};

use crate::error::{FormatError, ShapeMismatch};
use crate::matrix_rows::MatrixRows;
use crate::options::{HinfOptions, LpvOptions};
use crate::ron_text::{locate_field, locate_field_occurrence, parse_ron};
use crate::spatial::{SpatialMbPdHinfSpec, SpatialMbPdSpec};
use crate::specs::{LpvHinfSpec, MbPdHinfSpec, MbPdSpec};
use crate::sweep::SweepOrigin;

/// A design file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Name of the design; the controller is written to `<name>.controller.ron`.
    pub name: String,
    /// What to design for.
    pub plant: PlantSpec,
    /// γ-iteration settings.
    #[serde(default)]
    pub hinf: HinfOptions,
    /// Polytopic (LMI) synthesis settings, for `Polytope` and `LpvHinf` designs.
    #[serde(default)]
    pub lpv: LpvOptions,
    /// Set in the design files a trade-off sweep writes: which sweep, which variant of which
    /// base design, and the values its parameters took ([`crate::sweep`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepOrigin>,
}

impl DesignFile {
    /// The references to other files this design holds (the plant description, or a spatial
    /// design's URDF and appendages file), as written: relative to the design file.
    pub fn references_mut(&mut self) -> Vec<&mut PathBuf> {
        match &mut self.plant {
            PlantSpec::StateSpace(_) | PlantSpec::MixedSensitivity(_) | PlantSpec::Polytope(_) => Vec::new(),
            PlantSpec::MbPd(m) => vec![&mut m.physical],
            PlantSpec::MbPdHinf(h) => vec![&mut h.mbpd.physical],
            PlantSpec::LpvHinf(l) => vec![&mut l.physical],
            PlantSpec::SpatialMbPd(m) => vec![&mut m.robot, &mut m.appendages],
            PlantSpec::SpatialMbPdHinf(h) => vec![&mut h.mbpd.robot, &mut h.mbpd.appendages],
        }
    }
}

/// The kinds of design.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum PlantSpec {
    /// A generalized plant given directly (like `hinfsyn(P, nmeas, ncon)`).
    StateSpace(PartitionedPlant),
    /// The model-based PD law (4)–(5) with gains from the rules (6), (9)–(11).
    MbPd(MbPdSpec),
    /// The MB-PD law plus an H∞ term (12), designed on the generalized plant of (13)–(18)
    /// with the weights (19)–(20), (46)–(47).
    MbPdHinf(Box<MbPdHinfSpec>),
    /// A mixed-sensitivity problem (like `mixsyn(G, W_S, W_U, W_T)`): the generalized plant
    /// of [`lti::mixsyn`] from the plant `G` and the weights on `S`, `K S`, `T`.
    MixedSensitivity(Box<crate::mixed::MixedSensitivitySpec>),
    /// A polytopic plant given by its vertices (like `hinfgs(pdP)`): B2, C2, D12, D21 the
    /// same at every vertex, D22 = 0.
    Polytope(PolytopeSpec),
    /// The paper's LPV/H∞ design: PSM along the trajectory, vertex plants with the weights
    /// (49) (Section IV.3).
    LpvHinf(Box<LpvHinfSpec>),
    /// MB-PD (4)–(5) for a spatial robot with N joints from its URDF, with ω_res from its
    /// base-appendages file.
    SpatialMbPd(SpatialMbPdSpec),
    /// MB-PD/H∞ (12) for a spatial robot with N joints: the generalized plant (13)–(18) with E
    /// of dimension 2N.
    SpatialMbPdHinf(Box<SpatialMbPdHinfSpec>),
}

/// The vertices of a polytopic plant, each `(a, b, c, d)` in one partition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolytopeSpec {
    /// The vertex plants.
    pub vertices: Vec<VertexPlant>,
    /// Number of measurements (the last outputs).
    pub nmeas: usize,
    /// Number of controls (the last inputs).
    pub ncon: usize,
}

/// One vertex plant of a `Polytope` design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VertexPlant {
    /// `A`.
    pub a: MatrixRows,
    /// `B = [B1 B2]`.
    pub b: MatrixRows,
    /// `C = [C1; C2]`.
    pub c: MatrixRows,
    /// `D = [D11 D12; D21 D22]`.
    pub d: MatrixRows,
}

/// A generalized plant `P = (A, B, C, D)` with its partition, as a `StateSpace` design gives
/// it and as controller files record the plant a controller was designed for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartitionedPlant {
    /// `A` (n×n).
    pub a: MatrixRows,
    /// `B = [B1 B2]` (n×(nw + ncon)).
    pub b: MatrixRows,
    /// `C = [C1; C2]` ((nz + nmeas)×n).
    pub c: MatrixRows,
    /// `D = [D11 D12; D21 D22]`.
    pub d: MatrixRows,
    /// Number of measurements (the last outputs).
    pub nmeas: usize,
    /// Number of controls (the last inputs).
    pub ncon: usize,
}

/// A parsed design with its source, for error positions and the design hash.
#[derive(Debug, Clone)]
pub struct Design {
    /// Where it was read from.
    pub path: PathBuf,
    /// The file's text.
    pub source: String,
    /// The parsed content.
    pub file: DesignFile,
}

impl Design {
    /// Reads and parses a design file.
    pub fn load(path: &Path) -> Result<Self, FormatError> {
        let source = std::fs::read_to_string(path).map_err(|source| FormatError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let file = parse_ron(path, &source)?;
        let design = Self {
            path: path.to_path_buf(),
            source,
            file,
        };
        design.validate_name()?;
        Ok(design)
    }

    fn validate_name(&self) -> Result<(), FormatError> {
        let name = &self.file.name;
        let ok = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if ok {
            Ok(())
        } else {
            Err(FormatError::Invalid {
                path: self.path.clone(),
                position: locate_field(&self.source, "name"),
                field: "name".into(),
                message: format!(
                    "{name:?} is not a valid name: use letters, digits, '_' and '-' (it becomes a file name)"
                ),
            })
        }
    }

    /// The generalized plant of a `StateSpace` design, with shapes checked against each other.
    pub fn generalized_plant(&self, g: &PartitionedPlant) -> Result<Partitioned, FormatError> {
        let n = g.a.nrows();
        let m = g.b.ncols();
        let p = g.c.nrows();
        let check = |field: &'static str,
                     mat: &MatrixRows,
                     rows: usize,
                     cols: usize,
                     hint: &'static str|
         -> Result<(), FormatError> {
            let empty_ok = mat.nrows() == 0 && (rows == 0 || cols == 0);
            if (mat.nrows() != rows || mat.ncols() != cols) && !empty_ok {
                return Err(FormatError::Shape(Box::new(ShapeMismatch {
                    path: self.path.clone(),
                    position: locate_field(&self.source, field),
                    field: format!("plant.{field}"),
                    matrix: matrix_name(field),
                    expected: (rows, cols),
                    found: (mat.nrows(), mat.ncols()),
                    hint,
                })));
            }
            Ok(())
        };
        check("a", &g.a, n, n, "A must be square")?;
        check("b", &g.b, n, m, "B has one row per state, as many as A")?;
        check("c", &g.c, p, n, "C has one column per state, as many as A")?;
        check(
            "d",
            &g.d,
            p,
            m,
            "D has as many rows as C and as many columns as B",
        )?;
        let invalid = |field: &str, message: String| FormatError::Invalid {
            path: self.path.clone(),
            position: locate_field(&self.source, field),
            field: format!("plant.{field}"),
            message,
        };
        if g.ncon == 0 || g.ncon >= m {
            return Err(invalid(
                "ncon",
                format!(
                    "ncon = {} but the plant has {m} inputs: ncon must be at least 1 and leave at least one exogenous input",
                    g.ncon
                ),
            ));
        }
        if g.nmeas == 0 || g.nmeas >= p {
            return Err(invalid(
                "nmeas",
                format!(
                    "nmeas = {} but the plant has {p} outputs: nmeas must be at least 1 and leave at least one performance output",
                    g.nmeas
                ),
            ));
        }
        let ss = StateSpace::from_rows(g.a.rows(), g.b.rows(), g.c.rows(), g.d.rows())
            .map_err(|e| invalid("a", e.to_string()))?;
        Partitioned::new(ss, g.nmeas, g.ncon).map_err(|e| invalid("ncon", e.to_string()))
    }

    /// The vertex plants of a `Polytope` design, each checked as a `StateSpace` plant is
    /// (errors name the vertex).
    pub fn polytope_vertices(&self, spec: &PolytopeSpec) -> Result<Vec<Partitioned>, FormatError> {
        if spec.vertices.is_empty() {
            return Err(FormatError::Invalid {
                path: self.path.clone(),
                position: locate_field(&self.source, "vertices"),
                field: "plant.vertices".into(),
                message: "no vertices given: list at least one (a, b, c, d)".into(),
            });
        }
        spec.vertices
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let g = PartitionedPlant {
                    a: v.a.clone(),
                    b: v.b.clone(),
                    c: v.c.clone(),
                    d: v.d.clone(),
                    nmeas: spec.nmeas,
                    ncon: spec.ncon,
                };
                // The k-th `a:`, `b:`, … of the file is vertex k's (a Polytope design has no
                // other fields of those names).
                let at_vertex = |field: &str| {
                    let name = field.rsplit('.').next().unwrap_or(field);
                    locate_field_occurrence(&self.source, name, k)
                };
                self.generalized_plant(&g).map_err(|e| match e {
                    FormatError::Shape(mut s) => {
                        s.position = at_vertex(&s.field).or(s.position);
                        s.field = s.field.replace("plant.", &format!("plant.vertices[{k}]."));
                        FormatError::Shape(s)
                    }
                    // Only a, b, c, d belong to the vertex; nmeas and ncon to the polytope.
                    FormatError::Invalid {
                        path,
                        position,
                        field,
                        message,
                    } if ["plant.a", "plant.b", "plant.c", "plant.d"].contains(&field.as_str()) => {
                        FormatError::Invalid {
                            path,
                            position: at_vertex(&field).or(position),
                            field: field.replace("plant.", &format!("plant.vertices[{k}].")),
                            message,
                        }
                    }
                    other => other,
                })
            })
            .collect()
    }

    /// The physical-parameter file this design refers to, if any (resolved relative to the
    /// design file).
    pub fn physical_file(&self) -> Option<PathBuf> {
        let reference = match &self.file.plant {
            PlantSpec::StateSpace(_)
            | PlantSpec::MixedSensitivity(_)
            | PlantSpec::Polytope(_)
            | PlantSpec::SpatialMbPd(_)
            | PlantSpec::SpatialMbPdHinf(_) => {
                return None;
            }
            PlantSpec::MbPd(m) => &m.physical,
            PlantSpec::MbPdHinf(h) => &h.mbpd.physical,
            PlantSpec::LpvHinf(l) => &l.physical,
        };
        Some(crate::physical::resolve_reference(&self.path, reference))
    }

    /// Every file this design refers to (the plant description, or a spatial design's URDF
    /// and appendages file), resolved relative to the design file.
    pub fn referenced_files(&self) -> Vec<PathBuf> {
        let spatial = match &self.file.plant {
            PlantSpec::SpatialMbPd(m) => Some(m),
            PlantSpec::SpatialMbPdHinf(h) => Some(&h.mbpd),
            _ => None,
        };
        match spatial {
            Some(m) => [&m.robot, &m.appendages]
                .into_iter()
                .map(|r| crate::physical::resolve_reference(&self.path, r))
                .collect(),
            None => self.physical_file().into_iter().collect(),
        }
    }

    /// SHA-256 of the design file's text and of the files it refers to, as `sha256:<hex>`.
    pub fn hash(&self) -> Result<String, FormatError> {
        use sha2::{Digest, Sha256};
        let mut hasher = Sha256::new();
        hasher.update(self.source.as_bytes());
        for referenced in self.referenced_files() {
            let bytes = std::fs::read(&referenced).map_err(|source| FormatError::Io {
                path: referenced.clone(),
                source,
            })?;
            hasher.update(&bytes);
        }
        let digest = hasher.finalize();
        Ok(format!(
            "sha256:{}",
            digest.iter().map(|b| format!("{b:02x}")).collect::<String>()
        ))
    }
}

/// The matrix a field of a `StateSpace` plant holds.
fn matrix_name(field: &str) -> &'static str {
    match field {
        "a" => "A",
        "b" => "B",
        "c" => "C",
        _ => "D",
    }
}
