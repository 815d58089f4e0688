//! Bounded search with the monitor: the answer for trees outside the
//! automata fragment, and the independent oracle of the cross-checks.
//!
//! The family of traces searched: the first observation at time 0, every
//! later one on a grid (`grid` time units, by default half a time unit)
//! strictly after the previous one and no later than a horizon, at most
//! `max_observations` observations, every valuation of the tree's
//! propositions at every observation. Each trace is run through
//! [`tbt_core::Monitor`] (prefixes are shared: the search is a depth-first walk
//! over clones of the monitor), and each prefix is also closed with
//! `finish()`. A run on which the root decides is a certain witness; when the
//! family is exhausted without one, that proves nothing about other traces,
//! so the checker answers "unknown" with [`SearchBounds`] as the reason.
//!
//! The horizon is, unless given, a bound on when the root must have decided
//! on any trace whose gaps are at most one time unit past every bound:
//! a leaf's formula horizon plus one unit, sums over Sequence and Selector
//! children, the largest child of a Parallel, a Timeout's bound plus one unit
//! (or its child's, if smaller), `n` times the child for Retry and Repeat.

use std::sync::Arc;

use tbt_core::{Formula, Monitor, NodeId, NodeKind, NodeStatus, Props, Ternary, Tree};

/// The family of traces a bounded search covers.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchBounds {
    /// The grid of time stamps, as a fraction of the time unit (`0.5`: half
    /// a time unit).
    pub grid: f64,
    /// The latest time stamp, in the spec's time unit (`None`: the horizon of
    /// the tree, see the module docs).
    pub horizon: Option<f64>,
    /// The largest gap between two observations, in the spec's time unit
    /// (`None`: up to the horizon).
    pub max_gap: Option<f64>,
    /// The most observations in a trace.
    pub max_observations: usize,
    /// The most monitor steps in all (the search stops there, incomplete).
    pub max_steps: u64,
}

impl Default for SearchBounds {
    fn default() -> SearchBounds {
        SearchBounds { grid: 0.5, horizon: None, max_gap: None, max_observations: 6, max_steps: 2_000_000 }
    }
}

/// A trace on which the monitor decides, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    /// The time stamps.
    pub times: Vec<f64>,
    /// The valuation of each observation, in the order of [`Tree::props`].
    pub valuations: Vec<Vec<bool>>,
    /// The position at which the root decides.
    pub at: usize,
    /// `true` if the root decides only in `finish()`.
    pub during_finish: bool,
}

/// What a bounded search saw.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOutcome {
    /// The shortest trace (fewest observations) found on which the root
    /// succeeds on a prefix, else one on which it succeeds in `finish()`.
    pub succeed: Option<Found>,
    /// The same for failure.
    pub fail: Option<Found>,
    /// Per node (pre-order): seen started, seen succeeding, seen failing.
    pub nodes: Vec<[bool; 3]>,
    /// `true` if every trace of the family was run (no step limit hit, at
    /// most 20 propositions).
    pub complete: bool,
    /// Monitor steps taken.
    pub steps: u64,
    /// The horizon used.
    pub horizon: f64,
}

/// A bound on when the root has decided (see the module docs), in the spec's
/// time unit; `slack` is the one time unit added past every bound.
pub fn tree_horizon(tree: &Tree, slack: f64) -> f64 {
    fn node(tree: &Tree, id: NodeId, slack: f64) -> f64 {
        let n = tree.node(id);
        let kids = || n.children().iter().map(|&c| node(tree, c, slack));
        match n.kind() {
            NodeKind::Action(f) => formula_horizon(f) + slack,
            NodeKind::Condition(_) => 0.0,
            NodeKind::Sequence | NodeKind::Selector => kids().sum(),
            NodeKind::Parallel { .. } => kids().fold(0.0, f64::max),
            NodeKind::Not => kids().sum(),
            NodeKind::Timeout(b) => kids().sum::<f64>().min(b + slack),
            NodeKind::Retry(k) | NodeKind::Repeat(k) => kids().sum::<f64>() * (*k as f64),
        }
    }
    node(tree, NodeId::ROOT, slack)
}

fn formula_horizon(f: &Formula) -> f64 {
    f.horizon()
}

struct Walk<'a> {
    tree: &'a Tree,
    bounds: &'a SearchBounds,
    ticks: u64,
    gap: u64,
    valuations: Vec<Vec<bool>>,
    out: SearchOutcome,
    times: Vec<f64>,
    vals: Vec<Vec<bool>>,
}

fn better(old: &Option<Found>, new: &Found) -> bool {
    match old {
        None => true,
        Some(o) => (new.during_finish, new.times.len()) < (o.during_finish, o.times.len()),
    }
}

impl Walk<'_> {
    fn note(&mut self, statuses: &[NodeStatus]) {
        for (i, s) in statuses.iter().enumerate() {
            let f = &mut self.out.nodes[i];
            match s {
                NodeStatus::Idle => {}
                NodeStatus::Running { .. } | NodeStatus::Halted { .. } => f[0] = true,
                NodeStatus::Done { value, .. } => {
                    f[0] = true;
                    f[1] |= *value == Ternary::Success;
                    f[2] |= *value == Ternary::Failure;
                }
            }
        }
    }

    fn record(&mut self, value: Ternary, at: usize, during_finish: bool) {
        let found = Found { times: self.times.clone(), valuations: self.vals.clone(), at, during_finish };
        let slot = if value == Ternary::Success { &mut self.out.succeed } else { &mut self.out.fail };
        if better(slot, &found) {
            *slot = Some(found);
        }
    }

    /// Walks every extension of the prefix the monitor has seen.
    fn walk(&mut self, monitor: &Monitor<[bool]>) {
        let last = self.times.last().copied();
        let start = match last {
            None => 0,
            Some(t) => (t / self.bounds.grid).round() as u64 + 1,
        };
        let end = if last.is_none() { 0 } else { self.ticks.min(start - 1 + self.gap) };
        for k in start..=end {
            let t = k as f64 * self.bounds.grid;
            for v in 0..self.valuations.len() {
                if self.out.steps >= self.bounds.max_steps {
                    self.out.complete = false;
                    return;
                }
                self.out.steps += 1;
                let mut m = monitor.clone();
                let valuation = self.valuations[v].clone();
                let verdict = match m.step(t, &valuation) {
                    Ok(v) => v,
                    Err(_) => continue,
                };
                self.times.push(t);
                self.vals.push(valuation);
                self.note(&m.statuses());
                if let Some(at) = verdict.at {
                    self.record(verdict.value, at, false);
                } else {
                    let mut closed = m.clone();
                    let fin = closed.finish();
                    self.note(&closed.statuses());
                    if let Some(at) = fin.at {
                        self.record(fin.value, at, true);
                    }
                    if self.times.len() < self.bounds.max_observations {
                        self.walk(&m);
                    }
                }
                self.times.pop();
                self.vals.pop();
            }
        }
    }
}

/// Runs every trace of the family `bounds` through the monitor of `tree`,
/// with the time unit `unit` (in the spec's time unit): time stamps are
/// multiples of `bounds.grid * unit`.
pub fn search(tree: &Tree, unit: f64, bounds: &SearchBounds) -> SearchOutcome {
    let horizon = bounds.horizon.unwrap_or_else(|| tree_horizon(tree, unit));
    let fraction = if bounds.grid > 0.0 && bounds.grid.is_finite() { bounds.grid } else { 0.5 };
    let grid = fraction * if unit > 0.0 && unit.is_finite() { unit } else { 1.0 };
    let ticks = (horizon / grid + 1e-9).floor().max(0.0) as u64;
    let gap = bounds.max_gap.map_or(u64::MAX / 2, |g| (g / grid + 1e-9).floor().max(1.0) as u64);
    let props = tree.props().len();
    let valuations: Vec<Vec<bool>> =
        (0..1u64 << props.min(20)).map(|m| (0..props).map(|i| m >> i & 1 == 1).collect()).collect();
    let bounds = SearchBounds { grid, ..bounds.clone() };
    let mut walk = Walk {
        tree,
        bounds: &bounds,
        ticks,
        gap,
        valuations,
        out: SearchOutcome {
            succeed: None,
            fail: None,
            nodes: vec![[false; 3]; tree.len()],
            complete: true,
            steps: 0,
            horizon,
        },
        times: vec![],
        vals: vec![],
    };
    let monitor: Monitor<[bool]> = match Monitor::new(Arc::new(walk.tree.clone()), Props::indexed(tree.props())) {
        Ok(m) => m,
        Err(_) => return walk.out,
    };
    if bounds.max_observations > 0 {
        walk.walk(&monitor);
    }
    // Past 20 propositions only the valuations of the first 20 are tried.
    walk.out.complete &= props <= 20;
    walk.out
}
