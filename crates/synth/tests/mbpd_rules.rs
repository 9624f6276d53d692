//! The MB-PD rules against (42)–(45), recomputed here from the raw numbers of Tables I–II
//! and Section IV by a separate route, and the plant file against the tables.

use std::path::{Path, PathBuf};

use formats::physical::{PhysicalError, PlantDescription};
use synth::mbpd::{MbPdError, MbPdSpec};

fn plant_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/plant.ron")
}

fn paper_spec() -> MbPdSpec {
    ron::from_str(r#"(physical: "plant.ron", bandwidth_ratio: 2.0, zeta: 1.0, model_coriolis: true)"#)
        .unwrap()
}

/// Table II and the slosh data, typed in from the paper.
const E: f64 = 71e9;
const RHO: f64 = 2700.0;
const L: f64 = 7.5;
const H: f64 = 0.04;
const M_SLOSH: f64 = 50.0;
const K_SLOSH: f64 = 0.41;

/// (11) simplified by hand: I/σ = (W H³/12)/(ρ W H) = H²/(12 ρ), so
/// ω_panel = 3.516 (H / L²) √(E / (12 ρ)); the width cancels.
fn omega_panel_by_hand() -> f64 {
    3.516 * H / (L * L) * (E / (12.0 * RHO)).sqrt()
}

#[test]
fn plant_file_holds_tables_i_and_ii_and_the_slosh_data() {
    let p = PlantDescription::load(&plant_file()).unwrap();
    let table_i = [
        (2000.0, 1.5, None, 2250.0),
        (50.0, 1.0, Some(1.0), 16.66),
        (50.0, 1.0, Some(1.0), 16.66),
    ];
    assert_eq!(p.bodies.len(), 3);
    for (body, (m, r, l, inertia)) in p.bodies.iter().zip(table_i) {
        assert_eq!((body.m, body.r, body.l, body.inertia), (m, r, l, inertia));
    }
    assert_eq!(
        (p.panel.e, p.panel.rho, p.panel.l, p.panel.w, p.panel.h),
        (E, RHO, L, 1.5, H)
    );
    assert_eq!((p.slosh.m, p.slosh.k, p.slosh.c), (M_SLOSH, K_SLOSH, 0.02));
    assert!(p.h_cm != 0.0 && p.h_cm.is_finite());
    assert_eq!(p.joints(), 2);
}

#[test]
fn rules_reproduce_42_to_45_except_the_panel_frequency() {
    let plant = PlantDescription::load(&plant_file()).unwrap();
    let d = synth::mbpd::design(&paper_spec(), &plant).unwrap();

    let omega_panel = omega_panel_by_hand();
    let omega_slosh = (K_SLOSH / M_SLOSH).sqrt();
    println!(
        "omega_panel: computed {:.6} rad/s (from (11), Table II), paper (42) prints 0.0917 rad/s",
        d.omega_panel
    );
    println!(
        "omega_slosh {:.6}, omega_res {:.6}, omega_h {:.6}",
        d.omega_slosh, d.omega_res, d.omega_h
    );
    println!("K_P {:?}, K_D {:?}", d.kp, d.kd);

    // (42): the panel frequency is (11)'s, about 3.70 rad/s, forty times the printed 0.0917.
    assert!((d.omega_panel - omega_panel).abs() < 1e-12 * omega_panel);
    assert!((omega_panel - 3.7012).abs() < 1e-4);
    assert!(d.omega_panel / 0.0917 > 40.0);
    // (42): ω_slosh = 0.0906 rad/s.
    assert!((d.omega_slosh - omega_slosh).abs() < 1e-15);
    assert!((omega_slosh - 0.0906).abs() < 5e-5);
    // (43): ω_res = min = ω_slosh, also with the paper's own panel value.
    assert_eq!(d.omega_res, d.omega_slosh);
    assert!(omega_slosh < 0.0917);
    // (44): ω_h = ω_res / 2 = 0.0453 rad/s.
    let omega_h = omega_slosh / 2.0;
    assert!((d.omega_h - omega_h).abs() < 1e-15);
    assert!((omega_h - 0.0453).abs() < 5e-5);
    // (45): K_P = ω_h² I₂ = k/(4m) = 0.00205 (printed 0.002), K_D = 2 ω_h I₂ = 0.0906.
    let kp = K_SLOSH / (4.0 * M_SLOSH);
    let kd = omega_slosh;
    assert_eq!(d.kp.len(), 2);
    for (&p, &v) in d.kp.iter().zip(&d.kd) {
        assert!((p - kp).abs() < 1e-15 && (v - kd).abs() < 1e-15);
    }
    assert!((kp - 0.002).abs() < 5e-4 && (kd - 0.0906).abs() < 5e-5);
    // The note says the paper prints 0.0917 and gives the computed value.
    let note = d
        .notes
        .iter()
        .find(|n| n.contains("0.0917"))
        .expect("note on (42)");
    assert!(note.contains(&format!("{omega_panel:.6}")), "{note}");
}

#[test]
fn bandwidth_ratio_is_settable_and_below_two_is_an_error_citing_9() {
    let plant = PlantDescription::load(&plant_file()).unwrap();
    let mut spec = paper_spec();
    spec.bandwidth_ratio = 5.0;
    spec.zeta = 0.7;
    let d = synth::mbpd::design(&spec, &plant).unwrap();
    let omega_h = (K_SLOSH / M_SLOSH).sqrt() / 5.0;
    assert!((d.kp[0] - omega_h * omega_h).abs() < 1e-16 && (d.kd[0] - 1.4 * omega_h).abs() < 1e-16);
    for r in [1.99, 0.0, -3.0, f64::NAN] {
        spec.bandwidth_ratio = r;
        let err = synth::mbpd::design(&spec, &plant).unwrap_err();
        assert!(matches!(err, MbPdError::BandwidthRatio { .. }));
        assert!(err.to_string().contains("(9)"), "{err}");
    }
    spec.bandwidth_ratio = 2.0;
    spec.zeta = 0.0;
    assert!(matches!(
        synth::mbpd::design(&spec, &plant),
        Err(MbPdError::Damping { .. })
    ));
}

#[test]
fn spec_defaults_are_the_papers_and_unknown_fields_are_rejected() {
    let spec: MbPdSpec = ron::from_str(r#"(physical: "plant.ron")"#).unwrap();
    assert_eq!(
        (spec.bandwidth_ratio, spec.zeta, spec.model_coriolis),
        (2.0, 1.0, true)
    );
    let err = ron::from_str::<MbPdSpec>(r#"(physical: "plant.ron", ratio: 2.0)"#).unwrap_err();
    assert!(err.to_string().contains("ratio"), "{err}");
}

#[test]
fn plant_is_loaded_relative_to_the_design_file() {
    let design_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/mbpd.ron");
    let p = formats::PlantDescription::load_for_design(&design_file, &paper_spec().physical).unwrap();
    assert_eq!(p, PlantDescription::load(&plant_file()).unwrap());
}

#[test]
fn invalid_plant_files_give_errors_with_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(plant_file()).unwrap();
    let misspelt = dir.path().join("misspelt.ron");
    std::fs::write(&misspelt, text.replace("rho:", "density:")).unwrap();
    let err = PlantDescription::load(&misspelt).unwrap_err();
    assert!(matches!(err, PhysicalError::Parse { .. }));
    assert!(err.to_string().contains("density"), "{err}");
    let negative = dir.path().join("negative.ron");
    std::fs::write(&negative, text.replace("k: 0.41", "k: -0.41")).unwrap();
    match PlantDescription::load(&negative).unwrap_err() {
        PhysicalError::Invalid { field, value, .. } => {
            assert_eq!((field.as_str(), value), ("slosh.k", -0.41))
        }
        other => panic!("expected Invalid, got {other}"),
    }
    let missing = dir.path().join("absent.ron");
    assert!(matches!(
        PlantDescription::load(&missing),
        Err(PhysicalError::Io { .. })
    ));
}
