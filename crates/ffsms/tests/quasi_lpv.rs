//! The quasi-LPV identity (27): [q̇; −H⁻¹(c_h + g_h)] = A(ρ(x)) x, at random states and near
//! q = 0.

mod common;

use common::{rng, sym};
use ffsms::lpv::{affine_basis, input_matrix, sinc, state_matrix};
use ffsms::{Parameters, QuasiLpv, ReducedModel};
use nalgebra::{Vector2, Vector4};

/// Checks −H⁻¹(c_h + g_h) = [ρ₁..ρ₄; ρ₅..ρ₈] x row by row, relative to the size of the
/// largest term |ρᵢⱼ xⱼ| of the row (the scale at which rounding happens).
fn check(model: &ReducedModel, h_cm: f64, x: &Vector4<f64>) {
    let lpv = QuasiLpv::new(*model, h_cm);
    let q = Vector2::new(x[0], x[1]);
    let qd = Vector2::new(x[2], x[3]);
    let t = model.terms(h_cm, &q, &qd);
    let direct = -t.h.try_inverse().unwrap() * (t.c_h + t.g_h);
    let rho = lpv.scheduling_parameters(x).unwrap();
    assert!(rho.iter().all(|r| r.is_finite()));
    let a = lpv.state_matrix(x).unwrap();
    let ax = a * x;
    assert_eq!(ax[0], x[2]);
    assert_eq!(ax[1], x[3]);
    for i in 0..2 {
        let scale = (0..4).map(|j| (a[(2 + i, j)] * x[j]).abs()).fold(0.0, f64::max);
        let err = (ax[2 + i] - direct[i]).abs();
        assert!(
            err <= 1e-12 * scale || (scale == 0.0 && direct[i] == 0.0),
            "x = {x:?}, h = {h_cm}: {} vs {} (scale {scale})",
            ax[2 + i],
            direct[i]
        );
    }
}

#[test]
fn identity_holds_at_random_states() {
    let mut r = rng(30);
    let p = Parameters::nominal();
    for params in [p, p.perturbed(3, 0.2).unwrap().parameters] {
        let model = ReducedModel::new(&params).unwrap();
        for _ in 0..2000 {
            let x = Vector4::new(
                sym(&mut r, 3.2),
                sym(&mut r, 3.2),
                sym(&mut r, 0.5),
                sym(&mut r, 0.5),
            );
            check(&model, sym(&mut r, 100.0), &x);
        }
    }
}

#[test]
fn identity_holds_near_zero_joint_angles() {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let mut r = rng(31);
    let tiny = [
        0.0, 1e-300, 1e-15, -1e-12, 1e-9, -1e-6, 1e-4, 9.99e-4, 1.001e-3, -0.01,
    ];
    for &a in &tiny {
        for &b in &tiny {
            for h in [0.0, 3.0, -75.0] {
                for x in [
                    Vector4::new(a, b, 0.0, 0.0),
                    Vector4::new(a, b, sym(&mut r, 0.5), sym(&mut r, 0.5)),
                    Vector4::new(a, -a + b, 0.0, 0.0),
                    Vector4::new(a, 0.7, 0.0, 0.0),
                    Vector4::new(-1.3, b, 0.0, 0.0),
                ] {
                    check(&model, h, &x);
                }
            }
        }
    }
}

#[test]
fn position_columns_vanish_without_angular_momentum() {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let lpv = QuasiLpv::new(model, 0.0);
    let rho = lpv
        .scheduling_parameters(&Vector4::new(0.4, -1.1, 0.2, 0.1))
        .unwrap();
    for i in [0, 1, 4, 5] {
        assert_eq!(rho[i], 0.0);
    }
    assert!(rho[2] != 0.0);
}

#[test]
fn affine_form_and_sinc() {
    let (a0, basis) = affine_basis();
    let rho = ffsms::SchedulingParameters::from_fn(|i, _| i as f64 + 1.0);
    let a = state_matrix(&rho);
    let sum = basis.iter().zip(rho.iter()).fold(a0, |acc, (m, r)| acc + m * *r);
    assert_eq!(a, sum);
    assert_eq!(
        a.row(2).iter().copied().collect::<Vec<_>>(),
        vec![1.0, 2.0, 3.0, 4.0]
    );
    assert_eq!(
        a.row(3).iter().copied().collect::<Vec<_>>(),
        vec![5.0, 6.0, 7.0, 8.0]
    );
    assert_eq!(a[(0, 2)], 1.0);
    assert_eq!(a[(1, 3)], 1.0);
    let b = input_matrix();
    assert_eq!(b[(2, 0)], 1.0);
    assert_eq!(b[(3, 1)], 1.0);
    assert_eq!(b.sum(), 2.0);
    assert_eq!(sinc(0.0), 1.0);
    for z in [1e-8, 5e-4, 9.9e-4, 1e-3, 1.01e-3, 0.3, -2.0] {
        let reference = if z == 1e-8 { 1.0 } else { f64::sin(z) / z };
        assert!(
            (sinc(z) - reference).abs() <= 2.3e-16,
            "{z}: {}",
            sinc(z) - reference
        );
    }
}
