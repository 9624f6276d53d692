//! Design complexity as numbers (the first criterion of Table IV): tuning parameters of the
//! design file, LMIs solved, controller order and number of controllers.

use formats::ControllerFile;
use formats::weights::{ScalarWeight, WeightBlock};
use formats::{Design, PlantSpec};
use serde::Serialize;

/// The design-complexity numbers of one controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Complexity {
    /// Scalar numbers the designer chooses: for MB-PD the bandwidth ratio r of (9) and ζ of
    /// (6); for MB-PD/H∞ also the free coefficients of each distinct weight (a gain 1, a first
    /// order or a rational weight its coefficients less one common scale, (19)/(20) their four
    /// parameters).
    pub tuning_parameters: usize,
    /// Linear matrix inequalities solved (0: MB-PD has none, MB-PD/H∞ solves Riccati
    /// equations).
    pub lmis_solved: usize,
    /// Order of the dynamic controller (0 for MB-PD).
    pub controller_order: usize,
    /// Number of controllers designed (1 for each of these kinds; 2^l for LPV/H∞).
    pub controllers: usize,
}

fn weight_parameters(w: &ScalarWeight) -> usize {
    match w {
        ScalarWeight::Gain(_) => 1,
        ScalarWeight::ControlStandard { .. } | ScalarWeight::PerformanceStandard { .. } => 4,
        ScalarWeight::FirstOrder { .. } => 3,
        ScalarWeight::Rational { num, den, .. } => num.len() + den.len() - 1,
    }
}

fn block_parameters(b: &WeightBlock) -> usize {
    match b {
        WeightBlock::Repeat { weight, .. } => weight_parameters(weight),
        WeightBlock::Diagonal(ws) => ws.iter().map(weight_parameters).sum(),
    }
}

/// The numbers that define the four weights W_u, W_e, W_d, W_n.
fn weight_block_parameters(w: &formats::HinfWeights) -> usize {
    [&w.w_u, &w.w_e, &w.w_d, &w.w_n]
        .into_iter()
        .map(block_parameters)
        .sum()
}

impl Complexity {
    /// The numbers for a design and the controller synthesised from it.
    pub fn of(design: &Design, file: &ControllerFile) -> Self {
        const PD_RULE_PARAMETERS: usize = 2;
        let tuning_parameters = match &design.file.plant {
            PlantSpec::StateSpace(_) => 0,
            PlantSpec::MbPd(_) | PlantSpec::SpatialMbPd(_) => PD_RULE_PARAMETERS,
            PlantSpec::MbPdHinf(spec) => PD_RULE_PARAMETERS + weight_block_parameters(&spec.weights),
            PlantSpec::SpatialMbPdHinf(spec) => PD_RULE_PARAMETERS + weight_block_parameters(&spec.weights),
            PlantSpec::MixedSensitivity(spec) => [&spec.ws, &spec.wu, &spec.wt]
                .into_iter()
                .flatten()
                .map(block_parameters)
                .sum::<usize>(),
            PlantSpec::Polytope(_) => 0,
            PlantSpec::LpvHinf(spec) => weight_block_parameters(&spec.weights),
        };
        let polytopic = file.controller.polytopic();
        Self {
            tuning_parameters,
            lmis_solved: polytopic.map_or(0, |p| p.certificate.lmi_count),
            controller_order: polytopic.map_or_else(
                || file.controller.hinf().map_or(0, |h| h.controller.a.nrows()),
                |p| p.vertices.first().map_or(0, |v| v.controller.a.nrows()),
            ),
            controllers: polytopic.map_or(1, |p| p.vertices.len()),
        }
    }
}
