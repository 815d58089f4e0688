//! The compiled formula: a post-order array of [`ENode`]s, each with its
//! operator ([`Op`]) and the algorithm that evaluates it ([`Algo`]), and the
//! per-position state the algorithms share.

use super::proposition::PropExpr;
use super::ring::{Queue, Ring};
use crate::formula::Interval;
use crate::ternary::Ternary::{self, Running};

#[derive(Clone, Debug)]
pub(super) enum Op {
    Immediate(PropExpr),
    Not(usize),
    And(Vec<usize>),
    Or(Vec<usize>),
    Implies(usize, usize),
    Eventually(Interval, usize),
    Always(Interval, usize),
    Until(Interval, usize, usize),
    /// `eventually` over a propositional operand, evaluated in place.
    EventuallyOf(Interval, PropExpr),
    /// `always` over a propositional operand, evaluated in place.
    AlwaysOf(Interval, PropExpr),
    /// `until` over propositional operands, evaluated in place.
    UntilOf(Interval, PropExpr, PropExpr),
    /// A conjunction (`and`) or disjunction of `eventually[0, b]` /
    /// `always[0, b]` over propositional operands, evaluated in place.
    JunctionOf {
        and: bool,
        parts: Vec<Part>,
    },
}

/// One `eventually[0, b]` / `always[0, b]` operand of [`Op::JunctionOf`].
#[derive(Clone, Debug)]
pub(super) struct Part {
    pub(super) params: FromNow,
    pub(super) expr: PropExpr,
    /// Every position of this operand below `pending` is decided.
    pub(super) pending: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Algo {
    Immediate,
    Pointwise,
    /// Sliding window over an ordered child (eventually/always) or immediate
    /// operands (until).
    Fast,
    /// `eventually[0, b]` / `always[0, b]` over a propositional operand
    /// ([`window_from_now`]); its parameters are in [`FromNow`].
    FromNow,
    /// [`Op::JunctionOf`].
    Junction,
    /// Re-evaluation from the definition.
    General,
}

/// Parameters of [`Algo::FromNow`], kept out of `Op` so that the hot loop
/// reads them without matching.
#[derive(Clone, Copy, Debug)]
pub(super) struct FromNow {
    /// The operand when it is a single proposition.
    pub(super) prop: Option<usize>,
    /// The window's upper bound.
    pub(super) b: f64,
    /// `Success` for eventually, `Failure` for always.
    pub(super) hit: Ternary,
}

#[derive(Clone, Debug)]
pub(super) struct ENode {
    pub(super) op: Op,
    pub(super) from_now: FromNow,
    pub(super) algo: Algo,
    pub(super) ordered: bool,
    pub(super) single: bool,
    /// Whether `vals` is kept (someone reads this node's values by position).
    pub(super) keeps_vals: bool,
    /// Whether `events` is kept (a parent, or the in-order drain of an
    /// ordered signal root, reads them).
    pub(super) emits: bool,
    /// Values by position (full mode, when `keeps_vals`).
    pub(super) vals: Ring<Ternary>,
    /// The value at `start` (single mode).
    pub(super) single_val: Ternary,
    /// Positions decided during the current step, with their values.
    pub(super) events: Vec<(usize, Ternary)>,
    /// Every position below this one is decided.
    pub(super) pending: usize,
    /// Eventually/always over an ordered operand: the first position of the
    /// window of `pending` (not before it; advanced lazily).
    pub(super) lo: usize,
    /// Witness positions (eventually: child successes; always: child
    /// failures; until: right-operand successes).
    pub(super) q1: Queue,
    /// Until: left-operand failures.
    pub(super) q2: Queue,
    /// Conjunction, disjunction, implication: children agreeing on the
    /// non-absorbing value, by position (full mode) …
    pub(super) counts: Ring<u32>,
    /// … and at `start` (single mode).
    pub(super) single_count: u32,
}

impl ENode {
    #[inline]
    pub(super) fn value_at(&self, l: usize, start: usize) -> Ternary {
        if self.single { if l == start { self.single_val } else { Running } } else { self.vals.get(l) }
    }

    #[inline(always)]
    pub(super) fn set(&mut self, l: usize, v: Ternary) {
        if self.single {
            self.single_val = v;
        } else if self.keeps_vals {
            self.vals.set(l, v);
        }
        if self.emits {
            self.events.push((l, v));
        }
    }

    #[inline]
    pub(super) fn open_position(&mut self, k: usize) {
        if self.keeps_vals && !self.single {
            self.vals.set(k, Running);
        }
    }

    /// Moves `pending` past the positions decided so far (of the `next`
    /// observed).
    pub(super) fn advance_pending(&mut self, next: usize) {
        if self.single {
            if self.single_val != Running {
                self.pending = next;
            }
            return;
        }
        if self.keeps_vals {
            while self.pending < next && self.vals.get(self.pending) != Running {
                self.pending += 1;
            }
        } else if self.ordered {
            self.pending += self.events.len();
        }
    }
}
