//! M x = r for the full model's symmetric positive-definite 7 × 7 mass matrix by M = L D Lᵀ
//! (L unit lower triangular, D diagonal), from M's lower triangle.
//!
//! Every loop bound is a constant (one function per column, the column a const parameter),
//! so the compiler unrolls the factorisation and both substitutions completely and keeps the
//! factors in registers. The operations and their order are those of the textbook loops: for
//! each column j, wₖ = L_jk d_k and d_j = M_jj − Σₖ wₖ L_jk (k ascending), then
//! L_ij = (M_ij − Σₖ L_ik wₖ) / d_j for i > j; forward substitution y_i = r_i − Σₖ L_ik y_k,
//! back substitution x_i = y_i / d_i − Σₖ L_ki x_k (k ascending). One division per pivot, no
//! square root.

use nalgebra::{SMatrix, SVector};

/// Matrix order.
const N: usize = 7;

/// The factors: L below the diagonal (row-major), 1 / D.
struct Factors {
    l: [[f64; N]; N],
    inv_d: [f64; N],
}

/// Column `J` of the factorisation from the columns before it (`d` holds their pivots);
/// false when the pivot is not positive or not a number.
#[inline(always)]
fn column<const J: usize>(m: &SMatrix<f64, N, N>, f: &mut Factors, d: &mut [f64; N]) -> bool {
    let mut w = [0.0; N];
    let mut pivot = m[(J, J)];
    for ((wk, &ljk), &dk) in w.iter_mut().zip(&f.l[J]).zip(d.iter()).take(J) {
        *wk = ljk * dk;
        pivot -= *wk * ljk;
    }
    if pivot.is_nan() || pivot <= 0.0 {
        return false;
    }
    d[J] = pivot;
    f.inv_d[J] = 1.0 / pivot;
    for i in J + 1..N {
        let mut v = m[(i, J)];
        for (lik, wk) in f.l[i].iter().zip(&w).take(J) {
            v -= lik * wk;
        }
        f.l[i][J] = v * f.inv_d[J];
    }
    true
}

/// The L D Lᵀ factors of `m`'s lower triangle, or `None` when a pivot is not positive.
#[inline(always)]
fn factorise(m: &SMatrix<f64, N, N>) -> Option<Factors> {
    let mut f = Factors {
        l: [[0.0; N]; N],
        inv_d: [0.0; N],
    };
    let mut d = [0.0; N];
    let ok = column::<0>(m, &mut f, &mut d)
        && column::<1>(m, &mut f, &mut d)
        && column::<2>(m, &mut f, &mut d)
        && column::<3>(m, &mut f, &mut d)
        && column::<4>(m, &mut f, &mut d)
        && column::<5>(m, &mut f, &mut d)
        && column::<6>(m, &mut f, &mut d);
    ok.then_some(f)
}

/// x with M x = r for a symmetric positive-definite M, read from its lower triangle; `None`
/// when a pivot is not positive (M is then not positive definite) or not a number.
pub(crate) fn ldl_solve(m: &SMatrix<f64, N, N>, r: &SVector<f64, N>) -> Option<SVector<f64, N>> {
    let f = factorise(m)?;
    let mut x = [0.0; N];
    for i in 0..N {
        let mut v = r[i];
        for (lik, xk) in f.l[i].iter().zip(&x).take(i) {
            v -= lik * xk;
        }
        x[i] = v;
    }
    for i in (0..N).rev() {
        let mut v = x[i] * f.inv_d[i];
        for (lk, xk) in f.l.iter().zip(&x).skip(i + 1) {
            v -= lk[i] * xk;
        }
        x[i] = v;
    }
    Some(SVector::from(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    type Mat = SMatrix<f64, N, N>;

    /// A random symmetric positive-definite matrix AᵀA + I with a spread of scales like the
    /// full model's (kg next to kg m²).
    fn random_spd(rng: &mut ChaCha8Rng) -> Mat {
        let scales = Mat::from_fn(|i, j| 10f64.powi(((i + j) % 4) as i32));
        let a = Mat::from_fn(|i, j| rng.random_range(-1.0..1.0) * scales[(i, j)]);
        a.transpose() * a + Mat::identity()
    }

    #[test]
    fn agrees_with_nalgebra_cholesky_on_random_spd_matrices() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..500 {
            let m = random_spd(&mut rng);
            let r = SVector::<f64, N>::from_fn(|_, _| rng.random_range(-10.0..10.0));
            let x = ldl_solve(&m, &r).unwrap();
            let reference = m.cholesky().unwrap().solve(&r);
            let scale = reference.norm();
            assert!((x - reference).norm() <= 1e-9 * scale, "{x} vs {reference}");
            assert!((m * x - r).norm() <= 1e-9 * (m.norm() * x.norm()));
        }
    }

    #[test]
    fn reads_only_the_lower_triangle() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let m = random_spd(&mut rng);
        let r = SVector::<f64, N>::from_fn(|i, _| i as f64 - 3.0);
        let mut lower = m;
        for j in 1..N {
            for i in 0..j {
                lower[(i, j)] = f64::NAN;
            }
        }
        assert_eq!(ldl_solve(&lower, &r), ldl_solve(&m, &r));
    }

    #[test]
    fn rejects_matrices_that_are_not_positive_definite() {
        let r = SVector::<f64, N>::repeat(1.0);
        let mut m = Mat::identity();
        m[(4, 4)] = -1.0;
        assert_eq!(ldl_solve(&m, &r), None);
        m[(4, 4)] = 0.0;
        assert_eq!(ldl_solve(&m, &r), None);
        m[(4, 4)] = f64::NAN;
        assert_eq!(ldl_solve(&m, &r), None);
        let mut singular = Mat::repeat(1.0);
        singular[(0, 0)] = 2.0;
        assert_eq!(ldl_solve(&singular, &r), None);
    }
}
