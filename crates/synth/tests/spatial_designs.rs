//! The spatial designs of `designs/spatial_mbpd.ron` and `designs/spatial_mbpd_hinf.ron`:
//! gains from the raw slosh numbers, γ_opt against the planar design's (both plants are
//! direct sums of the same single-joint block), the block route against the whole-plant
//! route on the plant in scrambled state coordinates, and the errors of bad files.

use std::path::{Path, PathBuf};

use formats::{ControllerKind, Design, Toolchain};
use lti::{Matrix, Partitioned};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synth::pipeline::synthesize_design;

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

fn toolchain() -> Toolchain {
    Toolchain::new("", "test")
}

fn synthesize(name: &str) -> formats::ControllerFile {
    let design = Design::load(&designs().join(name)).unwrap();
    synthesize_design(&design, &toolchain()).unwrap()
}

/// The slosh data of Section IV (50 kg, 0.41 N/m), typed in: (11) ω_slosh = √(k/m), (10) it is
/// ω_res (the panel's 3.70 rad/s is higher), (9) ω_h = ω_res / 2, (6) k_p = ω_h², k_d = 2 ω_h.
#[test]
fn the_spatial_gains_follow_the_rules_from_the_raw_slosh_numbers() {
    let file = synthesize("spatial_mbpd.ron");
    let ControllerKind::SpatialMbPd(m) = &file.controller else {
        panic!("kind {}", file.controller.kind_name())
    };
    let omega_h = (0.41f64 / 50.0).sqrt() / 2.0;
    assert_eq!(m.design.kp.len(), 7);
    for (kp, kd) in m.design.kp.iter().zip(&m.design.kd) {
        assert!((kp - omega_h * omega_h).abs() < 1e-15, "{kp}");
        assert!((kd - 2.0 * omega_h).abs() < 1e-15, "{kd}");
    }
    assert!((m.design.omega_panel - 3.70).abs() < 0.01);
    assert_eq!(m.robot.dof(), 7);
    // The planar design has the same slosh, so the same gains.
    let planar = synthesize("mbpd.ron");
    let pd = planar.controller.mbpd_design().unwrap();
    assert!((pd.kp[0] - m.design.kp[0]).abs() < 1e-15);
    assert!((pd.kd[0] - m.design.kd[0]).abs() < 1e-15);
}

#[test]
fn the_seven_joint_optimum_is_the_planar_one_and_the_controller_is_certified() {
    let spatial = synthesize("spatial_mbpd_hinf.ron");
    let h = spatial.controller.hinf().unwrap();
    assert_eq!(h.plant.a.nrows(), 49, "E (14) + W_n (14) + W_u (7) + W_e (14)");
    assert_eq!((h.plant.nmeas, h.plant.ncon), (14, 7));
    let c = &h.certificate;
    assert!(c.closed_loop_abscissa < 0.0);
    assert!(c.closed_loop_hinf_norm <= h.gamma * (1.0 + 1e-6));
    assert_eq!(c.closed_loop_blocks, 7);
    // Under diagonal weights both plants are direct sums of one single-joint block: 7 copies
    // here, 2 in the planar design (46)-(47), so γ_opt is the same.
    let planar = synthesize("mbpd_hinf.ron");
    let p = planar.controller.hinf().unwrap();
    let rel = (h.gamma_opt - p.gamma_opt).abs() / p.gamma_opt;
    assert!(rel < 1e-9, "{} vs {} ({rel:e})", h.gamma_opt, p.gamma_opt);
}

/// The block route (one 7-state block solved, the controller assembled and certified on the
/// whole plant) against the whole-plant route: the same plant in state coordinates scrambled
/// by a random well-conditioned T has no zero pattern to decouple, and the same γ_opt.
#[test]
fn the_block_route_agrees_with_the_whole_plant_route() {
    let design = Design::load(&designs().join("spatial_mbpd_hinf.ron")).unwrap();
    let formats::PlantSpec::SpatialMbPdHinf(spec) = &design.file.plant else {
        panic!("not a spatial MB-PD/H∞ design")
    };
    let plant = synth::spatial_mbpd::SpatialPlant::load(&design.path, &spec.mbpd).unwrap();
    let gains = synth::spatial_mbpd::design(&spec.mbpd, &plant).unwrap();
    let (_, generalized) = synth::spatial_mbpd::generalized(&gains, &spec.weights).unwrap();
    let n = generalized.sys().nstates();
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let t = Matrix::from_fn(n, n, |i, j| {
        f64::from(u8::from(i == j)) + 0.2 * (rng.random::<f64>() - 0.5)
    });
    let scrambled = Partitioned::new(generalized.sys().similarity(&t).unwrap(), 14, 7).unwrap();
    assert!(lti::blocks::plant_blocks(scrambled.sys(), 14, 7).is_none());
    let options = design.file.hinf;
    let blocks = synth::hinfsyn(&generalized, &options).unwrap();
    let whole = synth::hinfsyn(&scrambled, &options).unwrap();
    let rel = (blocks.gamma_opt - whole.gamma_opt).abs() / whole.gamma_opt;
    assert!(
        rel < 1e-5,
        "{} vs {} ({rel:e})",
        blocks.gamma_opt,
        whole.gamma_opt
    );
    assert!(whole.certificate.closed_loop_hinf_norm <= whole.gamma * (1.0 + 1e-6));
}

fn with_text(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A copy of a design file in `dir`, with the URDF and appendages file it refers to.
fn copy_design(dir: &Path, name: &str, edit: &dyn Fn(String) -> String) -> PathBuf {
    for f in ["spart_7dof.urdf", "spart_7dof_appendages.ron"] {
        std::fs::copy(designs().join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(designs().join(name)).unwrap();
    with_text(dir, name, &edit(text))
}

fn error_of(path: &Path) -> String {
    let design = Design::load(path).unwrap();
    let e = synthesize_design(&design, &toolchain()).unwrap_err();
    formats::error_chain(&e)
}

#[test]
fn bad_spatial_designs_say_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let wrong_size = copy_design(dir.path(), "spatial_mbpd_hinf.ron", &|t| {
        t.replace("w_u: Repeat(size: 7", "w_u: Repeat(size: 2")
    });
    let e = error_of(&wrong_size);
    assert!(
        e.contains("W_u") && e.contains("2 diagonal entries, but the arm with 7 joints needs 7"),
        "{e}"
    );

    let no_modes = copy_design(dir.path(), "spatial_mbpd.ron", &|t| {
        t.replace("spart_7dof_appendages.ron", "none.ron")
    });
    with_text(dir.path(), "none.ron", "(panel: None, slosh: None)");
    let e = error_of(&no_modes);
    assert!(e.contains("neither a panel nor a slosh"), "{e}");

    let missing = copy_design(dir.path(), "spatial_mbpd.ron", &|t| {
        t.replace("\"spart_7dof.urdf\"", "\"missing.urdf\"")
    });
    let e = error_of(&missing);
    assert!(e.contains("missing.urdf"), "{e}");

    let low_ratio = copy_design(dir.path(), "spatial_mbpd.ron", &|t| {
        t.replace("bandwidth_ratio: 2.0", "bandwidth_ratio: 1.5")
    });
    let e = error_of(&low_ratio);
    assert!(e.contains("(9)") && e.contains("1.5"), "{e}");
}
