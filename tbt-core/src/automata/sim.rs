//! Simulation of a network over a concrete trace.
//!
//! The simulator plays the environment itself: for every observation it sets
//! the proposition variables, broadcasts on [`Interface::observe`], and then
//! runs the network until no process is in a committed location (the
//! hand-over cascade of SEMANTICS.md 4, which takes no time). It insists on
//! determinism: if two transitions are enabled at once, or none while a process
//! is committed, it reports an error instead of choosing.
//!
//! Clocks are real-valued: a clock holds the time stamp of its last reset, and
//! a constraint `x <= n` is decided on the exact value of `t - t_reset` against
//! `n · time_unit` (with [`crate::time::cmp_diff`]), so with the exact time unit
//! of [`super::exact_time_unit`] the simulation compares with the very bounds
//! the monitor uses, whatever the time stamps of the trace.

use super::model::*;
use super::{AutomataError, build, exact_time_unit};
use crate::monitor::Verdict;
use crate::ternary::Ternary;
use crate::time::cmp_diff;
use crate::trace::check_time;
use crate::tree::Tree;

/// The most transitions one observation may cause (a guard against networks
/// that do not come to rest).
pub const MAX_CASCADE: usize = 1_000_000;

/// A network being run over a trace, one observation at a time.
#[derive(Clone, Debug)]
pub struct Simulator {
    nta: Nta,
    locs: Vec<LocationId>,
    vals: Vec<i64>,
    resets: Vec<f64>,
    last: Option<f64>,
    next: usize,
    verdict: Verdict,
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
        nta.validate().map_err(AutomataError::Simulation)?;
        let locs = nta.templates.iter().map(|t| t.initial).collect();
        let vals = nta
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
            locs,
            vals,
            last: None,
            next: 0,
            verdict: Verdict::RUNNING,
        })
    }

    /// The network.
    pub fn nta(&self) -> &Nta {
        &self.nta
    }

    /// The current location of the process of template `t`.
    ///
    /// # Panics
    /// If `t` is not a template of the network.
    pub fn location(&self, t: TemplateId) -> LocationId {
        self.locs[t.index()]
    }

    /// The root's verdict now: decided once the root template is in its success
    /// or failure location.
    pub fn verdict(&self) -> Verdict {
        self.verdict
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
        let bound = c.bound as f64 * self.nta.time_unit;
        c.op.holds(cmp_diff(now, self.resets[c.clock.index()], bound))
    }

    fn holds(&self, g: &Guard, now: f64) -> bool {
        g.0.iter().all(|c| match *c {
            Constraint::Clock(cc) => self.clock_cmp(cc, now),
            Constraint::Int { var, op, rhs } => {
                let r = match rhs {
                    IntTerm::Const(z) => z,
                    IntTerm::Var(v) => self.vals[v.index()],
                };
                op.holds(self.vals[var.index()].cmp(&r))
            }
            Constraint::Bool { var, value } => (self.vals[var.index()] != 0) == value,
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
            .filter(|(_, e)| e.source == self.locs[p] && e.sync == sync && self.holds(&e.guard, now))
            .map(|(i, _)| i)
            .collect()
    }

    fn apply(&mut self, m: &Move, now: f64) -> Result<(), AutomataError> {
        for &(p, e) in &m.parts {
            let edge = &self.nta.templates[p].edges[e];
            for u in &edge.updates {
                match *u {
                    Update::ResetClock(c) => self.resets[c.index()] = now,
                    Update::Bool { var, value } => self.vals[var.index()] = i64::from(value),
                    Update::Int { var, op, value } => {
                        let cur = self.vals[var.index()];
                        let new = match op {
                            AssignOp::Set => Some(value),
                            AssignOp::Add => cur.checked_add(value),
                            AssignOp::Sub => cur.checked_sub(value),
                        };
                        let VarKind::Int { min, max, .. } = self.nta.vars[var.index()].kind else {
                            unreachable!("validated");
                        };
                        match new {
                            Some(n) if (min..=max).contains(&n) => self.vals[var.index()] = n,
                            _ => {
                                return Err(AutomataError::Simulation(format!(
                                    "`{}` leaves its range [{min}, {max}]",
                                    self.nta.vars[var.index()].name
                                )));
                            }
                        }
                    }
                }
            }
            self.locs[p] = edge.target;
        }
        Ok(())
    }

    /// Every transition enabled while some process is committed.
    fn committed_moves(&self, now: f64) -> Vec<Move> {
        let n = self.nta.templates.len();
        let committed: Vec<bool> = (0..n)
            .map(|p| self.runs(p) && self.nta.templates[p].location(self.locs[p]).kind == LocationKind::Committed)
            .collect();
        let mut out = Vec::new();
        for p in (0..n).filter(|&p| self.runs(p)) {
            let t = &self.nta.templates[p];
            for (i, e) in t.edges.iter().enumerate() {
                if e.source != self.locs[p] || !self.holds(&e.guard, now) {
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
                                    let en = self.enabled(q, recv, now);
                                    if let Some(&j) = en.first() {
                                        // Several enabled receivers in one process:
                                        // reported as a choice by the caller.
                                        if en.len() > 1 {
                                            out.push(Move { parts: vec![(q, en[1])] });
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
    /// A time stamp that is not finite or not greater than the previous one is
    /// refused, and the simulator is left as it was.
    pub fn step(&mut self, t: f64, valuation: &[bool]) -> Result<Verdict, AutomataError> {
        let k = self.next;
        check_time(k, t, self.last).map_err(|e| AutomataError::Trace { position: k, message: e.to_string() })?;
        if self.last.is_none() {
            self.resets.iter_mut().for_each(|r| *r = t);
        }
        self.last = Some(t);
        self.next += 1;
        for (i, &v) in self.nta.interface.props.clone().iter().enumerate() {
            self.vals[v.index()] = i64::from(valuation.get(i).copied().unwrap_or(false));
        }
        // The environment's broadcast: every process that can receive does.
        let obs = Some(Sync::receive(self.nta.interface.observe));
        let mut parts = Vec::new();
        for p in (0..self.nta.templates.len()).filter(|&p| self.runs(p)) {
            let en = self.enabled(p, obs, t);
            if en.len() > 1 {
                return Err(self.choice(p));
            }
            if let Some(&e) = en.first() {
                parts.push((p, e));
            }
        }
        self.apply(&Move { parts }, t)?;
        let mut steps = 0;
        loop {
            let moves = self.committed_moves(t);
            let stuck = (0..self.nta.templates.len()).find(|&p| {
                self.runs(p) && self.nta.templates[p].location(self.locs[p]).kind == LocationKind::Committed
            });
            match (moves.len(), stuck) {
                (_, None) => break,
                (0, Some(p)) => {
                    let tpl = &self.nta.templates[p];
                    return Err(AutomataError::Simulation(format!(
                        "observation {k}: `{}` is stuck in the committed location `{}`",
                        tpl.name,
                        tpl.location(self.locs[p]).name
                    )));
                }
                (1, _) => self.apply(&moves[0], t)?,
                (_, Some(_)) => return Err(self.choice(moves[0].parts[0].0)),
            }
            steps += 1;
            if steps > MAX_CASCADE {
                return Err(AutomataError::Simulation(format!(
                    "observation {k}: more than {MAX_CASCADE} transitions without coming to rest"
                )));
            }
        }
        if self.verdict.at.is_none() {
            let i = &self.nta.interface;
            let root = self.locs[i.root.index()];
            if root == i.success {
                self.verdict = Verdict { value: Ternary::Success, at: Some(k) };
            } else if root == i.failure {
                self.verdict = Verdict { value: Ternary::Failure, at: Some(k) };
            }
        }
        Ok(self.verdict)
    }

    fn choice(&self, p: usize) -> AutomataError {
        let tpl = &self.nta.templates[p];
        AutomataError::Simulation(format!(
            "observation {}: `{}` has a choice in `{}`: the network is not deterministic",
            self.next - 1,
            tpl.name,
            tpl.location(self.locs[p]).name
        ))
    }
}

/// Runs the network of `tree` (built with [`exact_time_unit`]) over the trace
/// and returns the root's verdict after every prefix, as `Monitor::step` would.
///
/// `valuations[k]` is the valuation of observation `k`, in the order of
/// [`Tree::props`] (missing entries read `false`). A bad time stamp, or a
/// length mismatch, is an [`AutomataError::Trace`] naming its position; a leaf
/// outside the supported fragment is [`AutomataError::Unsupported`].
///
/// `finish()` (SEMANTICS.md 4.2) is not simulated: the automata have no
/// "end of trace" event, so a verdict after `finish` comes from the monitor.
pub fn simulate(tree: &Tree, times: &[f64], valuations: &[Vec<bool>]) -> Result<Vec<Verdict>, AutomataError> {
    if times.len() != valuations.len() {
        return Err(AutomataError::Trace {
            position: times.len().min(valuations.len()),
            message: format!("{} time stamps but {} valuations", times.len(), valuations.len()),
        });
    }
    let nta = build(tree, exact_time_unit(tree)?)?;
    let mut sim = Simulator::new(nta)?;
    times.iter().zip(valuations).map(|(&t, v)| sim.step(t, v)).collect()
}
