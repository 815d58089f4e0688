//! Answers known by hand, the JSON contract of INTERCHANGE.md, the bounded
//! search outside the fragment, limits and the progress hook. Every witness is
//! replayed through the monitor.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use common::confirm_report;
use tbt_core::{Formula, Node, Ternary, Tree};
use tbt_verify::{Answer, Deadlock, Options, check, check_named};

fn ev(a: f64, b: f64, p: &str) -> Formula {
    Formula::eventually(a, b, Formula::prop(p)).unwrap()
}

fn p() -> Formula {
    Formula::prop("p")
}

fn spec(file: &str) -> (String, Tree) {
    let path = format!("{}/../examples/specs/{file}", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).unwrap();
    let spec = tbt_core::syntax::parse_text(&src).unwrap_or_else(|e| panic!("{path}: {e:?}"));
    (spec.name().to_string(), spec.tree().clone())
}

fn full() -> Options {
    Options { deadlock: true, ..Options::default() }
}

#[test]
fn the_example_specs_can_succeed_and_fail_and_have_no_dead_node() {
    for file in ["mobile_robot.tbt", "pick_and_place.tbt"] {
        let (name, tree) = spec(file);
        let r = check_named(&name, &tree, &full()).unwrap();
        confirm_report(&tree, &r);
        assert_eq!((r.succeed.answer, r.fail.answer), (Answer::Yes, Answer::Yes), "{file}");
        assert!(!r.succeed.during_finish && !r.fail.during_finish, "{file}");
        assert!(r.dead_nodes().is_empty(), "{file}: {:?}", r.dead_nodes());
        assert_eq!(r.deadlock, Deadlock::Free, "{file}");
        assert_eq!(r.never_fails(), Answer::No);
        assert!(r.explored.states > 10);
        let text = r.to_string();
        assert!(text.contains("can succeed: yes") && text.contains("dead nodes: none"), "{text}");
        assert!(r.node_witnesses.is_empty(), "not asked for");
        // Asked for: one per node and question (no Retry or Repeat here),
        // and the JSON object stays the one of INTERCHANGE.md.
        let w = check_named(&name, &tree, &Options { node_witnesses: true, ..Options::default() }).unwrap();
        assert_eq!(w.node_witnesses.len(), 3 * tree.len(), "{file}");
        let v: serde_json::Value = serde_json::from_str(&w.to_json()).unwrap();
        assert_eq!(v.as_object().unwrap().len(), 5);
        assert!(v["nodes"].as_array().unwrap().iter().all(|n| n.as_object().unwrap().len() == 5));
        assert!(w.to_string().contains("can fail: yes, at observation #"), "{w}");
    }
}

#[test]
fn the_json_object_is_the_one_of_interchange() {
    let (name, tree) = spec("mobile_robot.tbt");
    let r = check_named(&name, &tree, &Options::default()).unwrap();
    let v: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&v), ["explored", "fail", "nodes", "spec", "succeed"]);
    assert_eq!(v["spec"], "Mission");
    for q in ["succeed", "fail"] {
        assert_eq!(keys(&v[q]), ["answer", "at", "during_finish", "witness"]);
        assert_eq!(v[q]["answer"], "yes");
        let w = v[q]["witness"].as_array().unwrap();
        assert_eq!(v[q]["at"].as_u64().unwrap() as usize, w.len() - 1);
        for o in w {
            assert_eq!(keys(o), ["props", "t"]);
            assert_eq!(keys(&o["props"]), ["at_a", "at_b", "at_charger", "charged"]);
        }
    }
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), tree.len());
    assert_eq!(keys(&nodes[1]), ["can_fail", "can_start", "can_succeed", "label", "node"]);
    assert_eq!(nodes[1]["label"], "reach_a");
    assert_eq!(nodes[2]["label"], "recharge_if_low");
    assert_eq!(keys(&v["explored"]), ["seconds", "states"]);
    assert_eq!(v["explored"]["states"].as_u64().unwrap() as usize, r.explored.states);
}

#[test]
fn dead_nodes_are_found() {
    let always_true = Formula::prop("p").or(Formula::prop("p").not());
    // A Selector child after a child that can never fail never starts.
    let sel =
        Tree::new(Node::selector([Node::condition(always_true.clone()), Node::action(ev(0.0, 3.0, "q"))])).unwrap();
    let r = check(&sel, &full()).unwrap();
    confirm_report(&sel, &r);
    assert_eq!(r.nodes[2].can_start, Some(false));
    assert_eq!(r.nodes[1].can_fail, Some(false));
    assert_eq!(r.fail.answer, Answer::No);
    assert_eq!(r.never_fails(), Answer::Yes);
    assert!(r.to_string().contains("can never start"), "{r}");
    // A Sequence child after one that can never succeed never starts.
    let seq = Tree::new(Node::sequence([Node::condition(always_true.not()), Node::action(ev(0.0, 3.0, "q"))])).unwrap();
    let r = check(&seq, &full()).unwrap();
    confirm_report(&seq, &r);
    assert_eq!((r.nodes[2].can_start, r.succeed.answer), (Some(false), Answer::No));
    // A timeout shorter than its child's earliest success never succeeds;
    // the child may still decide S at the observation where the timeout fires.
    let late = Tree::new(Node::timeout(2.0, Node::action(ev(3.0, 10.0, "p")))).unwrap();
    let r = check(&late, &full()).unwrap();
    confirm_report(&late, &r);
    assert_eq!((r.succeed.answer, r.nodes[0].can_succeed), (Answer::No, Some(false)));
    assert_eq!((r.fail.answer, r.nodes[1].can_start), (Answer::Yes, Some(true)));
    assert_eq!(r.deadlock, Deadlock::Free);
}

#[test]
fn a_verdict_reachable_only_in_finish_says_so() {
    // `always[0, 5] p` cannot reach t = 5 before the timeout fires at t > 2;
    // only a trace that ends before then closes it with S.
    let tree = Tree::new(Node::timeout(2.0, Node::action(Formula::always(0.0, 5.0, p()).unwrap()))).unwrap();
    let r = check(&tree, &full()).unwrap();
    confirm_report(&tree, &r);
    assert_eq!((r.succeed.answer, r.succeed.during_finish), (Answer::Yes, true));
    assert_eq!((r.fail.answer, r.fail.during_finish), (Answer::Yes, false));
    assert!(r.to_string().contains("finish():"), "{r}");
}

#[test]
fn witnesses_have_exact_fractional_time_stamps_when_needed() {
    // Three hand-overs within one time unit: the middle observation lies
    // strictly between 0 and 1.
    let tree = Tree::new(Node::timeout(
        1.0,
        Node::sequence([
            Node::action(ev(0.0, 1.0, "p")),
            Node::action(Formula::eventually(0.0, 1.0, p().not()).unwrap()),
            Node::action(ev(0.0, 1.0, "p")),
        ]),
    ))
    .unwrap();
    let r = check(&tree, &Options::default()).unwrap();
    confirm_report(&tree, &r);
    let w = r.succeed.witness.as_ref().unwrap();
    assert_eq!(w.trace.len(), 3);
    assert!(w.exact_times.iter().any(|&(_, d)| d > 1), "{:?}", w.exact_times);
    for (o, &(n, d)) in w.trace.iter().zip(&w.exact_times) {
        assert_eq!(o.t, n as f64 / d as f64 * w.time_unit);
    }
    assert!(w.trace[2].t <= 1.0);
    // The timeline: the root starts at 0 and succeeds at 2.
    let root: Vec<_> = w.timeline.iter().filter(|e| e.node.0 == 0).map(|e| (e.position, e.change)).collect();
    assert_eq!(root, [(0, tbt_verify::Change::Started), (2, tbt_verify::Change::Decided(Ternary::Success))]);
}

#[test]
fn leaves_outside_the_fragment_are_searched_with_the_monitor() {
    // `always[1, 2]` inside `eventually` is outside the automata fragment.
    let nested = Formula::eventually(0.0, 2.0, Formula::always(1.0, 2.0, p()).unwrap()).unwrap();
    let tree = Tree::new(Node::action(nested.clone()).label("hold")).unwrap();
    let r = check(&tree, &Options::default()).unwrap();
    assert!(!r.exhaustive);
    confirm_report(&tree, &r);
    assert_eq!((r.succeed.answer, r.fail.answer), (Answer::Yes, Answer::Yes));
    assert_eq!(r.nodes[0].can_start, Some(true));
    // With too small a family, no witness: unknown, never no, with the reason.
    let small = Options {
        search: tbt_verify::SearchBounds { max_observations: 1, max_steps: 1, ..Default::default() },
        ..Options::default()
    };
    let tree = Tree::new(Node::sequence([Node::action(nested), Node::action(ev(0.0, 1.0, "q"))])).unwrap();
    let r = check(&tree, &small).unwrap();
    confirm_report(&tree, &r);
    assert!(r.nodes.iter().all(|n| ![n.can_start, n.can_succeed, n.can_fail].contains(&Some(false))));
    assert!(r.nodes.iter().any(|n| n.can_fail.is_none()));
    assert_ne!(r.succeed.answer, Answer::No);
    assert_ne!(r.fail.answer, Answer::No);
    let v: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
    assert!(v["succeed"]["answer"] == "unknown" || v["fail"]["answer"] == "unknown");
    assert!(v["reason"].as_str().unwrap().contains("outside the automata fragment"), "{v}");
    assert!(v["nodes"].as_array().unwrap().iter().any(|n| n["can_fail"].is_null()));
    let text = r.to_string();
    assert!(text.contains("unknown because"), "{text}");
    // What is open is said, never "none".
    assert!(!text.contains("dead nodes: none"), "{text}");
    assert!(text.contains("dead nodes: unknown for "), "{text}");
    assert!(text.contains(": unknown whether it can "), "{text}");
    assert!(text.contains("deadlock freedom: unknown (not checked"), "{text}");
    let asked = check(&tree, &Options { deadlock: true, ..small }).unwrap();
    assert!(
        matches!(&asked.deadlock, Deadlock::Unknown(why) if why.contains("outside the automata fragment")),
        "{:?}",
        asked.deadlock
    );
}

#[test]
fn the_text_says_what_is_known_and_what_is_not_checked() {
    let (name, tree) = spec("mobile_robot.tbt");
    let r = check_named(&name, &tree, &Options::default()).unwrap();
    assert_eq!(r.deadlock, Deadlock::NotChecked);
    let text = r.to_string();
    assert!(text.contains("deadlock freedom: unknown (not checked"), "{text}");
    assert!(text.contains("dead nodes: none"), "{text}");
    let r = check_named(&name, &tree, &full()).unwrap();
    assert!(r.to_string().contains("deadlock freedom: yes"), "{r}");
}

#[test]
fn limits_give_unknown_answers_with_a_reason() {
    let (name, tree) = spec("pick_and_place.tbt");
    let few = Options { max_states: 5, deadlock: true, ..Options::default() };
    let r = check_named(&name, &tree, &few).unwrap();
    confirm_report(&tree, &r);
    assert!(r.succeed.answer == Answer::Unknown || r.fail.answer == Answer::Unknown);
    assert!(r.reason.as_deref().unwrap().contains("limit of 5"));
    assert!(matches!(&r.deadlock, Deadlock::Unknown(why) if why.contains("limit of 5")), "{:?}", r.deadlock);
    assert!(r.to_string().contains("deadlock freedom: unknown (the limit of 5"), "{r}");
    let quick = Options { time_limit: Some(Duration::ZERO), deadlock: true, ..Options::default() };
    let r = check_named(&name, &tree, &quick).unwrap();
    assert!(r.reason.as_deref().unwrap().contains("time limit"), "{:?}", r.reason);
    assert_ne!(r.succeed.answer, Answer::No);
}

#[test]
fn progress_is_reported() {
    let calls = Arc::new(AtomicUsize::new(0));
    let last = Arc::new(Mutex::new(0usize));
    let (c, l) = (Arc::clone(&calls), Arc::clone(&last));
    let opts = Options {
        deadlock: true,
        progress: Some(tbt_verify::ProgressHook::new(move |p: tbt_verify::Progress| {
            c.fetch_add(1, Ordering::Relaxed);
            *l.lock().unwrap() = p.states;
        })),
        ..Options::default()
    };
    let (name, tree) = spec("pick_and_place.tbt");
    let r = check_named(&name, &tree, &opts).unwrap();
    assert!(calls.load(Ordering::Relaxed) >= 1);
    assert_eq!(*last.lock().unwrap(), r.explored.states);
}

#[test]
fn breadth_first_witnesses_are_no_longer_than_depth_first_ones() {
    let (name, tree) = spec("mobile_robot.tbt");
    let bfs = check_named(&name, &tree, &Options::default()).unwrap();
    let dfs =
        check_named(&name, &tree, &Options { order: tbt_verify::Order::DepthFirst, ..Options::default() }).unwrap();
    confirm_report(&tree, &dfs);
    let len = |a: &tbt_verify::RootAnswer| a.witness.as_ref().unwrap().trace.len();
    assert!(len(&bfs.succeed) <= len(&dfs.succeed));
    assert!(len(&bfs.fail) <= len(&dfs.fail));
    assert_eq!(len(&bfs.succeed), 1, "all three goals at once");
}

#[test]
fn tight_timings_are_exact() {
    // Two hand-overs each at least one unit after the previous start, all
    // within a timeout: possible exactly when the timeout is at least 2.
    let tight = |b: f64| {
        Tree::new(Node::timeout(b, Node::sequence([Node::action(ev(1.0, 2.0, "p")), Node::action(ev(1.0, 2.0, "q"))])))
            .unwrap()
    };
    let r = check(&tight(2.0), &full()).unwrap();
    confirm_report(&tight(2.0), &r);
    assert_eq!(r.succeed.answer, Answer::Yes);
    let times: Vec<f64> = r.succeed.witness.as_ref().unwrap().trace.iter().map(|o| o.t).collect();
    assert_eq!(times, [0.0, 1.0, 2.0]);
    for b in [1.5, 1.75, 1.9375] {
        let r = check(&tight(b), &full()).unwrap();
        confirm_report(&tight(b), &r);
        assert_eq!(r.succeed.answer, Answer::No, "timeout {b}");
        assert_eq!(r.nodes[0].can_succeed, Some(false), "timeout {b}");
    }
}

#[test]
fn witness_time_stamps_are_whole_time_units_when_they_can_be() {
    // Bounds of 30 have ticks of 2; the failure still comes one time unit
    // after the window, at 31, not one tick after it.
    let tree = Tree::new(Node::action(ev(0.0, 30.0, "a"))).unwrap();
    let r = check(&tree, &Options::default()).unwrap();
    confirm_report(&tree, &r);
    let w = r.fail.witness.as_ref().unwrap();
    assert_eq!(w.time_unit, 2.0);
    let times: Vec<f64> = w.trace.iter().map(|o| o.t).collect();
    assert!(times == [0.0, 30.0] || times == [0.0, 31.0], "{times:?}");
    assert!(
        w.exact_times.iter().all(|&(n, d)| n as f64 / d as f64 * w.time_unit
            == times[w.exact_times.iter().position(|x| *x == (n, d)).unwrap()])
    );
}
