//! The worked examples of SEMANTICS.md (3.2 and 4.1) and the rules about bad
//! input, exact time, timeouts, restarts, halting and `finish()`, checked
//! against the public API after every prefix. Every expected value below is
//! derived by hand from SEMANTICS.md; the naive reference of `reference/` must
//! agree with each of them too.

mod reference;

use reference::{State, TreeRef, props_for};
use tbt_core::{Formula, Monitor, Node, NodeId, NodeStatus, ObservationError, SignalMonitor, Ternary, Tree, Verdict};

use Ternary::{Failure as F, Running as R, Success as S};

// ---------------------------------------------------------------- helpers

fn p(name: &str) -> Formula {
    Formula::prop(name)
}

fn ev(a: f64, b: f64, f: Formula) -> Formula {
    Formula::eventually(a, b, f).unwrap()
}

fn alw(a: f64, b: f64, f: Formula) -> Formula {
    Formula::always(a, b, f).unwrap()
}

fn until(f: Formula, a: f64, b: f64, g: Formula) -> Formula {
    Formula::until(f, a, b, g).unwrap()
}

fn act(f: Formula) -> Node {
    Node::action(f)
}

/// States from columns: `("p", "FFTF")` gives `p` at positions 0, 1, 2, 3.
fn states(cols: &[(&str, &str)]) -> Vec<State> {
    let n = cols.first().map_or(0, |c| c.1.len());
    (0..n)
        .map(|j| {
            cols.iter()
                .map(|(name, bits)| {
                    assert_eq!(bits.len(), n, "column {name}");
                    (name.to_string(), bits.as_bytes()[j] == b'T')
                })
                .collect()
        })
        .collect()
}

fn ticks(n: usize) -> Vec<f64> {
    (0..n).map(|j| j as f64).collect()
}

fn monitor(node: &Node) -> Monitor<State> {
    let tree = Tree::new(node.clone()).unwrap();
    let names = tree.props().to_vec();
    Monitor::new(tree, props_for(names.iter().map(String::as_str))).unwrap()
}

fn running() -> Verdict {
    Verdict::RUNNING
}

fn decided(value: Ternary, at: usize) -> Verdict {
    Verdict { value, at: Some(at) }
}

fn run(since: usize) -> NodeStatus {
    NodeStatus::Running { since }
}

fn done(value: Ternary, start: usize, at: usize) -> NodeStatus {
    NodeStatus::Done { value, start, at }
}

fn halted(start: usize, at: usize) -> NodeStatus {
    NodeStatus::Halted { start, at }
}

const IDLE: NodeStatus = NodeStatus::Idle;

/// Steps a monitor of `node` through the trace; after prefix `j` the verdict
/// must be `expected[j].0` and the statuses `expected[j].1`. The reference
/// must say the same. Returns the monitor after the last step.
fn check_steps(node: &Node, times: &[f64], sts: &[State], expected: &[(Verdict, Vec<NodeStatus>)]) -> Monitor<State> {
    assert_eq!(times.len(), sts.len());
    assert_eq!(times.len(), expected.len());
    let oracle = TreeRef::new(node, times, sts);
    let mut m = monitor(node);
    for (j, (want_v, want_s)) in expected.iter().enumerate() {
        let v = m.step(times[j], &sts[j]).unwrap();
        let r = oracle.state(j + 1, false);
        assert_eq!((r.value, r.at), (want_v.value, want_v.at), "reference verdict after prefix {j}");
        assert_eq!(&r.statuses, want_s, "reference statuses after prefix {j}");
        assert_eq!(v, *want_v, "verdict returned by step {j}");
        assert_eq!(m.verdict(), *want_v, "verdict() after prefix {j}");
        assert_eq!(&m.statuses(), want_s, "statuses after prefix {j}");
    }
    m
}

/// Calls `finish()` and checks the verdict and statuses (and the reference).
fn check_finish(
    m: &mut Monitor<State>,
    node: &Node,
    times: &[f64],
    sts: &[State],
    want_v: Verdict,
    want_s: &[NodeStatus],
) {
    let r = TreeRef::new(node, times, sts).state(times.len(), true);
    assert_eq!((r.value, r.at), (want_v.value, want_v.at), "reference verdict after finish");
    assert_eq!(r.statuses, want_s, "reference statuses after finish");
    assert_eq!(m.finish(), want_v, "verdict returned by finish");
    assert_eq!(m.verdict(), want_v);
    assert_eq!(m.statuses(), want_s, "statuses after finish");
    assert!(m.is_finished());
}

/// An Action leaf alone as the tree: `expected[j]` is the verdict after prefix `j`.
fn check_leaf(phi: &Formula, times: &[f64], sts: &[State], expected: &[Verdict]) {
    let node = act(phi.clone());
    let rows: Vec<(Verdict, Vec<NodeStatus>)> = expected
        .iter()
        .map(|v| {
            let st = match v.at {
                Some(d) => done(v.value, 0, d),
                None => run(0),
            };
            (*v, vec![st])
        })
        .collect();
    check_steps(&node, times, sts, &rows);
}

/// Steps a signal monitor of `phi`; `expected[j]` is what step `j` hands
/// out (`(first, values)`), and `at_finish` what `finish()` hands out. The
/// naive `V(phi, i)` must agree with every value handed out.
fn check_signal(
    phi: &Formula,
    times: &[f64],
    sts: &[State],
    expected: &[(usize, Vec<Ternary>)],
    at_finish: (usize, Vec<Ternary>),
) {
    let names: Vec<String> = phi.props().into_iter().map(str::to_string).collect();
    let mut m = SignalMonitor::new(phi, props_for(names.iter().map(String::as_str))).unwrap();
    let oracle = reference::Evaluator::new(times, sts);
    for (j, (first, values)) in expected.iter().enumerate() {
        for (n, &v) in values.iter().enumerate() {
            assert_eq!(oracle.value(phi, first + n, j, false), v, "reference V({phi}, {}) on prefix {j}", first + n);
        }
        let d = m.step(times[j], &sts[j]).unwrap();
        if values.is_empty() {
            assert!(d.values.is_empty(), "step {j} handed out {:?}", d.values);
        } else {
            assert_eq!((d.first, d.values), (*first, &values[..]), "step {j}");
        }
    }
    let last = times.len() - 1;
    for (n, &v) in at_finish.1.iter().enumerate() {
        assert_eq!(
            oracle.value(phi, at_finish.0 + n, last, true),
            v,
            "reference closing V({phi}, {})",
            at_finish.0 + n
        );
    }
    let d = m.finish();
    if at_finish.1.is_empty() {
        assert!(d.values.is_empty(), "finish handed out {:?}", d.values);
    } else {
        assert_eq!((d.first, d.values), (at_finish.0, &at_finish.1[..]), "finish");
    }
}

fn none() -> (usize, Vec<Ternary>) {
    (0, vec![])
}

// ---------------------------------------------------------------- 3.2 leaf examples

#[test]
fn leaf_example_1_eventually_decided_at_witness() {
    let phi = ev(0.0, 3.0, p("p"));
    let sts = states(&[("p", "FFTF")]);
    let times = ticks(4);
    check_leaf(&phi, &times, &sts, &[running(), running(), decided(S, 2), decided(S, 2)]);
    // V(phi, 0..=2) are all S at t = 2; V(phi, 3) stays open until finish closes it (F).
    check_signal(&phi, &times, &sts, &[none(), none(), (0, vec![S, S, S]), none()], (3, vec![F]));
}

#[test]
fn leaf_example_2_eventually_fails_when_window_closes() {
    let phi = ev(0.0, 3.0, p("p"));
    let sts = states(&[("p", "FFFF")]);
    let times = ticks(4);
    check_leaf(&phi, &times, &sts, &[running(), running(), running(), decided(F, 3)]);
    check_signal(&phi, &times, &sts, &[none(), none(), none(), (0, vec![F])], (1, vec![F, F, F]));
}

#[test]
fn leaf_example_3_always_ignores_positions_before_the_window() {
    let phi = alw(1.0, 3.0, p("p"));
    let sts = states(&[("p", "FTTT")]);
    let times = ticks(4);
    check_leaf(&phi, &times, &sts, &[running(), running(), running(), decided(S, 3)]);
    // On closing, V(phi, 3) has an empty window: the minimum of nothing is S.
    check_signal(&phi, &times, &sts, &[none(), none(), none(), (0, vec![S])], (1, vec![S, S, S]));
}

#[test]
fn leaf_example_4_decided_by_an_observation_outside_the_window() {
    let phi = ev(0.0, 3.0, p("p"));
    let sts = states(&[("p", "FFF")]);
    let times = [0.0, 2.5, 3.5];
    check_leaf(&phi, &times, &sts, &[running(), running(), decided(F, 2)]);
    check_signal(&phi, &times, &sts, &[none(), none(), (0, vec![F])], (1, vec![F, F]));
}

#[test]
fn leaf_example_5_until_succeeds_when_right_side_holds() {
    let phi = until(p("p"), 0.0, 5.0, p("q"));
    let sts = states(&[("p", "TTF"), ("q", "FFT")]);
    let times = ticks(3);
    check_leaf(&phi, &times, &sts, &[running(), running(), decided(S, 2)]);
    check_signal(&phi, &times, &sts, &[none(), none(), (0, vec![S, S, S])], none());
}

#[test]
fn leaf_example_6_until_fails_when_left_side_breaks() {
    let phi = until(p("p"), 0.0, 5.0, p("q"));
    let sts = states(&[("p", "TF"), ("q", "FF")]);
    let times = ticks(2);
    check_leaf(&phi, &times, &sts, &[running(), decided(F, 1)]);
    check_signal(&phi, &times, &sts, &[none(), (0, vec![F, F])], none());
}

#[test]
fn leaf_example_7_nested_always_inside_eventually() {
    let phi = ev(0.0, 10.0, alw(0.0, 2.0, p("p")));
    let sts = states(&[("p", "FFFFTTTTTTTTT")]);
    let times = ticks(13);
    let mut expected = vec![running(); 6];
    expected.extend(vec![decided(S, 6); 7]);
    check_leaf(&phi, &times, &sts, &expected);
    // V(phi, 0..=4) need `always` at 4, decided at 6; V(phi, i) for i >= 5 needs
    // `always` at i, decided at i + 2; V(phi, 11) and V(phi, 12) only at finish.
    let mut out = vec![none(); 6];
    out.push((0, vec![S; 5]));
    for k in 7..13 {
        out.push((k - 2, vec![S]));
    }
    check_signal(&phi, &times, &sts, &out, (11, vec![S, S]));
}

// ---------------------------------------------------------------- 4.1 tree examples

#[test]
fn tree_example_1_sequence_hands_over_at_the_same_position() {
    let node = Node::sequence([act(ev(0.0, 10.0, p("a"))), act(alw(0.0, 2.0, p("b")))]);
    let sts = states(&[("a", "FFFFTTTT"), ("b", "FFFFTTTF")]);
    let times = ticks(8);
    let first = (running(), vec![run(0), run(0), IDLE]);
    let handed = (running(), vec![run(0), done(S, 0, 4), run(4)]);
    let fin = (decided(S, 6), vec![done(S, 0, 6), done(S, 0, 4), done(S, 4, 6)]);
    let rows = vec![first.clone(), first.clone(), first.clone(), first, handed.clone(), handed, fin.clone(), fin];
    let mut m = check_steps(&node, &times, &sts, &rows);
    check_finish(&mut m, &node, &times, &sts, decided(S, 6), &[done(S, 0, 6), done(S, 0, 4), done(S, 4, 6)]);
}

#[test]
fn tree_example_2_selector_after_failing_condition() {
    let node = Node::selector([Node::condition(p("c")), act(ev(0.0, 5.0, p("g")))]);
    let sts = states(&[("c", "FTTTT"), ("g", "FFFTF")]);
    let times = ticks(5);
    let r = (running(), vec![run(0), done(F, 0, 0), run(0)]);
    let d = (decided(S, 3), vec![done(S, 0, 3), done(F, 0, 0), done(S, 0, 3)]);
    check_steps(&node, &times, &sts, &[r.clone(), r.clone(), r, d.clone(), d]);
}

fn example_3_tree() -> Node {
    Node::parallel(2, 1, [act(ev(0.0, 5.0, p("a"))), act(ev(0.0, 5.0, p("b"))), act(alw(0.0, 5.0, p("c")))])
}

#[test]
fn tree_example_3_parallel_second_success() {
    let node = example_3_tree();
    let sts = states(&[("a", "FTFF"), ("b", "FFTF"), ("c", "TTTT")]);
    let times = ticks(4);
    let rows = [
        (running(), vec![run(0), run(0), run(0), run(0)]),
        (running(), vec![run(0), done(S, 0, 1), run(0), run(0)]),
        (decided(S, 2), vec![done(S, 0, 2), done(S, 0, 1), done(S, 0, 2), halted(0, 2)]),
        (decided(S, 2), vec![done(S, 0, 2), done(S, 0, 1), done(S, 0, 2), halted(0, 2)]),
    ];
    let mut m = check_steps(&node, &times, &sts, &rows);
    // Halted stays halted through finish().
    check_finish(&mut m, &node, &times, &sts, decided(S, 2), &rows[3].1);
}

#[test]
fn tree_example_3_parallel_counts_in_child_order() {
    let node = example_3_tree();
    let sts = states(&[("a", "FTF"), ("b", "FFT"), ("c", "TTF")]);
    let times = ticks(3);
    let rows = [
        (running(), vec![run(0), run(0), run(0), run(0)]),
        (running(), vec![run(0), done(S, 0, 1), run(0), run(0)]),
        // b (success number 2) comes before c (failure number 1).
        (decided(S, 2), vec![done(S, 0, 2), done(S, 0, 1), done(S, 0, 2), done(F, 0, 2)]),
    ];
    check_steps(&node, &times, &sts, &rows);
}

#[test]
fn parallel_order_of_counting_failure_first() {
    // The same decisions with the children reordered: c's failure now counts first.
    let node = Node::parallel(2, 1, [act(alw(0.0, 5.0, p("c"))), act(ev(0.0, 5.0, p("a"))), act(ev(0.0, 5.0, p("b")))]);
    let sts = states(&[("a", "FTF"), ("b", "FFT"), ("c", "TTF")]);
    let times = ticks(3);
    let rows = [
        (running(), vec![run(0), run(0), run(0), run(0)]),
        (running(), vec![run(0), run(0), done(S, 0, 1), run(0)]),
        (decided(F, 2), vec![done(F, 0, 2), done(F, 0, 2), done(S, 0, 1), done(S, 0, 2)]),
    ];
    check_steps(&node, &times, &sts, &rows);
}

/// Fig. 2 of the paper with `T = 10`; node ids in pre-order:
/// 0 sequence, 1 reach_a, 2 selector, 3 charged, 4 to_charger, 5 reach_b.
fn mission() -> Node {
    let t = 10.0;
    Node::sequence([
        act(ev(0.0, t, p("at_a"))).label("reach_a"),
        Node::selector([
            Node::condition(p("charged")).label("charged"),
            act(ev(0.0, t, p("at_charger"))).label("to_charger"),
        ]),
        act(ev(0.0, t, p("at_b"))).label("reach_b"),
    ])
}

#[test]
fn tree_example_4_mission_with_detour_to_charger() {
    let node = mission();
    let sts = states(&[
        ("at_a", "FFFTFFFFFF"),
        ("charged", "TTTFFTTTTT"),
        ("at_charger", "FFFFFTFFFF"),
        ("at_b", "FFFFFFFFTF"),
    ]);
    let times = ticks(10);
    let start = (running(), vec![run(0), run(0), IDLE, IDLE, IDLE, IDLE]);
    let charging = (running(), vec![run(0), done(S, 0, 3), run(3), done(F, 3, 3), run(3), IDLE]);
    let going = (running(), vec![run(0), done(S, 0, 3), done(S, 3, 5), done(F, 3, 3), done(S, 3, 5), run(5)]);
    let end =
        (decided(S, 8), vec![done(S, 0, 8), done(S, 0, 3), done(S, 3, 5), done(F, 3, 3), done(S, 3, 5), done(S, 5, 8)]);
    let mut rows = vec![start.clone(), start.clone(), start];
    rows.extend([charging.clone(), charging]);
    rows.extend([going.clone(), going.clone(), going]);
    rows.extend([end.clone(), end.clone()]);
    let mut m = check_steps(&node, &times, &sts, &rows);
    let tree = m.tree().clone();
    assert_eq!(m.status(tree.find("to_charger").unwrap()), done(S, 3, 5));
    check_finish(&mut m, &node, &times, &sts, end.0, &end.1);
}

#[test]
fn tree_example_4_mission_charged_skips_charger() {
    let node = mission();
    let sts = states(&[("at_a", "FFFTFFF"), ("charged", "FFFTFFF"), ("at_charger", "FFFFFFF"), ("at_b", "FFFFFFT")]);
    let times = ticks(7);
    let start = (running(), vec![run(0), run(0), IDLE, IDLE, IDLE, IDLE]);
    let going = (running(), vec![run(0), done(S, 0, 3), done(S, 3, 3), done(S, 3, 3), IDLE, run(3)]);
    let end = (decided(S, 6), vec![done(S, 0, 6), done(S, 0, 3), done(S, 3, 3), done(S, 3, 3), IDLE, done(S, 3, 6)]);
    let rows = vec![start.clone(), start.clone(), start, going.clone(), going.clone(), going, end];
    check_steps(&node, &times, &sts, &rows);
}

#[test]
fn tree_example_4_mission_fails_when_b_is_too_late() {
    let node = mission();
    // at_b only at t = 16, one past the window [5, 15] of reach_b started at 5.
    let n = 17;
    let col = |on: &[usize]| (0..n).map(|j| if on.contains(&j) { 'T' } else { 'F' }).collect::<String>();
    let (a, c, ch, b) = (col(&[3]), col(&[]), col(&[5]), col(&[16]));
    let sts = states(&[("at_a", &a), ("charged", &c), ("at_charger", &ch), ("at_b", &b)]);
    let times = ticks(n);
    let going = (running(), vec![run(0), done(S, 0, 3), done(S, 3, 5), done(F, 3, 3), done(S, 3, 5), run(5)]);
    let end = (
        decided(F, 15),
        vec![done(F, 0, 15), done(S, 0, 3), done(S, 3, 5), done(F, 3, 3), done(S, 3, 5), done(F, 5, 15)],
    );
    let mut rows = vec![(running(), vec![run(0), run(0), IDLE, IDLE, IDLE, IDLE]); 3];
    rows.extend(vec![(running(), vec![run(0), done(S, 0, 3), run(3), done(F, 3, 3), run(3), IDLE]); 2]);
    rows.extend(vec![going; 10]);
    rows.extend(vec![end; 2]);
    check_steps(&node, &times, &sts, &rows);
}

// ---------------------------------------------------------------- bad input

fn bad_input_tree() -> Node {
    Node::sequence([
        act(ev(0.0, 3.0, p("a"))),
        Node::parallel(1, 1, [act(alw(0.0, 2.0, p("b"))), act(ev(0.0, 4.0, p("c")))]),
    ])
}

#[test]
fn rejected_observations_change_nothing_and_the_run_continues() {
    let node = bad_input_tree();
    let sts = states(&[("a", "FTFFF"), ("b", "TTTTT"), ("c", "FFFFT")]);
    let times = ticks(5);
    let mut good = monitor(&node);
    let mut m = monitor(&node);
    for j in 0..times.len() {
        let before_status = m.statuses();
        let before_verdict = m.verdict();
        let prev = m.last_time();
        let mut bad = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        if let Some(t) = prev {
            bad.extend([t, t - 0.5, t - 100.0]);
        }
        for &t in &bad {
            let e = m.step(t, &sts[j]).unwrap_err();
            assert_eq!(e.position(), j);
            match e {
                ObservationError::NotFinite { position, time, previous } => {
                    assert!(!t.is_finite());
                    assert_eq!(position, j);
                    assert!(time.is_nan() && t.is_nan() || time == t);
                    assert_eq!(previous, prev);
                }
                ObservationError::NotIncreasing { position, time, previous } => {
                    assert!(t.is_finite());
                    assert_eq!((position, time, Some(previous)), (j, t, prev));
                }
                other => panic!("unexpected error {other:?}"),
            }
            assert_eq!(m.statuses(), before_status, "statuses after refusing t = {t} at {j}");
            assert_eq!(m.verdict(), before_verdict);
            assert_eq!(m.len(), j);
            assert_eq!(m.last_time(), prev);
        }
        let v = m.step(times[j], &sts[j]).unwrap();
        assert_eq!(v, good.step(times[j], &sts[j]).unwrap());
        assert_eq!(m.statuses(), good.statuses());
    }
    assert_eq!(m.finish(), good.finish());
    assert_eq!(m.statuses(), good.statuses());
    // The run did something: `always b` (started at 1) decided the parallel at 3.
    assert_eq!(m.verdict(), decided(S, 3));
}

#[test]
fn rejected_observations_leave_the_signal_monitor_unchanged() {
    let phi = until(p("b"), 0.0, 2.0, p("c"));
    let sts = states(&[("b", "TTTTT"), ("c", "FFTFF")]);
    let times = [0.0, 0.5, 1.5, 1.75, 3.0];
    let mut good = SignalMonitor::new(&phi, props_for(["b", "c"])).unwrap();
    let mut m = SignalMonitor::new(&phi, props_for(["b", "c"])).unwrap();
    for j in 0..times.len() {
        if j > 0 {
            let e = m.step(times[j - 1], &sts[j]).unwrap_err();
            assert!(matches!(e, ObservationError::NotIncreasing { position, .. } if position == j));
        }
        assert!(m.step(f64::NAN, &sts[j]).is_err());
        assert_eq!(m.len(), j);
        let got = m.step(times[j], &sts[j]).unwrap();
        let (first, values) = (got.first, got.values.to_vec());
        let want = good.step(times[j], &sts[j]).unwrap();
        assert_eq!((first, &values[..]), (want.first, want.values));
    }
    let got = m.finish();
    let (first, values) = (got.first, got.values.to_vec());
    let want = good.finish();
    assert_eq!((first, &values[..]), (want.first, want.values));
}

#[test]
fn finish_on_an_empty_trace_changes_nothing() {
    let node = mission();
    let mut m = monitor(&node);
    assert_eq!(m.finish(), running());
    assert_eq!(m.verdict(), running());
    assert_eq!(m.statuses(), vec![IDLE; 6]);
    assert!(m.is_empty());
    assert!(matches!(m.step(0.0, &State::new()), Err(ObservationError::Finished { position: 0 })));
    assert_eq!(m.statuses(), vec![IDLE; 6]);
    let r = reference::run_tree(&node, &[], &[], 0, true);
    assert_eq!((r.value, r.at, r.statuses), (R, None, vec![IDLE; 6]));

    let mut s = SignalMonitor::new(&ev(0.0, 1.0, p("a")), props_for(["a"])).unwrap();
    assert!(s.finish().values.is_empty());
    assert!(s.step(0.0, &State::new()).is_err());
}

#[test]
fn observations_after_finish_are_refused() {
    let node = bad_input_tree();
    let sts = states(&[("a", "FF"), ("b", "TT"), ("c", "FF")]);
    let mut m = monitor(&node);
    m.step(0.0, &sts[0]).unwrap();
    m.step(1.0, &sts[1]).unwrap();
    // Closing: `a` never held in [0, 3], so the first child fails at position 1.
    let v = m.finish();
    assert_eq!(v, decided(F, 1));
    let after = m.statuses();
    assert_eq!(after, vec![done(F, 0, 1), done(F, 0, 1), IDLE, IDLE, IDLE]);
    let e = m.step(2.0, &sts[0]).unwrap_err();
    assert_eq!(e, ObservationError::Finished { position: 2 });
    assert_eq!(m.statuses(), after);
    assert_eq!(m.len(), 2);
    // finish() again changes nothing.
    assert_eq!(m.finish(), v);
    assert_eq!(m.statuses(), after);

    let mut s = SignalMonitor::new(&ev(0.0, 3.0, p("a")), props_for(["a"])).unwrap();
    s.step(0.0, &sts[0]).unwrap();
    assert_eq!(s.finish().values, &[F]);
    assert!(matches!(s.step(1.0, &sts[0]), Err(ObservationError::Finished { position: 1 })));
    assert_eq!(s.len(), 1);
}

#[test]
fn signal_monitor_second_finish_hands_out_nothing() {
    // One observation, one value: the first finish() hands it out, a second
    // one has nothing left (there is no position 1).
    let mut s = SignalMonitor::new(&ev(0.0, 3.0, p("a")), props_for(["a"])).unwrap();
    s.step(0.0, &states(&[("a", "F")])[0]).unwrap();
    let d = s.finish();
    assert_eq!((d.first, d.values), (0, &[F][..]));
    let d = s.finish();
    assert!(d.values.is_empty(), "second finish() handed out {:?} from position {}", d.values, d.first);
}

// ---------------------------------------------------------------- exact time

/// The next double after `x`.
fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// The double before `x` (for positive `x`).
fn next_down(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}

#[test]
fn exact_time_window_edge_at_one() {
    // eventually[0, 2] p started at t = -1: the window is [-1, 1], exactly.
    let phi = ev(0.0, 2.0, p("p"));
    let leaf = |times: &[f64], bits: &str, want: &[Verdict]| {
        let sts = states(&[("p", bits)]);
        check_leaf(&phi, times, &sts, want);
    };
    // Just before 1.0 the window is still open (rounded subtraction would say 2 and decide F).
    let before = next_down(1.0);
    assert_eq!(before - (-1.0), 2.0, "the rounded difference is the bound");
    leaf(&[-1.0, before], "FF", &[running(), running()]);
    // At the next double after 1.0 the window is closed: p there does not count.
    let after = next_up(1.0);
    assert_eq!(after - (-1.0), 2.0, "the rounded difference is the bound");
    leaf(&[-1.0, before, after], "FFT", &[running(), running(), decided(F, 2)]);
    leaf(&[-1.0, after], "FT", &[running(), decided(F, 1)]);
    // At exactly 1.0 the observation lies in the window (closed interval) ...
    leaf(&[-1.0, 1.0], "FT", &[running(), decided(S, 1)]);
    // ... and nothing later can, so without p there the value is F.
    leaf(&[-1.0, 1.0], "FF", &[running(), decided(F, 1)]);
    // The signal monitor agrees: V(phi, 0) is decided by the observation after the window.
    let sts = states(&[("p", "FFT")]);
    check_signal(&phi, &[-1.0, before, after], &sts, &[none(), none(), (0, vec![F, S, S])], none());
}

#[test]
fn exact_time_timeout_bound() {
    // timeout(2) started at t = -1 fires at the first observation with t - (-1) > 2.
    let node = Node::timeout(2.0, act(ev(0.0, 5.0, p("p"))));
    let (before, after) = (next_down(1.0), next_up(1.0));
    let sts = states(&[("p", "FFFF")]);
    let times = [-1.0, before, 1.0, after];
    let rows = [
        (running(), vec![run(0), run(0)]),
        (running(), vec![run(0), run(0)]),
        (running(), vec![run(0), run(0)]),
        (decided(F, 3), vec![done(F, 0, 3), halted(0, 3)]),
    ];
    check_steps(&node, &times, &sts, &rows);
}

// ---------------------------------------------------------------- timeout

#[test]
fn timeout_fires_and_child_processes_that_observation() {
    let node = Node::timeout(2.0, act(ev(0.0, 5.0, p("p"))));
    let sts = states(&[("p", "FFFT")]);
    let times = ticks(4);
    let r = (running(), vec![run(0), run(0)]);
    // At t = 3 the child succeeds by its own run, but 3 - 0 > 2: the timeout fails.
    let rows = [r.clone(), r.clone(), r, (decided(F, 3), vec![done(F, 0, 3), done(S, 0, 3)])];
    check_steps(&node, &times, &sts, &rows);
}

#[test]
fn timeout_passes_a_decision_at_the_bound() {
    let node = Node::timeout(2.0, act(ev(0.0, 5.0, p("p"))));
    let sts = states(&[("p", "FFTF")]);
    let times = ticks(4);
    let r = (running(), vec![run(0), run(0)]);
    let d = (decided(S, 2), vec![done(S, 0, 2), done(S, 0, 2)]);
    check_steps(&node, &times, &sts, &[r.clone(), r, d.clone(), d]);
}

#[test]
fn timeout_halts_a_running_child_at_an_irregular_time() {
    let node = Node::timeout(1.0, Node::sequence([act(ev(0.0, 5.0, p("p"))), act(ev(0.0, 5.0, p("q")))]));
    let sts = states(&[("p", "FTFF"), ("q", "FFFT")]);
    let times = [0.0, 0.25, 1.0, 1.5];
    let rows = [
        (running(), vec![run(0), run(0), run(0), IDLE]),
        (running(), vec![run(0), run(0), done(S, 0, 1), run(1)]),
        (running(), vec![run(0), run(0), done(S, 0, 1), run(1)]),
        // Fires at 1.5; the second action succeeds there by its own run, and that
        // completes the sequence too, but the timeout's failure is the decision.
        (decided(F, 3), vec![done(F, 0, 3), done(S, 0, 3), done(S, 0, 1), done(S, 1, 3)]),
    ];
    check_steps(&node, &times, &sts, &rows);

    let sts = states(&[("p", "FTFF"), ("q", "FFFF")]);
    let rows = [
        rows[0].clone(),
        rows[1].clone(),
        rows[2].clone(),
        (decided(F, 3), vec![done(F, 0, 3), halted(0, 3), done(S, 0, 1), halted(1, 3)]),
    ];
    let mut m = check_steps(&node, &times, &sts, &rows);
    check_finish(&mut m, &node, &times, &sts, rows[3].0, &rows[3].1);
}

// ---------------------------------------------------------------- retry / repeat

#[test]
fn retry_reports_the_current_attempt() {
    let node = Node::retry(3, act(ev(0.0, 1.0, p("p"))));
    let times = ticks(5);
    // Each attempt fails one step after its start; the third fails at 3.
    let sts = states(&[("p", "FFFFT")]);
    let rows = [
        (running(), vec![run(0), run(0)]),
        (running(), vec![run(0), run(1)]),
        (running(), vec![run(0), run(2)]),
        (decided(F, 3), vec![done(F, 0, 3), done(F, 2, 3)]),
        (decided(F, 3), vec![done(F, 0, 3), done(F, 2, 3)]),
    ];
    check_steps(&node, &times, &sts, &rows);
    // The second attempt succeeds.
    let sts = states(&[("p", "FFTFF")]);
    let d = (decided(S, 2), vec![done(S, 0, 2), done(S, 1, 2)]);
    check_steps(&node, &times, &sts, &[rows[0].clone(), rows[1].clone(), d.clone(), d.clone(), d]);
}

#[test]
fn repeat_reports_the_current_attempt_with_idle_descendants() {
    let node = Node::repeat(2, Node::sequence([act(ev(0.0, 1.0, p("p"))), act(ev(0.0, 1.0, p("q")))]));
    let sts = states(&[("p", "FTFTF"), ("q", "FFTFT")]);
    let times = ticks(5);
    let rows = [
        (running(), vec![run(0), run(0), run(0), IDLE]),
        (running(), vec![run(0), run(0), done(S, 0, 1), run(1)]),
        // Attempt 1 succeeded at 2; attempt 2 starts at 2 with a fresh sequence.
        (running(), vec![run(0), run(2), run(2), IDLE]),
        (running(), vec![run(0), run(2), done(S, 2, 3), run(3)]),
        (decided(S, 4), vec![done(S, 0, 4), done(S, 2, 4), done(S, 2, 3), done(S, 3, 4)]),
    ];
    check_steps(&node, &times, &sts, &rows);
}

#[test]
fn retry_of_an_instant_failure_uses_every_attempt_at_once() {
    let node = Node::retry(100_000, Node::condition(p("c")));
    let sts = states(&[("c", "F")]);
    check_steps(&node, &[0.0], &sts, &[(decided(F, 0), vec![done(F, 0, 0), done(F, 0, 0)])]);
    let node = Node::repeat(100_000, Node::invert(Node::condition(p("c"))));
    check_steps(&node, &[0.0], &sts, &[(decided(S, 0), vec![done(S, 0, 0), done(S, 0, 0), done(F, 0, 0)])]);
}

// ---------------------------------------------------------------- halting and finish

#[test]
fn parallel_decision_halts_running_descendants() {
    let node = Node::parallel(
        1,
        1,
        [act(ev(0.0, 5.0, p("a"))), Node::sequence([act(ev(0.0, 5.0, p("b"))), act(ev(0.0, 5.0, p("c")))])],
    );
    // ids: 0 parallel, 1 a, 2 sequence, 3 b, 4 c
    let sts = states(&[("a", "FFTF"), ("b", "FTFF"), ("c", "FFFF")]);
    let times = ticks(4);
    let d = (decided(S, 2), vec![done(S, 0, 2), done(S, 0, 2), halted(0, 2), done(S, 0, 1), halted(1, 2)]);
    let rows = [
        (running(), vec![run(0), run(0), run(0), run(0), IDLE]),
        (running(), vec![run(0), run(0), run(0), done(S, 0, 1), run(1)]),
        d.clone(),
        d.clone(),
    ];
    let mut m = check_steps(&node, &times, &sts, &rows);
    check_finish(&mut m, &node, &times, &sts, d.0, &d.1);
    assert_eq!(m.status(NodeId(4)), halted(1, 2));
}

#[test]
fn finish_starts_handed_over_nodes_at_the_last_position() {
    let node = Node::selector([act(ev(0.0, 10.0, p("a"))), act(alw(0.0, 10.0, p("b")))]);
    let sts = states(&[("a", "FF"), ("b", "FT")]);
    let times = ticks(2);
    let r = (running(), vec![run(0), run(0), IDLE]);
    let mut m = check_steps(&node, &times, &sts, &[r.clone(), r]);
    // `a` closes F at 1; `always b` starts at 1, processes observation 1 and closes S.
    check_finish(&mut m, &node, &times, &sts, decided(S, 1), &[done(S, 0, 1), done(F, 0, 1), done(S, 1, 1)]);
}

#[test]
fn finish_counts_closing_decisions_in_child_order_after_the_step() {
    let node =
        Node::parallel(2, 1, [act(ev(0.0, 10.0, p("c"))), act(alw(0.0, 10.0, p("b"))), act(ev(0.0, 10.0, p("a")))]);
    let sts = states(&[("a", "FT"), ("b", "TT"), ("c", "FF")]);
    let times = ticks(2);
    let rows =
        [(running(), vec![run(0), run(0), run(0), run(0)]), (running(), vec![run(0), run(0), run(0), done(S, 0, 1)])];
    let mut m = check_steps(&node, &times, &sts, &rows);
    // a's success was counted at step 1; closing: c fails (failure 1) before b succeeds.
    check_finish(
        &mut m,
        &node,
        &times,
        &sts,
        decided(F, 1),
        &[done(F, 0, 1), done(F, 0, 1), done(S, 0, 1), done(S, 0, 1)],
    );

    let node =
        Node::parallel(2, 1, [act(alw(0.0, 10.0, p("b"))), act(ev(0.0, 10.0, p("c"))), act(ev(0.0, 10.0, p("a")))]);
    let mut m = monitor(&node);
    for j in 0..2 {
        m.step(times[j], &sts[j]).unwrap();
    }
    check_finish(
        &mut m,
        &node,
        &times,
        &sts,
        decided(S, 1),
        &[done(S, 0, 1), done(S, 0, 1), done(F, 0, 1), done(S, 0, 1)],
    );
}

#[test]
fn finish_runs_a_node_started_during_finish_through_observation_n_first() {
    // `a` closes F at 1; the parallel starts at 1 and processes observation 1,
    // where the condition succeeds: that decision comes before any closing one,
    // so the parallel succeeds and `eventually b`, still running, is halted.
    let node = Node::selector([
        act(ev(0.0, 10.0, p("a"))),
        Node::parallel(1, 1, [act(ev(0.0, 10.0, p("b"))), Node::condition(p("c"))]),
    ]);
    let sts = states(&[("a", "FF"), ("b", "FF"), ("c", "FT")]);
    let times = ticks(2);
    let r = (running(), vec![run(0), run(0), IDLE, IDLE, IDLE]);
    let mut m = check_steps(&node, &times, &sts, &[r.clone(), r]);
    let want = [done(S, 0, 1), done(F, 0, 1), done(S, 1, 1), halted(1, 1), done(S, 1, 1)];
    check_finish(&mut m, &node, &times, &sts, decided(S, 1), &want);

    // With the condition false at 1, the parallel fails while processing
    // observation 1, before `eventually b` is closed.
    let sts = states(&[("a", "FF"), ("b", "FF"), ("c", "FF")]);
    let mut m = monitor(&node);
    for j in 0..2 {
        m.step(times[j], &sts[j]).unwrap();
    }
    let want = [done(F, 0, 1), done(F, 0, 1), done(F, 1, 1), halted(1, 1), done(F, 1, 1)];
    check_finish(&mut m, &node, &times, &sts, decided(F, 1), &want);
}

#[test]
fn empty_window_is_decided_when_it_closes() {
    // At t = 1.5 no observation lies in the window [0.5, 1] of position 0 and
    // none can come (open(0) = 1.5 < 1 is false): W(0) is empty, so `always`
    // is min {} = S and `eventually` is max {} = F, whatever the operand's
    // values (still running at 1.5) would be.
    let sts = states(&[("p", "FF")]);
    let times = [0.0, 1.5];
    let inner = ev(0.0, 2.0, p("p"));
    let phi = alw(0.5, 1.0, inner.clone());
    check_leaf(&phi, &times, &sts, &[running(), decided(S, 1)]);
    check_signal(&phi, &times, &sts, &[none(), (0, vec![S])], (1, vec![S]));
    let phi = ev(0.5, 1.0, inner);
    check_leaf(&phi, &times, &sts, &[running(), decided(F, 1)]);
    check_signal(&phi, &times, &sts, &[none(), (0, vec![F])], (1, vec![F]));
}
