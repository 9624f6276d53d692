//! `cargo xtask …`: the command line of the toolchain. Thin: parses, calls the crates, prints.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod inspect;
mod model;
mod synth_cmd;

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
    /// Evaluate the reduced joint-space model (1) at one state: H, c_h, g_h, theta0_dot.
    Model(model::Args),
}

fn main() -> ExitCode {
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Synth(args) => synth_cmd::run(args),
        Command::Inspect(args) => inspect::run(args),
        Command::Model(args) => model::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
