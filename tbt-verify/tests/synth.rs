//! Synthesis (Problem 1): the mobile-robot question of Example 6.1 on the
//! grid of Fig. 6, falsification, limits, the JSON contract, and on random
//! small worlds and specs the same answers as an exhaustive search over the
//! world's paths with the monitor.

mod common;
#[path = "common/grid.rs"]
mod grid;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use grid::{Grid, Robot};
use proptest::prelude::*;
use tbt_core::{Formula, Monitor, Node, Props, Ternary, Tree};
use tbt_verify::search::tree_horizon;
use tbt_verify::{Error, Goal, JsonWorld, SynthAnswer, SynthOptions, World, synthesize};

fn mission() -> Tree {
    let path = format!("{}/../examples/specs/mobile_robot.tbt", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).unwrap();
    tbt_core::syntax::parse_text(&src).unwrap().tree().clone()
}

fn visits(run: &[(f64, Robot)], cell: (u16, u16)) -> Vec<usize> {
    run.iter().enumerate().filter(|(_, (_, r))| (r.x, r.y) == cell).map(|(k, _)| k).collect()
}

#[test]
fn with_a_full_battery_the_robot_goes_to_a_then_b() {
    let tree = mission();
    let world = Grid::case_study(100);
    let found = synthesize(&tree, &world.props(), &world, &SynthOptions::default()).unwrap();
    assert_eq!(found.answer, SynthAnswer::Yes);
    let run = found.run.unwrap();
    // 7 moves up to A, 7 along the top row over both walls to B.
    assert_eq!((run.duration, run.steps.len()), (14.0, 15));
    let (a, b) = (visits(&run.steps, world.a), visits(&run.steps, world.b));
    assert_eq!((a, b), (vec![7], vec![14]));
    assert!(visits(&run.steps, world.charger).is_empty());
    assert!(run.steps.iter().all(|(_, r)| !world.wall(r.x, r.y)));
    // Times are the arrival times, one unit per move.
    assert!(run.steps.iter().enumerate().all(|(k, (t, _))| *t == k as f64));
    // The monitor's decisions: reach_a at 7, the condition at 7, reach_b at 14.
    let decided = |label: &str| {
        let id = tree.iter().find(|(_, n)| n.label() == Some(label)).unwrap().0;
        run.decisions
            .iter()
            .find(|e| e.node == id && matches!(e.change, tbt_verify::Change::Decided(_)))
            .map(|e| (e.position, e.change))
    };
    let success = tbt_verify::Change::Decided(Ternary::Success);
    assert_eq!(decided("reach_a"), Some((7, success)));
    assert_eq!(decided("enough"), Some((7, success)));
    assert_eq!(decided("go_charge"), None);
    assert_eq!(decided("mission"), Some((14, success)));
    assert_eq!(run.decisions.last().map(|e| e.node), Some(tbt_core::NodeId::ROOT));
    assert!(matches!(run.statuses[0], tbt_core::NodeStatus::Done { value: Ternary::Success, at: 14, .. }));
}

#[test]
fn with_three_quarters_the_robot_charges_between_a_and_b() {
    let tree = mission();
    let world = Grid::case_study(75);
    let found = synthesize(&tree, &world.props(), &world, &SynthOptions::default()).unwrap();
    let run = found.run.expect("a run");
    let (a, b, c) = (visits(&run.steps, world.a), visits(&run.steps, world.b), visits(&run.steps, world.charger));
    assert_eq!(a.len(), 1, "{:?}", run.steps);
    assert!(!c.is_empty() && c.iter().all(|&k| a[0] < k && k < b[0]), "A {a:?}, charger {c:?}, B {b:?}");
    // A at 7 (battery 68 <= 80), 11 moves to the charger, 10 to B.
    assert_eq!(run.duration, 28.0);
    assert_eq!(run.steps.last().unwrap().1.battery, 90);
}

#[test]
fn the_shortest_run_is_checked_against_the_monitor_on_the_props_given() {
    let tree = mission();
    let world = Grid::case_study(75);
    let run = synthesize(&tree, &world.props(), &world, &SynthOptions::default()).unwrap().run.unwrap();
    let mut m = Monitor::new(Arc::new(tree), world.props()).unwrap();
    let verdicts: Vec<_> = run.steps.iter().map(|(t, s)| m.step(*t, s).unwrap()).collect();
    let last = verdicts.len() - 1;
    assert_eq!((verdicts[last].value, verdicts[last].at), (Ternary::Success, Some(last)));
    assert!(verdicts[..last].iter().all(|v| !v.is_decided()));
}

fn reach(p: &str, b: f64) -> Node {
    Node::action(Formula::eventually(0.0, b, Formula::prop(p)).unwrap())
}

#[test]
fn a_deadline_too_short_for_b_is_a_proof_and_failure_is_found() {
    // B within 10 of the start: 14 moves are needed.
    let world = Grid::case_study(100);
    let tree = Tree::new(Node::sequence([reach("at_a", 30.0), reach("at_b", 6.0)])).unwrap();
    let no = synthesize(&tree, &world.props(), &world, &SynthOptions::default()).unwrap();
    assert_eq!((no.answer, no.run.is_none()), (SynthAnswer::No, true));
    assert!(no.explored.states > 100);
    let tight = Tree::new(Node::sequence([reach("at_a", 30.0), reach("at_b", 7.0)])).unwrap();
    assert_eq!(synthesize(&tight, &world.props(), &world, &SynthOptions::default()).unwrap().answer, SynthAnswer::Yes);
    // Falsification: the shortest run on which the mission fails (A missed
    // within 30: the earliest failure is at t = 30, the leaf's window closing).
    let options = SynthOptions { goal: Goal::Failure, ..SynthOptions::default() };
    let fail = synthesize(&tree, &world.props(), &world, &options).unwrap();
    let run = fail.run.unwrap();
    assert_eq!(fail.goal, Goal::Failure);
    assert_eq!(run.duration, 13.0, "reach_b fails when 6 units pass after A (at 7)");
}

/// A tiny world given in Rust: a ring of `n` states, `p` at state 0.
struct Ring(u32);

impl World for Ring {
    type State = u32;
    fn initial(&self) -> u32 {
        1
    }
    fn successors(&self, s: &u32, out: &mut Vec<(u32, f64)>) {
        out.push(((s + 1) % self.0, 1.0));
    }
}

#[test]
fn limits_stop_the_search_with_an_error_and_progress_is_reported() {
    let tree =
        Tree::new(Node::invert(Node::action(Formula::always(0.0, 1000.0, Formula::prop("p")).unwrap()))).unwrap();
    let props = Props::new().with("p", |s: &u32| *s != 0);
    // The ring never makes p false: the root can never decide before the
    // window ends, and the product grows with the clock up to 1000.
    let calls = Arc::new(AtomicUsize::new(0));
    let seen = Arc::clone(&calls);
    let options = SynthOptions {
        max_states: Some(50),
        progress: Some(tbt_verify::ProgressHook::new(move |_| {
            seen.fetch_add(1, Ordering::Relaxed);
        })),
        ..SynthOptions::default()
    };
    let e = synthesize(&tree, &props, &Ring(1_000_000), &options).unwrap_err();
    assert!(matches!(e, Error::Limit { states: 50, .. }), "{e}");
    assert!(e.to_string().contains("limit of 50 product states"), "{e}");
    assert!(calls.load(Ordering::Relaxed) >= 1);
    let timed = SynthOptions { time_limit: Some(Duration::ZERO), ..SynthOptions::default() };
    let e = synthesize(&tree, &props, &Ring(1_000_000), &timed).unwrap_err();
    assert!(e.to_string().contains("time limit"), "{e}");
    // A small ring is explored completely: p fails at state 0 after 9 steps.
    let found = synthesize(&tree, &props, &Ring(10), &SynthOptions::default()).unwrap();
    assert_eq!(found.run.unwrap().duration, 9.0);
}

#[test]
fn bad_durations_and_missing_props_are_errors() {
    struct Bad(f64);
    impl World for Bad {
        type State = u8;
        fn initial(&self) -> u8 {
            0
        }
        fn successors(&self, _: &u8, out: &mut Vec<(u8, f64)>) {
            out.push((0, self.0));
        }
    }
    let tree = Tree::new(reach("p", 5.0)).unwrap();
    let props = Props::new().with("p", |_: &u8| false);
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-30] {
        let e = synthesize(&tree, &props, &Bad(d), &SynthOptions::default()).unwrap_err();
        assert!(matches!(e, Error::Duration(_)), "{d}: {e}");
    }
    let e = synthesize(&tree, &Props::<u8>::new(), &Bad(1.0), &SynthOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), "unknown proposition `p`: no function was given for it");
    // Outside the automata fragment: a clear error.
    let nested = Formula::eventually(0.0, 5.0, Formula::always(1.0, 2.0, Formula::prop("p")).unwrap()).unwrap();
    let e =
        synthesize(&Tree::new(Node::action(nested)).unwrap(), &props, &Bad(1.0), &SynthOptions::default()).unwrap_err();
    assert!(matches!(e, Error::Automata(tbt_core::automata::AutomataError::Unsupported { .. })), "{e}");
}

#[test]
fn decimal_durations_give_the_nearest_doubles_checked_by_the_monitor() {
    let tree = Tree::new(reach("p", 1.0)).unwrap();
    let props = Props::new().with("p", |s: &u32| *s == 9);
    struct Tenths;
    impl World for Tenths {
        type State = u32;
        fn initial(&self) -> u32 {
            0
        }
        fn successors(&self, s: &u32, out: &mut Vec<(u32, f64)>) {
            out.push((s + 1, 0.1));
        }
    }
    let run = synthesize(&tree, &props, &Tenths, &SynthOptions::default()).unwrap().run.unwrap();
    assert_eq!(run.steps.len(), 10);
    assert!((run.duration - 0.9).abs() < 1e-12);
}

#[test]
fn a_json_world_is_evaluated_by_a_specs_props_as_csv_rows_are() {
    let spec =
        tbt_core::syntax::parse_text("spec S { prop far = x >= 2 && ok; reach: eventually[0, 5] far; }").unwrap();
    let world = JsonWorld::parse(
        r#"{"signals": ["x", "ok"], "initial": 0,
            "states": [[0, true], [1, true], [2, false], [2, true]],
            "transitions": [[0, 1, 1], [1, 2, 1], [1, 3, 2], [2, 3, 0.5]]}"#,
    )
    .unwrap();
    let props = world.props(&spec.bind(world.signals()).unwrap(), spec.tree().props()).unwrap();
    let found = synthesize(spec.tree(), &props, &world, &SynthOptions::default()).unwrap();
    let run = found.run.as_ref().unwrap();
    // 0 -> 1 -> 2 -> 3 takes 2.5, 0 -> 1 -> 3 takes 3: the first is shorter
    // in time though longer in steps.
    assert_eq!(run.steps, [(0.0, 0), (1.0, 1), (2.0, 2), (2.5, 3)]);
    let json: serde_json::Value = serde_json::from_str(&found.to_json()).unwrap();
    let keys: Vec<_> = json.as_object().unwrap().keys().cloned().collect();
    assert_eq!(keys, ["answer", "duration", "explored", "goal", "run", "steps"]);
    assert_eq!(json["answer"], "yes");
    assert_eq!(json["goal"], "success");
    assert_eq!(json["duration"], 2.5);
    assert_eq!(json["steps"], 3);
    assert_eq!(json["run"][3], serde_json::json!({"t": 2.5, "state": 3}));
    let explored: Vec<_> = json["explored"].as_object().unwrap().keys().cloned().collect();
    assert_eq!(explored, ["seconds", "states"]);
    assert_eq!(world.csv(&run.steps), "t,x,ok\n0,0,true\n1,1,true\n2,2,false\n2.5,2,true\n");
    let text = found.text(spec.tree(), |s| format!("state {s}"));
    assert!(text.starts_with("goal success: yes, in 2.5 time units and 3 steps"), "{text}");
    assert!(text.contains("#3 t = 2.5: state 3\n      reach (node 0) succeeds"), "{text}");
    // With a failure goal: at t = 5 nothing reached... but every path reaches
    // `far` by 3, so failure is impossible: a proof.
    let options = SynthOptions { goal: Goal::Failure, ..SynthOptions::default() };
    let fail = synthesize(spec.tree(), &props, &world, &options).unwrap();
    assert_eq!(fail.answer, SynthAnswer::No);
    let json: serde_json::Value = serde_json::from_str(&fail.to_json()).unwrap();
    assert_eq!(
        (&json["answer"], &json["run"], &json["duration"]),
        (&"no".into(), &serde_json::Value::Null, &serde_json::Value::Null)
    );
}

/// A small random world: states with valuations of `p`, `q`, and
/// transitions with durations.
#[derive(Clone, Debug)]
struct Small {
    valuations: Vec<(bool, bool)>,
    edges: Vec<Vec<(usize, f64)>>,
}

impl World for Small {
    type State = usize;
    fn initial(&self) -> usize {
        0
    }
    fn successors(&self, s: &usize, out: &mut Vec<(usize, f64)>) {
        out.extend_from_slice(&self.edges[*s]);
    }
}

fn small_world() -> impl Strategy<Value = Small> {
    (2usize..=4).prop_flat_map(|n| {
        let valuations = proptest::collection::vec(any::<(bool, bool)>(), n);
        let edge = (0..n, prop_oneof![Just(1.0), Just(1.5), Just(2.0)]);
        // Mostly one or two successors; a dead end now and then.
        let out = prop_oneof![1 => proptest::collection::vec(edge.clone(), 0..=0), 6 => proptest::collection::vec(edge, 1..=2)];
        let edges = proptest::collection::vec(out, n);
        (valuations, edges).prop_map(|(valuations, edges)| Small { valuations, edges })
    })
}

fn small_props() -> Props<usize> {
    Props::new()
}

/// The least (duration, steps) over every world path on which the monitor's
/// root decides `goal`, by a walk over all paths (each stops where the root
/// decides; the horizon bounds how long it can run undecided).
fn exhaustive(tree: &Tree, world: &Small, goal: Ternary, horizon: f64) -> Option<(f64, usize)> {
    let props = {
        let v = world.valuations.clone();
        let w = world.valuations.clone();
        small_props().with("p", move |s: &usize| v[*s].0).with("q", move |s: &usize| w[*s].1)
    };
    let mut m = Monitor::new(Arc::new(tree.clone()), props).unwrap();
    let first = m.step(0.0, &0).unwrap();
    let mut best = None;
    walk(world, &m, first, 0, 0.0, 0, goal, horizon, &mut best);
    best
}

#[allow(clippy::too_many_arguments)]
fn walk(
    world: &Small,
    m: &Monitor<usize>,
    verdict: tbt_core::Verdict,
    state: usize,
    t: f64,
    steps: usize,
    goal: Ternary,
    horizon: f64,
    best: &mut Option<(f64, usize)>,
) {
    if verdict.is_decided() {
        if verdict.value == goal && best.is_none_or(|b| (t, steps) < b) {
            *best = Some((t, steps));
        }
        return;
    }
    assert!(t <= horizon, "the root is still running at {t}, past the horizon {horizon}");
    for &(next, d) in &world.edges[state] {
        let mut m = m.clone();
        let v = m.step(t + d, &next).unwrap();
        walk(world, &m, v, next, t + d, steps + 1, goal, horizon, best);
    }
}

fn synth_small(tree: &Tree, world: &Small, goal: Goal) -> Option<(f64, usize)> {
    let (v, w) = (world.valuations.clone(), world.valuations.clone());
    let props = small_props().with("p", move |s: &usize| v[*s].0).with("q", move |s: &usize| w[*s].1);
    let options = SynthOptions { goal, ..SynthOptions::default() };
    let found = synthesize(tree, &props, world, &options).unwrap();
    match found.answer {
        SynthAnswer::Yes => {
            let run = found.run.unwrap();
            // The run is a path of the world.
            for pair in run.steps.windows(2) {
                let ((t0, a), (t1, b)) = (&pair[0], &pair[1]);
                assert!(world.edges[*a].iter().any(|&(c, d)| c == *b && t0 + d == *t1), "not a path: {:?}", run.steps);
            }
            Some((run.duration, run.steps.len() - 1))
        }
        SynthAnswer::No => None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(256)
    ))]

    /// `synthesize` and the exhaustive walk agree on yes/no, on the least
    /// duration and, among runs of that duration, on the fewest steps.
    #[test]
    fn synthesis_equals_an_exhaustive_search_over_world_paths(
        shape in common::any_tree(),
        world in small_world(),
    ) {
        let tree = shape.tree(1.0);
        let horizon = tree_horizon(&tree, 2.0);
        prop_assume!(horizon <= 12.0);
        for (goal, value) in [(Goal::Success, Ternary::Success), (Goal::Failure, Ternary::Failure)] {
            let ours = synth_small(&tree, &world, goal);
            let theirs = exhaustive(&tree, &world, value, horizon);
            prop_assert_eq!(ours, theirs, "{} on {:?}, goal {}", tree, world, goal);
        }
    }
}
