//! Decoupled blocks checked against their definition: plants built as the direct sum of random
//! generalized plants with scrambled states and signals are split back into exactly those
//! parts, and the transfer matrices (evaluated independently of the index bookkeeping) of the
//! sub-plants, of the assembled controller and of the closed loop agree with the parts'.

use faer::c64;
use lti::StateSpace;
use lti::blocks::{Block, assemble_controller, decoupled_blocks, plant_blocks, sub_system};
use lti::interconnect::lft_lower;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::*;

#[test]
fn scrambled_direct_sums_split_into_their_parts() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for trial in 0..25 {
        let (parts, nmeas, ncon) = random_scenario(&mut rng);
        let plant = direct_sum(&parts);
        let expected: Vec<Block> = parts.iter().map(Part::expected_block).collect();
        assert_eq!(decoupled_blocks(&plant), expected, "trial {trial}");

        let pbs = plant_blocks(&plant, nmeas, ncon).expect("splittable plant");
        assert_eq!(pbs.len(), parts.len());
        for (k, (pb, part)) in pbs.iter().zip(&parts).enumerate() {
            let what = format!("trial {trial}, block {k}");
            assert_eq!(pb.block, expected[k], "{what}");
            assert_eq!((pb.nmeas, pb.ncon), (part.nmeas, part.ncon), "{what}");
            assert_eq!(pb.plant, sub_system(&plant, &pb.block).unwrap(), "{what}");
            // hinfsyn partition of the sub-plant: its w's (z's) first, then its u's (y's).
            let local_in: Vec<usize> = pb
                .block
                .inputs
                .iter()
                .map(|&g| position(&part.inputs, g))
                .collect();
            let local_out: Vec<usize> = pb
                .block
                .outputs
                .iter()
                .map(|&g| position(&part.outputs, g))
                .collect();
            let nw_sub = pb.plant.ninputs() - pb.ncon;
            let nz_sub = pb.plant.noutputs() - pb.nmeas;
            assert!(
                local_in
                    .iter()
                    .enumerate()
                    .all(|(k, &l)| (k < nw_sub) == (l < part.nw())),
                "{what}"
            );
            assert!(
                local_out
                    .iter()
                    .enumerate()
                    .all(|(k, &l)| (k < nz_sub) == (l < part.nz())),
                "{what}"
            );
            for &w in &OMEGAS {
                let got = pb.plant.freq_response(w).unwrap();
                let want = part.g.freq_response(w).unwrap();
                let s = scale(&want);
                for (i, &li) in local_out.iter().enumerate() {
                    for (j, &lj) in local_in.iter().enumerate() {
                        assert_close(got[(i, j)], want[(li, lj)], s, &format!("{what}, ω = {w}"));
                    }
                }
            }
        }
        for &w in &OMEGAS {
            let placed: Vec<_> = parts
                .iter()
                .map(|p| (p.g.freq_response(w).unwrap(), p.outputs.clone(), p.inputs.clone()))
                .collect();
            assert_placed(
                &plant.freq_response(w).unwrap(),
                &placed,
                &format!("trial {trial}, P(j{w})"),
            );
        }
    }
}

#[test]
fn assembled_controller_closes_each_block_separately() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for trial in 0..25 {
        let (parts, nmeas, ncon) = random_scenario(&mut rng);
        let plant = direct_sum(&parts);
        let (nw, nz) = (plant.ninputs() - ncon, plant.noutputs() - nmeas);
        let pbs = plant_blocks(&plant, nmeas, ncon).unwrap();
        let ks: Vec<StateSpace> = pbs
            .iter()
            .map(|pb| {
                let nk = rng.random_range(0..=3);
                random_ss(&mut rng, nk, pb.ncon, pb.nmeas)
            })
            .collect();
        let k = assemble_controller(&pbs, &ks, nmeas, ncon).unwrap();
        assert_eq!((k.noutputs(), k.ninputs()), (ncon, nmeas));
        assert_eq!(k.nstates(), ks.iter().map(StateSpace::nstates).sum::<usize>());

        // Where each block's signals are in the whole plant, from the scrambling (not from
        // the blocks found): the sub-plant keeps the whole plant's relative order.
        let sorted_from =
            |v: &[usize], from: usize| -> Vec<usize> { sorted(v).iter().map(|&i| i - from).collect() };
        let us: Vec<_> = parts
            .iter()
            .map(|p| sorted_from(&p.inputs[p.nw()..], nw))
            .collect();
        let ys: Vec<_> = parts
            .iter()
            .map(|p| sorted_from(&p.outputs[p.nz()..], nz))
            .collect();
        let ws: Vec<_> = parts.iter().map(|p| sorted(&p.inputs[..p.nw()])).collect();
        let zs: Vec<_> = parts.iter().map(|p| sorted(&p.outputs[..p.nz()])).collect();

        let cl = lft_lower(&plant, &k, nmeas, ncon).unwrap();
        let cls: Vec<StateSpace> = pbs
            .iter()
            .zip(&ks)
            .map(|(pb, kb)| lft_lower(&pb.plant, kb, pb.nmeas, pb.ncon).unwrap())
            .collect();
        let union: Vec<c64> = cls.iter().flat_map(|c| c.poles().unwrap()).collect();
        assert_same_poles(&cl.poles().unwrap(), &union, &format!("trial {trial}"));

        for &w in &OMEGAS {
            let placed: Vec<_> = ks
                .iter()
                .enumerate()
                .map(|(b, kb)| (kb.freq_response(w).unwrap(), us[b].clone(), ys[b].clone()))
                .collect();
            assert_placed(
                &k.freq_response(w).unwrap(),
                &placed,
                &format!("trial {trial}, K(j{w})"),
            );
            let placed: Vec<_> = cls
                .iter()
                .enumerate()
                .map(|(b, c)| (c.freq_response(w).unwrap(), zs[b].clone(), ws[b].clone()))
                .collect();
            assert_placed(
                &cl.freq_response(w).unwrap(),
                &placed,
                &format!("trial {trial}, CL(j{w})"),
            );
        }

        // The closed loop (state [x_P; x_K]) decouples into the same blocks.
        let n = plant.nstates();
        let mut k_offset = n;
        let expected: Vec<Block> = parts
            .iter()
            .zip(&ks)
            .enumerate()
            .map(|(b, (p, kb))| {
                let mut states = sorted(&p.states);
                states.extend(k_offset..k_offset + kb.nstates());
                k_offset += kb.nstates();
                Block {
                    states,
                    inputs: ws[b].clone(),
                    outputs: zs[b].clone(),
                }
            })
            .collect();
        assert_eq!(decoupled_blocks(&cl), expected, "trial {trial}");
    }
}

#[test]
fn plants_that_do_not_split_give_none() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    // Fully coupled.
    let g = random_ss(&mut rng, 4, 3, 3);
    let blocks = decoupled_blocks(&g);
    assert_eq!(blocks.len(), 1);
    assert_eq!(blocks[0].states, vec![0, 1, 2, 3]);
    assert!(plant_blocks(&g, 1, 1).is_none());
    // A block without control and measurement, one without measurement, one without states.
    let main = (random_ss(&mut rng, 3, 3, 3), 1, 1);
    for other in [
        (random_ss(&mut rng, 2, 2, 2), 0, 0),
        (random_ss(&mut rng, 2, 2, 2), 0, 1),
        (random_ss(&mut rng, 2, 2, 2), 1, 0),
        (random_ss(&mut rng, 0, 2, 2), 1, 1),
    ] {
        let (parts, nmeas, ncon) = scramble(&mut rng, vec![main.clone(), other]);
        let plant = direct_sum(&parts);
        let expected: Vec<Block> = parts.iter().map(Part::expected_block).collect();
        assert_eq!(decoupled_blocks(&plant), expected);
        assert!(plant_blocks(&plant, nmeas, ncon).is_none());
    }
    // Counts beyond the plant's signals.
    assert!(plant_blocks(&g, 4, 1).is_none());
    assert!(plant_blocks(&g, 1, 4).is_none());
}
