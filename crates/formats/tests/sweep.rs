//! Sweep files and the path setter: unknown paths, wrong types, enum pass-through, set
//! values reaching the design, the grid's order and the variant's design file.

use std::path::{Path, PathBuf};

use formats::PlantSpec;
use formats::sweep::path::{self, PathError};
use formats::sweep::{ParameterValue, Sweep, SweepError};
use formats::weights::{ScalarWeight, WeightBlock};
use serde_json::Value;

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

/// `designs/mbpd_hinf.ron` as a generic value.
fn mbpd_hinf() -> Value {
    let design = formats::Design::load(&designs().join("mbpd_hinf.ron")).unwrap();
    serde_json::to_value(&design.file).unwrap()
}

fn number(x: f64) -> ParameterValue {
    ParameterValue::Number(x)
}

/// A sweep file next to copies of the repository's MB-PD/H∞ design and plant.
fn sweep_in(dir: &Path, parameters: &str) -> PathBuf {
    for f in ["mbpd_hinf.ron", "plant.ron", "scenario.ron"] {
        std::fs::copy(designs().join(f), dir.join(f)).unwrap();
    }
    let path = dir.join("sweep.ron");
    std::fs::write(
        &path,
        format!("(base: \"mbpd_hinf.ron\", parameters: [{parameters}])"),
    )
    .unwrap();
    path
}

#[test]
fn a_set_value_passes_through_the_variants_and_round_trips_into_the_design() {
    let mut v = mbpd_hinf();
    path::set(&mut v, "plant.weights.w_e.weight.gain", &number(300.0)).unwrap();
    path::set(&mut v, "plant.MbPdHinf.weights.w_u.weight.pole", &number(20.0)).unwrap();
    path::set(&mut v, "plant.weights.w_d.weight", &number(2000.0)).unwrap();
    path::set(&mut v, "plant.weights.w_e.weight.den.0", &number(0.25)).unwrap();
    path::set(&mut v, "plant.weights.w_e.size", &number(4.0)).unwrap();
    path::set(&mut v, "plant.mbpd.model_coriolis", &ParameterValue::Bool(true)).unwrap();
    path::set(&mut v, "hinf.method", &ParameterValue::Text("Riccati".into())).unwrap();
    let file: formats::DesignFile = serde_json::from_value(v).unwrap();
    let PlantSpec::MbPdHinf(spec) = &file.plant else {
        panic!("still MbPdHinf")
    };
    let w = &spec.weights;
    let WeightBlock::Repeat { size: 4, weight } = &w.w_e else {
        panic!("{:?}", w.w_e)
    };
    assert_eq!(
        weight,
        &ScalarWeight::Rational {
            gain: 300.0,
            num: vec![0.0001, 1.0],
            den: vec![0.25, 1.0]
        }
    );
    let WeightBlock::Repeat { weight, .. } = &w.w_u else {
        panic!()
    };
    assert_eq!(
        weight,
        &ScalarWeight::FirstOrder {
            gain: 1000.0,
            zero: 5.0,
            pole: 20.0
        }
    );
    let WeightBlock::Repeat { weight, .. } = &w.w_d else {
        panic!()
    };
    assert_eq!(weight, &ScalarWeight::Gain(2000.0));
    assert!(spec.mbpd.model_coriolis);
    assert_eq!(file.hinf.method, formats::HinfMethod::Riccati);
}

#[test]
fn an_unknown_path_names_the_last_valid_step_and_what_exists_there() {
    let mut v = mbpd_hinf();
    let e = path::set(&mut v, "plant.weights.w_e.weight.gian", &number(1.0)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "plant.weights.w_e.weight (Rational) has no field `gian`; its fields are den, gain, num"
    );
    let e = path::set(&mut v, "plant.wieghts", &number(1.0)).unwrap_err();
    assert!(
        matches!(&e, PathError::NoField { at, .. } if at == "plant (MbPdHinf)"),
        "{e}"
    );
    assert!(e.to_string().contains("its fields are mbpd, weights"), "{e}");
    let e = path::set(&mut v, "plant.weights.w_e.weight.den.2", &number(1.0)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "plant.weights.w_e.weight.den is a list of 2; `2` is not an index (0 to 1)"
    );
    let e = path::set(&mut v, "plant.MbPd.weights", &number(1.0)).unwrap_err();
    assert_eq!(e.to_string(), "plant is `MbPdHinf`, not `MbPd`");
    let e = path::set(&mut v, "plant.weights.w_e.weight.gain.x", &number(1.0)).unwrap_err();
    assert!(matches!(e, PathError::BelowValue { .. }), "{e}");
    let e = path::set(&mut v, "plant.weights.w_e.weight", &number(1.0)).unwrap_err();
    assert!(
        e.to_string().contains("is a structure, not a single value"),
        "{e}"
    );
    let e = path::set(&mut v, "hinf..gamma_rel_tol", &number(1.0)).unwrap_err();
    assert!(matches!(e, PathError::EmptyStep { .. }), "{e}");
    let e = path::set(&mut v, "hinf.gamma_range.0", &number(1.0)).unwrap_err();
    assert!(matches!(e, PathError::Unset { .. }), "{e}");
}

#[test]
fn a_value_of_the_wrong_type_is_refused_naming_the_path() {
    let mut v = mbpd_hinf();
    let e = path::set(&mut v, "plant.weights.w_e.size", &number(2.5)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "plant.weights.w_e.size holds an integer (4); 2.5 is not an integer"
    );
    let e = path::set(
        &mut v,
        "plant.weights.w_e.weight.gain",
        &ParameterValue::Bool(true),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            PathError::WrongType {
                expected: "a number",
                ..
            }
        ),
        "{e}"
    );
    let e = path::set(&mut v, "plant.mbpd.model_coriolis", &number(1.0)).unwrap_err();
    assert!(matches!(e, PathError::WrongType { .. }), "{e}");
    let e = path::set(&mut v, "plant.weights.w_e.weight.gain", &number(f64::INFINITY)).unwrap_err();
    assert!(
        matches!(
            e,
            PathError::WrongType {
                expected: "a finite number",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn the_grid_runs_the_first_parameter_slowest_and_variants_record_their_values() {
    let tmp = tempfile::tempdir().unwrap();
    let path = sweep_in(
        tmp.path(),
        r#"(path: "plant.weights.w_e.weight.gain", values: [100.0, 300.0]),
           (path: "plant.weights.w_u.weight.pole", values: [20.0, 50.0, 100.0])"#,
    );
    let sweep = Sweep::load(&path).unwrap();
    assert_eq!(sweep.len(), 6);
    let values = |k| {
        sweep
            .values(k)
            .unwrap()
            .into_iter()
            .map(|s| s.value)
            .collect::<Vec<_>>()
    };
    assert_eq!(values(0), [number(100.0), number(20.0)]);
    assert_eq!(values(1), [number(100.0), number(50.0)]);
    assert_eq!(values(3), [number(300.0), number(20.0)]);
    assert_eq!(values(5), [number(300.0), number(100.0)]);
    assert!(matches!(
        sweep.values(6),
        Err(SweepError::NoSuchVariant { k: 6, count: 6, .. })
    ));

    let variant = sweep.variant(4).unwrap();
    assert_eq!(variant.file.name, "mbpd_hinf_sweep_4");
    let origin = variant.file.sweep.as_ref().unwrap();
    assert_eq!(origin.variant, 4);
    assert_eq!(origin.values, sweep.values(4).unwrap());
    assert!(variant.source.starts_with("// Variant 4 of the trade-off sweep"));
    let PlantSpec::MbPdHinf(spec) = &variant.file.plant else {
        panic!()
    };
    assert!(spec.mbpd.physical.is_absolute());
    let WeightBlock::Repeat { weight, .. } = &spec.weights.w_u else {
        panic!()
    };
    assert!(matches!(weight, ScalarWeight::FirstOrder { pole, .. } if *pole == 50.0));

    // The variant's text, written elsewhere, is the same design and resolves its plant.
    let elsewhere = tmp.path().join("out/designs");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let written = elsewhere.join("mbpd_hinf_sweep_4.ron");
    std::fs::write(&written, &variant.source).unwrap();
    let again = formats::Design::load(&written).unwrap();
    assert_eq!(again.file.sweep, variant.file.sweep);
    assert!(again.physical_file().unwrap().exists());
    assert_eq!(again.hash().unwrap(), variant.hash().unwrap());
    assert_eq!(
        sweep.base_values()[1],
        ("plant.weights.w_u.weight.pole".into(), Some(number(50.0)))
    );
}

#[test]
fn bad_sweep_files_are_errors_naming_the_file_and_the_path() {
    let tmp = tempfile::tempdir().unwrap();
    let check = |parameters: &str, expected: &str| {
        let path = sweep_in(tmp.path(), parameters);
        let e = Sweep::load(&path).unwrap_err();
        let text = formats::error_chain(&e);
        assert!(text.contains("sweep.ron"), "{text}");
        assert!(text.contains(expected), "{text}");
    };
    check(
        r#"(path: "plant.weights.w_e.weight.gian", values: [1.0])"#,
        "parameter `plant.weights.w_e.weight.gian`: plant.weights.w_e.weight (Rational) has no field `gian`",
    );
    check(
        r#"(path: "plant.weights.w_e.size", values: [4, 2.5])"#,
        "2.5 is not an integer",
    );
    check(
        r#"(path: "plant.mbpd.space", values: ["Polar"])"#,
        "parameter `plant.mbpd.space` = \"Polar\": the design is not valid with it: unknown variant `Polar`",
    );
    check("", "`parameters` is empty");
    check(r#"(path: "hinf.gamma_rel_tol", values: [])"#, "has no values");
    check(r#"(path: "name", values: ["x"])"#, "cannot be swept");
    check(
        r#"(path: "hinf.gamma_rel_tol", values: [1e-6]), (path: "hinf.gamma_rel_tol", values: [1e-5])"#,
        "is given twice",
    );
    check(r#"(path: "hinf.gamma_rel_tol", vals: [1e-6])"#, "vals");
}
