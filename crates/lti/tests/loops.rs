//! The loop functions, the singular-value curves and the mixed-sensitivity plant checked at
//! frequencies against the frequency-domain algebra on the parts' responses, computed here:
//!
//! - [`LoopSensitivities`]: `S_o = (I + G K)⁻¹`, `T_o = G K S_o`, `S_i = (I + K G)⁻¹`,
//!   `T_i = K G S_i`, `CS_o = K S_o`, `PS_i = G S_i` and the loops `G K`, `K G`, for stable and
//!   unstable plants, with `S + T = I` at both points;
//! - [`frequency::sigma`]: every singular value against `C (jωI − A)⁻¹ B + D` formed by a
//!   hand-written complex Gaussian elimination and the square roots of the eigenvalues of the
//!   Hermitian Gram matrix; [`frequency::adaptive_grid`] on a resonance with `ζ = 10⁻³`;
//! - [`augmented_plant`]: `P ⋆ K` against `[W_S S; W_U K S; W_T T]` for every set of weights,
//!   and the typed errors for an empty set and for weights of the wrong size.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side, c64};
use lti::frequency::{self, adaptive_grid, sigma};
use lti::interconnect::lft_lower;
use lti::loops::LoopSensitivities;
use lti::mixsyn::{MixedWeights, augmented_plant};
use lti::{LtiError, Matrix, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type CMat = Mat<c64>;

/// Frequencies (rad/s) of the loop and LFT checks, DC included.
const OMEGAS: [f64; 7] = [0.0, 0.05, 0.37, 1.0, 2.9, 17.0, 250.0];

/// Relative tolerance of every comparison.
const TOL: f64 = 1e-10;

/// A random realization; `A` is drawn until it is stable (`stable`) or has a pole in the open
/// right half plane (`!stable`).
fn random_ss(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize, stable: bool) -> StateSpace {
    let shift = if stable { -1.5 } else { 0.4 };
    let a = loop {
        let a = Matrix::from_fn(n, n, |i, j| {
            rng.random_range(-1.0..1.0) + if i == j { shift } else { 0.0 }
        });
        if n == 0 {
            break a;
        }
        let abscissa = StateSpace::new(
            a.clone(),
            Matrix::zeros(n, 0),
            Matrix::zeros(0, n),
            Matrix::zeros(0, 0),
        )
        .unwrap()
        .spectral_abscissa()
        .unwrap();
        let wanted = if stable { abscissa < -1e-3 } else { abscissa > 1e-3 };
        if wanted {
            break a;
        }
    };
    let b = Matrix::from_fn(n, m, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(p, n, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(p, m, |_, _| 0.4 * rng.random_range(-1.0..1.0));
    StateSpace::new(a, b, c, d).unwrap()
}

fn cx(m: &Matrix) -> CMat {
    CMat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// `C (jωI − A)⁻¹ B + D` with faer's complex LU solve (not `lti`'s `transfer_at`).
fn tf(g: &StateSpace, omega: f64) -> CMat {
    let n = g.nstates();
    if n == 0 {
        return cx(g.d());
    }
    let s = c64::new(0.0, omega);
    let si_a = CMat::from_fn(n, n, |i, j| {
        let v = c64::new(-g.a()[(i, j)], 0.0);
        if i == j { v + s } else { v }
    });
    let x = si_a.as_ref().partial_piv_lu().solve(cx(g.b()).as_ref());
    cx(g.c()) * x + cx(g.d())
}

fn eye(n: usize) -> CMat {
    CMat::from_fn(n, n, |i, j| c64::new(if i == j { 1.0 } else { 0.0 }, 0.0))
}

/// `M⁻¹ R` by faer's complex LU.
fn solve(m: &CMat, r: &CMat) -> CMat {
    m.as_ref().partial_piv_lu().solve(r.as_ref())
}

/// `‖got − want‖_F / ‖want‖_F`, after checking the shapes.
fn rel_error(got: &CMat, want: &CMat, what: &str) -> f64 {
    assert_eq!(
        (got.nrows(), got.ncols()),
        (want.nrows(), want.ncols()),
        "{what}: shape"
    );
    (got - want).norm_l2() / want.norm_l2().max(f64::MIN_POSITIVE)
}

/// Records the worst relative error seen and fails above [`TOL`].
struct Worst(f64, String);

impl Worst {
    fn new() -> Self {
        Self(0.0, String::new())
    }
    fn check(&mut self, err: f64, what: &str) {
        assert!(err <= TOL, "{what}: relative error {err:.3e} > {TOL:.0e}");
        if err > self.0 {
            *self = Self(err, what.to_string());
        }
    }
}

#[test]
fn loop_functions_match_frequency_domain_algebra() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut worst = Worst::new();
    let mut worst_identity = Worst::new();
    // (n_G, ny, nu, n_K); K is nu×ny.
    let cases = [
        (2, 1, 1, 2),
        (3, 1, 1, 1),
        (4, 2, 2, 3),
        (3, 2, 2, 0),
        (4, 3, 2, 2),
        (5, 3, 2, 4),
    ];
    for stable in [true, false] {
        for &(ng, ny, nu, nk) in &cases {
            let g = random_ss(&mut rng, ng, ny, nu, stable);
            let k = random_ss(&mut rng, nk, nu, ny, true);
            assert_eq!(g.is_stable().unwrap(), stable);
            let loops = LoopSensitivities::new(&g, &k).unwrap();
            for &w in &OMEGAS {
                let (gw, kw) = (tf(&g, w), tf(&k, w));
                let gk = &gw * &kw;
                let kg = &kw * &gw;
                let so = solve(&(eye(ny) + &gk), &eye(ny));
                let si = solve(&(eye(nu) + &kg), &eye(nu));
                let want = [
                    ("L_o = G K", &loops.output_loop, gk.clone()),
                    ("L_i = K G", &loops.input_loop, kg.clone()),
                    ("S_o", &loops.so, so.clone()),
                    ("T_o", &loops.to, &gk * &so),
                    ("S_i", &loops.si, si.clone()),
                    ("T_i", &loops.ti, &kg * &si),
                    ("CS_o = K S_o", &loops.cso, &kw * &so),
                    ("PS_i = G S_i", &loops.psi, &gw * &si),
                ];
                let at = |sys: &StateSpace| sys.transfer_at(c64::new(0.0, w)).unwrap();
                for (name, sys, expected) in &want {
                    let what = format!("{name}, G {ny}×{nu} (stable {stable}), n_K {nk}, ω = {w}");
                    worst.check(rel_error(&at(sys), expected, &what), &what);
                }
                let what = format!("S_o + T_o = I, G {ny}×{nu} (stable {stable}), ω = {w}");
                worst_identity.check(
                    rel_error(&(at(&loops.so) + at(&loops.to)), &eye(ny), &what),
                    &what,
                );
                let what = format!("S_i + T_i = I, G {ny}×{nu} (stable {stable}), ω = {w}");
                worst_identity.check(
                    rel_error(&(at(&loops.si) + at(&loops.ti)), &eye(nu), &what),
                    &what,
                );
            }
        }
    }
    eprintln!(
        "loop functions: worst relative error {:.3e} ({})",
        worst.0, worst.1
    );
    eprintln!(
        "S + T = I: worst relative error {:.3e} ({})",
        worst_identity.0, worst_identity.1
    );
}

/// An unstable plant stabilised by an unstable controller: G = 1/(s − 1), K = 3 (s + 1)/(s − 0.5),
/// closed-loop characteristic polynomial (s − 1)(s − 0.5) + 3 (s + 1) = s² + 1.5 s + 3.5. Every
/// loop function is then stable, with the two closed-loop modes only: a realisation that
/// repeated K's or G's states (K S_o in series) would carry an unstable hidden mode.
#[test]
fn loop_functions_of_an_unstable_controller_are_stable() {
    let g = StateSpace::from_rows(&[vec![1.0]], &[vec![1.0]], &[vec![1.0]], &[vec![0.0]]).unwrap();
    // 3 (s + 1)/(s − 0.5) = 3 + 4.5/(s − 0.5).
    let k = StateSpace::from_rows(&[vec![0.5]], &[vec![1.0]], &[vec![4.5]], &[vec![3.0]]).unwrap();
    let l = LoopSensitivities::new(&g, &k).unwrap();
    for (name, f) in [
        ("So", &l.so),
        ("To", &l.to),
        ("Si", &l.si),
        ("Ti", &l.ti),
        ("CSo", &l.cso),
        ("PSi", &l.psi),
    ] {
        assert_eq!(f.nstates(), 2, "{name} has the closed loop's two states");
        assert!(f.is_stable().unwrap(), "{name} is stable");
        let norm = lti::hinf_norm(f, Default::default()).unwrap();
        assert!(norm.value.is_finite(), "{name}: ‖·‖∞ {}", norm.value);
        let mut poles: Vec<f64> = f.poles().unwrap().iter().map(|p| p.re).collect();
        poles.sort_by(f64::total_cmp);
        assert!(
            (poles[0] + 0.75).abs() < 1e-12 && (poles[1] + 0.75).abs() < 1e-12,
            "{name}: poles {poles:?}"
        );
    }
}

#[test]
fn loop_functions_reject_a_controller_of_the_wrong_size() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let g = random_ss(&mut rng, 3, 3, 2, true);
    for (p, m) in [(3, 2), (2, 2), (3, 3)] {
        let k = random_ss(&mut rng, 1, p, m, true);
        match LoopSensitivities::new(&g, &k) {
            Err(LtiError::Incompatible { what }) => assert!(what.contains("controller"), "{what}"),
            other => panic!("K {p}×{m} for G 3×2: expected Incompatible, got {other:?}"),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Singular values by an independent route.

/// `(jωI − A)⁻¹ B` by Gaussian elimination with partial pivoting, written out here.
fn resolvent_times_b(g: &StateSpace, omega: f64) -> Vec<Vec<c64>> {
    let (n, m) = (g.nstates(), g.ninputs());
    // Augmented rows [jωI − A | B].
    let mut rows: Vec<Vec<c64>> = (0..n)
        .map(|i| {
            (0..n + m)
                .map(|j| {
                    if j < n {
                        let v = c64::new(-g.a()[(i, j)], 0.0);
                        if i == j { v + c64::new(0.0, omega) } else { v }
                    } else {
                        c64::new(g.b()[(i, j - n)], 0.0)
                    }
                })
                .collect()
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&r, &s| rows[r][col].norm().total_cmp(&rows[s][col].norm()))
            .unwrap();
        assert!(rows[pivot][col].norm() > 0.0, "jω = {omega} is a pole");
        rows.swap(col, pivot);
        let (upper, lower) = rows.split_at_mut(col + 1);
        let pivot_row = &upper[col];
        for row in lower.iter_mut() {
            let f = row[col] / pivot_row[col];
            for (x, &v) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * v;
            }
        }
    }
    // Back substitution, one right-hand side per input.
    let mut x = vec![vec![c64::new(0.0, 0.0); m]; n];
    for i in (0..n).rev() {
        for j in 0..m {
            let mut acc = rows[i][n + j];
            for k in i + 1..n {
                acc -= rows[i][k] * x[k][j];
            }
            x[i][j] = acc / rows[i][i];
        }
    }
    x
}

/// `G(jω)` from the hand-written solve.
fn response_by_elimination(g: &StateSpace, omega: f64) -> CMat {
    let x = resolvent_times_b(g, omega);
    CMat::from_fn(g.noutputs(), g.ninputs(), |i, j| {
        let mut acc = c64::new(g.d()[(i, j)], 0.0);
        for (k, xk) in x.iter().enumerate() {
            acc += c64::new(g.c()[(i, k)], 0.0) * xk[j];
        }
        acc
    })
}

/// The singular values of `M`, decreasing: square roots of the eigenvalues of the smaller of
/// the Hermitian `Mᴴ M` and `M Mᴴ`.
fn singular_values_by_gram(m: &CMat) -> Vec<f64> {
    let gram = if m.nrows() >= m.ncols() {
        m.adjoint() * m
    } else {
        m * m.adjoint()
    };
    let mut s: Vec<f64> = gram
        .self_adjoint_eigenvalues(Side::Lower)
        .unwrap()
        .into_iter()
        .map(|l| l.max(0.0).sqrt())
        .collect();
    s.reverse();
    s
}

/// Compares every singular value of `sigma(g, grid)` with the independent route; returns the
/// worst error relative to σ̄.
fn check_sigma(g: &StateSpace, grid: &[f64], what: &str) -> f64 {
    let curves = sigma(g, grid).unwrap();
    assert_eq!(curves.omega.len(), curves.values.len(), "{what}");
    assert!(curves.omega.len() >= grid.len(), "{what}: points lost");
    assert!(
        curves.omega.windows(2).all(|w| w[0] < w[1]),
        "{what}: frequencies not increasing"
    );
    for w in grid {
        assert!(
            curves.omega.iter().any(|v| (v - w).abs() <= 1e-12 * w.abs()),
            "{what}: grid point {w} missing"
        );
    }
    let mut worst = 0.0_f64;
    for (&w, got) in curves.omega.iter().zip(&curves.values) {
        let want = singular_values_by_gram(&response_by_elimination(g, w));
        assert_eq!(
            got.len(),
            g.noutputs().min(g.ninputs()),
            "{what}: count at ω = {w}"
        );
        assert!(
            got.windows(2).all(|s| s[0] >= s[1]),
            "{what}: not decreasing at ω = {w}"
        );
        let top = want[0];
        for (i, (a, b)) in got.iter().zip(&want).enumerate() {
            let err = (a - b).abs() / top;
            assert!(
                err <= TOL,
                "{what}: σ_{i} at ω = {w}: {a:.15e} vs {b:.15e}, relative to σ̄ {err:.3e}"
            );
            worst = worst.max(err);
        }
        let single = frequency::singular_values_at(g, w).unwrap();
        assert_eq!(
            &single, got,
            "{what}: singular_values_at differs from sigma at ω = {w}"
        );
    }
    assert_eq!(
        curves.largest(),
        curves.values.iter().map(|v| v[0]).collect::<Vec<_>>(),
        "{what}: largest"
    );
    worst
}

/// `1/(s² + 2ζω_n s + ω_n²)` in companion form.
fn second_order(zeta: f64, wn: f64) -> StateSpace {
    StateSpace::from_rows(
        &[vec![0.0, 1.0], vec![-wn * wn, -2.0 * zeta * wn]],
        &[vec![0.0], vec![1.0]],
        &[vec![1.0, 0.0]],
        &[vec![0.0]],
    )
    .unwrap()
}

#[test]
fn sigma_matches_an_independent_route() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut worst = (0.0_f64, String::new());
    // (n, p, m, stable)
    for &(n, p, m, stable) in &[
        (3, 1, 1, true),
        (4, 2, 2, true),
        (5, 3, 2, true),
        (4, 2, 3, false),
        (6, 3, 3, false),
        (0, 2, 3, true),
    ] {
        let g = random_ss(&mut rng, n, p, m, stable);
        let grid = adaptive_grid(&[&g], None).unwrap();
        let what = format!("random {p}×{m}, n = {n}, stable {stable}");
        let err = check_sigma(&g, &grid, &what);
        if err > worst.0 {
            worst = (err, what);
        }
    }
    // The resonance alone, and inside a 2×2 system beside a first-order entry.
    let (zeta, wn) = (1e-3, 3.0);
    let resonant = second_order(zeta, wn);
    let grid = adaptive_grid(&[&resonant], None).unwrap();
    let err = check_sigma(&resonant, &grid, "ζ = 1e-3 resonance");
    if err > worst.0 {
        worst = (err, "ζ = 1e-3 resonance".into());
    }
    let coupled = lti::interconnect::append(
        &resonant,
        &StateSpace::from_rows(&[vec![-2.0]], &[vec![1.0]], &[vec![3.0]], &[vec![0.1]]).unwrap(),
    )
    .unwrap();
    let mix = StateSpace::gain(Matrix::from_fn(2, 2, |i, j| [[1.0, 0.3], [-0.4, 1.0]][i][j]));
    let coupled = lti::interconnect::series(&mix, &coupled).unwrap();
    let grid = adaptive_grid(&[&coupled], None).unwrap();
    let err = check_sigma(&coupled, &grid, "2×2 with the resonance");
    if err > worst.0 {
        worst = (err, "2×2 with the resonance".into());
    }
    eprintln!("sigma: worst error relative to σ̄ {:.3e} ({})", worst.0, worst.1);
}

#[test]
fn adaptive_grid_resolves_a_lightly_damped_peak() {
    let zeta = 1e-3;
    // The default range puts a base point exactly at ω_n (a decade either side); an
    // off-centre range does not, so there only the points placed for the pole find the peak.
    let ranges = |wn: f64| [None, Some((wn / 7.3, wn * 13.1))];
    for (wn, range) in [3.0, 0.02, 450.0]
        .into_iter()
        .flat_map(|wn| ranges(wn).map(|r| (wn, r)))
    {
        let g = second_order(zeta, wn);
        let grid = adaptive_grid(&[&g], range).unwrap();
        assert!(
            grid.windows(2).all(|w| w[0] < w[1]),
            "ω_n {wn}: grid not increasing"
        );
        let peak_w = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
        let peak = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * wn * wn);
        let band: Vec<f64> = grid
            .iter()
            .copied()
            .filter(|&w| w >= wn * (1.0 - 2.0 * zeta) && w <= wn * (1.0 + 2.0 * zeta))
            .collect();
        assert!(
            band.iter().any(|&w| w <= peak_w) && band.iter().any(|&w| w >= peak_w),
            "ω_n {wn}: no grid points on both sides of the peak within ω_n(1 ± 2ζ): {band:?}"
        );
        // On the grid's own points, and on the curves `sigma` draws (points added at maxima).
        let on_grid = grid
            .iter()
            .map(|&w| g.sigma_max(w).unwrap())
            .fold(0.0_f64, f64::max);
        let rel_grid = (on_grid - peak).abs() / peak;
        assert!(
            rel_grid <= 1e-2,
            "ω_n {wn}: grid peak {on_grid} vs true {peak}: relative {rel_grid:.3e}"
        );
        let curves = sigma(&g, &grid).unwrap();
        let best = curves.largest().into_iter().fold(0.0_f64, f64::max);
        assert!(best >= on_grid, "ω_n {wn}: sigma lost the grid's maximum");
        let rel = (best - peak).abs() / peak;
        eprintln!(
            "ω_n = {wn}, range {range:?}: {} grid points within ω_n(1 ± 2ζ), grid σ̄ max {on_grid:.9e} \
             (relative {rel_grid:.3e}), sigma curves max {best:.9e} (relative {rel:.3e}), true peak {peak:.9e}",
            band.len()
        );
        assert!(
            best <= peak * (1.0 + 1e-9),
            "ω_n {wn}: grid value above the true peak"
        );
        assert!(
            rel <= 1e-2,
            "ω_n {wn}: grid peak {best} vs true {peak}: relative {rel:.3e}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// The mixed-sensitivity generalized plant.

#[test]
fn augmented_plant_closed_loop_is_the_stacked_weighted_functions() {
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    let mut worst = (0.0_f64, String::new());
    // (n_G, ny, nu, n_K)
    for &(ng, ny, nu, nk) in &[(2, 1, 1, 2), (3, 2, 2, 3), (4, 3, 2, 2), (3, 2, 3, 1)] {
        for stable in [true, false] {
            let g = random_ss(&mut rng, ng, ny, nu, stable);
            let k = random_ss(&mut rng, nk, nu, ny, true);
            let ws = random_ss(&mut rng, 2, ny, ny, true);
            let wu = random_ss(&mut rng, 1, nu, nu, true);
            let wt = random_ss(&mut rng, 3, ny, ny, true);
            for mask in 0..8u8 {
                let weights = MixedWeights {
                    ws: (mask & 1 != 0).then_some(&ws),
                    wu: (mask & 2 != 0).then_some(&wu),
                    wt: (mask & 4 != 0).then_some(&wt),
                };
                let present = format!(
                    "G {ny}×{nu} (stable {stable}), weights{}{}{}",
                    if weights.ws.is_some() { " W_S" } else { "" },
                    if weights.wu.is_some() { " W_U" } else { "" },
                    if weights.wt.is_some() { " W_T" } else { "" },
                );
                if mask == 0 {
                    match augmented_plant(&g, weights) {
                        Err(LtiError::Incompatible { what }) => assert!(
                            what.contains("W_S") && what.contains("W_U") && what.contains("W_T"),
                            "no weights: {what}"
                        ),
                        other => panic!("no weights: expected Incompatible, got {other:?}"),
                    }
                    continue;
                }
                let p = augmented_plant(&g, weights).unwrap();
                assert_eq!((p.nmeas(), p.ncon()), (ny, nu), "{present}");
                let nz = [(weights.ws, ny), (weights.wu, nu), (weights.wt, ny)]
                    .iter()
                    .filter(|(w, _)| w.is_some())
                    .map(|(_, size)| size)
                    .sum::<usize>();
                assert_eq!((p.nz(), p.nw()), (nz, ny), "{present}");
                let expected_states = ng
                    + weights.ws.map_or(0, StateSpace::nstates)
                    + weights.wu.map_or(0, StateSpace::nstates)
                    + weights.wt.map_or(0, StateSpace::nstates);
                assert_eq!(p.sys().nstates(), expected_states, "{present}");
                let cl = lft_lower(p.sys(), &k, ny, nu).unwrap();
                for &w in &OMEGAS {
                    let (gw, kw) = (tf(&g, w), tf(&k, w));
                    let s = solve(&(eye(ny) + &gw * &kw), &eye(ny));
                    let ks = &kw * &s;
                    let t = &gw * &ks;
                    let mut blocks: Vec<CMat> = Vec::new();
                    if let Some(ws) = weights.ws {
                        blocks.push(tf(ws, w) * &s);
                    }
                    if let Some(wu) = weights.wu {
                        blocks.push(tf(wu, w) * &ks);
                    }
                    if let Some(wt) = weights.wt {
                        blocks.push(tf(wt, w) * &t);
                    }
                    let want = CMat::from_fn(nz, ny, |i, j| {
                        let mut i = i;
                        for b in &blocks {
                            if i < b.nrows() {
                                return b[(i, j)];
                            }
                            i -= b.nrows();
                        }
                        unreachable!()
                    });
                    let got = cl.transfer_at(c64::new(0.0, w)).unwrap();
                    let what = format!("{present}, ω = {w}");
                    let err = rel_error(&got, &want, &what);
                    assert!(err <= TOL, "{what}: relative error {err:.3e}");
                    if err > worst.0 {
                        worst = (err, what);
                    }
                }
            }
        }
    }
    eprintln!(
        "augmented plant: worst relative error {:.3e} ({})",
        worst.0, worst.1
    );
}

#[test]
fn augmented_plant_names_the_weight_of_the_wrong_size() {
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    // G is 2×3: W_S and W_T must be 2×2, W_U 3×3.
    let g = random_ss(&mut rng, 3, 2, 3, true);
    let good = (
        random_ss(&mut rng, 1, 2, 2, true),
        random_ss(&mut rng, 1, 3, 3, true),
        random_ss(&mut rng, 1, 2, 2, true),
    );
    assert!(
        augmented_plant(
            &g,
            MixedWeights {
                ws: Some(&good.0),
                wu: Some(&good.1),
                wt: Some(&good.2)
            }
        )
        .is_ok()
    );
    let wrong = [
        random_ss(&mut rng, 1, 3, 3, true),
        random_ss(&mut rng, 1, 2, 3, true),
        random_ss(&mut rng, 1, 1, 1, true),
        random_ss(&mut rng, 0, 2, 2, true),
    ];
    for (name, slot) in [("W_S", 0), ("W_U", 1), ("W_T", 2)] {
        for w in &wrong {
            let fits = match slot {
                1 => w.noutputs() == 3 && w.ninputs() == 3,
                _ => w.noutputs() == 2 && w.ninputs() == 2,
            };
            if fits {
                continue;
            }
            // The wrong weight alone, and with the other two present and right.
            for others in [false, true] {
                let mut weights = MixedWeights::default();
                if others {
                    weights = MixedWeights {
                        ws: Some(&good.0),
                        wu: Some(&good.1),
                        wt: Some(&good.2),
                    };
                }
                match slot {
                    0 => weights.ws = Some(w),
                    1 => weights.wu = Some(w),
                    _ => weights.wt = Some(w),
                }
                let case = format!("{name} {}×{} (others {others})", w.noutputs(), w.ninputs());
                match augmented_plant(&g, weights) {
                    Err(LtiError::Incompatible { what }) => {
                        assert!(
                            what.contains(name),
                            "{case}: message does not name {name}: {what}"
                        );
                        for other in ["W_S", "W_U", "W_T"].iter().filter(|o| **o != name) {
                            assert!(!what.contains(other), "{case}: message names {other}: {what}");
                        }
                    }
                    other => panic!("{case}: expected Incompatible, got {other:?}"),
                }
            }
        }
    }
}
