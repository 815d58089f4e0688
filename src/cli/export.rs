//! `tbt export`.

use std::process::ExitCode;

/// Arguments of `tbt export`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `tbt export`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("tbt export: not available in this build");
    ExitCode::from(2)
}
