//! The loop transfer functions of a one-degree-of-freedom loop `u = K e`, `e = r − y`,
//! `y = G u` (MATLAB's `loopsens`).
//!
//! At the plant output the loop is `L_o = G K`; at the plant input `L_i = K G`. Then
//! `S_o = (I + L_o)⁻¹`, `T_o = L_o S_o`, `S_i = (I + L_i)⁻¹`, `T_i = L_i S_i`, and the
//! transfer functions of the mixed-sensitivity problem are `S = S_o`, `KS = K S_o` (`CSo`),
//! `T = T_o`, with `P S_i = G S_i` from an input disturbance to the output.

use crate::interconnect::{feedback, series};
use crate::{LtiError, Matrix, StateSpace};

/// The six loop transfer functions, each as a realization (states of G and K).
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
        let identity = |n| StateSpace::gain(Matrix::identity(n, n));
        let output_loop = series(k, g)?;
        let input_loop = series(g, k)?;
        let so = feedback(&identity(ny), &output_loop)?;
        let to = feedback(&output_loop, &identity(ny))?;
        let si = feedback(&identity(nu), &input_loop)?;
        let ti = feedback(&input_loop, &identity(nu))?;
        let cso = series(&so, k)?;
        let psi = series(&si, g)?;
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
