//! H∞ norm by the level-set method against analytic values and against a dense frequency grid
//! with local refinement written here (independent of `lti::hinf_norm`).

use faer::c64;
use faer::linalg::solvers::DenseSolveCore;
use lti::{HinfNormOptions, LtiError, Matrix, StateSpace, hinf_norm};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn ss(a: &[&[f64]], b: &[&[f64]], c: &[&[f64]], d: &[&[f64]]) -> StateSpace {
    let rows = |m: &[&[f64]]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    StateSpace::from_rows(&rows(a), &rows(b), &rows(c), &rows(d)).unwrap()
}

fn opts(rel_tol: f64) -> HinfNormOptions {
    HinfNormOptions {
        rel_tol,
        ..Default::default()
    }
}

/// The returned value is attained (≤ exact up to rounding) and within `(1 + 2 tol)` of it.
fn assert_norm(g: &StateSpace, exact: f64, tol: f64, what: &str) -> lti::HinfNorm {
    let n = hinf_norm(g, opts(tol)).unwrap();
    assert!(
        n.value <= exact * (1.0 + 1e-12),
        "{what}: value {:.17e} above the exact norm {exact:.17e}",
        n.value
    );
    assert!(
        n.value >= exact / (1.0 + 2.0 * tol),
        "{what}: value {:.17e} below exact {exact:.17e} by more than the tolerance {tol:e} (rel {:.3e})",
        n.value,
        1.0 - n.value / exact
    );
    assert!(
        n.upper >= exact * (1.0 - 1e-12),
        "{what}: upper bound {:.17e} below the exact norm {exact:.17e}",
        n.upper
    );
    n
}

#[test]
fn first_order_norm_is_k_over_a_at_zero() {
    for &(k, a) in &[(1.0, 1.0), (3.0, 0.5), (-2.0, 7.0), (1e3, 1e-2), (1e-4, 1e4)] {
        let g = ss(&[&[-a]], &[&[1.0]], &[&[k]], &[&[0.0]]);
        let exact = f64::abs(k) / a;
        let n = assert_norm(&g, exact, 1e-9, &format!("{k}/(s+{a})"));
        assert_eq!(n.peak_frequency, 0.0, "{k}/(s+{a}): peak must be at ω = 0");
    }
}

#[test]
fn second_order_resonance_peak_and_frequency() {
    for &omega in &[1.0, 0.01, 30.0] {
        for &zeta in &[1e-3, 0.01, 0.05, 0.2, 0.4, 0.6, 0.69] {
            // ω²/(s² + 2ζωs + ω²) in companion form.
            let g = ss(
                &[&[0.0, 1.0], &[-omega * omega, -2.0 * zeta * omega]],
                &[&[0.0], &[1.0]],
                &[&[omega * omega, 0.0]],
                &[&[0.0]],
            );
            let exact = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
            let w_peak = omega * (1.0 - 2.0 * zeta * zeta).sqrt();
            let what = format!("ω = {omega}, ζ = {zeta}");
            let n = assert_norm(&g, exact, 1e-9, &what);
            // Near the peak σ(ω) ≈ σ_peak (1 − κ (δω/ω)²) with κ of order 1/ζ² for small ζ
            // and smaller for flat peaks; the attained value within 2e-9 pins the frequency to
            // about √(2e-9/κ).
            let freq_tol = if zeta < 0.5 { 1e-4 } else { 1e-2 };
            assert!(
                (n.peak_frequency - w_peak).abs() <= freq_tol * omega,
                "{what}: peak frequency {} but expected {w_peak}",
                n.peak_frequency
            );
        }
    }
}

#[test]
fn looser_tolerance_is_honoured() {
    // 1/(s² + 0.02 s + 1): peak 1/(2ζ√(1−ζ²)) with ζ = 0.01.
    let zeta: f64 = 0.01;
    let g = ss(
        &[&[0.0, 1.0], &[-1.0, -2.0 * zeta]],
        &[&[0.0], &[1.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
    );
    let exact = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    for tol in [1e-3, 1e-6, 1e-9, 1e-12] {
        assert_norm(&g, exact, tol, &format!("tol {tol:e}"));
    }
}

#[test]
fn feedthrough_peak_at_infinity() {
    // (s + 1)/(s + 2) = 1 − 1/(s + 2): |G| rises from 1/2 to 1 as ω → ∞.
    let g = ss(&[&[-2.0]], &[&[1.0]], &[&[-1.0]], &[&[1.0]]);
    let n = assert_norm(&g, 1.0, 1e-9, "(s+1)/(s+2)");
    assert_eq!(n.peak_frequency, f64::INFINITY);
    // 3 (s + 1)/(s + 10) and a second-order high-pass s²/(s² + 1.6 s + 1) (ζ = 0.8 > 1/√2, no
    // resonance): peaks 3 and 1 at infinity.
    let g = ss(&[&[-10.0]], &[&[1.0]], &[&[-27.0]], &[&[3.0]]);
    let n = assert_norm(&g, 3.0, 1e-9, "3(s+1)/(s+10)");
    assert_eq!(n.peak_frequency, f64::INFINITY);
    let g = ss(
        &[&[0.0, 1.0], &[-1.0, -1.6]],
        &[&[0.0], &[1.0]],
        &[&[-1.0, -1.6]],
        &[&[1.0]],
    );
    let n = assert_norm(&g, 1.0, 1e-9, "s²/(s²+1.6s+1)");
    assert_eq!(n.peak_frequency, f64::INFINITY);
}

#[test]
fn mimo_diagonal_is_max_of_channel_norms() {
    // diag(2/(s + 4), ω²/(s² + 2ζωs + ω²) with ζ = 0.1, ω = 3, (s+1)/(s+2)·0.9):
    // channel norms 0.5, 1/(2ζ√(1−ζ²)) = 5.0252, 0.9.
    let zeta: f64 = 0.1;
    let w: f64 = 3.0;
    let a = [
        [-4.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, -w * w, -2.0 * zeta * w, 0.0],
        [0.0, 0.0, 0.0, -2.0],
    ];
    let b = [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let c = [
        [2.0, 0.0, 0.0, 0.0],
        [0.0, w * w, 0.0, 0.0],
        [0.0, 0.0, 0.0, -0.9],
    ];
    let d = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.9]];
    let to = |m: &[[f64; 4]]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    let to3 = |m: &[[f64; 3]]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    let g = StateSpace::from_rows(&to(&a), &to3(&b), &to(&c), &to3(&d)).unwrap();
    let resonance = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    let exact = [0.5, resonance, 0.9].into_iter().fold(0.0, f64::max);
    let n = assert_norm(&g, exact, 1e-9, "diagonal MIMO");
    let w_peak = w * (1.0 - 2.0 * zeta * zeta).sqrt();
    assert!((n.peak_frequency - w_peak).abs() < 1e-4 * w);

    // Swap which channel dominates: scale the first channel to 40/(s + 4) (norm 10).
    let mut c2 = c;
    c2[0][0] = 40.0;
    let g = StateSpace::from_rows(&to(&a), &to3(&b), &to(&c2), &to3(&d)).unwrap();
    let n = assert_norm(&g, 10.0, 1e-9, "diagonal MIMO, first channel dominant");
    assert_eq!(n.peak_frequency, 0.0);
}

#[test]
fn unstable_and_marginal_systems_are_errors() {
    let g = ss(&[&[0.5]], &[&[1.0]], &[&[1.0]], &[&[0.0]]);
    match hinf_norm(&g, HinfNormOptions::default()) {
        Err(LtiError::Unstable { abscissa }) => assert!((abscissa - 0.5).abs() < 1e-12),
        other => panic!("expected Unstable, got {other:?}"),
    }
    // An undamped oscillator (poles ±j) has an infinite norm too.
    let g = ss(
        &[&[0.0, 1.0], &[-1.0, 0.0]],
        &[&[0.0], &[1.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
    );
    assert!(matches!(
        hinf_norm(&g, HinfNormOptions::default()),
        Err(LtiError::Unstable { .. })
    ));
    // Stable block plus an unstable one (MIMO).
    let g = ss(
        &[&[-1.0, 0.0], &[0.0, 2.0]],
        &[&[1.0, 0.0], &[0.0, 1.0]],
        &[&[1.0, 0.0], &[0.0, 1.0]],
        &[&[0.0, 0.0], &[0.0, 0.0]],
    );
    match hinf_norm(&g, HinfNormOptions::default()) {
        Err(LtiError::Unstable { abscissa }) => assert!((abscissa - 2.0).abs() < 1e-12),
        other => panic!("expected Unstable, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Random stable MIMO systems against a dense grid with local refinement.

/// `C (jωI − A)⁻¹ B + D` by Gaussian elimination with partial pivoting, written here.
fn freq_response(a: &Matrix, b: &Matrix, c: &Matrix, d: &Matrix, omega: f64) -> Vec<Vec<c64>> {
    let n = a.nrows();
    let m = b.ncols();
    // Augmented [jωI − A | B].
    let mut t: Vec<Vec<c64>> = (0..n)
        .map(|i| {
            (0..n + m)
                .map(|j| {
                    if j < n {
                        let v = -a[(i, j)];
                        if i == j {
                            c64::new(v, omega)
                        } else {
                            c64::new(v, 0.0)
                        }
                    } else {
                        c64::new(b[(i, j - n)], 0.0)
                    }
                })
                .collect()
        })
        .collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&x, &y| t[x][k].norm().total_cmp(&t[y][k].norm()))
            .unwrap();
        t.swap(k, p);
        let (top, bottom) = t.split_at_mut(k + 1);
        let pivot = &top[k];
        for row in bottom {
            let f = row[k] / pivot[k];
            for (dst, &v) in row[k..].iter_mut().zip(&pivot[k..]) {
                *dst -= f * v;
            }
        }
    }
    let mut x = vec![vec![c64::new(0.0, 0.0); m]; n];
    for col in 0..m {
        for i in (0..n).rev() {
            let mut s = t[i][n + col];
            for j in i + 1..n {
                s -= t[i][j] * x[j][col];
            }
            x[i][col] = s / t[i][i];
        }
    }
    (0..c.nrows())
        .map(|i| {
            (0..m)
                .map(|j| {
                    let mut s = c64::new(d[(i, j)], 0.0);
                    for k in 0..n {
                        s += x[k][j] * c[(i, k)];
                    }
                    s
                })
                .collect()
        })
        .collect()
}

/// Largest singular value of a p×2 complex matrix: the square root of the larger eigenvalue of
/// the 2×2 Hermitian `GᴴG`, in closed form.
fn sigma_max_p_by_2(g: &[Vec<c64>]) -> f64 {
    let (mut a, mut d, mut b) = (0.0, 0.0, c64::new(0.0, 0.0));
    for row in g {
        a += row[0].norm_sqr();
        d += row[1].norm_sqr();
        b += row[0].conj() * row[1];
    }
    let h = 0.5 * (a - d);
    (0.5 * (a + d) + (h * h + b.norm_sqr()).sqrt()).sqrt()
}

fn random_stable(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize) -> (Matrix, Matrix, Matrix, Matrix) {
    // A = T Λ T⁻¹ with Λ block diagonal (lightly damped complex pairs and real poles) and a
    // well-conditioned T = I + 0.3 N.
    let mut lambda = Matrix::zeros(n, n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && rng.random::<f64>() < 0.7 {
            let w = 10f64.powf(rng.random_range(-1.0..1.0));
            let s = w * rng.random_range(0.01..0.3);
            lambda[(i, i)] = -s;
            lambda[(i + 1, i + 1)] = -s;
            lambda[(i, i + 1)] = w;
            lambda[(i + 1, i)] = -w;
            i += 2;
        } else {
            lambda[(i, i)] = -(10f64.powf(rng.random_range(-1.0..1.0)));
            i += 1;
        }
    }
    let t = Matrix::from_fn(n, n, |i, j| {
        (if i == j { 1.0 } else { 0.0 }) + 0.3 * rng.random_range(-1.0..1.0)
    });
    let t_inv = t.as_ref().partial_piv_lu().inverse();
    let a = &t * &lambda * &t_inv;
    let b = Matrix::from_fn(n, m, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(p, n, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(p, m, |_, _| 0.2 * rng.random_range(-1.0..1.0));
    (a, b, c, d)
}

#[test]
fn random_mimo_against_dense_grid_with_refinement() {
    let mut rng = ChaCha8Rng::seed_from_u64(20240611);
    for trial in 0..6 {
        let n = 4 + 2 * trial;
        let (a, b, c, d) = random_stable(&mut rng, n, 3, 2);
        let g = StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone()).unwrap();
        let norm = hinf_norm(&g, HinfNormOptions::default()).unwrap();
        let sigma = |w: f64| sigma_max_p_by_2(&freq_response(&a, &b, &c, &d, w));

        // Dense logarithmic grid 1e-3 … 1e3 rad/s (the poles lie in 0.1 … 10), plus 0 and ∞.
        let points = 20_000;
        let grid: Vec<f64> = (0..points)
            .map(|k| 10f64.powf(-3.0 + 6.0 * k as f64 / (points - 1) as f64))
            .collect();
        let values: Vec<f64> = grid.iter().map(|&w| sigma(w)).collect();
        let mut best = sigma(0.0).max(sigma_max_p_by_2(
            &(0..3)
                .map(|i| (0..2).map(|j| c64::new(d[(i, j)], 0.0)).collect())
                .collect::<Vec<_>>(),
        ));
        // Refine every local maximum of the grid by golden-section search on its bracket.
        for k in 1..points - 1 {
            if values[k] >= values[k - 1] && values[k] >= values[k + 1] {
                let (mut lo, mut hi) = (grid[k - 1], grid[k + 1]);
                let r = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..80 {
                    let x1 = hi - r * (hi - lo);
                    let x2 = lo + r * (hi - lo);
                    if sigma(x1) > sigma(x2) {
                        hi = x2;
                    } else {
                        lo = x1;
                    }
                }
                best = best.max(sigma(0.5 * (lo + hi))).max(values[k]);
            }
        }
        assert!(
            best <= norm.value * (1.0 + 1e-9),
            "trial {trial} (n = {n}): grid {best:.15e} above the level-set norm {:.15e}",
            norm.value
        );
        assert!(
            best >= norm.value * (1.0 - 1e-6),
            "trial {trial} (n = {n}): grid {best:.15e} far below the level-set norm {:.15e}",
            norm.value
        );
        // The reported frequency attains the reported value.
        if norm.peak_frequency.is_finite() {
            let at = sigma(norm.peak_frequency);
            assert!(
                (at - norm.value).abs() <= 1e-10 * norm.value,
                "trial {trial}: σ̄ at the peak {at}"
            );
        }
    }
}

#[test]
fn zero_transfer_with_states_has_norm_zero() {
    // C = 0, D = 0: G ≡ 0. The value returned must be attained, so 0.
    let g = ss(
        &[&[-1.0, 0.5], &[0.0, -2.0]],
        &[&[1.0], &[1.0]],
        &[&[0.0, 0.0]],
        &[&[0.0]],
    );
    let n = hinf_norm(&g, HinfNormOptions::default()).unwrap();
    assert_eq!(n.value, 0.0, "{n:?}");
    assert!(n.upper >= 0.0 && n.upper < 1e-100, "{n:?}");
}
