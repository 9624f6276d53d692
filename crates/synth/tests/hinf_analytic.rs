//! γ_opt against values worked out independently of the synthesis code, and the delivered
//! controllers checked by a closed-loop frequency sweep written here.
//!
//! - A scalar family `ẋ = a x + b1 w1 + b2 u`, `z = [c1 x; u]`, `y = c2 x + w2`, for which the
//!   two H∞ Riccati equations are scalar quadratics with closed-form stabilising roots;
//!   γ_opt is found by a bisection here on those closed forms.
//! - The example plant, whose γ_opt is found here by a second route: the
//!   Doyle–Glover–Khargonekar–Francis conditions (D11 = 0, normalised D12, D21) with the two
//!   Riccati equations solved by eigenvectors of the Hamiltonians (Potter's method, faer's
//!   eigendecomposition), not by the crate's matrix-sign solver.
//! - Cases with D11 ≠ 0 and D22 ≠ 0 (loop shifting), checked by the certificate, by the
//!   sweep and by infeasibility just below γ_opt.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, c64};
use lti::interconnect::{Partition, lft_lower};
use lti::{Matrix, StateSpace};
use synth::hinf::{HinfDesign, HinfError, HinfOptions, riccati_pair, synthesize};

type CMat = Mat<c64>;

fn example_plant() -> StateSpace {
    StateSpace::from_rows(
        &[vec![-1.0, 2.0], vec![0.0, -3.0]],
        &[vec![1.0, 0.0, 1.0], vec![0.0, 1.0, 1.0]],
        &[vec![1.0, 0.0], vec![0.0, 0.0], vec![0.0, 1.0]],
        &[vec![0.0, 0.0, 0.0], vec![0.0, 0.0, 1.0], vec![0.0, 1.0, 0.0]],
    )
    .unwrap()
}

// ---------------------------------------------------------------------------------------------
// Scalar family.

#[derive(Debug, Clone, Copy)]
struct Scalar {
    a: f64,
    b1: f64,
    b2: f64,
    c1: f64,
    c2: f64,
}

impl Scalar {
    /// `[[a, b1, 0, b2], [c1, d11, 0, 0], [0, 0, 0, 1], [c2, 0, 1, d22]]`: w = [w1; w2],
    /// z = [c1 x + d11 w1; u], y = c2 x + w2 + d22 u.
    fn plant(&self, d11: f64, d22: f64) -> StateSpace {
        StateSpace::from_rows(
            &[vec![self.a]],
            &[vec![self.b1, 0.0, self.b2]],
            &[vec![self.c1], vec![0.0], vec![self.c2]],
            &[vec![d11, 0.0, 0.0], vec![0.0, 0.0, 1.0], vec![0.0, 1.0, d22]],
        )
        .unwrap()
    }
}

/// Stabilising root of `2aX + rX² + q = 0` (q > 0) when it exists and is positive:
/// `a + rX = −√Δ`, `Δ = a² − rq`, `X = q/(√Δ − a)`. `None` when Δ ≤ 0 (Hamiltonian eigenvalues
/// on the imaginary axis) or `√Δ ≤ a` (the stabilising root is negative, or for r = 0, a ≥ 0,
/// there is none).
fn positive_stabilising_root(a: f64, r: f64, q: f64) -> Option<f64> {
    let delta = a * a - r * q;
    if delta <= 0.0 {
        return None;
    }
    let den = delta.sqrt() - a;
    (den > 0.0).then(|| q / den)
}

/// The DGKF test at γ for the scalar family (D11 = 0):
/// `2aX + X²(b1²/γ² − b2²) + c1² = 0`, `2aY + Y²(c1²/γ² − c2²) + b1² = 0`, `XY < γ²`.
fn scalar_feasible(p: &Scalar, gamma: f64) -> bool {
    let g2 = gamma * gamma;
    let x = positive_stabilising_root(p.a, p.b1 * p.b1 / g2 - p.b2 * p.b2, p.c1 * p.c1);
    let y = positive_stabilising_root(p.a, p.c1 * p.c1 / g2 - p.c2 * p.c2, p.b1 * p.b1);
    matches!((x, y), (Some(x), Some(y)) if x * y < g2)
}

/// Geometric bisection on a monotone feasibility test, to `1e-13` relative.
fn bisect(feasible: impl Fn(f64) -> bool) -> f64 {
    let mut hi = 1.0;
    while !feasible(hi) {
        hi *= 2.0;
        assert!(hi < 1e12, "no feasible γ found");
    }
    let mut lo = hi;
    while feasible(lo) {
        lo *= 0.5;
        assert!(lo > 1e-12, "no infeasible γ found");
    }
    while hi / lo - 1.0 > 1e-13 {
        let mid = (lo * hi).sqrt();
        if feasible(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

const FAMILY: [Scalar; 8] = [
    Scalar {
        a: -1.0,
        b1: 1.0,
        b2: 1.0,
        c1: 1.0,
        c2: 1.0,
    },
    Scalar {
        a: 1.0,
        b1: 1.0,
        b2: 1.0,
        c1: 1.0,
        c2: 1.0,
    },
    Scalar {
        a: 2.0,
        b1: 0.5,
        b2: 3.0,
        c1: 2.0,
        c2: 0.7,
    },
    Scalar {
        a: -0.5,
        b1: 2.0,
        b2: 0.3,
        c1: 1.5,
        c2: 4.0,
    },
    Scalar {
        a: 0.0,
        b1: 1.0,
        b2: 1.0,
        c1: 1.0,
        c2: 1.0,
    },
    Scalar {
        a: -3.0,
        b1: 1.0,
        b2: 0.1,
        c1: 5.0,
        c2: 0.2,
    },
    Scalar {
        a: 5.0,
        b1: 0.2,
        b2: -1.0,
        c1: 3.0,
        c2: -2.0,
    },
    Scalar {
        a: 0.3,
        b1: 10.0,
        b2: 0.05,
        c1: 0.1,
        c2: 20.0,
    },
];

#[test]
fn scalar_family_gamma_opt_matches_closed_form() {
    for p in FAMILY {
        let exact = bisect(|g| scalar_feasible(&p, g));
        let plant = p.plant(0.0, 0.0);
        let d = synthesize(&plant, 1, 1, &HinfOptions::default()).unwrap_or_else(|e| panic!("{p:?}: {e}"));
        let rel = d.gamma_opt / exact - 1.0;
        println!(
            "{p:?}: analytic γ_opt {exact:.12e}, computed {:.12e} (rel {rel:+.2e})",
            d.gamma_opt
        );
        assert!(
            rel.abs() <= 1e-6,
            "{p:?}: γ_opt {} vs analytic {exact} (rel {rel:.3e})",
            d.gamma_opt
        );
        // The search returns a feasible level: not below the optimum beyond rounding.
        assert!(
            rel >= -1e-9,
            "{p:?}: γ_opt {} below the analytic {exact}",
            d.gamma_opt
        );
        check_delivered(&plant, 1, 1, &d, exact, &format!("{p:?}"));

        // The family is already normalised (D12 = [0; 1], D21 = [0 1]), so riccati_pair applies
        // to its partition directly: infeasible just below γ_opt, feasible just above.
        let part = Partition::of(&plant, 1, 1).unwrap();
        assert!(
            riccati_pair(&part, exact * (1.0 - 1e-3)).is_err(),
            "{p:?}: γ_opt(1 − 1e-3) accepted"
        );
        assert!(
            riccati_pair(&part, exact * (1.0 - 1e-5)).is_err(),
            "{p:?}: γ_opt(1 − 1e-5) accepted"
        );
        assert!(
            riccati_pair(&part, exact * (1.0 + 1e-5)).is_ok(),
            "{p:?}: γ_opt(1 + 1e-5) rejected"
        );
        // And through the public options: a range entirely below γ_opt is infeasible.
        expect_infeasible(
            &plant,
            1,
            1,
            (0.5 * exact, exact * (1.0 - 1e-3)),
            &format!("{p:?}"),
        );
    }
}

#[test]
fn unit_scalar_family_closed_form() {
    // b1 = b2 = c1 = c2 = 1: X = Y by symmetry and the coupling XY < γ² binds, X(γ) = γ, which
    // in 2aX + X²(1/γ² − 1) + 1 = 0 gives γ² − 2aγ − 2 = 0: γ_opt = a + √(a² + 2)
    // (√3 − 1, √2, √3 + 1 for a = −1, 0, 1).
    for a in [-2.0f64, -1.0, 0.0, 0.5, 1.0, 3.0] {
        let p = Scalar {
            a,
            b1: 1.0,
            b2: 1.0,
            c1: 1.0,
            c2: 1.0,
        };
        let exact = a + (a * a + 2.0).sqrt();
        assert!(
            (bisect(|g| scalar_feasible(&p, g)) / exact - 1.0).abs() < 1e-12,
            "a = {a}"
        );
        let d = synthesize(&p.plant(0.0, 0.0), 1, 1, &HinfOptions::default()).unwrap();
        let rel = d.gamma_opt / exact - 1.0;
        assert!(
            (-1e-9..=1e-6).contains(&rel),
            "a = {a}: γ_opt {} vs {exact} (rel {rel:.3e})",
            d.gamma_opt
        );
    }
}

#[test]
fn scalar_family_with_d22_matches_closed_form() {
    // Loop shifting: u = K y with y = c2 x + w2 + d22 u is the same problem as d22 = 0 with the
    // controller K (I + d22 K)⁻¹, so γ_opt is unchanged.
    for (p, d22) in [
        (FAMILY[0], 0.5),
        (FAMILY[1], -2.0),
        (FAMILY[2], 0.3),
        (FAMILY[6], 1.5),
    ] {
        let exact = bisect(|g| scalar_feasible(&p, g));
        let plant = p.plant(0.0, d22);
        let d = synthesize(&plant, 1, 1, &HinfOptions::default()).unwrap_or_else(|e| panic!("{p:?}: {e}"));
        let rel = d.gamma_opt / exact - 1.0;
        println!(
            "{p:?}, d22 = {d22}: analytic γ_opt {exact:.12e}, computed {:.12e} (rel {rel:+.2e})",
            d.gamma_opt
        );
        assert!((-1e-9..=1e-6).contains(&rel), "{p:?}, d22 = {d22}: rel {rel:.3e}");
        check_delivered(&plant, 1, 1, &d, exact, &format!("{p:?}, d22 = {d22}"));
        expect_infeasible(
            &plant,
            1,
            1,
            (0.5 * exact, exact * (1.0 - 1e-3)),
            &format!("{p:?}, d22"),
        );
    }
}

#[test]
fn scalar_family_with_d11() {
    // z1 = c1 x + d w1 (D11 ≠ 0, no closed form here). What holds for every stabilising K is
    // ‖P ⋆ K‖∞ ≥ γ_opt > |d| (the D11 bound), and for the delivered K ‖P ⋆ K‖∞ ≤ γ: both are
    // checked with the sweep written here. γ_opt is confirmed from below by the infeasibility
    // of a range just under it and from above by a controller designed 1e-4 above it whose
    // swept norm is within 1e-3 of γ_opt.
    for (p, d11) in [
        (FAMILY[0], 0.5),
        (FAMILY[1], 2.0),
        (FAMILY[3], -1.0),
        (FAMILY[4], 0.9),
    ] {
        let plant = p.plant(d11, 0.0);
        let d = synthesize(&plant, 1, 1, &HinfOptions::default()).unwrap_or_else(|e| panic!("{p:?}: {e}"));
        println!(
            "{p:?}, d11 = {d11}: γ_opt {:.12e}, delivered γ {:.12e}",
            d.gamma_opt, d.gamma
        );
        assert!(d.gamma_opt > d11.abs());
        check_delivered(&plant, 1, 1, &d, d.gamma_opt, &format!("{p:?}, d11 = {d11}"));
        expect_infeasible(
            &plant,
            1,
            1,
            (0.5 * d.gamma_opt, d.gamma_opt * (1.0 - 1e-3)),
            "d11",
        );
        // γ_opt also confirmed from above by the controller delivered at a tight level.
        let tight = synthesize(
            &plant,
            1,
            1,
            &HinfOptions {
                gamma_backoff: 1e-4,
                ..Default::default()
            },
        )
        .unwrap();
        let sweep = closed_loop_sweep(&plant, 1, 1, &tight.controller);
        assert!(
            sweep <= d.gamma_opt * (1.0 + 1e-3),
            "{p:?}, d11 = {d11}: tight controller {sweep}"
        );
    }
    // With D12, D21 as in the family the D11 bound is |d| exactly; with both a d11 that large
    // and a weak plant the optimum sits on it: a = −1, b1 = c1 = 1e-3 (almost no dynamics from
    // w1 to z1), d = 2: γ_opt ≈ 2.
    let p = Scalar {
        a: -1.0,
        b1: 1e-3,
        b2: 1.0,
        c1: 1e-3,
        c2: 1.0,
    };
    let d = synthesize(&p.plant(2.0, 0.0), 1, 1, &HinfOptions::default()).unwrap();
    assert!((d.gamma_opt / 2.0 - 1.0).abs() < 1e-5, "γ_opt {}", d.gamma_opt);
}

// ---------------------------------------------------------------------------------------------
// Checks of a delivered controller.

fn expect_infeasible(plant: &StateSpace, nmeas: usize, ncon: usize, range: (f64, f64), what: &str) {
    let opts = HinfOptions {
        gamma_range: Some(range),
        ..Default::default()
    };
    match synthesize(plant, nmeas, ncon, &opts) {
        Err(HinfError::Infeasible { gamma_max, .. }) => assert_eq!(gamma_max, range.1, "{what}"),
        other => panic!(
            "{what}: range {range:?} below γ_opt: expected Infeasible, got {:?}",
            other.map(|d| d.gamma)
        ),
    }
}

/// `C (sI − A)⁻¹ B + D` with faer's complex LU.
fn tf(g: &StateSpace, s: c64) -> CMat {
    let cx = |m: &Matrix| CMat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let n = g.nstates();
    if n == 0 {
        return cx(g.d());
    }
    let si_a = CMat::from_fn(n, n, |i, j| {
        let v = c64::new(-g.a()[(i, j)], 0.0);
        if i == j { v + s } else { v }
    });
    cx(g.c()) * si_a.as_ref().partial_piv_lu().inverse() * cx(g.b()) + cx(g.d())
}

/// `σ̄(T(jω))` of the closed loop `T = P ⋆ K`, evaluated from the realization of
/// `lti::interconnect::lft_lower` (itself checked against `P11 + P12 K (I − P22 K)⁻¹ P21` in
/// `crates/lti/tests/interconnect.rs`; the realization is used here because the plants may have
/// poles on the imaginary axis, where `P(jω)` does not exist) with faer's LU and SVD.
fn closed_loop_sigma(cl: &StateSpace, omega: f64) -> f64 {
    tf(cl, c64::new(0.0, omega)).singular_values().unwrap()[0]
}

/// Largest closed-loop σ̄ over a log grid 1e-4 … 1e5 rad/s (plus 0 and 1e9), every local
/// maximum refined by golden-section search.
fn closed_loop_sweep(p: &StateSpace, nmeas: usize, ncon: usize, k: &StateSpace) -> f64 {
    let cl = lft_lower(p, k, nmeas, ncon).unwrap();
    let f = |w: f64| closed_loop_sigma(&cl, w);
    let points = 3000;
    let grid: Vec<f64> = (0..points)
        .map(|i| 10f64.powf(-4.0 + 9.0 * i as f64 / (points - 1) as f64))
        .collect();
    let vals: Vec<f64> = grid.iter().map(|&w| f(w)).collect();
    let mut best = f(0.0).max(f(1e9));
    for i in 0..points {
        best = best.max(vals[i]);
        if i > 0 && i + 1 < points && vals[i] >= vals[i - 1] && vals[i] >= vals[i + 1] {
            let (mut lo, mut hi) = (grid[i - 1], grid[i + 1]);
            let r = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..70 {
                let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
                if f(x1) > f(x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            best = best.max(f(0.5 * (lo + hi)));
        }
    }
    best
}

/// The delivered controller stabilises, its certificate holds, and the sweep gives
/// `γ_opt (1 − 1e-6) ≤ ‖P ⋆ K‖∞ ≤ γ (1 + 1e-6)`.
fn check_delivered(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    d: &HinfDesign,
    gamma_opt: f64,
    what: &str,
) {
    let c = &d.certificate;
    assert_eq!(c.gamma, d.gamma, "{what}");
    assert_eq!(c.gamma_opt, d.gamma_opt, "{what}");
    assert!(d.gamma > d.gamma_opt, "{what}");
    assert!(c.norm_over_gamma <= 1.0 + 1e-6, "{what}: {c:?}");
    // Closed-loop poles, from the eigenvalues of the LFT's A (faer directly).
    let cl = lft_lower(plant, &d.controller, nmeas, ncon).unwrap();
    let abscissa = cl
        .a()
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(abscissa < 0.0, "{what}: closed loop unstable ({abscissa})");
    assert!(
        c.closed_loop_abscissa < 0.0
            && (c.closed_loop_abscissa - abscissa).abs() <= 1e-6 * abscissa.abs().max(1.0)
    );
    let sweep = closed_loop_sweep(plant, nmeas, ncon, &d.controller);
    println!(
        "{what}: sweep ‖P⋆K‖∞ = {sweep:.12e}, γ = {:.12e}, γ_opt = {gamma_opt:.12e}",
        d.gamma
    );
    assert!(
        sweep <= d.gamma * (1.0 + 1e-6),
        "{what}: sweep {sweep} above γ = {}",
        d.gamma
    );
    assert!(
        sweep >= gamma_opt * (1.0 - 1e-6),
        "{what}: sweep {sweep} below γ_opt = {gamma_opt}"
    );
    assert!(
        (sweep - c.closed_loop_hinf_norm).abs() <= 1e-6 * sweep,
        "{what}: sweep {sweep} vs certificate {}",
        c.closed_loop_hinf_norm
    );
}

// ---------------------------------------------------------------------------------------------
// Second route for D11 = 0 plants with D12 = [0; I], D21 = [0 I]: DGKF by Potter's method.

fn ric_potter(a: &Matrix, r: &Matrix, q: &Matrix) -> Option<Matrix> {
    // H = [A R; −Q −Aᵀ]; X = U₂U₁⁻¹ from the eigenvectors of the n stable eigenvalues.
    let n = a.nrows();
    let h = Matrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => r[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    });
    let evd = h.eigen().ok()?;
    let (u, s) = (evd.U(), evd.S());
    let scale = h.norm_l2();
    let stable: Vec<usize> = (0..2 * n).filter(|&k| s[k].re < 0.0).collect();
    if stable.len() != n || (0..2 * n).any(|k| s[k].re.abs() <= 1e-10 * scale) {
        return None;
    }
    let u1 = CMat::from_fn(n, n, |i, j| u[(i, stable[j])]);
    let u2 = CMat::from_fn(n, n, |i, j| u[(n + i, stable[j])]);
    let sv = u1.singular_values().ok()?;
    if sv[n - 1] <= 1e-12 * sv[0] {
        return None;
    }
    let x = u2 * u1.as_ref().partial_piv_lu().inverse();
    Some(Matrix::from_fn(n, n, |i, j| 0.5 * (x[(i, j)].re + x[(j, i)].re)))
}

/// The DGKF conditions (Zhou, Doyle & Glover, §17.2, D11 = 0, D12ᵀD12 = I, D21D21ᵀ = I):
/// `X = Ric[A − B2D12ᵀC1, γ⁻²B1B1ᵀ − B2B2ᵀ; −C1ᵀD⊥D⊥ᵀC1, ·] ≥ 0`, the dual `Y ≥ 0`, ρ(XY) < γ².
fn dgkf_feasible(p: &Partition, gamma: f64) -> bool {
    let g2 = gamma * gamma;
    let nz = p.nz();
    let nw = p.nw();
    let eye = |k: usize| Matrix::from_fn(k, k, |i, j| if i == j { 1.0 } else { 0.0 });
    let ax = &p.a - &p.b2 * p.d12.transpose() * &p.c1;
    let rx = &p.b1 * p.b1.transpose() * (1.0 / g2) - &p.b2 * p.b2.transpose();
    let qx = p.c1.transpose() * (eye(nz) - &p.d12 * p.d12.transpose()) * &p.c1;
    let ay = (&p.a - &p.b1 * p.d21.transpose() * &p.c2).transpose().to_owned();
    let ry = p.c1.transpose() * &p.c1 * (1.0 / g2) - p.c2.transpose() * &p.c2;
    let qy = &p.b1 * (eye(nw) - p.d21.transpose() * &p.d21) * p.b1.transpose();
    let (Some(x), Some(y)) = (ric_potter(&ax, &rx, &qx), ric_potter(&ay, &ry, &qy)) else {
        return false;
    };
    let psd = |m: &Matrix| {
        let e = m.as_ref().self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        e[0] >= -1e-10 * e.last().unwrap().abs().max(1e-300)
    };
    if !psd(&x) || !psd(&y) {
        return false;
    }
    let rho = (&x * &y)
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    rho < g2
}

#[test]
fn potter_route_agrees_with_the_scalar_closed_form() {
    // Sanity check of the second route itself before it is used on the example.
    for p in FAMILY {
        let part = Partition::of(&p.plant(0.0, 0.0), 1, 1).unwrap();
        let exact = bisect(|g| scalar_feasible(&p, g));
        let potter = bisect(|g| dgkf_feasible(&part, g));
        assert!(
            (potter / exact - 1.0).abs() < 1e-8,
            "{p:?}: Potter {potter} vs closed form {exact}"
        );
    }
}

#[test]
fn example_design_is_certified() {
    let plant = example_plant();
    let d = synthesize(&plant, 1, 1, &HinfOptions::default()).unwrap();
    // Second route: DGKF with Potter's method, bisected here. D12 = [0; 1], D21 = [0 1] and
    // D11 = 0 in the example as given, so the partition is already normalised.
    let part = Partition::of(&plant, 1, 1).unwrap();
    let exact = bisect(|g| dgkf_feasible(&part, g));
    let rel = d.gamma_opt / exact - 1.0;
    println!(
        "example: γ_opt by Potter/DGKF {exact:.12e}, computed {:.12e} (rel {rel:+.2e})",
        d.gamma_opt
    );
    assert!(
        (-1e-9..=1e-6).contains(&rel),
        "example: γ_opt {} vs {exact} (rel {rel:.3e})",
        d.gamma_opt
    );
    check_delivered(&plant, 1, 1, &d, exact, "example");
    expect_infeasible(&plant, 1, 1, (0.5 * exact, exact * (1.0 - 1e-3)), "example");
    assert!(riccati_pair(&part, exact * (1.0 - 1e-4)).is_err());
    assert!(riccati_pair(&part, exact * (1.0 + 1e-4)).is_ok());
    // A range that contains γ_opt finds it too.
    let ranged = synthesize(
        &plant,
        1,
        1,
        &HinfOptions {
            gamma_range: Some((0.5 * exact, 2.0 * exact)),
            ..Default::default()
        },
    )
    .unwrap();
    assert!((ranged.gamma_opt / exact - 1.0).abs() <= 1e-6);
}
