//! The true spatial plant: the scenario's robot and appendages with every mass property and
//! appendage parameter scaled by its own factor in [1 − spread, 1 + spread], and the
//! appendage switches.

use ffsms::spatial::{BaseAppendages, MassProperties, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How the true plant differs from the nominal robot and appendages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialVariation {
    /// Relative spread of the uniform factors (0.2 = ±20 %); 0 keeps every value.
    pub spread: f64,
    /// Seed of the factors.
    pub seed: u64,
    /// Whether the flexible panel is part of the plant.
    pub panel: bool,
    /// Whether the fuel slosh is part of the plant.
    pub slosh: bool,
}

/// Uniform factors in [1 − spread, 1 + spread] from a seeded ChaCha8 generator.
struct Factors {
    spread: f64,
    rng: ChaCha8Rng,
}

impl Factors {
    fn next(&mut self) -> f64 {
        1.0 + self.spread * (2.0 * self.rng.random::<f64>() - 1.0)
    }

    /// Mass, inertia tensor (as a whole, so it stays a valid inertia) and centre-of-mass
    /// offset, each by its own factor.
    fn scale(&mut self, body: &mut MassProperties) {
        body.mass *= self.next();
        let inertia = self.next();
        body.inertia.iter_mut().flatten().for_each(|v| *v *= inertia);
        let com = self.next();
        body.com.iter_mut().for_each(|v| *v *= com);
    }
}

/// The true plant: `robot` and `appendages` with the switches of `variation`, and the base's,
/// every link's and every appendage parameter scaled (in that order: base, joints in URDF
/// order, panel E, ρ, L, W, H, slosh m, k, c). The nominal values stay what the controller
/// uses.
pub fn true_plant(
    robot: &Robot,
    appendages: &BaseAppendages,
    variation: &SpatialVariation,
) -> (Robot, BaseAppendages) {
    let mut factors = Factors {
        spread: variation.spread,
        rng: ChaCha8Rng::seed_from_u64(variation.seed),
    };
    let mut robot = robot.clone();
    factors.scale(&mut robot.base);
    for joint in &mut robot.joints {
        factors.scale(&mut joint.inertia);
    }
    let mut appendages = *appendages;
    if let Some(panel) = appendages.panel.as_mut() {
        for value in [
            &mut panel.youngs_modulus,
            &mut panel.density,
            &mut panel.length,
            &mut panel.width,
            &mut panel.thickness,
        ] {
            *value *= factors.next();
        }
    }
    if let Some(slosh) = appendages.slosh.as_mut() {
        for value in [&mut slosh.mass, &mut slosh.stiffness, &mut slosh.damping] {
            *value *= factors.next();
        }
    }
    if !variation.panel {
        appendages.panel = None;
    }
    if !variation.slosh {
        appendages.slosh = None;
    }
    (robot, appendages)
}
