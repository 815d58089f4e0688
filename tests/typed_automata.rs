//! The typed automata of `tbt!` (`NAME::automaton_monitor()`) answer as the
//! `Monitor` does: the same verdict, decision position and node statuses
//! after every prefix of random traces and after `finish()`, for specs that
//! cover every node kind and both nested leaf patterns, networks of several
//! automata and of one, with integer, dyadic and decimal time stamps.

use proptest::prelude::*;
use tbt::{Monitor, NodeId, NodeStatus, Verdict};

/// The robot's state: four Booleans and a battery level.
#[derive(Clone, Debug)]
pub struct Robot {
    a: bool,
    b: bool,
    c: bool,
    d: bool,
    battery: f64,
}

tbt::tbt! {
    /// The paper's mission (Fig. 2).
    pub spec Mission for Robot {
        prop at_a = |r| r.a;
        prop at_b = |r| r.b;
        prop at_charger = |r| r.c;
        prop charged = |r| r.battery > 80.0;

        mission: sequence {
            reach_a: eventually[0, 3] at_a;
            recharge_if_low: selector {
                enough: condition charged;
                go_charge: eventually[0, 3] at_charger;
            }
            reach_b: eventually[0, 3] at_b;
        }
    }
}

tbt::tbt! {
    /// Every control node and decorator, over leaves of every operator.
    pub spec Kinds for Robot {
        prop a = |r| r.a;
        prop b = |r| r.b;
        prop c = |r| r.c;
        prop d = |r| r.d;
        prop high = |r| r.battery >= 50.0;

        root: selector {
            first: sequence {
                check: condition high || !d;
                both: parallel(success = 2, failure = 1) {
                    timeout(2.5) eventually[1, 3] a;
                    invert always[0, 1] (b && c);
                    a until[0, 2] (c || d);
                }
            }
            again: retry(3) sequence {
                condition !a;
                eventually[0.5, 1.5] b -> c;
            }
            repeat(2) invert timeout(1) F[0, 2] d;
        }
    }
}

tbt::tbt! {
    /// Both nested leaf patterns, inside a parallel and a sequence.
    pub spec Nested for Robot {
        prop a = |r| r.a;
        prop b = |r| r.b;
        prop c = |r| r.c;

        root: parallel(success = 1, failure = 2) {
            hold: eventually[0, 4] always[0, 1] a;
            keep: sequence {
                always[0, 3] eventually[0, 1] b;
                eventually[0.25, 2] always[0, 0.5] (a || c) && !(b until[0, 1] c);
            }
            watch: retry(2) always[1, 2] eventually[0, 1.5] c;
        }
    }
}

tbt::tbt! {
    /// A parallel inside a parallel, under a decorator.
    pub spec Parallels for Robot {
        prop a = |r| r.a;
        prop b = |r| r.b;
        prop d = |r| r.d;

        top: parallel(success = 2, failure = 2) {
            inner: parallel(success = 1, failure = 2) {
                eventually[0, 2] a;
                always[0, 2] !b;
            }
            repeat(3) eventually[0, 1] d;
            timeout(4) sequence {
                eventually[0, 2] b;
                condition d;
            }
        }
    }
}

tbt::tbt! {
    /// A repeat whose child can succeed at once: its network has a cycle of
    /// committed locations (the restart), which the generated cascade takes
    /// in the loop of `settle`, not by nested calls.
    pub spec Restarts for Robot {
        prop a = |r| r.a;
        prop b = |r| r.b;

        again: repeat(100000) sequence {
            condition a;
            condition a || b;
        }
    }
}

tbt::tbt! {
    /// Leaves of every operator handing over in sequences and a selector of
    /// one automaton (no parallel): `step` and `finish` run cascades of their
    /// own, and a trace that ends inside an `always` decides the leaves after
    /// it on the propositions that the last step kept.
    pub spec Handovers for Robot {
        prop a = |r| r.a;
        prop b = |r| r.b;
        prop c = |r| r.c;
        prop d = |r| r.d;
        prop high = |r| r.battery >= 50.0;

        root: repeat(3) sequence {
            always[0, 1] a || b;
            selector {
                condition c && high;
                a until[0, 2] d;
            }
            eventually[0, 2] always[0, 1] b;
            always[0, 1.5] eventually[0, 1] c;
            eventually[0.5, 2] d;
        }
    }
}

/// Steps a spec's `Monitor` and its typed monitor side by side and compares
/// them after every observation and after `finish()`.
macro_rules! agree {
    ($spec:ident, $trace:expr) => {{
        let mut monitor: Monitor<Robot> = $spec::monitor();
        let mut typed = $spec::automaton_monitor();
        let nodes: Vec<NodeId> = $spec::tree().ids().collect();
        for (i, (t, s)) in $trace.iter().enumerate() {
            let expected = monitor.step(*t, s);
            let got = typed.step(*t, s);
            prop_assert_eq!(expected, got, "step {} at t = {}", i, t);
            let statuses: Vec<NodeStatus> = nodes.iter().map(|&n| typed.status(n)).collect();
            prop_assert_eq!(monitor.statuses(), statuses, "statuses after step {}", i);
        }
        let expected: Verdict = monitor.finish();
        prop_assert_eq!(expected, typed.finish(), "finish");
        prop_assert_eq!(monitor.statuses(), typed.statuses().to_vec(), "statuses after finish");
    }};
}

/// Random traces: `(time, state)` with strictly increasing time stamps of one
/// of three kinds.
fn traces() -> impl Strategy<Value = Vec<(f64, Robot)>> {
    let robot = (any::<bool>(), any::<bool>(), any::<bool>(), any::<bool>(), 0.0..100.0f64)
        .prop_map(|(a, b, c, d, battery)| Robot { a, b, c, d, battery });
    let steps = prop::collection::vec((1u32..5, robot), 0..24);
    (0u32..3, -3i32..3, steps).prop_map(|(kind, origin, steps)| {
        let mut t = origin as f64;
        steps
            .into_iter()
            .map(|(dt, s)| {
                t += match kind {
                    0 => dt as f64,
                    1 => dt as f64 * 0.25,
                    _ => dt as f64 * 0.1,
                };
                (t, s)
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mission_agrees_with_the_monitor(trace in traces()) {
        agree!(Mission, trace);
    }

    #[test]
    fn every_node_kind_agrees_with_the_monitor(trace in traces()) {
        agree!(Kinds, trace);
    }

    #[test]
    fn nested_leaves_agree_with_the_monitor(trace in traces()) {
        agree!(Nested, trace);
    }

    #[test]
    fn nested_parallels_agree_with_the_monitor(trace in traces()) {
        agree!(Parallels, trace);
    }

    #[test]
    fn instant_restarts_agree_with_the_monitor(trace in traces()) {
        agree!(Restarts, trace);
    }

    #[test]
    fn hand_overs_agree_with_the_monitor(trace in traces()) {
        agree!(Handovers, trace);
    }
}

/// The mission, step by step: `a` at 1 (the charge is enough there), `b` at 2.
/// Any time stamps, good or bad (repeated, earlier, NaN, infinite), and
/// observations after `finish()`: the typed monitor accepts and refuses as
/// the `Monitor` does, with the same errors, and a refused observation
/// changes nothing.
fn any_times() -> impl Strategy<Value = Vec<(Option<f64>, Robot)>> {
    let robot = (any::<bool>(), any::<bool>(), 0.0..100.0f64).prop_map(|(a, b, battery)| Robot {
        a,
        b,
        c: false,
        d: false,
        battery,
    });
    let time = prop_oneof![
        6 => (0u32..8).prop_map(|dt| Some(dt as f64 * 0.5)),
        1 => Just(Some(f64::NAN)),
        1 => Just(Some(f64::INFINITY)),
        1 => Just(Some(f64::NEG_INFINITY)),
        1 => Just(None),
    ];
    prop::collection::vec((time, robot), 0..16)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn refusals_agree_with_the_monitor(steps in any_times()) {
        let mut monitor: Monitor<Robot> = Mission::monitor();
        let mut typed = Mission::automaton_monitor();
        let mut t = -1.0;
        for (i, (time, s)) in steps.iter().enumerate() {
            match time {
                // `None`: the trace ends here (and may go on, refused).
                None => prop_assert_eq!(monitor.finish(), typed.finish(), "finish at {}", i),
                Some(dt) => {
                    // Mostly forward, sometimes the same time stamp again.
                    let at = if dt.is_finite() { t + dt } else { *dt };
                    let before = typed;
                    let (expected, got) = (monitor.step(at, s), typed.step(at, s));
                    // Debug, not `==`: a NaN in an error is not equal to itself.
                    prop_assert_eq!(format!("{expected:?}"), format!("{got:?}"), "step {} at t = {}", i, at);
                    if got.is_err() {
                        prop_assert_eq!(before, typed, "a refused observation changed the monitor");
                    } else {
                        t = at;
                    }
                }
            }
            prop_assert_eq!(monitor.len(), typed.len());
            prop_assert_eq!(monitor.is_empty(), typed.is_empty());
            prop_assert_eq!(monitor.is_finished(), typed.is_finished());
            prop_assert_eq!(monitor.last_time(), typed.last_time());
            prop_assert_eq!(monitor.verdict(), typed.verdict());
        }
    }
}

#[test]
fn mission_decides_as_the_worked_example() {
    let robot = |a, b, battery| Robot { a, b, c: false, d: false, battery };
    let mut m = Mission::automaton_monitor();
    assert_eq!(m.step(0.0, &robot(false, false, 90.0)).unwrap(), Verdict::RUNNING);
    m.step(1.0, &robot(true, false, 90.0)).unwrap();
    assert_eq!(m.status(MissionNode::Enough), NodeStatus::Done { value: tbt::Ternary::Success, start: 1, at: 1 });
    assert_eq!(m.status(MissionNode::ReachB), NodeStatus::Running { since: 1 });
    let v = m.step(2.0, &robot(false, true, 10.0)).unwrap();
    assert_eq!((v.value, v.at), (tbt::Ternary::Success, Some(2)));
    // Bad input is refused and changes nothing.
    let before = m;
    assert!(m.step(2.0, &robot(false, false, 0.0)).is_err());
    assert_eq!(before, m);
}

/// The state is one fixed-size value: its size is the documented constant,
/// and it does not grow with the trace.
#[test]
fn the_state_size_is_a_constant() {
    assert_eq!(MissionAutomaton::STATE_SIZE, std::mem::size_of::<MissionAutomaton>());
    let mut m = Mission::automaton_monitor();
    for i in 0..10_000 {
        m.step(f64::from(i) * 0.5, &Robot { a: false, b: false, c: false, d: false, battery: 0.0 }).unwrap();
    }
    assert_eq!(std::mem::size_of_val(&m), MissionAutomaton::STATE_SIZE);
    const { assert!(MissionAutomaton::STATE_SIZE < 1024) };
}

/// A repeat whose child succeeds at once, through the cycle of committed
/// locations of its restart, answers as the `Monitor` does.
#[test]
fn instant_restarts_do_not_nest() {
    let robot = |a, b| Robot { a, b, c: false, d: false, battery: 0.0 };
    let mut monitor: Monitor<Robot> = Restarts::monitor();
    let mut typed = Restarts::automaton_monitor();
    for (i, (a, b)) in [(true, false), (true, true), (false, true)].into_iter().enumerate() {
        let t = i as f64;
        assert_eq!(monitor.step(t, &robot(a, b)), typed.step(t, &robot(a, b)), "step {i}");
        assert_eq!(monitor.statuses(), typed.statuses().to_vec(), "statuses after step {i}");
    }
    assert_eq!(typed.verdict(), Verdict { value: tbt::Ternary::Success, at: Some(0) });
    assert_eq!(monitor.finish(), typed.finish());
    assert_eq!(monitor.statuses(), typed.statuses().to_vec());
}
