//! The H∞ controller `u∞ = K(y)` as it runs on board: discretised once at construction,
//! then one matrix–vector product per sample into preallocated buffers.

use lti::StateSpace;
use lti::discretize::{DiscreteStateSpace, DiscretizeError, tustin, zoh};
use nalgebra::{DMatrix, DVector, Vector2, Vector4};

use crate::RuntimeError;
use crate::nominal::JOINTS;

/// How the continuous controller is turned into a discrete one at the control period T.
///
/// The paper's MB-PD/H∞ controller has poles out to about −216 rad/s while the loop it
/// shapes lives near 0.045 rad/s. Both methods map every stable pole inside
/// the unit circle at any T, so both stay stable at the simulator's 100–1000 Hz; they differ
/// in accuracy:
///
/// * **Tustin** (default): `s = (2/T)(z − 1)/(z + 1)`. The discrete frequency response takes
///   exactly the continuous one's values, on a warped axis `ω ↦ (2/T) atan(ωT/2)`: DC gain
///   and H∞ norm are kept, no delay is added, and for a smoothly varying measured error the
///   output is accurate to O(T²). The warping is 0.4 % at 216 rad/s and 1 kHz, 24 % at 216
///   rad/s and 100 Hz (the fast poles then act at 165 rad/s), and below 1e-6 at the loop's
///   0.045 rad/s at either rate. The −216 rad/s pole becomes z ≈ −0.04 at 100 Hz (a decaying
///   sign alternation, 25× smaller per sample), z ≈ 0.80 at 1 kHz. For a step in y the output
///   leads the continuous one by half a sample (trapezoidal averaging of the jump).
/// * **Zoh**: exact if y were held constant between samples. The measured error is not: the
///   arm moves between samples, so for smooth y the output lags by about half a sample,
///   O(T) error and a phase lag ωT/2 (62° at 216 rad/s and 100 Hz, 6° at 1 kHz). The −216
///   rad/s pole becomes z = e^{−216 T} (0.12 at 100 Hz, 0.81 at 1 kHz).
///
/// Tustin is the default because the controller's input is a continuously varying sampled
/// signal and its design guarantees are frequency-domain ones, which Tustin preserves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretisation {
    /// Bilinear transform without prewarping.
    #[default]
    Tustin,
    /// Zero-order hold on the controller's input.
    Zoh,
}

impl Discretisation {
    /// The discrete realization of `sys` at period `dt` (s) by this method.
    pub fn apply(self, sys: &StateSpace, dt: f64) -> Result<DiscreteStateSpace, DiscretizeError> {
        match self {
            Self::Tustin => tustin(sys, dt),
            Self::Zoh => zoh(sys, dt),
        }
    }
}

/// `[A B; C D]` of a discrete realization, the matrix one `step` multiplies by.
pub(crate) fn stack(system: &DiscreteStateSpace) -> DMatrix<f64> {
    stack_blocks(system.a(), system.b(), system.c(), system.d())
}

/// `[A B; C D]` as one nalgebra matrix.
pub(crate) fn stack_blocks(
    a: &lti::Matrix,
    b: &lti::Matrix,
    c: &lti::Matrix,
    d: &lti::Matrix,
) -> DMatrix<f64> {
    let (n, m, p) = (a.nrows(), b.ncols(), c.nrows());
    DMatrix::from_fn(n + p, n + m, |i, j| {
        let (block, r, col) = match (i < n, j < n) {
            (true, true) => (a, i, j),
            (true, false) => (b, i, j - n),
            (false, true) => (c, i - n, j),
            (false, false) => (d, i - n, j - n),
        };
        block[(r, col)]
    })
}

/// A discrete controller `x[k+1] = A x[k] + B y[k]`, `u∞[k] = C x[k] + D y[k]` from the
/// measured error `y = E = [e; ė]` (2N) to `u∞` (N), the order of (15)–(18) as
/// `synth::mbpd_hinf` builds the generalized plant.
///
/// The step stacks `[x; y]` in a preallocated buffer and multiplies it by `[A B; C D]` into
/// another (`gemv`), so it allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteController {
    joints: usize,
    system: DiscreteStateSpace,
    abcd: DMatrix<f64>,
    state_input: DVector<f64>,
    next_output: DVector<f64>,
}

impl DiscreteController {
    /// Discretises `controller` (4 inputs, 2 outputs: the planar arm's N = 2) at period `dt`
    /// (s) by `method`; see [`DiscreteController::with_joints`] for the checks.
    pub fn new(controller: &StateSpace, dt: f64, method: Discretisation) -> Result<Self, RuntimeError> {
        Self::with_joints(controller, JOINTS, dt, method)
    }

    /// Discretises `controller` (2N inputs, N outputs for `joints` = N) at period `dt` (s) by
    /// `method`.
    ///
    /// Fails if the sizes are wrong, `dt` is not positive and finite, the discretisation
    /// fails or gives non-finite numbers, or a stable controller becomes one with a pole on
    /// or outside the unit circle (possible only through rounding, for poles within about
    /// 1e-16/T of the origin). A controller that is unstable in continuous time is accepted:
    /// H∞ central controllers may be, and the closed loop is what the design certifies.
    pub fn with_joints(
        controller: &StateSpace,
        joints: usize,
        dt: f64,
        method: Discretisation,
    ) -> Result<Self, RuntimeError> {
        let (m, p) = (controller.ninputs(), controller.noutputs());
        if joints == 0 || m != 2 * joints || p != joints {
            return Err(RuntimeError::ControllerShape {
                expected_inputs: 2 * joints,
                expected_outputs: joints,
                found_inputs: m,
                found_outputs: p,
            });
        }
        let system = method.apply(controller, dt)?;
        let n = system.nstates();
        let abcd = stack(&system);
        if let Some(&value) = abcd.iter().find(|v| !v.is_finite()) {
            return Err(RuntimeError::NonFinite {
                what: "discretised controller entry",
                value,
            });
        }
        let abscissa = controller.spectral_abscissa()?;
        let spectral_radius = system.spectral_radius()?;
        if abscissa < 0.0 && (spectral_radius >= 1.0 || spectral_radius.is_nan()) {
            return Err(RuntimeError::UnstableDiscretisation {
                spectral_radius,
                abscissa,
            });
        }
        Ok(Self {
            joints,
            system,
            abcd,
            state_input: DVector::zeros(n + m),
            next_output: DVector::zeros(n + p),
        })
    }

    /// The discrete realization.
    pub fn system(&self) -> &DiscreteStateSpace {
        &self.system
    }

    /// The controller order (number of states).
    pub fn order(&self) -> usize {
        self.system.nstates()
    }

    /// The current state `x[k]`.
    pub fn state(&self) -> nalgebra::DVectorView<'_, f64> {
        self.state_input.rows(0, self.order())
    }

    /// N, the number of outputs (and half the inputs).
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// One sample of the planar controller (N = 2): returns `u∞[k] = C x[k] + D y[k]` and
    /// advances to `x[k+1]`.
    pub fn step(&mut self, y: &Vector4<f64>) -> Vector2<f64> {
        let n = self.order();
        self.advance(y.as_slice());
        Vector2::new(self.next_output[n], self.next_output[n + 1])
    }

    /// One sample for N joints: `y = [e; ė]` (2N values) in, `u∞[k]` (N values) out, and the
    /// state advanced to `x[k+1]`. A `y` of another length is an error and leaves the state.
    /// Nothing allocates.
    pub fn step_slice(&mut self, y: &[f64]) -> Result<&[f64], ffsms::ModelError> {
        if y.len() != 2 * self.joints {
            return Err(ffsms::ModelError::WrongLength {
                what: "the H∞ controller's input y = [e; ė]",
                expected: 2 * self.joints,
                got: y.len(),
            });
        }
        self.advance(y);
        Ok(&self.next_output.as_slice()[self.order()..])
    }

    /// `[x; y] → [x⁺; u]` for a `y` of length 2N.
    fn advance(&mut self, y: &[f64]) {
        let n = self.order();
        self.state_input.rows_mut(n, 2 * self.joints).copy_from_slice(y);
        self.next_output.gemv(1.0, &self.abcd, &self.state_input, 0.0);
        self.state_input
            .rows_mut(0, n)
            .copy_from(&self.next_output.rows(0, n));
    }

    /// Sets the state to zero.
    pub fn reset(&mut self) {
        self.state_input.fill(0.0);
    }
}
