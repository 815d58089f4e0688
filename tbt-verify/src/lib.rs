//! # tbt-verify: can a Temporal Behavior Tree succeed, can it fail, and how?
//!
//! A zone-based model checker over the networks of timed automata that
//! [`tbt_core::automata`] builds from a tree, with the free environment that
//! plays any trace (any valuation of the propositions, any increasing time
//! stamps) and may end it (`finish()`, SEMANTICS.md 4.2). It answers the
//! questions of SEMANTICS.md 7 and INTERCHANGE.md's `tbt check`:
//!
//! * can the root succeed (`E<> success`), can it fail (`E<> failure`;
//!   `A[] not failure` is its negation, the failure witness its
//!   counterexample), on a prefix or only in `finish()`;
//! * for every node: can it start, can it succeed, can it fail (dead nodes);
//! * deadlock freedom of the network (a construction check).
//!
//! A "yes" comes with a concrete trace, replayed through
//! [`tbt_core::Monitor`] before it is reported; a "no" is a proof (the whole
//! zone graph was explored). Trees with a leaf outside the automata fragment
//! are answered by a bounded search with the monitor: a witness found is a
//! "yes", anything else "unknown" with what was searched.
//!
//! ## Synthesis (paper Problem 1)
//!
//! [`synthesize`] answers the robot's question: given its world as a
//! labelled transition system ([`World`]: states carrying the props, lazily
//! generated successors with durations; or a [`JsonWorld`] read from the
//! JSON of INTERCHANGE.md), find the shortest run (least duration, then
//! fewest steps) whose timed word makes the root decide [`Goal::Success`]
//! (or [`Goal::Failure`]). It searches the product of the world with the
//! tree's network, run concretely with exact time and finite thanks to
//! capped clocks, so a [`SynthAnswer::No`] is a proof; a
//! [`SynthAnswer::Yes`] comes with a [`SynthRun`] replayed through the
//! monitor, whose node decisions it reports. Semantics, algorithm and why
//! `finish()` does not count are in [`synth`].
//!
//! The API in brief, and where it is more precise than a plain "yes or no":
//! [`Synthesis::answer`] is a [`SynthAnswer`] (`Yes` or `No`, never
//! "unknown": a limit of [`SynthOptions`] hit is [`Error::Limit`]);
//! [`Synthesis::goal`] repeats the goal; [`SynthRun::decisions`] is the
//! timeline of node events ([`Event`]) from the monitor's replay, and
//! [`SynthRun::statuses`] every node's status after the last step; a
//! [`JsonWorld`]'s state is its index (`usize`), and [`JsonWorld::props`]
//! turns a `.tbt` spec's props over rows of signals into props over those
//! indices. A leaf outside the automata fragment is an [`Error::Automata`]
//! (no proof of "no" is available there).
//!
//! ```
//! use tbt_core::syntax::parse_text;
//! use tbt_verify::{JsonWorld, SynthAnswer, SynthOptions, synthesize};
//! let spec = parse_text("spec Go { prop there = x >= 2; go: eventually[0, 5] there; }").unwrap();
//! let world = JsonWorld::parse(r#"{"signals": ["x"], "initial": 0,
//!     "states": [[0], [1], [2]], "transitions": [[0, 1, 1], [1, 2, 1], [0, 2, 3]]}"#).unwrap();
//! let props = world.props(&spec.bind(world.signals()).unwrap(), spec.tree().props()).unwrap();
//! let found = synthesize(spec.tree(), &props, &world, &SynthOptions::default()).unwrap();
//! assert_eq!(found.answer, SynthAnswer::Yes);
//! let run = found.run.as_ref().unwrap();
//! assert_eq!(run.steps, [(0.0, 0), (1.0, 1), (2.0, 2)]);
//! assert_eq!(world.csv(&run.steps), "t,x\n0,0\n1,1\n2,2\n"); // what `tbt synth -o` writes
//! ```
//!
//! ## Architecture (one job per module)
//!
//! * [`dbm`]: difference bound matrices (canonical form, delay, constraints,
//!   resets, inclusion, LU extrapolation, subtraction), and why they are
//!   written here rather than taken from a crate;
//! * `network`: the symbolic semantics of a network (UPPAAL's: committed and
//!   urgent locations, binary and broadcast channels, bounded integers and
//!   Booleans, active clocks);
//! * `explore`: the passed/waiting list with zone inclusion, breadth-first
//!   by default, with limits and a progress hook;
//! * `questions`: what the visitor of the exploration records, and the
//!   answers;
//! * `witness`: from a symbolic path to a concrete run with exact delays;
//! * [`search`]: the bounded search with the monitor;
//! * [`report`]: the answers as data, their JSON and their text;
//! * [`world`]: worlds ([`World`], [`JsonWorld`]);
//! * [`synth`]: the product search of a synthesis, its answers and their
//!   JSON and text.
//!
//! ## Example
//!
//! ```
//! use tbt_core::{Formula, Node, Tree};
//! use tbt_verify::{Options, Answer, check};
//! let reach = |p: &str| Formula::eventually(0.0, 30.0, Formula::prop(p)).unwrap();
//! let tree = Tree::new(
//!     Node::sequence([
//!         Node::action(reach("at_a")).label("reach_a"),
//!         Node::selector([
//!             Node::condition(Formula::prop("charged")).label("enough"),
//!             Node::action(reach("at_charger")).label("go_charge"),
//!         ]),
//!         Node::action(reach("at_b")).label("reach_b"),
//!     ])
//!     .label("mission"),
//! )
//! .unwrap();
//! let report = check(&tree, &Options::default()).unwrap();
//! assert_eq!(report.succeed.answer, Answer::Yes);
//! assert_eq!(report.fail.answer, Answer::Yes);
//! // The witness is a trace the monitor decides as claimed.
//! let witness = report.succeed.witness.as_ref().unwrap();
//! assert_eq!(report.succeed.at, Some(witness.trace.len() - 1));
//! // Every node can start, succeed and fail.
//! assert!(report.dead_nodes().is_empty());
//! let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
//! assert_eq!(json["succeed"]["answer"], "yes");
//! ```
#![warn(missing_docs)]

pub mod dbm;
mod explore;
mod network;
mod questions;
pub mod report;
pub mod search;
pub mod synth;
mod witness;
pub mod world;

use std::sync::Arc;
use std::time::Duration;

pub use report::{
    Answer, Change, Deadlock, Event, Explored, NodeAnswer, NodeQuestion, NodeWitness, Observation, Report, RootAnswer,
    Witness,
};
pub use search::SearchBounds;
pub use synth::{Goal, SynthAnswer, SynthOptions, SynthRun, Synthesis, synthesize};
use tbt_core::Tree;
use tbt_core::automata::AutomataError;
pub use world::{JsonWorld, World, WorldError};

/// Why a check could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The tree has no network (a time bound too large for the automata, …).
    #[error(transparent)]
    Automata(#[from] AutomataError),
    /// The network is outside what the checker handles (a broadcast receiver
    /// with a clock guard, a constant out of range, …).
    #[error("the network cannot be checked: {0}")]
    Model(String),
    /// The network is not well formed ([`tbt_core::automata::Nta::validate`]).
    #[error("the network is not well formed: {0}")]
    Invalid(#[from] tbt_core::automata::ValidationError),
    /// An integer update leaves its declared range.
    #[error("in `{template}`, an update takes `{var}` out of its range [{min}, {max}]")]
    Range {
        /// The variable.
        var: String,
        /// Its smallest value.
        min: i64,
        /// Its largest value.
        max: i64,
        /// The template of the edge.
        template: String,
    },
    /// The props given to a synthesis lack a proposition of the tree.
    #[error(transparent)]
    Props(#[from] tbt_core::MissingProp),
    /// A world's transition with a duration that is not a finite number
    /// `> 0` (or finer than the exact time of [`synth`] holds), or arrival
    /// times too large.
    #[error("{0}")]
    Duration(String),
    /// A synthesis stopped at a limit of [`SynthOptions`]: neither "yes" nor
    /// "no".
    #[error("{reason} after {states} product states in {seconds:.3} s: no answer")]
    Limit {
        /// Which limit.
        reason: String,
        /// Product states stored.
        states: usize,
        /// Seconds spent.
        seconds: f64,
    },
    /// A synthesized run whose arrival times are not doubles, on whose
    /// nearest doubles the monitor decides otherwise (see [`synth`]).
    #[error("{0}")]
    InexactTime(String),
    /// A disagreement between the automata and the monitor, or another
    /// internal inconsistency (a bug: please report the spec).
    #[error("internal error: {0}")]
    Internal(String),
}

/// The order in which states are explored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Order {
    /// Breadth-first: witnesses are among the shortest in steps.
    #[default]
    BreadthFirst,
    /// Depth-first.
    DepthFirst,
}

/// The abstraction that keeps the zone graph finite.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Extrapolation {
    /// `Extra_LU` with, per clock, the largest constant of its lower bounds
    /// and of its upper bounds ([`dbm::Dbm::extrapolate_lu`]): the coarser.
    #[default]
    LowerUpper,
    /// `Extra_M`: the same with both bounds the clock's largest constant
    /// (the classic max-constant abstraction; finer, for comparisons).
    MaxBounds,
}

/// How far an exploration has come, for a progress bar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Symbolic states stored so far.
    pub states: usize,
    /// Seconds since the start.
    pub seconds: f64,
}

/// A progress callback (called every few thousand states, and at the end),
/// shared by the clones of the options that hold it.
///
/// ```
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// use std::sync::Arc;
/// let seen = Arc::new(AtomicUsize::new(0));
/// let counter = Arc::clone(&seen);
/// let hook = tbt_verify::ProgressHook::new(move |p| counter.store(p.states, Ordering::Relaxed));
/// hook.call(tbt_verify::Progress { states: 42, seconds: 0.5 });
/// assert_eq!(seen.load(Ordering::Relaxed), 42);
/// assert_eq!(format!("{hook:?}"), "ProgressHook(..)");
/// ```
#[derive(Clone)]
pub struct ProgressHook(Arc<dyn Fn(Progress) + Send + Sync>);

impl ProgressHook {
    /// A hook that calls `f`.
    pub fn new(f: impl Fn(Progress) + Send + Sync + 'static) -> ProgressHook {
        ProgressHook(Arc::new(f))
    }

    /// Reports `progress`.
    pub fn call(&self, progress: Progress) {
        (self.0)(progress);
    }
}

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook(..)")
    }
}

/// How a check runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// The most symbolic states to store; past it the open answers are
    /// "unknown" with the reason.
    pub max_states: usize,
    /// The longest a check may run; past it the open answers are "unknown".
    pub time_limit: Option<Duration>,
    /// Breadth-first (default) or depth-first.
    pub order: Order,
    /// Also check deadlock freedom (which needs the whole zone graph and an
    /// exact test on every successor; off by default, as the JSON of `tbt
    /// check` does not carry it).
    pub deadlock: bool,
    /// Called with the number of states explored so far.
    pub progress: Option<ProgressHook>,
    /// The family of traces searched for trees outside the automata fragment.
    pub search: SearchBounds,
    /// The extrapolation of zones (the answers are the same with either).
    pub extrapolation: Extrapolation,
    /// Stop exploring once everything asked is answered "yes" (the default);
    /// `false` explores the whole zone graph (for measurements).
    pub stop_early: bool,
    /// Also build a witness for every node question answered "yes"
    /// ([`Report::node_witnesses`]; off by default: up to three runs per node,
    /// each made concrete and replayed through the monitor).
    pub node_witnesses: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            max_states: 10_000_000,
            time_limit: None,
            order: Order::BreadthFirst,
            deadlock: false,
            progress: None,
            search: SearchBounds::default(),
            extrapolation: Extrapolation::default(),
            stop_early: true,
            node_witnesses: false,
        }
    }
}

/// Checks `tree`; the report's spec name is the root's label, or `spec`.
pub fn check(tree: &Tree, options: &Options) -> Result<Report, Error> {
    let name = tree.node(tbt_core::NodeId::ROOT).label().unwrap_or("spec").to_string();
    check_named(&name, tree, options)
}

/// Checks `tree` as the spec named `spec` (the name in the report).
pub fn check_named(spec: &str, tree: &Tree, options: &Options) -> Result<Report, Error> {
    questions::check(spec, tree, options)
}
