//! Property tests over seeded random plants: every delivered controller's certificate holds
//! (re-checked here with an independent frequency sweep), and γ_opt is invariant under
//! changes of state coordinates and channel scalings that leave the problem equivalent.

use faer::Mat;
use lti::interconnect::lft_lower;
use lti::{Matrix, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synth::hinf::{HinfOptions, synthesize};

struct Problem {
    plant: StateSpace,
    nmeas: usize,
    ncon: usize,
}

fn gaussian(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Matrix {
    Mat::from_fn(rows, cols, |_, _| {
        // Box–Muller.
        let u: f64 = rng.random_range(1e-12..1.0);
        let v: f64 = rng.random_range(0.0..1.0);
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    })
}

/// A random plant in the spirit of `rss`, with unstable modes allowed: `A = Q Λ Qᵀ` with `Q`
/// orthogonal and `Λ` block diagonal (real poles and lightly to well damped pairs, real parts
/// in [−3, 1]), Gaussian `B`, `C`, `D` with `D12`, `D21` kept away from rank deficiency.
/// Every third plant has `D11 = 0` and every second `D22 = 0`. The problems are not square
/// (`nz > ncon`, `nw > nmeas`): square ones can have an infimum of 0 that no controller attains.
fn random_problem(seed: u64) -> Problem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(2..=20);
    let ncon = rng.random_range(1..=3);
    let nmeas = rng.random_range(1..=3);
    let nz = ncon + rng.random_range(1..=3);
    let nw = nmeas + rng.random_range(1..=3);
    let mut lambda = Matrix::zeros(n, n);
    let mut i = 0;
    while i < n {
        let re = rng.random_range(-3.0..1.0);
        if i + 1 < n && rng.random_bool(0.5) {
            let im = rng.random_range(0.1..5.0);
            lambda[(i, i)] = re;
            lambda[(i + 1, i + 1)] = re;
            lambda[(i, i + 1)] = im;
            lambda[(i + 1, i)] = -im;
            i += 2;
        } else {
            lambda[(i, i)] = re;
            i += 1;
        }
    }
    let q = gaussian(&mut rng, n, n).qr().compute_Q();
    let a = &q * &lambda * q.transpose();
    let b = gaussian(&mut rng, n, nw + ncon);
    let c = gaussian(&mut rng, nz + nmeas, n);
    let mut d = gaussian(&mut rng, nz + nmeas, nw + ncon) * 0.5;
    for k in 0..ncon {
        d[(nz - ncon + k, nw + k)] += 1.0;
    }
    for k in 0..nmeas {
        d[(nz + k, nw - nmeas + k)] += 1.0;
    }
    if seed.is_multiple_of(3) {
        for i in 0..nz {
            for j in 0..nw {
                d[(i, j)] = 0.0;
            }
        }
    }
    if seed.is_multiple_of(2) {
        for i in nz..nz + nmeas {
            for j in nw..nw + ncon {
                d[(i, j)] = 0.0;
            }
        }
    }
    Problem {
        plant: StateSpace::new(a, b, c, d).unwrap(),
        nmeas,
        ncon,
    }
}

/// The same problem with `x = T x̃`, `u = S_u ũ`, `y = S_y⁻¹ ỹ`, `z̃ = α Q_z z`, `w = Q_w w̃ / α`
/// (orthogonal `Q_z`, `Q_w` and a scalar α leave `T_zw` unchanged).
fn equivalent(p: &Problem, seed: u64) -> Problem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let s = &p.plant;
    let (n, m, q) = (s.nstates(), s.ninputs(), s.noutputs());
    let (nw, nz) = (m - p.ncon, q - p.nmeas);
    let t = lti::linalg::eye(n) + gaussian(&mut rng, n, n) * (0.5 / (n as f64).sqrt());
    let su = lti::linalg::eye(p.ncon) * 3.0 + gaussian(&mut rng, p.ncon, p.ncon) * 0.5;
    let sy = lti::linalg::eye(p.nmeas) * 0.2 + gaussian(&mut rng, p.nmeas, p.nmeas) * 0.05;
    let qz = gaussian(&mut rng, nz, nz).qr().compute_Q();
    let qw = gaussian(&mut rng, nw, nw).qr().compute_Q();
    let alpha = 7.0;
    let input_map = lti::linalg::block_diag(&[(qw * (1.0 / alpha)).as_ref(), su.as_ref()]);
    let output_map = lti::linalg::block_diag(&[(qz * alpha).as_ref(), sy.as_ref()]);
    let moved = s.similarity(&t).unwrap();
    let plant = StateSpace::new(
        moved.a().clone(),
        moved.b() * &input_map,
        &output_map * moved.c(),
        &output_map * moved.d() * &input_map,
    )
    .unwrap();
    Problem {
        plant,
        nmeas: p.nmeas,
        ncon: p.ncon,
    }
}

/// Largest singular value over a dense frequency grid: a lower bound of ‖P ⋆ K‖∞ that does not
/// use the level-set method.
fn sweep(g: &StateSpace) -> f64 {
    let (v, _) = lti::hinf_norm::grid_lower_bound(g, 1e-4, 1e4, 400).unwrap();
    v
}

/// Relative tolerance of the γ_opt invariance: 1e-8, or what the conditioning of the two
/// Riccati equations allows in double precision when that is worse (κ · 1e-16, κ the larger
/// condition estimate of either problem).
fn invariance_tolerance(a: &synth::hinf::HinfCertificate, b: &synth::hinf::HinfCertificate) -> f64 {
    let kappa = [a, b]
        .iter()
        .filter_map(|c| c.riccati.as_ref())
        .flat_map(|r| [r.x_condition, r.y_condition])
        .fold(1.0f64, f64::max);
    1e-8f64.max(kappa * 1e-16)
}

#[test]
fn random_plants_certified_and_gamma_invariant() {
    let options = HinfOptions {
        gamma_rel_tol: 1e-10,
        ..Default::default()
    };
    let mut certified = 0;
    let mut within_1e8 = 0;
    let mut skipped = Vec::new();
    let mut refused = Vec::new();
    let mut failures = Vec::new();
    for seed in 0..200u64 {
        let p = random_problem(seed);
        let design = match synthesize(&p.plant, p.nmeas, p.ncon, &options) {
            Ok(d) => d,
            Err(
                e @ (synth::hinf::HinfError::Assumption { .. } | synth::hinf::HinfError::Infeasible { .. }),
            ) => {
                skipped.push((seed, e.to_string()));
                continue;
            }
            Err(e @ synth::hinf::HinfError::Certificate { .. }) => {
                // Refusing to deliver is allowed; delivering an uncertified controller is not.
                refused.push((seed, e.to_string()));
                continue;
            }
            Err(e) => {
                failures.push(format!("seed {seed}: {e}"));
                continue;
            }
        };
        let c = &design.certificate;
        assert!(c.closed_loop_abscissa < 0.0, "seed {seed}");
        assert!(c.norm_over_gamma <= 1.0 + 1e-6, "seed {seed}");
        // Independent re-check of the certificate: poles of the closed loop and a sweep.
        let closed = lft_lower(&p.plant, &design.controller, p.nmeas, p.ncon).unwrap();
        assert!(closed.spectral_abscissa().unwrap() < 0.0, "seed {seed}");
        let swept = sweep(&closed);
        assert!(
            swept <= design.gamma * (1.0 + 1e-6),
            "seed {seed}: sweep {swept} > γ {}",
            design.gamma
        );
        // Any stabilising controller's norm bounds γ_opt from above; the design's norm lies
        // between γ_opt and the delivered γ.
        assert!(
            c.closed_loop_hinf_norm >= design.gamma_opt * (1.0 - 1e-6),
            "seed {seed}: norm below γ_opt"
        );
        let q = equivalent(&p, seed);
        let other = match synthesize(&q.plant, q.nmeas, q.ncon, &options) {
            Ok(o) => o,
            Err(e) => {
                refused.push((seed, format!("equivalent plant: {e}")));
                continue;
            }
        };
        let rel = (other.gamma_opt / design.gamma_opt - 1.0).abs();
        let tol = invariance_tolerance(c, &other.certificate);
        if rel > tol {
            failures.push(format!(
                "seed {seed}: γ_opt {} vs {} (rel {rel:.2e} > {tol:.1e})",
                design.gamma_opt, other.gamma_opt
            ));
        }
        within_1e8 += usize::from(rel <= 1e-8);
        certified += 1;
    }
    println!(
        "certified {certified}, γ_opt invariant to 1e-8 in {within_1e8}, assumptions/infeasible {skipped:#?}, refused {refused:#?}"
    );
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(
        certified >= 190,
        "only {certified} of 200 plants certified; skipped: {skipped:#?}; refused: {refused:#?}"
    );
}
