//! Polytopic synthesis on the paper's plants: the MB-PD/H∞ generalized plant (14 states) as
//! a single vertex against the Riccati γ_opt, and the LPV/H∞ design of Section IV.3.

use std::path::Path;

use formats::design::{Design, PlantSpec};
use formats::physical::PlantDescription;
use synth::hinf::{HinfOptions, synthesize};
use synth::lpv::{LpvOptions, PolytopicPlant, synthesize_polytopic};

fn design(name: &str) -> Design {
    Design::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../designs")
            .join(name),
    )
    .unwrap()
}

#[test]
fn paper_mbpd_hinf_plant_as_a_single_vertex_gives_the_riccati_gamma_opt() {
    let d = design("mbpd_hinf.ron");
    let PlantSpec::MbPdHinf(spec) = &d.file.plant else {
        panic!("not MB-PD/H∞")
    };
    let model = PlantDescription::load_for_design(&d.path, &spec.mbpd.physical).unwrap();
    let g = synth::mbpd_hinf::design(spec, &model).unwrap().generalized;
    let riccati = synthesize(
        g.sys(),
        g.nmeas(),
        g.ncon(),
        &HinfOptions {
            gamma_rel_tol: 1e-9,
            ..Default::default()
        },
    )
    .unwrap();
    let poly = PolytopicPlant {
        vertices: vec![g.sys().clone()],
        nmeas: g.nmeas(),
        ncon: g.ncon(),
    };
    // γ from the LMI tests alone, not narrowed from the Riccati bound.
    let options = LpvOptions {
        gamma_rel_tol: 1e-5,
        vertex_lower_bound: false,
        ..Default::default()
    };
    let lpv = synthesize_polytopic(&poly, &options).unwrap();
    let rel = (lpv.certificate.gamma_lmi / riccati.gamma_opt - 1.0).abs();
    eprintln!(
        "paper MB-PD/H∞ plant: Riccati γ_opt {:.9e}, LMI {:.9e} (rel {rel:.2e}); delivered {:.6e}, norm/γ {:.6}",
        riccati.gamma_opt, lpv.certificate.gamma_lmi, lpv.gamma, lpv.certificate.vertices[0].norm_over_gamma
    );
    assert!(rel < 1e-4, "relative difference {rel:.3e}");
    assert!(lpv.certificate.gamma_lmi >= riccati.gamma_opt * (1.0 - 1e-6));
    assert!(lpv.certificate.vertices[0].closed_loop_abscissa < 0.0);
}

/// Independent check of a multi-vertex design: blend plants and controllers at random
/// interior points with our own multilinear weights and test the closed loop's poles.
#[test]
fn poly_example_vertices_certified_and_blends_stable() {
    let d = design("poly_example.ron");
    let PlantSpec::Polytope(spec) = &d.file.plant else {
        panic!("not a polytope")
    };
    let plant = PolytopicPlant::of(&d.polytope_vertices(spec).unwrap());
    let lpv = synthesize_polytopic(&plant, &LpvOptions::default()).unwrap();
    for v in &lpv.certificate.vertices {
        assert!(
            v.closed_loop_abscissa < 0.0 && v.norm_over_gamma <= 1.0 + 1e-6,
            "{v:?}"
        );
        assert!(v.common_lyapunov.min_eigenvalue > 0.0);
    }
    for i in 0..=20 {
        let t = f64::from(i) / 20.0;
        let blend = |a: &lti::Matrix, b: &lti::Matrix| a * faer::Scale(1.0 - t) + b * faer::Scale(t);
        let (p0, p1) = (&plant.vertices[0], &plant.vertices[1]);
        let (k0, k1) = (&lpv.controllers[0], &lpv.controllers[1]);
        let p = lti::StateSpace::new(
            blend(p0.a(), p1.a()),
            blend(p0.b(), p1.b()),
            blend(p0.c(), p1.c()),
            blend(p0.d(), p1.d()),
        )
        .unwrap();
        let k = lti::StateSpace::new(
            blend(k0.a(), k1.a()),
            blend(k0.b(), k1.b()),
            blend(k0.c(), k1.c()),
            blend(k0.d(), k1.d()),
        )
        .unwrap();
        let closed = lti::interconnect::lft_lower(&p, &k, 1, 1).unwrap();
        assert!(closed.spectral_abscissa().unwrap() < 0.0, "t = {t}");
        let norm = lti::hinf_norm(&closed, Default::default()).unwrap().value;
        assert!(
            norm <= lpv.gamma * (1.0 + 1e-6),
            "t = {t}: {norm} > γ = {}",
            lpv.gamma
        );
    }
    // γ is at least each vertex's own optimum (1/√2 at a = −1, the harder vertex).
    assert!(lpv.certificate.gamma_lmi >= std::f64::consts::FRAC_1_SQRT_2 * (1.0 - 1e-6));
}

#[test]
fn vertex_dependent_b2_is_refused_with_its_name_and_vertex() {
    let d = design("poly_example.ron");
    let PlantSpec::Polytope(spec) = &d.file.plant else {
        panic!("not a polytope")
    };
    let mut spec = spec.clone();
    spec.vertices[1].b =
        formats::matrix_rows::MatrixRows::from_matrix(&lti::Matrix::from_fn(1, 2, |_, j| {
            if j == 1 { 2.0 } else { 1.0 }
        }));
    let plant = PolytopicPlant::of(&d.polytope_vertices(&spec).unwrap());
    let e = synthesize_polytopic(&plant, &LpvOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("B2") && e.contains("vertex 1"), "{e}");
}
