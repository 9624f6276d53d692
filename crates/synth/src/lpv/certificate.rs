//! Step 5, the certificate at the vertices (its records are `formats` types).

use faer::Mat;
use lti::interconnect::Partition;
use lti::{HinfNormOptions, StateSpace};

use super::{LpvError, reconstruct};

pub use formats::{PolytopicCertificate, VertexCertificate};

/// The vertex's certificate (its [`VertexCertificate::vertex_gamma_opt`] left NaN for the
/// caller): the closed loop on the user's vertex plant by [`crate::hinf::check_closed_loop`],
/// and the bounded-real LMI with the common X_cl on the scaled plant.
#[allow(clippy::too_many_arguments)]
pub(super) fn certify_vertex(
    vertex: usize,
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    scaled_part: &Partition,
    scaled_controller: &StateSpace,
    x_cl: &Mat<f64>,
    gamma: f64,
    gamma_scaled: f64,
) -> Result<VertexCertificate, LpvError> {
    let crate::hinf::ClosedLoopCheck {
        abscissa,
        norm,
        ratio,
        brl,
        ..
    } = crate::hinf::check_closed_loop(plant, nmeas, ncon, controller, gamma, HinfNormOptions::default())
        .map_err(|source| LpvError::VertexCertificate { vertex, source })?;
    let common = reconstruct::bounded_real_margin(scaled_part, scaled_controller, x_cl, gamma_scaled)
        .map_err(|source| LpvError::AtVertex {
            vertex,
            source: Box::new(source),
        })?;
    if !(common.min_eigenvalue > 0.0) {
        return Err(LpvError::CommonLyapunov {
            vertex,
            largest: -common.min_eigenvalue,
        });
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
