//! The Cartesian laws on the nominal reduced model as the plant, q̈ = H⁻¹ (τ − c_h − g_h):
//! the end-effector acceleration r̈_E = J* q̈ + a_E, evaluated here from the ffsms kinematics,
//! makes the end-effector error obey (7) (MB-PD) and (14) (MB-PD/H∞) exactly; and the
//! singularity behaviour the module documents.

use ffsms::{Parameters, ReducedModel};
use lti::{Matrix, StateSpace};
use nalgebra::{Matrix2, Matrix2x4, Vector2, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime::{
    CartesianMbPdHinfLaw, CartesianMbPdLaw, CartesianMeasurement, CartesianReference, CoriolisTerm,
    Discretisation, NominalModel, PdGains, RuntimeError,
};

/// Threshold on |det J*| (m²) for these tests; the paper's arm has |det J*| up to about 3.7 m².
const MIN_DET: f64 = 1e-3;

fn nominal_model() -> ReducedModel {
    ReducedModel::new(&Parameters::nominal()).unwrap()
}

fn vec2(rng: &mut ChaCha8Rng, scale: f64) -> Vector2<f64> {
    Vector2::new(rng.random_range(-scale..scale), rng.random_range(-scale..scale))
}

fn random_gains(rng: &mut ChaCha8Rng) -> PdGains {
    let mut g = || rng.random_range(0.01..10.0);
    PdGains::new(&[g(), g()], &[g(), g()]).unwrap()
}

/// A random state with |det J*| ≥ 0.05 m² (well clear of the threshold) and a reference near
/// the end effector's actual motion.
fn random_signals(rng: &mut ChaCha8Rng, model: &ReducedModel) -> (CartesianMeasurement, CartesianReference) {
    loop {
        let m = CartesianMeasurement {
            theta0: rng.random_range(-3.0..3.0),
            q: vec2(rng, 3.0),
            qd: vec2(rng, 1.0),
        };
        if model
            .generalized_jacobian(m.theta0, &m.q)
            .jacobian
            .determinant()
            .abs()
            < 0.05
        {
            continue;
        }
        let r = CartesianReference {
            r: model.end_effector_position(m.theta0, &m.q) + vec2(rng, 0.3),
            rd: vec2(rng, 0.5),
            rdd: vec2(rng, 0.5),
        };
        return (m, r);
    }
}

/// The plant's answer to τ: q̈ from (1), then the end effector's r_E, ṙ_E, r̈_E.
struct EndEffector {
    r: Vector2<f64>,
    rd: Vector2<f64>,
    rdd: Vector2<f64>,
}

fn respond(model: &ReducedModel, h_cm: f64, m: &CartesianMeasurement, tau: &Vector2<f64>) -> EndEffector {
    let qdd = model.joint_accelerations(h_cm, &m.q, &m.qd, tau).unwrap();
    let g = model.generalized_jacobian(m.theta0, &m.q);
    EndEffector {
        r: model.end_effector_position(m.theta0, &m.q),
        rd: g.jacobian * m.qd + g.momentum_drift * h_cm,
        rdd: g.jacobian * qdd + model.end_effector_bias_acceleration(m.theta0, &m.q, &m.qd, h_cm),
    }
}

/// `r̈_d + K_D ė + K_P e` with `e = r_d − r_E`: the r̈_E that (7) demands.
fn demanded(gains: &PdGains, r: &CartesianReference, ee: &EndEffector) -> Vector2<f64> {
    r.rdd + gains.kd().component_mul(&(r.rd - ee.rd)) + gains.kp().component_mul(&(r.r - ee.r))
}

fn nonzero_h_cm(rng: &mut ChaCha8Rng) -> f64 {
    let magnitude = rng.random_range(1.0..50.0);
    if rng.random_bool(0.5) {
        magnitude
    } else {
        -magnitude
    }
}

#[test]
fn cartesian_mbpd_on_the_nominal_model_gives_the_end_effector_error_dynamics_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let model = nominal_model();
    for _ in 0..300 {
        let h_cm = nonzero_h_cm(&mut rng);
        let gains = random_gains(&mut rng);
        let nominal = NominalModel::new(model, h_cm, CoriolisTerm::Included).unwrap();
        let mut law = CartesianMbPdLaw::new(gains, nominal, MIN_DET).unwrap();
        let (m, r) = random_signals(&mut rng, &model);
        let tau = law.step(&m, &r).unwrap();
        let ee = respond(&model, h_cm, &m, &tau);
        // ë + K_D ė + K_P e = 0 ⇔ r̈_E = r̈_d + K_D ė + K_P e.
        let expected = demanded(&gains, &r, &ee);
        let residual = (ee.rdd - expected).norm();
        assert!(
            residual < 1e-10 * (1.0 + expected.norm()),
            "residual {residual:e}"
        );
    }
}

#[test]
fn stretched_arm_with_the_base_off_the_line_is_regular_and_tracks() {
    // q₂ = 0 with q₁ ≠ 0, π: the fixed-base Jacobian P_q is singular, J* is not.
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let model = nominal_model();
    let h_cm = 25.0;
    let gains = random_gains(&mut rng);
    let nominal = NominalModel::new(model, h_cm, CoriolisTerm::Included).unwrap();
    let mut law = CartesianMbPdLaw::new(gains, nominal, MIN_DET).unwrap();
    for q1 in [-2.0, -1.0, 0.5, 1.0, 2.0] {
        let m = CartesianMeasurement {
            theta0: 0.4,
            q: Vector2::new(q1, 0.0),
            qd: Vector2::new(0.1, -0.2),
        };
        let r = CartesianReference {
            r: model.end_effector_position(m.theta0, &m.q) + Vector2::new(0.05, -0.02),
            rd: Vector2::new(0.01, 0.02),
            rdd: Vector2::zeros(),
        };
        let tau = law.step(&m, &r).unwrap();
        let ee = respond(&model, h_cm, &m, &tau);
        let expected = demanded(&gains, &r, &ee);
        assert!((ee.rdd - expected).norm() < 1e-10 * (1.0 + expected.norm()));
    }
}

#[test]
fn collinear_configurations_are_reported_as_singular() {
    // At q = (0, 0) (stretched) and q = (0, π) (folded back) the joint-1 mount and both links
    // lie on the line through the base centre with direction θ₀, so every point of the chain
    // moves normal to that line: both columns of J* are parallel and det J* = 0.
    let model = nominal_model();
    let nominal = NominalModel::new(model, 25.0, CoriolisTerm::Included).unwrap();
    let gains = PdGains::new(&[0.002, 0.002], &[0.0906, 0.0906]).unwrap();
    let mut law = CartesianMbPdLaw::new(gains, nominal, MIN_DET).unwrap();
    let k = StateSpace::gain(Matrix::from_fn(2, 4, |i, j| (i + j) as f64));
    let mut hinf =
        CartesianMbPdHinfLaw::new(gains, nominal, MIN_DET, &k, 1e-2, Discretisation::Tustin).unwrap();
    for theta0 in [0.0, 0.7, -2.0] {
        for q in [Vector2::new(0.0, 0.0), Vector2::new(0.0, std::f64::consts::PI)] {
            let m = CartesianMeasurement {
                theta0,
                q,
                qd: Vector2::new(0.01, 0.02),
            };
            let r = CartesianReference {
                r: model.end_effector_position(theta0, &q) + Vector2::new(0.1, 0.1),
                rd: Vector2::zeros(),
                rdd: Vector2::zeros(),
            };
            for err in [law.step(&m, &r).unwrap_err(), hinf.step(&m, &r).unwrap_err()] {
                assert_eq!(err.q, [q[0], q[1]]);
                assert_eq!(err.min_det, MIN_DET);
                assert!(err.det.abs() < 1e-12, "det J* = {:e}", err.det);
            }
        }
    }
}

#[test]
fn the_threshold_separates_errors_from_torques() {
    // Approaching the singularity along q₁ = 0: an error exactly when |det J*| < min_det.
    let model = nominal_model();
    let nominal = NominalModel::new(model, -10.0, CoriolisTerm::Omitted).unwrap();
    let gains = PdGains::new(&[1.0, 1.0], &[2.0, 2.0]).unwrap();
    let min_det = 0.05;
    let mut law = CartesianMbPdLaw::new(gains, nominal, min_det).unwrap();
    let (mut below, mut above) = (0, 0);
    for k in 1..=40 {
        let q = Vector2::new(0.0, 0.01 * k as f64);
        let det = model.generalized_jacobian(0.2, &q).jacobian.determinant();
        let m = CartesianMeasurement {
            theta0: 0.2,
            q,
            qd: Vector2::zeros(),
        };
        let r = CartesianReference {
            r: model.end_effector_position(0.2, &q),
            rd: Vector2::zeros(),
            rdd: Vector2::zeros(),
        };
        match law.step(&m, &r) {
            Ok(tau) => {
                assert!(det.abs() >= min_det && tau.iter().all(|t| t.is_finite()));
                above += 1;
            }
            Err(e) => {
                assert!(det.abs() < min_det);
                assert_eq!(e.det, det);
                below += 1;
            }
        }
    }
    assert!(below > 0 && above > 0, "{below} below, {above} above");
}

#[test]
fn cartesian_mbpd_without_coriolis_leaves_exactly_the_coriolis_disturbance() {
    // With ĉ_h = 0: H (q̈ − q̈_cmd) = −c_h, so r̈_E − demanded = −J* H⁻¹ c_h.
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let model = nominal_model();
    for _ in 0..100 {
        let h_cm = nonzero_h_cm(&mut rng);
        let gains = random_gains(&mut rng);
        let nominal = NominalModel::new(model, h_cm, CoriolisTerm::Omitted).unwrap();
        let mut law = CartesianMbPdLaw::new(gains, nominal, MIN_DET).unwrap();
        let (m, r) = random_signals(&mut rng, &model);
        let ee = respond(&model, h_cm, &m, &law.step(&m, &r).unwrap());
        let t = model.terms(h_cm, &m.q, &m.qd);
        let j = model.generalized_jacobian(m.theta0, &m.q).jacobian;
        let disturbance = -(j * t.h.cholesky().unwrap().solve(&t.c_h));
        let residual = (ee.rdd - demanded(&gains, &r, &ee) - disturbance).norm();
        assert!(
            residual < 1e-10 * (1.0 + ee.rdd.norm() + disturbance.norm()),
            "{residual:e}"
        );
    }
}

#[test]
fn cartesian_mbpd_hinf_puts_u_inf_on_the_right_of_the_end_effector_error_dynamics() {
    // (14) in end-effector coordinates: ë + K_D ė + K_P e = u∞, here u∞ = D_K [e; ė].
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let model = nominal_model();
    let dk = Matrix2x4::from_fn(|_, _| rng.random_range(-3.0..3.0));
    let k = StateSpace::gain(Matrix::from_fn(2, 4, |i, j| dk[(i, j)]));
    for method in [Discretisation::Tustin, Discretisation::Zoh] {
        let h_cm = nonzero_h_cm(&mut rng);
        let gains = random_gains(&mut rng);
        let nominal = NominalModel::new(model, h_cm, CoriolisTerm::Included).unwrap();
        let mut law = CartesianMbPdHinfLaw::new(gains, nominal, MIN_DET, &k, 1e-2, method).unwrap();
        assert_eq!(law.controller().order(), 0);
        for _ in 0..100 {
            let (m, r) = random_signals(&mut rng, &model);
            let ee = respond(&model, h_cm, &m, &law.step(&m, &r).unwrap());
            let (e, e_dot) = (r.r - ee.r, r.rd - ee.rd);
            let lhs = (r.rdd - ee.rdd) + gains.kd().component_mul(&e_dot) + gains.kp().component_mul(&e);
            let u_inf = dk * Vector4::new(e[0], e[1], e_dot[0], e_dot[1]);
            let residual = (lhs - u_inf).norm();
            assert!(
                residual < 1e-10 * (1.0 + ee.rdd.norm() + u_inf.norm()),
                "{residual:e}"
            );
        }
    }
}

#[test]
fn cartesian_mbpd_hinf_with_a_dynamic_controller_feeds_it_the_end_effector_error() {
    // A first-order lag per channel, ẋ = p x + e, u∞ = x: replaying its ZOH recursion by hand
    // on the e the law sees gives the same torques.
    let model = nominal_model();
    let h_cm = 30.0;
    let nominal = NominalModel::new(model, h_cm, CoriolisTerm::Included).unwrap();
    let gains = PdGains::new(&[0.5, 0.8], &[1.2, 1.5]).unwrap();
    let pole = -2.0;
    let dt = 0.05;
    let a = Matrix::from_fn(2, 2, |i, j| if i == j { pole } else { 0.0 });
    let b = Matrix::from_fn(2, 4, |i, j| if j == i { 1.0 } else { 0.0 });
    let c = Matrix::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
    let k = StateSpace::new(a, b, c, Matrix::zeros(2, 4)).unwrap();
    let mut law = CartesianMbPdHinfLaw::new(gains, nominal, MIN_DET, &k, dt, Discretisation::Zoh).unwrap();
    let mut pd = CartesianMbPdLaw::new(gains, nominal, MIN_DET).unwrap();
    // ZOH of ẋ = p x + e: x⁺ = e^{p dt} x + (e^{p dt} − 1)/p · e.
    let (ad, bd) = ((pole * dt).exp(), ((pole * dt).exp() - 1.0) / pole);
    let mut x = Vector2::zeros();
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    for _ in 0..20 {
        let (m, r) = random_signals(&mut rng, &model);
        let tau = law.step(&m, &r).unwrap();
        // u∞ = x enters as −Ĥ J*⁻¹ u∞ against the MB-PD torque.
        let j: Matrix2<f64> = model.generalized_jacobian(m.theta0, &m.q).jacobian;
        let expected = pd.step(&m, &r).unwrap() - model.reduced_inertia(&m.q) * j.try_inverse().unwrap() * x;
        assert!(
            (tau - expected).norm() < 1e-9 * (1.0 + tau.norm()),
            "{tau} vs {expected}"
        );
        let ee = respond(&model, h_cm, &m, &tau);
        x = ad * x + bd * (r.r - ee.r);
    }
    law.reset();
    assert!(law.controller().state().iter().all(|v| *v == 0.0));
}

#[test]
fn an_invalid_singularity_threshold_is_an_error() {
    let model = nominal_model();
    let nominal = NominalModel::new(model, 1.0, CoriolisTerm::Included).unwrap();
    let gains = PdGains::new(&[1.0, 1.0], &[1.0, 1.0]).unwrap();
    let k = StateSpace::gain(Matrix::zeros(2, 4));
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let expected = RuntimeError::SingularityThreshold { value: bad };
        let pd = CartesianMbPdLaw::new(gains, nominal, bad).unwrap_err();
        let hinf =
            CartesianMbPdHinfLaw::new(gains, nominal, bad, &k, 1e-2, Discretisation::Tustin).unwrap_err();
        for err in [pd, hinf] {
            // NaN ≠ NaN: compare the variant and the message instead.
            assert!(matches!(err, RuntimeError::SingularityThreshold { .. }));
            assert_eq!(err.to_string(), expected.to_string());
        }
    }
}
