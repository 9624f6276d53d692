//! The MB-PD and MB-PD/H∞ specs as payloads of design-file variants: the proposed texts of
//! `designs/mbpd.ron` and `designs/mbpd_hinf.ron` parse with the design files' RON extensions
//! and design the paper's controllers.

use std::path::Path;

use formats::physical::PlantDescription;
use ron::extensions::Extensions;
use serde::Deserialize;
use synth::mbpd::MbPdSpec;
use synth::mbpd_hinf::MbPdHinfSpec;

/// Stand-in for the top level of a design file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Design {
    name: String,
    plant: Plant,
    #[serde(default)]
    hinf: Option<Hinf>,
}

/// Stand-in for the design kinds; the larger spec is boxed (clippy's `large_enum_variant`).
#[derive(Deserialize)]
enum Plant {
    MbPd(MbPdSpec),
    MbPdHinf(Box<MbPdHinfSpec>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Hinf {
    gamma_rel_tol: f64,
}

const MBPD: &str = r#"
// MB-PD of Section IV.1: the law (4)-(5) with gains by (6), (9)-(11).
(
    name: "mbpd",
    plant: MbPd(
        // Tables I-II, slosh data and h_cm, relative to this file. From it, (11) gives
        // omega_panel = 3.70 rad/s (the paper prints 0.0917 in (42), which (11) with
        // Table II does not give) and omega_slosh = 0.0906 rad/s (42); (10) gives
        // omega_res = 0.0906 rad/s (43), the slosh frequency either way.
        physical: "plant.ron",
        // (9): omega_h = omega_res / r, r >= 2 ("at least two times, ideally five times
        // below"); (44) takes r = 2: omega_h = 0.0453 rad/s.
        bandwidth_ratio: 2.0,
        // (6): k_p = omega_h^2, k_d = 2 zeta omega_h, critically damped (Section IV.1):
        // (45) K_P = 0.002 I2 (0.00205 unrounded), K_D = 0.0906 I2.
        zeta: 1.0,
        // (4): the law evaluates c_h from the nominal model.
        model_coriolis: true,
    ),
)
"#;

const MBPD_HINF: &str = r#"
// MB-PD/H-infinity of Section IV.2: the law (12), the generalized plant of (13)-(18).
(
    name: "mbpd_hinf",
    plant: MbPdHinf(
        // The PD part as in Section IV.1: (6), (9)-(11), (42)-(45).
        mbpd: (
            physical: "plant.ron",
            bandwidth_ratio: 2.0, // (9), (44)
            zeta: 1.0, // (6), (45)
            // Section IV.2: "we assume c_h = 0 in (12)".
            model_coriolis: false,
        ),
        // (46)-(47). W_u and W_d are 2x2 (N = 2 joints), W_e and W_n 4x4 on E = [e; e_dot].
        weights: (
            // (46), printed "W_a": W_u = 1000 (s + 5)/(s + 50) I2.
            w_u: Repeat(size: 2, weight: FirstOrder(gain: 1000.0, zero: 5.0, pole: 50.0)),
            // (46): W_e = 1000 (0.0001 s + 1)/(0.5 s + 1) I4.
            w_e: Repeat(size: 4, weight: Rational(gain: 1000.0, num: [0.0001, 1.0], den: [0.5, 1.0])),
            // (47): W_d = 1000 I2.
            w_d: Repeat(size: 2, weight: Gain(1000.0)),
            // (47): W_n = 1000 (s + 10)/(s + 100) I4.
            w_n: Repeat(size: 4, weight: FirstOrder(gain: 1000.0, zero: 10.0, pole: 100.0)),
        ),
    ),
    hinf: (gamma_rel_tol: 1e-6),
)
"#;

fn parse(text: &str) -> Design {
    let options = ron::Options::default()
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES | Extensions::IMPLICIT_SOME);
    options.from_str(text).unwrap()
}

fn designs_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../designs"))
}

#[test]
fn proposed_mbpd_design_file_parses_and_designs_section_iv_1() {
    let design = parse(MBPD);
    assert_eq!(design.name, "mbpd");
    assert!(design.hinf.is_none());
    let Plant::MbPd(spec) = design.plant else {
        panic!("expected MbPd")
    };
    let plant = PlantDescription::load_for_design(&designs_dir().join("mbpd.ron"), &spec.physical).unwrap();
    let d = synth::mbpd::design(&spec, &plant).unwrap();
    // (45) from k_slosh = 0.41, m_slosh = 50: K_P = k/(4m), K_D = √(k/m).
    assert!((d.kp[0] - 0.41 / 200.0).abs() < 1e-15 && (d.kd[0] - (0.41_f64 / 50.0).sqrt()).abs() < 1e-15);
    assert!(d.model_coriolis);
}

#[test]
fn proposed_mbpd_hinf_design_file_parses_and_builds_the_14_state_plant() {
    let design = parse(MBPD_HINF);
    assert_eq!(design.name, "mbpd_hinf");
    assert_eq!(design.hinf.map(|h| h.gamma_rel_tol), Some(1e-6));
    let Plant::MbPdHinf(spec) = design.plant else {
        panic!("expected MbPdHinf")
    };
    let plant =
        PlantDescription::load_for_design(&designs_dir().join("mbpd_hinf.ron"), &spec.mbpd.physical).unwrap();
    let d = synth::mbpd_hinf::design(&spec, &plant).unwrap();
    assert!(!d.mbpd.model_coriolis);
    assert_eq!(d.generalized.sys().nstates(), 14);
    assert_eq!((d.generalized.nmeas(), d.generalized.ncon()), (4, 2));
    assert_eq!(d.weights.w_u.high_frequency_gains(), vec![1000.0; 2]);
    assert_eq!(d.weights.w_e.dc_gains(), vec![1000.0; 4]);
}

#[test]
fn plant_file_accepts_implicit_some() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(designs_dir().join("plant.ron")).unwrap();
    let implicit = dir.path().join("plant.ron");
    std::fs::write(&implicit, text.replace("Some(1.0)", "1.0")).unwrap();
    assert_eq!(
        PlantDescription::load(&implicit).unwrap(),
        PlantDescription::load(&designs_dir().join("plant.ron")).unwrap()
    );
}
