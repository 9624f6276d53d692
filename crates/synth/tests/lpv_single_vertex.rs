//! A single-vertex polytope is an LTI plant: the LMI γ must equal the Riccati γ_opt (a
//! different algorithm: γ-iteration on Hamiltonians) to 1e-4, and the vertex controller must
//! pass the same independent checks.

use lti::StateSpace;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synth::hinf::{HinfOptions, synthesize};
use synth::lpv::{LpvOptions, PolytopicDesign, PolytopicPlant, synthesize_polytopic};

/// A random well-scaled plant: n states with entries of order 1, stable or mildly unstable,
/// D11 = 0, D12 = [0; I], D21 = [0 I], D22 = 0 (the `hinfgs` form).
fn random_plant(seed: u64) -> (StateSpace, usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(2..=6);
    let (nw, nz) = (rng.random_range(1..=3) + 1, rng.random_range(1..=3) + 1);
    let (ncon, nmeas) = (1, 1);
    let mut g = |r: usize, c: usize| -> Vec<Vec<f64>> {
        (0..r)
            .map(|_| (0..c).map(|_| rng.random_range(-1.0..1.0)).collect())
            .collect()
    };
    let mut a = g(n, n);
    for (i, row) in a.iter_mut().enumerate() {
        row[i] -= 0.5;
    }
    let b1 = g(n, nw);
    let b2 = g(n, ncon);
    let c1 = g(nz, n);
    let c2 = g(nmeas, n);
    let b: Vec<Vec<f64>> = (0..n).map(|i| [b1[i].clone(), b2[i].clone()].concat()).collect();
    let c: Vec<Vec<f64>> = [c1, c2].concat();
    let mut d = vec![vec![0.0; nw + ncon]; nz + nmeas];
    d[nz - 1][nw] = 1.0; // D12 = [0; 1]
    d[nz][nw - 1] = 1.0; // D21 = [0 1]
    (StateSpace::from_rows(&a, &b, &c, &d).unwrap(), nmeas, ncon)
}

/// The Riccati γ_opt of random plant `seed` (bisection to 1e-9) and its single-vertex
/// polytopic design with `options`.
fn riccati_and_lmi(seed: u64, options: &LpvOptions) -> (StateSpace, f64, PolytopicDesign) {
    let (p, nmeas, ncon) = random_plant(seed);
    let riccati = synthesize(
        &p,
        nmeas,
        ncon,
        &HinfOptions {
            gamma_rel_tol: 1e-9,
            ..Default::default()
        },
    )
    .expect("Riccati synthesis")
    .gamma_opt;
    let poly = PolytopicPlant {
        vertices: vec![p.clone()],
        nmeas,
        ncon,
    };
    let lpv = synthesize_polytopic(&poly, options)
        .unwrap_or_else(|e| panic!("seed {seed}: Riccati {riccati:.6e}: {e}"));
    (p, riccati, lpv)
}

#[test]
fn single_vertex_matches_riccati_gamma_opt_on_random_plants() {
    let mut worst: f64 = 0.0;
    let mut within = 0;
    // γ from the LMI tests alone, not narrowed from the Riccati bound.
    let options = LpvOptions {
        vertex_lower_bound: false,
        ..Default::default()
    };
    for seed in 0..40u64 {
        let (p, riccati, lpv) = riccati_and_lmi(seed, &options);
        let rel = (lpv.certificate.gamma_lmi / riccati - 1.0).abs();
        eprintln!(
            "seed {seed}: n = {}, Riccati {riccati:.9e}, LMI {:.9e}, rel {rel:.2e}, cert norm/γ {:.6}",
            p.nstates(),
            lpv.certificate.gamma_lmi,
            lpv.certificate.vertices[0].norm_over_gamma
        );
        let v = &lpv.certificate.vertices[0];
        assert!(
            v.closed_loop_abscissa < 0.0 && v.norm_over_gamma <= 1.0 + 1e-6,
            "seed {seed}: {v:?}"
        );
        assert!(
            lpv.certificate.gamma_lmi >= riccati * (1.0 - 1e-6),
            "seed {seed}: LMI below the Riccati optimum"
        );
        worst = worst.max(rel);
        within += usize::from(rel < 1e-4);
    }
    assert!(within == 40, "only {within} of 40 within 1e-4");
    eprintln!("worst relative difference {worst:.3e}");
}

/// The same comparison with nothing taken from the Riccati route: no performance scale
/// (γ₀ = 1), no balancing from X∞, Y∞, no vertex bound.
#[test]
fn single_vertex_matches_riccati_gamma_opt_without_riccati_scaling_or_balancing() {
    let options = LpvOptions {
        vertex_lower_bound: false,
        gamma_scale: Some(1.0),
        balance_states: false,
        ..Default::default()
    };
    for seed in 0..10u64 {
        let (_, riccati, lpv) = riccati_and_lmi(seed, &options);
        let rel = lpv.certificate.gamma_lmi / riccati - 1.0;
        eprintln!(
            "seed {seed}: Riccati {riccati:.9e}, LMI {:.9e}, rel {rel:.2e}",
            lpv.certificate.gamma_lmi
        );
        assert!(
            (-1e-6..1e-4).contains(&rel),
            "seed {seed}: LMI {:.9e} vs Riccati {riccati:.9e}",
            lpv.certificate.gamma_lmi
        );
    }
}
