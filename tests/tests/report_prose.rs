//! The report's prose follows the design files it evaluated: a weight or a design rule changed
//! in a design changes the text (`sim::report::describe`).
use std::path::Path;

use formats::{Design, Toolchain};
use sim::run::Setup;
use sim::scenario::Scenario;

/// The report of a 2 s study of the repository's MB-PD and MB-PD/H∞ designs, with
/// `edit` applied to the text of `mbpd_hinf.ron`.
fn report_with(edit: impl Fn(&str) -> String) -> String {
    let designs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs");
    let dir = tempfile::tempdir().unwrap();
    for f in ["plant.ron", "mbpd.ron"] {
        std::fs::copy(designs.join(f), dir.path().join(f)).unwrap();
    }
    let hinf = std::fs::read_to_string(designs.join("mbpd_hinf.ron")).unwrap();
    std::fs::write(dir.path().join("mbpd_hinf.ron"), edit(&hinf)).unwrap();
    let scenario = std::fs::read_to_string(designs.join("scenario.ron")).unwrap();
    let scenario = scenario.replace("duration_s: 60.0,", "duration_s: 2.0,").replace(
        r#"designs: ["mbpd.ron", "mbpd_hinf.ron", "lpv_hinf.ron"],"#,
        r#"designs: ["mbpd.ron", "mbpd_hinf.ron"],"#,
    );
    std::fs::write(dir.path().join("scenario.ron"), scenario).unwrap();
    let setup = Setup::new(Scenario::load(&dir.path().join("scenario.ron")).unwrap()).unwrap();
    let controllers_dir = dir.path().join("controllers");
    let toolchain = Toolchain::new("", "");
    for reference in &setup.scenario.file.designs {
        let design = Design::load(&setup.scenario.resolve(reference)).unwrap();
        let file = synth::pipeline::synthesize_design(&design, &toolchain).unwrap();
        file.write(&controllers_dir).unwrap();
    }
    let controllers = sim::study::controllers(&setup, &controllers_dir, &toolchain).unwrap();
    let study = sim::study::run(setup, controllers, 0, &|| {}).unwrap();
    sim::report::markdown(&study, &[])
}

#[test]
fn prose_follows_the_design_files() {
    let original = report_with(str::to_string);
    assert!(
        original.contains("(W_e = 1000 (0.0001 s + 1)/(0.5 s + 1) I4 in the design;"),
        "{original}"
    );
    assert!(original.contains("ω_h = ω_res / 2 (0.0453 rad/s"), "{original}");

    let edited = report_with(|text| {
        text.replace("weight: Rational(gain: 1000.0,", "weight: Rational(gain: 500.0,")
            .replace("bandwidth_ratio: 2.0,", "bandwidth_ratio: 4.0,")
    });
    assert!(
        edited.contains("(W_e = 500 (0.0001 s + 1)/(0.5 s + 1) I4 in the design;"),
        "{edited}"
    );
    // ω_h = 0.09055 / 4: the MB-PD/H∞ controller file's, now synthesised with r = 4.
    assert!(edited.contains("ω_h = ω_res / 4 (0.0226 rad/s"), "{edited}");
    assert!(!edited.contains("W_e = 1000 (0.0001 s + 1)/(0.5 s + 1) I4 in the design"));
}
