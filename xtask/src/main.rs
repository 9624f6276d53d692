//! `cargo xtask …`: the command line of the toolchain. Thin: parses, calls the crates, prints.

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "xtask", about = "Robust control of free-floating space manipulators")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {}

fn main() -> anyhow::Result<()> {
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = Cli::parse();
    match cli.command {}
}
