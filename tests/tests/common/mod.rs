//! Shared set-up: the repository's scenario and designs, synthesised in memory.

use std::path::{Path, PathBuf};

use formats::ControllerFile;
use sim::run::Setup;
use sim::scenario::Scenario;

/// The repository's `designs/` directory.
pub fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs")
}

/// The repository's scenario.
pub fn setup() -> Setup {
    Setup::new(Scenario::load(&designs().join("scenario.ron")).unwrap()).unwrap()
}

/// The controller of `designs/<name>.ron`, synthesised in memory.
pub fn controller(name: &str) -> ControllerFile {
    let design = formats::Design::load(&designs().join(format!("{name}.ron"))).unwrap();
    synth::pipeline::synthesize_design(&design, &formats::Toolchain::new("", "")).unwrap()
}
