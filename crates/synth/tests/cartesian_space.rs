//! `space: Cartesian` in MB-PD and MB-PD/H∞ design files: accepted by `Design::load`, carried
//! into the design (and so the controller file) with the same gains (6), (9)–(11) and a note;
//! files without `space` stay joint-space designs.

use std::fs;
use std::path::{Path, PathBuf};

use formats::design::{Design, PlantSpec};
use formats::physical::PlantDescription;
use synth::mbpd::{ControlSpace, MbPdDesign, MbPdError, MbPdSpec};

fn designs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

/// A temporary directory holding a copy of `designs/plant.ron` and `name` with `text`.
fn design_beside_plant(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    fs::copy(designs_dir().join("plant.ron"), dir.path().join("plant.ron")).unwrap();
    let path = dir.path().join(name);
    fs::write(&path, text).unwrap();
    (dir, path)
}

fn mbpd_text(space: &str) -> String {
    format!(
        r#"(
    name: "mbpd_cartesian",
    plant: MbPd(
        physical: "plant.ron",
        bandwidth_ratio: 2.0,
        zeta: 1.0,
        model_coriolis: true,
        space: {space},
    ),
)"#
    )
}

fn mbpd_spec(design: &Design) -> &MbPdSpec {
    match &design.file.plant {
        PlantSpec::MbPd(spec) => spec,
        PlantSpec::MbPdHinf(spec) => &spec.mbpd,
        _ => panic!("not an MB-PD design"),
    }
}

#[test]
fn cartesian_mbpd_design_parses_and_keeps_the_joint_space_gains() {
    let (dir, path) = design_beside_plant("mbpd_cartesian.ron", &mbpd_text("Cartesian"));
    let design = Design::load(&path).unwrap();
    let spec = mbpd_spec(&design);
    assert_eq!(spec.space, ControlSpace::Cartesian);
    let plant = formats::PlantDescription::load_for_design(&path, &spec.physical).unwrap();
    let cartesian = synth::mbpd::design(spec, &plant).unwrap();
    let joint = synth::mbpd::design(
        &MbPdSpec {
            space: ControlSpace::Joint,
            ..spec.clone()
        },
        &plant,
    )
    .unwrap();
    assert_eq!(cartesian.space, ControlSpace::Cartesian);
    assert_eq!(joint.space, ControlSpace::Joint);
    // (6) on ω_h = ω_slosh / 2 = √(0.41/50)/2, one entry per end-effector coordinate (x, y).
    let omega_h = (0.41_f64 / 50.0).sqrt() / 2.0;
    assert_eq!(cartesian.kp.len(), 2);
    for (kp, kd) in cartesian.kp.iter().zip(&cartesian.kd) {
        assert!((kp - omega_h * omega_h).abs() < 1e-15 && (kd - 2.0 * omega_h).abs() < 1e-15);
    }
    assert_eq!((&cartesian.kp, &cartesian.kd), (&joint.kp, &joint.kd));
    assert!(cartesian.notes.iter().any(|n| n.contains("Cartesian space")));
    assert!(!joint.notes.iter().any(|n| n.contains("Cartesian")));
    drop(dir);
}

#[test]
fn cartesian_space_in_an_mbpd_hinf_design_parses_and_assembles_the_same_plant() {
    let text = fs::read_to_string(designs_dir().join("mbpd_hinf.ron")).unwrap();
    let anchor = "model_coriolis: false,";
    assert_eq!(text.matches(anchor).count(), 1);
    let cartesian_text = text.replace(anchor, "model_coriolis: false,\n            space: Cartesian,");
    let (_dir, path) = design_beside_plant("mbpd_hinf_cartesian.ron", &cartesian_text);
    let design = Design::load(&path).unwrap();
    let PlantSpec::MbPdHinf(spec) = &design.file.plant else {
        panic!("not an MB-PD/H∞ design")
    };
    assert_eq!(spec.mbpd.space, ControlSpace::Cartesian);
    let plant = formats::PlantDescription::load_for_design(&path, &spec.mbpd.physical).unwrap();
    let cartesian = synth::mbpd_hinf::design(spec, &plant).unwrap();
    let mut joint_spec = (**spec).clone();
    joint_spec.mbpd.space = ControlSpace::Joint;
    let joint = synth::mbpd_hinf::design(&joint_spec, &plant).unwrap();
    assert_eq!(cartesian.mbpd.space, ControlSpace::Cartesian);
    assert_eq!(cartesian.generalized, joint.generalized);
}

#[test]
fn design_files_without_space_are_joint_space() {
    for file in ["mbpd.ron", "mbpd_hinf.ron"] {
        let design = Design::load(&designs_dir().join(file)).unwrap();
        assert_eq!(mbpd_spec(&design).space, ControlSpace::Joint, "{file}");
    }
}

#[test]
fn an_unknown_space_is_a_parse_error() {
    let (_dir, path) = design_beside_plant("mbpd_task.ron", &mbpd_text("Task"));
    let err = Design::load(&path).unwrap_err();
    assert!(matches!(err, formats::FormatError::Parse { .. }), "{err}");
    assert!(err.to_string().contains("Task"), "{err}");
}

#[test]
fn a_design_record_without_space_reads_as_joint_space() {
    // Controller files written before `space` existed.
    let record = r#"(kp: [0.002, 0.002], kd: [0.09, 0.09], omega_panel: 3.7, omega_slosh: 0.09,
        omega_res: 0.09, omega_h: 0.045, zeta: 1.0, bandwidth_ratio: 2.0, model_coriolis: true,
        notes: [])"#;
    let design: MbPdDesign = ron::from_str(record).unwrap();
    assert_eq!(design.space, ControlSpace::Joint);
}

#[test]
fn a_cartesian_design_needs_two_joints() {
    let mut plant = PlantDescription::load(&designs_dir().join("plant.ron")).unwrap();
    let link = plant.bodies[2].clone();
    plant.bodies.push(link);
    assert_eq!(plant.joints(), 3);
    let spec: MbPdSpec = ron::from_str(r#"(physical: "plant.ron", space: Cartesian)"#).unwrap();
    match synth::mbpd::design(&spec, &plant) {
        Err(MbPdError::CartesianJoints { joints: 3 }) => {}
        other => panic!("{other:?}"),
    }
}
