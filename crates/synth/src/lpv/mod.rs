//! Polytopic (gain-scheduled) H∞ synthesis as MATLAB's `hinfgs` does it, with certificates.
//!
//! The plant is given by its 2^l vertex plants Π_k (31)–(33); A, B1, C1, D11 may differ
//! between vertices, B2, C2, D12, D21 must not and D22 must be zero (as `hinfgs` requires:
//! filter the control input or the measurement otherwise).
//!
//! Steps:
//! 1. **Scaling** ([`scaling`]; what makes the paper's badly scaled plants solvable): D12 and D21 are
//!    normalised by SVD to `[0; I]` and `[0 I]` (the maps are common to all vertices since
//!    D12, D21 are); each vertex's Riccati γ_opt is computed ([`crate::hinf`], the Riccati
//!    route only: a vertex where it fails loses its bound, NaN), and their
//!    maximum γ₀ — a lower bound of the polytopic γ — scales the performance channels,
//!    `B1/√γ₀`, `C1/√γ₀`, `D11/γ₀`, so that the LMIs are solved for γ near 1.
//! 2. **γ LMI problem** ([`gamma`]): with the vertex bound γ_b, the centring test (maximise
//!    the margin t with which every LMI holds strictly; t > 0 is feasibility) at γ_b (1 + rel_tol)
//!    comes first: when it holds, that level is γ_lmi (no level below γ_b is feasible) and
//!    nothing is minimised. Otherwise, or without the bound: minimise γ + ε (tr R + tr S)
//!    subject to the 2^(l+1) vertex LMIs and `[R I; I S] ⪰ 0` ([`lmi`]), with R, S ⪯ β I (the
//!    bound `hinfgs` uses too); confirm the minimised γ by the centring test, then narrow it
//!    by bisection on centring tests from γ_b (or, with `vertex_lower_bound: false`, from a
//!    level the tests call infeasible). Each test is posed in the coordinates of the last
//!    feasible centre (R = T_R R̃ T_Rᵀ, S = T_S S̃ T_Sᵀ, the same LMIs exactly; see
//!    [`lmi::Coordinates`]): near the optimum R and S grow to 1e6 in some directions, and in
//!    the plant's coordinates the solver then calls feasible levels infeasible. There R̃, S̃
//!    are bounded relative to the last centre, not by β, so the narrowing decides the LMIs
//!    with R and S free, as `hinfgs`'s γ_opt is defined; β serves the minimisation and
//!    step 3.
//! 3. **Centring** ([`centre`]): at γ = γ_lmi (1 + backoff), maximise the margin t in the plant's
//!    coordinates, so that the controllers are built from an interior point of moderate size.
//!    The centring at γ_b (1 + rel_tol)(1 + backoff) runs beside step 2 (rayon) and is used
//!    when γ_lmi comes out as γ_b (1 + rel_tol), the same problem solved earlier.
//! 4. **Vertex controllers** from R, S through the common closed-loop Lyapunov matrix X_cl
//!    ([`reconstruct`]): at each vertex the central solution of the bounded-real LMI in
//!    closed form ([`central`]), with the SDP as the fallback.
//! 5. **Certificate**, on the user's vertex plants: each closed loop stable, its H∞ norm by
//!    the level-set method at most γ (1 + 1e-6), the bounded-real Riccati equation solvable
//!    at γ (1 + 1e-6), the bounded-real LMI with the common X_cl negative definite (the
//!    quadratic-performance guarantee for the whole polytope), and the same checks for the
//!    closed loops of blended plants with blended controllers at seeded random interior
//!    points of the box ([`interior`]; a point where the norm or the Riccati equation cannot
//!    be computed in double precision is recorded, not failed). If any of this fails (at an
//!    interior point: a proven violation), the back-off is doubled (up to `max_raises`
//!    times); nothing uncertified is returned.

mod balance;
pub(crate) mod central;
pub(crate) mod centre;
mod certificate;
mod error;
pub(crate) mod gamma;
pub mod interior;
pub mod lmi;
mod options;
mod plant;
pub mod reconstruct;
mod scaling;
pub mod timing;

use faer::Mat;
use lti::StateSpace;
use lti::interconnect::Partition;
use rayon::prelude::*;

pub use certificate::{PolytopicCertificate, VertexCertificate};
pub use error::LpvError;
pub use interior::{UndecidedCheck, UndecidedPoint};
pub use options::LpvOptions;
pub use plant::PolytopicPlant;

use centre::{MARGIN_FLOOR, centre};
use interior::{Blends, Interior};
use lmi::Coordinates;
use scaling::Scaling;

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

/// Receives a short description of each step of a long synthesis.
pub type Progress<'a> = &'a (dyn Fn(&str) + Sync);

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
    options::validate(options)?;
    let parts = plant::partitions(plant)?;
    progress(&format!("Riccati γ_opt of {} vertices", plant.vertices.len()));
    let scaling = scaling::scale(plant, &parts, options)?;
    let balanced = if options.balance_states {
        scaling::balanced(&scaling)
    } else {
        None
    };
    match balanced {
        Some(balanced) => {
            synthesize_in_coordinates(plant, &scaling, &balanced, options, progress).or_else(|first| {
                progress("balanced coordinates failed; again in the plant's own");
                synthesize_in_coordinates(plant, &scaling, &scaling.parts, options, progress).map_err(
                    |second| LpvError::BothCoordinates {
                        balanced: Box::new(first),
                        unbalanced: Box::new(second),
                    },
                )
            })
        }
        None => synthesize_in_coordinates(plant, &scaling, &scaling.parts, options, progress),
    }
}

/// Steps 2–5 on the scaled vertex plants `parts` (balanced or not): γ_lmi, then the vertex
/// controllers and their certificate at γ_lmi (1 + back-off), the back-off doubled after each
/// failure.
fn synthesize_in_coordinates(
    plant: &PolytopicPlant,
    scaling: &Scaling,
    parts: &[Partition],
    options: &LpvOptions,
    progress: Progress<'_>,
) -> Result<PolytopicDesign, LpvError> {
    // γ_lmi is the confirmation's start whenever the test there confirms it: the delivery's
    // centring at that level's back-off runs beside the γ search and is used when it applies.
    let start = gamma::confirmation_start(scaling.gamma_scale, scaling.gamma_vertex_max, options);
    let (gamma_lmi, early) = rayon::join(
        || {
            gamma::gamma_lmi(
                parts,
                scaling.gamma_scale,
                scaling.gamma_vertex_max,
                options,
                progress,
            )
        },
        || {
            start.map(|level| {
                (
                    level,
                    centre(
                        parts,
                        backed_off(level, options, 0),
                        &Coordinates::identity(),
                        options,
                    ),
                )
            })
        },
    );
    let gamma_lmi = gamma_lmi?;
    let mut early = early.and_then(|(level, centred)| (level == gamma_lmi.gamma_scaled).then_some(centred));
    let gamma_lmi_user = gamma_lmi.gamma_scaled * scaling.gamma_scale;
    let mut raise = 0;
    loop {
        let gamma_scaled = backed_off(gamma_lmi.gamma_scaled, options, raise);
        let gamma = gamma_scaled * scaling.gamma_scale;
        progress(&format!("vertex controllers and certificates at γ = {gamma:.4e}"));
        match deliver(plant, scaling, parts, gamma_scaled, options, early.take()) {
            Ok(delivered) => return Ok(design(delivered, gamma, gamma_lmi, scaling)),
            Err(_) if raise < options.max_raises => raise += 1,
            Err(source) => {
                return Err(LpvError::Certificate {
                    gamma_lmi: gamma_lmi_user,
                    gamma,
                    source: Box::new(source),
                });
            }
        }
    }
}

/// The scaled level γ_lmi (1 + back-off · 2^raise) of the delivery after `raise` raises.
fn backed_off(gamma_lmi_scaled: f64, options: &LpvOptions, raise: u32) -> f64 {
    gamma_lmi_scaled * (1.0 + options.gamma_backoff * f64::from(1u32 << raise))
}

/// The design delivered at γ with its certificate.
fn design(
    delivered: Delivered,
    gamma: f64,
    gamma_lmi: gamma::GammaLmi,
    scaling: &Scaling,
) -> PolytopicDesign {
    let vertices = delivered
        .vertices
        .into_iter()
        .zip(&scaling.vertex_gamma_opt)
        .map(|(v, &g)| VertexCertificate {
            vertex_gamma_opt: g,
            ..v
        })
        .collect();
    let interior = delivered.interior;
    PolytopicDesign {
        controllers: delivered.controllers,
        gamma,
        certificate: PolytopicCertificate {
            gamma,
            gamma_lmi: gamma_lmi.gamma_scaled * scaling.gamma_scale,
            gamma_vertex_max: scaling.gamma_vertex_max,
            gamma_scale: scaling.gamma_scale,
            lmi_count: gamma_lmi.lmi_count,
            gamma_problem: gamma_lmi.report,
            centring_problem: delivered.centring_problem,
            lyapunov_condition: delivered.lyapunov_condition,
            vertices,
            interior_points: interior.points,
            interior_max_abscissa: interior.max_abscissa,
            interior_max_lyapunov_eigenvalue: interior.max_lyapunov_eigenvalue,
            interior_max_norm_over_gamma: interior.max_norm_over_gamma,
            interior_max_bounded_real_residual: interior.max_bounded_real_residual,
            interior_undecided: interior.undecided,
        },
    }
}

/// Vertex controllers with their certificate at one level (steps 3–5).
struct Delivered {
    /// K_k in the user's signals.
    controllers: Vec<StateSpace>,
    /// The centring problem at this level.
    centring_problem: crate::sdp::SdpReport,
    /// Condition number of X_cl.
    lyapunov_condition: f64,
    /// The vertex certificates (their `vertex_gamma_opt` NaN).
    vertices: Vec<VertexCertificate>,
    /// The interior points.
    interior: Interior,
}

/// Steps 3–5 at one scaled level γ_s (the user's γ is γ_s γ₀); `early`, when given, is the
/// centring at γ_s already solved.
fn deliver(
    plant: &PolytopicPlant,
    scaling: &Scaling,
    parts: &[Partition],
    gamma_scaled: f64,
    options: &LpvOptions,
    early: Option<Result<centre::Centred, LpvError>>,
) -> Result<Delivered, LpvError> {
    let gamma = gamma_scaled * scaling.gamma_scale;
    let centred = match early {
        Some(centred) => centred?,
        None => centre(parts, gamma_scaled, &Coordinates::identity(), options)?,
    };
    if !(centred.margin > MARGIN_FLOOR) {
        return Err(LpvError::NotCentred {
            gamma,
            margin: centred.margin,
            status: centred.report.status,
        });
    }
    let (r, s) = (&centred.r, &centred.s);
    let lyapunov = reconstruct::closed_loop_lyapunov(r, s)?;
    let x_cl = &lyapunov.x_cl;
    let (x_min, x_max) = extreme_eigenvalues(x_cl)?;
    if !(x_min > 0.0) {
        return Err(LpvError::LyapunovIndefinite {
            min_eigenvalue: x_min,
        });
    }
    // Â contains S A R: the bound on the new variables grows with R and S.
    let bound = options.controller_bound
        * (1.0 + lti::linalg::norm_fro(r.as_ref()))
        * (1.0 + lti::linalg::norm_fro(s.as_ref()));
    let scaled_controllers = parts
        .par_iter()
        .enumerate()
        .map(|(vertex, p)| {
            reconstruct::vertex_controller(p, r, s, &lyapunov, gamma_scaled, bound, &options.sdp).map_err(
                |source| LpvError::AtVertex {
                    vertex,
                    source: Box::new(source),
                },
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let controllers = scaled_controllers
        .iter()
        .zip(&scaling.normalized)
        .enumerate()
        .map(|(vertex, (k, nz))| scaling::unscaled_controller(vertex, &k.controller, nz, scaling.gamma_scale))
        .collect::<Result<Vec<_>, _>>()?;
    let vertices = plant
        .vertices
        .par_iter()
        .enumerate()
        .map(|(k, p)| {
            certificate::certify_vertex(
                k,
                p,
                plant.nmeas,
                plant.ncon,
                &controllers[k],
                &parts[k],
                &scaled_controllers[k].controller,
                x_cl,
                gamma,
                gamma_scaled,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let blends = Blends {
        plant,
        controllers: &controllers,
        scaled_parts: parts,
        scaled_controllers: &scaled_controllers,
        x_cl,
    };
    let interior = interior::check_interior(&blends, options.interior_points, gamma, gamma_scaled)?;
    Ok(Delivered {
        controllers,
        centring_problem: centred.report,
        lyapunov_condition: x_max / x_min,
        vertices,
        interior,
    })
}

/// The smallest and largest eigenvalues of a symmetric matrix.
fn extreme_eigenvalues(m: &Mat<f64>) -> Result<(f64, f64), LpvError> {
    let eig = lti::linalg::symmetric_eigenvalues(m.as_ref()).map_err(|source| LpvError::Linalg {
        what: "eigenvalues of X_cl",
        source,
    })?;
    Ok((eig[0], eig[eig.len() - 1]))
}
