use crate::{LtiError, Matrix, linalg};

/// A continuous-time realization `ẋ = A x + B u`, `y = C x + D u`.
///
/// The dimensions are checked on construction: `A` is `n×n`, `B` is `n×m`, `C` is `p×n`,
/// `D` is `p×m`, and every entry is finite. A static gain has `n = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: Matrix,
    b: Matrix,
    c: Matrix,
    d: Matrix,
}

impl StateSpace {
    /// Builds a realization after checking shapes and finiteness.
    pub fn new(a: Matrix, b: Matrix, c: Matrix, d: Matrix) -> Result<Self, LtiError> {
        let n = a.nrows();
        let m = b.ncols();
        let p = c.nrows();
        check_shape("A", &a, n, n)?;
        check_shape("B", &b, n, m)?;
        check_shape("C", &c, p, n)?;
        check_shape("D", &d, p, m)?;
        for (name, mat) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            linalg::check_finite(name, mat.as_ref())?;
        }
        Ok(Self { a, b, c, d })
    }

    /// A static gain `y = D u` (no states).
    pub fn gain(d: Matrix) -> Self {
        let (p, m) = (d.nrows(), d.ncols());
        Self {
            a: Matrix::zeros(0, 0),
            b: Matrix::zeros(0, m),
            c: Matrix::zeros(p, 0),
            d,
        }
    }

    /// Builds a realization from row-major nested slices; shapes and finiteness are checked.
    pub fn from_rows(
        a: &[Vec<f64>],
        b: &[Vec<f64>],
        c: &[Vec<f64>],
        d: &[Vec<f64>],
    ) -> Result<Self, LtiError> {
        let n = a.len();
        let m = b.first().map_or_else(|| d.first().map_or(0, Vec::len), Vec::len);
        let p = c.len().max(d.len());
        Self::new(
            linalg::from_rows("A", a, n, n)?,
            linalg::from_rows("B", b, n, m)?,
            linalg::from_rows("C", c, p, n)?,
            linalg::from_rows("D", d, p, m)?,
        )
    }

    /// The channel from inputs `w0 … w0 + nw` to outputs `z0 … z0 + nz`, with all the states.
    ///
    /// **Errors.** [`LtiError::Incompatible`] when the ranges exceed the system's signals.
    pub fn channel(&self, z0: usize, nz: usize, w0: usize, nw: usize) -> Result<Self, LtiError> {
        if z0 + nz > self.noutputs() || w0 + nw > self.ninputs() {
            return Err(LtiError::Incompatible {
                what: format!(
                    "channel: outputs {z0}..{} and inputs {w0}..{} of a system with {} outputs and {} inputs",
                    z0 + nz,
                    w0 + nw,
                    self.noutputs(),
                    self.ninputs()
                ),
            });
        }
        Self::new(
            self.a.clone(),
            self.b.as_ref().subcols(w0, nw).to_owned(),
            self.c.as_ref().subrows(z0, nz).to_owned(),
            self.d.as_ref().submatrix(z0, w0, nz, nw).to_owned(),
        )
    }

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
    /// Number of states `n`.
    pub fn nstates(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs `m`.
    pub fn ninputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs `p`.
    pub fn noutputs(&self) -> usize {
        self.c.nrows()
    }

    /// Poles: the eigenvalues of `A`.
    pub fn poles(&self) -> Result<Vec<faer::c64>, LtiError> {
        linalg::eigenvalues(self.a.as_ref())
    }

    /// Spectral abscissa `max Re λ(A)` (−∞ for a static gain).
    pub fn spectral_abscissa(&self) -> Result<f64, LtiError> {
        Ok(self
            .poles()?
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max))
    }

    /// Whether every pole has a negative real part.
    pub fn is_stable(&self) -> Result<bool, LtiError> {
        Ok(self.spectral_abscissa()? < 0.0)
    }

    /// Frequency response `G(jω) = C (jωI − A)⁻¹ B + D`.
    pub fn freq_response(&self, omega: f64) -> Result<faer::Mat<faer::c64>, LtiError> {
        linalg::transfer_at(
            self.a.as_ref(),
            self.b.as_ref(),
            self.c.as_ref(),
            self.d.as_ref(),
            faer::c64::new(0.0, omega),
        )
    }

    /// Transfer matrix at a complex point `s` (not a pole).
    pub fn transfer_at(&self, s: faer::c64) -> Result<faer::Mat<faer::c64>, LtiError> {
        linalg::transfer_at(
            self.a.as_ref(),
            self.b.as_ref(),
            self.c.as_ref(),
            self.d.as_ref(),
            s,
        )
    }

    /// Largest singular value of `G(jω)`.
    pub fn sigma_max(&self, omega: f64) -> Result<f64, LtiError> {
        linalg::sigma_max_complex(self.freq_response(omega)?.as_ref())
    }

    /// The same system in new state coordinates `x = T x̃`: `(T⁻¹AT, T⁻¹B, CT, D)`.
    pub fn similarity(&self, t: &Matrix) -> Result<Self, LtiError> {
        check_shape("T", t, self.nstates(), self.nstates())?;
        let t_inv = linalg::inverse("T", t.as_ref())?;
        Self::new(
            &t_inv * &self.a * t,
            &t_inv * &self.b,
            &self.c * t,
            self.d.clone(),
        )
    }

    /// Row-major copy of a matrix, for files and JSON.
    pub fn rows(m: &Matrix) -> Vec<Vec<f64>> {
        linalg::to_rows(m.as_ref())
    }
}

fn check_shape(name: &str, m: &Matrix, rows: usize, cols: usize) -> Result<(), LtiError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LtiError::Shape {
            matrix: name.to_string(),
            expected_rows: rows,
            expected_cols: cols,
            found_rows: m.nrows(),
            found_cols: m.ncols(),
        });
    }
    Ok(())
}
