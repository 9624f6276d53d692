//! Real Schur form and reordering checked against their definitions: `Q` orthogonal,
//! `A = Q T Qᵀ`, `T` quasi-triangular in standard form, the spectrum equal (as a multiset) to
//! the one faer's independent eigenvalue solver finds, and the requested order after
//! reordering.

use faer::c64;
use lti::Matrix;
use lti::linalg::norm_fro;
use lti::linalg::schur::{RealSchur, lyapunov, real_schur, reorder};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random(rng: &mut ChaCha8Rng, n: usize) -> Matrix {
    Matrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0))
}

fn random_orthogonal(rng: &mut ChaCha8Rng, n: usize) -> Matrix {
    random(rng, n).qr().compute_Q()
}

/// Orthogonality, backward error and standard form; `what` names the case.
fn check_decomposition(a: &Matrix, s: &RealSchur, backward: f64, what: &str) {
    let n = a.nrows();
    assert_eq!(
        (s.t.nrows(), s.t.ncols(), s.q.nrows(), s.q.ncols()),
        (n, n, n, n),
        "{what}: shapes"
    );
    let orth = norm_fro((s.q.transpose() * &s.q - Matrix::identity(n, n)).as_ref());
    assert!(
        orth <= 1e-14 * (n as f64).max(1.0),
        "{what}: ‖QᵀQ − I‖ = {orth:e}"
    );
    let scale = norm_fro(a.as_ref()).max(f64::MIN_POSITIVE);
    let err = norm_fro((&s.q * &s.t * s.q.transpose() - a).as_ref()) / scale;
    assert!(err <= backward, "{what}: ‖QTQᵀ − A‖/‖A‖ = {err:e}");
    let t = &s.t;
    for j in 0..n {
        for i in j + 2..n {
            assert_eq!(t[(i, j)], 0.0, "{what}: T[{i},{j}] below the subdiagonal");
        }
    }
    for k in 0..n.saturating_sub(1) {
        if t[(k + 1, k)] != 0.0 {
            assert!(
                k + 2 >= n || t[(k + 2, k + 1)] == 0.0,
                "{what}: overlapping 2×2 blocks at {k}"
            );
            assert_eq!(
                t[(k, k)],
                t[(k + 1, k + 1)],
                "{what}: 2×2 block at {k} not standardised"
            );
            assert!(
                t[(k, k + 1)] * t[(k + 1, k)] < 0.0,
                "{what}: 2×2 block at {k} has real eigenvalues"
            );
        }
    }
}

/// Greedy multiset match of two spectra: every eigenvalue within `tol` of a distinct partner.
fn assert_same_spectrum(ours: &[c64], theirs: &[c64], tol: f64, what: &str) {
    assert_eq!(ours.len(), theirs.len(), "{what}: eigenvalue count");
    let mut free: Vec<c64> = theirs.to_vec();
    for l in ours {
        let (k, d) = free
            .iter()
            .enumerate()
            .map(|(k, m)| (k, (l - m).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(
            d <= tol,
            "{what}: eigenvalue {l:?} is {d:e} from any of faer's {free:?}"
        );
        free.swap_remove(k);
    }
}

fn faer_eigenvalues(a: &Matrix) -> Vec<c64> {
    if a.nrows() == 0 {
        return Vec::new();
    }
    a.eigenvalues().unwrap()
}

/// Full check of the decomposition and of two reorderings (stable first, then an arbitrary
/// selection) with spectral tolerance `tol`.
fn check_all(a: &Matrix, tol: f64, what: &str) {
    let mut s = real_schur(a.as_ref()).unwrap();
    check_decomposition(a, &s, 1e-13, what);
    let eig = s.eigenvalues();
    assert_same_spectrum(&eig, &faer_eigenvalues(a), tol, what);
    let stable = eig.iter().filter(|l| l.re < 0.0).count();
    let count = reorder(&mut s, |l| l.re < 0.0).unwrap();
    assert_eq!(count, stable, "{what}: count of stable eigenvalues");
    check_decomposition(a, &s, 1e-13, &format!("{what}, stable first"));
    let after = s.eigenvalues();
    assert!(
        after[..count].iter().all(|l| l.re < 0.0),
        "{what}: {after:?} not stable first"
    );
    assert!(
        after[count..].iter().all(|l| l.re >= 0.0),
        "{what}: {after:?} not stable first"
    );
    assert_same_spectrum(&after, &eig, tol, &format!("{what}, reordered"));
    // An arbitrary selection: eigenvalues whose imaginary part's sign and the parity of
    // their rank in |λ| pick them.
    let pick = |l: c64| (l.re * 7.3 + l.im.abs() * 3.1).sin() > 0.0;
    let expected = after
        .iter()
        .filter(|&&l| pick(c64::new(l.re, l.im.abs())))
        .count();
    let count = reorder(&mut s, pick).unwrap();
    assert_eq!(count, expected, "{what}: count of picked eigenvalues");
    check_decomposition(a, &s, 1e-13, &format!("{what}, picked first"));
    let picked = s.eigenvalues();
    let sel = |l: &c64| pick(c64::new(l.re, l.im.abs()));
    assert!(
        picked[..count].iter().all(sel),
        "{what}: {picked:?} not picked first"
    );
    assert!(
        !picked[count..].iter().any(sel),
        "{what}: {picked:?} not picked first"
    );
}

#[test]
fn random_matrices_of_sizes_1_to_60() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for n in 1..=60 {
        for rep in 0..3 {
            let a = random(&mut rng, n);
            check_all(&a, 1e-9 * (n as f64), &format!("random {n}×{n} #{rep}"));
        }
    }
}

#[test]
fn empty_one_by_one_and_two_by_two() {
    check_all(&Matrix::zeros(0, 0), 0.0, "empty");
    let s = real_schur(Matrix::zeros(0, 0).as_ref()).unwrap();
    assert!(s.eigenvalues().is_empty());
    check_all(&Matrix::from_fn(1, 1, |_, _| -3.5), 0.0, "1×1");
    // Complex pair 1 ± 2i, real pair 2 and −1, a rotation, a zero matrix.
    for (rows, what) in [
        ([[1.0, -4.0], [1.0, 1.0]], "complex 2×2"),
        ([[2.0, 5.0], [0.0, -1.0]], "triangular 2×2"),
        ([[0.5, 3.0], [2.0, 0.5]], "real pair 2×2"),
        ([[0.0, -1.0], [1.0, 0.0]], "rotation"),
        ([[0.0, 0.0], [0.0, 0.0]], "zero 2×2"),
        ([[1.0, 1.0], [0.0, 1.0]], "Jordan 2×2"),
    ] {
        let a = Matrix::from_fn(2, 2, |i, j| rows[i][j]);
        check_all(&a, 1e-7, what);
    }
    let s = real_schur(Matrix::from_fn(2, 2, |i, j| [[1.0, -4.0], [1.0, 1.0]][i][j]).as_ref()).unwrap();
    let eig = s.eigenvalues();
    assert!((eig[0] - c64::new(1.0, 2.0)).norm() < 1e-15 && (eig[1] - c64::new(1.0, -2.0)).norm() < 1e-15);
}

#[test]
fn already_triangular_and_diagonal() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for n in [3, 10, 25] {
        let a = Matrix::from_fn(
            n,
            n,
            |i, j| if i <= j { rng.random_range(-2.0..2.0) } else { 0.0 },
        );
        check_all(&a, 1e-12, &format!("upper triangular {n}"));
        let s = real_schur(a.as_ref()).unwrap();
        let mut diag: Vec<f64> = (0..n).map(|i| a[(i, i)]).collect();
        let mut eig: Vec<f64> = s.eigenvalues().iter().map(|l| l.re).collect();
        diag.sort_by(f64::total_cmp);
        eig.sort_by(f64::total_cmp);
        assert_eq!(diag, eig, "triangular {n}: eigenvalues are the diagonal, exactly");
        let d = Matrix::from_fn(n, n, |i, j| if i == j { (i as f64) - 4.0 } else { 0.0 });
        check_all(&d, 0.0, &format!("diagonal {n}"));
    }
}

#[test]
fn defective_and_nearly_defective() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for (n, block) in [(4, 2), (6, 3), (8, 4), (12, 3)] {
        // Jordan blocks J_block(λ) for λ = −1, 2, …, conjugated by a random orthogonal Q.
        let j = Matrix::from_fn(n, n, |r, c| {
            let lam = (r / block) as f64 * 3.0 - 1.0;
            if r == c {
                lam
            } else if c == r + 1 && c % block != 0 {
                1.0
            } else {
                0.0
            }
        });
        let q = random_orthogonal(&mut rng, n);
        let a = &q * &j * q.transpose();
        // A Jordan block of size k moves its eigenvalue by about ε^{1/k}.
        let tol = 20.0 * f64::EPSILON.powf(1.0 / block as f64);
        check_all(&a, tol, &format!("Jordan {n}/{block}"));
        let nearly = &a + Matrix::from_fn(n, n, |_, _| 1e-10 * rng.random_range(-1.0..1.0));
        check_all(&nearly, tol, &format!("nearly Jordan {n}/{block}"));
    }
}

#[test]
fn eigenvalues_from_1e_minus_8_to_1e8() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for n in [4, 17, 33] {
        let q = random_orthogonal(&mut rng, n);
        let lam: Vec<f64> = (0..n)
            .map(|i| {
                let sign = if i % 3 == 0 { 1.0 } else { -1.0 };
                sign * 10f64.powf(-8.0 + 16.0 * i as f64 / (n - 1) as f64)
            })
            .collect();
        let a = &q * Matrix::from_fn(n, n, |i, j| if i == j { lam[i] } else { 0.0 }) * q.transpose();
        // Symmetric: eigenvalues are perfectly conditioned, errors are ε‖A‖.
        check_all(&a, 1e-6, &format!("Q diag Qᵀ {n}"));
        let s = real_schur(a.as_ref()).unwrap();
        let mut eig: Vec<f64> = s.eigenvalues().iter().map(|l| l.re).collect();
        eig.sort_by(f64::total_cmp);
        let mut want = lam.clone();
        want.sort_by(f64::total_cmp);
        for (e, w) in eig.iter().zip(&want) {
            assert!((e - w).abs() <= 1e-6, "Q diag Qᵀ {n}: {e:e} vs {w:e}");
        }
    }
}

#[test]
fn hamiltonians() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for n in [1, 2, 5, 14, 28, 30] {
        let a = random(&mut rng, n);
        let b = random(&mut rng, n);
        let c = random(&mut rng, n);
        let r = -(&b * b.transpose());
        let q = c.transpose() * &c;
        let h = Matrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => r[(i, j - n)],
            (false, true) => -q[(i - n, j)],
            (false, false) => -a[(j - n, i - n)],
        });
        check_all(&h, 1e-8 * (n as f64), &format!("Hamiltonian {n}"));
        let mut s = real_schur(h.as_ref()).unwrap();
        // Eigenvalues come in pairs ±λ: half of them are stable.
        assert_eq!(
            reorder(&mut s, |l| l.re < 0.0).unwrap(),
            n,
            "Hamiltonian {n}: stable count"
        );
    }
}

#[test]
fn complex_pairs_only() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for n in [2, 6, 20] {
        let mut d = Matrix::zeros(n, n);
        for k in (0..n).step_by(2) {
            let (re, im) = (rng.random_range(-3.0..3.0), rng.random_range(0.1..5.0));
            d[(k, k)] = re;
            d[(k + 1, k + 1)] = re;
            d[(k, k + 1)] = im;
            d[(k + 1, k)] = -im;
        }
        let q = random_orthogonal(&mut rng, n);
        let a = &q * &d * q.transpose();
        check_all(&a, 1e-10, &format!("pairs {n}"));
        let s = real_schur(a.as_ref()).unwrap();
        assert!(
            s.eigenvalues().iter().all(|l| l.im.abs() > 0.05),
            "pairs {n}: a pair split"
        );
    }
}

#[test]
fn non_square_and_non_finite_are_errors() {
    assert!(matches!(
        real_schur(Matrix::zeros(2, 3).as_ref()),
        Err(lti::LtiError::Shape { .. })
    ));
    let mut a = Matrix::identity(3, 3);
    a[(1, 2)] = f64::NAN;
    assert!(matches!(
        real_schur(a.as_ref()),
        Err(lti::LtiError::NonFinite { .. })
    ));
}

#[test]
fn lyapunov_solves_its_equation() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    for n in [1, 2, 7, 20, 40] {
        // A stable: shift a random matrix left of its spectral abscissa.
        let shift = 1.0 + (n as f64).sqrt();
        let a = random(&mut rng, n) - Matrix::identity(n, n) * shift;
        let c0 = random(&mut rng, n);
        let c = &c0 * c0.transpose();
        let s = real_schur(a.as_ref()).unwrap();
        let x = lyapunov(&s, c.as_ref()).unwrap();
        let res = a.transpose() * &x + &x * &a + &c;
        let scale = 2.0 * norm_fro(a.as_ref()) * norm_fro(x.as_ref()) + norm_fro(c.as_ref());
        assert!(
            norm_fro(res.as_ref()) <= 1e-14 * scale * n as f64,
            "Lyapunov {n}: residual"
        );
        assert!(
            norm_fro((&x - x.transpose()).as_ref()) == 0.0,
            "Lyapunov {n}: symmetric"
        );
    }
    let s = real_schur(Matrix::identity(2, 2).as_ref()).unwrap();
    assert!(matches!(
        lyapunov(&s, Matrix::zeros(3, 3).as_ref()),
        Err(lti::LtiError::Shape { .. })
    ));
}
