//! # tbt-core: the semantics of Temporal Behavior Trees
//!
//! A Temporal Behavior Tree (TBT) is a behavior tree whose leaves are bounded
//! MITL formulas. This crate fixes what a TBT means and computes it online,
//! exactly as `SEMANTICS.md` says, with ternary verdicts
//! (`Success` / `Running` / `Failure`).
//!
//! ## Layers
//!
//! Each layer can be used without the ones above it, and imports only the
//! layers below it (a test, `tests/layers.rs`, fails when a module imports a
//! higher one):
//!
//! 1. [`ternary`], [`time`]: the three-valued logic (Table 1 of the paper) and
//!    exact comparisons of time differences (no rounding errors at window
//!    edges).
//! 2. [`formula`], [`tree`]: bounded MITL formulas (intervals checked on
//!    construction) and the tree as written ([`Node`]) and validated
//!    ([`Tree`], nodes numbered in pre-order by [`NodeId`]).
//! 3. [`props`], [`trace`], [`status`]: how propositions are computed from the
//!    user's state; observations and the errors of bad input; what engines
//!    report ([`Verdict`], [`NodeStatus`], [`Snapshot`], and [`Run`], the one
//!    result type of a whole trace).
//! 4. The formula engine and the greedy tree executor (private): the
//!    executor runs a tree over leaves evaluated online or from whole-trace
//!    tables, so it sits below both engines that use it.
//! 5. Engines: [`monitor`] (the online [`Monitor`] and [`SignalMonitor`]),
//!    [`offline`] (the same semantics over a whole trace at once), and
//!    [`automata`] (networks of timed automata built from a tree, and their
//!    simulation), and [`robustness`] (the quantitative semantics of
//!    SEMANTICS.md 6: offline robustness, online robustness intervals
//!    ([`RobustnessMonitor`]) and the tree reward ([`robustness::Reward`])). Every engine takes a whole trace in one shape: an iterator
//!    of `(time, &state)` with [`Props`] over the state type.
//! 6. Formats: [`interchange`] (the JSON formats of trees, traces and
//!    results) and [`csv`] (streaming CSV traces); formats parse and print,
//!    they never run an engine.
//! 7. Applications: [`replay`] (choosing an engine and running a case of
//!    `tbt replay`), [`spec`] (a tree with its propositions over a state type,
//!    what `tbt!` generates), and `syntax` (feature `syntax`: the one parser
//!    and validator of the grammar, used by `tbt!` at compile time and by the
//!    command line at run time).
//!
//! ## Example
//!
//! ```
//! use tbt_core::{Formula, Monitor, Node, NodeStatus, Props, Ternary, Tree};
//!
//! struct Robot { at_a: bool, at_b: bool }
//! let ev = |p: &str| Formula::eventually(0.0, 10.0, Formula::prop(p)).unwrap();
//! let tree = Tree::new(Node::sequence([
//!     Node::action(ev("at_a")).label("reach_a"),
//!     Node::action(ev("at_b")).label("reach_b"),
//! ])).unwrap();
//! let props = Props::new()
//!     .with("at_a", |r: &Robot| r.at_a)
//!     .with("at_b", |r: &Robot| r.at_b);
//! let mut m = Monitor::new(tree, props).unwrap();
//! m.step(0.0, &Robot { at_a: false, at_b: false }).unwrap();
//! m.step(1.0, &Robot { at_a: true, at_b: false }).unwrap();
//! let reach_b = m.tree().find("reach_b").unwrap();
//! assert_eq!(m.status(reach_b), NodeStatus::Running { since: 1 });
//! let v = m.step(2.0, &Robot { at_a: false, at_b: true }).unwrap();
//! assert_eq!((v.value, v.at), (Ternary::Success, Some(2)));
//! ```
//!
//! ## Without `std`
//!
//! The feature `std` (on by default) is everything above. Without it the
//! crate is `#![no_std]` and needs no allocator: it is then only what the
//! typed automata that `tbt!` generates call at run time ([`typed`],
//! [`time`], [`ternary`], [`NodeId`], [`Verdict`], [`NodeStatus`],
//! [`ObservationError`]).
//!
//! ## Time
//!
//! Time stamps are `f64` in the spec's time unit and must strictly increase.
//! Window tests are decided on the exact values of the doubles, so decimal
//! time stamps such as `0.1` (not exactly representable) can land just
//! outside a window edge: `1.1 - 0.1` is slightly more than `1`. Users who
//! need exact window edges use integer ticks of a time unit.

#![warn(missing_docs)]
#![cfg_attr(not(feature = "std"), no_std)]

mod node_id;

#[cfg(feature = "std")]
pub mod automata;
#[cfg(feature = "std")]
pub mod csv;
#[cfg(feature = "std")]
mod engine;
#[cfg(feature = "std")]
mod execute;
#[cfg(feature = "std")]
pub mod formula;
#[cfg(feature = "std")]
pub mod interchange;
#[cfg(feature = "std")]
pub mod monitor;
#[cfg(feature = "std")]
pub mod offline;
#[cfg(feature = "std")]
pub mod props;
#[cfg(feature = "std")]
pub mod replay;
#[cfg(feature = "std")]
pub mod robustness;
#[cfg(feature = "std")]
pub mod spec;
pub mod status;
#[cfg(feature = "syntax")]
pub mod syntax;
pub mod ternary;
pub mod time;
pub mod trace;
#[cfg(feature = "std")]
pub mod tree;
pub mod typed;

/// Not part of the stable API: the items that `tbt!` and its expansion use.
#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;

#[cfg(feature = "std")]
pub use formula::{Formula, Interval, IntervalError};
#[cfg(feature = "std")]
pub use interchange::{JsonError, JsonErrorKind, StatusEntry};
#[cfg(feature = "std")]
pub use monitor::{BuildError, Decided, Monitor, SignalMonitor};
pub use node_id::NodeId;
#[cfg(feature = "std")]
pub use props::{Comparison, MissingProp, Props};
#[cfg(feature = "std")]
pub use replay::ReplayError;
#[cfg(feature = "std")]
pub use robustness::{Bounds, RobustnessMonitor};
#[cfg(feature = "std")]
pub use spec::{Spec, SpecError};
pub use status::{NodeStatus, Verdict};
#[cfg(feature = "std")]
pub use status::{Run, Snapshot};
pub use ternary::Ternary;
#[cfg(feature = "std")]
pub use trace::Observation;
pub use trace::ObservationError;
#[cfg(feature = "std")]
pub use tree::{Node, NodeKind, Tree, TreeError, TreeErrorKind, TreeNode};
