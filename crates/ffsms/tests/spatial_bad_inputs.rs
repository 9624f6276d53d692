//! Bad model inputs to `ffsms::spatial`: attitude quaternions that are not of unit norm, inputs
//! of the wrong length or with non-finite or huge values, and invalid base appendages. Each
//! must give an error that names the fault, never a panic or a silent non-finite result.
//!
//! The helpers are in `spatial_bad_input_common`; bad URDF is checked in `spatial_bad_urdf.rs`,
//! hand-edited robots in `spatial_bad_description.rs`.

mod spatial_bad_input_common;

use ffsms::ModelError;
use ffsms::nalgebra::Vector3;
use ffsms::spatial::{
    BaseAppendages, RobotError, SpatialFullModel, SpatialInitialConditions, SpatialPanel,
    SpatialReducedModel, SpatialSlosh, attitude_from_wxyz,
};
use spatial_bad_input_common::{Q, QD, assert_message, h_cm, identity, spart};

// ---------------------------------------------------------------------------------------------
// Model inputs: the attitude.

#[test]
fn attitude_with_norm_off_by_2e_6_is_refused() {
    let s = 1.0 + 2e-6;
    let wxyz = [0.5 * s, 0.5 * s, -0.5 * s, 0.5 * s];
    let error = attitude_from_wxyz(&wxyz).expect_err("norm 1 + 2e-6 is refused");
    let ModelError::NonUnitQuaternion { norm } = error else {
        panic!("expected NonUnitQuaternion, got {error:?}: {error}");
    };
    assert!((norm - s).abs() < 1e-12, "{norm}");
    assert_message(&error, &[&format!("norm {norm}"), "1.000002"]);
}

#[test]
fn attitude_with_norm_off_by_5e_7_is_normalised() {
    let s = 1.0 + 5e-7;
    let wxyz = [0.5 * s, 0.5 * s, -0.5 * s, 0.5 * s];
    let q = attitude_from_wxyz(&wxyz).expect("norm 1 + 5e-7 is accepted");
    assert!((q.quaternion().norm() - 1.0).abs() < 1e-15);
    assert!((q.w - 0.5).abs() < 1e-15 && (q.j + 0.5).abs() < 1e-15);
    // Also just below 1.
    let s = 1.0 - 5e-7;
    assert!(attitude_from_wxyz(&[s, 0.0, 0.0, 0.0]).is_ok());
    assert!(attitude_from_wxyz(&[1.0 - 2e-6, 0.0, 0.0, 0.0]).is_err());
}

#[test]
fn attitude_with_nan_or_infinity_is_refused() {
    for bad in [f64::NAN, f64::INFINITY] {
        let error = attitude_from_wxyz(&[1.0, bad, 0.0, 0.0]).expect_err("refused");
        assert_eq!(
            error,
            ModelError::NonFinite {
                what: "the attitude quaternion"
            }
        );
        assert_message(&error, &["the attitude quaternion is not finite"]);
    }
    let error = attitude_from_wxyz(&[0.0; 4]).expect_err("the zero quaternion is refused");
    assert!(
        matches!(error, ModelError::NonUnitQuaternion { norm } if norm == 0.0),
        "{error:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Model inputs: lengths.

fn assert_wrong_length<T: std::fmt::Debug>(
    result: Result<T, ModelError>,
    what: &str,
    expected: usize,
    got: usize,
) {
    match result {
        Err(ModelError::WrongLength {
            what: w,
            expected: e,
            got: g,
        }) => {
            assert_eq!((w, e, g), (what, expected, got));
            let error = ModelError::WrongLength {
                what: w,
                expected: e,
                got: g,
            };
            assert_message(
                &error,
                &[what, &format!("{got} values"), &format!("{expected} are needed")],
            );
        }
        other => panic!("expected WrongLength for {what} ({got} instead of {expected}), got {other:?}"),
    }
}

/// N − 1 and N + 1 values, the first entries SPART's.
fn wrong_lengths(v: &[f64; 7]) -> [Vec<f64>; 2] {
    [v[..6].to_vec(), v.iter().copied().chain([0.1]).collect()]
}

#[test]
fn terms_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    for q in wrong_lengths(&Q) {
        let r = model.terms(&identity(), &h_cm(), &q, &QD).cloned();
        assert_wrong_length(r, "q", 7, q.len());
    }
    for qd in wrong_lengths(&QD) {
        let r = model.terms(&identity(), &h_cm(), &Q, &qd).cloned();
        assert_wrong_length(r, "q̇", 7, qd.len());
    }
    // The model still works afterwards.
    assert!(model.terms(&identity(), &h_cm(), &Q, &QD).is_ok());
}

#[test]
fn reduced_inertia_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    for q in wrong_lengths(&Q) {
        let r = model.reduced_inertia(&q).cloned();
        assert_wrong_length(r, "q", 7, q.len());
    }
    assert_wrong_length(model.reduced_inertia(&[]).cloned(), "q", 7, 0);
}

#[test]
fn joint_accelerations_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let tau = [0.1; 7];
    let mut qdd = [0.0; 7];
    for q in wrong_lengths(&Q) {
        let r = model.joint_accelerations(&identity(), &h_cm(), &q, &QD, &tau, &mut qdd);
        assert_wrong_length(r, "q", 7, q.len());
    }
    for qd in wrong_lengths(&QD) {
        let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &qd, &tau, &mut qdd);
        assert_wrong_length(r, "q̇", 7, qd.len());
    }
    for tau in wrong_lengths(&tau) {
        let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd);
        assert_wrong_length(r, "τ", 7, tau.len());
    }
    for mut qdd in wrong_lengths(&qdd) {
        let len = qdd.len();
        let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd);
        assert_wrong_length(r, "the q̈ buffer", 7, len);
    }
    assert!(
        model
            .joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd)
            .is_ok()
    );
}

#[test]
fn generalized_jacobian_with_wrong_lengths() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    for q in wrong_lengths(&Q) {
        let r = model.generalized_jacobian(&identity(), &h_cm(), &q).cloned();
        assert_wrong_length(r, "q", 7, q.len());
    }
}

fn spart_full(appendages: &BaseAppendages) -> SpatialFullModel {
    SpatialFullModel::new(&spart(), appendages).expect("full model")
}

fn spart_state(model: &mut SpatialFullModel) -> Vec<f64> {
    let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), QD.to_vec(), h_cm());
    model.consistent_state(&ic).expect("state").as_slice().to_vec()
}

#[test]
fn state_derivative_with_wrong_lengths() {
    let mut model = spart_full(&BaseAppendages::default());
    let x = spart_state(&mut model);
    let len = model.state_len();
    assert_eq!(len, 31);
    let tau = [0.1; 7];
    let mut dx = vec![0.0; len];
    // The state.
    for bad in [len - 1, len + 1] {
        let mut y = x.clone();
        y.resize(bad, 0.0);
        assert_wrong_length(model.state_derivative(&y, &tau, &mut dx), "the state", len, bad);
    }
    // τ.
    for tau in wrong_lengths(&tau) {
        assert_wrong_length(model.state_derivative(&x, &tau, &mut dx), "τ", 7, tau.len());
    }
    // ẋ.
    for bad in [len - 1, len + 1] {
        let mut dx = vec![0.0; bad];
        assert_wrong_length(
            model.state_derivative(&x, &tau, &mut dx),
            "the state derivative",
            len,
            bad,
        );
    }
    assert!(model.state_derivative(&x, &tau, &mut dx).is_ok());
    assert!(dx.iter().all(|v| v.is_finite()));
}

#[test]
fn consistent_state_with_wrong_q_length() {
    let mut model = spart_full(&BaseAppendages::default());
    for q in wrong_lengths(&Q) {
        let ic = SpatialInitialConditions::at_rest(identity(), q.clone(), QD.to_vec(), h_cm());
        assert_wrong_length(model.consistent_state(&ic), "q", 7, q.len());
    }
    for qd in wrong_lengths(&QD) {
        let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), qd.clone(), h_cm());
        assert_wrong_length(model.consistent_state(&ic), "q̇", 7, qd.len());
    }
}

// ---------------------------------------------------------------------------------------------
// Model inputs: non-finite and huge values.

fn assert_non_finite<T: std::fmt::Debug>(result: Result<T, ModelError>, what: &str) {
    match result {
        Err(error @ ModelError::NonFinite { what: got }) => {
            assert_eq!(got, what);
            assert_message(&error, &[what, "not finite"]);
        }
        other => panic!("expected NonFinite for {what}, got {other:?}"),
    }
}

#[test]
fn nan_in_q() {
    let mut q = Q;
    q[3] = f64::NAN;
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    assert_non_finite(model.reduced_inertia(&q).cloned(), "q");
    assert_non_finite(model.terms(&identity(), &h_cm(), &q, &QD).cloned(), "q");
    let mut qdd = [0.0; 7];
    assert_non_finite(
        model.joint_accelerations(&identity(), &h_cm(), &q, &QD, &[0.0; 7], &mut qdd),
        "q",
    );
    assert_non_finite(model.generalized_jacobian(&identity(), &h_cm(), &q).cloned(), "q");
    let mut qd = QD;
    qd[0] = f64::INFINITY;
    assert_non_finite(model.terms(&identity(), &h_cm(), &Q, &qd).cloned(), "q̇");
    let mut full = spart_full(&BaseAppendages::default());
    let ic = SpatialInitialConditions::at_rest(identity(), q.to_vec(), QD.to_vec(), h_cm());
    assert_non_finite(full.consistent_state(&ic), "q");
    let mut x = spart_state(&mut full);
    x[7 + 3] = f64::NAN;
    let mut dx = vec![0.0; full.state_len()];
    assert_non_finite(full.state_derivative(&x, &[0.0; 7], &mut dx), "the state");
    assert_non_finite(full.energy(&x), "the state");
}

#[test]
fn nan_in_h_cm_and_tau() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let h = Vector3::new(f64::NAN, 0.0, 0.0);
    assert_non_finite(model.terms(&identity(), &h, &Q, &QD).cloned(), "h_cm");
    assert_non_finite(model.generalized_jacobian(&identity(), &h, &Q).cloned(), "h_cm");
    let mut qdd = [0.0; 7];
    let mut tau = [0.0; 7];
    tau[6] = f64::NAN;
    assert_non_finite(
        model.joint_accelerations(&identity(), &h_cm(), &Q, &QD, &tau, &mut qdd),
        "τ",
    );
    let mut full = spart_full(&BaseAppendages::default());
    let x = spart_state(&mut full);
    let mut dx = vec![0.0; full.state_len()];
    assert_non_finite(full.state_derivative(&x, &tau, &mut dx), "τ");
}

const HUGE: f64 = 1e300;

#[test]
fn huge_rates_in_terms_are_an_error() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let qd = [HUGE; 7];
    match model.terms(&identity(), &h_cm(), &Q, &qd) {
        Err(ModelError::NonFinite { what }) => assert!(what.contains("too large"), "{what}"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let huge_h = Vector3::new(HUGE, 0.0, 0.0);
    assert!(
        matches!(
            model.terms(&identity(), &huge_h, &Q, &QD),
            Err(ModelError::NonFinite { .. })
        ),
        "a huge h_cm must be an error"
    );
}

#[test]
fn huge_rates_in_joint_accelerations_are_an_error() {
    let mut model = SpatialReducedModel::new(&spart()).expect("model");
    let mut qdd = [0.0; 7];
    let r = model.joint_accelerations(&identity(), &h_cm(), &Q, &[HUGE; 7], &[0.0; 7], &mut qdd);
    assert!(
        matches!(r, Err(ModelError::NonFinite { .. })),
        "{r:?}, q̈ = {qdd:?}"
    );
}

/// SPART's consistent state with every joint rate (and the base rate) replaced by 1e300.
fn huge_state(model: &mut SpatialFullModel) -> Vec<f64> {
    let mut x = spart_state(model);
    let n = 7;
    let velocities = 9 + n;
    for v in &mut x[velocities + 3..velocities + 6 + n] {
        *v = HUGE;
    }
    x
}

#[test]
fn huge_rates_in_state_derivative_are_an_error() {
    let mut model = spart_full(&BaseAppendages::default());
    let x = huge_state(&mut model);
    let mut dx = vec![0.0; model.state_len()];
    let r = model.state_derivative(&x, &[0.0; 7], &mut dx);
    let non_finite = dx.iter().filter(|v| !v.is_finite()).count();
    assert!(
        r.is_err(),
        "state_derivative with rates of 1e300 returned {r:?} with {non_finite} of {} entries of ẋ not finite: {dx:?}",
        dx.len()
    );
}

#[test]
fn huge_joint_rates_only_in_state_derivative_are_an_error() {
    let mut model = spart_full(&BaseAppendages::default());
    let mut x = spart_state(&mut model);
    for v in &mut x[9 + 7 + 6..9 + 7 + 6 + 7] {
        *v = HUGE;
    }
    let mut dx = vec![0.0; model.state_len()];
    let r = model.state_derivative(&x, &[0.0; 7], &mut dx);
    let non_finite = dx.iter().filter(|v| !v.is_finite()).count();
    assert!(
        r.is_err(),
        "state_derivative with q̇ = 1e300 returned {r:?} with {non_finite} of {} entries of ẋ not finite",
        dx.len()
    );
}

#[test]
fn huge_rates_in_energy_are_an_error() {
    let mut model = spart_full(&BaseAppendages::default());
    let x = huge_state(&mut model);
    let r = model.energy(&x);
    assert!(r.is_err(), "energy with rates of 1e300 returned {r:?}");
}

#[test]
fn huge_rates_in_consistent_state_are_an_error_or_finite() {
    let mut model = spart_full(&BaseAppendages::default());
    let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), vec![HUGE; 7], h_cm());
    match model.consistent_state(&ic) {
        Err(_) => {}
        Ok(x) => {
            let bad: Vec<usize> = (0..x.len()).filter(|&i| !x[i].is_finite()).collect();
            assert!(
                bad.is_empty(),
                "consistent_state returned non-finite entries {bad:?}: {x:?}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Base appendages.

fn panel() -> SpatialPanel {
    SpatialPanel {
        youngs_modulus: 70e9,
        density: 2700.0,
        length: 2.0,
        width: 1.0,
        thickness: 0.01,
        root: [0.0, 0.9, 0.0],
        along: [0.0, 1.0, 0.0],
        deflection: [1.0, 0.0, 0.0],
    }
}

fn slosh() -> SpatialSlosh {
    SpatialSlosh {
        mass: 50.0,
        stiffness: 200.0,
        damping: 5.0,
        point: [0.2, 0.0, 0.0],
        direction: [0.0, 0.0, 1.0],
    }
}

#[test]
fn valid_appendages_are_accepted() {
    let appendages = BaseAppendages {
        panel: Some(panel()),
        slosh: Some(slosh()),
    };
    let mut model = spart_full(&appendages);
    assert!(model.total_mass() > spart().total_mass() + 50.0);
    let x = spart_state(&mut model);
    let mut dx = vec![0.0; model.state_len()];
    model.state_derivative(&x, &[0.0; 7], &mut dx).expect("ẋ");
    assert!(dx.iter().all(|v| v.is_finite()));
}

fn assert_appendage_error(appendages: BaseAppendages, name: &str) -> f64 {
    let error = match SpatialFullModel::new(&spart(), &appendages) {
        Ok(_) => panic!("accepted {appendages:?}"),
        Err(e) => e,
    };
    let RobotError::Appendage(ModelError::InvalidParameter { name: got, value, .. }) = &error else {
        panic!("expected Appendage(InvalidParameter) for {name}, got {error:?}: {error}");
    };
    assert_eq!(got, name);
    assert_message(&error, &["appendages", name]);
    *value
}

fn with_panel(f: impl FnOnce(&mut SpatialPanel)) -> BaseAppendages {
    let mut p = panel();
    f(&mut p);
    BaseAppendages {
        panel: Some(p),
        slosh: Some(slosh()),
    }
}

fn with_slosh(f: impl FnOnce(&mut SpatialSlosh)) -> BaseAppendages {
    let mut s = slosh();
    f(&mut s);
    BaseAppendages {
        panel: Some(panel()),
        slosh: Some(s),
    }
}

#[test]
fn panel_with_negative_length() {
    let value = assert_appendage_error(with_panel(|p| p.length = -2.0), "panel.length");
    assert_eq!(value, -2.0);
}

#[test]
fn panel_with_zero_density() {
    let value = assert_appendage_error(with_panel(|p| p.density = 0.0), "panel.density");
    assert_eq!(value, 0.0);
}

#[test]
fn panel_with_non_unit_along() {
    let value = assert_appendage_error(with_panel(|p| p.along = [0.0, 2.0, 0.0]), "panel.along");
    assert_eq!(value, 2.0);
}

#[test]
fn panel_with_deflection_not_orthogonal_to_along() {
    let s = 0.5f64.sqrt();
    let value = assert_appendage_error(with_panel(|p| p.deflection = [s, s, 0.0]), "panel.deflection");
    assert!((value - s).abs() < 1e-12, "the dot product {value}");
}

#[test]
fn panel_with_nan_root() {
    let value = assert_appendage_error(with_panel(|p| p.root = [0.0, f64::NAN, 0.0]), "panel.root");
    assert!(value.is_nan());
}

#[test]
fn slosh_with_zero_mass() {
    let value = assert_appendage_error(with_slosh(|s| s.mass = 0.0), "slosh.mass");
    assert_eq!(value, 0.0);
}

#[test]
fn slosh_with_negative_damping() {
    let value = assert_appendage_error(with_slosh(|s| s.damping = -1.0), "slosh.damping");
    assert_eq!(value, -1.0);
}

#[test]
fn slosh_with_non_unit_direction() {
    let value = assert_appendage_error(with_slosh(|s| s.direction = [0.0, 0.6, 0.6]), "slosh.direction");
    assert!((value - 0.72f64.sqrt()).abs() < 1e-12);
}

#[test]
fn slosh_alone_with_bad_direction_and_no_panel() {
    let appendages = BaseAppendages {
        panel: None,
        slosh: Some(SpatialSlosh {
            direction: [0.0, 0.0, 0.0],
            ..slosh()
        }),
    };
    assert_appendage_error(appendages, "slosh.direction");
}

// ---------------------------------------------------------------------------------------------
// Buffers and states that do not belong to the model.

#[test]
fn the_acceleration_buffer_is_an_output_its_values_do_not_matter() {
    let mut model = SpatialReducedModel::new(&spart()).unwrap();
    let mut qdd = [f64::NAN; 7];
    model
        .joint_accelerations(&identity(), &h_cm(), &Q, &QD, &[0.1; 7], &mut qdd)
        .unwrap();
    assert!(qdd.iter().all(|v| v.is_finite()));
}

#[test]
fn rk4_follows_a_state_of_another_length() {
    let mut rk = ffsms::spatial::SpatialRk4::new(2);
    let mut x = vec![1.0, 2.0, 3.0];
    rk.step(
        &mut |_, x: &[f64], dx: &mut [f64]| {
            dx.copy_from_slice(x);
            Ok::<(), ModelError>(())
        },
        0.0,
        &mut x,
        0.1,
    )
    .unwrap();
    assert!((x[2] / 3.0 - 0.1f64.exp()).abs() < 1e-6);
}

#[test]
fn an_absent_appendage_holds_no_energy_whatever_its_state() {
    let mut model = SpatialFullModel::new(&spart(), &BaseAppendages::default()).unwrap();
    let mut ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), vec![0.0; 7], Vector3::zeros());
    ic.panel = (0.0, 4.0);
    ic.slosh = (0.0, 3.0);
    let mut x = model.consistent_state(&ic).unwrap();
    assert_eq!(model.energy(x.as_slice()).unwrap(), 0.0);
    // Even written into the state by hand.
    let n = 7;
    x[9 + n + 6 + n] = 4.0;
    assert_eq!(model.energy(x.as_slice()).unwrap(), 0.0);
}

#[test]
fn a_collapsed_state_quaternion_is_an_error() {
    let mut model = SpatialFullModel::new(&spart(), &BaseAppendages::default()).unwrap();
    let ic = SpatialInitialConditions::at_rest(identity(), Q.to_vec(), QD.to_vec(), h_cm());
    let mut x = model.consistent_state(&ic).unwrap();
    x.rows_mut(3, 4).fill(0.0);
    let mut dx = vec![0.0; model.state_len()];
    let error = model
        .state_derivative(x.as_slice(), &[0.0; 7], &mut dx)
        .unwrap_err();
    assert!(
        matches!(error, ModelError::DegenerateAttitude { .. }),
        "{error:?}"
    );
    assert_message(&error, &["renormalise"]);
}
