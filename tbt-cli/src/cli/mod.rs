//! Subcommands of the `tbt` binary, one module each.

pub mod export;
pub mod monitor;
pub mod replay;
