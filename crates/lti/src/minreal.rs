//! Minimal realisation by orthogonal staircase reduction.
//!
//! A realization `(A, B, C, D)` is minimal when it is both controllable and observable; its
//! order is then the McMillan degree of the transfer matrix `C (sI − A)⁻¹ B + D`.
//! [`minimal_realization`] removes the uncontrollable states and then the unobservable ones,
//! leaving `D` and the transfer matrix unchanged.
//!
//! # Method
//!
//! The controllable part comes from the controllability staircase of Rosenbrock and Van
//! Dooren (the reduction of SLICOT `TB01PD`). With the state split into the rows already
//! reached and the rows `r..n` not yet reached, the block that drives the latter (first `B`,
//! then the sub-diagonal block of `A` created by the previous step) is factored by an SVD
//! `Z = U Σ Vᵀ`; its numerical rank `ρ` counts the singular values above the tolerance. The
//! state transformation `diag(I_r, U)` compresses `Z` into its first `ρ` rows, the rows below
//! are set to zero, and rows `r..r+ρ` join the reached ones. The reduction stops when the
//! driving block has rank zero (or every state is reached); the reached states form the
//! controllable part, whose `A` is block upper Hessenberg with full-row-rank sub-diagonal
//! blocks, and whose `B = [B₁; 0]` has `B₁` of full row rank. The observable part is the same
//! reduction applied to the dual `(Aᵀ, Cᵀ)`, transposed back.
//!
//! Only orthogonal transformations are used: no Jordan form, no matching of poles to zeros.
//!
//! # Numerical aspects
//!
//! Each reduction is backward stable. Its result is the exact controllable (observable) part
//! of a realization orthogonally similar to a perturbed original: the couplings set to zero
//! have Frobenius norm at most `√min(rows, cols)` times the tolerance at each step, and
//! rounding adds errors of order `ε‖[A B]‖`. The rank decisions are made against an absolute
//! tolerance `rel_tol · ‖[A B]‖_F` for the controllability step and `rel_tol · ‖[A; C]‖_F`
//! for the observability step (see [`MinrealOptions`]), so a mode is kept only if its
//! coupling to the inputs (outputs) is distinguishable from rounding at the scale of the
//! whole system. Each step forms the full `U` and costs `O(n³)`; with one state reached per
//! step (a single input) the total is `O(n⁴)`, fine for the moderate orders met here. No
//! balancing is applied: a realization whose states differ by many orders of magnitude in
//! scale should be balanced by a diagonal similarity before the reduction, or weakly coupled
//! but genuine modes may fall below the tolerance.

use faer::MatRef;

use crate::linalg::norm_fro;
use crate::{LtiError, Matrix, StateSpace};

/// Settings of [`minimal_realization`], [`controllable_part`] and [`observable_part`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinrealOptions {
    /// Relative tolerance of the rank decisions, in `[0, 1)`. A singular value of a driving
    /// block counts toward the rank when it exceeds `rel_tol · ‖[A B]‖_F` (controllability) or
    /// `rel_tol · ‖[A; C]‖_F` (observability).
    ///
    /// The default `1e-10` sits between the rounding level, a small multiple of
    /// `ε ≈ 2.2e-16` (too tight: the residue of an interconnection or of a similarity
    /// transformation would survive as spurious states), and `√ε ≈ 1.5e-8`, the default of
    /// MATLAB's `minreal`, which can discard weakly coupled but genuine modes.
    pub rel_tol: f64,
}

impl Default for MinrealOptions {
    fn default() -> Self {
        Self { rel_tol: 1e-10 }
    }
}

/// Result of [`minimal_realization`].
#[derive(Debug, Clone, PartialEq)]
pub struct Minimal {
    /// The minimal realization, with the inputs, outputs and `D` of the original.
    pub sys: StateSpace,
    /// States removed as uncontrollable (the first reduction; a mode that is both
    /// uncontrollable and unobservable is counted here).
    pub removed_uncontrollable: usize,
    /// States removed as unobservable from the controllable part (the second reduction).
    pub removed_unobservable: usize,
}

/// A minimal realization of `sys`: its controllable part, then the observable part of that.
///
/// For an orthogonal `Q` built from the two staircases, the result is the leading diagonal
/// block of `QᵀAQ` with the matching rows of `QᵀB` and columns of `CQ`, and `D` itself; its
/// transfer matrix equals that of `sys` up to the discarded couplings (see the
/// [module documentation](self)). A static gain is returned unchanged; with no inputs (no
/// outputs) every state is uncontrollable (unobservable) and the result has no states.
///
/// # Errors
///
/// [`LtiError::InvalidOption`] when `options.rel_tol` is not in `[0, 1)`, and
/// [`LtiError::NoConvergence`] if an SVD fails.
pub fn minimal_realization(sys: &StateSpace, options: MinrealOptions) -> Result<Minimal, LtiError> {
    let controllable = controllable_part(sys, options)?;
    let minimal = observable_part(&controllable, options)?;
    Ok(Minimal {
        removed_uncontrollable: sys.nstates() - controllable.nstates(),
        removed_unobservable: controllable.nstates() - minimal.nstates(),
        sys: minimal,
    })
}

/// The controllable part of `sys` by the controllability staircase.
///
/// The result `(A₁₁, B₁, C₁, D)` is in staircase form: `A₁₁` is block upper Hessenberg with
/// sub-diagonal blocks of full row rank and `B₁ = [B₁₁; 0]` with `B₁₁` of full row rank.
/// Ranks are decided against `options.rel_tol · ‖[A B]‖_F`.
///
/// # Errors
///
/// [`LtiError::InvalidOption`] when `options.rel_tol` is not in `[0, 1)`, and
/// [`LtiError::NoConvergence`] if an SVD fails.
pub fn controllable_part(sys: &StateSpace, options: MinrealOptions) -> Result<StateSpace, LtiError> {
    let tol = tolerance(
        options,
        norm_fro(sys.a().as_ref()).hypot(norm_fro(sys.b().as_ref())),
    )?;
    let (a, b, c) = staircase(sys.a().as_ref(), sys.b().as_ref(), sys.c().as_ref(), tol)?;
    StateSpace::new(a, b, c, sys.d().clone())
}

/// The observable part of `sys`: the controllability staircase of the dual `(Aᵀ, Cᵀ, Bᵀ)`,
/// transposed back.
///
/// `A` of the result is block lower Hessenberg with super-diagonal blocks of full column rank
/// and `C = [C₁₁ 0]` with `C₁₁` of full column rank. Ranks are decided against
/// `options.rel_tol · ‖[A; C]‖_F`.
///
/// # Errors
///
/// [`LtiError::InvalidOption`] when `options.rel_tol` is not in `[0, 1)`, and
/// [`LtiError::NoConvergence`] if an SVD fails.
pub fn observable_part(sys: &StateSpace, options: MinrealOptions) -> Result<StateSpace, LtiError> {
    let tol = tolerance(
        options,
        norm_fro(sys.a().as_ref()).hypot(norm_fro(sys.c().as_ref())),
    )?;
    let (at, ct, bt) = staircase(sys.a().transpose(), sys.c().transpose(), sys.b().transpose(), tol)?;
    StateSpace::new(
        at.transpose().to_owned(),
        bt.transpose().to_owned(),
        ct.transpose().to_owned(),
        sys.d().clone(),
    )
}

/// The absolute rank tolerance `rel_tol · scale`, after checking `rel_tol ∈ [0, 1)`.
fn tolerance(options: MinrealOptions, scale: f64) -> Result<f64, LtiError> {
    let rel_tol = options.rel_tol;
    if !(0.0..1.0).contains(&rel_tol) {
        return Err(LtiError::InvalidOption {
            option: "rel_tol",
            value: rel_tol,
            range: "[0, 1)",
        });
    }
    Ok(rel_tol * scale)
}

/// Controllability staircase of `(A, B)`; returns the controllable part `(A₁₁, B₁, C₁)`.
fn staircase(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    tol: f64,
) -> Result<(Matrix, Matrix, Matrix), LtiError> {
    let (n, m) = (a.nrows(), b.ncols());
    // Working copy of [A B] and of C, transformed in place.
    let mut ab = Matrix::from_fn(n, n + m, |i, j| if j < n { a[(i, j)] } else { b[(i, j - n)] });
    let mut c = c.to_owned();
    // Rows `reached..n` are not yet reached; columns `drive..drive + width` of [A B] hold the
    // block that drives them (first B, then the block created by the previous step).
    let (mut reached, mut drive, mut width) = (0, n, m);
    while reached < n && width > 0 {
        let rest = n - reached;
        let svd = ab
            .as_ref()
            .submatrix(reached, drive, rest, width)
            .svd()
            .map_err(|_| LtiError::NoConvergence {
                routine: "SVD (controllability staircase)",
            })?;
        let rank = svd.S().column_vector().iter().take_while(|&&s| s > tol).count();
        if rank == 0 {
            break;
        }
        let u = svd.U();
        let rows = u.transpose() * ab.as_ref().subrows(reached, rest);
        ab.as_mut().subrows_mut(reached, rest).copy_from(&rows);
        let cols = ab.as_ref().submatrix(0, reached, n, rest) * u;
        ab.as_mut().submatrix_mut(0, reached, n, rest).copy_from(&cols);
        let c_cols = c.as_ref().subcols(reached, rest) * u;
        c.as_mut().subcols_mut(reached, rest).copy_from(&c_cols);
        ab.as_mut()
            .submatrix_mut(reached + rank, drive, rest - rank, width)
            .fill(0.0);
        (drive, width) = (reached, rank);
        reached += rank;
    }
    Ok((
        ab.as_ref().submatrix(0, 0, reached, reached).to_owned(),
        ab.as_ref().submatrix(0, n, reached, m).to_owned(),
        c.as_ref().subcols(0, reached).to_owned(),
    ))
}
