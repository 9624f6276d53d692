//! A generalized plant with its partition: the one type the H∞ synthesis, the polytope, the
//! weighted-plant builders and the design parser hand each other.

use crate::interconnect::Partition;
use crate::{LtiError, StateSpace};

/// A generalized plant `P` in the `hinfsyn(P, nmeas, ncon)` convention: inputs `[w; u]`,
/// outputs `[z; y]`, the last `ncon` inputs the controls `u`, the last `nmeas` outputs the
/// measurements `y`; at least one of each, and at least one exogenous input and one
/// performance output (checked by [`Partitioned::new`], so the fields are private).
#[derive(Debug, Clone, PartialEq)]
pub struct Partitioned {
    sys: StateSpace,
    nmeas: usize,
    ncon: usize,
}

impl Partitioned {
    /// `P` with `nmeas` measurements and `ncon` controls; both must be at least 1 and leave at
    /// least one exogenous input and one performance output.
    pub fn new(sys: StateSpace, nmeas: usize, ncon: usize) -> Result<Self, LtiError> {
        if ncon == 0 || nmeas == 0 || ncon >= sys.ninputs() || nmeas >= sys.noutputs() {
            return Err(LtiError::Incompatible {
                what: format!(
                    "partition: the plant has {} inputs and {} outputs; ncon = {ncon} and nmeas = {nmeas} must be at least 1 and leave at least one exogenous input and one performance output",
                    sys.ninputs(),
                    sys.noutputs()
                ),
            });
        }
        Ok(Self { sys, nmeas, ncon })
    }

    /// `P`.
    pub fn sys(&self) -> &StateSpace {
        &self.sys
    }

    /// Number of measurements (the last outputs).
    pub fn nmeas(&self) -> usize {
        self.nmeas
    }

    /// Number of controls (the last inputs).
    pub fn ncon(&self) -> usize {
        self.ncon
    }

    /// `P`, given back.
    pub fn into_sys(self) -> StateSpace {
        self.sys
    }

    /// Number of exogenous inputs `w`.
    pub fn nw(&self) -> usize {
        self.sys.ninputs() - self.ncon
    }

    /// Number of performance outputs `z`.
    pub fn nz(&self) -> usize {
        self.sys.noutputs() - self.nmeas
    }

    /// The nine blocks `A, B1, B2, C1, C2, D11, D12, D21, D22`.
    pub fn blocks(&self) -> Partition {
        Partition::of(&self.sys, self.nmeas, self.ncon)
            .expect("a Partitioned plant's sizes were checked when it was built")
    }
}
