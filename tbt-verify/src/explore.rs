//! Symbolic reachability: a passed/waiting list with zone inclusion.
//!
//! States are explored breadth-first by default ([`Order::BreadthFirst`]): the
//! first time a goal is met, no shorter path (in transitions) reaches it, so
//! witnesses are among the shortest in steps. A successor whose zone is
//! included in a stored zone of the same discrete state is not stored (it can
//! do nothing the stored one cannot). The explorer calls a visitor on every
//! transition it takes, stored or not, which is how the questions see every
//! edge of the zone graph.

use std::collections::VecDeque;
use std::time::Instant;

use crate::network::{Network, Part, Passed, State, Successor};
use crate::{Error, Options, Order, Progress};

/// A stored state and how it was reached.
pub(crate) struct Stored {
    pub state: State,
    /// The stored state it was reached from and the transition taken.
    pub parent: Option<(usize, Vec<Part>)>,
}

/// What the visitor tells the explorer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Control {
    Continue,
    Stop,
}

/// Why an exploration stopped before the end.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Limit {
    States(usize),
    Time(f64),
}

/// The outcome of an exploration.
pub(crate) struct Exploration {
    pub stored: Vec<Stored>,
    pub seconds: f64,
    /// `None` if every reachable state was explored (or the visitor stopped).
    pub limit: Option<Limit>,
    /// `true` if the visitor asked to stop.
    pub stopped: bool,
}

impl Exploration {
    /// The memory the stored states take, in bytes.
    pub fn bytes(&self) -> usize {
        self.stored
            .iter()
            .map(|s| {
                std::mem::size_of::<Stored>()
                    + std::mem::size_of_val(s.state.zone.as_slice())
                    + std::mem::size_of_val(&s.state.discrete[..])
                    + std::mem::size_of_val(&s.state.active[..])
                    + s.parent.as_ref().map_or(0, |(_, p)| std::mem::size_of_val(&p[..]))
            })
            .sum()
    }

    /// The transitions from the initial state to stored state `i`.
    pub fn path(&self, mut i: usize) -> Vec<Vec<Part>> {
        let mut out = Vec::new();
        while let Some((p, parts)) = &self.stored[i].parent {
            out.push(parts.clone());
            i = *p;
        }
        out.reverse();
        out
    }
}

/// Explores the zone graph of `network`. `visit(source, successor)` is called
/// for every transition (its result may stop the exploration); `initial` for
/// the initial state.
pub(crate) fn explore(
    network: &Network,
    options: &Options,
    mut initial: impl FnMut(&State) -> Result<Control, Error>,
    mut visit: impl FnMut(usize, &State, &Successor) -> Result<Control, Error>,
) -> Result<Exploration, Error> {
    let start = Instant::now();
    let init = network.initial()?;
    let mut passed = Passed::default();
    let mut stored = vec![];
    let mut waiting = VecDeque::new();
    let stop = initial(&init)? == Control::Stop;
    passed.entry(&init.discrete).push(0);
    stored.push(Stored { state: init, parent: None });
    waiting.push_back(0usize);
    let mut explored = 0usize;
    let report = |states: usize, seconds: f64| {
        if let Some(p) = &options.progress {
            p.call(Progress { states, seconds });
        }
    };
    let finish = |stored: Vec<Stored>, limit, stopped| {
        let seconds = start.elapsed().as_secs_f64();
        report(stored.len(), seconds);
        Ok(Exploration { stored, seconds, limit, stopped })
    };
    if stop {
        return finish(stored, None, true);
    }
    while let Some(i) = match options.order {
        Order::BreadthFirst => waiting.pop_front(),
        Order::DepthFirst => waiting.pop_back(),
    } {
        explored += 1;
        if explored.is_multiple_of(256) {
            let seconds = start.elapsed().as_secs_f64();
            if let Some(limit) = options.time_limit
                && seconds > limit.as_secs_f64()
            {
                return finish(stored, Some(Limit::Time(limit.as_secs_f64())), false);
            }
            if explored.is_multiple_of(4096) {
                report(stored.len(), seconds);
            }
        }
        let source = stored[i].state.clone();
        for parts in network.transitions(&source.discrete) {
            let Some(succ) = network.successor(&source, &parts)? else { continue };
            if visit(i, &source, &succ)? == Control::Stop {
                return finish(stored, None, true);
            }
            let entry = passed.entry(&succ.state.discrete);
            if entry.iter().any(|&j| stored[j].state.zone.includes(&succ.state.zone)) {
                continue;
            }
            if stored.len() >= options.max_states {
                return finish(stored, Some(Limit::States(options.max_states)), false);
            }
            let j = stored.len();
            entry.push(j);
            stored.push(Stored { state: succ.state, parent: Some((i, parts)) });
            waiting.push_back(j);
        }
    }
    finish(stored, None, false)
}
