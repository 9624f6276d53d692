//! The vertex controllers from R and S: the common closed-loop Lyapunov matrix X_cl, then at
//! each vertex the controller Ω = [A_K B_K; C_K D_K] that satisfies the bounded-real LMI
//! with that X_cl (Gahinet & Apkarian 1994, Section 4).
//!
//! Because X_cl is the same at every vertex and B2, C2, D12, D21 do not vary, the closed loop
//! of any convex combination of vertex plants with the same combination of vertex
//! controllers satisfies the bounded-real LMI with X_cl too (it is affine in the
//! combination): quadratic H∞ performance γ over the whole polytope.

use faer::Mat;
use lti::StateSpace;
use lti::interconnect::Partition;

use super::LpvError;
use super::central::ChangedVariableLmi;
use super::lmi::identity;
use crate::sdp::{Affine, LmiMargin, Problem, SdpSettings};

/// The common closed-loop Lyapunov matrix and the factors it is built from.
#[derive(Debug, Clone)]
pub struct Lyapunov {
    /// X_cl = [S N; Nᵀ Z] (2n×2n), with X_cl⁻¹ = [R M; Mᵀ ·].
    pub x_cl: Mat<f64>,
    /// M.
    pub m: Mat<f64>,
    /// N.
    pub n: Mat<f64>,
}

/// The fixed margin of the second, norm-minimising controller problem, relative to the best
/// margin of the first.
const NORM_STEP_MARGIN: f64 = 0.5;

/// The second problem's answer is taken when its LMI's smallest eigenvalue stays above
/// −this × the best margin (solver inaccuracy); otherwise the first problem's answer is.
const NORM_STEP_LOSS: f64 = 0.25;

/// σ_min(I − S R) below this times max(1, σ_max) counts as singular.
const COUPLING_SINGULAR_TOL: f64 = 1e-14;

/// X_cl from R and S, with M Nᵀ = I − R S. The factors are balanced from the SVD
/// I − S R = U Σ Vᵀ: N = U Σ^½, M = V Σ^½, so that neither is much larger than the other;
/// then Z = −Nᵀ R M⁻ᵀ.
pub fn closed_loop_lyapunov(r: &Mat<f64>, s: &Mat<f64>) -> Result<Lyapunov, LpvError> {
    let n = r.nrows();
    let i_sr = identity(n) - s * r;
    let svd = i_sr.svd().map_err(|_| LpvError::Svd { of: "I − S R" })?;
    let sigma: Vec<f64> = (0..n).map(|i| svd.S()[i]).collect();
    if let Some(&smallest) = sigma.last()
        && !(smallest > COUPLING_SINGULAR_TOL * sigma[0].max(1.0))
    {
        return Err(LpvError::CouplingSingular { sigma_min: smallest });
    }
    let u = svd.U();
    let v = svd.V();
    let nn = Mat::from_fn(n, n, |i, j| u[(i, j)] * sigma[j].sqrt());
    let mm = Mat::from_fn(n, n, |i, j| v[(i, j)] * sigma[j].sqrt());
    // M⁻ᵀ = V Σ^{-½}
    let m_inv_t = Mat::from_fn(n, n, |i, j| v[(i, j)] / sigma[j].sqrt());
    let z = (nn.transpose() * r * &m_inv_t) * faer::Scale(-1.0);
    let mut x = Mat::zeros(2 * n, 2 * n);
    x.as_mut().submatrix_mut(0, 0, n, n).copy_from(s);
    x.as_mut().submatrix_mut(0, n, n, n).copy_from(&nn);
    x.as_mut().submatrix_mut(n, 0, n, n).copy_from(nn.transpose());
    x.as_mut().submatrix_mut(n, n, n, n).copy_from(&z);
    Ok(Lyapunov {
        x_cl: lti::linalg::symmetric_part(x.as_ref()),
        m: mm,
        n: nn,
    })
}

/// The closed-loop data of a plant with a controller of order k as affine functions of
/// Ω = [A_K B_K; C_K D_K] (D22 = 0).
struct ClosedLoop {
    a: Affine,
    b: Affine,
    c: Affine,
    d: Affine,
}

fn closed_loop(p: &Partition, omega: &Affine, k: usize) -> Result<ClosedLoop, LpvError> {
    let n = p.a.nrows();
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let (nw, nz) = (p.nw(), p.nz());
    let place = |rows: usize, cols: usize, blocks: &[(usize, usize, &Mat<f64>)]| {
        let mut m = Mat::zeros(rows, cols);
        for (r0, c0, b) in blocks {
            m.as_mut()
                .submatrix_mut(*r0, *c0, b.nrows(), b.ncols())
                .copy_from(*b);
        }
        m
    };
    let eye_k = identity(k);
    let a0 = place(n + k, n + k, &[(0, 0, &p.a)]);
    let b0 = place(n + k, nw, &[(0, 0, &p.b1)]);
    let c0 = place(nz, n + k, &[(0, 0, &p.c1)]);
    let b_t = place(n + k, k + ncon, &[(0, k, &p.b2), (n, 0, &eye_k)]);
    let c_t = place(k + nmeas, n + k, &[(0, n, &eye_k), (k, 0, &p.c2)]);
    let d12_t = place(nz, k + ncon, &[(0, k, &p.d12)]);
    let d21_t = place(k + nmeas, nw, &[(k, 0, &p.d21)]);
    let term = |l: &Mat<f64>, r: &Mat<f64>| omega.left(l).and_then(|x| x.right(r));
    let plus = |c: &Mat<f64>, x: Affine| Affine::constant(c.clone()).add(&x);
    Ok(ClosedLoop {
        a: plus(&a0, term(&b_t, &c_t)?)?,
        b: plus(&b0, term(&b_t, &d21_t)?)?,
        c: plus(&c0, term(&d12_t, &c_t)?)?,
        d: plus(&p.d11, term(&d12_t, &d21_t)?)?,
    })
}

/// The bounded-real matrix [A_clᵀX + X A_cl, X B_cl, C_clᵀ; B_clᵀX, −γI, D_clᵀ; C_cl, D_cl, −γI]
/// (negative definite ⇔ stable with ‖T_zw‖∞ < γ and X the Lyapunov certificate).
fn bounded_real_matrix(
    cl: &ClosedLoop,
    x: &Mat<f64>,
    gamma: f64,
    nw: usize,
    nz: usize,
) -> Result<Affine, LpvError> {
    let xa = cl.a.left(x)?;
    let xb = cl.b.left(x)?;
    Ok(Affine::block(&[
        vec![xa.herm()?, xb.clone(), cl.c.transpose()],
        vec![xb.transpose(), Affine::identity(nw, -gamma), cl.d.transpose()],
        vec![cl.c.clone(), cl.d.clone(), Affine::identity(nz, -gamma)],
    ])?)
}

/// One vertex controller and how it was found.
#[derive(Debug, Clone)]
pub struct VertexController {
    /// The controller (normalised, scaled coordinates of the plant it was built for).
    pub controller: StateSpace,
}

/// The controller of one vertex, through the linearising change of variables of Scherer,
/// Gahinet & Chilali (1997) at fixed R, S: with Π = [R I; Mᵀ 0], the congruence
/// diag(Π, I, I) turns the bounded-real LMI with X_cl into an LMI in
/// Â = N A_K Mᵀ + N B_K C2 R + S B2 C_K Mᵀ + S (A + B2 D_K C2) R, B̂ = N B_K + S B2 D_K,
/// Ĉ = C_K Mᵀ + D_K C2 R, D̂ = D_K:
///
/// ```text
/// [ AR + RAᵀ + B2Ĉ + (·)ᵀ   Âᵀ + A + B2D̂C2          B1 + B2D̂D21   (C1R + D12Ĉ)ᵀ      ]
/// [ ·                      AᵀS + SA + B̂C2 + (·)ᵀ   SB1 + B̂D21    (C1 + D12D̂C2)ᵀ     ]  ≺ 0,
/// [ ·                      ·                       −γI           (D11 + D12D̂D21)ᵀ   ]
/// [ ·                      ·                       ·             −γI                ]
/// ```
///
/// whose data are R and S themselves rather than X_cl. Its central solution in closed form
/// ([`super::central`]) is taken when it holds; otherwise (double precision fails it) two
/// SDPs give Ω: first the largest margin t with which the LMI holds (the new variables
/// bounded by `bound` in spectral norm), then the smallest such norm at half that margin.
/// Ω = [A_K B_K; C_K D_K] is recovered by inverting the change.
pub fn vertex_controller(
    p: &Partition,
    r: &Mat<f64>,
    s: &Mat<f64>,
    lyapunov: &Lyapunov,
    gamma: f64,
    bound: f64,
    settings: &SdpSettings,
) -> Result<VertexController, LpvError> {
    let n = p.a.nrows();
    let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
    let (nw, nz) = (p.nw(), p.nz());
    let t_ = |m: &Mat<f64>| m.transpose().to_owned();
    let cst = |m: Mat<f64>| Affine::constant(m);
    let build = |fixed_margin: Option<f64>| -> Result<(Problem, crate::sdp::MatVar, crate::sdp::ScalarVar), LpvError> {
        let mut problem = Problem::new();
        let hat = problem.mat(n + ncon, n + nmeas);
        let t = problem.scalar();
        let h = Affine::mat(hat);
        let pick = |r0: usize, c0: usize, rows: usize, cols: usize| -> Result<Affine, LpvError> {
            let left = Mat::from_fn(rows, n + ncon, |i, j| if j == r0 + i { 1.0 } else { 0.0 });
            let right = Mat::from_fn(n + nmeas, cols, |i, j| if i == c0 + j { 1.0 } else { 0.0 });
            Ok(h.left(&left)?.right(&right)?)
        };
        let a_hat = pick(0, 0, n, n)?;
        let b_hat = pick(0, n, n, nmeas)?;
        let c_hat = pick(n, 0, ncon, n)?;
        let d_hat = pick(n, n, ncon, nmeas)?;
        let plus = |c: Mat<f64>, x: Affine| cst(c).add(&x);
        let b2c = c_hat.left(&p.b2)?;
        let b11 = plus(&p.a * r, b2c)?.herm()?;
        let b12 = plus(p.a.clone(), d_hat.left(&p.b2).and_then(|x| x.right(&p.c2))?)?
            .add(&a_hat.transpose())
            ?;
        let b13 = plus(p.b1.clone(), d_hat.left(&p.b2).and_then(|x| x.right(&p.d21))?)?;
        let b14 = plus(&p.c1 * r, c_hat.left(&p.d12)?)?.transpose();
        let b22 = plus(s * &p.a, b_hat.right(&p.c2)?)?.herm()?;
        let b23 = plus(s * &p.b1, b_hat.right(&p.d21)?)?;
        let b24 = plus(p.c1.clone(), d_hat.left(&p.d12).and_then(|x| x.right(&p.c2))?)?.transpose();
        let b34 = plus(p.d11.clone(), d_hat.left(&p.d12).and_then(|x| x.right(&p.d21))?)?.transpose();
        let m = Affine::block(&[
            vec![b11, b12.clone(), b13.clone(), b14.clone()],
            vec![b12.transpose(), b22, b23.clone(), b24.clone()],
            vec![b13.transpose(), b23.transpose(), Affine::identity(nw, -gamma), b34.clone()],
            vec![b14.transpose(), b24.transpose(), b34.transpose(), Affine::identity(nz, -gamma)],
        ])
        ?;
        let dim = m.shape().0;
        let margin = match fixed_margin {
            Some(value) => Affine::identity(dim, value),
            None => Affine::scalar(t, identity(dim)),
        };
        let f = m.scale(-1.0).add(&margin.scale(-1.0))?;
        problem.lmi("bounded-real lemma (changed variables)", f)?;
        let (rows, cols) = (n + ncon, n + nmeas);
        let size = |k: usize| match fixed_margin {
            Some(_) => Affine::scalar(t, identity(k)),
            None => Affine::identity(k, bound),
        };
        let norm = Affine::block(&[vec![size(rows), h.clone()], vec![h.transpose(), size(cols)]])?;
        problem.lmi("‖[Â B̂; Ĉ D̂]‖₂ bound", norm)?;
        Ok((problem, hat, t))
    };

    let central = ChangedVariableLmi::new(p, r, s, gamma);
    let h = match central.central()? {
        Some(omega) if central.margin(&omega)? > 0.0 => omega,
        _ => {
            let (mut margin_problem, _, t) = build(None)?;
            margin_problem.minimize_scalar(t, -1.0);
            margin_problem.upper_bound(t, gamma);
            let first = margin_problem.solve(settings)?;
            // The certificate judges the controller; what counts here is the LMI's actual smallest
            // eigenvalue at the returned point, whatever the solver's accuracy flag.
            let best = first.scalar(t);
            let actual = first.report.lmis[0].min_eigenvalue + best;
            if !(actual > 0.0) {
                return Err(LpvError::NoVertexController {
                    margin: actual,
                    status: first.report.status,
                });
            }
            let (mut norm_problem, hat, size) = build(Some(NORM_STEP_MARGIN * actual))?;
            norm_problem.minimize_scalar(size, 1.0);
            let second = norm_problem.solve(settings)?;
            let chosen = if second.report.lmis[0].min_eigenvalue > -NORM_STEP_LOSS * actual {
                &second
            } else {
                &first
            };
            chosen.mat(hat)
        }
    };
    let a_hat = h.as_ref().submatrix(0, 0, n, n).to_owned();
    let b_hat = h.as_ref().submatrix(0, n, n, nmeas).to_owned();
    let c_hat = h.as_ref().submatrix(n, 0, ncon, n).to_owned();
    let dk = h.as_ref().submatrix(n, n, ncon, nmeas).to_owned();
    // Invert the change of variables.
    let solve = |name: &'static str, a: &Mat<f64>, b: &Mat<f64>| {
        lti::linalg::solve(name, a.as_ref(), b.as_ref()).map_err(|source| LpvError::Linalg {
            what: "inverting the change of variables",
            source,
        })
    };
    let mt = t_(&lyapunov.m);
    // C_K Mᵀ = Ĉ − D_K C2 R  ⇒  C_K = ((M)⁻¹ (Ĉ − D_K C2 R)ᵀ)ᵀ
    let ck = t_(&solve("M", &lyapunov.m, &t_(&(&c_hat - &dk * &p.c2 * r)))?);
    let bk = solve("N", &lyapunov.n, &(&b_hat - s * &p.b2 * &dk))?;
    let rest =
        &a_hat - &lyapunov.n * &bk * &p.c2 * r - s * &p.b2 * &ck * &mt - s * (&p.a + &p.b2 * &dk * &p.c2) * r;
    let ak_mt = solve("N", &lyapunov.n, &rest)?;
    let ak = t_(&solve("M", &lyapunov.m, &t_(&ak_mt))?);
    let controller = StateSpace::new(ak, bk, ck, dk).map_err(|source| LpvError::Linalg {
        what: "the vertex controller's realization",
        source,
    })?;
    Ok(VertexController { controller })
}

/// λ_max of the bounded-real matrix of the closed loop (plant `p`, controller `k`) with
/// X_cl: negative when X_cl certifies ‖T_zw‖∞ < γ at that vertex. Computed from the
/// realizations directly, not from the SDP's variables.
pub fn bounded_real_margin(
    p: &Partition,
    k: &StateSpace,
    x_cl: &Mat<f64>,
    gamma: f64,
) -> Result<LmiMargin, LpvError> {
    let order = k.nstates();
    let omega = lti::linalg::vcat(&[
        lti::linalg::hcat(&[k.a().as_ref(), k.b().as_ref()]).as_ref(),
        lti::linalg::hcat(&[k.c().as_ref(), k.d().as_ref()]).as_ref(),
    ]);
    let cl = closed_loop(p, &Affine::constant(omega), order)?;
    let m = bounded_real_matrix(&cl, x_cl, gamma, p.nw(), p.nz())?.value(&[]);
    let eig = lti::linalg::symmetric_eigenvalues(m.as_ref()).map_err(|source| LpvError::Linalg {
        what: "eigenvalues of the bounded-real matrix with X_cl",
        source,
    })?;
    let max = eig.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let size = eig.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    Ok(LmiMargin {
        name: "bounded-real lemma with X_cl".into(),
        dim: m.nrows(),
        min_eigenvalue: -max,
        relative_margin: -max / size.max(1.0),
    })
}
