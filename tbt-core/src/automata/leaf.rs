//! Deterministic leaf automata generated from a leaf's formula.
//!
//! **Fragment.** A leaf formula is supported when every temporal operator in it
//! is one of
//!
//! * `eventually[a,b] p`, `always[a,b] p`, `p until[a,b] q` with `p`, `q`
//!   propositional (*simple* atoms);
//! * `eventually[a,b] always[0,d] p` and its dual `always[a,b] eventually[0,d] p`
//!   with `p` propositional (*hold* atoms: "within `[a,b]`, `p` starts to hold
//!   for `d`" and "throughout `[a,b]`, `p` comes within `d`");
//!
//! combined by `!`, `&&`, `||`, `->` with each other and with propositional
//! formulas. Every atom is evaluated at the leaf's start position `s`
//! (SEMANTICS.md 3.1), so one clock `x`, reset at the start, measures
//! `t_k - t_s` for all of them; each hold atom has one more clock `y` of its own.
//! Anything else is refused with an error naming the operator whose operand is
//! outside the fragment: a temporal operator over an `until`, over a Boolean
//! combination of temporal operators, three deep, or over an inner operator
//! whose interval does not start at `0` (`eventually[0,10] always[1,2] p`). The
//! last ones are refused because they have no exact finite automaton: in
//! `eventually[a,b] always[c,d] p` with `c > 0`, every observed position `l`
//! of the outer window opens an obligation on `[t_l + c, t_l + d]`, and an
//! obligation of a later `l` can survive a violation that kills an earlier
//! one (a false `p` at a time in `[t_l + c, t_{l'} + c)` for `l < l'`), so a
//! deterministic automaton must remember the time stamps of all pending
//! starts, and a window holds arbitrarily many observations.
//!
//! **Simple atoms.** Each atom has a value in `{R, S, F}`; a simple atom still
//! `R` at the observation `k` (clock value `x = t_k - t_s`, valuation `σ`)
//! becomes
//!
//! | atom | `S` if | `F` if | else |
//! | --- | --- | --- | --- |
//! | `eventually[a,b] p` | `a <= x <= b` and `p(σ)` | `x >= b` | `R` |
//! | `always[a,b] p` | `x >= b` (and not `F`) | `a <= x <= b` and `!p(σ)` | `R` |
//! | `p until[a,b] q` | `a <= x <= b` and `q(σ)` | `!p(σ)`, or `x >= b` | `R` |
//!
//! (conditions tried left to right), which is exactly the value of SEMANTICS.md
//! 3.1 on the prefix ending at `k`, with `open = x < b`. Propositional parts of
//! the leaf are atoms decided at the first observation.
//!
//! **Hold atoms.** Write `E = eventually[a,b] A` with `A = always[0,d] p`,
//! `W = {l : s <= l <= k, a <= t_l - t_s <= b}` its observed window, and call a
//! *run* a maximal block of consecutive observed positions where `p` holds. By
//! SEMANTICS.md 3.1, `V(A, l)` on the prefix ending at `k` is `F` if `p` fails
//! at some `l' >= l` with `t_{l'} - t_l <= d`, else `S` if `t_k - t_l >= d`,
//! else `R`; and `V(E, s)` is `S` if some `l` in `W` has `V(A, l) = S`, `F` if
//! all of them have `F` and `t_k - t_s >= b`, else `R`.
//!
//! * *Dominance.* Let `l0 < l` lie in one run and in `W`. If `V(A, l) = S`,
//!   then `V(A, l0) = S` already: the positions of `[t_{l0}, t_{l0} + d]` are
//!   those of the run from `l0` to `l` (where `p` holds) and some of
//!   `[t_l, t_l + d]` (where it holds too), and `t_k - t_{l0} >= t_k - t_l >= d`.
//!   If `V(A, l0) = F`, the failing position `l'` comes after the run, so
//!   `t_{l'} - t_l <= t_{l'} - t_{l0} <= d` and `V(A, l) = F` too. Positions
//!   where `p` fails have `V(A, l) = F` at once. So `V(E, s)` is decided by the
//!   *first position in `W` of each run* alone, its *counted start*, and since
//!   `W` is an interval of positions, runs are met one after the other: at most
//!   one counted start is pending at a time.
//! * *Construction.* The atom's state is its value and a flag `run`: a counted
//!   start `l0` is pending, and the clock `y` was reset at `l0`
//!   (`y = t_k - t_{l0}`). At the observation `k` (`x`, `y`, `σ`), with
//!   `P = p(σ)`:
//!   1. if `run` and (`y > d`, or `y == d` and `P`): `S` (position `k` is past the
//!      inner window, or its last point and satisfies `p`; every earlier
//!      position of the window satisfied `p`, else the run had ended);
//!   2. else if `run` and `P`: still pending (`y < d`);
//!   3. otherwise no counted start is pending (none was, or the run has just
//!      ended with `!P` at `y <= d`: that start is `F`); then if `P` and
//!      `a <= x <= b`, position `k` is a counted start (the first position of its
//!      run inside `W`, as no start of this run is pending): `run` is set and
//!      `y` reset (`V(A, k) = R`, as `d > 0`);
//!   4. else if `x >= b`: `F` (the window is closed, every counted start so far
//!      is `F`, and no later position is in `W`);
//!   5. else `R`, no run pending.
//!
//!   At the leaf's start `x = 0` and nothing is pending. Each step yields
//!   exactly `V(E, s)` on the prefix ending at `k`: `S` exactly when the pending
//!   counted start becomes `S` (case 1, by dominance the first `k` at which
//!   some `l` in `W` has `V(A, l) = S`), `F` exactly when the window is closed
//!   and no counted start is pending (case 4; a start still pending is `R`, so
//!   `V(E, s)` cannot be `F` before), `R` otherwise. The edge at `y == d` is
//!   where the observation at exactly `t_{l0} + d` lies inside the inner
//!   window and must satisfy `p`; one strictly after closes the window without
//!   reading `p`.
//! * *Closing.* With `open` false everywhere, `V(A, l)` is the conjunction of
//!   `p` over the observed positions of `[t_l, t_l + d]`: it is `S` for a
//!   pending counted start (no position since `l0` violated `p`), `F` for every
//!   other counted start, and dominance still holds. So the closing decision
//!   of a hold atom still `R` is `S` if `run` is set, `F` otherwise.
//! * *Dual.* `always[a,b] eventually[0,d] p` has, at every prefix and when
//!   closed, exactly the value `not V(eventually[a,b] always[0,d] !p)`
//!   (`not` exchanges `min` and `max` and fixes `R`): it is compiled as the
//!   negation of that hold atom.
//!
//! **The product.** The leaf's value is the ternary combination of its atoms;
//! the leaf decides at the first observation where that value is not `R`. The
//! states of the automaton are the reachable vectors of atom states whose
//! combination is `R`. Its edges are obtained by enumerating the clock regions
//! of `x` over the constants `{0, a, b, ...}` of the atoms, the regions of
//! every pending hold clock `y` over `{0, d}` (`y < d`, `y == d`, `y > d`;
//! `y > 0`, as time stamps increase), and the valuations of the leaf's
//! propositions; regions with `y > x` are impossible (`y` is reset at or after
//! the start) and are left out. Adjacent regions of `x` with the same
//! behaviour are merged into one clock interval, and the valuations into
//! disjoint cubes, so that the guards leaving a location are pairwise exclusive
//! and cover every possible case: the automaton is deterministic and reacts to
//! every observation. An edge that keeps the leaf running resets the clocks of
//! the counted starts it makes.
//!
//! **Closing.** For every waiting state the automaton also records the
//! decision when the trace ends there (`finish()`, `open` false): every simple
//! atom still `R` becomes `F` for `eventually` and `until` and `S` for `always`
//! (the window's observed positions decided nothing, and no later one will
//! come), every hold atom as above, and the leaf's combination of its atoms is
//! then `S` or `F`.
//!
//! Here are the atoms and the machine's construction; the clock's regions
//! and their constraints are in `leaf/regions.rs`, the guards cut from an
//! outcome table in `leaf/cubes.rs`, and the machines built once per shape
//! of leaf in `leaf/shapes.rs`.

use std::cmp::Ordering;

use crate::formula::{Formula, Interval};
use crate::ternary::Ternary::{self, Failure, Running, Success};

mod cubes;
mod regions;
mod shapes;

use cubes::{bits, cubes};
use regions::{feasible, interval, region_cmp};
pub(crate) use shapes::Shapes;

/// The largest number of distinct propositions one leaf may use (its edges
/// enumerate their valuations).
pub const MAX_LEAF_PROPS: usize = 16;

/// The largest number of states of one leaf automaton.
pub const MAX_LEAF_STATES: usize = 4096;

/// The largest number of hold atoms (`eventually[a,b] always[0,d] p`, `always[a,b]
/// eventually[0,d] p`) in one leaf: each has a clock, and the edges of a
/// location enumerate the regions of the clocks pending there.
pub const MAX_LEAF_HOLDS: usize = 6;

#[derive(Clone, Debug)]
enum Atom {
    Now(Formula),
    Eventually(Interval, Formula),
    Always(Interval, Formula),
    Until(Interval, Formula, Formula),
    /// `eventually[outer] always[0,d] p`; the clock of the atom is the index of
    /// the atom among the hold atoms of the leaf.
    Hold {
        outer: Interval,
        d: f64,
        p: Formula,
        clock: usize,
    },
}

/// The state of an atom: its value, and for a hold atom whether a counted
/// start is pending (its clock then measures the time since that start).
type AtomState = (Ternary, bool);

#[derive(Clone, Debug)]
enum Skeleton {
    Atom(usize),
    Not(Box<Skeleton>),
    And(Vec<Skeleton>),
    Or(Vec<Skeleton>),
    Implies(Box<Skeleton>, Box<Skeleton>),
}

impl Skeleton {
    fn eval(&self, v: &[AtomState]) -> Ternary {
        match self {
            Skeleton::Atom(i) => v[*i].0,
            Skeleton::Not(s) => !s.eval(v),
            Skeleton::And(xs) => Ternary::min_of(xs.iter().map(|x| x.eval(v))),
            Skeleton::Or(xs) => Ternary::max_of(xs.iter().map(|x| x.eval(v))),
            Skeleton::Implies(a, b) => a.eval(v).implies(b.eval(v)),
        }
    }
}

/// Why a formula has no leaf automaton.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LeafError {
    /// The subformula (a temporal operator) whose operand is outside the fragment.
    Unsupported(String),
    /// Too many propositions, hold atoms or states.
    TooLarge(LeafLimit),
}

/// Which limit of a leaf automaton a formula exceeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LeafLimit {
    /// It reads this many propositions (more than [`MAX_LEAF_PROPS`]).
    Propositions(usize),
    /// It has this many hold atoms (more than [`MAX_LEAF_HOLDS`]).
    NestedOperators(usize),
    /// It needs more than [`MAX_LEAF_STATES`] states.
    Locations,
}

/// What an edge of a leaf automaton does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// The leaf decides `Success`.
    Success,
    /// The leaf decides `Failure`.
    Failure,
    /// The leaf keeps running in this state.
    Stay(usize),
}

/// A clock constraint, with a bound in the spec's time unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ClockBound {
    pub op: crate::automata::CmpOp,
    pub bound: f64,
}

/// One edge of a leaf automaton.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LeafEdge {
    /// Conjunction of constraints on the leaf clock (empty at the entry).
    pub clock: Vec<ClockBound>,
    /// Conjunction of constraints on hold clocks `(hold index, constraint)`.
    pub holds: Vec<(usize, ClockBound)>,
    /// Conjunction of literals `(index of the proposition in the order of first occurrence in the leaf's formula, [`Formula::props`], value)`.
    pub cube: Vec<(usize, bool)>,
    /// The hold clocks reset on the edge (only when the leaf keeps running).
    pub resets: Vec<usize>,
    /// Where it goes.
    pub outcome: Outcome,
}

/// A leaf automaton: an entry (the first observation, clock zero) and states
/// that wait for the next observation.
#[derive(Clone, Debug)]
pub(crate) struct LeafMachine {
    /// `true` if some atom is temporal (the leaf needs a clock).
    pub timed: bool,
    /// The number of hold atoms (one more clock each).
    pub holds: usize,
    /// Edges of the entry (evaluated at the start, clock zero).
    pub entry: Vec<LeafEdge>,
    /// For every waiting state, the edges taken at the next observation.
    pub states: Vec<Vec<LeafEdge>>,
    /// For every waiting state, the decision when the trace ends there
    /// (`finish()`, `open` false): never [`Outcome::Stay`].
    pub closed: Vec<Outcome>,
}

fn eval_prop(f: &Formula, props: &[String], sigma: u32) -> bool {
    let val = |p: &str| {
        let i = props.iter().position(|q| q == p).expect("a leaf lists its propositions");
        sigma >> i & 1 == 1
    };
    fn go(f: &Formula, val: &dyn Fn(&str) -> bool) -> bool {
        match f {
            Formula::True => true,
            Formula::False => false,
            Formula::Prop(p) => val(p),
            Formula::Not(x) => !go(x, val),
            Formula::And(xs) => xs.iter().all(|x| go(x, val)),
            Formula::Or(xs) => xs.iter().any(|x| go(x, val)),
            Formula::Implies(a, b) => !go(a, val) || go(b, val),
            _ => unreachable!("only propositional formulas are evaluated pointwise"),
        }
    }
    go(f, &val)
}

fn skeleton(f: &Formula, atoms: &mut Vec<Atom>) -> Result<Skeleton, LeafError> {
    let holds = atoms.iter().filter(|a| matches!(a, Atom::Hold { .. })).count();
    let mut push = |a: Atom| {
        atoms.push(a);
        Ok(Skeleton::Atom(atoms.len() - 1))
    };
    if f.is_propositional() {
        return push(Atom::Now(f.clone()));
    }
    let unsupported = || Err(LeafError::Unsupported(f.to_string()));
    match f {
        Formula::Not(x) => Ok(Skeleton::Not(Box::new(skeleton(x, atoms)?))),
        Formula::And(xs) => Ok(Skeleton::And(xs.iter().map(|x| skeleton(x, atoms)).collect::<Result<_, _>>()?)),
        Formula::Or(xs) => Ok(Skeleton::Or(xs.iter().map(|x| skeleton(x, atoms)).collect::<Result<_, _>>()?)),
        Formula::Implies(a, b) => Ok(Skeleton::Implies(Box::new(skeleton(a, atoms)?), Box::new(skeleton(b, atoms)?))),
        Formula::Eventually(i, x) if x.is_propositional() => push(Atom::Eventually(*i, (**x).clone())),
        Formula::Always(i, x) if x.is_propositional() => push(Atom::Always(*i, (**x).clone())),
        Formula::Until(i, l, r) if l.is_propositional() && r.is_propositional() => {
            push(Atom::Until(*i, (**l).clone(), (**r).clone()))
        }
        Formula::Eventually(i, x) => match &**x {
            Formula::Always(j, p) if j.lo() == 0.0 && p.is_propositional() => {
                push(Atom::Hold { outer: *i, d: j.hi(), p: (**p).clone(), clock: holds })
            }
            _ => unsupported(),
        },
        Formula::Always(i, x) => match &**x {
            // `always[a,b] eventually[0,d] p` is `!eventually[a,b] always[0,d] !p`.
            Formula::Eventually(j, p) if j.lo() == 0.0 && p.is_propositional() => {
                let atom = push(Atom::Hold { outer: *i, d: j.hi(), p: (**p).clone().not(), clock: holds })?;
                Ok(Skeleton::Not(Box::new(atom)))
            }
            _ => unsupported(),
        },
        _ => unsupported(),
    }
}

/// The time constants of the temporal operators of a supported formula.
pub(crate) fn time_constants(f: &Formula) -> Vec<f64> {
    let mut out = Vec::new();
    fn go(f: &Formula, out: &mut Vec<f64>) {
        match f {
            Formula::Eventually(i, _) | Formula::Always(i, _) | Formula::Until(i, _, _) => {
                out.push(i.lo());
                out.push(i.hi());
            }
            _ => {}
        }
        for c in f.children() {
            go(c, out);
        }
    }
    go(f, &mut out);
    out
}

/// What one observation does to the leaf: the outcome, and the hold clocks
/// reset (a bit per hold atom; none when the leaf decides).
type Reaction = (Outcome, u32);

type IndexOf<'a> = dyn FnMut(Vec<AtomState>, &mut Vec<Vec<AtomState>>) -> usize + 'a;

/// The value of an atom still `R` after the last observation, once the trace
/// is closed (`open` false, SEMANTICS.md 3.1): no observed position of the
/// window decided it, so the window's contributions are all `F` for
/// `eventually` and `until` and all `S` for `always` (empty sets included); a
/// hold atom succeeds exactly when a counted start is pending.
fn close_atom(atom: &Atom, cur: AtomState) -> Ternary {
    match (atom, cur.0) {
        (_, Success | Failure) => cur.0,
        (Atom::Eventually(..) | Atom::Until(..), Running) => Failure,
        (Atom::Always(..), Running) => Success,
        (Atom::Hold { .. }, Running) => Ternary::from_bool(cur.1),
        (Atom::Now(_), Running) => unreachable!("propositional atoms are decided at the first observation"),
    }
}

/// One atom at one observation: its next state, and whether its hold clock is
/// reset. `y` is the region of the atom's hold clock against `d` when a
/// counted start is pending.
fn step_atom(
    atom: &Atom,
    cur: AtomState,
    region: usize,
    consts: &[f64],
    y: Option<Ordering>,
    props: &[String],
    sigma: u32,
) -> (AtomState, bool) {
    if cur.0 != Running {
        return (cur, false);
    }
    let cmp = |c: f64| region_cmp(region, consts, c);
    let in_window = |i: &Interval| cmp(i.lo()) != Ordering::Less && cmp(i.hi()) != Ordering::Greater;
    let closed = |i: &Interval| cmp(i.hi()) != Ordering::Less;
    let value = match atom {
        Atom::Now(f) => Ternary::from_bool(eval_prop(f, props, sigma)),
        Atom::Eventually(i, p) => {
            if in_window(i) && eval_prop(p, props, sigma) {
                Success
            } else if closed(i) {
                Failure
            } else {
                Running
            }
        }
        Atom::Always(i, p) => {
            if in_window(i) && !eval_prop(p, props, sigma) {
                Failure
            } else if closed(i) {
                Success
            } else {
                Running
            }
        }
        Atom::Until(i, p, q) => {
            if in_window(i) && eval_prop(q, props, sigma) {
                Success
            } else if !eval_prop(p, props, sigma) || closed(i) {
                Failure
            } else {
                Running
            }
        }
        Atom::Hold { outer, p, .. } => {
            let now = eval_prop(p, props, sigma);
            if cur.1 {
                let y = y.expect("a pending start has a clock region");
                if y == Ordering::Greater || (y == Ordering::Equal && now) {
                    return ((Success, false), false);
                }
                if now {
                    return ((Running, true), false);
                }
            }
            if now && in_window(outer) {
                return ((Running, true), true);
            }
            if closed(outer) { Failure } else { Running }
        }
    };
    ((value, false), false)
}

/// The constants of the leaf clock: `0` and the bounds of every atom's window.
fn leaf_constants(atoms: &[Atom]) -> Vec<f64> {
    let mut consts = vec![0.0];
    for a in atoms {
        match a {
            Atom::Now(_) => {}
            Atom::Eventually(i, _) | Atom::Always(i, _) | Atom::Until(i, _, _) | Atom::Hold { outer: i, .. } => {
                consts.extend([i.lo(), i.hi()]);
            }
        }
    }
    consts.sort_by(f64::total_cmp);
    consts.dedup();
    consts
}

impl LeafMachine {
    /// Builds the automaton of `f`, or says why not.
    pub(crate) fn new(f: &Formula) -> Result<LeafMachine, LeafError> {
        let mut atoms = Vec::new();
        let skel = skeleton(f, &mut atoms)?;
        let props: Vec<String> = f.props().into_iter().map(str::to_string).collect();
        if props.len() > MAX_LEAF_PROPS {
            return Err(LeafError::TooLarge(LeafLimit::Propositions(props.len())));
        }
        // `(atom index, d)` of every hold atom, by hold index.
        let holds: Vec<(usize, f64)> = atoms
            .iter()
            .enumerate()
            .filter_map(|(i, a)| match a {
                Atom::Hold { d, .. } => Some((i, *d)),
                _ => None,
            })
            .collect();
        if holds.len() > MAX_LEAF_HOLDS {
            return Err(LeafError::TooLarge(LeafLimit::NestedOperators(holds.len())));
        }
        let consts = leaf_constants(&atoms);
        let timed = atoms.iter().any(|a| !matches!(a, Atom::Now(_)));
        let nval = 1u32 << props.len();
        let mut vectors: Vec<Vec<AtomState>> = Vec::new();
        let mut index_of =
            |v: Vec<AtomState>, vectors: &mut Vec<Vec<AtomState>>| match vectors.iter().position(|w| *w == v) {
                Some(i) => i,
                None => {
                    vectors.push(v);
                    vectors.len() - 1
                }
            };
        // Outcome table of one (state, region of x, regions of the pending hold
        // clocks): one act per valuation.
        let table = |v: &[AtomState],
                     region: usize,
                     ys: &[(usize, f64, Ordering)],
                     vectors: &mut Vec<Vec<AtomState>>,
                     index_of: &mut IndexOf<'_>| {
            (0..nval)
                .map(|sigma| {
                    let mut resets = 0u32;
                    let next: Vec<AtomState> = atoms
                        .iter()
                        .zip(v)
                        .map(|(a, &cur)| {
                            let y = match a {
                                Atom::Hold { clock, .. } => ys.iter().find(|(h, ..)| h == clock).map(|&(.., ord)| ord),
                                _ => None,
                            };
                            let (st, reset) = step_atom(a, cur, region, &consts, y, &props, sigma);
                            if let (true, Atom::Hold { clock, .. }) = (reset, a) {
                                resets |= 1 << clock;
                            }
                            st
                        })
                        .collect();
                    match skel.eval(&next) {
                        Success => (Outcome::Success, 0),
                        Failure => (Outcome::Failure, 0),
                        Running => (Outcome::Stay(index_of(next, vectors)), resets),
                    }
                })
                .collect::<Vec<Reaction>>()
        };
        let start = vec![(Running, false); atoms.len()];
        let t0 = table(&start, 0, &[], &mut vectors, &mut index_of);
        let entry = cubes(&t0, props.len())
            .into_iter()
            .map(|(cube, (outcome, resets))| LeafEdge {
                clock: vec![],
                holds: vec![],
                cube,
                resets: bits(resets),
                outcome,
            })
            .collect();
        let mut states = Vec::new();
        let last = 2 * (consts.len() - 1) + 1;
        while states.len() < vectors.len() {
            if vectors.len() > MAX_LEAF_STATES {
                return Err(LeafError::TooLarge(LeafLimit::Locations));
            }
            let v = vectors[states.len()].clone();
            // The hold atoms with a pending start, whose clock regions matter.
            let pending: Vec<(usize, f64)> =
                holds.iter().enumerate().filter(|(_, (a, _))| v[*a].1).map(|(h, &(_, d))| (h, d)).collect();
            let mut edges = Vec::new();
            let ords = [Ordering::Less, Ordering::Equal, Ordering::Greater];
            for combo in 0..3usize.pow(pending.len() as u32) {
                let ys: Vec<(usize, f64, Ordering)> = pending
                    .iter()
                    .enumerate()
                    .map(|(i, &(h, d))| (h, d, ords[combo / 3usize.pow(i as u32) % 3]))
                    .collect();
                let tables: Vec<Option<Vec<Reaction>>> = (1..=last)
                    .map(|r| feasible(r, &consts, &ys).then(|| table(&v, r, &ys, &mut vectors, &mut index_of)))
                    .collect();
                let holds_guard: Vec<(usize, ClockBound)> = ys
                    .iter()
                    .map(|&(h, d, ord)| {
                        let op = match ord {
                            Ordering::Less => crate::automata::CmpOp::Lt,
                            Ordering::Equal => crate::automata::CmpOp::Eq,
                            Ordering::Greater => crate::automata::CmpOp::Gt,
                        };
                        (h, ClockBound { op, bound: d })
                    })
                    .collect();
                // Groups of adjacent regions with the same table; impossible
                // regions join any group.
                let mut r = 0;
                while r < tables.len() {
                    let mut s = r;
                    let mut rep = tables[r].as_ref();
                    while s + 1 < tables.len() {
                        match (rep, tables[s + 1].as_ref()) {
                            (_, None) => {}
                            (None, Some(t)) => rep = Some(t),
                            (Some(a), Some(b)) if a == b => {}
                            _ => break,
                        }
                        s += 1;
                    }
                    if let Some(t) = rep {
                        let clock = interval(r + 1, s + 1, &consts);
                        for (cube, (outcome, resets)) in cubes(t, props.len()) {
                            edges.push(LeafEdge {
                                clock: clock.clone(),
                                holds: holds_guard.clone(),
                                cube,
                                resets: bits(resets),
                                outcome,
                            });
                        }
                    }
                    r = s + 1;
                }
            }
            states.push(edges);
        }
        let closed = vectors
            .iter()
            .map(|v| {
                let end: Vec<AtomState> = atoms.iter().zip(v).map(|(a, &cur)| (close_atom(a, cur), false)).collect();
                match skel.eval(&end) {
                    Success => Outcome::Success,
                    Failure => Outcome::Failure,
                    Running => unreachable!("every atom is decided once the trace is closed"),
                }
            })
            .collect();
        Ok(LeafMachine { timed, holds: holds.len(), entry, states, closed })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(n: &str) -> Formula {
        Formula::prop(n)
    }

    #[test]
    fn eventually_has_one_waiting_state() {
        let m = LeafMachine::new(&Formula::eventually(0.0, 3.0, p("p")).unwrap()).unwrap();
        assert!(m.timed);
        assert_eq!(m.states.len(), 1);
        // entry: p -> S, !p -> wait
        assert_eq!(m.entry.len(), 2);
        let edge = |cube, outcome| LeafEdge { clock: vec![], holds: vec![], cube, resets: vec![], outcome };
        assert_eq!(m.entry[0], edge(vec![(0, true)], Outcome::Success));
        assert_eq!(m.entry[1], edge(vec![(0, false)], Outcome::Stay(0)));
        // x < 3: p -> S, !p -> wait; x == 3: p -> S, !p -> F; x > 3: F
        assert_eq!(m.states[0].len(), 5);
    }

    #[test]
    fn closing_decides_every_waiting_state() {
        // Waiting eventually: F; waiting always: S; waiting until: F.
        for (f, want) in [
            (Formula::eventually(0.0, 3.0, p("p")).unwrap(), Outcome::Failure),
            (Formula::always(0.0, 3.0, p("p")).unwrap(), Outcome::Success),
            (Formula::until(p("p"), 0.0, 3.0, p("q")).unwrap(), Outcome::Failure),
        ] {
            let m = LeafMachine::new(&f).unwrap();
            assert_eq!(m.closed, [want], "{f}");
        }
        // eventually p || always q: the state where both run closes S (always);
        // the state where only the eventually runs (q failed) closes F.
        let f = Formula::eventually(0.0, 3.0, p("p")).unwrap().or(Formula::always(0.0, 3.0, p("q")).unwrap());
        let m = LeafMachine::new(&f).unwrap();
        assert_eq!(m.closed.len(), m.states.len());
        let mut got = m.closed.clone();
        got.sort_by_key(|o| matches!(o, Outcome::Success));
        assert_eq!(got, [Outcome::Failure, Outcome::Success]);
    }

    #[test]
    fn propositional_leaf_has_no_state() {
        let m = LeafMachine::new(&p("a").and(p("b").not())).unwrap();
        assert!(!m.timed);
        assert!(m.states.is_empty());
        let outs: Vec<_> = m.entry.iter().map(|e| (e.cube.clone(), e.outcome)).collect();
        assert_eq!(
            outs,
            [
                (vec![(0, true), (1, true)], Outcome::Failure),
                (vec![(0, true), (1, false)], Outcome::Success),
                (vec![(0, false)], Outcome::Failure)
            ]
        );
    }

    #[test]
    fn nested_operators_outside_the_fragment_are_refused_by_name() {
        let refused = [
            // The inner window does not start at 0.
            Formula::eventually(0.0, 10.0, Formula::always(1.0, 2.0, p("p")).unwrap()).unwrap(),
            Formula::always(0.0, 10.0, Formula::eventually(0.5, 2.0, p("p")).unwrap()).unwrap(),
            // Same operator twice, until inside, Boolean combination inside.
            Formula::eventually(0.0, 10.0, Formula::eventually(0.0, 2.0, p("p")).unwrap()).unwrap(),
            Formula::eventually(0.0, 10.0, Formula::until(p("p"), 0.0, 2.0, p("q")).unwrap()).unwrap(),
            Formula::eventually(0.0, 10.0, Formula::always(0.0, 2.0, p("p")).unwrap().and(p("q"))).unwrap(),
            Formula::until(p("q"), 0.0, 10.0, Formula::always(0.0, 2.0, p("p")).unwrap()).unwrap(),
        ];
        for f in refused {
            let g = p("q").or(f.clone());
            assert_eq!(LeafMachine::new(&g).unwrap_err(), LeafError::Unsupported(f.to_string()), "{g}");
        }
        // Three deep: the outer operator is named.
        let deep = Formula::eventually(
            0.0,
            10.0,
            Formula::always(0.0, 2.0, Formula::eventually(0.0, 1.0, p("p")).unwrap()).unwrap(),
        )
        .unwrap();
        assert_eq!(LeafMachine::new(&deep).unwrap_err(), LeafError::Unsupported(deep.to_string()));
    }

    fn hold(a: f64, b: f64, d: f64) -> Formula {
        Formula::eventually(a, b, Formula::always(0.0, d, p("p")).unwrap()).unwrap()
    }

    #[test]
    fn a_hold_has_a_waiting_and_a_pending_state() {
        let m = LeafMachine::new(&hold(0.0, 50.0, 2.0)).unwrap();
        assert_eq!((m.holds, m.states.len()), (1, 2));
        // Entry: p starts a run (the hold clock is reset), !p waits with none.
        let e: Vec<_> = m.entry.iter().map(|e| (e.cube.clone(), e.resets.clone(), e.outcome)).collect();
        // (State 0 waits with no run, state 1 has one pending.)
        assert_eq!(e, [(vec![(0, true)], vec![0], Outcome::Stay(1)), (vec![(0, false)], vec![], Outcome::Stay(0))]);
        // Closing: a pending run succeeds, none pending fails.
        assert_eq!(m.closed, [Outcome::Failure, Outcome::Success]);
        // The pending state: y > 2 succeeds whatever p; y == 2 succeeds with p.
        use crate::automata::CmpOp::*;
        let pending = &m.states[1];
        let past: Vec<_> = pending.iter().filter(|e| e.holds == [(0, ClockBound { op: Gt, bound: 2.0 })]).collect();
        assert_eq!(past.len(), 1);
        assert_eq!((past[0].clock.clone(), past[0].cube.clone(), past[0].outcome), (vec![], vec![], Outcome::Success));
        let edge: Vec<_> = pending
            .iter()
            .filter(|e| e.holds == [(0, ClockBound { op: Eq, bound: 2.0 })])
            .map(|e| (e.clock.clone(), e.cube.clone(), e.outcome))
            .collect();
        let (lt, ge) = (ClockBound { op: Lt, bound: 50.0 }, ClockBound { op: Ge, bound: 50.0 });
        assert_eq!(
            edge,
            [
                (vec![lt], vec![(0, true)], Outcome::Success),
                (vec![lt], vec![(0, false)], Outcome::Stay(0)),
                (vec![ge], vec![(0, true)], Outcome::Success),
                (vec![ge], vec![(0, false)], Outcome::Failure),
            ]
        );
        // Waiting with no run: p at x <= 50 starts one; x > 50 fails.
        let waiting: Vec<_> =
            m.states[0].iter().map(|e| (e.clock.clone(), e.cube.clone(), e.resets.clone(), e.outcome)).collect();
        assert_eq!(
            waiting,
            [
                (vec![lt], vec![(0, true)], vec![0], Outcome::Stay(1)),
                (vec![lt], vec![(0, false)], vec![], Outcome::Stay(0)),
                (vec![ClockBound { op: Eq, bound: 50.0 }], vec![(0, true)], vec![0], Outcome::Stay(1)),
                (vec![ClockBound { op: Eq, bound: 50.0 }], vec![(0, false)], vec![], Outcome::Failure),
                (vec![ClockBound { op: Gt, bound: 50.0 }], vec![], vec![], Outcome::Failure),
            ]
        );
    }

    #[test]
    fn impossible_hold_regions_are_left_out() {
        // b < d: a pending run cannot have y >= d while x < b.
        let m = LeafMachine::new(&hold(0.0, 1.0, 3.0)).unwrap();
        use crate::automata::CmpOp::*;
        assert_eq!(m.closed, [Outcome::Failure, Outcome::Success]);
        for e in &m.states[1] {
            if e.holds[0].1.op != Lt {
                assert!(!e.clock.iter().any(|c| c.op == Lt || c.op == Le || c.op == Eq), "{e:?}");
            }
        }
    }

    #[test]
    fn the_dual_is_the_negated_hold_of_the_negation() {
        let f = Formula::always(0.0, 5.0, Formula::eventually(0.0, 2.0, p("p")).unwrap()).unwrap();
        let m = LeafMachine::new(&f).unwrap();
        assert_eq!((m.holds, m.states.len()), (1, 2));
        // Entry: !p starts a run of `!p` (the pending state); closing it fails.
        assert_eq!(m.entry[1].cube, [(0, false)]);
        assert_eq!(m.entry[1].resets, [0]);
        let Outcome::Stay(j) = m.entry[1].outcome else { panic!("waits") };
        assert_eq!(m.closed[j], Outcome::Failure);
    }

    #[test]
    fn too_many_holds_are_refused() {
        let f = Formula::Or((0..=MAX_LEAF_HOLDS).map(|i| hold(0.0, 5.0 + i as f64, 1.0)).collect());
        assert!(matches!(LeafMachine::new(&f), Err(LeafError::TooLarge(_))));
    }
}
