//! The polytopic H∞ LMIs of Gahinet & Apkarian (1994) and Apkarian, Gahinet & Becker (1995),
//! as `hinfgs` solves them: common R, S; at each vertex the two LMIs projected on the null
//! spaces of `[B2ᵀ D12ᵀ]` and `[C2 D21]`; and `[R I; I S] ⪰ 0` (2^(l+1) + 1 LMIs).

use faer::{Mat, MatRef, Side};
use lti::interconnect::Partition;

use super::LpvError;
use crate::sdp::{Affine, Problem, ScalarVar, SymVar};

/// Singular values below this times σ_max count as zero in [`null_space`].
const NULL_SPACE_TOL: f64 = 1e-10;

/// An orthonormal basis of the null space of `m` (columns), from its SVD; singular values
/// below [`NULL_SPACE_TOL`] σ_max count as zero.
pub fn null_space(m: MatRef<'_, f64>) -> Result<Mat<f64>, LpvError> {
    let (rows, cols) = (m.nrows(), m.ncols());
    let svd = m.svd().map_err(|_| LpvError::Svd {
        of: "a null-space basis",
    })?;
    let s = svd.S();
    let k = rows.min(cols);
    let max = (0..k).map(|i| s[i]).fold(0.0_f64, f64::max);
    let rank = (0..k).filter(|&i| s[i] > NULL_SPACE_TOL * max).count();
    let v = svd.V();
    Ok(Mat::from_fn(cols, cols - rank, |i, j| v[(i, rank + j)]))
}

/// The variables of the synthesis SDP.
#[derive(Debug, Clone, Copy)]
pub struct Variables {
    /// R (n×n), the "X∞⁻¹ γ" side.
    pub r: SymVar,
    /// S (n×n), the "Y∞⁻¹ γ" side.
    pub s: SymVar,
    /// γ, or a fixed level.
    pub gamma: Gamma,
    /// Strictness margin t: each LMI must hold with t I to spare.
    pub margin: Option<ScalarVar>,
}

/// γ as a variable or as a fixed number.
#[derive(Debug, Clone, Copy)]
pub enum Gamma {
    /// Minimised.
    Variable(ScalarVar),
    /// Fixed.
    Fixed(f64),
}

impl Gamma {
    fn times_identity(self, n: usize) -> Affine {
        match self {
            Self::Variable(g) => Affine::scalar(g, identity(n)),
            Self::Fixed(g) => Affine::identity(n, g),
        }
    }
}

/// The coordinates the LMIs are posed in: R = T_R R̃ T_Rᵀ and S = T_S S̃ T_Sᵀ, with R̃ and
/// S̃ the SDP's variables. The R-side LMIs are then those of the plant in the state
/// coordinates T_R⁻¹x, the S-side LMIs those in T_Sᵀx, and `[R I; I S] ⪰ 0` becomes
/// `[R̃ M; Mᵀ S̃] ⪰ 0` with M = T_R⁻¹T_S⁻ᵀ (a congruence by diag(T_R⁻¹, T_S⁻¹)): the same
/// LMIs, exactly (the bounds R̃, S̃ ⪯ β I are not: they bound R and S relative to T_R, T_S).
/// With T_R, T_S factors of an earlier solution R₀, S₀ (R₀ = T_R T_Rᵀ), the SDP sees data of
/// the size of that solution (R̃ = S̃ = I at it) instead of entries of 1e6 beside margins
/// of 1e-6; see the narrowing of γ in the parent module.
#[derive(Debug, Clone)]
pub struct Coordinates {
    /// (T_R, T_R⁻¹, T_S, T_S⁻¹); `None`: the identity.
    factors: Option<[Mat<f64>; 4]>,
}

/// A Cholesky factor L of a symmetric positive definite matrix (m = L Lᵀ) and its inverse,
/// both finite; `None` otherwise.
fn cholesky_with_inverse(m: &Mat<f64>) -> Option<(Mat<f64>, Mat<f64>)> {
    let sym = lti::linalg::symmetric_part(m.as_ref());
    let l = sym.as_ref().llt(Side::Lower).ok()?.L().to_owned();
    let l_inv = lti::linalg::inverse("Cholesky factor", l.as_ref()).ok()?;
    let finite = |m: &Mat<f64>| (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()));
    (finite(&l) && finite(&l_inv)).then_some((l, l_inv))
}

impl Coordinates {
    /// R̃ = R, S̃ = S.
    pub fn identity() -> Self {
        Self { factors: None }
    }

    /// The coordinates in which the solution R̃, S̃ of these coordinates becomes the identity:
    /// T_R ← T_R L_R and T_S ← T_S L_S with R̃ = L_R L_Rᵀ, S̃ = L_S L_Sᵀ (composed, so that R
    /// and S, whose condition numbers reach 1e12, are never formed and factorised). `None`
    /// unless R̃ and S̃ are positive definite.
    pub fn recentred(&self, r_tilde: &Mat<f64>, s_tilde: &Mat<f64>) -> Option<Self> {
        let (lr, lr_inv) = cholesky_with_inverse(r_tilde)?;
        let (ls, ls_inv) = cholesky_with_inverse(s_tilde)?;
        let factors = match &self.factors {
            Some([tr, tr_inv, ts, ts_inv]) => [tr * &lr, &lr_inv * tr_inv, ts * &ls, &ls_inv * ts_inv],
            None => [lr, lr_inv, ls, ls_inv],
        };
        Some(Self {
            factors: Some(factors),
        })
    }

    /// Whether these are the plant's own coordinates.
    pub fn is_identity(&self) -> bool {
        self.factors.is_none()
    }

    /// The plant in the R side's state coordinates T_R⁻¹x.
    fn r_side(&self, p: &Partition) -> Partition {
        match &self.factors {
            Some([tr, tr_inv, ..]) => super::balance::transform(p, tr_inv, tr),
            None => p.clone(),
        }
    }

    /// The plant in the S side's state coordinates T_Sᵀx.
    fn s_side(&self, p: &Partition) -> Partition {
        match &self.factors {
            Some([.., ts, ts_inv]) => super::balance::transform(p, &transpose(ts), &transpose(ts_inv)),
            None => p.clone(),
        }
    }

    /// M = T_R⁻¹T_S⁻ᵀ of the coupling LMI.
    fn coupling(&self, n: usize) -> Mat<f64> {
        match &self.factors {
            Some([_, tr_inv, _, ts_inv]) => tr_inv * ts_inv.transpose(),
            None => identity(n),
        }
    }

    /// R = T_R R̃ T_Rᵀ and S = T_S S̃ T_Sᵀ from the SDP's R̃, S̃.
    pub fn original(&self, r: Mat<f64>, s: Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        match &self.factors {
            Some([tr, _, ts, _]) => (
                lti::linalg::symmetric_part((tr * &r * tr.transpose()).as_ref()),
                lti::linalg::symmetric_part((ts * &s * ts.transpose()).as_ref()),
            ),
            None => (r, s),
        }
    }
}

/// The n×n identity.
pub fn identity(n: usize) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 })
}

fn transpose(m: &Mat<f64>) -> Mat<f64> {
    m.transpose().to_owned()
}

/// −(Nᵀ M N) − t I ⪰ 0 for a symmetric expression M ≺ 0 wanted.
fn negative_lmi(
    problem: &mut Problem,
    name: String,
    projector: &Mat<f64>,
    m: &Affine,
    margin: Option<ScalarVar>,
) -> Result<(), LpvError> {
    let projected = m.left(&transpose(projector)).and_then(|x| x.right(projector))?;
    let dim = projected.shape().0;
    let mut f = projected.scale(-1.0);
    if let Some(t) = margin {
        f = f.add(&Affine::scalar(t, identity(dim)).scale(-1.0))?;
    }
    Ok(problem.lmi(name, f)?)
}

/// Adds the two projected LMIs of one vertex (normalised, scaled plant `plant`), posed in
/// `coordinates`.
pub fn add_vertex_lmis(
    problem: &mut Problem,
    vertex: usize,
    plant: &Partition,
    coordinates: &Coordinates,
    v: &Variables,
) -> Result<(), LpvError> {
    let (nw, nz) = (plant.nw(), plant.nz());
    let r = Affine::sym(v.r);
    let s = Affine::sym(v.s);
    let cst = |m: &Mat<f64>| Affine::constant(m.clone());

    // R side: [A R + R Aᵀ, R C1ᵀ, B1; C1 R, −γI, D11; B1ᵀ, D11ᵀ, −γI], projected on
    // diag(N_R, I) with N_R a basis of null([B2ᵀ D12ᵀ]).
    let p = &coordinates.r_side(plant);
    let ar = r.left(&p.a)?.herm()?;
    let rc = r.right(&transpose(&p.c1))?;
    let m_r = Affine::block(&[
        vec![ar, rc.clone(), cst(&p.b1)],
        vec![
            rc.transpose(),
            v.gamma.times_identity(nz).scale(-1.0),
            cst(&p.d11),
        ],
        vec![
            cst(&transpose(&p.b1)),
            cst(&transpose(&p.d11)),
            v.gamma.times_identity(nw).scale(-1.0),
        ],
    ])?;
    let b2_d12 = lti::linalg::hcat(&[p.b2.transpose(), p.d12.transpose()]);
    let n_r = null_space(b2_d12.as_ref())?;
    let proj_r = lti::linalg::block_diag(&[n_r.as_ref(), identity(nw).as_ref()]);
    negative_lmi(problem, format!("vertex {vertex}: R"), &proj_r, &m_r, v.margin)?;

    // S side: [Aᵀ S + S A, S B1, C1ᵀ; B1ᵀ S, −γI, D11ᵀ; C1, D11, −γI], projected on
    // diag(N_S, I) with N_S a basis of null([C2 D21]).
    let p = &coordinates.s_side(plant);
    let sa = s.right(&p.a)?.herm()?;
    let sb = s.right(&p.b1)?;
    let m_s = Affine::block(&[
        vec![sa, sb.clone(), cst(&transpose(&p.c1))],
        vec![
            sb.transpose(),
            v.gamma.times_identity(nw).scale(-1.0),
            cst(&transpose(&p.d11)),
        ],
        vec![cst(&p.c1), cst(&p.d11), v.gamma.times_identity(nz).scale(-1.0)],
    ])?;
    let c2_d21 = lti::linalg::hcat(&[p.c2.as_ref(), p.d21.as_ref()]);
    let n_s = null_space(c2_d21.as_ref())?;
    let proj_s = lti::linalg::block_diag(&[n_s.as_ref(), identity(nz).as_ref()]);
    negative_lmi(problem, format!("vertex {vertex}: S"), &proj_s, &m_s, v.margin)
}

/// Adds `[R I; I S] ⪰ t I` (or ⪰ 0 without a margin), posed in `coordinates`.
pub fn add_coupling_lmi(
    problem: &mut Problem,
    n: usize,
    coordinates: &Coordinates,
    v: &Variables,
) -> Result<(), LpvError> {
    let m = coordinates.coupling(n);
    let mut f = Affine::block(&[
        vec![Affine::sym(v.r), Affine::constant(m.clone())],
        vec![Affine::constant(transpose(&m)), Affine::sym(v.s)],
    ])?;
    if let Some(t) = v.margin {
        f = f.add(&Affine::scalar(t, identity(2 * n)).scale(-1.0))?;
    }
    Ok(problem.lmi("[R I; I S]", f)?)
}

/// Adds `bound·I − X ⪰ 0`, the bound on the variables that keeps the problem bounded
/// (`hinfgs` bounds R and S too).
pub fn add_bound(problem: &mut Problem, name: &str, x: SymVar, bound: f64) -> Result<(), LpvError> {
    let f = Affine::identity(x.dim(), bound).add(&Affine::sym(x).scale(-1.0))?;
    Ok(problem.lmi(format!("{name} ⪯ {bound:e} I"), f)?)
}

#[cfg(test)]
mod tests {
    //! The re-centred LMIs against a direct evaluation: at R = T_R R̃ T_Rᵀ and
    //! S = T_S S̃ T_Sᵀ, the vertex LMIs posed in re-centred coordinates must be the plant's
    //! own bounded-real matrices, built here from their formulas, under the congruence the
    //! coordinates imply, and the coupling LMI must be diag(T_R⁻¹, T_S⁻¹) [R I; I S]
    //! diag(T_R⁻ᵀ, T_S⁻ᵀ).

    use super::*;
    use faer::Side;
    use lti::StateSpace;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const N: usize = 3;
    const GAMMA: f64 = 1.7;

    fn random(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Mat<f64> {
        Mat::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
    }

    /// G Gᵀ + I for a random G: symmetric positive definite, moderately conditioned.
    fn spd(rng: &mut ChaCha8Rng) -> Mat<f64> {
        let g = random(rng, N, N);
        &g * g.transpose() + identity(N)
    }

    fn symmetric(rng: &mut ChaCha8Rng) -> Mat<f64> {
        let g = random(rng, N, N);
        &g + g.transpose()
    }

    /// A random plant with 3 states, 2 disturbances, 1 control, 2 errors, 1 measurement.
    fn plant(rng: &mut ChaCha8Rng) -> Partition {
        let mut d = random(rng, 3, 3);
        d[(2, 2)] = 0.0;
        let g = StateSpace::new(random(rng, N, N), random(rng, N, 3), random(rng, 3, N), d).unwrap();
        Partition::of(&g, 1, 1).unwrap()
    }

    /// Lower Cholesky factor, computed here.
    fn chol(m: &Mat<f64>) -> Mat<f64> {
        m.as_ref().llt(Side::Lower).unwrap().L().to_owned()
    }

    fn inv(m: &Mat<f64>) -> Mat<f64> {
        lti::linalg::inverse("test", m.as_ref()).unwrap()
    }

    /// Writes a symmetric matrix into x at `offset` by the layout of [`crate::sdp::SymVar`].
    fn place(x: &mut [f64], offset: usize, m: &Mat<f64>) {
        for j in 0..N {
            for i in 0..=j {
                x[offset + j * (j + 1) / 2 + i] = m[(i, j)];
            }
        }
    }

    fn gamma_eye(k: usize) -> Mat<f64> {
        identity(k) * faer::Scale(-GAMMA)
    }

    /// [A R + R Aᵀ, R C1ᵀ, B1; C1 R, −γI, D11; B1ᵀ, D11ᵀ, −γI].
    fn r_matrix(p: &Partition, r: &Mat<f64>) -> Mat<f64> {
        let ar = &p.a * r + r * p.a.transpose();
        let rc = r * p.c1.transpose();
        lti::linalg::vcat(&[
            lti::linalg::hcat(&[ar.as_ref(), rc.as_ref(), p.b1.as_ref()]).as_ref(),
            lti::linalg::hcat(&[rc.transpose(), gamma_eye(p.nz()).as_ref(), p.d11.as_ref()]).as_ref(),
            lti::linalg::hcat(&[p.b1.transpose(), p.d11.transpose(), gamma_eye(p.nw()).as_ref()]).as_ref(),
        ])
    }

    /// [Aᵀ S + S A, S B1, C1ᵀ; B1ᵀ S, −γI, D11ᵀ; C1, D11, −γI].
    fn s_matrix(p: &Partition, s: &Mat<f64>) -> Mat<f64> {
        let sa = p.a.transpose() * s + s * &p.a;
        let sb = s * &p.b1;
        lti::linalg::vcat(&[
            lti::linalg::hcat(&[sa.as_ref(), sb.as_ref(), p.c1.transpose()]).as_ref(),
            lti::linalg::hcat(&[sb.transpose(), gamma_eye(p.nw()).as_ref(), p.d11.transpose()]).as_ref(),
            lti::linalg::hcat(&[p.c1.as_ref(), p.d11.as_ref(), gamma_eye(p.nz()).as_ref()]).as_ref(),
        ])
    }

    fn assert_close(a: &Mat<f64>, b: &Mat<f64>, what: &str) {
        assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "{what}: shapes");
        let scale = lti::linalg::norm_fro(b.as_ref()).max(1.0);
        let diff = lti::linalg::norm_fro((a - b).as_ref());
        assert!(
            diff <= 1e-10 * scale,
            "{what}: ‖difference‖ = {diff:.3e} against {scale:.3e}"
        );
    }

    #[test]
    fn recentred_lmis_are_the_plants_lmis_under_the_congruence() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..5 {
            let p = plant(&mut rng);
            // Two re-centrings, composed: T = L(R₀) L(R̃₁), T_S likewise.
            let (r0, s0, r1, s1) = (spd(&mut rng), spd(&mut rng), spd(&mut rng), spd(&mut rng));
            let coordinates = Coordinates::identity()
                .recentred(&r0, &s0)
                .and_then(|c| c.recentred(&r1, &s1))
                .unwrap();
            let t_r = chol(&r0) * chol(&r1);
            let t_s = chol(&s0) * chol(&s1);
            let (t_r_inv, t_s_inv) = (inv(&t_r), inv(&t_s));

            let mut problem = Problem::new();
            let vars = Variables {
                r: problem.sym(N),
                s: problem.sym(N),
                gamma: Gamma::Fixed(GAMMA),
                margin: None,
            };
            add_vertex_lmis(&mut problem, 0, &p, &coordinates, &vars).unwrap();
            add_coupling_lmi(&mut problem, N, &coordinates, &vars).unwrap();

            let (r_tilde, s_tilde) = (symmetric(&mut rng), symmetric(&mut rng));
            let mut x = vec![0.0; N * (N + 1)];
            place(&mut x, 0, &r_tilde);
            place(&mut x, N * (N + 1) / 2, &s_tilde);
            let r = &t_r * &r_tilde * t_r.transpose();
            let s = &t_s * &s_tilde * t_s.transpose();
            let (r_back, s_back) = coordinates.original(r_tilde.clone(), s_tilde.clone());
            assert_close(&r_back, &r, "R = T_R R̃ T_Rᵀ");
            assert_close(&s_back, &s, "S = T_S S̃ T_Sᵀ");

            let lmis = problem.lmis();
            // R side: −Wᵀ M_R(R) W, W = diag(T_R⁻ᵀ, I, I) diag(N', I), N' the null space of
            // [B2ᵀ T_R⁻ᵀ D12ᵀ] (the plant's [B2ᵀ D12ᵀ] in the coordinates T_R⁻¹x).
            let b2_d12 = lti::linalg::hcat(&[
                (p.b2.transpose() * t_r_inv.transpose()).as_ref(),
                p.d12.transpose(),
            ]);
            let n_r = null_space(b2_d12.as_ref()).unwrap();
            let w_r = lti::linalg::block_diag(&[t_r_inv.transpose(), identity(p.nz() + p.nw()).as_ref()])
                * lti::linalg::block_diag(&[n_r.as_ref(), identity(p.nw()).as_ref()]);
            let direct_r = (w_r.transpose() * r_matrix(&p, &r) * &w_r) * faer::Scale(-1.0);
            assert_close(&lmis[0].1.value(&x), &direct_r, "R-side LMI");
            // S side: the same with T_S and the null space of [C2 T_S⁻ᵀ D21].
            let c2_d21 = lti::linalg::hcat(&[(&p.c2 * t_s_inv.transpose()).as_ref(), p.d21.as_ref()]);
            let n_s = null_space(c2_d21.as_ref()).unwrap();
            let w_s = lti::linalg::block_diag(&[t_s_inv.transpose(), identity(p.nw() + p.nz()).as_ref()])
                * lti::linalg::block_diag(&[n_s.as_ref(), identity(p.nz()).as_ref()]);
            let direct_s = (w_s.transpose() * s_matrix(&p, &s) * &w_s) * faer::Scale(-1.0);
            assert_close(&lmis[1].1.value(&x), &direct_s, "S-side LMI");
            // Coupling: diag(T_R⁻¹, T_S⁻¹) [R I; I S] diag(T_R⁻ᵀ, T_S⁻ᵀ).
            let eye = identity(N);
            let coupling = lti::linalg::vcat(&[
                lti::linalg::hcat(&[r.as_ref(), eye.as_ref()]).as_ref(),
                lti::linalg::hcat(&[eye.as_ref(), s.as_ref()]).as_ref(),
            ]);
            let d = lti::linalg::block_diag(&[t_r_inv.as_ref(), t_s_inv.as_ref()]);
            assert_close(
                &lmis[2].1.value(&x),
                &(&d * coupling * d.transpose()),
                "coupling LMI",
            );
        }
    }
}
