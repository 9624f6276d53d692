//! Discretisation of continuous-time systems at a sample period `T`: Tustin (bilinear) and
//! zero-order hold, and the matrix exponential that ZOH needs.
//!
//! * [`tustin`]: `s = (2/T)(z − 1)/(z + 1)`, so `G_d(e^{jωT}) = G(j (2/T) tan(ωT/2))`. Maps
//!   the open left half plane onto the open unit disc at every `T`; exact for inputs that
//!   are linear between samples, second order for smooth inputs.
//! * [`zoh`]: the exact sampled system for inputs held constant between samples,
//!   `[[A_d, B_d], [0, I]] = exp([[A, B], [0, 0]] T)`.
//! * [`expm`]: scaling and squaring with the degree-13 Padé approximant (Higham 2005).

use faer::MatRef;
use faer::c64;
use thiserror::Error;

use crate::{LtiError, Matrix, StateSpace, linalg};

/// Errors of the discretisation routines.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DiscretizeError {
    /// The sample period is zero, negative or not finite.
    #[error("sample period must be positive and finite, got {dt}")]
    SamplePeriod {
        /// The rejected period (s).
        dt: f64,
    },
    /// A matrix or linear-algebra step failed (for Tustin: `I − A T/2` is singular, i.e.
    /// `A` has the eigenvalue `2/T`).
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// A discrete-time realization `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` with
/// sample period `dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStateSpace {
    a: Matrix,
    b: Matrix,
    c: Matrix,
    d: Matrix,
    dt: f64,
}

impl DiscreteStateSpace {
    /// State matrix `A`.
    pub fn a(&self) -> &Matrix {
        &self.a
    }
    /// Input matrix `B`.
    pub fn b(&self) -> &Matrix {
        &self.b
    }
    /// Output matrix `C`.
    pub fn c(&self) -> &Matrix {
        &self.c
    }
    /// Feedthrough matrix `D`.
    pub fn d(&self) -> &Matrix {
        &self.d
    }
    /// Sample period (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Number of states.
    pub fn nstates(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs.
    pub fn ninputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs.
    pub fn noutputs(&self) -> usize {
        self.c.nrows()
    }

    /// Spectral radius `max |λ(A)|` (0 for a static gain); the system is stable when it is
    /// below 1.
    pub fn spectral_radius(&self) -> Result<f64, LtiError> {
        Ok(linalg::eigenvalues(self.a.as_ref())?
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max))
    }

    /// Transfer matrix `C (zI − A)⁻¹ B + D` at a complex point `z` (not a pole).
    pub fn transfer_at(&self, z: c64) -> Result<faer::Mat<c64>, LtiError> {
        linalg::transfer_at(
            self.a.as_ref(),
            self.b.as_ref(),
            self.c.as_ref(),
            self.d.as_ref(),
            z,
        )
    }

    /// Frequency response `G_d(e^{jωT})` at `ω` (rad/s).
    pub fn freq_response(&self, omega: f64) -> Result<faer::Mat<c64>, LtiError> {
        let (s, c) = (omega * self.dt).sin_cos();
        self.transfer_at(c64::new(c, s))
    }
}

/// Tustin (bilinear) discretisation without prewarping. With `M = (I − A T/2)⁻¹`:
/// `A_d = M (I + A T/2)`, `B_d = T M B`, `C_d = C M`, `D_d = D + (T/2) C M B`.
pub fn tustin(sys: &StateSpace, dt: f64) -> Result<DiscreteStateSpace, DiscretizeError> {
    check_dt(dt)?;
    let n = sys.nstates();
    let half = 0.5 * dt;
    let a_half = sys.a() * faer::Scale(half);
    let eye = linalg::eye(n);
    let m = linalg::inverse("I − A T/2", (&eye - &a_half).as_ref())?;
    let mb = &m * sys.b();
    Ok(DiscreteStateSpace {
        a: &m * (&eye + &a_half),
        b: &mb * faer::Scale(dt),
        c: sys.c() * &m,
        d: sys.d() + sys.c() * &mb * faer::Scale(half),
        dt,
    })
}

/// Zero-order-hold discretisation: `exp([[A, B], [0, 0]] T) = [[A_d, B_d], [0, I]]`,
/// `C_d = C`, `D_d = D`. Exact at the sample instants for inputs held between samples.
pub fn zoh(sys: &StateSpace, dt: f64) -> Result<DiscreteStateSpace, DiscretizeError> {
    check_dt(dt)?;
    let (n, m) = (sys.nstates(), sys.ninputs());
    let mut aug = Matrix::zeros(n + m, n + m);
    aug.as_mut()
        .submatrix_mut(0, 0, n, n)
        .copy_from(sys.a() * faer::Scale(dt));
    aug.as_mut()
        .submatrix_mut(0, n, n, m)
        .copy_from(sys.b() * faer::Scale(dt));
    let e = expm(aug.as_ref())?;
    Ok(DiscreteStateSpace {
        a: e.as_ref().submatrix(0, 0, n, n).to_owned(),
        b: e.as_ref().submatrix(0, n, n, m).to_owned(),
        c: sys.c().clone(),
        d: sys.d().clone(),
        dt,
    })
}

fn check_dt(dt: f64) -> Result<(), DiscretizeError> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(DiscretizeError::SamplePeriod { dt });
    }
    Ok(())
}

/// Coefficients b₀…b₁₃ of the degree-13 Padé approximant of `exp` (Higham 2005, (2.4)).
const PADE13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// θ₁₃ of Higham 2005, Table 2.3: the largest 1-norm for which the degree-13 Padé
/// approximant is accurate to unit roundoff in backward error.
const THETA13: f64 = 5.371920351148152;

/// Matrix exponential `e^A` by scaling and squaring: `A` is scaled by `2^{−s}` so that
/// `‖A‖₁ 2^{−s} ≤ θ₁₃`, `r₁₃ = (V − U)⁻¹ (V + U)` is formed from the even (`V`) and odd (`U`)
/// parts of the degree-13 Padé numerator, and squared `s` times (Higham 2005, Algorithm 2.3,
/// always with m = 13: the lower degrees only save work, which does not matter here).
pub fn expm(a: MatRef<'_, f64>) -> Result<Matrix, LtiError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LtiError::Shape {
            matrix: "expm argument".to_string(),
            expected_rows: n,
            expected_cols: n,
            found_rows: n,
            found_cols: a.ncols(),
        });
    }
    linalg::check_finite("expm argument", a)?;
    let norm = norm_1(a);
    let s = if norm > THETA13 {
        (norm / THETA13).log2().ceil() as i32
    } else {
        0
    };
    let a = a * faer::Scale(2f64.powi(-s));
    let b = &PADE13;
    let eye = linalg::eye(n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_inner = &a6 * (&a6 * faer::Scale(b[13]) + &a4 * faer::Scale(b[11]) + &a2 * faer::Scale(b[9]))
        + &a6 * faer::Scale(b[7])
        + &a4 * faer::Scale(b[5])
        + &a2 * faer::Scale(b[3])
        + &eye * faer::Scale(b[1]);
    let u = &a * u_inner;
    let v = &a6 * (&a6 * faer::Scale(b[12]) + &a4 * faer::Scale(b[10]) + &a2 * faer::Scale(b[8]))
        + &a6 * faer::Scale(b[6])
        + &a4 * faer::Scale(b[4])
        + &a2 * faer::Scale(b[2])
        + &eye * faer::Scale(b[0]);
    let mut r = linalg::solve("Padé denominator", (&v - &u).as_ref(), (&v + &u).as_ref())?;
    for _ in 0..s {
        r = &r * &r;
    }
    linalg::check_finite("expm result", r.as_ref())?;
    Ok(r)
}

/// `‖A‖₁`: the largest column sum of absolute values.
fn norm_1(a: MatRef<'_, f64>) -> f64 {
    (0..a.ncols())
        .map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
