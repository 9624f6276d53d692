//! Exact decoupling of a realization, or of a generalized plant, into independent blocks.
//!
//! The blocks are the connected components of the zero pattern of `[[A, B], [C, D]]`: states,
//! inputs and outputs are nodes, and every entry that is not exactly zero joins its row node to
//! its column node. There is no tolerance, so the system is exactly the direct sum of its
//! blocks (up to a permutation of states, inputs and outputs): an H∞ synthesis may solve each
//! block of a plant separately, and the H∞ norm of a block-diagonal system is the largest of
//! its blocks' norms.

use crate::{LtiError, Matrix, StateSpace};

/// One block: which states, inputs and outputs of the whole system belong to it (sorted indices).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Block {
    /// State indices of the whole system, ascending.
    pub states: Vec<usize>,
    /// Input indices of the whole system, ascending.
    pub inputs: Vec<usize>,
    /// Output indices of the whole system, ascending.
    pub outputs: Vec<usize>,
}

/// Union–find over `0..n` whose representative is always the smallest member.
struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        Self {
            parent: (0..n).collect(),
        }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, i: usize, j: usize) {
        let (ri, rj) = (self.find(i), self.find(j));
        self.parent[ri.max(rj)] = ri.min(rj);
    }

    /// Joins `row_offset + i` to `col_offset + j` for every entry `m[(i, j)] ≠ 0`.
    fn join_nonzeros(&mut self, m: &Matrix, row_offset: usize, col_offset: usize) {
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                if m[(i, j)] != 0.0 {
                    self.union(row_offset + i, col_offset + j);
                }
            }
        }
    }
}

/// The connected components of the graph whose nodes are the states, inputs and outputs and
/// whose edges are the nonzero entries of A (state–state), B (state–input), C (output–state),
/// D (output–input).
///
/// Entries that are exactly `0.0` (or `-0.0`) are absent edges; there is no tolerance, so the
/// decomposition is exact. Inputs or outputs that touch nothing form their own blocks (with no
/// states). Blocks are ordered by their smallest state index; the stateless blocks come last,
/// those with inputs ordered by their smallest input index, then those made of outputs only,
/// by their output index. An empty system has no blocks.
pub fn decoupled_blocks(g: &StateSpace) -> Vec<Block> {
    let (n, m, p) = (g.nstates(), g.ninputs(), g.noutputs());
    // Nodes: states 0..n, inputs n..n+m, outputs n+m..n+m+p.
    let (input0, output0) = (n, n + m);
    let mut uf = UnionFind::new(n + m + p);
    uf.join_nonzeros(g.a(), 0, 0);
    uf.join_nonzeros(g.b(), 0, input0);
    uf.join_nonzeros(g.c(), output0, 0);
    uf.join_nonzeros(g.d(), output0, input0);

    // The representative is the smallest node, so numbering components in the order their
    // representatives appear orders them by smallest node: states first, then inputs, outputs.
    let mut block_of_root: Vec<Option<usize>> = vec![None; n + m + p];
    let mut blocks: Vec<Block> = Vec::new();
    for node in 0..n + m + p {
        let root = uf.find(node);
        let k = *block_of_root[root].get_or_insert_with(|| {
            blocks.push(Block::default());
            blocks.len() - 1
        });
        let block = &mut blocks[k];
        if node < input0 {
            block.states.push(node);
        } else if node < output0 {
            block.inputs.push(node - input0);
        } else {
            block.outputs.push(node - output0);
        }
    }
    blocks
}

fn check_indices(what: &str, indices: &[usize], len: usize) -> Result<(), LtiError> {
    match indices.iter().find(|&&i| i >= len) {
        Some(i) => Err(LtiError::Incompatible {
            what: format!("block: {what} index {i} is out of range for a system with {len} {what}s"),
        }),
        None => Ok(()),
    }
}

/// The sub-system of one block: the rows and columns of `A`, `B`, `C`, `D` of its states,
/// inputs and outputs, in the block's order.
///
/// Fails with [`LtiError::Incompatible`] when an index is out of range for `g`.
pub fn sub_system(g: &StateSpace, block: &Block) -> Result<StateSpace, LtiError> {
    check_indices("state", &block.states, g.nstates())?;
    check_indices("input", &block.inputs, g.ninputs())?;
    check_indices("output", &block.outputs, g.noutputs())?;
    let pick = |m: &Matrix, rows: &[usize], cols: &[usize]| {
        Matrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
    };
    let (s, u, y) = (&block.states, &block.inputs, &block.outputs);
    StateSpace::new(
        pick(g.a(), s, s),
        pick(g.b(), s, u),
        pick(g.c(), y, s),
        pick(g.d(), y, u),
    )
}

fn same_bits(x: &Matrix, y: &Matrix) -> bool {
    x.nrows() == y.nrows()
        && x.ncols() == y.ncols()
        && (0..x.ncols()).all(|j| (0..x.nrows()).all(|i| x[(i, j)].to_bits() == y[(i, j)].to_bits()))
}

/// Whether two sub-systems are identical bit for bit (same shapes, same entries, `0.0` and
/// `-0.0` told apart): then one synthesis or one norm computation serves both.
pub fn identical(a: &StateSpace, b: &StateSpace) -> bool {
    same_bits(a.a(), b.a()) && same_bits(a.b(), b.b()) && same_bits(a.c(), b.c()) && same_bits(a.d(), b.d())
}

/// A block of a generalized plant with its own counts of measurements and controls.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantBlock {
    /// Its states, inputs and outputs in the whole plant. The inputs are ascending, so the
    /// exogenous inputs `w_i` come before the controls `u_i`; likewise outputs `z_i` before `y_i`.
    pub block: Block,
    /// The block's own generalized plant ([`sub_system`] of `block`), in the `hinfsyn`
    /// partition with `nmeas` measurements and `ncon` controls.
    pub plant: StateSpace,
    /// Number of measurements `y_i` (the last outputs of `plant`).
    pub nmeas: usize,
    /// Number of controls `u_i` (the last inputs of `plant`).
    pub ncon: usize,
}

/// Splits `P` (`hinfsyn` partition: the last `ncon` inputs are controls, the last `nmeas`
/// outputs measurements) into decoupled blocks in which each block's inputs are ordered
/// `[w_i, u_i]` and outputs `[z_i, y_i]` (keeping the relative order within each), so that each
/// block is itself a generalized plant in the `hinfsyn` partition.
///
/// Returns `None` when there is only one block (or none), when some block has no control or
/// no measurement, or when some block has no states (then the caller solves the whole plant);
/// also when `ncon` or `nmeas` exceeds the plant's inputs or outputs.
pub fn plant_blocks(p: &StateSpace, nmeas: usize, ncon: usize) -> Option<Vec<PlantBlock>> {
    if ncon > p.ninputs() || nmeas > p.noutputs() {
        return None;
    }
    let (nw, nz) = (p.ninputs() - ncon, p.noutputs() - nmeas);
    let blocks = decoupled_blocks(p);
    if blocks.len() < 2 {
        return None;
    }
    blocks
        .into_iter()
        .map(|block| {
            let ncon = block.inputs.iter().filter(|&&j| j >= nw).count();
            let nmeas = block.outputs.iter().filter(|&&i| i >= nz).count();
            if block.states.is_empty() || ncon == 0 || nmeas == 0 {
                return None;
            }
            let plant = sub_system(p, &block).ok()?;
            Some(PlantBlock {
                block,
                plant,
                nmeas,
                ncon,
            })
        })
        .collect()
}

/// Checks that `indices` (one block's inputs or outputs) are in range, not taken by an
/// earlier block, and that exactly the last `nlast` of them are at or past `first_last`
/// (controls or measurements); returns those, counted from `first_last`.
fn split_signals(
    what: &str,
    block: usize,
    indices: &[usize],
    nlast: usize,
    first_last: usize,
    taken: &mut [bool],
) -> Result<Vec<usize>, LtiError> {
    let bad = |why: String| LtiError::Incompatible {
        what: format!("assemble_controller: block {block}: {why}"),
    };
    if nlast > indices.len() {
        return Err(bad(format!(
            "{nlast} {what}s claimed but only {} signals",
            indices.len()
        )));
    }
    let split = indices.len() - nlast;
    for (pos, &i) in indices.iter().enumerate() {
        if i >= taken.len() {
            return Err(bad(format!(
                "signal {i} out of range (the plant has {})",
                taken.len()
            )));
        }
        if taken[i] {
            return Err(bad(format!("signal {i} belongs to more than one block")));
        }
        taken[i] = true;
        if (i >= first_last) != (pos >= split) {
            return Err(bad(format!("signal {i} is not ordered with the block's {what}s")));
        }
    }
    Ok(indices[split..].iter().map(|&i| i - first_last).collect())
}

/// Assembles per-block controllers `K_i` (`u_i = K_i y_i`, each with `noutputs` = the block's
/// `ncon` and `ninputs` = the block's `nmeas`) into one controller of the whole plant
/// (`u = K y` in the whole plant's `u` and `y` order).
///
/// The realisation is block diagonal (state `[x_K1; x_K2; …]`), with the inputs and outputs of
/// each `K_i` placed at its block's measurements and controls. The whole plant's sizes are
/// those of the union of the blocks; `nmeas` and `ncon` are its counts of measurements and
/// controls. Fails with [`LtiError::Incompatible`] when the number of controllers or a
/// controller's shape does not match, or when the blocks do not partition the plant's signals
/// consistently with `nmeas` and `ncon`.
pub fn assemble_controller(
    blocks: &[PlantBlock],
    controllers: &[StateSpace],
    nmeas: usize,
    ncon: usize,
) -> Result<StateSpace, LtiError> {
    let incompatible = |what: String| LtiError::Incompatible { what };
    if blocks.len() != controllers.len() {
        return Err(incompatible(format!(
            "assemble_controller: {} blocks but {} controllers",
            blocks.len(),
            controllers.len()
        )));
    }
    let m: usize = blocks.iter().map(|b| b.block.inputs.len()).sum();
    let p: usize = blocks.iter().map(|b| b.block.outputs.len()).sum();
    if ncon > m || nmeas > p {
        return Err(incompatible(format!(
            "assemble_controller: the blocks have {m} inputs and {p} outputs in all, fewer than \
             ncon = {ncon} or nmeas = {nmeas}"
        )));
    }
    let (mut inputs_taken, mut outputs_taken) = (vec![false; m], vec![false; p]);
    let mut placed = Vec::with_capacity(blocks.len());
    for (k, (pb, kc)) in blocks.iter().zip(controllers).enumerate() {
        if kc.noutputs() != pb.ncon || kc.ninputs() != pb.nmeas {
            return Err(incompatible(format!(
                "assemble_controller: controller {k} is {}×{} but its block has {} controls and {} \
                 measurements",
                kc.noutputs(),
                kc.ninputs(),
                pb.ncon,
                pb.nmeas
            )));
        }
        let u = split_signals(
            "control",
            k,
            &pb.block.inputs,
            pb.ncon,
            m - ncon,
            &mut inputs_taken,
        )?;
        let y = split_signals(
            "measurement",
            k,
            &pb.block.outputs,
            pb.nmeas,
            p - nmeas,
            &mut outputs_taken,
        )?;
        placed.push((kc, u, y));
    }
    // Each block's signals are distinct and in range, and there are m (p) of them in all, so
    // they cover every input (output) of the plant exactly once.
    let nk: usize = controllers.iter().map(StateSpace::nstates).sum();
    let mut a = Matrix::zeros(nk, nk);
    let mut b = Matrix::zeros(nk, nmeas);
    let mut c = Matrix::zeros(ncon, nk);
    let mut d = Matrix::zeros(ncon, nmeas);
    let mut offset = 0;
    for (kc, u, y) in placed {
        let n = kc.nstates();
        for i in 0..n {
            for j in 0..n {
                a[(offset + i, offset + j)] = kc.a()[(i, j)];
            }
            for (j, &yj) in y.iter().enumerate() {
                b[(offset + i, yj)] = kc.b()[(i, j)];
            }
        }
        for (i, &ui) in u.iter().enumerate() {
            for j in 0..n {
                c[(ui, offset + j)] = kc.c()[(i, j)];
            }
            for (j, &yj) in y.iter().enumerate() {
                d[(ui, yj)] = kc.d()[(i, j)];
            }
        }
        offset += n;
    }
    StateSpace::new(a, b, c, d)
}
