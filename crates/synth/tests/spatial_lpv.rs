//! The N-joint quasi-LPV factorisation and the LPV/H∞ cost measurement on SPART, each
//! checked by a route of its own: the factorisation against the reduced model's own
//! −H⁻¹ (c_h + g_h), its structure against what the momentum implies, the measurement's
//! counts against 2^m and 2^(m+1) + 1, the fit and the extrapolation against a hand-computed
//! power law, and the cost file through write and load.

use ffsms::nalgebra::{DMatrix, DVector, Quaternion, UnitQuaternion, Vector3};
use ffsms::spatial::{Robot, SpatialReducedModel};
use ffsms::trajectory::JointTrajectory;
use formats::HinfWeights;
use formats::spatial_lpv::{
    EnergyOrder, FullSolve, IterationTiming, Provenance, SpatialLpvCost, SpatialLpvSettings,
};
use formats::weights::{ScalarWeight, WeightBlock};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synth::spatial_lpv::cost::{extrapolate, fit};
use synth::spatial_lpv::{SpatialQuasiLpv, measure_reduction, measure_sdp_cost};

fn spart() -> Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf");
    Robot::from_urdf_file(&path).unwrap()
}

/// The study's h_cm (N m s, inertial axes).
fn h_cm() -> Vector3<f64> {
    Vector3::new(0.2, -0.3, 0.5)
}

fn random_attitude(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let q = Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    UnitQuaternion::from_quaternion(q)
}

fn random_vector(rng: &mut ChaCha8Rng, n: usize, half_width: f64) -> Vec<f64> {
    (0..n)
        .map(|_| rng.random_range(-half_width..half_width))
        .collect()
}

/// −H⁻¹ (c_h + g_h) straight from the reduced model.
fn direct_drift(
    model: &mut SpatialReducedModel,
    attitude: &UnitQuaternion<f64>,
    h_cm: &Vector3<f64>,
    q: &[f64],
    qd: &[f64],
) -> DVector<f64> {
    let t = model.terms(attitude, h_cm, q, qd).unwrap();
    let bias = &t.c_h + &t.g_h;
    -t.h.clone().cholesky().unwrap().solve(&bias)
}

#[test]
fn the_factorisation_is_exact_at_random_states_attitudes_and_momenta() {
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let n = model.dof();
    for _ in 0..8 {
        let h = Vector3::from_iterator(random_vector(&mut rng, 3, 2.0));
        let mut lpv = SpatialQuasiLpv::new(&robot, h).unwrap();
        let attitude = random_attitude(&mut rng);
        let q = random_vector(&mut rng, n, 1.5);
        let qd = random_vector(&mut rng, n, 0.8);
        let f = lpv.factorise(&attitude, &q, &qd).unwrap();
        assert_eq!(f.rho().len(), 2 * n * n);
        let direct = direct_drift(&mut model, &attitude, &h, &q, &qd);
        let error = (f.drift(&q, &qd) - &direct).norm() / direct.norm();
        assert!(error < 1e-9, "relative error {error:.3e}");
        assert!(f.remainder.norm() > 0.0, "g_h(0) ≠ 0 for h_cm ≠ 0");
    }
}

#[test]
fn without_momentum_the_position_block_and_the_remainder_vanish() {
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut lpv = SpatialQuasiLpv::new(&robot, Vector3::zeros()).unwrap();
    let n = lpv.dof();
    for _ in 0..4 {
        let attitude = random_attitude(&mut rng);
        let q = random_vector(&mut rng, n, 1.5);
        let qd = random_vector(&mut rng, n, 0.8);
        let f = lpv.factorise(&attitude, &q, &qd).unwrap();
        assert!(
            f.position.norm() <= 1e-14 * f.velocity.norm(),
            "{}",
            f.position.norm()
        );
        assert!(f.remainder.norm() <= 1e-14 * f.velocity.norm());
        // Nor does the attitude matter then.
        let other = lpv.factorise(&random_attitude(&mut rng), &q, &qd).unwrap();
        assert!((&other.velocity - &f.velocity).norm() <= 1e-12 * f.velocity.norm());
    }
}

#[test]
fn the_coriolis_matrix_is_affine_in_the_rates_and_its_rest_part_linear_in_the_momentum() {
    // c_h = L q̇ + Q(q̇, q̇) makes C(q̇) = Q(q̇, ·) + L affine in q̇, and L (the gyroscopic part,
    // the planar model's h_cm G) linear in h_cm; C(0) = 0 without momentum.
    let robot = spart();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let n = robot.dof();
    let attitude = random_attitude(&mut rng);
    let q = random_vector(&mut rng, n, 1.5);
    let (a, b) = (random_vector(&mut rng, n, 0.8), random_vector(&mut rng, n, 0.8));
    let sum: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
    let zero = vec![0.0; n];
    let mut lpv = SpatialQuasiLpv::new(&robot, h_cm()).unwrap();
    let mut c = |qd: &[f64]| lpv.coriolis_matrix(&attitude, &q, qd).unwrap();
    let (ca, cb, cs, c0) = (c(&a), c(&b), c(&sum), c(&zero));
    let defect: DMatrix<f64> = &cs - &ca - &cb + &c0;
    assert!(defect.norm() < 1e-10 * cs.norm(), "{:.3e}", defect.norm());
    let mut doubled = SpatialQuasiLpv::new(&robot, 2.0 * h_cm()).unwrap();
    let c0_doubled = doubled.coriolis_matrix(&attitude, &q, &zero).unwrap();
    assert!((&c0_doubled - 2.0 * &c0).norm() < 1e-10 * c0_doubled.norm());
    let mut free = SpatialQuasiLpv::new(&robot, Vector3::zeros()).unwrap();
    assert!(free.coriolis_matrix(&attitude, &q, &zero).unwrap().norm() < 1e-12);
}

/// (49) repeated for N joints.
pub fn paper_weights(n: usize) -> HinfWeights {
    let repeat = |size, weight| WeightBlock::Repeat { size, weight };
    HinfWeights {
        w_u: repeat(n, ScalarWeight::Gain(1e-7)),
        w_e: repeat(
            2 * n,
            ScalarWeight::Rational {
                gain: 1.0,
                num: vec![2.0, 1.0],
                den: vec![1.0, 0.0001],
            },
        ),
        w_d: repeat(n, ScalarWeight::Gain(1e3)),
        w_n: repeat(2 * n, ScalarWeight::Gain(1e6)),
    }
}

fn study_trajectory() -> JointTrajectory {
    let q_fin: Vec<f64> = [30.0_f64, -40.0, 25.0, 50.0, -35.0, 45.0, 20.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    JointTrajectory::new(&[0.0; 7], &q_fin, 60.0).unwrap()
}

/// A provenance for tests.
fn test_provenance() -> Provenance {
    Provenance::here("test", "2026-01-01", "test machine")
}

#[test]
fn the_reduction_on_spart_has_consistent_counts() {
    let mut settings = SpatialLpvSettings::with_weights(paper_weights(7));
    settings.samples = 41;
    let m = measure_reduction(&spart(), h_cm(), &study_trajectory(), &settings, &|_| {}).unwrap();
    assert_eq!((m.joints, m.states, m.parameters), (7, 14, 98));
    assert!(
        m.factorisation_residual < 1e-9,
        "{:.3e}",
        m.factorisation_residual
    );
    assert!(m.zero_parameters <= m.constant_parameters);
    assert_eq!(m.singular_values.len(), 41);
    assert!(m.singular_values.windows(2).all(|w| w[0] >= w[1]));
    assert!(m.reconstruction_errors.windows(2).all(|w| w[0] >= w[1]));
    for o in &m.energy_orders {
        assert_eq!(o.vertices, Some(1 << o.m));
        assert_eq!(o.lmis, Some((1 << (o.m + 1)) + 1));
        assert!((o.log10_lmis - ((1u64 << (o.m + 1)) as f64 + 1.0).log10()).abs() < 1e-12);
    }
    assert!(m.energy_orders[0].m <= m.energy_orders[1].m);
    let report = m.markdown(None);
    assert!(report.contains("= 98 scheduling"));
    assert!(report.contains("cargo xtask lpv-cost"));
}

#[test]
fn the_sdp_cost_on_spart_has_consistent_counts() {
    // A static W_e keeps the vertex plants at 14 states and one iteration per point keeps
    // the test short; the budgets stop it after a few points.
    let mut weights = paper_weights(7);
    weights.w_e = WeightBlock::Repeat {
        size: 14,
        weight: ScalarWeight::Gain(1.0),
    };
    let mut settings = SpatialLpvSettings::with_weights(weights);
    settings.samples = 41;
    settings.timing_iterations = 1;
    settings.sdp_budget_s = 2.0;
    settings.full_solve_limit_s = 2.0;
    let (robot, trajectory) = (spart(), study_trajectory());
    let c = measure_sdp_cost(&robot, h_cm(), &trajectory, &settings, test_provenance(), &|_| {}).unwrap();
    assert_eq!(
        (c.joints, c.plant_states, c.robot.as_str()),
        (7, 14, robot.name.as_str())
    );
    assert_eq!(c.full_solve.lmis, 3);
    assert!(c.full_solve.iterations > 0);
    assert!(!c.points.is_empty());
    for (k, p) in c.points.iter().enumerate() {
        assert_eq!((p.m, p.vertices, p.lmis), (k, 1 << k, (1 << (k + 1)) + 1));
        assert!(p.iterations <= 1 && p.seconds_per_iteration >= 0.0);
    }
    // Every point but the last is complete (the last may have been stopped by the budget).
    assert!(c.points.iter().rev().skip(1).all(|p| p.complete));
    let reduction = measure_reduction(&robot, h_cm(), &trajectory, &settings, &|_| {}).unwrap();
    assert_eq!(c.extrapolations.len(), reduction.energy_orders.len());
    for (e, o) in c.extrapolations.iter().zip(&reduction.energy_orders) {
        assert_eq!((e.m, e.iterations), (o.m, c.full_solve.iterations));
        assert_eq!(e.iterations_lower_bound, !c.full_solve.converged);
        assert_eq!(e.seconds.is_some(), c.fit.is_some());
    }
    let report = reduction.markdown(Some(&c));
    assert!(report.contains("Per-iteration timing"));
    assert!(report.contains("one SDP of the synthesis"));
}

/// A point of a synthetic timing.
fn point(m: usize, seconds_per_iteration: f64, complete: bool) -> IterationTiming {
    IterationTiming {
        m,
        vertices: 1 << m,
        lmis: (1 << (m + 1)) + 1,
        variables: 0,
        iterations: 2,
        seconds_per_iteration,
        preparation_s: 0.0,
        total_s: 2.0 * seconds_per_iteration,
        complete,
    }
}

/// A full solve of `iterations` iterations.
fn full(iterations: u32, converged: bool) -> FullSolve {
    FullSolve {
        converged,
        iterations,
        seconds: 1.0,
        solver_seconds: 1.0,
        preparation_s: 0.0,
        status: "Solved".into(),
        lmis: 3,
        variables: 0,
        limit_s: 10.0,
    }
}

#[test]
fn the_fit_and_the_extrapolation_reproduce_a_hand_computed_power_law() {
    // t_it = 0.5 s · L^1.5 at L = 3, 5, 9, 17; an incomplete point off the law is ignored.
    let law = |l: f64| 0.5 * l * l.sqrt();
    let mut points: Vec<IterationTiming> = (0..4)
        .map(|m| point(m, law(((1 << (m + 1)) + 1) as f64), true))
        .collect();
    points.push(point(4, 1e6, false));
    let f = fit(&points).unwrap();
    assert_eq!(f.points, 4);
    assert!((f.a - 0.5).abs() < 1e-12 && (f.b - 1.5).abs() < 1e-12, "{f:?}");
    // m = 6: L = 129, t_it = 0.5 · 129^1.5 = 732.57…; 30 iterations.
    let order = |m: usize| EnergyOrder {
        fraction: 0.999,
        m,
        reconstruction_error: 0.0,
        vertices: Some(1 << m),
        lmis: Some((1 << (m + 1)) + 1),
        log10_lmis: (((1u64 << (m + 1)) + 1) as f64).log10(),
    };
    let e = extrapolate(Some(&f), &full(30, true), &[order(6)]);
    let t_it = 0.5 * 129f64 * 129f64.sqrt();
    assert!((e[0].seconds_per_iteration.unwrap() - t_it).abs() < 1e-9 * t_it);
    assert!((e[0].seconds.unwrap() - 30.0 * t_it).abs() < 1e-9 * 30.0 * t_it);
    assert!(!e[0].iterations_lower_bound);
    // A solve that did not converge gives a lower bound; without a fit there is no time.
    let e = extrapolate(None, &full(12, false), &[order(8)]);
    assert!(e[0].iterations_lower_bound && e[0].seconds.is_none() && e[0].iterations == 12);
    // One complete point is no fit.
    assert!(fit(&points[..1]).is_none());
}

#[test]
fn a_cost_file_survives_write_and_load() {
    let law = |l: f64| 0.25 * l;
    let points: Vec<IterationTiming> = (0..3)
        .map(|m| point(m, law(((1 << (m + 1)) + 1) as f64), true))
        .collect();
    let f = fit(&points);
    let settings = SpatialLpvSettings::with_weights(paper_weights(7));
    let order = EnergyOrder {
        fraction: 0.9999,
        m: 8,
        reconstruction_error: 1e-3,
        vertices: Some(256),
        lmis: Some(513),
        log10_lmis: 513f64.log10(),
    };
    let full = full(40, false);
    let cost = SpatialLpvCost {
        weights: settings.weights_summary(),
        robot: "spart".into(),
        joints: 7,
        plant_states: 28,
        extrapolations: extrapolate(f.as_ref(), &full, &[order]),
        full_solve: full,
        timing_iterations: 2,
        sdp_budget_s: 600.0,
        points,
        fit: f,
        timed_problem: "the γ problem".into(),
        provenance: test_provenance(),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cost.ron");
    assert_eq!(cost.write(&path).unwrap(), path);
    assert_eq!(SpatialLpvCost::load(&path).unwrap(), cost);
}

/// The study's reduction alone (601 samples) and its time, which `cargo xtask evaluate` pays
/// live; run with `cargo test --release -p synth --test spatial_lpv -- --ignored --nocapture
/// the_study_reduction`.
#[test]
#[ignore]
fn print_the_study_reduction() {
    let settings = SpatialLpvSettings::with_weights(paper_weights(7));
    let m = measure_reduction(&spart(), h_cm(), &study_trajectory(), &settings, &|_| {}).unwrap();
    println!("{}", m.markdown(None));
    println!("reduction: {:.3} s", m.seconds);
}

/// The report section of the study's reduction with the committed cost file
/// (designs/spatial_lpv_cost.ron, written by `cargo xtask lpv-cost`); run with
/// `cargo test --release -p synth --test spatial_lpv -- --ignored --nocapture cost_file`.
#[test]
#[ignore]
fn print_the_report_section_with_the_cost_file() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spatial_lpv_cost.ron");
    let cost = SpatialLpvCost::load(&path).unwrap();
    let settings = SpatialLpvSettings::with_weights(paper_weights(7));
    let m = measure_reduction(&spart(), h_cm(), &study_trajectory(), &settings, &|_| {}).unwrap();
    println!("{} MB-PD/H∞ took X ms here.", m.markdown(Some(&cost)));
}

/// The study's reduction and SDP cost (601 samples, the default budgets: up to 25 min); run
/// with `cargo test --release -p synth --test spatial_lpv -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_the_study_measurement() {
    let settings = SpatialLpvSettings::with_weights(paper_weights(7));
    let (robot, trajectory) = (spart(), study_trajectory());
    let m = measure_reduction(&robot, h_cm(), &trajectory, &settings, &|_| {}).unwrap();
    let c = measure_sdp_cost(&robot, h_cm(), &trajectory, &settings, test_provenance(), &|s| {
        eprintln!("{s}")
    })
    .unwrap();
    println!("{}", m.markdown(Some(&c)));
}
