//! Blocks of hand-made plants: interleaved identical copies, the bit-for-bit `identical`
//! test, and degenerate systems and errors.

use lti::blocks::{Block, assemble_controller, decoupled_blocks, identical, plant_blocks, sub_system};
use lti::{LtiError, Matrix, StateSpace};

mod common;
use common::*;

/// Double integrator `ẍ = u + w₁`, `z = [x; 0.1 u]`, `y = x + 0.01 w₂`.
fn weighted_double_integrator() -> StateSpace {
    StateSpace::from_rows(
        &[vec![0.0, 1.0], vec![0.0, 0.0]],
        &[vec![0.0, 0.0, 0.0], vec![1.0, 0.0, 1.0]],
        &[vec![1.0, 0.0], vec![0.0, 0.0], vec![1.0, 0.0]],
        &[vec![0.0, 0.0, 0.0], vec![0.0, 0.0, 0.1], vec![0.0, 0.01, 0.0]],
    )
    .unwrap()
}

#[test]
fn interleaved_copies_are_two_identical_blocks() {
    let g = weighted_double_integrator();
    // Copy c: state k → 2k + c, inputs w₁ w₂ u → 0 + c, 2 + c, 4 + c, outputs likewise.
    let parts: Vec<Part> = (0..2)
        .map(|c| Part {
            g: g.clone(),
            nmeas: 1,
            ncon: 1,
            states: vec![c, 2 + c],
            inputs: vec![c, 2 + c, 4 + c],
            outputs: vec![c, 2 + c, 4 + c],
        })
        .collect();
    let plant = direct_sum(&parts);
    let pbs = plant_blocks(&plant, 2, 2).expect("two copies");
    assert_eq!(pbs.len(), 2);
    for (pb, c) in pbs.iter().zip(0..) {
        assert_eq!(
            pb.block,
            Block {
                states: vec![c, 2 + c],
                inputs: vec![c, 2 + c, 4 + c],
                outputs: vec![c, 2 + c, 4 + c],
            }
        );
        assert_eq!((pb.nmeas, pb.ncon), (1, 1));
        assert!(identical(&pb.plant, &g));
    }
    assert!(identical(&pbs[0].plant, &pbs[1].plant));
}

fn with_entry(g: &StateSpace, row: usize, col: usize, f: impl Fn(f64) -> f64) -> StateSpace {
    let mut d = g.d().clone();
    d[(row, col)] = f(d[(row, col)]);
    StateSpace::new(g.a().clone(), g.b().clone(), g.c().clone(), d).unwrap()
}

#[test]
fn identical_is_bit_for_bit() {
    let g = weighted_double_integrator();
    assert!(identical(&g, &g.clone()));
    let ulp = with_entry(&g, 1, 2, |x| f64::from_bits(x.to_bits() + 1));
    assert!(!identical(&g, &ulp));
    assert!(!identical(&g, &with_entry(&g, 0, 0, |_| -0.0)));
    let smaller = sub_system(
        &g,
        &Block {
            states: vec![0, 1],
            inputs: vec![0, 2],
            outputs: vec![0, 1, 2],
        },
    )
    .unwrap();
    assert!(!identical(&g, &smaller));
}

#[test]
fn degenerate_systems_and_errors() {
    let empty = StateSpace::gain(Matrix::zeros(0, 0));
    assert!(decoupled_blocks(&empty).is_empty());
    assert!(plant_blocks(&empty, 0, 0).is_none());
    assert!(plant_blocks(&empty, 1, 1).is_none());

    // All-zero matrices: every state, input and output alone; states, then inputs, then outputs.
    let zero = StateSpace::new(
        Matrix::zeros(2, 2),
        Matrix::zeros(2, 2),
        Matrix::zeros(1, 2),
        Matrix::zeros(1, 2),
    )
    .unwrap();
    let alone = |s: &[usize], i: &[usize], o: &[usize]| Block {
        states: s.to_vec(),
        inputs: i.to_vec(),
        outputs: o.to_vec(),
    };
    assert_eq!(
        decoupled_blocks(&zero),
        vec![
            alone(&[0], &[], &[]),
            alone(&[1], &[], &[]),
            alone(&[], &[0], &[]),
            alone(&[], &[1], &[]),
            alone(&[], &[], &[0])
        ]
    );
    assert!(plant_blocks(&zero, 1, 1).is_none());

    // A static gain pairs inputs and outputs through D only.
    let gain = StateSpace::gain(Matrix::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 }));
    assert_eq!(
        decoupled_blocks(&gain),
        vec![alone(&[], &[0], &[0]), alone(&[], &[1], &[1])]
    );
    assert!(plant_blocks(&gain, 1, 1).is_none());

    let g = weighted_double_integrator();
    let bad = alone(&[0, 2], &[0], &[0]);
    assert!(matches!(sub_system(&g, &bad), Err(LtiError::Incompatible { .. })));

    let parts: Vec<Part> = (0..2)
        .map(|c| Part {
            g: g.clone(),
            nmeas: 1,
            ncon: 1,
            states: vec![2 * c, 2 * c + 1],
            inputs: vec![2 * c, 2 * c + 1, 4 + c],
            outputs: vec![2 * c, 2 * c + 1, 4 + c],
        })
        .collect();
    let pbs = plant_blocks(&direct_sum(&parts), 2, 2).unwrap();
    let k1 = StateSpace::gain(Matrix::from_fn(1, 1, |_, _| -1.0));
    let incompatible = |r: Result<StateSpace, LtiError>| matches!(r, Err(LtiError::Incompatible { .. }));
    assert!(incompatible(assemble_controller(
        &pbs,
        std::slice::from_ref(&k1),
        2,
        2
    )));
    assert!(incompatible(assemble_controller(
        &pbs,
        &[k1.clone(), StateSpace::gain(Matrix::zeros(1, 2))],
        2,
        2
    )));
    assert!(incompatible(assemble_controller(
        &pbs,
        &[k1.clone(), k1.clone()],
        1,
        2
    )));
    assert!(incompatible(assemble_controller(
        &pbs,
        &[k1.clone(), k1.clone()],
        7,
        2
    )));
    let mut overlapping = pbs.clone();
    overlapping[1].block.inputs = overlapping[0].block.inputs.clone();
    assert!(incompatible(assemble_controller(
        &overlapping,
        &[k1.clone(), k1.clone()],
        2,
        2
    )));
    let k = assemble_controller(&pbs, &[k1.clone(), k1], 2, 2).unwrap();
    assert_eq!(k.d()[(0, 0)], -1.0);
    assert_eq!(k.d()[(1, 1)], -1.0);
    assert_eq!(k.d()[(0, 1)], 0.0);
}
