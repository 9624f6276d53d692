//! Discretisation and the matrix exponential against closed forms: exponentials of rotation,
//! nilpotent, Jordan and diagonalisable matrices; ZOH and Tustin of first- and second-order
//! systems; ZOH step responses against the analytic continuous ones; Tustin's frequency
//! warping identity on a random system.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, c64};
use lti::discretize::{DiscreteStateSpace, DiscretizeError, expm, tustin, zoh};
use lti::linalg::inverse;
use lti::{LtiError, Matrix, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type CMat = Mat<c64>;

fn mat(rows: &[&[f64]]) -> Matrix {
    Matrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn max_abs_diff(x: &Matrix, y: &Matrix) -> f64 {
    assert_eq!((x.nrows(), x.ncols()), (y.nrows(), y.ncols()));
    (0..x.nrows())
        .flat_map(|i| (0..x.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| (x[(i, j)] - y[(i, j)]).abs())
        .fold(0.0, f64::max)
}

/// `C (xI − A)⁻¹ B + D` by faer's complex LU, for either kind of realization.
fn transfer(a: &Matrix, b: &Matrix, c: &Matrix, d: &Matrix, x: c64) -> CMat {
    let n = a.nrows();
    let cx = |m: &Matrix| CMat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let xi_a = CMat::from_fn(n, n, |i, j| {
        let v = c64::new(-a[(i, j)], 0.0);
        if i == j { v + x } else { v }
    });
    cx(c) * xi_a.as_ref().partial_piv_lu().inverse() * cx(b) + cx(d)
}

fn transfer_d(g: &DiscreteStateSpace, z: c64) -> CMat {
    transfer(g.a(), g.b(), g.c(), g.d(), z)
}

/// Output sequence for the input sequence `u` from the zero state (single input).
fn simulate(g: &DiscreteStateSpace, u: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut x = Matrix::zeros(g.nstates(), 1);
    u.map(|uk| {
        let y = g.c() * &x + g.d() * faer::Scale(uk);
        x = g.a() * &x + g.b() * faer::Scale(uk);
        y[(0, 0)]
    })
    .collect()
}

#[test]
fn expm_of_rotation_generators_is_the_rotation() {
    for theta in [0.0, 0.3, 2.0, 10.0, 100.0] {
        let e = expm(mat(&[&[0.0, theta], &[-theta, 0.0]]).as_ref()).unwrap();
        let (s, c) = f64::sin_cos(theta);
        let expected = mat(&[&[c, s], &[-s, c]]);
        let err = max_abs_diff(&e, &expected);
        assert!(err < 1e-13 * (1.0 + theta), "θ = {theta}: error {err:e}");
    }
}

#[test]
fn expm_of_nilpotent_matrix_is_its_finite_series() {
    let (a, b, c) = (3.0, -5.0, 7.0);
    let n = mat(&[
        &[0.0, a, 0.0, 0.0],
        &[0.0, 0.0, b, 0.0],
        &[0.0, 0.0, 0.0, c],
        &[0.0, 0.0, 0.0, 0.0],
    ]);
    let expected = mat(&[
        &[1.0, a, a * b / 2.0, a * b * c / 6.0],
        &[0.0, 1.0, b, b * c / 2.0],
        &[0.0, 0.0, 1.0, c],
        &[0.0, 0.0, 0.0, 1.0],
    ]);
    let err = max_abs_diff(&expm(n.as_ref()).unwrap(), &expected);
    assert!(err < 1e-12, "error {err:e}");
}

#[test]
fn expm_of_jordan_block() {
    for lambda in [-30.0, -1.0, 0.5] {
        let e = expm(mat(&[&[lambda, 1.0], &[0.0, lambda]]).as_ref()).unwrap();
        let el = f64::exp(lambda);
        let expected = mat(&[&[el, el], &[0.0, el]]);
        let err = max_abs_diff(&e, &expected) / el;
        assert!(err < 1e-12, "λ = {lambda}: relative error {err:e}");
    }
}

#[test]
fn expm_of_diagonalisable_matrix() {
    let v = mat(&[&[1.0, 2.0, 0.0], &[0.0, 1.0, 1.0], &[1.0, 0.0, 1.0]]);
    let v_inv = inverse("V", v.as_ref()).unwrap();
    let lambdas = [-1.0, 0.5, -20.0];
    let diag = |f: fn(f64) -> f64| Matrix::from_fn(3, 3, |i, j| if i == j { f(lambdas[i]) } else { 0.0 });
    let a = &v * diag(|l| l) * &v_inv;
    let expected = &v * diag(f64::exp) * &v_inv;
    let err = max_abs_diff(&expm(a.as_ref()).unwrap(), &expected);
    assert!(err < 1e-13, "error {err:e}");
}

#[test]
fn expm_rejects_bad_input() {
    assert!(matches!(
        expm(Matrix::zeros(2, 3).as_ref()),
        Err(LtiError::Shape { .. })
    ));
    let nan = mat(&[&[0.0, f64::NAN], &[0.0, 0.0]]);
    assert!(matches!(expm(nan.as_ref()), Err(LtiError::NonFinite { .. })));
    let e = expm(Matrix::zeros(0, 0).as_ref()).unwrap();
    assert_eq!((e.nrows(), e.ncols()), (0, 0));
}

#[test]
fn zoh_of_first_order_system() {
    let (a, b, c, d, dt) = (2.5, 1.5, -0.7, 0.3, 0.1);
    let g = StateSpace::from_rows(&[vec![-a]], &[vec![b]], &[vec![c]], &[vec![d]]).unwrap();
    let gd = zoh(&g, dt).unwrap();
    let e = f64::exp(-a * dt);
    assert!((gd.a()[(0, 0)] - e).abs() < 1e-15);
    assert!((gd.b()[(0, 0)] - b * (1.0 - e) / a).abs() < 1e-15);
    assert_eq!((gd.c()[(0, 0)], gd.d()[(0, 0)], gd.dt()), (c, d, dt));
}

#[test]
fn zoh_of_double_integrator() {
    let dt = 0.2;
    let g = StateSpace::from_rows(
        &[vec![0.0, 1.0], vec![0.0, 0.0]],
        &[vec![0.0], vec![1.0]],
        &[vec![1.0, 0.0]],
        &[vec![0.0]],
    )
    .unwrap();
    let gd = zoh(&g, dt).unwrap();
    assert!(max_abs_diff(gd.a(), &mat(&[&[1.0, dt], &[0.0, 1.0]])) < 1e-15);
    assert!(max_abs_diff(gd.b(), &mat(&[&[dt * dt / 2.0], &[dt]])) < 1e-15);
}

#[test]
fn tustin_of_first_order_system_matches_the_bilinear_transfer_function() {
    let (a, b, c, d, dt) = (2.5, 1.5, -0.7, 0.3, 0.1);
    let g = StateSpace::from_rows(&[vec![-a]], &[vec![b]], &[vec![c]], &[vec![d]]).unwrap();
    let gd = tustin(&g, dt).unwrap();
    // G(s) = cb/(s + a) + d with s = (2/T)(z − 1)/(z + 1):
    // G_d(z) = cbT (z + 1) / ((2 + aT) z − (2 − aT)) + d.
    for z in [c64::new(0.3, 0.8), c64::new(-2.0, 0.1), c64::new(1.7, 0.0)] {
        let expected = c64::new(c * b * dt, 0.0) * (z + 1.0) / (z * (2.0 + a * dt) - (2.0 - a * dt)) + d;
        let got = gd.transfer_at(z).unwrap()[(0, 0)];
        assert!((got - expected).norm() < 1e-14, "z = {z:?}");
    }
    assert!((gd.a()[(0, 0)] - (2.0 - a * dt) / (2.0 + a * dt)).abs() < 1e-15);
}

#[test]
fn zoh_step_response_of_damped_oscillator_equals_the_continuous_one_at_samples() {
    let (w, zeta, dt) = (3.0, 0.2, 0.05);
    // G(s) = ω² / (s² + 2ζω s + ω²) in controllable form.
    let g = StateSpace::from_rows(
        &[vec![0.0, 1.0], vec![-w * w, -2.0 * zeta * w]],
        &[vec![0.0], vec![1.0]],
        &[vec![w * w, 0.0]],
        &[vec![0.0]],
    )
    .unwrap();
    let gd = zoh(&g, dt).unwrap();
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let step = |t: f64| {
        1.0 - f64::exp(-zeta * w * t)
            * (f64::cos(wd * t) + zeta / (1.0 - zeta * zeta).sqrt() * f64::sin(wd * t))
    };
    for (k, y) in simulate(&gd, std::iter::repeat_n(1.0, 400))
        .into_iter()
        .enumerate()
    {
        let expected = step(k as f64 * dt);
        assert!((y - expected).abs() < 1e-12, "k = {k}: {y} vs {expected}");
    }
}

fn random_stable(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize) -> StateSpace {
    let a = Matrix::from_fn(n, n, |i, j| {
        rng.random_range(-1.0..1.0) * 5.0 - if i == j { 8.0 } else { 0.0 }
    });
    let b = Matrix::from_fn(n, m, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(p, n, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(p, m, |_, _| rng.random_range(-1.0..1.0));
    StateSpace::new(a, b, c, d).unwrap()
}

#[test]
fn tustin_satisfies_the_frequency_warping_identity() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let g = random_stable(&mut rng, 5, 2, 3);
    for dt in [1e-3, 1e-2, 0.1] {
        let gd = tustin(&g, dt).unwrap();
        for omega in [0.0, 0.1, 1.0, 10.0, 100.0, 0.9 * std::f64::consts::PI / dt] {
            let z = c64::new((omega * dt).cos(), (omega * dt).sin());
            let warped = c64::new(0.0, 2.0 / dt * (omega * dt / 2.0).tan());
            let lhs = transfer_d(&gd, z);
            let rhs = transfer(g.a(), g.b(), g.c(), g.d(), warped);
            let scale = 1.0
                + (0..2)
                    .flat_map(|i| (0..3).map(move |j| (i, j)))
                    .map(|ij| rhs[ij].norm())
                    .fold(0.0, f64::max);
            for i in 0..2 {
                for j in 0..3 {
                    let err = (lhs[(i, j)] - rhs[(i, j)]).norm() / scale;
                    assert!(err < 1e-10, "T = {dt}, ω = {omega}: error {err:e}");
                }
            }
            let via_method = gd.freq_response(omega).unwrap();
            assert!((via_method[(1, 2)] - lhs[(1, 2)]).norm() < 1e-12 * scale);
        }
    }
}

#[test]
fn both_methods_keep_fast_stable_poles_stable_at_any_period() {
    let g = StateSpace::from_rows(
        &[vec![-216.0, 40.0], vec![-40.0, -216.0]],
        &[vec![1.0], vec![0.0]],
        &[vec![1.0, 1.0]],
        &[vec![0.0]],
    )
    .unwrap();
    for dt in [1e-3, 1e-2, 0.1, 1.0] {
        // Tustin maps λ to (1 + λT/2)/(1 − λT/2), ZOH to e^{λT}.
        let lambda = c64::new(-216.0, 40.0);
        let t_expected =
            (c64::new(1.0, 0.0) + lambda * (dt / 2.0)) / (c64::new(1.0, 0.0) - lambda * (dt / 2.0));
        let z_expected = (-216.0 * dt).exp();
        let t_rho = tustin(&g, dt).unwrap().spectral_radius().unwrap();
        let z_rho = zoh(&g, dt).unwrap().spectral_radius().unwrap();
        assert!(
            (t_rho - t_expected.norm()).abs() < 1e-12 && t_rho < 1.0,
            "Tustin, T = {dt}"
        );
        assert!(
            (z_rho - z_expected).abs() < 1e-12 * (1.0 + z_expected),
            "ZOH, T = {dt}"
        );
    }
}

#[test]
fn static_gains_are_unchanged() {
    let g = StateSpace::gain(mat(&[&[1.0, -2.0]]));
    for gd in [tustin(&g, 0.01).unwrap(), zoh(&g, 0.01).unwrap()] {
        assert_eq!(gd.nstates(), 0);
        assert_eq!((gd.ninputs(), gd.noutputs()), (2, 1));
        assert_eq!(gd.d(), g.d());
        assert_eq!(gd.spectral_radius().unwrap(), 0.0);
    }
}

#[test]
fn bad_sample_periods_and_singular_tustin_are_errors() {
    let g = StateSpace::from_rows(&[vec![-1.0]], &[vec![1.0]], &[vec![1.0]], &[vec![0.0]]).unwrap();
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(tustin(&g, dt), Err(DiscretizeError::SamplePeriod { .. })),
            "{dt}"
        );
        assert!(
            matches!(zoh(&g, dt), Err(DiscretizeError::SamplePeriod { .. })),
            "{dt}"
        );
    }
    // A has the eigenvalue 2/T: I − A T/2 is singular.
    let pole = StateSpace::from_rows(&[vec![20.0]], &[vec![1.0]], &[vec![1.0]], &[vec![0.0]]).unwrap();
    assert!(matches!(tustin(&pole, 0.1), Err(DiscretizeError::Lti(_))));
}
