//! # tbt: Temporal Behavior Trees
//!
//! Behavior trees whose leaves are bounded MITL formulas, monitored online
//! with ternary verdicts. This facade re-exports [`tbt_core`].

pub use tbt_core::*;
