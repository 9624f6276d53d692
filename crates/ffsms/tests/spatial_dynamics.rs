//! Dynamics of the spatial free-floating robot checked by independent routes: the reduced
//! model, the full model and Newton–Euler balances of the system and its subtrees in the
//! reference of `spatial_common` must give the same accelerations, base velocity and bias
//! terms, and the full state must have its centre of mass at the origin, no linear momentum
//! and the given angular momentum. Also: both models stay usable after a failed (singular)
//! factorisation.
//!
//! The reference is in `spatial_common`, the shared test helpers in `spatial_identities_common`.

mod spatial_common;
mod spatial_identities_common;

use ffsms::nalgebra::{DVector, UnitQuaternion, Vector3};
use ffsms::spatial::{
    BaseAppendages, Robot, SpatialFullModel, SpatialInitialConditions, SpatialReducedModel,
};
use spatial_common::{hat, pose, quaternion_matrix, rel, rel_max, rng, spart};
use spatial_identities_common::{N, Worst, case};

/// Offsets in the full model's state for N joints.
const OMEGA_B: usize = 12 + N;
const QD: usize = 15 + N;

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
