//! Minimal realisation on systems of known McMillan degree. Every result is checked by routes
//! other than the staircase: its transfer matrix against the original's at complex points,
//! controllability and observability by the PBH test at each of its eigenvalues, and its
//! poles against the original's eigenvalues (and the known ones, where they are known).

use faer::{Mat, c64};
use lti::interconnect::parallel;
use lti::minreal::{MinrealOptions, controllable_part, minimal_realization, observable_part};
use lti::{LtiError, Matrix, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type CMat = Mat<c64>;

/// Test points off every pole used below: on the imaginary axis, in both half planes, and on
/// the real axis between the unstable poles.
const POINTS: [(f64, f64); 6] = [
    (0.0, 0.7),
    (0.0, 3.1),
    (0.3, 1.7),
    (-0.2, 0.5),
    (1.5, 0.0),
    (0.05, -12.0),
];

fn points() -> impl Iterator<Item = c64> {
    POINTS.iter().map(|&(re, im)| c64::new(re, im))
}

fn cx(m: &Matrix) -> CMat {
    CMat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// `A` with a negative diagonal and random off-diagonal entries, random `B`, `C`, `D`.
fn random_ss(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize) -> StateSpace {
    let a = Matrix::from_fn(n, n, |i, j| {
        rng.random_range(-1.0..1.0) - if i == j { 1.5 } else { 0.0 }
    });
    let b = Matrix::from_fn(n, m, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(p, n, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(p, m, |_, _| 0.4 * rng.random_range(-1.0..1.0));
    StateSpace::new(a, b, c, d).unwrap()
}

fn random(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Matrix {
    Matrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
}

/// A well-conditioned random state transformation `2I + R`, `R` with entries in `[-1, 1)`.
fn random_similarity(rng: &mut ChaCha8Rng, n: usize) -> Matrix {
    Matrix::from_fn(n, n, |i, j| {
        rng.random_range(-1.0..1.0) + if i == j { 2.0 } else { 0.0 }
    })
}

/// A transfer matrix realised entry by entry: each `(output, input, pole, gain)` is one state
/// `ẋ = pole x + u_input`, contributing `gain x` to `y_output`.
fn entrywise(p: usize, m: usize, entries: &[(usize, usize, f64, f64)]) -> StateSpace {
    let n = entries.len();
    let a = Matrix::from_fn(n, n, |i, j| if i == j { entries[i].2 } else { 0.0 });
    let b = Matrix::from_fn(n, m, |k, j| if entries[k].1 == j { 1.0 } else { 0.0 });
    let c = Matrix::from_fn(p, n, |i, k| if entries[k].0 == i { entries[k].3 } else { 0.0 });
    StateSpace::new(a, b, c, Matrix::zeros(p, m)).unwrap()
}

/// The two transfer matrices agree to 1e-9 relative at every test point.
fn assert_same_transfer(got: &StateSpace, want: &StateSpace, what: &str) {
    assert_eq!(
        (got.noutputs(), got.ninputs()),
        (want.noutputs(), want.ninputs()),
        "{what}: signal sizes"
    );
    for s in points() {
        let (g, w) = (got.transfer_at(s).unwrap(), want.transfer_at(s).unwrap());
        let err = (&g - &w).norm_l2();
        let scale = w.norm_l2();
        assert!(
            err <= 1e-9 * scale,
            "{what}: transfer at {s:?} differs by {err:.3e} (‖G‖ = {scale:.3e})"
        );
    }
}

fn sigma_min(m: &CMat) -> f64 {
    m.singular_values()
        .unwrap()
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

/// PBH margin: the smallest singular value of `[λI − A, B]` and of `[λI − A; C]` over the
/// eigenvalues λ of `A`, relative to `1 + ‖[A B; C 0]‖_F` (∞ without states). It is zero
/// exactly when some mode is uncontrollable or unobservable.
fn pbh_margin(sys: &StateSpace) -> f64 {
    let n = sys.nstates();
    let (a, b, c) = (cx(sys.a()), cx(sys.b()), cx(sys.c()));
    let (m, p) = (sys.ninputs(), sys.noutputs());
    let scale = 1.0 + (a.norm_l2().powi(2) + b.norm_l2().powi(2) + c.norm_l2().powi(2)).sqrt();
    let mut margin = f64::INFINITY;
    for lambda in sys.poles().unwrap() {
        let shifted = |i: usize, j: usize| {
            if i == j { lambda - a[(i, j)] } else { -a[(i, j)] }
        };
        let ctrb = CMat::from_fn(n, n + m, |i, j| if j < n { shifted(i, j) } else { b[(i, j - n)] });
        let obsv = CMat::from_fn(n + p, n, |i, j| if i < n { shifted(i, j) } else { c[(i - n, j)] });
        margin = margin.min(sigma_min(&ctrb)).min(sigma_min(&obsv));
    }
    margin / scale
}

/// Controllable and observable by the PBH test, with a margin above 1e-6 (far above the
/// staircase's rank tolerance of 1e-10 relative).
fn assert_minimal(sys: &StateSpace, what: &str) {
    let margin = pbh_margin(sys);
    assert!(margin > 1e-6, "{what}: PBH margin {margin:.3e}: not minimal");
}

/// Not minimal by the PBH test: the check in [`assert_minimal`] does see hidden modes.
fn assert_not_minimal(sys: &StateSpace, what: &str) {
    let margin = pbh_margin(sys);
    assert!(
        margin < 1e-10,
        "{what}: PBH margin {margin:.3e}: expected a hidden mode"
    );
}

/// Every pole of `reduced` matches a distinct eigenvalue of `original` (greedy nearest match).
fn assert_poles_subset(reduced: &StateSpace, original: &StateSpace, what: &str) {
    let mut pool = original.poles().unwrap();
    for lambda in reduced.poles().unwrap() {
        let (k, dist) = pool
            .iter()
            .map(|&mu| (lambda - mu).norm())
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or_else(|| panic!("{what}: more poles than the original"));
        assert!(
            dist <= 1e-7 * (1.0 + lambda.norm()),
            "{what}: pole {lambda:?} is {dist:.3e} away from every original pole"
        );
        pool.swap_remove(k);
    }
}

fn sorted_poles(sys: &StateSpace) -> Vec<c64> {
    let mut poles = sys.poles().unwrap();
    poles.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    poles
}

/// Sorted poles of `sys` equal the real values `want` (sorted ascending) to 1e-8.
fn assert_real_poles(sys: &StateSpace, want: &[f64], what: &str) {
    let got = sorted_poles(sys);
    assert_eq!(got.len(), want.len(), "{what}: number of poles");
    for (g, &w) in got.iter().zip(want) {
        assert!(
            (g - c64::new(w, 0.0)).norm() <= 1e-8,
            "{what}: poles {got:?}, expected {want:?}"
        );
    }
}

/// Reduces `sys` with the default options and runs every independent check; returns the
/// result after asserting its order and that `D` is untouched.
fn reduce(sys: &StateSpace, order: usize, what: &str) -> lti::minreal::Minimal {
    if order < sys.nstates() {
        assert_not_minimal(sys, what);
    }
    let r = minimal_realization(sys, MinrealOptions::default()).unwrap();
    assert_eq!(r.sys.nstates(), order, "{what}: order");
    assert_eq!(
        r.removed_uncontrollable + r.removed_unobservable,
        sys.nstates() - order,
        "{what}: removed counts"
    );
    assert_eq!(r.sys.d(), sys.d(), "{what}: D");
    assert_same_transfer(&r.sys, sys, what);
    assert_minimal(&r.sys, what);
    assert_poles_subset(&r.sys, sys, what);
    r
}

#[test]
fn parallel_copy_halves_the_order() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for &(n, p, m) in &[(3, 1, 1), (3, 2, 2), (4, 3, 2)] {
        let g = random_ss(&mut rng, n, p, m);
        assert_minimal(&g, "G itself");
        let gg = parallel(&g, &g).unwrap();
        let what = format!("G + G, n = {n}, {p}×{m}");
        let r = reduce(&gg, n, &what);
        // Same poles as G: compare the sorted lists.
        for (x, y) in sorted_poles(&r.sys).iter().zip(sorted_poles(&g)) {
            assert!((x - y).norm() <= 1e-8 * (1.0 + y.norm()), "{what}: poles");
        }
    }
}

/// `(s+1)/((s+1)(s+2)) = (s+1)/(s² + 3s + 2)` in controller companion form (controllable, the
/// mode −1 unobservable) and in observer companion form (observable, −1 uncontrollable).
#[test]
fn siso_pole_zero_cancellation_in_companion_forms() {
    let controller = StateSpace::from_rows(
        &[vec![0.0, 1.0], vec![-2.0, -3.0]],
        &[vec![0.0], vec![1.0]],
        &[vec![1.0, 1.0]],
        &[vec![0.0]],
    )
    .unwrap();
    let observer = StateSpace::from_rows(
        &[vec![0.0, -2.0], vec![1.0, -3.0]],
        &[vec![1.0], vec![1.0]],
        &[vec![0.0, 1.0]],
        &[vec![0.0]],
    )
    .unwrap();
    let first_order = StateSpace::from_rows(&[vec![-2.0]], &[vec![1.0]], &[vec![1.0]], &[vec![0.0]]).unwrap();

    let r = reduce(&controller, 1, "controller form");
    assert_eq!((r.removed_uncontrollable, r.removed_unobservable), (0, 1));
    assert_real_poles(&r.sys, &[-2.0], "controller form");
    assert_same_transfer(&r.sys, &first_order, "controller form vs 1/(s+2)");

    let r = reduce(&observer, 1, "observer form");
    assert_eq!((r.removed_uncontrollable, r.removed_unobservable), (1, 0));
    assert_real_poles(&r.sys, &[-2.0], "observer form");
    assert_same_transfer(&r.sys, &first_order, "observer form vs 1/(s+2)");

    // Each half of the reduction on its own.
    let opts = MinrealOptions::default();
    assert_eq!(controllable_part(&controller, opts).unwrap().nstates(), 2);
    assert_eq!(observable_part(&controller, opts).unwrap().nstates(), 1);
    assert_eq!(controllable_part(&observer, opts).unwrap().nstates(), 1);
    assert_eq!(observable_part(&observer, opts).unwrap().nstates(), 2);
}

/// `diag(−1, 2, 3)`: the unstable mode 2 is controllable but unobservable, the unstable mode 3
/// observable but uncontrollable; the transfer is `1/(s+1)`. Also seen through a similarity.
#[test]
fn unstable_hidden_modes_are_removed() {
    let diagonal = StateSpace::from_rows(
        &[vec![-1.0, 0.0, 0.0], vec![0.0, 2.0, 0.0], vec![0.0, 0.0, 3.0]],
        &[vec![1.0], vec![1.0], vec![0.0]],
        &[vec![1.0, 0.0, 1.0]],
        &[vec![0.5]],
    )
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let scrambled = diagonal.similarity(&random_similarity(&mut rng, 3)).unwrap();
    let first_order = StateSpace::from_rows(&[vec![-1.0]], &[vec![1.0]], &[vec![1.0]], &[vec![0.5]]).unwrap();
    for (sys, what) in [(&diagonal, "diagonal"), (&scrambled, "scrambled")] {
        let r = reduce(sys, 1, what);
        assert_eq!(
            (r.removed_uncontrollable, r.removed_unobservable),
            (1, 1),
            "{what}"
        );
        assert_real_poles(&r.sys, &[-1.0], what);
        assert!(r.sys.is_stable().unwrap(), "{what}: result should be stable");
        assert_same_transfer(&r.sys, &first_order, what);
    }
}

#[test]
fn mimo_cases_of_known_mcmillan_degree() {
    // [1/(s+1), 1/(s+1)] with one state per input: degree 1.
    let row = entrywise(1, 2, &[(0, 0, -1.0, 1.0), (0, 1, -1.0, 1.0)]);
    let r = reduce(&row, 1, "[1/(s+1), 1/(s+1)]");
    assert_real_poles(&r.sys, &[-1.0], "[1/(s+1), 1/(s+1)]");

    // [[1/(s+1), 1/(s+2)], [1/(s+1), 1/(s+2)]]: residues of rank 1 at −1 and −2, degree 2.
    let rank_one = entrywise(
        2,
        2,
        &[
            (0, 0, -1.0, 1.0),
            (0, 1, -2.0, 1.0),
            (1, 0, -1.0, 1.0),
            (1, 1, -2.0, 1.0),
        ],
    );
    let r = reduce(&rank_one, 2, "rank-one residues");
    assert_real_poles(&r.sys, &[-2.0, -1.0], "rank-one residues");

    // [[1, 1], [1, 2]]/(s+1): one pole with a residue of rank 2, degree 2.
    let rank_two = entrywise(
        2,
        2,
        &[
            (0, 0, -1.0, 1.0),
            (0, 1, -1.0, 1.0),
            (1, 0, -1.0, 1.0),
            (1, 1, -1.0, 2.0),
        ],
    );
    let r = reduce(&rank_two, 2, "rank-two residue");
    assert_real_poles(&r.sys, &[-1.0, -1.0], "rank-two residue");
}

#[test]
fn random_minimal_systems_keep_their_order() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for &(n, p, m) in &[(1, 1, 1), (4, 1, 1), (5, 2, 2), (6, 1, 3), (6, 3, 1), (7, 2, 3)] {
        let g = random_ss(&mut rng, n, p, m);
        let what = format!("random n = {n}, {p}×{m}");
        assert_minimal(&g, &what);
        let r = reduce(&g, n, &what);
        assert_eq!(
            (r.removed_uncontrollable, r.removed_unobservable),
            (0, 0),
            "{what}"
        );
    }
}

/// A random minimal `(A₁₁, B₁, C₁, D)` inside a Kalman decomposition with a controllable
/// unobservable block (2 states), an uncontrollable observable block (2) and an
/// uncontrollable unobservable one (1), all coupled, then scrambled by a similarity.
#[test]
fn hidden_minimal_system_is_recovered() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for &(n1, p, m) in &[(3, 1, 1), (4, 2, 3), (5, 3, 2)] {
        let core = random_ss(&mut rng, n1, p, m);
        let what = format!("hidden n = {n1}, {p}×{m}");
        assert_minimal(&core, &what);
        let (n2, n3, n4) = (2, 2, 1);
        let n = n1 + n2 + n3 + n4;
        // Block (row, column) sizes and offsets of the four parts.
        let sizes = [n1, n2, n3, n4];
        let offset = |k: usize| sizes[..k].iter().sum::<usize>();
        // Nonzero blocks of the Kalman form; the diagonal ones get random (partly unstable)
        // dynamics of their own.
        let nonzero = [
            (0, 0),
            (0, 2),
            (1, 0),
            (1, 1),
            (1, 2),
            (1, 3),
            (2, 2),
            (3, 2),
            (3, 3),
        ];
        let mut a = Matrix::zeros(n, n);
        for &(i, j) in &nonzero {
            let block = if (i, j) == (0, 0) {
                core.a().clone()
            } else {
                random(&mut rng, sizes[i], sizes[j])
            };
            a.as_mut()
                .submatrix_mut(offset(i), offset(j), sizes[i], sizes[j])
                .copy_from(&block);
        }
        let mut b = Matrix::zeros(n, m);
        b.as_mut().subrows_mut(0, n1).copy_from(core.b());
        b.as_mut().subrows_mut(n1, n2).copy_from(&random(&mut rng, n2, m));
        let mut c = Matrix::zeros(p, n);
        c.as_mut().subcols_mut(0, n1).copy_from(core.c());
        c.as_mut()
            .subcols_mut(n1 + n2, n3)
            .copy_from(&random(&mut rng, p, n3));
        let kalman = StateSpace::new(a, b, c, core.d().clone()).unwrap();
        let big = kalman.similarity(&random_similarity(&mut rng, n)).unwrap();
        let r = reduce(&big, n1, &what);
        assert_eq!(
            (r.removed_uncontrollable, r.removed_unobservable),
            (n3 + n4, n2),
            "{what}"
        );
        assert_same_transfer(&r.sys, &core, &format!("{what} vs the hidden system"));
        assert_poles_subset(&r.sys, &core, &format!("{what} vs the hidden system"));
    }
}

#[test]
fn degenerate_sizes() {
    let d = Matrix::from_fn(2, 3, |i, j| (i + 2 * j) as f64);
    let gain = StateSpace::gain(d.clone());
    let r = reduce(&gain, 0, "static gain");
    assert_eq!(r.sys, gain);

    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let no_inputs = random_ss(&mut rng, 3, 2, 0);
    let r = reduce(&no_inputs, 0, "no inputs");
    assert_eq!((r.removed_uncontrollable, r.removed_unobservable), (3, 0));
    assert_eq!((r.sys.noutputs(), r.sys.ninputs()), (2, 0));

    let no_outputs = random_ss(&mut rng, 3, 0, 2);
    let r = reduce(&no_outputs, 0, "no outputs");
    assert_eq!((r.removed_uncontrollable, r.removed_unobservable), (0, 3));
    assert_eq!((r.sys.noutputs(), r.sys.ninputs()), (0, 2));

    let zero_b = StateSpace::new(
        Matrix::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.5 }),
        Matrix::zeros(2, 1),
        Matrix::from_fn(1, 2, |_, _| 1.0),
        Matrix::from_fn(1, 1, |_, _| 0.25),
    )
    .unwrap();
    let r = reduce(&zero_b, 0, "B = 0");
    assert_eq!(r.removed_uncontrollable, 2);
}

/// `diag(−1, −2)` with the second mode driven by `1e-12`: below the default tolerance it is
/// removed (the transfer changes by about 1e-12), with `rel_tol = 0` it is kept.
#[test]
fn tolerance_decides_weakly_coupled_modes() {
    let weak = StateSpace::from_rows(
        &[vec![-1.0, 0.0], vec![0.0, -2.0]],
        &[vec![1.0], vec![1e-12]],
        &[vec![1.0, 1.0]],
        &[vec![0.0]],
    )
    .unwrap();
    let r = reduce(&weak, 1, "weak mode, default tolerance");
    assert_eq!(r.removed_uncontrollable, 1);
    assert_real_poles(&r.sys, &[-1.0], "weak mode, default tolerance");
    let exact = minimal_realization(&weak, MinrealOptions { rel_tol: 0.0 }).unwrap();
    assert_eq!(exact.sys.nstates(), 2, "weak mode kept with rel_tol = 0");
    assert_same_transfer(&exact.sys, &weak, "weak mode, rel_tol = 0");
}

#[test]
fn invalid_tolerances_are_typed_errors() {
    let g = random_ss(&mut ChaCha8Rng::seed_from_u64(16), 2, 1, 1);
    for rel_tol in [f64::NAN, -1e-10, 1.0, f64::INFINITY] {
        let opts = MinrealOptions { rel_tol };
        for (name, r) in [
            (
                "minimal_realization",
                minimal_realization(&g, opts).map(|m| m.sys),
            ),
            ("controllable_part", controllable_part(&g, opts)),
            ("observable_part", observable_part(&g, opts)),
        ] {
            match r {
                Err(LtiError::InvalidOption { option, .. }) => assert_eq!(option, "rel_tol"),
                other => panic!("{name} with rel_tol = {rel_tol}: expected InvalidOption, got {other:?}"),
            }
        }
    }
}
