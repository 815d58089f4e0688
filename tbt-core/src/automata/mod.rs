//! Timed automata from Temporal Behavior Trees (Sec. 5 and 6.1 of the paper,
//! SEMANTICS.md Section 5).
//!
//! * [`model`]: the data model — networks of timed automata ([`Nta`]) with
//!   clocks, bounded integers, Booleans, binary and broadcast channels, urgent
//!   and committed locations, typed guards, invariants and updates.
//! * [`outer`]: the outer logic of each control node as an automaton over
//!   `{F, R, S}` (Table 2, Lemmas 5.5–5.7).
//! * [`builder`]: the network of a tree (leaf automata generated from the
//!   formulas, composed by Algorithms 1 and 2); [`units`]: time units and
//!   clock constants in ticks; [`environment`]: the templates that make the
//!   observations ([`add_trace_environment`], [`add_free_environment`]).
//! * [`Simulator`] / [`simulate`] / [`simulate_run`]: the network run over a
//!   concrete trace, and ended; it agrees with [`crate::Monitor`] on the
//!   verdict and the decision position after every prefix and after `finish()`,
//!   and on every node's status (tested on random trees and traces).
//!
//! # Supported leaves
//!
//! A leaf's temporal operators must apply to propositional formulas, or be
//! one of the nested patterns `eventually[a,b] always[0,d] p` ("within
//! `[a,b]`, `p` starts to hold for `d`", the reach leaf of the paper's
//! pick-and-place task) and `always[a,b] eventually[0,d] p` (its dual) with `p`
//! propositional; Boolean combinations of such operators and of propositional
//! formulas are fine (`eventually[0,5] a && !(b until[1,3] c)`). All operators
//! of a leaf are evaluated at the leaf's start, so one clock per leaf measures
//! their windows; each nested pattern has one more clock, reset at the start
//! of the current run of `p` inside its window. The construction and why it
//! decides exactly where and how the monitor does are in the `leaf` module
//! (see its source documentation); in short, of all positions of one run of
//! `p` inside the window, the first decides the outer operator alone, and runs
//! come one after the other.
//!
//! Other nested operators are refused with [`AutomataError::Unsupported`]
//! naming the operator. Why the fragment stops there: in
//! `eventually[a,b] always[c,d] p` with `c > 0` (and in deeper nestings) the
//! inner formula must be evaluated at *every* observed position `l` of the
//! outer window, each evaluation with its own time origin `t_l`, and no
//! position dominates the others: a violation of `p` can kill the obligation
//! of an earlier position and spare that of a later one. The number of
//! positions in a window is not bounded by the formula (time stamps are any
//! increasing doubles), so a deterministic automaton would need an unbounded
//! number of clocks, or a bound on the sampling rate that the semantics does
//! not have. Such leaves are left to the monitor.
//!
//! # Node statuses
//!
//! [`Simulator::for_tree`] (and [`simulate_run`]) also report every node's
//! status (as `Monitor::statuses`): which nodes run is read from the current
//! location of every template (a location belongs to a node; the nodes on the
//! way up to the template's node run with it, and a child template counts only
//! while its Parallel runs); the start and decision positions, and the Done or
//! Halted of nodes that stopped, are recorded from the edges taken, whose
//! meaning (which nodes they start and decide) the builder keeps beside the
//! network. The simulator checks at every rest point that both agree.
//!
//! # `finish()`
//!
//! The network has an end-of-trace event: the environment sets the Boolean
//! [`Interface::finished`] and broadcasts [`Interface::close`] after the last
//! observation, without letting time pass; every running node then decides as
//! its own rule gives with `open` false, exactly as `Monitor::finish` does
//! (SEMANTICS.md 4.2; the construction is described in [`builder`]).
//! [`Simulator::finish`] plays it, and [`add_trace_environment_with_finish`] /
//! [`add_free_environment_with_finish`] put it in an exported model.
//!
//! # Example
//!
//! ```
//! use tbt_core::automata::{build, simulate, simulate_run};
//! use tbt_core::{Formula, Node, Props, Ternary, Tree};
//! let reach = |p: &str| Formula::eventually(0.0, 10.0, Formula::prop(p)).unwrap();
//! let tree = Tree::new(Node::sequence([Node::action(reach("at_a")), Node::action(reach("at_b"))])).unwrap();
//! let nta = build(&tree, 1.0).unwrap();
//! // Two leaves of three locations, idle, success, failure.
//! assert_eq!(nta.size().0, 9);
//! // The trace shape of every engine: `(time, &state)` with props over the state.
//! let props = Props::indexed(tree.props());
//! let trace = [(0.0, &[false, false][..]), (1.0, &[true, false]), (2.0, &[false, true])];
//! let v = simulate(&tree, &props, trace).unwrap();
//! assert_eq!((v[2].value, v[2].at), (Ternary::Success, Some(2)));
//! // Ended after the second observation, the second leaf (started there) fails.
//! let r = simulate_run(&tree, &props, trace.into_iter().take(2)).unwrap();
//! assert_eq!((r.finish.verdict.value, r.finish.verdict.at), (Ternary::Failure, Some(1)));
//! ```
//!
//! Every function here is deterministic: the same tree gives the same network,
//! with the same ids, names and orders.

pub mod builder;
pub mod environment;
mod error;
mod events;
mod guards;
mod leaf;
mod listing;
pub mod model;
mod names;
pub mod outer;
pub mod sim;
pub mod units;

pub use model::{
    AssignOp, Channel, ChannelId, ChannelKind, Clock, ClockConstraint, ClockId, CmpOp, Constraint, Edge, Guard,
    IntTerm, Interface, Location, LocationId, LocationKind, LocationRole, Nta, Process, Sync, SyncDir, Template,
    TemplateId, Update, ValidationError, Var, VarId, VarKind,
};

pub use builder::{build, build_with_events};
pub use environment::{
    WORLD_GROUP_BUDGET, add_free_environment, add_free_environment_with_finish, add_trace_environment,
    add_trace_environment_with_finish, add_world_environment,
};
pub use events::{EdgeEvent, EdgeEvents};
pub use leaf::{MAX_LEAF_HOLDS, MAX_LEAF_PROPS, MAX_LEAF_STATES};
pub use listing::listing;
pub use sim::{MAX_CASCADE, Simulator, simulate, simulate_run};
pub use units::{exact_time_unit, to_ticks};

pub use error::{AutomataError, Limit, SimulationError, TraceProblem};
