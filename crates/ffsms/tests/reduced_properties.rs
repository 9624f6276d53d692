//! Structural properties of the reduced model: H symmetric positive definite, Ḣ − 2C
//! skew-symmetric, G skew-symmetric, g_h vanishing with h_cm.

mod common;

use common::{rng, sym};
use ffsms::{Parameters, ReducedModel};
use nalgebra::Vector2;

fn models() -> Vec<ReducedModel> {
    let p = Parameters::nominal();
    (0..4)
        .map(|seed| {
            let params = if seed == 0 {
                p
            } else {
                p.perturbed(seed, 0.2).unwrap().parameters
            };
            ReducedModel::new(&params).unwrap()
        })
        .collect()
}

#[test]
fn h_is_symmetric_positive_definite_over_a_grid() {
    for model in models() {
        let n = 73;
        for i in 0..n {
            for j in 0..n {
                let step = 2.0 * std::f64::consts::PI / (n - 1) as f64;
                let q = Vector2::new(
                    -std::f64::consts::PI + i as f64 * step,
                    -std::f64::consts::PI + j as f64 * step,
                );
                let h = model.reduced_inertia(&q);
                assert_eq!(h[(0, 1)], h[(1, 0)]);
                let eig = h.symmetric_eigenvalues();
                assert!(eig.min() > 1.0, "q = {q:?}: {eig:?}");
            }
        }
    }
}

#[test]
fn h_dot_minus_two_c_is_skew_symmetric() {
    let mut r = rng(20);
    for model in models() {
        for _ in 0..500 {
            let q = Vector2::new(sym(&mut r, 3.2), sym(&mut r, 3.2));
            let qd = Vector2::new(sym(&mut r, 1.0), sym(&mut r, 1.0));
            let dh = model.reduced_inertia_gradient(&q);
            let h_dot = dh[0] * qd[0] + dh[1] * qd[1];
            let n = h_dot - 2.0 * model.coriolis_matrix(&q, &qd);
            let scale = h_dot.norm() + model.coriolis_matrix(&q, &qd).norm();
            assert!((n + n.transpose()).norm() <= 1e-13 * scale, "{n}");
            let g = model.gyroscopic_matrix(&q);
            assert!((g + g.transpose()).norm() <= 1e-15 * g.norm().max(1e-300));
        }
    }
}

#[test]
fn c_h_is_quadratic_plus_gyroscopic_and_g_h_quadratic_in_momentum() {
    let mut r = rng(21);
    for model in models() {
        for _ in 0..100 {
            let q = Vector2::new(sym(&mut r, 3.2), sym(&mut r, 3.2));
            let qd = Vector2::new(sym(&mut r, 1.0), sym(&mut r, 1.0));
            let h = sym(&mut r, 50.0);
            let t = model.terms(h, &q, &qd);
            let t0 = model.terms(0.0, &q, &qd);
            let t2 = model.terms(h, &q, &(2.0 * qd));
            // c_h(h, q, 2q̇) = 4 (c_h − h G q̇) + 2 h G q̇.
            let gyro = h * (model.gyroscopic_matrix(&q) * qd);
            assert!((t2.c_h - (4.0 * (t.c_h - gyro) + 2.0 * gyro)).norm() < 1e-12 * t2.c_h.norm().max(1e-12));
            assert!((t0.c_h - (t.c_h - gyro)).norm() < 1e-12 * t.c_h.norm().max(1e-12));
            assert_eq!(t0.g_h, Vector2::zeros());
            let t_half = model.terms(0.5 * h, &q, &qd);
            assert!((t_half.g_h * 4.0 - t.g_h).norm() <= 1e-14 * t.g_h.norm());
            assert_eq!(model.terms(h, &q, &Vector2::zeros()).c_h, Vector2::zeros());
        }
    }
}
