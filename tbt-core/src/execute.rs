//! The greedy tree executor (SEMANTICS.md Section 4) over valuations.
//!
//! This layer sits below both engines that run a tree: the online
//! [`Monitor`](crate::Monitor) evaluates leaves with incremental formula
//! engines, [`offline::run`](crate::offline::run) with [`Table`]s computed over
//! the whole trace; the executor runs the tree the same way over either.

use std::sync::Arc;

use crate::engine::Engine;
use crate::status::{NodeStatus, Verdict};
use crate::ternary::Ternary::{self, Failure, Running, Success};
use crate::time::{diff_gt, diff_le};
use crate::trace::{ObservationError, check_time};
use crate::tree::{NodeId, NodeKind, Tree};

/// The value of a leaf formula at every position of a whole trace, with the
/// position where it is decided ([`NEVER`]: only `finish()` decides it).
pub(crate) type Table = Vec<(Ternary, usize)>;

/// The decision position of a value that only `finish()` decides.
pub(crate) const NEVER: usize = usize::MAX;

/// Per-node execution state.
#[derive(Clone, Debug)]
struct NodeState {
    status: NodeStatus,
    /// Sequence/Selector: index of the current child. Retry/Repeat: attempts
    /// finished.
    counter: u64,
    /// Parallel: successes and failures counted.
    succ: usize,
    fail: usize,
    /// Time stamp of the start position (Timeout).
    start_time: f64,
}

/// How a running node is advanced at position `k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// Process observation `k`.
    Process,
    /// `finish()`: decide with `open` false everywhere.
    Close,
}

/// How a leaf is evaluated.
#[derive(Clone, Debug)]
enum Leaf {
    /// Online: an engine compiled once and reset on every start.
    Online(Engine),
    /// Offline: the formula's (value, decision position) at every position
    /// of the whole trace, and the current start.
    Table(Arc<Table>, usize),
}

/// Executes a tree over a trace of valuations (one `bool` per proposition of
/// [`Tree::props`]).
#[derive(Clone, Debug)]
pub(crate) struct Executor {
    tree: Arc<Tree>,
    state: State,
}

/// Everything that changes while running, apart from the tree it runs.
#[derive(Clone, Debug)]
struct State {
    nodes: Vec<NodeState>,
    /// How leaves (Action and Condition nodes) are evaluated.
    leaves: Vec<Option<Leaf>>,
    next: usize,
    last_time: Option<f64>,
    valuation: Vec<bool>,
    verdict: Verdict,
    finished: bool,
}

impl Executor {
    pub(crate) fn new(tree: Arc<Tree>) -> Executor {
        let index = |p: &str| tree.prop_index(p).expect("a tree lists all its propositions");
        let leaves = tree
            .iter()
            .map(|(_, n)| match n.kind() {
                NodeKind::Action(f) | NodeKind::Condition(f) => Some(Leaf::Online(Engine::new(f, &index, true))),
                _ => None,
            })
            .collect();
        Executor::with_leaves(tree, leaves)
    }

    /// An executor whose leaves look their decisions up in tables computed
    /// over the whole trace (one per leaf, `None` for inner nodes).
    pub(crate) fn with_tables(tree: Arc<Tree>, tables: Vec<Option<Arc<Table>>>) -> Executor {
        let leaves = tables.into_iter().map(|t| t.map(|t| Leaf::Table(t, 0))).collect();
        Executor::with_leaves(tree, leaves)
    }

    fn with_leaves(tree: Arc<Tree>, leaves: Vec<Option<Leaf>>) -> Executor {
        let idle = NodeState { status: NodeStatus::Idle, counter: 0, succ: 0, fail: 0, start_time: 0.0 };
        let state = State {
            nodes: vec![idle; tree.len()],
            leaves,
            next: 0,
            last_time: None,
            valuation: vec![false; tree.props().len()],
            verdict: Verdict::RUNNING,
            finished: false,
        };
        Executor { tree, state }
    }

    pub(crate) fn tree(&self) -> &Arc<Tree> {
        &self.tree
    }

    pub(crate) fn verdict(&self) -> Verdict {
        self.state.verdict
    }

    pub(crate) fn status(&self, id: NodeId) -> NodeStatus {
        self.state.nodes[id.index()].status
    }

    pub(crate) fn len(&self) -> usize {
        self.state.next
    }

    pub(crate) fn is_finished(&self) -> bool {
        self.state.finished
    }

    pub(crate) fn last_time(&self) -> Option<f64> {
        self.state.last_time
    }

    /// Checks an observation's time stamp without changing anything.
    pub(crate) fn check(&self, t: f64) -> Result<(), ObservationError> {
        if self.state.finished {
            return Err(ObservationError::Finished { position: self.state.next });
        }
        check_time(self.state.next, t, self.state.last_time)
    }

    /// Observation at time `t` with the given valuation (already checked).
    pub(crate) fn step_checked(&mut self, t: f64, valuation: &[bool]) -> Verdict {
        debug_assert!(self.check(t).is_ok());
        self.state.step(&self.tree, t, valuation)
    }

    /// `finish()` (SEMANTICS.md 4.2).
    pub(crate) fn finish(&mut self) -> Verdict {
        self.state.finish(&self.tree)
    }
}

impl State {
    fn step(&mut self, tree: &Tree, t: f64, valuation: &[bool]) -> Verdict {
        let k = self.next;
        self.next += 1;
        self.last_time = Some(t);
        self.valuation.clear();
        self.valuation.extend_from_slice(valuation);
        let root = NodeId::ROOT;
        let r = match self.nodes[0].status {
            NodeStatus::Idle => self.fresh(tree, root, k, false),
            NodeStatus::Running { .. } => self.run(tree, root, k, Mode::Process),
            _ => None,
        };
        if let Some(v) = r {
            self.verdict = Verdict { value: v, at: Some(k) };
        }
        self.verdict
    }

    fn finish(&mut self, tree: &Tree) -> Verdict {
        if self.finished {
            return self.verdict;
        }
        self.finished = true;
        if self.next == 0 {
            return self.verdict;
        }
        let n = self.next - 1;
        if let NodeStatus::Running { .. } = self.nodes[0].status {
            let v = self.run(tree, NodeId::ROOT, n, Mode::Close).expect("closing decides every node");
            self.verdict = Verdict { value: v, at: Some(n) };
        }
        self.verdict
    }

    fn time(&self) -> f64 {
        self.last_time.expect("a position was observed")
    }

    /// Starts `id` at `k`, lets it process observation `k`, and closes it if
    /// `closing`.
    fn fresh(&mut self, tree: &Tree, id: NodeId, k: usize, closing: bool) -> Option<Ternary> {
        self.start(tree, id, k);
        let r = self.run(tree, id, k, Mode::Process);
        if r.is_none() && closing { self.run(tree, id, k, Mode::Close) } else { r }
    }

    fn start(&mut self, tree: &Tree, id: NodeId, k: usize) {
        let t = self.time();
        let st = &mut self.nodes[id.index()];
        st.status = NodeStatus::Running { since: k };
        st.counter = 0;
        st.succ = 0;
        st.fail = 0;
        st.start_time = t;
        let node = tree.node(id);
        match node.kind() {
            NodeKind::Action(_) | NodeKind::Condition(_) => match self.leaves[id.index()].as_mut() {
                Some(Leaf::Online(engine)) => engine.reset(k),
                Some(Leaf::Table(_, start)) => *start = k,
                None => unreachable!("leaves have evaluators"),
            },
            NodeKind::Sequence | NodeKind::Selector => self.start(tree, node.children()[0], k),
            NodeKind::Parallel { .. } => {
                for &c in node.children() {
                    self.start(tree, c, k);
                }
            }
            NodeKind::Not | NodeKind::Timeout(_) | NodeKind::Retry(_) | NodeKind::Repeat(_) => {
                self.start(tree, node.children()[0], k)
            }
        }
    }

    /// Decides `id` with `v` at `k` and halts its running descendants.
    fn decide(&mut self, tree: &Tree, id: NodeId, v: Ternary, k: usize) -> Option<Ternary> {
        let end = tree.node(id).subtree_end().index();
        let st = &mut self.nodes[id.index()];
        let NodeStatus::Running { since } = st.status else { unreachable!("only running nodes decide") };
        st.status = NodeStatus::Done { value: v, start: since, at: k };
        for d in &mut self.nodes[id.index() + 1..end] {
            if let NodeStatus::Running { since } = d.status {
                d.status = NodeStatus::Halted { start: since, at: k };
            }
        }
        Some(v)
    }

    /// Resets the subtree of `id` to idle (before a fresh attempt).
    fn reset(&mut self, tree: &Tree, id: NodeId) {
        let end = tree.node(id).subtree_end().index();
        for d in &mut self.nodes[id.index()..end] {
            d.status = NodeStatus::Idle;
        }
    }

    /// Advances the running node `id` at position `k`.
    fn run(&mut self, tree: &Tree, id: NodeId, k: usize, mode: Mode) -> Option<Ternary> {
        let closing = mode == Mode::Close;
        let node = tree.node(id);
        match *node.kind() {
            NodeKind::Action(_) | NodeKind::Condition(_) => {
                let value = match self.leaves[id.index()].as_mut().expect("leaves have evaluators") {
                    Leaf::Online(engine) => {
                        match mode {
                            Mode::Process => engine.step(self.last_time.expect("observed"), &self.valuation),
                            Mode::Close => engine.close(),
                        }
                        engine.root_value()
                    }
                    Leaf::Table(table, start) => {
                        let (v, d) = table[*start];
                        if d == k || mode == Mode::Close { v } else { Running }
                    }
                };
                match value {
                    Running => None,
                    v => self.decide(tree, id, v, k),
                }
            }
            NodeKind::Sequence | NodeKind::Selector => {
                let cont = if matches!(node.kind(), NodeKind::Sequence) { Success } else { Failure };
                let children = node.children();
                let mut cur = self.nodes[id.index()].counter as usize;
                let mut r = self.run(tree, children[cur], k, mode);
                loop {
                    match r {
                        None => return None,
                        Some(v) if v == cont && cur + 1 < children.len() => {
                            cur += 1;
                            self.nodes[id.index()].counter = cur as u64;
                            r = self.fresh(tree, children[cur], k, closing);
                        }
                        Some(v) => return self.decide(tree, id, v, k),
                    }
                }
            }
            NodeKind::Parallel { success, failure } => {
                let mut decision = None;
                for &c in node.children() {
                    if !matches!(self.nodes[c.index()].status, NodeStatus::Running { .. }) {
                        continue;
                    }
                    let r = self.run(tree, c, k, mode);
                    if decision.is_some() {
                        continue;
                    }
                    let st = &mut self.nodes[id.index()];
                    match r {
                        Some(Success) => {
                            st.succ += 1;
                            if st.succ >= success {
                                decision = Some(Success);
                            }
                        }
                        Some(Failure) => {
                            st.fail += 1;
                            if st.fail >= failure {
                                decision = Some(Failure);
                            }
                        }
                        _ => {}
                    }
                }
                debug_assert!(!closing || decision.is_some(), "a closed parallel decides");
                match decision {
                    Some(v) => self.decide(tree, id, v, k),
                    None => None,
                }
            }
            NodeKind::Not => {
                let r = self.run(tree, node.children()[0], k, mode)?;
                self.decide(tree, id, !r, k)
            }
            NodeKind::Timeout(b) => {
                let r = self.run(tree, node.children()[0], k, mode);
                let (t, ts) = (self.time(), self.nodes[id.index()].start_time);
                match r {
                    Some(v) if diff_le(t, ts, b) => self.decide(tree, id, v, k),
                    _ if diff_gt(t, ts, b) => self.decide(tree, id, Failure, k),
                    _ => None,
                }
            }
            NodeKind::Retry(n) | NodeKind::Repeat(n) => {
                let again = if matches!(node.kind(), NodeKind::Retry(_)) { Failure } else { Success };
                let child = node.children()[0];
                let mut r = self.run(tree, child, k, mode);
                loop {
                    match r {
                        None => return None,
                        Some(v) if v == again => {
                            let attempt_started_here = matches!(self.nodes[child.index()].status, NodeStatus::Done { start, .. } if start == k);
                            let st = &mut self.nodes[id.index()];
                            st.counter += 1;
                            // A fresh attempt started at `k` sees exactly what
                            // the last one saw, so it decides the same way at
                            // `k`: the remaining attempts need not be run.
                            if st.counter >= n || attempt_started_here {
                                st.counter = n;
                                return self.decide(tree, id, v, k);
                            }
                            self.reset(tree, child);
                            r = self.fresh(tree, child, k, closing);
                        }
                        Some(v) => return self.decide(tree, id, v, k),
                    }
                }
            }
        }
    }
}
