//! The full spatial model over 100 s of RK4 under a smooth joint-torque profile: linear
//! momentum stays zero, angular momentum about the centre of mass stays constant and the
//! energy balance dE/dt = q̇ᵀτ holds, for SPART's arm alone and with the panel and the
//! undamped slosh on its base. The work ∫q̇ᵀτ dt is integrated alongside the state by the
//! same RK4 stages.

use ffsms::nalgebra::{UnitQuaternion, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialRk4, SpatialSlosh,
};

fn designs() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

fn spart() -> Robot {
    Robot::from_urdf_file(&designs().join("spart_7dof.urdf")).unwrap()
}

fn appendages() -> BaseAppendages {
    let text = std::fs::read_to_string(designs().join("spart_7dof_appendages.ron")).unwrap();
    let mut a: BaseAppendages = ron::from_str(&text).unwrap();
    let slosh = a.slosh.as_mut().unwrap();
    *slosh = SpatialSlosh {
        damping: 0.0,
        ..*slosh
    };
    a
}

/// τ_k(t) = a_k cos(ω_k t), ω_k = 0.1 (1 + k/3) rad/s, a_k ≈ 0.2 ω_k² / (H*⁻¹)_kk at the
/// initial configuration: each joint swings by a few tenths of a radian, at up to 2 rad/s.
fn torque(t: f64, out: &mut [f64]) {
    const AMPLITUDE: [f64; 7] = [0.04, 0.23, 0.03, 0.27, 0.006, 0.013, 0.0003];
    for (k, tau) in out.iter_mut().enumerate() {
        *tau = AMPLITUDE[k] * (0.1 * (1.0 + k as f64 / 3.0) * t).cos();
    }
}

struct Run {
    linear: f64,
    angular_drift: f64,
    energy_residual: f64,
    work: f64,
}

fn run(appendages: &BaseAppendages, h_cm: Vector3<f64>, dt: f64, duration: f64) -> Run {
    let mut model = SpatialFullModel::new(&spart(), appendages).unwrap();
    let attitude = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let mut ic = SpatialInitialConditions::at_rest(
        attitude,
        vec![0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2],
        vec![0.02, -0.01, 0.03, 0.0, 0.05, -0.04, 0.1],
        h_cm,
    );
    ic.panel = (0.01, -0.005);
    ic.slosh = (0.05, 0.001);
    let x0 = model.consistent_state(&ic).unwrap();
    let len = model.state_len();
    // The state with the work W appended.
    let mut x: Vec<f64> = x0.iter().copied().chain([0.0]).collect();
    let mut rk = SpatialRk4::new(len + 1);
    let mut tau = [0.0; 7];
    let e0 = model.energy(&x[..len]).unwrap();
    let (_, h0) = model.momentum(&x[..len]).unwrap();
    let (mut linear, mut angular_drift) = (0.0f64, 0.0f64);
    let steps = (duration / dt).round() as usize;
    for i in 0..steps {
        let t = i as f64 * dt;
        rk.step(
            &mut |t, s: &[f64], ds: &mut [f64]| {
                torque(t, &mut tau);
                model.state_derivative(&s[..len], &tau, &mut ds[..len])?;
                ds[len] = model
                    .joint_rates(&s[..len])?
                    .iter()
                    .zip(&tau)
                    .map(|(a, b)| a * b)
                    .sum();
                Ok::<(), ffsms::ModelError>(())
            },
            t,
            &mut x,
            dt,
        )
        .unwrap();
        model.renormalize(&mut x[..len]).unwrap();
        let (p, h) = model.momentum(&x[..len]).unwrap();
        linear = linear.max(p.norm());
        angular_drift = angular_drift.max((h - h0).norm() / h0.norm());
    }
    let e1 = model.energy(&x[..len]).unwrap();
    let work = x[len];
    Run {
        linear,
        angular_drift,
        energy_residual: ((e1 - e0) - work).abs() / work.abs().max(e0),
        work,
    }
}

#[test]
fn the_rigid_arm_conserves_momentum_and_balances_energy() {
    let r = run(
        &BaseAppendages::default(),
        Vector3::new(2.0, -1.5, 3.0),
        0.004,
        100.0,
    );
    eprintln!(
        "rigid: |p| ≤ {:.2e} kg m/s, |Δh|/|h| ≤ {:.2e}, energy residual {:.2e} (work {:.4} J)",
        r.linear, r.angular_drift, r.energy_residual, r.work
    );
    // Zero by construction (the state carries v_cm, v̇_cm = 0): this guards the momentum
    // bookkeeping; the base translation itself is checked in spatial_jacobian.rs.
    assert!(r.linear <= 1e-12);
    assert!(r.angular_drift <= 1e-9);
    assert!(r.energy_residual <= 1e-8);
    assert!(
        r.work.abs() > 0.1,
        "the torques must do work for the balance to mean something"
    );
}

#[test]
fn with_panel_and_slosh_the_whole_system_conserves_and_balances() {
    // The panel's mode, stiffened by the base it swings, needs the shorter step: the RK4
    // energy error falls as dt⁵ (measured: 5.4e-5 at 0.01 s, 1.7e-6 at 0.005 s over 20 s).
    let r = run(&appendages(), Vector3::new(2.0, -1.5, 3.0), 0.001, 100.0);
    eprintln!(
        "panel + slosh: |p| ≤ {:.2e} kg m/s, |Δh|/|h| ≤ {:.2e}, energy residual {:.2e} (work {:.4} J)",
        r.linear, r.angular_drift, r.energy_residual, r.work
    );
    assert!(r.linear <= 1e-12);
    assert!(r.angular_drift <= 1e-9);
    assert!(r.energy_residual <= 1e-8);
}
