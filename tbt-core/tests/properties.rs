//! Properties of the monitors over random formulas, trees and traces, checked
//! against the naive reference of `reference/` (a transcription of
//! SEMANTICS.md that recomputes everything from scratch for every prefix).

mod reference;

use proptest::collection::vec;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::Config;

use reference::{Evaluator, State, TreeRef, props_for};
use tbt_core::time::diff_ge;
use tbt_core::{
    Formula, Monitor, Node, NodeKind, NodeStatus, ObservationError, SignalMonitor, Ternary, Tree, Verdict, offline,
};

const NAMES: [&str; 3] = ["p", "q", "r"];

// ---------------------------------------------------------------- generators

/// Interval bounds: small integers and dyadic fractions, `a < b`.
fn interval() -> impl Strategy<Value = (f64, f64)> {
    let lo = [0.0, 0.5, 1.0, 1.25, 2.0, 3.0];
    let hi = [0.5, 1.0, 1.25, 2.0, 3.0, 4.0];
    let pairs: Vec<(f64, f64)> =
        lo.iter().flat_map(|&a| hi.iter().filter(move |&&b| a < b).map(move |&b| (a, b))).collect();
    select(pairs)
}

fn atom() -> BoxedStrategy<Formula> {
    prop_oneof![
        1 => Just(Formula::True),
        1 => Just(Formula::False),
        8 => select(&NAMES[..]).prop_map(Formula::prop),
    ]
    .boxed()
}

/// Formulas of nesting depth at most `depth`, with every operator.
fn formula(depth: u32) -> BoxedStrategy<Formula> {
    atom()
        .prop_recursive(depth, 24, 3, |inner| {
            prop_oneof![
                2 => inner.clone().prop_map(Formula::not),
                2 => vec(inner.clone(), 0..=3).prop_map(Formula::And),
                2 => vec(inner.clone(), 0..=3).prop_map(Formula::Or),
                1 => (inner.clone(), inner.clone()).prop_map(|(a, b)| a.implies(b)),
                3 => (interval(), inner.clone()).prop_map(|((a, b), f)| Formula::eventually(a, b, f).unwrap()),
                3 => (interval(), inner.clone()).prop_map(|((a, b), f)| Formula::always(a, b, f).unwrap()),
                3 => (interval(), inner.clone(), inner).prop_map(|((a, b), f, g)| Formula::until(f, a, b, g).unwrap()),
            ]
        })
        .boxed()
}

/// Formulas of depth at most 3, most of them with a temporal operator at the
/// root (so that their value is not decided at once).
fn timed_formula() -> BoxedStrategy<Formula> {
    let sub = formula(2);
    prop_oneof![
        2 => formula(3),
        1 => (interval(), sub.clone()).prop_map(|((a, b), f)| Formula::eventually(a, b, f).unwrap()),
        1 => (interval(), sub.clone()).prop_map(|((a, b), f)| Formula::always(a, b, f).unwrap()),
        1 => (interval(), sub.clone(), sub).prop_map(|((a, b), f, g)| Formula::until(f, a, b, g).unwrap()),
    ]
    .boxed()
}

/// Propositional formulas (for conditions).
fn propositional() -> BoxedStrategy<Formula> {
    atom()
        .prop_recursive(2, 8, 2, |inner| {
            prop_oneof![
                inner.clone().prop_map(Formula::not),
                vec(inner.clone(), 0..=2).prop_map(Formula::And),
                vec(inner.clone(), 0..=2).prop_map(Formula::Or),
                (inner.clone(), inner).prop_map(|(a, b)| a.implies(b)),
            ]
        })
        .boxed()
}

/// Trees of depth at most 3 with every node kind.
fn tree() -> BoxedStrategy<Node> {
    let leaf = prop_oneof![
        4 => timed_formula().prop_map(Node::action),
        1 => propositional().prop_map(Node::condition),
    ];
    leaf.prop_recursive(3, 16, 3, |inner| {
        let parallel = vec(inner.clone(), 1..=3)
            .prop_flat_map(|cs| {
                let n = cs.len();
                (Just(cs), 1..=n).prop_flat_map(move |(cs, m)| (Just(cs), Just(m), 1..=n - m + 1))
            })
            .prop_map(|(cs, m, k)| Node::parallel(m, k, cs));
        prop_oneof![
            2 => vec(inner.clone(), 1..=3).prop_map(Node::sequence),
            2 => vec(inner.clone(), 1..=3).prop_map(Node::selector),
            2 => parallel,
            1 => inner.clone().prop_map(Node::invert),
            1 => (select(vec![0.5, 1.0, 2.0, 3.5]), inner.clone()).prop_map(|(b, c)| Node::timeout(b, c)),
            1 => (1..=3u64, inner.clone()).prop_map(|(n, c)| Node::retry(n, c)),
            1 => (1..=3u64, inner).prop_map(|(n, c)| Node::repeat(n, c)),
        ]
    })
    .boxed()
}

/// A trace; `exact` when every time stamp and difference is exact in `f64`
/// (integers and dyadic fractions).
#[derive(Clone, Debug)]
struct Trace {
    times: Vec<f64>,
    states: Vec<State>,
    exact: bool,
}

impl Trace {
    fn len(&self) -> usize {
        self.times.len()
    }
}

fn cumulative(start: f64, incs: &[f64]) -> Vec<f64> {
    let mut t = start;
    incs.iter()
        .enumerate()
        .map(|(j, d)| {
            if j > 0 {
                t += d;
            }
            t
        })
        .collect()
}

fn trace_of_len(max: usize) -> impl Strategy<Value = Trace> {
    (0..=max).prop_flat_map(|n| {
        let times = prop_oneof![
            (-2i32..=2, vec(1u32..=3, n))
                .prop_map(|(s, inc)| (cumulative(s as f64, &inc.iter().map(|&d| d as f64).collect::<Vec<_>>()), true)),
            (select(vec![-1.5, 0.0, 0.25]), vec(select(vec![0.25, 0.5, 0.75, 1.5]), n))
                .prop_map(|(s, inc)| (cumulative(s, &inc), true)),
            (-2.0f64..2.0, vec(0.001f64..2.0, n)).prop_map(|(s, inc)| (cumulative(s, &inc), false)),
        ];
        // Values drawn independently at each position, or in runs (each value
        // flips with probability 1/4); two or three propositions change (with
        // two, `r` stays false).
        let bits = prop_oneof![
            vec(vec(any::<bool>(), 3), n),
            (vec(any::<bool>(), 3), vec(vec(prop::bool::weighted(0.25), 3), n)).prop_map(|(mut cur, flips)| {
                flips
                    .iter()
                    .map(|f| {
                        let now = cur.clone();
                        cur = cur.iter().zip(f).map(|(&c, &x)| c != x).collect();
                        now
                    })
                    .collect()
            }),
        ];
        let states = (bits, any::<bool>()).prop_map(|(vals, three)| {
            vals.iter()
                .map(|v| NAMES.iter().zip(v).map(|(n, &b)| (n.to_string(), b && (three || *n != "r"))).collect())
                .collect::<Vec<State>>()
        });
        (times, states).prop_map(|((times, exact), states)| Trace { times, states, exact })
    })
}

fn trace() -> impl Strategy<Value = Trace> {
    trace_of_len(25)
}

/// An exact trace (integer or dyadic time stamps).
fn exact_trace() -> impl Strategy<Value = Trace> {
    trace().prop_filter("exact time stamps", |t| t.exact)
}

// ---------------------------------------------------------------- helpers

fn monitor(node: &Node) -> Monitor<State> {
    Monitor::new(Tree::new(node.clone()).unwrap(), props_for(NAMES)).unwrap()
}

fn signal(phi: &Formula) -> SignalMonitor<State> {
    SignalMonitor::new(phi, props_for(NAMES)).unwrap()
}

/// What a tree monitor shows: the verdict and every status.
type Shown = (Verdict, Vec<NodeStatus>);

fn shown(m: &Monitor<State>) -> Shown {
    (m.verdict(), m.statuses())
}

fn verdict_of(r: &reference::TreeState) -> Verdict {
    Verdict { value: r.value, at: r.at }
}

/// Pre-order flags: `true` for nodes below a Retry or Repeat (they restart).
fn restartable(node: &Node, below: bool, out: &mut Vec<bool>) {
    out.push(below);
    let here = below || matches!(node.kind, NodeKind::Retry(_) | NodeKind::Repeat(_));
    for c in &node.children {
        restartable(c, here, out);
    }
}

/// The final result of a whole trace: after the last step and after finish().
fn run_through(node: &Node, tr: &Trace) -> (Shown, Shown) {
    let mut m = monitor(node);
    for j in 0..tr.len() {
        m.step(tr.times[j], &tr.states[j]).unwrap();
    }
    let stepped = shown(&m);
    m.finish();
    (stepped, shown(&m))
}

/// The offline evaluation of a whole trace: the verdict after every prefix,
/// and what the monitor shows after the last observation and after closing.
fn offline(node: &Node, tr: &Trace) -> (Vec<Verdict>, Shown, Shown) {
    let tree = Tree::new(node.clone()).unwrap();
    let run = offline::run(tree, &props_for(NAMES), tr.times.iter().copied().zip(&tr.states)).unwrap();
    let shown = |s: tbt_core::Snapshot| (s.verdict, s.status.expect("offline runs report statuses"));
    (run.verdicts, shown(run.last), shown(run.finish))
}

/// The tree in the grammar and the trace, for failure messages.
fn describe(node: &Node, tr: &Trace) -> String {
    format!("{}on {}", Tree::new(node.clone()).unwrap(), describe_trace(tr))
}

/// The trace as `t:pqr` items (`1` for true), for failure messages.
fn describe_trace(tr: &Trace) -> String {
    let items: Vec<String> = tr
        .times
        .iter()
        .zip(&tr.states)
        .map(|(t, s)| {
            let bits: String = NAMES.iter().map(|n| if reference::holds(s, n) { '1' } else { '0' }).collect();
            format!("{t}:{bits}")
        })
        .collect();
    format!("[{}] (pqr)", items.join(", "))
}

/// Values handed out by a signal monitor, as `(position, value)` pairs.
fn handed(first: usize, values: &[Ternary]) -> Vec<(usize, Ternary)> {
    values.iter().enumerate().map(|(j, &v)| (first + j, v)).collect()
}

/// Values handed out by one call, as `(position, value)` pairs.
type Handed = Vec<(usize, Ternary)>;

/// What a signal monitor must hand out at each step and at finish(): the
/// naive values, each at the first prefix where it and all before it are decided.
fn signal_expected(phi: &Formula, tr: &Trace) -> (Vec<Handed>, Handed) {
    let ev = Evaluator::new(&tr.times, &tr.states);
    let mut next = 0;
    let mut steps = Vec::new();
    for k in 0..tr.len() {
        let mut out = Vec::new();
        while next <= k {
            let v = ev.value(phi, next, k, false);
            if !v.is_decided() {
                break;
            }
            out.push((next, v));
            next += 1;
        }
        steps.push(out);
    }
    let closing = (next..tr.len()).map(|i| (i, ev.value(phi, i, tr.len() - 1, true))).collect();
    (steps, closing)
}

fn cfg(cases: u32) -> Config {
    // PROPTEST_CASES, when set, overrides the default number of cases.
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(cases);
    Config { cases, failure_persistence: None, max_shrink_iters: 20_000, ..Config::default() }
}

/// Bad time stamps for position `j` of `tr`.
fn bad_time(tr: &Trace, j: usize, kind: u8) -> f64 {
    match (kind, j) {
        (0, _) | (_, 0) => f64::NAN,
        (1, _) => {
            if j.is_multiple_of(2) {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            }
        }
        (2, _) => tr.times[j - 1],
        (3, _) => tr.times[j - 1] - 0.25,
        _ => tr.times[0] - 1.0,
    }
}

// ---------------------------------------------------------------- (a) tree monitor == reference

proptest! {
    #![proptest_config(cfg(2000))]

    /// After every prefix, and after finish(), the monitor shows exactly what
    /// the naive reference computes: root value, decision position, every status.
    #[test]
    fn tree_monitor_equals_reference(node in tree(), tr in trace()) {
        let oracle = TreeRef::new(&node, &tr.times, &tr.states);
        let mut m = monitor(&node);
        for j in 0..tr.len() {
            let v = m.step(tr.times[j], &tr.states[j]).unwrap();
            let want = oracle.state(j + 1, false);
            prop_assert_eq!(v, verdict_of(&want), "verdict after prefix {} of {}", j, describe(&node, &tr));
            prop_assert_eq!(m.statuses(), want.statuses, "statuses after prefix {} of {}", j, describe(&node, &tr));
        }
        let v = m.finish();
        let want = oracle.state(tr.len(), true);
        prop_assert_eq!(v, verdict_of(&want), "verdict after finish of {}", describe(&node, &tr));
        prop_assert_eq!(m.statuses(), want.statuses, "statuses after finish of {}", describe(&node, &tr));
        if !tr.times.is_empty() {
            prop_assert!(v.is_decided(), "finish decides the root");
        }
    }
}

// ---------------------------------------------------------------- (b) monotone

proptest! {
    #![proptest_config(cfg(1000))]

    /// A decided verdict never changes; a Done or Halted node outside every
    /// Retry/Repeat keeps its status; finish() keeps what was decided.
    #[test]
    fn tree_verdicts_and_statuses_are_monotone(node in tree(), tr in trace()) {
        let mut flags = Vec::new();
        restartable(&node, false, &mut flags);
        let mut m = monitor(&node);
        let mut last: Option<Shown> = None;
        let mut check = |now: Shown, pos: usize| -> Result<(), TestCaseError> {
            if let Some((v0, s0)) = &last {
                if v0.is_decided() {
                    prop_assert_eq!(now.0, *v0, "verdict changed at {}", pos);
                }
                for (id, (a, b)) in s0.iter().zip(&now.1).enumerate() {
                    let final_ = matches!(a, NodeStatus::Done { .. } | NodeStatus::Halted { .. });
                    if final_ && !flags[id] {
                        prop_assert_eq!(a, b, "node {} changed at {}", id, pos);
                    }
                }
            }
            for st in &now.1 {
                match *st {
                    NodeStatus::Done { value, start, at } => {
                        prop_assert!(value.is_decided() && start <= at && at <= pos);
                    }
                    NodeStatus::Halted { start, at } => prop_assert!(start <= at && at <= pos),
                    NodeStatus::Running { since } => prop_assert!(since <= pos),
                    NodeStatus::Idle => {}
                }
            }
            last = Some(now);
            Ok(())
        };
        for j in 0..tr.len() {
            m.step(tr.times[j], &tr.states[j]).unwrap();
            check(shown(&m), j)?;
        }
        m.finish();
        check(shown(&m), tr.len().saturating_sub(1))?;
    }

    /// Once `V(phi, i)` is decided on a prefix it keeps its value on every
    /// longer prefix and when closing (checked on the reference), and the
    /// signal monitor hands out every position exactly once, in order.
    #[test]
    fn values_are_monotone(phi in timed_formula(), tr in trace()) {
        let ev = Evaluator::new(&tr.times, &tr.states);
        let n = tr.len();
        for i in 0..n {
            let mut seen = None;
            for k in i..n {
                let v = ev.value(&phi, i, k, false);
                if let Some(s) = seen {
                    prop_assert_eq!(v, s, "V({}, {}) changed at prefix {}", &phi, i, k);
                } else if v.is_decided() {
                    seen = Some(v);
                }
            }
            if let Some(s) = seen {
                prop_assert_eq!(ev.value(&phi, i, n - 1, true), s, "closing changed V({}, {})", &phi, i);
            }
        }
        let mut m = signal(&phi);
        let mut next = 0;
        for j in 0..n {
            let d = m.step(tr.times[j], &tr.states[j]).unwrap();
            for (pos, v) in handed(d.first, d.values) {
                prop_assert_eq!(pos, next, "positions handed out in order, once");
                prop_assert!(v.is_decided());
                prop_assert!(pos <= j);
                next += 1;
            }
        }
        let d = m.finish();
        for (pos, v) in handed(d.first, d.values) {
            prop_assert_eq!(pos, next);
            prop_assert!(v.is_decided());
            next += 1;
        }
        prop_assert_eq!(next, n, "finish() hands out every remaining position");
    }
}

proptest! {
    #![proptest_config(cfg(500))]

    /// A second finish() changes nothing and hands out nothing; observations
    /// after finish() are refused.
    #[test]
    fn finish_is_idempotent(node in tree(), phi in timed_formula(), tr in trace_of_len(12)) {
        let n = tr.len();
        let mut m = monitor(&node);
        let mut s = signal(&phi);
        for j in 0..n {
            m.step(tr.times[j], &tr.states[j]).unwrap();
            s.step(tr.times[j], &tr.states[j]).unwrap();
        }
        let v = m.finish();
        let closed = shown(&m);
        s.finish();
        let t = tr.times.last().map_or(0.0, |t| t + 1.0);
        let state = State::new();
        prop_assert_eq!(m.step(t, &state).unwrap_err(), ObservationError::Finished { position: n });
        prop_assert_eq!(m.finish(), v);
        prop_assert_eq!(shown(&m), closed);
        prop_assert_eq!(s.step(t, &state).unwrap_err(), ObservationError::Finished { position: n });
        let again = s.finish();
        prop_assert!(again.values.is_empty(), "a second finish() hands out {:?}", handed(again.first, again.values));
    }
}

// ---------------------------------------------------------------- (c) stepping == offline

proptest! {
    #![proptest_config(cfg(1000))]

    /// Stepping a monitor, a clone taken half way, and the offline evaluation
    /// of the same trace (`offline::run`) all agree after every prefix and
    /// after finish().
    #[test]
    fn offline_evaluation_equals_stepping(node in tree(), tr in trace(), cut in 0.0f64..=1.0) {
        let n = tr.len();
        let mid = ((n as f64) * cut) as usize;
        let mut m = monitor(&node);
        let mut verdicts = Vec::new();
        for j in 0..mid {
            verdicts.push(m.step(tr.times[j], &tr.states[j]).unwrap());
        }
        let mut half = m.clone();
        prop_assert_eq!(shown(&half), shown(&m));
        for j in mid..n {
            let a = m.step(tr.times[j], &tr.states[j]).unwrap();
            let b = half.step(tr.times[j], &tr.states[j]).unwrap();
            prop_assert_eq!(a, b);
            prop_assert_eq!(m.statuses(), half.statuses());
            verdicts.push(a);
        }
        let stepped = shown(&m);
        m.finish();
        half.finish();
        prop_assert_eq!(shown(&half), shown(&m));
        let (off_verdicts, off_stepped, off_finished) = offline(&node, &tr);
        prop_assert_eq!(off_verdicts, verdicts, "verdicts of {}", describe(&node, &tr));
        prop_assert_eq!(off_stepped, stepped, "statuses of {}", describe(&node, &tr));
        prop_assert_eq!(off_finished, shown(&m), "after finish of {}", describe(&node, &tr));
    }

    /// `offline::run` gives what the reference gives after every prefix, after
    /// the last observation and after finish().
    #[test]
    fn offline_run_equals_reference(node in tree(), tr in trace()) {
        let oracle = TreeRef::new(&node, &tr.times, &tr.states);
        let (verdicts, stepped, finished) = offline(&node, &tr);
        let want: Vec<Verdict> = (1..=tr.len()).map(|j| verdict_of(&oracle.state(j, false))).collect();
        prop_assert_eq!(verdicts, want, "verdicts of {}", describe(&node, &tr));
        let last = oracle.state(tr.len(), false);
        prop_assert_eq!(stepped, (verdict_of(&last), last.statuses), "statuses of {}", describe(&node, &tr));
        let closed = oracle.state(tr.len(), true);
        prop_assert_eq!(finished, (verdict_of(&closed), closed.statuses), "after finish of {}", describe(&node, &tr));
    }

    /// `offline::signal` gives, for every position, the closed value of the
    /// reference and the first prefix on which the reference decides it.
    #[test]
    fn offline_signal_equals_reference(phi in timed_formula(), tr in trace()) {
        let got = offline::signal(&phi, &props_for(NAMES), tr.times.iter().copied().zip(&tr.states)).unwrap();
        let ev = Evaluator::new(&tr.times, &tr.states);
        let n = tr.len();
        let want: Vec<offline::Value> = (0..n)
            .map(|i| offline::Value {
                value: ev.value(&phi, i, n - 1, true),
                decided_at: (i..n).find(|&k| ev.value(&phi, i, k, false).is_decided()),
            })
            .collect();
        prop_assert_eq!(got, want, "{} on {}", &phi, describe_trace(&tr));
    }
}

// ---------------------------------------------------------------- (d) bad input changes nothing

proptest! {
    #![proptest_config(cfg(1000))]

    /// A refused observation leaves every status and the verdict as they were,
    /// and the run continues as if it had never been offered.
    #[test]
    fn rejected_observation_changes_nothing(node in tree(), tr in trace(), at in 0.0f64..=1.0, kind in 0u8..5) {
        let n = tr.len();
        let j = ((n as f64) * at) as usize;
        let mut m = monitor(&node);
        for i in 0..j {
            m.step(tr.times[i], &tr.states[i]).unwrap();
        }
        let before = shown(&m);
        let prev = m.last_time();
        let bad = if j < n { bad_time(&tr, j, kind) } else if j == 0 { f64::NAN } else { tr.times[j - 1] };
        let state = tr.states.get(j).cloned().unwrap_or_default();
        let e = m.step(bad, &state).unwrap_err();
        prop_assert_eq!(e.position(), j);
        match e {
            ObservationError::NotFinite { previous, .. } => {
                prop_assert!(!bad.is_finite());
                prop_assert_eq!(previous, prev);
            }
            ObservationError::NotIncreasing { time, previous, .. } => {
                prop_assert_eq!((time, Some(previous)), (bad, prev));
            }
            other => prop_assert!(false, "not finished, so not {other}"),
        }
        prop_assert_eq!(shown(&m), before);
        prop_assert_eq!(m.len(), j);
        prop_assert_eq!(m.last_time(), prev);
        for i in j..n {
            m.step(tr.times[i], &tr.states[i]).unwrap();
        }
        let stepped = shown(&m);
        m.finish();
        prop_assert_eq!((stepped, shown(&m)), run_through(&node, &tr));
        // The offline evaluator refuses the same observation, naming its position.
        let mut times = tr.times.clone();
        times.insert(j, bad);
        let mut sts = tr.states.clone();
        sts.insert(j, state);
        let tree = Tree::new(node.clone()).unwrap();
        match offline::run(tree, &props_for(NAMES), times.iter().copied().zip(&sts)) {
            Err(offline::OfflineError::Observation(e)) => prop_assert_eq!(e.position(), j),
            other => prop_assert!(false, "expected a refused observation, got {:?}", other),
        }
    }

    /// The same for the signal monitor: nothing is handed out or lost.
    #[test]
    fn rejected_observation_changes_nothing_in_signal_monitor(
        phi in timed_formula(), tr in trace(), at in 0.0f64..=1.0, kind in 0u8..5,
    ) {
        let n = tr.len();
        let j = ((n as f64) * at) as usize;
        let mut plain = signal(&phi);
        let mut m = signal(&phi);
        let mut got = Vec::new();
        let mut want = Vec::new();
        for i in 0..n {
            if i == j {
                let before = m.len();
                prop_assert!(m.step(bad_time(&tr, j, kind), &tr.states[i]).is_err());
                prop_assert_eq!(m.len(), before);
            }
            let d = m.step(tr.times[i], &tr.states[i]).unwrap();
            got.push(handed(d.first, d.values));
            let d = plain.step(tr.times[i], &tr.states[i]).unwrap();
            want.push(handed(d.first, d.values));
        }
        let d = m.finish();
        got.push(handed(d.first, d.values));
        let d = plain.finish();
        want.push(handed(d.first, d.values));
        prop_assert_eq!(got, want);
    }
}

// ---------------------------------------------------------------- (e) signal monitor == V(phi, i)

proptest! {
    #![proptest_config(cfg(2000))]

    /// The signal monitor hands out exactly the naive values `V(phi, i)`, each
    /// at the first prefix where it and all earlier positions are decided,
    /// and finish() hands out the rest with closing semantics.
    #[test]
    fn signal_monitor_equals_reference(phi in timed_formula(), tr in trace()) {
        let (steps, closing) = signal_expected(&phi, &tr);
        let mut m = signal(&phi);
        for (j, want) in steps.iter().enumerate() {
            let d = m.step(tr.times[j], &tr.states[j]).unwrap();
            prop_assert_eq!(&handed(d.first, d.values), want, "step {} of {} on {}", j, &phi, describe_trace(&tr));
        }
        let d = m.finish();
        prop_assert_eq!(handed(d.first, d.values), closing, "finish of {} on {}", &phi, describe_trace(&tr));
    }

    /// `V(phi, i)` is decided once `t_k - t_i >= H(phi)`: in the reference, in
    /// the signal monitor (everything up to such an `i` has been handed out),
    /// and in a tree made of the formula alone.
    #[test]
    fn values_are_decided_within_the_horizon(phi in timed_formula(), tr in exact_trace()) {
        let h = phi.horizon();
        let ev = Evaluator::new(&tr.times, &tr.states);
        let mut m = signal(&phi);
        let node = Node::action(phi.clone());
        let mut tm = monitor(&node);
        let mut out = 0;
        for k in 0..tr.len() {
            out += m.step(tr.times[k], &tr.states[k]).unwrap().values.len();
            let v = tm.step(tr.times[k], &tr.states[k]).unwrap();
            let due = (0..=k).filter(|&i| diff_ge(tr.times[k], tr.times[i], h)).count();
            for i in 0..due {
                prop_assert!(ev.value(&phi, i, k, false).is_decided(), "V({}, {}) at prefix {}", &phi, i, k);
            }
            prop_assert!(out >= due, "{} of {} values handed out at prefix {}", out, due, k);
            if due > 0 {
                prop_assert!(v.is_decided(), "action {} undecided at prefix {}", &phi, k);
            }
        }
    }
}
