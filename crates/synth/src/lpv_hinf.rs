//! The paper's LPV/H∞ design (Section III.3, IV.3): the quasi-LPV model (28)–(30), (48)
//! reduced by PSM along the desired trajectory, and the 2^m vertex generalized plants with
//! the weights (49), for [`crate::lpv`].
//!
//! **Vertex plant.** The law of `runtime::LpvHinfLaw` applies (39) τ = Ĥ(q) u with
//! u = q̈_d − A_low(ρ) x_d + u_K, which makes the nominal error e = x_d − x = [q_d − q;
//! q̇_d − q̇] obey exactly ė = A(ρ(x)) e − B u_K (B = [0; I], (29)). The controller measures
//! y = e (+ noise) and returns u_K. At vertex Π_k of the θ box, A(ρ) is replaced by the
//! PSM-reduced A(θ_k), and the generalized plant is the same weighted interconnection as the
//! MB-PD/H∞ plant ([`crate::mbpd_hinf::weighted_plant`]): w = [d; n] with d entering
//! through W_d where u_K does, z = [W_u u_K; W_e e], y = e + W_n n. B2 = −B, C2 = I, D12 and
//! D21 come from the weights only, so they are the same at every vertex, as polytopic
//! synthesis requires.

use ffsms::trajectory::Trajectory;
use ffsms::{QuasiLpv, ReducedModel};
use lti::StateSpace;
use thiserror::Error;

use formats::{PhysicalError, PlantDescription};
use lti::Partitioned;

use crate::mbpd_hinf::{MbPdHinfError, weighted_plant};
use crate::psm::{Psm, PsmError, ffsms_affine_basis, sample_scheduling};

/// Errors of building the LPV/H∞ vertex plants.
#[derive(Debug, Error)]
pub enum LpvHinfError {
    /// The plant description is unusable.
    #[error(transparent)]
    Physical(#[from] PhysicalError),
    /// The model could not be evaluated along the trajectory.
    #[error("quasi-LPV model along the trajectory")]
    Model(#[from] ffsms::ModelError),
    /// PSM failed.
    #[error("PSM")]
    Psm(#[from] PsmError),
    /// The weights are invalid or do not fit.
    #[error(transparent)]
    Weights(#[from] MbPdHinfError),
    /// A setting is out of range.
    #[error("{field} = {value} is invalid: {reason}")]
    Invalid {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// A vertex realization could not be built.
    #[error("vertex realization")]
    Lti(#[from] lti::LtiError),
}

pub use formats::LpvHinfSpec;

/// The vertex plants and the reduction they come from.
#[derive(Debug, Clone)]
pub struct LpvHinfDesign {
    /// The PSM reduction (map ρ → θ and box).
    pub psm: Psm,
    /// θ at each vertex, k = 0 … 2^m − 1 (bit j of k set: θ_j at its upper bound).
    pub vertex_theta: Vec<Vec<f64>>,
    /// The generalized plant at each vertex.
    pub vertices: Vec<Partitioned>,
}

/// PSM along the trajectory and the vertex plants of the module documentation.
pub fn design(spec: &LpvHinfSpec, plant: &PlantDescription) -> Result<LpvHinfDesign, LpvHinfError> {
    if !(spec.trajectory_duration > 0.0) || !spec.trajectory_duration.is_finite() {
        return Err(LpvHinfError::Invalid {
            field: "trajectory_duration",
            value: spec.trajectory_duration,
            reason: "must be positive and finite (seconds)",
        });
    }
    if spec.samples < 2 {
        return Err(LpvHinfError::Invalid {
            field: "samples",
            value: spec.samples as f64,
            reason: "at least 2 samples are needed",
        });
    }
    let model = ReducedModel::new(&plant.parameters()?)?;
    let lpv = QuasiLpv::new(model, plant.h_cm);
    let trajectory = Trajectory::paper(spec.trajectory_duration);
    let states: Vec<_> = (0..spec.samples)
        .map(|k| {
            let t = spec.trajectory_duration * k as f64 / (spec.samples - 1) as f64;
            let d = trajectory.desired(t);
            ffsms::nalgebra::Vector4::new(d.q[0], d.q[1], d.qd[0], d.qd[1])
        })
        .collect();
    let samples = sample_scheduling(&lpv, &states)?;
    let psm = Psm::fit(&samples, &spec.psm)?;
    let (a0, basis) = ffsms_affine_basis();
    let mapped = psm.map_affine(a0.as_ref(), &basis)?;
    let weights = spec.weights.check(plant.joints()).map_err(MbPdHinfError::from)?;
    let b = ffsms::lpv::input_matrix();
    let minus_b = lti::Matrix::from_fn(4, 2, |i, j| -b[(i, j)]);
    let mut vertex_theta = Vec::new();
    let mut vertices = Vec::new();
    for vertex in mapped.vertices()? {
        let g = StateSpace::new(
            vertex.a,
            minus_b.clone(),
            lti::linalg::eye(4),
            lti::Matrix::zeros(4, 2),
        )?;
        vertices.push(weighted_plant(&g, &weights)?);
        vertex_theta.push(vertex.theta);
    }
    Ok(LpvHinfDesign {
        psm,
        vertex_theta,
        vertices,
    })
}
