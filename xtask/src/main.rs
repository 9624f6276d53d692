//! `cargo xtask …`: the command line of the toolchain. Thin: parses, calls the crates, prints.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

mod analyze;
mod bench_hinf;
mod campaign;
mod evaluate;
mod evaluate_spatial;
mod hinf_text;
mod inspect;
mod lpv_cost;
mod model;
mod model_spatial;
mod simulate;
mod simulate_spatial;
mod sweep;
mod synth_cmd;

/// A spinner showing the current step of a long synthesis, on a terminal only and not with
/// `--quiet` (hidden otherwise).
fn step_spinner(quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

#[derive(Parser)]
#[command(name = "xtask", about = "Robust control of free-floating space manipulators")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Synthesise a design file into a certified controller file.
    Synth(synth_cmd::Args),
    /// Show a controller file, print it as JSON, or export its realization.
    Inspect(inspect::Args),
    /// Evaluate the reduced joint-space model (1) at one state: H, c_h, g_h and the base
    /// velocity, of the planar arm or of a URDF robot (--robot).
    Model(model::Args),
    /// One closed-loop run of a controller on the scenario, written as CSV.
    Simulate(simulate::Args),
    /// The trade-off study over the scenario's designs: tables, report, plots.
    Evaluate(evaluate::Args),
    /// Merge the shard files of a sharded Monte Carlo (`evaluate --shard K/M`) into the report
    /// and JSON a single run gives.
    Merge(campaign::MergeArgs),
    /// The trade-off sweep: every variant of a design over a grid of weights, synthesised and
    /// evaluated, with the Pareto front of RMS error against RMS torque.
    Sweep(sweep::Args),
    /// The frequency-domain views of an H∞ controller file: σ plots, specification, margins.
    Analyze(analyze::Args),
    /// Run the H∞ synthesis on the COMPleib benchmark plants and judge every result.
    BenchHinf(bench_hinf::Args),
    /// Measure what one γ SDP of LPV/H∞ would cost on a spatial scenario's arm (slow) and
    /// write it to the cost file the report reads.
    LpvCost(lpv_cost::Args),
}

fn main() -> ExitCode {
    restore_default_sigpipe();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Synth(args) => synth_cmd::run(args),
        Command::Inspect(args) => inspect::run(args),
        Command::Model(args) => model::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Evaluate(args) => evaluate::run(args),
        Command::Merge(args) => campaign::merge(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::BenchHinf(args) => bench_hinf::run(args),
        Command::LpvCost(args) => lpv_cost::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// This build of the toolchain, as controller files record it (see `build.rs`).
fn toolchain() -> formats::Toolchain {
    formats::Toolchain::new(env!("XTASK_GIT_COMMIT"), env!("XTASK_RUSTC_VERSION"))
}

/// Lets a closed pipe (`cargo xtask inspect … | head`) end the process quietly, as for any
/// command-line tool, instead of making `println!` panic: Rust ignores SIGPIPE by default.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in `main`, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
