//! The `tbt` command line.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

/// Temporal Behavior Trees: monitor, replay, export, check specs and synthesize runs.
#[derive(Parser)]
#[command(name = "tbt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Replay JSON-lines cases (tree + trace) and print the results as JSON lines.
    Replay(cli::replay::Args),
    /// Monitor a `.tbt` spec over a CSV trace.
    Monitor(cli::monitor::Args),
    /// Export a `.tbt` spec as UPPAAL XML, TChecker or Graphviz DOT.
    Export(cli::export::Args),
    /// Check a `.tbt` spec alone: can it succeed, can it fail, which nodes are dead (with witnesses).
    #[command(long_about = cli::check::LONG_ABOUT)]
    Check(cli::check::Args),
    /// Synthesize the shortest run of a world (JSON) on which a `.tbt` spec succeeds (or fails).
    #[command(long_about = cli::synth::LONG_ABOUT)]
    Synth(cli::synth::Args),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Replay(a) => cli::replay::run(a),
        Command::Monitor(a) => cli::monitor::run(a),
        Command::Export(a) => cli::export::run(a),
        Command::Check(a) => cli::check::run(a),
        Command::Synth(a) => cli::synth::run(a),
    }
}
