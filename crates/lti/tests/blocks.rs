//! Decoupled blocks checked against their definition: plants built as the direct sum of random
//! generalized plants with scrambled states and signals are split back into exactly those
//! parts, and the transfer matrices (evaluated independently of the index bookkeeping) of the
//! sub-plants, of the assembled controller and of the closed loop agree with the parts'.

use faer::{Mat, c64};
use lti::blocks::{Block, assemble_controller, decoupled_blocks, identical, plant_blocks, sub_system};
use lti::interconnect::lft_lower;
use lti::{LtiError, Matrix, StateSpace};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type CMat = Mat<c64>;

const OMEGAS: [f64; 4] = [0.0, 0.37, 1.9, 23.0];

/// A nonzero random number, `±[0.1, 1)`.
fn nonzero(rng: &mut ChaCha8Rng) -> f64 {
    let v = rng.random_range(0.1..1.0);
    if rng.random_bool(0.5) { v } else { -v }
}

/// A dense realization (no zero entries) with a stable-leaning `A`.
fn random_ss(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize) -> StateSpace {
    let a = Matrix::from_fn(n, n, |i, j| {
        if i == j {
            -2.0 - rng.random_range(0.0..1.0)
        } else {
            0.5 * nonzero(rng)
        }
    });
    let b = Matrix::from_fn(n, m, |_, _| nonzero(rng));
    let c = Matrix::from_fn(p, n, |_, _| nonzero(rng));
    let d = Matrix::from_fn(p, m, |_, _| 0.3 * nonzero(rng));
    StateSpace::new(a, b, c, d).unwrap()
}

/// One part of a direct sum: its own plant `[w, u] → [z, y]` and where its states, inputs and
/// outputs go in the whole plant (local index → global index).
struct Part {
    g: StateSpace,
    nmeas: usize,
    ncon: usize,
    states: Vec<usize>,
    inputs: Vec<usize>,
    outputs: Vec<usize>,
}

impl Part {
    fn nw(&self) -> usize {
        self.g.ninputs() - self.ncon
    }
    fn nz(&self) -> usize {
        self.g.noutputs() - self.nmeas
    }
    fn expected_block(&self) -> Block {
        Block {
            states: sorted(&self.states),
            inputs: sorted(&self.inputs),
            outputs: sorted(&self.outputs),
        }
    }
}

fn sorted(v: &[usize]) -> Vec<usize> {
    let mut v = v.to_vec();
    v.sort_unstable();
    v
}

fn position(map: &[usize], global: usize) -> usize {
    map.iter().position(|&x| x == global).unwrap()
}

/// The whole plant: every part's entries scattered to its global rows and columns.
fn direct_sum(parts: &[Part]) -> StateSpace {
    let n: usize = parts.iter().map(|p| p.g.nstates()).sum();
    let m: usize = parts.iter().map(|p| p.g.ninputs()).sum();
    let q: usize = parts.iter().map(|p| p.g.noutputs()).sum();
    let (mut a, mut b) = (Matrix::zeros(n, n), Matrix::zeros(n, m));
    let (mut c, mut d) = (Matrix::zeros(q, n), Matrix::zeros(q, m));
    for p in parts {
        let (s, u, y) = (&p.states, &p.inputs, &p.outputs);
        for (i, &si) in s.iter().enumerate() {
            for (j, &sj) in s.iter().enumerate() {
                a[(si, sj)] = p.g.a()[(i, j)];
            }
            for (j, &uj) in u.iter().enumerate() {
                b[(si, uj)] = p.g.b()[(i, j)];
            }
        }
        for (i, &yi) in y.iter().enumerate() {
            for (j, &sj) in s.iter().enumerate() {
                c[(yi, sj)] = p.g.c()[(i, j)];
            }
            for (j, &uj) in u.iter().enumerate() {
                d[(yi, uj)] = p.g.d()[(i, j)];
            }
        }
    }
    StateSpace::new(a, b, c, d).unwrap()
}

fn shuffled(rng: &mut ChaCha8Rng, n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    v.shuffle(rng);
    v
}

/// Places the plants `(g, nmeas, ncon)` by random permutations of the states, of the w's, z's,
/// u's and y's, with the u's last among the inputs and the y's last among the outputs.
fn scramble(rng: &mut ChaCha8Rng, plants: Vec<(StateSpace, usize, usize)>) -> (Vec<Part>, usize, usize) {
    let sum = |f: &dyn Fn(&(StateSpace, usize, usize)) -> usize| plants.iter().map(f).sum::<usize>();
    let n = sum(&|p| p.0.nstates());
    let nu = sum(&|p| p.2);
    let ny = sum(&|p| p.1);
    let nw = sum(&|p| p.0.ninputs() - p.2);
    let nz = sum(&|p| p.0.noutputs() - p.1);
    let (ps, pw, pu) = (shuffled(rng, n), shuffled(rng, nw), shuffled(rng, nu));
    let (pz, py) = (shuffled(rng, nz), shuffled(rng, ny));
    let mut off = [0usize; 5];
    let mut parts = Vec::new();
    for (g, nmeas, ncon) in plants {
        let (gn, gw, gz) = (g.nstates(), g.ninputs() - ncon, g.noutputs() - nmeas);
        let states = (0..gn).map(|k| ps[off[0] + k]).collect();
        let inputs = (0..gw)
            .map(|k| pw[off[1] + k])
            .chain((0..ncon).map(|k| nw + pu[off[2] + k]))
            .collect();
        let outputs = (0..gz)
            .map(|k| pz[off[3] + k])
            .chain((0..nmeas).map(|k| nz + py[off[4] + k]))
            .collect();
        off = [
            off[0] + gn,
            off[1] + gw,
            off[2] + ncon,
            off[3] + gz,
            off[4] + nmeas,
        ];
        parts.push(Part {
            g,
            nmeas,
            ncon,
            states,
            inputs,
            outputs,
        });
    }
    // The order decoupled_blocks promises: by smallest state index, stateless parts last by
    // smallest input index (then output index).
    let first = |v: &[usize]| v.iter().copied().min().unwrap_or(usize::MAX);
    parts.sort_by_key(|p| (first(&p.states), first(&p.inputs), first(&p.outputs)));
    (parts, ny, nu)
}

/// 2 or 3 random generalized plants with random sizes, scrambled.
fn random_scenario(rng: &mut ChaCha8Rng) -> (Vec<Part>, usize, usize) {
    let count = rng.random_range(2..=3);
    let plants = (0..count)
        .map(|_| {
            let n = rng.random_range(1..=4);
            let (nw, nz) = (rng.random_range(1..=3), rng.random_range(1..=3));
            let (nmeas, ncon) = (rng.random_range(1..=2), rng.random_range(1..=2));
            (random_ss(rng, n, nz + nmeas, nw + ncon), nmeas, ncon)
        })
        .collect();
    scramble(rng, plants)
}

fn abs(z: c64) -> f64 {
    z.re.hypot(z.im)
}

fn scale(m: &CMat) -> f64 {
    let mut s: f64 = 1.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s = s.max(abs(m[(i, j)]));
        }
    }
    s
}

fn assert_close(got: c64, want: c64, scale: f64, what: &str) {
    let err = (got.re - want.re).hypot(got.im - want.im);
    assert!(
        err <= 1e-12 * scale,
        "{what}: got {got:?}, want {want:?} (error {err:.3e})"
    );
}

/// Checks `whole[(rows[i], cols[j])] = part[(i, j)]` and that every entry of `whole` outside the
/// parts' rows × columns is exactly zero.
fn assert_placed(whole: &CMat, parts: &[(CMat, Vec<usize>, Vec<usize>)], what: &str) {
    let mut covered = vec![vec![false; whole.ncols()]; whole.nrows()];
    for (k, (part, rows, cols)) in parts.iter().enumerate() {
        let s = scale(part);
        for (i, &r) in rows.iter().enumerate() {
            for (j, &c) in cols.iter().enumerate() {
                assert_close(
                    whole[(r, c)],
                    part[(i, j)],
                    s,
                    &format!("{what}, block {k} ({i}, {j})"),
                );
                covered[r][c] = true;
            }
        }
    }
    for (r, row) in covered.iter().enumerate() {
        for (c, &cov) in row.iter().enumerate() {
            let z = whole[(r, c)];
            assert!(
                cov || (z.re == 0.0 && z.im == 0.0),
                "{what}: entry ({r}, {c}) between blocks is {z:?}"
            );
        }
    }
}

/// Multisets equal: every eigenvalue of `got` matched to a distinct nearby one of `want`.
fn assert_same_poles(got: &[c64], want: &[c64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: pole counts");
    let mut used = vec![false; want.len()];
    for &l in got {
        let (k, dist) = want
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, &m)| (k, (l.re - m.re).hypot(l.im - m.im)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(
            dist <= 1e-9 * (1.0 + abs(l)),
            "{what}: pole {l:?} unmatched (nearest at {dist:.3e})"
        );
        used[k] = true;
    }
}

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
