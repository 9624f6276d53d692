//! The panel's assumed mode and the appendages' mass accounting.

mod common;

use common::{beta_l, mode, simpson};
use ffsms::panel::{CantileverMode, ModalIntegrals, first_cantilever_eigenvalue, modal_stiffness};
use ffsms::{FullModel, MassAccounting, ModelError, Parameters, ReducedModel, coordinate};

#[test]
fn mode_normalisation_and_modal_integrals() {
    let panel = Parameters::nominal().panel;
    let (l, sigma) = (panel.length, panel.mass_per_length());
    let bl = first_cantilever_eigenvalue();
    assert!((bl - 1.8751041).abs() < 1e-7);
    assert!((bl - beta_l()).abs() < 1e-14);
    let phi = CantileverMode::new(l);
    assert!((phi.shape(l) - 2.0).abs() < 1e-12);
    assert_eq!(phi.shape(0.0), 0.0);
    let m = ModalIntegrals::of(&panel);
    assert!((m.shape_squared / sigma - l).abs() < 1e-11 * l);
    assert!((m.mass - 1215.0).abs() < 1e-9);
    // ∫φ and ∫xφ from antiderivatives: with b = βx, ∫φ dx = [sinh b − sin b − s (cosh b + cos b)]/β,
    // ∫xφ dx = [x F(x)] − ∫F, F the antiderivative above.
    let beta = bl / l;
    let s = (bl.cosh() + bl.cos()) / (bl.sinh() + bl.sin());
    let f1 = |x: f64| {
        let b = beta * x;
        (b.sinh() - b.sin() - s * (b.cosh() + b.cos())) / beta
    };
    let f2 = |x: f64| {
        let b = beta * x;
        (b.cosh() + b.cos() - s * (b.sinh() + b.sin())) / (beta * beta)
    };
    let int_phi = f1(l) - f1(0.0);
    let int_x_phi = l * f1(l) - (f2(l) - f2(0.0));
    assert!((m.shape / sigma - int_phi).abs() < 1e-12 * l);
    assert!((m.moment_shape / sigma - int_x_phi).abs() < 1e-12 * l * l);
}

#[test]
fn modal_stiffness_is_the_bending_energy_and_gives_eq_11() {
    let panel = Parameters::nominal().panel;
    let m = ModalIntegrals::of(&panel);
    let (_, phi2) = mode(panel.length);
    let ei = panel.youngs_modulus * panel.width * panel.thickness.powi(3) / 12.0;
    let bending = ei * simpson(0.0, panel.length, 2000, |x| phi2(x).powi(2));
    let k = modal_stiffness(&panel, &m);
    assert!((k / bending - 1.0).abs() < 1e-10, "{k} vs {bending}");
    let omega = (k / m.shape_squared).sqrt();
    let eq11 = 3.516 * (ei / (panel.mass_per_length() * panel.length.powi(4))).sqrt();
    assert!((omega / eq11 - 1.0).abs() < 1e-5);
    // The paper's (42) prints 0.0917 rad/s, which Table II does not give.
    assert!((omega - 3.70).abs() < 0.01, "{omega}");
}

fn light_panel() -> Parameters {
    let mut p = Parameters::nominal();
    p.panel.thickness = 0.004;
    p.panel.length = 3.0;
    p.slosh.mount.point = [0.3, -0.4];
    p.mass_accounting = MassAccounting::IncludedInBase;
    p
}

#[test]
fn included_in_base_reproduces_body_0_at_rest() {
    let p = light_panel();
    let with = FullModel::new(&p).unwrap();
    let rigid = FullModel::new(&p.rigid()).unwrap();
    assert_eq!(with.total_mass(), rigid.total_mass());
    let mut q = ffsms::Coordinates::zeros();
    q[coordinate::THETA0] = 0.4;
    q[coordinate::Q1] = -0.3;
    q[coordinate::Q2] = 1.1;
    let (a, b) = (with.mass_matrix(&q), rigid.mass_matrix(&q));
    let rigid_block = |m: &nalgebra::SMatrix<f64, 7, 7>| m.fixed_view::<5, 5>(0, 0).into_owned();
    assert!((rigid_block(&a) - rigid_block(&b)).norm() < 1e-10 * b.norm());
    // The controller's model is still Table I.
    assert_eq!(
        ReducedModel::new(&p).unwrap(),
        ReducedModel::new(&p.rigid()).unwrap()
    );
    // Extra bodies instead: heavier, and the rigid block changes.
    let mut extra = p;
    extra.mass_accounting = MassAccounting::ExtraBodies;
    let e = FullModel::new(&extra).unwrap();
    assert!(e.total_mass() > rigid.total_mass() + 50.0);
    assert!((rigid_block(&e.mass_matrix(&q)) - rigid_block(&b)).norm() > 1.0);
}

#[test]
fn table_ii_panel_cannot_be_part_of_body_0() {
    let mut p = Parameters::nominal();
    p.mass_accounting = MassAccounting::IncludedInBase;
    assert!(matches!(
        FullModel::new(&p),
        Err(ModelError::InfeasibleMassAccounting {
            quantity: "inertia",
            ..
        })
    ));
    p.panel.enabled = false;
    FullModel::new(&p).unwrap();
    p.slosh.mass = 2500.0;
    assert!(matches!(
        FullModel::new(&p),
        Err(ModelError::InfeasibleMassAccounting { quantity: "mass", .. })
    ));
}

#[test]
fn parameters_read_from_ron_reject_unknown_fields() {
    let p = Parameters::nominal();
    let text = ron::to_string(&p).unwrap();
    let back: Parameters = ron::from_str(&text).unwrap();
    assert_eq!(back, p);
    let bad = text.replacen("youngs_modulus", "youngs_modulos", 1);
    let err = ron::from_str::<Parameters>(&bad).unwrap_err().to_string();
    assert!(err.contains("youngs_modulos"), "{err}");
}
