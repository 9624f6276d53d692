//! The MB-PD/H∞ generalized plant of Section III.2, (13)–(18), with the four weights.
//!
//! With `d` and `d_unc` set aside, the error dynamics under the MB-PD law are (14),
//! `ë + K_D ė + K_P e = u∞`. The sign is that of (13): `u∞` enters with `+` on the right
//! side, which holds because the law (12) subtracts `Ĥ u∞` and `e = q_d − q`. The state is
//! `E = [e; ė]`, the order for which (18)'s `A` and `B` are written; (17) writes
//! `E = [ė; e]`, which does not fit (18).
//!
//! The generalized plant `P` has
//! - inputs `[d; n; u∞]`: the disturbance `d` (N) enters through `W_d` at the control input,
//!   the noise `n` (2N) through `W_n` on the measured error states, then the control `u∞` (N);
//! - outputs `[z_u; z_e; y]` with `z_u = W_u u∞` (N), `z_e = W_e E` (2N) and the
//!   measurements `y = E + W_n n` (2N);
//! - states `[E; x_d; x_n; x_u; x_e]`, the weights' states in the order `W_d`, `W_n`, `W_u`,
//!   `W_e`.
//!
//! This is the `hinfsyn(P, nmeas, ncon)` partition: the last `ncon = N` inputs are the
//! controls, the last `nmeas = 2N` outputs the measurements (4 and 2 for the paper's arm).
//!
//! A design with `space: Cartesian` ([`crate::mbpd::ControlSpace`]) assembles the same plant:
//! (13)–(18) hold with `e = r_d − r_E`, the planar end-effector position error (N = 2, equal
//! to the number of joints), since the Cartesian law cancels (2)–(3) the way (12) cancels (1)
//! and leaves `ë + K_D ė + K_P e = u∞` in end-effector coordinates.

use formats::PlantDescription;
use formats::weights::{WeightError, WeightErrorKind};
use lti::linalg::eye;
use lti::{LtiError, Matrix, Partitioned, StateSpace};
use thiserror::Error;

use crate::mbpd::{MbPdDesign, MbPdError};

/// Errors of the MB-PD/H∞ plant assembly.
#[derive(Debug, Error)]
pub enum MbPdHinfError {
    /// The MB-PD part failed.
    #[error(transparent)]
    MbPd(#[from] MbPdError),
    /// A weight is invalid.
    #[error(transparent)]
    Weight(#[from] WeightError),
    /// `K_P` and `K_D` have different lengths, or none.
    #[error("K_P has {kp} and K_D has {kd} diagonal entries; they must be equal and at least 1")]
    GainLength {
        /// Length of the `K_P` diagonal.
        kp: usize,
        /// Length of the `K_D` diagonal.
        kd: usize,
    },
    /// The realization could not be built.
    #[error(transparent)]
    Lti(#[from] LtiError),
}

pub use formats::{CheckedWeights, HinfWeights, MbPdHinfSpec};

/// An MB-PD/H∞ design before synthesis: the MB-PD result, the weights, the plant `P`.
#[derive(Debug, Clone, PartialEq)]
pub struct MbPdHinfDesign {
    /// Gains and frequencies of the MB-PD part.
    pub mbpd: MbPdDesign,
    /// The checked weights.
    pub weights: CheckedWeights,
    /// The generalized plant.
    pub generalized: Partitioned,
}

/// The MB-PD gains, the checked weights and the generalized plant of an MB-PD/H∞ design.
pub fn design(spec: &MbPdHinfSpec, plant: &PlantDescription) -> Result<MbPdHinfDesign, MbPdHinfError> {
    let mbpd = crate::mbpd::design(&spec.mbpd, plant)?;
    let weights = spec.weights.check(plant.joints())?;
    let generalized = generalized_plant(&mbpd.kp, &mbpd.kd, &weights)?;
    Ok(MbPdHinfDesign {
        mbpd,
        weights,
        generalized,
    })
}

/// The error dynamics (15)–(18), `Ė = A E + B u∞`, `y = E`, with `E = [e; ė]`:
/// `A = [0 I; −K_P −K_D]`, `B = [0; I]`, `C = I`, `D = 0`.
pub fn error_dynamics(kp: &[f64], kd: &[f64]) -> Result<StateSpace, MbPdHinfError> {
    let n = joints_of(kp, kd)?;
    let a = Matrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, false) if j - n == i => 1.0,
        (false, true) if i - n == j => -kp[j],
        (false, false) if i == j => -kd[i - n],
        _ => 0.0,
    });
    let b = Matrix::from_fn(2 * n, n, |i, j| if i >= n && i - n == j { 1.0 } else { 0.0 });
    Ok(StateSpace::new(a, b, eye(2 * n), Matrix::zeros(2 * n, n))?)
}

fn joints_of(kp: &[f64], kd: &[f64]) -> Result<usize, MbPdHinfError> {
    if kp.len() != kd.len() || kp.is_empty() {
        return Err(MbPdHinfError::GainLength {
            kp: kp.len(),
            kd: kd.len(),
        });
    }
    Ok(kp.len())
}

/// The generalized plant of the module documentation, by direct block assembly.
pub fn generalized_plant(
    kp: &[f64],
    kd: &[f64],
    weights: &CheckedWeights,
) -> Result<Partitioned, MbPdHinfError> {
    weighted_plant(&error_dynamics(kp, kd)?, weights)
}

/// The weighted generalized plant around error dynamics `g` (`Ė = A E + B u`, `y = E`,
/// N inputs, 2N states): exogenous inputs `w = [d; n]` (d through W_d at the control input,
/// n through W_n on the measured error), control u, outputs `z = [W_u u; W_e E]`,
/// `y = E + W_n n`. Shared by the MB-PD/H∞ plant and the LPV vertex plants.
pub fn weighted_plant(g: &StateSpace, weights: &CheckedWeights) -> Result<Partitioned, MbPdHinfError> {
    let n = g.ninputs();
    let sizes = [
        ("W_u", &weights.w_u, n),
        ("W_e", &weights.w_e, 2 * n),
        ("W_d", &weights.w_d, n),
        ("W_n", &weights.w_n, 2 * n),
    ];
    for (name, w, expected) in sizes {
        if w.size() != expected {
            return Err(MbPdHinfError::Weight(WeightError {
                name: name.to_string(),
                reason: WeightErrorKind::Size {
                    expected,
                    found: w.size(),
                    joints: n,
                },
            }));
        }
    }
    let (wu, we, wd, wn) = (
        weights.w_u.realization(),
        weights.w_e.realization(),
        weights.w_d.realization(),
        weights.w_n.realization(),
    );
    let ne = 2 * n;
    let (xd, xn, xu, xe) = (wd.nstates(), wn.nstates(), wu.nstates(), we.nstates());
    // State offsets: [E | x_d | x_n | x_u | x_e].
    let (o_d, o_n, o_u, o_e) = (ne, ne + xd, ne + xd + xn, ne + xd + xn + xu);
    let nx = o_e + xe;
    // Input offsets [d | n | u], output offsets [z_u | z_e | y].
    let (i_n, i_u, nin) = (n, 3 * n, 4 * n);
    let (r_e, r_y, nout) = (n, 3 * n, 5 * n);

    let mut a = Matrix::zeros(nx, nx);
    put(&mut a, 0, 0, g.a());
    put(&mut a, 0, o_d, &(g.b() * wd.c()));
    put(&mut a, o_d, o_d, wd.a());
    put(&mut a, o_n, o_n, wn.a());
    put(&mut a, o_u, o_u, wu.a());
    put(&mut a, o_e, 0, &(we.b() * g.c()));
    put(&mut a, o_e, o_e, we.a());

    let mut b = Matrix::zeros(nx, nin);
    put(&mut b, 0, 0, &(g.b() * wd.d()));
    put(&mut b, 0, i_u, g.b());
    put(&mut b, o_d, 0, wd.b());
    put(&mut b, o_n, i_n, wn.b());
    put(&mut b, o_u, i_u, wu.b());

    let mut c = Matrix::zeros(nout, nx);
    put(&mut c, 0, o_u, wu.c());
    put(&mut c, r_e, 0, &(we.d() * g.c()));
    put(&mut c, r_e, o_e, we.c());
    put(&mut c, r_y, 0, g.c());
    put(&mut c, r_y, o_n, wn.c());

    let mut d = Matrix::zeros(nout, nin);
    put(&mut d, 0, i_u, wu.d());
    put(&mut d, r_y, i_n, wn.d());

    Ok(Partitioned::new(StateSpace::new(a, b, c, d)?, ne, n)?)
}

fn put(target: &mut Matrix, row: usize, col: usize, block: &Matrix) {
    target
        .as_mut()
        .submatrix_mut(row, col, block.nrows(), block.ncols())
        .copy_from(block);
}
