//! Records the toolchain's identity for the controller files' cache key: the git commit the
//! command line is built from (when the source is a git checkout and `git` is available) and the
//! rustc version. Nothing is downloaded; a missing `git` or `.git` only leaves the commit
//! unknown.

use std::process::Command;

fn output(cmd: &mut Command) -> Option<String> {
    let out = cmd.output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
}

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let git = |args: &[&str]| output(Command::new("git").arg("-C").arg(&manifest).args(args));
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_default();
    // Rebuild when HEAD moves: HEAD itself (a branch switch) and the ref it points to.
    // Refs live in the common directory (shared by worktrees), HEAD in the checkout's own.
    // Only files that exist: cargo reruns the script every time for a missing one.
    let watch = |path: String| {
        if std::path::Path::new(&path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    };
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        watch(format!("{dir}/HEAD"));
    }
    if let Some(common) = git(&["rev-parse", "--path-format=absolute", "--git-common-dir"]) {
        if let Some(reference) = git(&["symbolic-ref", "-q", "HEAD"]) {
            watch(format!("{common}/{reference}"));
        }
        watch(format!("{common}/packed-refs"));
    }
    println!("cargo:rerun-if-changed=build.rs");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let rustc_version = output(Command::new(rustc).arg("--version")).unwrap_or_default();
    println!("cargo:rustc-env=XTASK_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=XTASK_RUSTC_VERSION={rustc_version}");
}
