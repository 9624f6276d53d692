//! Affine matrix functions F(x) = F₀ + Σₖ xₖ Fₖ of the decision vector x, and the
//! variables (scalar, symmetric, general matrix) whose coordinates make up x.

use faer::Mat;

use super::SdpError;

/// A scalar decision variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScalarVar {
    pub(super) index: usize,
}

/// A symmetric matrix decision variable: entry (i, j), i ≤ j, is the coordinate
/// offset + j(j+1)/2 + i of x (the upper triangle, column by column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SymVar {
    pub(super) offset: usize,
    pub(super) dim: usize,
}

/// A general (rectangular) matrix decision variable: entry (i, j) is the coordinate
/// offset + i·cols + j of x (row by row).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MatVar {
    pub(super) offset: usize,
    pub(super) rows: usize,
    pub(super) cols: usize,
}

impl SymVar {
    /// Its dimension n.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Coordinate of entry (i, j) (or (j, i): the upper triangle is stored).
    pub(super) fn coordinate(&self, i: usize, j: usize) -> usize {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        self.offset + j * (j + 1) / 2 + i
    }
}

/// A matrix-valued affine function F(x) = F₀ + Σₖ xₖ Fₖ of the decision variables.
#[derive(Debug, Clone)]
pub struct Affine {
    /// Number of rows.
    pub(super) rows: usize,
    /// Number of columns.
    pub(super) cols: usize,
    /// F₀.
    pub(super) constant: Mat<f64>,
    /// (coordinate k, Fₖ), sorted by k, each k once.
    pub(super) terms: Vec<(usize, Mat<f64>)>,
}

impl Affine {
    /// The zero r×c matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self::constant(Mat::zeros(rows, cols))
    }

    /// A constant matrix.
    pub fn constant(m: Mat<f64>) -> Self {
        Self {
            rows: m.nrows(),
            cols: m.ncols(),
            constant: m,
            terms: Vec::new(),
        }
    }

    /// c·I (n×n).
    pub fn identity(n: usize, c: f64) -> Self {
        Self::constant(Mat::from_fn(n, n, |i, j| if i == j { c } else { 0.0 }))
    }

    /// The symmetric matrix variable X itself.
    pub fn sym(x: SymVar) -> Self {
        let n = x.dim;
        let mut terms = Vec::with_capacity(n * (n + 1) / 2);
        for j in 0..n {
            for i in 0..=j {
                let mut e = Mat::zeros(n, n);
                e[(i, j)] = 1.0;
                e[(j, i)] = 1.0;
                terms.push((x.coordinate(i, j), e));
            }
        }
        Self {
            rows: n,
            cols: n,
            constant: Mat::zeros(n, n),
            terms,
        }
    }

    /// The general matrix variable itself.
    pub fn mat(x: MatVar) -> Self {
        let mut terms = Vec::with_capacity(x.rows * x.cols);
        for i in 0..x.rows {
            for j in 0..x.cols {
                let mut e = Mat::zeros(x.rows, x.cols);
                e[(i, j)] = 1.0;
                terms.push((x.offset + i * x.cols + j, e));
            }
        }
        Self {
            rows: x.rows,
            cols: x.cols,
            constant: Mat::zeros(x.rows, x.cols),
            terms,
        }
    }

    /// t·M for a scalar variable t and a constant M.
    pub fn scalar(t: ScalarVar, m: Mat<f64>) -> Self {
        Self {
            rows: m.nrows(),
            cols: m.ncols(),
            constant: Mat::zeros(m.nrows(), m.ncols()),
            terms: vec![(t.index, m)],
        }
    }

    /// Shape (rows, columns).
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    fn map(&self, f: impl Fn(&Mat<f64>) -> Mat<f64>) -> Self {
        let constant = f(&self.constant);
        Self {
            rows: constant.nrows(),
            cols: constant.ncols(),
            terms: self.terms.iter().map(|(k, m)| (*k, f(m))).collect(),
            constant,
        }
    }

    /// L·F.
    pub fn left(&self, l: &Mat<f64>) -> Result<Self, SdpError> {
        if l.ncols() != self.rows {
            return Err(SdpError::Shape {
                what: "left product",
                left: (l.nrows(), l.ncols()),
                right: self.shape(),
            });
        }
        Ok(self.map(|m| l * m))
    }

    /// F·R.
    pub fn right(&self, r: &Mat<f64>) -> Result<Self, SdpError> {
        if r.nrows() != self.cols {
            return Err(SdpError::Shape {
                what: "right product",
                left: self.shape(),
                right: (r.nrows(), r.ncols()),
            });
        }
        Ok(self.map(|m| m * r))
    }

    /// Fᵀ.
    pub fn transpose(&self) -> Self {
        self.map(|m| m.transpose().to_owned())
    }

    /// c·F.
    pub fn scale(&self, c: f64) -> Self {
        self.map(|m| m * faer::Scale(c))
    }

    /// F + G.
    pub fn add(&self, other: &Self) -> Result<Self, SdpError> {
        if self.shape() != other.shape() {
            return Err(SdpError::Shape {
                what: "sum",
                left: self.shape(),
                right: other.shape(),
            });
        }
        let mut terms: Vec<(usize, Mat<f64>)> = Vec::with_capacity(self.terms.len() + other.terms.len());
        let (mut i, mut j) = (0, 0);
        while i < self.terms.len() || j < other.terms.len() {
            let a = self.terms.get(i);
            let b = other.terms.get(j);
            match (a, b) {
                (Some((ka, ma)), Some((kb, mb))) if ka == kb => {
                    terms.push((*ka, ma + mb));
                    i += 1;
                    j += 1;
                }
                (Some((ka, ma)), Some((kb, _))) if ka < kb => {
                    terms.push((*ka, ma.clone()));
                    i += 1;
                }
                (Some((ka, ma)), None) => {
                    terms.push((*ka, ma.clone()));
                    i += 1;
                }
                (_, Some((kb, mb))) => {
                    terms.push((*kb, mb.clone()));
                    j += 1;
                }
                (None, None) => unreachable!("loop condition"),
            }
        }
        Ok(Self {
            rows: self.rows,
            cols: self.cols,
            constant: &self.constant + &other.constant,
            terms,
        })
    }

    /// F + Fᵀ (square F).
    pub fn herm(&self) -> Result<Self, SdpError> {
        self.add(&self.transpose())
    }

    /// Block matrix from rows of blocks; every block in a block row has the same number of
    /// rows, every block in a block column the same number of columns.
    pub fn block(rows: &[Vec<Self>]) -> Result<Self, SdpError> {
        let ncols_blocks = rows.first().map_or(0, Vec::len);
        let heights: Vec<usize> = rows.iter().map(|r| r.first().map_or(0, |b| b.rows)).collect();
        let widths: Vec<usize> = rows
            .first()
            .map_or_else(Vec::new, |r| r.iter().map(|b| b.cols).collect());
        for row in rows {
            if row.len() != ncols_blocks {
                return Err(SdpError::Shape {
                    what: "block row length",
                    left: (row.len(), 0),
                    right: (ncols_blocks, 0),
                });
            }
        }
        let total_rows: usize = heights.iter().sum();
        let total_cols: usize = widths.iter().sum();
        let mut result = Self::zeros(total_rows, total_cols);
        let mut r0 = 0;
        for (bi, row) in rows.iter().enumerate() {
            let mut c0 = 0;
            for (bj, block) in row.iter().enumerate() {
                if block.shape() != (heights[bi], widths[bj]) {
                    return Err(SdpError::Shape {
                        what: "block",
                        left: block.shape(),
                        right: (heights[bi], widths[bj]),
                    });
                }
                let place = |m: &Mat<f64>| {
                    let mut big = Mat::zeros(total_rows, total_cols);
                    big.as_mut()
                        .submatrix_mut(r0, c0, heights[bi], widths[bj])
                        .copy_from(m);
                    big
                };
                let placed = block.map(place);
                result = result.add(&placed)?;
                c0 += widths[bj];
            }
            r0 += heights[bi];
        }
        Ok(result)
    }

    /// F(x) at a point.
    pub fn value(&self, x: &[f64]) -> Mat<f64> {
        let mut v = self.constant.clone();
        for (k, m) in &self.terms {
            v += m * faer::Scale(x[*k]);
        }
        v
    }
}

#[cfg(test)]
mod tests {
    //! The algebra checked against the same matrices built directly: every expression is
    //! evaluated at random points x and compared with the matrix computed by faer from the
    //! variables' values, read off x by the layouts documented on [`SymVar`] and [`MatVar`].

    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const TOL: f64 = 1e-12;

    fn random(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Mat<f64> {
        Mat::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
    }

    fn point(rng: &mut ChaCha8Rng, len: usize) -> Vec<f64> {
        (0..len).map(|_| rng.random_range(-2.0..2.0)).collect()
    }

    /// X from x by the documented upper-triangle layout.
    fn sym_value(x: &[f64], offset: usize, n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            let (i, j) = if i <= j { (i, j) } else { (j, i) };
            x[offset + j * (j + 1) / 2 + i]
        })
    }

    /// Y from x by the documented row-by-row layout.
    fn mat_value(x: &[f64], offset: usize, rows: usize, cols: usize) -> Mat<f64> {
        Mat::from_fn(rows, cols, |i, j| x[offset + i * cols + j])
    }

    fn assert_close(a: &Mat<f64>, b: &Mat<f64>, what: &str) {
        assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "{what}: shapes");
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                assert!(
                    (a[(i, j)] - b[(i, j)]).abs() <= TOL,
                    "{what} ({i}, {j}): {} vs {}",
                    a[(i, j)],
                    b[(i, j)]
                );
            }
        }
    }

    /// A symmetric 3×3 X at offset 0, a scalar t at 6 and a 2×3 Y at 7 (13 coordinates).
    struct Setup {
        x: SymVar,
        t: ScalarVar,
        y: MatVar,
    }

    const COORDINATES: usize = 13;

    fn setup() -> Setup {
        Setup {
            x: SymVar { offset: 0, dim: 3 },
            t: ScalarVar { index: 6 },
            y: MatVar {
                offset: 7,
                rows: 2,
                cols: 3,
            },
        }
    }

    #[test]
    fn variables_constants_and_value() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let v = setup();
        let c = random(&mut rng, 2, 3);
        let m = random(&mut rng, 4, 2);
        for _ in 0..10 {
            let p = point(&mut rng, COORDINATES);
            assert_close(&Affine::sym(v.x).value(&p), &sym_value(&p, 0, 3), "X");
            assert_close(&Affine::mat(v.y).value(&p), &mat_value(&p, 7, 2, 3), "Y");
            assert_close(
                &Affine::scalar(v.t, m.clone()).value(&p),
                &(&m * faer::Scale(p[6])),
                "t M",
            );
            assert_close(&Affine::constant(c.clone()).value(&p), &c, "constant");
            assert_close(&Affine::zeros(2, 3).value(&p), &Mat::zeros(2, 3), "zeros");
            let eye = Mat::from_fn(3, 3, |i, j| if i == j { 2.5 } else { 0.0 });
            assert_close(&Affine::identity(3, 2.5).value(&p), &eye, "c I");
        }
    }

    #[test]
    fn products_transpose_scale_add_and_herm() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let v = setup();
        let l = random(&mut rng, 4, 3);
        let r = random(&mut rng, 3, 5);
        let c = random(&mut rng, 3, 3);
        let x = Affine::sym(v.x);
        // X A + t C, its products, transpose, scaling, sums and X A + (X A)ᵀ.
        let a = random(&mut rng, 3, 3);
        let f = x.right(&a).unwrap().add(&Affine::scalar(v.t, c.clone())).unwrap();
        for _ in 0..10 {
            let p = point(&mut rng, COORDINATES);
            let xv = sym_value(&p, 0, 3);
            let fv = &xv * &a + &c * faer::Scale(p[6]);
            assert_close(&f.value(&p), &fv, "X A + t C");
            assert_close(&f.left(&l).unwrap().value(&p), &(&l * &fv), "L F");
            assert_close(&f.right(&r).unwrap().value(&p), &(&fv * &r), "F R");
            assert_close(&f.transpose().value(&p), &fv.transpose().to_owned(), "Fᵀ");
            assert_close(&f.scale(-0.75).value(&p), &(&fv * faer::Scale(-0.75)), "c F");
            let g = Affine::mat(v.y).left(&random(&mut rng, 3, 2)).unwrap();
            assert_close(&f.add(&g).unwrap().value(&p), &(&fv + g.value(&p)), "F + G");
            assert_close(&f.herm().unwrap().value(&p), &(&fv + fv.transpose()), "F + Fᵀ");
        }
    }

    #[test]
    fn block_assembly_matches_the_assembled_values() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let v = setup();
        let b = random(&mut rng, 3, 2);
        let x = Affine::sym(v.x);
        let y = Affine::mat(v.y);
        let t = Affine::scalar(v.t, Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 }));
        let f = Affine::block(&[
            vec![x.clone(), y.transpose(), Affine::constant(b.clone())],
            vec![y.clone(), t.clone(), Affine::zeros(2, 2)],
        ])
        .unwrap();
        assert_eq!(f.shape(), (5, 7));
        for _ in 0..10 {
            let p = point(&mut rng, COORDINATES);
            let (xv, yv) = (sym_value(&p, 0, 3), mat_value(&p, 7, 2, 3));
            let expected = Mat::from_fn(5, 7, |i, j| match (i < 3, j) {
                (true, 0..3) => xv[(i, j)],
                (true, 3..5) => yv[(j - 3, i)],
                (true, _) => b[(i, j - 5)],
                (false, 0..3) => yv[(i - 3, j)],
                (false, 3..5) => {
                    if i - 3 == j - 3 {
                        p[6]
                    } else {
                        0.0
                    }
                }
                (false, _) => 0.0,
            });
            assert_close(&f.value(&p), &expected, "block");
        }
    }

    #[test]
    fn shapes_that_do_not_fit_are_refused() {
        let v = setup();
        let x = Affine::sym(v.x);
        let y = Affine::mat(v.y);
        assert!(matches!(x.add(&y), Err(SdpError::Shape { what: "sum", .. })));
        assert!(matches!(x.left(&Mat::zeros(2, 2)), Err(SdpError::Shape { .. })));
        assert!(matches!(x.right(&Mat::zeros(2, 2)), Err(SdpError::Shape { .. })));
        assert!(matches!(y.herm(), Err(SdpError::Shape { .. })));
        assert!(Affine::block(&[vec![x.clone(), y.transpose()], vec![y.clone()]]).is_err());
        assert!(Affine::block(&[vec![x.clone(), x.clone()], vec![y.clone(), x]]).is_err());
    }
}
