//! The N-joint quasi-LPV factorisation and the LPV/H∞ cost measurement on SPART, each
//! checked by a route of its own: the factorisation against the reduced model's own
//! −H⁻¹ (c_h + g_h), its structure against what the momentum implies, and the measurement's
//! counts against 2^m and 2^(m+1) + 1.

use ffsms::nalgebra::{DMatrix, DVector, Quaternion, UnitQuaternion, Vector3};
use ffsms::spatial::{Robot, SpatialReducedModel};
use ffsms::trajectory::JointTrajectory;
use formats::HinfWeights;
use formats::spatial_lpv::SpatialLpvSettings;
use formats::weights::{ScalarWeight, WeightBlock};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synth::spatial_lpv::{SpatialQuasiLpv, measure};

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

#[test]
fn the_measurement_on_spart_has_consistent_counts() {
    // A static W_e keeps the vertex plants at 14 states, so that one solver iteration stays
    // well inside the budget of a test.
    let mut weights = paper_weights(7);
    weights.w_e = WeightBlock::Repeat {
        size: 14,
        weight: ScalarWeight::Gain(1.0),
    };
    let mut settings = SpatialLpvSettings::with_weights(weights);
    settings.samples = 41;
    settings.sdp_budget_s = 2.0;
    let m = measure(&spart(), h_cm(), &study_trajectory(), &settings, &|_| {}).unwrap();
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
    assert!(!m.timings.is_empty());
    for (k, t) in m.timings.iter().enumerate() {
        assert_eq!(t.m, k);
        assert_eq!(t.vertices, 1 << k);
        assert_eq!(t.lmis, (1 << (k + 1)) + 1);
    }
    for o in &m.energy_orders {
        assert_eq!(o.vertices, Some(1 << o.m));
        assert_eq!(o.lmis, Some((1 << (o.m + 1)) + 1));
    }
    assert!(m.energy_orders[0].m <= m.energy_orders[1].m);
    let report = m.markdown();
    assert!(report.contains("98 scheduling parameters") || report.contains("= 98 scheduling"));
}

/// The study's measurement (601 samples, 10 s budget); run with
/// `cargo test --release -p synth --test spatial_lpv -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_the_study_measurement() {
    let settings = SpatialLpvSettings::with_weights(paper_weights(7));
    let m = measure(&spart(), h_cm(), &study_trajectory(), &settings, &|s| {
        eprintln!("{s}")
    })
    .unwrap();
    println!("{}", m.markdown());
    println!(
        "{}",
        ron::ser::to_string_pretty(&m, ron::ser::PrettyConfig::default()).unwrap()
    );
}

/// The same with a static W_e (14-state vertex plants instead of 28), for a fit of the SDP
/// time against the LMI count where the dynamic W_e's first solve already exceeds the budget.
#[test]
#[ignore]
fn print_the_study_measurement_with_a_static_error_weight() {
    let mut weights = paper_weights(7);
    weights.w_e = WeightBlock::Repeat {
        size: 14,
        weight: ScalarWeight::Gain(1.0),
    };
    let settings = SpatialLpvSettings::with_weights(weights);
    let m = measure(&spart(), h_cm(), &study_trajectory(), &settings, &|s| {
        eprintln!("{s}")
    })
    .unwrap();
    println!("{}", m.markdown());
}
