//! The paper's scenario as written (60 s, ±20 % parameters, panel, slosh, noisy sensors,
//! 1 kHz): the trajectory errors of the three controllers as the paper's Table IV groups
//! them (both H∞ laws "as effective" as each other, MB-PD far behind), and the LPV/H∞ law on
//! the exact model tracking but for what sampling costs.
//!
//! Table IV also ranks MB-PD/H∞ (+++) above LPV/H∞ (++) on errors. Which of the two tracks
//! better depends on which vertex controllers the LPV design takes from the many that satisfy
//! its LMIs: with the central ones of `synth::lpv::central` (near the smallest) LPV/H∞ has
//! about half the RMS error of MB-PD/H∞ here, so that order is not asserted.
//!
//! The ideal run is the regression test of the on-board LPV/H∞ discretisation: with the vertex
//! controllers discretised separately and then blended, the sampled loop of this design is
//! unstable at interior points of the θ box and its ideal error was 4e-2 to 1.6 rad RMS.

use std::path::{Path, PathBuf};

use formats::Design;
use sim::metrics::Metrics;
use sim::run::{RunOptions, Setup};
use sim::scenario::Scenario;

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs")
}

/// "As effective": the two H∞ laws' RMS errors within this factor of each other.
const AS_EFFECTIVE: f64 = 3.0;

#[test]
fn errors_group_as_in_the_paper_and_ideal_lpv_tracks() {
    let setup = Setup::new(Scenario::load(&designs().join("scenario.ron")).unwrap()).unwrap();
    let file = |name: &str| {
        let design = Design::load(&designs().join(format!("{name}.ron"))).unwrap();
        synth::pipeline::synthesize_design(&design, &formats::Toolchain::new("", "")).unwrap()
    };
    let rms = |name: &str, file: &formats::ControllerFile, ideal: bool| {
        let options = RunOptions {
            ideal,
            ..RunOptions::default()
        };
        Metrics::of(&setup.run(name, file, &options).unwrap()).rms_error_rad
    };
    let lpv_file = file("lpv_hinf");
    let mbpd = rms("mbpd", &file("mbpd"), false);
    let mbpd_hinf = rms("mbpd_hinf", &file("mbpd_hinf"), false);
    let lpv = rms("lpv_hinf", &lpv_file, false);
    eprintln!("RMS error (rad): MB-PD {mbpd:.3e}, MB-PD/H∞ {mbpd_hinf:.3e}, LPV/H∞ {lpv:.3e}");
    assert!(
        10.0 * mbpd_hinf < mbpd && 10.0 * lpv < mbpd,
        "{mbpd:.3e} {mbpd_hinf:.3e} {lpv:.3e}"
    );
    assert!(
        (1.0 / AS_EFFECTIVE..AS_EFFECTIVE).contains(&(lpv / mbpd_hinf)),
        "{mbpd_hinf:.3e} {lpv:.3e}"
    );
    let ideal = rms("lpv_hinf", &lpv_file, true);
    eprintln!("LPV/H∞ on the exact model: {ideal:.3e} rad RMS");
    assert!(ideal < 1e-5, "{ideal:.3e}");
}
