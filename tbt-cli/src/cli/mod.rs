//! Subcommands of the `tbt` binary, one module each, and what they share:
//! their errors ([`error`]) and a progress counter ([`progress`]).

pub mod check;
pub mod error;
pub mod export;
pub mod monitor;
pub mod progress;
pub mod replay;
pub mod synth;
