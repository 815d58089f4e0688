//! What the engines report: the root's [`Verdict`], every node's
//! [`NodeStatus`] (SEMANTICS.md 4), a [`Snapshot`] of both at one moment, and
//! the [`Run`] of a whole trace.
//!
//! These are plain data, shared by every engine (the online [`Monitor`](crate::Monitor),
//! [`offline::run`](crate::offline::run), the timed-automata simulation) and
//! written by the formats of [`interchange`](crate::interchange); this module
//! sits below all of them.

use core::fmt;

use crate::ternary::Ternary;

/// The root's verdict: its value, and the position where it was decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Verdict {
    /// `Running` until the root decides, then its decision.
    pub value: Ternary,
    /// The decision position; `None` while running.
    pub at: Option<usize>,
}

impl Verdict {
    /// Not decided.
    pub const RUNNING: Verdict = Verdict { value: Ternary::Running, at: None };

    /// `true` once decided.
    pub fn is_decided(&self) -> bool {
        self.at.is_some()
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some(d) => write!(f, "{} at {d}", self.value),
            None => write!(f, "{}", self.value),
        }
    }
}

/// The status of one node (SEMANTICS.md 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeStatus {
    /// Not started.
    Idle,
    /// Started at `since`, not decided yet.
    Running {
        /// The start position.
        since: usize,
    },
    /// Decided `value` (`Success` or `Failure`) at `at`, started at `start`.
    Done {
        /// The decision.
        value: Ternary,
        /// The start position.
        start: usize,
        /// The decision position.
        at: usize,
    },
    /// Halted at `at` by an ancestor's decision, started at `start`.
    Halted {
        /// The start position.
        start: usize,
        /// The position of the ancestor's decision.
        at: usize,
    },
}

impl fmt::Display for NodeStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NodeStatus::Idle => f.write_str("idle"),
            NodeStatus::Running { since } => write!(f, "running since {since}"),
            NodeStatus::Done { value, start, at } => write!(f, "{value} (started {start}, decided {at})"),
            NodeStatus::Halted { start, at } => write!(f, "halted at {at} (started {start})"),
        }
    }
}

#[cfg(feature = "std")]
/// The state of a run at one moment: the root's verdict and, when the engine
/// reports them, every node's status in pre-order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Snapshot {
    /// The root's verdict.
    pub verdict: Verdict,
    /// Every node's status, in pre-order (`None`: not reported).
    pub status: Option<Vec<NodeStatus>>,
}

#[cfg(feature = "std")]
impl Snapshot {
    /// A snapshot with every node's status.
    pub fn new(verdict: Verdict, status: Vec<NodeStatus>) -> Snapshot {
        Snapshot { verdict, status: Some(status) }
    }
}

#[cfg(feature = "std")]
/// What an engine reports for a whole trace: the root's verdict after every
/// prefix, the state after the last observation, and the state after
/// `finish()` (SEMANTICS.md 4.2). Every engine returns this one type.
///
/// For an empty trace, `verdicts` is empty and both snapshots are
/// [`Verdict::RUNNING`] with every node idle.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Run {
    /// The root's verdict after each prefix `x^0 … x^k`.
    pub verdicts: Vec<Verdict>,
    /// After the last observation.
    pub last: Snapshot,
    /// After `finish()`.
    pub finish: Snapshot,
}

#[cfg(feature = "std")]
impl Run {
    /// Every node's status after the last observation, if the engine reported them.
    pub fn statuses(&self) -> Option<&[NodeStatus]> {
        self.last.status.as_deref()
    }

    /// Every node's status after `finish()`, if the engine reported them.
    pub fn finish_statuses(&self) -> Option<&[NodeStatus]> {
        self.finish.status.as_deref()
    }
}
