//! What the command-line tests share: the issue's example design, running the binary, and
//! editing a design's text.

use std::path::Path;
use std::process::{Command, Output};

/// The example design of the issue, verbatim (regular: D12 = [0; 1], D21 = [0 1]).
pub const EXAMPLE: &str = r#"(
    name: "example",
    plant: StateSpace(
        a: [[-1.0, 2.0], [0.0, -3.0]],
        b: [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]],
        c: [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]],
        d: [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        nmeas: 1,
        ncon: 1,
    ),
)
"#;

/// Runs the binary cargo builds for this package's integration tests (`CARGO_BIN_EXE_xtask`)
/// directly, without cargo's overhead or its lock per call.
pub fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("running xtask")
}

/// `text` with its only occurrence of `from` replaced by `to`.
pub fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
    text.replacen(from, to, 1)
}
