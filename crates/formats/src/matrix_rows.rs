//! Row-major matrices as they appear in design and controller files.

use serde::{Deserialize, Serialize};

/// A rectangular, finite, row-major matrix `[[a11, a12], [a21, a22]]`.
///
/// Ragged rows and non-finite entries are rejected while the file is parsed, so the error
/// carries the file position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<Vec<f64>>", into = "Vec<Vec<f64>>")]
pub struct MatrixRows(Vec<Vec<f64>>);

impl TryFrom<Vec<Vec<f64>>> for MatrixRows {
    type Error = String;

    fn try_from(rows: Vec<Vec<f64>>) -> Result<Self, String> {
        if let Some(first) = rows.first() {
            let cols = first.len();
            for (i, r) in rows.iter().enumerate() {
                if r.len() != cols {
                    return Err(format!(
                        "matrix rows have different lengths: row 1 has {cols} entries, row {} has {}",
                        i + 1,
                        r.len()
                    ));
                }
                if let Some((j, v)) = r.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(format!(
                        "matrix entry at row {}, column {} is {v}: entries must be finite",
                        i + 1,
                        j + 1
                    ));
                }
            }
        }
        Ok(Self(rows))
    }
}

impl From<MatrixRows> for Vec<Vec<f64>> {
    fn from(m: MatrixRows) -> Self {
        m.0
    }
}

impl MatrixRows {
    /// The rows.
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.0
    }
    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.0.len()
    }
    /// Number of columns (0 for an empty matrix).
    pub fn ncols(&self) -> usize {
        self.0.first().map_or(0, Vec::len)
    }
    /// Copy of a faer matrix.
    pub fn from_matrix(m: &lti::Matrix) -> Self {
        Self(lti::linalg::to_rows(m.as_ref()))
    }
}
