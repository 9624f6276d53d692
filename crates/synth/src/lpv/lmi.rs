//! The polytopic H∞ LMIs of Gahinet & Apkarian (1994) and Apkarian, Gahinet & Becker (1995),
//! as `hinfgs` solves them: common R, S; at each vertex the two LMIs projected on the null
//! spaces of `[B2ᵀ D12ᵀ]` and `[C2 D21]`; and `[R I; I S] ⪰ 0` (2^(l+1) + 1 LMIs).

use faer::{Mat, MatRef, Side};
use lti::interconnect::Partition;

use super::LpvError;
use crate::sdp::{Affine, Problem, ScalarVar, SdpError, SymVar};

/// An orthonormal basis of the null space of `m` (columns), from its SVD; singular values
/// below `1e-10 σ_max` count as zero.
pub fn null_space(m: MatRef<'_, f64>) -> Result<Mat<f64>, LpvError> {
    let (rows, cols) = (m.nrows(), m.ncols());
    let svd = m.svd().map_err(|_| LpvError::Numerical {
        what: "SVD for a null space did not converge".into(),
    })?;
    let s = svd.S();
    let k = rows.min(cols);
    let max = (0..k).map(|i| s[i]).fold(0.0_f64, f64::max);
    let rank = (0..k).filter(|&i| s[i] > 1e-10 * max).count();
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

fn sdp(e: SdpError) -> LpvError {
    LpvError::Sdp(e.to_string())
}

/// −(Nᵀ M N) − t I ⪰ 0 for a symmetric expression M ≺ 0 wanted.
fn negative_lmi(
    problem: &mut Problem,
    name: String,
    projector: &Mat<f64>,
    m: &Affine,
    margin: Option<ScalarVar>,
) -> Result<(), LpvError> {
    let projected = m
        .left(&transpose(projector))
        .and_then(|x| x.right(projector))
        .map_err(sdp)?;
    let dim = projected.shape().0;
    let mut f = projected.scale(-1.0);
    if let Some(t) = margin {
        f = f
            .add(&Affine::scalar(t, identity(dim)).scale(-1.0))
            .map_err(sdp)?;
    }
    problem.lmi(name, f).map_err(sdp)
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
    let ar = r.left(&p.a).map_err(sdp)?.herm().map_err(sdp)?;
    let rc = r.right(&transpose(&p.c1)).map_err(sdp)?;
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
    ])
    .map_err(sdp)?;
    let b2_d12 = lti::linalg::hcat(&[p.b2.transpose(), p.d12.transpose()]);
    let n_r = null_space(b2_d12.as_ref())?;
    let proj_r = lti::linalg::block_diag(&[n_r.as_ref(), identity(nw).as_ref()]);
    negative_lmi(problem, format!("vertex {vertex}: R"), &proj_r, &m_r, v.margin)?;

    // S side: [Aᵀ S + S A, S B1, C1ᵀ; B1ᵀ S, −γI, D11ᵀ; C1, D11, −γI], projected on
    // diag(N_S, I) with N_S a basis of null([C2 D21]).
    let p = &coordinates.s_side(plant);
    let sa = s.right(&p.a).map_err(sdp)?.herm().map_err(sdp)?;
    let sb = s.right(&p.b1).map_err(sdp)?;
    let m_s = Affine::block(&[
        vec![sa, sb.clone(), cst(&transpose(&p.c1))],
        vec![
            sb.transpose(),
            v.gamma.times_identity(nw).scale(-1.0),
            cst(&transpose(&p.d11)),
        ],
        vec![cst(&p.c1), cst(&p.d11), v.gamma.times_identity(nz).scale(-1.0)],
    ])
    .map_err(sdp)?;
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
    ])
    .map_err(sdp)?;
    if let Some(t) = v.margin {
        f = f
            .add(&Affine::scalar(t, identity(2 * n)).scale(-1.0))
            .map_err(sdp)?;
    }
    problem.lmi("[R I; I S]", f).map_err(sdp)
}

/// Adds `bound·I − X ⪰ 0`, the bound on the variables that keeps the problem bounded
/// (`hinfgs` bounds R and S too).
pub fn add_bound(problem: &mut Problem, name: &str, x: SymVar, bound: f64) -> Result<(), LpvError> {
    let f = Affine::identity(x.dim(), bound)
        .add(&Affine::sym(x).scale(-1.0))
        .map_err(sdp)?;
    problem.lmi(format!("{name} ⪯ {bound:e} I"), f).map_err(sdp)
}
