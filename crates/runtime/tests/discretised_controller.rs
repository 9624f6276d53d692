//! The H∞ term as it runs: the discretised controller's response to a step in the measured
//! error, read back from the torques of (12), against the continuous controller's analytic
//! step response. ZOH is exact at the sample instants (a step is held between samples);
//! Tustin converges at second order to the continuous response half a sample ahead (the
//! trapezoidal rule averages the jump at t = 0) and at first order to the unshifted one.

use ffsms::{Parameters, ReducedModel};
use lti::StateSpace;
use nalgebra::{Vector2, Vector4};
use runtime::{
    ControlLaw, CoriolisTerm, DiscreteController, Discretisation, JointMeasurement, JointReference,
    MbPdHinfLaw, MbPdLaw, NominalModel, PdGains,
};

const W: f64 = 5.0;
const ZETA: f64 = 0.3;
const A_FAST: f64 = 216.0;
const C_FAST: f64 = 40.0;
const D1: f64 = 0.7;
const STEP_E1: f64 = 0.2;
const STEP_EDOT2: f64 = 0.1;

/// u∞₁ = (ω² / (s² + 2ζω s + ω²) + D1) e₁ and u∞₂ = C_FAST / (s + A_FAST) ė₂.
fn controller() -> StateSpace {
    StateSpace::from_rows(
        &[
            vec![0.0, 1.0, 0.0],
            vec![-W * W, -2.0 * ZETA * W, 0.0],
            vec![0.0, 0.0, -A_FAST],
        ],
        &[vec![0.0; 4], vec![1.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 1.0]],
        &[vec![W * W, 0.0, 0.0], vec![0.0, 0.0, C_FAST]],
        &[vec![D1, 0.0, 0.0, 0.0], vec![0.0; 4]],
    )
    .unwrap()
}

/// The continuous controller's output at t ≥ 0 for the step y = [STEP_E1, 0, 0, STEP_EDOT2].
fn continuous_step(t: f64) -> Vector2<f64> {
    let wd = W * (1.0 - ZETA * ZETA).sqrt();
    let second_order =
        1.0 - (-ZETA * W * t).exp() * ((wd * t).cos() + ZETA / (1.0 - ZETA * ZETA).sqrt() * (wd * t).sin());
    Vector2::new(
        STEP_E1 * (second_order + D1),
        STEP_EDOT2 * C_FAST * (1.0 - (-A_FAST * t).exp()) / A_FAST,
    )
}

/// u∞ at the samples k dt, 0 ≤ k dt ≤ 2 s, recovered from the torques of MB-PD/H∞ and MB-PD
/// as Ĥ⁻¹ (τ_PD − τ_PD/H∞).
fn discrete_step(dt: f64, method: Discretisation) -> Vec<Vector2<f64>> {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let gains = PdGains::new(&[0.002, 0.002], &[0.0906, 0.0906]).unwrap();
    let nominal = NominalModel::new(model, 5.0, CoriolisTerm::Included).unwrap();
    let mut pd = MbPdLaw::new(gains, nominal);
    let mut hinf = MbPdHinfLaw::new(gains, nominal, &controller(), dt, method).unwrap();
    let m = JointMeasurement {
        q: Vector2::new(0.1, 0.5),
        qd: Vector2::new(0.0, 0.0),
    };
    let r = JointReference {
        q: m.q + Vector2::new(STEP_E1, 0.0),
        qd: Vector2::new(0.0, STEP_EDOT2),
        qdd: Vector2::zeros(),
    };
    let h_inv = model.reduced_inertia(&m.q).try_inverse().unwrap();
    let samples = (2.0 / dt).round() as usize;
    (0..=samples)
        .map(|_| h_inv * (pd.step(&m, &r) - hinf.step(&m, &r)))
        .collect()
}

fn max_error(dt: f64, method: Discretisation, shift: f64) -> f64 {
    discrete_step(dt, method)
        .iter()
        .enumerate()
        .map(|(k, u)| (u - continuous_step(k as f64 * dt + shift)).norm())
        .fold(0.0, f64::max)
}

#[test]
fn zoh_step_response_is_exact_at_the_samples() {
    for dt in [1e-2, 1e-3] {
        let err = max_error(dt, Discretisation::Zoh, 0.0);
        assert!(err < 1e-12, "dt = {dt}: {err:e}");
    }
}

#[test]
fn tustin_step_response_converges_at_second_order_half_a_sample_ahead() {
    let dts = [1e-3, 5e-4, 2.5e-4];
    let shifted: Vec<f64> = dts
        .iter()
        .map(|&dt| max_error(dt, Discretisation::Tustin, dt / 2.0))
        .collect();
    for pair in shifted.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.5..4.5).contains(&ratio), "errors {shifted:?}: ratio {ratio}");
    }
    // A generous form of the trapezoidal rule's relative error (λT)²/12 on the fast channel.
    let fast_peak = STEP_EDOT2 * C_FAST / A_FAST;
    assert!(shifted[0] < (A_FAST * dts[0]).powi(2) * fast_peak, "{shifted:?}");
    let unshifted: Vec<f64> = dts
        .iter()
        .map(|&dt| max_error(dt, Discretisation::Tustin, 0.0))
        .collect();
    for pair in unshifted.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((1.8..2.2).contains(&ratio), "errors {unshifted:?}: ratio {ratio}");
    }
}

#[test]
fn reset_restarts_the_controller_from_zero() {
    let mut k = DiscreteController::new(&controller(), 1e-2, Discretisation::Tustin).unwrap();
    assert_eq!(k.order(), 3);
    let y = Vector4::new(STEP_E1, 0.0, 0.0, STEP_EDOT2);
    let first = k.step(&y);
    for _ in 0..10 {
        k.step(&y);
    }
    assert!(k.state().norm() > 0.0);
    k.reset();
    assert_eq!(k.state().norm(), 0.0);
    assert_eq!(k.step(&y), first);
}
