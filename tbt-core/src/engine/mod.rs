//! The formula engine: incremental three-valued evaluation of one bounded MITL
//! formula (SEMANTICS.md 3.1) over a growing prefix.
//!
//! The formula is compiled into a post-order array of nodes. After each
//! observation every node reports the positions it *newly decided* (its
//! events). Values are monotone, so each position of each node is decided
//! exactly once, and a node's work is driven by its children's events.
//!
//! Nodes are classified when compiled:
//!
//! * **immediate**: a maximal propositional subformula, compiled into one
//!   node that evaluates it on the observation
//!   ([`PropExpr`](proposition::PropExpr)); position `l` is decided at `l`.
//! * **ordered**: decisions come in position order (the decision positions
//!   `D(l)` are non-decreasing in `l`). Immediate nodes are ordered, and so are
//!   `eventually`/`always` over a propositional operand, or over an ordered
//!   operand with `a = 0`, and `until` over propositional operands: for those
//!   the engine uses sliding-window algorithms with amortized O(1) work per
//!   observation (queues of witness positions, no rescans of a window). That
//!   `D` is non-decreasing for them follows from the windows
//!   `[t_i + a, t_i + b]` moving right as `i` grows; with `a > 0` over a
//!   temporal operand an *empty* window can close before an earlier,
//!   non-empty one is decided, so that case is general.
//!   The most common of them, `eventually[0, b]` / `always[0, b]` over a
//!   propositional operand, needs no witness queue at all
//!   ([`window_from_now`]): its undecided positions have seen no hit yet.
//! * **junction**: `&&` / `||` whose operands are all such `[0, b]` windows,
//!   evaluated in one node ([`junction()`]): an absorbing decision of an
//!   operand
//!   decides the junction, and a position every operand has passed otherwise
//!   takes the other value.
//! * **pointwise**: `!`, `&&`, `||`, `->` above other temporal operators:
//!   O(1) per child event (a count of agreeing children per position).
//! * **general**: a temporal operator over operands whose decisions may come
//!   out of order (for example `eventually` over a conjunction of temporal
//!   formulas). These re-evaluate their undecided positions from the
//!   definition after each observation — exact, but O(window) per position.
//!
//! A node in **single** mode evaluates only the start position (what an
//! `Action` leaf needs: `V(phi, s)`); temporal operators' operands run in full
//! mode.
//!
//! Memory: positions live in power-of-two rings indexed by absolute position;
//! a position is forgotten once every node has decided it, so the engine keeps
//! only the observations inside the formula's horizon (at most twice that,
//! because the rings grow by doubling).
//!
//! ## Files
//!
//! * this file: the [`Engine`] (new, reset, step, close, drain) and the
//!   [`Prefix`] it hands to the algorithms at each step;
//! * [`compile`](mod@compile): formula → post-order node array, each node classified;
//! * [`node`]: the node ([`EvalNode`]), its operator and its algorithm;
//! * [`proposition`]: propositional subformulas ([`PropExpr`](proposition::PropExpr));
//! * [`ring`]: the per-position rings and the witness queues;
//! * one file per algorithm: [`pointwise`](mod@pointwise) (immediate and
//!   pointwise), [`window`] (fast and from-now windows),
//!   [`junction`](mod@junction), [`until`], [`general`](mod@general) (from
//!   the definition).
//!
//! Locals follow SEMANTICS.md's notation: `k` is the last observed position,
//! `i` the position being decided, `l` a position of its window, `t_i` its
//! time stamp, `a` and `b` the interval's bounds, `phi` and `psi` the
//! operands of `until`.

use crate::formula::Formula;
use crate::ternary::Ternary::{self, Failure, Running, Success};

mod compile;
mod general;
mod junction;
mod node;
mod pointwise;
mod proposition;
mod ring;
mod until;
mod window;

use compile::compile;
use general::general;
use junction::junction;
use node::{Algorithm, EvalNode, FromNow, Operator};
use pointwise::{immediate, pointwise};
use ring::Ring;
use until::until_fast;
use window::{window_fast, window_from_now};

/// Incremental evaluator of one formula from a start position on.
#[derive(Clone, Debug)]
pub(crate) struct Engine {
    /// The compiled formula, operands before operators, the root last.
    nodes: Vec<EvalNode>,
    /// Time stamps by position.
    times: Ring<f64>,
    /// First live position.
    base: usize,
    /// One past the last observed position.
    next: usize,
    /// The first position evaluated.
    start: usize,
    /// Signal mode: next root position to emit.
    next_emit: usize,
    /// Signal mode: the root's values are handed out in order and must be
    /// kept until then.
    signal: bool,
    /// `close` has run.
    closed: bool,
}

/// Initial ring capacity.
const RING_MIN: usize = 16;

/// What the algorithms see of the observed prefix at one step.
struct Prefix<'a> {
    /// Time stamps by position.
    times: &'a Ring<f64>,
    /// One past the last observed position.
    next: usize,
    /// The first position evaluated.
    start: usize,
    /// Closing: no observation follows, every window is decided.
    closing: bool,
    /// The propositions' values at the last position (empty when closing).
    valuation: &'a [bool],
}

impl Prefix<'_> {
    /// The time stamp of position `l`.
    #[inline]
    fn time(&self, l: usize) -> f64 {
        self.times.get(l)
    }
    /// The last observed position, `k`.
    #[inline]
    fn last(&self) -> usize {
        self.next - 1
    }
    /// One past the last position a node may decide now: a node in single
    /// mode decides only the start position.
    #[inline(always)]
    fn end(&self, single: bool) -> usize {
        if single { (self.start + 1).min(self.next) } else { self.next }
    }
}

impl Engine {
    /// Compiles `formula`, whose propositions are resolved by `prop_index`.
    /// With `single`, only `V(formula, start)` is computed; otherwise every
    /// position's value, handed out by [`Engine::drain_in_order`].
    pub(crate) fn new(formula: &Formula, prop_index: &dyn Fn(&str) -> usize, single: bool) -> Engine {
        let mut nodes = Vec::new();
        compile(formula, prop_index, single, &mut nodes);
        // Who reads whose values by position: general operators read their
        // operands'; pointwise operators with counts and general operators
        // check their own; the signal root is drained from its values.
        for i in 0..nodes.len() {
            let reads: Vec<usize> = match &nodes[i].operator {
                Operator::Eventually(_, operand) | Operator::Always(_, operand)
                    if nodes[i].algorithm == Algorithm::General =>
                {
                    vec![*operand]
                }
                Operator::Until(_, phi, psi) if nodes[i].algorithm == Algorithm::General => vec![*phi, *psi],
                _ => vec![],
            };
            for operand in reads {
                nodes[operand].keeps_values = true;
            }
            if matches!(nodes[i].algorithm, Algorithm::General | Algorithm::Junction)
                || matches!(nodes[i].operator, Operator::And(_) | Operator::Or(_) | Operator::Implies(..))
            {
                nodes[i].keeps_values = true;
            }
        }
        let root = nodes.last_mut().expect("a formula has a root");
        if !single {
            root.keeps_values = true;
        }
        // The root's events are read only by the in-order drain of an
        // ordered signal root; a single root is read by its value.
        root.emits = !single && root.ordered;
        let mut engine = Engine {
            nodes,
            times: Ring::default(),
            base: 0,
            next: 0,
            start: 0,
            next_emit: 0,
            signal: !single,
            closed: false,
        };
        engine.resize(RING_MIN);
        engine
    }

    /// Gives every ring `capacity` slots, keeping the live positions.
    fn resize(&mut self, capacity: usize) {
        let (lo, hi) = (self.base, self.next);
        self.times.resize(capacity, lo, hi);
        for node in &mut self.nodes {
            if node.keeps_values && !node.single {
                node.values.resize(capacity, lo, hi);
            }
            if matches!(node.operator, Operator::And(_) | Operator::Or(_) | Operator::Implies(..)) && !node.single {
                node.counts.resize(capacity, lo, hi);
            }
        }
    }

    /// Forgets everything; the next observation is position `start`.
    pub(crate) fn reset(&mut self, start: usize) {
        for node in &mut self.nodes {
            node.start_value = Running;
            node.events.clear();
            node.pending = start;
            node.window_start = start;
            node.witnesses.clear();
            node.phi_failures.clear();
            node.start_count = 0;
            if let Operator::JunctionOf { operands, .. } = &mut node.operator {
                for operand in operands {
                    operand.pending = start;
                }
            }
        }
        self.base = start;
        self.next = start;
        self.start = start;
        self.next_emit = start;
        self.closed = false;
    }

    /// The current value at the start position.
    #[inline]
    pub(crate) fn root_value(&self) -> Ternary {
        let root = self.nodes.last().expect("a formula has a root");
        if self.next == self.start { Running } else { root.value_at(self.start, self.start) }
    }

    /// Number of observations still needed (for memory measurements).
    pub(crate) fn retained(&self) -> usize {
        self.next - self.live_from()
    }

    /// Number of observations the rings have room for.
    pub(crate) fn capacity(&self) -> usize {
        self.times.capacity()
    }

    /// Processes observation `self.next` at time `t` with the propositions'
    /// values. The caller has checked the time stamp.
    #[inline]
    pub(crate) fn step(&mut self, t: f64, valuation: &[bool]) {
        debug_assert!(!self.closed);
        if self.next - self.base >= self.times.capacity() {
            self.make_room();
        }
        self.times.set(self.next, t);
        self.next += 1;
        self.run(false, valuation);
    }

    /// The first position some node may still read.
    fn live_from(&self) -> usize {
        let mut keep = if self.signal { self.next_emit } else { self.next };
        for node in &self.nodes {
            // Positions a node may still read: from its first undecided one
            // (operators read times and their own values from there, and
            // general operators their operands' values too).
            if !node.single && (node.keeps_values || matches!(node.algorithm, Algorithm::Fast | Algorithm::FromNow)) {
                keep = keep.min(node.pending);
            }
            // The operands of a junction read the times of their own
            // undecided positions.
            if let Operator::JunctionOf { operands, .. } = &node.operator {
                for operand in operands {
                    keep = keep.min(operand.pending);
                }
            }
        }
        // A single root needs the start position until it decides.
        let root = self.nodes.last().expect("a formula has a root");
        if root.single && root.start_value == Running {
            keep = keep.min(self.start);
        }
        // Keep the last observation: closing and new windows read it.
        keep.min(self.next.saturating_sub(1)).max(self.base)
    }

    /// Forgets the positions every node has decided; grows the rings if the
    /// live span still fills more than half of them.
    #[cold]
    fn make_room(&mut self) {
        self.base = self.live_from();
        let capacity = self.times.capacity();
        if 2 * (self.next - self.base + 1) > capacity {
            self.resize(2 * capacity);
        }
    }

    /// Decides every position as if no observation followed (`open` false).
    pub(crate) fn close(&mut self) {
        if self.closed {
            return;
        }
        self.closed = true;
        if self.next > self.start {
            self.run(true, &[]);
        }
    }

    /// Signal mode: appends to `out` the root values decided, in position
    /// order, since the last call; returns the position of the first one.
    #[inline]
    pub(crate) fn drain_in_order(&mut self, out: &mut Vec<Ternary>) -> usize {
        let first = self.next_emit;
        let root = self.nodes.last().expect("a formula has a root");
        if root.ordered {
            // Ordered roots decide consecutive positions from `next_emit` on.
            out.extend(root.events.iter().map(|&(_, value)| value));
            self.next_emit += root.events.len();
        } else {
            while self.next_emit < self.next {
                let value = root.values.get(self.next_emit);
                if value == Running {
                    break;
                }
                out.push(value);
                self.next_emit += 1;
            }
        }
        first
    }

    /// Steps every node in post-order, so that each node's operands have
    /// stepped (and left their events) before it.
    fn run(&mut self, closing: bool, valuation: &[bool]) {
        let prefix = Prefix { times: &self.times, next: self.next, start: self.start, closing, valuation };
        for i in 0..self.nodes.len() {
            // `done`: the nodes stepped already, among them every operand.
            let (done, rest) = self.nodes.split_at_mut(i);
            let node = &mut rest[0];
            node.events.clear();
            match node.algorithm {
                Algorithm::FromNow => {
                    let FromNow { prop, b, hit } = node.from_now;
                    let now = (!closing).then(|| {
                        let value = match (prop, &node.operator) {
                            (Some(p), _) => prefix.valuation[p],
                            (None, Operator::EventuallyOf(_, expr) | Operator::AlwaysOf(_, expr)) => {
                                expr.eval(prefix.valuation)
                            }
                            _ => unreachable!("from-now nodes have a propositional operand"),
                        };
                        value == (hit == Success)
                    });
                    window_from_now(node, now, b, hit, &prefix)
                }
                Algorithm::Junction => junction(node, &prefix),
                Algorithm::Immediate => immediate(node, &prefix),
                Algorithm::Pointwise => pointwise(node, done, &prefix),
                Algorithm::Fast => match node.operator {
                    Operator::Eventually(interval, operand) => {
                        window_fast(node, &done[operand].events, done[operand].pending, interval, Success, &prefix)
                    }
                    Operator::Always(interval, operand) => {
                        window_fast(node, &done[operand].events, done[operand].pending, interval, Failure, &prefix)
                    }
                    Operator::EventuallyOf(interval, ref expr) => {
                        if !closing && expr.eval(prefix.valuation) {
                            node.witnesses.push_back(prefix.last());
                        }
                        window_fast(node, &[], prefix.next, interval, Success, &prefix)
                    }
                    Operator::AlwaysOf(interval, ref expr) => {
                        if !closing && !expr.eval(prefix.valuation) {
                            node.witnesses.push_back(prefix.last());
                        }
                        window_fast(node, &[], prefix.next, interval, Failure, &prefix)
                    }
                    Operator::UntilOf(interval, ref phi, ref psi) => {
                        let now = (!closing).then(|| (phi.eval(prefix.valuation), psi.eval(prefix.valuation)));
                        until_fast(node, now, interval, &prefix)
                    }
                    _ => unreachable!("only temporal nodes are fast"),
                },
                Algorithm::General => general(node, done, &prefix),
            }
        }
    }
}
