//! Step 1, scaling: the plants normalised, each vertex's Riccati γ_opt, the performance
//! channels scaled by γ₀, optionally the states balanced; and the way back from the scaled
//! controllers to the user's.

use lti::StateSpace;
use lti::interconnect::Partition;
use rayon::prelude::*;

use super::{LpvError, LpvOptions, PolytopicPlant, balance};
use crate::hinf::normalize::{Normalized, normalize};
use crate::hinf::{HinfMethod, HinfOptions};

/// The level, relative to the largest vertex γ_opt, of the Riccati solutions whose X∞, Y∞
/// define the balancing transform (a little above γ_opt, where both exist and are moderate).
const BALANCING_LEVEL: f64 = 1.05;

/// Step 1: the normalised vertex plants, each vertex's Riccati γ_opt, the scale γ₀ and the
/// scaled vertex plants (in the plant's own state coordinates).
pub(super) struct Scaling {
    /// The normalised vertex plants (D12 = [0; I], D21 = [0 I]).
    pub normalized: Vec<Normalized>,
    /// Riccati γ_opt of each vertex alone (NaN where the Riccati route failed).
    pub vertex_gamma_opt: Vec<f64>,
    /// The largest finite vertex γ_opt (0 when there is none).
    pub gamma_vertex_max: f64,
    /// γ₀.
    pub gamma_scale: f64,
    /// The normalised plants with the performance channels scaled by γ₀ ([`scaled`]).
    pub parts: Vec<Partition>,
}

/// Step 1 of the module documentation of [`super`]. Each vertex's Riccati γ_opt is a lower
/// bound of the polytopic γ and sets the scale; a vertex where the Riccati route fails (NaN)
/// only loses its bound: the LMIs decide.
pub(super) fn scale(
    plant: &PolytopicPlant,
    parts: &[Partition],
    options: &LpvOptions,
) -> Result<Scaling, LpvError> {
    let normalized = parts
        .iter()
        .enumerate()
        .map(|(vertex, p)| normalize(p).map_err(|source| LpvError::Vertex { vertex, source }))
        .collect::<Result<Vec<_>, _>>()?;
    // The Riccati route only: where it fails the vertex just loses its bound, and the other
    // routes' SDPs would cost more than the whole polytopic problem.
    let riccati = HinfOptions {
        method: HinfMethod::Riccati,
        ..HinfOptions::default()
    };
    let vertex_gamma_opt: Vec<f64> = plant
        .vertices
        .par_iter()
        .map(|p| {
            crate::hinf::synthesize(p, plant.nmeas, plant.ncon, &riccati).map_or(f64::NAN, |d| d.gamma_opt)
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
    let parts = normalized.iter().map(|n| scaled(n, gamma_scale)).collect();
    Ok(Scaling {
        normalized,
        vertex_gamma_opt,
        gamma_vertex_max,
        gamma_scale,
        parts,
    })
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

/// K = γ₀ K′ (see [`scaled`]) in the user's signals, for vertex `vertex`.
pub(super) fn unscaled_controller(
    vertex: usize,
    k: &StateSpace,
    n: &Normalized,
    gamma_scale: f64,
) -> Result<StateSpace, LpvError> {
    let root = gamma_scale.sqrt();
    let k = StateSpace::new(
        k.a().clone(),
        k.b() * faer::Scale(root),
        k.c() * faer::Scale(root),
        k.d() * faer::Scale(gamma_scale),
    )
    .map_err(|source| LpvError::Linalg {
        what: "the unscaled vertex controller",
        source,
    })?;
    crate::hinf::central::to_user_coordinates(&k, n).map_err(|source| LpvError::Vertex { vertex, source })
}

/// The scaled vertex plants in the coordinates of [`balance`], from the Riccati solutions of
/// the vertex with the largest γ_opt at [`BALANCING_LEVEL`] times its γ_opt; `None` when
/// those fail (the plants stay as they are).
pub(super) fn balanced(scaling: &Scaling) -> Option<Vec<Partition>> {
    let (reference, gamma) = scaling
        .vertex_gamma_opt
        .iter()
        .enumerate()
        .fold((0, 0.0), |best, (k, &g)| if g > best.1 { (k, g) } else { best });
    let level = BALANCING_LEVEL * gamma / scaling.gamma_scale;
    let (t, t_inv) = crate::hinf::riccati_pair(&scaling.parts[reference], level)
        .ok()
        .and_then(|pair| balance::balancing_transform(&pair.x.x, &pair.y.x))?;
    Some(
        scaling
            .parts
            .iter()
            .map(|p| balance::transform(p, &t, &t_inv))
            .collect(),
    )
}
