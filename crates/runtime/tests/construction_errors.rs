//! Bad construction input gives typed errors, not panics.

use ffsms::{Parameters, ReducedModel};
use lti::StateSpace;
use lti::discretize::DiscretizeError;
use runtime::{
    CoriolisTerm, DiscreteController, Discretisation, MbPdHinfLaw, NominalModel, PdGains, RuntimeError,
};

fn model() -> ReducedModel {
    ReducedModel::new(&Parameters::nominal()).unwrap()
}

fn first_order(pole: f64) -> StateSpace {
    StateSpace::from_rows(
        &[vec![pole]],
        &[vec![1.0, 0.0, 0.0, 0.0]],
        &[vec![1.0], vec![0.0]],
        &[vec![0.0; 4], vec![0.0; 4]],
    )
    .unwrap()
}

#[test]
fn gains_must_be_one_positive_finite_entry_per_joint() {
    assert!(matches!(
        PdGains::new(&[1.0], &[1.0, 1.0]),
        Err(RuntimeError::GainCount {
            name: "K_P",
            expected: 2,
            found: 1
        })
    ));
    assert!(matches!(
        PdGains::new(&[1.0, 1.0], &[1.0, 1.0, 1.0]),
        Err(RuntimeError::GainCount {
            name: "K_D",
            found: 3,
            ..
        })
    ));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            PdGains::new(&[1.0, bad], &[1.0, 1.0]),
            Err(RuntimeError::Gain {
                name: "K_P",
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            PdGains::new(&[1.0, 1.0], &[bad, 1.0]),
            Err(RuntimeError::Gain {
                name: "K_D",
                index: 0,
                ..
            })
        ));
    }
}

#[test]
fn h_cm_must_be_finite() {
    for bad in [f64::NAN, f64::NEG_INFINITY] {
        assert!(matches!(
            NominalModel::new(model(), bad, CoriolisTerm::Included),
            Err(RuntimeError::NonFinite { what: "h_cm", .. })
        ));
    }
}

#[test]
fn controller_must_map_four_errors_to_two_commands() {
    let wrong = StateSpace::from_rows(
        &[vec![-1.0]],
        &[vec![1.0, 0.0]],
        &[vec![1.0], vec![1.0]],
        &[vec![0.0; 2], vec![0.0; 2]],
    )
    .unwrap();
    assert!(matches!(
        DiscreteController::new(&wrong, 1e-3, Discretisation::Tustin),
        Err(RuntimeError::ControllerShape {
            expected_inputs: 4,
            expected_outputs: 2,
            found_inputs: 2,
            found_outputs: 2
        })
    ));
}

#[test]
fn sample_period_must_be_positive_and_finite() {
    let gains = PdGains::new(&[1.0, 1.0], &[1.0, 1.0]).unwrap();
    let nominal = NominalModel::new(model(), 0.0, CoriolisTerm::Omitted).unwrap();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        for method in [Discretisation::Tustin, Discretisation::Zoh] {
            assert!(matches!(
                MbPdHinfLaw::new(gains, nominal, &first_order(-1.0), dt, method),
                Err(RuntimeError::Discretisation(DiscretizeError::SamplePeriod { .. }))
            ));
        }
    }
}

#[test]
fn tustin_at_a_pole_of_two_over_t_is_an_error() {
    assert!(matches!(
        DiscreteController::new(&first_order(2000.0), 1e-3, Discretisation::Tustin),
        Err(RuntimeError::Discretisation(DiscretizeError::Lti(_)))
    ));
}

#[test]
fn a_stable_controller_that_discretises_to_a_pole_on_the_unit_circle_is_rejected() {
    // Tustin maps −1e-18 to (1 − 5e-22)/(1 + 5e-22), which rounds to 1.
    assert!(matches!(
        DiscreteController::new(&first_order(-1e-18), 1e-3, Discretisation::Tustin),
        Err(RuntimeError::UnstableDiscretisation {
            spectral_radius: 1.0,
            ..
        })
    ));
}

#[test]
fn an_unstable_continuous_controller_is_accepted() {
    let k = DiscreteController::new(&first_order(0.5), 1e-2, Discretisation::Zoh).unwrap();
    assert!((k.system().spectral_radius().unwrap() - (0.5f64 * 1e-2).exp()).abs() < 1e-14);
}
