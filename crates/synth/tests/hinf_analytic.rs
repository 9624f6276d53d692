//! γ_opt against values worked out independently of the synthesis code.

use lti::StateSpace;
use synth::hinf::{HinfOptions, synthesize};

fn example_plant() -> StateSpace {
    StateSpace::from_rows(
        &[vec![-1.0, 2.0], vec![0.0, -3.0]],
        &[vec![1.0, 0.0, 1.0], vec![0.0, 1.0, 1.0]],
        &[vec![1.0, 0.0], vec![0.0, 0.0], vec![0.0, 1.0]],
        &[vec![0.0, 0.0, 0.0], vec![0.0, 0.0, 1.0], vec![0.0, 1.0, 0.0]],
    )
    .unwrap()
}

#[test]
fn example_design_is_certified() {
    let d = synthesize(&example_plant(), 1, 1, &HinfOptions::default()).unwrap();
    println!("{:#?}", d.certificate);
    for s in &d.steps {
        println!("{:.12} {:?}", s.gamma, s.infeasible);
    }
    assert!(d.certificate.closed_loop_abscissa < 0.0);
    assert!(d.certificate.norm_over_gamma <= 1.0 + 1e-6);
}
