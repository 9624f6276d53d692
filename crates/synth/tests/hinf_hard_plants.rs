//! Four small plants that reproduce four failure classes of the H∞ γ-iteration, each with a
//! reference γ_opt measured by three independent routes (SLICOT SB10AD through slycot; a
//! Riccati bisection on the Glover–Doyle conditions written in numpy/scipy with ordered Schur
//! forms, state balancing and normalisation of D12, D21; the Gahinet–Apkarian projected
//! bounded-real LMIs solved by cvxpy/Clarabel) and a controller that proves the upper side.
//! The measurement is `tests/data/hard_plants_reference.py` (its output is beside it in
//! `hard_plants_reference.out`); CI does not need Python, the numbers are written out here
//! to 17 significant digits.
//!
//! Assumptions A1–A4 were checked in that script for every plant: all four plants are
//! Hurwitz (so A1 holds trivially), D12 has full column rank and D21 full row rank, and the
//! invariant zeros of `[A − sI, B2; C1, D12]` and `[A − sI, B1; C2, D21]` (computed as the
//! unobservable modes of `(A − B2 D12⁺ C1, D12⊥ᵀ C1)` and the uncontrollable modes of
//! `(A − B1 D21⁺ C2, B1 D21⊥)`) are all off the imaginary axis (listed per plant below).
//!
//! Each test asserts: the solver delivers a certified controller, γ_opt agrees with the
//! reference to 1e-4 relative (plant 4: γ_opt = 0, reported at most 1e-6 · ‖P11‖∞), and,
//! independently of the certificate, the closed loop `lft_lower(P, K)` is stable and a dense
//! frequency sweep of it stays at or below the delivered γ (1 + 1e-6).

// The plant entries are written as the reference script prints them, 17 significant digits
// (`{:.16e}`), so that they can be compared with its output character for character; each
// parses to the same f64 as the script's value.
#![allow(clippy::excessive_precision)]

use faer::Mat;
use lti::interconnect::lft_lower;
use lti::{Matrix, StateSpace};
use synth::hinf::{HinfDesign, HinfOptions, synthesize};

/// A `rows × cols` matrix from its entries in row-major order.
fn mat(rows: usize, cols: usize, entries: &[f64]) -> Matrix {
    assert_eq!(entries.len(), rows * cols);
    Mat::from_fn(rows, cols, |i, j| entries[i * cols + j])
}

/// Largest σ̄ of `g` over ω = 0 and a logarithmic grid spanning the plants' time scales
/// (poles from −2e-7 to −1e3): a lower bound of ‖g‖∞ computed without the level-set method.
fn sweep(g: &StateSpace) -> (f64, f64) {
    lti::hinf_norm::grid_lower_bound(g, 1e-9, 1e6, 6000).unwrap()
}

/// Synthesises with the default options and checks what every plant must satisfy whatever
/// its γ_opt: a certified controller, a stable closed loop, and a sweep within the delivered γ.
fn design_and_check(name: &str, plant: &StateSpace, nmeas: usize, ncon: usize) -> HinfDesign {
    let design = synthesize(plant, nmeas, ncon, &HinfOptions::default())
        .unwrap_or_else(|e| panic!("{name}: synthesis failed: {e}"));
    let c = &design.certificate;
    assert!(
        c.closed_loop_abscissa < 0.0 && c.norm_over_gamma <= 1.0 + 1e-6,
        "{name}: certificate does not hold: {c:?}"
    );
    let closed = lft_lower(plant, &design.controller, nmeas, ncon).unwrap();
    let abscissa = closed.spectral_abscissa().unwrap();
    assert!(
        abscissa < 0.0,
        "{name}: closed loop unstable (abscissa {abscissa:e})"
    );
    let (swept, at) = sweep(&closed);
    assert!(
        swept <= design.gamma * (1.0 + 1e-6),
        "{name}: sweep {swept:.9e} at ω = {at:e} exceeds the delivered γ = {:.9e}",
        design.gamma
    );
    design
}

/// `|γ_opt / γ_ref − 1| ≤ 1e-4`.
fn assert_gamma_opt(name: &str, design: &HinfDesign, reference: f64) {
    let rel = (design.gamma_opt / reference - 1.0).abs();
    assert!(
        rel <= 1e-4,
        "{name}: γ_opt = {:.12e}, reference {reference:.12e} (relative error {rel:.3e})",
        design.gamma_opt
    );
}

/// Plant 1 (8 states): Johansson's quadruple tank in its minimum-phase setting at an operating
/// point of our own (valve splits γ1 = 0.65, γ2 = 0.70, pumps at 3.0 V and 3.2 V; tank time
/// constants 55.0, 110.4, 18.2, 35.1 s), as MATLAB's augw builds the mixed-sensitivity problem:
/// z1 = Ws (w − G u), z2 = Wu u, z3 = Wt G u, y = w − G u, with Ws = diag(100(s+1)/(1000s+1),
/// 80(s+0.8)/(800s+0.8)), Wu = 0.01 I, Wt = diag((10s+0.1)/(s+1), (10s+0.12)/(s+1.2)).
/// D12 = [0; 0.01 I; 0] (the small D12 that hides the optimum), D11 = [0.1 I; 0; 0], D21 = I.
/// States [tanks 1–4; Ws; Wt]; inputs [w (2); u (2)]; outputs [z1 (2); z2 (2); z3 (2); y (2)].
/// A3 has no invariant zeros; A4's are the (stable) poles −0.0549 … −1.2.
/// γ_ref = 0.95307011412.
fn plant1() -> StateSpace {
    let a = mat(
        8,
        8,
        &[
            -1.8189920769790990e-02,
            0.0,
            5.4917610607675894e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -9.0543299168219654e-03,
            0.0,
            2.8486245173745171e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.4917610607675894e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -2.8486245173745171e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.0000000000000000e-01,
            0.0,
            0.0,
            0.0,
            -1.0000000000000000e-03,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.0000000000000000e-01,
            0.0,
            0.0,
            0.0,
            -8.0000000000000004e-04,
            0.0,
            0.0,
            5.0000000000000000e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -1.0000000000000000e+00,
            0.0,
            0.0,
            5.0000000000000000e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -1.2000000000000000e+00,
        ],
    );
    let b = mat(
        8,
        4,
        &[
            0.0,
            0.0,
            7.7303571428571444e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            7.3281249999999992e-02,
            0.0,
            0.0,
            0.0,
            3.5892857142857150e-02,
            0.0,
            0.0,
            3.6421874999999999e-02,
            0.0,
            1.0000000000000000e+00,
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
            0.0,
            0.0,
            0.0,
        ],
    );
    let c = mat(
        8,
        8,
        &[
            -5.0000000000000003e-02,
            0.0,
            0.0,
            0.0,
            9.9900000000000003e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.0000000000000003e-02,
            0.0,
            0.0,
            0.0,
            7.9920000000000005e-02,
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
            0.0,
            5.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -9.9000000000000004e+00,
            0.0,
            0.0,
            5.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -1.1879999999999999e+01,
            -5.0000000000000000e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -5.0000000000000000e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
    );
    let d = mat(
        8,
        4,
        &[
            1.0000000000000001e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000001e-01,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e-02,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e-02,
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
            1.0000000000000000e+00,
            0.0,
            0.0,
        ],
    );
    StateSpace::new(a, b, c, d).unwrap()
}

/// Plant 2 (3 states): an antenna-azimuth-like DC servo with its position integrator moved to
/// −1e-5 (θ̇ = −1e-5 θ + ω), a large inertia (ω̇ = −0.12 ω + u + d) and a quasi-integral
/// performance weight Ws = (0.5 s + 0.01)/(s + 2e-7) on e = −θ: poles −2e-7, −1e-5, −0.12.
/// w = [d; n], z = [Ws e; 10 u], y = θ + 1e-4 n: D12 = [0; 10], D21 = [0 1e-4], D11 = 0.
/// Neither pencil of A3/A4 has invariant zeros. The optimum is interior (closed-loop peak at
/// ω ≈ 1.3e-2 rad/s). γ_ref = 10.001214421.
fn plant2() -> StateSpace {
    let a = mat(
        3,
        3,
        &[
            -1.0000000000000001e-05,
            1.0000000000000000e+00,
            0.0,
            0.0,
            -1.2000000000000000e-01,
            0.0,
            -1.0000000000000000e+00,
            0.0,
            -1.9999999999999999e-07,
        ],
    );
    let b = mat(
        3,
        3,
        &[
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+00,
            0.0,
            1.0000000000000000e+00,
            0.0,
            0.0,
            0.0,
        ],
    );
    let c = mat(
        3,
        3,
        &[
            -5.0000000000000000e-01,
            0.0,
            9.9999000000000008e-03,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+00,
            0.0,
            0.0,
        ],
    );
    let d = mat(
        3,
        3,
        &[
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0000000000000000e+01,
            0.0,
            1.0000000000000000e-04,
            0.0,
        ],
    );
    StateSpace::new(a, b, c, d).unwrap()
}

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

// ---------------------------------------------------------------------------------------------
// The tests. References: route (b), the upper end of its bisection bracket (a feasible γ),
// which the other two routes bracket or agree with as stated per plant.

#[test]
fn quadruple_tank_mixed_sensitivity() {
    // (a) SB10AD 9.5307011410295e-1, (b) Riccati (9.530701140580e-1, 9.530701141219e-1],
    // (c) LMI 9.530719134e-1 (Clarabel: optimal_inaccurate; +1.9e-6 relative).
    // SB10AD job=4 at 1.0005 γ_ref: closed loop stable, ‖·‖∞ = 9.535464323e-1
    // (control.norm and a sweep agree) = 1.000500 γ_ref.
    let reference = 9.530_701_141_218_970e-1;
    let design = design_and_check("quadruple tank", &plant1(), 2, 2);
    assert_gamma_opt("quadruple tank", &design, reference);
}

#[test]
fn slow_servo_near_origin_poles() {
    // (a) SB10AD 1.00012144201601e1, (b) Riccati (1.000121442003e1, 1.000121442083e1],
    // (c) LMI 1.000216146e1 (Clarabel: optimal_inaccurate; +9.5e-5 relative).
    // Own central controller and SB10AD job=4 at 1.0005 γ_ref: closed loop stable,
    // ‖·‖∞ = 1.000621255e1 at ω = 1.29e-2 rad/s = 1.000500 γ_ref.
    let reference = 1.000_121_442_083_359_7e1;
    let design = design_and_check("slow servo", &plant2(), 1, 1);
    assert_gamma_opt("slow servo", &design, reference);
}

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
