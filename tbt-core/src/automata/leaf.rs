//! Deterministic leaf automata generated from a leaf's formula.
//!
//! **Fragment.** A leaf formula is supported when every temporal operator in it
//! applies to propositional operands: `eventually[a,b] p`, `always[a,b] p` and
//! `p until[a,b] q` with `p`, `q` propositional, combined by `!`, `&&`, `||`,
//! `->` with each other and with propositional formulas. Every operator of the
//! leaf is then evaluated at the leaf's start position `s` (SEMANTICS.md 3.1), so
//! one clock `x`, reset at the start, measures `t_k - t_s` for all of them.
//! Anything else (a temporal operator inside another one) is refused with an
//! error naming the operator whose operand is not propositional.
//!
//! **Construction.** Each temporal *atom* has a value in `{R, S, F}`; an atom
//! still `R` at the observation `k` (clock value `x = t_k - t_s`, valuation `σ`)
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
//! the leaf are atoms decided at the first observation. The leaf's value is the
//! ternary combination of its atoms; the leaf decides at the first observation
//! where that value is not `R`. The states of the automaton are the reachable
//! vectors of atom values whose combination is `R`. Its edges are obtained by
//! enumerating the clock regions of the constants `{0, a, b, ...}` and the
//! valuations of the leaf's propositions, merging adjacent regions with the same
//! behaviour into one clock interval and the valuations into disjoint cubes, so
//! that the guards leaving a location are pairwise exclusive and cover every
//! case: the automaton is deterministic and reacts to every observation.
//!
//! **Closing.** For every waiting state the automaton also records the
//! decision when the trace ends there (`finish()`, `open` false): every atom
//! still `R` becomes `F` for `eventually` and `until` and `S` for `always`
//! (the window's observed positions decided nothing, and no later one will
//! come), and the leaf's combination of its atoms is then `S` or `F`.

use std::cmp::Ordering;

use crate::formula::{Formula, Interval};
use crate::ternary::Ternary::{self, Failure, Running, Success};

/// The largest number of distinct propositions one leaf may use (its edges
/// enumerate their valuations).
pub const MAX_LEAF_PROPS: usize = 16;

/// The largest number of states of one leaf automaton.
pub const MAX_LEAF_STATES: usize = 4096;

#[derive(Clone, Debug)]
enum Atom {
    Now(Formula),
    Eventually(Interval, Formula),
    Always(Interval, Formula),
    Until(Interval, Formula, Formula),
}

#[derive(Clone, Debug)]
enum Skel {
    Atom(usize),
    Not(Box<Skel>),
    And(Vec<Skel>),
    Or(Vec<Skel>),
    Implies(Box<Skel>, Box<Skel>),
}

impl Skel {
    fn eval(&self, v: &[Ternary]) -> Ternary {
        match self {
            Skel::Atom(i) => v[*i],
            Skel::Not(s) => !s.eval(v),
            Skel::And(xs) => Ternary::min_of(xs.iter().map(|x| x.eval(v))),
            Skel::Or(xs) => Ternary::max_of(xs.iter().map(|x| x.eval(v))),
            Skel::Implies(a, b) => a.eval(v).implies(b.eval(v)),
        }
    }
}

/// Why a formula has no leaf automaton.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LeafError {
    /// The subformula (a temporal operator) whose operand is not propositional.
    Unsupported(String),
    /// Too many propositions or states.
    TooLarge(String),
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

/// A clock constraint on the leaf clock, with a bound in the spec's time unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct XBound {
    pub op: crate::automata::CmpOp,
    pub bound: f64,
}

/// One edge of a leaf automaton.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LeafEdge {
    /// Conjunction of constraints on the leaf clock (empty at the entry).
    pub clock: Vec<XBound>,
    /// Conjunction of literals `(proposition index in LeafMachine::props, value)`.
    pub cube: Vec<(usize, bool)>,
    /// Where it goes.
    pub outcome: Outcome,
}

/// A leaf automaton: an entry (the first observation, clock zero) and states
/// that wait for the next observation.
#[derive(Clone, Debug)]
pub(crate) struct LeafMachine {
    /// The propositions the leaf reads, in order of first occurrence.
    pub props: Vec<String>,
    /// `true` if some atom is temporal (the leaf needs a clock).
    pub timed: bool,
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

fn skeleton(f: &Formula, atoms: &mut Vec<Atom>) -> Result<Skel, LeafError> {
    let mut push = |a: Atom| {
        atoms.push(a);
        Ok(Skel::Atom(atoms.len() - 1))
    };
    if f.is_propositional() {
        return push(Atom::Now(f.clone()));
    }
    let unsupported = || Err(LeafError::Unsupported(f.to_string()));
    match f {
        Formula::Not(x) => Ok(Skel::Not(Box::new(skeleton(x, atoms)?))),
        Formula::And(xs) => Ok(Skel::And(xs.iter().map(|x| skeleton(x, atoms)).collect::<Result<_, _>>()?)),
        Formula::Or(xs) => Ok(Skel::Or(xs.iter().map(|x| skeleton(x, atoms)).collect::<Result<_, _>>()?)),
        Formula::Implies(a, b) => Ok(Skel::Implies(Box::new(skeleton(a, atoms)?), Box::new(skeleton(b, atoms)?))),
        Formula::Eventually(i, x) if x.is_propositional() => push(Atom::Eventually(*i, (**x).clone())),
        Formula::Always(i, x) if x.is_propositional() => push(Atom::Always(*i, (**x).clone())),
        Formula::Until(i, l, r) if l.is_propositional() && r.is_propositional() => {
            push(Atom::Until(*i, (**l).clone(), (**r).clone()))
        }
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

type IndexOf<'a> = dyn FnMut(Vec<Ternary>, &mut Vec<Vec<Ternary>>) -> usize + 'a;

/// A clock region over the sorted constants `c_0 = 0 < c_1 < ... < c_m`:
/// `2j` is the point `x = c_j`, `2j + 1` the open interval `(c_j, c_{j+1})`
/// (`(c_m, inf)` for `j = m`).
fn region_cmp(region: usize, consts: &[f64], c: f64) -> Ordering {
    let j = consts.iter().position(|&k| k == c).expect("a listed constant");
    region.cmp(&(2 * j))
}

/// The value of an atom still `R` after the last observation, once the trace
/// is closed (`open` false, SEMANTICS.md 3.1): no observed position of the
/// window decided it, so the window's contributions are all `F` for
/// `eventually` and `until` and all `S` for `always` (empty sets included).
fn close_atom(atom: &Atom, cur: Ternary) -> Ternary {
    match (atom, cur) {
        (_, Success | Failure) => cur,
        (Atom::Eventually(..) | Atom::Until(..), Running) => Failure,
        (Atom::Always(..), Running) => Success,
        (Atom::Now(_), Running) => unreachable!("propositional atoms are decided at the first observation"),
    }
}

fn step_atom(atom: &Atom, cur: Ternary, region: usize, consts: &[f64], props: &[String], sigma: u32) -> Ternary {
    if cur != Running {
        return cur;
    }
    let cmp = |c: f64| region_cmp(region, consts, c);
    let in_window = |i: &Interval| cmp(i.lo()) != Ordering::Less && cmp(i.hi()) != Ordering::Greater;
    let closed = |i: &Interval| cmp(i.hi()) != Ordering::Less;
    match atom {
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
    }
}

impl LeafMachine {
    /// Builds the automaton of `f`, or says why not.
    pub(crate) fn new(f: &Formula) -> Result<LeafMachine, LeafError> {
        let mut atoms = Vec::new();
        let skel = skeleton(f, &mut atoms)?;
        let props: Vec<String> = f.props().into_iter().map(str::to_string).collect();
        if props.len() > MAX_LEAF_PROPS {
            return Err(LeafError::TooLarge(format!(
                "the leaf `{f}` uses {} propositions (at most {MAX_LEAF_PROPS} are supported)",
                props.len()
            )));
        }
        let mut consts: Vec<f64> = vec![0.0];
        consts.extend(time_constants(f));
        consts.sort_by(f64::total_cmp);
        consts.dedup();
        let timed = atoms.iter().any(|a| !matches!(a, Atom::Now(_)));
        let nval = 1u32 << props.len();
        let mut vectors: Vec<Vec<Ternary>> = Vec::new();
        let mut index_of = |v: Vec<Ternary>, vectors: &mut Vec<Vec<Ternary>>| match vectors.iter().position(|w| *w == v)
        {
            Some(i) => i,
            None => {
                vectors.push(v);
                vectors.len() - 1
            }
        };
        // Outcome table of one (state, region): one outcome per valuation.
        let table = |v: &[Ternary], region: usize, vectors: &mut Vec<Vec<Ternary>>, index_of: &mut IndexOf<'_>| {
            (0..nval)
                .map(|sigma| {
                    let next: Vec<Ternary> = atoms
                        .iter()
                        .zip(v)
                        .map(|(a, &cur)| step_atom(a, cur, region, &consts, &props, sigma))
                        .collect();
                    match skel.eval(&next) {
                        Success => Outcome::Success,
                        Failure => Outcome::Failure,
                        Running => Outcome::Stay(index_of(next, vectors)),
                    }
                })
                .collect::<Vec<_>>()
        };
        let start = vec![Running; atoms.len()];
        let t0 = table(&start, 0, &mut vectors, &mut index_of);
        let entry = cubes(&t0, props.len())
            .into_iter()
            .map(|(cube, outcome)| LeafEdge { clock: vec![], cube, outcome })
            .collect();
        let mut states = Vec::new();
        let last = 2 * (consts.len() - 1) + 1;
        while states.len() < vectors.len() {
            if vectors.len() > MAX_LEAF_STATES {
                return Err(LeafError::TooLarge(format!("the leaf `{f}` needs more than {MAX_LEAF_STATES} locations")));
            }
            let v = vectors[states.len()].clone();
            let tables: Vec<Vec<Outcome>> = (1..=last).map(|r| table(&v, r, &mut vectors, &mut index_of)).collect();
            let mut edges = Vec::new();
            let mut r = 0;
            while r < tables.len() {
                let mut s = r;
                while s + 1 < tables.len() && tables[s + 1] == tables[r] {
                    s += 1;
                }
                let clock = interval(r + 1, s + 1, &consts);
                for (cube, outcome) in cubes(&tables[r], props.len()) {
                    edges.push(LeafEdge { clock: clock.clone(), cube, outcome });
                }
                r = s + 1;
            }
            states.push(edges);
        }
        let closed = vectors
            .iter()
            .map(|v| {
                let end: Vec<Ternary> = atoms.iter().zip(v).map(|(a, &cur)| close_atom(a, cur)).collect();
                match skel.eval(&end) {
                    Success => Outcome::Success,
                    Failure => Outcome::Failure,
                    Running => unreachable!("every atom is decided once the trace is closed"),
                }
            })
            .collect();
        Ok(LeafMachine { props, timed, entry, states, closed })
    }
}

/// The clock constraints of the regions `r1..=r2` (with `r1 >= 1`: the clock
/// is known to be positive).
fn interval(r1: usize, r2: usize, consts: &[f64]) -> Vec<XBound> {
    use crate::automata::CmpOp::*;
    let m = consts.len() - 1;
    if r1 == r2 && r1.is_multiple_of(2) {
        return vec![XBound { op: Eq, bound: consts[r1 / 2] }];
    }
    let mut out = Vec::new();
    if r1.is_multiple_of(2) {
        out.push(XBound { op: Ge, bound: consts[r1 / 2] });
    } else if r1 > 1 {
        out.push(XBound { op: Gt, bound: consts[(r1 - 1) / 2] });
    }
    if r2.is_multiple_of(2) {
        out.push(XBound { op: Le, bound: consts[r2 / 2] });
    } else if (r2 - 1) / 2 < m {
        out.push(XBound { op: Lt, bound: consts[(r2 - 1) / 2 + 1] });
    }
    out
}

/// Splits an outcome table over `n` propositions (bit `i` of the index is
/// proposition `i`) into disjoint cubes that cover every valuation, splitting
/// on propositions in order (value `true` first) and skipping those the
/// outcome does not depend on.
fn cubes(table: &[Outcome], n: usize) -> Vec<(Vec<(usize, bool)>, Outcome)> {
    fn go(
        table: &[Outcome],
        n: usize,
        var: usize,
        fixed: &mut Vec<(usize, bool)>,
        out: &mut Vec<(Vec<(usize, bool)>, Outcome)>,
    ) {
        let base: usize = fixed.iter().filter(|l| l.1).map(|l| 1 << l.0).sum();
        // The outcomes over the propositions `var..n` (bit 0 of `r` is `var`);
        // propositions below `var` that are not fixed do not matter here.
        let sub: Vec<Outcome> = (0usize..1 << (n - var)).map(|r| table[base | r << var]).collect();
        if sub.iter().all(|o| *o == sub[0]) {
            out.push((fixed.clone(), sub[0]));
            return;
        }
        let lo = sub.iter().step_by(2);
        let hi = sub.iter().skip(1).step_by(2);
        if lo.eq(hi) {
            go(table, n, var + 1, fixed, out);
            return;
        }
        for b in [true, false] {
            fixed.push((var, b));
            go(table, n, var + 1, fixed, out);
            fixed.pop();
        }
    }
    let mut out = Vec::new();
    go(table, n, 0, &mut Vec::new(), &mut out);
    out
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
        assert_eq!(m.entry[0], LeafEdge { clock: vec![], cube: vec![(0, true)], outcome: Outcome::Success });
        assert_eq!(m.entry[1], LeafEdge { clock: vec![], cube: vec![(0, false)], outcome: Outcome::Stay(0) });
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
    fn nested_operators_are_refused_by_name() {
        let inner = Formula::always(0.0, 2.0, p("p")).unwrap();
        let f = p("q").or(Formula::eventually(0.0, 10.0, inner).unwrap());
        assert_eq!(
            LeafMachine::new(&f).unwrap_err(),
            LeafError::Unsupported("eventually[0, 10] always[0, 2] p".into())
        );
    }
}
