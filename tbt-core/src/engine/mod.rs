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
//!   node that evaluates it on the observation ([`PropExpr`]); position `l` is
//!   decided at `l`.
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
//!   evaluated in one node ([`junction`]): an absorbing decision of an operand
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
use node::{Algo, ENode, FromNow, Op};
use pointwise::{immediate, pointwise};
use ring::Ring;
use until::until_fast;
use window::{window_fast, window_from_now};

/// Incremental evaluator of one formula from a start position on.
#[derive(Clone, Debug)]
pub(crate) struct Engine {
    nodes: Vec<ENode>,
    times: Ring<f64>,
    /// First live position.
    base: usize,
    /// One past the last observed position.
    next: usize,
    /// The first position evaluated.
    start: usize,
    /// Signal mode: next root position to emit.
    emit: usize,
    /// Signal mode: the root's values are handed out in order and must be
    /// kept until then.
    signal: bool,
    closed: bool,
}

/// Initial ring capacity.
const RING_MIN: usize = 16;

/// Step context handed to the node procedures.
struct Ctx<'a> {
    times: &'a Ring<f64>,
    next: usize,
    start: usize,
    closing: bool,
    valuation: &'a [bool],
}

impl Ctx<'_> {
    #[inline]
    fn t(&self, l: usize) -> f64 {
        self.times.get(l)
    }
    #[inline]
    fn last(&self) -> usize {
        self.next - 1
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
            let reads: Vec<usize> = match &nodes[i].op {
                Op::Eventually(_, c) | Op::Always(_, c) if nodes[i].algo == Algo::General => vec![*c],
                Op::Until(_, a, b) if nodes[i].algo == Algo::General => vec![*a, *b],
                _ => vec![],
            };
            for c in reads {
                nodes[c].keeps_vals = true;
            }
            if matches!(nodes[i].algo, Algo::General | Algo::Junction)
                || matches!(nodes[i].op, Op::And(_) | Op::Or(_) | Op::Implies(..))
            {
                nodes[i].keeps_vals = true;
            }
        }
        let root = nodes.last_mut().expect("a formula has a root");
        if !single {
            root.keeps_vals = true;
        }
        // The root's events are read only by the in-order drain of an
        // ordered signal root; a single root is read by its value.
        root.emits = !single && root.ordered;
        let mut e = Engine {
            nodes,
            times: Ring::default(),
            base: 0,
            next: 0,
            start: 0,
            emit: 0,
            signal: !single,
            closed: false,
        };
        e.resize(RING_MIN);
        e
    }

    fn resize(&mut self, cap: usize) {
        let (lo, hi) = (self.base, self.next);
        self.times.resize(cap, lo, hi);
        for n in &mut self.nodes {
            if n.keeps_vals && !n.single {
                n.vals.resize(cap, lo, hi);
            }
            if matches!(n.op, Op::And(_) | Op::Or(_) | Op::Implies(..)) && !n.single {
                n.counts.resize(cap, lo, hi);
            }
        }
    }

    /// Forgets everything; the next observation is position `start`.
    pub(crate) fn reset(&mut self, start: usize) {
        for n in &mut self.nodes {
            n.single_val = Running;
            n.events.clear();
            n.pending = start;
            n.lo = start;
            n.q1.clear();
            n.q2.clear();
            n.single_count = 0;
            if let Op::JunctionOf { parts, .. } = &mut n.op {
                for p in parts {
                    p.pending = start;
                }
            }
        }
        self.base = start;
        self.next = start;
        self.start = start;
        self.emit = start;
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
        let mut keep = if self.signal { self.emit } else { self.next };
        for n in &self.nodes {
            // Positions a node may still read: from its first undecided one
            // (operators read times and their own values from there, and
            // general operators their operands' values too).
            if !n.single && (n.keeps_vals || matches!(n.algo, Algo::Fast | Algo::FromNow)) {
                keep = keep.min(n.pending);
            }
            // The operands of a junction read the times of their own
            // undecided positions.
            if let Op::JunctionOf { parts, .. } = &n.op {
                for p in parts {
                    keep = keep.min(p.pending);
                }
            }
        }
        // A single root needs the start position until it decides.
        let root = self.nodes.last().expect("a formula has a root");
        if root.single && root.single_val == Running {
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
        let cap = self.times.capacity();
        if 2 * (self.next - self.base + 1) > cap {
            self.resize(2 * cap);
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
        let first = self.emit;
        let root = self.nodes.last().expect("a formula has a root");
        if root.ordered {
            // Ordered roots decide consecutive positions from `emit` on.
            out.extend(root.events.iter().map(|&(_, v)| v));
            self.emit += root.events.len();
        } else {
            while self.emit < self.next {
                let v = root.vals.get(self.emit);
                if v == Running {
                    break;
                }
                out.push(v);
                self.emit += 1;
            }
        }
        first
    }

    fn run(&mut self, closing: bool, valuation: &[bool]) {
        let ctx = Ctx { times: &self.times, next: self.next, start: self.start, closing, valuation };
        for i in 0..self.nodes.len() {
            let (done, rest) = self.nodes.split_at_mut(i);
            let node = &mut rest[0];
            node.events.clear();
            match node.algo {
                Algo::FromNow => {
                    let FromNow { prop, b, hit } = node.from_now;
                    let now = (!closing).then(|| {
                        let v = match (prop, &node.op) {
                            (Some(p), _) => ctx.valuation[p],
                            (None, Op::EventuallyOf(_, e) | Op::AlwaysOf(_, e)) => e.eval(ctx.valuation),
                            _ => unreachable!("from-now nodes have a propositional operand"),
                        };
                        v == (hit == Success)
                    });
                    window_from_now(node, now, b, hit, &ctx)
                }
                Algo::Junction => junction(node, &ctx),
                Algo::Immediate => immediate(node, &ctx),
                Algo::Pointwise => pointwise(node, done, &ctx),
                Algo::Fast => match node.op {
                    Op::Eventually(iv, c) => window_fast(node, &done[c].events, done[c].pending, iv, Success, &ctx),
                    Op::Always(iv, c) => window_fast(node, &done[c].events, done[c].pending, iv, Failure, &ctx),
                    Op::EventuallyOf(iv, ref e) => {
                        if !closing && e.eval(ctx.valuation) {
                            node.q1.push_back(ctx.last());
                        }
                        window_fast(node, &[], ctx.next, iv, Success, &ctx)
                    }
                    Op::AlwaysOf(iv, ref e) => {
                        if !closing && !e.eval(ctx.valuation) {
                            node.q1.push_back(ctx.last());
                        }
                        window_fast(node, &[], ctx.next, iv, Failure, &ctx)
                    }
                    Op::UntilOf(iv, ref l, ref r) => {
                        let now = (!closing).then(|| (l.eval(ctx.valuation), r.eval(ctx.valuation)));
                        until_fast(node, now, iv, &ctx)
                    }
                    _ => unreachable!("only temporal nodes are fast"),
                },
                Algo::General => general(node, done, &ctx),
            }
        }
    }
}
