//! Weighting functions of the H∞ designs, as written in design files.
//!
//! A [`ScalarWeight`] is one of the standard forms (19) (control weight `W_u`) and (20)
//! (performance weight `W_e`), a first-order `gain · (s + zero)/(s + pole)` as in (46)–(47),
//! a general proper rational `gain · num/den` as in (49), or a static gain. A
//! [`WeightBlock`] is a diagonal matrix of scalar weights. [`WeightBlock::check`] validates a
//! block under a name (`"W_e"`, …) and returns a [`DiagonalWeight`] with its realization and
//! its gains. Every weight must be proper and stable (all poles with `Re < 0`).
//!
//! The standard forms are realized as `k` first-order sections in series, never through the
//! expanded polynomial.

use faer::c64;
use lti::interconnect::{append, series};
use lti::{LtiError, Matrix, Rational, RationalError, StateSpace};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Largest roll-off order `k` accepted in (19) and (20).
pub const MAX_ORDER: u32 = 32;
/// Largest size of a diagonal weight block.
pub const MAX_BLOCK_SIZE: usize = 1024;

/// A weight rejected by [`WeightBlock::check`] or [`ScalarWeight::check`], with its name.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("weight {name}: {reason}")]
pub struct WeightError {
    /// The weight's name as given by the caller (e.g. `"W_e"`, `"W_e[2]"` for an entry).
    pub name: String,
    /// Why it is rejected.
    pub reason: WeightErrorKind,
}

/// Why a weight is rejected.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum WeightErrorKind {
    /// The roll-off order `k` of (19) or (20) is below 1.
    #[error("k = {k} but (19) and (20) need an integer k ≥ 1")]
    OrderBelowOne {
        /// The given order.
        k: u32,
    },
    /// The roll-off order `k` is above [`MAX_ORDER`].
    #[error("k = {k} exceeds the largest accepted order {MAX_ORDER}")]
    OrderTooLarge {
        /// The given order.
        k: u32,
    },
    /// A parameter of (19) or (20) that must be positive is not (or is not finite).
    #[error("{parameter} = {value} must be positive and finite")]
    NonPositive {
        /// The parameter (`"m_u"`, `"omega_bc"`, `"eps1"`, `"m_s"`, `"omega_b"`, `"eps"`).
        parameter: &'static str,
        /// The given value.
        value: f64,
    },
    /// The transfer function is not a valid proper rational function (improper, zero leading
    /// denominator coefficient, non-finite coefficient).
    #[error(transparent)]
    Rational(RationalError),
    /// A pole has a non-negative real part.
    #[error("unstable: pole {re} + {im}i has Re ≥ 0; weights must be stable{}", imaginary_axis_hint(*re, *im))]
    Unstable {
        /// Real part of the pole.
        re: f64,
        /// Imaginary part of the pole.
        im: f64,
    },
    /// A diagonal block has no entry.
    #[error("a diagonal block needs at least one entry")]
    EmptyBlock,
    /// A diagonal block is larger than [`MAX_BLOCK_SIZE`].
    #[error("block size {size} exceeds the largest accepted size {MAX_BLOCK_SIZE}")]
    BlockTooLarge {
        /// The given size.
        size: usize,
    },
    /// A weight block has the wrong number of diagonal entries for the arm.
    #[error("{found} diagonal entries, but the arm with {joints} joints needs {expected}")]
    Size {
        /// Required size (N for `W_u`, `W_d`; 2N for `W_e`, `W_n`).
        expected: usize,
        /// Given size.
        found: usize,
        /// Number of joints N.
        joints: usize,
    },
    /// Connecting the sections or computing their poles failed.
    #[error("realization failed: {0}")]
    Realization(LtiError),
}

/// One scalar weighting function, as written in a design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ScalarWeight {
    /// A static gain.
    Gain(f64),
    /// (19): `((s + ω_bc / M_u^{1/k}) / (ε₁^{1/k} s + ω_bc))^k`, high-pass from `1/M_u` at
    /// DC to `1/ε₁` at high frequency.
    ControlStandard {
        /// `M_u`, the bound on `‖K S‖∞`.
        m_u: f64,
        /// `ω_bc`, the controller bandwidth (rad/s).
        omega_bc: f64,
        /// `ε₁`, a small positive number.
        eps1: f64,
        /// Roll-off order `k ≥ 1`.
        k: u32,
    },
    /// (20): `((s / M_s^{1/k} + ω_b) / (s + ω_b ε^{1/k}))^k`, low-pass from `1/ε` at DC to
    /// `1/M_s` at high frequency.
    PerformanceStandard {
        /// `M_s = ‖S‖∞`, the sensitivity peak.
        m_s: f64,
        /// `ω_b`, the desired closed-loop bandwidth (rad/s).
        omega_b: f64,
        /// `ε`, the desired steady-state error to a step.
        eps: f64,
        /// Roll-off order `k ≥ 1`.
        k: u32,
    },
    /// `gain · (s + zero) / (s + pole)`, as (46)'s `W_u = 1000 (s+5)/(s+50)`.
    FirstOrder {
        /// Gain factor.
        gain: f64,
        /// The zero is at `s = −zero`.
        zero: f64,
        /// The pole is at `s = −pole` (stable: `pole > 0`).
        pole: f64,
    },
    /// `gain · num(s) / den(s)` with coefficients in descending powers, as (49)'s
    /// `W_e = (2s+1)/(s+0.0001)` or (46)'s `W_e = 1000 (0.0001s+1)/(0.5s+1)`.
    Rational {
        /// Gain factor.
        gain: f64,
        /// Numerator coefficients, descending powers of `s`.
        num: Vec<f64>,
        /// Denominator coefficients, descending powers of `s`.
        den: Vec<f64>,
    },
}

/// A diagonal weight block, as written in a design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WeightBlock {
    /// `weight · I_size`, as the `I₂`, `I₄` factors of (46), (47), (49).
    Repeat {
        /// Number of diagonal entries.
        size: usize,
        /// The repeated scalar weight.
        weight: ScalarWeight,
    },
    /// `diag(w₁, …, w_n)`.
    Diagonal(Vec<ScalarWeight>),
}

/// A checked scalar weight: proper, stable, as a product of rational sections.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarTransfer {
    sections: Vec<Rational>,
    realization: StateSpace,
}

/// A checked diagonal weight block with its realization.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagonalWeight {
    name: String,
    entries: Vec<ScalarTransfer>,
    realization: StateSpace,
}

impl ScalarWeight {
    /// Checks the weight (parameters, properness, stability) under `name` and realizes it.
    pub fn check(&self, name: &str) -> Result<ScalarTransfer, WeightError> {
        let error = |reason| WeightError {
            name: name.to_string(),
            reason,
        };
        let sections = self.sections().map_err(error)?;
        let mut realization = StateSpace::gain(Matrix::identity(1, 1));
        for section in &sections {
            let ss = section
                .to_state_space()
                .map_err(|e| error(WeightErrorKind::Rational(e)))?;
            let poles = ss.poles().map_err(|e| error(WeightErrorKind::Realization(e)))?;
            if let Some(p) = poles.iter().find(|p| p.re >= 0.0 || p.re.is_nan()) {
                return Err(error(WeightErrorKind::Unstable { re: p.re, im: p.im }));
            }
            realization = series(&realization, &ss).map_err(|e| error(WeightErrorKind::Realization(e)))?;
        }
        Ok(ScalarTransfer {
            sections,
            realization,
        })
    }

    fn sections(&self) -> Result<Vec<Rational>, WeightErrorKind> {
        let rational = |gain, num, den| Rational::new(gain, num, den).map_err(WeightErrorKind::Rational);
        match *self {
            Self::Gain(gain) => Ok(vec![Rational::constant(gain).map_err(WeightErrorKind::Rational)?]),
            Self::FirstOrder { gain, zero, pole } => {
                Ok(vec![rational(gain, vec![1.0, zero], vec![1.0, pole])?])
            }
            Self::Rational {
                gain,
                ref num,
                ref den,
            } => Ok(vec![rational(gain, num.clone(), den.clone())?]),
            Self::ControlStandard {
                m_u,
                omega_bc,
                eps1,
                k,
            } => {
                check_order(k)?;
                positive("m_u", m_u)?;
                positive("omega_bc", omega_bc)?;
                positive("eps1", eps1)?;
                let root = |x: f64| x.powf(1.0 / f64::from(k));
                let section = rational(1.0, vec![1.0, omega_bc / root(m_u)], vec![root(eps1), omega_bc])?;
                Ok(vec![section; k as usize])
            }
            Self::PerformanceStandard { m_s, omega_b, eps, k } => {
                check_order(k)?;
                positive("m_s", m_s)?;
                positive("omega_b", omega_b)?;
                positive("eps", eps)?;
                let root = |x: f64| x.powf(1.0 / f64::from(k));
                let section = rational(
                    1.0,
                    vec![1.0 / root(m_s), omega_b],
                    vec![1.0, omega_b * root(eps)],
                )?;
                Ok(vec![section; k as usize])
            }
        }
    }
}

/// What to do about a pole on the imaginary axis (an integrator in a performance weight, as
/// the textbook designs write `W_S = 1/s`): its mode is not reachable from the control, so the
/// generalized plant is not stabilisable (A1).
fn imaginary_axis_hint(re: f64, im: f64) -> &'static str {
    if re.abs() <= 1e-9 * im.abs().max(1.0) {
        " (a pole on the imaginary axis, such as an integrator, is not stabilisable by the \
         controller: assumption A1 fails; move it to −ε, e.g. den: [1.0, 1e-4] for 1/s, as the \
         textbook mixed-sensitivity examples do)"
    } else {
        ""
    }
}

fn check_order(k: u32) -> Result<(), WeightErrorKind> {
    match k {
        0 => Err(WeightErrorKind::OrderBelowOne { k }),
        k if k > MAX_ORDER => Err(WeightErrorKind::OrderTooLarge { k }),
        _ => Ok(()),
    }
}

fn positive(parameter: &'static str, value: f64) -> Result<(), WeightErrorKind> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(WeightErrorKind::NonPositive { parameter, value })
    }
}

impl ScalarTransfer {
    /// `W(s)` at a complex point, the product of the sections' transfer functions.
    pub fn response(&self, s: c64) -> c64 {
        self.sections
            .iter()
            .fold(c64::new(1.0, 0.0), |acc, r| acc * r.eval(s))
    }

    /// `|W(0)|`.
    pub fn dc_gain(&self) -> f64 {
        self.response(c64::new(0.0, 0.0)).norm()
    }

    /// `|W(jω)|`.
    pub fn gain_at(&self, omega: f64) -> f64 {
        self.response(c64::new(0.0, omega)).norm()
    }

    /// `lim |W(jω)|` as `ω → ∞` (the feedthrough's magnitude).
    pub fn high_frequency_gain(&self) -> f64 {
        self.sections
            .iter()
            .map(Rational::high_frequency_value)
            .product::<f64>()
            .abs()
    }

    /// The rational sections whose product is the weight.
    pub fn sections(&self) -> &[Rational] {
        &self.sections
    }

    /// Realization: the sections in series (companion forms, balanced); the state of
    /// section 1 comes first.
    pub fn realization(&self) -> &StateSpace {
        &self.realization
    }
}

impl WeightBlock {
    /// Number of diagonal entries.
    pub fn size(&self) -> usize {
        match self {
            Self::Repeat { size, .. } => *size,
            Self::Diagonal(list) => list.len(),
        }
    }

    /// Checks every entry under `name` (an entry `i` of a [`WeightBlock::Diagonal`] is
    /// reported as `name[i]`) and realizes the block.
    pub fn check(&self, name: &str) -> Result<DiagonalWeight, WeightError> {
        let block_error = |reason| WeightError {
            name: name.to_string(),
            reason,
        };
        match self.size() {
            0 => return Err(block_error(WeightErrorKind::EmptyBlock)),
            size if size > MAX_BLOCK_SIZE => {
                return Err(block_error(WeightErrorKind::BlockTooLarge { size }));
            }
            _ => {}
        }
        let entries = match self {
            Self::Repeat { size, weight } => vec![weight.check(name)?; *size],
            Self::Diagonal(list) => list
                .iter()
                .enumerate()
                .map(|(i, w)| w.check(&format!("{name}[{i}]")))
                .collect::<Result<_, _>>()?,
        };
        let realization =
            realize_diagonal(&entries).map_err(|e| block_error(WeightErrorKind::Realization(e)))?;
        Ok(DiagonalWeight {
            name: name.to_string(),
            entries,
            realization,
        })
    }
}

fn realize_diagonal(entries: &[ScalarTransfer]) -> Result<StateSpace, LtiError> {
    let mut out = StateSpace::gain(Matrix::zeros(0, 0));
    for entry in entries {
        out = append(&out, entry.realization())?;
    }
    Ok(out)
}

impl DiagonalWeight {
    /// The name the block was checked under.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of diagonal entries.
    pub fn size(&self) -> usize {
        self.entries.len()
    }

    /// The checked diagonal entries.
    pub fn entries(&self) -> &[ScalarTransfer] {
        &self.entries
    }

    /// The realization of `diag(w₁, …, w_n)`; the states are the entries' states in order.
    pub fn realization(&self) -> &StateSpace {
        &self.realization
    }

    /// `|w_i(0)|` for each entry.
    pub fn dc_gains(&self) -> Vec<f64> {
        self.entries.iter().map(ScalarTransfer::dc_gain).collect()
    }

    /// `|w_i(jω)|` for each entry.
    pub fn gains_at(&self, omega: f64) -> Vec<f64> {
        self.entries.iter().map(|e| e.gain_at(omega)).collect()
    }

    /// `lim |w_i(jω)|` as `ω → ∞` for each entry.
    pub fn high_frequency_gains(&self) -> Vec<f64> {
        self.entries
            .iter()
            .map(ScalarTransfer::high_frequency_gain)
            .collect()
    }
}

/// The four weights of an MB-PD/H∞ design, as written in a design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HinfWeights {
    /// `W_u` (N×N) on the control `u∞`.
    pub w_u: WeightBlock,
    /// `W_e` (2N×2N) on the error state `E = [e; ė]`.
    pub w_e: WeightBlock,
    /// `W_d` (N×N) shaping the disturbance at the control input.
    pub w_d: WeightBlock,
    /// `W_n` (2N×2N) shaping the measurement noise.
    pub w_n: WeightBlock,
}

/// The four weights, checked and realized.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedWeights {
    /// `W_u`.
    pub w_u: DiagonalWeight,
    /// `W_e`.
    pub w_e: DiagonalWeight,
    /// `W_d`.
    pub w_d: DiagonalWeight,
    /// `W_n`.
    pub w_n: DiagonalWeight,
}

impl HinfWeights {
    /// Checks each weight under its name (`"W_u"`, `"W_e"`, `"W_d"`, `"W_n"`) and its size
    /// for an arm with `joints` joints.
    pub fn check(&self, joints: usize) -> Result<CheckedWeights, WeightError> {
        let sized = |name: &'static str, block: &WeightBlock, expected: usize| {
            if block.size() != expected {
                return Err(WeightError {
                    name: name.to_string(),
                    reason: WeightErrorKind::Size {
                        expected,
                        found: block.size(),
                        joints,
                    },
                });
            }
            block.check(name)
        };
        Ok(CheckedWeights {
            w_u: sized("W_u", &self.w_u, joints)?,
            w_e: sized("W_e", &self.w_e, 2 * joints)?,
            w_d: sized("W_d", &self.w_d, joints)?,
            w_n: sized("W_n", &self.w_n, 2 * joints)?,
        })
    }
}
