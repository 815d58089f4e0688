//! `tbt replay`.

use std::process::ExitCode;

/// Arguments of `tbt replay`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `tbt replay`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("tbt replay: not available in this build");
    ExitCode::from(2)
}
