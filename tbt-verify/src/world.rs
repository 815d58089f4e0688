//! Worlds: the robot's labelled transition system (paper Sec. 4, Problem 1;
//! SEMANTICS.md 7).
//!
//! A [`World`] has an initial state and, for every state, its successors,
//! each with the duration of the transition. States are generated on demand:
//! [`crate::synthesize`] asks for the successors of the states it reaches and
//! never enumerates the world, so a world given in Rust can be large (a grid
//! with a battery level, a map with a fuel gauge) as long as the part the
//! search reaches fits in memory. The spec's propositions are evaluated on a
//! state by the [`tbt_core::Props`] given to the search.
//!
//! [`JsonWorld`] is the world of INTERCHANGE.md ("Worlds and `tbt synth`"):
//! states that are rows of signal values, evaluated by a `.tbt` spec's props
//! exactly as a CSV row is ([`JsonWorld::props`] takes the props that
//! `TextSpec::bind` makes for the world's signals, the same binding `tbt
//! monitor` uses for a CSV header). Every error of a JSON world says on which
//! line and column what is wrong ([`WorldError`]).
//!
//! # Example
//!
//! ```
//! use tbt_verify::world::{JsonWorld, World};
//! let world = JsonWorld::parse(r#"{
//!     "signals": ["x", "ok"],
//!     "initial": 0,
//!     "states": [[0, false], [1, true]],
//!     "transitions": [[0, 1, 2.0], [1, 0, 1.0]]
//! }"#).unwrap();
//! assert_eq!(world.signals(), ["x", "ok"]);
//! assert_eq!(world.row(1), [1.0, 1.0]);
//! let mut out = Vec::new();
//! world.successors(&0, &mut out);
//! assert_eq!(out, [(1, 2.0)]);
//!
//! // Errors name the line and column of the offending value.
//! let e = JsonWorld::parse("{\"signals\": [\"x\"], \"initial\": 0,\n \"states\": [[0]],\n \"transitions\": [[0, 3, 1]]}")
//!     .unwrap_err();
//! assert_eq!((e.line, e.column), (3, 22));
//! assert_eq!(e.to_string(), "3:22: transition 0: unknown state 3 (the world has 1 state)");
//! ```

use std::fmt::Write as _;
use std::hash::Hash;
use std::sync::Arc;

use serde::Deserialize;
use serde_json::value::RawValue;
use tbt_core::{MissingProp, Props};

/// The robot's world: a labelled transition system whose states the spec's
/// propositions are evaluated on, and whose transitions take time.
///
/// Successors are asked for lazily, one state at a time; a world is never
/// enumerated. For "no" to be an answer the part of the world reachable
/// from [`World::initial`] must be finite (else the search runs until a
/// limit of [`crate::SynthOptions`]). Waiting in place is a transition like
/// any other: a world in which the robot may stand still has a self-loop
/// with the duration of a wait.
///
/// ```
/// use tbt_verify::World;
/// /// A counter that goes up by one per time unit, up to 3.
/// struct Counter;
/// impl World for Counter {
///     type State = u8;
///     fn initial(&self) -> u8 { 0 }
///     fn successors(&self, s: &u8, out: &mut Vec<(u8, f64)>) {
///         if *s < 3 { out.push((s + 1, 1.0)); }
///     }
/// }
/// let mut out = vec![];
/// Counter.successors(&Counter.initial(), &mut out);
/// assert_eq!(out, [(1, 1.0)]);
/// ```
pub trait World {
    /// A state of the robot's world; the spec's props are evaluated on it.
    type State: Clone + Eq + Hash;
    /// The state the robot starts in (observed at time 0).
    fn initial(&self) -> Self::State;
    /// Pushes every successor of `state` with the transition's duration (> 0).
    fn successors(&self, state: &Self::State, out: &mut Vec<(Self::State, f64)>);
}

impl<W: World + ?Sized> World for &W {
    type State = W::State;
    fn initial(&self) -> W::State {
        (**self).initial()
    }
    fn successors(&self, state: &W::State, out: &mut Vec<(W::State, f64)>) {
        (**self).successors(state, out);
    }
}

/// The world of INTERCHANGE.md, read from JSON: states are indices into
/// `states`, each a row of signal values.
#[derive(Clone, Debug, PartialEq)]
pub struct JsonWorld {
    signals: Vec<String>,
    initial: usize,
    /// `states × signals` values, row by row (`true` is 1, `false` is 0).
    values: Vec<f64>,
    /// Which values were written as `true`/`false` (for writing them back).
    booleans: Vec<bool>,
    /// Outgoing transitions of state `i`: `edges[offsets[i]..offsets[i + 1]]`,
    /// in the order of the file.
    offsets: Vec<usize>,
    edges: Vec<(usize, f64)>,
    /// Every transition as written: `(from, to, duration)`.
    transitions: Vec<(usize, usize, f64)>,
}

/// A JSON world that cannot be read: where (line and column, from 1, columns
/// in characters) and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{line}:{column}: {kind}")]
pub struct WorldError {
    /// The line, from 1.
    pub line: usize,
    /// The column, from 1, in characters.
    pub column: usize,
    /// What is wrong.
    pub kind: WorldErrorKind,
}

/// The rule a JSON world breaks.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WorldErrorKind {
    /// Not JSON, or not the shape of a world (a missing or unknown field, a
    /// value of the wrong type).
    #[error("{0}")]
    Json(String),
    /// Two signals have the same name, or a signal is named `t` (the time
    /// column of a CSV run).
    #[error("duplicate signal `{0}`")]
    DuplicateSignal(String),
    /// A signal's name is empty.
    #[error("empty signal name")]
    EmptySignal,
    /// A state has more or fewer values than there are signals.
    #[error("state {state}: expected {expected} values (one per signal), found {found}")]
    Values {
        /// The state.
        state: usize,
        /// The number of signals.
        expected: usize,
        /// The number of values.
        found: usize,
    },
    /// A value that is neither a finite number nor `true`/`false`.
    #[error("state {state}, signal `{signal}`: expected a finite number or `true`/`false`, found `{found}`")]
    Value {
        /// The state.
        state: usize,
        /// The signal.
        signal: String,
        /// The value as written.
        found: String,
    },
    /// The world has no state.
    #[error("the world has no state")]
    NoStates,
    /// The initial state or a transition's end is not a state index.
    #[error("{what}: unknown state {found} (the world has {states} state{})", if *.states == 1 { "" } else { "s" })]
    UnknownState {
        /// `initial`, or `transition i`.
        what: String,
        /// The index as written.
        found: String,
        /// The number of states.
        states: usize,
    },
    /// A transition that is not `[from, to, duration]`.
    #[error("transition {index}: expected [from, to, duration], found {found} elements")]
    TransitionShape {
        /// The transition.
        index: usize,
        /// Its number of elements.
        found: usize,
    },
    /// A duration that is not a finite number greater than 0.
    #[error("transition {index}: the duration must be a finite number > 0, found `{found}`")]
    Duration {
        /// The transition.
        index: usize,
        /// The duration as written.
        found: String,
    },
}

/// The top level of a world, each part kept as raw text for positions.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Document<'a> {
    #[serde(borrow)]
    signals: Vec<&'a RawValue>,
    #[serde(borrow)]
    initial: &'a RawValue,
    #[serde(borrow)]
    states: Vec<&'a RawValue>,
    #[serde(borrow)]
    transitions: Vec<&'a RawValue>,
}

/// Positions in the text of a world.
struct Text<'a> {
    text: &'a str,
}

impl Text<'_> {
    /// The line and column (from 1, columns in characters) of byte `offset`.
    fn position(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[start..].chars().count() + 1)
    }

    /// The byte offset of `raw` (a slice of the text) in the text.
    fn offset(&self, raw: &RawValue) -> usize {
        (raw.get().as_ptr() as usize).saturating_sub(self.text.as_ptr() as usize)
    }

    fn error(&self, raw: &RawValue, kind: WorldErrorKind) -> WorldError {
        let (line, column) = self.position(self.offset(raw));
        WorldError { line, column, kind }
    }

    /// A serde error inside `raw` (whose own line and column count from the
    /// start of `raw`).
    fn inner(&self, raw: &RawValue, e: &serde_json::Error) -> WorldError {
        let (line, column) = self.position(self.offset(raw));
        let (line, column) = if e.line() <= 1 {
            (line, column + e.column().saturating_sub(1))
        } else {
            (line + e.line() - 1, e.column())
        };
        WorldError { line, column, kind: WorldErrorKind::Json(strip_position(&e.to_string())) }
    }
}

/// serde_json's message without its " at line L column C".
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// A state index as written: a non-negative integer below `states`.
fn index(raw: &RawValue, states: usize) -> Option<usize> {
    let i: u64 = serde_json::from_str(raw.get()).ok()?;
    usize::try_from(i).ok().filter(|&i| i < states)
}

impl JsonWorld {
    /// Reads a world from the JSON of INTERCHANGE.md.
    ///
    /// # Errors
    /// A [`WorldError`] with the line and column of the offending value:
    /// JSON syntax or shape, a duplicate or empty signal name, a state with
    /// the wrong number of values, a value that is not a finite number or
    /// `true`/`false`, an initial state or a transition end that is not a
    /// state index, a duration that is not a finite number `> 0`.
    pub fn parse(text: &str) -> Result<JsonWorld, WorldError> {
        let at = Text { text };
        let doc: Document<'_> = serde_json::from_str(text).map_err(|e| WorldError {
            line: e.line().max(1),
            column: e.column().max(1),
            kind: WorldErrorKind::Json(strip_position(&e.to_string())),
        })?;
        let mut signals = Vec::with_capacity(doc.signals.len());
        for raw in &doc.signals {
            let name: String = serde_json::from_str(raw.get()).map_err(|e| at.inner(raw, &e))?;
            if name.is_empty() {
                return Err(at.error(raw, WorldErrorKind::EmptySignal));
            }
            if name == "t" || signals.contains(&name) {
                return Err(at.error(raw, WorldErrorKind::DuplicateSignal(name)));
            }
            signals.push(name);
        }
        let n = doc.states.len();
        if n == 0 {
            let (line, column) = at.position(text.find("\"states\"").unwrap_or(0));
            return Err(WorldError { line, column, kind: WorldErrorKind::NoStates });
        }
        let initial = index(doc.initial, n).ok_or_else(|| {
            at.error(
                doc.initial,
                WorldErrorKind::UnknownState {
                    what: "initial".into(),
                    found: doc.initial.get().to_string(),
                    states: n,
                },
            )
        })?;
        let mut values = Vec::with_capacity(n * signals.len());
        let mut booleans = Vec::with_capacity(n * signals.len());
        for (state, raw) in doc.states.iter().enumerate() {
            let cells: Vec<&RawValue> = serde_json::from_str(raw.get()).map_err(|e| at.inner(raw, &e))?;
            if cells.len() != signals.len() {
                return Err(
                    at.error(raw, WorldErrorKind::Values { state, expected: signals.len(), found: cells.len() })
                );
            }
            for (cell, signal) in cells.iter().zip(&signals) {
                let (v, b) = match cell.get() {
                    "true" => (1.0, true),
                    "false" => (0.0, true),
                    s => match serde_json::from_str::<f64>(s) {
                        Ok(v) if v.is_finite() => (v, false),
                        _ => {
                            return Err(at.error(
                                cell,
                                WorldErrorKind::Value { state, signal: signal.clone(), found: s.to_string() },
                            ));
                        }
                    },
                };
                values.push(v);
                booleans.push(b);
            }
        }
        let mut transitions = Vec::with_capacity(doc.transitions.len());
        for (i, raw) in doc.transitions.iter().enumerate() {
            let parts: Vec<&RawValue> = serde_json::from_str(raw.get()).map_err(|e| at.inner(raw, &e))?;
            if parts.len() != 3 {
                return Err(at.error(raw, WorldErrorKind::TransitionShape { index: i, found: parts.len() }));
            }
            let end = |p: &RawValue| {
                index(p, n).ok_or_else(|| {
                    at.error(
                        p,
                        WorldErrorKind::UnknownState {
                            what: format!("transition {i}"),
                            found: p.get().to_string(),
                            states: n,
                        },
                    )
                })
            };
            let (from, to) = (end(parts[0])?, end(parts[1])?);
            let duration = match serde_json::from_str::<f64>(parts[2].get()) {
                Ok(d) if d.is_finite() && d > 0.0 => d,
                _ => {
                    return Err(
                        at.error(parts[2], WorldErrorKind::Duration { index: i, found: parts[2].get().to_string() })
                    );
                }
            };
            transitions.push((from, to, duration));
        }
        let mut offsets = vec![0usize; n + 1];
        for &(from, _, _) in &transitions {
            offsets[from + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut edges = vec![(0usize, 0.0f64); transitions.len()];
        for &(from, to, d) in &transitions {
            edges[fill[from]] = (to, d);
            fill[from] += 1;
        }
        Ok(JsonWorld { signals, initial, values, booleans, offsets, edges, transitions })
    }

    /// The signals, in the order of every state's values.
    pub fn signals(&self) -> &[String] {
        &self.signals
    }

    /// The number of states.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// `false`: a world has at least one state.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of state `state`'s signals (`true` is 1, `false` is 0),
    /// as a CSV row of the world's signals would give them.
    ///
    /// # Panics
    /// If `state` is not a state index.
    pub fn row(&self, state: usize) -> &[f64] {
        let k = self.signals.len();
        &self.values[state * k..(state + 1) * k]
    }

    /// Every transition `(from, to, duration)`, in the order of the file.
    pub fn transitions(&self) -> &[(usize, usize, f64)] {
        &self.transitions
    }

    /// The propositions `names` as functions of a state index, from
    /// propositions over rows of the world's signals (for a `.tbt` spec,
    /// `spec.bind(world.signals())`, as `tbt monitor` binds a CSV header):
    /// each is evaluated once per state, here.
    ///
    /// # Errors
    /// A name that `row_props` does not define.
    pub fn props(&self, row_props: &Props<[f64]>, names: &[String]) -> Result<Props<usize>, MissingProp> {
        let mut props = Props::new();
        for name in names {
            let table: Arc<[bool]> = (0..self.len())
                .map(|i| row_props.holds(name, self.row(i)).ok_or_else(|| MissingProp(name.clone())))
                .collect::<Result<_, _>>()?;
            props.insert(name.clone(), move |i: &usize| table.get(*i).copied().unwrap_or(false));
        }
        Ok(props)
    }

    /// The signal values of `state` as text, `x = 1, ok = true`
    /// (`true`/`false` as written).
    ///
    /// # Panics
    /// If `state` is not a state index.
    pub fn describe(&self, state: usize) -> String {
        let k = self.signals.len();
        let mut out = String::new();
        for (j, s) in self.signals.iter().enumerate() {
            let i = state * k + j;
            if j > 0 {
                out.push_str(", ");
            }
            if self.booleans[i] {
                let _ = write!(out, "{s} = {}", self.values[i] != 0.0);
            } else {
                let _ = write!(out, "{s} = {}", self.values[i]);
            }
        }
        out
    }

    /// The initial state's index.
    pub fn initial_state(&self) -> usize {
        self.initial
    }

    /// The valuation of `names` in every state, in the order of `names`, from
    /// propositions over rows of the world's signals (as [`JsonWorld::props`]):
    /// what [`tbt_core::automata::add_world_environment`] assigns on arrival.
    ///
    /// # Errors
    /// A name that `row_props` does not define.
    pub fn valuations(&self, row_props: &Props<[f64]>, names: &[String]) -> Result<Vec<Vec<bool>>, MissingProp> {
        (0..self.len())
            .map(|i| {
                names.iter().map(|n| row_props.holds(n, self.row(i)).ok_or_else(|| MissingProp(n.clone()))).collect()
            })
            .collect()
    }

    /// A run of this world as a CSV trace: the header `t,SIGNAL,…`, then one
    /// row per step (its arrival time and the state's values, `true`/`false`
    /// written back as such), which `tbt monitor` reads.
    pub fn csv(&self, steps: &[(f64, usize)]) -> String {
        let mut out = String::from("t");
        for s in &self.signals {
            out.push(',');
            out.push_str(s);
        }
        out.push('\n');
        let k = self.signals.len();
        for &(t, state) in steps {
            let _ = write!(out, "{t}");
            for j in 0..k {
                let i = state * k + j;
                if self.booleans[i] {
                    out.push_str(if self.values[i] != 0.0 { ",true" } else { ",false" });
                } else {
                    let _ = write!(out, ",{}", self.values[i]);
                }
            }
            out.push('\n');
        }
        out
    }
}

impl World for JsonWorld {
    type State = usize;

    fn initial(&self) -> usize {
        self.initial
    }

    fn successors(&self, state: &usize, out: &mut Vec<(usize, f64)>) {
        if let (Some(&a), Some(&b)) = (self.offsets.get(*state), self.offsets.get(*state + 1)) {
            out.extend_from_slice(&self.edges[a..b]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> WorldError {
        JsonWorld::parse(text).unwrap_err()
    }

    const OK: &str = r#"{"signals": ["x", "ok"], "initial": 1,
 "states": [[0, true], [2.5, false], [-1, true]],
 "transitions": [[0, 1, 1], [1, 2, 0.5], [1, 0, 2], [2, 2, 3]]}"#;

    #[test]
    fn a_world_is_read() {
        let w = JsonWorld::parse(OK).unwrap();
        assert_eq!((w.len(), w.initial()), (3, 1));
        assert_eq!(w.row(0), [0.0, 1.0]);
        assert_eq!(w.row(1), [2.5, 0.0]);
        let mut out = vec![];
        w.successors(&1, &mut out);
        assert_eq!(out, [(2, 0.5), (0, 2.0)]);
        out.clear();
        w.successors(&2, &mut out);
        assert_eq!(out, [(2, 3.0)]);
        assert_eq!(w.transitions().len(), 4);
        assert_eq!(w.csv(&[(0.0, 1), (0.5, 2)]), "t,x,ok\n0,2.5,false\n0.5,-1,true\n");
        assert_eq!(w.describe(1), "x = 2.5, ok = false");
    }

    #[test]
    fn props_are_evaluated_on_rows() {
        let w = JsonWorld::parse(OK).unwrap();
        let rows = Props::<[f64]>::new().with("pos", |r: &[f64]| r[0] > 0.0).with("ok", |r: &[f64]| r[1] != 0.0);
        let props = w.props(&rows, &["pos".into(), "ok".into()]).unwrap();
        assert_eq!(props.holds("pos", &1), Some(true));
        assert_eq!(props.holds("pos", &2), Some(false));
        assert_eq!(props.holds("ok", &2), Some(true));
        assert_eq!(w.props(&rows, &["nope".into()]).unwrap_err(), MissingProp("nope".into()));
    }

    #[test]
    fn syntax_and_shape_errors_have_positions() {
        let e = error("{\"signals\": [\"x\"],\n \"initial\": 0, \"states\": [[0]] ");
        assert_eq!(e.line, 2);
        assert!(matches!(e.kind, WorldErrorKind::Json(_)), "{e}");
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[0]]}"#);
        assert!(e.to_string().contains("missing field `transitions`"), "{e}");
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[0]], "transitions": [], "extra": 1}"#);
        assert!(e.to_string().contains("unknown field `extra`"), "{e}");
        let e = error(r#"{"signals": [1], "initial": 0, "states": [[0]], "transitions": []}"#);
        assert_eq!((e.line, e.column), (1, 14), "{e}");
    }

    #[test]
    fn semantic_errors_point_at_the_value() {
        let e = error(r#"{"signals": ["x", "x"], "initial": 0, "states": [[0, 0]], "transitions": []}"#);
        assert_eq!((e.column, e.kind.clone()), (19, WorldErrorKind::DuplicateSignal("x".into())), "{e}");
        let e = error(r#"{"signals": ["t"], "initial": 0, "states": [[0]], "transitions": []}"#);
        assert_eq!(e.kind, WorldErrorKind::DuplicateSignal("t".into()));
        let e = error(r#"{"signals": [""], "initial": 0, "states": [[0]], "transitions": []}"#);
        assert_eq!(e.kind, WorldErrorKind::EmptySignal);
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [], "transitions": []}"#);
        assert_eq!(e.kind, WorldErrorKind::NoStates);
        let e = error(r#"{"signals": ["x"], "initial": 2, "states": [[0]], "transitions": []}"#);
        assert_eq!(e.column, 31, "{e}");
        assert_eq!(e.to_string(), "1:31: initial: unknown state 2 (the world has 1 state)");
        let e = error(r#"{"signals": ["x"], "initial": -1, "states": [[0]], "transitions": []}"#);
        assert!(matches!(e.kind, WorldErrorKind::UnknownState { .. }), "{e}");
        let e =
            error("{\"signals\": [\"x\", \"y\"], \"initial\": 0,\n\"states\": [[0, 1],\n   [0]], \"transitions\": []}");
        assert_eq!((e.line, e.column), (3, 4), "{e}");
        assert_eq!(e.kind, WorldErrorKind::Values { state: 1, expected: 2, found: 1 });
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [["high"]], "transitions": []}"#);
        assert_eq!(
            e.to_string(),
            "1:46: state 0, signal `x`: expected a finite number or `true`/`false`, found `\"high\"`"
        );
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[1e999]], "transitions": []}"#);
        assert!(matches!(e.kind, WorldErrorKind::Value { .. }), "{e}");
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[0]], "transitions": [[0, 0, 0]]}"#);
        assert_eq!(e.to_string(), "1:74: transition 0: the duration must be a finite number > 0, found `0`");
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[0]], "transitions": [[0, 0, -1]]}"#);
        assert!(matches!(e.kind, WorldErrorKind::Duration { .. }), "{e}");
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[0]], "transitions": [[0, 0]]}"#);
        assert_eq!(e.kind, WorldErrorKind::TransitionShape { index: 0, found: 2 });
        let e = error(r#"{"signals": ["x"], "initial": 0, "states": [[0]], "transitions": [[0, 1.5, 1]]}"#);
        assert!(e.to_string().contains("transition 0: unknown state 1.5"), "{e}");
    }
}
