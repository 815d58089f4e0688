//! The compiled formula's nodes: each [`EvalNode`] has its operator
//! ([`Operator`], whose operands are indices of earlier nodes), the
//! algorithm that evaluates it ([`Algorithm`]), and the per-position state
//! the algorithms share.

use super::proposition::PropExpr;
use super::ring::{Queue, Ring};
use crate::formula::Interval;
use crate::ternary::Ternary::{self, Running};

/// What a node computes; `usize` operands are indices of earlier nodes.
#[derive(Clone, Debug)]
pub(super) enum Operator {
    /// A maximal propositional subformula.
    Immediate(PropExpr),
    /// `!phi`.
    Not(usize),
    /// `phi && psi && …`.
    And(Vec<usize>),
    /// `phi || psi || …`.
    Or(Vec<usize>),
    /// `phi -> psi`.
    Implies(usize, usize),
    /// `eventually[a, b] phi` over a temporal operand.
    Eventually(Interval, usize),
    /// `always[a, b] phi` over a temporal operand.
    Always(Interval, usize),
    /// `phi until[a, b] psi`, one operand at least temporal.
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
        /// Conjunction (`true`) or disjunction.
        and: bool,
        /// The windows.
        operands: Vec<JunctionOperand>,
    },
}

/// One `eventually[0, b]` / `always[0, b]` operand of [`Operator::JunctionOf`].
#[derive(Clone, Debug)]
pub(super) struct JunctionOperand {
    /// The window.
    pub(super) window: FromNow,
    /// Its propositional operand.
    pub(super) expr: PropExpr,
    /// Every position of this operand below `pending` is decided.
    pub(super) pending: usize,
}

/// How a node is evaluated (the classes of the engine's module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Algorithm {
    /// [`Operator::Immediate`], on the new observation
    /// ([`immediate`](super::pointwise::immediate)).
    Immediate,
    /// `!`, `&&`, `||`, `->` driven by the operands' events
    /// ([`pointwise`](super::pointwise::pointwise)).
    Pointwise,
    /// Sliding window over an ordered child (eventually/always,
    /// [`window_fast`](super::window::window_fast)) or immediate operands
    /// (until, [`until_fast`](super::until::until_fast)).
    Fast,
    /// `eventually[0, b]` / `always[0, b]` over a propositional operand
    /// ([`window_from_now`](super::window::window_from_now)); its parameters
    /// are in [`FromNow`].
    FromNow,
    /// [`Operator::JunctionOf`] ([`junction`](super::junction::junction)).
    Junction,
    /// Re-evaluation from the definition
    /// ([`general`](super::general::general)).
    General,
}

/// Parameters of [`Algorithm::FromNow`], kept out of [`Operator`] so that the
/// hot loop reads them without matching.
#[derive(Clone, Copy, Debug)]
pub(super) struct FromNow {
    /// The operand when it is a single proposition.
    pub(super) prop: Option<usize>,
    /// The window's upper bound.
    pub(super) b: f64,
    /// `Success` for eventually, `Failure` for always.
    pub(super) hit: Ternary,
}

/// One node of the compiled formula and its evaluation state.
#[derive(Clone, Debug)]
pub(super) struct EvalNode {
    /// What it computes.
    pub(super) operator: Operator,
    /// The window of [`Algorithm::FromNow`] (unused otherwise).
    pub(super) from_now: FromNow,
    /// How it is evaluated.
    pub(super) algorithm: Algorithm,
    /// Its positions are decided in position order.
    pub(super) ordered: bool,
    /// Single mode: only the start position is evaluated.
    pub(super) single: bool,
    /// Whether `values` is kept (someone reads this node's values by position).
    pub(super) keeps_values: bool,
    /// Whether `events` is kept (a parent, or the in-order drain of an
    /// ordered signal root, reads them).
    pub(super) emits: bool,
    /// Values by position (full mode, when `keeps_values`).
    pub(super) values: Ring<Ternary>,
    /// The value at `start` (single mode).
    pub(super) start_value: Ternary,
    /// Positions decided during the current step, with their values.
    pub(super) events: Vec<(usize, Ternary)>,
    /// Every position below this one is decided.
    pub(super) pending: usize,
    /// Eventually/always over an ordered operand: the first position of the
    /// window of `pending` (not before it; advanced lazily).
    pub(super) window_start: usize,
    /// Witness positions (eventually: child successes; always: child
    /// failures; until: successes of `psi`).
    pub(super) witnesses: Queue,
    /// Until: the positions where `phi` fails.
    pub(super) phi_failures: Queue,
    /// Conjunction, disjunction, implication: children agreeing on the
    /// non-absorbing value, by position (full mode) …
    pub(super) counts: Ring<u32>,
    /// … and at `start` (single mode).
    pub(super) start_count: u32,
}

impl EvalNode {
    /// The current value at position `l` (`start`: the engine's start
    /// position, the only one of a single node).
    #[inline]
    pub(super) fn value_at(&self, l: usize, start: usize) -> Ternary {
        if self.single { if l == start { self.start_value } else { Running } } else { self.values.get(l) }
    }

    /// Decides position `l` with `value`: stores it where it is read and
    /// records the event.
    #[inline(always)]
    pub(super) fn set(&mut self, l: usize, value: Ternary) {
        if self.single {
            self.start_value = value;
        } else if self.keeps_values {
            self.values.set(l, value);
        }
        if self.emits {
            self.events.push((l, value));
        }
    }

    /// Marks the new position `k` undecided.
    #[inline]
    pub(super) fn open_position(&mut self, k: usize) {
        if self.keeps_values && !self.single {
            self.values.set(k, Running);
        }
    }

    /// Moves `pending` past the positions decided so far (of the `next`
    /// observed).
    pub(super) fn advance_pending(&mut self, next: usize) {
        if self.single {
            if self.start_value != Running {
                self.pending = next;
            }
            return;
        }
        if self.keeps_values {
            while self.pending < next && self.values.get(self.pending) != Running {
                self.pending += 1;
            }
        } else if self.ordered {
            self.pending += self.events.len();
        }
    }
}
