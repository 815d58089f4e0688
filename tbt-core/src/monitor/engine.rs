//! The formula engine: incremental three-valued evaluation of one bounded MITL
//! formula (SEMANTICS.md 3.1) over a growing prefix.
//!
//! The formula is compiled into a post-order array of nodes. Every node holds
//! the current value `V(node, i)` for the positions `i` it still needs, and
//! after each observation reports the positions it *newly decided* (its
//! events). Decisions are monotone, so each position of each node is decided
//! exactly once.
//!
//! Nodes are classified when compiled:
//!
//! * **immediate**: propositional subformulas; position `l` is decided at `l`.
//! * **ordered**: decisions come in position order (the decision positions
//!   `D(l)` are non-decreasing in `l`). Immediate nodes are ordered, and so is
//!   `eventually`/`always` over an ordered child, and `until` over immediate
//!   operands: for those the engine uses sliding-window algorithms with
//!   amortized O(1) work per observation (queues of witness positions, no
//!   rescans of a window).
//! * **general**: anything else (for example `eventually` over a conjunction of
//!   temporal formulas, whose decisions may come out of order). These nodes
//!   re-evaluate their undecided positions from the definition on every
//!   observation — exact, but O(window) per position.
//!
//! A node in **single** mode evaluates only the start position (what an
//! `Action` leaf needs: `V(phi, s)`); its temporal children run in full mode.
//!
//! Memory: a position is dropped once every node has decided it, so the engine
//! keeps only the observations inside the formula's horizon.

use std::collections::VecDeque;

use crate::formula::{Formula, Interval};
use crate::ternary::Ternary::{self, Failure, Running, Success};
use crate::time::{diff_ge, diff_gt, diff_le, diff_lt};

#[derive(Clone, Debug)]
enum Op {
    Const(Ternary),
    Prop(usize),
    Not(usize),
    And(Vec<usize>),
    Or(Vec<usize>),
    Implies(usize, usize),
    Eventually(Interval, usize),
    Always(Interval, usize),
    Until(Interval, usize, usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Algo {
    /// Per-position combination of the children's values.
    Pointwise,
    /// Sliding window over an ordered child (eventually/always) or immediate
    /// operands (until).
    Fast,
    /// Re-evaluation from the definition.
    General,
}

#[derive(Clone, Debug)]
struct ENode {
    op: Op,
    algo: Algo,
    ordered: bool,
    single: bool,
    /// Values for positions `[base, next)` (full mode only).
    vals: VecDeque<Ternary>,
    /// The value at `start` (single mode only).
    single_val: Ternary,
    /// Positions decided during the current step, with their values.
    events: Vec<(usize, Ternary)>,
    /// Every position below this one is decided.
    pending: usize,
    /// Witness positions (eventually: child successes; always: child
    /// failures; until: right-operand successes).
    q1: VecDeque<usize>,
    /// Until: left-operand failures.
    q2: VecDeque<usize>,
}

impl ENode {
    #[inline]
    fn value_at(&self, l: usize, base: usize, start: usize) -> Ternary {
        if self.single { if l == start { self.single_val } else { Running } } else { self.vals[l - base] }
    }

    #[inline]
    fn set(&mut self, l: usize, v: Ternary, base: usize) {
        if self.single {
            self.single_val = v;
        } else {
            self.vals[l - base] = v;
        }
        self.events.push((l, v));
    }
}

/// Incremental evaluator of one formula from a start position on.
#[derive(Clone, Debug)]
pub(crate) struct Engine {
    nodes: Vec<ENode>,
    times: VecDeque<f64>,
    /// First retained position.
    base: usize,
    /// One past the last observed position.
    next: usize,
    /// The first position evaluated.
    start: usize,
    /// Signal mode: next root position to emit.
    emit: usize,
    /// Signal mode: the root's values are drained in order and must be kept
    /// until then.
    signal: bool,
    closed: bool,
}

/// Step context handed to the node procedures.
struct Ctx<'a> {
    times: &'a VecDeque<f64>,
    base: usize,
    next: usize,
    start: usize,
    closing: bool,
    valuation: &'a [bool],
}

impl Ctx<'_> {
    #[inline]
    fn t(&self, l: usize) -> f64 {
        self.times[l - self.base]
    }
    #[inline]
    fn last(&self) -> usize {
        self.next - 1
    }
}

impl Engine {
    /// Compiles `formula`, whose propositions are resolved by `prop_index`.
    /// With `single`, only `V(formula, start)` is computed.
    /// Otherwise every position's value is computed and
    /// [`Engine::drain_in_order`] hands them out.
    pub(crate) fn new(formula: &Formula, prop_index: &dyn Fn(&str) -> usize, single: bool) -> Engine {
        let mut nodes = Vec::new();
        compile(formula, prop_index, single, &mut nodes);
        Engine { nodes, times: VecDeque::new(), base: 0, next: 0, start: 0, emit: 0, signal: !single, closed: false }
    }

    /// Forgets everything; the next observation is position `start`.
    pub(crate) fn reset(&mut self, start: usize) {
        for n in &mut self.nodes {
            n.vals.clear();
            n.single_val = Running;
            n.events.clear();
            n.pending = start;
            n.q1.clear();
            n.q2.clear();
        }
        self.times.clear();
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
        if self.next == self.start { Running } else { root.value_at(self.start, self.base, self.start) }
    }

    /// Number of retained observations (for memory measurements).
    pub(crate) fn retained(&self) -> usize {
        self.times.len()
    }

    /// Processes observation `self.next` at time `t` with the propositions'
    /// values. The caller has checked the time stamp.
    pub(crate) fn step(&mut self, t: f64, valuation: &[bool]) {
        debug_assert!(!self.closed);
        self.times.push_back(t);
        self.next += 1;
        self.run(false, valuation);
        self.prune();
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
    pub(crate) fn drain_in_order(&mut self, out: &mut Vec<Ternary>) -> usize {
        let first = self.emit;
        let root = self.nodes.last().expect("a formula has a root");
        while self.emit < self.next {
            let v = root.vals[self.emit - self.base];
            if v == Running {
                break;
            }
            out.push(v);
            self.emit += 1;
        }
        first
    }

    fn run(&mut self, closing: bool, valuation: &[bool]) {
        let ctx = Ctx { times: &self.times, base: self.base, next: self.next, start: self.start, closing, valuation };
        for i in 0..self.nodes.len() {
            let (done, rest) = self.nodes.split_at_mut(i);
            let node = &mut rest[0];
            node.events.clear();
            match node.algo {
                Algo::Pointwise => pointwise(node, done, &ctx),
                Algo::Fast => match node.op {
                    Op::Eventually(iv, c) => window_fast(node, &done[c], iv, Success, &ctx),
                    Op::Always(iv, c) => window_fast(node, &done[c], iv, Failure, &ctx),
                    Op::Until(iv, l, r) => until_fast(node, &done[l], &done[r], iv, &ctx),
                    _ => unreachable!("only temporal nodes are fast"),
                },
                Algo::General => general(node, done, &ctx),
            }
        }
    }

    fn prune(&mut self) {
        let mut keep = if self.signal { self.emit } else { self.next };
        for n in &self.nodes {
            if !n.single {
                keep = keep.min(n.pending);
            }
        }
        // A single root needs the start position until it decides.
        let root = self.nodes.last().expect("a formula has a root");
        if root.single && root.single_val == Running {
            keep = keep.min(self.start);
        }
        // Keep the last observation: closing and new windows start from it.
        keep = keep.min(self.next - 1);
        if keep > self.base {
            let drop = keep - self.base;
            self.times.drain(..drop);
            for n in &mut self.nodes {
                if !n.single {
                    n.vals.drain(..drop);
                }
            }
            self.base = keep;
        }
    }
}

fn compile(f: &Formula, prop_index: &dyn Fn(&str) -> usize, single: bool, out: &mut Vec<ENode>) -> usize {
    // Children of temporal operators run in full mode; children of pointwise
    // operators inherit the mode.
    let temporal = matches!(f, Formula::Eventually(..) | Formula::Always(..) | Formula::Until(..));
    let child_single = single && !temporal;
    let kids = |g: &Formula, out: &mut Vec<ENode>| compile(g, prop_index, child_single, out);
    let op = match f {
        Formula::True => Op::Const(Success),
        Formula::False => Op::Const(Failure),
        Formula::Prop(p) => Op::Prop(prop_index(p)),
        Formula::Not(g) => Op::Not(kids(g, out)),
        Formula::And(gs) => Op::And(gs.iter().map(|g| kids(g, out)).collect()),
        Formula::Or(gs) => Op::Or(gs.iter().map(|g| kids(g, out)).collect()),
        Formula::Implies(a, b) => {
            let a = kids(a, out);
            Op::Implies(a, kids(b, out))
        }
        Formula::Eventually(iv, g) => Op::Eventually(*iv, kids(g, out)),
        Formula::Always(iv, g) => Op::Always(*iv, kids(g, out)),
        Formula::Until(iv, a, b) => {
            let a = kids(a, out);
            Op::Until(*iv, a, kids(b, out))
        }
    };
    let immediate = f.is_propositional();
    let (algo, ordered) = match &op {
        Op::Eventually(_, c) | Op::Always(_, c) if out[*c].ordered => (Algo::Fast, true),
        Op::Until(_, a, b) if out[*a].algo == Algo::Pointwise && out[*b].algo == Algo::Pointwise => {
            if f.children().iter().all(|g| g.is_propositional()) { (Algo::Fast, true) } else { (Algo::General, false) }
        }
        Op::Eventually(..) | Op::Always(..) | Op::Until(..) => (Algo::General, false),
        Op::Not(c) => (Algo::Pointwise, out[*c].ordered),
        _ => (Algo::Pointwise, immediate),
    };
    out.push(ENode {
        op,
        algo,
        ordered,
        single,
        vals: VecDeque::new(),
        single_val: Running,
        events: Vec::new(),
        pending: 0,
        q1: VecDeque::new(),
        q2: VecDeque::new(),
    });
    out.len() - 1
}

/// The value of a pointwise operator at `l` from its children's values.
#[inline]
fn combine(op: &Op, done: &[ENode], l: usize, ctx: &Ctx<'_>) -> Ternary {
    let v = |c: usize| done[c].value_at(l, ctx.base, ctx.start);
    match op {
        Op::Const(c) => *c,
        Op::Prop(p) => Ternary::from_bool(ctx.valuation[*p]),
        Op::Not(c) => !v(*c),
        Op::And(cs) => {
            let mut acc = Success;
            for &c in cs {
                acc = acc.and(v(c));
                if acc == Failure {
                    break;
                }
            }
            acc
        }
        Op::Or(cs) => {
            let mut acc = Failure;
            for &c in cs {
                acc = acc.or(v(c));
                if acc == Success {
                    break;
                }
            }
            acc
        }
        Op::Implies(a, b) => v(*a).implies(v(*b)),
        _ => unreachable!("temporal operators are not pointwise"),
    }
}

fn children_of(op: &Op) -> &[usize] {
    match op {
        Op::Const(_) | Op::Prop(_) => &[],
        Op::Not(c) | Op::Eventually(_, c) | Op::Always(_, c) => std::slice::from_ref(c),
        Op::And(cs) | Op::Or(cs) => cs,
        Op::Implies(..) | Op::Until(..) => unreachable!("handled by the caller"),
    }
}

fn pointwise(node: &mut ENode, done: &[ENode], ctx: &Ctx<'_>) {
    let k = ctx.last();
    if !ctx.closing && (!node.single || k == ctx.start) {
        // The new position: all children have processed it already.
        if !node.single {
            node.vals.push_back(Running);
        }
        let v = combine(&node.op, done, k, ctx);
        if v != Running {
            node.set(k, v, ctx.base);
        }
    }
    // Earlier positions that a child decided just now.
    let visit = |c: usize, node: &mut ENode| {
        for &(l, _) in &done[c].events {
            if (l == k && !ctx.closing) || node.value_at(l, ctx.base, ctx.start) != Running {
                continue;
            }
            let v = combine(&node.op, done, l, ctx);
            if v != Running {
                node.set(l, v, ctx.base);
            }
        }
    };
    match node.op {
        Op::Implies(a, b) => {
            visit(a, node);
            visit(b, node);
        }
        _ => {
            for i in 0..children_of(&node.op).len() {
                let c = children_of(&node.op)[i];
                visit(c, node);
            }
        }
    }
    advance_pending(node, ctx);
}

fn advance_pending(node: &mut ENode, ctx: &Ctx<'_>) {
    if node.single {
        if node.single_val != Running {
            node.pending = ctx.next;
        }
        return;
    }
    while node.pending < ctx.next && node.vals[node.pending - ctx.base] != Running {
        node.pending += 1;
    }
}

/// `eventually` (`hit = Success`) or `always` (`hit = Failure`) over an
/// ordered child: position `i` takes the value `hit` at the first child `hit`
/// in its window, and the other value once the window is closed and covered
/// by the child's decided prefix.
fn window_fast(node: &mut ENode, child: &ENode, iv: Interval, hit: Ternary, ctx: &Ctx<'_>) {
    let (a, b) = (iv.lo(), iv.hi());
    if !ctx.closing && !node.single {
        node.vals.push_back(Running);
    }
    for &(l, v) in &child.events {
        if v == hit {
            node.q1.push_back(l);
        }
    }
    let k = ctx.last();
    let tk = ctx.t(k);
    let frontier = child.pending;
    let covered_beyond = |ti: f64| frontier >= ctx.next || diff_gt(ctx.t(frontier), ti, b);
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    while node.pending < end {
        let i = node.pending;
        let ti = ctx.t(i);
        while let Some(&l) = node.q1.front() {
            if l < i || diff_lt(ctx.t(l), ti, a) {
                node.q1.pop_front();
            } else {
                break;
            }
        }
        if let Some(&l) = node.q1.front() {
            if diff_le(ctx.t(l), ti, b) {
                node.set(i, hit, ctx.base);
                node.pending += 1;
                continue;
            }
        }
        if (ctx.closing || diff_ge(tk, ti, b)) && covered_beyond(ti) {
            node.set(i, !hit, ctx.base);
            node.pending += 1;
            continue;
        }
        break;
    }
}

/// `phi until[a, b] psi` with propositional operands.
fn until_fast(node: &mut ENode, phi: &ENode, psi: &ENode, iv: Interval, ctx: &Ctx<'_>) {
    let (a, b) = (iv.lo(), iv.hi());
    let k = ctx.last();
    if !ctx.closing {
        if !node.single {
            node.vals.push_back(Running);
        }
        // Operands are immediate: their value at k is known now.
        if psi.value_at(k, ctx.base, ctx.start) == Success {
            node.q1.push_back(k);
        }
        if phi.value_at(k, ctx.base, ctx.start) == Failure {
            node.q2.push_back(k);
        }
    }
    let tk = ctx.t(k);
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    while node.pending < end {
        let i = node.pending;
        let ti = ctx.t(i);
        while node.q2.front().is_some_and(|&m| m < i) {
            node.q2.pop_front();
        }
        while let Some(&l) = node.q1.front() {
            if l < i || diff_lt(ctx.t(l), ti, a) {
                node.q1.pop_front();
            } else {
                break;
            }
        }
        let fail = node.q2.front().copied();
        let witness = node.q1.front().copied().filter(|&l| diff_le(ctx.t(l), ti, b));
        let decided = match (witness, fail) {
            (Some(w), f) if f.is_none_or(|f| w <= f) => Success,
            (_, Some(_)) => Failure,
            _ if ctx.closing || diff_ge(tk, ti, b) => Failure,
            _ => break,
        };
        node.set(i, decided, ctx.base);
        node.pending += 1;
    }
}

/// Any temporal operator over any operands, straight from the definition.
fn general(node: &mut ENode, done: &[ENode], ctx: &Ctx<'_>) {
    if !ctx.closing && !node.single {
        node.vals.push_back(Running);
    }
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    for i in node.pending..end {
        if node.value_at(i, ctx.base, ctx.start) != Running {
            continue;
        }
        let v = evaluate_at(&node.op, done, i, ctx);
        if v != Running {
            node.set(i, v, ctx.base);
        }
    }
    advance_pending(node, ctx);
}

/// `V(op, i)` on the current prefix, from the children's current values.
fn evaluate_at(op: &Op, done: &[ENode], i: usize, ctx: &Ctx<'_>) -> Ternary {
    let ti = ctx.t(i);
    let k = ctx.last();
    let v = |c: usize, l: usize| done[c].value_at(l, ctx.base, ctx.start);
    let (iv, open) = match op {
        Op::Eventually(iv, _) | Op::Always(iv, _) | Op::Until(iv, ..) => {
            (*iv, !ctx.closing && diff_lt(ctx.t(k), ti, iv.hi()))
        }
        _ => unreachable!("only temporal operators are general"),
    };
    let (a, b) = (iv.lo(), iv.hi());
    match *op {
        Op::Eventually(_, c) | Op::Always(_, c) => {
            let ev = matches!(op, Op::Eventually(..));
            let mut acc = if ev { Failure } else { Success };
            for l in i..=k {
                let tl = ctx.t(l);
                if diff_gt(tl, ti, b) {
                    break;
                }
                if diff_lt(tl, ti, a) {
                    continue;
                }
                acc = if ev { acc.or(v(c, l)) } else { acc.and(v(c, l)) };
                if acc == Success && ev || acc == Failure && !ev {
                    return acc;
                }
            }
            if open {
                acc = if ev { acc.or(Running) } else { acc.and(Running) };
            }
            acc
        }
        Op::Until(_, l_op, r_op) => {
            let mut acc = Failure;
            let mut run = Success; // min of phi over [i, l)
            for l in i..=k {
                let tl = ctx.t(l);
                if diff_gt(tl, ti, b) {
                    break;
                }
                if !diff_lt(tl, ti, a) {
                    acc = acc.or(v(r_op, l).and(run));
                    if acc == Success {
                        return acc;
                    }
                }
                run = run.and(v(l_op, l));
            }
            if open {
                // The window reaches past k, so `run` is the min over [i, k].
                acc = acc.or(run.and(Running));
            }
            acc
        }
        _ => unreachable!(),
    }
}
