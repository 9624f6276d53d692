//! Identities of the spatial free-floating robot checked by independent routes: the
//! reference in `spatial_common` (plain rotations, the geometric velocity formula,
//! Newton–Euler balances of the system and its subtrees) against the reduced model, the full
//! model and the generalized Jacobian, and the planar model of the paper as a special case.

mod spatial_common;

use ffsms::nalgebra::{DVector, Matrix3, UnitQuaternion, Vector2, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel,
};
use ffsms::{Parameters, ReducedModel};
use spatial_common::{
    attitude, attitude_matrix, finite_difference_velocities, hat, pose, quaternion_matrix, rel, rel_max, rng,
    rodrigues, spart, sym, syms, vec3,
};

/// A random state of SPART's arm.
struct Case {
    attitude: UnitQuaternion<f64>,
    r0: Vector3<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    h_cm: Vector3<f64>,
    tau: Vec<f64>,
}

fn case(r: &mut rand_chacha::ChaCha8Rng, n: usize) -> Case {
    Case {
        attitude: attitude(r),
        r0: vec3(r, 3.0),
        q: syms(r, n, std::f64::consts::PI),
        qd: syms(r, n, 0.5),
        h_cm: vec3(r, 20.0),
        tau: syms(r, n, 5.0),
    }
}

/// ‖a − b‖ / max(‖b‖, floor).
fn rel_floor(a: &[f64], b: &[f64], floor: f64) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    let n: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    d / n.max(floor)
}

/// The running maximum of an error, with its name, printed once per test.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn record(&mut self, what: &'static str, err: f64, tol: f64, context: &dyn Fn() -> String) {
        assert!(err <= tol, "{what}: {err:e} > {tol:e} at {}", context());
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, e)) => *e = e.max(err),
            None => self.0.push((what, err)),
        }
    }

    fn print(&self, test: &str) {
        for (what, err) in &self.0 {
            eprintln!("{test}: max {what} = {err:.3e}");
        }
    }
}

const N: usize = 7;
/// Offsets in the full model's state for N joints.
const OMEGA_B: usize = 12 + N;
const QD: usize = 15 + N;

#[test]
fn reference_velocities_agree_with_finite_differences_of_positions() {
    // Checks the reference against itself by a second route, and its quaternion formula
    // against nalgebra's, so that the other tests stand on it.
    let robot = spart();
    let mut r = rng(1);
    let mut worst = Worst::default();
    for _ in 0..5 {
        let c = case(&mut r, N);
        let rot = attitude_matrix(&c.attitude);
        let na = c.attitude.to_rotation_matrix().into_inner();
        worst.record("|R(quat) - nalgebra|", (rot - na).abs().max(), 1e-15, &|| {
            format!("{:?}", c.attitude)
        });
        let (w0, v0) = (vec3(&mut r, 0.1), vec3(&mut r, 0.2));
        let p = pose(&robot, &rot, &c.r0, &c.q);
        let geo = p.velocities(&w0, &v0, &c.qd);
        let fd = finite_difference_velocities(&robot, &rot, &c.r0, &c.q, &w0, &v0, &c.qd, 1e-5);
        for b in 0..p.bodies() {
            let scale = geo
                .v
                .iter()
                .chain(&geo.omega)
                .map(|v| v.norm())
                .fold(0.0, f64::max);
            let ctx = || format!("body {b}, q = {:?}", c.q);
            worst.record(
                "geometric vs FD velocity",
                (geo.v[b] - fd.v[b]).norm() / scale,
                1e-8,
                &ctx,
            );
            worst.record(
                "geometric vs FD angular velocity",
                (geo.omega[b] - fd.omega[b]).norm() / scale,
                1e-8,
                &ctx,
            );
        }
        // The quaternion derivative ½ q ⊗ (0, ω_b) turns into Ṙ = [ω₀] R through the written-out
        // matrix (a central difference with a unit step is exact: the matrix is quadratic in q).
        let quat = c.attitude.quaternion();
        let wb = rot.transpose() * w0;
        let rate = quat * ffsms::nalgebra::Quaternion::from_imag(wb) * 0.5;
        let at = |s: f64| {
            quaternion_matrix([
                quat.w + s * rate.w,
                quat.i + s * rate.i,
                quat.j + s * rate.j,
                quat.k + s * rate.k,
            ])
        };
        let r_dot = at(0.5) - at(-0.5);
        worst.record(
            "quaternion rate vs [w0] R",
            (r_dot - hat(&w0) * rot).abs().max() / w0.norm(),
            1e-12,
            &|| String::new(),
        );
    }
    worst.print("reference");
}

#[test]
fn momentum_elimination_gives_the_reference_energy_and_momenta() {
    let robot = spart();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(2);
    let mut worst = Worst::default();
    for _ in 0..20 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let p = pose(&robot, &attitude_matrix(&c.attitude), &c.r0, &c.q);
        let reference = p.reduced(&c.h_cm, &c.qd);
        let reference_zero = p.reduced(&Vector3::zeros(), &c.qd);
        // h_cm = 0: T = ½ q̇ᵀ H* q̇, P = 0, h = 0.
        let t = model
            .terms(&c.attitude, &Vector3::zeros(), &c.q, &c.qd)
            .unwrap()
            .clone();
        let qd = DVector::from_column_slice(&c.qd);
        let half = 0.5 * qd.dot(&(&t.h * &qd));
        let totals = p.totals(&p.velocities(&t.omega0, &t.v0, &c.qd));
        worst.record(
            "T vs 1/2 qd'H*qd (h = 0)",
            (totals.energy - half).abs() / half,
            1e-12,
            &ctx,
        );
        worst.record(
            "|P| (h = 0)",
            totals.linear.norm() / totals.linear_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "|h_cm| (h = 0)",
            totals.angular.norm() / totals.angular_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "H* vs reference",
            rel_max(t.h.as_slice(), reference.h.as_slice()),
            1e-12,
            &ctx,
        );
        let base = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        let base_ref = [reference_zero.omega0.as_slice(), reference_zero.v0.as_slice()].concat();
        worst.record(
            "base velocity vs reference (h = 0)",
            rel(&base, &base_ref),
            1e-12,
            &ctx,
        );
        // h_cm ≠ 0: P = 0, h = h_cm, T = ½ q̇ᵀ H* q̇ + ½ h_cmᵀ I_lock⁻¹ h_cm.
        let t = model.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        let totals = p.totals(&p.velocities(&t.omega0, &t.v0, &c.qd));
        let energy = half + 0.5 * c.h_cm.dot(&(p.locked_inertia().try_inverse().unwrap() * c.h_cm));
        worst.record(
            "T vs 1/2 qd'H*qd + 1/2 h'I^-1 h",
            (totals.energy - energy).abs() / energy,
            1e-12,
            &ctx,
        );
        worst.record(
            "|P| (h != 0)",
            totals.linear.norm() / totals.linear_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "|h - h_cm| (h != 0)",
            (totals.angular - c.h_cm).norm() / (totals.angular_scale + c.h_cm.norm()),
            1e-12,
            &ctx,
        );
        let base = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        let base_ref = [reference.omega0.as_slice(), reference.v0.as_slice()].concat();
        worst.record(
            "base velocity vs reference (h != 0)",
            rel(&base, &base_ref),
            1e-12,
            &ctx,
        );
    }
    worst.print("momentum elimination");
}

#[test]
fn reduced_inertia_is_symmetric_positive_definite() {
    let robot = spart();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(3);
    let mut smallest = f64::INFINITY;
    let mut asymmetry = 0.0f64;
    for _ in 0..20 {
        let q = syms(&mut r, N, std::f64::consts::PI);
        let h = model.reduced_inertia(&q).unwrap().clone();
        let a = (&h - h.transpose()).abs().max() / h.abs().max();
        assert!(a <= 1e-14, "asymmetry {a:e} at q = {q:?}");
        asymmetry = asymmetry.max(a);
        let eig = h.clone().symmetric_eigen().eigenvalues;
        let ratio = eig.min() / eig.max();
        assert!(eig.min() > 0.0 && ratio > 1e-6, "eigenvalues {eig} at q = {q:?}");
        assert!(h.cholesky().is_some());
        smallest = smallest.min(ratio);
    }
    eprintln!("H*: max asymmetry {asymmetry:.3e}, min eigenvalue / max eigenvalue {smallest:.3e}");
}

#[test]
fn terms_are_invariant_under_a_common_rotation_of_attitude_and_momentum() {
    let robot = spart();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(4);
    let mut worst = Worst::default();
    let mut least_dependence = f64::INFINITY;
    for _ in 0..10 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let turn = attitude(&mut r);
        let turned = turn * c.attitude;
        let (r1, r2) = (attitude_matrix(&c.attitude), attitude_matrix(&turned));
        // h_cm = 0: nothing depends on the attitude; the base velocity is the same in base axes.
        let a = model
            .terms(&c.attitude, &Vector3::zeros(), &c.q, &c.qd)
            .unwrap()
            .clone();
        let b = model
            .terms(&turned, &Vector3::zeros(), &c.q, &c.qd)
            .unwrap()
            .clone();
        worst.record(
            "c_h(R) vs c_h(QR), h = 0",
            rel(b.c_h.as_slice(), a.c_h.as_slice()),
            1e-14,
            &ctx,
        );
        assert!(
            a.g_h.iter().chain(b.g_h.iter()).all(|g| *g == 0.0),
            "g_h at h = 0: {}",
            a.g_h
        );
        worst.record(
            "H*(R) vs H*(QR)",
            rel(b.h.as_slice(), a.h.as_slice()),
            1e-15,
            &ctx,
        );
        let body_a = [
            (r1.transpose() * a.omega0).as_slice(),
            (r1.transpose() * a.v0).as_slice(),
        ]
        .concat();
        let body_b = [
            (r2.transpose() * b.omega0).as_slice(),
            (r2.transpose() * b.v0).as_slice(),
        ]
        .concat();
        worst.record(
            "base twist in base axes, h = 0",
            rel(&body_b, &body_a),
            1e-13,
            &ctx,
        );
        // h_cm ≠ 0: (R, h) and (Q R, Q h) are the same state seen from a turned inertial frame.
        let qm = attitude_matrix(&turn);
        let a = model.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        let b = model.terms(&turned, &(qm * c.h_cm), &c.q, &c.qd).unwrap().clone();
        worst.record(
            "c_h(R, h) vs c_h(QR, Qh)",
            rel(b.c_h.as_slice(), a.c_h.as_slice()),
            1e-12,
            &ctx,
        );
        worst.record(
            "g_h(R, h) vs g_h(QR, Qh)",
            rel(b.g_h.as_slice(), a.g_h.as_slice()),
            1e-12,
            &ctx,
        );
        let turned_base = [(qm * a.omega0).as_slice(), (qm * a.v0).as_slice()].concat();
        let base_b = [b.omega0.as_slice(), b.v0.as_slice()].concat();
        worst.record("omega0, v0 turn with Q", rel(&base_b, &turned_base), 1e-12, &ctx);
        // Not vacuous: turning the attitude alone changes g_h.
        let alone = model.terms(&turned, &c.h_cm, &c.q, &c.qd).unwrap();
        let dependence = rel(alone.g_h.as_slice(), a.g_h.as_slice());
        assert!(
            dependence > 1e-3,
            "g_h barely depends on the attitude ({dependence:e})"
        );
        least_dependence = least_dependence.min(dependence);
    }
    worst.print("invariance");
    eprintln!("invariance: g_h(QR, h) vs g_h(R, h) differs by at least {least_dependence:.3e} (relative)");
}

#[test]
fn reduced_full_and_newton_euler_dynamics_agree() {
    let robot = spart();
    let mut reduced = SpatialReducedModel::new(&robot).unwrap();
    let mut full = SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    assert_eq!(full.state_len(), 17 + 2 * N);
    let mut r = rng(5);
    let mut worst = Worst::default();
    let mut dx = vec![0.0; full.state_len()];
    for _ in 0..10 {
        let c = case(&mut r, N);
        let ctx = || {
            format!(
                "q = {:?}, qd = {:?}, h = {:?}, tau = {:?}",
                c.q, c.qd, c.h_cm, c.tau
            )
        };
        let ic = SpatialInitialConditions::at_rest(c.attitude, c.q.clone(), c.qd.clone(), c.h_cm);
        let x = full.consistent_state(&ic).unwrap();
        full.state_derivative(x.as_slice(), &c.tau, &mut dx).unwrap();
        let mut qdd = vec![0.0; N];
        let omega0_dot = reduced
            .joint_accelerations(&c.attitude, &c.h_cm, &c.q, &c.qd, &c.tau, &mut qdd)
            .unwrap();
        let t = reduced.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        // Full against reduced.
        worst.record("qdd full vs reduced", rel_max(&dx[QD..QD + N], &qdd), 1e-10, &ctx);
        let rot = quaternion_matrix([x[3], x[4], x[5], x[6]]);
        let omega_dot_full = rot * Vector3::from_column_slice(&dx[OMEGA_B..OMEGA_B + 3]);
        worst.record(
            "omega0_dot full vs reduced",
            rel(omega_dot_full.as_slice(), omega0_dot.as_slice()),
            1e-10,
            &ctx,
        );
        let (w_full, v_full) = full.base_velocity(x.as_slice()).unwrap();
        let base_full = [w_full.as_slice(), v_full.as_slice()].concat();
        let base_red = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        worst.record(
            "base velocity full vs reduced",
            rel(&base_full, &base_red),
            1e-12,
            &ctx,
        );
        let w_state = rot * Vector3::from_column_slice(&x.as_slice()[OMEGA_B..OMEGA_B + 3]);
        worst.record(
            "R omega_b of the state vs omega0",
            rel(w_state.as_slice(), t.omega0.as_slice()),
            1e-12,
            &ctx,
        );
        assert!(dx[..3].iter().chain(&dx[9 + N..12 + N]).all(|v| *v == 0.0));
        // The attitude rate of the state derivative is Ṙ = [ω₀] R (exact central difference of
        // the quadratic quaternion matrix).
        let along = |s: f64| quaternion_matrix(std::array::from_fn(|i| x[3 + i] + s * dx[3 + i]));
        let r_dot = along(0.5) - along(-0.5);
        worst.record(
            "attitude rate of the full model vs [omega0] R",
            (r_dot - hat(&t.omega0) * rot).abs().max() / t.omega0.norm(),
            1e-12,
            &ctx,
        );
        // The full state against the reference: centre of mass at the origin, P = 0, h = h_cm.
        let r0 = full.base_position(x.as_slice()).unwrap();
        let p = pose(&robot, &rot, &r0, &c.q);
        worst.record(
            "|C| of the full state",
            p.centre_of_mass().norm() / r0.norm(),
            1e-14,
            &ctx,
        );
        let totals = p.totals(&p.velocities(&w_full, &v_full, &c.qd));
        worst.record(
            "|P| of the full state",
            totals.linear.norm() / totals.linear_scale,
            1e-12,
            &ctx,
        );
        worst.record(
            "|h - h_cm| of the full state",
            (totals.angular - c.h_cm).norm() / (totals.angular_scale + c.h_cm.norm()),
            1e-12,
            &ctx,
        );
        // Both against Newton–Euler on the reference, with its own base velocity.
        let reference = p.reduced(&c.h_cm, &c.qd);
        let (w_dot_ref, _, qdd_ref) = p.forward_dynamics(&reference.omega0, &reference.v0, &c.qd, &c.tau);
        worst.record(
            "qdd reduced vs Newton-Euler",
            rel_max(&qdd, qdd_ref.as_slice()),
            1e-10,
            &ctx,
        );
        worst.record(
            "omega0_dot reduced vs Newton-Euler",
            rel(omega0_dot.as_slice(), w_dot_ref.as_slice()),
            1e-10,
            &ctx,
        );
        // c_h + g_h = τ − H* q̈ and g_h = −H* q̈ at q̇ = 0, τ = 0, with the reference's H*.
        let tau = DVector::from_column_slice(&c.tau);
        let bias_ref = &tau - &reference.h * &qdd_ref;
        let bias = &t.c_h + &t.g_h;
        worst.record(
            "c_h + g_h vs Newton-Euler",
            rel(bias.as_slice(), bias_ref.as_slice()),
            1e-10,
            &ctx,
        );
        let at_rest = p.reduced(&c.h_cm, &[0.0; N]);
        let (_, _, qdd_rest) = p.forward_dynamics(&at_rest.omega0, &at_rest.v0, &[0.0; N], &[0.0; N]);
        let g_ref = -(&reference.h * &qdd_rest);
        worst.record(
            "g_h vs Newton-Euler",
            rel(t.g_h.as_slice(), g_ref.as_slice()),
            1e-9,
            &ctx,
        );
    }
    worst.print("dynamics");
}

#[test]
fn generalized_jacobian_gives_the_reference_end_effector_velocity() {
    let robot = spart();
    let ee = robot.end_effector_frame().unwrap().clone();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(6);
    let mut worst = Worst::default();
    for _ in 0..10 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let p = pose(&robot, &attitude_matrix(&c.attitude), &c.r0, &c.q);
        let (p_e, _) = p.frame(&ee);
        let j = model
            .generalized_jacobian(&c.attitude, &c.h_cm, &c.q)
            .unwrap()
            .clone();
        let t = model.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        let qd = DVector::from_column_slice(&c.qd);
        let v = &j.linear * &qd + j.drift_linear;
        let w = &j.angular * &qd + j.drift_angular;
        let v_ref = p.point_velocity(ee.body, &p_e, &t.omega0, &t.v0, &c.qd);
        let w_ref = p.angular_velocity(ee.body, &t.omega0, &c.qd);
        worst.record(
            "J* qd + drift vs v_E",
            rel(v.as_slice(), v_ref.as_slice()),
            1e-12,
            &ctx,
        );
        worst.record(
            "J*_w qd + drift vs omega_E",
            rel(w.as_slice(), w_ref.as_slice()),
            1e-12,
            &ctx,
        );
        let position = p_e - p.centre_of_mass();
        worst.record(
            "position vs p_E - C",
            rel(j.position.as_slice(), position.as_slice()),
            1e-13,
            &ctx,
        );
        // Column by column (h_cm = 0, unit rates) and the drift alone (q̇ = 0), with the
        // reference's own base velocity.
        for k in 0..N {
            let mut unit = vec![0.0; N];
            unit[k] = 1.0;
            let base = p.reduced(&Vector3::zeros(), &unit);
            let v_k = p.point_velocity(ee.body, &p_e, &base.omega0, &base.v0, &unit);
            let w_k = p.angular_velocity(ee.body, &base.omega0, &unit);
            let col: Vec<f64> = j
                .linear
                .column(k)
                .iter()
                .chain(j.angular.column(k).iter())
                .copied()
                .collect();
            let want = [v_k.as_slice(), w_k.as_slice()].concat();
            worst.record("J* column vs reference", rel(&col, &want), 1e-12, &ctx);
        }
        let base = p.reduced(&c.h_cm, &[0.0; N]);
        let drift_v = p.point_velocity(ee.body, &p_e, &base.omega0, &base.v0, &[0.0; N]);
        let drift = [j.drift_linear.as_slice(), j.drift_angular.as_slice()].concat();
        let want = [drift_v.as_slice(), base.omega0.as_slice()].concat();
        worst.record("drift vs reference", rel(&drift, &want), 1e-12, &ctx);
    }
    worst.print("jacobian");
}

#[test]
fn end_effector_velocity_matches_a_full_model_trajectory() {
    // ṗ_E and ω_E by central differences of the reference end-effector position and
    // orientation along RK4 steps of the full model (Richardson-extrapolated over dt and
    // dt/2) against J* q̇ + drift; the same for the base origin against the base velocity.
    let robot = spart();
    let ee = robot.end_effector_frame().unwrap().clone();
    let mut model = SpatialReducedModel::new(&robot).unwrap();
    let mut full = SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    let mut rk = ffsms::spatial::SpatialRk4::new(full.state_len());
    let mut r = rng(7);
    let mut worst = Worst::default();
    for _ in 0..3 {
        let c = case(&mut r, N);
        let ctx = || format!("q = {:?}, qd = {:?}, h = {:?}", c.q, c.qd, c.h_cm);
        let ic = SpatialInitialConditions::at_rest(c.attitude, c.q.clone(), c.qd.clone(), c.h_cm);
        let x0 = full.consistent_state(&ic).unwrap();
        let mut positions = |full: &mut SpatialFullModel, dt: f64| {
            let mut torque = vec![0.0; N];
            let mut x = x0.as_slice().to_vec();
            let tau = c.tau.clone();
            full.rk4_step(
                &mut rk,
                &mut |_, _, out: &mut [f64]| out.copy_from_slice(&tau),
                &mut torque,
                0.0,
                &mut x,
                dt,
            )
            .unwrap();
            let r0 = full.base_position(&x).unwrap();
            let rot = quaternion_matrix([x[3], x[4], x[5], x[6]]);
            let p = pose(&robot, &rot, &r0, full.joint_angles(&x).unwrap());
            let (p_e, r_e) = p.frame(&ee);
            (p_e, r_e, r0)
        };
        let mut derivative = |full: &mut SpatialFullModel, dt: f64| {
            let (plus, r_plus, b_plus) = positions(full, dt);
            let (minus, r_minus, b_minus) = positions(full, -dt);
            let s = 2.0 * dt;
            ((plus - minus) / s, (r_plus - r_minus) / s, (b_plus - b_minus) / s)
        };
        let (d1, rd1, b1) = derivative(&mut full, 5e-4);
        let (d2, rd2, b2) = derivative(&mut full, 2.5e-4);
        let v_fd = (4.0 * d2 - d1) / 3.0;
        let v0_fd = (4.0 * b2 - b1) / 3.0;
        let (_, r_e, _) = positions(&mut full, 0.0);
        let w_fd = spatial_common::vee(&((4.0 * rd2 - rd1) / 3.0 * r_e.transpose()));
        let j = model
            .generalized_jacobian(&c.attitude, &c.h_cm, &c.q)
            .unwrap()
            .clone();
        let v = &j.linear * DVector::from_column_slice(&c.qd) + j.drift_linear;
        let w = &j.angular * DVector::from_column_slice(&c.qd) + j.drift_angular;
        worst.record(
            "J*_w qd + drift vs FD of the EE rotation",
            rel(w.as_slice(), w_fd.as_slice()),
            1e-9,
            &ctx,
        );
        worst.record(
            "J* qd + drift vs FD along the trajectory",
            rel(v.as_slice(), v_fd.as_slice()),
            1e-9,
            &ctx,
        );
        let (_, v0) = full.base_velocity(x0.as_slice()).unwrap();
        worst.record(
            "v0 vs FD of the base position",
            rel(v0.as_slice(), v0_fd.as_slice()),
            1e-9,
            &ctx,
        );
    }
    worst.print("trajectory");
}

/// The paper's planar arm as URDF: base, two links about z, joint 1 at r0 on the base x axis,
/// joint 2 at l1 + r1 on link 1's x axis, and a 1 kg tip at l2 + r2 on a fixed joint, taken
/// out of link 2 so that the merged link 2 has Table I's mass, centre of mass and inertia.
fn planar_urdf(p: &Parameters) -> String {
    let [l1, l2] = p.links;
    let (tip_mass, tip_inertia, small) = (1.0, 1e-3, 1e-2);
    let rest = l2.mass - tip_mass;
    let x2 = (l2.mass * l2.l - tip_mass * (l2.l + l2.r)) / rest;
    let i2 = l2.inertia - rest * (x2 - l2.l).powi(2) - tip_mass * l2.r.powi(2) - tip_inertia;
    let inertial = |mass: f64, x: f64, ixx: f64, izz: f64| {
        format!(
            "<inertial><origin xyz=\"{x} 0 0\" rpy=\"0 0 0\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{izz}\" iyz=\"0\" izz=\"{izz}\"/></inertial>"
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64| {
        format!(
            "<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{x} 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-10\" upper=\"10\" effort=\"1e9\" velocity=\"1e9\"/></joint>"
        )
    };
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"planar\">\n\
         <link name=\"base\">{}</link>\n<link name=\"link1\">{}</link>\n<link name=\"link2\">{}</link>\n\
         <link name=\"tip\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"{tip_mass}\"/>\
         <inertia ixx=\"{tip_inertia}\" ixy=\"0\" ixz=\"0\" iyy=\"{tip_inertia}\" iyz=\"0\" izz=\"{tip_inertia}\"/>\
         </inertial></link>\n{}\n{}\n\
         <joint name=\"tool\" type=\"fixed\"><parent link=\"link2\"/><child link=\"tip\"/>\
         <origin xyz=\"{} 0 0\" rpy=\"0 0 0\"/></joint>\n</robot>\n",
        inertial(p.base.mass, 0.0, small, p.base.inertia),
        inertial(l1.mass, l1.l, small, l1.inertia),
        inertial(rest, x2, small, i2),
        joint("q1", "base", "link1", p.base.r0),
        joint("q2", "link1", "link2", l1.l + l1.r),
        l2.l + l2.r,
    )
}

#[test]
fn planar_arm_is_a_special_case() {
    let params = Parameters::nominal();
    let planar = ReducedModel::new(&params).unwrap();
    let robot = Robot::from_urdf(&planar_urdf(&params)).unwrap();
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.end_effector_frame().unwrap().name, "tip");
    let link2 = &robot.joints[1].inertia;
    assert!((link2.mass - 50.0).abs() < 1e-12, "{link2:?}");
    assert!(
        (Vector3::from(link2.com) - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-14,
        "{link2:?}"
    );
    assert!((link2.inertia[2][2] - 16.66).abs() < 1e-12, "{link2:?}");
    let mut spatial = SpatialReducedModel::new(&robot).unwrap();
    let mut r = rng(8);
    let mut states: Vec<([f64; 2], [f64; 2], f64)> = vec![
        ([0.3, -0.8], [0.2, -0.4], 0.0),
        ([0.3, -0.8], [0.2, -0.4], 25.0),
        ([1.1, 2.0], [0.0, 0.0], 25.0),
        ([-2.5, 0.4], [-0.5, 0.3], -25.0),
    ];
    for _ in 0..8 {
        states.push((
            [sym(&mut r, 3.2), sym(&mut r, 3.2)],
            [sym(&mut r, 0.5), sym(&mut r, 0.5)],
            sym(&mut r, 30.0),
        ));
    }
    let mut worst = Worst::default();
    for theta0 in [0.0, 0.7] {
        let att = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta0);
        for &(q, qd, h) in &states {
            let ctx = || format!("theta0 = {theta0}, q = {q:?}, qd = {qd:?}, h = {h}");
            let (qv, qdv) = (Vector2::from(q), Vector2::from(qd));
            let h_cm = Vector3::new(0.0, 0.0, h);
            let want = planar.terms(h, &qv, &qdv);
            let got = spatial.terms(&att, &h_cm, &q, &qd).unwrap().clone();
            worst.record("H*", rel(got.h.as_slice(), want.h.as_slice()), 1e-12, &ctx);
            let c_scale = if qd == [0.0; 2] { 1.0 } else { 0.0 };
            worst.record(
                "c_h",
                rel_floor(got.c_h.as_slice(), want.c_h.as_slice(), c_scale),
                1e-12,
                &ctx,
            );
            let g_scale = if h == 0.0 { 1.0 } else { 0.0 };
            worst.record(
                "g_h",
                rel_floor(got.g_h.as_slice(), want.g_h.as_slice(), g_scale),
                1e-12,
                &ctx,
            );
            let theta0_dot = planar.theta0_dot(h, &qv, &qdv);
            let omega = Vector3::new(0.0, 0.0, theta0_dot);
            worst.record(
                "omega0",
                rel_floor(got.omega0.as_slice(), omega.as_slice(), 1e-3),
                1e-12,
                &ctx,
            );
            assert!(got.v0.z.abs() <= 1e-15, "v0 = {}", got.v0);
            let tau = [sym(&mut r, 5.0), sym(&mut r, 5.0)];
            let mut qdd = [0.0; 2];
            spatial
                .joint_accelerations(&att, &h_cm, &q, &qd, &tau, &mut qdd)
                .unwrap();
            let qdd_planar = planar
                .joint_accelerations(h, &qv, &qdv, &Vector2::from(tau))
                .unwrap();
            worst.record("qdd", rel(&qdd, qdd_planar.as_slice()), 1e-12, &ctx);
            // The end effector: planar J*, drift v_h h_cm and position relative to the
            // centre of mass; its angle θ₀ + q₁ + q₂ turns at θ̇₀ + q̇₁ + q̇₂.
            let j = spatial.generalized_jacobian(&att, &h_cm, &q).unwrap().clone();
            let pj = planar.generalized_jacobian(theta0, &qv);
            let got_j = [
                j.linear[(0, 0)],
                j.linear[(1, 0)],
                j.linear[(0, 1)],
                j.linear[(1, 1)],
            ];
            worst.record(
                "J* (linear, in plane)",
                rel(&got_j, pj.jacobian.as_slice()),
                1e-12,
                &ctx,
            );
            let drift = pj.momentum_drift * h;
            worst.record(
                "drift (linear, in plane)",
                rel_floor(&[j.drift_linear.x, j.drift_linear.y], drift.as_slice(), 1e-3),
                1e-12,
                &ctx,
            );
            let pos = planar.end_effector_position(theta0, &qv);
            worst.record(
                "EE position",
                rel(&[j.position.x, j.position.y], pos.as_slice()),
                1e-12,
                &ctx,
            );
            let w = &j.angular * DVector::from_column_slice(&qd) + j.drift_angular;
            let w_planar = Vector3::new(0.0, 0.0, theta0_dot + qd[0] + qd[1]);
            worst.record(
                "EE angular velocity",
                rel_floor(w.as_slice(), w_planar.as_slice(), 1e-3),
                1e-12,
                &ctx,
            );
            let out_of_plane = [j.linear.row(2).norm(), j.position.z, j.drift_linear.z];
            assert!(out_of_plane.iter().all(|v| v.abs() <= 1e-14), "{out_of_plane:?}");
        }
    }
    worst.print("planar");
}

/// URDF's rpy written out: R_z(yaw) R_y(pitch) R_x(roll).
fn rpy(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    rodrigues(&Vector3::z(), y) * rodrigues(&Vector3::y(), p) * rodrigues(&Vector3::x(), r)
}

/// A symmetric tensor from URDF's six numbers.
fn tensor(i: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5])
}

/// Links of the branched test robot: (name, mass, inertial xyz, inertial rpy, ixx ixy ixz iyy iyz izz).
type Inertial = (&'static str, f64, [f64; 3], [f64; 3], [f64; 6]);
#[rustfmt::skip]
const TREE_LINKS: [Inertial; 7] = [
    ("base", 500.0, [0.1, -0.2, 0.05], [0.1, 0.2, -0.3], [100.0, 5.0, -3.0, 120.0, 2.0, 90.0]),
    ("a1", 20.0, [0.3, 0.05, 0.0], [0.0, 0.0, 0.4], [0.8, 0.01, 0.0, 1.0, 0.02, 0.6]),
    ("a2", 12.0, [0.25, 0.0, 0.02], [0.3, 0.0, 0.0], [0.3, 0.0, 0.01, 0.5, 0.0, 0.4]),
    ("hand", 2.0, [0.02, 0.0, 0.0], [0.0, 0.0, 0.0], [0.01, 0.0, 0.0, 0.012, 0.0, 0.011]),
    ("mount", 5.0, [0.0, 0.0, 0.1], [0.0, 0.0, 0.0], [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]),
    ("c1", 8.0, [0.0, 0.2, 0.0], [0.0, 0.2, 0.0], [0.2, 0.0, 0.0, 0.05, 0.0, 0.2]),
    ("tool", 1.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.001, 0.0, 0.0, 0.001, 0.0, 0.001]),
];
/// Joints in file order: (name, type, parent, child, xyz, rpy, axis). A child's joint comes
/// before its parent's, a joint hangs off a fixed mount, and an axis is not normalised.
type JointRow = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    [f64; 3],
    [f64; 3],
    [f64; 3],
);
#[rustfmt::skip]
const TREE_JOINTS: [JointRow; 6] = [
    ("a2_joint", "revolute", "a1", "a2", [0.5, 0.1, -0.2], [0.3, -0.4, 1.0], [1.0, 1.0, 0.0]),
    ("c1_joint", "continuous", "mount", "c1", [0.0, 0.0, 0.3], [0.0, 0.5, 0.0], [0.0, 1.0, 0.0]),
    ("a1_joint", "revolute", "base", "a1", [1.2, 0.0, 0.3], [0.2, 0.0, 0.1], [0.0, 0.0, 1.0]),
    ("mount_fixed", "fixed", "base", "mount", [-1.0, 0.5, 0.0], [1.0, 0.2, -0.5], [0.0, 0.0, 1.0]),
    ("hand_fixed", "fixed", "a2", "hand", [0.7, 0.0, 0.0], [0.0, 0.0, 0.3], [0.0, 0.0, 1.0]),
    ("tool_fixed", "fixed", "c1", "tool", [0.0, 0.4, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
];

fn tree_urdf() -> String {
    let v = |a: [f64; 3]| format!("{} {} {}", a[0], a[1], a[2]);
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"tree\">\n");
    for (name, mass, xyz, rot, i) in TREE_LINKS {
        s += &format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial></link>\n",
            v(xyz),
            v(rot),
            i[0],
            i[1],
            i[2],
            i[3],
            i[4],
            i[5]
        );
    }
    for (name, kind, parent, child, xyz, rot, axis) in TREE_JOINTS {
        let limit = if kind == "revolute" {
            "<limit lower=\"-4\" upper=\"4\" effort=\"1\" velocity=\"1\"/>"
        } else {
            ""
        };
        s += &format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/>{limit}</joint>\n",
            v(xyz),
            v(rot),
            v(axis)
        );
    }
    s + "</robot>\n"
}

/// Mass, centre of mass and central inertia of links welded into one body, each given by its
/// URDF inertial and the placement (R, o) of its link frame in the body frame.
fn merged(parts: &[(&Inertial, Matrix3<f64>, Vector3<f64>)]) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let mass: f64 = parts.iter().map(|(l, _, _)| l.1).sum();
    let com = parts
        .iter()
        .map(|(l, r, o)| l.1 * (o + r * Vector3::from(l.2)))
        .sum::<Vector3<f64>>()
        / mass;
    let inertia = parts
        .iter()
        .map(|(l, r, o)| {
            let ri = r * rpy(l.3[0], l.3[1], l.3[2]);
            let d = o + r * Vector3::from(l.2) - com;
            ri * tensor(l.4) * ri.transpose()
                + l.1 * (d.norm_squared() * Matrix3::identity() - d * d.transpose())
        })
        .sum();
    (mass, com, inertia)
}

fn assert_properties(
    what: &str,
    got: &ffsms::spatial::MassProperties,
    want: &(f64, Vector3<f64>, Matrix3<f64>),
) {
    assert!(
        (got.mass - want.0).abs() <= 1e-13 * want.0,
        "{what}: mass {} vs {}",
        got.mass,
        want.0
    );
    assert!(
        (Vector3::from(got.com) - want.1).norm() <= 1e-14,
        "{what}: com {:?} vs {}",
        got.com,
        want.1
    );
    let i = spatial_common::matrix(&got.inertia);
    assert!(
        (i - want.2).abs().max() <= 1e-13 * want.2.abs().max(),
        "{what}: inertia {i} vs {}",
        want.2
    );
}

#[test]
fn branched_out_of_order_tree_with_fixed_joints() {
    let robot = Robot::from_urdf(&tree_urdf()).unwrap();
    // The description, from the URDF numbers by hand: bodies numbered by movable joints in
    // file order (a2 = 1, c1 = 2, a1 = 3); mount welded to the base, hand to a2, tool to c1.
    let [base, a1, a2, hand, mount, c1, tool] = &TREE_LINKS;
    let j = &TREE_JOINTS;
    let place = |row: &JointRow| (rpy(row.5[0], row.5[1], row.5[2]), Vector3::from(row.4));
    let (rm, om) = place(&j[3]);
    let id = (Matrix3::identity(), Vector3::zeros());
    assert_eq!(robot.dof(), 3);
    assert_eq!(
        robot.joints.iter().map(|j| j.parent).collect::<Vec<_>>(),
        [3, 0, 0]
    );
    assert_properties(
        "base",
        &robot.base,
        &merged(&[(base, id.0, id.1), (mount, rm, om)]),
    );
    let (rh, oh) = place(&j[4]);
    assert_properties(
        "a2",
        &robot.joints[0].inertia,
        &merged(&[(a2, id.0, id.1), (hand, rh, oh)]),
    );
    let (rt, ot) = place(&j[5]);
    assert_properties(
        "c1",
        &robot.joints[1].inertia,
        &merged(&[(c1, id.0, id.1), (tool, rt, ot)]),
    );
    assert_properties("a1", &robot.joints[2].inertia, &merged(&[(a1, id.0, id.1)]));
    let (r_c1, o_c1) = place(&j[1]);
    let placements = [place(&j[0]), (rm * r_c1, om + rm * o_c1), place(&j[2])];
    for (k, (r, o)) in placements.iter().enumerate() {
        let joint = &robot.joints[k];
        let got_r = spatial_common::matrix(&joint.origin_rotation);
        assert!(
            (got_r - r).abs().max() <= 1e-15,
            "joint {k}: rotation {got_r} vs {r}"
        );
        assert!(
            (Vector3::from(joint.origin_xyz) - o).norm() <= 1e-15,
            "joint {k}: origin"
        );
    }
    let axis = Vector3::from(robot.joints[0].axis);
    assert!(
        (axis - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() <= 1e-15,
        "axis {axis}"
    );
    let ee = robot.end_effector_frame().unwrap().clone();
    assert_eq!((ee.name.as_str(), ee.body), ("tool", 2));
    let hand_frame = robot.frames.iter().position(|f| f.name == "hand").unwrap();
    assert_eq!(robot.frames[hand_frame].body, 1);
    assert!((Vector3::from(robot.frames[hand_frame].origin_xyz) - oh).norm() <= 1e-15);
    assert!(
        (spatial_common::matrix(&robot.frames[hand_frame].rotation) - rh)
            .abs()
            .max()
            <= 1e-15
    );

    // The identities on this tree, for the tool and for the hand as end effector.
    let mut with_hand = robot.clone();
    with_hand.end_effector = Some(hand_frame);
    // Without an end-effector frame, J* is that of the last link's frame origin.
    let mut bare = robot.clone();
    bare.end_effector = None;
    let last_frame = ffsms::spatial::Frame {
        name: "last link".into(),
        body: robot.dof(),
        origin_xyz: [0.0; 3],
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };
    let mut reduced_bare = SpatialReducedModel::new(&bare).unwrap();
    let n = robot.dof();
    let mut reduced = SpatialReducedModel::new(&robot).unwrap();
    let mut reduced_hand = SpatialReducedModel::new(&with_hand).unwrap();
    let mut full = SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    let mut dx = vec![0.0; full.state_len()];
    let mut r = rng(9);
    let mut worst = Worst::default();
    for _ in 0..10 {
        let c = case(&mut r, n);
        let ctx = || {
            format!(
                "q = {:?}, qd = {:?}, h = {:?}, tau = {:?}",
                c.q, c.qd, c.h_cm, c.tau
            )
        };
        let p = pose(&robot, &attitude_matrix(&c.attitude), &c.r0, &c.q);
        let reference = p.reduced(&c.h_cm, &c.qd);
        let t = reduced.terms(&c.attitude, &c.h_cm, &c.q, &c.qd).unwrap().clone();
        worst.record(
            "H* vs reference",
            rel_max(t.h.as_slice(), reference.h.as_slice()),
            1e-12,
            &ctx,
        );
        let base = [t.omega0.as_slice(), t.v0.as_slice()].concat();
        let base_ref = [reference.omega0.as_slice(), reference.v0.as_slice()].concat();
        worst.record("base velocity vs reference", rel(&base, &base_ref), 1e-12, &ctx);
        let mut qdd = vec![0.0; n];
        let w_dot = reduced
            .joint_accelerations(&c.attitude, &c.h_cm, &c.q, &c.qd, &c.tau, &mut qdd)
            .unwrap();
        let (w_dot_ref, _, qdd_ref) = p.forward_dynamics(&reference.omega0, &reference.v0, &c.qd, &c.tau);
        worst.record(
            "qdd vs Newton-Euler",
            rel_max(&qdd, qdd_ref.as_slice()),
            1e-10,
            &ctx,
        );
        worst.record(
            "omega0_dot vs Newton-Euler",
            rel(w_dot.as_slice(), w_dot_ref.as_slice()),
            1e-10,
            &ctx,
        );
        let ic = SpatialInitialConditions::at_rest(c.attitude, c.q.clone(), c.qd.clone(), c.h_cm);
        let x = full.consistent_state(&ic).unwrap();
        full.state_derivative(x.as_slice(), &c.tau, &mut dx).unwrap();
        let qd_at = 15 + n;
        worst.record(
            "qdd full vs reduced",
            rel_max(&dx[qd_at..qd_at + n], &qdd),
            1e-10,
            &ctx,
        );
        for (model, frame) in [
            (&mut reduced, &ee),
            (&mut reduced_hand, &with_hand.frames[hand_frame]),
            (&mut reduced_bare, &last_frame),
        ] {
            let jac = model
                .generalized_jacobian(&c.attitude, &c.h_cm, &c.q)
                .unwrap()
                .clone();
            let (p_e, _) = p.frame(frame);
            let qd = DVector::from_column_slice(&c.qd);
            let v = &jac.linear * &qd + jac.drift_linear;
            let w = &jac.angular * &qd + jac.drift_angular;
            let v_ref = p.point_velocity(frame.body, &p_e, &reference.omega0, &reference.v0, &c.qd);
            let w_ref = p.angular_velocity(frame.body, &reference.omega0, &c.qd);
            worst.record(
                "J* qd + drift vs v_E",
                rel(v.as_slice(), v_ref.as_slice()),
                1e-12,
                &ctx,
            );
            worst.record(
                "J*_w qd + drift vs omega_E",
                rel(w.as_slice(), w_ref.as_slice()),
                1e-12,
                &ctx,
            );
            let position = p_e - p.centre_of_mass();
            worst.record(
                "EE position vs p_E - C",
                rel(jac.position.as_slice(), position.as_slice()),
                1e-13,
                &ctx,
            );
        }
    }
    worst.print("tree");
}

/// A robot that passes `Robot::validate` (positive masses, valid tensors) but whose two
/// joints are coaxial with a 1e-300 kg link between them: H* and the full mass matrix are
/// singular to rounding, so their Cholesky factorisation can fail at some states.
const COAXIAL: &str = r#"<?xml version="1.0"?>
<robot name="coaxial">
<link name="base"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="100"/>
<inertia ixx="10" ixy="0" ixz="0" iyy="10" iyz="0" izz="10"/></inertial></link>
<link name="ghost"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1e-300"/>
<inertia ixx="1e-300" ixy="0" ixz="0" iyy="1e-300" iyz="0" izz="1e-300"/></inertial></link>
<link name="arm"><inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="10"/>
<inertia ixx="0.1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<joint name="j1" type="continuous"><parent link="base"/><child link="ghost"/>
<origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
<joint name="j2" type="continuous"><parent link="ghost"/><child link="arm"/>
<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;

/// States of [`COAXIAL`] to search for a failing factorisation, and the state used after it.
fn coaxial_states() -> (Vec<[f64; 2]>, [f64; 2]) {
    (
        (0..200).map(|k| [0.01 * k as f64, -0.023 * k as f64]).collect(),
        [0.5, 0.2],
    )
}

const COAXIAL_QD: [f64; 2] = [0.1, -0.2];
const COAXIAL_TAU: [f64; 2] = [1.0, 0.0];

#[test]
fn reduced_model_is_usable_after_a_failed_factorisation() {
    // NotPositiveDefinite is the right answer at a singular state, but the model must stay
    // usable: its next call must give what a fresh model gives, not panic.
    let robot = Robot::from_urdf(COAXIAL).unwrap();
    let (att, h) = (UnitQuaternion::identity(), Vector3::new(0.0, 0.0, 0.3));
    let (states, probe) = coaxial_states();
    let run = |model: &mut SpatialReducedModel, q: &[f64; 2]| {
        let mut qdd = [0.0; 2];
        let r = model.joint_accelerations(&att, &h, q, &COAXIAL_QD, &COAXIAL_TAU, &mut qdd);
        (r.is_err(), format!("{r:?} {qdd:?}"))
    };
    let fresh = || SpatialReducedModel::new(&robot).unwrap();
    let bad = states
        .iter()
        .find(|q| run(&mut fresh(), q).0)
        .expect("the test needs a state where the reduced factorisation fails");
    let mut model = fresh();
    assert!(run(&mut model, bad).0);
    let want = run(&mut fresh(), &probe);
    let got = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(&mut model, &probe)));
    assert!(
        got.is_ok(),
        "SpatialReducedModel::joint_accelerations panics after it returned NotPositiveDefinite at q = \
         {bad:?}: its factor buffer is left 0×0 (reduced.rs, mem::replace before Cholesky::new)"
    );
    assert_eq!(got.unwrap(), want);
}

#[test]
fn full_model_is_usable_after_a_failed_factorisation() {
    let robot = Robot::from_urdf(COAXIAL).unwrap();
    let (att, h) = (UnitQuaternion::identity(), Vector3::new(0.0, 0.0, 0.3));
    let (states, probe) = coaxial_states();
    let state = |full: &mut SpatialFullModel, q: &[f64; 2]| {
        let ic = SpatialInitialConditions::at_rest(att, q.to_vec(), COAXIAL_QD.to_vec(), h);
        full.consistent_state(&ic).unwrap()
    };
    let run = |full: &mut SpatialFullModel, q: &[f64; 2]| {
        let x = state(full, q);
        let mut dx = vec![0.0; full.state_len()];
        let r = full.state_derivative(x.as_slice(), &COAXIAL_TAU, &mut dx);
        (r.is_err(), format!("{r:?} {dx:?}"))
    };
    let fresh = || SpatialFullModel::new(&robot, &BaseAppendages::default()).unwrap();
    let bad = states
        .iter()
        .find(|q| run(&mut fresh(), q).0)
        .expect("the test needs a state where the full factorisation fails");
    let mut full = fresh();
    assert!(run(&mut full, bad).0);
    let x = state(&mut fresh(), &probe);
    let want = (
        run(&mut fresh(), &probe),
        format!("{:?}", fresh().energy(x.as_slice())),
    );
    let got = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        (run(&mut full, &probe), format!("{:?}", full.energy(x.as_slice())))
    }));
    assert!(
        got.is_ok(),
        "SpatialFullModel panics after state_derivative returned NotPositiveDefinite at q = {bad:?}: \
         its mass-matrix buffer is left 0×0 (full.rs, mem::replace before Cholesky::new)"
    );
    assert_eq!(got.unwrap(), want);
}
