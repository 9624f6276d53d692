//! The polytopic plant and the checks on its vertices (dimensions, the matrices that must not
//! vary, D22 = 0).

use faer::Mat;
use lti::StateSpace;
use lti::interconnect::Partition;

use super::LpvError;

/// Largest difference between vertices, relative to the size of vertex 0's matrix, with which
/// B2, C2, D12, D21 still count as the same at every vertex.
const VERTEX_INDEPENDENCE_TOL: f64 = 1e-12;

/// A polytopic generalized plant: vertex plants with one partition.
#[derive(Debug, Clone)]
pub struct PolytopicPlant {
    /// The vertex plants Π_k, each `[A B1 B2; C1 D11 D12; C2 D21 D22]`.
    pub vertices: Vec<StateSpace>,
    /// Number of measurements (the last outputs).
    pub nmeas: usize,
    /// Number of controls (the last inputs).
    pub ncon: usize,
}

impl PolytopicPlant {
    /// The polytope of `vertices`, in the partition of the first (checked against the others
    /// by the synthesis).
    pub fn of(vertices: &[lti::Partitioned]) -> Self {
        Self {
            vertices: vertices.iter().map(|p| p.sys().clone()).collect(),
            nmeas: vertices.first().map_or(0, lti::Partitioned::nmeas),
            ncon: vertices.first().map_or(0, lti::Partitioned::ncon),
        }
    }
}

/// The plant's vertices partitioned and checked (dimensions, vertex-independence, D22 = 0).
pub(super) fn partitions(plant: &PolytopicPlant) -> Result<Vec<Partition>, LpvError> {
    let first = plant.vertices.first().ok_or_else(|| LpvError::Polytope {
        detail: "no vertices given".into(),
    })?;
    let shape = |p: &StateSpace| (p.nstates(), p.ninputs(), p.noutputs());
    if let Some((k, p)) = plant
        .vertices
        .iter()
        .enumerate()
        .find(|(_, p)| shape(p) != shape(first))
    {
        return Err(LpvError::Polytope {
            detail: format!(
                "vertex {k} has (states, inputs, outputs) = {:?}, vertex 0 has {:?}",
                shape(p),
                shape(first)
            ),
        });
    }
    let parts = plant
        .vertices
        .iter()
        .enumerate()
        .map(|(vertex, p)| {
            Partition::of(p, plant.nmeas, plant.ncon).map_err(|source| LpvError::Partition { vertex, source })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let diff = |a: &Mat<f64>, b: &Mat<f64>| {
        let mut d = 0.0_f64;
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                d = d.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        d
    };
    let size = |a: &Mat<f64>| diff(a, &Mat::zeros(a.nrows(), a.ncols()));
    for (k, p) in parts.iter().enumerate() {
        let d22 = size(&p.d22);
        if d22 > 0.0 {
            return Err(LpvError::D22 {
                vertex: k,
                largest: d22,
            });
        }
        let pairs: [(&'static str, &Mat<f64>, &Mat<f64>); 4] = [
            ("B2", &p.b2, &parts[0].b2),
            ("C2", &p.c2, &parts[0].c2),
            ("D12", &p.d12, &parts[0].d12),
            ("D21", &p.d21, &parts[0].d21),
        ];
        for (name, m, m0) in pairs {
            let d = diff(m, m0);
            if d > VERTEX_INDEPENDENCE_TOL * size(m0).max(f64::MIN_POSITIVE) {
                return Err(LpvError::VertexDependent {
                    matrix: name,
                    vertex: k,
                    difference: d,
                });
            }
        }
    }
    Ok(parts)
}
