//! Simulation of a network over a concrete trace.
//!
//! The simulator plays the environment itself: for every observation it sets
//! the proposition variables, broadcasts on [`Interface::observe`], and then
//! runs the network until no process is in a committed location (the
//! hand-over cascade of SEMANTICS.md 4, which takes no time). It insists on
//! determinism: if two transitions are enabled at once, or none while a process
//! is committed, it reports an error instead of choosing.
//!
//! [`Simulator::finish`] ends the trace as the environment of
//! [`super::add_trace_environment_with_finish`] does: it sets
//! [`Interface::finished`] and broadcasts [`Interface::close`] at the time of
//! the last observation, then runs the network to rest again.
//!
//! Clocks are real-valued: a clock holds the time stamp of its last reset, and
//! a constraint `x <= n` is decided on the exact value of `t - t_reset` against
//! the bound `n` stands for (with [`crate::time::cmp_diff`]). In the network of
//! [`Simulator::for_tree`], `n` is the rank of a time bound of the tree and
//! stands for that very bound (see [`super::units`]), so the simulation compares
//! with the bounds the monitor uses, exactly, for any finite bounds and time
//! stamps: decimal time stamps and bounds such as `0.1` and `0.5` need no
//! common time unit. In a network given to [`Simulator::new`], `n` stands for
//! `n · time_unit`.

use std::sync::Arc;

use super::builder::build_ranked;
use super::events::{EdgeEvent, EdgeEvents};
use super::model::*;
use super::{AutomataError, SimulationError, TraceProblem};
use crate::props::{BuildError, Props};
use crate::status::{NodeStatus, Run, Snapshot, Verdict};
use crate::ternary::Ternary;
use crate::time::cmp_diff;
use crate::trace::check_time;
use crate::tree::{NodeId, Tree};
use crate::typed;

/// The most transitions one observation may cause (a guard against networks
/// that do not come to rest).
pub const MAX_CASCADE: usize = 1_000_000;

/// A network being run over a trace, one observation at a time.
#[derive(Clone, Debug)]
pub struct Simulator {
    nta: Nta,
    locations: Vec<LocationId>,
    values: Vec<i64>,
    resets: Vec<f64>,
    last: Option<f64>,
    /// The bound every clock constant stands for, when the constants are
    /// ranks ([`Simulator::for_tree`]); else a constant `n` is `n · time_unit`.
    constants: Option<Vec<f64>>,
    next: usize,
    verdict: Verdict,
    finished: bool,
    /// The tree, the events of every edge and the node statuses they give,
    /// for a network built by [`Simulator::for_tree`].
    statuses: Option<Statuses>,
}

/// Node statuses kept beside a run: the automata's locations tell which nodes
/// run; start and decision positions are recorded from the edges taken.
#[derive(Clone, Debug)]
struct Statuses {
    tree: Arc<Tree>,
    events: Arc<EdgeEvents>,
    nodes: Vec<NodeStatus>,
}

impl Statuses {
    fn apply(&mut self, e: EdgeEvent, k: usize) -> Result<(), AutomataError> {
        match e {
            EdgeEvent::Start(id) => {
                let end = self.tree.node(id).subtree_end().index();
                typed::start(&mut self.nodes, id.index(), end, k);
            }
            EdgeEvent::Decide(id, value) => {
                let end = self.tree.node(id).subtree_end().index();
                if !typed::decide(&mut self.nodes, id.index(), end, value, k) {
                    return Err(AutomataError::Simulation(SimulationError::DecidesIdle { position: k, node: id }));
                }
            }
        }
        Ok(())
    }
}

#[derive(Clone, Debug)]
struct Move {
    /// `(process, edge index)` in the order their updates apply.
    parts: Vec<(usize, usize)>,
}

impl Simulator {
    /// A simulator of `nta` in its initial state. The environment template, if
    /// any, is not run: the simulator plays the environment.
    pub fn new(nta: Nta) -> Result<Simulator, AutomataError> {
        nta.validate().map_err(|e| AutomataError::Simulation(e.into()))?;
        let locations = nta.templates.iter().map(|t| t.initial).collect();
        let values = nta
            .vars
            .iter()
            .map(|v| match v.kind {
                VarKind::Int { init, .. } => init,
                VarKind::Bool { init } => i64::from(init),
            })
            .collect();
        Ok(Simulator {
            resets: vec![0.0; nta.clocks.len()],
            nta,
            locations,
            values,
            last: None,
            constants: None,
            next: 0,
            verdict: Verdict::RUNNING,
            finished: false,
            statuses: None,
        })
    }

    /// A simulator of the network of `tree` that also reports node statuses
    /// ([`Simulator::statuses`]).
    ///
    /// The network's clock constants are the ranks of the tree's time bounds,
    /// not ticks of a time unit ([`Simulator::time_constants`] tells the bound
    /// of each rank): the simulation is exact for any finite bounds and time
    /// stamps, while a network for a model checker ([`super::build`]) needs a
    /// time unit in which every bound is a number of ticks its integers hold.
    pub fn for_tree(tree: &Tree) -> Result<Simulator, AutomataError> {
        let (nta, events, constants) = build_ranked(tree)?;
        let mut sim = Simulator::new(nta)?;
        sim.constants = Some(constants);
        sim.statuses = Some(Statuses {
            tree: Arc::new(tree.clone()),
            events: Arc::new(events),
            nodes: vec![NodeStatus::Idle; tree.len()],
        });
        Ok(sim)
    }

    /// The network. For a simulator made by [`Simulator::for_tree`], its
    /// clock constants are ranks ([`Simulator::time_constants`]).
    pub fn nta(&self) -> &Nta {
        &self.nta
    }

    /// The time bound that every clock constant of the network stands for,
    /// indexed by the constant, for a simulator made by
    /// [`Simulator::for_tree`] (sorted, distinct, `0.0` first); `None` when
    /// the constants are ticks of [`Nta::time_unit`].
    pub fn time_constants(&self) -> Option<&[f64]> {
        self.constants.as_deref()
    }

    /// The current location of the process of template `t`.
    ///
    /// # Panics
    /// If `t` is not a template of the network.
    pub fn location(&self, t: TemplateId) -> LocationId {
        self.locations[t.index()]
    }

    /// The root's verdict now: decided once the root template is in its success
    /// or failure location.
    pub fn verdict(&self) -> Verdict {
        self.verdict
    }

    /// Every node's status, in pre-order (as [`crate::Monitor::statuses`]), for a
    /// simulator made by [`Simulator::for_tree`]; `None` otherwise.
    ///
    /// A node runs exactly when a location of its subtree is current in the
    /// template that runs it (and, in a child template of a Parallel, when that
    /// Parallel runs); the simulator checks this after every observation. Start
    /// and decision positions are recorded from the edges taken: the builder
    /// tells which nodes each edge starts and decides, in order.
    pub fn statuses(&self) -> Option<Vec<NodeStatus>> {
        self.statuses.as_ref().map(|s| s.nodes.clone())
    }

    /// The status of `node`, for a simulator made by [`Simulator::for_tree`].
    ///
    /// # Panics
    /// If `node` is not a node of the tree.
    pub fn status(&self, node: NodeId) -> Option<NodeStatus> {
        self.statuses.as_ref().map(|s| s.nodes[node.index()])
    }

    /// `true` after [`Simulator::finish`].
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Number of observations processed.
    pub fn len(&self) -> usize {
        self.next
    }

    /// `true` before the first observation.
    pub fn is_empty(&self) -> bool {
        self.next == 0
    }

    fn clock_cmp(&self, c: ClockConstraint, now: f64) -> bool {
        let bound = match &self.constants {
            Some(constants) => constants[c.bound as usize],
            None => c.bound as f64 * self.nta.time_unit,
        };
        c.op.holds(cmp_diff(now, self.resets[c.clock.index()], bound))
    }

    fn holds(&self, g: &Guard, now: f64) -> bool {
        g.iter().all(|c| match *c {
            Constraint::Clock(cc) => self.clock_cmp(cc, now),
            Constraint::Int { var, op, rhs } => {
                let r = match rhs {
                    IntTerm::Const(z) => z,
                    IntTerm::Var(v) => self.values[v.index()],
                };
                op.holds(self.values[var.index()].cmp(&r))
            }
            Constraint::Bool { var, value } => (self.values[var.index()] != 0) == value,
        })
    }

    fn runs(&self, p: usize) -> bool {
        Some(TemplateId(p as u32)) != self.nta.interface.environment
    }

    /// The enabled edges of process `p` with synchronisation `sync`.
    fn enabled(&self, p: usize, sync: Option<Sync>, now: f64) -> Vec<usize> {
        let t = &self.nta.templates[p];
        t.edges
            .iter()
            .enumerate()
            .filter(|(_, e)| e.source == self.locations[p] && e.sync == sync && self.holds(&e.guard, now))
            .map(|(i, _)| i)
            .collect()
    }

    fn apply(&mut self, m: &Move, now: f64, k: usize) -> Result<(), AutomataError> {
        for &(p, e) in &m.parts {
            if let Some(statuses) = self.statuses.as_mut() {
                let events = Arc::clone(&statuses.events);
                for &ev in events.get(p).map_or(&[][..], |t| &t[e]) {
                    statuses.apply(ev, k)?;
                }
            }
            let edge = &self.nta.templates[p].edges[e];
            for u in &edge.updates {
                match *u {
                    Update::ResetClock(c) => self.resets[c.index()] = now,
                    Update::Bool { var, value } => self.values[var.index()] = i64::from(value),
                    Update::Int { var, op, value } => {
                        let cur = self.values[var.index()];
                        let new = match op {
                            AssignOp::Set => Some(value),
                            AssignOp::Add => cur.checked_add(value),
                            AssignOp::Sub => cur.checked_sub(value),
                        };
                        let VarKind::Int { min, max, .. } = self.nta.vars[var.index()].kind else {
                            unreachable!("validated");
                        };
                        match new {
                            Some(n) if (min..=max).contains(&n) => self.values[var.index()] = n,
                            _ => {
                                let var = self.nta.vars[var.index()].name.clone();
                                return Err(AutomataError::Simulation(SimulationError::OutOfRange { var, min, max }));
                            }
                        }
                    }
                }
            }
            self.locations[p] = edge.target;
        }
        Ok(())
    }

    /// Every transition enabled while some process is committed.
    fn committed_moves(&self, now: f64) -> Vec<Move> {
        let n = self.nta.templates.len();
        let committed: Vec<bool> = (0..n)
            .map(|p| self.runs(p) && self.nta.templates[p].location(self.locations[p]).kind == LocationKind::Committed)
            .collect();
        let mut out = Vec::new();
        for p in (0..n).filter(|&p| self.runs(p)) {
            let t = &self.nta.templates[p];
            for (i, e) in t.edges.iter().enumerate() {
                if e.source != self.locations[p] || !self.holds(&e.guard, now) {
                    continue;
                }
                match e.sync {
                    None if committed[p] => out.push(Move { parts: vec![(p, i)] }),
                    None => {}
                    Some(Sync { channel, dir: SyncDir::Send }) => {
                        let recv = Some(Sync::receive(channel));
                        match self.nta.channels[channel.index()].kind {
                            ChannelKind::Binary => {
                                for q in (0..n).filter(|&q| q != p && self.runs(q)) {
                                    for j in self.enabled(q, recv, now) {
                                        if committed[p] || committed[q] {
                                            out.push(Move { parts: vec![(p, i), (q, j)] });
                                        }
                                    }
                                }
                            }
                            ChannelKind::Broadcast => {
                                let mut parts = vec![(p, i)];
                                let mut any = committed[p];
                                for q in (0..n).filter(|&q| q != p && self.runs(q)) {
                                    let enabled_edges = self.enabled(q, recv, now);
                                    if let Some(&j) = enabled_edges.first() {
                                        // Several enabled receivers in one process:
                                        // reported as a choice by the caller.
                                        if enabled_edges.len() > 1 {
                                            out.push(Move { parts: vec![(q, enabled_edges[1])] });
                                        }
                                        any |= committed[q];
                                        parts.push((q, j));
                                    }
                                }
                                if any {
                                    out.push(Move { parts });
                                }
                            }
                        }
                    }
                    Some(Sync { dir: SyncDir::Receive, .. }) => {}
                }
            }
        }
        out
    }

    /// Observes the valuation `valuation` (in the order of
    /// [`Interface::props`]; missing entries read `false`) at time `t`, runs
    /// the network to rest and returns the root's verdict.
    ///
    /// A time stamp that is not finite or not greater than the previous one,
    /// or any observation after [`Simulator::finish`], is refused, and the
    /// simulator is left as it was.
    pub fn step(&mut self, t: f64, valuation: &[bool]) -> Result<Verdict, AutomataError> {
        let k = self.next;
        if self.finished {
            return Err(AutomataError::Trace { position: k, problem: TraceProblem::AfterFinish });
        }
        check_time(k, t, self.last)
            .map_err(|e| AutomataError::Trace { position: k, problem: TraceProblem::Time(e) })?;
        if self.last.is_none() {
            self.resets.iter_mut().for_each(|r| *r = t);
        }
        self.last = Some(t);
        self.next += 1;
        for (i, &v) in self.nta.interface.props.clone().iter().enumerate() {
            self.values[v.index()] = i64::from(valuation.get(i).copied().unwrap_or(false));
        }
        // The environment's broadcast: every process that can receive does.
        self.broadcast(self.nta.interface.observe, t, k)?;
        self.settle(t, k)?;
        Ok(self.verdict)
    }

    /// Ends the trace (SEMANTICS.md 4.2): sets [`Interface::finished`],
    /// broadcasts [`Interface::close`] at the time of the last observation,
    /// runs the network to rest and returns the root's verdict, which is then
    /// decided at the last position. Idempotent; on an empty trace it changes
    /// nothing (the root never started).
    pub fn finish(&mut self) -> Result<Verdict, AutomataError> {
        if self.finished {
            return Ok(self.verdict);
        }
        self.finished = true;
        let Some(t) = self.last else { return Ok(self.verdict) };
        let n = self.next - 1;
        self.values[self.nta.interface.finished.index()] = 1;
        self.broadcast(self.nta.interface.close, t, n)?;
        self.settle(t, n)?;
        if !self.verdict.is_decided() {
            let i = &self.nta.interface;
            let template = self.nta.template(i.root);
            return Err(AutomataError::Simulation(SimulationError::Undecided {
                template: template.name.clone(),
                location: template.location(self.locations[i.root.index()]).name.clone(),
            }));
        }
        Ok(self.verdict)
    }

    /// The environment's broadcast on `channel` at time `now`, position `k`.
    fn broadcast(&mut self, channel: ChannelId, now: f64, k: usize) -> Result<(), AutomataError> {
        let recv = Some(Sync::receive(channel));
        let mut parts = Vec::new();
        for p in (0..self.nta.templates.len()).filter(|&p| self.runs(p)) {
            let enabled_edges = self.enabled(p, recv, now);
            if enabled_edges.len() > 1 {
                return Err(self.choice(p));
            }
            if let Some(&e) = enabled_edges.first() {
                parts.push((p, e));
            }
        }
        self.apply(&Move { parts }, now, k)
    }

    /// Runs the committed cascade at time `now`, position `k`, until no
    /// process is committed; then reads the verdict and checks the statuses.
    fn settle(&mut self, now: f64, k: usize) -> Result<(), AutomataError> {
        let mut steps = 0;
        loop {
            let moves = self.committed_moves(now);
            let stuck = (0..self.nta.templates.len()).find(|&p| {
                self.runs(p) && self.nta.templates[p].location(self.locations[p]).kind == LocationKind::Committed
            });
            match (moves.len(), stuck) {
                (_, None) => break,
                (0, Some(p)) => {
                    let template = &self.nta.templates[p];
                    return Err(AutomataError::Simulation(SimulationError::Stuck {
                        position: k,
                        template: template.name.clone(),
                        location: template.location(self.locations[p]).name.clone(),
                    }));
                }
                (1, _) => self.apply(&moves[0], now, k)?,
                (_, Some(_)) => return Err(self.choice(moves[0].parts[0].0)),
            }
            steps += 1;
            if steps > MAX_CASCADE {
                return Err(AutomataError::Simulation(SimulationError::NoRest { position: k, limit: MAX_CASCADE }));
            }
        }
        if self.verdict.at.is_none() {
            let i = &self.nta.interface;
            let root = self.locations[i.root.index()];
            if root == i.success {
                self.verdict = Verdict { value: Ternary::Success, at: Some(k) };
            } else if root == i.failure {
                self.verdict = Verdict { value: Ternary::Failure, at: Some(k) };
            }
        }
        self.check_statuses(k)
    }

    /// The nodes that run according to the current locations: in every
    /// template, the node of the current location and its ancestors up to the
    /// template's node, provided the Parallel that owns a child template runs.
    fn running_by_location(&self, tree: &Tree) -> Vec<bool> {
        let mut running = vec![false; tree.len()];
        // Child templates come after the template of their Parallel.
        for (p, template) in self.nta.templates.iter().enumerate() {
            let Some(top) = template.node.filter(|_| self.runs(p)) else { continue };
            if tree.node(top).parent().is_some_and(|q| !running[q.index()]) {
                continue;
            }
            let mut cur = template.location(self.locations[p]).node;
            while let Some(x) = cur {
                running[x.index()] = true;
                cur = if x == top { None } else { tree.node(x).parent() };
            }
        }
        running
    }

    /// Checks that the recorded statuses agree with the locations and the
    /// verdict.
    fn check_statuses(&self, k: usize) -> Result<(), AutomataError> {
        let Some(statuses) = &self.statuses else { return Ok(()) };
        let by_location = self.running_by_location(&statuses.tree);
        for (i, s) in statuses.nodes.iter().enumerate() {
            if matches!(s, NodeStatus::Running { .. }) != by_location[i] {
                return Err(AutomataError::Simulation(SimulationError::StatusDisagrees {
                    position: k,
                    node: NodeId(i as u32),
                    status: *s,
                    runs: by_location[i],
                }));
            }
        }
        let root = match statuses.nodes[0] {
            NodeStatus::Done { value, at, .. } => Verdict { value, at: Some(at) },
            _ => Verdict::RUNNING,
        };
        if root != self.verdict {
            return Err(AutomataError::Simulation(SimulationError::RootDisagrees {
                position: k,
                status: root,
                location: self.verdict,
            }));
        }
        Ok(())
    }

    fn choice(&self, p: usize) -> AutomataError {
        let template = &self.nta.templates[p];
        AutomataError::Simulation(SimulationError::Choice {
            position: self.next - 1,
            template: template.name.clone(),
            location: template.location(self.locations[p]).name.clone(),
        })
    }
}

/// Runs the network of `tree` ([`Simulator::for_tree`]) over a whole trace
/// of `(time, &state)`, its propositions computed by `props`, in the one
/// trace shape every engine accepts: the root's verdict after every
/// observation (as `Monitor::step` returns it). Errors: a leaf outside the
/// fragment ([`AutomataError::Unsupported`]), a proposition without a
/// function ([`AutomataError::Build`]), a bad time stamp
/// ([`AutomataError::Trace`], naming the position). See [`simulate_run`] for
/// the statuses and the end of the trace.
pub fn simulate<'a, S: ?Sized + 'a>(
    tree: &Tree,
    props: &Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
) -> Result<Vec<Verdict>, AutomataError> {
    simulate_run(tree, props, trace).map(|r| r.verdicts)
}

/// Runs the network of `tree` ([`Simulator::for_tree`]) over a whole trace,
/// then ends the trace ([`Simulator::finish`]), and reports the [`Run`] every
/// engine reports: the verdict after every observation, the verdict and every
/// node's status after the last one and after the end of the trace. Errors as
/// for [`simulate`].
pub fn simulate_run<'a, S: ?Sized + 'a>(
    tree: &Tree,
    props: &Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
) -> Result<Run, AutomataError> {
    let bound = props.bind(tree.props()).map_err(BuildError::from)?;
    let mut sim = Simulator::for_tree(tree)?;
    let mut valuation = vec![false; tree.props().len()];
    let mut verdicts = Vec::new();
    for (t, state) in trace {
        bound.eval(state, &mut valuation);
        verdicts.push(sim.step(t, &valuation)?);
    }
    let statuses = sim.statuses().expect("a simulator made for a tree keeps statuses");
    let last = Snapshot::new(sim.verdict(), statuses);
    let finish = sim.finish()?;
    let finish_statuses = sim.statuses().expect("a simulator made for a tree keeps statuses");
    Ok(Run { verdicts, last, finish: Snapshot::new(finish, finish_statuses) })
}
