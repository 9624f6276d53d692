//! Integrators for ẋ = f(t, x) with fixed-size states: classical fourth-order Runge–Kutta and
//! Ralston's third-order Runge–Kutta with a fixed step, and adaptive Dormand–Prince 5(4)
//! (local extrapolation, FSAL). None allocates. The right-hand side may fail; its error is passed through.

use nalgebra::SVector;
use thiserror::Error;

/// Why an adaptive integration stopped.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IntegrationError<E> {
    /// The right-hand side returned an error.
    #[error("right-hand side failed: {0}")]
    Rhs(E),
    /// The options or the interval are unusable.
    #[error("invalid integration setup: {0}")]
    InvalidSetup(&'static str),
    /// The error estimate could not be met above the smallest step.
    #[error("step size {h:e} underflow at t = {t}")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// Step size attempted.
        h: f64,
    },
    /// More steps than allowed.
    #[error("more than {max_steps} steps needed, stopped at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
}

/// One classical RK4 step of size `h` from (t, x).
pub fn rk4_step<const N: usize, E>(
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
) -> Result<SVector<f64, N>, E> {
    let k1 = f(t, x)?;
    let k2 = f(t + 0.5 * h, &(x + 0.5 * h * k1))?;
    let k3 = f(t + 0.5 * h, &(x + 0.5 * h * k2))?;
    let k4 = f(t + h, &(x + h * k3))?;
    Ok(x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4))
}

/// x(t₁) by `steps` equal RK4 steps from x(t₀) = x₀ (at least one step).
pub fn rk4<const N: usize, E>(
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    t0: f64,
    x0: &SVector<f64, N>,
    t1: f64,
    steps: usize,
) -> Result<SVector<f64, N>, E> {
    fixed_steps(f, t0, x0, t1, steps, |f, t, x, h| rk4_step(f, t, x, h))
}

/// x(t₁) by `steps` equal steps of `step` from x(t₀) = x₀ (at least one step).
fn fixed_steps<const N: usize, E, F>(
    f: &mut F,
    t0: f64,
    x0: &SVector<f64, N>,
    t1: f64,
    steps: usize,
    step: impl Fn(&mut F, f64, &SVector<f64, N>, f64) -> Result<SVector<f64, N>, E>,
) -> Result<SVector<f64, N>, E>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
{
    let steps = steps.max(1);
    let h = (t1 - t0) / steps as f64;
    let mut x = *x0;
    for k in 0..steps {
        x = step(f, t0 + k as f64 * h, &x, h)?;
    }
    Ok(x)
}

/// One step of size `h` from (t, x) of Ralston's third-order Runge–Kutta method (three
/// stages, the coefficients with the smallest bound on the local error among the
/// third-order three-stage methods).
pub fn rk3_step<const N: usize, E>(
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
) -> Result<SVector<f64, N>, E> {
    let k1 = f(t, x)?;
    let k2 = f(t + 0.5 * h, &(x + 0.5 * h * k1))?;
    let k3 = f(t + 0.75 * h, &(x + 0.75 * h * k2))?;
    Ok(x + h / 9.0 * (2.0 * k1 + 3.0 * k2 + 4.0 * k3))
}

/// x(t₁) by `steps` equal [`rk3_step`]s from x(t₀) = x₀ (at least one step).
pub fn rk3<const N: usize, E>(
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    t0: f64,
    x0: &SVector<f64, N>,
    t1: f64,
    steps: usize,
) -> Result<SVector<f64, N>, E> {
    fixed_steps(f, t0, x0, t1, steps, |f, t, x, h| rk3_step(f, t, x, h))
}

/// Adaptive Dormand–Prince 5(4) with the error norm
/// ‖e‖ = √(mean((eᵢ / (atol + rtol max(|xᵢ|, |x̃ᵢ|)))²)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrince {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step allowed.
    pub max_step: f64,
    /// Step budget.
    pub max_steps: usize,
}

/// Counts of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

const C: [f64; 6] = [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 6] = [
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order minus embedded fourth-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl DormandPrince {
    /// Tolerances `rtol`, `atol`, no step limit below the interval length, 10⁷ steps.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            max_step: f64::INFINITY,
            max_steps: 10_000_000,
        }
    }

    /// x(t₁) from x(t₀) = x₀, t₁ ≥ t₀.
    pub fn integrate<const N: usize, E>(
        &self,
        f: &mut impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
        t0: f64,
        x0: &SVector<f64, N>,
        t1: f64,
    ) -> Result<(SVector<f64, N>, IntegrationStats), IntegrationError<E>> {
        let valid_tol = |v: f64| v.is_finite() && v >= 0.0;
        if !(valid_tol(self.rtol) && valid_tol(self.atol) && self.rtol + self.atol > 0.0) {
            return Err(IntegrationError::InvalidSetup(
                "tolerances must be finite, non-negative and not both zero",
            ));
        }
        if !(t0.is_finite() && t1.is_finite() && t1 >= t0) || self.max_step.is_nan() {
            return Err(IntegrationError::InvalidSetup(
                "need finite t0 <= t1 and a maximum step that is a number",
            ));
        }
        let mut stats = IntegrationStats::default();
        let (mut t, mut x) = (t0, *x0);
        let span = t1 - t0;
        let mut h = (0.01 * span).min(self.max_step);
        let mut k1 = f(t, &x).map_err(IntegrationError::Rhs)?;
        stats.evaluations += 1;
        while t < t1 {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t,
                    max_steps: self.max_steps,
                });
            }
            h = h.min(t1 - t);
            if h <= 1e-14 * t.abs().max(span) {
                return Err(IntegrationError::StepSizeUnderflow { t, h });
            }
            let mut k = [k1; 7];
            for s in 0..6 {
                let xs = (0..=s).fold(x, |acc, j| acc + (h * A[s][j]) * k[j]);
                k[s + 1] = f(t + C[s] * h, &xs).map_err(IntegrationError::Rhs)?;
            }
            stats.evaluations += 6;
            let x_new = (0..6).fold(x, |acc, j| acc + (h * A[5][j]) * k[j]);
            let err = (0..7).fold(SVector::<f64, N>::zeros(), |acc, j| acc + (h * E[j]) * k[j]);
            let norm = (err
                .iter()
                .zip(x.iter().zip(x_new.iter()))
                .map(|(e, (a, b))| (e / (self.atol + self.rtol * a.abs().max(b.abs()))).powi(2))
                .sum::<f64>()
                / N.max(1) as f64)
                .sqrt();
            if norm.is_nan() {
                return Err(IntegrationError::StepSizeUnderflow { t, h });
            }
            let factor = if norm == 0.0 {
                5.0
            } else {
                (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0)
            };
            if norm <= 1.0 {
                t = if h >= t1 - t { t1 } else { t + h };
                x = x_new;
                k1 = k[6];
                stats.accepted += 1;
            } else {
                stats.rejected += 1;
            }
            h = (h * factor).min(self.max_step);
        }
        Ok((x, stats))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;
    use std::convert::Infallible;

    fn oscillator(_t: f64, x: &Vector2<f64>) -> Result<Vector2<f64>, Infallible> {
        Ok(Vector2::new(x[1], -x[0]))
    }

    fn exact(t: f64) -> Vector2<f64> {
        Vector2::new(t.cos(), -t.sin())
    }

    #[test]
    fn rk4_is_fourth_order() {
        let x0 = Vector2::new(1.0, 0.0);
        let err = |n| (rk4(&mut oscillator, 0.0, &x0, 10.0, n).unwrap() - exact(10.0)).norm();
        let ratio = err(200) / err(400);
        assert!((ratio - 16.0).abs() < 0.5, "ratio {ratio}");
    }

    #[test]
    fn rk3_is_third_order() {
        let x0 = Vector2::new(1.0, 0.0);
        let err = |n| (rk3(&mut oscillator, 0.0, &x0, 10.0, n).unwrap() - exact(10.0)).norm();
        let ratio = err(200) / err(400);
        assert!((ratio - 8.0).abs() < 0.3, "ratio {ratio}");
    }

    #[test]
    fn dormand_prince_meets_its_tolerance() {
        let x0 = Vector2::new(1.0, 0.0);
        let dp = DormandPrince::new(1e-11, 1e-13);
        let (x, stats) = dp.integrate(&mut oscillator, 0.0, &x0, 20.0).unwrap();
        assert!((x - exact(20.0)).norm() < 1e-9);
        assert!(stats.accepted > 10 && stats.evaluations == 1 + 6 * (stats.accepted + stats.rejected));
        let (loose, _) = DormandPrince::new(1e-4, 1e-6)
            .integrate(&mut oscillator, 0.0, &x0, 20.0)
            .unwrap();
        assert!((loose - exact(20.0)).norm() > (x - exact(20.0)).norm());
    }

    #[test]
    fn errors_are_reported() {
        let x0 = Vector2::new(1.0, 0.0);
        let mut failing = |t: f64, x: &Vector2<f64>| {
            if t > 1.0 {
                Err("boom")
            } else {
                Ok(Vector2::new(x[1], -x[0]))
            }
        };
        let dp = DormandPrince::new(1e-8, 1e-10);
        assert_eq!(
            dp.integrate(&mut failing, 0.0, &x0, 2.0),
            Err(IntegrationError::Rhs("boom"))
        );
        assert!(matches!(
            dp.integrate(&mut oscillator, 1.0, &x0, 0.0),
            Err(IntegrationError::InvalidSetup(_))
        ));
        let tiny = DormandPrince { max_steps: 3, ..dp };
        assert!(matches!(
            tiny.integrate(&mut oscillator, 0.0, &x0, 100.0),
            Err(IntegrationError::TooManySteps { .. })
        ));
        assert_eq!(dp.integrate(&mut oscillator, 0.0, &x0, 0.0).unwrap().0, x0);
    }
}
