//! Timed automata built from trees: sizes, names, errors, environments, and
//! the worked examples of SEMANTICS.md 3.2 and 4.1 run through the simulation.

use tbt_core::automata::*;
use tbt_core::{Formula, Node, Ternary, Tree, Verdict};

mod simulation;
use simulation::{simulate, simulate_run};

fn p(n: &str) -> Formula {
    Formula::prop(n)
}

fn ev(a: f64, b: f64, f: Formula) -> Formula {
    Formula::eventually(a, b, f).unwrap()
}

fn alw(a: f64, b: f64, f: Formula) -> Formula {
    Formula::always(a, b, f).unwrap()
}

fn tree(n: Node) -> Tree {
    Tree::new(n).unwrap()
}

/// Location and edge counts of every template.
fn sizes(nta: &Nta) -> Vec<(usize, usize)> {
    nta.templates.iter().map(|t| (t.locations.len(), t.edges.len())).collect()
}

/// Root verdicts as (letter, decision position) after every prefix.
fn run(t: &Tree, times: &[f64], vals: &[&[bool]]) -> Vec<(Ternary, Option<usize>)> {
    let vals: Vec<Vec<bool>> = vals.iter().map(|v| v.to_vec()).collect();
    simulate(t, times, &vals).unwrap().into_iter().map(|v| (v.value, v.at)).collect()
}

use Ternary::{Failure as F, Running as R, Success as S};

#[test]
fn leaf_examples_of_semantics_3_2() {
    let t = tree(Node::action(ev(0.0, 3.0, p("p"))));
    let times = [0.0, 1.0, 2.0, 3.0];
    // 1. S at t = 2.
    assert_eq!(
        run(&t, &times, &[&[false], &[false], &[true], &[false]]),
        [(R, None), (R, None), (S, Some(2)), (S, Some(2))]
    );
    // 2. F at t = 3 (open is 3 - 0 < 3: false).
    assert_eq!(run(&t, &times, &[&[false][..]; 4]), [(R, None), (R, None), (R, None), (F, Some(3))]);
    // 3. always[1,3] p, p = F,T,T,T: S at t = 3.
    let t3 = tree(Node::action(alw(1.0, 3.0, p("p"))));
    assert_eq!(run(&t3, &times, &[&[false], &[true], &[true], &[true]]).last(), Some(&(S, Some(3))));
    // 4. times 0, 2.5, 3.5: F decided at the observation outside the window.
    assert_eq!(run(&t, &[0.0, 2.5, 3.5], &[&[false][..]; 3]), [(R, None), (R, None), (F, Some(2))]);
    // 5., 6. p until[0,5] q.
    let u = tree(Node::action(Formula::until(p("p"), 0.0, 5.0, p("q")).unwrap()));
    assert_eq!(
        run(&u, &times[..3], &[&[true, false], &[true, false], &[false, true]]),
        [(R, None), (R, None), (S, Some(2))]
    );
    assert_eq!(run(&u, &times[..2], &[&[true, false], &[false, false]]), [(R, None), (F, Some(1))]);
}

#[test]
fn nested_hold_leaves_decide_where_the_semantics_does() {
    // Example 7 of SEMANTICS 3.2: the window of `always` started at 4 closes at 6.
    let t = tree(Node::action(ev(0.0, 10.0, alw(0.0, 2.0, p("p")))));
    let times: Vec<f64> = (0..=12).map(f64::from).collect();
    let vals: Vec<&[bool]> = (0..=12).map(|k| if k < 4 { &[false][..] } else { &[true][..] }).collect();
    let got = run(&t, &times, &vals);
    assert_eq!(got[5], (R, None));
    assert_eq!(got[6], (S, Some(6)));
    // The observation at exactly start + d must satisfy p; one strictly after
    // closes the inner window without reading p.
    assert_eq!(run(&t, &[0.0, 1.0, 2.0], &[&[true], &[true], &[false]]).last(), Some(&(R, None)));
    assert_eq!(run(&t, &[0.0, 1.0, 2.0], &[&[true], &[true], &[true]]).last(), Some(&(S, Some(2))));
    assert_eq!(run(&t, &[0.0, 1.0, 3.0], &[&[true], &[true], &[false]]).last(), Some(&(S, Some(2))));
    // A run that starts at the outer window's end still counts; once it breaks
    // with the window closed, the leaf fails.
    let short = tree(Node::action(ev(0.0, 3.0, alw(0.0, 2.0, p("p")))));
    let times = [0.0, 1.0, 2.0, 3.0, 4.0];
    let v = [&[false][..], &[false], &[false], &[true], &[false]];
    assert_eq!(run(&short, &times, &v), [(R, None), (R, None), (R, None), (R, None), (F, Some(4))]);
    // Ended while that run is pending, it succeeds (open false: its window's
    // observed positions all satisfy p).
    assert_eq!(finish(&short, &times[..4], &v[..4]).0, Verdict { value: S, at: Some(3) });
    // A run starting after the window does not count.
    assert_eq!(run(&short, &[0.0, 3.5], &[&[false], &[true]]), [(R, None), (F, Some(1))]);
    // With a > 0, the counted start of a run begun before the window is its
    // first observation inside: here t = 2, so the run is S at t = 4.
    let late = tree(Node::action(ev(2.0, 5.0, alw(0.0, 2.0, p("p")))));
    let times = [0.0, 1.0, 2.0, 3.0, 4.0];
    assert_eq!(run(&late, &times, &[&[true][..]; 5]).last(), Some(&(S, Some(4))));
    assert_eq!(run(&late, &times[..4], &[&[true][..]; 4]).last(), Some(&(R, None)));
    // The dual: throughout [0,3], p within 2. Every start up to t = 2 sees p at
    // t = 2; the start at 3 sees none at 3, 4, 5: F at t = 5.
    let dual = tree(Node::action(alw(0.0, 3.0, ev(0.0, 2.0, p("p")))));
    let times = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let v = [&[false][..], &[false], &[true], &[false], &[false], &[false]];
    assert_eq!(run(&dual, &times, &v), [(R, None), (R, None), (R, None), (R, None), (R, None), (F, Some(5))]);
    assert_eq!(finish(&dual, &times[..5], &v[..5]).0, Verdict { value: F, at: Some(4) });
    // With p at t = 4 too, the start at 3 succeeds there, and the window is
    // closed: S at t = 4.
    let v = [&[false][..], &[false], &[true], &[false], &[true], &[false]];
    assert_eq!(run(&dual, &times, &v).last(), Some(&(S, Some(4))));
    // Two hold clocks, one per nested operator.
    let both = tree(Node::action(ev(0.0, 10.0, alw(0.0, 2.0, p("p"))).and(alw(0.0, 3.0, ev(0.0, 1.0, p("q"))))));
    let nta = build(&both, 1.0).unwrap();
    let names: Vec<&str> = nta.clocks.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["x_n0", "y_n0", "y_n0_2"]);
}

#[test]
fn nested_operators_outside_the_fragment_are_refused_by_name() {
    // An inner window that does not start at 0 has no exact automaton.
    let t =
        tree(Node::sequence([Node::action(ev(0.0, 1.0, p("a"))), Node::action(ev(0.0, 10.0, alw(1.0, 2.0, p("p"))))]));
    let e = build(&t, 1.0).unwrap_err();
    assert_eq!(
        e,
        AutomataError::Unsupported { node: tbt_core::NodeId(2), subformula: "eventually[0, 10] always[1, 2] p".into() }
    );
    assert!(e.to_string().contains("`eventually[0, 10] always[1, 2] p`"), "{e}");
    assert!(e.to_string().contains("always[0, d]"), "{e}");
    let u = tree(Node::action(Formula::until(ev(0.0, 1.0, p("a")), 0.0, 2.0, p("b")).unwrap()));
    assert!(matches!(simulate(&u, &[0.0], &[vec![true, true]]), Err(AutomataError::Unsupported { .. })));
}

#[test]
fn tree_examples_of_semantics_4_1() {
    let times: Vec<f64> = (0..8).map(f64::from).collect();
    // 1. Sequence(eventually[0,10] a, always[0,2] b): a from t = 4, b at 4, 5, 6: (S, 6).
    let t1 = tree(Node::sequence([Node::action(ev(0.0, 10.0, p("a"))), Node::action(alw(0.0, 2.0, p("b")))]));
    let v1: Vec<Vec<bool>> = (0..8).map(|t| vec![t >= 4, (4..=6).contains(&t)]).collect();
    let r1 = simulate(&t1, &times, &v1).unwrap();
    assert_eq!(r1[5], Verdict::RUNNING);
    assert_eq!(r1[6], Verdict { value: S, at: Some(6) });
    // 2. Selector(Condition(c), eventually[0,5] g): the action starts at 0, succeeds at 3.
    let t2 = tree(Node::selector([Node::condition(p("c")), Node::action(ev(0.0, 5.0, p("g")))]));
    let v2: Vec<Vec<bool>> = (0..5).map(|t| vec![false, t == 3]).collect();
    assert_eq!(simulate(&t2, &times[..5], &v2).unwrap()[3], Verdict { value: S, at: Some(3) });
    // 3. Parallel[2,1]: second success at 2; with c false at 2, b is counted first.
    let t3 = tree(Node::parallel(
        2,
        1,
        [Node::action(ev(0.0, 5.0, p("a"))), Node::action(ev(0.0, 5.0, p("b"))), Node::action(alw(0.0, 5.0, p("c")))],
    ));
    let v3: Vec<Vec<bool>> = (0..4).map(|t| vec![t == 1, t == 2, true]).collect();
    assert_eq!(simulate(&t3, &times[..4], &v3).unwrap()[2], Verdict { value: S, at: Some(2) });
    let v3b: Vec<Vec<bool>> = (0..4).map(|t| vec![t == 1, t == 2, t != 2]).collect();
    assert_eq!(simulate(&t3, &times[..4], &v3b).unwrap()[2], Verdict { value: S, at: Some(2) });
    // The same children in another order: the failure of c is counted first.
    let t3c = tree(Node::parallel(
        2,
        1,
        [Node::action(ev(0.0, 5.0, p("a"))), Node::action(alw(0.0, 5.0, p("c"))), Node::action(ev(0.0, 5.0, p("b")))],
    ));
    let v3c: Vec<Vec<bool>> = (0..4).map(|t| vec![t == 1, t != 2, t == 2]).collect();
    assert_eq!(simulate(&t3c, &times[..4], &v3c).unwrap()[2], Verdict { value: F, at: Some(2) });
}

#[test]
fn hand_over_happens_at_the_same_observation() {
    // Both conditions and the action see observation 0; the action decides at 0.
    let t =
        tree(Node::sequence([Node::condition(p("a")), Node::condition(p("b")), Node::action(ev(0.0, 1.0, p("c")))]));
    assert_eq!(run(&t, &[0.0], &[&[true, true, true]]), [(S, Some(0))]);
    // Retry restarts at the failing observation; Timeout fails at the first
    // observation past its bound.
    let r = tree(Node::retry(2, Node::action(ev(0.0, 1.0, p("a")))));
    assert_eq!(run(&r, &[0.0, 1.5, 2.0], &[&[false], &[false], &[true]]), [(R, None), (R, None), (S, Some(2))]);
    let to = tree(Node::timeout(1.0, Node::action(ev(0.0, 5.0, p("a")))));
    assert_eq!(run(&to, &[0.0, 1.0, 1.25], &[&[false], &[false], &[true]]), [(R, None), (R, None), (F, Some(2))]);
}

#[test]
fn sizes_are_pinned() {
    // A Sequence of N conditions: N entries, success, failure (the N + 2 of
    // Sec. 5.3) and the idle location before the first observation; two edges
    // per condition and the start edge.
    for n in 1..6 {
        let names: Vec<String> = (0..n).map(|i| format!("c{i}")).collect();
        let t = tree(Node::sequence(names.iter().map(|c| Node::condition(p(c)))));
        let nta = build(&t, 1.0).unwrap();
        assert_eq!(sizes(&nta), [(n + 3, 2 * n + 1)]);
        // Nested Sequences and Selectors add no location (Sec. 5.3).
        let half = n / 2;
        if half > 0 {
            let nested = tree(Node::sequence([
                Node::selector(names[..half].iter().map(|c| Node::condition(p(c)))),
                Node::sequence(names[half..].iter().map(|c| Node::condition(p(c)))),
            ]));
            assert_eq!(build(&nested, 1.0).unwrap().size().0, n + 3);
        }
    }
    // One eventually leaf: idle, entry, wait, step, success, failure; edges:
    // start; from the entry p, and !p split on `finished` (closed at once:
    // failure; else wait); the trigger and `close` into the step; from the
    // step the closing edge and 5 more (x < 3: p / !p; x == 3: p / !p; x > 3).
    let leaf = build(&tree(Node::action(ev(0.0, 3.0, p("p")))), 1.0).unwrap();
    assert_eq!(sizes(&leaf), [(6, 12)]);
    assert_eq!(leaf.clocks.len(), 1);
    // The mobile-robot mission (Fig. 2): three actions, one condition.
    let mission = tree(Node::sequence([
        Node::action(ev(0.0, 3.0, p("at_a"))),
        Node::selector([Node::condition(p("charged")), Node::action(ev(0.0, 3.0, p("at_charger")))]),
        Node::action(ev(0.0, 3.0, p("at_b"))),
    ]));
    let nta = build(&mission, 1.0).unwrap();
    assert_eq!(sizes(&nta), [(13, 36)]);
    assert_eq!(nta.clocks.len(), 3);
    // Parallel[2,1] of three leaves: a root template with the counters and one
    // template per child. Root: idle, entry, call/ret per child, drain/ret for
    // children 1 and 2 (asked after a decision), wait, success, failure.
    // Edges: start, entry, 3 ticks; ret0 and ret1: 2 for success (below and
    // at M - 1), 1 for failure, 1 running; ret2: the same, but its "go on"
    // edges (success below M - 1, running) split on `finished` (a closing
    // pass, else wait); 2 drain ticks, 3 replies at the first drain, 3 at
    // the second split by the counters into the two exits; wait: obs, close.
    let par = tree(Node::parallel(
        2,
        1,
        [Node::action(ev(0.0, 3.0, p("a"))), Node::action(ev(0.0, 3.0, p("b"))), Node::action(alw(0.0, 3.0, p("c")))],
    ));
    let nta = build(&par, 1.0).unwrap();
    let root_edges = 1 + 1 + 3 + (4 + 4 + 6) + (2 + 3 + 6) + 2;
    // A child: idle, entry, wait, step, done, done_ack; edges: start, 3 from
    // the entry, tick, 6 from the step, done's tick and reply, 2 resets by `run`.
    let child = (6, 1 + 3 + 1 + 6 + 2 + 2);
    assert_eq!(sizes(&nta), [(15, root_edges), child, child, child]);
    let names: Vec<&str> = nta.vars.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "c", "finished", "m_n0", "k_n0", "closing_n0"]);
    assert_eq!(nta.channels.len(), 3 + 4 * 3);
    assert_eq!(nta.channel(nta.interface.close).kind, ChannelKind::Broadcast);
    assert_eq!(nta.channel(ChannelId(2)).kind, ChannelKind::Broadcast);
    // A Parallel with one child is the child (Algorithm 2, line 1).
    let one = tree(Node::parallel(1, 1, [Node::action(ev(0.0, 3.0, p("p")))]));
    assert_eq!(sizes(&build(&one, 1.0).unwrap()), [(6, 12)]);
    // Decorators: Not adds nothing, Timeout a clock, Retry a counter and a clock.
    let not = build(&tree(Node::invert(Node::action(ev(0.0, 3.0, p("p"))))), 1.0).unwrap();
    assert_eq!(sizes(&not), [(6, 12)]);
    let to = build(&tree(Node::timeout(2.0, Node::action(ev(0.0, 3.0, p("p"))))), 1.0).unwrap();
    assert_eq!((to.clocks.len(), to.size().0), (2, 6));
    let re = build(&tree(Node::retry(3, Node::action(ev(0.0, 3.0, p("p"))))), 1.0).unwrap();
    assert_eq!((re.clocks.len(), re.vars.len(), re.size().0), (2, 3, 6));
    assert_eq!(re.vars[2].kind, VarKind::Int { min: 0, max: 2, init: 0 });
}

#[test]
fn networks_are_deterministic_and_valid() {
    let t = tree(Node::sequence([
        Node::parallel(
            1,
            2,
            [Node::action(ev(0.0, 3.0, p("a"))).label("reach a"), Node::retry(2, Node::condition(p("b")))],
        ),
        Node::timeout(4.0, Node::action(Formula::until(p("a"), 1.0, 2.0, p("b")).unwrap())),
    ]));
    let a = build(&t, 0.5).unwrap();
    assert_eq!(a, build(&t, 0.5).unwrap());
    assert_eq!(a.validate(), Ok(()));
    // Labels become identifiers.
    assert!(a.templates.iter().any(|t| t.name == "T_reach_a"));
    assert!(a.clocks.iter().any(|c| c.name == "x_reach_a"));
    // Constants are ticks of the unit: the until window [1, 2] in halves.
    let bounds: Vec<i64> = a
        .templates
        .iter()
        .flat_map(|t| &t.edges)
        .flat_map(|e| e.guard.constraints())
        .filter_map(|c| match c {
            Constraint::Clock(cc) => Some(cc.bound),
            _ => None,
        })
        .collect();
    assert!(bounds.contains(&8) && bounds.contains(&4) && bounds.contains(&2), "{bounds:?}");
    assert!(bounds.iter().all(|&b| b >= 0));
}

#[test]
fn names_are_unique_identifiers_and_keywords_are_left_to_the_printers() {
    // Labels and propositions that are not identifiers, or are keywords of a
    // model checker: the network makes them identifiers, unique, and keeps
    // keywords (each printer renames what its target reserves).
    let words = ["xor", "then", "reach-a", "reach_a", "9lives"];
    let leaves = words.iter().map(|w| Node::action(ev(0.0, 2.0, p(w))).label(*w));
    let t = tree(Node::sequence(leaves).label("int"));
    let nta = build(&t, 1.0).unwrap();
    let vars: Vec<&str> = nta.vars.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(vars[..5], ["xor", "then", "reach_a", "reach_a_2", "_9lives"]);
    let processes: Vec<&str> = nta.system.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(processes, ["int"]);
    let is_identifier = |s: &str| {
        s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    let mut globals: Vec<&str> = nta.clocks.iter().map(|c| c.name.as_str()).collect();
    globals.extend(&vars);
    globals.extend(nta.channels.iter().map(|c| c.name.as_str()));
    globals.extend(nta.templates.iter().map(|t| t.name.as_str()));
    globals.extend(&processes);
    assert!(globals.iter().all(|n| is_identifier(n)), "{globals:?}");
    let count = globals.len();
    globals.sort_unstable();
    globals.dedup();
    assert_eq!(globals.len(), count);
    assert!(nta.templates.iter().flat_map(|t| &t.locations).all(|l| is_identifier(&l.name)));
    assert_eq!(nta.validate(), Ok(()));
}

#[test]
fn time_units() {
    let t = tree(Node::action(ev(0.0, 2.5, p("p"))));
    assert!(build(&t, 0.5).is_ok());
    assert!(build(&t, 0.1).is_ok());
    let e = build(&t, 1.0).unwrap_err();
    assert_eq!(e, AutomataError::TimeUnit { what: "node 0: interval bound".into(), bound: 2.5, unit: 1.0 });
    assert!(matches!(build(&t, 0.0), Err(AutomataError::BadUnit(_))));
    assert!(matches!(build(&t, f64::NAN), Err(AutomataError::BadUnit(_))));
    let to = tree(Node::timeout(0.3, Node::condition(p("p"))));
    assert!(matches!(build(&to, 0.25), Err(AutomataError::TimeUnit { .. })));
    assert_eq!(to_ticks(0.3, 0.1, "b"), Ok(3));
    assert_eq!(to_ticks(3.0000000001, 1.0, "b"), Ok(3));
    assert!(to_ticks(3.001, 1.0, "b").is_err());
    // The exact unit is a power of two that divides every bound.
    assert_eq!(exact_time_unit(&t), Ok(0.5));
    assert_eq!(exact_time_unit(&tree(Node::condition(p("p")))), Ok(1.0));
    let u = exact_time_unit(&to).unwrap();
    assert_eq!((0.3 / u).fract(), 0.0);
}

#[test]
fn decimal_time_stamps_agree_with_exact_arithmetic() {
    // 1.1 - 0.1 > 1 exactly: the window [0, 1] started at 0.1 misses 1.1.
    let t = tree(Node::action(ev(0.0, 1.0, p("p"))));
    let r = run(&t, &[0.1, 1.1], &[&[false], &[true]]);
    assert_eq!(r, [(R, None), (F, Some(1))]);
}

#[test]
fn decimal_bounds_and_time_stamps_need_no_common_time_unit() {
    // A flat spec with the bounds 0.3 and 0.5 sampled every 0.1 s: the
    // largest power of two that divides both bounds is 2^-54, in which 0.5
    // is 2^53 ticks, beyond the model's integers; the simulation needs no
    // such unit and decides where the monitor does.
    let reach = Node::action(ev(0.3, 0.5, p("p"))).label("reach");
    let t = tree(Node::sequence([Node::condition(p("q")).label("ready"), reach]));
    assert!(matches!(exact_time_unit(&t), Err(AutomataError::TooLarge(_))));
    let times: Vec<f64> = (0..8).map(|k| k as f64 * 0.1).collect();
    let vals = |hit: usize| -> Vec<Vec<bool>> { (0..8).map(|k| vec![true, k == hit]).collect() };
    for hit in 0..8 {
        let expected = {
            let mut m = tbt_core::Monitor::new(t.clone(), tbt_core::Props::indexed(t.props())).unwrap();
            let verdicts: Vec<Verdict> =
                times.iter().zip(vals(hit)).map(|(&x, v)| m.step(x, &v[..]).unwrap()).collect();
            (verdicts, m.finish())
        };
        let run = simulate_run(&t, &times, &vals(hit)).unwrap();
        assert_eq!((run.verdicts, run.finish), expected, "p at observation {hit}");
    }
    // 0.1 * 3 = 0.30000000000000004 > 0.3 and 0.1 * 5 = 0.5: observations 3
    // to 5 lie in the window, and at 5 it has ended.
    let single = tree(Node::action(ev(0.3, 0.5, p("p"))));
    for (hit, decided) in [(2, (F, Some(5))), (3, (S, Some(3))), (5, (S, Some(5))), (6, (F, Some(5)))] {
        let vals: Vec<Vec<bool>> = (0..8).map(|k| vec![k == hit]).collect();
        let r = simulate(&single, &times, &vals).unwrap();
        assert_eq!((r[7].value, r[7].at), decided, "p at observation {hit}");
    }
}

#[test]
fn bad_traces_are_errors_with_positions() {
    let t = tree(Node::action(ev(0.0, 1.0, p("p"))));
    let e = simulate(&t, &[0.0, 1.0, 1.0], &[vec![false], vec![false], vec![false]]).unwrap_err();
    assert!(matches!(e, AutomataError::Trace { position: 2, .. }), "{e}");
    assert!(e.to_string().contains("not greater than the previous time stamp 1"), "{e}");
    assert!(matches!(simulate(&t, &[f64::NAN], &[vec![false]]), Err(AutomataError::Trace { position: 0, .. })));
    assert_eq!(simulate(&t, &[], &[]), Ok(vec![]));
    // A refused observation leaves the simulator as it was.
    let mut sim = Simulator::new(build(&t, 1.0).unwrap()).unwrap();
    sim.step(0.0, &[false]).unwrap();
    assert!(sim.step(-1.0, &[true]).is_err());
    assert_eq!(sim.len(), 1);
    assert_eq!(sim.step(0.5, &[true]).unwrap(), Verdict { value: S, at: Some(1) });
}

#[test]
fn errors_are_kinds_with_fields_and_say_where_and_what() {
    let t = tree(Node::action(ev(0.0, 1.0, p("p"))));
    let mut nta = build(&t, 1.0).unwrap();
    let e = add_trace_environment(&mut nta, &[0.0], &[]).unwrap_err();
    assert_eq!(e, AutomataError::Trace { position: 0, problem: TraceProblem::Lengths { times: 1, valuations: 0 } });
    assert_eq!(e.to_string(), "observation 0: 1 time stamps but 0 valuations");
    let mut sim = Simulator::new(build(&t, 1.0).unwrap()).unwrap();
    sim.finish().unwrap();
    let e = sim.step(0.0, &[true]).unwrap_err();
    assert_eq!(e, AutomataError::Trace { position: 0, problem: TraceProblem::AfterFinish });
    let bounds = tree(Node::action(ev(0.3, 0.5, p("p"))));
    let e = exact_time_unit(&bounds).unwrap_err();
    assert!(matches!(&e, AutomataError::TooLarge(Limit::ExactTicks { bound, .. }) if *bound == 0.5), "{e:?}");
    assert!(e.to_string().starts_with("node 0: interval bound = 0.5 in exact ticks of "), "{e}");
    let many = Formula::Or((0..=MAX_LEAF_PROPS).map(|i| p(&format!("q{i}"))).collect());
    let e = build(&tree(Node::action(many)), 1.0).unwrap_err();
    assert!(matches!(e, AutomataError::TooLarge(Limit::LeafPropositions { count, .. }) if count == MAX_LEAF_PROPS + 1));
    assert!(e.to_string().contains(&format!("at most {MAX_LEAF_PROPS} are supported")), "{e}");
    // An inconsistent network is refused with what is wrong.
    let mut nta = build(&t, 1.0).unwrap();
    nta.clocks.push(nta.clocks[0].clone());
    let name = nta.clocks[0].name.clone();
    assert_eq!(nta.validate(), Err(ValidationError::DuplicateName { name: name.clone() }));
    let e = Simulator::new(nta).unwrap_err();
    assert_eq!(e.to_string(), format!("simulation: the name `{name}` is declared twice"));
}

#[test]
fn trace_environment_plays_the_observations() {
    let t = tree(Node::action(ev(0.0, 3.0, p("p"))));
    let mut nta = build(&t, 0.5).unwrap();
    let env = add_trace_environment(&mut nta, &[1.0, 2.5, 4.0], &[vec![false], vec![true], vec![false]]).unwrap();
    assert_eq!(nta.interface.environment, Some(env));
    assert_eq!(nta.validate(), Ok(()));
    let e = nta.template(env);
    // before0..before3 and obs0..obs2; per observation: the timed edge that
    // sets the propositions and the broadcast.
    assert_eq!((e.locations.len(), e.edges.len()), (7, 6));
    let obs_edges = e.edges.iter().filter(|x| x.sync == Some(Sync::send(nta.interface.observe))).count();
    assert_eq!(obs_edges, 3);
    // Time stamps in ticks of 0.5 since the first observation: 0, 3, 6.
    let at: Vec<i64> = e.locations.iter().flat_map(|l| &l.invariant).map(|c| c.bound).collect();
    assert_eq!(at, [0, 3, 6]);
    assert!(matches!(
        add_trace_environment(&mut nta, &[0.0, 0.3], &[vec![], vec![]]),
        Err(AutomataError::TimeUnit { .. })
    ));
    // The simulator plays the environment itself and ignores the template.
    let mut sim = Simulator::new(nta).unwrap();
    assert_eq!(sim.step(1.0, &[false]).unwrap(), Verdict::RUNNING);
    assert_eq!(sim.step(2.5, &[true]).unwrap(), Verdict { value: S, at: Some(1) });
}

#[test]
fn free_environment_offers_every_valuation() {
    let t = tree(Node::sequence([Node::condition(p("a")), Node::action(ev(0.0, 3.0, p("b")))]));
    let mut nta = build(&t, 1.0).unwrap();
    let env = add_free_environment(&mut nta);
    assert_eq!(nta.validate(), Ok(()));
    let e = nta.template(env);
    // init, ready, one committed location per proposition, send.
    assert_eq!(e.locations.len(), 2 + 2 + 1);
    // two entries into the chain, true/false per proposition, the broadcast.
    assert_eq!(e.edges.len(), 2 + 2 * 2 + 1);
    // A second environment replaces the first.
    let again = add_free_environment(&mut nta);
    assert_eq!(again, env);
    assert_eq!(nta.templates.len(), 2);
}

/// The verdict after `finish()` and every node's status then.
fn finish(t: &Tree, times: &[f64], vals: &[&[bool]]) -> (Verdict, Vec<NodeStatus>) {
    let vals: Vec<Vec<bool>> = vals.iter().map(|v| v.to_vec()).collect();
    let r = simulate_run(t, times, &vals).unwrap();
    (r.finish, r.finish_statuses)
}

use tbt_core::NodeStatus::{self, Done, Halted, Idle, Running};

#[test]
fn closing_a_leaf_decides_with_open_false() {
    let times = [0.0, 1.0];
    // A waiting eventually fails, a waiting always succeeds, a waiting until fails.
    let e = tree(Node::action(ev(0.0, 3.0, p("p"))));
    assert_eq!(finish(&e, &times, &[&[false], &[false]]).0, Verdict { value: F, at: Some(1) });
    let a = tree(Node::action(alw(0.0, 3.0, p("p"))));
    assert_eq!(finish(&a, &times, &[&[true], &[true]]).0, Verdict { value: S, at: Some(1) });
    // always[2,3] p: the window holds no observed position: S.
    let late = tree(Node::action(alw(2.0, 3.0, p("p"))));
    assert_eq!(finish(&late, &times, &[&[false], &[false]]).0, Verdict { value: S, at: Some(1) });
    let u = tree(Node::action(Formula::until(p("p"), 0.0, 5.0, p("q")).unwrap()));
    assert_eq!(finish(&u, &times, &[&[true, false], &[true, false]]).0, Verdict { value: F, at: Some(1) });
    // Boolean combinations combine the closed values: !eventually || always.
    let c = tree(Node::action(ev(0.0, 3.0, p("p")).not().and(alw(0.0, 3.0, p("q")))));
    assert_eq!(finish(&c, &times, &[&[false, true], &[false, true]]).0, Verdict { value: S, at: Some(1) });
    // A decision made before finish stands.
    let (v, st) = finish(&e, &[0.0, 1.0, 2.0], &[&[false], &[true], &[false]]);
    assert_eq!((v, st), (Verdict { value: S, at: Some(1) }, vec![Done { value: S, start: 0, at: 1 }]));
}

#[test]
fn nodes_started_during_finish_process_the_last_observation_then_close() {
    // Sequence(always[0,5] a, always[0,5] b): a holds throughout; closing the
    // first child hands over at 1; the second child sees observation 1.
    let t = tree(Node::sequence([Node::action(alw(0.0, 5.0, p("a"))), Node::action(alw(0.0, 5.0, p("b")))]));
    let (v, st) = finish(&t, &[0.0, 1.0], &[&[true, false], &[true, true]]);
    assert_eq!(v, Verdict { value: S, at: Some(1) });
    assert_eq!(st[2], Done { value: S, start: 1, at: 1 });
    let (v, st) = finish(&t, &[0.0, 1.0], &[&[true, false], &[true, false]]);
    assert_eq!((v, st[2]), (Verdict { value: F, at: Some(1) }, Done { value: F, start: 1, at: 1 }));
    // A Parallel started during finish first lets every child process the last
    // observation (the condition succeeds there), and only then closes the
    // children still running: the eventually is halted, not failed.
    let t = tree(Node::sequence([
        Node::action(alw(0.0, 5.0, p("a"))),
        Node::parallel(1, 1, [Node::action(ev(0.0, 5.0, p("b"))), Node::condition(p("c"))]),
    ]));
    let (v, st) = finish(&t, &[0.0, 1.0], &[&[true, false, false], &[true, false, true]]);
    assert_eq!(v, Verdict { value: S, at: Some(1) });
    assert_eq!(
        st,
        [
            Done { value: S, start: 0, at: 1 },
            Done { value: S, start: 0, at: 1 },
            Done { value: S, start: 1, at: 1 },
            Halted { start: 1, at: 1 },
            Done { value: S, start: 1, at: 1 },
        ]
    );
    // Retry restarts at the last position; the fresh attempt fails there too.
    let r = tree(Node::retry(3, Node::action(ev(0.0, 5.0, p("a")))));
    let (v, st) = finish(&r, &[0.0, 1.0], &[&[false], &[false]]);
    assert_eq!(v, Verdict { value: F, at: Some(1) });
    assert_eq!(st, [Done { value: F, start: 0, at: 1 }, Done { value: F, start: 1, at: 1 }]);
    // A Timeout whose child closes within the bound takes the child's value.
    let to = tree(Node::timeout(2.0, Node::action(alw(0.0, 5.0, p("a")))));
    assert_eq!(finish(&to, &[0.0, 1.0], &[&[true], &[true]]).0, Verdict { value: S, at: Some(1) });
}

#[test]
fn a_closing_parallel_counts_in_child_order() {
    // Both children are running at the last observation; closing decides the
    // always S and the eventually F, counted in child order.
    let kids = || [Node::action(alw(0.0, 5.0, p("a"))), Node::action(ev(0.0, 5.0, p("b")))];
    let t = tree(Node::parallel(1, 1, kids()));
    let (v, st) = finish(&t, &[0.0, 1.0], &[&[true, false], &[true, false]]);
    assert_eq!(v, Verdict { value: S, at: Some(1) });
    // The second child still closes by its own rule: done, not halted.
    assert_eq!(st[2], Done { value: F, start: 0, at: 1 });
    let [x, y] = kids();
    let swapped = tree(Node::parallel(1, 1, [y, x]));
    // Propositions in the order of first occurrence: b, a.
    assert_eq!(swapped.props(), ["b", "a"]);
    assert_eq!(finish(&swapped, &[0.0, 1.0], &[&[false, true], &[false, true]]).0, Verdict { value: F, at: Some(1) });
}

#[test]
fn finish_on_an_empty_trace_changes_nothing_and_ends_the_trace() {
    let t = tree(Node::sequence([Node::condition(p("a")), Node::action(ev(0.0, 3.0, p("b")))]));
    let mut sim = Simulator::for_tree(&t).unwrap();
    assert_eq!(sim.finish(), Ok(Verdict::RUNNING));
    assert_eq!(sim.statuses(), Some(vec![Idle, Idle, Idle]));
    assert!(sim.is_finished());
    let e = sim.step(0.0, &[true, true]).unwrap_err();
    assert!(matches!(e, AutomataError::Trace { position: 0, .. }), "{e}");
    // Idempotent after a non-empty trace too.
    let mut sim = Simulator::for_tree(&t).unwrap();
    sim.step(0.0, &[true, false]).unwrap();
    assert_eq!(
        sim.statuses(),
        Some(vec![Running { since: 0 }, Done { value: S, start: 0, at: 0 }, Running { since: 0 }])
    );
    let v = sim.finish().unwrap();
    assert_eq!(v, Verdict { value: F, at: Some(0) });
    assert_eq!(sim.finish(), Ok(v));
    // A simulator of a bare network has no statuses.
    assert_eq!(Simulator::new(build(&t, 1.0).unwrap()).unwrap().statuses(), None);
}

#[test]
fn children_of_a_deciding_parallel_process_the_observation() {
    // Parallel[1,1](a, eventually[0,5] b, c) with a and c true at 0: the
    // first child decides; the others still process observation 0: c decides
    // there by its own run (done), the eventually keeps running (halted).
    let t = tree(Node::parallel(
        1,
        1,
        [Node::condition(p("a")), Node::action(ev(0.0, 5.0, p("b"))), Node::condition(p("c"))],
    ));
    let r = simulate_run(&t, &[0.0], &[vec![true, false, true]]).unwrap();
    assert_eq!(r.verdicts, [Verdict { value: S, at: Some(0) }]);
    assert_eq!(
        r.statuses,
        [
            Done { value: S, start: 0, at: 0 },
            Done { value: S, start: 0, at: 0 },
            Halted { start: 0, at: 0 },
            Done { value: S, start: 0, at: 0 },
        ]
    );
    assert_eq!(r.finish_statuses, r.statuses);
    // A timeout halts its running child at the observation where it fires.
    let to = tree(Node::timeout(1.0, Node::action(ev(0.0, 5.0, p("a")))));
    let r = simulate_run(&to, &[0.0, 2.0], &[vec![false], vec![false]]).unwrap();
    assert_eq!(r.statuses, [Done { value: F, start: 0, at: 1 }, Halted { start: 0, at: 1 }]);
}

#[test]
fn environments_can_end_the_trace() {
    let t = tree(Node::action(ev(0.0, 3.0, p("p"))));
    let mut nta = build(&t, 0.5).unwrap();
    let env = add_trace_environment_with_finish(&mut nta, &[1.0, 2.5], &[vec![false], vec![false]]).unwrap();
    assert_eq!(nta.validate(), Ok(()));
    let e = nta.template(env);
    // before0..before2, obs0, obs1, finished; the two observations' edges and the close.
    assert_eq!((e.locations.len(), e.edges.len()), (6, 5));
    assert_eq!(e.location(LocationId(2)).kind, LocationKind::Urgent);
    let close = e.edges.last().unwrap();
    assert_eq!(close.sync, Some(Sync::send(nta.interface.close)));
    assert_eq!(close.updates, [Update::Bool { var: nta.interface.finished, value: true }]);
    assert_eq!(nta.var(nta.interface.finished).kind, VarKind::Bool { init: false });
    // The free environment may end the trace from `ready`, with no delay.
    let mut free = build(&t, 1.0).unwrap();
    let env = add_free_environment_with_finish(&mut free);
    assert_eq!(free.validate(), Ok(()));
    let e = free.template(env);
    assert_eq!((e.locations.len(), e.edges.len()), (2 + 1 + 1 + 2, 2 + 2 + 1 + 2));
    assert!(e.edges.iter().any(|x| x.sync == Some(Sync::send(free.interface.close))));
    // The root receives `close` in every waiting location, nowhere else.
    let root = free.template(free.interface.root);
    let closers: Vec<&str> = root
        .edges
        .iter()
        .filter(|x| x.sync == Some(Sync::receive(free.interface.close)))
        .map(|x| root.location(x.source).name.as_str())
        .collect();
    assert_eq!(closers, ["n0_wait"]);
}
