//! Steps 5–6 of the PSM reduction: the mapping ρ ↔ θ, the θ box test, the affine model
//! mapped onto θ and the vertices of its box.

use faer::{Mat, MatRef};

use super::{MAX_VERTEX_ORDER, Psm, PsmError};

impl Psm {
    /// θ = U_mᵀ S⁻¹ (ρ − ρ̄) of step 5 (constant components contribute nothing).
    pub fn theta(&self, rho: &[f64]) -> Result<Vec<f64>, PsmError> {
        let l = self.components();
        if rho.len() != l {
            return Err(PsmError::Length {
                what: "rho",
                index: 0,
                expected: l,
                found: rho.len(),
            });
        }
        let normalised: Vec<f64> = (0..l)
            .map(|i| {
                if self.constant_components.contains(&i) {
                    0.0
                } else {
                    (rho[i] - self.means[i]) / self.scales[i]
                }
            })
            .collect();
        Ok(self
            .directions
            .iter()
            .map(|u| u.iter().zip(&normalised).map(|(a, b)| a * b).sum())
            .collect())
    }

    /// ρ̂ = ρ̄ + S U_m θ of step 5: the point of the reduced parameter set for θ.
    pub fn rho(&self, theta: &[f64]) -> Result<Vec<f64>, PsmError> {
        if theta.len() != self.order {
            return Err(PsmError::Length {
                what: "theta",
                index: 0,
                expected: self.order,
                found: theta.len(),
            });
        }
        Ok((0..self.components())
            .map(|i| {
                self.means[i]
                    + self.scales[i]
                        * self
                            .directions
                            .iter()
                            .zip(theta)
                            .map(|(u, t)| u[i] * t)
                            .sum::<f64>()
            })
            .collect())
    }

    /// Whether θ lies in the box [lower, upper] (bounds included).
    pub fn contains(&self, theta: &[f64]) -> bool {
        theta.len() == self.order
            && theta
                .iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(t, (lo, hi))| lo <= t && t <= hi)
    }

    /// The affine model (30) A(ρ) = A₀ + Σᵢ ρᵢ Aᵢ mapped onto θ (step 5):
    /// A(θ) = B₀ + Σⱼ θⱼ Bⱼ with B₀ = A₀ + Σᵢ ρ̄ᵢ Aᵢ and Bⱼ = Σᵢ sᵢ (U_m)ᵢⱼ Aᵢ.
    /// `basis` holds A₁ … A_l, every matrix of A₀'s shape.
    pub fn map_affine(&self, a0: MatRef<'_, f64>, basis: &[Mat<f64>]) -> Result<MappedAffine, PsmError> {
        let l = self.components();
        if basis.len() != l {
            return Err(PsmError::Basis {
                detail: format!(
                    "{} matrices A_i given, the data have l = {l} components",
                    basis.len()
                ),
            });
        }
        let (r, c) = (a0.nrows(), a0.ncols());
        if let Some((i, a)) = basis
            .iter()
            .enumerate()
            .find(|(_, a)| a.nrows() != r || a.ncols() != c)
        {
            return Err(PsmError::Basis {
                detail: format!("A_{} is {}×{}, A_0 is {r}×{c}", i + 1, a.nrows(), a.ncols()),
            });
        }
        let mut offset = a0.to_owned();
        for (ai, &mean) in basis.iter().zip(&self.means) {
            offset += ai * faer::Scale(mean);
        }
        let directions = self
            .directions
            .iter()
            .map(|u| {
                let mut b = Mat::<f64>::zeros(r, c);
                for (i, ai) in basis.iter().enumerate() {
                    let w = self.scales[i] * u[i];
                    if w != 0.0 {
                        b += ai * faer::Scale(w);
                    }
                }
                b
            })
            .collect();
        Ok(MappedAffine {
            offset,
            directions,
            lower: self.lower.clone(),
            upper: self.upper.clone(),
        })
    }
}

/// The reduced affine model A(θ) = B₀ + Σⱼ θⱼ Bⱼ (step 5) with its θ box (step 6).
#[derive(Debug, Clone, PartialEq)]
pub struct MappedAffine {
    /// B₀ = A₀ + Σᵢ ρ̄ᵢ Aᵢ: the model at the data mean (θ = 0).
    pub offset: Mat<f64>,
    /// B₁ … B_m.
    pub directions: Vec<Mat<f64>>,
    /// Lower corner of the θ box.
    pub lower: Vec<f64>,
    /// Upper corner of the θ box.
    pub upper: Vec<f64>,
}

/// One vertex Π of the θ box, (37), with its state matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Vertex {
    /// θ at the vertex.
    pub theta: Vec<f64>,
    /// A(θ) at the vertex.
    pub a: Mat<f64>,
}

impl MappedAffine {
    /// The number m of parameters θ.
    pub fn order(&self) -> usize {
        self.directions.len()
    }

    /// A(θ) = B₀ + Σⱼ θⱼ Bⱼ.
    pub fn state_matrix(&self, theta: &[f64]) -> Result<Mat<f64>, PsmError> {
        if theta.len() != self.order() {
            return Err(PsmError::Length {
                what: "theta",
                index: 0,
                expected: self.order(),
                found: theta.len(),
            });
        }
        let mut a = self.offset.clone();
        for (b, &t) in self.directions.iter().zip(theta) {
            a += b * faer::Scale(t);
        }
        Ok(a)
    }

    /// The 2^m vertices Π_k of the box, k = 0 … 2^m − 1: bit j of k set means θⱼ = upperⱼ,
    /// clear means θⱼ = lowerⱼ (the ordering the polytopic coordinates (37)–(38) use).
    pub fn vertices(&self) -> Result<Vec<Vertex>, PsmError> {
        let m = self.order();
        if m > MAX_VERTEX_ORDER {
            return Err(PsmError::TooManyVertices { m });
        }
        (0..1usize << m)
            .map(|k| {
                let theta: Vec<f64> = (0..m)
                    .map(|j| {
                        if k >> j & 1 == 1 {
                            self.upper[j]
                        } else {
                            self.lower[j]
                        }
                    })
                    .collect();
                let a = self.state_matrix(&theta)?;
                Ok(Vertex { theta, a })
            })
            .collect()
    }
}
