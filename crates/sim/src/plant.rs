//! The true plant and the controller's model as ffsms parameters: the conversion from a
//! synth plant description (Tables I–II, slosh) and the ±spread perturbation.

use ffsms::{MassAccounting, Parameters};
use formats::PlantDescription;

use crate::SimError;

/// ffsms parameters for a plant description ([`PlantDescription::parameters`]).
pub fn parameters(desc: &PlantDescription) -> Result<Parameters, SimError> {
    Ok(desc.parameters()?)
}

/// How the true plant differs from the description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantVariation {
    /// Relative spread of the uniform parameter factors (0.2 = ±20 %); 0 keeps the
    /// parameters.
    pub spread: f64,
    /// Seed of the factors.
    pub seed: u64,
    /// Whether the flexible panel is part of the plant.
    pub panel: bool,
    /// Whether the fuel slosh is part of the plant.
    pub slosh: bool,
    /// How the appendages' masses are counted.
    pub mass_accounting: MassAccounting,
}

/// The true plant's parameters: `nominal` with the appendage switches and mass accounting of
/// `variation`, every perturbable parameter scaled by its own factor in
/// [1 − spread, 1 + spread] (ffsms [`Parameters::perturbed`]).
pub fn true_parameters(nominal: &Parameters, variation: &PlantVariation) -> Result<Parameters, SimError> {
    let mut p = *nominal;
    p.panel.enabled = variation.panel;
    p.slosh.enabled = variation.slosh;
    p.mass_accounting = variation.mass_accounting;
    Ok(p.perturbed(variation.seed, variation.spread)?.parameters)
}
