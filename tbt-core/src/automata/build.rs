//! From a tree to a network of timed automata (Sec. 6.1 of the paper).
//!
//! # Shape of the network
//!
//! * One **root template** runs the tree. Sequence, Selector, Not, Timeout,
//!   Retry and Repeat nodes are composed inside one template by wiring exits
//!   (Algorithm 1): the success exit of `T_i` leads straight to the entry of
//!   `T_{i+1}` in a Sequence, every failure to the Sequence's failure; a
//!   Selector is the same with the exits swapped, `Not` swaps its child's exits.
//! * A **Parallel** node with `N >= 2` children (Algorithm 2) puts each child in
//!   a template of its own; the Parallel keeps the counters `m` and `k` (Fig. 3c)
//!   in its parent's template, starts the children with a broadcast `run_P!`,
//!   and has each child process every observation through the binary channels
//!   `tick_c!`, answered by `success_c!`, `failure_c!` or `running_c!` (no new
//!   decision). The children are asked **in child order**, one at a time, so the
//!   counting order of SEMANTICS.md 4 is the automaton's order too. A Parallel
//!   with one child is that child (Algorithm 2, line 1).
//! * Observations arrive on the broadcast channel `obs`, after the environment
//!   has set the proposition variables (one Boolean per proposition). A node
//!   that starts processes the observation at which it starts: its entry is a
//!   **committed** location, so hand-over at the same observation takes no time
//!   and no other process can interleave.
//! * A leaf waits for the next observation in a normal location `W`; on `obs?`
//!   (or `tick_c?` in a child template) it moves to a committed location whose
//!   edges read the new valuation and the leaf clock (receiving edges of a
//!   broadcast carry no clock guard, as UPPAAL requires).
//! * `Timeout[b]` resets a clock `to` at its start; its child's success counts
//!   only if `to <= b`, and whenever the child ends processing an observation
//!   still running with `to > b`, the Timeout fails. `Retry[n]` / `Repeat[n]`
//!   (`n >= 2`) count finished attempts in `r` and restart the child at the same
//!   observation; a clock `z`, reset at every attempt, tells whether the
//!   failing attempt started at this very observation (`z == 0`: time stamps
//!   strictly increase), in which case a fresh attempt would decide the same and
//!   the node decides at once (as the monitor does).
//! * Once a Parallel has decided at child `i`, it still asks children
//!   `i+1..N` (locations `drain`/`dret`) to process the observation, ignoring
//!   their answers, and leaves by the exit its counters tell (`m == M`: success)
//!   only then: every started node processes each observation completely
//!   (SEMANTICS.md 4), so a child that decides there by its own run is `Done`,
//!   one still running is `Halted`.
//!
//! # The end of the trace (`finish()`, SEMANTICS.md 4.2)
//!
//! The environment ends the trace right after the last observation, before any
//! time passes ([`add_trace_environment_with_finish`]): it sets the Boolean
//! `finished` and broadcasts `close!`. Every template has a *closing flag*:
//! `finished` in the root template, and in the template of a child of a
//! Parallel `P` the Boolean `closing_P`, which `P` clears when it starts and
//! sets for its closing pass.
//!
//! * A leaf waiting in `W` moves on `close?` (root template) or on its `tick`
//!   (child template) to its committed step location, as for an observation;
//!   there, if the closing flag is set, one edge takes the leaf's **closing
//!   decision**, the ternary value with `open` false: each temporal atom still
//!   `R` becomes `F` (`eventually`, `until`: no observed position of the window
//!   satisfied it) or `S` (`always`: none violated it), and the leaf's Boolean
//!   combination of its atoms is then decided. It depends on the waiting
//!   location only (no clock, no valuation), so the leaf stays deterministic:
//!   every other edge of the step location requires the flag to be clear.
//! * A node started while its template's closing flag is set (a hand-over or a
//!   restart during `finish()`) starts at the last position and processes the
//!   last observation (the valuation variables still hold it, and no time has
//!   passed); a leaf that would then wait takes its closing decision instead,
//!   at once. Decisions propagate up through the same exits as during an
//!   observation, so Sequence, Selector, Not, Timeout (its clock still reads
//!   `t_n - t_s <= b`), Retry and Repeat close by their own rules in committed
//!   locations.
//! * A Parallel `P` woken by `close?` (or by a `tick` while its own template's
//!   flag is set) makes a **closing pass**: it sets `closing_P` and asks its
//!   children in child order, so their closing decisions are counted in child
//!   order. A Parallel *started* during `finish()` first makes an ordinary pass
//!   with `closing_P` clear (every child processes the last observation, and the
//!   decisions there are counted first), and then, still undecided, a closing
//!   pass. After a closing pass every child has decided, so `P` has decided.
//!
//! Names come from node labels (or `n<pre-order index>` for unlabelled nodes),
//! propositions keep their names when they are identifiers, and every global
//! name is made unique and kept clear of the keywords of UPPAAL and TChecker.

use std::collections::BTreeMap;
use std::rc::Rc;

use super::AutomataError;
use super::leaf::{LeafError, LeafMachine, Outcome, XBound};
use super::model::*;
use crate::ternary::Ternary;
use crate::tree::{NodeId, NodeKind, Tree};

/// What taking an edge means for the statuses of the tree's nodes
/// (SEMANTICS.md 4): kept beside the network, never read by its semantics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum EdgeEvent {
    /// The node starts (its subtree is reset to idle first: a restart reports
    /// the current attempt).
    Start(NodeId),
    /// The node decides; its descendants still running are halted.
    Decide(NodeId, Ternary),
}

/// The events of every edge: `events[template][edge]` lists, in order, what
/// taking edge `edge` of [`Nta::templates`]`[template]` means for the tree.
pub type EdgeEvents = Vec<Vec<Vec<EdgeEvent>>>;

/// Converts a time bound to ticks of `unit`: `round(b / unit)` if
/// `|b - n·unit| <= 1e-9 · max(|b|, unit)` (SEMANTICS.md 5), else an error naming `what`.
pub fn to_ticks(b: f64, unit: f64, what: &str) -> Result<i64, AutomataError> {
    if !(unit > 0.0 && unit.is_finite()) {
        return Err(AutomataError::BadUnit(unit));
    }
    let q = b / unit;
    let n = q.round();
    if !n.is_finite() || n.abs() >= 9.0e15 {
        return Err(AutomataError::TooLarge(format!("{what} = {b} in ticks of {unit}")));
    }
    if (b - n * unit).abs() > 1e-9 * b.abs().max(unit) {
        return Err(AutomataError::TimeUnit { what: what.to_string(), bound: b, unit });
    }
    Ok(n as i64)
}

/// The exponent `e` of the lowest set bit of a finite nonzero double `b = m·2^e`.
fn low_bit_exponent(b: f64) -> i32 {
    let bits = b.abs().to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let mant = bits & ((1u64 << 52) - 1);
    let (m, e) = if exp == 0 { (mant, -1074) } else { (mant | (1u64 << 52), exp - 1075) };
    e + m.trailing_zeros() as i32
}

/// `2^e` as a double (for `-1074 <= e <= 1023`).
fn pow2(e: i32) -> f64 {
    if e >= -1022 { f64::from_bits(((e + 1023) as u64) << 52) } else { f64::from_bits(1u64 << (e + 1074)) }
}

/// Every time bound of the tree (interval bounds of its leaves, timeout bounds),
/// with a description of each.
fn time_bounds(tree: &Tree) -> Vec<(f64, String)> {
    let mut out = Vec::new();
    for (id, n) in tree.iter() {
        match n.kind() {
            NodeKind::Action(f) | NodeKind::Condition(f) => {
                for b in super::leaf::time_constants(f) {
                    out.push((b, format!("{id}: interval bound")));
                }
            }
            NodeKind::Timeout(b) => out.push((*b, format!("{id}: timeout bound"))),
            _ => {}
        }
    }
    out
}

/// The largest power of two of which every time bound of the tree is an
/// integer multiple: with it, clock constants in ticks are exact, and a
/// simulation compares clocks with the very bounds the monitor uses. `1` for a
/// tree without time bounds.
pub fn exact_time_unit(tree: &Tree) -> Result<f64, AutomataError> {
    let bounds = time_bounds(tree);
    let nonzero: Vec<&(f64, String)> = bounds.iter().filter(|(b, _)| *b != 0.0).collect();
    let Some(emin) = nonzero.iter().map(|(b, _)| low_bit_exponent(*b)).min() else {
        return Ok(1.0);
    };
    let unit = pow2(emin);
    for (b, what) in nonzero {
        if (b / unit).abs() >= 9.0e15 {
            return Err(AutomataError::TooLarge(format!("{what} = {b} in exact ticks of {unit}")));
        }
    }
    Ok(unit)
}

/// Words no generated name may be: every keyword of UTAP (the UPPAAL parser,
/// `keywords.cpp`: declarations, the new syntax, queries and built-in
/// functions, whatever the syntax mode), the one-letter tokens of its lexer
/// (`A`, `E`, `U`, `R`, `W`), the keywords and attribute keys of TChecker's
/// system and program languages, and a few more words of those languages.
const KEYWORDS: &[&str] = &[
    "A",
    "E",
    "IO",
    "M",
    "Pmax",
    "Pr",
    "R",
    "U",
    "W",
    "X",
    "abs",
    "acos",
    "acosh",
    "after_update",
    "and",
    "any",
    "asin",
    "asinh",
    "assert",
    "assign",
    "atan",
    "atan2",
    "atanh",
    "before_update",
    "bool",
    "bounds",
    "branchpoint",
    "break",
    "broadcast",
    "case",
    "cbrt",
    "ceil",
    "chan",
    "clock",
    "commit",
    "committed",
    "const",
    "continue",
    "control",
    "control_t",
    "copysign",
    "cos",
    "cosh",
    "deadlock",
    "default",
    "do",
    "double",
    "dynamic",
    "edge",
    "else",
    "erf",
    "erfc",
    "event",
    "exists",
    "exit",
    "exp",
    "exp2",
    "expm1",
    "fabs",
    "false",
    "fdim",
    "fint",
    "floor",
    "fma",
    "fmax",
    "fmin",
    "fmod",
    "for",
    "forall",
    "foreach",
    "fpclassify",
    "gantt",
    "guard",
    "hybrid",
    "hypot",
    "if",
    "ilogb",
    "imitate",
    "imply",
    "import",
    "inf",
    "init",
    "initial",
    "int",
    "invariant",
    "io",
    "isfinite",
    "isinf",
    "isnan",
    "isnormal",
    "isunordered",
    "labels",
    "ldexp",
    "lgamma",
    "ln",
    "loadStrategy",
    "location",
    "log",
    "log10",
    "log1p",
    "log2",
    "logb",
    "maxE",
    "maxPr",
    "meta",
    "minE",
    "minPr",
    "nextafter",
    "nop",
    "not",
    "numOf",
    "or",
    "pow",
    "priority",
    "probability",
    "process",
    "progress",
    "provided",
    "query",
    "random",
    "random_arcsine",
    "random_beta",
    "random_gamma",
    "random_normal",
    "random_poisson",
    "random_tri",
    "random_weibull",
    "return",
    "round",
    "sat",
    "saveStrategy",
    "scalar",
    "select",
    "signbit",
    "simulate",
    "simulation",
    "sin",
    "sinh",
    "spawn",
    "sqrt",
    "state",
    "strategy",
    "string",
    "struct",
    "sum",
    "sup",
    "switch",
    "sync",
    "system",
    "tan",
    "tanh",
    "template",
    "tgamma",
    "then",
    "trans",
    "true",
    "trunc",
    "typedef",
    "under",
    "urgent",
    "void",
    "while",
    "xor",
];

/// `true` for a word no generated name may be: a keyword of UPPAAL's parser
/// (UTAP) or of TChecker, in any of their syntaxes. The printers of other
/// crates use the same list, so that the model and its printed forms agree
/// on what a safe name is.
pub fn is_reserved(word: &str) -> bool {
    KEYWORDS.contains(&word)
}

/// Turns any text into an identifier: letters, digits and `_`, not starting
/// with a digit, never empty.
pub fn identifier(s: &str) -> String {
    let mut out: String = s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

#[derive(Default)]
struct Names {
    used: Vec<String>,
}

impl Names {
    fn fresh(&mut self, base: &str) -> String {
        let base = identifier(base);
        let taken = |n: &str, used: &[String]| used.iter().any(|u| u == n) || KEYWORDS.contains(&n);
        let mut name = base.clone();
        let mut i = 2;
        while taken(&name, &self.used) {
            name = format!("{base}_{i}");
            i += 1;
        }
        self.used.push(name.clone());
        name
    }
}

/// Where an edge goes: a location (with updates applied on the way, and a reply
/// a child template owes its parallel parent when it ends processing there), or
/// a test that chooses between two continuations.
#[derive(Clone, Debug)]
enum Cont {
    Go { loc: LocationId, updates: Vec<Update>, reply: Option<ChannelId>, events: Vec<EdgeEvent> },
    Split { cond: Constraint, yes: Rc<Cont>, no: Rc<Cont> },
}

impl Cont {
    fn go(loc: LocationId, updates: Vec<Update>) -> Cont {
        Cont::Go { loc, updates, reply: None, events: vec![] }
    }

    /// The same continuation, with `events` happening first on every branch.
    fn tagged(&self, events: &[EdgeEvent]) -> Cont {
        match self {
            Cont::Go { loc, updates, reply, events: more } => Cont::Go {
                loc: *loc,
                updates: updates.clone(),
                reply: *reply,
                events: events.iter().chain(more).copied().collect(),
            },
            Cont::Split { cond, yes, no } => {
                Cont::Split { cond: *cond, yes: Rc::new(yes.tagged(events)), no: Rc::new(no.tagged(events)) }
            }
        }
    }
}

/// The negation of a constraint we split on (clocks are non-negative, so
/// `z == 0` negates to `z > 0`).
fn negate(c: Constraint) -> Constraint {
    let flip = |op: CmpOp| match op {
        CmpOp::Lt => CmpOp::Ge,
        CmpOp::Le => CmpOp::Gt,
        CmpOp::Ge => CmpOp::Lt,
        CmpOp::Gt => CmpOp::Le,
        CmpOp::Eq => CmpOp::Ne,
        CmpOp::Ne => CmpOp::Eq,
    };
    match c {
        Constraint::Clock(cc) if cc.op == CmpOp::Eq && cc.bound == 0 => {
            Constraint::Clock(ClockConstraint { op: CmpOp::Gt, ..cc })
        }
        Constraint::Clock(cc) => Constraint::Clock(ClockConstraint { op: flip(cc.op), ..cc }),
        Constraint::Int { var, op, rhs } => Constraint::Int { var, op: flip(op), rhs },
        Constraint::Bool { var, value } => Constraint::Bool { var, value: !value },
    }
}

/// `false` if the guard can never hold (contradictory clock bounds on one
/// clock, or a Boolean required both ways).
fn satisfiable(g: &Guard) -> bool {
    // Per clock: the lower bound (value, strict) and the upper bound, if any.
    type Bounds = (i64, bool, Option<(i64, bool)>);
    let mut clocks: BTreeMap<ClockId, Bounds> = BTreeMap::new();
    for c in &g.0 {
        match *c {
            Constraint::Clock(cc) => {
                let e = clocks.entry(cc.clock).or_insert((0, false, None));
                let lower = |e: &mut Bounds, b: i64, strict: bool| {
                    if b > e.0 || (b == e.0 && strict) {
                        e.0 = b;
                        e.1 = strict;
                    }
                };
                let upper = |e: &mut Bounds, b: i64, strict: bool| match e.2 {
                    Some((u, s)) if u < b || (u == b && s) => {}
                    _ => e.2 = Some((b, strict)),
                };
                match cc.op {
                    CmpOp::Gt => lower(e, cc.bound, true),
                    CmpOp::Ge => lower(e, cc.bound, false),
                    CmpOp::Lt => upper(e, cc.bound, true),
                    CmpOp::Le => upper(e, cc.bound, false),
                    CmpOp::Eq => {
                        lower(e, cc.bound, false);
                        upper(e, cc.bound, false);
                    }
                    CmpOp::Ne => {}
                }
            }
            Constraint::Bool { var, value } => {
                if g.0.contains(&Constraint::Bool { var, value: !value }) {
                    return false;
                }
            }
            Constraint::Int { .. } => {}
        }
    }
    clocks.values().all(|&(lo, ls, up)| match up {
        None => true,
        Some((u, us)) => lo < u || (lo == u && !ls && !us),
    })
}

/// The exits of a node being compiled, and the checks that apply whenever it
/// ends processing an observation still running.
#[derive(Clone)]
struct Ctx {
    success: Cont,
    failure: Cont,
    /// Enclosing timeouts (outermost first): if the condition holds when a
    /// node ends an observation still running, go to the continuation.
    expiries: Vec<(Constraint, Cont)>,
    /// The reply owed when ending an observation still running (child templates).
    running: Option<ChannelId>,
}

impl Ctx {
    fn wait(&self, loc: LocationId, updates: Vec<Update>) -> Cont {
        let mut c = Cont::Go { loc, updates, reply: self.running, events: vec![] };
        for (cond, fail) in &self.expiries {
            c = Cont::Split { cond: *cond, yes: Rc::new(fail.clone()), no: Rc::new(c) };
        }
        c
    }

    /// The exits of a child whose decision `v` makes `id` decide `v` too.
    fn deciding(&self, id: NodeId) -> Ctx {
        Ctx {
            success: self.success.tagged(&[EdgeEvent::Decide(id, Ternary::Success)]),
            failure: self.failure.tagged(&[EdgeEvent::Decide(id, Ternary::Failure)]),
            ..self.clone()
        }
    }

    /// The exits of the child of `Not` node `id`.
    fn swapped(&self, id: NodeId) -> Ctx {
        Ctx {
            success: self.failure.tagged(&[EdgeEvent::Decide(id, Ternary::Failure)]),
            failure: self.success.tagged(&[EdgeEvent::Decide(id, Ternary::Success)]),
            ..self.clone()
        }
    }
}

/// The locations and declarations allocated for one node in its template.
#[derive(Clone, Debug)]
enum Alloc {
    /// Nothing of its own (Sequence, Selector, Not, single-child Parallel, one-attempt Retry/Repeat).
    None,
    Leaf {
        entry: LocationId,
        waits: Vec<(LocationId, LocationId)>,
        clock: Option<ClockId>,
        /// The clock of every hold atom of the leaf.
        holds: Vec<ClockId>,
    },
    Timeout {
        clock: ClockId,
        bound: i64,
    },
    Counter {
        var: VarId,
        clock: ClockId,
        last: i64,
    },
    Parallel {
        entry: LocationId,
        calls: Vec<(LocationId, LocationId)>,
        /// Children `1..N` asked once the Parallel has decided.
        drains: Vec<(LocationId, LocationId)>,
        wait: LocationId,
        m: VarId,
        k: VarId,
        /// `true` during the pass that closes the children.
        closing: VarId,
        run: ChannelId,
        children: Vec<ChildChannels>,
    },
}

#[derive(Clone, Copy, Debug)]
struct ChildChannels {
    tick: ChannelId,
    success: ChannelId,
    failure: ChannelId,
    running: ChannelId,
}

struct Tpl {
    name: String,
    node: NodeId,
    locations: Vec<Location>,
    edges: Vec<Edge>,
    events: Vec<Vec<EdgeEvent>>,
    trigger: ChannelId,
    /// The broadcast `close` channel, in the root template (children of a
    /// Parallel are closed by their parent's `tick`).
    closer: Option<ChannelId>,
    /// The Boolean that is `true` while the template is being closed:
    /// `finished` in the root template, the `closing` flag of the Parallel in
    /// a child template.
    closing: VarId,
    acks: BTreeMap<(LocationId, ChannelId), LocationId>,
}

impl Tpl {
    fn loc(&mut self, name: String, kind: LocationKind, node: Option<NodeId>, role: LocationRole) -> LocationId {
        let mut name = identifier(&name);
        if self.locations.iter().any(|l| l.name == name) {
            let mut i = 2;
            while self.locations.iter().any(|l| l.name == format!("{name}_{i}")) {
                i += 1;
            }
            name = format!("{name}_{i}");
        }
        self.locations.push(Location { name, kind, invariant: vec![], node, role });
        LocationId(self.locations.len() as u32 - 1)
    }

    fn edge(&mut self, source: LocationId, target: LocationId, guard: Guard, sync: Option<Sync>, updates: Vec<Update>) {
        self.edge_with(source, target, guard, sync, updates, vec![]);
    }

    fn edge_with(
        &mut self,
        source: LocationId,
        target: LocationId,
        guard: Guard,
        sync: Option<Sync>,
        updates: Vec<Update>,
        events: Vec<EdgeEvent>,
    ) {
        self.edges.push(Edge { source, target, guard, sync, updates });
        self.events.push(events);
    }

    /// The edges that wake `loc` up: the template's trigger and, in the root
    /// template, the end of the trace.
    fn wake(&mut self, loc: LocationId, target: LocationId) {
        self.edge(loc, target, Guard::always(), Some(Sync::receive(self.trigger)), vec![]);
        if let Some(close) = self.closer {
            self.edge(loc, target, Guard::always(), Some(Sync::receive(close)), vec![]);
        }
    }

    /// Emits the edges from `source` for every branch of `cont`.
    fn emit(&mut self, source: LocationId, guard: Guard, sync: Option<Sync>, updates: Vec<Update>, cont: &Cont) {
        match cont {
            Cont::Split { cond, yes, no } => {
                self.emit(source, guard.clone().with(*cond), sync, updates.clone(), yes);
                self.emit(source, guard.with(negate(*cond)), sync, updates, no);
            }
            Cont::Go { loc, updates: more, reply, events } => {
                if !satisfiable(&guard) {
                    return;
                }
                let mut ups = updates;
                ups.extend_from_slice(more);
                let ev = events.clone();
                match (reply, sync) {
                    (None, _) => self.edge_with(source, *loc, guard, sync, ups, ev),
                    (Some(r), None) => self.edge_with(source, *loc, guard, Some(Sync::send(*r)), ups, ev),
                    (Some(r), Some(_)) => {
                        let ack = self.ack(*loc, *r);
                        self.edge_with(source, ack, guard, sync, ups, ev);
                    }
                }
            }
        }
    }

    /// A committed location that sends `reply!` and moves on to `loc`.
    fn ack(&mut self, loc: LocationId, reply: ChannelId) -> LocationId {
        if let Some(&a) = self.acks.get(&(loc, reply)) {
            return a;
        }
        let l = &self.locations[loc.index()];
        let (name, node) = (format!("{}_ack", l.name), l.node);
        let a = self.loc(name, LocationKind::Committed, node, LocationRole::Step);
        self.edge(a, loc, Guard::always(), Some(Sync::send(reply)), vec![]);
        self.acks.insert((loc, reply), a);
        a
    }
}

struct Builder<'a> {
    tree: &'a Tree,
    unit: f64,
    names: Names,
    clocks: Vec<Clock>,
    vars: Vec<Var>,
    channels: Vec<Channel>,
    templates: Vec<Option<Template>>,
    props: Vec<VarId>,
    leaves: Vec<Option<LeafMachine>>,
    alloc: Vec<Alloc>,
    base: Vec<String>,
    /// The Boolean `finished`: set by the environment when the trace ends.
    finished: VarId,
    /// The broadcast channel on which the environment ends the trace.
    close: ChannelId,
    events: Vec<Option<Vec<Vec<EdgeEvent>>>>,
}

impl Builder<'_> {
    fn clock(&mut self, base: &str) -> ClockId {
        let name = self.names.fresh(base);
        self.clocks.push(Clock { name });
        ClockId(self.clocks.len() as u32 - 1)
    }

    fn var(&mut self, base: &str, kind: VarKind) -> VarId {
        let name = self.names.fresh(base);
        self.vars.push(Var { name, kind });
        VarId(self.vars.len() as u32 - 1)
    }

    fn channel(&mut self, base: &str, kind: ChannelKind) -> ChannelId {
        let name = self.names.fresh(base);
        self.channels.push(Channel { name, kind });
        ChannelId(self.channels.len() as u32 - 1)
    }

    fn ticks(&self, b: f64, what: impl FnOnce() -> String) -> Result<i64, AutomataError> {
        to_ticks(b, self.unit, &what())
    }

    /// Pass 1: allocates the locations and declarations of `id`'s subtree in
    /// `tpl`, in pre-order (children of a multi-child Parallel get their own
    /// templates later).
    fn allocate(&mut self, tpl: &mut Tpl, id: NodeId) -> Result<(), AutomataError> {
        let tree = self.tree;
        let node = tree.node(id);
        let base = self.base[id.index()].clone();
        let a = match node.kind() {
            NodeKind::Action(_) | NodeKind::Condition(_) => {
                let m = self.leaves[id.index()].as_ref().expect("leaves are compiled first");
                let nstates = m.states.len();
                let timed = m.timed;
                let nholds = if nstates > 0 { m.holds } else { 0 };
                let entry = tpl.loc(format!("{base}_entry"), LocationKind::Committed, Some(id), LocationRole::Entry);
                let waits = (0..nstates)
                    .map(|j| {
                        let suffix = if nstates == 1 { String::new() } else { j.to_string() };
                        let w =
                            tpl.loc(format!("{base}_wait{suffix}"), LocationKind::Normal, Some(id), LocationRole::Wait);
                        let p = tpl.loc(
                            format!("{base}_step{suffix}"),
                            LocationKind::Committed,
                            Some(id),
                            LocationRole::Step,
                        );
                        (w, p)
                    })
                    .collect();
                let clock = if timed && nstates > 0 { Some(self.clock(&format!("x_{base}"))) } else { None };
                let holds = (0..nholds).map(|_| self.clock(&format!("y_{base}"))).collect();
                Alloc::Leaf { entry, waits, clock, holds }
            }
            NodeKind::Timeout(b) => {
                let bound = self.ticks(*b, || format!("{id}: timeout bound"))?;
                Alloc::Timeout { clock: self.clock(&format!("to_{base}")), bound }
            }
            NodeKind::Retry(n) | NodeKind::Repeat(n) if *n >= 2 => {
                let max = i64::try_from(*n - 1).map_err(|_| AutomataError::TooLarge(format!("{id}: count {n}")))?;
                let var = self.var(&format!("r_{base}"), VarKind::Int { min: 0, max, init: 0 });
                Alloc::Counter { var, clock: self.clock(&format!("z_{base}")), last: max }
            }
            NodeKind::Parallel { success, failure } if node.children().len() >= 2 => {
                let entry = tpl.loc(format!("{base}_entry"), LocationKind::Committed, Some(id), LocationRole::Entry);
                // A committed location pair per child: ask it, take its answer.
                let mut step_pair = |ask: &str, answer: &str, i: usize| {
                    let mut step = |name: String| tpl.loc(name, LocationKind::Committed, Some(id), LocationRole::Step);
                    let c = step(format!("{base}_{ask}{i}"));
                    (c, step(format!("{base}_{answer}{i}")))
                };
                let calls = (0..node.children().len()).map(|i| step_pair("call", "ret", i)).collect();
                let drains = (1..node.children().len()).map(|i| step_pair("drain", "dret", i)).collect();
                let wait = tpl.loc(format!("{base}_wait"), LocationKind::Normal, Some(id), LocationRole::Wait);
                let m = self.var(&format!("m_{base}"), VarKind::Int { min: 0, max: *success as i64, init: 0 });
                let k = self.var(&format!("k_{base}"), VarKind::Int { min: 0, max: *failure as i64, init: 0 });
                let closing = self.var(&format!("closing_{base}"), VarKind::Bool { init: false });
                let run = self.channel(&format!("run_{base}"), ChannelKind::Broadcast);
                let children = node
                    .children()
                    .iter()
                    .map(|c| {
                        let cb = self.base[c.index()].clone();
                        ChildChannels {
                            tick: self.channel(&format!("tick_{cb}"), ChannelKind::Binary),
                            success: self.channel(&format!("success_{cb}"), ChannelKind::Binary),
                            failure: self.channel(&format!("failure_{cb}"), ChannelKind::Binary),
                            running: self.channel(&format!("running_{cb}"), ChannelKind::Binary),
                        }
                    })
                    .collect();
                self.alloc[id.index()] = Alloc::Parallel { entry, calls, drains, wait, m, k, closing, run, children };
                return Ok(());
            }
            _ => Alloc::None,
        };
        self.alloc[id.index()] = a;
        for &c in node.children() {
            self.allocate(tpl, c)?;
        }
        Ok(())
    }

    /// Where `id` starts: its entry location, the updates of its start, and
    /// the nodes started in this template (in pre-order; the children of a
    /// multi-child Parallel start in their own templates).
    fn start(&self, id: NodeId) -> (LocationId, Vec<Update>, Vec<EdgeEvent>) {
        let node = self.tree.node(id);
        let (l, u, mut e) = match &self.alloc[id.index()] {
            Alloc::Leaf { entry, .. } | Alloc::Parallel { entry, .. } => (*entry, vec![], vec![]),
            Alloc::Timeout { clock, .. } => {
                let (l, mut u, e) = self.start(node.children()[0]);
                u.insert(0, Update::ResetClock(*clock));
                (l, u, e)
            }
            Alloc::Counter { var, clock, .. } => {
                let (l, mut u, e) = self.start(node.children()[0]);
                u.splice(0..0, [Update::Int { var: *var, op: AssignOp::Set, value: 0 }, Update::ResetClock(*clock)]);
                (l, u, e)
            }
            Alloc::None => self.start(node.children()[0]),
        };
        e.insert(0, EdgeEvent::Start(id));
        (l, u, e)
    }

    fn start_cont(&self, id: NodeId) -> Cont {
        let (loc, updates, events) = self.start(id);
        Cont::Go { loc, updates, reply: None, events }
    }

    /// Pass 2: the edges of `id`'s subtree, with exits `ctx`.
    fn emit(&mut self, tpl: &mut Tpl, id: NodeId, ctx: &Ctx) -> Result<(), AutomataError> {
        use Ternary::{Failure, Success};
        let tree = self.tree;
        let node = tree.node(id);
        let children = node.children();
        // The template's closing flag is set: the trace has ended.
        let closing_now = Constraint::Bool { var: tpl.closing, value: true };
        match (node.kind(), self.alloc[id.index()].clone()) {
            (NodeKind::Action(_) | NodeKind::Condition(_), Alloc::Leaf { entry, waits, clock, holds }) => {
                let m = self.leaves[id.index()].clone().expect("compiled");
                let lit = |cube: &[(usize, bool)]| -> Guard {
                    Guard(
                        cube.iter()
                            .map(|&(i, value)| {
                                let p = tree.prop_index(&m.props[i]).expect("a tree lists its propositions");
                                Constraint::Bool { var: self.props[p], value }
                            })
                            .collect(),
                    )
                };
                let decided = |o: Outcome| -> Cont {
                    match o {
                        Outcome::Success => ctx.success.tagged(&[EdgeEvent::Decide(id, Success)]),
                        Outcome::Failure => ctx.failure.tagged(&[EdgeEvent::Decide(id, Failure)]),
                        Outcome::Stay(_) => unreachable!("a closed leaf decides"),
                    }
                };
                // At the entry, a leaf that keeps running waits for the next
                // observation, or, when the trace has ended (a start during
                // `finish()`), is closed at once.
                let target = |o: Outcome, resets: &[usize], at_entry: bool| -> Cont {
                    match o {
                        Outcome::Stay(j) => {
                            let mut ups = match (at_entry, clock) {
                                (true, Some(c)) => vec![Update::ResetClock(c)],
                                _ => vec![],
                            };
                            // The hold clocks of the counted starts made here.
                            ups.extend(resets.iter().map(|&h| Update::ResetClock(holds[h])));
                            let wait = ctx.wait(waits[j].0, ups);
                            if at_entry {
                                Cont::Split { cond: closing_now, yes: Rc::new(decided(m.closed[j])), no: Rc::new(wait) }
                            } else {
                                wait
                            }
                        }
                        o => decided(o),
                    }
                };
                for e in &m.entry {
                    tpl.emit(entry, lit(&e.cube), None, vec![], &target(e.outcome, &e.resets, true));
                }
                for (j, edges) in m.states.iter().enumerate() {
                    let (w, p) = waits[j];
                    tpl.wake(w, p);
                    // The end of the trace: decide with `open` false.
                    tpl.emit(p, Guard(vec![closing_now]), None, vec![], &decided(m.closed[j]));
                    for e in edges {
                        let mut g = lit(&e.cube);
                        let c = clock.expect("a leaf with states has a clock");
                        let on = |clock, xb: XBound| -> Result<Constraint, AutomataError> {
                            let bound = self.ticks(xb.bound, || format!("{id}: interval bound"))?;
                            Ok(Constraint::Clock(ClockConstraint { clock, op: xb.op, bound }))
                        };
                        let mut clocks = vec![negate(closing_now)];
                        for &xb in &e.clock {
                            clocks.push(on(c, xb)?);
                        }
                        for &(h, xb) in &e.holds {
                            clocks.push(on(holds[h], xb)?);
                        }
                        g.0.splice(0..0, clocks);
                        tpl.emit(p, g, None, vec![], &target(e.outcome, &e.resets, false));
                    }
                }
            }
            (NodeKind::Sequence | NodeKind::Selector, _) => {
                let seq = matches!(node.kind(), NodeKind::Sequence);
                let own = ctx.deciding(id);
                for (i, &c) in children.iter().enumerate() {
                    let next = if i + 1 < children.len() {
                        self.start_cont(children[i + 1])
                    } else if seq {
                        own.success.clone()
                    } else {
                        own.failure.clone()
                    };
                    let cctx =
                        if seq { Ctx { success: next, ..own.clone() } } else { Ctx { failure: next, ..own.clone() } };
                    self.emit(tpl, c, &cctx)?;
                }
            }
            (NodeKind::Not, _) => self.emit(tpl, children[0], &ctx.swapped(id))?,
            (NodeKind::Timeout(_), Alloc::Timeout { clock, bound }) => {
                let within = Constraint::Clock(ClockConstraint { clock, op: CmpOp::Le, bound });
                let own = ctx.deciding(id);
                let mut cctx = own.clone();
                cctx.success =
                    Cont::Split { cond: within, yes: Rc::new(own.success.clone()), no: Rc::new(own.failure.clone()) };
                cctx.expiries.push((negate(within), own.failure.clone()));
                self.emit(tpl, children[0], &cctx)?;
            }
            (NodeKind::Retry(_) | NodeKind::Repeat(_), Alloc::Counter { var, clock, last: max }) => {
                let retry = matches!(node.kind(), NodeKind::Retry(_));
                let own = ctx.deciding(id);
                let (loc, mut updates, events) = self.start(children[0]);
                updates.splice(0..0, [Update::Int { var, op: AssignOp::Add, value: 1 }, Update::ResetClock(clock)]);
                let again = Cont::Go { loc, updates, reply: None, events };
                let give_up = if retry { own.failure.clone() } else { own.success.clone() };
                let last = Constraint::Int { var, op: CmpOp::Ge, rhs: IntTerm::Const(max) };
                let here = Constraint::Clock(ClockConstraint { clock, op: CmpOp::Eq, bound: 0 });
                let counted = Cont::Split { cond: last, yes: Rc::new(give_up.clone()), no: Rc::new(again) };
                let on_end = Cont::Split { cond: here, yes: Rc::new(give_up), no: Rc::new(counted) };
                let cctx =
                    if retry { Ctx { failure: on_end, ..own.clone() } } else { Ctx { success: on_end, ..own.clone() } };
                self.emit(tpl, children[0], &cctx)?;
            }
            (
                NodeKind::Parallel { success, failure },
                Alloc::Parallel { entry, calls, drains, wait, m, k, closing, run, children: chans },
            ) => {
                let (mm, kk) = (*success as i64, *failure as i64);
                let own = ctx.deciding(id);
                let set0 = |v| Update::Int { var: v, op: AssignOp::Set, value: 0 };
                let flag = |value| Update::Bool { var: closing, value };
                tpl.edge(
                    entry,
                    calls[0].0,
                    Guard::always(),
                    Some(Sync::send(run)),
                    vec![set0(m), set0(k), flag(false)],
                );
                // A pass asks every child, in order, to process the observation;
                // when the template is being closed, a second pass (with
                // `closing` set) closes them (SEMANTICS.md 4.2: the closing
                // decisions count after those at the last observation).
                let closing_pass = Cont::go(calls[0].0, vec![flag(true)]);
                let cmp = |v, op, c| Constraint::Int { var: v, op, rhs: IntTerm::Const(c) };
                let inc = |v| Update::Int { var: v, op: AssignOp::Add, value: 1 };
                let recv = |c| Some(Sync::receive(c));
                // Once decided (`m == M` or `k == K`), the Parallel still asks
                // the remaining children, in order, to process the observation
                // (SEMANTICS.md 4: they may decide there by their own run), and
                // then leaves by the exit its counters tell. (A guard reads the
                // counters before the edge's updates: the decision at the last
                // child leaves at once by the exit of its value.)
                let exit = Cont::Split {
                    cond: cmp(m, CmpOp::Ge, mm),
                    yes: Rc::new(own.success.clone()),
                    no: Rc::new(own.failure.clone()),
                };
                let after = |i: usize, by: &Cont| {
                    if i + 1 < calls.len() { Cont::go(drains[i].0, vec![]) } else { by.clone() }
                };
                for (i, &(call, ret)) in calls.iter().enumerate() {
                    let ch = chans[i];
                    let next = if i + 1 < calls.len() {
                        Cont::go(calls[i + 1].0, vec![])
                    } else {
                        Cont::Split {
                            cond: closing_now,
                            yes: Rc::new(closing_pass.clone()),
                            no: Rc::new(ctx.wait(wait, vec![])),
                        }
                    };
                    tpl.edge(call, ret, Guard::always(), Some(Sync::send(ch.tick)), vec![]);
                    // Fig. 3c: below the threshold a result is counted; at
                    // `M - 1` (resp. `K - 1`) the next one decides.
                    for (v, th, chan, by) in [(m, mm, ch.success, &own.success), (k, kk, ch.failure, &own.failure)] {
                        let decided = after(i, by);
                        if th > 1 {
                            tpl.emit(ret, Guard(vec![cmp(v, CmpOp::Lt, th - 1)]), recv(chan), vec![inc(v)], &next);
                            tpl.emit(ret, Guard(vec![cmp(v, CmpOp::Ge, th - 1)]), recv(chan), vec![inc(v)], &decided);
                        } else {
                            tpl.emit(ret, Guard::always(), recv(chan), vec![inc(v)], &decided);
                        }
                    }
                    tpl.emit(ret, Guard::always(), recv(ch.running), vec![], &next);
                }
                for (j, &(call, ret)) in drains.iter().enumerate() {
                    let ch = chans[j + 1];
                    tpl.edge(call, ret, Guard::always(), Some(Sync::send(ch.tick)), vec![]);
                    let next = if j + 2 < calls.len() { Cont::go(drains[j + 1].0, vec![]) } else { exit.clone() };
                    for chan in [ch.success, ch.failure, ch.running] {
                        tpl.emit(ret, Guard::always(), recv(chan), vec![], &next);
                    }
                }
                match tpl.closer {
                    Some(close) => {
                        tpl.edge(wait, calls[0].0, Guard::always(), Some(Sync::receive(tpl.trigger)), vec![]);
                        tpl.edge(wait, calls[0].0, Guard::always(), Some(Sync::receive(close)), vec![flag(true)]);
                    }
                    None => {
                        let pass = Cont::Split {
                            cond: closing_now,
                            yes: Rc::new(closing_pass),
                            no: Rc::new(Cont::go(calls[0].0, vec![])),
                        };
                        tpl.emit(wait, Guard::always(), Some(Sync::receive(tpl.trigger)), vec![], &pass);
                    }
                }
                for (i, &c) in children.iter().enumerate() {
                    self.child_template(c, run, closing, chans[i])?;
                }
            }
            (NodeKind::Parallel { .. } | NodeKind::Retry(_) | NodeKind::Repeat(_), Alloc::None) => {
                self.emit(tpl, children[0], &ctx.deciding(id))?;
            }
            (k, a) => unreachable!("allocation {a:?} does not fit {}", k.keyword()),
        }
        Ok(())
    }

    fn reserve(&mut self) -> TemplateId {
        self.templates.push(None);
        self.events.push(None);
        TemplateId(self.templates.len() as u32 - 1)
    }

    fn new_tpl(&mut self, base: &str, node: NodeId, trigger: ChannelId, closing: VarId) -> Tpl {
        Tpl {
            name: self.names.fresh(&format!("T_{base}")),
            node,
            locations: vec![],
            edges: vec![],
            events: vec![],
            trigger,
            closer: None,
            closing,
            acks: BTreeMap::new(),
        }
    }

    fn finish_tpl(&mut self, id: TemplateId, tpl: Tpl, initial: LocationId) {
        self.templates[id.index()] = Some(Template {
            name: tpl.name,
            locations: tpl.locations,
            initial,
            edges: tpl.edges,
            node: Some(tpl.node),
        });
        self.events[id.index()] = Some(tpl.events);
    }

    /// The template of one child of a multi-child Parallel.
    fn child_template(
        &mut self,
        c: NodeId,
        run: ChannelId,
        closing: VarId,
        ch: ChildChannels,
    ) -> Result<(), AutomataError> {
        let tid = self.reserve();
        let base = self.base[c.index()].clone();
        let mut tpl = self.new_tpl(&base, c, ch.tick, closing);
        let idle = tpl.loc("idle".into(), LocationKind::Normal, None, LocationRole::Idle);
        self.allocate(&mut tpl, c)?;
        let done = tpl.loc("done".into(), LocationKind::Normal, None, LocationRole::Done);
        let done_ack = tpl.loc("done_ack".into(), LocationKind::Committed, None, LocationRole::Step);
        let ctx = Ctx {
            success: Cont::Go { loc: done, updates: vec![], reply: Some(ch.success), events: vec![] },
            failure: Cont::Go { loc: done, updates: vec![], reply: Some(ch.failure), events: vec![] },
            expiries: vec![],
            running: Some(ch.running),
        };
        let (l, u, e) = self.start(c);
        tpl.edge_with(idle, l, Guard::always(), Some(Sync::receive(ch.tick)), u, e);
        self.emit(&mut tpl, c, &ctx)?;
        tpl.edge(done, done_ack, Guard::always(), Some(Sync::receive(ch.tick)), vec![]);
        tpl.edge(done_ack, done, Guard::always(), Some(Sync::send(ch.running)), vec![]);
        // A restart of the Parallel finds the child anywhere but in the middle of
        // an observation: back to idle.
        for i in 0..tpl.locations.len() {
            let l = LocationId(i as u32);
            if l != idle && tpl.locations[i].kind == LocationKind::Normal {
                tpl.edge(l, idle, Guard::always(), Some(Sync::receive(run)), vec![]);
            }
        }
        self.finish_tpl(tid, tpl, idle);
        Ok(())
    }
}

/// Builds the network of `tree` with clock constants in ticks of `time_unit`
/// (every time bound must be an integer multiple of it, SEMANTICS.md 5), without
/// an environment (add one with [`add_trace_environment`] or
/// [`add_free_environment`]).
///
/// Fails if a leaf is outside the supported fragment (see the `leaf` module
/// documentation in [`crate::automata`]) or a bound is not a multiple of the unit.
pub fn build(tree: &Tree, time_unit: f64) -> Result<Nta, AutomataError> {
    build_with_events(tree, time_unit).map(|(nta, _)| nta)
}

/// [`build`], and the events of every edge: which nodes an edge starts and
/// decides (for the statuses a simulation reports, and for checks that ask
/// about single nodes).
pub fn build_with_events(tree: &Tree, time_unit: f64) -> Result<(Nta, EdgeEvents), AutomataError> {
    if !(time_unit > 0.0 && time_unit.is_finite()) {
        return Err(AutomataError::BadUnit(time_unit));
    }
    let mut leaves = Vec::with_capacity(tree.len());
    for (id, n) in tree.iter() {
        leaves.push(match n.kind() {
            NodeKind::Action(f) | NodeKind::Condition(f) => Some(LeafMachine::new(f).map_err(|e| match e {
                LeafError::Unsupported(subformula) => AutomataError::Unsupported { node: id, subformula },
                LeafError::TooLarge(s) => AutomataError::TooLarge(format!("{id}: {s}")),
            })?),
            _ => None,
        });
    }
    let mut names = Names::default();
    let props_names: Vec<String> = tree.props().iter().map(|p| names.fresh(p)).collect();
    let mut b = Builder {
        tree,
        unit: time_unit,
        names,
        clocks: vec![],
        vars: vec![],
        channels: vec![],
        templates: vec![],
        props: vec![],
        leaves,
        alloc: vec![Alloc::None; tree.len()],
        base: vec![],
        finished: VarId(0),
        close: ChannelId(0),
        events: vec![],
    };
    for name in props_names {
        b.vars.push(Var { name, kind: VarKind::Bool { init: false } });
        b.props.push(VarId(b.vars.len() as u32 - 1));
    }
    b.finished = b.var("finished", VarKind::Bool { init: false });
    // Node names: the label, else `n<index>`; unique among node names.
    let mut node_names = Names::default();
    b.base = tree.iter().map(|(id, n)| node_names.fresh(n.label().unwrap_or(&format!("n{}", id.0)))).collect();
    let observe = b.channel("obs", ChannelKind::Broadcast);
    b.close = b.channel("close", ChannelKind::Broadcast);
    let root = NodeId::ROOT;
    let tid = b.reserve();
    let base = b.base[0].clone();
    let mut tpl = b.new_tpl(&base, root, observe, b.finished);
    tpl.closer = Some(b.close);
    let idle = tpl.loc("idle".into(), LocationKind::Normal, None, LocationRole::Idle);
    b.allocate(&mut tpl, root)?;
    let success = tpl.loc("success".into(), LocationKind::Normal, None, LocationRole::Success);
    let failure = tpl.loc("failure".into(), LocationKind::Normal, None, LocationRole::Failure);
    let (l, u, e) = b.start(root);
    tpl.edge_with(idle, l, Guard::always(), Some(Sync::receive(observe)), u, e);
    let ctx =
        Ctx { success: Cont::go(success, vec![]), failure: Cont::go(failure, vec![]), expiries: vec![], running: None };
    b.emit(&mut tpl, root, &ctx)?;
    b.finish_tpl(tid, tpl, idle);
    let templates: Vec<Template> =
        b.templates.into_iter().map(|t| t.expect("every reserved template is built")).collect();
    let events: EdgeEvents = b.events.into_iter().map(|e| e.expect("every reserved template is built")).collect();
    let mut names = b.names;
    let system = templates
        .iter()
        .enumerate()
        .map(|(i, t)| Process {
            name: names.fresh(t.name.strip_prefix("T_").unwrap_or(&t.name)),
            template: TemplateId(i as u32),
        })
        .collect();
    let nta = Nta {
        time_unit,
        clocks: b.clocks,
        vars: b.vars,
        channels: b.channels,
        templates,
        system,
        interface: Interface {
            observe,
            props: b.props,
            root: TemplateId(0),
            success,
            failure,
            environment: None,
            close: b.close,
            finished: b.finished,
        },
    };
    debug_assert_eq!(nta.validate(), Ok(()));
    Ok((nta, events))
}

/// Adds an environment that may make any observation at any time (strictly
/// after the previous one), with any valuation of the propositions: for
/// checking a spec on its own (can it succeed, can it fail).
///
/// The environment sets the propositions one by one in committed locations,
/// then broadcasts `obs!`. It never ends the trace: what it reaches is what
/// the monitor reports before `finish()`.
pub fn add_free_environment(nta: &mut Nta) -> TemplateId {
    free_environment(nta, false)
}

/// [`add_free_environment`], and the environment may also end the trace at any
/// time after the first observation (without letting time pass after the last
/// one): it sets [`Interface::finished`] and broadcasts [`Interface::close`]
/// from a location `finish`, then stays in `finished`. What it reaches is then
/// also what the monitor reports after `finish()` (SEMANTICS.md 4.2).
pub fn add_free_environment_with_finish(nta: &mut Nta) -> TemplateId {
    free_environment(nta, true)
}

fn free_environment(nta: &mut Nta, finish: bool) -> TemplateId {
    let mut names = Names { used: all_names(nta) };
    let clock = ClockId(nta.clocks.len() as u32);
    nta.clocks.push(Clock { name: names.fresh("t_env") });
    let mut locations = Vec::new();
    let mut loc = |name: String, kind| {
        locations.push(Location { name, kind, invariant: vec![], node: None, role: LocationRole::Other });
        LocationId(locations.len() as u32 - 1)
    };
    let init = loc("init".into(), LocationKind::Normal);
    let ready = loc("ready".into(), LocationKind::Normal);
    let chain: Vec<LocationId> = nta
        .interface
        .props
        .iter()
        .map(|&p| loc(format!("set_{}", nta.vars[p.index()].name), LocationKind::Committed))
        .collect();
    let send = loc("send".into(), LocationKind::Committed);
    let first = chain.first().copied().unwrap_or(send);
    let mut edges = vec![
        Edge { source: init, target: first, guard: Guard::always(), sync: None, updates: vec![] },
        Edge {
            source: ready,
            target: first,
            guard: Guard(vec![Constraint::Clock(ClockConstraint { clock, op: CmpOp::Gt, bound: 0 })]),
            sync: None,
            updates: vec![],
        },
    ];
    for (i, &p) in nta.interface.props.iter().enumerate() {
        let next = chain.get(i + 1).copied().unwrap_or(send);
        for value in [true, false] {
            edges.push(Edge {
                source: chain[i],
                target: next,
                guard: Guard::always(),
                sync: None,
                updates: vec![Update::Bool { var: p, value }],
            });
        }
    }
    edges.push(Edge {
        source: send,
        target: ready,
        guard: Guard::always(),
        sync: Some(Sync::send(nta.interface.observe)),
        updates: vec![Update::ResetClock(clock)],
    });
    if finish {
        // `ready` may be left for `finish` at any time; `finish` is urgent, and
        // is entered only while no time has passed since the last observation.
        let urgent = Location {
            name: "finish".into(),
            kind: LocationKind::Urgent,
            invariant: vec![],
            node: None,
            role: LocationRole::Other,
        };
        locations.push(urgent);
        let fin = LocationId(locations.len() as u32 - 1);
        locations.push(Location {
            name: "finished".into(),
            kind: LocationKind::Normal,
            invariant: vec![],
            node: None,
            role: LocationRole::Other,
        });
        let done = LocationId(locations.len() as u32 - 1);
        edges.push(Edge {
            source: ready,
            target: fin,
            guard: Guard(vec![Constraint::Clock(ClockConstraint { clock, op: CmpOp::Eq, bound: 0 })]),
            sync: None,
            updates: vec![],
        });
        edges.push(closing_edge(nta, fin, done));
    }
    push_environment(nta, &mut names, locations, init, edges)
}

/// Adds an environment that plays the trace `times`, `valuations` (one
/// valuation per observation, in the order of [`Tree::props`]; missing entries
/// read `false`): observation `k` happens at `t_k - t_0` after the start, and
/// every time stamp must be an integer multiple of the network's time unit.
pub fn add_trace_environment(
    nta: &mut Nta,
    times: &[f64],
    valuations: &[Vec<bool>],
) -> Result<TemplateId, AutomataError> {
    trace_environment(nta, times, valuations, false)
}

/// [`add_trace_environment`], and then the end of the trace (`finish()`,
/// SEMANTICS.md 4.2): the location after the last observation is urgent, and
/// its edge to the final location `finished` sets [`Interface::finished`] and
/// broadcasts [`Interface::close`], once the network has come to rest and
/// before any time passes.
pub fn add_trace_environment_with_finish(
    nta: &mut Nta,
    times: &[f64],
    valuations: &[Vec<bool>],
) -> Result<TemplateId, AutomataError> {
    trace_environment(nta, times, valuations, true)
}

/// The edge that ends the trace.
fn closing_edge(nta: &Nta, source: LocationId, target: LocationId) -> Edge {
    Edge {
        source,
        target,
        guard: Guard::always(),
        sync: Some(Sync::send(nta.interface.close)),
        updates: vec![Update::Bool { var: nta.interface.finished, value: true }],
    }
}

fn trace_environment(
    nta: &mut Nta,
    times: &[f64],
    valuations: &[Vec<bool>],
    finish: bool,
) -> Result<TemplateId, AutomataError> {
    check_trace(times, valuations)?;
    let ticks: Vec<i64> = times
        .iter()
        .enumerate()
        .map(|(k, &t)| to_ticks(t, nta.time_unit, &format!("observation {k}: time stamp")))
        .collect::<Result<_, _>>()?;
    let mut names = Names { used: all_names(nta) };
    let clock = ClockId(nta.clocks.len() as u32);
    nta.clocks.push(Clock { name: names.fresh("t_env") });
    let mut locations = Vec::new();
    let mut edges = Vec::new();
    let at = |k: usize| ticks[k] - ticks[0];
    for k in 0..=times.len() {
        let invariant =
            if k < times.len() { vec![ClockConstraint { clock, op: CmpOp::Le, bound: at(k) }] } else { vec![] };
        locations.push(Location {
            name: format!("before{k}"),
            kind: LocationKind::Normal,
            invariant,
            node: None,
            role: LocationRole::Other,
        });
    }
    for (k, val) in valuations.iter().enumerate() {
        locations.push(Location {
            name: format!("obs{k}"),
            kind: LocationKind::Committed,
            invariant: vec![],
            node: None,
            role: LocationRole::Other,
        });
        let c = LocationId(locations.len() as u32 - 1);
        let updates = nta
            .interface
            .props
            .iter()
            .enumerate()
            .map(|(i, &p)| Update::Bool { var: p, value: val.get(i).copied().unwrap_or(false) })
            .collect();
        edges.push(Edge {
            source: LocationId(k as u32),
            target: c,
            guard: Guard(vec![Constraint::Clock(ClockConstraint { clock, op: CmpOp::Eq, bound: at(k) })]),
            sync: None,
            updates,
        });
        edges.push(Edge {
            source: c,
            target: LocationId(k as u32 + 1),
            guard: Guard::always(),
            sync: Some(Sync::send(nta.interface.observe)),
            updates: vec![],
        });
    }
    if finish {
        let last = LocationId(times.len() as u32);
        locations[last.index()].kind = LocationKind::Urgent;
        locations.push(Location {
            name: "finished".into(),
            kind: LocationKind::Normal,
            invariant: vec![],
            node: None,
            role: LocationRole::Other,
        });
        let done = LocationId(locations.len() as u32 - 1);
        edges.push(closing_edge(nta, last, done));
    }
    Ok(push_environment(nta, &mut names, locations, LocationId(0), edges))
}

pub(crate) fn check_trace(times: &[f64], valuations: &[Vec<bool>]) -> Result<(), AutomataError> {
    if times.len() != valuations.len() {
        return Err(AutomataError::Trace {
            position: times.len().min(valuations.len()),
            message: format!("{} time stamps but {} valuations", times.len(), valuations.len()),
        });
    }
    for (k, &t) in times.iter().enumerate() {
        let prev = if k == 0 { None } else { Some(times[k - 1]) };
        crate::trace::check_time(k, t, prev)
            .map_err(|e| AutomataError::Trace { position: k, message: e.to_string() })?;
    }
    Ok(())
}

fn all_names(nta: &Nta) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    v.extend(nta.clocks.iter().map(|c| c.name.clone()));
    v.extend(nta.vars.iter().map(|c| c.name.clone()));
    v.extend(nta.channels.iter().map(|c| c.name.clone()));
    v.extend(nta.templates.iter().map(|c| c.name.clone()));
    v.extend(nta.system.iter().map(|c| c.name.clone()));
    v
}

fn push_environment(
    nta: &mut Nta,
    names: &mut Names,
    locations: Vec<Location>,
    initial: LocationId,
    edges: Vec<Edge>,
) -> TemplateId {
    // A network has at most one environment: a new one replaces the old in place.
    let id = nta.interface.environment.unwrap_or(TemplateId(nta.templates.len() as u32));
    let name = names.fresh("Env");
    let pname = names.fresh("env");
    let t = Template { name, locations, initial, edges, node: None };
    let p = Process { name: pname, template: id };
    if id.index() < nta.templates.len() {
        nta.templates[id.index()] = t;
        nta.system[id.index()] = p;
    } else {
        nta.templates.push(t);
        nta.system.push(p);
    }
    nta.interface.environment = Some(id);
    id
}
