//! PSM (synth::psm) on the paper's data: ρ(x) of (48) sampled along the desired trajectory
//! (40)–(41) of `designs/scenario.ron` (T = 60 s) for the plant of `designs/plant.ron`
//! (its h_cm), the singular values and reconstruction errors printed (run with
//! `--nocapture`), and m = 4 as in Section IV.3.

use std::path::{Path, PathBuf};

use ffsms::nalgebra::Vector4;
use ffsms::{QuasiLpv, ReducedModel};
use formats::PlantDescription;
use sim::scenario::{AngularMomentum, Scenario};
use synth::psm::{Order, Psm, PsmOptions, Scaling, ffsms_affine_basis, sample_scheduling};

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs")
}

/// ρ(x_d(t_k)) at t_k = k · step, k = 0 … T / step, with x_d = [q_d; q̇_d].
fn paper_samples(step: f64) -> (Vec<[f64; 8]>, f64, f64) {
    let scenario = Scenario::load(&designs().join("scenario.ron")).unwrap();
    let plant = PlantDescription::load(&scenario.resolve(&scenario.file.plant)).unwrap();
    let h_cm = match scenario.file.h_cm {
        AngularMomentum::FromPlant => plant.h_cm,
        AngularMomentum::Value(h) => h,
    };
    let model = ReducedModel::new(&sim::plant::parameters(&plant).unwrap()).unwrap();
    let lpv = QuasiLpv::new(model, h_cm);
    let trajectory = scenario.trajectory();
    let t_end = trajectory.duration();
    let n = (t_end / step).round() as usize;
    let states: Vec<Vector4<f64>> = (0..=n)
        .map(|k| {
            let d = trajectory.desired(k as f64 * step);
            Vector4::new(d.q[0], d.q[1], d.qd[0], d.qd[1])
        })
        .collect();
    (sample_scheduling(&lpv, &states).unwrap(), t_end, h_cm)
}

#[test]
fn paper_trajectory_singular_values() {
    let (samples, t_end, h_cm) = paper_samples(0.01);
    assert_eq!(t_end, 60.0);
    let psm = Psm::fit(&samples, &PsmOptions::default()).unwrap();
    println!(
        "PSM on the desired trajectory (40)-(41): T = {t_end} s, h_cm = {h_cm} N m s, N = {}",
        psm.samples
    );
    for i in 0..8 {
        println!(
            "  rho_{}: mean {:+.6e}, scale (max |dev|) {:.6e}",
            i + 1,
            psm.means[i],
            psm.scales[i]
        );
    }
    println!("  constant components: {:?}", psm.constant_components);
    let s0 = psm.singular_values[0];
    for (k, s) in psm.singular_values.iter().enumerate() {
        println!(
            "  sigma_{} = {s:.6e} (sigma/sigma_1 = {:.3e}, /sqrt(N) = {:.6e}); e_{} = {:.3e}",
            k + 1,
            s / s0,
            s / (psm.samples as f64).sqrt(),
            k + 1,
            psm.reconstruction_errors[k + 1]
        );
    }
    println!(
        "  m = {}: reconstruction error {:.3e}",
        psm.order, psm.reconstruction_error
    );
    println!(
        "  theta box: lower {:?}\n             upper {:?}",
        psm.lower, psm.upper
    );
    for (threshold, label) in [(0.99, "99 %"), (0.999, "99.9 %"), (0.9999, "99.99 %")] {
        let e = Psm::fit(
            &samples,
            &PsmOptions {
                order: Order::Energy(threshold),
                ..PsmOptions::default()
            },
        )
        .unwrap();
        println!(
            "  energy {label}: m = {}, e_m = {:.3e}",
            e.order, e.reconstruction_error
        );
    }
    let raw = Psm::fit(
        &samples,
        &PsmOptions {
            scaling: Scaling::None,
            ..PsmOptions::default()
        },
    )
    .unwrap();
    println!(
        "  no scaling: sigma/sqrt(N) = {:?}, e_m = {:?}",
        raw.singular_values
            .iter()
            .map(|s| format!("{:.3e}", s / (raw.samples as f64).sqrt()))
            .collect::<Vec<_>>(),
        raw.reconstruction_errors
            .iter()
            .map(|e| format!("{e:.3e}"))
            .collect::<Vec<_>>()
    );
    let sd = Psm::fit(
        &samples,
        &PsmOptions {
            scaling: Scaling::StandardDeviation,
            ..PsmOptions::default()
        },
    )
    .unwrap();
    println!(
        "  std scaling: sigma/sqrt(N) = {:?}, e_4 = {:.3e}",
        sd.singular_values
            .iter()
            .map(|s| format!("{:.3e}", s / (sd.samples as f64).sqrt()))
            .collect::<Vec<_>>(),
        sd.reconstruction_error
    );

    assert_eq!(psm.order, 4);
    assert!(psm.singular_values.windows(2).all(|w| w[0] >= w[1]));
    assert!(psm.reconstruction_errors[8].abs() < 1e-14);
    assert!(psm.reconstruction_error < 1.0);
    for rho in &samples {
        assert!(psm.contains(&psm.theta(rho).unwrap()));
    }
    let (a0, basis) = ffsms_affine_basis();
    let mapped = psm.map_affine(a0.as_ref(), &basis).unwrap();
    assert_eq!(mapped.vertices().unwrap().len(), 16);
    // The unit basis makes ‖A(ρ) − A(θ(ρ))‖_F = ‖ρ − ρ̂‖₂; bounded by max sᵢ σ₅ √8.
    let s_max = psm.scales.iter().copied().fold(0.0, f64::max);
    let bound = s_max * psm.singular_values[4] * 8f64.sqrt();
    let mut worst = 0.0f64;
    for rho in &samples {
        let back = psm.rho(&psm.theta(rho).unwrap()).unwrap();
        let err = rho
            .iter()
            .zip(&back)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        worst = worst.max(err);
    }
    println!("  m = 4: worst ‖A(rho) - A(theta)‖_F = {worst:.3e} (bound {bound:.3e})");
    assert!(worst <= bound * (1.0 + 1e-9) + 1e-15);

    // The relative quantities do not depend on the sampling step (σ scales with √N).
    let (coarse, _, _) = paper_samples(0.05);
    let c = Psm::fit(&coarse, &PsmOptions::default()).unwrap();
    for m in 1..8 {
        let (a, b) = (psm.reconstruction_errors[m], c.reconstruction_errors[m]);
        assert!(
            (a - b).abs() <= 0.05 * a.max(1e-12),
            "e_{m}: {a:e} (0.01 s) vs {b:e} (0.05 s)"
        );
    }
}
