//! Helpers shared by the block tests: random generalized plants, their scrambled direct sums
//! and the comparisons of transfer matrices and poles. Each test binary uses a subset of them.
#![allow(dead_code)]

use faer::{Mat, c64};
use lti::blocks::Block;
use lti::{Matrix, StateSpace};
use rand::Rng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

pub type CMat = Mat<c64>;

pub const OMEGAS: [f64; 4] = [0.0, 0.37, 1.9, 23.0];

/// A nonzero random number, `±[0.1, 1)`.
pub fn nonzero(rng: &mut ChaCha8Rng) -> f64 {
    let v = rng.random_range(0.1..1.0);
    if rng.random_bool(0.5) { v } else { -v }
}

/// A dense realization (no zero entries) with a stable-leaning `A`.
pub fn random_ss(rng: &mut ChaCha8Rng, n: usize, p: usize, m: usize) -> StateSpace {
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
pub struct Part {
    pub g: StateSpace,
    pub nmeas: usize,
    pub ncon: usize,
    pub states: Vec<usize>,
    pub inputs: Vec<usize>,
    pub outputs: Vec<usize>,
}

impl Part {
    pub fn nw(&self) -> usize {
        self.g.ninputs() - self.ncon
    }
    pub fn nz(&self) -> usize {
        self.g.noutputs() - self.nmeas
    }
    pub fn expected_block(&self) -> Block {
        Block {
            states: sorted(&self.states),
            inputs: sorted(&self.inputs),
            outputs: sorted(&self.outputs),
        }
    }
}

pub fn sorted(v: &[usize]) -> Vec<usize> {
    let mut v = v.to_vec();
    v.sort_unstable();
    v
}

pub fn position(map: &[usize], global: usize) -> usize {
    map.iter().position(|&x| x == global).unwrap()
}

/// The whole plant: every part's entries scattered to its global rows and columns.
pub fn direct_sum(parts: &[Part]) -> StateSpace {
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

pub fn shuffled(rng: &mut ChaCha8Rng, n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    v.shuffle(rng);
    v
}

/// Places the plants `(g, nmeas, ncon)` by random permutations of the states, of the w's, z's,
/// u's and y's, with the u's last among the inputs and the y's last among the outputs.
pub fn scramble(rng: &mut ChaCha8Rng, plants: Vec<(StateSpace, usize, usize)>) -> (Vec<Part>, usize, usize) {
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
pub fn random_scenario(rng: &mut ChaCha8Rng) -> (Vec<Part>, usize, usize) {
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

pub fn abs(z: c64) -> f64 {
    z.re.hypot(z.im)
}

pub fn scale(m: &CMat) -> f64 {
    let mut s: f64 = 1.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s = s.max(abs(m[(i, j)]));
        }
    }
    s
}

pub fn assert_close(got: c64, want: c64, scale: f64, what: &str) {
    let err = (got.re - want.re).hypot(got.im - want.im);
    assert!(
        err <= 1e-12 * scale,
        "{what}: got {got:?}, want {want:?} (error {err:.3e})"
    );
}

/// Checks `whole[(rows[i], cols[j])] = part[(i, j)]` and that every entry of `whole` outside the
/// parts' rows × columns is exactly zero.
pub fn assert_placed(whole: &CMat, parts: &[(CMat, Vec<usize>, Vec<usize>)], what: &str) {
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
pub fn assert_same_poles(got: &[c64], want: &[c64], what: &str) {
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
