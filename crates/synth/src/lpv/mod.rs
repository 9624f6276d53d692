//! Polytopic (gain-scheduled) H∞ synthesis as MATLAB's `hinfgs` does it, with certificates.
//!
//! The plant is given by its 2^l vertex plants Π_k (31)–(33); A, B1, C1, D11 may differ
//! between vertices, B2, C2, D12, D21 must not and D22 must be zero (as `hinfgs` requires:
//! filter the control input or the measurement otherwise).
//!
//! Steps:
//! 1. **Scaling** (what makes the paper's badly scaled plants solvable): D12 and D21 are
//!    normalised by SVD to `[0; I]` and `[0 I]` (the maps are common to all vertices since
//!    D12, D21 are); each vertex's Riccati γ_opt is computed ([`crate::hinf`]), and their
//!    maximum γ₀ — a lower bound of the polytopic γ — scales the performance channels,
//!    `B1/√γ₀`, `C1/√γ₀`, `D11/γ₀`, so that the LMIs are solved for γ near 1.
//! 2. **γ LMI problem**: minimise γ + ε (tr R + tr S) subject to the 2^(l+1) vertex LMIs
//!    and `[R I; I S] ⪰ 0` ([`lmi`]), with R, S ⪯ β I (the bound `hinfgs` uses too).
//!    The minimised γ is confirmed by a centring test (maximise the margin t with which every
//!    LMI holds strictly; t > 0 is feasibility), then narrowed by bisection on centring tests
//!    from the largest vertex Riccati γ_opt (or, with `vertex_lower_bound: false`, from a
//!    level the tests call infeasible). Each test is posed in the coordinates of the last
//!    feasible centre (R = T_R R̃ T_Rᵀ, S = T_S S̃ T_Sᵀ, the same LMIs exactly; see
//!    [`lmi::Coordinates`]): near the optimum R and S grow to 1e6 in some directions, and in
//!    the plant's coordinates the solver then calls feasible levels infeasible. There R̃, S̃
//!    are bounded relative to the last centre, not by β, so the narrowing decides the LMIs
//!    with R and S free, as `hinfgs`'s γ_opt is defined; β serves the minimisation and
//!    step 3.
//! 3. **Centring**: at γ = γ_lmi (1 + backoff), maximise the margin t in the plant's
//!    coordinates, so that the controllers are built from an interior point of moderate size.
//! 4. **Vertex controllers** from R, S through the common closed-loop Lyapunov matrix X_cl
//!    ([`reconstruct`]).
//! 5. **Certificate**, on the user's vertex plants: each closed loop stable, its H∞ norm by
//!    the level-set method at most γ (1 + 1e-6), the bounded-real Riccati equation solvable
//!    at γ (1 + 1e-6), the bounded-real LMI with the common X_cl negative definite (the
//!    quadratic-performance guarantee for the whole polytope), and closed loops of blended
//!    plants with blended controllers at random interior points stable. If any of this
//!    fails, the back-off is doubled (up to `max_raises` times); nothing uncertified is
//!    returned.

mod balance;
pub mod lmi;
pub mod reconstruct;

use faer::Mat;
use lti::interconnect::{Partition, lft_lower};
use lti::{HinfNormOptions, StateSpace};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use thiserror::Error;

use crate::hinf::normalize::{Normalized, normalize};
use crate::hinf::{HinfError, HinfOptions};
use crate::sdp::{Problem, SdpReport, SdpStatus};
use lmi::{Coordinates, Gamma, Variables};

/// Errors of polytopic synthesis.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LpvError {
    /// Fewer than one vertex, or vertices of different sizes.
    #[error("polytope: {detail}")]
    Polytope {
        /// What is wrong.
        detail: String,
    },
    /// A matrix that must be the same at every vertex differs.
    #[error(
        "{matrix} differs between vertex 0 and vertex {vertex} (largest difference {difference:.3e}): B2, C2, D12, D21 must not depend on the scheduling parameters, as hinfgs requires; filter the control input or the measurement so that the dependence moves into A, B1, C1, D11"
    )]
    VertexDependent {
        /// `"B2"`, `"C2"`, `"D12"`, `"D21"`.
        matrix: &'static str,
        /// The first vertex where it differs.
        vertex: usize,
        /// max |M_vertex − M_0|.
        difference: f64,
    },
    /// D22 ≠ 0.
    #[error(
        "D22 is not zero at vertex {vertex} (largest entry {largest:.3e}): polytopic synthesis needs D22 = 0, as hinfgs; move the feedthrough into the plant's states"
    )]
    D22 {
        /// The vertex.
        vertex: usize,
        /// max |D22|.
        largest: f64,
    },
    /// An option is out of range.
    #[error("option {name} = {value} is invalid: {why}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        why: &'static str,
    },
    /// The H∞ core failed on a vertex (assumptions, normalisation).
    #[error("vertex {vertex}: {source}")]
    Vertex {
        /// The vertex.
        vertex: usize,
        /// What failed.
        source: HinfError,
    },
    /// The γ LMI problem has no solution.
    #[error(
        "the vertex LMIs have no common solution R, S (solver status {status:?} after {iterations} iterations, performance scale γ₀ = {gamma_scale:.3e}{bound_note}): {hint}"
    )]
    Infeasible {
        /// Solver status.
        status: SdpStatus,
        /// Iterations.
        iterations: u32,
        /// The scale γ₀ the LMIs were solved with.
        gamma_scale: f64,
        /// Whether any vertex gave a Riccati γ_opt.
        bound_note: &'static str,
        /// What to try.
        hint: &'static str,
    },
    /// The SDP layer failed.
    #[error("SDP: {0}")]
    Sdp(String),
    /// A vertex controller could not be built.
    #[error("vertex controller: {detail}")]
    Reconstruction {
        /// Why.
        detail: String,
    },
    /// No set of controllers passed its certificate.
    #[error(
        "no set of vertex controllers passed its certificate (γ_lmi = {gamma_lmi:.6e}; last try at γ = {gamma:.6e}: {reason}); a larger gamma_backoff may help"
    )]
    Certificate {
        /// The LMI optimum.
        gamma_lmi: f64,
        /// Last γ tried.
        gamma: f64,
        /// Why.
        reason: String,
    },
    /// Synthesis failed in the balanced coordinates and in the plant's own.
    #[error("in balanced state coordinates: {balanced}; in the plant's own coordinates: {unbalanced}")]
    BothCoordinates {
        /// The failure with balancing.
        balanced: Box<LpvError>,
        /// The failure without.
        unbalanced: Box<LpvError>,
    },
    /// A numerical routine failed.
    #[error("numerical failure: {what}")]
    Numerical {
        /// What failed.
        what: String,
    },
}

pub use formats::LpvOptions;

/// A polytopic generalized plant: vertex plants with one partition.
#[derive(Debug, Clone)]
pub struct PolytopicPlant {
    /// The vertex plants Π_k, each `[A B1 B2; C1 D11 D12; C2 D21 D22]`.
    pub vertices: Vec<StateSpace>,
    /// Number of measurements (the last outputs).
    pub nmeas: usize,
    /// Number of controls (the last inputs).
    pub ncon: usize,
}

impl PolytopicPlant {
    /// The polytope of `vertices`, in the partition of the first (checked against the others
    /// by the synthesis).
    pub fn of(vertices: &[lti::Partitioned]) -> Self {
        Self {
            vertices: vertices.iter().map(|p| p.sys().clone()).collect(),
            nmeas: vertices.first().map_or(0, lti::Partitioned::nmeas),
            ncon: vertices.first().map_or(0, lti::Partitioned::ncon),
        }
    }
}

pub use formats::{PolytopicCertificate, VertexCertificate};

/// A certified set of vertex controllers.
#[derive(Debug, Clone)]
pub struct PolytopicDesign {
    /// K_k for each vertex Π_k, in the user's signals, one state basis for all.
    pub controllers: Vec<StateSpace>,
    /// The delivered γ.
    pub gamma: f64,
    /// The certificate.
    pub certificate: PolytopicCertificate,
}

/// The plant's vertices partitioned and checked (dimensions, vertex-independence, D22 = 0).
fn partitions(plant: &PolytopicPlant) -> Result<Vec<Partition>, LpvError> {
    let first = plant.vertices.first().ok_or_else(|| LpvError::Polytope {
        detail: "no vertices given".into(),
    })?;
    let shape = |p: &StateSpace| (p.nstates(), p.ninputs(), p.noutputs());
    if let Some((k, p)) = plant
        .vertices
        .iter()
        .enumerate()
        .find(|(_, p)| shape(p) != shape(first))
    {
        return Err(LpvError::Polytope {
            detail: format!(
                "vertex {k} has (states, inputs, outputs) = {:?}, vertex 0 has {:?}",
                shape(p),
                shape(first)
            ),
        });
    }
    let parts = plant
        .vertices
        .iter()
        .map(|p| {
            Partition::of(p, plant.nmeas, plant.ncon).map_err(|e| LpvError::Polytope {
                detail: e.to_string(),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let diff = |a: &Mat<f64>, b: &Mat<f64>| {
        let mut d = 0.0_f64;
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                d = d.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        d
    };
    let size = |a: &Mat<f64>| diff(a, &Mat::zeros(a.nrows(), a.ncols()));
    for (k, p) in parts.iter().enumerate() {
        let d22 = size(&p.d22);
        if d22 > 0.0 {
            return Err(LpvError::D22 {
                vertex: k,
                largest: d22,
            });
        }
        let pairs: [(&'static str, &Mat<f64>, &Mat<f64>); 4] = [
            ("B2", &p.b2, &parts[0].b2),
            ("C2", &p.c2, &parts[0].c2),
            ("D12", &p.d12, &parts[0].d12),
            ("D21", &p.d21, &parts[0].d21),
        ];
        for (name, m, m0) in pairs {
            let d = diff(m, m0);
            if d > 1e-12 * size(m0).max(f64::MIN_POSITIVE) {
                return Err(LpvError::VertexDependent {
                    matrix: name,
                    vertex: k,
                    difference: d,
                });
            }
        }
    }
    Ok(parts)
}

fn validate(o: &LpvOptions) -> Result<(), LpvError> {
    let check = |name: &'static str, value: f64, ok: bool, why: &'static str| {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(LpvError::BadOption { name, value, why })
        }
    };
    if let Some(g) = o.gamma_scale {
        check("gamma_scale", g, g > 0.0, "must be positive and finite")?;
    }
    check(
        "gamma_backoff",
        o.gamma_backoff,
        o.gamma_backoff > 0.0 && o.gamma_backoff < 10.0,
        "must be in (0, 10)",
    )?;
    check(
        "gamma_rel_tol",
        o.gamma_rel_tol,
        o.gamma_rel_tol >= 1e-12 && o.gamma_rel_tol < 0.1,
        "must be in [1e-12, 0.1)",
    )?;
    check(
        "trace_weight",
        o.trace_weight,
        o.trace_weight >= 0.0,
        "must be ≥ 0",
    )?;
    check(
        "variable_bound",
        o.variable_bound,
        o.variable_bound > 1.0,
        "must be > 1",
    )?;
    check(
        "controller_bound",
        o.controller_bound,
        o.controller_bound > 0.0,
        "must be > 0",
    )?;
    check(
        "max_raises",
        f64::from(o.max_raises),
        o.max_raises <= 20,
        "must be at most 20",
    )?;
    check(
        "sdp.tolerance",
        o.sdp.tolerance,
        o.sdp.tolerance > 0.0 && o.sdp.tolerance < 1e-3,
        "must be in (0, 1e-3)",
    )
}

/// The normalised plant with the performance channels scaled by γ₀ (step 1): w and z are
/// divided by √γ₀, then u and y rescaled by √γ₀ so that D12 = [0; I] and D21 = [0 I] again.
/// The closed loop of the scaled plant with K′ is that of the normalised plant with
/// K = γ₀ K′, divided by γ₀.
fn scaled(n: &Normalized, gamma_scale: f64) -> Partition {
    let mut p = n.plant.clone();
    let root = gamma_scale.sqrt();
    p.b1 = &p.b1 * faer::Scale(1.0 / root);
    p.c1 = &p.c1 * faer::Scale(1.0 / root);
    p.b2 = &p.b2 * faer::Scale(root);
    p.c2 = &p.c2 * faer::Scale(root);
    p.d11 = &p.d11 * faer::Scale(1.0 / gamma_scale);
    p
}

/// K = γ₀ K′ (see [`scaled`]) in the user's signals.
fn unscaled_controller(k: &StateSpace, n: &Normalized, gamma_scale: f64) -> Result<StateSpace, String> {
    let root = gamma_scale.sqrt();
    let k = StateSpace::new(
        k.a().clone(),
        k.b() * faer::Scale(root),
        k.c() * faer::Scale(root),
        k.d() * faer::Scale(gamma_scale),
    )
    .map_err(|e| e.to_string())?;
    crate::hinf::central::to_user_coordinates(&k, n).map_err(|e| e.to_string())
}

/// Synthesises certified vertex controllers for a polytopic plant (like `hinfgs(pdP, r)`).
/// With `balance_states`, the balanced coordinates are tried first and, if they fail, the
/// plant's own (balancing helps on unequal X∞, Y∞ and can hurt when one is singular).
pub fn synthesize_polytopic(
    plant: &PolytopicPlant,
    options: &LpvOptions,
) -> Result<PolytopicDesign, LpvError> {
    synthesize_polytopic_reporting(plant, options, &|_| {})
}

/// [`synthesize_polytopic`], telling `progress` which step it is in (for a progress display).
pub fn synthesize_polytopic_reporting(
    plant: &PolytopicPlant,
    options: &LpvOptions,
    progress: Progress<'_>,
) -> Result<PolytopicDesign, LpvError> {
    validate(options)?;
    // Bad input is reported once, before any solve.
    partitions(plant)?;
    match synthesize_in_coordinates(plant, options, options.balance_states, progress) {
        Err(first) if options.balance_states => {
            progress("balanced coordinates failed; again in the plant's own");
            synthesize_in_coordinates(plant, options, false, progress).map_err(|second| {
                if second.to_string() == first.to_string() {
                    first
                } else {
                    LpvError::BothCoordinates {
                        balanced: Box::new(first),
                        unbalanced: Box::new(second),
                    }
                }
            })
        }
        result => result,
    }
}

/// Receives a short description of each step of a long synthesis.
pub type Progress<'a> = &'a (dyn Fn(&str) + Sync);

fn synthesize_in_coordinates(
    plant: &PolytopicPlant,
    options: &LpvOptions,
    balance_states: bool,
    progress: Progress<'_>,
) -> Result<PolytopicDesign, LpvError> {
    progress(&format!("Riccati γ_opt of {} vertices", plant.vertices.len()));
    let parts = partitions(plant)?;
    let normalized = parts
        .iter()
        .enumerate()
        .map(|(k, p)| normalize(p).map_err(|source| LpvError::Vertex { vertex: k, source }))
        .collect::<Result<Vec<_>, _>>()?;
    // Each vertex's Riccati γ_opt is a lower bound of the polytopic γ and sets the scale. A
    // vertex where the Riccati route fails (NaN) only loses its bound: the LMIs decide.
    let vertex_gamma_opt: Vec<f64> = plant
        .vertices
        .par_iter()
        .map(|p| {
            crate::hinf::synthesize(p, plant.nmeas, plant.ncon, &HinfOptions::default())
                .map_or(f64::NAN, |d| d.gamma_opt)
        })
        .collect();
    let gamma_vertex_max = vertex_gamma_opt
        .iter()
        .copied()
        .filter(|g| g.is_finite())
        .fold(0.0_f64, f64::max);
    let gamma_scale = match options.gamma_scale {
        Some(g) => g,
        None if gamma_vertex_max > 0.0 => gamma_vertex_max,
        None => 1.0,
    };
    let mut scaled_parts: Vec<Partition> = normalized.iter().map(|n| scaled(n, gamma_scale)).collect();
    if balance_states {
        scaled_parts = balanced(&scaled_parts, &vertex_gamma_opt, gamma_scale);
    }
    let n = parts[0].a.nrows();

    // Step 2: the γ problem.
    progress(&format!("γ LMI problem: {} LMIs", 2 * parts.len() + 1));
    let mut problem = Problem::new();
    let vars = Variables {
        r: problem.sym(n),
        s: problem.sym(n),
        gamma: Gamma::Variable(problem.scalar()),
        margin: None,
    };
    let Gamma::Variable(g) = vars.gamma else {
        unreachable!("γ was just made a variable")
    };
    let plain = Coordinates::identity();
    for (k, p) in scaled_parts.iter().enumerate() {
        lmi::add_vertex_lmis(&mut problem, k, p, &plain, &vars)?;
    }
    lmi::add_coupling_lmi(&mut problem, n, &plain, &vars)?;
    let lmi_count = problem.lmi_count();
    lmi::add_bound(&mut problem, "R", vars.r, options.variable_bound)?;
    lmi::add_bound(&mut problem, "S", vars.s, options.variable_bound)?;
    problem.minimize_scalar(g, 1.0);
    problem.minimize_trace(vars.r, options.trace_weight);
    problem.minimize_trace(vars.s, options.trace_weight);
    let solved = problem
        .solve(&options.sdp)
        .map_err(|e| LpvError::Sdp(e.to_string()))?;
    let infeasible = |status: SdpStatus, iterations: u32| LpvError::Infeasible {
        status,
        iterations,
        gamma_scale,
        bound_note: if gamma_vertex_max > 0.0 {
            ""
        } else {
            "; no vertex gave a Riccati γ_opt, so γ₀ is not a bound"
        },
        hint: match status {
            SdpStatus::Infeasible => {
                "no single quadratic Lyapunov function covers the polytope; make it smaller (fewer scheduling parameters or a smaller PSM box margin, or vertices closer together) or relax the weights"
            }
            SdpStatus::IterationLimit => "raise lpv.sdp.max_iter",
            _ => {
                "the solver failed numerically; the weights are likely too far apart for double precision (see `inspect DESIGN.ron`), or set lpv.gamma_scale near the expected γ"
            }
        },
    };
    if !solved.report.status.is_solved() {
        return Err(infeasible(solved.report.status, solved.report.iterations));
    }
    // The minimised γ is feasible only to the solver's accuracy: confirm it (or the smallest
    // feasible level above it) by the centring test, then narrow down towards the vertex bound.
    // The vertex bound in scaled units (1 unless lpv.gamma_scale sets another γ₀): no level
    // below it is feasible, so confirmation starts no lower than just above it.
    let vertex_bound =
        (options.vertex_lower_bound && gamma_vertex_max > 0.0).then(|| gamma_vertex_max / gamma_scale);
    let mut gamma_lmi_scaled = match vertex_bound {
        Some(lower) => solved.scalar(g).max(lower * (1.0 + options.gamma_rel_tol)),
        None => solved.scalar(g),
    };
    let first_level = gamma_lmi_scaled;
    let mut confirm = 0;
    let confirmed = loop {
        let c = centre(&scaled_parts, gamma_lmi_scaled, &plain, options)?;
        if c.margin > MARGIN_FLOOR {
            break c;
        }
        confirm += 1;
        if confirm > 20 {
            return Err(LpvError::Numerical {
                what: format!(
                    "γ = {:.6e} (the minimised γ {:.6e}, or just above the vertex bound) could not be confirmed strictly feasible, nor 20 levels above it; tighten lpv.sdp.tolerance or raise lpv.sdp.max_iter",
                    first_level * gamma_scale,
                    solved.scalar(g) * gamma_scale
                ),
            });
        }
        gamma_lmi_scaled *= 1.0 + options.gamma_rel_tol * f64::from(1u32 << confirm.min(20));
    };
    // Narrowing from the vertex bound, or from a level the LMI tests call infeasible.
    progress("narrowing γ by centring tests");
    let mut narrowing = Narrowing::new(&scaled_parts, confirmed, gamma_scale, options);
    let (lower_scaled, upper_scaled) = match vertex_bound {
        Some(lower) => (lower, gamma_lmi_scaled),
        None => narrowing.lower_end(gamma_lmi_scaled)?,
    };
    if upper_scaled > lower_scaled {
        gamma_lmi_scaled = narrowing.bisect(lower_scaled, upper_scaled)?;
    }
    let gamma_lmi = gamma_lmi_scaled * gamma_scale;

    let mut last = String::new();
    let mut gamma = gamma_lmi;
    for raise in 0..=options.max_raises {
        let factor = 1.0 + options.gamma_backoff * f64::from(1u32 << raise);
        gamma = gamma_lmi * factor;
        progress(&format!("vertex controllers and certificates at γ = {gamma:.4e}"));
        match deliver(
            plant,
            &normalized,
            &scaled_parts,
            gamma_lmi_scaled * factor,
            gamma_scale,
            options,
        ) {
            Ok((controllers, centring_problem, lyapunov_condition, vertices, interior)) => {
                let vertices = vertices
                    .into_iter()
                    .zip(&vertex_gamma_opt)
                    .map(|(mut v, &g)| {
                        v.vertex_gamma_opt = g;
                        v
                    })
                    .collect();
                return Ok(PolytopicDesign {
                    controllers,
                    gamma,
                    certificate: PolytopicCertificate {
                        gamma,
                        gamma_lmi,
                        gamma_vertex_max,
                        gamma_scale,
                        lmi_count,
                        gamma_problem: solved.report,
                        centring_problem,
                        lyapunov_condition,
                        vertices,
                        interior_points: options.interior_points,
                        interior_max_abscissa: interior.0,
                        interior_max_lyapunov_eigenvalue: interior.1,
                    },
                });
            }
            Err(reason) => last = reason,
        }
    }
    Err(LpvError::Certificate {
        gamma_lmi,
        gamma,
        reason: last,
    })
}

/// Smallest centring margin (scaled problem) that counts as strict feasibility.
const MARGIN_FLOOR: f64 = 1e-9;

/// R, S at the centre of the feasible set at one level, and the margin t.
struct Centred {
    /// R in the plant's coordinates.
    r: Mat<f64>,
    /// S in the plant's coordinates.
    s: Mat<f64>,
    /// The centre in the coordinates it was found in.
    recentred: Option<Coordinates>,
    margin: f64,
    report: SdpReport,
}

/// Maximises the margin t with which every LMI, posed in `coordinates`, holds at a fixed
/// scaled γ (t ≤ 1; R̃, S̃ bounded): the point furthest inside the feasible set, and a
/// feasibility test (t > 0). R and S are returned in the plant's coordinates.
fn centre(
    scaled_parts: &[Partition],
    gamma_scaled: f64,
    coordinates: &Coordinates,
    options: &LpvOptions,
) -> Result<Centred, LpvError> {
    let n = scaled_parts[0].a.nrows();
    let mut problem = Problem::new();
    let t = problem.scalar();
    let vars = Variables {
        r: problem.sym(n),
        s: problem.sym(n),
        gamma: Gamma::Fixed(gamma_scaled),
        margin: Some(t),
    };
    for (k, p) in scaled_parts.iter().enumerate() {
        lmi::add_vertex_lmis(&mut problem, k, p, coordinates, &vars)?;
    }
    lmi::add_coupling_lmi(&mut problem, n, coordinates, &vars)?;
    let bound = if coordinates.is_identity() {
        options.variable_bound
    } else {
        COORDINATE_BOUND
    };
    lmi::add_bound(&mut problem, "R", vars.r, bound)?;
    lmi::add_bound(&mut problem, "S", vars.s, bound)?;
    problem.upper_bound(t, 1.0);
    problem.minimize_scalar(t, -1.0);
    problem.minimize_trace(vars.r, options.trace_weight);
    problem.minimize_trace(vars.s, options.trace_weight);
    let solved = problem
        .solve(&options.sdp)
        .map_err(|e| LpvError::Sdp(e.to_string()))?;
    // The margin actually achieved: the smallest eigenvalue over the LMIs without t.
    let stated = solved.scalar(t);
    let actual = solved
        .report
        .lmis
        .iter()
        .take(problem.lmi_count() - 2)
        .map(|l| l.min_eigenvalue + stated)
        .fold(f64::INFINITY, f64::min);
    let (r_tilde, s_tilde) = (solved.sym(vars.r), solved.sym(vars.s));
    let recentred = coordinates.recentred(&r_tilde, &s_tilde);
    let (r, s) = coordinates.original(r_tilde, s_tilde);
    Ok(Centred {
        r,
        s,
        recentred,
        margin: if solved.report.status.is_solved() {
            actual
        } else {
            f64::NAN
        },
        report: solved.report,
    })
}

/// β of R̃, S̃ ⪯ β I in the coordinates of an earlier centre (where that centre is
/// R̃ = S̃ = I): each narrowing step may grow R and S a hundredfold along any direction. The
/// solver failed numerically with 1e4 and 1e8 on the paper's MB-PD/H∞ plant.
const COORDINATE_BOUND: f64 = 1e2;

/// Relative step below the minimised γ where the LMI-only narrowing looks for an
/// infeasible level.
const LOWER_STEP: f64 = 1e-2;

/// Feasibility tests of γ levels by centring, each posed in the [`Coordinates`] of the last
/// feasible centre.
///
/// Near the optimum R and S grow large in some directions (entries of 1e6 beside margins
/// of 1e-6 on the paper's MB-PD/H∞ plant), beyond what the solver resolves in the plant's
/// coordinates: it then calls feasible levels infeasible. In the coordinates of the last
/// feasible centre that centre is R̃ = S̃ = I: the same LMIs, exactly, with well-scaled data.
/// A level counts as infeasible only when it fails in those coordinates and in the plant's
/// own.
struct Narrowing<'a> {
    scaled_parts: &'a [Partition],
    /// γ₀, for messages in the user's units.
    gamma_scale: f64,
    options: &'a LpvOptions,
    around: Option<Coordinates>,
}

impl<'a> Narrowing<'a> {
    fn new(
        scaled_parts: &'a [Partition],
        feasible: Centred,
        gamma_scale: f64,
        options: &'a LpvOptions,
    ) -> Self {
        Self {
            scaled_parts,
            gamma_scale,
            options,
            around: feasible.recentred,
        }
    }

    /// Whether the LMIs hold strictly at the scaled level γ (margin above [`MARGIN_FLOOR`]).
    fn feasible(&mut self, gamma_scaled: f64) -> Result<bool, LpvError> {
        let plain = Coordinates::identity();
        let mut test = centre(
            self.scaled_parts,
            gamma_scaled,
            self.around.as_ref().unwrap_or(&plain),
            self.options,
        )?;
        if !(test.margin > MARGIN_FLOOR) && self.around.is_some() {
            test = centre(self.scaled_parts, gamma_scaled, &plain, self.options)?;
        }
        let feasible = test.margin > MARGIN_FLOOR;
        if feasible && test.recentred.is_some() {
            self.around = test.recentred;
        }
        Ok(feasible)
    }

    /// A level below `upper` (feasible) that the tests call infeasible, from LMI tests alone:
    /// LOWER_STEP below it, then down by halves. Returns (lower, upper), upper lowered to
    /// any level found feasible on the way.
    fn lower_end(&mut self, upper: f64) -> Result<(f64, f64), LpvError> {
        let mut hi = upper;
        let mut lo = upper * (1.0 - LOWER_STEP);
        for _ in 0..20 {
            if !self.feasible(lo)? {
                return Ok((lo, hi));
            }
            hi = lo;
            lo *= 0.5;
        }
        Err(LpvError::Numerical {
            what: format!(
                "the centring test calls every γ feasible down to {:.3e}, far below the confirmed γ {:.6e}: the LMI problem is badly posed; set lpv.gamma_scale near the expected γ",
                hi * self.gamma_scale,
                upper * self.gamma_scale
            ),
        })
    }

    /// Narrows [lower, upper] (scaled γ, upper feasible) by bisection until
    /// upper/lower − 1 ≤ rel_tol: the γ minimisation alone stops early on near-singular R, S.
    fn bisect(&mut self, lower: f64, upper: f64) -> Result<f64, LpvError> {
        let (mut lo, mut hi) = (lower, upper);
        while hi / lo - 1.0 > self.options.gamma_rel_tol {
            let mid = 0.5 * (lo + hi);
            if self.feasible(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(hi)
    }
}

/// The scaled vertex plants in the coordinates of [`balance`], from the Riccati solutions of
/// the vertex with the largest γ_opt at 1.05 times its γ_opt; unchanged when those fail.
fn balanced(scaled_parts: &[Partition], vertex_gamma_opt: &[f64], gamma_scale: f64) -> Vec<Partition> {
    let (reference, gamma) = vertex_gamma_opt
        .iter()
        .enumerate()
        .fold((0, 0.0), |best, (k, &g)| if g > best.1 { (k, g) } else { best });
    let level = 1.05 * gamma / gamma_scale;
    let transform = crate::hinf::riccati_pair(&scaled_parts[reference], level)
        .ok()
        .and_then(|pair| balance::balancing_transform(&pair.x.x, &pair.y.x));
    match transform {
        Some((t, t_inv)) => scaled_parts
            .iter()
            .map(|p| balance::transform(p, &t, &t_inv))
            .collect(),
        None => scaled_parts.to_vec(),
    }
}

type Delivered = (
    Vec<StateSpace>,
    SdpReport,
    f64,
    Vec<VertexCertificate>,
    (f64, f64),
);

/// Steps 3–5 at one scaled level γ_s (the user's γ is γ_s γ₀).
fn deliver(
    plant: &PolytopicPlant,
    normalized: &[Normalized],
    scaled_parts: &[Partition],
    gamma_scaled: f64,
    gamma_scale: f64,
    options: &LpvOptions,
) -> Result<Delivered, String> {
    let gamma = gamma_scaled * gamma_scale;
    // Step 3: centring.
    let text = |e: LpvError| e.to_string();
    let centred = centre(scaled_parts, gamma_scaled, &Coordinates::identity(), options).map_err(text)?;
    if !(centred.margin > MARGIN_FLOOR) {
        return Err(format!(
            "centring at γ = {gamma:.6e} found no strictly feasible point (margin {:.3e}, solver {:?})",
            centred.margin, centred.report.status
        ));
    }
    let (r, s) = (&centred.r, &centred.s);
    // Step 4: X_cl and the vertex controllers.
    let lyapunov = reconstruct::closed_loop_lyapunov(r, s).map_err(text)?;
    let x_cl = &lyapunov.x_cl;
    let x_eig = lti::linalg::symmetric_eigenvalues(x_cl.as_ref()).map_err(|e| e.to_string())?;
    let (x_min, x_max) = (x_eig[0], x_eig[x_eig.len() - 1]);
    if !(x_min > 0.0) {
        return Err(format!("X_cl is not positive definite (λ_min = {x_min:.3e})"));
    }
    let scaled_controllers = scaled_parts
        .par_iter()
        .enumerate()
        .map(|(k, p)| {
            {
                // Â contains S A R: the bound on the new variables grows with R and S.
                let bound = options.controller_bound
                    * (1.0 + lti::linalg::norm_fro(r.as_ref()))
                    * (1.0 + lti::linalg::norm_fro(s.as_ref()));
                reconstruct::vertex_controller(p, r, s, &lyapunov, gamma_scaled, bound, &options.sdp)
            }
            .map_err(|e| format!("vertex {k}: {e}"))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let controllers = scaled_controllers
        .iter()
        .zip(normalized)
        .map(|(k, nz)| unscaled_controller(&k.controller, nz, gamma_scale))
        .collect::<Result<Vec<_>, String>>()?;
    // Step 5: certificates.
    let vertices = plant
        .vertices
        .par_iter()
        .enumerate()
        .map(|(k, p)| {
            certify_vertex(
                p,
                plant.nmeas,
                plant.ncon,
                &controllers[k],
                &scaled_parts[k],
                &scaled_controllers[k].controller,
                x_cl,
                gamma,
                gamma_scaled,
            )
            .map_err(|e| format!("vertex {k}: {e}"))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let interior = check_interior(
        plant,
        &controllers,
        scaled_parts,
        &scaled_controllers,
        x_cl,
        gamma_scaled,
        options,
    )?;
    Ok((controllers, centred.report, x_max / x_min, vertices, interior))
}

#[allow(clippy::too_many_arguments)]
fn certify_vertex(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    scaled_part: &Partition,
    scaled_controller: &StateSpace,
    x_cl: &Mat<f64>,
    gamma: f64,
    gamma_scaled: f64,
) -> Result<VertexCertificate, String> {
    let crate::hinf::ClosedLoopCheck {
        abscissa,
        norm,
        ratio,
        brl,
        ..
    } = crate::hinf::check_closed_loop(plant, nmeas, ncon, controller, gamma, HinfNormOptions::default())?;
    let common = reconstruct::bounded_real_margin(scaled_part, scaled_controller, x_cl, gamma_scaled)
        .map_err(|e| e.to_string())?;
    if !(common.min_eigenvalue > 0.0) {
        return Err(format!(
            "the bounded-real LMI with the common X_cl fails (largest eigenvalue {:.3e}): no quadratic performance guarantee",
            -common.min_eigenvalue
        ));
    }
    Ok(VertexCertificate {
        closed_loop_abscissa: abscissa,
        closed_loop_hinf_norm: norm.value,
        peak_frequency: norm.peak_frequency,
        norm_over_gamma: ratio,
        bounded_real_residual: brl.residual,
        common_lyapunov: common,
        vertex_gamma_opt: f64::NAN,
    })
}

/// Σ a_k M_k.
fn blend(weights: &[f64], mats: &[&Mat<f64>]) -> Mat<f64> {
    let mut out = Mat::zeros(mats[0].nrows(), mats[0].ncols());
    for (w, m) in weights.iter().zip(mats) {
        out += *m * faer::Scale(*w);
    }
    out
}

fn blend_system(weights: &[f64], systems: &[&StateSpace]) -> Result<StateSpace, String> {
    let pick =
        |f: fn(&StateSpace) -> &Mat<f64>| blend(weights, &systems.iter().map(|s| f(s)).collect::<Vec<_>>());
    StateSpace::new(
        pick(StateSpace::a),
        pick(StateSpace::b),
        pick(StateSpace::c),
        pick(StateSpace::d),
    )
    .map_err(|e| e.to_string())
}

/// Closed loops of blended plants with blended controllers at seeded random interior points
/// (only when the vertices form a box, 2^m of them): (max abscissa, max eigenvalue of the
/// bounded-real LMI with X_cl).
#[allow(clippy::too_many_arguments)]
fn check_interior(
    plant: &PolytopicPlant,
    controllers: &[StateSpace],
    scaled_parts: &[Partition],
    scaled_controllers: &[reconstruct::VertexController],
    x_cl: &Mat<f64>,
    gamma_scaled: f64,
    options: &LpvOptions,
) -> Result<(f64, f64), String> {
    let count = plant.vertices.len();
    if !count.is_power_of_two() || options.interior_points == 0 {
        return Ok((f64::NAN, f64::NAN));
    }
    let m = count.trailing_zeros() as usize;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x1b5);
    let mut worst = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    let vertex_refs: Vec<&StateSpace> = plant.vertices.iter().collect();
    let controller_refs: Vec<&StateSpace> = controllers.iter().collect();
    let scaled_refs: Vec<&StateSpace> = scaled_controllers.iter().map(|v| &v.controller).collect();
    for _ in 0..options.interior_points {
        let t: Vec<f64> = (0..m).map(|_| rng.random::<f64>()).collect();
        let a = lti::polytope::multilinear_coordinates(&t);
        let p = blend_system(&a, &vertex_refs)?;
        let k = blend_system(&a, &controller_refs)?;
        let closed = lft_lower(&p, &k, plant.nmeas, plant.ncon).map_err(|e| e.to_string())?;
        let abscissa = closed.spectral_abscissa().map_err(|e| e.to_string())?;
        if !(abscissa < 0.0) {
            return Err(format!(
                "the blended closed loop at interior point t = {t:?} is not stable (abscissa {abscissa:.3e})"
            ));
        }
        let scaled_plant = {
            let mut sp = scaled_parts[0].clone();
            sp.a = blend(&a, &scaled_parts.iter().map(|p| &p.a).collect::<Vec<_>>());
            sp.b1 = blend(&a, &scaled_parts.iter().map(|p| &p.b1).collect::<Vec<_>>());
            sp.c1 = blend(&a, &scaled_parts.iter().map(|p| &p.c1).collect::<Vec<_>>());
            sp.d11 = blend(&a, &scaled_parts.iter().map(|p| &p.d11).collect::<Vec<_>>());
            sp
        };
        let sk = blend_system(&a, &scaled_refs)?;
        let lyap = reconstruct::bounded_real_margin(&scaled_plant, &sk, x_cl, gamma_scaled)
            .map_err(|e| e.to_string())?;
        worst.0 = worst.0.max(abscissa);
        worst.1 = worst.1.max(-lyap.min_eigenvalue);
    }
    if !(worst.1 < 0.0) {
        return Err(format!(
            "the bounded-real LMI with X_cl fails at an interior point (largest eigenvalue {:.3e})",
            worst.1
        ));
    }
    Ok(worst)
}
