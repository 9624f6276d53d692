//! Interconnections of realizations: series, parallel, feedback, block diagonal and the
//! lower linear fractional transformation `P ⋆ K`.

use faer::MatRef;

use crate::linalg::{block_diag, eye, hcat, solve, vcat};
use crate::{LtiError, Matrix, StateSpace};

fn incompatible(what: String) -> LtiError {
    LtiError::Incompatible { what }
}

/// Series connection `u → first → second → y`, i.e. the transfer `second · first`.
/// The state is `[x_first; x_second]`.
pub fn series(first: &StateSpace, second: &StateSpace) -> Result<StateSpace, LtiError> {
    if first.noutputs() != second.ninputs() {
        return Err(incompatible(format!(
            "series: first system has {} outputs, second has {} inputs",
            first.noutputs(),
            second.ninputs()
        )));
    }
    let (a1, b1, c1, d1) = (first.a(), first.b(), first.c(), first.d());
    let (a2, b2, c2, d2) = (second.a(), second.b(), second.c(), second.d());
    let z12 = Matrix::zeros(a1.nrows(), a2.ncols());
    let a = vcat(&[
        hcat(&[a1.as_ref(), z12.as_ref()]).as_ref(),
        hcat(&[(b2 * c1).as_ref(), a2.as_ref()]).as_ref(),
    ]);
    let b = vcat(&[b1.as_ref(), (b2 * d1).as_ref()]);
    let c = hcat(&[(d2 * c1).as_ref(), c2.as_ref()]);
    StateSpace::new(a, b, c, d2 * d1)
}

/// Parallel connection `y = G₁ u + G₂ u`. The state is `[x₁; x₂]`.
pub fn parallel(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace, LtiError> {
    if g1.ninputs() != g2.ninputs() || g1.noutputs() != g2.noutputs() {
        return Err(incompatible(format!(
            "parallel: systems are {}×{} and {}×{}",
            g1.noutputs(),
            g1.ninputs(),
            g2.noutputs(),
            g2.ninputs()
        )));
    }
    StateSpace::new(
        block_diag(&[g1.a().as_ref(), g2.a().as_ref()]),
        vcat(&[g1.b().as_ref(), g2.b().as_ref()]),
        hcat(&[g1.c().as_ref(), g2.c().as_ref()]),
        g1.d() + g2.d(),
    )
}

/// Block-diagonal append: inputs `[u₁; u₂]`, outputs `[y₁; y₂]`, state `[x₁; x₂]`.
pub fn append(g1: &StateSpace, g2: &StateSpace) -> Result<StateSpace, LtiError> {
    StateSpace::new(
        block_diag(&[g1.a().as_ref(), g2.a().as_ref()]),
        block_diag(&[g1.b().as_ref(), g2.b().as_ref()]),
        block_diag(&[g1.c().as_ref(), g2.c().as_ref()]),
        block_diag(&[g1.d().as_ref(), g2.d().as_ref()]),
    )
}

/// Negative feedback `y = G (r − H y)`: the closed loop from `r` to `y`.
/// The state is `[x_G; x_H]`.
pub fn feedback(g: &StateSpace, h: &StateSpace) -> Result<StateSpace, LtiError> {
    if g.noutputs() != h.ninputs() || h.noutputs() != g.ninputs() {
        return Err(incompatible(format!(
            "feedback: G is {}×{}, H is {}×{}",
            g.noutputs(),
            g.ninputs(),
            h.noutputs(),
            h.ninputs()
        )));
    }
    // Loop: u = r − H y, y = C_g x_g + D_g u, H: x_h' = A_h x_h + B_h y, v = C_h x_h + D_h y.
    // (I + D_g D_h) y = C_g x_g − D_g C_h x_h + D_g r.
    let p = g.noutputs();
    let e = eye(p) + g.d() * h.d();
    let rhs = hcat(&[g.c().as_ref(), (-(g.d() * h.c())).as_ref(), g.d().as_ref()]);
    let y_map = solve("D_G D_H (feedback)", e.as_ref(), rhs.as_ref())?;
    let (ng, nh, m) = (g.nstates(), h.nstates(), g.ninputs());
    let y_x = y_map.as_ref().subcols(0, ng + nh).to_owned();
    let y_r = y_map.as_ref().subcols(ng + nh, m).to_owned();
    // u = r − C_h x_h − D_h y
    let u_x = hcat(&[Matrix::zeros(m, ng).as_ref(), (-h.c()).as_ref()]) - h.d() * &y_x;
    let u_r = eye(m) - h.d() * &y_r;
    let a = vcat(&[
        (hcat(&[g.a().as_ref(), Matrix::zeros(ng, nh).as_ref()]) + g.b() * &u_x).as_ref(),
        (hcat(&[Matrix::zeros(nh, ng).as_ref(), h.a().as_ref()]) + h.b() * &y_x).as_ref(),
    ]);
    let b = vcat(&[(g.b() * &u_r).as_ref(), (h.b() * &y_r).as_ref()]);
    StateSpace::new(a, b, y_x, y_r)
}

/// The four blocks of a partitioned generalized plant in the `hinfsyn(P, nmeas, ncon)`
/// convention: the last `ncon` inputs are controls, the last `nmeas` outputs measurements.
#[derive(Debug, Clone)]
pub struct Partition {
    /// `A`.
    pub a: Matrix,
    /// `B1` (exogenous inputs).
    pub b1: Matrix,
    /// `B2` (controls).
    pub b2: Matrix,
    /// `C1` (performance outputs).
    pub c1: Matrix,
    /// `C2` (measurements).
    pub c2: Matrix,
    /// `D11`.
    pub d11: Matrix,
    /// `D12`.
    pub d12: Matrix,
    /// `D21`.
    pub d21: Matrix,
    /// `D22`.
    pub d22: Matrix,
}

impl Partition {
    /// Splits `P` with `nmeas` measurements and `ncon` controls.
    pub fn of(p: &StateSpace, nmeas: usize, ncon: usize) -> Result<Self, LtiError> {
        if ncon == 0 || nmeas == 0 || ncon > p.ninputs() || nmeas > p.noutputs() {
            return Err(incompatible(format!(
                "partition: plant has {} inputs and {} outputs; ncon = {ncon} and nmeas = {nmeas} must be at least 1 and at most those sizes",
                p.ninputs(),
                p.noutputs()
            )));
        }
        let nw = p.ninputs() - ncon;
        let nz = p.noutputs() - nmeas;
        let sub = |m: &Matrix, r0: usize, nr: usize, c0: usize, nc: usize| -> Matrix {
            m.as_ref().submatrix(r0, c0, nr, nc).to_owned()
        };
        let n = p.nstates();
        Ok(Self {
            a: p.a().clone(),
            b1: sub(p.b(), 0, n, 0, nw),
            b2: sub(p.b(), 0, n, nw, ncon),
            c1: sub(p.c(), 0, nz, 0, n),
            c2: sub(p.c(), nz, nmeas, 0, n),
            d11: sub(p.d(), 0, nz, 0, nw),
            d12: sub(p.d(), 0, nz, nw, ncon),
            d21: sub(p.d(), nz, nmeas, 0, nw),
            d22: sub(p.d(), nz, nmeas, nw, ncon),
        })
    }

    /// Reassembles the plant `[[A, B1, B2], [C1, D11, D12], [C2, D21, D22]]`.
    pub fn to_state_space(&self) -> Result<StateSpace, LtiError> {
        StateSpace::new(
            self.a.clone(),
            hcat(&[self.b1.as_ref(), self.b2.as_ref()]),
            vcat(&[self.c1.as_ref(), self.c2.as_ref()]),
            vcat(&[
                hcat(&[self.d11.as_ref(), self.d12.as_ref()]).as_ref(),
                hcat(&[self.d21.as_ref(), self.d22.as_ref()]).as_ref(),
            ]),
        )
    }

    /// Number of exogenous inputs.
    pub fn nw(&self) -> usize {
        self.b1.ncols()
    }
    /// Number of performance outputs.
    pub fn nz(&self) -> usize {
        self.c1.nrows()
    }
}

/// Lower LFT `P ⋆ K`: the closed loop from `w` to `z` when `u = K y`.
///
/// The closed-loop state is `[x_P; x_K]`. Fails when `I − D22 D_K` is singular.
pub fn lft_lower(p: &StateSpace, k: &StateSpace, nmeas: usize, ncon: usize) -> Result<StateSpace, LtiError> {
    let pp = Partition::of(p, nmeas, ncon)?;
    if k.ninputs() != nmeas || k.noutputs() != ncon {
        return Err(incompatible(format!(
            "lft: controller is {}×{} but the plant has {nmeas} measurements and {ncon} controls",
            k.noutputs(),
            k.ninputs()
        )));
    }
    lft_parts(
        &pp,
        k.a().as_ref(),
        k.b().as_ref(),
        k.c().as_ref(),
        k.d().as_ref(),
    )
}

fn lft_parts(
    p: &Partition,
    ak: MatRef<'_, f64>,
    bk: MatRef<'_, f64>,
    ck: MatRef<'_, f64>,
    dk: MatRef<'_, f64>,
) -> Result<StateSpace, LtiError> {
    let nmeas = p.c2.nrows();
    let ncon = p.b2.ncols();
    // M = (I − D22 DK)⁻¹, N = I + DK M D22 = (I − DK D22)⁻¹.
    let m = solve("D22 DK", (eye(nmeas) - &p.d22 * dk).as_ref(), eye(nmeas).as_ref())?;
    let nmat = eye(ncon) + dk * &m * &p.d22;
    let acl = vcat(&[
        hcat(&[
            (&p.a + &p.b2 * dk * &m * &p.c2).as_ref(),
            (&p.b2 * &nmat * ck).as_ref(),
        ])
        .as_ref(),
        hcat(&[(bk * &m * &p.c2).as_ref(), (ak + bk * &m * &p.d22 * ck).as_ref()]).as_ref(),
    ]);
    let bcl = vcat(&[
        (&p.b1 + &p.b2 * dk * &m * &p.d21).as_ref(),
        (bk * &m * &p.d21).as_ref(),
    ]);
    let ccl = hcat(&[
        (&p.c1 + &p.d12 * dk * &m * &p.c2).as_ref(),
        (&p.d12 * &nmat * ck).as_ref(),
    ]);
    let dcl = &p.d11 + &p.d12 * dk * &m * &p.d21;
    StateSpace::new(acl, bcl, ccl, dcl)
}
