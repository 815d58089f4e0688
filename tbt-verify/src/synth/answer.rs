//! What a synthesis answers: the goal and options asked, the answer, the
//! run found, and their text and JSON (INTERCHANGE.md).

use std::fmt::Write as _;
use std::time::Duration;

use serde::Serialize;
use tbt_core::{NodeId, NodeStatus, Ternary, Tree};

use crate::ProgressHook;
use crate::questions::describe;
use crate::report::{Change, Event, Explored};

/// What the root must decide.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Goal {
    /// The root succeeds (a synthesized run).
    #[default]
    Success,
    /// The root fails (a falsifying run).
    Failure,
}

impl Goal {
    pub(super) fn value(self) -> Ternary {
        match self {
            Goal::Success => Ternary::Success,
            Goal::Failure => Ternary::Failure,
        }
    }
}

impl std::fmt::Display for Goal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Goal::Success => "success",
            Goal::Failure => "failure",
        })
    }
}

/// How a synthesis runs.
#[derive(Clone, Debug, Default)]
pub struct SynthOptions {
    /// What the root must decide.
    pub goal: Goal,
    /// The most product states to store (`None`: no limit); past it the
    /// search stops with [`Error::Limit`](crate::Error::Limit).
    pub max_states: Option<usize>,
    /// The longest the search may run; past it, [`Error::Limit`](crate::Error::Limit).
    pub time_limit: Option<Duration>,
    /// Called with the number of product states stored so far (every few
    /// thousand states, and at the end), as [`crate::Options::progress`].
    pub progress: Option<ProgressHook>,
}

/// `yes` (a run, [`Synthesis::run`]) or `no` (a proof: the product was
/// explored completely). A limit hit is neither: it is [`Error::Limit`](crate::Error::Limit).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SynthAnswer {
    /// A run of the world reaches the goal.
    Yes,
    /// No run of the world reaches the goal (the product was exhausted).
    No,
}

impl std::fmt::Display for SynthAnswer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SynthAnswer::Yes => "yes",
            SynthAnswer::No => "no",
        })
    }
}

/// A run of the world on which the root decides the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthRun<S> {
    /// Every observation of the run: the arrival time and the state, the
    /// initial state first at `0.0`; `steps.len() - 1` transitions.
    pub steps: Vec<(f64, S)>,
    /// The total duration (the last arrival time).
    pub duration: f64,
    /// The node decisions on the tree, read from the monitor's replay of the
    /// run: at each observation, in the order of the cascade, which node
    /// started, decided or was halted. The root's decision is the last entry.
    pub decisions: Vec<Event>,
    /// Every node's status after the last observation, in pre-order (from
    /// the same replay).
    pub statuses: Vec<NodeStatus>,
}

/// What a synthesis found.
#[derive(Clone, Debug, PartialEq)]
pub struct Synthesis<S> {
    /// The goal searched for.
    pub goal: Goal,
    /// Yes (with [`Synthesis::run`]) or no (a proof).
    pub answer: SynthAnswer,
    /// The shortest run, exactly when the answer is yes.
    pub run: Option<SynthRun<S>>,
    /// Product states stored, and the time taken.
    pub explored: Explored,
}

/// One entry of the `run` array of the JSON object.
#[derive(Serialize)]
struct JsonStep {
    t: f64,
    state: serde_json::Value,
}

impl<S> Synthesis<S> {
    /// The number of transitions of the run (`None` for a "no").
    pub fn transitions(&self) -> Option<usize> {
        self.run.as_ref().map(|r| r.steps.len().saturating_sub(1))
    }

    /// The one-line JSON object of INTERCHANGE.md (`tbt synth --json`), each
    /// state written by `state` (a [`crate::JsonWorld`]'s state is its index).
    /// `"steps"` is the number of transitions.
    pub fn to_json_with(&self, state: impl Fn(&S) -> serde_json::Value) -> String {
        let run = self
            .run
            .as_ref()
            .map(|r| r.steps.iter().map(|(t, s)| JsonStep { t: *t, state: state(s) }).collect::<Vec<_>>());
        let value = serde_json::json!({
            "answer": self.answer,
            "goal": self.goal,
            "duration": self.run.as_ref().map(|r| r.duration),
            "steps": self.transitions(),
            "run": run,
            "explored": self.explored,
        });
        value.to_string()
    }

    /// The answer for people: the goal and the answer, then the run as a
    /// timeline (each observation with its state, written by `state`, and
    /// the node decisions there).
    pub fn text(&self, tree: &Tree, state: impl Fn(&S) -> String) -> String {
        let mut out = String::new();
        let _ = write!(out, "goal {}: {}", self.goal, self.answer);
        if let Some(r) = &self.run {
            let _ = write!(out, ", in {} time units and {} steps", r.duration, r.steps.len().saturating_sub(1));
        } else {
            out.push_str(" (no run of the world reaches it: every product state was explored)");
        }
        let _ = writeln!(out, "\nexplored {} product states in {:.3} s", self.explored.states, self.explored.seconds);
        if let Some(r) = &self.run {
            for (k, (t, s)) in r.steps.iter().enumerate() {
                let _ = writeln!(out, "  #{k} t = {t}: {}", state(s));
                for e in r.decisions.iter().filter(|e| e.position == k && !e.during_finish) {
                    let _ = writeln!(out, "      {}", event_text(tree, e));
                }
            }
        }
        out
    }
}

impl Synthesis<usize> {
    /// [`Synthesis::to_json_with`] for a world whose states are indices.
    pub fn to_json(&self) -> String {
        self.to_json_with(|s| serde_json::Value::from(*s))
    }
}

/// A node by its label, else its number and kind.
fn node_name(tree: &Tree, id: NodeId) -> String {
    match tree.node(id).label() {
        Some(l) => format!("{l} (node {})", id.0),
        None => format!("node {} `{}`", id.0, describe(tree, id)),
    }
}

fn event_text(tree: &Tree, e: &Event) -> String {
    let what = match e.change {
        Change::Started => "starts",
        Change::Decided(Ternary::Success) => "succeeds",
        Change::Decided(Ternary::Failure) => "fails",
        Change::Decided(Ternary::Running) => "runs",
        Change::Halted => "is halted",
    };
    format!("{} {what}", node_name(tree, e.node))
}
