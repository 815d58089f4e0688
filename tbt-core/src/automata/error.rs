//! The errors of building and simulating networks: each kind says where and
//! what, with fields, and prints a message that names both.

use super::model::ValidationError;
use crate::props::BuildError;
use crate::status::{NodeStatus, Verdict};
use crate::trace::ObservationError;
use crate::tree::NodeId;

/// Why a tree could not be turned into automata, or a network not simulated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AutomataError {
    /// A proposition of the tree has no function (simulating over states).
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A leaf formula outside the supported fragment (temporal operators must
    /// apply to propositional formulas, or be `eventually[a,b] always[0,d] p` or
    /// `always[a,b] eventually[0,d] p` with `p` propositional; Boolean
    /// combinations of such operators are fine).
    #[error(
        "{node}: the subformula `{subformula}` is outside the supported fragment: temporal operators must apply to propositional formulas, except `eventually[a, b] always[0, d] p` and `always[a, b] eventually[0, d] p` with `p` propositional"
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
    /// A count, bound or leaf too large for the model.
    #[error("{0}")]
    TooLarge(Limit),
    /// The trace is malformed.
    #[error("observation {position}: {problem}")]
    Trace {
        /// The position of the bad observation.
        position: usize,
        /// What is wrong.
        problem: TraceProblem,
    },
    /// The network does not behave as a deterministic closed system over the
    /// trace (a network not built by this module, or a bug).
    #[error("simulation: {0}")]
    Simulation(SimulationError),
}

/// What is too large for the model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Limit {
    /// A time bound whose number of ticks the model's integers cannot hold
    /// exactly (`2^53` ticks or more).
    #[error("{what} = {bound} in ticks of {unit} is too large for the automaton's integers")]
    Ticks {
        /// Which bound ("node 3: interval bound", "observation 2: time stamp").
        what: String,
        /// The bound.
        bound: f64,
        /// The time unit.
        unit: f64,
    },
    /// As [`Limit::Ticks`], in the exact time unit of a tree
    /// ([`super::exact_time_unit`]).
    #[error("{what} = {bound} in exact ticks of {unit} is too large for the automaton's integers")]
    ExactTicks {
        /// Which bound.
        what: String,
        /// The bound.
        bound: f64,
        /// The exact time unit.
        unit: f64,
    },
    /// A Retry or Repeat count beyond the model's integers.
    #[error("{node}: count {count} is too large for the automaton's integers")]
    Count {
        /// The Retry or Repeat node.
        node: NodeId,
        /// Its count.
        count: u64,
    },
    /// A leaf that reads more propositions than a leaf automaton supports.
    #[error("{node}: the leaf `{leaf}` uses {count} propositions (at most {max} are supported)")]
    LeafPropositions {
        /// The leaf.
        node: NodeId,
        /// Its formula, in the grammar.
        leaf: String,
        /// How many it reads.
        count: usize,
        /// [`super::MAX_LEAF_PROPS`].
        max: usize,
    },
    /// A leaf with more nested operators than a leaf automaton supports.
    #[error("{node}: the leaf `{leaf}` has {count} nested operators (at most {max} are supported)")]
    LeafNestedOperators {
        /// The leaf.
        node: NodeId,
        /// Its formula, in the grammar.
        leaf: String,
        /// How many it has.
        count: usize,
        /// [`super::MAX_LEAF_HOLDS`].
        max: usize,
    },
    /// A leaf whose automaton would need too many locations.
    #[error("{node}: the leaf `{leaf}` needs more than {max} locations")]
    LeafLocations {
        /// The leaf.
        node: NodeId,
        /// Its formula, in the grammar.
        leaf: String,
        /// [`super::MAX_LEAF_STATES`].
        max: usize,
    },
}

/// What is wrong with a trace.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TraceProblem {
    /// Not one valuation per time stamp.
    #[error("{times} time stamps but {valuations} valuations")]
    Lengths {
        /// The number of time stamps.
        times: usize,
        /// The number of valuations.
        valuations: usize,
    },
    /// A time stamp that is not finite or not increasing.
    #[error(transparent)]
    Time(#[from] ObservationError),
    /// An observation after the end of the trace.
    #[error("the trace is finished: no observation follows `finish()`")]
    AfterFinish,
    /// A world's initial state or transition names a state it does not have
    /// ([`super::add_world_environment`]).
    #[error("unknown state {index} (the world has {states})")]
    UnknownState {
        /// The index.
        index: usize,
        /// The number of states.
        states: usize,
    },
}

/// How a network failed to run as a deterministic closed system.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// The network is inconsistent.
    #[error(transparent)]
    Invalid(#[from] ValidationError),
    /// An edge decides a node that does not run.
    #[error("observation {position}: {node} decides but is not running")]
    DecidesIdle {
        /// The observation.
        position: usize,
        /// The node.
        node: NodeId,
    },
    /// An update takes a variable out of its range.
    #[error("`{var}` leaves its range [{min}, {max}]")]
    OutOfRange {
        /// The variable's name.
        var: String,
        /// Its lower bound.
        min: i64,
        /// Its upper bound.
        max: i64,
    },
    /// The root has not decided after the end of the trace.
    #[error("`{template}` has not decided at the end of the trace (it is in `{location}`)")]
    Undecided {
        /// The root template.
        template: String,
        /// Its current location.
        location: String,
    },
    /// A committed location without an enabled transition.
    #[error("observation {position}: `{template}` is stuck in the committed location `{location}`")]
    Stuck {
        /// The observation.
        position: usize,
        /// The template.
        template: String,
        /// The location.
        location: String,
    },
    /// More than [`super::MAX_CASCADE`] transitions at one observation.
    #[error("observation {position}: more than {limit} transitions without coming to rest")]
    NoRest {
        /// The observation.
        position: usize,
        /// The limit.
        limit: usize,
    },
    /// Two transitions enabled at once.
    #[error("observation {position}: `{template}` has a choice in `{location}`: the network is not deterministic")]
    Choice {
        /// The observation.
        position: usize,
        /// The template.
        template: String,
        /// The location.
        location: String,
    },
    /// A node's recorded status disagrees with the current locations.
    #[error(
        "observation {position}: {node} is {status} but the locations say it {}",
        if *runs { "runs" } else { "does not run" }
    )]
    StatusDisagrees {
        /// The observation.
        position: usize,
        /// The node.
        node: NodeId,
        /// Its recorded status.
        status: NodeStatus,
        /// Whether the locations say it runs.
        runs: bool,
    },
    /// The root's recorded status disagrees with its location.
    #[error("observation {position}: the root's status says {status}, its location {location}")]
    RootDisagrees {
        /// The observation.
        position: usize,
        /// The verdict by the recorded status.
        status: Verdict,
        /// The verdict by the root template's location.
        location: Verdict,
    },
}
