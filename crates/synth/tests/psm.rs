//! PSM reduction (synth::psm) against expectations built independently: data of a known
//! rank, data with known singular values, the original affine model (30) evaluated directly,
//! and the bound ‖A(ρ) − A(θ(ρ))‖_F ≤ max sᵢ · σ_{m+1} · √(Σ‖Aᵢ‖_F²) from the discarded
//! singular values.

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synth::psm::{Order, Psm, PsmError, PsmOptions, Scaling, ffsms_affine_basis};

fn options(order: Order, margin: f64) -> PsmOptions {
    PsmOptions {
        scaling: Scaling::MaxDeviation,
        order,
        margin,
    }
}

/// N samples of ρ = c + W z with W l×r and z random: centred data of rank r exactly.
fn rank_data(l: usize, r: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Components of very different physical size, as ρ₁…ρ₈ are; the mean of the same size
    // as the variation, so that centring loses no digits (a mean 10^k times the variation
    // would put a floor of 10^k ε on the tail singular values).
    let size: Vec<f64> = (0..l).map(|i| 10f64.powi(i as i32 - 4)).collect();
    let c: Vec<f64> = (0..l).map(|i| size[i] * rng.random_range(-5.0..5.0)).collect();
    let w: Vec<Vec<f64>> = (0..l)
        .map(|i| (0..r).map(|_| size[i] * rng.random_range(-1.0..1.0)).collect())
        .collect();
    (0..n)
        .map(|_| {
            let z: Vec<f64> = (0..r).map(|_| rng.random_range(-1.0..1.0)).collect();
            (0..l)
                .map(|i| c[i] + w[i].iter().zip(&z).map(|(a, b)| a * b).sum::<f64>())
                .collect()
        })
        .collect()
}

fn random_basis(l: usize, n: usize, seed: u64) -> (Mat<f64>, Vec<Mat<f64>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut m = || Mat::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
    let a0 = m();
    (a0, (0..l).map(|_| m()).collect())
}

/// A(ρ) = A₀ + Σ ρᵢ Aᵢ, evaluated directly.
fn affine(a0: &Mat<f64>, basis: &[Mat<f64>], rho: &[f64]) -> Mat<f64> {
    Mat::from_fn(a0.nrows(), a0.ncols(), |r, c| {
        a0[(r, c)] + basis.iter().zip(rho).map(|(a, p)| a[(r, c)] * p).sum::<f64>()
    })
}

fn fro(m: &Mat<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

#[test]
fn known_rank_gives_zero_tail_and_zero_error() {
    for (r, seed) in [(1, 1), (3, 2), (5, 3)] {
        let data = rank_data(8, r, 300, seed);
        let psm = Psm::fit(&data, &options(Order::Count(r), 0.0)).unwrap();
        let s = &psm.singular_values;
        assert_eq!(s.len(), 8);
        assert!(s.windows(2).all(|w| w[0] >= w[1]), "{s:?}");
        assert!(s[r - 1] > 1e-3 * s[0], "rank {r}: {s:?}");
        for &t in &s[r..] {
            assert!(t < 1e-12 * s[0], "rank {r}: tail {t:e} of {s:?}");
        }
        assert!(psm.reconstruction_error < 1e-13, "{}", psm.reconstruction_error);
        assert!(psm.reconstruction_errors[r - 1] > 1e-3);
        assert_eq!(psm.reconstruction_errors[0], 1.0);
        assert_eq!(psm.reconstruction_errors[8], 0.0);
        // Every sample is reproduced by ρ̄ + S U_m θ.
        for rho in &data {
            let back = psm.rho(&psm.theta(rho).unwrap()).unwrap();
            for (a, b) in rho.iter().zip(&back) {
                assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "{a} vs {b}");
            }
        }
    }
}

#[test]
fn known_singular_values_and_energy_order() {
    // Centred columns diag(3, 2, 1) [h1; h2; h3] with Hadamard rows orthonormal and orthogonal
    // to (1, 1, 1, 1): singular values exactly 3, 2, 1 without scaling.
    let h = [
        [1.0, -1.0, 1.0, -1.0],
        [1.0, 1.0, -1.0, -1.0],
        [1.0, -1.0, -1.0, 1.0],
    ];
    let sigma = [3.0, 2.0, 1.0];
    let mean = [7.0, -2.0, 0.5];
    let data: Vec<Vec<f64>> = (0..4)
        .map(|k| (0..3).map(|i| mean[i] + sigma[i] * h[i][k] / 2.0).collect())
        .collect();
    let fit = |order| {
        Psm::fit(
            &data,
            &PsmOptions {
                scaling: Scaling::None,
                order,
                margin: 0.0,
            },
        )
        .unwrap()
    };
    let psm = fit(Order::Count(1));
    for (a, b) in psm.singular_values.iter().zip(sigma) {
        assert!((a - b).abs() < 1e-14, "{:?}", psm.singular_values);
    }
    let expected = [1.0, (5.0f64 / 14.0).sqrt(), (1.0f64 / 14.0).sqrt(), 0.0];
    for (a, b) in psm.reconstruction_errors.iter().zip(expected) {
        assert!((a - b).abs() < 1e-14, "{:?}", psm.reconstruction_errors);
    }
    for (a, b) in psm.means.iter().zip(mean) {
        assert!((a - b).abs() < 1e-14);
    }
    // Energy: 9/14 = 0.64, 13/14 = 0.93, 14/14.
    assert_eq!(fit(Order::Energy(0.6)).order, 1);
    assert_eq!(fit(Order::Energy(0.9)).order, 2);
    assert_eq!(fit(Order::Energy(0.95)).order, 3);
    assert_eq!(fit(Order::Energy(1.0)).order, 3);
    let e = fit(Order::Energy(0.9));
    assert!((e.reconstruction_error - expected[2]).abs() < 1e-14);
}

#[test]
fn reconstruction_error_matches_the_residual_of_the_mapping() {
    // Full-rank data: e_m from the singular values equals the residual of ρ ↦ θ ↦ ρ̂
    // measured in the normalised coordinates.
    let mut data = rank_data(8, 3, 400, 7);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for rho in &mut data {
        for (i, v) in rho.iter_mut().enumerate() {
            *v += 0.05 * 10f64.powi(i as i32 - 4) * rng.random_range(-1.0..1.0);
        }
    }
    for m in 1..=7 {
        let psm = Psm::fit(&data, &options(Order::Count(m), 0.0)).unwrap();
        let (mut num, mut den) = (0.0, 0.0);
        for rho in &data {
            let back = psm.rho(&psm.theta(rho).unwrap()).unwrap();
            for i in 0..8 {
                num += ((rho[i] - back[i]) / psm.scales[i]).powi(2);
                den += ((rho[i] - psm.means[i]) / psm.scales[i]).powi(2);
            }
        }
        let direct = (num / den).sqrt();
        assert!(
            (direct - psm.reconstruction_error).abs() < 1e-10,
            "m = {m}: {direct} vs {}",
            psm.reconstruction_error
        );
    }
}

#[test]
fn mapped_model_within_the_singular_value_bound() {
    let mut data = rank_data(8, 4, 300, 11);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for rho in &mut data {
        for (i, v) in rho.iter_mut().enumerate() {
            *v += 0.02 * 10f64.powi(i as i32 - 4) * rng.random_range(-1.0..1.0);
        }
    }
    let bases = [random_basis(8, 4, 13), ffsms_affine_basis()];
    for (a0, basis) in &bases {
        let basis_norm = basis.iter().map(|a| fro(a).powi(2)).sum::<f64>().sqrt();
        for m in [2, 4, 6, 8] {
            let psm = Psm::fit(&data, &options(Order::Count(m), 0.1)).unwrap();
            let mapped = psm.map_affine(a0.as_ref(), basis).unwrap();
            let s_max = psm.scales.iter().copied().fold(0.0, f64::max);
            let tail = psm.singular_values.get(m).copied().unwrap_or(0.0);
            let bound = s_max * tail * basis_norm;
            let mut worst = 0.0f64;
            for rho in &data {
                let theta = psm.theta(rho).unwrap();
                let diff = affine(a0, basis, rho) - mapped.state_matrix(&theta).unwrap();
                // Rounding of the two evaluations, relative to the size of A(ρ).
                let rounding = 1e-13 * (1.0 + fro(&affine(a0, basis, rho)));
                worst = worst.max(fro(&diff) - rounding);
            }
            assert!(
                worst <= bound * (1.0 + 1e-9),
                "m = {m}: {worst:e} > bound {bound:e}"
            );
            if m < 8 {
                assert!(worst > 0.0);
            }
        }
    }
}

#[test]
fn every_sample_in_the_box_and_vertices() {
    let data = rank_data(8, 6, 250, 21);
    let (a0, basis) = random_basis(8, 3, 22);
    for margin in [0.0, 0.25] {
        let psm = Psm::fit(&data, &options(Order::Count(4), margin)).unwrap();
        for rho in &data {
            assert!(psm.contains(&psm.theta(rho).unwrap()));
        }
        for j in 0..4 {
            // Each half-width grows by the factor 1 + margin about the same centre.
            let half = 0.5 * (psm.theta_max[j] - psm.theta_min[j]);
            let centre = 0.5 * (psm.theta_max[j] + psm.theta_min[j]);
            assert!((0.5 * (psm.upper[j] - psm.lower[j]) - (1.0 + margin) * half).abs() < 1e-12 * half);
            assert!((0.5 * (psm.upper[j] + psm.lower[j]) - centre).abs() < 1e-12 * half);
            assert!(psm.upper[j] - psm.lower[j] > 0.0);
        }
        if margin == 0.0 {
            // The box is tight: each bound is attained by a sample.
            let thetas: Vec<Vec<f64>> = data.iter().map(|r| psm.theta(r).unwrap()).collect();
            for j in 0..4 {
                assert!(thetas.iter().any(|t| t[j] == psm.lower[j]));
                assert!(thetas.iter().any(|t| t[j] == psm.upper[j]));
            }
        }
        let mapped = psm.map_affine(a0.as_ref(), &basis).unwrap();
        let vertices = mapped.vertices().unwrap();
        assert_eq!(vertices.len(), 16);
        for (k, v) in vertices.iter().enumerate() {
            for j in 0..4 {
                let expected = if k >> j & 1 == 1 {
                    psm.upper[j]
                } else {
                    psm.lower[j]
                };
                assert_eq!(v.theta[j], expected);
            }
            // The vertex plant is the original model at ρ̂ = ρ̄ + S U_m θ.
            let direct = affine(&a0, &basis, &psm.rho(&v.theta).unwrap());
            let scale = fro(&direct).max(1.0);
            assert!(fro(&(direct - &v.a)) < 1e-12 * scale);
        }
        for i in 0..16 {
            for j in 0..i {
                assert!(vertices[i].theta != vertices[j].theta);
            }
        }
    }
    let psm = Psm::fit(&data, &options(Order::Count(2), 0.0)).unwrap();
    assert_eq!(
        psm.map_affine(a0.as_ref(), &basis)
            .unwrap()
            .vertices()
            .unwrap()
            .len(),
        4
    );
}

#[test]
fn constant_components() {
    // ρ₃ constant at 2.5, ρ₆ identically 0 (as the position columns with h_cm = 0).
    let mut data = rank_data(8, 3, 100, 31);
    for rho in &mut data {
        rho[2] = 2.5;
        rho[5] = 0.0;
    }
    for scaling in [Scaling::MaxDeviation, Scaling::StandardDeviation, Scaling::None] {
        let psm = Psm::fit(
            &data,
            &PsmOptions {
                scaling,
                order: Order::Count(3),
                margin: 0.1,
            },
        )
        .unwrap();
        assert_eq!(psm.constant_components, vec![2, 5]);
        assert_eq!(psm.means[2], 2.5);
        assert_eq!(psm.means[5], 0.0);
        assert_eq!(psm.scales[2], 1.0);
        assert_eq!(psm.scales[5], 1.0);
        assert!(psm.singular_values.iter().all(|s| s.is_finite()));
        assert!(psm.reconstruction_error < 1e-13);
        for u in &psm.directions {
            assert_eq!(u[2], 0.0);
            assert_eq!(u[5], 0.0);
        }
        let (a0, basis) = ffsms_affine_basis();
        let mapped = psm.map_affine(a0.as_ref(), &basis).unwrap();
        for v in mapped.vertices().unwrap() {
            // Unit basis: A[2][2] is ρ₃ and A[3][1] is ρ₆, fixed at every vertex.
            assert_eq!(v.a[(2, 2)], 2.5);
            assert_eq!(v.a[(3, 1)], 0.0);
        }
    }
    // All components constant: no direction carries energy.
    let flat = vec![vec![1.0, 0.0, -3.0]; 10];
    let psm = Psm::fit(&flat, &options(Order::Energy(0.99), 0.1)).unwrap();
    assert_eq!(psm.order, 0);
    assert!(psm.singular_values.iter().all(|&s| s == 0.0));
    assert!(psm.reconstruction_errors.iter().all(|&e| e == 0.0));
    let psm = Psm::fit(&flat, &options(Order::Count(2), 0.1)).unwrap();
    assert_eq!(psm.theta(&flat[0]).unwrap(), vec![0.0, 0.0]);
    assert_eq!(psm.rho(&[0.0, 0.0]).unwrap(), flat[0]);
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let none: Vec<Vec<f64>> = Vec::new();
    let opts = PsmOptions::default();
    assert!(matches!(Psm::fit(&none, &opts), Err(PsmError::Empty { .. })));
    assert!(matches!(
        Psm::fit(&[Vec::<f64>::new()], &opts),
        Err(PsmError::Empty { .. })
    ));
    let ragged = vec![vec![1.0, 2.0], vec![1.0]];
    assert!(matches!(
        Psm::fit(&ragged, &opts),
        Err(PsmError::Length {
            index: 1,
            expected: 2,
            found: 1,
            ..
        })
    ));
    let nan = vec![vec![1.0, 2.0], vec![1.0, f64::NAN]];
    assert!(matches!(
        Psm::fit(&nan, &opts),
        Err(PsmError::NonFinite {
            sample: 1,
            component: 1,
            ..
        })
    ));
    let small = vec![vec![1.0, 2.0, 3.0], vec![2.0, 1.0, 0.0]];
    assert!(matches!(
        Psm::fit(&small, &options(Order::Count(3), 0.0)),
        Err(PsmError::Order {
            requested: 3,
            available: 2
        })
    ));
    for margin in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Psm::fit(&small, &options(Order::Count(1), margin)),
            Err(PsmError::Option { option: "margin", .. })
        ));
    }
    for f in [0.0, 1.5, f64::NAN] {
        assert!(matches!(
            Psm::fit(&small, &options(Order::Energy(f), 0.0)),
            Err(PsmError::Option { .. })
        ));
    }
    let psm = Psm::fit(&small, &options(Order::Count(1), 0.0)).unwrap();
    assert!(matches!(
        psm.theta(&[1.0]),
        Err(PsmError::Length { what: "rho", .. })
    ));
    assert!(matches!(
        psm.rho(&[1.0, 2.0]),
        Err(PsmError::Length { what: "theta", .. })
    ));
    let (a0, basis) = random_basis(2, 2, 1);
    assert!(matches!(
        psm.map_affine(a0.as_ref(), &basis),
        Err(PsmError::Basis { .. })
    ));
    let mut bad = random_basis(3, 2, 1).1;
    bad[1] = Mat::zeros(3, 2);
    assert!(matches!(
        psm.map_affine(a0.as_ref(), &bad),
        Err(PsmError::Basis { .. })
    ));
}

#[test]
fn controller_file_record_round_trip() {
    let psm = Psm::fit(&rank_data(8, 4, 50, 41), &PsmOptions::default()).unwrap();
    let text = ron::to_string(&psm.record()).unwrap();
    let back: formats::PsmRecord = ron::from_str(&text).unwrap();
    assert_eq!(back.order, psm.order);
    assert_eq!(back.directions.len(), 4);
    assert_eq!(
        (&back.means, &back.scales, &back.constant_components),
        (&psm.means, &psm.scales, &psm.constant_components)
    );
    assert_eq!(
        (&back.directions, &back.lower, &back.upper),
        (&psm.directions, &psm.lower, &psm.upper)
    );
    for (a, b) in back.singular_values.iter().zip(&psm.singular_values) {
        assert!((a - b).abs() <= 1e-15 * a.abs());
    }
}
