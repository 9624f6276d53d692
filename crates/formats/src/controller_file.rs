//! Controller files (`controllers/<name>.controller.ron`): the realization(s), the plant they
//! were designed for and the certificate, written atomically and only once certified.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use crate::design::PartitionedPlant;

use crate::certificate::{HinfCertificate, PolytopicCertificate};
use crate::error::{FormatError, io};
use crate::matrix_rows::MatrixRows;
use crate::physical::PlantDescription;
use crate::psm::PsmRecord;
use crate::ron_text::{parse_ron, write_ron_atomically};
use crate::specs::MbPdDesign;
use crate::weights::{HinfWeights, WeightBlock};

/// Format tag of controller files. Version 2 holds the certificate records of
/// [`crate::certificate`] and the [`Toolchain`] that wrote the file; version 3 adds to the H∞
/// certificate the method and its reason, ε, what γ_opt is, and the controller's
/// conditioning, and moves the Riccati evidence into its own optional record; version 4 adds
/// mixed-sensitivity controllers, which record the plant `G` and the weights; version 5 adds
/// the spatial MB-PD and MB-PD/H∞ controllers, which record the robot (its joints and mass
/// properties, read from the URDF at synthesis) and its base appendages.
pub const FORMAT: &str = "ffsms-controller/5";

/// The build of the toolchain that wrote a controller file: part of its cache key, so that
/// a controller is synthesised again after an upgrade, and the same on every machine for
/// the same commit (the nodes of a cluster agree). The command line records its own build
/// (its build script reads the git commit and `rustc --version`) and passes it down; no
/// library reads the build environment.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Toolchain {
    /// The crates' version.
    pub version: String,
    /// The git commit the build was made from, when it was known at build time.
    pub commit: Option<String>,
    /// `rustc --version` of the compiler that built it.
    pub rustc: String,
}

impl Toolchain {
    /// This version of the crates, built from `commit` (empty: unknown) by `rustc` (the
    /// output of `rustc --version`).
    pub fn new(commit: &str, rustc: &str) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").into(),
            commit: (!commit.is_empty()).then(|| commit.to_string()),
            rustc: rustc.into(),
        }
    }
}

/// A controller file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// The design's name.
    pub name: String,
    /// SHA-256 of the design file (and the files it refers to).
    pub design_hash: String,
    /// The toolchain that wrote it.
    pub toolchain: Toolchain,
    /// How long the synthesis took, in seconds.
    pub synthesis_time_s: f64,
    /// The controller.
    pub controller: ControllerKind,
}

/// What kind of controller the file holds.
// One value per controller file: the size of the largest variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ControllerKind {
    /// An H∞ controller `u = K y` for a generalized plant.
    Hinf(HinfController),
    /// The model-based PD law (4)–(5).
    MbPd(MbPdController),
    /// The MB-PD law with an H∞ term (12).
    MbPdHinf(Box<MbPdHinfController>),
    /// An H∞ controller `u = K e` of a mixed-sensitivity design, with `G` and the weights.
    MixedSensitivity(Box<MixedSensitivityController>),
    /// Vertex controllers of a polytopic plant (`Polytope` design, like `hinfgs`).
    Polytopic(Box<PolytopicController>),
    /// The LPV/H∞ law (34)–(39): vertex controllers scheduled on the PSM parameters θ.
    LpvHinf(Box<LpvHinfController>),
    /// The MB-PD law (4)–(5) for a spatial robot with N joints.
    SpatialMbPd(Box<SpatialMbPdController>),
    /// The MB-PD/H∞ law (12) for a spatial robot with N joints.
    SpatialMbPdHinf(Box<SpatialMbPdHinfController>),
}

impl ControllerKind {
    /// The kind's name in `inspect --json` (`"hinf"`, `"mbpd"`, `"mbpd_hinf"`,
    /// `"mixed_sensitivity"`, `"polytopic_hinf"`, `"lpv_hinf"`, `"spatial_mbpd"`,
    /// `"spatial_mbpd_hinf"`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Hinf(_) => "hinf",
            Self::MbPd(_) => "mbpd",
            Self::MbPdHinf(_) => "mbpd_hinf",
            Self::MixedSensitivity(_) => "mixed_sensitivity",
            Self::Polytopic(_) => "polytopic_hinf",
            Self::LpvHinf(_) => "lpv_hinf",
            Self::SpatialMbPd(_) => "spatial_mbpd",
            Self::SpatialMbPdHinf(_) => "spatial_mbpd_hinf",
        }
    }

    /// The H∞ part, for kinds that have one.
    pub fn hinf(&self) -> Option<&HinfController> {
        match self {
            Self::Hinf(h) => Some(h),
            Self::MbPd(_) | Self::Polytopic(_) | Self::LpvHinf(_) | Self::SpatialMbPd(_) => None,
            Self::MbPdHinf(m) => Some(&m.hinf),
            Self::MixedSensitivity(m) => Some(&m.hinf),
            Self::SpatialMbPdHinf(m) => Some(&m.hinf),
        }
    }

    /// The planar MB-PD part (gains, frequencies and the planar model), for kinds that have
    /// one.
    pub fn mbpd(&self) -> Option<&MbPdController> {
        match self {
            Self::Hinf(_)
            | Self::MixedSensitivity(_)
            | Self::Polytopic(_)
            | Self::LpvHinf(_)
            | Self::SpatialMbPd(_)
            | Self::SpatialMbPdHinf(_) => None,
            Self::MbPd(m) => Some(m),
            Self::MbPdHinf(m) => Some(&m.mbpd),
        }
    }

    /// The spatial MB-PD part (gains, frequencies, robot and appendages), for the spatial
    /// kinds.
    pub fn spatial_mbpd(&self) -> Option<&SpatialMbPdController> {
        match self {
            Self::SpatialMbPd(m) => Some(m),
            Self::SpatialMbPdHinf(m) => Some(&m.mbpd),
            _ => None,
        }
    }

    /// The MB-PD gains (6) and frequencies (9)–(11), planar or spatial.
    pub fn mbpd_design(&self) -> Option<&MbPdDesign> {
        self.mbpd()
            .map(|m| &m.design)
            .or_else(|| self.spatial_mbpd().map(|m| &m.design))
    }

    /// The nominal physical model the on-board law evaluates, for the kinds that have a law
    /// (MB-PD, MB-PD/H∞, LPV/H∞).
    pub fn model(&self) -> Option<&PlantDescription> {
        match self {
            Self::MbPd(m) => Some(&m.model),
            Self::MbPdHinf(m) => Some(&m.mbpd.model),
            Self::LpvHinf(l) => Some(&l.model),
            Self::Hinf(_)
            | Self::MixedSensitivity(_)
            | Self::Polytopic(_)
            | Self::SpatialMbPd(_)
            | Self::SpatialMbPdHinf(_) => None,
        }
    }

    /// The vertex controllers, for the polytopic kinds.
    pub fn polytopic(&self) -> Option<&PolytopicController> {
        match self {
            Self::Polytopic(p) => Some(p),
            Self::LpvHinf(l) => Some(&l.polytopic),
            _ => None,
        }
    }
}

/// The MB-PD law's data: gains and frequencies from the design rules, and the nominal model
/// the law evaluates `Ĥ`, `ĉ_h`, `ĝ_h` from (4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MbPdController {
    /// Gains (6), frequencies (9)–(11) and notes.
    pub design: MbPdDesign,
    /// The nominal physical parameters (Tables I–II, slosh, h_cm).
    pub model: PlantDescription,
}

/// The MB-PD/H∞ law (12): the MB-PD part and the H∞ controller `u∞ = K y`, `y = E = [e; ė]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MbPdHinfController {
    /// The MB-PD part (with `model_coriolis: false` when ĉ_h = 0 as in Section IV.2).
    pub mbpd: MbPdController,
    /// The H∞ controller with its generalized plant (13)–(18) and certificate.
    pub hinf: HinfController,
    /// The weights (46)–(47) as the design file wrote them.
    pub weights: HinfWeights,
}

/// The spatial MB-PD law's data: gains and frequencies from the design rules, the robot whose
/// nominal model the law evaluates `Ĥ*`, `ĉ_h`, `ĝ_h` from (4), and its base appendages
/// (where ω_res came from).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialMbPdController {
    /// Gains (6), frequencies (9)–(11) and notes, one `K_P`, `K_D` entry per joint.
    pub design: MbPdDesign,
    /// The robot as read from its URDF: joints in URDF order, mass properties.
    pub robot: ffsms::spatial::Robot,
    /// The base's panel and slosh as the appendages file gave them.
    pub appendages: ffsms::spatial::BaseAppendages,
}

/// The spatial MB-PD/H∞ law (12): the MB-PD part and the H∞ controller `u∞ = K y`,
/// `y = E = [e; ė]` (2N).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialMbPdHinfController {
    /// The MB-PD part.
    pub mbpd: SpatialMbPdController,
    /// The H∞ controller with its generalized plant (13)–(18) and certificate.
    pub hinf: HinfController,
    /// The weights as the design file wrote them.
    pub weights: HinfWeights,
}

/// A mixed-sensitivity controller: `u = K e`, `e = r − y`, designed on the generalized plant
/// of [`lti::mixsyn::augmented_plant`] built from `g` and the weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixedSensitivityController {
    /// The plant `G` (the minimal realisation the design used).
    pub g: Realization,
    /// `W_S` as the design file wrote it.
    pub ws: Option<WeightBlock>,
    /// `W_U` as the design file wrote it.
    pub wu: Option<WeightBlock>,
    /// `W_T` as the design file wrote it.
    pub wt: Option<WeightBlock>,
    /// The H∞ controller with the generalized plant and its certificate.
    pub hinf: HinfController,
}

/// One vertex Π_k: its generalized plant and its controller K_k.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VertexEntry {
    /// K_k; all vertex controllers share one state basis, so (36) blends them entrywise.
    pub controller: Realization,
    /// The vertex plant.
    pub plant: PartitionedPlant,
}

/// Certified vertex controllers of a polytopic plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolytopicController {
    /// The delivered γ (quadratic H∞ performance over the polytope).
    pub gamma: f64,
    /// The LMI optimum γ_lmi.
    pub gamma_opt: f64,
    /// The vertices, k = 0 … 2^m − 1.
    pub vertices: Vec<VertexEntry>,
    /// What was verified.
    pub certificate: PolytopicCertificate,
}

/// The LPV/H∞ law's data: the PSM map ρ → θ with its box, the vertex controllers and the
/// nominal model that evaluates ρ(x), Ĥ(q) in (39).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LpvHinfController {
    /// The nominal physical parameters (Tables I–II, slosh, h_cm).
    pub model: PlantDescription,
    /// The PSM reduction: singular values, reconstruction error, map and box.
    pub psm: PsmRecord,
    /// θ at each vertex.
    pub vertex_theta: Vec<Vec<f64>>,
    /// The vertex controllers with their plants and certificate.
    pub polytopic: PolytopicController,
    /// The weights (49) as the design file wrote them.
    pub weights: HinfWeights,
}

/// A state-space realization in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Realization {
    /// `A`.
    pub a: MatrixRows,
    /// `B`.
    pub b: MatrixRows,
    /// `C`.
    pub c: MatrixRows,
    /// `D`.
    pub d: MatrixRows,
}

impl Realization {
    /// Copy of a state-space system.
    pub fn of(s: &lti::StateSpace) -> Self {
        Self {
            a: MatrixRows::from_matrix(s.a()),
            b: MatrixRows::from_matrix(s.b()),
            c: MatrixRows::from_matrix(s.c()),
            d: MatrixRows::from_matrix(s.d()),
        }
    }

    /// The system, with dimensions checked.
    pub fn to_state_space(&self) -> Result<lti::StateSpace, lti::LtiError> {
        lti::StateSpace::from_rows(self.a.rows(), self.b.rows(), self.c.rows(), self.d.rows())
    }
}

impl PartitionedPlant {
    /// Copy of a plant.
    pub fn of(p: &lti::Partitioned) -> Self {
        let r = Realization::of(p.sys());
        Self {
            a: r.a,
            b: r.b,
            c: r.c,
            d: r.d,
            nmeas: p.nmeas(),
            ncon: p.ncon(),
        }
    }
}

/// One γ tested by the iteration, as MATLAB's `hinfsyn` display shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GammaTrace {
    /// The level.
    pub gamma: f64,
    /// Whether the Riccati test passed.
    pub feasible: bool,
    /// The Riccati equations could not be solved to accuracy: the level moved neither end
    /// of the bracket.
    #[serde(default)]
    pub undecided: bool,
    /// The bracket `(lower, upper)` on γ_opt after this level (`upper` infinite before a
    /// feasible level).
    #[serde(default)]
    pub bracket: (f64, f64),
    /// `ρ(X∞Y∞)/γ²` when both Riccati equations were solved.
    pub coupling: Option<f64>,
    /// The decoupled block of the plant this level was tested on (0 when it was solved
    /// whole).
    #[serde(default)]
    pub block: usize,
    /// Why it failed, or why the controller designed there was rejected.
    pub note: Option<String>,
}

/// An H∞ controller with what it was designed for and its certificate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HinfController {
    /// The delivered γ.
    pub gamma: f64,
    /// γ_opt.
    pub gamma_opt: f64,
    /// Number of γ levels tested.
    pub iterations: usize,
    /// Closed-loop H∞ norm of the H2 controller: the certified upper bound the search
    /// started from.
    #[serde(default)]
    pub h2_norm: Option<f64>,
    /// Every γ tested, in order: what the test found there.
    pub trace: Vec<GammaTrace>,
    /// The controller `u = K y`.
    pub controller: Realization,
    /// The generalized plant.
    pub plant: PartitionedPlant,
    /// What was verified.
    pub certificate: HinfCertificate,
}

/// Just the format tag, read before the whole file so that a file of another version gets
/// [`FormatError::OutdatedFormat`] rather than a parse error about its fields.
#[derive(Deserialize)]
struct FormatTag {
    format: String,
}

impl ControllerFile {
    /// Reads a controller file, checking its format tag first.
    pub fn load(path: &Path) -> Result<Self, FormatError> {
        let source = std::fs::read_to_string(path).map_err(io(path))?;
        let tag: Result<FormatTag, _> = ron::Options::default()
            .with_default_extension(crate::ron_text::ron_extensions())
            .from_str(&source);
        if let Ok(tag) = tag
            && tag.format != FORMAT
        {
            return Err(FormatError::OutdatedFormat {
                path: path.to_path_buf(),
                found: tag.format,
                expected: FORMAT,
            });
        }
        // A file whose tag could not be read on its own does not parse whole either: the
        // parse error names the place.
        parse_ron(path, &source)
    }

    /// The path of `<name>.controller.ron` in `dir`.
    pub fn path_in(dir: &Path, name: &str) -> PathBuf {
        dir.join(format!("{name}.controller.ron"))
    }

    /// Writes `dir/<name>.controller.ron` atomically (temporary file, then rename).
    pub fn write(&self, dir: &Path) -> Result<PathBuf, FormatError> {
        write_ron_atomically(self, &Self::path_in(dir, &self.name))
    }
}
