//! Singular H∞ problems: a mixed-sensitivity plant without a control weight (D12 = 0, its
//! infimum known analytically from its right-half-plane zero) and a plant with a noise-free
//! measurement (D21 = 0) are certified by the automatic choice (the ε-regularisation),
//! re-checked by a frequency sweep, and cross-checked against the LMI route, a different
//! algorithm: the LMI bracket must contain the regularised γ_opt to the LMI narrowing's
//! tolerance. The back-off trades γ for slower controller poles.

// The shared helpers; `assert_gamma_opt` (a 1e-4 comparison with a reference) is not used here.
#[allow(dead_code)]
mod common;

use common::{design_and_check, mat};
use lti::StateSpace;
use synth::hinf::{GammaOptKind, HinfMethod, HinfOptions, synthesize};

/// The mixed-sensitivity plant of `mixsyn(G, WS, [], [])` for G = (1 − s)/(s² + 0.4 s + 1)
/// and WS = 0.5/(s + 0.05): z = WS e, y = e = r − G u. G is strictly proper and there is no
/// control weight, so D12 = 0.
fn mixed_sensitivity_without_control_weight() -> StateSpace {
    // States: G's (x1, x2) in controllable form (G = C (sI − A)⁻¹ B with C = [1, −1]), then
    // WS's x3, driven by e = r − C x.
    let a = mat(3, 3, &[0.0, 1.0, 0.0, -1.0, -0.4, 0.0, -1.0, 1.0, -0.05]);
    let b = mat(3, 2, &[0.0, 0.0, 0.0, 1.0, 1.0, 0.0]);
    let c = mat(2, 3, &[0.0, 0.0, 0.5, -1.0, 1.0, 0.0]);
    let d = mat(2, 2, &[0.0, 0.0, 1.0, 0.0]);
    StateSpace::new(a, b, c, d).unwrap()
}

/// The infimum of `‖WS S‖∞` for a stable G with one zero z in the right half-plane: S(z) = 1
/// for every stabilising controller, so `‖WS S‖∞ ≥ |WS(z)|` (maximum modulus), and the
/// bound is approached (Zames & Francis 1983): |WS(1)| = 0.5/1.05.
const MIXED_SENSITIVITY_INFIMUM: f64 = 0.5 / 1.05;

/// A lightly damped oscillator with force disturbance, position and control penalised, and
/// the position measured without noise (D21 = 0).
fn noise_free_measurement() -> StateSpace {
    let a = mat(2, 2, &[0.0, 1.0, -2.0, -0.5]);
    let b = mat(2, 2, &[0.0, 0.0, 1.0, 1.0]);
    let c = mat(3, 2, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let d = mat(3, 2, &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    StateSpace::new(a, b, c, d).unwrap()
}

/// Relative tolerance of the agreement between the regularised γ_opt and the LMI γ_opt. Both
/// approach the infimum from above, each as far as double precision lets it: the
/// regularisation until the Riccati equations of the smallest ε fail (on the mixed-
/// sensitivity plant its γ_opt converges like √ε and stops 1.4e-2 above the analytic
/// infimum), the LMIs until the SDP no longer finds a strictly feasible point (9e-3 above).
const ROUTES_REL_TOL: f64 = 1e-2;

fn check_against_lmi(name: &str, plant: &StateSpace) {
    let auto = design_and_check(name, plant, 1, 1);
    assert_eq!(
        auto.certificate.method,
        HinfMethod::Regularized,
        "{name}: {}",
        auto.certificate.method_reason
    );
    assert!(
        auto.certificate.method_reason.contains("singular"),
        "{name}: {}",
        auto.certificate.method_reason
    );
    assert_eq!(auto.certificate.gamma_opt_kind, GammaOptKind::Infimum);
    assert!(auto.certificate.regularization.is_some(), "{name}: ε recorded");
    let lmi_options = HinfOptions {
        method: HinfMethod::Lmi,
        ..HinfOptions::default()
    };
    let lmi = synthesize(plant, 1, 1, &lmi_options).unwrap_or_else(|e| panic!("{name}: LMI route: {e}"));
    assert_eq!(lmi.certificate.method, HinfMethod::Lmi);
    let rel = auto.gamma_opt / lmi.gamma_opt - 1.0;
    assert!(
        rel.abs() <= ROUTES_REL_TOL,
        "{name}: regularised γ_opt {:.9e} against the LMI γ_opt {:.9e} ({rel:+.2e})",
        auto.gamma_opt,
        lmi.gamma_opt
    );
    // The LMI controller passes the same independent sweep.
    let closed = lti::interconnect::lft_lower(plant, &lmi.controller, 1, 1).unwrap();
    let (swept, _) = common::sweep(&closed);
    assert!(
        swept <= lmi.gamma * (1.0 + 1e-6),
        "{name}: LMI controller sweep {swept:e} > γ {:e}",
        lmi.gamma
    );
}

#[test]
fn mixed_sensitivity_without_control_weight_is_certified() {
    let plant = mixed_sensitivity_without_control_weight();
    check_against_lmi("D12 = 0", &plant);
    // No certified level lies below the infimum (a check of the certificates that needs no
    // solver), and the regularisation gets within 2e-2 of it.
    let d = design_and_check("D12 = 0", &plant, 1, 1);
    let rel = d.gamma_opt / MIXED_SENSITIVITY_INFIMUM - 1.0;
    assert!(
        (-1e-9..=2e-2).contains(&rel),
        "γ_opt {:.9e} against the analytic infimum |WS(z)| = {MIXED_SENSITIVITY_INFIMUM:.9e} ({rel:+.2e})",
        d.gamma_opt
    );
}

#[test]
fn noise_free_measurement_is_certified() {
    check_against_lmi("D21 = 0", &noise_free_measurement());
}

#[test]
fn forced_riccati_refuses_a_singular_plant_naming_the_rank_and_the_way_out() {
    let options = HinfOptions {
        method: HinfMethod::Riccati,
        ..HinfOptions::default()
    };
    let e = synthesize(&noise_free_measurement(), 1, 1, &options)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("A2") && e.contains("D21") && e.contains("method: Auto"),
        "{e}"
    );
}

#[test]
fn a_larger_backoff_gives_slower_controller_poles() {
    let plant = mixed_sensitivity_without_control_weight();
    let fastest = |backoff: f64| {
        let options = HinfOptions {
            gamma_backoff: backoff,
            ..HinfOptions::default()
        };
        let d = synthesize(&plant, 1, 1, &options).unwrap();
        assert!(
            d.gamma_opt <= d.gamma,
            "γ_opt {} above the delivered γ {}",
            d.gamma_opt,
            d.gamma
        );
        d.certificate.conditioning.fastest_pole
    };
    let (tight, loose) = (fastest(0.01), fastest(0.5));
    assert!(
        loose < tight,
        "back-off 0.5: fastest controller pole {loose:.3e}, not below back-off 0.01's {tight:.3e}"
    );
}
