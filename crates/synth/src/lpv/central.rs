//! The vertex controller's changed variables in closed form: the central solution of the
//! bounded-real LMI at fixed R, S (Iwasaki & Skelton 1994; Skelton, Iwasaki & Grigoriadis
//! 1998, Theorem 2.3.12), with no SDP.
//!
//! The LMI of [`super::reconstruct::vertex_controller`] in Ω = [Â B̂; Ĉ D̂] is
//! Θ + Γ Ω Λ + (Γ Ω Λ)ᵀ ≺ 0, with Θ its constant part and, over the blocks (R side, S side,
//! w, z),
//!
//! ```text
//! Γ = [0 B2; I 0; 0 0; 0 D12],   Λ = [I 0 0 0; 0 C2 D21 0].
//! ```
//!
//! It is solvable exactly when Θ ≺ 0 on the null spaces of Γᵀ and Λ, which are the vertex's
//! R and S LMIs. Then, for every ρ > 0 with Q = ρ Γ̃ Γ̃ᵀ − Θ ≻ 0 (Γ̃ = Γ D: Γ with unit
//! columns, since B2 and the identity block can be ten orders of magnitude apart),
//!
//! ```text
//! Ω = −ρ D Γ̃ᵀ Φ Λᵀ (Λ Φ Λᵀ)⁻¹,   Φ = Q⁻¹,
//! ```
//!
//! solves it. The norm of Ω grows with ρ, and with it the controller's gain on measurement
//! noise: ρ is taken [`RHO_ABOVE_THRESHOLD`] times the smallest admissible ρ₀ (found by
//! doubling, then geometric bisection, on the Cholesky factorisation of Q).

use faer::{Mat, Side};
use lti::interconnect::Partition;

use super::LpvError;

/// ρ relative to the smallest admissible ρ₀: close to it (the smallest Ω of the family; at
/// 1.01 ρ₀ the paper's design's ‖Ω‖ is 1 % smaller) without Q becoming singular.
const RHO_ABOVE_THRESHOLD: f64 = 1.1;

/// ρ starts at this times ‖Θ‖_F and is doubled at most [`RHO_DOUBLINGS`] times.
const RHO_START: f64 = 1e-8;

/// Doublings of ρ before Q ≻ 0 counts as unreachable (Θ not negative on the null space of Γᵀ,
/// in double precision).
const RHO_DOUBLINGS: usize = 200;

/// Geometric bisection steps between the last ρ with Q not positive definite and the first
/// with Q ≻ 0.
const RHO_BISECTIONS: usize = 40;

/// The bounded-real LMI Θ + Γ Ω Λ + (Γ Ω Λ)ᵀ ≺ 0 in the changed variables of one vertex.
pub(crate) struct ChangedVariableLmi {
    /// Θ, the constant part.
    theta: Mat<f64>,
    /// Γ, the left factor.
    left: Mat<f64>,
    /// Λ, the right factor.
    right: Mat<f64>,
}

impl ChangedVariableLmi {
    /// The LMI of the vertex plant `p` (D22 = 0) at R, S and the scaled level γ.
    pub(crate) fn new(p: &Partition, r: &Mat<f64>, s: &Mat<f64>, gamma: f64) -> Self {
        let n = p.a.nrows();
        let (ncon, nmeas) = (p.b2.ncols(), p.c2.nrows());
        let (nw, nz) = (p.nw(), p.nz());
        let (w0, z0) = (2 * n, 2 * n + nw);
        let size = z0 + nz;
        let mut theta = Mat::zeros(size, size);
        let mut put = |r0: usize, c0: usize, block: &Mat<f64>| {
            for i in 0..block.nrows() {
                for j in 0..block.ncols() {
                    theta[(r0 + i, c0 + j)] = block[(i, j)];
                    theta[(c0 + j, r0 + i)] = block[(i, j)];
                }
            }
        };
        let ar = &p.a * r;
        let sa = s * &p.a;
        put(0, 0, &(&ar + ar.transpose()));
        put(0, n, &p.a);
        put(0, w0, &p.b1);
        put(0, z0, &(&p.c1 * r).transpose().to_owned());
        put(n, n, &(&sa + sa.transpose()));
        put(n, w0, &(s * &p.b1));
        put(n, z0, &p.c1.transpose().to_owned());
        put(
            w0,
            w0,
            &Mat::from_fn(nw, nw, |i, j| if i == j { -gamma } else { 0.0 }),
        );
        put(w0, z0, &p.d11.transpose().to_owned());
        put(
            z0,
            z0,
            &Mat::from_fn(nz, nz, |i, j| if i == j { -gamma } else { 0.0 }),
        );
        let left = Mat::from_fn(size, n + ncon, |i, j| match (i, j) {
            (i, j) if i < n && j >= n => p.b2[(i, j - n)],
            (i, j) if (n..w0).contains(&i) && j < n => f64::from(u8::from(i - n == j)),
            (i, j) if i >= z0 && j >= n => p.d12[(i - z0, j - n)],
            _ => 0.0,
        });
        let right = Mat::from_fn(n + nmeas, size, |i, j| match (i, j) {
            (i, j) if i < n && j < n => f64::from(u8::from(i == j)),
            (i, j) if i >= n && (n..w0).contains(&j) => p.c2[(i - n, j - n)],
            (i, j) if i >= n && (w0..z0).contains(&j) => p.d21[(i - n, j - w0)],
            _ => 0.0,
        });
        Self { theta, left, right }
    }

    /// Θ + Γ Ω Λ + (Γ Ω Λ)ᵀ.
    pub(crate) fn value(&self, omega: &Mat<f64>) -> Mat<f64> {
        let term = &self.left * omega * &self.right;
        &self.theta + &term + term.transpose()
    }

    /// The smallest eigenvalue of −(Θ + Γ Ω Λ + (Γ Ω Λ)ᵀ): positive when Ω solves the LMI.
    pub(crate) fn margin(&self, omega: &Mat<f64>) -> Result<f64, LpvError> {
        let eig = lti::linalg::symmetric_eigenvalues(self.value(omega).as_ref()).map_err(|source| {
            LpvError::Linalg {
                what: "eigenvalues of the changed-variable bounded-real LMI",
                source,
            }
        })?;
        Ok(-eig.iter().copied().fold(f64::NEG_INFINITY, f64::max))
    }

    /// The central solution Ω (see the module documentation); `None` when no ρ makes Q
    /// positive definite (the R LMI fails at this vertex, in double precision).
    pub(crate) fn central(&self) -> Result<Option<Mat<f64>>, LpvError> {
        let scale: Vec<f64> = (0..self.left.ncols())
            .map(|j| {
                let norm = lti::linalg::norm_fro(self.left.as_ref().col(j).as_mat());
                if norm > 0.0 { 1.0 / norm } else { 1.0 }
            })
            .collect();
        let unit = Mat::from_fn(self.left.nrows(), self.left.ncols(), |i, j| {
            self.left[(i, j)] * scale[j]
        });
        let gram = &unit * unit.transpose();
        let q = |rho: f64| &gram * faer::Scale(rho) - &self.theta;
        let positive = |rho: f64| q(rho).as_ref().llt(Side::Lower).is_ok();
        let Some(mut above) = std::iter::successors(
            Some(RHO_START * lti::linalg::norm_fro(self.theta.as_ref()).max(f64::MIN_POSITIVE)),
            |rho| Some(rho * 2.0),
        )
        .take(RHO_DOUBLINGS + 1)
        .find(|&rho| positive(rho)) else {
            return Ok(None);
        };
        let mut below = above / 2.0;
        for _ in 0..RHO_BISECTIONS {
            let mid = (below * above).sqrt();
            if positive(mid) {
                above = mid;
            } else {
                below = mid;
            }
        }
        let rho = RHO_ABOVE_THRESHOLD * above;
        let linalg = |what: &'static str| move |source| LpvError::Linalg { what, source };
        let phi = lti::linalg::inverse("Q", q(rho).as_ref())
            .map_err(linalg("inverting Q of the central solution"))?;
        let phi = lti::linalg::symmetric_part(phi.as_ref());
        let lambda_phi = &self.right * &phi;
        let schur = &lambda_phi * self.right.transpose();
        // Ω̃ᵀ = −ρ (Λ Φ Λᵀ)⁻¹ Λ Φ Γ̃, then Ω = D Ω̃.
        let omega_unit_t = lti::linalg::solve("Λ Φ Λᵀ", schur.as_ref(), (&lambda_phi * &unit).as_ref())
            .map_err(linalg("solving with Λ Φ Λᵀ of the central solution"))?;
        Ok(Some(Mat::from_fn(
            omega_unit_t.ncols(),
            omega_unit_t.nrows(),
            |i, j| -rho * scale[i] * omega_unit_t[(j, i)],
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A random vertex plant of the LPV synthesis's shape (D12 = [0; I], D21 = [0 I]) and an
    /// Ω₀: Θ is built so that Ω₀ solves the LMI with margin 1, so both projections hold.
    /// The central solution must then solve it too, as the eigenvalues of the assembled LMI
    /// (not the formula) show.
    #[test]
    fn central_solution_solves_a_solvable_lmi() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for trial in 0..20 {
            let (n, ncon, nmeas, nw, nz) = (4, 2, 2, 3, 3);
            let mut random = |r: usize, c: usize| Mat::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0));
            let d12 = Mat::from_fn(nz, ncon, |i, j| f64::from(u8::from(i == j + nz - ncon)));
            let d21 = Mat::from_fn(nmeas, nw, |i, j| f64::from(u8::from(j == i + nw - nmeas)));
            let b2 = random(n, ncon) * faer::Scale(10f64.powi(trial % 7));
            let p = Partition {
                a: random(n, n),
                b1: random(n, nw),
                b2,
                c1: random(nz, n),
                c2: random(nmeas, n),
                d11: Mat::zeros(nz, nw),
                d12,
                d21,
                d22: Mat::zeros(nmeas, ncon),
            };
            let r = lti::linalg::eye(n);
            let s = lti::linalg::eye(n);
            let omega0 = random(n + ncon, n + nmeas) * faer::Scale(3.0);
            let mut lmi = ChangedVariableLmi::new(&p, &r, &s, 1.0);
            // Θ := −I − (Γ Ω₀ Λ + (·)ᵀ): Ω₀ solves the LMI with margin exactly 1.
            let size = lmi.theta.nrows();
            let zero = Mat::zeros(n + ncon, n + nmeas);
            lmi.theta = Mat::zeros(size, size);
            let shift = lmi.value(&omega0) - lmi.value(&zero);
            lmi.theta = Mat::from_fn(size, size, |i, j| -f64::from(u8::from(i == j)) - shift[(i, j)]);
            assert!((lmi.margin(&omega0).unwrap() - 1.0).abs() < 1e-9);
            let omega = lmi.central().unwrap().expect("an admissible ρ");
            let margin = lmi.margin(&omega).unwrap();
            assert!(margin > 0.0, "trial {trial}: margin {margin:.3e}");
        }
    }

    /// With Θ ⪰ 0 somewhere on the null space of Γᵀ (the R LMI fails) no ρ is admissible.
    #[test]
    fn no_central_solution_when_the_r_lmi_fails() {
        let n = 2;
        let p = Partition {
            a: lti::linalg::eye(n),
            b1: Mat::zeros(n, 1),
            b2: Mat::from_fn(n, 1, |i, _| f64::from(u8::from(i == 0))),
            c1: Mat::zeros(1, n),
            c2: Mat::from_fn(1, n, |_, j| f64::from(u8::from(j == 0))),
            d11: Mat::zeros(1, 1),
            d12: Mat::from_fn(1, 1, |_, _| 1.0),
            d21: Mat::from_fn(1, 1, |_, _| 1.0),
            d22: Mat::zeros(1, 1),
        };
        // A = I is unstable: A R + R Aᵀ = 2 R ≻ 0 on every direction.
        let lmi = ChangedVariableLmi::new(&p, &lti::linalg::eye(n), &lti::linalg::eye(n), 1.0);
        assert!(lmi.central().unwrap().is_none());
    }
}
