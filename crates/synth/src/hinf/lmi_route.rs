//! The LMI route: the Gahinet–Apkarian characterisation of H∞ output feedback (a polytope of
//! one vertex in [`crate::lpv`]'s terms), which needs no rank condition on D12, D21 and no
//! condition on the imaginary axis, as MATLAB's `hinfsyn(…, 'METHOD', 'lmi')`.
//!
//! Steps:
//! 1. the states balanced ([`super::scaling`]), D22 set aside (the controller for D22 = 0 is
//!    closed around D22 at the end), the performance channels scaled by γ₀ (`B1, C1, D12,
//!    D21` by `1/√γ₀`, `D11` by `1/γ₀`; the controller is unchanged, the closed loop divided
//!    by γ₀), with γ₀ the γ of a first minimisation, so that the LMIs are solved near γ = 1;
//! 2. γ narrowed by the centring tests of [`crate::lpv`] to `max(gamma_rel_tol, 1e-5)`: its
//!    upper end is γ_opt, the infimum approached (a singular problem's optimum is usually
//!    not attained), its lower end a level the LMIs call infeasible;
//! 3. at γ_opt (1 + gamma_backoff), R and S from a centring problem, the controller from the
//!    change of variables ([`crate::lpv::reconstruct`]); the back-off is doubled after each
//!    failure, up to `max_raises` times;
//! 4. the certificate on the user's plant, as for every route.

use faer::Mat;
use lti::StateSpace;
use lti::interconnect::Partition;

use super::*;
use crate::lpv::centre::{MARGIN_FLOOR, centre};
use crate::lpv::gamma::gamma_lmi;
use crate::lpv::lmi::Coordinates;
use crate::lpv::{LpvError, LpvOptions, reconstruct};

/// The LMI narrowing stops at this relative width at the finest (each step is an SDP).
const LMI_REL_TOL_MIN: f64 = 1e-5;

/// Synthesis by the LMIs (see the module documentation).
pub(super) fn synthesize(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    options: &HinfOptions,
) -> Result<HinfDesign, HinfError> {
    let p = partition(plant, nmeas, ncon)?;
    let lpv_options = LpvOptions {
        gamma_rel_tol: options.gamma_rel_tol.max(LMI_REL_TOL_MIN),
        vertex_lower_bound: false,
        ..LpvOptions::default()
    };
    let mut balanced = scaling::balance_states(&p).plant;
    let d22 = std::mem::replace(&mut balanced.d22, Mat::zeros(nmeas, ncon));
    let first = gamma_lmi(std::slice::from_ref(&balanced), 1.0, 0.0, &lpv_options, &|_| {});
    let gamma_scale = match &first {
        Ok(g) if g.gamma_scaled.is_finite() && g.gamma_scaled > 0.0 => g.gamma_scaled,
        Err(LpvError::AllFeasible { lowest, .. }) if *lowest > 0.0 => *lowest,
        _ => 1.0,
    };
    let scaled = scaled(&balanced, gamma_scale);
    let parts = std::slice::from_ref(&scaled);
    let (gamma_opt_scaled, lower_scaled) = match gamma_lmi(parts, gamma_scale, 0.0, &lpv_options, &|_| {}) {
        Ok(g) => (g.gamma_scaled, g.infeasible_scaled.unwrap_or(0.0)),
        // Every level down to 2⁻²⁰ of the first is feasible: the infimum is (near) 0.
        Err(LpvError::AllFeasible { lowest, .. }) => (lowest / gamma_scale, 0.0),
        Err(e) => return Err(lmi_error(&e)),
    };
    let gamma_opt = gamma_opt_scaled * gamma_scale;
    let bracketed = Bracketed {
        gamma_opt,
        gamma_lower: lower_scaled * gamma_scale,
        gamma_lower_reason: if lower_scaled > 0.0 {
            "the SDP finds no strictly feasible point of the LMIs there (a numerical verdict, not a proof)"
                .into()
        } else {
            LowerReason::Zero.to_string()
        },
        gamma_opt_is_zero: false,
    };
    let provenance = Provenance {
        method: HinfMethod::Lmi,
        route: ControllerRoute::ChangeOfVariables,
        pair: None,
        regularization: None,
        gamma_opt_kind: GammaOptKind::Infimum,
    };
    let mut last = String::new();
    for k in 0..=options.max_raises {
        let factor = delivery_level(1.0, options, k);
        let gamma = gamma_opt * factor;
        let checked = controller(&scaled, &d22, gamma_opt_scaled * factor, &lpv_options).and_then(|k| {
            certify(
                plant,
                nmeas,
                ncon,
                &k,
                gamma,
                &provenance,
                &bracketed,
                options.norm_rel_tol,
            )
            .map(|c| {
                let c = tighten(plant, nmeas, ncon, &k, c, &provenance, &bracketed, options);
                (k, c)
            })
        });
        match checked {
            Ok((controller, certificate)) => {
                return Ok(HinfDesign {
                    controller,
                    gamma: certificate.gamma,
                    gamma_opt: certificate.gamma_opt,
                    h2_norm: None,
                    steps: Vec::new(),
                    epsilon_path: Vec::new(),
                    certificate,
                });
            }
            Err(reason) => last = format!("at γ = {gamma:.4e}: {reason}"),
        }
    }
    Err(HinfError::Certificate {
        gamma_opt,
        gamma: gamma_opt * delivery_level(1.0, options, options.max_raises),
        reason: last,
    })
}

/// The performance channels divided by √γ₀ (D11 by γ₀): the closed loop with any controller
/// is divided by γ₀.
fn scaled(p: &Partition, gamma_scale: f64) -> Partition {
    let root = gamma_scale.sqrt();
    let mut q = p.clone();
    q.b1 = &p.b1 * faer::Scale(1.0 / root);
    q.c1 = &p.c1 * faer::Scale(1.0 / root);
    q.d12 = &p.d12 * faer::Scale(1.0 / root);
    q.d21 = &p.d21 * faer::Scale(1.0 / root);
    q.d11 = &p.d11 * faer::Scale(1.0 / gamma_scale);
    q
}

/// The controller at the scaled level from a centring problem and the change of variables,
/// closed around D22.
fn controller(
    p: &Partition,
    d22: &Mat<f64>,
    gamma_scaled: f64,
    options: &LpvOptions,
) -> Result<StateSpace, String> {
    let centred = centre(
        std::slice::from_ref(p),
        gamma_scaled,
        &Coordinates::identity(),
        options,
    )
    .map_err(|e| e.to_string())?;
    if !(centred.margin > MARGIN_FLOOR) {
        return Err(format!(
            "the LMIs have no strictly feasible point at this level (margin {:.3e}, {:?})",
            centred.margin, centred.report.status
        ));
    }
    let lyapunov = reconstruct::closed_loop_lyapunov(&centred.r, &centred.s).map_err(|e| e.to_string())?;
    let bound = options.controller_bound
        * (1.0 + lti::linalg::norm_fro(centred.r.as_ref()))
        * (1.0 + lti::linalg::norm_fro(centred.s.as_ref()));
    let k = reconstruct::vertex_controller(
        p,
        &centred.r,
        &centred.s,
        &lyapunov,
        gamma_scaled,
        bound,
        &options.sdp,
    )
    .map_err(|e| e.to_string())?
    .controller;
    if d22.as_ref().norm_max() == 0.0 {
        return Ok(k);
    }
    // u = K₀ (y − D22 u): the controller of the plant with D22.
    lti::interconnect::feedback(&k, &StateSpace::gain(d22.clone()))
        .map_err(|e| format!("closing K around D22: {e}"))
}

/// An LMI failure as an H∞ error: numerical, since A1 holds (so some γ is achievable) and the
/// SDP did not find it.
fn lmi_error(e: &LpvError) -> HinfError {
    HinfError::Numerical {
        what: format!("the LMI route: {e}"),
    }
}
