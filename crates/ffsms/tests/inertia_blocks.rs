//! D₀, D_q, D_qq in closed form against the kinetic energy of the bodies computed from their
//! positions (exact derivatives by dual numbers), and against the full model's mass matrix
//! with the base translation eliminated; closed-form derivatives against finite differences.

mod common;

use common::{Dual, rel, rigid_points, rng, sym};
use ffsms::{FullModel, Parameters, ReducedModel, coordinate};
use nalgebra::{Matrix2, Matrix3, Vector2};

/// D = Σ mᵢ JᵢᵀJᵢ + Iᵢ sᵢsᵢᵀ with Jᵢ = ∂(rᵢ − r_cm)/∂(θ₀, q₁, q₂).
fn kinetic_matrix(p: &Parameters, q: &Vector2<f64>) -> Matrix3<f64> {
    let th = Dual::<3>::variable(0.3, 0);
    let q1 = Dual::variable(q[0], 1);
    let q2 = Dual::variable(q[1], 2);
    let zero = Dual::constant(0.0);
    let pts = rigid_points(p, zero, zero, th, q1, q2);
    let masses = [p.base.mass, p.links[0].mass, p.links[1].mass];
    let inertias = [p.base.inertia, p.links[0].inertia, p.links[1].inertia];
    let total: f64 = masses.iter().sum();
    let com: [[f64; 3]; 2] = std::array::from_fn(|a| {
        std::array::from_fn(|k| (0..3).map(|i| masses[i] * pts[i][a].d[k]).sum::<f64>() / total)
    });
    let mut d = Matrix3::zeros();
    for i in 0..3 {
        let j = nalgebra::Matrix2x3::from_fn(|a, k| pts[i][a].d[k] - com[a][k]);
        d += masses[i] * j.transpose() * j;
        let s = nalgebra::Vector3::from_fn(|k, _| if k <= i { 1.0 } else { 0.0 });
        d += inertias[i] * s * s.transpose();
    }
    d
}

fn closed_form(model: &ReducedModel, q: &Vector2<f64>) -> Matrix3<f64> {
    let b = model.inertia_blocks(q);
    Matrix3::new(
        b.d0,
        b.d_q[0],
        b.d_q[1],
        b.d_q[0],
        b.d_qq[(0, 0)],
        b.d_qq[(0, 1)],
        b.d_q[1],
        b.d_qq[(1, 0)],
        b.d_qq[(1, 1)],
    )
}

fn test_parameters() -> [Parameters; 2] {
    let nominal = Parameters::nominal();
    let perturbed = nominal.perturbed(11, 0.2).unwrap().parameters;
    [nominal, perturbed]
}

#[test]
fn closed_form_blocks_equal_the_bodies_kinetic_energy() {
    let mut r = rng(1);
    for p in test_parameters() {
        let model = ReducedModel::new(&p).unwrap();
        for _ in 0..200 {
            let q = Vector2::new(sym(&mut r, 3.5), sym(&mut r, 3.5));
            let a = closed_form(&model, &q);
            let b = kinetic_matrix(&p, &q);
            assert!(rel(a.as_slice(), b.as_slice()) < 1e-13, "q = {q:?}\n{a}\n{b}");
        }
    }
}

#[test]
fn closed_form_blocks_equal_the_full_mass_matrix_at_zero_linear_momentum() {
    let mut r = rng(2);
    for p in test_parameters() {
        let model = ReducedModel::new(&p).unwrap();
        let full = FullModel::new(&p.rigid()).unwrap();
        for _ in 0..100 {
            let mut coords = ffsms::Coordinates::zeros();
            for i in 0..5 {
                coords[i] = sym(&mut r, 3.0);
            }
            let m = full.mass_matrix(&coords);
            let mtt: Matrix2<f64> = m.fixed_view::<2, 2>(0, 0).into_owned();
            let mtr = m.fixed_view::<2, 3>(0, coordinate::THETA0).into_owned();
            let mrr: Matrix3<f64> = m
                .fixed_view::<3, 3>(coordinate::THETA0, coordinate::THETA0)
                .into_owned();
            let schur = mrr - mtr.transpose() * mtt.try_inverse().unwrap() * mtr;
            let q = Vector2::new(coords[coordinate::Q1], coords[coordinate::Q2]);
            let d = closed_form(&model, &q);
            assert!(rel(schur.as_slice(), d.as_slice()) < 1e-12);
        }
    }
}

#[test]
fn closed_form_derivatives_match_finite_differences() {
    let model = ReducedModel::new(&Parameters::nominal()).unwrap();
    let mut r = rng(3);
    let eps = 1e-6;
    for _ in 0..100 {
        let q = Vector2::new(sym(&mut r, 3.0), sym(&mut r, 3.0));
        let g = model.inertia_blocks_gradient(&q);
        let dh = model.reduced_inertia_gradient(&q);
        for k in 0..2 {
            let mut e = Vector2::zeros();
            e[k] = eps;
            let (bp, bm) = (model.inertia_blocks(&(q + e)), model.inertia_blocks(&(q - e)));
            let scale = model.inertia_blocks(&q).d0;
            let fd_d0 = (bp.d0 - bm.d0) / (2.0 * eps);
            assert!((fd_d0 - g.d0[k]).abs() < 1e-7 * scale);
            let fd_dq = (bp.d_q - bm.d_q) / (2.0 * eps);
            assert!((fd_dq - g.d_q.column(k)).norm() < 1e-7 * scale);
            let fd_dqq = (bp.d_qq - bm.d_qq) / (2.0 * eps);
            assert!((fd_dqq - g.d_qq[k]).norm() < 1e-7 * scale);
            let fd_h = (model.reduced_inertia(&(q + e)) - model.reduced_inertia(&(q - e))) / (2.0 * eps);
            assert!((fd_h - dh[k]).norm() < 1e-7 * model.reduced_inertia(&q).norm());
        }
    }
}
