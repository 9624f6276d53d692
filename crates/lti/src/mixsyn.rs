//! The mixed-sensitivity generalized plant, in the convention of MATLAB's `augw` and
//! RobustAndOptimalControl.jl's `hinfpartition(G, WS, WU, WT)`.
//!
//! ```text
//!        ┌──────┐ z₁ = W_S e                w = r (ny),   u (nu)
//!   r ──►│      │ z₂ = W_U u                e = r − y,    y = G u
//!   u ──►│  P   │ z₃ = W_T y
//!        │      │ e   (the measurement)     u = K e closes the loop
//!        └──────┘
//! ```
//!
//! With the loop closed, `z₁ = W_S S r`, `z₂ = W_U K S r`, `z₃ = W_T T r` where
//! `S = (I + G K)⁻¹` and `T = G K S`: the H∞ norm of `P ⋆ K` is that of the stacked
//! `[W_S S; W_U K S; W_T T]`. Each weight is optional; an absent one contributes no output.

use crate::linalg::{hcat, vcat};
use crate::{LtiError, Matrix, Partitioned, StateSpace};

/// The weights of a mixed-sensitivity problem; `None` leaves that output out.
#[derive(Debug, Clone, Copy, Default)]
pub struct MixedWeights<'a> {
    /// `W_S` (ny×ny) on the error `e = S r`.
    pub ws: Option<&'a StateSpace>,
    /// `W_U` (nu×nu) on the control `u = K S r`.
    pub wu: Option<&'a StateSpace>,
    /// `W_T` (ny×ny) on the output `y = T r`.
    pub wt: Option<&'a StateSpace>,
}

/// The generalized plant `P` of the module documentation, partitioned with `nmeas = ny`,
/// `ncon = nu`. The state is `[x_G; x_S; x_U; x_T]`.
///
/// **Errors.** [`LtiError::Incompatible`] when a weight is not square of the size its signal
/// has (`W_S` and `W_T` ny×ny, `W_U` nu×nu), or when no weight is given.
pub fn augmented_plant(g: &StateSpace, weights: MixedWeights<'_>) -> Result<Partitioned, LtiError> {
    let (ny, nu) = (g.noutputs(), g.ninputs());
    let sized = |name: &str, w: Option<&StateSpace>, size: usize, signal: &str| match w {
        Some(w) if w.ninputs() != size || w.noutputs() != size => Err(LtiError::Incompatible {
            what: format!(
                "{name} is {}×{}, but it weights {signal} and must be {size}×{size} for a {ny}×{nu} G",
                w.noutputs(),
                w.ninputs()
            ),
        }),
        _ => Ok(()),
    };
    sized("W_S", weights.ws, ny, "the error e = r − y (ny signals)")?;
    sized("W_U", weights.wu, nu, "the control u (nu signals)")?;
    sized("W_T", weights.wt, ny, "the output y (ny signals)")?;
    if weights.ws.is_none() && weights.wu.is_none() && weights.wt.is_none() {
        return Err(LtiError::Incompatible {
            what: "a mixed-sensitivity problem needs at least one of W_S, W_U, W_T".into(),
        });
    }
    // An absent weight is a system with no outputs (and no states) on its signal.
    let part = |w: Option<&StateSpace>, size| {
        w.cloned()
            .unwrap_or_else(|| StateSpace::gain(Matrix::zeros(0, size)))
    };
    let (ws, wu, wt) = (part(weights.ws, ny), part(weights.wu, nu), part(weights.wt, ny));
    let (ag, bg, cg, dg) = (g.a(), g.b(), g.c(), g.d());
    let (n_g, n_s, n_u, n_t) = (g.nstates(), ws.nstates(), wu.nstates(), wt.nstates());
    let n = n_g + n_s + n_u + n_t;
    let (zs, zu, zt) = (ws.noutputs(), wu.noutputs(), wt.noutputs());
    let z = Matrix::zeros;

    // The error e = r − C_G x_G − D_G u feeds W_S; u feeds W_U; y = C_G x_G + D_G u feeds W_T.
    let a = vcat(&[
        hcat(&[ag.as_ref(), z(n_g, n - n_g).as_ref()]).as_ref(),
        hcat(&[
            (-(ws.b() * cg)).as_ref(),
            ws.a().as_ref(),
            z(n_s, n_u + n_t).as_ref(),
        ])
        .as_ref(),
        hcat(&[z(n_u, n_g + n_s).as_ref(), wu.a().as_ref(), z(n_u, n_t).as_ref()]).as_ref(),
        hcat(&[
            (wt.b() * cg).as_ref(),
            z(n_t, n_s + n_u).as_ref(),
            wt.a().as_ref(),
        ])
        .as_ref(),
    ]);
    let b = vcat(&[
        hcat(&[z(n_g, ny).as_ref(), bg.as_ref()]).as_ref(),
        hcat(&[ws.b().as_ref(), (-(ws.b() * dg)).as_ref()]).as_ref(),
        hcat(&[z(n_u, ny).as_ref(), wu.b().as_ref()]).as_ref(),
        hcat(&[z(n_t, ny).as_ref(), (wt.b() * dg).as_ref()]).as_ref(),
    ]);
    let c = vcat(&[
        hcat(&[
            (-(ws.d() * cg)).as_ref(),
            ws.c().as_ref(),
            z(zs, n_u + n_t).as_ref(),
        ])
        .as_ref(),
        hcat(&[z(zu, n_g + n_s).as_ref(), wu.c().as_ref(), z(zu, n_t).as_ref()]).as_ref(),
        hcat(&[(wt.d() * cg).as_ref(), z(zt, n_s + n_u).as_ref(), wt.c().as_ref()]).as_ref(),
        hcat(&[(-cg).as_ref(), z(ny, n - n_g).as_ref()]).as_ref(),
    ]);
    let d = vcat(&[
        hcat(&[ws.d().as_ref(), (-(ws.d() * dg)).as_ref()]).as_ref(),
        hcat(&[z(zu, ny).as_ref(), wu.d().as_ref()]).as_ref(),
        hcat(&[z(zt, ny).as_ref(), (wt.d() * dg).as_ref()]).as_ref(),
        hcat(&[Matrix::identity(ny, ny).as_ref(), (-dg).as_ref()]).as_ref(),
    ]);
    Partitioned::new(StateSpace::new(a, b, c, d)?, ny, nu)
}
