//! The answers of a check, as data: serialized to the JSON object of
//! INTERCHANGE.md's `tbt check` section, and printed for people by
//! [`Report`]'s `Display`.

use std::collections::BTreeMap;
use std::fmt;

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};
use tbt_core::{NodeId, Ternary};

/// `yes`, `no` or `unknown`: the answer to a question of a check (the
/// `"answer"` of the JSON object). Not to be confused with the monitor's
/// [`tbt_core::Verdict`], a tree's value on one trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Answer {
    /// Proved reachable, with a witness.
    Yes,
    /// Proved unreachable (the exhaustive exploration of the automata).
    No,
    /// Neither: a leaf outside the automata fragment, or a limit was hit.
    Unknown,
}

impl fmt::Display for Answer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Answer::Yes => "yes",
            Answer::No => "no",
            Answer::Unknown => "unknown",
        })
    }
}

/// One observation of a witness.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Observation {
    /// The time stamp, in the spec's time unit.
    pub t: f64,
    /// The value of every proposition of the spec, by its declared name.
    pub props: BTreeMap<String, bool>,
}

/// What happened to a node on a witness.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Change {
    /// The node started (or restarted).
    Started,
    /// The node decided.
    Decided(Ternary),
    /// The node was halted by an ancestor's decision.
    Halted,
}

/// One entry of a witness's timeline.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The observation at which it happened.
    pub position: usize,
    /// `true` if it happened in `finish()`.
    pub during_finish: bool,
    /// The node.
    pub node: NodeId,
    /// What happened.
    pub change: Change,
}

/// A concrete run on which the monitor gives the claimed verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Witness {
    /// The trace (INTERCHANGE JSON when serialized).
    pub trace: Vec<Observation>,
    /// The exact time stamps as fractions `(numerator, denominator)` of the
    /// time unit ([`Witness::time_unit`]); empty for witnesses of the bounded
    /// search, whose time stamps are exact grid points.
    pub exact_times: Vec<(i64, i64)>,
    /// The time unit of [`Witness::exact_times`], in the spec's time unit.
    pub time_unit: f64,
    /// Which node started, decided or was halted, when (read from the
    /// monitor's statuses along the trace).
    pub timeline: Vec<Event>,
}

impl Serialize for Witness {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.trace.serialize(s)
    }
}

/// The answer to one question about the root.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RootAnswer {
    /// Yes, no or unknown.
    pub answer: Answer,
    /// The witness, exactly when the answer is yes.
    pub witness: Option<Witness>,
    /// The position where the root decides on the witness.
    pub at: Option<usize>,
    /// Whether it decides only in `finish()`.
    pub during_finish: bool,
}

impl RootAnswer {
    /// A "no".
    pub fn no() -> RootAnswer {
        RootAnswer { answer: Answer::No, witness: None, at: None, during_finish: false }
    }

    /// An "unknown".
    pub fn unknown() -> RootAnswer {
        RootAnswer { answer: Answer::Unknown, witness: None, at: None, during_finish: false }
    }
}

/// What can happen to one node.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct NodeAnswer {
    /// The node, in pre-order.
    pub node: usize,
    /// Its label.
    pub label: Option<String>,
    /// It can start (`null` when unknown: only after a bounded search).
    pub can_start: Option<bool>,
    /// It can succeed.
    pub can_succeed: Option<bool>,
    /// It can fail.
    pub can_fail: Option<bool>,
    /// The node's kind and parameters, for printing (`eventually[0, 30] at_a`).
    #[serde(skip)]
    pub description: String,
}

/// A question about one node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeQuestion {
    /// Can it start?
    Start,
    /// Can it succeed?
    Succeed,
    /// Can it fail?
    Fail,
}

impl NodeQuestion {
    /// The three, in the order of [`NodeAnswer`]'s fields.
    pub const ALL: [NodeQuestion; 3] = [NodeQuestion::Start, NodeQuestion::Succeed, NodeQuestion::Fail];

    /// The verb: `start`, `succeed` or `fail`.
    pub fn verb(self) -> &'static str {
        match self {
            NodeQuestion::Start => "start",
            NodeQuestion::Succeed => "succeed",
            NodeQuestion::Fail => "fail",
        }
    }
}

/// A run on which a node starts, succeeds or fails: the witness of a "yes"
/// to a node question ([`crate::Options::node_witnesses`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NodeWitness {
    /// The node, in pre-order.
    pub node: usize,
    /// What it does on the run.
    pub question: NodeQuestion,
    /// The run; the node does it at its last observation.
    pub witness: Witness,
    /// The position of that observation.
    pub at: usize,
    /// Whether it happens only in `finish()`.
    pub during_finish: bool,
}

/// The size and duration of the search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Explored {
    /// Symbolic states stored (zone graph), or monitor steps (bounded search).
    pub states: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// The memory the stored states take (zones, discrete parts, parent
    /// links), in bytes; not part of the JSON contract.
    #[serde(skip)]
    pub bytes: usize,
}

/// Whether the network can get stuck (no transition now or after any delay)
/// before the end of the trace; not part of the JSON contract.
#[derive(Clone, Debug, PartialEq)]
pub enum Deadlock {
    /// Not asked ([`crate::Options::deadlock`] is off).
    NotChecked,
    /// Asked but not known, and why (a limit was hit, or the tree is outside
    /// the automata fragment).
    Unknown(String),
    /// No reachable state is stuck.
    Free,
    /// A stuck state is reached by this run of observations (the run up to
    /// the last observation before the stuck state).
    Found(Vec<Observation>),
}

/// Everything a check answers.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The spec's name.
    pub spec: String,
    /// Can the root succeed (`E<> success`)?
    pub succeed: RootAnswer,
    /// Can the root fail (`E<> failure`)? `A[] not failure` holds exactly when
    /// this is "no", and the witness is then its counterexample.
    pub fail: RootAnswer,
    /// Per node, in pre-order.
    pub nodes: Vec<NodeAnswer>,
    /// How much was searched.
    pub explored: Explored,
    /// Why some answer is unknown.
    pub reason: Option<String>,
    /// Deadlock freedom of the network with its free environment.
    pub deadlock: Deadlock,
    /// `true` if the answers come from the zone graph (proofs); `false` if from
    /// a bounded search with the monitor.
    pub exhaustive: bool,
    /// With [`crate::Options::node_witnesses`], a witness for every node
    /// question answered "yes" by the zone graph, by node then question; not
    /// part of the JSON contract (INTERCHANGE.md's node objects carry the
    /// three answers only). Every witness is confirmed by the monitor; a
    /// node below a Retry or Repeat whose decision is answered by a restart
    /// at the same observation shows no decision in the monitor's statuses,
    /// and such a witness is left out (the answer stays "yes").
    pub node_witnesses: Vec<NodeWitness>,
}

impl Report {
    /// `A[] not failure`: yes if the root can never fail, no (with the failure
    /// witness as counterexample) if it can.
    pub fn never_fails(&self) -> Answer {
        match self.fail.answer {
            Answer::Yes => Answer::No,
            Answer::No => Answer::Yes,
            Answer::Unknown => Answer::Unknown,
        }
    }

    /// The nodes that can never start, succeed or fail (proved), with what
    /// they cannot do.
    pub fn dead_nodes(&self) -> Vec<(&NodeAnswer, Vec<&'static str>)> {
        self.nodes
            .iter()
            .filter_map(|n| {
                let mut never = vec![];
                if n.can_start == Some(false) {
                    never.push("start");
                } else {
                    if n.can_succeed == Some(false) {
                        never.push("succeed");
                    }
                    if n.can_fail == Some(false) {
                        never.push("fail");
                    }
                }
                (!never.is_empty()).then_some((n, never))
            })
            .collect()
    }

    /// The report as the one-line JSON object of INTERCHANGE.md.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

impl Serialize for Report {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("spec", &self.spec)?;
        m.serialize_entry("succeed", &self.succeed)?;
        m.serialize_entry("fail", &self.fail)?;
        m.serialize_entry("nodes", &self.nodes)?;
        m.serialize_entry("explored", &self.explored)?;
        if let Some(r) = &self.reason {
            m.serialize_entry("reason", r)?;
        }
        m.end()
    }
}

fn name(nodes: &[NodeAnswer], id: NodeId) -> String {
    match nodes.get(id.index()) {
        Some(NodeAnswer { label: Some(l), .. }) => format!("{l} (node {})", id.0),
        Some(n) => format!("node {} `{}`", id.0, n.description),
        None => format!("node {}", id.0),
    }
}

fn write_witness(f: &mut fmt::Formatter<'_>, nodes: &[NodeAnswer], w: &Witness) -> fmt::Result {
    for (k, o) in w.trace.iter().enumerate() {
        let on: Vec<&str> = o.props.iter().filter(|(_, v)| **v).map(|(n, _)| n.as_str()).collect();
        let exact = match w.exact_times.get(k) {
            Some(&(n, d)) if d != 1 => format!(" (= {n}/{d} × {})", w.time_unit),
            _ => String::new(),
        };
        writeln!(
            f,
            "    #{k} t = {}{exact}: {}",
            o.t,
            if on.is_empty() { "every proposition false".to_string() } else { format!("true: {}", on.join(", ")) }
        )?;
        for e in w.timeline.iter().filter(|e| e.position == k && !e.during_finish) {
            writeln!(f, "        {}", describe(nodes, e))?;
        }
    }
    let closing: Vec<&Event> = w.timeline.iter().filter(|e| e.during_finish).collect();
    if !closing.is_empty() {
        writeln!(f, "    finish():")?;
        for e in closing {
            writeln!(f, "        {}", describe(nodes, e))?;
        }
    }
    Ok(())
}

fn describe(nodes: &[NodeAnswer], e: &Event) -> String {
    let what = match e.change {
        Change::Started => "starts".to_string(),
        Change::Decided(Ternary::Success) => "succeeds".to_string(),
        Change::Decided(Ternary::Failure) => "fails".to_string(),
        Change::Decided(Ternary::Running) => "runs".to_string(),
        Change::Halted => "is halted".to_string(),
    };
    format!("{} {what}", name(nodes, e.node))
}

fn write_answer(f: &mut fmt::Formatter<'_>, question: &str, a: &RootAnswer, nodes: &[NodeAnswer]) -> fmt::Result {
    write!(f, "{question}: {}", a.answer)?;
    if let (Answer::Yes, Some(at)) = (a.answer, a.at) {
        write!(f, ", decided at observation #{at}{}", if a.during_finish { " in finish()" } else { "" })?;
    }
    writeln!(f)?;
    if let Some(w) = &a.witness {
        writeln!(f, "  witness ({} observations):", w.trace.len())?;
        write_witness(f, nodes, w)?;
    }
    Ok(())
}

impl Report {
    /// The nodes for which some question is open (`None`), with the
    /// questions.
    pub fn open_nodes(&self) -> Vec<(&NodeAnswer, Vec<&'static str>)> {
        self.nodes
            .iter()
            .filter_map(|n| {
                let open: Vec<&'static str> =
                    [("start", n.can_start), ("succeed", n.can_succeed), ("fail", n.can_fail)]
                        .into_iter()
                        .filter(|(_, known)| known.is_none())
                        .map(|(q, _)| q)
                        .collect();
                (!open.is_empty()).then_some((n, open))
            })
            .collect()
    }

    /// The dead nodes that are proved, then the nodes whose questions are
    /// open: "none" only when every question about every node is answered.
    fn write_dead_nodes(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let dead = self.dead_nodes();
        let open = self.open_nodes();
        match (dead.is_empty(), open.is_empty()) {
            (true, true) => return writeln!(f, "dead nodes: none"),
            (false, true) => writeln!(f, "dead nodes:")?,
            (_, false) => writeln!(
                f,
                "dead nodes: unknown for {} of {} nodes ({}){}",
                open.len(),
                self.nodes.len(),
                self.reason.as_deref().unwrap_or("not every question was answered"),
                if dead.is_empty() { "" } else { "; proved dead:" }
            )?,
        }
        for (n, never) in dead {
            writeln!(f, "  {} can never {}", name(&self.nodes, NodeId(n.node as u32)), never.join(" or "))?;
        }
        for (n, questions) in open {
            writeln!(
                f,
                "  {}: unknown whether it can {}",
                name(&self.nodes, NodeId(n.node as u32)),
                questions.join(", ")
            )?;
        }
        Ok(())
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "spec {}: {} ({} {} in {:.3} s)",
            self.spec,
            if self.exhaustive { "zone-graph exploration" } else { "bounded search with the monitor" },
            self.explored.states,
            if self.exhaustive { "symbolic states" } else { "monitor steps" },
            self.explored.seconds
        )?;
        write_answer(f, "can succeed", &self.succeed, &self.nodes)?;
        write_answer(f, "can fail", &self.fail, &self.nodes)?;
        writeln!(
            f,
            "never fails (A[] not failure): {}{}",
            self.never_fails(),
            if self.never_fails() == Answer::No { " (counterexample: the failure witness above)" } else { "" }
        )?;
        match &self.deadlock {
            Deadlock::NotChecked => {
                writeln!(f, "deadlock freedom: unknown (not checked: it needs an exact test on every state)")?
            }
            Deadlock::Unknown(why) => writeln!(f, "deadlock freedom: unknown ({why})")?,
            Deadlock::Free => writeln!(f, "deadlock freedom: yes")?,
            Deadlock::Found(run) => writeln!(f, "deadlock freedom: no (stuck after {} observations)", run.len())?,
        }
        self.write_dead_nodes(f)?;
        for w in &self.node_witnesses {
            writeln!(
                f,
                "{} can {}: yes, at observation #{}{}",
                name(&self.nodes, NodeId(w.node as u32)),
                w.question.verb(),
                w.at,
                if w.during_finish { " in finish()" } else { "" }
            )?;
            writeln!(f, "  witness ({} observations):", w.witness.trace.len())?;
            write_witness(f, &self.nodes, &w.witness)?;
        }
        if let Some(r) = &self.reason {
            writeln!(f, "unknown because: {r}")?;
        }
        Ok(())
    }
}
