//! A deliberately naive transcription of SEMANTICS.md, used as the oracle of
//! the semantic tests.
//!
//! Everything is recomputed from scratch for every prefix: the value
//! `V(phi, i)` on the prefix `x^0 .. x^k` straight from the table of
//! Section 3.1, and the tree's statuses straight from the rules of Sections 4
//! and 4.2. The only concession to speed is a memo of `V(phi, i)` per
//! (subformula, position, prefix, closing), which cannot change a result
//! because a value on a fixed prefix is a pure function of that prefix.
#![allow(dead_code)]

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};

use tbt_core::time::{diff_ge, diff_gt, diff_le, diff_lt};
use tbt_core::{Formula, Interval, Node, NodeKind, NodeStatus, Props, Ternary};

/// A state: the truth value of every named proposition (missing names read `false`).
pub type State = BTreeMap<String, bool>;

/// A state from `(name, value)` pairs.
pub fn state(pairs: &[(&str, bool)]) -> State {
    pairs.iter().map(|&(n, v)| (n.to_string(), v)).collect()
}

/// The truth value of `name` in `s`.
pub fn holds(s: &State, name: &str) -> bool {
    s.get(name).copied().unwrap_or(false)
}

/// Propositions over [`State`] for every name in `names`.
pub fn props_for<'a>(names: impl IntoIterator<Item = &'a str>) -> Props<State> {
    let mut p = Props::new();
    for n in names {
        let name = n.to_string();
        p.insert(n, move |s: &State| holds(s, &name));
    }
    p
}

/// A moment of a run: the position of an observation, and whether it is the
/// closing step of `finish()` that follows the last observation. Moments are
/// ordered as they happen: `(d, false) < (d, true) < (d + 1, false)`.
pub type Moment = (usize, bool);

/// `V(phi, i)` on the prefix `x^0 .. x^k` (SEMANTICS.md 3.1); with `closing`,
/// `open` is false everywhere.
pub fn value(phi: &Formula, times: &[f64], states: &[State], i: usize, k: usize, closing: bool) -> Ternary {
    Evaluator::new(times, states).value(phi, i, k, closing)
}

/// A remembered value: (subformula, position, prefix end, closing).
type MemoKey = (*const Formula, usize, usize, bool);

/// Evaluates `V(phi, i)` on prefixes of one trace, remembering what it computed.
pub struct Evaluator<'a, 'f> {
    times: &'a [f64],
    states: &'a [State],
    memo: RefCell<HashMap<MemoKey, Ternary>>,
    _formulas: std::marker::PhantomData<&'f Formula>,
}

impl<'a, 'f> Evaluator<'a, 'f> {
    /// An evaluator over the trace `(times[j], states[j])`.
    pub fn new(times: &'a [f64], states: &'a [State]) -> Self {
        assert_eq!(times.len(), states.len());
        Evaluator { times, states, memo: RefCell::new(HashMap::new()), _formulas: std::marker::PhantomData }
    }

    /// `V(phi, i)` on the prefix `0..=k`.
    pub fn value(&self, phi: &'f Formula, i: usize, k: usize, closing: bool) -> Ternary {
        assert!(i <= k && k < self.times.len(), "position {i}, prefix {k}, trace of {}", self.times.len());
        let key = (phi as *const Formula, i, k, closing);
        if let Some(&v) = self.memo.borrow().get(&key) {
            return v;
        }
        let v = self.compute(phi, i, k, closing);
        self.memo.borrow_mut().insert(key, v);
        v
    }

    /// `W(i) = { l : i <= l <= k and a <= t_l - t_i <= b }`.
    fn window(&self, iv: &Interval, i: usize, k: usize) -> Vec<usize> {
        let t = self.times;
        (i..=k).filter(|&l| diff_ge(t[l], t[i], iv.lo()) && diff_le(t[l], t[i], iv.hi())).collect()
    }

    /// `open(i) = t_k - t_i < b`, false when closing.
    fn open(&self, iv: &Interval, i: usize, k: usize, closing: bool) -> bool {
        !closing && diff_lt(self.times[k], self.times[i], iv.hi())
    }

    fn compute(&self, phi: &'f Formula, i: usize, k: usize, closing: bool) -> Ternary {
        use Ternary::Running as R;
        let v = |f: &'f Formula, j: usize| self.value(f, j, k, closing);
        match phi {
            Formula::True => Ternary::Success,
            Formula::False => Ternary::Failure,
            Formula::Prop(p) => Ternary::from_bool(holds(&self.states[i], p)),
            Formula::Not(f) => !v(f, i),
            Formula::And(fs) => Ternary::min_of(fs.iter().map(|f| v(f, i))),
            Formula::Or(fs) => Ternary::max_of(fs.iter().map(|f| v(f, i))),
            Formula::Implies(l, r) => (!v(l, i)).max(v(r, i)),
            Formula::Eventually(iv, f) => {
                let mut set: Vec<Ternary> = self.window(iv, i, k).into_iter().map(|l| v(f, l)).collect();
                if self.open(iv, i, k, closing) {
                    set.push(R);
                }
                Ternary::max_of(set)
            }
            Formula::Always(iv, f) => {
                let mut set: Vec<Ternary> = self.window(iv, i, k).into_iter().map(|l| v(f, l)).collect();
                if self.open(iv, i, k, closing) {
                    set.push(R);
                }
                Ternary::min_of(set)
            }
            Formula::Until(iv, f, g) => {
                let mut set: Vec<Ternary> = self
                    .window(iv, i, k)
                    .into_iter()
                    .map(|l| v(g, l).min(Ternary::min_of((i..l).map(|m| v(f, m)))))
                    .collect();
                if self.open(iv, i, k, closing) {
                    set.push(R.min(Ternary::min_of((i..=k).map(|m| v(f, m)))));
                }
                Ternary::max_of(set)
            }
        }
    }
}

/// The number of nodes of the subtree `node` (pre-order numbering).
pub fn size(node: &Node) -> usize {
    1 + node.children.iter().map(size).sum::<usize>()
}

/// What a tree run shows after a prefix (and possibly `finish()`).
#[derive(Clone, Debug, PartialEq)]
pub struct TreeState {
    /// The root's value (`Running` until it decides).
    pub value: Ternary,
    /// The root's decision position.
    pub at: Option<usize>,
    /// Every node's status, in pre-order.
    pub statuses: Vec<NodeStatus>,
}

/// The tree's state after observing the first `len` observations of the
/// trace, then `finish()` if `finished` (SEMANTICS.md 4 and 4.2).
pub fn run_tree(root: &Node, times: &[f64], states: &[State], len: usize, finished: bool) -> TreeState {
    TreeRef::new(root, times, states).state(len, finished)
}

/// The naive tree executor over one trace.
pub struct TreeRef<'a, 'f> {
    root: &'f Node,
    ev: Evaluator<'a, 'f>,
}

impl<'a, 'f> TreeRef<'a, 'f> {
    /// The executor of `root` over the trace `(times[j], states[j])`.
    pub fn new(root: &'f Node, times: &'a [f64], states: &'a [State]) -> Self {
        TreeRef { root, ev: Evaluator::new(times, states) }
    }

    /// The state after the first `len` observations, then `finish()` if `finished`.
    pub fn state(&self, len: usize, finished: bool) -> TreeState {
        let mut statuses = vec![NodeStatus::Idle; size(self.root)];
        if len == 0 {
            // The root never started; finish() changes nothing.
            return TreeState { value: Ternary::Running, at: None, statuses };
        }
        let horizon = (len - 1, finished);
        match self.exec(self.root, 0, (0, false), horizon, &mut statuses) {
            Some((v, m)) => TreeState { value: v, at: Some(m.0), statuses },
            None => TreeState { value: Ternary::Running, at: None, statuses },
        }
    }

    /// Runs `node` (pre-order index `id`) started at moment `st`, through every
    /// moment up to `h` (observations `st.0 ..= h.0`, then the closing step if
    /// `h.1`). Writes the statuses of the subtree into `out` and returns the
    /// node's decision and its moment.
    fn exec(
        &self,
        node: &'f Node,
        id: usize,
        st: Moment,
        h: Moment,
        out: &mut [NodeStatus],
    ) -> Option<(Ternary, Moment)> {
        assert!(st <= h);
        // A node started during finish() (at the last position n) "starts at n,
        // processes observation n and is closed in turn": inside, it runs exactly
        // like a node started by the step at n and then closed; to the outside
        // every decision it makes is one of finish() (clamped to `outer` below).
        let outer = st;
        let st = (st.0, false);
        let end = id + size(node);
        out[id..end].fill(NodeStatus::Idle);
        let s = st.0;
        let (k, closing) = h;
        let t = self.ev.times;
        let first_child = id + 1;
        let result = match &node.kind {
            NodeKind::Action(phi) => {
                // The first k' >= s with V(phi, s) != R on the prefix 0..=k'.
                let mut r = None;
                for k2 in s..=k {
                    let v = self.ev.value(phi, s, k2, false);
                    if v.is_decided() {
                        r = Some((v, (k2, false)));
                        break;
                    }
                }
                if r.is_none() && closing {
                    let v = self.ev.value(phi, s, k, true);
                    assert!(v.is_decided(), "closing decides every value");
                    r = Some((v, (k, true)));
                }
                r
            }
            NodeKind::Condition(c) => Some((self.ev.value(c, s, s, false), st)),
            NodeKind::Sequence | NodeKind::Selector => {
                let go_on = if node.kind == NodeKind::Sequence { Ternary::Success } else { Ternary::Failure };
                let mut start = st;
                let mut cid = first_child;
                let mut r = None;
                for (idx, child) in node.children.iter().enumerate() {
                    match self.exec(child, cid, start, h, out) {
                        None => break,
                        Some((v, m)) if v == go_on && idx + 1 < node.children.len() => start = m,
                        Some(d) => {
                            r = Some(d);
                            break;
                        }
                    }
                    cid += size(child);
                }
                r
            }
            NodeKind::Parallel { success, failure } => {
                let mut decisions = Vec::new();
                let mut cid = first_child;
                for (idx, child) in node.children.iter().enumerate() {
                    if let Some((v, m)) = self.exec(child, cid, st, h, out) {
                        decisions.push((m, idx, v));
                    }
                    cid += size(child);
                }
                // Counted by moment, and within a moment in child order.
                decisions.sort_by_key(|x| (x.0, x.1));
                let (mut succ, mut fail) = (0, 0);
                let mut r = None;
                for (m, _, v) in decisions {
                    if v == Ternary::Success {
                        succ += 1;
                    } else {
                        fail += 1;
                    }
                    if succ >= *success {
                        r = Some((Ternary::Success, m));
                        break;
                    }
                    if fail >= *failure {
                        r = Some((Ternary::Failure, m));
                        break;
                    }
                }
                if let Some((_, m)) = r {
                    // The children as they are after processing moment m, then halted.
                    let mut cid = first_child;
                    for child in &node.children {
                        self.exec(child, cid, st, m, out);
                        cid += size(child);
                    }
                    halt(&mut out[first_child..end], m.0);
                }
                r
            }
            NodeKind::Not => self.exec(&node.children[0], first_child, st, h, out).map(|(v, m)| (!v, m)),
            NodeKind::Timeout(b) => {
                let child = &node.children[0];
                match self.exec(child, first_child, st, h, out) {
                    Some((v, m)) if diff_le(t[m.0], t[s], *b) => Some((v, m)),
                    r => match (s..=k).find(|&k2| diff_gt(t[k2], t[s], *b)) {
                        Some(k2) => {
                            // The child processes the observation at which the timeout fires.
                            self.exec(child, first_child, st, (k2, false), out);
                            halt(&mut out[first_child..end], k2);
                            Some((Ternary::Failure, (k2, false)))
                        }
                        None => {
                            assert!(r.is_none());
                            None
                        }
                    },
                }
            }
            NodeKind::Retry(n) | NodeKind::Repeat(n) => {
                let again = if matches!(node.kind, NodeKind::Retry(_)) { Ternary::Failure } else { Ternary::Success };
                let child = &node.children[0];
                let mut start = st;
                let mut attempts: u64 = 0;
                loop {
                    attempts += 1;
                    match self.exec(child, first_child, start, h, out) {
                        None => break None,
                        // A fresh attempt started at the same moment would run
                        // exactly like this one, so if it decided at its own start
                        // every remaining attempt decides the same way there.
                        Some((v, m)) if v == again && attempts < *n && m != start => start = m,
                        Some(d) => break Some(d),
                    }
                }
            }
        };
        let result = result.map(|(v, m)| (v, m.max(outer)));
        out[id] = match result {
            Some((value, m)) => NodeStatus::Done { value, start: s, at: m.0 },
            None => NodeStatus::Running { since: s },
        };
        result
    }
}

/// Every `Running` status in `out` becomes `Halted` at `at`.
fn halt(out: &mut [NodeStatus], at: usize) {
    for st in out {
        if let NodeStatus::Running { since } = *st {
            *st = NodeStatus::Halted { start: since, at };
        }
    }
}
