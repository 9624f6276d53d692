//! The second half of the hard plants of `hinf_hard_plants.rs` (whose documentation
//! describes the reference routes, the assumption checks and what each test asserts):
//! plant 3, an active suspension with a small D21, and plant 4, a zero optimum by exact
//! cancellation.

// The plant entries are written as the reference script prints them, 17 significant digits
// (`{:.16e}`), so that they can be compared with its output character for character; each
// parses to the same f64 as the script's value.
#![allow(clippy::excessive_precision)]

use lti::StateSpace;

mod common;
use common::*;

/// Plant 3 (8 states): an active-suspension quarter car (ms = 290 kg, mu = 59 kg,
/// ks = 16812 N/m, bs = 1000 N s/m, kt = 190000 N/m) with a force actuator of time constant 1 ms,
/// a coloured road (road velocity = 0.3/(s + 6) · white noise), a load force on the body, a
/// comfort weight (s + 20)/(s + 60) on body acceleration and a quasi-integral ride-height weight
/// (s + 0.5)/(s + 2.6e-4) on suspension travel. States [zs − zu, żs, zu − zr, żu, F (kN), road,
/// W_h, W_acc]; poles from −2.6e-4 to −1e3. w = [road noise, load (100 N), n1, n2],
/// u = force command (kN); z = [W_acc a_s; W_h (zs − zu); 10 (zu − zr); 0.2 u];
/// y = [zs − zu + 1e-3 n1; a_s/10 + 1e-3 n2] (D21 carries the 1e-3 sensor noise), D12 = [0; 0; 0; 0.2].
/// A4's only invariant zero is −1e3 (A3 has none). γ_opt is set at ω = 0. γ_ref = 1.8964627472.
fn plant3() -> StateSpace {
    let a = mat(
        8,
        8,
        &[
            0.0,
            1.0000000000000000e+00,
            0.0,
            -1.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.7972413793103449e+01,
            -3.4482758620689653e+00,
            0.0,
            3.4482758620689653e+00,
            3.4482758620689653e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+00,
            0.0,
            -1.0000000000000000e+00,
            0.0,
            0.0,
            2.8494915254237287e+02,
            1.6949152542372882e+01,
            -3.2203389830508477e+03,
            -1.6949152542372882e+01,
            -1.6949152542372882e+01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -1.0000000000000000e+03,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -6.0000000000000000e+00,
            0.0,
            0.0,
            1.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -2.5999999999999998e-04,
            0.0,
            -5.7972413793103449e+01,
            -3.4482758620689653e+00,
            0.0,
            3.4482758620689653e+00,
            3.4482758620689653e+00,
            0.0,
            0.0,
            -6.0000000000000000e+01,
        ],
    );
    let b = mat(
        8,
        5,
        &[
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            3.4482758620689657e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+03,
            3.0000000000000004e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            3.4482758620689657e-01,
            0.0,
            0.0,
            0.0,
        ],
    );
    let c = mat(
        6,
        8,
        &[
            -5.7972413793103449e+01,
            -3.4482758620689653e+00,
            0.0,
            3.4482758620689653e+00,
            3.4482758620689653e+00,
            0.0,
            0.0,
            -4.0000000000000000e+01,
            1.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            4.9974000000000002e-01,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.7972413793103446e+00,
            -3.4482758620689652e-01,
            0.0,
            3.4482758620689652e-01,
            3.4482758620689652e-01,
            0.0,
            0.0,
            0.0,
        ],
    );
    let d = mat(
        6,
        5,
        &[
            0.0,
            3.4482758620689657e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            2.0000000000000001e-01,
            0.0,
            0.0,
            1.0000000000000000e-03,
            0.0,
            0.0,
            0.0,
            3.4482758620689655e-02,
            0.0,
            1.0000000000000000e-03,
            0.0,
        ],
    );
    StateSpace::new(a, b, c, d).unwrap()
}

/// Plant 4 (1 state): ẋ = −2x + w + u, z = x + u, y = x + w (D12 = 1, D21 = 1: regular).
/// γ_opt = 0 analytically: with G11 = 1/(s+2), G12 = G21 = (s+3)/(s+2) (biproper, zero at −3) and
/// G22 = 1/(s+2) stable, every stabilising controller is K = Q(1 + G22 Q)⁻¹ with Q stable and
/// T_zw = G11 + G12 Q G21; Q = −G11/(G12 G21) = −(s+2)/(s+3)² is stable and proper, so T_zw = 0
/// is attained. In the Riccati terms: A − B2 D12⁻¹ C1 = A − B1 D21⁻¹ C2 = −3 is stable, so
/// X∞ = Y∞ = 0 solve both Riccati equations at every γ > 0 and every γ > 0 is feasible.
/// A3/A4: the only invariant zero of each pencil is −3.
fn plant4() -> StateSpace {
    let a = mat(1, 1, &[-2.0000000000000000e+00]);
    let b = mat(1, 2, &[1.0000000000000000e+00, 1.0000000000000000e+00]);
    let c = mat(2, 1, &[1.0000000000000000e+00, 1.0000000000000000e+00]);
    let d = mat(2, 2, &[0.0, 1.0000000000000000e+00, 1.0000000000000000e+00, 0.0]);
    StateSpace::new(a, b, c, d).unwrap()
}
// The tests. References: route (b), the upper end of its bisection bracket (a feasible γ),
// which the other two routes bracket or agree with as stated per plant.
#[test]
fn active_suspension_small_d21() {
    // (a) SB10AD 1.89646274697434, (b) Riccati (1.896462747019, 1.896462747172],
    // (c) LMI 1.896462632 (Clarabel: optimal_inaccurate; −6.1e-8 relative).
    // SB10AD job=4 at 1.0005 γ_ref: closed loop stable, ‖·‖∞ = 1.896490458 at ω = 0
    // = 1.000015 γ_ref (the optimum is set at DC by the quasi-integral ride-height weight
    // against the 1e-3 sensor noise).
    let reference = 1.896_462_747_172_138_5;
    let design = design_and_check("active suspension", &plant3(), 2, 1);
    assert_gamma_opt("active suspension", &design, reference);
}

#[test]
fn exact_cancellation_zero_optimum() {
    // γ_opt = 0: (a) SB10AD bisects down to 5.7e-13, (b) every γ down to 1e-12 is feasible
    // (X = Y = 0 for every γ > 0), (c) LMI minimum 2.8e-10 (Clarabel: optimal). Central
    // controllers at γ = 1e-2, 1e-4, 1e-6 (own and SB10AD) give closed-loop norms of 2.2e-16.
    // Scale of the problem: ‖P11‖∞ = ‖1/(s + 2)‖∞ = 0.5.
    let scale = 0.5;
    let design = design_and_check("zero optimum", &plant4(), 1, 1);
    assert!(
        design.gamma_opt <= 1e-6 * scale,
        "zero optimum: γ_opt = {:.6e} is not at the floor 1e-6 · ‖P11‖∞ = {:.1e}",
        design.gamma_opt,
        1e-6 * scale
    );
}
