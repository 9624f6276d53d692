//! The loop transfer functions of a one-degree-of-freedom loop `u = K e`, `e = r − y`,
//! `y = G u` (MATLAB's `loopsens`).
//!
//! At the plant output the loop is `L_o = G K`; at the plant input `L_i = K G`. Then
//! `S_o = (I + L_o)⁻¹`, `T_o = L_o S_o`, `S_i = (I + L_i)⁻¹`, `T_i = L_i S_i`, and the
//! transfer functions of the mixed-sensitivity problem are `S = S_o`, `KS = K S_o` (`CSo`),
//! `T = T_o`, with `P S_i = G S_i` from an input disturbance to the output.

use crate::interconnect::{lft_lower, series};
use crate::linalg::{hcat, vcat};
use crate::{LtiError, Matrix, StateSpace};

/// The six loop transfer functions, each a channel of one closed-loop realization whose state
/// is `[x_G; x_K]`: every mode of each is a closed-loop mode, so an unstable G or K adds no
/// unstable hidden mode (a product such as `K · S_o` realised in series would repeat K's).
#[derive(Debug, Clone, PartialEq)]
pub struct LoopSensitivities {
    /// `L_o = G K`, the loop broken at the plant output (negative feedback).
    pub output_loop: StateSpace,
    /// `L_i = K G`, the loop broken at the plant input (negative feedback).
    pub input_loop: StateSpace,
    /// `S_o = (I + G K)⁻¹`: from `r` to `e`.
    pub so: StateSpace,
    /// `T_o = G K (I + G K)⁻¹`: from `r` to `y`.
    pub to: StateSpace,
    /// `S_i = (I + K G)⁻¹`: at the plant input.
    pub si: StateSpace,
    /// `T_i = K G (I + K G)⁻¹`: at the plant input.
    pub ti: StateSpace,
    /// `K S_o`: from `r` to `u`.
    pub cso: StateSpace,
    /// `G S_i`: from an input disturbance to `y`.
    pub psi: StateSpace,
}

impl LoopSensitivities {
    /// The loop functions of `u = K e`, `e = r − y`, `y = G u`.
    ///
    /// **Errors.** [`LtiError::Incompatible`] when K is not nu×ny for a ny×nu G;
    /// [`LtiError::IllPosed`] when `I + D_G D_K` is singular.
    pub fn new(g: &StateSpace, k: &StateSpace) -> Result<Self, LtiError> {
        if k.ninputs() != g.noutputs() || k.noutputs() != g.ninputs() {
            return Err(LtiError::Incompatible {
                what: format!(
                    "the controller is {}×{} but u = K e needs {}×{} for a {}×{} plant",
                    k.noutputs(),
                    k.ninputs(),
                    g.ninputs(),
                    g.noutputs(),
                    g.noutputs(),
                    g.ninputs()
                ),
            });
        }
        let (ny, nu) = (g.noutputs(), g.ninputs());
        let closed = closed_loop(g, k)?;
        // Inputs [r (ny); d (nu)], outputs [e (ny); u (nu); y (ny); v = u + d (nu)].
        let channel = |z0: usize, nz: usize, w0: usize, nw: usize| closed.channel(z0, nz, w0, nw);
        let minus_u_from_d = channel(ny, nu, ny, nu)?;
        let ti = StateSpace::new(
            minus_u_from_d.a().clone(),
            minus_u_from_d.b().clone(),
            -minus_u_from_d.c(),
            -minus_u_from_d.d(),
        )?;
        let (so, cso, to) = (
            channel(0, ny, 0, ny)?,
            channel(ny, nu, 0, ny)?,
            channel(ny + nu, ny, 0, ny)?,
        );
        let (si, psi) = (channel(2 * ny + nu, nu, ny, nu)?, channel(ny + nu, ny, ny, nu)?);
        let output_loop = series(k, g)?;
        let input_loop = series(g, k)?;
        Ok(Self {
            output_loop,
            input_loop,
            so,
            to,
            si,
            ti,
            cso,
            psi,
        })
    }
}

/// The loop `u = K e`, `e = r − y`, `y = G v`, `v = u + d` with inputs `[r; d]` and outputs
/// `[e; u; y; v]`, as the lower LFT of the plant below with K (measurement e, control u).
fn closed_loop(g: &StateSpace, k: &StateSpace) -> Result<StateSpace, LtiError> {
    let (ny, nu, n) = (g.noutputs(), g.ninputs(), g.nstates());
    let (cg, dg) = (g.c(), g.d());
    let z = Matrix::zeros;
    let i_y = Matrix::identity(ny, ny);
    let i_u = Matrix::identity(nu, nu);
    let b = hcat(&[z(n, ny).as_ref(), g.b().as_ref(), g.b().as_ref()]);
    let c = vcat(&[
        (-cg).as_ref(),
        z(nu, n).as_ref(),
        cg.as_ref(),
        z(nu, n).as_ref(),
        (-cg).as_ref(),
    ]);
    let e_row = hcat(&[i_y.as_ref(), (-dg).as_ref(), (-dg).as_ref()]);
    let d = vcat(&[
        e_row.as_ref(),
        hcat(&[z(nu, ny).as_ref(), z(nu, nu).as_ref(), i_u.as_ref()]).as_ref(),
        hcat(&[z(ny, ny).as_ref(), dg.as_ref(), dg.as_ref()]).as_ref(),
        hcat(&[z(nu, ny).as_ref(), i_u.as_ref(), i_u.as_ref()]).as_ref(),
        e_row.as_ref(),
    ]);
    let plant = StateSpace::new(g.a().clone(), b, c, d)?;
    lft_lower(&plant, k, ny, nu)
}
