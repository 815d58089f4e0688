//! Subcommands of the `tbt` binary, one module each, and what they share:
//! their errors ([`error`]) and a progress counter ([`progress`]).

pub mod check;
pub mod error;
pub mod export;
pub mod monitor;
pub mod progress;
pub mod replay;
pub mod robustness;
pub mod synth;

/// The input buffer of the commands that read a file: large enough that a
/// file is read in few system calls.
pub const INPUT_BUFFER: usize = 64 << 10;
