//! Mixed-sensitivity designs (`MixedSensitivity(g, ws, wu, wt)`, like MATLAB's
//! `mixsyn(G, W1, W2, W3)`): the plant `G` as a state-space system or a transfer matrix, and
//! the weights on `S`, `K S` and `T`.
//!
//! ```ron
//! plant: MixedSensitivity(
//!     g: Transfer([[Rational(gain: 1.0, num: [1.0], den: [1.0, 1.0, 0.0])]]),
//!     ws: Repeat(size: 1, weight: FirstOrder(gain: 0.5, zero: 1.0, pole: 1e-4)),
//!     wu: Repeat(size: 1, weight: Gain(0.1)),
//! ),
//! ```
//!
//! `G` may be unstable and have integrators; it must be proper. A transfer matrix is realised
//! entry by entry and then reduced to a minimal realisation (a non-minimal unstable part would
//! not be stabilisable). The generalized plant is [`lti::mixsyn::augmented_plant`].

use lti::interconnect::{append, series};
use lti::minreal::{MinrealOptions, minimal_realization};
use lti::mixsyn::{MixedWeights, augmented_plant};
use lti::{LtiError, Matrix, Partitioned, Rational, RationalError, StateSpace};
use serde::{Deserialize, Serialize};

use crate::controller_file::Realization;
use crate::design::Design;
use crate::error::FormatError;
use crate::ron_text::locate_field;
use crate::weights::{DiagonalWeight, WeightBlock};

/// Largest number of entries of a transfer matrix `G`.
pub const MAX_TRANSFER_ENTRIES: usize = 4096;
/// Largest number of states of `G` as given (a transfer matrix: the sum of its entries'
/// orders), before the minimal realisation (whose cost grows as the fourth power).
pub const MAX_PLANT_STATES: usize = 400;

/// The plant `G` of a mixed-sensitivity design: no partition, all inputs are controls and all
/// outputs are measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SystemSpec {
    /// `ẋ = A x + B u`, `y = C x + D u`.
    StateSpace(Realization),
    /// A transfer matrix, one row per output, one entry per input.
    Transfer(Vec<Vec<TransferEntry>>),
}

/// One entry of a transfer matrix: the scalar weights' forms without their stability
/// requirement (a plant may be unstable or have integrators).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TransferEntry {
    /// A static gain.
    Gain(f64),
    /// `gain · (s + zero) / (s + pole)`.
    FirstOrder {
        /// Gain factor.
        gain: f64,
        /// The zero is at `s = −zero`.
        zero: f64,
        /// The pole is at `s = −pole`.
        pole: f64,
    },
    /// `gain · num(s) / den(s)`, coefficients in descending powers of `s`.
    Rational {
        /// Gain factor.
        gain: f64,
        /// Numerator coefficients.
        num: Vec<f64>,
        /// Denominator coefficients.
        den: Vec<f64>,
    },
}

impl TransferEntry {
    /// The entry as a proper rational function.
    pub fn rational(&self) -> Result<Rational, RationalError> {
        match self {
            Self::Gain(k) => Rational::constant(*k),
            Self::FirstOrder { gain, zero, pole } => Rational::new(*gain, vec![1.0, *zero], vec![1.0, *pole]),
            Self::Rational { gain, num, den } => Rational::new(*gain, num.clone(), den.clone()),
        }
    }
}

/// The `MixedSensitivity` part of a design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixedSensitivitySpec {
    /// The plant `G` (ny×nu).
    pub g: SystemSpec,
    /// `W_S` (ny×ny) on `S`; absent: no such output.
    #[serde(default)]
    pub ws: Option<WeightBlock>,
    /// `W_U` (nu×nu) on `K S`; absent: no such output.
    #[serde(default)]
    pub wu: Option<WeightBlock>,
    /// `W_T` (ny×ny) on `T`; absent: no such output.
    #[serde(default)]
    pub wt: Option<WeightBlock>,
}

/// A mixed-sensitivity design checked and realised.
#[derive(Debug, Clone, PartialEq)]
pub struct MixedSensitivity {
    /// The plant, minimal.
    pub g: StateSpace,
    /// States removed from the given realisation of `G` (uncontrollable or unobservable).
    pub g_states_removed: usize,
    /// `W_S`, checked.
    pub ws: Option<DiagonalWeight>,
    /// `W_U`, checked.
    pub wu: Option<DiagonalWeight>,
    /// `W_T`, checked.
    pub wt: Option<DiagonalWeight>,
}

impl MixedSensitivity {
    /// The generalized plant of [`lti::mixsyn`], `nmeas = ny`, `ncon = nu`.
    pub fn generalized_plant(&self) -> Result<Partitioned, LtiError> {
        augmented_plant(
            &self.g,
            MixedWeights {
                ws: self.ws.as_ref().map(DiagonalWeight::realization),
                wu: self.wu.as_ref().map(DiagonalWeight::realization),
                wt: self.wt.as_ref().map(DiagonalWeight::realization),
            },
        )
    }

    /// The poles of `G` on the imaginary axis (integrators, undamped modes), which make the
    /// problem's assumptions fail when no weight moves them.
    pub fn imaginary_axis_poles(&self) -> Vec<faer::c64> {
        self.g
            .poles()
            .unwrap_or_default()
            .into_iter()
            .filter(|p| p.re.abs() <= 1e-9 * p.norm().max(1.0))
            .collect()
    }
}

impl MixedSensitivitySpec {
    /// Checks the plant and the weights' sizes against it; weights are checked under the names
    /// `W_S`, `W_U`, `W_T`. Realises a transfer matrix entry by entry and reduces it (and a
    /// given state-space `G`) to a minimal realisation.
    pub fn check(&self, design: &Design) -> Result<MixedSensitivity, FormatError> {
        let invalid = |field: &str, message: String| FormatError::Invalid {
            path: design.path.clone(),
            position: locate_field(&design.source, field),
            field: format!("plant.{field}"),
            message,
        };
        let given = self.g.realize().map_err(|message| invalid("g", message))?;
        if given.nstates() > MAX_PLANT_STATES {
            return Err(invalid(
                "g",
                format!(
                    "G's realisation has {} states, more than the limit of {MAX_PLANT_STATES}: reduce the model first",
                    given.nstates()
                ),
            ));
        }
        let reduced = minimal_realization(&given, MinrealOptions::default())
            .map_err(|e| invalid("g", format!("minimal realisation failed: {e}")))?;
        let g = reduced.sys;
        if let SystemSpec::StateSpace(_) = self.g
            && let Some(mode) = hidden_unstable_mode(&given, &g)
        {
            return Err(invalid(
                "g",
                format!(
                    "G has the mode λ = {:.6e}{:+.6e}i with Re λ ≥ 0 that is uncontrollable from u or unobservable \
                     from y: no controller u = K e can stabilise it (assumption A1 fails); remove it from the \
                     model, or make it reachable and visible",
                    mode.re, mode.im
                ),
            ));
        }
        let (ny, nu) = (g.noutputs(), g.ninputs());
        if ny == 0 || nu == 0 {
            return Err(invalid(
                "g",
                format!("G is {ny}×{nu}: it needs at least one output and one input"),
            ));
        }
        let weight = |field: &str, name: &str, block: &Option<WeightBlock>, size: usize, role: &str| {
            let Some(block) = block else {
                return Ok(None);
            };
            if block.size() != size {
                return Err(invalid(
                    field,
                    format!(
                        "{name} has {} diagonal entries, but it weights {role} and must be {size}×{size} for a {ny}×{nu} G",
                        block.size()
                    ),
                ));
            }
            block
                .check(name)
                .map(Some)
                .map_err(|e| invalid(field, e.to_string()))
        };
        let checked = MixedSensitivity {
            g_states_removed: given.nstates() - g.nstates(),
            ws: weight("ws", "W_S", &self.ws, ny, "the error e = r − y")?,
            wu: weight("wu", "W_U", &self.wu, nu, "the control u")?,
            wt: weight("wt", "W_T", &self.wt, ny, "the output y")?,
            g,
        };
        if checked.ws.is_none() && checked.wu.is_none() && checked.wt.is_none() {
            return Err(invalid(
                "g",
                "no weight given: a mixed-sensitivity design needs at least one of ws, wu, wt".into(),
            ));
        }
        if checked.ws.is_none() && checked.wt.is_none() {
            return Err(invalid(
                "wu",
                "only W_U is given: K = 0 makes K S = 0, so γ_opt = 0 and the design says nothing about \
                 the loop; give W_S (performance) or W_T (robustness) as well"
                    .into(),
            ));
        }
        Ok(checked)
    }
}

impl SystemSpec {
    /// The realisation as given (a transfer matrix entry by entry, not minimal).
    pub fn realize(&self) -> Result<StateSpace, String> {
        match self {
            Self::StateSpace(r) => r.to_state_space().map_err(|e| format!("G: {e}")),
            Self::Transfer(rows) => realize_transfer(rows),
        }
    }
}

/// `G = Σ_ij e_i g_ij e_jᵀ`: every entry realised on its own, the block-diagonal of all entries
/// between a fan-out of the inputs and a sum into the outputs.
fn realize_transfer(rows: &[Vec<TransferEntry>]) -> Result<StateSpace, String> {
    let ny = rows.len();
    let nu = rows.first().map_or(0, Vec::len);
    if ny == 0 || nu == 0 {
        return Err("the transfer matrix is empty: give one row per output, one entry per input".into());
    }
    if let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != nu) {
        return Err(format!(
            "row {i} of the transfer matrix has {} entries but row 0 has {nu}: every row needs one entry per input",
            row.len()
        ));
    }
    if ny * nu > MAX_TRANSFER_ENTRIES {
        return Err(format!(
            "the transfer matrix has {} entries, more than the limit of {MAX_TRANSFER_ENTRIES}",
            ny * nu
        ));
    }
    let mut entries = StateSpace::gain(Matrix::zeros(0, 0));
    for (i, row) in rows.iter().enumerate() {
        for (j, entry) in row.iter().enumerate() {
            let ss = entry
                .rational()
                .and_then(|r| r.to_state_space())
                .map_err(|e| format!("G[{i}][{j}]: {e}"))?;
            entries = append(&entries, &ss).map_err(|e| e.to_string())?;
        }
    }
    // Entry (i, j) is number i·nu + j: it reads input j and adds to output i.
    let fan_out = Matrix::from_fn(ny * nu, nu, |k, j| if k % nu == j { 1.0 } else { 0.0 });
    let sum = Matrix::from_fn(ny, ny * nu, |i, k| if k / nu == i { 1.0 } else { 0.0 });
    let inner = series(&StateSpace::gain(fan_out), &entries).map_err(|e| e.to_string())?;
    series(&inner, &StateSpace::gain(sum)).map_err(|e| e.to_string())
}

/// A pole of the given realisation with `Re ≥ 0` that the minimal one has lost (matched as
/// multisets, within 1e-6 relative).
fn hidden_unstable_mode(given: &StateSpace, minimal: &StateSpace) -> Option<faer::c64> {
    let mut kept = minimal.poles().unwrap_or_default();
    for p in given.poles().unwrap_or_default() {
        let tol = 1e-6 * p.norm().max(1.0);
        match kept.iter().position(|q| (q - p).norm() <= tol) {
            Some(i) => {
                kept.swap_remove(i);
            }
            None if p.re >= -1e-9 * p.norm().max(1.0) => return Some(p),
            None => {}
        }
    }
    None
}
