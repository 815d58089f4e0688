//! # tbt: Temporal Behavior Trees
//!
//! Behavior trees whose leaves are bounded MITL formulas, written inline in
//! Rust with [`tbt!`] (every mistake is a compile error at the offending
//! tokens) or in `.tbt` files for the `tbt` command line, with one grammar,
//! and monitored online with ternary verdicts.
//!
//! ```
//! use tbt::{Ternary, tbt};
//!
//! pub struct Robot { cell: (i32, i32), battery: f64 }
//! const T: u32 = 30;
//!
//! tbt! {
//!     /// Reach A; if the battery is low, recharge; then reach B (paper Fig. 2).
//!     pub spec Mission for Robot {
//!         prop at_a       = |r| r.cell == (1, 8);
//!         prop at_b       = |r| r.cell == (8, 8);
//!         prop at_charger = |r| r.cell == (5, 1);
//!         prop charged    = |r| r.battery > 80.0;
//!
//!         mission: sequence {
//!             reach_a: eventually[0, T] at_a;
//!             recharge_if_low: selector {
//!                 enough: condition charged;
//!                 go_charge: eventually[0, T] at_charger;
//!             }
//!             reach_b: eventually[0, T] at_b;
//!         }
//!     }
//! }
//!
//! let mut m = Mission::monitor();
//! m.step(0.0, &Robot { cell: (1, 7), battery: 95.0 }).unwrap();
//! m.step(1.0, &Robot { cell: (1, 8), battery: 94.0 }).unwrap();
//! // Reached A at 1; the battery is high, so the selector succeeded at once.
//! assert_eq!(m.status(MissionNode::Enough.id()).to_string(), "Success (started 1, decided 1)");
//! let v = m.step(2.0, &Robot { cell: (8, 8), battery: 93.0 }).unwrap();
//! assert_eq!((v.value, v.at), (Ternary::Success, Some(2)));
//! ```
//!
//! The grammar is described in [`grammar`]; the same text is in
//! `docs/grammar.md`. Everything of [`tbt_core`] is re-exported here: the
//! builder API ([`Node`], [`Formula`], [`Tree`]), the monitors ([`Monitor`]),
//! and the parser of the grammar ([`syntax`]).
//!
//! ## Features
//!
//! `std` (on by default) is everything. Without it (`tbt = {
//! default-features = false }`) the crate is `#![no_std]`: `tbt!` then gives
//! the typed automata of a spec (`Mission::automaton_monitor()`, see
//! [`grammar`]) and the items they use, which need only `core` and no
//! allocator; the tree, `Spec` and `Monitor` need `std`.

#![warn(missing_docs)]
#![cfg_attr(not(feature = "std"), no_std)]

// The expansion of `tbt!` names `::tbt`, also inside this crate's own docs.
extern crate self as tbt;

pub use tbt_core::*;
/// Defines Temporal Behavior Trees inline: see [`grammar`].
pub use tbt_macros::tbt;

#[doc = include_str!("../docs/grammar.md")]
pub mod grammar {}

/// The README's examples, run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
