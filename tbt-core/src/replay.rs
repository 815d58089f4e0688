//! Replaying cases through an engine: the application behind `tbt replay`.
//!
//! [`interchange`](crate::interchange) reads a case ([`ReplayCase`]) and writes
//! a record ([`ReplayRecord`]); this module chooses the engine and runs it —
//! the online [`Monitor`] or the timed-automata simulation — and returns the
//! one [`Run`] type every engine reports.
//!
//! ```
//! use tbt_core::interchange::parse_tree;
//! use tbt_core::replay::{Engine, replay};
//! use tbt_core::{Ternary, interchange::parse_trace};
//! let tree = parse_tree(r#"{"action": {"ev": {"a": 0, "b": 10, "f": {"p": "at_a"}}}}"#).unwrap();
//! let trace = parse_trace(r#"[{"t": 0, "props": {"at_a": false}}, {"t": 1, "props": {"at_a": true}}]"#).unwrap();
//! for engine in [Engine::Monitor, Engine::Automata] {
//!     let run = replay(engine, &tree, &trace).unwrap();
//!     assert_eq!(run.verdicts[1].value, Ternary::Success);
//!     assert_eq!(run.verdicts[1].at, Some(1));
//! }
//! ```

use serde_json::Value;

use crate::automata::AutomataError;
use crate::interchange::{ReplayCase, ReplayOutcome, ReplayRecord};
use crate::monitor::{BuildError, Monitor};
use crate::props::Props;
use crate::status::Run;
use crate::trace::{Observation, ObservationError, check_time};
use crate::tree::Tree;

/// Which engine runs a case.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Engine {
    /// The online [`Monitor`] (SEMANTICS.md 3–4).
    #[default]
    Monitor,
    /// The network of timed automata, simulated over the trace
    /// ([`crate::automata::simulate_run`], SEMANTICS.md 5).
    Automata,
}

/// Why a trace could not be replayed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReplayError {
    /// An observation without a value for a proposition of the tree.
    #[error("observation {position} has no value for the proposition `{prop}` of the tree")]
    MissingProp {
        /// The position.
        position: usize,
        /// The proposition.
        prop: String,
    },
    /// The engine refused an observation.
    #[error(transparent)]
    Refused(#[from] ObservationError),
    /// The monitor could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The timed-automata engine could not run the case (for example a leaf
    /// outside its fragment).
    #[error("automata engine: {0}")]
    Automata(#[from] AutomataError),
}

/// Replays `trace` through `engine`: the verdict after every prefix, and the
/// state (verdict and every node's status) after the last observation and
/// after `finish()`.
pub fn replay(engine: Engine, tree: &Tree, trace: &[Observation]) -> Result<Run, ReplayError> {
    // Every observation is checked first, in order, so that both engines
    // refuse the same observation with the same error.
    let mut valuations = Vec::with_capacity(trace.len());
    let mut previous = None;
    for (position, o) in trace.iter().enumerate() {
        check_time(position, o.t, previous)?;
        previous = Some(o.t);
        let mut valuation = Vec::new();
        valuation_into(tree, position, o, &mut valuation)?;
        valuations.push(valuation);
    }
    let observations = trace.iter().zip(&valuations).map(|(o, v)| (o.t, v.as_slice()));
    let props = Props::indexed(tree.props());
    match engine {
        Engine::Monitor => Ok(Monitor::new(tree.clone(), props)?.run(observations)?),
        Engine::Automata => Ok(crate::automata::simulate_run(tree, &props, observations)?),
    }
}

/// The valuation of the tree's propositions (in [`Tree::props`] order) at
/// observation `position`.
fn valuation_into(tree: &Tree, position: usize, o: &Observation, out: &mut Vec<bool>) -> Result<(), ReplayError> {
    out.clear();
    for name in tree.props() {
        out.push(*o.props.get(name).ok_or_else(|| ReplayError::MissingProp { position, prop: name.clone() })?);
    }
    Ok(())
}

/// The outcome of a replay: a run, a refused observation, or an invalid case.
pub fn outcome(result: Result<Run, ReplayError>) -> ReplayOutcome {
    match result {
        Ok(run) => ReplayOutcome::Run(run),
        Err(ReplayError::Refused(e)) => ReplayOutcome::Refused { error: e.to_string(), position: e.position() },
        Err(e) => ReplayOutcome::Invalid(e.to_string()),
    }
}

/// Replays one case (a JSON value, one input line of `tbt replay`) through
/// `engine`; never fails: errors are reported in the record.
pub fn record(engine: Engine, case: &Value) -> ReplayRecord {
    let id = case.get("id").cloned().unwrap_or(Value::Null);
    let outcome = match ReplayCase::from_json(case) {
        Err(e) => ReplayOutcome::Invalid(e.to_string()),
        Ok(c) => outcome(replay(engine, &c.tree, &c.trace)),
    };
    ReplayRecord { id, outcome }
}
