//! The laws on the nominal reduced model: MB-PD cancels the dynamics exactly, so the error
//! obeys (7) without disturbances; MB-PD/H∞ with a zero controller is MB-PD; with a static
//! controller D_K its extra torque is −Ĥ D_K y, y = [e; ė].

use ffsms::{Parameters, ReducedModel};
use lti::{Matrix, StateSpace};
use nalgebra::{Matrix2x4, Vector2, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime::{
    ControlLaw, CoriolisTerm, Discretisation, JointMeasurement, JointReference, MbPdHinfLaw, MbPdLaw,
    NominalModel, PdGains,
};

fn nominal_model() -> ReducedModel {
    ReducedModel::new(&Parameters::nominal()).unwrap()
}

fn vec2(rng: &mut ChaCha8Rng, scale: f64) -> Vector2<f64> {
    Vector2::new(rng.random_range(-scale..scale), rng.random_range(-scale..scale))
}

fn random_signals(rng: &mut ChaCha8Rng) -> (JointMeasurement, JointReference) {
    let m = JointMeasurement {
        q: vec2(rng, 3.0),
        qd: vec2(rng, 1.0),
    };
    let r = JointReference {
        q: m.q + vec2(rng, 0.5),
        qd: m.qd + vec2(rng, 0.5),
        qdd: vec2(rng, 1.0),
    };
    (m, r)
}

fn random_gains(rng: &mut ChaCha8Rng) -> PdGains {
    let mut g = || rng.random_range(0.01..10.0);
    PdGains::new(&[g(), g()], &[g(), g()]).unwrap()
}

#[test]
fn mbpd_on_the_nominal_model_gives_the_error_dynamics_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let model = nominal_model();
    for _ in 0..200 {
        let h_cm = rng.random_range(-50.0..50.0);
        let gains = random_gains(&mut rng);
        let mut law = MbPdLaw::new(
            gains,
            NominalModel::new(model, h_cm, CoriolisTerm::Included).unwrap(),
        );
        let (m, r) = random_signals(&mut rng);
        let tau = law.step(&m, &r);
        let qdd = model.joint_accelerations(h_cm, &m.q, &m.qd, &tau).unwrap();
        // ë + K_D ė + K_P e = 0 with e = q_d − q, i.e. q̈ = q̈_d + K_D ė + K_P e.
        let (kp, kd) = (gains.kp(), gains.kd());
        for i in 0..2 {
            let (e, e_dot) = (r.q[i] - m.q[i], r.qd[i] - m.qd[i]);
            let expected = r.qdd[i] + kd[i] * e_dot + kp[i] * e;
            let residual = (qdd[i] - expected).abs();
            assert!(
                residual < 1e-12 * (1.0 + expected.abs()),
                "joint {i}: residual {residual:e}"
            );
        }
    }
}

#[test]
fn mbpd_without_coriolis_leaves_exactly_the_coriolis_disturbance() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let model = nominal_model();
    for _ in 0..100 {
        let h_cm = rng.random_range(-50.0..50.0);
        let gains = random_gains(&mut rng);
        let mut law = MbPdLaw::new(
            gains,
            NominalModel::new(model, h_cm, CoriolisTerm::Omitted).unwrap(),
        );
        let (m, r) = random_signals(&mut rng);
        let tau = law.step(&m, &r);
        let qdd = model.joint_accelerations(h_cm, &m.q, &m.qd, &tau).unwrap();
        let u = r.qdd + gains.kd().component_mul(&(r.qd - m.qd)) + gains.kp().component_mul(&(r.q - m.q));
        // With ĉ_h = 0: H (q̈ − u) = −c_h.
        let terms = model.terms(h_cm, &m.q, &m.qd);
        let residual = (terms.h * (qdd - u) + terms.c_h).norm();
        assert!(
            residual < 1e-10 * (1.0 + terms.c_h.norm() + (terms.h * u).norm()),
            "{residual:e}"
        );
    }
}

/// A 3-state controller with A stable, random B and C = 0, D = 0: its output is zero.
fn zero_output_controller(rng: &mut ChaCha8Rng) -> StateSpace {
    let a = Matrix::from_fn(3, 3, |i, j| {
        rng.random_range(-1.0..1.0) - if i == j { 4.0 } else { 0.0 }
    });
    let b = Matrix::from_fn(3, 4, |_, _| rng.random_range(-1.0..1.0));
    StateSpace::new(a, b, Matrix::zeros(2, 3), Matrix::zeros(2, 4)).unwrap()
}

#[test]
fn mbpd_hinf_with_a_zero_controller_is_mbpd() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let model = nominal_model();
    for method in [Discretisation::Tustin, Discretisation::Zoh] {
        let gains = random_gains(&mut rng);
        let nominal = NominalModel::new(model, 12.0, CoriolisTerm::Omitted).unwrap();
        let mut pd = MbPdLaw::new(gains, nominal);
        let k = zero_output_controller(&mut rng);
        let mut hinf = MbPdHinfLaw::new(gains, nominal, &k, 1e-3, method).unwrap();
        for _ in 0..50 {
            let (m, r) = random_signals(&mut rng);
            assert_eq!(hinf.step(&m, &r), pd.step(&m, &r));
        }
        assert_eq!((pd.kind(), hinf.kind()), ("mbpd", "mbpd_hinf"));
    }
}

#[test]
fn mbpd_hinf_with_a_static_controller_adds_minus_h_dk_y() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let model = nominal_model();
    let dk = Matrix2x4::from_fn(|_, _| rng.random_range(-3.0..3.0));
    let k = StateSpace::gain(Matrix::from_fn(2, 4, |i, j| dk[(i, j)]));
    for coriolis in [CoriolisTerm::Included, CoriolisTerm::Omitted] {
        let h_cm = rng.random_range(-50.0..50.0);
        let gains = random_gains(&mut rng);
        let nominal = NominalModel::new(model, h_cm, coriolis).unwrap();
        let mut pd = MbPdLaw::new(gains, nominal);
        let mut hinf = MbPdHinfLaw::new(gains, nominal, &k, 1e-2, Discretisation::default()).unwrap();
        assert_eq!(hinf.controller().order(), 0);
        for _ in 0..50 {
            let (m, r) = random_signals(&mut rng);
            let y = Vector4::new(
                r.q[0] - m.q[0],
                r.q[1] - m.q[1],
                r.qd[0] - m.qd[0],
                r.qd[1] - m.qd[1],
            );
            let expected = -(model.reduced_inertia(&m.q) * (dk * y));
            let got = hinf.step(&m, &r) - pd.step(&m, &r);
            let err = (got - expected).norm();
            assert!(err < 1e-12 * (1.0 + pd.step(&m, &r).norm()), "{err:e}");
        }
    }
}

#[test]
fn mbpd_hinf_on_the_nominal_model_gives_u_inf_on_the_right_of_the_error_dynamics() {
    // (13)/(14): ë + K_D ė + K_P e = u∞; with the static controller u∞ = D_K y.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let model = nominal_model();
    let dk = Matrix2x4::from_fn(|_, _| rng.random_range(-3.0..3.0));
    let k = StateSpace::gain(Matrix::from_fn(2, 4, |i, j| dk[(i, j)]));
    let h_cm = 20.0;
    let gains = random_gains(&mut rng);
    let nominal = NominalModel::new(model, h_cm, CoriolisTerm::Included).unwrap();
    let mut hinf = MbPdHinfLaw::new(gains, nominal, &k, 1e-2, Discretisation::Zoh).unwrap();
    for _ in 0..50 {
        let (m, r) = random_signals(&mut rng);
        let qdd = model
            .joint_accelerations(h_cm, &m.q, &m.qd, &hinf.step(&m, &r))
            .unwrap();
        let (e, e_dot) = (r.q - m.q, r.qd - m.qd);
        let e_ddot = r.qdd - qdd;
        let lhs = e_ddot + gains.kd().component_mul(&e_dot) + gains.kp().component_mul(&e);
        let u_inf = dk * Vector4::new(e[0], e[1], e_dot[0], e_dot[1]);
        assert!(
            (lhs - u_inf).norm() < 1e-11 * (1.0 + qdd.norm()),
            "{:e}",
            (lhs - u_inf).norm()
        );
    }
}
