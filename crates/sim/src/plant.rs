//! The true plant and the controller's model as ffsms parameters: the conversion from a
//! synth plant description (Tables I–II, slosh) and the ±spread perturbation.

use ffsms::{MassAccounting, Parameters};
use synth::physical::PlantDescription;

use crate::SimError;

/// ffsms parameters for a plant description: Table I bodies, Table II panel and the slosh
/// data. What the description does not say (the panel and slosh mounts) keeps ffsms's
/// defaults ([`Parameters::nominal`]); panel and slosh are enabled and counted as
/// [`MassAccounting::ExtraBodies`]. Only the two-link arm of the paper is supported.
pub fn parameters(desc: &PlantDescription) -> Result<Parameters, SimError> {
    desc.validate().map_err(|e| SimError::Plant(e.to_string()))?;
    let [base, l1, l2] = desc.bodies.as_slice() else {
        return Err(SimError::Plant(format!(
            "{} bodies given; the simulator models the paper's base and two links (3 bodies)",
            desc.bodies.len()
        )));
    };
    let mut p = Parameters::nominal();
    p.base.mass = base.m;
    p.base.inertia = base.inertia;
    p.base.r0 = base.r;
    for (link, body) in p.links.iter_mut().zip([l1, l2]) {
        link.mass = body.m;
        link.inertia = body.inertia;
        link.l = body.l.unwrap_or(0.0);
        link.r = body.r;
    }
    p.panel.youngs_modulus = desc.panel.e;
    p.panel.density = desc.panel.rho;
    p.panel.length = desc.panel.l;
    p.panel.width = desc.panel.w;
    p.panel.thickness = desc.panel.h;
    p.slosh.mass = desc.slosh.m;
    p.slosh.stiffness = desc.slosh.k;
    p.slosh.damping = desc.slosh.c;
    p.validate()?;
    Ok(p)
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
