//! The LPV/H∞ law (34)–(39): the polytopic coordinates (37)–(38) checked against the box's
//! corners, the PSM map against a hand computation, the blend (36) and its discretisation
//! against a backward-Euler reference written with nalgebra's LU, and the feedforward of (39)
//! against the forward dynamics (1).

use ffsms::{Parameters, QuasiLpv, ReducedModel};
use lti::discretize::DiscretizeError;
use lti::{Matrix, StateSpace};
use nalgebra::{Matrix2x4, Vector2, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runtime::{ControlLaw, JointMeasurement, JointReference, LpvHinfLaw, RuntimeError, SchedulingMap};

const H_CM: f64 = 25.0;
const DT: f64 = 1e-3;

fn model() -> ReducedModel {
    ReducedModel::new(&Parameters::nominal()).unwrap()
}

fn unit(i: usize) -> Vec<f64> {
    (0..8).map(|k| if k == i { 1.0 } else { 0.0 }).collect()
}

#[test]
fn scheduling_map_matches_a_hand_computation() {
    let means = [1.0, 2.0, 0.0, 0.0, 5.0, 0.0, 0.0, -1.0];
    let scales = [2.0, 4.0, 1.0, 1.0, 0.5, 0.0, 1.0, 10.0];
    let directions = vec![
        vec![1.0, 1.0, 0.0, 0.0, 0.0, 7.0, 0.0, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, -1.0],
    ];
    let map = SchedulingMap::new(&means, &scales, &[5], &directions, &[-1.0, -1.0], &[1.0, 1.0]).unwrap();
    assert_eq!(map.order(), 2);
    assert_eq!(map.lower(), [-1.0, -1.0]);
    assert_eq!(map.upper(), [1.0, 1.0]);
    let rho = [3.0, 4.0, 100.0, 100.0, 6.0, 1e9, 100.0, 9.0];
    let mut theta = [0.0; 2];
    map.theta_into(&rho, &mut theta);
    // θ₁ = (3 − 1)/2 + (4 − 2)/4 = 1.5 (ρ₆ is constant); θ₂ = 2 (6 − 5)/0.5 − (9 + 1)/10 = 3.
    assert_eq!(theta, [1.5, 3.0]);
    let mut wrong = [0.0; 3];
    map.theta_into(&rho, &mut wrong);
    assert!(wrong.iter().all(|v| v.is_nan()));
}

/// The arguments of `SchedulingMap::new`, valid until a test spoils one.
#[derive(Clone)]
struct MapData {
    means: Vec<f64>,
    scales: Vec<f64>,
    constant: Vec<usize>,
    directions: Vec<Vec<f64>>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl MapData {
    fn ok() -> Self {
        Self {
            means: vec![0.0; 8],
            scales: vec![1.0; 8],
            constant: vec![2],
            directions: vec![unit(0), unit(1)],
            lower: vec![-1.0, -1.0],
            upper: vec![1.0, 1.0],
        }
    }

    fn build(&self) -> Result<SchedulingMap, RuntimeError> {
        SchedulingMap::new(
            &self.means,
            &self.scales,
            &self.constant,
            &self.directions,
            &self.lower,
            &self.upper,
        )
    }
}

#[test]
fn scheduling_map_rejects_bad_data() {
    assert!(MapData::ok().build().is_ok());
    let mut d = MapData::ok();
    d.means.pop();
    assert!(matches!(
        d.build(),
        Err(RuntimeError::SchedulingLength {
            what: "means",
            expected: 8,
            found: 7
        })
    ));
    let mut d = MapData::ok();
    d.scales.push(1.0);
    assert!(matches!(
        d.build(),
        Err(RuntimeError::SchedulingLength {
            what: "scales",
            found: 9,
            ..
        })
    ));
    let mut d = MapData::ok();
    d.directions[1].pop();
    assert!(matches!(
        d.build(),
        Err(RuntimeError::DirectionLength {
            direction: 1,
            expected: 8,
            found: 7
        })
    ));
    for m in [0, 9] {
        let mut d = MapData::ok();
        d.directions = vec![unit(0); m];
        assert!(matches!(
            d.build(),
            Err(RuntimeError::SchedulingOrder { found, max: 8 }) if found == m
        ));
    }
    let mut d = MapData::ok();
    d.lower.push(0.0);
    assert!(matches!(
        d.build(),
        Err(RuntimeError::SchedulingLength {
            what: "lower",
            expected: 2,
            found: 3
        })
    ));
    let mut d = MapData::ok();
    d.upper.pop();
    assert!(matches!(
        d.build(),
        Err(RuntimeError::SchedulingLength { what: "upper", .. })
    ));
    for (lo, hi) in [(1.0, 1.0), (2.0, 1.0)] {
        let mut d = MapData::ok();
        d.lower[1] = lo;
        d.upper[1] = hi;
        assert!(matches!(
            d.build(),
            Err(RuntimeError::SchedulingBox { index: 1, .. })
        ));
    }
    let mut d = MapData::ok();
    d.constant.push(8);
    assert!(matches!(
        d.build(),
        Err(RuntimeError::ConstantIndex { index: 8, count: 8 })
    ));
    for bad in [0.0, -1.0] {
        let mut d = MapData::ok();
        d.scales[4] = bad;
        assert!(matches!(
            d.build(),
            Err(RuntimeError::SchedulingScale { index: 4, .. })
        ));
        // A constant component's scale is not used.
        let mut d = MapData::ok();
        d.scales[2] = bad;
        assert!(d.build().is_ok());
    }
    for bad in [f64::NAN, f64::INFINITY] {
        let mut cases = vec![MapData::ok(); 5];
        cases[0].means[3] = bad;
        cases[1].scales[3] = bad;
        cases[2].directions[0][3] = bad;
        cases[3].lower[0] = bad;
        cases[4].upper[0] = bad;
        for d in &cases {
            assert!(matches!(d.build(), Err(RuntimeError::NonFinite { .. })));
        }
    }
}

/// ρ at the measured state of `m`.
fn rho(m: &JointMeasurement) -> [f64; 8] {
    let x = Vector4::new(m.q[0], m.q[1], m.qd[0], m.qd[1]);
    QuasiLpv::new(model(), H_CM)
        .scheduling_parameters(&x)
        .unwrap()
        .into()
}

fn a_low(rho: &[f64; 8]) -> Matrix2x4<f64> {
    Matrix2x4::from_row_slice(rho)
}

fn measurement(q1: f64) -> JointMeasurement {
    JointMeasurement {
        q: Vector2::new(q1, 1.05),
        qd: Vector2::new(0.01, -0.02),
    }
}

fn reference(k: usize) -> JointReference {
    let t = k as f64 * DT;
    JointReference {
        q: Vector2::new(-0.25 + 0.1 * t, 1.06 - 0.05 * t * t),
        qd: Vector2::new(0.1, -0.1 * t),
        qdd: Vector2::new(0.0, -0.1),
    }
}

/// A map with θ = 0 at `center`: the first m of ρ₁ + ρ₂, ρ₄, ρ₇, ρ₈, each ρᵢ scaled by 5 % of its
/// value at the centre, in the box [−1, 1]^m; ρ₆ is marked constant.
fn map_around(center: &[f64; 8], m: usize) -> SchedulingMap {
    let scales: Vec<f64> = center.iter().map(|r| 0.05 * r.abs().max(1e-9)).collect();
    let directions = [
        vec![1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        unit(3),
        unit(6),
        unit(7),
    ];
    SchedulingMap::new(
        center,
        &scales,
        &[5],
        &directions[..m],
        &vec![-1.0; m],
        &vec![1.0; m],
    )
    .unwrap()
}

fn static_gain(d: [[f64; 4]; 2]) -> StateSpace {
    StateSpace::gain(Matrix::from_fn(2, 4, |i, j| d[i][j]))
}

fn third_order() -> StateSpace {
    StateSpace::from_rows(
        &[
            vec![0.0, 1.0, 0.0],
            vec![-25.0, -3.0, 0.5],
            vec![0.0, 0.0, -216.0],
        ],
        &[vec![0.0; 4], vec![1.0, 0.0, 0.3, 0.0], vec![0.0, -2.0, 0.0, 1.0]],
        &[vec![25.0, 0.0, 1.0], vec![0.0, 4.0, 40.0]],
        &[vec![0.7, 0.0, 0.0, 0.1], vec![0.0, 0.2, -0.3, 0.0]],
    )
    .unwrap()
}

/// Backward Euler of one continuous controller, written out with nalgebra's LU (a second
/// route to the law's in-place elimination).
struct BackwardEuler {
    lhs_inverse: nalgebra::DMatrix<f64>,
    b: nalgebra::DMatrix<f64>,
    c: nalgebra::DMatrix<f64>,
    d: nalgebra::DMatrix<f64>,
    x: nalgebra::DVector<f64>,
}

impl BackwardEuler {
    fn new(k: &StateSpace) -> Self {
        let na = |m: &Matrix| nalgebra::DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
        let n = k.nstates();
        let lhs = nalgebra::DMatrix::identity(n, n) - na(k.a()) * DT;
        Self {
            lhs_inverse: lhs.lu().try_inverse().unwrap(),
            b: na(k.b()),
            c: na(k.c()),
            d: na(k.d()),
            x: nalgebra::DVector::zeros(n),
        }
    }

    fn step(&mut self, e: &Vector4<f64>) -> Vector2<f64> {
        let e = nalgebra::DVector::from_column_slice(e.as_slice());
        let u = &self.c * &self.x + &self.d * &e;
        self.x = &self.lhs_inverse * (&self.x + &self.b * &e * DT);
        Vector2::new(u[0], u[1])
    }
}

#[test]
fn identical_vertices_blend_to_the_single_backward_euler_controller() {
    let centre = rho(&measurement(-0.26));
    let k = third_order();
    let zero = static_gain([[0.0; 4]; 2]);
    let mut law = LpvHinfLaw::new(model(), H_CM, map_around(&centre, 2), &vec![k.clone(); 4], DT).unwrap();
    let mut feedforward = LpvHinfLaw::new(model(), H_CM, map_around(&centre, 2), &vec![zero; 4], DT).unwrap();
    let mut single = BackwardEuler::new(&k);
    let (mut interior, mut clamped) = (0, 0);
    for step in 0..2000 {
        // q₁ sweeps ±0.06 rad: θ crosses the box and leaves it.
        let m = measurement(-0.26 + 0.06 * (step as f64 * 0.005).sin());
        let r = reference(step);
        let h_inv = model().reduced_inertia(&m.q).try_inverse().unwrap();
        let u_k = h_inv * (law.step(&m, &r) - feedforward.step(&m, &r));
        let (e, e_dot) = r.error(&m);
        let expected = single.step(&Vector4::new(e[0], e[1], e_dot[0], e_dot[1]));
        assert!(
            (u_k - expected).norm() <= 1e-12 * expected.norm().max(1.0),
            "step {step}: {u_k} vs {expected}"
        );
        if law.theta().iter().all(|t| t.abs() < 1.0) {
            interior += 1;
        } else {
            clamped += 1;
        }
        assert_eq!(law.vertex_weights().len(), 4);
    }
    assert!(
        interior > 100 && clamped > 100,
        "{interior} interior, {clamped} clamped"
    );
}

#[test]
fn the_feedforward_makes_the_nominal_error_dynamics_exact() {
    let model = model();
    let mut rng = ChaCha8Rng::seed_from_u64(39);
    let centre = rho(&measurement(-0.26));
    let zero = static_gain([[0.0; 4]; 2]);
    let mut law = LpvHinfLaw::new(model, H_CM, map_around(&centre, 1), &[zero.clone(), zero], DT).unwrap();
    let mut v = |s: f64| Vector2::new(rng.random_range(-s..s), rng.random_range(-s..s));
    for _ in 0..200 {
        let m = JointMeasurement {
            q: v(3.0),
            qd: v(0.5),
        };
        let r = JointReference {
            q: m.q + v(0.2),
            qd: m.qd + v(0.1),
            qdd: v(0.1),
        };
        let tau = law.step(&m, &r);
        let qdd = model.joint_accelerations(H_CM, &m.q, &m.qd, &tau).unwrap();
        let (e, e_dot) = r.error(&m);
        let expected = a_low(&rho(&m)) * Vector4::new(e[0], e[1], e_dot[0], e_dot[1]);
        let err = (r.qdd - qdd - expected).norm();
        assert!(err <= 1e-12, "{err:e} at q = {}, q̇ = {}", m.q, m.qd);
    }
}

#[test]
fn the_midpoint_of_two_vertices_averages_their_outputs() {
    let m = measurement(-0.26);
    let r = reference(0);
    let map = || map_around(&rho(&m), 1);
    let k0 = static_gain([[1.0, 0.0, 0.5, 0.0], [0.0, 2.0, 0.0, 0.7]]);
    let k1 = static_gain([[-3.0, 0.4, 0.0, 1.0], [0.2, 5.0, -1.0, 0.0]]);
    let first = |vertices: &[StateSpace]| {
        let mut law = LpvHinfLaw::new(model(), H_CM, map(), vertices, DT).unwrap();
        let tau = law.step(&m, &r);
        (tau, law.vertex_weights().to_vec())
    };
    let (mixed, weights) = first(&[k0.clone(), k1.clone()]);
    assert_eq!(weights, [0.5, 0.5]);
    let (tau0, _) = first(&[k0.clone(), k0]);
    let (tau1, _) = first(&[k1.clone(), k1]);
    let average = (tau0 + tau1) / 2.0;
    assert!(
        (mixed - average).norm() <= 1e-12 * average.norm(),
        "{mixed} vs {average}"
    );
    assert!((tau0 - tau1).norm() > 1e-3 * average.norm());
}

#[test]
fn reset_restarts_and_nan_input_gives_nan_torques() {
    let m = measurement(-0.26);
    let mut law = LpvHinfLaw::new(
        model(),
        H_CM,
        map_around(&rho(&m), 2),
        &vec![third_order(); 4],
        DT,
    )
    .unwrap();
    assert_eq!(law.kind(), "lpv_hinf");
    let first: Vec<_> = (0..20).map(|k| law.step(&m, &reference(k))).collect();
    law.reset();
    assert_eq!(law.theta(), [0.0, 0.0]);
    let again: Vec<_> = (0..20).map(|k| law.step(&m, &reference(k))).collect();
    assert_eq!(first, again);
    let mut bad = m;
    bad.qd[1] = f64::NAN;
    assert!(law.step(&bad, &reference(0)).iter().all(|t| !t.is_finite()));
}

#[test]
fn construction_rejects_bad_data() {
    let centre = rho(&measurement(-0.26));
    let k = third_order();
    let build = |m: usize, vertices: &[StateSpace], h_cm: f64, dt: f64| {
        LpvHinfLaw::new(model(), h_cm, map_around(&centre, m), vertices, dt)
    };
    assert!(build(2, &vec![k.clone(); 4], H_CM, DT).is_ok());
    assert!(matches!(
        build(2, &vec![k.clone(); 3], H_CM, DT),
        Err(RuntimeError::VertexCount {
            order: 2,
            expected: 4,
            found: 3
        })
    ));
    let err = build(3, &vec![k.clone(); 4], H_CM, DT).unwrap_err().to_string();
    assert!(err.contains('4') && err.contains('8'), "{err}");

    let two_inputs = StateSpace::from_rows(
        &[vec![-1.0]],
        &[vec![1.0, 0.0]],
        &[vec![1.0], vec![1.0]],
        &[vec![0.0; 2], vec![0.0; 2]],
    )
    .unwrap();
    assert!(matches!(
        build(1, &[k.clone(), two_inputs], H_CM, DT),
        Err(RuntimeError::VertexShape {
            vertex: 1,
            expected_inputs: 4,
            expected_outputs: 2,
            found_inputs: 2,
            found_outputs: 2
        })
    ));
    let static_k = static_gain([[1.0; 4]; 2]);
    assert!(matches!(
        build(1, &[k.clone(), static_k.clone()], H_CM, DT),
        Err(RuntimeError::VertexOrder {
            vertex: 1,
            expected: 3,
            found: 0
        })
    ));
    assert!(build(1, &[static_k.clone(), static_k], H_CM, DT).is_ok());
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            build(1, &[k.clone(), k.clone()], H_CM, dt),
            Err(RuntimeError::Discretisation(DiscretizeError::SamplePeriod { .. }))
        ));
    }
    for h_cm in [f64::NAN, f64::INFINITY] {
        assert!(matches!(
            build(1, &[k.clone(), k.clone()], h_cm, DT),
            Err(RuntimeError::NonFinite { what: "h_cm", .. })
        ));
    }
}

#[test]
fn a_stiff_vertex_pole_is_discretised_to_a_decaying_mode() {
    // u_K = 2e7 / (s + 2e7) e₁: backward Euler at 1 ms gives the pole r = 1/(1 + 2e4), so for
    // constant e = 0.01 the output is 0.01 (1 − r^k) (Tustin would give z ≈ −1).
    let stiff = StateSpace::from_rows(
        &[vec![-2e7]],
        &[vec![1.0, 0.0, 0.0, 0.0]],
        &[vec![2e7], vec![0.0]],
        &[vec![0.0; 4], vec![0.0; 4]],
    )
    .unwrap();
    let zero = StateSpace::from_rows(
        &[vec![-2e7]],
        &[vec![0.0; 4]],
        &[vec![0.0], vec![0.0]],
        &[vec![0.0; 4], vec![0.0; 4]],
    )
    .unwrap();
    let m = measurement(-0.26);
    let map = || map_around(&rho(&m), 1);
    let mut law = LpvHinfLaw::new(model(), H_CM, map(), &[stiff.clone(), stiff], DT).unwrap();
    let mut feedforward = LpvHinfLaw::new(model(), H_CM, map(), &[zero.clone(), zero], DT).unwrap();
    let r = JointReference {
        q: m.q + Vector2::new(0.01, 0.0),
        qd: m.qd,
        qdd: Vector2::zeros(),
    };
    let h_inv = model().reduced_inertia(&m.q).try_inverse().unwrap();
    let u_k: Vec<Vector2<f64>> = (0..5)
        .map(|_| h_inv * (law.step(&m, &r) - feedforward.step(&m, &r)))
        .collect();
    let r = 1.0 / (1.0 + 2e7 * DT);
    for (k, u) in u_k.iter().enumerate() {
        let expected = Vector2::new(0.01 * (1.0 - r.powi(k as i32)), 0.0);
        assert!((u - expected).norm() <= 1e-12, "step {k}: {u} vs {expected}");
    }
}

/// A second, different third-order controller with stiff and slow poles.
fn other_third_order() -> StateSpace {
    StateSpace::from_rows(
        &[vec![-3e6, 0.0, 1e3], vec![0.0, -0.5, 2.0], vec![0.0, -2.0, -0.5]],
        &[
            vec![3e6, 0.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0, 0.5],
            vec![0.2, 0.0, 1.0, 0.0],
        ],
        &[vec![1e3, 0.0, 1.0], vec![0.0, 2.0, -1.0]],
        &[vec![0.1, 0.0, 0.0, 0.2], vec![0.0, -0.4, 0.1, 0.0]],
    )
    .unwrap()
}

#[test]
fn at_a_frozen_interior_point_the_law_discretises_the_blended_controller() {
    // At the midpoint of two different vertices the law must act as backward Euler of
    // K = (K₀ + K₁)/2, not as the average of separately discretised K₀ and K₁.
    let m = measurement(-0.26);
    let map = || map_around(&rho(&m), 1);
    let (k0, k1) = (third_order(), other_third_order());
    let half =
        |a: &Matrix, b: &Matrix| Matrix::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + b[(i, j)]));
    let blended = StateSpace::new(
        half(k0.a(), k1.a()),
        half(k0.b(), k1.b()),
        half(k0.c(), k1.c()),
        half(k0.d(), k1.d()),
    )
    .unwrap();
    let zero = static_gain([[0.0; 4]; 2]);
    let mut law = LpvHinfLaw::new(model(), H_CM, map(), &[k0, k1], DT).unwrap();
    let mut feedforward = LpvHinfLaw::new(model(), H_CM, map(), &[zero.clone(), zero], DT).unwrap();
    let mut expected_law = BackwardEuler::new(&blended);
    let h_inv = model().reduced_inertia(&m.q).try_inverse().unwrap();
    for step in 0..500 {
        let r = reference(step);
        let u_k = h_inv * (law.step(&m, &r) - feedforward.step(&m, &r));
        assert_eq!(law.vertex_weights(), [0.5, 0.5]);
        let (e, e_dot) = r.error(&m);
        let expected = expected_law.step(&Vector4::new(e[0], e[1], e_dot[0], e_dot[1]));
        assert!(
            (u_k - expected).norm() <= 1e-11 * expected.norm().max(1.0),
            "step {step}: {u_k} vs {expected}"
        );
    }
}

#[test]
fn with_moving_weights_each_step_discretises_that_steps_blend() {
    // Two different vertices and q₁ sweeping the box: at every step the reference blends the
    // continuous vertices with the weights the law reports and takes one backward-Euler step.
    let centre = rho(&measurement(-0.26));
    let (k0, k1) = (third_order(), other_third_order());
    let zero = static_gain([[0.0; 4]; 2]);
    let map = || map_around(&centre, 1);
    let mut law = LpvHinfLaw::new(model(), H_CM, map(), &[k0.clone(), k1.clone()], DT).unwrap();
    let mut feedforward = LpvHinfLaw::new(model(), H_CM, map(), &[zero.clone(), zero], DT).unwrap();
    let mix = |w: &[f64], a: &Matrix, b: &Matrix| {
        Matrix::from_fn(a.nrows(), a.ncols(), |i, j| w[0] * a[(i, j)] + w[1] * b[(i, j)])
    };
    let mut x = nalgebra::DVector::<f64>::zeros(3);
    let mut distinct = 0;
    for step in 0..1000 {
        let m = measurement(-0.26 + 0.03 * (step as f64 * 0.01).sin());
        let r = reference(step);
        let h_inv = model().reduced_inertia(&m.q).try_inverse().unwrap();
        let u_k = h_inv * (law.step(&m, &r) - feedforward.step(&m, &r));
        let w = law.vertex_weights().to_vec();
        let k = StateSpace::new(
            mix(&w, k0.a(), k1.a()),
            mix(&w, k0.b(), k1.b()),
            mix(&w, k0.c(), k1.c()),
            mix(&w, k0.d(), k1.d()),
        )
        .unwrap();
        let mut reference_law = BackwardEuler::new(&k);
        reference_law.x = x.clone();
        let (e, e_dot) = r.error(&m);
        let expected = reference_law.step(&Vector4::new(e[0], e[1], e_dot[0], e_dot[1]));
        x = reference_law.x;
        assert!(
            (u_k - expected).norm() <= 1e-10 * expected.norm().max(1.0),
            "step {step}: {u_k} vs {expected}"
        );
        distinct += usize::from(w[0] > 0.05 && w[1] > 0.05);
    }
    assert!(distinct > 100, "{distinct} steps with both vertices weighing");
}

#[test]
fn after_a_nan_step_the_law_continues_as_if_it_had_not_happened() {
    let m = measurement(-0.26);
    let build = || {
        LpvHinfLaw::new(
            model(),
            H_CM,
            map_around(&rho(&m), 1),
            &[third_order(), other_third_order()],
            DT,
        )
        .unwrap()
    };
    let (mut law, mut twin) = (build(), build());
    for k in 0..10 {
        assert_eq!(law.step(&m, &reference(k)), twin.step(&m, &reference(k)));
    }
    let mut bad = m;
    bad.q[0] = f64::NAN;
    assert!(law.step(&bad, &reference(10)).iter().all(|t| t.is_nan()));
    assert!(law.vertex_weights().iter().all(|w| w.is_nan()));
    for k in 11..20 {
        assert_eq!(law.step(&m, &reference(k)), twin.step(&m, &reference(k)));
    }
}

#[test]
fn a_non_finite_vertex_entry_is_refused() {
    let centre = rho(&measurement(-0.26));
    let bad = static_gain([[f64::NAN, 0.0, 0.0, 0.0], [0.0; 4]]);
    let good = static_gain([[0.0; 4]; 2]);
    assert!(matches!(
        LpvHinfLaw::new(model(), H_CM, map_around(&centre, 1), &[good, bad], DT),
        Err(RuntimeError::NonFinite {
            what: "vertex controller entry",
            ..
        })
    ));
}
