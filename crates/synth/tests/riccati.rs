//! CARE `AᵀX + XA + XRX + Q = 0` and the bounded-real lemma against solutions worked out here.

use lti::{Matrix, StateSpace};
use synth::riccati::{CareFailure, bounded_real, care};

fn mat(rows: &[&[f64]]) -> Matrix {
    Matrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// Stabilising root of `2aX + rX² + q = 0` (`a + rX = −√(a² − rq) < 0`), written as
/// `q / (√Δ − a)` so that it also holds for `r = 0`.
fn scalar_stabilising(a: f64, r: f64, q: f64) -> f64 {
    let delta = a * a - r * q;
    assert!(delta > 0.0);
    q / (delta.sqrt() - a)
}

#[test]
fn scalar_care_matches_the_stabilising_root() {
    // (a, r, q): LQR-like (r < 0), H∞-like (r > 0), unstable a, indefinite q, r = 0 (Lyapunov).
    let cases = [
        (1.0, -1.0, 1.0),
        (-1.0, -1.0, 1.0),
        (-2.0, 0.5, 1.0),
        (3.0, -0.25, 4.0),
        (-1.0, 1.0, -0.5),
        (-1.0, 0.0, 3.0),
        (-1e-3, -1.0, 1e-6),
        (50.0, -1e-4, 1e3),
        (-0.5, 0.24, 1.0), // Δ = 0.01: close to the imaginary axis but outside it
    ];
    for (a, r, q) in cases {
        let want = scalar_stabilising(a, r, q);
        let sol = care(
            mat(&[&[a]]).as_ref(),
            mat(&[&[r]]).as_ref(),
            mat(&[&[q]]).as_ref(),
        )
        .unwrap_or_else(|e| panic!("(a, r, q) = ({a}, {r}, {q}): {e}"));
        let x = sol.x[(0, 0)];
        assert!(
            (x - want).abs() <= 1e-10 * want.abs().max(1e-300),
            "(a, r, q) = ({a}, {r}, {q}): X = {x:.17e}, expected {want:.17e}"
        );
        let abscissa = a + r * want;
        assert!(
            (sol.closed_loop_abscissa - abscissa).abs() <= 1e-9 * abscissa.abs(),
            "closed-loop abscissa {} vs {abscissa}",
            sol.closed_loop_abscissa
        );
        assert!(sol.residual < 1e-12, "residual {}", sol.residual);
    }
}

#[test]
fn double_integrator_lqr_closed_form() {
    // A = [0 1; 0 0], B = [0; 1], Q = I, weight 1: X = [√3 1; 1 √3] (the classic result:
    // x12 = 1, x22 = √(2 x12 + 1), x11 = x12 x22).
    let a = mat(&[&[0.0, 1.0], &[0.0, 0.0]]);
    let r = mat(&[&[0.0, 0.0], &[0.0, -1.0]]);
    let q = mat(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let sol = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap();
    let s3 = 3f64.sqrt();
    let want = [[s3, 1.0], [1.0, s3]];
    for (i, row) in want.iter().enumerate() {
        for (j, w) in row.iter().enumerate() {
            assert!((sol.x[(i, j)] - w).abs() < 1e-12, "X[{i}{j}] = {}", sol.x[(i, j)]);
        }
    }
    // A + RX = [0 1; −1 −√3]: eigenvalues (−√3 ± j)/2, abscissa −√3/2.
    assert!((sol.closed_loop_abscissa + s3 / 2.0).abs() < 1e-12);
}

/// `AᵀX + XA + XRX + Q` computed here.
fn residual(a: &Matrix, r: &Matrix, q: &Matrix, x: &Matrix) -> Matrix {
    a.transpose() * x + x * a + x * r * x + q
}

fn max_abs(m: &Matrix) -> f64 {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
        .fold(0.0, |acc, (i, j)| f64::max(acc, m[(i, j)].abs()))
}

/// Routh–Hurwitz for a 3×3 matrix: `s³ + c₂s² + c₁s + c₀` is Hurwitz iff `c₂ > 0`, `c₀ > 0`
/// and `c₂c₁ > c₀`.
fn hurwitz3(m: &Matrix) -> bool {
    let e = |i: usize, j: usize| m[(i, j)];
    let tr = e(0, 0) + e(1, 1) + e(2, 2);
    let minors = e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0) + e(0, 0) * e(2, 2) - e(0, 2) * e(2, 0)
        + e(1, 1) * e(2, 2)
        - e(1, 2) * e(2, 1);
    let det = e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
        - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
        + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0));
    let (c2, c1, c0) = (-tr, minors, -det);
    c2 > 0.0 && c0 > 0.0 && c2 * c1 > c0
}

#[test]
fn three_state_indefinite_care_by_residual_and_closed_loop() {
    // An H∞-type X equation: R = γ⁻² B1B1ᵀ − B2B2ᵀ (indefinite), Q = C1ᵀC1, unstable A.
    let a = mat(&[&[0.5, 1.0, 0.0], &[-1.0, 0.2, 0.3], &[0.0, 0.4, -2.0]]);
    let b1 = mat(&[&[1.0], &[0.5], &[-0.3]]);
    let b2 = mat(&[&[0.0, 1.0], &[1.0, 0.0], &[0.2, 0.7]]);
    let c1 = mat(&[&[1.0, 0.0, 0.5], &[0.0, 2.0, 0.0]]);
    let gamma: f64 = 3.0;
    let r = &b1 * b1.transpose() * (1.0 / (gamma * gamma)) - &b2 * b2.transpose();
    let q = c1.transpose() * &c1;
    let sol = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap();
    let x = &sol.x;
    // Symmetric, small residual relative to the size of the terms.
    assert!(max_abs(&(x - x.transpose())) <= 1e-13 * max_abs(x));
    let scale = max_abs(&q) + 2.0 * max_abs(&a) * max_abs(x) + max_abs(&r) * max_abs(x) * max_abs(x);
    let res = max_abs(&residual(&a, &r, &q, x));
    assert!(res <= 1e-12 * scale, "residual {res:.3e} (scale {scale:.3e})");
    // Stabilising (Routh–Hurwitz of A + RX) while A itself is not Hurwitz. The stabilising
    // solution is unique, so residual and stability identify it.
    assert!(!hurwitz3(&a));
    assert!(hurwitz3(&(&a + &r * x)), "A + RX is not Hurwitz");
}

#[test]
fn two_state_care_closed_loop_eigenvalues() {
    let a = mat(&[&[0.0, 1.0], &[2.0, -1.0]]); // unstable: eigenvalues 1 and −2
    let r = mat(&[&[-0.5, 0.2], &[0.2, -1.0]]);
    let q = mat(&[&[2.0, 0.5], &[0.5, 1.0]]);
    let sol = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap();
    let x = &sol.x;
    let res = max_abs(&residual(&a, &r, &q, x));
    assert!(res < 1e-12, "residual {res:.3e}");
    // Eigenvalues of the 2×2 closed loop from trace and determinant.
    let acl = &a + &r * x;
    let tr = acl[(0, 0)] + acl[(1, 1)];
    let det = acl[(0, 0)] * acl[(1, 1)] - acl[(0, 1)] * acl[(1, 0)];
    let disc = tr * tr / 4.0 - det;
    let abscissa = if disc >= 0.0 {
        tr / 2.0 + disc.sqrt()
    } else {
        tr / 2.0
    };
    assert!(abscissa < 0.0);
    assert!(
        (sol.closed_loop_abscissa - abscissa).abs() < 1e-10,
        "{} vs {abscissa}",
        sol.closed_loop_abscissa
    );
}

#[test]
fn imaginary_axis_hamiltonian_is_reported() {
    // 2aX + rX² + q with a² < rq: Hamiltonian [a r; −q −a] has eigenvalues ±j√(rq − a²).
    for (a, r, q) in [
        (0.0f64, 1.0f64, 1.0f64),
        (0.5, 1.0, 1.0),
        (-0.3, 2.0, 4.5),
        (0.0, 4.0, 1.0),
    ] {
        let omega = (r * q - a * a).sqrt();
        let err = care(
            mat(&[&[a]]).as_ref(),
            mat(&[&[r]]).as_ref(),
            mat(&[&[q]]).as_ref(),
        )
        .unwrap_err();
        match &err {
            CareFailure::ImaginaryAxisEigenvalue { im, .. } => {
                assert!(
                    (im.abs() - omega).abs() < 1e-8 * omega,
                    "({a}, {r}, {q}): frequency {im} but the eigenvalues are ±j{omega}"
                );
            }
            other => panic!("({a}, {r}, {q}): expected ImaginaryAxisEigenvalue, got {other:?}"),
        }
        assert!(err.to_string().contains("imaginary axis"), "{err}");
    }
    // A 2×2 case: an undamped oscillator whose Hamiltonian keeps the ±j eigenvalues
    // (the mode is not reachable through R): A = [0 1; −1 0], R = 0, Q = I. The eigenvalues ±j
    // are defective (Jordan blocks of size 2), so they are only accurate to about √eps.
    let a = mat(&[&[0.0, 1.0], &[-1.0, 0.0]]);
    let zero = Matrix::zeros(2, 2);
    let q = mat(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let err = care(a.as_ref(), zero.as_ref(), q.as_ref()).unwrap_err();
    assert!(
        matches!(err, CareFailure::ImaginaryAxisEigenvalue { im, .. } if (im.abs() - 1.0).abs() < 1e-6),
        "{err:?}"
    );
}

#[test]
fn unstabilisable_mode_is_a_named_failure() {
    // The mode at +1 does not enter R: the stable subspace is not a graph [I; X].
    let a = mat(&[&[1.0, 0.0], &[0.0, -1.0]]);
    let r = mat(&[&[0.0, 0.0], &[0.0, -1.0]]);
    let q = mat(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let err = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap_err();
    assert!(
        matches!(
            err,
            CareFailure::IllConditionedBasis { .. } | CareFailure::NotStabilising { .. }
        ),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains("dom(Ric)") || text.contains("not stabilising"),
        "{text}"
    );
}

fn ss1(a: &[&[f64]], b: &[&[f64]], c: &[&[f64]], d: &[&[f64]]) -> StateSpace {
    let rows = |m: &[&[f64]]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    StateSpace::from_rows(&rows(a), &rows(b), &rows(c), &rows(d)).unwrap()
}

#[test]
fn bounded_real_brackets_a_known_norm() {
    // 1/(s + 1): norm 1 at ω = 0. The BRL equation −2X + X²/γ² + 1 = 0 has the stabilising
    // root X = γ²(1 − √(1 − 1/γ²)) for γ > 1 and none for γ < 1.
    let g = ss1(&[&[-1.0]], &[&[1.0]], &[&[1.0]], &[&[0.0]]);
    for gamma in [1.0 + 1e-6, 1.001, 1.5, 10.0] {
        let sol = bounded_real(&g, gamma).unwrap_or_else(|e| panic!("γ = {gamma}: {e}"));
        let want = gamma * gamma * (1.0 - (1.0 - 1.0 / (gamma * gamma)).sqrt());
        assert!(
            (sol.x[(0, 0)] - want).abs() <= 1e-8 * want,
            "γ = {gamma}: X = {}, expected {want}",
            sol.x[(0, 0)]
        );
        assert!(sol.x[(0, 0)] >= 0.0);
    }
    for gamma in [1.0 - 1e-6, 0.999, 0.5] {
        assert!(
            bounded_real(&g, gamma).is_err(),
            "γ = {gamma} below the norm 1 was accepted"
        );
    }

    // A resonance ω²/(s² + 2ζωs + ω²), ζ = 0.05, ω = 2: norm 1/(2ζ√(1 − ζ²)).
    let (zeta, w) = (0.05f64, 2.0f64);
    let g = ss1(
        &[&[0.0, 1.0], &[-w * w, -2.0 * zeta * w]],
        &[&[0.0], &[1.0]],
        &[&[w * w, 0.0]],
        &[&[0.0]],
    );
    let norm = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    assert!(bounded_real(&g, norm * (1.0 + 1e-6)).is_ok());
    assert!(bounded_real(&g, norm * (1.0 + 1e-3)).is_ok());
    assert!(bounded_real(&g, norm * (1.0 - 1e-6)).is_err());
    assert!(bounded_real(&g, norm * (1.0 - 1e-3)).is_err());

    // With feedthrough: (s + 1)/(s + 2), norm 1 at ω → ∞ (σ̄(D) = 1), and 2 + 1/(s + 1), norm 3
    // at ω = 0.
    let g = ss1(&[&[-2.0]], &[&[1.0]], &[&[-1.0]], &[&[1.0]]);
    assert!(bounded_real(&g, 1.0 + 1e-6).is_ok());
    assert!(bounded_real(&g, 1.0 - 1e-6).is_err());
    let g = ss1(&[&[-1.0]], &[&[1.0]], &[&[1.0]], &[&[2.0]]);
    assert!(bounded_real(&g, 3.0 * (1.0 + 1e-6)).is_ok());
    assert!(bounded_real(&g, 3.0 * (1.0 - 1e-6)).is_err());
    assert!(bounded_real(&g, 2.5).is_err());
}

/// Checks a CARE solution by definitions computed here: the relative residual (as
/// [`synth::riccati::relative_residual`] defines it, from a residual formed here) and the
/// stability of `A + RX` from faer's eigenvalues.
fn assert_stabilising(a: &Matrix, r: &Matrix, q: &Matrix, x: &Matrix, what: &str) {
    let fro = |m: &Matrix| m.norm_l2();
    let res = fro(&residual(a, r, q, x));
    let scale = fro(q) + 2.0 * fro(a) * fro(x) + fro(r) * fro(x) * fro(x);
    assert!(
        res <= 1e-12 * scale,
        "{what}: relative residual {:.3e}",
        res / scale
    );
    let acl = a + r * x;
    let eig = acl.eigenvalues().unwrap();
    assert!(
        eig.iter().all(|l| l.re < 0.0),
        "{what}: A + RX has eigenvalues {eig:?}"
    );
    assert!(
        max_abs(&(x - x.transpose())) <= 1e-13 * max_abs(x),
        "{what}: X not symmetric"
    );
}

fn diag(v: &[f64]) -> Matrix {
    Matrix::from_fn(v.len(), v.len(), |i, j| if i == j { v[i] } else { 0.0 })
}

#[test]
fn decoupled_care_over_eleven_decades_is_n_scalar_cares() {
    // Diagonal A, R, Q: X is diagonal and each entry is the scalar stabilising root.
    let a = [-2e-7, -1e-5, -0.12, -1e3, 3e-6, 40.0];
    let r = [-1.0, -1e-4, -2.0, -1e2, -1e-6, -3e-3];
    let q = [1e-6, 1.0, 0.5, 1e4, 1e-8, 2.0];
    let sol = care(diag(&a).as_ref(), diag(&r).as_ref(), diag(&q).as_ref()).unwrap();
    for i in 0..a.len() {
        let want = scalar_stabilising(a[i], r[i], q[i]);
        let got = sol.x[(i, i)];
        assert!(
            (got - want).abs() <= 1e-10 * want.abs(),
            "X[{i}{i}] = {got:.17e}, expected {want:.17e}"
        );
        for j in 0..a.len() {
            if j != i {
                assert!(
                    sol.x[(i, j)].abs() <= 1e-12 * (sol.x[(i, i)] * sol.x[(j, j)]).abs().sqrt(),
                    "X[{i}{j}] = {:e} in a decoupled problem",
                    sol.x[(i, j)]
                );
            }
        }
    }
    assert_stabilising(&diag(&a), &diag(&r), &diag(&q), &sol.x, "decoupled");
    assert!(sol.residual <= 1e-12, "reported residual {:e}", sol.residual);
}

/// Deterministic pseudo-random entries in [−1, 1] (a fixed linear congruential sequence).
fn entries(seed: u64, rows: usize, cols: usize) -> Matrix {
    let mut s = seed;
    Matrix::from_fn(rows, cols, |_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

#[test]
fn coupled_care_with_poles_from_2e_minus_7_to_1e3() {
    let a = diag(&[-2e-7, -1e-5, -0.12, -1e3]);
    for seed in 1..=5 {
        let b = entries(seed, 4, 2);
        let c = entries(100 + seed, 2, 4);
        // LQR type (R = −BBᵀ) and H∞ type (R = γ⁻²B₁B₁ᵀ − B₂B₂ᵀ with a large γ).
        let lqr = -(&b * b.transpose());
        let b1 = entries(200 + seed, 4, 1);
        let hinf = &b1 * b1.transpose() * 1e-6 + &lqr;
        let q = c.transpose() * &c;
        for (r, kind) in [(lqr, "LQR"), (hinf, "H∞")] {
            let what = format!("{kind} seed {seed}");
            let sol = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_stabilising(&a, &r, &q, &sol.x, &what);
        }
    }
}

#[test]
fn three_state_plant_with_poles_2e_minus_7_1e_minus_5_and_0_12() {
    // Companion-free realisation: a chain of first-order lags with the three poles.
    let a = mat(&[&[-2e-7, 1.0, 0.0], &[0.0, -1e-5, 1.0], &[0.0, 0.0, -0.12]]);
    let b2 = mat(&[&[0.0], &[0.0], &[1.0]]);
    let b1 = mat(&[&[1e-3], &[0.0], &[0.5]]);
    let c1 = mat(&[&[1.0, 0.0, 0.0], &[0.0, 0.0, 1e-2]]);
    let q = c1.transpose() * &c1;
    for gamma in [1e6, 1e3, 30.0] {
        let r = &b1 * b1.transpose() * (1.0 / (gamma * gamma)) - &b2 * b2.transpose();
        let sol = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap_or_else(|e| panic!("γ = {gamma}: {e}"));
        assert_stabilising(&a, &r, &q, &sol.x, &format!("3 states, γ = {gamma}"));
    }
}

#[test]
fn hamiltonian_eigenvalues_from_1e_minus_8_to_1e8() {
    // A = V diag(λ) Vᵀ with |λ| log-spaced over 16 decades and an orthogonal V; weak coupling
    // R, Q keeps the Hamiltonian's eigenvalues near ±λ.
    let n = 9;
    let lam: Vec<f64> = (0..n).map(|i| -(10f64.powi(-8 + 2 * i as i32))).collect();
    let v = entries(7, n, n).qr().compute_Q();
    let a = &v * diag(&lam) * v.transpose();
    let b = entries(8, n, 2);
    let c = entries(9, 3, n);
    let r = -(&b * b.transpose()) * 1e-3;
    let q = c.transpose() * &c * 1e-3;
    let sol = care(a.as_ref(), r.as_ref(), q.as_ref()).unwrap();
    assert_stabilising(&a, &r, &q, &sol.x, "eigenvalues 1e-8..1e8");
    // Diagonal version: n scalar CAREs.
    let rd: Vec<f64> = (0..n).map(|i| -1e-3 * (1.0 + i as f64)).collect();
    let qd: Vec<f64> = (0..n).map(|i| 1e-3 * (2.0 + i as f64)).collect();
    let sol = care(diag(&lam).as_ref(), diag(&rd).as_ref(), diag(&qd).as_ref()).unwrap();
    for i in 0..n {
        let want = scalar_stabilising(lam[i], rd[i], qd[i]);
        assert!(
            (sol.x[(i, i)] - want).abs() <= 1e-10 * want.abs(),
            "X[{i}{i}] = {:e}, expected {want:e}",
            sol.x[(i, i)]
        );
    }
}
