//! Subcommands of the `tbt` binary, one module each, and what they share:
//! their errors ([`error`]).

pub mod error;
pub mod export;
pub mod monitor;
pub mod replay;
