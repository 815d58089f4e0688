//! Timed automata from Temporal Behavior Trees (Sec. 5 and 6.1 of the paper,
//! SEMANTICS.md Section 5).
//!
//! * [`model`]: the data model — networks of timed automata ([`Nta`]) with
//!   clocks, bounded integers, Booleans, binary and broadcast channels, urgent
//!   and committed locations, typed guards, invariants and updates.
//! * [`outer`]: the outer logic of each control node as an automaton over
//!   `{F, R, S}` (Table 2, Lemmas 5.5–5.7).
//! * [`build`]: the network of a tree (leaf automata generated from the
//!   formulas, composed by Algorithms 1 and 2), time units, and environments
//!   ([`add_trace_environment`], [`add_free_environment`]).
//! * [`Simulator`] / [`simulate`]: the network run over a concrete trace; it
//!   agrees with [`crate::Monitor`] on the verdict and the decision position
//!   after every prefix (tested on random trees and traces).
//!
//! # Supported leaves
//!
//! A leaf's temporal operators must apply to propositional formulas; Boolean
//! combinations of such operators and of propositional formulas are fine
//! (`eventually[0,5] a && !(b until[1,3] c)`), nested operators
//! (`eventually[0,10] always[0,2] p`) are refused with
//! [`AutomataError::Unsupported`] naming the operator. All operators of a leaf
//! are evaluated at the leaf's start, so one clock per leaf suffices.
//!
//! # `finish()`
//!
//! The automata have no "end of trace" event: the verdict after
//! `Monitor::finish` (SEMANTICS.md 4.2) is the monitor's alone.
//!
//! # Example
//!
//! ```
//! use tbt_core::automata::{build, simulate};
//! use tbt_core::{Formula, Node, Ternary, Tree};
//! let reach = |p: &str| Formula::eventually(0.0, 10.0, Formula::prop(p)).unwrap();
//! let tree = Tree::new(Node::sequence([Node::action(reach("at_a")), Node::action(reach("at_b"))])).unwrap();
//! let nta = build(&tree, 1.0).unwrap();
//! // Two leaves of three locations, idle, success, failure.
//! assert_eq!(nta.size(), (9, 17));
//! let v = simulate(&tree, &[0.0, 1.0, 2.0], &[vec![false, false], vec![true, false], vec![false, true]]).unwrap();
//! assert_eq!((v[2].value, v[2].at), (Ternary::Success, Some(2)));
//! ```
//!
//! Every function here is deterministic: the same tree gives the same network,
//! with the same ids, names and orders.

pub mod build;
mod leaf;
pub mod model;
pub mod outer;
pub mod sim;

pub use model::{
    AssignOp, Channel, ChannelId, ChannelKind, Clock, ClockConstraint, ClockId, CmpOp, Constraint, Edge, Guard,
    IntTerm, Interface, Location, LocationId, LocationKind, LocationRole, Nta, Process, Sync, SyncDir, Template,
    TemplateId, Update, Var, VarId, VarKind,
};

pub use build::{add_free_environment, add_trace_environment, build, exact_time_unit, identifier, to_ticks};
pub use leaf::{MAX_LEAF_PROPS, MAX_LEAF_STATES};
pub use sim::{MAX_CASCADE, Simulator, simulate};

use crate::tree::NodeId;

/// Why a tree could not be turned into automata, or a network not simulated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AutomataError {
    /// A leaf formula outside the supported fragment (temporal operators must
    /// apply to propositional formulas; Boolean combinations of such operators
    /// are fine).
    #[error(
        "{node}: the subformula `{subformula}` is outside the supported fragment: temporal operators must apply to propositional formulas"
    )]
    Unsupported {
        /// The leaf.
        node: NodeId,
        /// The offending subformula, printed in the grammar.
        subformula: String,
    },
    /// A time bound that is not an integer multiple of the time unit.
    #[error("{what} = {bound} is not an integer multiple of the time unit {unit}")]
    TimeUnit {
        /// Which bound (for example "node 3: interval upper bound").
        what: String,
        /// The bound.
        bound: f64,
        /// The time unit.
        unit: f64,
    },
    /// A time unit that is not a positive finite number.
    #[error("the time unit {0} is not a positive finite number")]
    BadUnit(f64),
    /// A count or bound too large for the model's integers.
    #[error("{0} is too large for the automaton's integers")]
    TooLarge(String),
    /// The trace is malformed.
    #[error("observation {position}: {message}")]
    Trace {
        /// The position of the bad observation.
        position: usize,
        /// What is wrong.
        message: String,
    },
    /// The network does not behave as a deterministic closed system over the
    /// trace (a network not built by this module, or a bug).
    #[error("simulation: {0}")]
    Simulation(String),
}
