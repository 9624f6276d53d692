//! The LPV/H∞ law (34)–(39): vertex H∞ controllers blended on line by the polytopic
//! coordinates (37)–(38) of the measured scheduling parameters.
//!
//! At every sample the law evaluates ρ₁…ρ₈ of (48) at the measured state x = [q; q̇], maps
//! them to m reduced parameters θ ([`SchedulingMap`], the PSM map of the design), and writes
//! θ as a convex combination of the 2^m corners Π_k of the box of θ
//! ([`polytopic_coordinates`]). The vertex controllers are blended with these weights a_k
//! (36), and the torque (39) is formed with the nominal inertia Ĥ(q).
//!
//! **Discretisation.** The vertex controllers come from one common closed-loop Lyapunov
//! matrix, so they share one state coordinate system; only then is blending their matrices
//! meaningful. The law blends the *continuous* matrices, `[A(ρ) B(ρ); C(ρ) D(ρ)] =
//! Σ a_k [A_k B_k; C_k D_k]` (36), and discretises that blend at every sample by backward
//! Euler: `(I − T A(ρ)) x_c[k+1] = x_c[k] + T B(ρ) e[k]`, `u_K[k] = C(ρ) x_c[k] + D(ρ) e[k]`
//! (an n×n solve per step, n the controller order). Backward Euler is L-stable: the very stiff
//! poles that LMI-based vertex designs produce (e.g. −3·10⁶ rad/s) go to
//! z = 1/(1 − λT) ≈ 0 at T = 1 ms, as with ZOH, where Tustin would put them at z ≈ −1.
//!
//! Blending vertex controllers discretised once (ZOH, e^{A_k T}) does not work: the blend of
//! the e^{A_k T} is not e^{A(ρ)T}, and with stiff modes and output gains of 10⁹ the
//! difference decides stability. On the paper's LPV/H∞ design (`designs/lpv_hinf.ron`) the
//! sampled loop of the blended plant with blended ZOH controllers is unstable at interior
//! points (|z| up to 1.0014 at 20 random points), where ZOH or backward Euler of the blended
//! controller gives |z| ≤ 0.99992; the ideal run of `tests/tests/paper_scenario_ranking.rs`
//! checks the blended law on that design.
//!
//! Strictly, this is the ZOH recursion with e^{AT} replaced by (I − TA)⁻¹ and its input
//! matrix by T(I − TA)⁻¹B (implicit Euler with the input held over the sample), not the
//! substitution s = (z − 1)/(Tz), which would add a factor z. Stable poles map inside the
//! unit circle; so do unstable ones with |1 − λT| > 1 (λ = +3000 s⁻¹ gives z = −0.5): an
//! unstable vertex controller pole far beyond 1/T is not reproduced.
//!
//! **Non-finite input.** As [`ControlLaw`] says, non-finite measurements give non-finite
//! torques. Whenever a step cannot be completed — ρ cannot be computed (Ĥ(q) singular), or,
//! for a dynamic controller, the error or the blended matrices are not finite or
//! I − T A(ρ) is singular — `step` returns NaN torques, sets θ and the weights to NaN and
//! leaves the controller state as it was, so the next finite step continues from it.

use ffsms::{QuasiLpv, ReducedModel};
use lti::StateSpace;
use lti::discretize::DiscretizeError;
use lti::polytope::{clamp_to_box, polytopic_coordinates};
use nalgebra::{DMatrix, DVector, Matrix2x4, Vector2, Vector4};

use crate::controller::stack_blocks;
use crate::elimination::solve_in_place;
use crate::nominal::JOINTS;
use crate::{ControlLaw, JointMeasurement, JointReference, RuntimeError};

/// Number of scheduling parameters ρ₁…ρ₈ of (48).
const RHO: usize = 8;

/// Controller inputs: the error `e = x_d − x`, 2N values.
const INPUTS: usize = 2 * JOINTS;

/// The PSM map from ρ (the 8 values of (48)) to the m reduced scheduling parameters θ, and the
/// box of θ whose 2^m corners are the vertices Π_k of (37).
///
/// `θ_j = Σᵢ directions[j][i] · (ρᵢ − means[i]) / scales[i]`, summed over the non-constant
/// components i only: ρᵢ listed as constant contribute 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SchedulingMap {
    means: [f64; RHO],
    scales: [f64; RHO],
    constant: [bool; RHO],
    directions: Vec<[f64; RHO]>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl SchedulingMap {
    /// The map with these centring `means` and `scales` of ρ (8 each), the 0-based indices of
    /// the `constant` components, m `directions` of 8 entries each (1 ≤ m ≤ 8), and the box
    /// `lower < upper` of θ (m entries each).
    ///
    /// Every number must be finite, and the scales of the non-constant components positive.
    pub fn new(
        means: &[f64],
        scales: &[f64],
        constant: &[usize],
        directions: &[Vec<f64>],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<Self, RuntimeError> {
        let m = directions.len();
        if !(1..=RHO).contains(&m) {
            return Err(RuntimeError::SchedulingOrder { found: m, max: RHO });
        }
        let means = fixed("means", means)?;
        let scales = fixed("scales", scales)?;
        let directions = directions
            .iter()
            .enumerate()
            .map(|(direction, d)| {
                d.as_slice()
                    .try_into()
                    .map_err(|_| RuntimeError::DirectionLength {
                        direction,
                        expected: RHO,
                        found: d.len(),
                    })
            })
            .collect::<Result<Vec<[f64; RHO]>, _>>()?;
        for (what, side) in [("lower", lower), ("upper", upper)] {
            if side.len() != m {
                return Err(RuntimeError::SchedulingLength {
                    what,
                    expected: m,
                    found: side.len(),
                });
            }
        }
        let mut is_constant = [false; RHO];
        for &index in constant {
            *is_constant
                .get_mut(index)
                .ok_or(RuntimeError::ConstantIndex { index, count: RHO })? = true;
        }
        finite("scheduling mean", &means)?;
        finite("scheduling scale", &scales)?;
        finite("scheduling direction entry", directions.iter().flatten())?;
        finite("lower bound of θ", lower)?;
        finite("upper bound of θ", upper)?;
        if let Some((index, &value)) = scales
            .iter()
            .enumerate()
            .find(|&(i, &s)| !is_constant[i] && s <= 0.0)
        {
            return Err(RuntimeError::SchedulingScale { index, value });
        }
        if let Some((index, (&lo, &hi))) = lower.iter().zip(upper).enumerate().find(|(_, (lo, hi))| lo >= hi)
        {
            return Err(RuntimeError::SchedulingBox {
                index,
                lower: lo,
                upper: hi,
            });
        }
        Ok(Self {
            means,
            scales,
            constant: is_constant,
            directions,
            lower: lower.to_vec(),
            upper: upper.to_vec(),
        })
    }

    /// The number m of reduced scheduling parameters θ; the polytope (37) has 2^m vertices.
    pub fn order(&self) -> usize {
        self.directions.len()
    }

    /// The lower corner of the box of θ (the vertex Π of (37) with every bit clear).
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// The upper corner of the box of θ (the vertex Π of (37) with every bit set).
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Writes θ(ρ) into `theta`, which must have m entries (otherwise it is filled with NaN).
    /// Not clamped to the box. Does not allocate.
    pub fn theta_into(&self, rho: &[f64; RHO], theta: &mut [f64]) {
        if theta.len() != self.order() {
            theta.fill(f64::NAN);
            return;
        }
        // Constant components keep z_i = 0, so they contribute exactly 0 (directions are finite).
        let mut z = [0.0; RHO];
        for (i, zi) in z.iter_mut().enumerate() {
            if !self.constant[i] {
                *zi = (rho[i] - self.means[i]) / self.scales[i];
            }
        }
        for (t, d) in theta.iter_mut().zip(&self.directions) {
            *t = d.iter().zip(&z).map(|(di, zi)| di * zi).sum();
        }
    }
}

fn fixed(what: &'static str, values: &[f64]) -> Result<[f64; RHO], RuntimeError> {
    values.try_into().map_err(|_| RuntimeError::SchedulingLength {
        what,
        expected: RHO,
        found: values.len(),
    })
}

fn finite<'a>(what: &'static str, values: impl IntoIterator<Item = &'a f64>) -> Result<(), RuntimeError> {
    match values.into_iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(RuntimeError::NonFinite { what, value }),
        None => Ok(()),
    }
}

/// `out = Σ_k a_k M_k` over the vertices with a non-zero weight a_k, summed in vertex order
/// (36); `vertices` holds the M_k one after the other, `out.len()` entries each. Blocks of
/// entries are summed over all vertices in registers before they are stored, so `out` is
/// written once instead of once per vertex: blocks of 16 (eight two-lane registers, enough
/// independent sums to hide the latency of each addition), then of 4, then single entries.
fn blend(out: &mut [f64], vertices: &[f64], weights: &[f64]) {
    let done = blend_blocks::<16>(out, 0, vertices, weights);
    let done = blend_blocks::<4>(out, done, vertices, weights);
    blend_blocks::<1>(out, done, vertices, weights);
}

/// [`blend`] of the entries from `start` on in blocks of `B`, as many whole blocks as fit;
/// returns the index of the first entry left.
#[inline(always)]
fn blend_blocks<const B: usize>(out: &mut [f64], start: usize, vertices: &[f64], weights: &[f64]) -> usize {
    let len = out.len();
    let end = start + (len - start) / B * B;
    for (b, chunk) in out[start..end].chunks_exact_mut(B).enumerate() {
        let first = start + b * B;
        let mut acc = [0.0; B];
        for (vertex, &a) in vertices.chunks_exact(len).zip(weights) {
            if a != 0.0 {
                for (s, x) in acc.iter_mut().zip(&vertex[first..first + B]) {
                    *s += a * x;
                }
            }
        }
        chunk.copy_from_slice(&acc);
    }
    end
}

/// The LPV/H∞ law (34)–(39).
///
/// With x = [q; q̇], x_d = [q_d; q̇_d] and the error `y = e = x_d − x`, the vertex controllers
/// K_k are blended by the polytopic coordinates a_k of θ(ρ(x)) (36) and the blend discretised
/// by backward Euler (see the module documentation):
/// `(I − T A(ρ)) x_c[k+1] = x_c[k] + T B(ρ) e`, `u_K = C(ρ) x_c + D(ρ) e`, and the torque is
///
/// `τ = Ĥ(q) (q̈_d − A_low(ρ) x_d + u_K)` (39),
///
/// where A_low(ρ) = [ρ₁ ρ₂ ρ₃ ρ₄; ρ₅ ρ₆ ρ₇ ρ₈] is the lower block of A(ρ) (48). On the nominal
/// model, A_low(ρ(x)) x = −Ĥ⁻¹ (ĉ_h + ĝ_h) (26)–(28), so q̈ = A_low(ρ) x + Ĥ⁻¹ τ
/// = q̈_d + A_low(ρ) (x − x_d) + u_K: the feedforward makes the nominal error dynamics exactly
/// `ė = A(ρ(x)) e − B u_K` with B = [0; I] (29), the plant the vertex controllers are
/// designed for.
///
/// If a step cannot be completed (ρ not computable, a non-finite error, I − T A(ρ)
/// singular; see the module documentation), the torques, θ and the weights are NaN and the
/// controller state is not advanced.
#[derive(Debug, Clone, PartialEq)]
pub struct LpvHinfLaw {
    model: ReducedModel,
    lpv: QuasiLpv,
    map: SchedulingMap,
    order: usize,
    /// The control period T (s).
    dt: f64,
    /// The continuous `[A_k B_k; C_k D_k]` of every vertex, (n + N) × (n + 2N) each
    /// (column-major), one after the other.
    stacked: Vec<f64>,
    /// `[A(ρ) B(ρ); C(ρ) D(ρ)] = Σ a_k [A_k B_k; C_k D_k]`.
    blended: DMatrix<f64>,
    /// `[x_c; e]`.
    state_input: DVector<f64>,
    /// `I − T A(ρ)` row by row (n × n), factorised in place.
    implicit: Vec<f64>,
    /// `x_c + T B(ρ) e`, then x_c[k+1].
    next_state: DVector<f64>,
    /// u_K.
    output: DVector<f64>,
    theta: Vec<f64>,
    weights: Vec<f64>,
}

impl LpvHinfLaw {
    /// The law with the nominal reduced `model` at angular momentum `h_cm` (N m s), the
    /// scheduling `map`, and its 2^m continuous vertex controllers `vertices` (inputs
    /// e = x_d − x, outputs u_K; vertex k at the corner Π_k of [`polytopic_coordinates`]),
    /// run at the control period `dt` (s).
    ///
    /// Fails if `h_cm` is not finite, `dt` is not positive and finite, the number of vertices
    /// is not 2^m, a vertex does not have 2N inputs and N outputs or not the order of vertex 0
    /// (0 is allowed: static gains), or an entry is not finite.
    pub fn new(
        model: ReducedModel,
        h_cm: f64,
        map: SchedulingMap,
        vertices: &[StateSpace],
        dt: f64,
    ) -> Result<Self, RuntimeError> {
        if !h_cm.is_finite() {
            return Err(RuntimeError::NonFinite {
                what: "h_cm",
                value: h_cm,
            });
        }
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(DiscretizeError::SamplePeriod { dt }.into());
        }
        let m = map.order();
        let expected = 1 << m;
        if vertices.len() != expected {
            return Err(RuntimeError::VertexCount {
                order: m,
                expected,
                found: vertices.len(),
            });
        }
        let order = vertices.first().map_or(0, StateSpace::nstates);
        for (vertex, k) in vertices.iter().enumerate() {
            if k.ninputs() != INPUTS || k.noutputs() != JOINTS {
                return Err(RuntimeError::VertexShape {
                    vertex,
                    expected_inputs: INPUTS,
                    expected_outputs: JOINTS,
                    found_inputs: k.ninputs(),
                    found_outputs: k.noutputs(),
                });
            }
            if k.nstates() != order {
                return Err(RuntimeError::VertexOrder {
                    vertex,
                    expected: order,
                    found: k.nstates(),
                });
            }
        }
        let stacked: Vec<f64> = vertices
            .iter()
            .flat_map(|k| stack_blocks(k.a(), k.b(), k.c(), k.d()).as_slice().to_vec())
            .collect();
        finite("vertex controller entry", &stacked)?;
        Ok(Self {
            model,
            lpv: QuasiLpv::new(model, h_cm),
            order,
            dt,
            stacked,
            blended: DMatrix::zeros(order + JOINTS, order + INPUTS),
            state_input: DVector::zeros(order + INPUTS),
            implicit: vec![0.0; order * order],
            next_state: DVector::zeros(order),
            output: DVector::zeros(JOINTS),
            theta: vec![0.0; m],
            weights: vec![0.0; expected],
            map,
        })
    }

    /// The polytopic coordinates a_k (37)–(38) of the last step, one per vertex (zero before
    /// the first step).
    pub fn vertex_weights(&self) -> &[f64] {
        &self.weights
    }

    /// θ of the last step, clamped to the box of the map (zero before the first step).
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    fn fail(&mut self) -> Vector2<f64> {
        self.theta.fill(f64::NAN);
        self.weights.fill(f64::NAN);
        Vector2::repeat(f64::NAN)
    }
}

impl ControlLaw for LpvHinfLaw {
    fn step(&mut self, measurement: &JointMeasurement, reference: &JointReference) -> Vector2<f64> {
        let x = Vector4::new(
            measurement.q[0],
            measurement.q[1],
            measurement.qd[0],
            measurement.qd[1],
        );
        let x_d = Vector4::new(reference.q[0], reference.q[1], reference.qd[0], reference.qd[1]);
        let Ok(rho) = self.lpv.scheduling_parameters(&x) else {
            return self.fail();
        };
        self.map.theta_into(&rho.into(), &mut self.theta);
        clamp_to_box(&mut self.theta, &self.map.lower, &self.map.upper);
        polytopic_coordinates(&self.theta, &self.map.lower, &self.map.upper, &mut self.weights);

        let (n, dt) = (self.order, self.dt);
        self.state_input.rows_mut(n, INPUTS).copy_from(&(x_d - x));
        blend(self.blended.as_mut_slice(), &self.stacked, &self.weights);
        // u_K = C(ρ) x_c + D(ρ) e from the current state.
        self.output
            .gemv(1.0, &self.blended.rows(n, JOINTS), &self.state_input, 0.0);
        let u_k = Vector2::new(self.output[0], self.output[1]);
        // Backward Euler: (I − T A(ρ)) x_c[k+1] = x_c[k] + T B(ρ) e[k].
        self.next_state.copy_from(&self.state_input.rows(0, n));
        self.next_state.gemv(
            dt,
            &self.blended.view((0, n), (n, INPUTS)),
            &self.state_input.rows(n, INPUTS),
            1.0,
        );
        for i in 0..n {
            let row = &mut self.implicit[i * n..(i + 1) * n];
            for (j, entry) in row.iter_mut().enumerate() {
                *entry = self.blended[(i, j)] * -dt;
            }
            row[i] += 1.0;
        }
        if !solve_in_place(&mut self.implicit, self.next_state.as_mut_slice()) {
            return self.fail();
        }
        self.state_input.rows_mut(0, n).copy_from(&self.next_state);

        let a_low = Matrix2x4::new(rho[0], rho[1], rho[2], rho[3], rho[4], rho[5], rho[6], rho[7]);
        self.model.reduced_inertia(&measurement.q) * (reference.qdd - a_low * x_d + u_k)
    }

    /// Zeroes the controller state (and θ and the weights, as before the first step).
    fn reset(&mut self) {
        self.state_input.fill(0.0);
        self.theta.fill(0.0);
        self.weights.fill(0.0);
    }

    fn kind(&self) -> &'static str {
        "lpv_hinf"
    }
}
