//! Proper rational transfer functions `G(s) = gain · num(s) / den(s)`.
//!
//! Coefficients are in descending powers of `s`. A [`Rational`] is checked on construction:
//! both polynomials are non-empty with finite coefficients, the denominator's leading
//! coefficient is non-zero and `deg num ≤ deg den` (proper). Its realization
//! ([`Rational::to_state_space`]) is the controllable canonical (companion) form, minimal
//! when `num` and `den` are coprime, followed by a diagonal balancing with powers of two,
//! which changes no transfer value by rounding.

use faer::c64;
use thiserror::Error;

use crate::{LtiError, Matrix, StateSpace};

/// Errors of [`Rational`] construction and realization.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RationalError {
    /// A polynomial has no coefficient at all.
    #[error("the {polynomial} has no coefficients")]
    Empty {
        /// `"numerator"` or `"denominator"`.
        polynomial: &'static str,
    },
    /// A coefficient (or the gain) is NaN or infinite.
    #[error("the {what} has a non-finite coefficient {value} at index {index}")]
    NonFinite {
        /// `"numerator"`, `"denominator"` or `"gain"`.
        what: &'static str,
        /// Index in descending powers (0 for the gain).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The leading (highest-power) denominator coefficient is zero.
    #[error("the leading denominator coefficient is zero")]
    ZeroLeadingDenominator,
    /// The numerator degree exceeds the denominator degree.
    #[error("improper: numerator degree {num_degree} exceeds denominator degree {den_degree}")]
    Improper {
        /// Degree of the numerator (leading zeros removed).
        num_degree: usize,
        /// Degree of the denominator.
        den_degree: usize,
    },
    /// Dividing by the leading denominator coefficient overflows.
    #[error("the coefficients overflow when divided by the leading denominator coefficient {leading}")]
    Overflow {
        /// The leading denominator coefficient.
        leading: f64,
    },
    /// Building or analysing the realization failed.
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// A proper rational transfer function `gain · num(s) / den(s)` (descending powers of `s`).
#[derive(Debug, Clone, PartialEq)]
pub struct Rational {
    gain: f64,
    num: Vec<f64>,
    den: Vec<f64>,
}

impl Rational {
    /// Checks and stores `gain · num(s) / den(s)`; leading zeros of `num` are dropped.
    pub fn new(gain: f64, num: Vec<f64>, den: Vec<f64>) -> Result<Self, RationalError> {
        if !gain.is_finite() {
            return Err(RationalError::NonFinite {
                what: "gain",
                index: 0,
                value: gain,
            });
        }
        check_polynomial("numerator", &num)?;
        check_polynomial("denominator", &den)?;
        if den[0] == 0.0 {
            return Err(RationalError::ZeroLeadingDenominator);
        }
        let first_nonzero = num.iter().position(|&c| c != 0.0).unwrap_or(num.len() - 1);
        let num = num[first_nonzero..].to_vec();
        if num.len() > den.len() {
            return Err(RationalError::Improper {
                num_degree: num.len() - 1,
                den_degree: den.len() - 1,
            });
        }
        let rational = Self { gain, num, den };
        let (monic_den, monic_num) = rational.monic();
        if monic_den.iter().chain(&monic_num).any(|c| !c.is_finite()) {
            return Err(RationalError::Overflow {
                leading: rational.den[0],
            });
        }
        Ok(rational)
    }

    /// A static gain `G(s) = gain`.
    pub fn constant(gain: f64) -> Result<Self, RationalError> {
        Self::new(gain, vec![1.0], vec![1.0])
    }

    /// The gain factor.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// Numerator coefficients, descending powers, leading zeros removed.
    pub fn numerator(&self) -> &[f64] {
        &self.num
    }

    /// Denominator coefficients, descending powers.
    pub fn denominator(&self) -> &[f64] {
        &self.den
    }

    /// Order: the degree of the denominator (the number of states of the realization).
    pub fn order(&self) -> usize {
        self.den.len() - 1
    }

    /// `G(s)` at a complex point, by Horner's rule; non-finite at a pole.
    pub fn eval(&self, s: c64) -> c64 {
        let horner = |p: &[f64]| p.iter().fold(c64::new(0.0, 0.0), |acc, &c| acc * s + c);
        horner(&self.num) * self.gain / horner(&self.den)
    }

    /// `lim G(s)` as `s → ∞`: the feedthrough of the realization.
    pub fn high_frequency_value(&self) -> f64 {
        if self.num.len() == self.den.len() {
            self.gain * self.num[0] / self.den[0]
        } else {
            0.0
        }
    }

    /// Poles: the eigenvalues of the realization's `A`.
    pub fn poles(&self) -> Result<Vec<c64>, RationalError> {
        Ok(self.to_state_space()?.poles()?)
    }

    /// Controllable canonical realization, balanced by a diagonal power-of-two similarity.
    ///
    /// With `den = d₀ sⁿ + … + dₙ` and `gain · num` padded to `b₀ sⁿ + … + bₙ`, divided by
    /// `d₀` (giving `aᵢ`, `βᵢ`): `A` has first row `[−a₁ … −aₙ]` and ones on the
    /// sub-diagonal, `B = e₁`, `C = [β₁ − β₀a₁ … βₙ − β₀aₙ]`, `D = β₀`.
    pub fn to_state_space(&self) -> Result<StateSpace, RationalError> {
        let n = self.order();
        let (a_coef, b_coef) = self.monic();
        let d = b_coef[0];
        let mut a = Matrix::from_fn(n, n, |i, j| {
            if i == 0 {
                -a_coef[j + 1]
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        let mut b = Matrix::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
        let mut c = Matrix::from_fn(1, n, |_, j| b_coef[j + 1] - d * a_coef[j + 1]);
        balance(&mut a, &mut b, &mut c);
        Ok(StateSpace::new(a, b, c, Matrix::from_fn(1, 1, |_, _| d))?)
    }

    /// `(den / d₀, gain · num / d₀)`, the numerator padded to the denominator's length.
    fn monic(&self) -> (Vec<f64>, Vec<f64>) {
        let lead = self.den[0];
        let pad = self.den.len() - self.num.len();
        let den = self.den.iter().map(|c| c / lead).collect();
        let num = std::iter::repeat_n(0.0, pad)
            .chain(self.num.iter().map(|c| self.gain * c / lead))
            .collect();
        (den, num)
    }
}

fn check_polynomial(what: &'static str, p: &[f64]) -> Result<(), RationalError> {
    if p.is_empty() {
        return Err(RationalError::Empty { polynomial: what });
    }
    match p.iter().position(|c| !c.is_finite()) {
        Some(index) => Err(RationalError::NonFinite {
            what,
            index,
            value: p[index],
        }),
        None => Ok(()),
    }
}

/// Osborne-style balancing of `[A B; C 0]` over the states with powers of two (LAPACK
/// `gebal` criterion), so that the similarity `x = T x̃` is exact in floating point.
fn balance(a: &mut Matrix, b: &mut Matrix, c: &mut Matrix) {
    const SWEEPS: usize = 64;
    let n = a.nrows();
    for _ in 0..SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let row: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum::<f64>()
                + (0..b.ncols()).map(|j| b[(i, j)].abs()).sum::<f64>();
            let col: f64 = (0..n).filter(|&j| j != i).map(|j| a[(j, i)].abs()).sum::<f64>()
                + (0..c.nrows()).map(|j| c[(j, i)].abs()).sum::<f64>();
            if row == 0.0 || col == 0.0 {
                continue;
            }
            let f = (0.5 * (row / col).log2()).round().exp2();
            if !f.is_finite() || f == 0.0 || f == 1.0 || col * f + row / f >= 0.95 * (col + row) {
                continue;
            }
            // State i becomes x̃ᵢ = xᵢ / f: row i of [A B] is divided by f, column i of [A; C]
            // multiplied by f.
            for j in 0..n {
                a[(i, j)] /= f;
                a[(j, i)] *= f;
            }
            for j in 0..b.ncols() {
                b[(i, j)] /= f;
            }
            for j in 0..c.nrows() {
                c[(j, i)] *= f;
            }
            changed = true;
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel_err(a: c64, b: c64) -> f64 {
        (a - b).norm() / b.norm().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn realization_matches_the_polynomials_at_several_points() {
        let g = Rational::new(3.0, vec![2.0, -1.0, 0.5], vec![4.0, 3.0, 2.0, 1.0]).unwrap();
        let ss = g.to_state_space().unwrap();
        assert_eq!(ss.nstates(), 3);
        for s in [
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.3),
            c64::new(-0.2, 2.0),
            c64::new(1.0, 50.0),
        ] {
            let num = 2.0 * s * s - s + 0.5;
            let den = 4.0 * s * s * s + 3.0 * s * s + 2.0 * s + 1.0;
            let expected = num * 3.0 / den;
            assert!(rel_err(g.eval(s), expected) < 1e-14);
            assert!(rel_err(ss.transfer_at(s).unwrap()[(0, 0)], expected) < 1e-12);
        }
    }

    #[test]
    fn biproper_feedthrough_and_high_frequency_value() {
        let g = Rational::new(1000.0, vec![0.0001, 1.0], vec![0.5, 1.0]).unwrap();
        assert!((g.high_frequency_value() - 0.2).abs() < 1e-15);
        assert!((g.to_state_space().unwrap().d()[(0, 0)] - 0.2).abs() < 1e-15);
        let strict = Rational::new(1.0, vec![1.0], vec![1.0, 1.0]).unwrap();
        assert_eq!(strict.high_frequency_value(), 0.0);
    }

    #[test]
    fn balancing_evens_out_input_and_output_scales() {
        let g = Rational::new(1.0, vec![1e6], vec![1.0, 1.0]).unwrap();
        let ss = g.to_state_space().unwrap();
        let (b, c) = (ss.b()[(0, 0)].abs(), ss.c()[(0, 0)].abs());
        assert!(b / c < 4.0 && c / b < 4.0, "b = {b}, c = {c}");
    }

    #[test]
    fn leading_numerator_zeros_are_dropped() {
        let g = Rational::new(1.0, vec![0.0, 0.0, 1.0], vec![1.0, 2.0]).unwrap();
        assert_eq!(g.numerator(), &[1.0]);
    }

    #[test]
    fn poles_of_a_stable_denominator() {
        let g = Rational::new(1.0, vec![1.0], vec![1.0, 3.0, 2.0]).unwrap();
        let mut re: Vec<f64> = g.poles().unwrap().iter().map(|p| p.re).collect();
        re.sort_by(f64::total_cmp);
        assert!((re[0] + 2.0).abs() < 1e-12 && (re[1] + 1.0).abs() < 1e-12);
    }

    #[test]
    fn static_gain_has_no_state() {
        let ss = Rational::constant(7.0).unwrap().to_state_space().unwrap();
        assert_eq!(ss.nstates(), 0);
        assert_eq!(ss.d()[(0, 0)], 7.0);
    }

    #[test]
    fn invalid_coefficients_are_typed_errors() {
        assert_eq!(
            Rational::new(1.0, vec![1.0, 0.0, 0.0], vec![1.0, 1.0]),
            Err(RationalError::Improper {
                num_degree: 2,
                den_degree: 1
            })
        );
        assert_eq!(
            Rational::new(1.0, vec![1.0], vec![0.0, 1.0]),
            Err(RationalError::ZeroLeadingDenominator)
        );
        assert_eq!(
            Rational::new(1.0, vec![1.0, f64::NAN], vec![1.0, 1.0])
                .unwrap_err()
                .to_string(),
            "the numerator has a non-finite coefficient NaN at index 1"
        );
        assert!(matches!(
            Rational::new(f64::INFINITY, vec![1.0], vec![1.0]),
            Err(RationalError::NonFinite { what: "gain", .. })
        ));
        assert_eq!(
            Rational::new(1.0, vec![], vec![1.0]),
            Err(RationalError::Empty {
                polynomial: "numerator"
            })
        );
        assert!(matches!(
            Rational::new(1.0, vec![1.0], vec![1e-300, 1e300]),
            Err(RationalError::Overflow { .. })
        ));
    }
}
