//! Step 1 of the PSM reduction (ρ samples and the affine basis from ffsms's model) and the
//! arithmetic of steps 3–4 on the singular values (reconstruction errors, energy order).

use faer::Mat;
use ffsms::QuasiLpv;
use ffsms::nalgebra::Vector4;

/// e_m = √(Σ_{k>m} σ_k²) / √(Σ_k σ_k²) for m = 0 … len (step 3); all zeros when every σ is 0.
pub fn reconstruction_errors(singular_values: &[f64]) -> Vec<f64> {
    // Tail sums from the smallest value up, so that small tails are not lost to cancellation.
    let k = singular_values.len();
    let mut tails = vec![0.0; k + 1];
    for m in (0..k).rev() {
        tails[m] = tails[m + 1] + singular_values[m] * singular_values[m];
    }
    let total = tails[0];
    tails
        .iter()
        .map(|&t| if total > 0.0 { (t / total).sqrt() } else { 0.0 })
        .collect()
}

/// The smallest m with Σ_{k≤m} σ_k² ≥ fraction · Σ σ_k² (0 for all-zero σ), i.e. with
/// e_m² ≤ 1 − fraction.
pub fn energy_order(singular_values: &[f64], fraction: f64) -> usize {
    let total: f64 = singular_values.iter().map(|s| s * s).sum();
    if !(total > 0.0) {
        return 0;
    }
    let mut kept = 0.0;
    for (m, s) in singular_values.iter().enumerate() {
        if kept >= fraction * total {
            return m;
        }
        kept += s * s;
    }
    singular_values.len()
}

/// ρ(x) of (48) at each state x = [q₁, q₂, q̇₁, q̇₂] (25), as PSM samples (step 1).
/// Sampling along the desired trajectory (40)–(41) means x = [q_d(t_k); q̇_d(t_k)].
pub fn sample_scheduling(
    lpv: &QuasiLpv,
    states: &[Vector4<f64>],
) -> Result<Vec<[f64; 8]>, ffsms::ModelError> {
    states
        .iter()
        .map(|x| {
            let rho = lpv.scheduling_parameters(x)?;
            Ok(std::array::from_fn(|i| rho[i]))
        })
        .collect()
}

/// ffsms's affine basis (30), (48) (A₀ and A₁ … A₈) as faer matrices for
/// [`Psm::map_affine`].
pub fn ffsms_affine_basis() -> (Mat<f64>, Vec<Mat<f64>>) {
    let (a0, basis) = ffsms::lpv::affine_basis();
    let convert = |m: &ffsms::nalgebra::Matrix4<f64>| Mat::from_fn(4, 4, |i, j| m[(i, j)]);
    (convert(&a0), basis.iter().map(convert).collect())
}
