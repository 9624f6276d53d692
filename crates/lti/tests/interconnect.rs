//! Interconnections checked at complex frequencies against the transfer matrices of the parts
//! combined by hand (products and inverses of their frequency responses), plus the typed errors
//! for signal sizes that do not fit.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, c64};
use lti::interconnect::{Partition, append, feedback, lft_lower, parallel, series};
use lti::{LtiError, Matrix, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type CMat = Mat<c64>;

/// Test points off the poles: on the imaginary axis, in both half planes, and on the real axis.
const POINTS: [(f64, f64); 6] = [
    (0.0, 0.7),
    (0.0, 3.1),
    (0.3, 1.7),
    (-0.2, 0.5),
    (1.5, 0.0),
    (0.05, -12.0),
];

fn random_ss(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize) -> StateSpace {
    let a = Matrix::from_fn(n, n, |i, j| {
        rng.random_range(-1.0..1.0) - if i == j { 1.5 } else { 0.0 }
    });
    let b = Matrix::from_fn(n, m, |_, _| rng.random_range(-1.0..1.0));
    let c = Matrix::from_fn(p, n, |_, _| rng.random_range(-1.0..1.0));
    let d = Matrix::from_fn(p, m, |_, _| 0.4 * rng.random_range(-1.0..1.0));
    StateSpace::new(a, b, c, d).unwrap()
}

/// `C (sI − A)⁻¹ B + D`, evaluated here with faer's complex LU (not `lti::transfer_at`).
fn tf(g: &StateSpace, s: c64) -> CMat {
    let n = g.nstates();
    let cx = |m: &Matrix| CMat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let d = cx(g.d());
    if n == 0 {
        return d;
    }
    let si_a = CMat::from_fn(n, n, |i, j| {
        let v = c64::new(-g.a()[(i, j)], 0.0);
        if i == j { v + s } else { v }
    });
    let inv = si_a.as_ref().partial_piv_lu().inverse();
    cx(g.c()) * inv * cx(g.b()) + d
}

fn inv(m: &CMat) -> CMat {
    m.as_ref().partial_piv_lu().inverse()
}

fn eye(n: usize) -> CMat {
    CMat::from_fn(n, n, |i, j| c64::new(if i == j { 1.0 } else { 0.0 }, 0.0))
}

fn block(m: &CMat, r0: usize, nr: usize, c0: usize, nc: usize) -> CMat {
    m.as_ref().submatrix(r0, c0, nr, nc).to_owned()
}

fn assert_close(got: &CMat, want: &CMat, what: &str) {
    assert_eq!(
        (got.nrows(), got.ncols()),
        (want.nrows(), want.ncols()),
        "{what}: shape"
    );
    let err = (got - want).norm_l2();
    let scale = want.norm_l2();
    assert!(
        err <= 1e-12 * scale,
        "{what}: relative error {:.3e} (‖want‖ = {scale:.3e})",
        err / scale
    );
}

fn points() -> impl Iterator<Item = c64> {
    POINTS.iter().map(|&(re, im)| c64::new(re, im))
}

#[test]
fn series_is_second_times_first() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for &(n1, n2, m, k, p) in &[(3, 2, 2, 3, 2), (1, 4, 1, 1, 1), (0, 3, 2, 2, 3), (4, 0, 3, 2, 1)] {
        let g1 = random_ss(&mut rng, n1, k, m);
        let g2 = random_ss(&mut rng, n2, p, k);
        let s12 = series(&g1, &g2).unwrap();
        assert_eq!(s12.nstates(), n1 + n2);
        for s in points() {
            assert_close(
                &tf(&s12, s),
                &(tf(&g2, s) * tf(&g1, s)),
                &format!("series at {s:?}"),
            );
        }
    }
}

#[test]
fn parallel_is_sum() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for &(n1, n2, p, m) in &[(3, 2, 2, 3), (1, 1, 1, 1), (0, 4, 2, 2)] {
        let g1 = random_ss(&mut rng, n1, p, m);
        let g2 = random_ss(&mut rng, n2, p, m);
        let sum = parallel(&g1, &g2).unwrap();
        for s in points() {
            assert_close(
                &tf(&sum, s),
                &(tf(&g1, s) + tf(&g2, s)),
                &format!("parallel at {s:?}"),
            );
        }
    }
}

#[test]
fn append_is_block_diagonal() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let g1 = random_ss(&mut rng, 3, 2, 1);
    let g2 = random_ss(&mut rng, 2, 1, 3);
    let ap = append(&g1, &g2).unwrap();
    assert_eq!((ap.noutputs(), ap.ninputs(), ap.nstates()), (3, 4, 5));
    for s in points() {
        let (t1, t2) = (tf(&g1, s), tf(&g2, s));
        let want = CMat::from_fn(3, 4, |i, j| match (i < 2, j < 1) {
            (true, true) => t1[(i, j)],
            (false, false) => t2[(i - 2, j - 1)],
            _ => c64::new(0.0, 0.0),
        });
        assert_close(&tf(&ap, s), &want, &format!("append at {s:?}"));
    }
}

#[test]
fn negative_feedback_is_inverse_of_return_difference() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for &(ng, nh, p, m) in &[(3, 2, 2, 2), (2, 0, 1, 1), (4, 3, 3, 2), (0, 2, 2, 1)] {
        let g = random_ss(&mut rng, ng, p, m);
        let h = random_ss(&mut rng, nh, m, p);
        let cl = feedback(&g, &h).unwrap();
        assert_eq!((cl.noutputs(), cl.ninputs()), (p, m));
        for s in points() {
            // y = G (r − H y)  ⇒  y = (I + G H)⁻¹ G r.
            let (tg, th) = (tf(&g, s), tf(&h, s));
            let want = inv(&(eye(p) + &tg * &th)) * &tg;
            assert_close(&tf(&cl, s), &want, &format!("feedback at {s:?}"));
        }
    }
}

#[test]
fn lower_lft_matches_hand_formula() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    // (n_P, nz, nw, nmeas, ncon, n_K); D22 and D_K are nonzero.
    for &(np, nz, nw, nmeas, ncon, nk) in &[
        (3, 2, 2, 1, 1, 2),
        (4, 3, 2, 2, 1, 3),
        (2, 1, 1, 1, 2, 0),
        (3, 2, 3, 2, 2, 4),
    ] {
        let p = random_ss(&mut rng, np, nz + nmeas, nw + ncon);
        let k = random_ss(&mut rng, nk, ncon, nmeas);
        let cl = lft_lower(&p, &k, nmeas, ncon).unwrap();
        assert_eq!((cl.noutputs(), cl.ninputs(), cl.nstates()), (nz, nw, np + nk));
        for s in points() {
            let tp = tf(&p, s);
            let tk = tf(&k, s);
            let (p11, p12) = (block(&tp, 0, nz, 0, nw), block(&tp, 0, nz, nw, ncon));
            let (p21, p22) = (block(&tp, nz, nmeas, 0, nw), block(&tp, nz, nmeas, nw, ncon));
            // u = K y, y = P21 w + P22 u  ⇒  y = (I − P22 K)⁻¹ P21 w.
            let want = &p11 + &p12 * &tk * inv(&(eye(nmeas) - &p22 * &tk)) * &p21;
            assert_close(&tf(&cl, s), &want, &format!("lft at {s:?}"));
        }
    }
}

#[test]
fn partition_round_trip() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let p = random_ss(&mut rng, 3, 4, 5);
    let part = Partition::of(&p, 2, 3).unwrap();
    assert_eq!((part.nz(), part.nw()), (2, 2));
    assert_eq!(
        (
            part.b2.ncols(),
            part.c2.nrows(),
            part.d22.nrows(),
            part.d22.ncols()
        ),
        (3, 2, 2, 3)
    );
    assert_eq!(part.d12[(1, 2)], p.d()[(1, 4)]);
    assert_eq!(part.d21[(0, 1)], p.d()[(2, 1)]);
    assert_eq!(part.to_state_space().unwrap(), p);
}

fn expect_incompatible<T: std::fmt::Debug>(r: Result<T, LtiError>, what: &str) {
    match r {
        Err(LtiError::Incompatible { what: msg }) => assert!(!msg.is_empty(), "{what}: empty message"),
        other => panic!("{what}: expected LtiError::Incompatible, got {other:?}"),
    }
}

#[test]
fn size_mismatches_are_typed_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let g21 = random_ss(&mut rng, 2, 2, 1); // 2 outputs, 1 input
    let g12 = random_ss(&mut rng, 2, 1, 2);
    let g22 = random_ss(&mut rng, 1, 2, 2);
    expect_incompatible(series(&g21, &g21), "series 2×1 → 2×1");
    expect_incompatible(parallel(&g21, &g12), "parallel 2×1 + 1×2");
    expect_incompatible(parallel(&g21, &g22), "parallel 2×1 + 2×2");
    expect_incompatible(feedback(&g21, &g21), "feedback G 2×1, H 2×1");
    expect_incompatible(feedback(&g22, &g21), "feedback G 2×2, H 2×1");
    // P with 3 outputs and 3 inputs, nmeas = ncon = 1: K must be 1×1.
    let p = random_ss(&mut rng, 2, 3, 3);
    expect_incompatible(lft_lower(&p, &g22, 1, 1), "lft with a 2×2 controller");
    expect_incompatible(lft_lower(&p, &g21, 1, 1), "lft with a 2×1 controller");
    expect_incompatible(lft_lower(&p, &g21, 2, 1), "lft with K 2×1 where 1×2 is needed");
    assert!(
        lft_lower(&p, &g12, 2, 1).is_ok(),
        "lft with a 1×2 controller for nmeas = 2, ncon = 1"
    );
    expect_incompatible(Partition::of(&p, 0, 1), "nmeas = 0");
    expect_incompatible(Partition::of(&p, 1, 0), "ncon = 0");
    expect_incompatible(Partition::of(&p, 4, 1), "nmeas > outputs");
    expect_incompatible(Partition::of(&p, 1, 4), "ncon > inputs");
}

/// `(A, B, C, D, the bad matrix, its expected shape, its found shape)`.
type Case = (
    Matrix,
    Matrix,
    Matrix,
    Matrix,
    &'static str,
    (usize, usize),
    (usize, usize),
);

#[test]
fn shape_errors_name_the_matrix_and_shapes() {
    let a = Matrix::zeros(2, 2);
    let ok_b = Matrix::zeros(2, 1);
    let ok_c = Matrix::zeros(1, 2);
    let ok_d = Matrix::zeros(1, 1);
    let cases: [Case; 4] = [
        (
            Matrix::zeros(2, 3),
            ok_b.clone(),
            ok_c.clone(),
            ok_d.clone(),
            "A",
            (2, 2),
            (2, 3),
        ),
        (
            a.clone(),
            Matrix::zeros(3, 1),
            ok_c.clone(),
            ok_d.clone(),
            "B",
            (2, 1),
            (3, 1),
        ),
        (
            a.clone(),
            ok_b.clone(),
            Matrix::zeros(1, 3),
            ok_d.clone(),
            "C",
            (1, 2),
            (1, 3),
        ),
        (
            a.clone(),
            ok_b.clone(),
            ok_c.clone(),
            Matrix::zeros(2, 1),
            "D",
            (1, 1),
            (2, 1),
        ),
    ];
    for (a, b, c, d, name, expected, found) in cases {
        match StateSpace::new(a, b, c, d) {
            Err(LtiError::Shape {
                matrix,
                expected_rows,
                expected_cols,
                found_rows,
                found_cols,
            }) => {
                assert_eq!(matrix, name);
                assert_eq!((expected_rows, expected_cols), expected, "{name}: expected shape");
                assert_eq!((found_rows, found_cols), found, "{name}: found shape");
            }
            other => panic!("{name}: expected LtiError::Shape, got {other:?}"),
        }
    }
    // Ragged rows and non-finite entries through from_rows.
    let r = StateSpace::from_rows(
        &[vec![1.0, 0.0], vec![0.0]],
        &[vec![1.0], vec![1.0]],
        &[vec![1.0, 0.0]],
        &[vec![0.0]],
    );
    assert!(
        matches!(r, Err(LtiError::Shape { ref matrix, .. }) if matrix == "A"),
        "{r:?}"
    );
    let r = StateSpace::from_rows(
        &[vec![-1.0, 0.0], vec![0.0, -1.0]],
        &[vec![1.0], vec![f64::NAN]],
        &[vec![1.0, 0.0]],
        &[vec![0.0]],
    );
    assert!(
        matches!(r, Err(LtiError::NonFinite { ref matrix, row: 1, col: 0, .. }) if matrix == "B"),
        "{r:?}"
    );
}

#[test]
fn singular_algebraic_loops_are_ill_posed() {
    // G = 1 (static), H = −1: I + G H = 0.
    let g = StateSpace::gain(Matrix::from_fn(1, 1, |_, _| 1.0));
    let h = StateSpace::gain(Matrix::from_fn(1, 1, |_, _| -1.0));
    assert!(matches!(feedback(&g, &h), Err(LtiError::IllPosed { .. })));
    // P with D22 = 1 and K = 1: I − D22 D_K = 0.
    let p = StateSpace::from_rows(
        &[vec![-1.0]],
        &[vec![1.0, 1.0]],
        &[vec![1.0], vec![1.0]],
        &[vec![0.0, 1.0], vec![1.0, 1.0]],
    )
    .unwrap();
    let k = StateSpace::gain(Matrix::from_fn(1, 1, |_, _| 1.0));
    assert!(matches!(lft_lower(&p, &k, 1, 1), Err(LtiError::IllPosed { .. })));
}
