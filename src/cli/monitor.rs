//! `tbt monitor`.

use std::process::ExitCode;

/// Arguments of `tbt monitor`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `tbt monitor`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("tbt monitor: not available in this build");
    ExitCode::from(2)
}
